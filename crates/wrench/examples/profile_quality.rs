//! Prints iteration and facet counts of the exact algorithm on random sphere grasps.
use grasp::{Contact, Friction, Grasp, QualityEvaluator, TorqueReference};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wrench::{Method, SphereEvaluator};

fn main() {
    let k: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(4);
    let mu = Friction::new(0.5).unwrap();
    let r = TorqueReference::new([0.0; 3], 0.05).unwrap();
    let exact = SphereEvaluator::new(mu, r, Method::Exact).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut rows = Vec::new();
    let t0 = std::time::Instant::now();
    for _ in 0..200 {
        let contacts = (0..k)
            .map(|_| loop {
                let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if n > 0.1 && n <= 1.0 {
                    let d = v.map(|x| x / n);
                    break Contact::new(d.map(|x| x * 0.05), d).unwrap();
                }
            })
            .collect();
        let g = Grasp::new(contacts).unwrap();
        let t = std::time::Instant::now();
        let rep = exact.quality(&g);
        rows.push((rep.quality.is_force_closure(), rep.iterations, rep.n_facets, rep.n_vertices, t.elapsed().as_secs_f64() * 1e6));
    }
    let fc: Vec<_> = rows.iter().filter(|r| r.0).collect();
    let mean = |f: &dyn Fn(&&(bool, usize, usize, usize, f64)) -> f64, v: &[&(bool, usize, usize, usize, f64)]| v.iter().map(f).sum::<f64>() / v.len() as f64;
    println!("fc {} of {}, total {:?}", fc.len(), rows.len(), t0.elapsed());
    println!("fc: iterations {:.1} facets {:.1} vertices {:.1} micros {:.1}", mean(&|r| r.1 as f64, &fc), mean(&|r| r.2 as f64, &fc), mean(&|r| r.3 as f64, &fc), mean(&|r| r.4, &fc));
    let nfc: Vec<_> = rows.iter().filter(|r| !r.0).collect();
    if !nfc.is_empty() {
        println!("not fc: iterations {:.1} facets {:.1} micros {:.1}", mean(&|r| r.1 as f64, &nfc), mean(&|r| r.2 as f64, &nfc), mean(&|r| r.4, &nfc));
    }
}
