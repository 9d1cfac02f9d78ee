//! Quality of random grasps on a sphere of radius 0.05 m, μ = 0.5, λ = 0.05 m:
//! `cargo bench -p wrench --bench quality`.
//!
//! Each benchmark cycles through 64 fixed force-closure grasps, so a sample's time is
//! the time for one grasp.

use criterion::{Criterion, criterion_group, criterion_main};
use grasp::{Contact, Friction, Grasp, QualityEvaluator, TorqueReference};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use wrench::{EdgeConvention, Method, SphereEvaluator};

const RADIUS: f64 = 0.05;

fn random_grasp(rng: &mut ChaCha8Rng, k: usize) -> Grasp {
    let contacts = (0..k)
        .map(|_| {
            loop {
                let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if n > 0.1 && n <= 1.0 {
                    let d = v.map(|x| x / n);
                    break Contact::new(d.map(|x| x * RADIUS), d).unwrap();
                }
            }
        })
        .collect();
    Grasp::new(contacts).unwrap()
}

fn bench(c: &mut Criterion) {
    let mu = Friction::new(0.5).unwrap();
    let r = TorqueReference::new([0.0; 3], RADIUS).unwrap();
    let exact = SphereEvaluator::new(mu, r, Method::Exact).unwrap();
    let conv = EdgeConvention::UnitNorm;
    let linf = SphereEvaluator::new(mu, r, Method::Linf { edges: 8, convention: conv }).unwrap();
    let l1 = SphereEvaluator::new(mu, r, Method::L1 { edges: 8, convention: conv }).unwrap();
    for k in [3, 4, 5] {
        let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
        let mut grasps = Vec::new();
        while grasps.len() < 64 {
            let g = random_grasp(&mut rng, k);
            if exact.quality(&g).quality.is_force_closure() {
                grasps.push(g);
            }
        }
        for (name, eval) in [("exact", &exact), ("linf_m8", &linf), ("l1_m8", &l1)] {
            let mut i = 0;
            c.bench_function(&format!("{name}_k{k}"), |b| {
                b.iter(|| {
                    i = (i + 1) % grasps.len();
                    black_box(eval.quality(black_box(&grasps[i])))
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
