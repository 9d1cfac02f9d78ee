//! Shared vocabulary for grasp analysis: contacts, grasps, friction, wrenches and
//! the stage traits of the generate-and-test planner (chapter §6.2 and §6.6.1).
//!
//! Every value is validated when it is built, so that code further down never sees
//! a NaN, a zero-length normal or a non-positive friction coefficient.
//!
//! ```
//! use grasp::{Contact, Friction, Grasp, TorqueReference};
//! let top = Contact::new([0.0, 0.0, 0.05], [0.0, 0.0, 1.0])?;
//! let bottom = Contact::new([0.0, 0.0, -0.05], [0.0, 0.0, -1.0])?;
//! let grasp = Grasp::new(vec![top, bottom])?;
//! assert_eq!(grasp.len(), 2);
//! assert!(Friction::new(0.0).is_err());
//! let r = TorqueReference::new([0.0; 3], 0.05)?;
//! assert_eq!(r.length(), 0.05);
//! # Ok::<(), grasp::Error>(())
//! ```

mod quality;

pub use quality::{Bounds, Quality, QualityEvaluator, QualityReport, Witness};

use nalgebra::{Point3, Unit, Vector3, Vector6};

/// A wrench `(f, τ)`: force in N first, then torque, as in eq. (6.2).
///
/// Where a torque length λ is in use, the torque part is `τ / λ` and so also in N.
pub type Wrench = Vector6<f64>;

/// Shortest normal vector accepted before normalisation (dimensionless).
///
/// A normal read from a file is normalised; one shorter than this has no direction.
pub const MIN_NORMAL_NORM: f64 = 1e-9;

/// The most worker threads a parallel entry point (`grasp quality`, `grasp plan`,
/// `cargo xtask stats`) takes: more than any machine has cores only costs memory and
/// start-up (with 100,000 the study had not finished its quick run on one object after
/// two minutes, and a two-second plan took seven).
pub const MAX_THREADS: usize = 1024;

/// The errors of the core types.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite was NaN or infinite.
    #[error("{what} is not finite: {value}")]
    NonFinite { what: &'static str, value: f64 },
    /// The friction coefficient must be positive.
    #[error("friction coefficient must be positive and finite, got {mu}")]
    Friction { mu: f64 },
    /// The torsional friction length of a soft finger must be finite and not negative.
    #[error("torsional friction must be finite and at least 0 m, got {torsion} m")]
    Torsion { torsion: f64 },
    /// A normal too short to have a direction.
    #[error("normal {normal:?} has length {norm:e}, below {min:e}")]
    ZeroNormal { normal: [f64; 3], norm: f64, min: f64 },
    /// The torque length λ must be positive.
    #[error("torque length must be positive and finite, got {length} m")]
    TorqueLength { length: f64 },
    /// A grasp needs at least one contact.
    #[error("a grasp needs at least one contact")]
    EmptyGrasp,
}

fn finite3(what: &'static str, v: [f64; 3]) -> Result<(), Error> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(Error::NonFinite { what, value }),
        None => Ok(()),
    }
}

/// A friction coefficient μ > 0 (Coulomb, eq. 6.1), and for a soft finger a torsional
/// friction length γ ≥ 0 (m).
///
/// A point contact with friction (the chapter's model, eq. 6.1) has γ = 0. A soft finger
/// (Murray, Li and Sastry, *A Mathematical Introduction to Robotic Manipulation*, §5.2)
/// also resists a moment about the contact normal of at most `γ·f_n` (N·m), `f_n` being
/// the normal force, independently of the tangential force: a pad's grip against
/// twisting. Two opposed soft fingers, as a parallel-jaw gripper's pads, can hold an
/// object that two point contacts cannot (it would spin about the line between them).
///
/// ```
/// use grasp::Friction;
/// let point = Friction::new(0.5)?;
/// assert_eq!(point.torsion(), 0.0);
/// let pad = Friction::soft(0.5, 0.005)?;
/// assert_eq!((pad.mu(), pad.torsion()), (0.5, 0.005));
/// assert!(Friction::soft(0.5, -1e-3).is_err() && Friction::soft(0.5, f64::NAN).is_err());
/// # Ok::<(), grasp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Friction {
    mu: f64,
    torsion: f64,
}

impl Friction {
    /// A point contact with friction: checks that `mu` is finite and positive.
    pub fn new(mu: f64) -> Result<Self, Error> {
        if mu.is_finite() && mu > 0.0 { Ok(Self { mu, torsion: 0.0 }) } else { Err(Error::Friction { mu }) }
    }

    /// A soft finger: Coulomb friction `mu` and a moment about the normal of at most
    /// `torsion · f_n`, `torsion` in m (finite, ≥ 0; 0 is the point contact).
    pub fn soft(mu: f64, torsion: f64) -> Result<Self, Error> {
        let point = Self::new(mu)?;
        if torsion.is_finite() && torsion >= 0.0 {
            Ok(Self { torsion, ..point })
        } else {
            Err(Error::Torsion { torsion })
        }
    }

    /// The coefficient μ (dimensionless).
    pub fn mu(self) -> f64 {
        self.mu
    }

    /// The torsional friction length γ (m): 0 for a point contact.
    pub fn torsion(self) -> f64 {
        self.torsion
    }

    /// Half-angle of the friction cone, `atan μ`, in rad.
    pub fn half_angle(self) -> f64 {
        self.mu.atan()
    }
}

/// A point contact with friction: a point on the object surface and the outward unit
/// surface normal there, both in the object frame.
///
/// The finger pushes along −n, so a contact force `f` satisfies `f·n ≤ 0` (eq. 6.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    point: Point3<f64>,
    normal: Unit<Vector3<f64>>,
}

impl Contact {
    /// Builds a contact from a point in m and an outward normal of any positive length,
    /// which is normalised.
    pub fn new(point: [f64; 3], normal: [f64; 3]) -> Result<Self, Error> {
        finite3("contact point", point)?;
        finite3("contact normal", normal)?;
        let n = Vector3::from(normal);
        let norm = n.norm();
        if norm < MIN_NORMAL_NORM {
            return Err(Error::ZeroNormal { normal, norm, min: MIN_NORMAL_NORM });
        }
        Ok(Self { point: Point3::from(point), normal: Unit::new_unchecked(n / norm) })
    }

    /// The contact point, in m.
    pub fn point(&self) -> Point3<f64> {
        self.point
    }

    /// The outward unit surface normal.
    pub fn normal(&self) -> Unit<Vector3<f64>> {
        self.normal
    }

    /// The same contact moved by a rigid motion `x ↦ R x + t`.
    pub fn transformed(&self, rotation: &nalgebra::Rotation3<f64>, translation: &Vector3<f64>) -> Self {
        Self {
            point: rotation * self.point + translation,
            normal: Unit::new_normalize(rotation * self.normal.into_inner()),
        }
    }
}

/// A grasp: one point contact per finger (a precision grasp, §6.2.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    contacts: Vec<Contact>,
}

impl Grasp {
    /// A grasp of one or more contacts.
    pub fn new(contacts: Vec<Contact>) -> Result<Self, Error> {
        if contacts.is_empty() { Err(Error::EmptyGrasp) } else { Ok(Self { contacts }) }
    }

    /// The contacts, in the order given.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The number of contacts `k`.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// Never true: a grasp has at least one contact.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The grasp with one more contact.
    pub fn with_contact(&self, contact: Contact) -> Self {
        let mut contacts = self.contacts.clone();
        contacts.push(contact);
        Self { contacts }
    }

    /// Every contact moved by the same rigid motion.
    pub fn transformed(&self, rotation: &nalgebra::Rotation3<f64>, translation: &Vector3<f64>) -> Self {
        Self { contacts: self.contacts.iter().map(|c| c.transformed(rotation, translation)).collect() }
    }
}

/// The point `r` about which torques are taken and the torque length λ that turns
/// torques into forces (`τ / λ`, in N), fig. 6.2.
///
/// The default is `r = 0` and λ = 1 m; with an object, use its centre of mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueReference {
    origin: Point3<f64>,
    length: f64,
}

impl Default for TorqueReference {
    fn default() -> Self {
        Self { origin: Point3::origin(), length: 1.0 }
    }
}

impl TorqueReference {
    /// A reference point `origin` in m and a torque length in m.
    pub fn new(origin: [f64; 3], length: f64) -> Result<Self, Error> {
        finite3("reference point", origin)?;
        if !(length.is_finite() && length > 0.0) {
            return Err(Error::TorqueLength { length });
        }
        Ok(Self { origin: Point3::from(origin), length })
    }

    /// The point r, in m.
    pub fn origin(&self) -> Point3<f64> {
        self.origin
    }

    /// The torque length λ, in m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The lever arm `(c − r) / λ` of a point, dimensionless.
    pub fn lever(&self, point: &Point3<f64>) -> Vector3<f64> {
        (point - self.origin) / self.length
    }

    /// The same reference moved by a rigid motion.
    pub fn transformed(&self, rotation: &nalgebra::Rotation3<f64>, translation: &Vector3<f64>) -> Self {
        Self { origin: rotation * self.origin + translation, length: self.length }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_contact(point: [f64; 3], normal: [f64; 3], ok: bool) {
        assert_eq!(Contact::new(point, normal).is_ok(), ok, "{point:?} {normal:?}");
    }

    #[test]
    fn contact_validation() {
        check_contact([0.0; 3], [0.0, 0.0, 2.0], true);
        check_contact([0.0; 3], [0.0, 0.0, 0.0], false);
        check_contact([0.0; 3], [1e-12, 0.0, 0.0], false);
        check_contact([f64::NAN, 0.0, 0.0], [0.0, 0.0, 1.0], false);
        check_contact([0.0; 3], [f64::INFINITY, 0.0, 1.0], false);
    }

    #[test]
    fn normal_is_normalised() {
        let c = Contact::new([0.0; 3], [0.0, 3.0, 4.0]).unwrap();
        assert!((c.normal().norm() - 1.0).abs() < 1e-15);
        assert!((c.normal().y - 0.6).abs() < 1e-15);
    }

    #[test]
    fn friction_validation() {
        for (mu, ok) in [(0.5, true), (0.0, false), (-1.0, false), (f64::NAN, false), (f64::INFINITY, false)] {
            assert_eq!(Friction::new(mu).is_ok(), ok, "{mu}");
        }
    }

    #[test]
    fn error_names_the_value() {
        let e = Friction::new(-0.25).unwrap_err().to_string();
        assert!(e.contains("-0.25"), "{e}");
        let e = TorqueReference::new([0.0; 3], 0.0).unwrap_err().to_string();
        assert!(e.contains("0 m"), "{e}");
    }

    #[test]
    fn empty_grasp_is_an_error() {
        assert_eq!(Grasp::new(vec![]), Err(Error::EmptyGrasp));
    }

    /// μ, γ and the cone's half angle read back; a soft finger's γ must be finite and at
    /// least 0, and is checked after μ; the shortest normal accepted is `MIN_NORMAL_NORM`
    /// itself; a reference point must be finite; the default reference is the origin
    /// with λ = 1 m.
    #[test]
    fn values_read_back_and_their_limits_are_exact() {
        let f = Friction::new(1.0).unwrap();
        assert_eq!((f.mu(), f.torsion()), (1.0, 0.0));
        assert!((f.half_angle() - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((Friction::new(0.5).unwrap().half_angle() - 0.5f64.atan()).abs() < 1e-15);
        let soft = Friction::soft(0.7, 0.004).unwrap();
        assert_eq!((soft.mu(), soft.torsion()), (0.7, 0.004));
        assert_eq!(Friction::soft(0.7, 0.0).unwrap(), Friction::new(0.7).unwrap());
        for bad in [-1e-3, f64::NAN, f64::INFINITY] {
            let e = Friction::soft(0.7, bad).unwrap_err();
            assert!(matches!(e, Error::Torsion { torsion } if torsion.to_bits() == bad.to_bits()), "{e}");
        }
        assert_eq!(Friction::soft(-1.0, 0.004), Err(Error::Friction { mu: -1.0 }));
        assert!(Contact::new([0.0; 3], [MIN_NORMAL_NORM, 0.0, 0.0]).is_ok());
        let short = MIN_NORMAL_NORM * (1.0 - f64::EPSILON);
        assert_eq!(
            Contact::new([0.0; 3], [0.0, short, 0.0]),
            Err(Error::ZeroNormal { normal: [0.0, short, 0.0], norm: short, min: MIN_NORMAL_NORM })
        );
        let e = TorqueReference::new([0.0, f64::NAN, 0.0], 1.0).unwrap_err();
        assert!(matches!(e, Error::NonFinite { what: "reference point", value } if value.is_nan()), "{e}");
        for bad in [-0.05, f64::NAN, f64::INFINITY] {
            assert!(matches!(TorqueReference::new([0.0; 3], bad), Err(Error::TorqueLength { .. })), "{bad}");
        }
        let r = TorqueReference::default();
        assert_eq!((r.origin(), r.length()), (Point3::origin(), 1.0));
        let r = TorqueReference::new([0.01, 0.02, 0.03], 0.05).unwrap();
        assert_eq!((r.origin(), r.length()), (Point3::new(0.01, 0.02, 0.03), 0.05));
        // The lever (c − r)/λ.
        let lever = r.lever(&Point3::new(0.11, 0.02, -0.02));
        assert!((lever - Vector3::new(2.0, 0.0, -1.0)).norm() < 1e-14, "{lever}");
    }

    /// A grasp keeps its contacts in order and gains one with `with_contact`; a rigid
    /// motion moves points and references by `R x + t`, turns normals by `R`, and keeps
    /// every lever `(c − r)/λ` turned by `R`.
    #[test]
    fn grasps_grow_and_move_rigidly() {
        let a = Contact::new([0.01, 0.02, 0.03], [0.0, 3.0, 4.0]).unwrap();
        let b = Contact::new([-0.02, 0.0, 0.01], [1.0, 0.0, 0.0]).unwrap();
        let g = Grasp::new(vec![a]).unwrap();
        assert_eq!((g.len(), g.is_empty()), (1, false));
        let g = g.with_contact(b);
        assert_eq!((g.len(), g.is_empty()), (2, false));
        assert_eq!(g.contacts(), &[a, b]);
        let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let t = Vector3::new(0.1, -0.2, 0.3);
        let r = TorqueReference::new([0.005, -0.01, 0.0], 0.05).unwrap();
        let (moved, moved_r) = (g.transformed(&rot, &t), r.transformed(&rot, &t));
        assert!((moved_r.origin() - (rot * r.origin() + t)).norm() < 1e-15);
        assert_eq!(moved_r.length(), 0.05);
        for (m, c) in moved.contacts().iter().zip(g.contacts()) {
            assert!((m.point() - (rot * c.point() + t)).norm() < 1e-15);
            assert!((m.normal().into_inner() - rot * c.normal().into_inner()).norm() < 1e-15);
            assert!((moved_r.lever(&m.point()) - rot * r.lever(&c.point())).norm() < 1e-13);
        }
    }
}

mod configure;
pub use configure::{HandConfiguration, HandConfigurator, Rejection};
mod collide;
pub use collide::{Collision, CollisionChecker, CollisionKind, NoCollisionCheck};
mod stage;
pub use stage::{Candidate, ContactGenerator, GraspFilter, PassAll};
