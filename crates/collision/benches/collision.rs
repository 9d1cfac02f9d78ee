//! Collision checks per second for the DLR Hand II against a 16k-triangle object, with
//! the hand configured near the surface: `cargo bench -p collision --bench collision`.
//!
//! The object is a cylinder of radius 30 mm and height 100 mm with rounded rims, revolved
//! from a 64-point profile in 128 segments (16,128 triangles). The configurations are
//! IK solutions for four-finger precision grasps around it (all fingertips on the
//! surface), half of them as solved and half with every finger flexed on by 0.2 rad,
//! into the object. A sample's time is the time for one check.

use collision::Checker;
use criterion::{Criterion, criterion_group, criterion_main};
use grasp::{CollisionChecker, Contact, Grasp, HandConfiguration, HandConfigurator};
use hand_kinematics::{Hand, IkConfig, IkSolver};
use nalgebra::Vector3;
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
    let mut i = 0;
    c.bench_function("check/dlr_hand_ii/16k_triangles", |b| {
        b.iter(|| {
            let (g, conf) = &cases[i % cases.len()];
            i += 1;
            black_box(checker.check(g, conf).is_ok())
        })
    });
    let mut i = 0;
    c.bench_function("report/dlr_hand_ii/16k_triangles", |b| {
        b.iter(|| {
            let (g, conf) = &cases[i % cases.len()];
            i += 1;
            black_box(checker.report(g, conf).unwrap().len())
        })
    });
    c.bench_function("build/object_collider/16k_triangles", |b| {
        b.iter(|| black_box(collision::ObjectCollider::new(&mesh).unwrap().is_closed()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
