//! Hull construction in 6-D: `cargo bench -p hull`.

use criterion::{Criterion, criterion_group, criterion_main};
use hull::{ConvexHull, HullConfig};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn points(n: usize) -> Vec<[f64; 6]> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..n).map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0))).collect()
}

fn bench(c: &mut Criterion) {
    for n in [32, 4096] {
        let p = points(n);
        c.bench_function(&format!("hull6d_random_{n}"), |b| {
            b.iter(|| ConvexHull::<6>::new(black_box(&p), HullConfig::default()).unwrap().n_facets())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
