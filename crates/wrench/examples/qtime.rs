//! Scratch: median time of exact Q, sphere and off-centre ball, k = 4.
use grasp::{Contact, Friction, Grasp, Quality, TorqueReference, Wrench};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use wrench::gws::GraspWrenchSpace;
use wrench::{EdgeConvention, QualityConfig, ball_quality};

fn main() {
    let k: usize = std::env::args().nth(1).map_or(4, |s| s.parse().unwrap());
    let n: usize = std::env::args().nth(2).map_or(300, |s| s.parse().unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let r = TorqueReference::new([0.0; 3], 0.05).unwrap();
    let mu = Friction::new(0.5).unwrap();
    let cfg = QualityConfig::default();
    let center = Wrench::from_column_slice(&[0.1, -0.05, 0.2, 0.0, 0.1, -0.1]);
    for c in [Wrench::zeros(), center] {
        let mut times = Vec::new();
        let (mut sum, mut iters, mut got) = (0.0, 0, 0);
        let mut rng2 = rng.clone();
        while got < n {
            let contacts = (0..k)
                .map(|_| {
                    loop {
                        let v: [f64; 3] = std::array::from_fn(|_| rng2.random_range(-1.0..1.0));
                        let m = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                        if m > 0.1 && m <= 1.0 {
                            let d = v.map(|x| x / m);
                            break Contact::new(d.map(|x| x * 0.05), d).unwrap();
                        }
                    }
                })
                .collect();
            let g = Grasp::new(contacts).unwrap();
            let gws = GraspWrenchSpace::new(&g, mu, &r);
            let t = Instant::now();
            let rep = ball_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &c, &cfg).unwrap();
            let dt = t.elapsed().as_secs_f64() * 1e6;
            if let Quality::ForceClosure(b) = rep.quality {
                times.push(dt);
                sum += b.lower;
                iters += rep.iterations;
                got += 1;
            }
        }
        times.sort_by(f64::total_cmp);
        println!(
            "centre {:.2}: median {:.0} µs, p90 {:.0}, mean iterations {:.1}, sum lower {sum:.9}",
            c.norm(),
            times[n / 2],
            times[n * 9 / 10],
            iters as f64 / n as f64
        );
    }
    rng.random::<u64>();
}
