//! The force-closure ratio of the bundled glass against a variant with its bowl closed
//! at the rim (no inside surface), for the comparison with the chapter in
//! `docs/stats/README.md`: `cargo run --release -p stats --example glass_variants`.
//!
//! 2×10⁵ uniform k-contact grasps per variant and k, μ = 0.5, exact friction cones.

use grasp::{Contact, Friction, Grasp, Quality, QualityEvaluator, TorqueReference};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use wrench::{Goal, QualityConfig};

const SAMPLES: usize = 200_000;

fn main() {
    // The glass's outer profile, closed across the rim.
    let mut outer = object::primitives::GLASS_PROFILE[..10].to_vec();
    outer.push((0.0, outer[9].1));
    let variants = [
        ("glass (bundled: a 2 mm wall, inside surface included)", object::primitives::glass().mesh),
        ("glass with the bowl closed at the rim", object::primitives::revolve(&outer, 128)),
    ];
    for (name, mesh) in variants {
        let sampler = object::SurfaceSampler::new(&mesh).expect("a mesh with area");
        let com = mesh.mass_properties().center_of_mass;
        let reference = TorqueReference::new(com.into(), 0.1).expect("finite");
        let evaluator =
            wrench::SphereEvaluator::new(Friction::new(0.5).expect("μ > 0"), reference, wrench::Method::Exact)
                .expect("an exact evaluator")
                .with_config(QualityConfig { goal: Goal::ForceClosure, ..Default::default() });
        for k in [3, 4, 5] {
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
            let closed = (0..SAMPLES)
                .filter(|_| {
                    let contacts = (0..k)
                        .map(|_| {
                            let s = sampler.sample(&mesh, &mut rng);
                            Contact::new(s.point.coords.into(), s.normal.into_inner().into()).expect("unit normal")
                        })
                        .collect();
                    let grasp = Grasp::new(contacts).expect("k ≥ 2");
                    matches!(evaluator.quality(&grasp).quality, Quality::ForceClosure(_))
                })
                .count();
            println!("{name}, k = {k}: {:.2} % force closure", 100.0 * closed as f64 / SAMPLES as f64);
        }
    }
}
