//! Fingertip inverse kinematics (chapter §6.6.1, step 4): the palm pose and the joint
//! vector that put each fingertip on its contact with the pad facing into the surface.
//!
//! Levenberg–Marquardt on the palm twist and the joints, with the joints clamped to
//! their limits after every step; each restart draws a random joint vector and fits the
//! palm pose to the contacts by a least-squares rigid fit of the fingertips (Kabsch).
//! See `docs/ik.md`.

use crate::{Finger, Hand};
use grasp::{Contact, Grasp, HandConfiguration, HandConfigurator, Rejection};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A restart whose worst fingertip is still this far off (m) after a third of its
/// iterations is abandoned.
pub const ABANDON_RESIDUAL: f64 = 0.01;

/// How far inside its tolerance (rad) the IK pulls a tip's direction: the normal
/// residual starts at the tolerance less this (5°), or less half the tolerance if that
/// is smaller.
pub const NORMAL_MARGIN: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The first restarts of a solve (this many) give up sooner, by [`HASTE`]: most
/// converge fast from a good start, and the patient restarts after them catch the rest.
pub const HASTY_RESTARTS: usize = 16;

/// For the hasty restarts: (iteration, residual in m) — a restart whose worst fingertip
/// is still farther off than the residual at that iteration is abandoned.
pub const HASTE: [(usize, f64); 2] = [(12, 0.004), (40, 0.0005)];

/// In [`IkSolver::slide`], how much a tip's offset along its contact's tangent plane
/// counts against its offset from the plane (dimensionless): a centimetre along it weighs
/// as a millimetre off it, or as 11° of pad angle at the default `normal_weight`. The
/// least-squares optimum trades the two, so a smaller weight turns more pads within the
/// tolerance but slides them farther, off the tangent plane's reach on a curved surface.
/// Of 100 Barrett-like poses with every contact normal 18° off its pad (test
/// `sliding_turns_one_joint_fingers_onto_their_contact_planes`), 21 slid within the
/// tolerance at 0.1 and 96 at 0.01; in the planner (Barrett-like hand, 10 seeds,
/// `docs/benchmarks.md`) 0.1 found grasps sooner on the curved objects.
pub const SLIDE_WEIGHT: f64 = 0.1;

/// Half-width of the joint perturbation of [`IkSolver::configure_near`]'s restarts, in
/// rad (or m for prismatic joints).
pub const NEAR_SPREAD: f64 = 0.15;

/// Settings of the IK solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkConfig {
    /// Levenberg–Marquardt iterations per restart.
    pub max_iterations: usize,
    /// Random restarts per finger assignment.
    pub restarts: usize,
    /// Finger assignments tried, best rigid fit first.
    pub max_assignments: usize,
    /// Accept a solution whose fingertips are all within this of their contacts, in m.
    pub position_tolerance: f64,
    /// Accept a solution whose pads all face the surface within this angle, in rad.
    pub normal_tolerance: f64,
    /// Weight of a pad-normal error against a position error, in m per rad.
    pub normal_weight: f64,
    /// Seed of the restarts; the same seed gives the same answer.
    pub seed: u64,
}

impl Default for IkConfig {
    fn default() -> Self {
        Self {
            max_iterations: 150,
            restarts: 64,
            max_assignments: 6,
            position_tolerance: 1e-4,
            normal_tolerance: 15f64.to_radians(),
            normal_weight: 0.005,
            seed: 1,
        }
    }
}

/// A fingertip IK solver for one hand.
#[derive(Debug, Clone)]
pub struct IkSolver {
    hand: Hand,
    config: IkConfig,
    span: f64,
    library: Library,
}

/// Random configurations (seeded) with their fingertips in the root frame, to start IK
/// from ones whose fingertips already have the contacts' shape.
#[derive(Debug, Clone, Default)]
struct Library {
    q: Vec<Vec<f64>>,
    fingers: usize,
    /// For each pair of fingers `(f, g)` at `f * fingers + g`, over the entries: the
    /// distance of their tip points (m) and the cosine between their tip directions (0
    /// when one has none).
    distances: Vec<Vec<f64>>,
    cosines: Vec<Vec<f64>>,
}

/// Random configurations in an [`IkSolver`]'s library of starting points.
pub const LIBRARY_SIZE: usize = 2048;

/// Restarts per finger assignment that start from the library entries whose fingertips
/// best match the contacts' pairwise distances and normal angles; the later restarts
/// draw random joint vectors.
pub const LIBRARY_STARTS: usize = 4;

/// The length (m) that weighs a difference of direction cosines against a difference of
/// fingertip distances when matching library entries to contacts.
const LIBRARY_DIRECTION_LENGTH: f64 = 0.02;

impl Library {
    fn new(hand: &Hand, rng: &mut ChaCha8Rng) -> Self {
        let fingers = hand.fingers.len();
        let mut library = Self {
            fingers,
            distances: vec![Vec::new(); fingers * fingers],
            cosines: vec![Vec::new(); fingers * fingers],
            ..Self::default()
        };
        for _ in 0..LIBRARY_SIZE {
            let q = random_q(hand, rng);
            let Ok(poses) = hand.model.forward(&q) else { continue };
            let tips: Vec<(Vector3<f64>, Option<Vector3<f64>>)> = hand
                .fingers
                .iter()
                .map(|f| (f.tip_in_root(&poses).coords, f.direction().map(|d| poses[f.link].rotation * d)))
                .collect();
            for (f, (pf, df)) in tips.iter().enumerate() {
                for (g, (pg, dg)) in tips.iter().enumerate() {
                    let cos = match (df, dg) {
                        (Some(a), Some(b)) => a.dot(b),
                        _ => 0.0,
                    };
                    library.distances[f * fingers + g].push((pf - pg).norm());
                    library.cosines[f * fingers + g].push(cos);
                }
            }
            library.q.push(q);
        }
        library
    }

    /// The `count` entries that best match the targets for `assignment`, best first,
    /// with their mismatch (m²).
    fn best(&self, targets: &[Target], assignment: &[usize], count: usize) -> Vec<(f64, usize)> {
        let l2 = LIBRARY_DIRECTION_LENGTH * LIBRARY_DIRECTION_LENGTH;
        // The targets' pairs: (index into an entry's table, distance, cosine weight, cosine).
        let mut wanted = Vec::new();
        for i in 0..targets.len() {
            for j in i + 1..targets.len() {
                let distance = (targets[i].point - targets[j].point).norm();
                let (weight, cos) = match (targets[i].inward, targets[j].inward) {
                    (Some(a), Some(b)) => (l2, a.dot(&b)),
                    _ => (0.0, 0.0),
                };
                wanted.push((assignment[i] * self.fingers + assignment[j], distance, weight, cos));
            }
        }
        let mut scores = vec![0.0; self.q.len()];
        for &(k, d, w, c) in &wanted {
            for ((score, x), y) in scores.iter_mut().zip(&self.distances[k]).zip(&self.cosines[k]) {
                *score += (x - d) * (x - d) + w * (y - c) * (y - c);
            }
        }
        // The best `count`, sorted; a later entry with an equal score ranks after.
        let mut best: Vec<(f64, usize)> = Vec::with_capacity(count + 1);
        for (e, &score) in scores.iter().enumerate() {
            if best.len() < count || best.last().is_some_and(|&(worst, _)| score < worst) {
                let at = best.partition_point(|&(s, _)| s <= score);
                best.insert(at, (score, e));
                best.truncate(count);
            }
        }
        best
    }
}

/// Where a finger must go: the tip point's target, the inward normal for a tip with a
/// direction (a pad or a rounded tip), and the largest angle allowed from it (rad).
struct Target {
    point: Vector3<f64>,
    /// The contact's outward unit normal: the normal of the tangent plane a sliding tip
    /// must reach ([`IkSolver::slide`]).
    normal: Vector3<f64>,
    inward: Option<Vector3<f64>>,
    tolerance: f64,
}

fn target(finger: &Finger, c: &Contact, pad_tolerance: f64) -> Target {
    let n = c.normal().into_inner();
    // A spherical or rounded tip touches the surface from outside: its centre is r along n.
    let point = c.point().coords + n * finger.tip_offset();
    let inward = finger.direction().map(|_| -n);
    Target { point, normal: n, inward, tolerance: finger.cone(pad_tolerance) }
}

/// `(JᵀJ, Jᵀr)` from column dot products, the symmetric half computed once.
fn normal_equations(jac: &DMatrix<f64>, r: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let n = jac.ncols();
    let mut jtj = DMatrix::zeros(n, n);
    let mut g = DVector::zeros(n);
    for a in 0..n {
        let ca = jac.column(a);
        g[a] = ca.dot(r);
        for b in a..n {
            let x = ca.dot(&jac.column(b));
            jtj[(a, b)] = x;
            jtj[(b, a)] = x;
        }
    }
    (jtj, g)
}

/// Solves `a x = b` for a symmetric positive definite `a` by an in-place Cholesky
/// factorisation (`a = L Lᵀ`, the lower triangle overwritten); `None` when a pivot is
/// not positive (then `a` is not positive definite to rounding).
fn cholesky_solve(mut a: DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut x = a[(i, j)];
            for k in 0..j {
                x -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = x / d;
        }
    }
    // L y = b, then Lᵀ x = y.
    let mut x = b.clone();
    for i in 0..n {
        let mut v = x[i];
        for k in 0..i {
            v -= a[(i, k)] * x[k];
        }
        x[i] = v / a[(i, i)];
    }
    for i in (0..n).rev() {
        let mut v = x[i];
        for k in i + 1..n {
            v -= a[(k, i)] * x[k];
        }
        x[i] = v / a[(i, i)];
    }
    Some(x)
}

/// Where [`IkSolver::solve`] starts the palm.
#[derive(Debug, Clone, Copy)]
enum Start {
    /// The rigid fit of the tips to the contacts, nearest this rotation where it is free.
    Fit(Option<UnitQuaternion<f64>>),
    /// This pose, for the sliding problem.
    Slide(Isometry3<f64>),
}

/// The residual vector and its Jacobian at a palm pose and joint vector, with the worst
/// fingertip miss (m) and (the worst tip angle, the worst angle beyond its tolerance)
/// (rad).
type Linearised = (DVector<f64>, DMatrix<f64>, f64, (f64, f64));

fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The rigid transform that best maps `from` onto `to` (Kabsch, least squares).
///
/// Points on a line (two pads facing each other, with a point along each pad's normal)
/// leave the turn about that line free, and the SVD picks one at random. With `near`,
/// such a fit (its second singular value below [`KABSCH_FREE`] times the first) takes the
/// rotation nearest `near` among the best ones: the term `KABSCH_PULL · σ₁ · tr(R R₀ᵀ)`
/// (σ₁ the fit's largest singular value) added to the objective decides the free turn
/// and moves the determined part by about that fraction of a radian. A determined fit is
/// left as it is.
fn kabsch(from: &[Vector3<f64>], to: &[Vector3<f64>], near: Option<&UnitQuaternion<f64>>) -> Isometry3<f64> {
    let n = from.len() as f64;
    let cf = from.iter().sum::<Vector3<f64>>() / n;
    let ct = to.iter().sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (a, b) in from.iter().zip(to) {
        h += (a - cf) * (b - ct).transpose();
    }
    if let Some(r0) = near {
        let s = h.singular_values();
        let (first, second) = (s.max(), s.sum() - s.max() - s.min());
        if second <= KABSCH_FREE * first {
            // tr(R H) is what the SVD maximises (R = V Uᵀ for H = U Σ Vᵀ), and
            // tr(R R₀ᵀ) = tr(R (R₀ᵀ)).
            h += r0.to_rotation_matrix().matrix().transpose() * (KABSCH_PULL * first.max(f64::MIN_POSITIVE));
        }
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u.expect("computed"), svd.v_t.expect("computed"));
    let mut d = Matrix3::identity();
    if (vt.transpose() * u.transpose()).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = vt.transpose() * d * u.transpose();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Isometry3::from_parts(Translation3::from(ct - rot * cf), rot)
}

/// The weight, relative to the fit's own size, with which [`kabsch`] prefers a rotation
/// near the caller's where the fit leaves a turn free (dimensionless).
const KABSCH_PULL: f64 = 1e-3;

/// The ratio of the fit's second singular value to its first below which [`kabsch`]
/// takes the points for a line, whose turn about it is free (dimensionless).
const KABSCH_FREE: f64 = 1e-6;

/// Random configurations behind [`IkSolver::span`].
pub const SPAN_SAMPLES: usize = 256;

impl IkSolver {
    /// A solver for `hand`. Estimates the hand's span (the largest fingertip distance over
    /// random configurations) once, for rejection messages.
    pub fn new(hand: Hand, config: IkConfig) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let span = hand.span(&mut rng, SPAN_SAMPLES);
        let library = Library::new(&hand, &mut rng);
        Self { hand, config, span, library }
    }

    fn targets(&self, contacts: &[Contact], assignment: &[usize]) -> Vec<Target> {
        let fingers = assignment.iter().map(|&f| &self.hand.fingers[f]);
        fingers.zip(contacts).map(|(f, c)| target(f, c, self.config.normal_tolerance)).collect()
    }

    /// The starting joint vectors of the first restarts for an assignment, best first,
    /// with the best mismatch.
    fn library_starts(&self, contacts: &[Contact], assignment: &[usize]) -> (f64, Vec<Vec<f64>>) {
        let best = self.library.best(&self.targets(contacts, assignment), assignment, LIBRARY_STARTS);
        let score = best.first().map_or(f64::INFINITY, |b| b.0);
        (score, best.into_iter().map(|(_, e)| self.library.q[e].clone()).collect())
    }

    /// The solver's settings.
    pub fn config(&self) -> &IkConfig {
        &self.config
    }

    /// The hand.
    pub fn hand(&self) -> &Hand {
        &self.hand
    }

    /// The largest fingertip distance seen over random configurations, in m.
    pub fn span(&self) -> f64 {
        self.span
    }

    /// Solves for contacts with a fixed assignment (`assignment[i]` is the finger of
    /// contact `i`), starting from `q0` and the rigid fit; returns the configuration and
    /// whether it meets the tolerances.
    fn solve_from(
        &self,
        contacts: &[Contact],
        assignment: &[usize],
        q0: Vec<f64>,
        patient: bool,
    ) -> Option<(HandConfiguration, bool)> {
        self.solve(contacts, assignment, q0, patient, Start::Fit(None))
    }

    /// [`Self::solve_from`] from the rigid fit of the tips to the contacts (nearest a
    /// palm rotation where the fit leaves it free, `Start::Fit(Some(_))`), or with
    /// `Start::Slide` (a palm pose to start from) the sliding problem of [`Self::slide`]: a
    /// tip need only reach its contact's tangent plane, its offset along the plane
    /// weighing [`SLIDE_WEIGHT`].
    fn solve(
        &self,
        contacts: &[Contact],
        assignment: &[usize],
        q0: Vec<f64>,
        patient: bool,
        start: Start,
    ) -> Option<(HandConfiguration, bool)> {
        let (slide, near) = match start {
            Start::Fit(near) => (None, near),
            Start::Slide(palm) => (Some(palm), None),
        };
        let fingers: Vec<&Finger> = assignment.iter().map(|&f| &self.hand.fingers[f]).collect();
        let targets = self.targets(contacts, assignment);
        let model = &self.hand.model;
        let limits = model.limits();
        let mut q = q0;
        // Initial palm pose: fit tips (and a point along each pad normal) to the targets.
        let poses = model.forward(&q).ok()?;
        let (mut from, mut to) = (Vec::new(), Vec::new());
        for (f, t) in fingers.iter().zip(&targets) {
            let p = f.tip_in_root(&poses).coords;
            from.push(p);
            to.push(t.point);
            if let (Some(n), Some(inward)) = (f.direction(), t.inward) {
                let nh = poses[f.link].rotation * n;
                from.push(p - nh * 0.02);
                to.push(t.point - inward * 0.02);
            }
        }
        let mut palm = slide.unwrap_or_else(|| kabsch(&from, &to, near.as_ref()));
        let w = self.config.normal_weight;
        let n = q.len();
        let rows: usize = targets.iter().map(|t| if t.inward.is_some() { 6 } else { 3 }).sum();
        let residual = |palm: &Isometry3<f64>, q: &[f64]| -> Option<Linearised> {
            let poses = model.forward(q).ok()?;
            let mut r = DVector::zeros(rows);
            let mut jac = DMatrix::zeros(rows, 6 + n);
            // The worst position miss, the worst angle, and the worst angle beyond its
            // tip's tolerance.
            let (mut worst_p, mut worst_n, mut excess) = (0.0f64, 0.0f64, f64::NEG_INFINITY);
            let mut row = 0;
            for (f, t) in fingers.iter().zip(&targets) {
                let pl = f.tip_point();
                let ph = poses[f.link] * Point3::from(pl);
                let pw = palm * ph;
                let e = pw.coords - t.point;
                let jq = model.jacobian_at(&poses, f.link, &pl);
                let rot = palm.rotation.to_rotation_matrix();
                let arm = pw.coords - palm.translation.vector;
                let jl = rot.matrix() * jq.rows(0, 3);
                if slide.is_some() {
                    // The offset from the tangent plane must vanish; the offset along it
                    // only weighs SLIDE_WEIGHT, so that a tip slides no farther than
                    // turning its pad needs.
                    let nn = t.normal * t.normal.transpose();
                    let a = nn + (Matrix3::identity() - nn) * SLIDE_WEIGHT;
                    worst_p = worst_p.max(t.normal.dot(&e).abs());
                    let ae = a * e;
                    for k in 0..3 {
                        r[row + k] = ae[k];
                    }
                    jac.view_mut((row, 0), (3, 3)).copy_from(&a);
                    jac.view_mut((row, 3), (3, 3)).copy_from(&(a * -skew(&arm)));
                    jac.view_mut((row, 6), (3, n)).copy_from(&(a * &jl));
                    row += 3;
                } else {
                    worst_p = worst_p.max(e.norm());
                    for k in 0..3 {
                        r[row + k] = e[k];
                    }
                    jac.view_mut((row, 0), (3, 3)).copy_from(&Matrix3::identity());
                    jac.view_mut((row, 3), (3, 3)).copy_from(&(-skew(&arm)));
                    jac.view_mut((row, 6), (3, n)).copy_from(&jl);
                    row += 3;
                }
                if let (Some(nl), Some(inward)) = (f.direction(), t.inward) {
                    let nw = palm.rotation * (poses[f.link].rotation * nl);
                    let angle = nw.dot(&inward).clamp(-1.0, 1.0).acos();
                    worst_n = worst_n.max(angle);
                    excess = excess.max(angle - t.tolerance);
                    let cone = t.tolerance - NORMAL_MARGIN.min(0.5 * t.tolerance);
                    // The pad normal only has to lie in a cone about the inward normal:
                    // the residual is its distance to the nearest direction within the
                    // tolerance less a margin, so that a pad already inside leaves the
                    // positions free to converge exactly.
                    if angle > cone {
                        let axis = inward.cross(&nw);
                        let goal = match axis.try_normalize(1e-12) {
                            Some(axis) => inward * cone.cos() + axis.cross(&inward) * cone.sin(),
                            None => inward,
                        };
                        let e = (nw - goal) * w;
                        for k in 0..3 {
                            r[row + k] = e[k];
                        }
                        let s = -skew(&nw) * w;
                        jac.view_mut((row, 3), (3, 3)).copy_from(&s);
                        let ja = s * (rot.matrix() * jq.rows(3, 3));
                        jac.view_mut((row, 6), (3, n)).copy_from(&ja);
                    }
                    row += 3;
                }
            }
            Some((r, jac, worst_p, (worst_n, excess)))
        };
        let (mut r, mut jac, mut wp, mut wn) = residual(&palm, &q)?;
        let mut cost = r.norm_squared();
        let mut lambda = 1e-3;
        let mut normal: Option<(DMatrix<f64>, DVector<f64>)> = None;
        let ok = |wp: f64, (_, excess): (f64, f64)| wp <= self.config.position_tolerance && excess <= 0.0;
        for iteration in 0..self.config.max_iterations {
            if ok(wp, wn) && wp <= 0.1 * self.config.position_tolerance {
                break;
            }
            // A restart still a centimetre off after a third of its budget is in the wrong
            // basin: give it up for the next one.
            let hasty = !patient && HASTE.iter().any(|&(after, residual)| iteration == after && wp > residual);
            if hasty || (iteration == self.config.max_iterations / 3 && wp > ABANDON_RESIDUAL) {
                break;
            }
            // The normal equations change only when a step is accepted.
            if normal.is_none() {
                normal = Some(normal_equations(&jac, &r));
            }
            let (jtj, g) = normal.as_ref().expect("just set");
            let damped = || {
                let mut a = jtj.clone();
                for d in 0..a.nrows() {
                    a[(d, d)] += lambda * (jtj[(d, d)] + 1e-9);
                }
                a
            };
            // Damped JᵀJ is symmetric positive definite: Cholesky, LU if rounding says not.
            let step = match cholesky_solve(damped(), &-g) {
                Some(step) => step,
                None => match damped().lu().solve(&(-g)) {
                    Some(step) => step,
                    None => break,
                },
            };
            let v = Vector3::new(step[0], step[1], step[2]);
            let om = Vector3::new(step[3], step[4], step[5]);
            let trial_palm = Isometry3::from_parts(
                Translation3::from(palm.translation.vector + v),
                UnitQuaternion::from_scaled_axis(om) * palm.rotation,
            );
            let trial_q: Vec<f64> = (0..n).map(|k| (q[k] + step[6 + k]).clamp(limits[k].0, limits[k].1)).collect();
            let Some((r2, j2, wp2, wn2)) = residual(&trial_palm, &trial_q) else { break };
            let c2 = r2.norm_squared();
            if c2 < cost {
                (palm, q, r, jac, wp, wn, cost) = (trial_palm, trial_q, r2, j2, wp2, wn2, c2);
                normal = None;
                lambda = (lambda / 3.0).max(1e-9);
            } else {
                lambda *= 4.0;
                if lambda > 1e8 {
                    break;
                }
            }
        }
        let config = HandConfiguration {
            object_from_palm: palm,
            joints: q,
            assignment: assignment.to_vec(),
            position_residual: wp,
            normal_residual: wn.0,
        };
        Some((config, ok(wp, wn)))
    }

    /// From `hint` (its palm pose, joints and assignment), moves the hand so that every
    /// fingertip reaches the tangent plane of its contact, within the position tolerance,
    /// and faces the surface within the normal tolerance (less the margin the solver keeps,
    /// [`NORMAL_MARGIN`]): the contacts may slide along the surface, which a hand with few
    /// joints needs in order to turn its pads onto a surface (a Barrett-like finger has one
    /// joint). One Levenberg–Marquardt run, no restarts; `None` when it does not converge.
    /// The caller moves the contacts to where the tips now are, and on a curved surface
    /// repeats.
    pub fn slide(&self, contacts: &[Contact], hint: &HandConfiguration) -> Option<HandConfiguration> {
        let valid = hint.assignment.len() == contacts.len()
            && hint.assignment.iter().all(|&f| f < self.hand.fingers.len())
            && hint.joints.len() == self.hand.model.n_dofs();
        if !valid {
            return None;
        }
        match self.solve(contacts, &hint.assignment, hint.joints.clone(), true, Start::Slide(hint.object_from_palm))? {
            (c, true) => Some(c),
            _ => None,
        }
    }

    /// Solves for contacts with a fixed finger assignment, with the configured restarts.
    pub fn solve_assigned(&self, contacts: &[Contact], assignment: &[usize]) -> Result<HandConfiguration, Rejection> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.config.seed);
        let mut best: Option<HandConfiguration> = None;
        let (_, mut starts) = self.library_starts(contacts, assignment);
        starts.reverse();
        for restart in 0..self.config.restarts.max(1) {
            let q0 = starts.pop().unwrap_or_else(|| random_q(&self.hand, &mut rng));
            if let Some((c, ok)) = self.solve_from(contacts, assignment, q0, restart >= HASTY_RESTARTS) {
                if ok {
                    return Ok(c);
                }
                if best.as_ref().is_none_or(|b| c.position_residual < b.position_residual) {
                    best = Some(c);
                }
            }
        }
        Err(self.unreachable(contacts, best.map_or(f64::INFINITY, |b| b.position_residual)))
    }

    fn unreachable(&self, contacts: &[Contact], residual: f64) -> Rejection {
        let mut apart = 0.0f64;
        for a in contacts {
            for b in contacts {
                apart = apart.max((a.point() - b.point()).norm());
            }
        }
        let detail = if apart > self.span {
            format!("contacts {:.1} cm apart, hand span {:.1} cm", apart * 100.0, self.span * 100.0)
        } else {
            format!(
                "contacts {:.1} cm apart, within the hand span of {:.1} cm, but no pose found",
                apart * 100.0,
                self.span * 100.0
            )
        };
        Rejection::Unreachable { position_residual: residual, detail }
    }
}

fn random_q(hand: &Hand, rng: &mut ChaCha8Rng) -> Vec<f64> {
    hand.model.random_configuration(rng)
}

/// Every ordered choice of `k` distinct fingers out of `n`.
fn assignments(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    fn rec(n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for f in 0..n {
            if !cur.contains(&f) {
                cur.push(f);
                rec(n, k, cur, out);
                cur.pop();
            }
        }
    }
    rec(n, k, &mut cur, &mut out);
    out
}

impl HandConfigurator for IkSolver {
    /// Starts from the hint's joints and assignment; when that does not converge, restarts
    /// from the hint's joints perturbed by up to [`NEAR_SPREAD`], `restarts` times.
    fn configure_near(&self, grasp: &Grasp, hint: &HandConfiguration) -> Result<HandConfiguration, Rejection> {
        let contacts = grasp.contacts();
        let n_fingers = self.hand.fingers.len();
        let valid = hint.assignment.len() == contacts.len()
            && hint.assignment.iter().all(|&f| f < n_fingers)
            && hint.joints.len() == self.hand.model.n_dofs();
        if !valid {
            return self.configure(grasp);
        }
        let mut best = f64::INFINITY;
        // Where the rigid fit leaves the palm's turn free (a parallel jaw's two pads lie on
        // one line), keep the hint's: turned anywhere about that line, the palm may swing
        // into the object the hint kept it clear of.
        let near = Start::Fit(Some(hint.object_from_palm.rotation));
        if let Some((c, ok)) = self.solve(contacts, &hint.assignment, hint.joints.clone(), true, near) {
            if ok {
                return Ok(c);
            }
            best = c.position_residual;
        }
        // Restart near the hint, so that the solution keeps its posture (which the
        // caller may have checked for collisions), not from anywhere in the joint space.
        use rand::RngExt;
        let mut rng = ChaCha8Rng::seed_from_u64(self.config.seed);
        let limits = self.hand.model.limits();
        for _ in 0..self.config.restarts {
            let q0: Vec<f64> = hint
                .joints
                .iter()
                .zip(&limits)
                .map(|(&x, &(lo, hi))| (x + rng.random_range(-NEAR_SPREAD..NEAR_SPREAD)).clamp(lo, hi))
                .collect();
            if let Some((c, ok)) = self.solve(contacts, &hint.assignment, q0, true, near) {
                if ok {
                    return Ok(c);
                }
                best = best.min(c.position_residual);
            }
        }
        Err(self.unreachable(contacts, best))
    }

    /// Checks the gripper constraints, then tries finger assignments in the order of how
    /// well the fingertips of the zero configuration fit the contacts rigidly.
    fn configure(&self, grasp: &Grasp) -> Result<HandConfiguration, Rejection> {
        let contacts = grasp.contacts();
        let n_fingers = self.hand.fingers.len();
        if contacts.len() > n_fingers || contacts.len() < 2.min(n_fingers) {
            return Err(Rejection::FingerCount { contacts: contacts.len(), fingers: n_fingers });
        }
        let c = self.hand.constraints;
        for (i, a) in contacts.iter().enumerate() {
            for b in &contacts[i + 1..] {
                let d = (a.point() - b.point()).norm();
                if d < c.min_contact_distance || d > c.max_contact_distance {
                    return Err(Rejection::Constraint {
                        detail: format!(
                            "contacts {:.1} mm apart, allowed {:.1}–{:.1} mm",
                            d * 1e3,
                            c.min_contact_distance * 1e3,
                            c.max_contact_distance * 1e3
                        ),
                    });
                }
            }
        }
        // Rank assignments by how well the best library entry's fingertips match the
        // contacts' shape.
        let mut ranked: Vec<(f64, Vec<usize>, Vec<Vec<f64>>)> = assignments(n_fingers, contacts.len())
            .into_iter()
            .map(|a| {
                let (score, mut starts) = self.library_starts(contacts, &a);
                starts.reverse();
                (score, a, starts)
            })
            .collect();
        ranked.sort_by(|x, y| x.0.total_cmp(&y.0));
        ranked.truncate(self.config.max_assignments.max(1));
        // Restarts go round the assignments, so that a right assignment found on an early
        // restart is not kept waiting behind a wrong one's whole budget.
        let mut rngs: Vec<ChaCha8Rng> = (0..ranked.len())
            .map(|i| ChaCha8Rng::seed_from_u64(self.config.seed ^ (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)))
            .collect();
        let mut best = f64::INFINITY;
        for restart in 0..self.config.restarts.max(1) {
            for ((_, a, starts), rng) in ranked.iter_mut().zip(rngs.iter_mut()) {
                let q0 = starts.pop().unwrap_or_else(|| random_q(&self.hand, rng));
                if let Some((c, ok)) = self.solve_from(contacts, a, q0, restart >= HASTY_RESTARTS) {
                    if ok {
                        return Ok(c);
                    }
                    best = best.min(c.position_residual);
                }
            }
        }
        Err(self.unreachable(contacts, best))
    }
}

#[cfg(test)]
mod library_tests {
    use super::*;
    use nalgebra::Unit;

    proptest::proptest! {
        /// The hand-written Cholesky solve and normal equations against nalgebra's LU and
        /// matrix products, on random least-squares problems.
        #[test]
        fn normal_equations_and_cholesky_match_nalgebra(seed in 0u64..1000, rows in 6usize..30, cols in 1usize..20) {
            use rand::RngExt;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let jac = DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0));
            let r = DVector::from_fn(rows, |_, _| rng.random_range(-1.0..1.0));
            let (jtj, g) = normal_equations(&jac, &r);
            proptest::prop_assert!((&jtj - jac.tr_mul(&jac)).norm() <= 1e-12 * (1.0 + jtj.norm()));
            proptest::prop_assert!((&g - jac.tr_mul(&r)).norm() <= 1e-12 * (1.0 + g.norm()));
            let mut a = jtj.clone();
            for d in 0..cols {
                a[(d, d)] += 1e-3 * (jtj[(d, d)] + 1e-9);
            }
            let x = cholesky_solve(a.clone(), &g).expect("damped JᵀJ is positive definite");
            let y = a.clone().lu().solve(&g).expect("non-singular");
            proptest::prop_assert!((&x - &y).norm() <= 1e-8 * (1.0 + y.norm()), "{} vs {}", x, y);
        }
    }

    #[test]
    fn cholesky_refuses_an_indefinite_matrix() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(cholesky_solve(a, &DVector::from_row_slice(&[1.0, 1.0])).is_none());
        // Singular (a zero pivot) is refused too, not divided by.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        assert!(cholesky_solve(a, &DVector::from_row_slice(&[1.0, 1.0])).is_none());
    }

    fn hand(name: &str) -> Hand {
        Hand::load(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../hands").join(name)).unwrap()
    }

    fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
        use rand::RngExt;
        UnitQuaternion::from_scaled_axis(Vector3::from_fn(|_, _| rng.random_range(-2.0..2.0)))
    }

    /// The sum of squared distances from `fit · from` to `to`.
    fn misfit(fit: &Isometry3<f64>, from: &[Vector3<f64>], to: &[Vector3<f64>]) -> f64 {
        from.iter().zip(to).map(|(a, b)| (fit * Point3::from(*a) - Point3::from(*b)).norm_squared()).sum()
    }

    /// The rigid fit recovers a rigid motion exactly, with or without a preferred
    /// rotation; given a mirror image, it still returns a rotation, and no worse a fit than
    /// any of 20,000 random rotations; and on points along a line it takes, of the
    /// rotations that fit, the one nearest the preferred rotation.
    #[test]
    fn kabsch_fits_rigid_motions_and_never_reflects() {
        use rand::RngExt;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..20 {
            let from: Vec<Vector3<f64>> =
                (0..5).map(|_| Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1))).collect();
            let motion = Isometry3::from_parts(
                Translation3::from(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))),
                random_rotation(&mut rng),
            );
            let to: Vec<Vector3<f64>> = from.iter().map(|a| (motion * Point3::from(*a)).coords).collect();
            for near in [None, Some(random_rotation(&mut rng))] {
                let fit = kabsch(&from, &to, near.as_ref());
                assert!(misfit(&fit, &from, &to) < 1e-24, "{fit} against {motion}");
            }
            // The mirror image: no rotation maps it, and the fit must not reflect.
            let mirrored: Vec<Vector3<f64>> = to.iter().map(|b| Vector3::new(-b.x, b.y, b.z)).collect();
            let fit = kabsch(&from, &mirrored, None);
            assert!((fit.rotation.to_rotation_matrix().matrix().determinant() - 1.0).abs() < 1e-12);
            let n = from.len() as f64;
            let (cf, ct) = (from.iter().sum::<Vector3<f64>>() / n, mirrored.iter().sum::<Vector3<f64>>() / n);
            let sampled = (0..20_000)
                .map(|_| {
                    let r = random_rotation(&mut rng);
                    misfit(&Isometry3::from_parts(Translation3::from(ct - r * cf), r), &from, &mirrored)
                })
                .fold(f64::INFINITY, f64::min);
            let best = misfit(&fit, &from, &mirrored);
            assert!(best <= sampled * (1.0 + 1e-12), "{best} against {sampled}");
        }
        // Nearly on a line but determined (second singular value about 10⁻⁴ of the
        // first, above KABSCH_FREE): no pull, the exact fit.
        for _ in 0..20 {
            let d = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let side = d.cross(&Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))).normalize();
            let from: Vec<Vector3<f64>> = [(-0.05, 1.0), (0.0, -1.0), (0.02, 1.0), (0.06, -1.0)]
                .iter()
                .map(|&(t, e)| d * t + side * (5e-4 * e))
                .collect();
            let motion = Isometry3::from_parts(Translation3::new(0.2, -0.1, 0.3), random_rotation(&mut rng));
            let to: Vec<Vector3<f64>> = from.iter().map(|a| (motion * Point3::from(*a)).coords).collect();
            let fit = kabsch(&from, &to, Some(&random_rotation(&mut rng)));
            // The pull would leave about (KABSCH_PULL · 0.08 m)² ≈ 6·10⁻⁹ m².
            let off = misfit(&fit, &from, &to);
            assert!(off < 1e-18, "{off} m²: {fit} against {motion}");
        }
        // Points on a line: the turn about it is free. The fit keeps the line, and the
        // turn nearest the preferred rotation `r0`: with `R(θ)` the motion's rotation
        // turned by θ about the line's image `a`, tr(R(θ) r0ᵀ) = α + β cos θ + γ sin θ is
        // largest at θ = atan2(γ, β).
        for _ in 0..20 {
            let d = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let from: Vec<Vector3<f64>> = [-0.05, 0.0, 0.02, 0.06].iter().map(|&t| d * t).collect();
            let (rot, r0) = (random_rotation(&mut rng), random_rotation(&mut rng));
            let shift = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let to: Vec<Vector3<f64>> = from.iter().map(|a| rot * a + shift).collect();
            let fit = kabsch(&from, &to, Some(&r0));
            // The pull moves the determined part by about KABSCH_PULL rad.
            let c = from.iter().sum::<Vector3<f64>>() / 4.0;
            let spread = from.iter().map(|a| (a - c).norm_squared()).sum::<f64>().sqrt();
            let off = misfit(&fit, &from, &to).sqrt();
            assert!(off < 3.0 * KABSCH_PULL * spread, "{off} m off, spread {spread} m");
            let a = Unit::new_normalize(rot * d);
            let turned = |theta: f64| UnitQuaternion::from_axis_angle(&a, theta) * rot;
            let trace = |q: UnitQuaternion<f64>| {
                (q.to_rotation_matrix().matrix() * r0.to_rotation_matrix().matrix().transpose()).trace()
            };
            let (c0, c1, c2) =
                (trace(turned(0.0)), trace(turned(std::f64::consts::FRAC_PI_2)), trace(turned(std::f64::consts::PI)));
            // α + β = c0, α − β = c2, α + γ = c1.
            let (alpha, beta) = ((c0 + c2) / 2.0, (c0 - c2) / 2.0);
            let best = turned((c1 - alpha).atan2(beta));
            assert!(
                fit.rotation.angle_to(&best) < 5e-3,
                "{} rad from the nearest fitting turn",
                fit.rotation.angle_to(&best)
            );
        }
    }

    /// The library's ranking against a brute force: every entry's mismatch recomputed from
    /// its own forward kinematics, sorted, ties by index.
    #[test]
    fn the_library_ranks_every_entry_by_its_mismatch() {
        use rand::RngExt;
        for name in ["dlr_hand_ii", "barrett_bh8_like"] {
            let hand = hand(name);
            let solver = IkSolver::new(hand.clone(), IkConfig::default());
            let library = &solver.library;
            let mut rng = ChaCha8Rng::seed_from_u64(2);
            let k = hand.fingers.len();
            for (trial, assignment) in assignments(k, k).into_iter().step_by(5).take(4).enumerate() {
                let q = hand.model.random_configuration(&mut rng);
                let palm =
                    Isometry3::new(Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)), Vector3::new(0.3, 1.0, -2.0));
                let mut contacts = hand.pad_contacts(&q, &palm).unwrap();
                // Fewer contacts than fingers on odd trials.
                contacts.truncate(if trial % 2 == 1 { k - 1 } else { k });
                let assignment = &assignment[..contacts.len()];
                let targets = solver.targets(&contacts, assignment);
                let mut brute: Vec<(f64, usize)> = library
                    .q
                    .iter()
                    .enumerate()
                    .map(|(e, q)| {
                        let poses = hand.model.forward(q).unwrap();
                        let tip = |f: usize| hand.fingers[f].tip_in_root(&poses);
                        let dir =
                            |f: usize| hand.fingers[f].direction().map(|d| poses[hand.fingers[f].link].rotation * d);
                        let mut score = 0.0;
                        for i in 0..targets.len() {
                            for j in i + 1..targets.len() {
                                let (f, g) = (assignment[i], assignment[j]);
                                let want = (targets[i].point - targets[j].point).norm();
                                score += ((tip(f) - tip(g)).norm() - want).powi(2);
                                if let (Some(a), Some(b), Some(x), Some(y)) =
                                    (targets[i].inward, targets[j].inward, dir(f), dir(g))
                                {
                                    score += LIBRARY_DIRECTION_LENGTH.powi(2) * (x.dot(&y) - a.dot(&b)).powi(2);
                                }
                            }
                        }
                        (score, e)
                    })
                    .collect();
                brute.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                for count in [1, LIBRARY_STARTS, 50] {
                    let best = library.best(&targets, assignment, count);
                    assert_eq!(best.len(), count);
                    for (got, want) in best.iter().zip(&brute) {
                        assert_eq!(got.1, want.1, "{name}, {assignment:?}: {best:?}");
                        assert!((got.0 - want.0).abs() <= 1e-12 * (1.0 + want.0), "{got:?} against {want:?}");
                    }
                }
            }
            // Equal scores keep the library's order: every entry scores 0 for one target.
            let one = solver.targets(&hand.pad_contacts(&library.q[0], &Isometry3::identity()).unwrap()[..1], &[0]);
            assert_eq!(library.best(&one, &[0], 3), vec![(0.0, 0), (0.0, 1), (0.0, 2)]);
        }
    }

    /// Every ordered choice of `k` distinct fingers out of `n`, once each: `n!/(n−k)!`.
    #[test]
    fn assignments_are_the_ordered_choices_of_distinct_fingers() {
        for n in 1..=5usize {
            for k in 0..=n {
                let got = assignments(n, k);
                let mut brute: Vec<Vec<usize>> = vec![vec![]];
                for _ in 0..k {
                    brute =
                        brute.into_iter().flat_map(|c| (0..n).map(move |f| [c.clone(), vec![f]].concat())).collect();
                }
                brute.retain(|c| (0..c.len()).all(|i| !c[..i].contains(&c[i])));
                assert_eq!(got, brute, "n = {n}, k = {k}");
                assert_eq!(got.len(), (n - k + 1..=n).product::<usize>());
            }
        }
    }

    /// What every accepted configuration must satisfy, recomputed from the forward
    /// kinematics and the sidecar's tips: joints within limits, distinct fingers, each tip
    /// point within `reach` of its contact's target (the point `r` out along the normal for
    /// a sphere or rounded tip), or with `plane` only off its tangent plane by that much,
    /// and each tip's direction within its cone of the inward normal.
    fn check_by_fk(hand: &Hand, contacts: &[Contact], c: &HandConfiguration, reach: f64, plane: bool, pad: f64) {
        assert!(hand.model.within_limits(&c.joints, 1e-9).unwrap(), "{:?}", c.joints);
        assert_eq!(c.assignment.len(), contacts.len());
        assert!((0..c.assignment.len()).all(|i| !c.assignment[..i].contains(&c.assignment[i])), "{:?}", c.assignment);
        let poses = hand.model.forward(&c.joints).unwrap();
        for (contact, &f) in contacts.iter().zip(&c.assignment) {
            let finger = &hand.fingers[f];
            let tip = c.object_from_palm * (poses[finger.link] * Point3::from(finger.tip_point()));
            let n = contact.normal().into_inner();
            let off = tip - (contact.point() + n * finger.tip_offset());
            let miss = if plane { n.dot(&off).abs() } else { off.norm() };
            assert!(miss <= reach, "finger {f}: {miss} m off");
            if let Some(d) = finger.direction() {
                let facing = c.object_from_palm.rotation * (poses[finger.link].rotation * d);
                let angle = facing.dot(&-n).clamp(-1.0, 1.0).acos();
                assert!(angle <= finger.cone(pad) + 1e-12, "finger {f}: {angle} rad off the inward normal");
            }
        }
    }

    /// Every configuration the solver accepts meets its tolerances when checked from the
    /// forward kinematics, on contacts the hands can make (so that most are accepted), by
    /// `configure`, `configure_near`, `solve_assigned` and `slide`.
    #[test]
    fn every_accepted_configuration_meets_the_tolerances() {
        use rand::RngExt;
        for name in ["parallel_jaw", "barrett_bh8_like", "dlr_hand_ii"] {
            let hand = hand(name);
            let config = IkConfig::default();
            let solver = IkSolver::new(hand.clone(), config);
            let (reach, pad) = (config.position_tolerance, config.normal_tolerance);
            let mut rng = ChaCha8Rng::seed_from_u64(13);
            let mut accepted = 0;
            for _ in 0..20 {
                let q = hand.model.random_configuration(&mut rng);
                let palm = Isometry3::new(
                    Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)),
                    Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0)),
                );
                let contacts = hand.pad_contacts(&q, &palm).unwrap();
                let grasp = Grasp::new(contacts.clone()).unwrap();
                let all: Vec<usize> = (0..hand.fingers.len()).collect();
                let found = [solver.configure(&grasp), solver.solve_assigned(&contacts, &all)];
                for c in found.iter().flatten() {
                    check_by_fk(&hand, &contacts, c, reach, false, pad);
                    accepted += 1;
                    let near = solver.configure_near(&grasp, c).unwrap();
                    check_by_fk(&hand, &contacts, &near, reach, false, pad);
                    // Turned contact normals: the slide may move the tips along the planes.
                    let tilt = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.1, 0.0));
                    let tilted: Vec<Contact> = contacts
                        .iter()
                        .map(|k| {
                            Contact::new(k.point().coords.into(), (tilt * k.normal().into_inner()).into()).unwrap()
                        })
                        .collect();
                    if let Some(s) = solver.slide(&tilted, c) {
                        check_by_fk(&hand, &tilted, &s, reach, true, pad);
                    }
                }
            }
            assert!(accepted >= 30, "{name}: {accepted} of 40 accepted");
        }
    }

    /// A hint that does not fit the hand or the grasp is refused by `slide` and ignored by
    /// `configure_near`, never indexed; one contact, or more than the fingers, is a finger
    /// count rejection.
    #[test]
    fn hints_that_do_not_fit_are_not_used() {
        let hand = hand("dlr_hand_ii");
        let solver = IkSolver::new(hand.clone(), IkConfig::default());
        let q = vec![0.3; hand.model.n_dofs()];
        let contacts = hand.pad_contacts(&q, &Isometry3::identity()).unwrap();
        let grasp = Grasp::new(contacts.clone()).unwrap();
        let good = solver.configure(&grasp).unwrap();
        let bad_hints = [
            HandConfiguration { assignment: vec![0, 1, 2, 4], ..good.clone() },
            HandConfiguration { assignment: vec![0, 1, 2], ..good.clone() },
            HandConfiguration { joints: vec![0.3; hand.model.n_dofs() + 1], ..good.clone() },
        ];
        for hint in &bad_hints {
            assert!(solver.slide(&contacts, hint).is_none(), "{hint:?}");
            assert_eq!(solver.configure_near(&grasp, hint), solver.configure(&grasp), "{hint:?}");
        }
        for n in [1, 5] {
            let few = Grasp::new((0..n).map(|i| contacts[i % 4]).collect()).unwrap();
            assert_eq!(solver.configure(&few), Err(Rejection::FingerCount { contacts: n, fingers: 4 }));
        }
    }

    /// The gripper constraints bound the contacts' distances, their ends included: the
    /// DLR Hand II's 15 mm and 200 mm are allowed, 10 mm is not, and the rejection says so.
    #[test]
    fn the_gripper_constraints_include_their_ends() {
        let solver = IkSolver::new(hand("dlr_hand_ii"), IkConfig::default());
        let two = |d: f64| {
            Grasp::new(vec![
                Contact::new([0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]).unwrap(),
                Contact::new([d, 0.0, 0.0], [1.0, 0.0, 0.0]).unwrap(),
            ])
            .unwrap()
        };
        let e = solver.configure(&two(0.01)).unwrap_err();
        assert_eq!(e, Rejection::Constraint { detail: "contacts 10.0 mm apart, allowed 15.0–200.0 mm".into() });
        for d in [0.015, 0.2, 0.25] {
            let r = solver.configure(&two(d));
            assert_eq!(matches!(r, Err(Rejection::Constraint { .. })), d > 0.2, "{d}: {r:?}");
        }
    }

    /// An unreachable grasp's rejection reports the smallest residual of its restarts,
    /// replayed here one by one.
    #[test]
    fn a_rejection_reports_the_best_restart() {
        let hand = hand("dlr_hand_ii");
        let config = IkConfig { restarts: 24, ..IkConfig::default() };
        let solver = IkSolver::new(hand.clone(), config);
        // Four contacts on a sphere of 17 cm diameter, pads facing in: beyond the hand.
        let s = 0.085 / 3f64.sqrt();
        let dirs = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
        let contacts: Vec<Contact> = dirs.iter().map(|d| Contact::new(d.map(|x| x * s), *d).unwrap()).collect();
        let assignment = [0, 1, 2, 3];
        let Err(Rejection::Unreachable { position_residual, .. }) = solver.solve_assigned(&contacts, &assignment)
        else {
            panic!("reached")
        };
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let (_, mut starts) = solver.library_starts(&contacts, &assignment);
        starts.reverse();
        let residuals: Vec<f64> = (0..config.restarts)
            .filter_map(|restart| {
                let q0 = starts.pop().unwrap_or_else(|| random_q(&hand, &mut rng));
                solver
                    .solve_from(&contacts, &assignment, q0, restart >= HASTY_RESTARTS)
                    .map(|(c, _)| c.position_residual)
            })
            .collect();
        let best = residuals.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(position_residual, best, "{residuals:?}");
        assert!(residuals.iter().any(|&r| r > best), "every restart alike: {residuals:?}");
    }

    /// An unreachable grasp's rejection gives the best restart's residual and says whether
    /// the contacts are beyond the hand's span: for the jaw (80 mm at most), pads facing
    /// each other 90 mm apart leave each 5 mm short at best; 40 mm apart but facing the
    /// same way they are within the span, and still unreachable.
    #[test]
    fn an_unreachable_grasp_says_how_far_and_why() {
        let hand = hand("parallel_jaw");
        let solver = IkSolver::new(hand.clone(), IkConfig::default());
        let span = hand.span(&mut ChaCha8Rng::seed_from_u64(IkConfig::default().seed), SPAN_SAMPLES);
        assert_eq!(solver.span(), span);
        assert!(span > 0.079 && span <= 0.08, "{span}");
        let pair = |y: f64, n: [f64; 2]| {
            vec![
                Contact::new([0.0, y, 0.05], [0.0, n[0], 0.0]).unwrap(),
                Contact::new([0.0, -y, 0.05], [0.0, n[1], 0.0]).unwrap(),
            ]
        };
        match solver.solve_assigned(&pair(0.045, [1.0, -1.0]), &[0, 1]) {
            Err(Rejection::Unreachable { position_residual, detail }) => {
                assert!((position_residual - 0.005).abs() < 1e-4, "{position_residual}");
                assert_eq!(detail, format!("contacts 9.0 cm apart, hand span {:.1} cm", span * 100.0));
            }
            other => panic!("{other:?}"),
        }
        match solver.solve_assigned(&pair(0.02, [1.0, 1.0]), &[0, 1]) {
            Err(Rejection::Unreachable { detail, .. }) => {
                assert_eq!(
                    detail,
                    format!("contacts 4.0 cm apart, within the hand span of {:.1} cm, but no pose found", span * 100.0)
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_library_finds_the_entry_whose_fingertips_made_the_contacts() {
        let hand = hand("dlr_hand_ii");
        let solver = IkSolver::new(hand.clone(), IkConfig::default());
        let assignment: Vec<usize> = (0..hand.fingers.len()).collect();
        for entry in [0, 17, 1000] {
            // The entry's own contacts, moved and turned: the shape is rigid-invariant.
            let palm = Isometry3::new(Vector3::new(0.3, -0.1, 0.2), Vector3::new(1.0, 2.0, -0.5));
            let contacts = hand.pad_contacts(&solver.library.q[entry], &palm).unwrap();
            let targets = solver.targets(&contacts, &assignment);
            let best = solver.library.best(&targets, &assignment, LIBRARY_STARTS);
            assert_eq!(best[0].1, entry, "{best:?}");
            assert!(best[0].0 < 1e-20 && best[1].0 > best[0].0, "{best:?}");
            // And the solve from it converges at once.
            let c = solver.solve_assigned(&contacts, &assignment).unwrap();
            assert!(c.position_residual <= 1e-4);
        }
    }
}
