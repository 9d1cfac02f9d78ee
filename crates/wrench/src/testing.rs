//! Random grasps over extreme ranges, for robustness tests (feature `testing`; this
//! crate's own tests use it too): coordinates from 10⁻³⁰⁰ to 10³⁰⁰ m, zero components,
//! normals that cannot be normalised.

use grasp::Contact;
use rand::{Rng, RngExt};

/// Zero one time in eight; otherwise uniform in (−1, 1) times `10^e`, `e` uniform in
/// `[−spread, spread]`.
pub fn wide(rng: &mut impl Rng, spread: i32) -> f64 {
    match rng.random_range(0..8) {
        0 => 0.0,
        _ => rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-spread..=spread)),
    }
}

/// `k` contacts whose point coordinates are `wide(spread) · scale` (clamped to ±10³⁰⁰ m)
/// and whose normals' components are `wide(normal_spread)`; the typed error of the first
/// normal that cannot be normalised (all zero, or overflowing).
pub fn wild_contacts(
    rng: &mut impl Rng,
    k: usize,
    scale: f64,
    spread: i32,
    normal_spread: i32,
) -> Result<Vec<Contact>, grasp::Error> {
    (0..k)
        .map(|_| {
            let point: [f64; 3] = std::array::from_fn(|_| (wide(rng, spread) * scale).clamp(-1e300, 1e300));
            let normal: [f64; 3] = std::array::from_fn(|_| wide(rng, normal_spread));
            Contact::new(point, normal)
        })
        .collect()
}
