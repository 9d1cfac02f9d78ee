//! The bundled hands through `grasp hand`.

use cli::{HandInfo, LoadedHand, parse_joints};

fn hand_path(name: &str) -> String {
    tests::workspace_root().join("hands").join(name).to_str().unwrap().to_string()
}

#[test]
fn bundled_hands_load_with_sidecars() {
    for (name, dofs, fingers) in [("dlr_hand_ii", 13, 4), ("barrett_bh8_like", 4, 3), ("parallel_jaw", 1, 2)] {
        let h = LoadedHand::load(&hand_path(name)).unwrap();
        let info = HandInfo::new(&h);
        assert_eq!(info.dofs, dofs, "{name}");
        assert_eq!(info.fingertips.len(), fingers, "{name}");
        assert_eq!(info.fingertips.iter().filter(|f| f.2).count(), 1, "{name}: one thumb");
        assert!(info.warnings.is_empty(), "{name}: {:?}", info.warnings);
        assert!(info.text().contains("DOF"));
    }
}

#[test]
fn joint_arguments() {
    let h = LoadedHand::load(&hand_path("barrett_bh8_like")).unwrap();
    let q = parse_joints(&h.model, "f1_spread=0.5, f3_proximal=1").unwrap();
    assert_eq!(q.iter().filter(|&&x| x != 0.0).count(), 2);
    assert_eq!(parse_joints(&h.model, "0.1,0.2,0.3,0.4").unwrap(), vec![0.1, 0.2, 0.3, 0.4]);
    assert!(parse_joints(&h.model, "0.1,0.2").unwrap_err().to_string().contains("2 values for 4 DOF"));
    assert!(parse_joints(&h.model, "f1_distal=0.1").unwrap_err().to_string().contains("not an independent joint"));
    assert!(parse_joints(&h.model, "nonsense=1").unwrap_err().to_string().contains("nonsense"));
    assert!(parse_joints(&h.model, "f1_spread=x").unwrap_err().to_string().contains("not a number"));
}

#[test]
fn a_bare_urdf_names_its_leaf_links() {
    let path = tests::workspace_root().join("hands/parallel_jaw/parallel_jaw.urdf");
    let h = LoadedHand::load(path.to_str().unwrap()).unwrap();
    let info = HandInfo::new(&h);
    assert!(info.fingertips.is_empty());
    assert_eq!(info.leaf_links, ["left_pad", "right_pad"]);
    assert!(info.warnings.iter().any(|w| w.contains("sidecar")));
}
