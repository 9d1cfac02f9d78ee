//! One contact's friction cone and cone wrench space: the contact wrench map
//! (eqs. 6.13–6.15), the exact support of the CWS (eq. 6.2) with the four cases of
//! fig. 6.8, and the m-edge linearised cones of fig. 6.4.
//!
//! A soft finger ([`grasp::Friction::soft`]) adds a moment about the normal of at most
//! `γ·f_n`. Its CWS is `{(f, (c − r) × f / λ + t·a) : f ∈ K, ‖f‖ ≤ 1, |t| ≤ (γ/λ) f·a}`
//! with `a = −n`, and its support in `u = (u_f, u_τ)` is still one projection: the
//! best `t` is `(γ/λ)(f·a)` signed as `s = u_τ·a`, so `u·w = (f_min + (γ/λ)|s| a)·f`,
//! the point-contact support of the direction `f_min` lifted along the axis.

use grasp::{Contact, Friction, TorqueReference, Wrench};
use nalgebra::{Unit, Vector3};

/// Which of the four cases of fig. 6.8 the force-domain projection `f_min` (eq. 6.16)
/// falls in.
///
/// The cone is `K = {f : ‖f_t‖ ≤ μ f·(−n)}` and the best unit force for a direction is
/// the normalised Euclidean projection of `f_min` onto `K`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProjectionCase {
    /// A: `f_min` is the null vector; the contact cannot contribute.
    Null,
    /// B: `f_min` lies in the polar cone of `K` (`μ‖f_t‖ ≤ −f·(−n)`), so `f·f_min ≤ 0` for
    /// every cone force; the contact cannot contribute.
    ///
    /// The chapter states this case as "the dot product with the normal is negative or
    /// zero". Read literally that would discard directions that a wide cone can still
    /// serve through its boundary; the polar-cone test is the exact one.
    Polar,
    /// C: neither inside `K` nor in its polar: the best force is on the cone boundary, in
    /// the plane of the cone axis and `f_min`.
    Boundary,
    /// D: `f_min` lies inside `K` and is itself the best direction.
    Inside,
}

/// The exact support of one cone wrench space in a direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeSupport {
    /// The case of fig. 6.8.
    pub case: ProjectionCase,
    /// The maximising force: a unit vector in the cone, or zero in cases A and B (in N,
    /// for a finger force bound of 1 N).
    pub force: Vector3<f64>,
    /// A soft finger's moment about the cone axis, over λ (N), at the maximum: the
    /// wrench's torque part is `(c − r) × f / λ + torsion · a`
    /// ([`ContactCone::support_wrench`]). 0 for a point contact.
    pub torsion: f64,
    /// The support value `max u·w` over the CWS, in N.
    pub value: f64,
}

/// A contact as seen by wrench computations: the lever `(c − r)/λ`, the cone axis `−n`,
/// μ and a soft finger's torsion ratio `γ/λ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactCone {
    lever: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    mu: f64,
    /// `γ/λ` (dimensionless): the largest moment about the axis, over λ, per newton of
    /// normal force; 0 for a point contact.
    torsion: f64,
    /// `cos α = 1/√(1 + μ²)` and `sin α = μ/√(1 + μ²)` of the half angle `α = atan μ`,
    /// from `hypot`, which does not overflow for any finite μ (`1 + μ²` does above
    /// about 1.3·10¹⁵⁴, and a support of 0 then "proved" a grasp not force closure).
    cos: f64,
    sin: f64,
}

impl ContactCone {
    /// The cone of `contact` with friction `friction`, torques about `reference`.
    pub fn new(contact: &Contact, friction: Friction, reference: &TorqueReference) -> Self {
        let mu = friction.mu();
        let s = mu.hypot(1.0);
        Self {
            lever: reference.lever(&contact.point()),
            axis: -contact.normal(),
            mu,
            torsion: friction.torsion() / reference.length(),
            cos: 1.0 / s,
            sin: mu / s,
        }
    }

    /// A soft finger's torsion ratio `γ/λ` (dimensionless; 0 for a point contact).
    pub fn torsion(&self) -> f64 {
        self.torsion
    }

    /// The dimensionless lever arm `(c − r)/λ`.
    pub fn lever(&self) -> Vector3<f64> {
        self.lever
    }

    /// The inward cone axis `−n`, along which the finger pushes.
    pub fn axis(&self) -> Unit<Vector3<f64>> {
        self.axis
    }

    /// The friction coefficient μ.
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// The contact wrench map: the wrench `(f, (c − r) × f / λ)` of a force `f` (eq. 6.13).
    pub fn wrench(&self, force: &Vector3<f64>) -> Wrench {
        let t = self.lever.cross(force);
        Wrench::new(force.x, force.y, force.z, t.x, t.y, t.z)
    }

    /// Projects a wrench direction into this contact's force manifold, eq. (6.16): the
    /// components of `u` along the basis wrenches `e_k = (f_ek, (c − r) × f_ek / λ)` of
    /// eqs. (6.14)–(6.15), so that `u·wrench(f) = f_min·f` for every force `f`.
    pub fn project(&self, u: &Wrench) -> Vector3<f64> {
        let uf = Vector3::new(u[0], u[1], u[2]);
        let ut = Vector3::new(u[3], u[4], u[5]);
        uf + ut.cross(&self.lever)
    }

    /// Is `force` inside the friction cone, to within `tolerance` N (eq. 6.1)?
    pub fn contains_force(&self, force: &Vector3<f64>, tolerance: f64) -> bool {
        let normal_part = force.dot(&self.axis);
        let tangential = (force - normal_part * self.axis.into_inner()).norm();
        tangential <= self.mu * normal_part + tolerance
    }

    /// The exact support of this contact's CWS (eq. 6.2, `‖f‖ ≤ 1`) in direction `u`:
    /// the four cases of fig. 6.8. For a soft finger, the direction `f_min` is first
    /// lifted by `(γ/λ)|u_τ·a|` along the axis (see the module documentation), and the
    /// moment signed as `u_τ·a`.
    pub fn support(&self, u: &Wrench) -> ConeSupport {
        let g = self.project(u);
        if self.torsion == 0.0 {
            return self.support_force(&g);
        }
        let spin = u[3] * self.axis[0] + u[4] * self.axis[1] + u[5] * self.axis[2];
        let a = self.axis.into_inner();
        let mut s = self.support_force(&(g + a * (self.torsion * spin.abs())));
        s.torsion = self.torsion * s.force.dot(&a) * if spin < 0.0 { -1.0 } else { 1.0 };
        s
    }

    /// The wrench of a support point: [`Self::wrench`] of its force, with a soft
    /// finger's moment `torsion · a` added to the torque part.
    pub fn support_wrench(&self, s: &ConeSupport) -> Wrench {
        self.soft_wrench(&s.force, s.torsion)
    }

    /// The wrench of a force `f` with a moment `t·a` about the axis, over λ (N).
    fn soft_wrench(&self, force: &Vector3<f64>, t: f64) -> Wrench {
        let mut w = self.wrench(force);
        for k in 0..3 {
            w[3 + k] += t * self.axis[k];
        }
        w
    }

    /// Points of this contact's CWS, one per force of a ring (e.g. [`Self::edges`]): the
    /// wrench of each, and for a soft finger with its largest moment, `+(γ/λ)(f·a)` and
    /// `−(γ/λ)(f·a)` in turn round the ring (the starting set of the exact algorithm).
    pub fn ring_wrenches(&self, forces: &[Vector3<f64>]) -> Vec<Wrench> {
        let a = self.axis.into_inner();
        forces
            .iter()
            .enumerate()
            .map(|(j, f)| {
                let t = self.torsion * f.dot(&a);
                self.soft_wrench(f, if j % 2 == 0 { t } else { -t })
            })
            .collect()
    }

    /// Points of this contact's CWS for linearisations: the wrench of
    /// each force, and for a soft finger the two with the largest moment either way,
    /// `±(γ/λ)(f·a)` (the soft cone's own edges when the forces are the cone's).
    pub fn edge_wrenches(&self, forces: &[Vector3<f64>]) -> Vec<Wrench> {
        if self.torsion == 0.0 {
            return forces.iter().map(|f| self.wrench(f)).collect();
        }
        let a = self.axis.into_inner();
        forces
            .iter()
            .flat_map(|f| {
                let t = self.torsion * f.dot(&a);
                [self.soft_wrench(f, t), self.soft_wrench(f, -t)]
            })
            .collect()
    }

    /// The support in the force domain: maximises `g·f` over `f ∈ K, ‖f‖ ≤ 1` (a point
    /// contact's; `torsion` is 0).
    pub fn support_force(&self, g: &Vector3<f64>) -> ConeSupport {
        let a = self.axis.into_inner();
        let gn = g.dot(&a);
        let gt = g - gn * a;
        let t = gt.norm();
        let norm = g.norm();
        if norm == 0.0 {
            return ConeSupport { case: ProjectionCase::Null, force: Vector3::zeros(), torsion: 0.0, value: 0.0 };
        }
        if t <= self.mu * gn {
            return ConeSupport { case: ProjectionCase::Inside, force: g / norm, torsion: 0.0, value: norm };
        }
        if self.mu * t <= -gn {
            return ConeSupport { case: ProjectionCase::Polar, force: Vector3::zeros(), torsion: 0.0, value: 0.0 };
        }
        // The boundary ray in the plane of the axis and g: d = (a + μ t̂) / √(1 + μ²).
        let d = a * self.cos + (gt / t) * self.sin;
        let value = gn * self.cos + t * self.sin;
        ConeSupport { case: ProjectionCase::Boundary, force: d, torsion: 0.0, value }
    }

    /// The `m` edge forces of the linearised cone (fig. 6.4), the first along the first
    /// tangent of [`tangent_basis`].
    pub fn edges(&self, m: usize, convention: EdgeConvention) -> Vec<Vector3<f64>> {
        let (along, across) = match convention {
            EdgeConvention::UnitNorm => (self.cos, self.sin),
            EdgeConvention::UnitNormal => (1.0, self.mu),
        };
        self.ring(m, along, across)
    }

    /// `m` unit forces on the cone of half angle `min(α, max_angle)` (rad), placed as
    /// [`Self::edges`] places the edges: the unit-norm edges when `α ≤ max_angle`.
    pub fn edges_within(&self, m: usize, max_angle: f64) -> Vec<Vector3<f64>> {
        if self.sin <= max_angle.sin() {
            self.ring(m, self.cos, self.sin)
        } else {
            self.ring(m, max_angle.cos(), max_angle.sin())
        }
    }

    fn ring(&self, m: usize, along: f64, across: f64) -> Vec<Vector3<f64>> {
        let (t1, t2) = tangent_basis(&self.axis);
        let a = self.axis.into_inner();
        (0..m)
            .map(|j| {
                let th = std::f64::consts::TAU * j as f64 / m as f64;
                a * along + (t1 * th.cos() + t2 * th.sin()) * across
            })
            .collect()
    }
}

/// How linearised cone edges are scaled (fig. 6.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EdgeConvention {
    /// Unit-norm edges, as in the chapter: every edge is a force of 1 N, so the
    /// linearised cone lies inside the exact one and its quality is a lower bound.
    #[default]
    UnitNorm,
    /// Unit normal component, `‖f‖ = √(1 + μ²)`, as GraspIt! and Dex-Net use; the edges
    /// stick out of the unit ball, so the quality can exceed the exact one.
    UnitNormal,
}

/// A right-handed orthonormal tangent pair `(t1, t2)` with `t1 × t2 = a`, built from the
/// coordinate axis least aligned with `a`.
pub fn tangent_basis(a: &Unit<Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let k = a.iamin();
    let mut e = Vector3::zeros();
    e[k] = 1.0;
    let t1 = (e - a.into_inner() * a[k]).normalize();
    let t2 = a.cross(&t1);
    (t1, t2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn cone(mu: f64) -> ContactCone {
        let c = Contact::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap();
        ContactCone::new(&c, Friction::new(mu).unwrap(), &TorqueReference::default())
    }

    /// One row of fig. 6.8: the force-domain direction `g`, the expected case, force and
    /// value.
    fn check(mu: f64, g: [f64; 3], case: ProjectionCase, force: [f64; 3], value: f64) {
        let s = cone(mu).support_force(&Vector3::from(g));
        assert_eq!(s.case, case, "{g:?}");
        assert!((s.force - Vector3::from(force)).norm() < 1e-12, "{g:?}: {:?}", s.force);
        assert!((s.value - value).abs() < 1e-12, "{g:?}: {}", s.value);
    }

    #[test]
    fn four_cases_of_fig_6_8() {
        // The cone axis is −z (outward normal +z); μ = 1 gives a 45° cone.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        check(1.0, [0.0, 0.0, 0.0], ProjectionCase::Null, [0.0; 3], 0.0);
        check(1.0, [0.0, 0.0, 2.0], ProjectionCase::Polar, [0.0; 3], 0.0);
        check(1.0, [2.0, 0.0, 0.0], ProjectionCase::Boundary, [h, 0.0, -h], 2.0 * h);
        check(
            1.0,
            [0.0, 0.3, -1.0],
            ProjectionCase::Inside,
            [0.0, 0.3 / 1.09f64.sqrt(), -1.0 / 1.09f64.sqrt()],
            1.09f64.sqrt(),
        );
    }

    #[test]
    fn wide_cone_serves_backward_directions() {
        // g points slightly away from the axis (g·(−n) < 0) but a μ = 2 cone still has a
        // positive component along it: case C, not B.
        let s = cone(2.0).support_force(&Vector3::new(1.0, 0.0, 0.2));
        assert_eq!(s.case, ProjectionCase::Boundary);
        assert!(s.value > 0.5);
    }

    #[test]
    fn projection_satisfies_the_wrench_identity() {
        // u·wrench(f) = project(u)·f for any f (eq. 6.12–6.16).
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let c = Contact::new([0.03, -0.02, 0.05], [0.2, 0.1, 1.0]).unwrap();
        let r = TorqueReference::new([0.01, 0.0, -0.01], 0.05).unwrap();
        let k = ContactCone::new(&c, Friction::new(0.5).unwrap(), &r);
        for _ in 0..100 {
            let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let f = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
            assert!((u.dot(&k.wrench(&f)) - k.project(&u).dot(&f)).abs() < 1e-12);
        }
    }

    /// For any finite μ, however large, the cone is a half-space cut by the unit ball
    /// to within `1/μ`: the support is `‖g‖` in front of the contact plane and `‖g_t‖`
    /// behind it, never 0 because `1 + μ²` overflowed. The limit is computed here from
    /// the half-ball directly.
    #[test]
    fn huge_friction_supports_as_the_half_ball() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for &mu in &[1e8, 1e100, 1e160, 1e300, f64::MAX] {
            let k = cone(mu);
            let a = k.axis.into_inner();
            for _ in 0..200 {
                let g = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let gn = g.dot(&a);
                let half_ball = if gn >= 0.0 { g.norm() } else { (g - gn * a).norm() };
                let s = k.support_force(&g);
                let slack = (2.0 / mu + 1e-15) * g.norm();
                assert!((s.value - half_ball).abs() <= slack, "μ {mu:e}, g {g:?}: {} against {half_ball}", s.value);
                assert!(s.force.iter().all(|x| x.is_finite()), "μ {mu:e}: {:?}", s.force);
                assert!(s.force.norm() <= 1.0 + 1e-12 && (g.dot(&s.force) - s.value).abs() <= 1e-12);
            }
            // The linearised cone's unit-norm edges stay unit forces in the cone.
            for e in k.edges(8, EdgeConvention::UnitNorm) {
                assert!((e.norm() - 1.0).abs() < 1e-12 && k.contains_force(&e, 1e-12), "μ {mu:e}: {e:?}");
            }
        }
    }

    /// Brute force: the largest `g·f` over thousands of unit forces in the cone (plus the
    /// zero force) must match the support value from below and come close to it.
    #[test]
    fn support_matches_brute_force_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for &mu in &[0.1, 0.25, 0.5, 1.0, 1.5, 2.5] {
            let k = cone(mu);
            let alpha = k.mu.atan();
            let (t1, t2) = tangent_basis(&k.axis);
            // A dense grid of unit forces over the cone: polar angle up to α, full azimuth.
            let mut samples = vec![Vector3::zeros()];
            for i in 0..=60 {
                let th = alpha * i as f64 / 60.0;
                for j in 0..120 {
                    let ph = std::f64::consts::TAU * j as f64 / 120.0;
                    samples.push(k.axis.into_inner() * th.cos() + (t1 * ph.cos() + t2 * ph.sin()) * th.sin());
                }
            }
            for _ in 0..300 {
                let g = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let s = k.support_force(&g);
                let best = samples.iter().map(|f| g.dot(f)).fold(f64::NEG_INFINITY, f64::max);
                assert!(best <= s.value + 1e-12, "mu {mu}: sampled {best} above support {}", s.value);
                // Grid spacing α/60 and 3° in azimuth bound the gap.
                assert!(s.value - best <= 2e-3 * g.norm(), "mu {mu}: support {} far above {best}", s.value);
                assert!(k.contains_force(&s.force, 1e-12));
                assert!(s.force.norm() <= 1.0 + 1e-12);
                assert!((g.dot(&s.force) - s.value).abs() < 1e-12);
            }
        }
    }

    /// A soft finger's support (the lifted projection) against brute force over its
    /// CWS: a grid of unit forces in the cone, each with moments about the axis from
    /// `−(γ/λ) f_n` to `+(γ/λ) f_n`, and the zero wrench, for directions with every part.
    #[test]
    fn soft_support_matches_brute_force_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let contact = Contact::new([0.03, -0.01, 0.04], [0.3, -0.2, 1.0]).unwrap();
        let reference = TorqueReference::new([0.005, 0.0, -0.01], 0.05).unwrap();
        for &mu in &[0.3, 1.0] {
            for &gamma in &[0.0025, 0.025, 0.1] {
                let k = ContactCone::new(&contact, Friction::soft(mu, gamma).unwrap(), &reference);
                let ratio = gamma / 0.05;
                assert!((k.torsion() - ratio).abs() < 1e-15);
                let a = k.axis.into_inner();
                let (t1, t2) = tangent_basis(&k.axis);
                let alpha = mu.atan();
                let mut samples = vec![Wrench::zeros()];
                for i in 0..=40 {
                    let th = alpha * i as f64 / 40.0;
                    for j in 0..90 {
                        let ph = std::f64::consts::TAU * j as f64 / 90.0;
                        let f = a * th.cos() + (t1 * ph.cos() + t2 * ph.sin()) * th.sin();
                        for m in -4..=4 {
                            let mut w = k.wrench(&f);
                            let t = ratio * f.dot(&a) * m as f64 / 4.0;
                            for c in 0..3 {
                                w[3 + c] += t * a[c];
                            }
                            samples.push(w);
                        }
                    }
                }
                for _ in 0..200 {
                    let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
                    let s = k.support(&u);
                    let best = samples.iter().map(|w| u.dot(w)).fold(f64::NEG_INFINITY, f64::max);
                    assert!(best <= s.value + 1e-12, "μ {mu} γ {gamma}: sampled {best} above support {}", s.value);
                    let lifted = (k.project(&u) + a * ratio * (u[3] * a[0] + u[4] * a[1] + u[5] * a[2]).abs()).norm();
                    assert!(s.value - best <= 3e-3 * lifted, "μ {mu} γ {gamma}: support {} far above {best}", s.value);
                    // The support point is in the CWS and attains the value.
                    assert!(k.contains_force(&s.force, 1e-12) && s.force.norm() <= 1.0 + 1e-12);
                    assert!(s.torsion.abs() <= ratio * s.force.dot(&a) + 1e-15, "{s:?}");
                    assert!((u.dot(&k.support_wrench(&s)) - s.value).abs() < 1e-12);
                }
            }
        }
    }

    /// With no torsion, a soft finger is the point contact, and its edge wrenches are the
    /// point contact's; with torsion every edge comes with the largest moment either way.
    #[test]
    fn soft_edges_carry_the_largest_moments() {
        let c = Contact::new([0.0, 0.0, 0.02], [0.0, 0.0, 1.0]).unwrap();
        let r = TorqueReference::new([0.0; 3], 0.05).unwrap();
        let point = ContactCone::new(&c, Friction::new(0.5).unwrap(), &r);
        assert_eq!(ContactCone::new(&c, Friction::soft(0.5, 0.0).unwrap(), &r), point);
        let soft = ContactCone::new(&c, Friction::soft(0.5, 0.01).unwrap(), &r);
        let forces = point.edges(6, EdgeConvention::UnitNorm);
        let (p, s) = (point.edge_wrenches(&forces), soft.edge_wrenches(&forces));
        assert_eq!((p.len(), s.len()), (6, 12));
        // The starting ring: one moment per edge, alternating; a point contact's own edges.
        let ring = soft.ring_wrenches(&forces);
        assert_eq!(point.ring_wrenches(&forces), p);
        for (j, w) in ring.iter().enumerate() {
            assert_eq!(*w, s[2 * j + j % 2], "{j}");
        }
        for (j, f) in forces.iter().enumerate() {
            // The axis is −z: a moment ±0.2 f_n about it.
            let t = 0.2 * f.dot(&soft.axis);
            assert!((s[2 * j] - p[j] - Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, -t)).norm() < 1e-15);
            assert!((s[2 * j + 1] - p[j] - Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, t)).norm() < 1e-15);
        }
    }

    /// The cone test the support tests rely on must also say no: forces just outside the
    /// cone, tangential or pulling forces, and a force past the tolerance are outside.
    #[test]
    fn contains_force_rejects_forces_outside_the_cone() {
        for &mu in &[0.1, 0.5, 2.5] {
            let k = cone(mu);
            let a = k.axis.into_inner();
            let (t1, _) = tangent_basis(&k.axis);
            let alpha = mu.atan();
            let at = |angle: f64| a * angle.cos() + t1 * angle.sin();
            assert!(k.contains_force(&a, 0.0) && k.contains_force(&at(alpha - 1e-3), 0.0), "μ {mu}");
            assert!(k.contains_force(&Vector3::zeros(), 0.0), "μ {mu}: the zero force");
            for outside in [at(alpha + 1e-3), t1, -a, -at(0.5 * alpha), at(alpha + 1.0)] {
                assert!(!k.contains_force(&outside, 0.0), "μ {mu}: {outside:?} is outside");
            }
            // 1 mN past the cone: outside at 0.1 mN, inside at 10 mN.
            let past = a + t1 * (mu + 1e-3);
            assert!(!k.contains_force(&past, 1e-4) && k.contains_force(&past, 1e-2), "μ {mu}");
        }
    }

    #[test]
    fn edges_lie_on_the_cone() {
        for conv in [EdgeConvention::UnitNorm, EdgeConvention::UnitNormal] {
            let k = cone(0.7);
            let edges = k.edges(8, conv);
            assert_eq!(edges.len(), 8);
            for f in &edges {
                let n = f.dot(&k.axis);
                let t = (f - n * k.axis.into_inner()).norm();
                assert!((t - 0.7 * n).abs() < 1e-12);
                let expected = if conv == EdgeConvention::UnitNorm { 1.0 } else { 1.49f64.sqrt() };
                assert!((f.norm() - expected).abs() < 1e-12);
            }
        }
    }
}
