//! Collision checks per second for the DLR Hand II against a 16k-triangle object, with
//! the hand configured near the surface: `cargo bench -p collision --bench collision`.
//!
//! The object is a cylinder of radius 30 mm and height 100 mm with rounded rims, revolved
//! from a 64-point profile in 128 segments (16,128 triangles). The configurations are
//! IK solutions for four-finger precision grasps around it (all fingertips on the
//! surface), half of them as solved and half with every finger flexed on by 0.2 rad,
//! into the object. A sample's time is the time for one check.
//!
//! `check/mesh_finger/...` poses a one-link hand whose collision geometry is a mesh (a
//! finger-like capsule of 9 mm radius and 58 mm length revolved in 24 segments, scaled
//! to 9 × 7.2 × 5.4 mm; a hull of hundreds of vertices, as a real hand's link meshes)
//! lying on the same cylinder, at 32 poses that sink it 0–4 mm into the surface with its
//! contact under it: the case of a fingertip link at its contact, where the queries
//! over the link's hull (parry's, and the bracketed depths') are the cost. `is_clear_on` is the same verdict without a depth,
//! as the hand-driven contact generator asks for it while placing fingers.

use collision::Checker;
use criterion::{Criterion, criterion_group, criterion_main};
use grasp::{CollisionChecker, Contact, Grasp, HandConfiguration, HandConfigurator};
use hand_kinematics::{Constraints, FingerSpec, Hand, HandModel, IkConfig, IkSolver, Sidecar, Tip};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;

const RADIUS: f64 = 0.03;
const HEIGHT: f64 = 0.1;

/// A cylinder with rims rounded at 5 mm.
fn object() -> object::Mesh {
    let rim = 0.005;
    let mut profile = vec![(0.0, 0.0)];
    let arc = |c: (f64, f64), a0: f64, a1: f64, n: usize| -> Vec<(f64, f64)> {
        (0..=n)
            .map(|i| a0 + (a1 - a0) * i as f64 / n as f64)
            .map(|a| (c.0 + rim * a.cos(), c.1 + rim * a.sin()))
            .collect()
    };
    profile.extend(arc((RADIUS - rim, rim), -PI / 2.0, 0.0, 30));
    profile.extend(arc((RADIUS - rim, HEIGHT - rim), 0.0, PI / 2.0, 30));
    profile.push((0.0, HEIGHT));
    object::primitives::revolve(&profile, 128)
}

fn grasps() -> Vec<(Grasp, HandConfiguration)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let hand = Hand::load(root.join("hands/dlr_hand_ii")).unwrap();
    let ik = IkSolver::new(hand, IkConfig::default());
    let on = |angle: f64, z: f64| {
        let n = Vector3::new(angle.cos(), angle.sin(), 0.0);
        Contact::new((n * RADIUS + Vector3::z() * z).into(), n.into()).unwrap()
    };
    let mut out = Vec::new();
    for i in 0..16 {
        let turn = i as f64 * 0.4;
        let z = 0.035 + 0.002 * i as f64;
        let spacing = 0.02 + 0.001 * (i % 5) as f64;
        let grasp = Grasp::new(vec![
            on(PI + turn, z + spacing),
            on(turn + 0.1, z + 2.0 * spacing),
            on(turn, z + spacing),
            on(turn - 0.1, z),
        ])
        .unwrap();
        if let Ok(c) = ik.configure(&grasp) {
            out.push((grasp, c));
        }
    }
    out
}

/// The one-link mesh hand and its poses against the cylinder (see the module docs).
fn mesh_finger() -> (Hand, Vec<(Grasp, HandConfiguration)>, std::path::PathBuf) {
    let (r, h) = (0.009, 0.02);
    let mut profile = Vec::new();
    for i in 0..=8 {
        let a = PI / 2.0 * i as f64 / 8.0;
        profile.push((r * a.sin(), -h - r * a.cos()));
    }
    for i in 0..=8 {
        let a = PI / 2.0 * i as f64 / 8.0;
        profile.push((r * a.cos(), h + r * a.sin()));
    }
    let path = std::env::temp_dir().join(format!("collision-bench-finger-{}.obj", std::process::id()));
    std::fs::write(&path, object::primitives::revolve(&profile, 24).to_obj_string("bench finger")).unwrap();
    let urdf = format!(
        r#"<robot name="finger"><link name="finger"><collision><geometry><mesh filename="{}" scale="1 0.8 0.6"/></geometry></collision></link></robot>"#,
        path.display()
    );
    let model = HandModel::from_urdf_str(&urdf, Path::new(".")).unwrap();
    let sidecar = Sidecar {
        name: "finger".into(),
        urdf: "finger.urdf".into(),
        fingers: vec![FingerSpec {
            name: "finger".into(),
            tip_link: "finger".into(),
            tip: Tip::Pad { point: [0.0; 3], normal: [0.0, -1.0, 0.0], radius: 0.005 },
            thumb: false,
            max_force: 1.0,
        }],
        constraints: Constraints { min_contact_distance: 0.0, max_contact_distance: 1.0 },
        torsion: 0.0,
    };
    let hand = Hand::new(model, sidecar, ".".into()).unwrap();
    // The link's axis (z) along the cylinder's or across it, its flatter side (y, 7.2 mm
    // half-width) facing the surface, sunk by `sink`.
    let poses = (0..32)
        .map(|i| {
            let angle = i as f64 * 0.7;
            let n = Vector3::new(angle.cos(), angle.sin(), 0.0);
            let sink = 0.004 * (i % 8) as f64 / 7.0;
            let z = 0.03 + 0.001 * i as f64;
            let axis = if i % 2 == 0 { Vector3::z() } else { Vector3::z().cross(&n) };
            let frame = nalgebra::Matrix3::from_columns(&[n.cross(&axis), n, axis]);
            let rotation = UnitQuaternion::from_matrix(&frame);
            let centre = n * (RADIUS + 0.0072 - sink) + Vector3::z() * z;
            let contact = Contact::new((n * RADIUS + Vector3::z() * z).into(), n.into()).unwrap();
            let configuration = HandConfiguration {
                object_from_palm: Isometry3::from_parts(Translation3::from(centre), rotation),
                joints: vec![],
                assignment: vec![0],
                position_residual: 0.0,
                normal_residual: 0.0,
            };
            (Grasp::new(vec![contact]).unwrap(), configuration)
        })
        .collect();
    (hand, poses, path)
}

/// Benches `f` over `cases` in turn, one case per iteration.
fn cycle<T>(
    c: &mut Criterion,
    name: &str,
    cases: &[(Grasp, HandConfiguration)],
    f: impl Fn(&Grasp, &HandConfiguration) -> T,
) {
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            let (g, conf) = &cases[i % cases.len()];
            i += 1;
            black_box(f(g, conf))
        })
    });
}

fn bench(c: &mut Criterion) {
    let mesh = object();
    assert_eq!(mesh.triangles().len(), 2 * 128 * 61 + 2 * 128);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let hand = Hand::load(root.join("hands/dlr_hand_ii")).unwrap();
    let checker = Checker::from_mesh(hand, &mesh).unwrap();
    let solved = grasps();
    assert!(solved.len() >= 8, "only {} grasps configured", solved.len());
    let mut cases = Vec::new();
    for (g, conf) in &solved {
        cases.push((g.clone(), conf.clone()));
        let mut pushed = conf.clone();
        for (k, name) in checker.hand().model.joints().iter().enumerate() {
            if name.name.ends_with("_flexion")
                && let Some(dof) = checker.hand().model.joints()[k].dof
            {
                pushed.joints[dof] += 0.2;
            }
        }
        cases.push((g.clone(), pushed));
    }
    let clear = cases.iter().filter(|(g, conf)| checker.check(g, conf).is_ok()).count();
    eprintln!("{} triangles, {} configurations near the surface, {clear} clear", mesh.triangles().len(), cases.len());
    cycle(c, "check/dlr_hand_ii/16k_triangles", &cases, |g, conf| checker.check(g, conf).is_ok());
    cycle(c, "report/dlr_hand_ii/16k_triangles", &cases, |g, conf| checker.report(g, conf).unwrap().len());
    let (finger, poses, path) = mesh_finger();
    let fingers = Checker::from_mesh(finger, &mesh).unwrap();
    std::fs::remove_file(&path).ok();
    let clear = poses.iter().filter(|(g, conf)| fingers.check(g, conf).is_ok()).count();
    eprintln!("mesh finger: {} poses, {clear} clear", poses.len());
    cycle(c, "check/mesh_finger/16k_triangles", &poses, |g, conf| fingers.check(g, conf).is_ok());
    cycle(c, "is_clear_on/mesh_finger/16k_triangles", &poses, |g, conf| fingers.is_clear_on(g, conf, &[true]).unwrap());
    cycle(c, "report/mesh_finger/16k_triangles", &poses, |g, conf| fingers.report(g, conf).unwrap().len());
    c.bench_function("build/object_collider/16k_triangles", |b| {
        b.iter(|| black_box(collision::ObjectCollider::new(&mesh).unwrap().is_closed()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
