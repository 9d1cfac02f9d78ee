//! The bundled objects and the object-aware commands.

use cli::{ObjectContext, ObjectInfo, ObjectOptions, QualityInput, QualityOptions, Tws, evaluate_with_object};

fn path(name: &str) -> String {
    tests::workspace_root().join("objects").join(name).to_str().unwrap().to_string()
}

#[test]
fn bundled_primitives_are_current_and_valid() {
    // `cargo xtask primitives` writes these files; they must be what it writes now.
    for p in object::primitives::all() {
        let on_disk = std::fs::read_to_string(path(&format!("{}.obj", p.name))).unwrap();
        let text = p.mesh.to_obj_string(&format!("{}\nwritten by `cargo xtask primitives`; units: m", p.description));
        assert!(on_disk == text, "objects/{}.obj is stale: run `cargo xtask primitives`", p.name);
        // Read back from the file, the mesh is a closed solid with the analytic volume.
        let m = object::Mesh::load(path(&format!("{}.obj", p.name)), object::LoadOptions::default()).unwrap();
        assert!(m.report().is_closed_solid(), "{}", p.name);
        let a = p.analytic.unwrap();
        let v = m.mass_properties().volume.unwrap();
        assert!(((v - a.volume) / a.volume).abs() < 1e-3, "{}: {v} vs {}", p.name, a.volume);
    }
}

fn small() -> ObjectOptions {
    ObjectOptions { samples: 600, ..ObjectOptions::default() }
}

#[test]
fn object_info_of_the_cube() {
    let ctx = ObjectContext::load(&path("cube.obj"), &small()).unwrap();
    let info = ObjectInfo::new("cube.obj", &ctx);
    assert_eq!(info.triangles, 12);
    assert!(info.watertight);
    assert!((info.volume.unwrap() - 2.16e-4).abs() < 1e-12);
    assert!((info.center_of_mass[2] - 0.03).abs() < 1e-12);
    assert!((info.sharp_edge_length - 0.72).abs() < 1e-9);
    // The cube's torque set is nearly round: three similar semi-axes, at most the
    // largest lever arm (half the space diagonal, 52 mm) per newton.
    assert!(
        info.ows_torque_semi_axes[0] < 0.052 && info.ows_torque_semi_axes[2] > 0.8 * info.ows_torque_semi_axes[0],
        "{info:?}"
    );
    let json = serde_json::to_value(&info).unwrap();
    assert!(json.get("ows_torque_semi_axes").is_some());
    assert!(info.text().contains("volume"));
    // Files in mm with --scale.
    let err = ObjectContext::load(&path("missing.obj"), &small()).unwrap_err().to_string();
    assert!(err.contains("missing.obj"), "{err}");
}

#[test]
fn ows_measures_on_the_cube_grasps() {
    let input = QualityInput::read(&path("cube.grasps.json")).unwrap();
    let ctx = ObjectContext::load(&path("cube.obj"), &small()).unwrap();
    let heavy =
        ObjectContext::load(&path("cube.obj"), &ObjectOptions { gravity: Some((1000.0, 1.0)), ..small() }).unwrap();
    let run = |tws, ctx| {
        evaluate_with_object(&input, &QualityOptions { tws, ..QualityOptions::default() }, Some(ctx)).unwrap()
    };
    let ell = run(Tws::Ows, &ctx);
    let exact = run(Tws::OwsExact, &ctx);
    let grav = run(Tws::OwsGravity, &heavy);
    let verdicts: Vec<bool> = ell.iter().map(|l| l.force_closure).collect();
    assert_eq!(verdicts, [true, true, true, false]);
    for i in 0..3 {
        // The ellipsoid encloses the OWS: its measure is below the exact one.
        assert!(ell[i].lower <= exact[i].upper * (1.0 + 1e-9), "grasp {i}");
        // Gravity adds disturbances (a 216 g cube: 2.1 N against 1 N): never higher.
        assert!(grav[i].lower <= ell[i].upper * (1.0 + 1e-9), "grasp {i}");
    }
    // Opposite-face pairs beat a thumb against three fingers on one face.
    assert!(ell[0].lower > ell[1].upper && exact[0].lower > exact[1].upper);
    // Without --object the OWS cannot be measured.
    let e =
        evaluate_with_object(&input, &QualityOptions { tws: Tws::Ows, ..QualityOptions::default() }, None).unwrap_err();
    assert!(e.to_string().contains("--object"));
}

#[test]
fn an_ows_measure_that_fails_names_the_grasp() {
    // A grasp 10⁹ m from the cube is out of scale with the OWS's torque length: the
    // error of every OWS measure names the grasp by its index and the ratio, after the
    // grasp before it was measured.
    let ok = r#"{"contacts":[{"point":[0.03,0,0.03],"normal":[1,0,0]},{"point":[-0.03,0,0.03],"normal":[-1,0,0]},{"point":[0,0.03,0.03],"normal":[0,1,0]}]}"#;
    let far = r#"{"contacts":[{"point":[1e9,0,0.03],"normal":[1,0,0]},{"point":[-0.03,0,0.03],"normal":[-1,0,0]},{"point":[0,0.03,0.03],"normal":[0,1,0]}]}"#;
    let input = QualityInput::parse(&format!(r#"{{"mu":0.5,"grasps":[{ok},{far}]}}"#)).unwrap();
    let ctx = ObjectContext::load(&path("cube.obj"), &small()).unwrap();
    for tws in [Tws::Ows, Tws::OwsExact] {
        let e = evaluate_with_object(&input, &QualityOptions { tws, ..QualityOptions::default() }, Some(&ctx))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("grasp 1: contact 0 is") && e.contains("torque lengths"), "{tws:?}: {e}");
    }
}

/// With an object, the sphere measure takes torques about its centre of mass, unless
/// the file gives a reference, which is kept.
#[test]
fn with_an_object_torques_default_to_its_centre_of_mass() {
    let input = QualityInput::read(&path("cube.grasps.json")).unwrap();
    assert!(input.reference.is_none() && input.grasps.iter().all(|g| g.reference.is_none()));
    let ctx = ObjectContext::load(&path("cube.obj"), &small()).unwrap();
    let com = ctx.mass.center_of_mass;
    assert!((com.z - 0.03).abs() < 1e-12);
    let untimed = |lines: Vec<cli::QualityLine>| -> Vec<_> {
        lines.into_iter().map(|l| cli::QualityLine { micros: 0.0, ..l }).collect()
    };
    let options = QualityOptions::default();
    let run = |reference: Option<[f64; 3]>, object| {
        untimed(evaluate_with_object(&QualityInput { reference, ..input.clone() }, &options, object).unwrap())
    };
    let about_com = run(Some([com.x, com.y, com.z]), None);
    let about_origin = run(None, None);
    assert_eq!(run(None, Some(&ctx)), about_com);
    assert_ne!(about_com, about_origin);
    assert_eq!(run(Some([0.0; 3]), Some(&ctx)), about_origin);
}

/// `--tws ows-exact` measures the sampled OWS itself, as a task set: its lines name the
/// weakest sample, and its values are above the enclosing ellipsoid's.
#[test]
fn the_exact_ows_is_measured_on_its_samples() {
    let input = QualityInput::read(&path("cube.grasps.json")).unwrap();
    let ctx = ObjectContext::load(&path("cube.obj"), &small()).unwrap();
    let run = |tws| evaluate_with_object(&input, &QualityOptions { tws, ..QualityOptions::default() }, Some(&ctx));
    let (ell, exact) = (run(Tws::Ows).unwrap(), run(Tws::OwsExact).unwrap());
    for (e, x) in ell.iter().zip(&exact) {
        assert!(e.worst_task.is_none() && x.worst_task.is_some_and(|t| t < ctx.ows.wrenches().len()), "{e:?} {x:?}");
        if e.force_closure {
            assert!(x.lower > e.upper, "{e:?} {x:?}");
        }
    }
}
