//! Collision checking of a configured hand against the object (chapter §6.6.1 step 5),
//! on parry3d-f64.
//!
//! The chapter uses RAPID to reject grasps whose fingers intrude through the object.
//! Here [`Checker`] poses the hand's URDF collision geometry by forward kinematics and
//! tests every shape against the object mesh:
//!
//! - a shape that penetrates the object deeper than
//!   [`CollisionConfig::penetration_tolerance`] is a collision;
//! - so is a shape wholly inside the object, which parry's intersection tests do not
//!   report (a shape inside a [`TriMesh`] touches no triangle): the signed distance of
//!   the shape's centre, taken from an oriented mesh's pseudo-normals, catches it;
//! - the link carrying a fingertip pad may sink up to [`CollisionConfig::pad_allowance`]
//!   into the surface near the contact assigned to that finger: that is the grasp
//!   touching the object. For a capsule, "near" is the part of its axis within
//!   [`CollisionConfig::pad_reach`] + its radius of the contact (the rest of the capsule
//!   keeps the penetration tolerance); for other shapes, the shape's deepest point must
//!   lie within `pad_reach` of the contact;
//! - optionally, links that are not neighbours in the tree must not overlap.
//!
//! **Link meshes** become their convex hulls, which answer parry's support queries by
//! climbing their edge graph rather than scanning every vertex (a real hand's link hull
//! has hundreds). A yes/no check ([`Checker::check`], [`Checker::is_clear_on`]) gives
//! the verdict that [`Checker::report`] gives with its queries over the whole mesh,
//! but skips what cannot change it: triangles outside one of the hull's face planes,
//! vertex probes that cannot be the deepest by the Lipschitz bound of the signed
//! distance (one closed surface), and triangles that a separating axis shows sink no
//! deeper than the deepest point found (they need no depth computed). On the Barrett
//! BH282's meshes this made the hand-driven generator 27× faster per candidate (569 →
//! 21 ms on the wine glass, `docs/benchmarks.md`).
//!
//! **Depths** of a triangle in a convex shape, and of two shapes in each other, are
//! bracketed by a 3-D hull of support points of their Minkowski difference (the quality
//! measure's algorithm in three dimensions) to 10⁻¹⁰ m, never below the true depth:
//! parry's EPA can stop short of it.
//!
//! The object's acceleration structure (parry's BVH over the triangles, and the
//! pseudo-normals) is built once in [`ObjectCollider::new`] and shared by every check.
//!
//! **Open meshes.** "Inside" means: behind the nearest piece of surface, as seen along
//! that piece's (pseudo-)normal. For a closed, outward-oriented mesh this is the solid.
//! For an open mesh (a scanned cup without a bottom, a glass modelled as one sheet) it is
//! the side the triangles' normals turn away from, locally: a point just below the rim
//! of an open cup is "inside" the wall near it, and a point in the open mouth, nearest to
//! the rim edge, is inside or outside by that edge's pseudo-normal. Depths are then
//! depths below the nearest surface piece.
//!
//! ```
//! use collision::{ObjectCollider, sphere_depth};
//! let ball = object::primitives::sphere().mesh; // radius 0.04 m, centre at z = 0.04 m
//! let collider = ObjectCollider::new(&ball)?;
//! // The signed distance of a point 1 cm inside the surface is about −1 cm.
//! let d = collider.signed_distance(&nalgebra::Point3::new(0.03, 0.0, 0.04));
//! assert!((d + 0.01).abs() < 1e-3);
//! // A 5 mm ball centred 2 mm inside sinks 7 mm.
//! assert!((sphere_depth(&collider, &nalgebra::Point3::new(0.038, 0.0, 0.04), 0.005) - 0.007).abs() < 1e-3);
//! # Ok::<(), collision::Error>(())
//! ```

mod climb;
mod depth;

use grasp::{Collision, CollisionChecker, CollisionKind, Grasp, HandConfiguration};
use hand_kinematics::{Geometry, Hand};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{self, PointQuery};
use parry3d_f64::shape::{
    Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, Shape, SupportMap, TriMesh, TriMeshFlags, Triangle,
};
use std::path::PathBuf;

/// The errors of this crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The object mesh could not be turned into a collision mesh.
    #[error("object mesh rejected by parry: {message}")]
    ObjectMesh { message: String },
    /// A link mesh could not be loaded.
    #[error("collision mesh {path} of link {link}: {source}")]
    LinkMesh { link: String, path: PathBuf, source: object::Error },
    /// A link mesh has no 3-D convex hull (flat or degenerate).
    #[error("collision mesh {path} of link {link} is flat or degenerate: no convex hull")]
    FlatLinkMesh { link: String, path: PathBuf },
    /// A tolerance that must be non-negative and finite.
    #[error("collision tolerance {what} must be non-negative and finite, got {value} m")]
    Tolerance { what: &'static str, value: f64 },
    /// A table height that is not a finite number.
    #[error("table height must be finite, got {value} m")]
    Table { value: f64 },
    /// The hand model refused the configuration.
    #[error(transparent)]
    Kinematics(#[from] hand_kinematics::Error),
}

/// Tolerances of the collision stage, in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionConfig {
    /// Depth up to which a link may touch the object anywhere (default 0.5 mm: the
    /// fingertip IK's position tolerance is 0.1 mm, and the primitives and the object's
    /// facets differ by about that much).
    pub penetration_tolerance: f64,
    /// Depth up to which a fingertip pad link may sink at its assigned contact (default
    /// 3 mm: a pad of radius 9 mm tilted by the IK's 15° normal tolerance dips
    /// 9 mm · sin 15° ≈ 2.3 mm into a flat surface).
    pub pad_allowance: f64,
    /// How far from its assigned contact a pad link may sink by `pad_allowance`
    /// (default 15 mm): for a capsule, the part of its axis within `pad_reach` + its
    /// radius of the contact; for other shapes, the deepest point's nearest surface point
    /// within `pad_reach`.
    pub pad_reach: f64,
    /// Also test non-adjacent links against each other (default off).
    pub self_collision: bool,
    /// The height of a table the object stands on, in m in the object frame: no link may
    /// reach below the plane `z = table` by more than `penetration_tolerance` (default
    /// none: the object floats, and the hand may approach from anywhere).
    pub table: Option<f64>,
}

impl Default for CollisionConfig {
    fn default() -> Self {
        Self { penetration_tolerance: 5e-4, pad_allowance: 3e-3, pad_reach: 0.015, self_collision: false, table: None }
    }
}

impl CollisionConfig {
    fn validate(&self) -> Result<(), Error> {
        for (what, value) in [
            ("penetration_tolerance", self.penetration_tolerance),
            ("pad_allowance", self.pad_allowance),
            ("pad_reach", self.pad_reach),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::Tolerance { what, value });
            }
        }
        match self.table {
            Some(value) if !value.is_finite() => Err(Error::Table { value }),
            _ => Ok(()),
        }
    }
}

fn vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn point(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

fn back(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(vec(&iso.translation.vector), Rotation::from_xyzw(q.i, q.j, q.k, q.w))
}

/// The object as a collision mesh, built once: parry's BVH over its triangles and the
/// pseudo-normals of an oriented mesh for inside tests. Clones share them.
#[derive(Clone)]
pub struct ObjectCollider {
    mesh: std::sync::Arc<TriMesh>,
    aabb: Aabb,
    closed: bool,
    /// Closed and one connected surface, so that the signed distance is 1-Lipschitz (a
    /// mesh of several closed bodies, such as a convex decomposition, may overlap them,
    /// and its sign then jumps where the nearest body changes).
    lipschitz: bool,
}

impl std::fmt::Debug for ObjectCollider {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectCollider")
            .field("triangles", &self.mesh.num_triangles())
            .field("closed", &self.closed)
            .finish()
    }
}

impl ObjectCollider {
    /// Builds the collision mesh. A closed mesh is first oriented outward; an open one
    /// is used with its winding as given (see the crate documentation on "inside").
    pub fn new(mesh: &object::Mesh) -> Result<Self, Error> {
        let mut mesh = mesh.clone();
        let report = mesh.report();
        let closed = report.is_watertight();
        let lipschitz = closed && report.components == 1;
        if closed {
            mesh.orient();
        }
        let vertices = mesh.vertices().iter().map(point).collect();
        let flags = TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES;
        let tri = TriMesh::with_flags(vertices, mesh.triangles().to_vec(), flags)
            .map_err(|e| Error::ObjectMesh { message: format!("{e:?}") })?;
        let aabb = tri.local_aabb();
        Ok(Self { mesh: std::sync::Arc::new(tri), aabb, closed, lipschitz })
    }

    /// Whether the mesh is closed (watertight), so that "inside" is the solid.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The parry mesh.
    pub fn trimesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The signed distance of `p` to the surface, in m: negative inside (behind the
    /// nearest surface piece).
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        self.nearest(p).0
    }

    /// The nearest surface point to `p`, the outward unit normal of its triangle and the
    /// signed distance of `p` (negative inside), in m.
    pub fn closest(&self, p: &Point3<f64>) -> (Point3<f64>, Vector3<f64>, f64) {
        use parry3d_f64::query::PointQueryWithLocation;
        let (proj, (triangle, _)) = self.mesh.project_local_point_and_get_location(point(p), false);
        let q = back(proj.point);
        let n = self.mesh.triangle(triangle).normal().map_or(Vector3::z(), |n| Vector3::new(n.x, n.y, n.z));
        let d = (p - q).norm();
        (q, n, if proj.is_inside { -d } else { d })
    }

    /// [`Self::closest`] when the surface is within `max_distance` (m) of `p`; `None`
    /// otherwise, found faster (the BVH prunes everything farther away).
    pub fn closest_within(&self, p: &Point3<f64>, max_distance: f64) -> Option<(Point3<f64>, Vector3<f64>, f64)> {
        use parry3d_f64::query::PointQueryWithLocation;
        let (proj, (triangle, _)) =
            self.mesh.project_local_point_and_get_location_with_max_dist(point(p), false, max_distance)?;
        let q = back(proj.point);
        let n = self.mesh.triangle(triangle).normal().map_or(Vector3::z(), |n| Vector3::new(n.x, n.y, n.z));
        let d = (p - q).norm();
        Some((q, n, if proj.is_inside { -d } else { d }))
    }

    /// The signed distance and the nearest surface point.
    fn nearest(&self, p: &Point3<f64>) -> (f64, Point3<f64>) {
        let proj = self.mesh.project_local_point(point(p), false);
        let q = back(proj.point);
        let d = (p - q).norm();
        (if proj.is_inside { -d } else { d }, q)
    }

    /// A lower bound on the distance from `p` to the object's bounding box, in m.
    fn box_distance(&self, p: &Point3<f64>) -> f64 {
        self.aabb.distance_to_local_point(point(p), true)
    }
}

/// How deep a ball of radius `radius` centred at `center` sinks into the object, in m
/// (negative: its clearance).
pub fn sphere_depth(object: &ObjectCollider, center: &Point3<f64>, radius: f64) -> f64 {
    radius - object.signed_distance(center)
}

/// A probe: a point of a shape (in the shape frame) with the radius of the largest ball
/// about it that the shape contains. The deepest probe gives the shape's depth.
#[derive(Debug, Clone, Copy)]
struct Probe {
    local: Point3<f64>,
    radius: f64,
}

/// What a shape's depth is computed from.
#[derive(Debug, Clone, Copy)]
enum Core {
    /// A ball: its centre.
    Ball { radius: f64 },
    /// A capsule: its axis segment, ±`half` along z.
    Capsule { half: f64, radius: f64 },
    /// Any other convex shape: parry's distance and intersection tests, and bracketed depths.
    Convex,
}

/// A convex shape that answers parry's queries and support queries: every link shape
/// (balls, capsules, boxes, cylinders and link-mesh hulls), so the depths never need a
/// path for a shape without a support map.
trait ConvexShape: Shape + SupportMap {}

impl<T: Shape + SupportMap> ConvexShape for T {}

struct LinkShape {
    link: usize,
    origin: Isometry3<f64>,
    core: Core,
    shape: Box<dyn ConvexShape>,
    probes: Vec<Probe>,
    center: Point3<f64>,
    bound: f64,
    inner: f64,
}

/// How much of a collision to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Depth {
    /// Every shape's depth, for a report.
    Report,
    /// The exact depth of the collision found.
    Collision,
    /// Only whether there is one.
    None,
}

/// What the probes of [`Checker::probe_piece`] show.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// The piece sinks no deeper than allowed.
    Clear,
    /// It sinks deeper, at least this deep (m).
    Collides(f64),
    /// The exact test must say.
    Unsure,
}

/// `points` sorted along a Z-order (Morton) curve over their bounding box: consecutive
/// probes are mostly close, so that each is a good Lipschitz anchor for the next
/// ([`Checker::deepest_probe`]).
fn chain(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    let (lo, hi) =
        points.iter().fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
            (lo.inf(&p.coords), hi.sup(&p.coords))
        });
    let span = (hi - lo).max().max(f64::MIN_POSITIVE);
    // 21 bits per axis interleaved into 63.
    let code = |p: &Point3<f64>| {
        let cell = |x: f64, l: f64| (((x - l) / span) * 2_097_151.0).clamp(0.0, 2_097_151.0) as u64;
        let spread = |mut v: u64| {
            let mut out = 0u64;
            for bit in 0..21 {
                out |= (v & 1) << (3 * bit);
                v >>= 1;
            }
            out
        };
        spread(cell(p.x, lo.x)) | (spread(cell(p.y, lo.y)) << 1) | (spread(cell(p.z, lo.z)) << 2)
    };
    let mut out = points.to_vec();
    out.sort_by_key(code);
    out
}

/// Probes along a segment from `a` to `b` spaced at most `radius / 2` apart.
fn axis_probes(a: Point3<f64>, b: Point3<f64>, radius: f64) -> Vec<Probe> {
    let n = (((b - a).norm() / (0.5 * radius)).ceil() as usize).max(1);
    (0..=n).map(|i| Probe { local: a + (b - a) * (i as f64 / n as f64), radius }).collect()
}

impl LinkShape {
    /// The shape, for parry's queries.
    fn shape(&self) -> &dyn Shape {
        self.shape.as_ref()
    }

    /// Its support map.
    fn support(&self) -> &dyn SupportMap {
        self.shape.as_ref()
    }

    fn new(link: usize, name: &str, s: &hand_kinematics::Shape) -> Result<Self, Error> {
        let z = Vector3::z();
        Ok(match &s.geometry {
            Geometry::Sphere { radius } => {
                let r = *radius;
                let probes = vec![Probe { local: Point3::origin(), radius: r }];
                let mut shape = Self::primitive(link, s.origin, Box::new(Ball::new(r)), probes, r, r);
                shape.core = Core::Ball { radius: r };
                shape
            }
            Geometry::Capsule { radius, length } => {
                let r = *radius;
                let h = 0.5 * length;
                let probes = axis_probes(Point3::from(-h * z), Point3::from(h * z), r);
                let mut shape = Self::primitive(link, s.origin, Box::new(Capsule::new_z(h, r)), probes, h + r, r);
                shape.core = Core::Capsule { half: h, radius: r };
                shape
            }
            Geometry::Cylinder { radius, length } => {
                let r = *radius;
                let h = 0.5 * length;
                let inner = r.min(h);
                let probes = axis_probes(Point3::from(-(h - inner) * z), Point3::from((h - inner) * z), inner);
                // parry's cylinder is along y; URDF's along z.
                let turn = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
                let mut shape =
                    Self::primitive(link, s.origin, Box::new(Cylinder::new(h, r)), probes, r.hypot(h), inner);
                shape.origin = s.origin * turn;
                for p in &mut shape.probes {
                    p.local = turn.inverse_transform_point(&p.local);
                }
                shape
            }
            Geometry::Box { size } => {
                let half = Vector3::from(*size) * 0.5;
                let inner = half.min();
                let mut probes = vec![Probe { local: Point3::origin(), radius: inner }];
                // Corners, and the centres of the long axis' end squares, as zero-radius
                // probes: a box's depth is at least theirs.
                for i in 0..8 {
                    let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    probes.push(Probe {
                        local: Point3::new(sign(1) * half.x, sign(2) * half.y, sign(4) * half.z),
                        radius: 0.0,
                    });
                }
                Self::primitive(link, s.origin, Box::new(Cuboid::new(vec(&half))), probes, half.norm(), inner)
            }
            Geometry::Mesh { path, scale } => {
                let mesh = object::Mesh::load(path, object::LoadOptions::default())
                    .map_err(|source| Error::LinkMesh { link: name.into(), path: path.clone(), source })?;
                let points: Vec<Vector> = mesh
                    .vertices()
                    .iter()
                    .map(|v| Vector::new(v.x * scale[0], v.y * scale[1], v.z * scale[2]))
                    .collect();
                let hull = ConvexPolyhedron::from_convex_hull(&points)
                    .ok_or_else(|| Error::FlatLinkMesh { link: name.into(), path: path.clone() })?;
                let vertices: Vec<Point3<f64>> = hull.points().iter().map(|p| back(*p)).collect();
                let center =
                    Point3::from(vertices.iter().map(|p| p.coords).sum::<Vector3<f64>>() / vertices.len() as f64);
                let bound = vertices.iter().map(|p| (p - center).norm()).fold(0.0, f64::max);
                let inner = (-hull.project_local_point(point(&center), false).point.distance(point(&center))).abs();
                let mut probes = vec![Probe { local: center, radius: inner }];
                probes.extend(chain(&vertices).into_iter().map(|local| Probe { local, radius: 0.0 }));
                let shape = Box::new(climb::ClimbingHull::new(hull));
                Self { link, origin: s.origin, core: Core::Convex, shape, probes, center, bound, inner }
            }
        })
    }

    fn primitive(
        link: usize,
        origin: Isometry3<f64>,
        shape: Box<dyn ConvexShape>,
        probes: Vec<Probe>,
        bound: f64,
        inner: f64,
    ) -> Self {
        Self { link, origin, core: Core::Convex, shape, probes, center: Point3::origin(), bound, inner }
    }
}

/// A bound on how deep `triangle` sinks into the convex shape `support` at `at_pose`,
/// whose centre is `centre`: how far the shape reaches past the triangle along the
/// triangle's normal, either way, and along the direction from `centre` to the
/// triangle's nearest point (whose plane through that point has the whole triangle on
/// its far side). Pushed that far along one of them, the triangle is clear of the shape,
/// so its penetration depth is at most the smallest. Returns the first bound at most
/// `floor` without computing the rest (a triangle bounded within `floor` is skipped).
fn sink_bound(support: &dyn SupportMap, at_pose: &Pose, triangle: &Triangle, centre: Vector, floor: f64) -> f64 {
    let mut bound = f64::INFINITY;
    if let Some(n) = triangle.normal() {
        let a = triangle.a.dot(n);
        let up = support.support_point(at_pose, n).dot(n) - a;
        let down = a - support.support_point(at_pose, -n).dot(n);
        bound = up.min(down);
        if bound <= floor {
            return bound;
        }
    }
    let q = triangle.project_local_point(centre, true).point;
    if let Some(u) = (q - centre).try_normalize() {
        bound = bound.min(support.support_point(at_pose, u).dot(u) - q.dot(u));
    }
    bound
}

/// The depth of one posed shape in the object, and where.
#[derive(Debug, Clone, Copy)]
struct Hit {
    depth: f64,
    surface: Point3<f64>,
    inside: bool,
}

/// A hand's collision geometry, posed by forward kinematics, against one object.
pub struct Checker {
    hand: Hand,
    object: ObjectCollider,
    config: CollisionConfig,
    shapes: Vec<LinkShape>,
    /// For each finger, the link whose shapes carry its pad.
    pad_links: Vec<usize>,
    /// Shape index pairs tested for self-collision.
    self_pairs: Vec<(usize, usize)>,
}

impl std::fmt::Debug for Checker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Checker")
            .field("hand", &self.hand.name)
            .field("object", &self.object)
            .field("shapes", &self.shapes.len())
            .field("config", &self.config)
            .finish()
    }
}

/// One link's verdict in a full report.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkReport {
    /// The link's name.
    pub link: String,
    /// The deepest penetration of its shapes, in m (negative: clearance, when known
    /// within the shapes' bounding radius; `-inf` when far).
    pub depth: f64,
    /// The tolerance that applied to it, in m.
    pub allowed: f64,
    /// Its collision, if any.
    pub collision: Option<Collision>,
}

impl Checker {
    /// Reads the hand's collision geometry (loading link meshes as convex hulls) and
    /// builds the object's collision mesh.
    pub fn new(hand: Hand, object: ObjectCollider, config: CollisionConfig) -> Result<Self, Error> {
        config.validate()?;
        let model = &hand.model;
        let mut shapes = Vec::new();
        for (i, link) in model.links().iter().enumerate() {
            for s in &link.collision {
                shapes.push(LinkShape::new(i, &link.name, s)?);
            }
        }
        let has_shapes = |l: usize| shapes.iter().any(|s| s.link == l);
        let parent = |l: usize| model.links()[l].parent_joint.map(|j| model.joints()[j].parent);
        // The nearest ancestor-or-self with geometry.
        let geometric = |mut l: usize| loop {
            if has_shapes(l) {
                return Some(l);
            }
            l = parent(l)?;
        };
        let pad_links = hand.fingers.iter().map(|f| geometric(f.link).unwrap_or(f.link)).collect();
        let mut checker = Self { hand, object, config, shapes, pad_links, self_pairs: Vec::new() };
        if config.self_collision {
            checker.self_pairs = checker.self_collision_pairs();
        }
        Ok(checker)
    }

    /// A checker for a hand and an object mesh with default tolerances.
    pub fn from_mesh(hand: Hand, mesh: &object::Mesh) -> Result<Self, Error> {
        Self::new(hand, ObjectCollider::new(mesh)?, CollisionConfig::default())
    }

    /// The hand.
    pub fn hand(&self) -> &Hand {
        &self.hand
    }

    /// The object's collision mesh.
    pub fn object(&self) -> &ObjectCollider {
        &self.object
    }

    /// The tolerances.
    pub fn config(&self) -> &CollisionConfig {
        &self.config
    }

    /// Every collision shape as (link index, centre in the link frame, bounding radius in
    /// m), e.g. to place a link at a point.
    pub fn shapes(&self) -> Vec<(usize, Point3<f64>, f64)> {
        self.shapes.iter().map(|s| (s.link, s.origin * s.center, s.bound)).collect()
    }

    /// Pairs of shapes on links that are not neighbours in the tree (skipping links
    /// without geometry) and do not already overlap at the mid-range configuration, as
    /// an SRDF's "adjacent" and "default" exclusions do.
    fn self_collision_pairs(&self) -> Vec<(usize, usize)> {
        let model = &self.hand.model;
        let parent = |l: usize| model.links()[l].parent_joint.map(|j| model.joints()[j].parent);
        let has_shapes = |l: usize| self.shapes.iter().any(|s| s.link == l);
        let geometric_parent = |mut l: usize| loop {
            l = parent(l)?;
            if has_shapes(l) {
                return Some(l);
            }
        };
        let mid: Vec<f64> = model
            .limits()
            .iter()
            .map(|&(lo, hi)| if lo.is_finite() && hi.is_finite() { 0.5 * (lo + hi) } else { 0.0 })
            .collect();
        let Ok(poses) = model.forward(&mid) else { return Vec::new() };
        let mut pairs = Vec::new();
        for i in 0..self.shapes.len() {
            for j in i + 1..self.shapes.len() {
                let (a, b) = (self.shapes[i].link, self.shapes[j].link);
                if a == b || geometric_parent(a) == Some(b) || geometric_parent(b) == Some(a) {
                    continue;
                }
                if self.shape_overlap(&poses, &Isometry3::identity(), i, j).is_none() {
                    pairs.push((i, j));
                }
            }
        }
        pairs
    }

    fn shape_pose(&self, poses: &[Isometry3<f64>], palm: &Isometry3<f64>, s: &LinkShape) -> Isometry3<f64> {
        palm * poses[s.link] * s.origin
    }

    /// The penetration depth of two shapes, if they overlap.
    fn shape_overlap(&self, poses: &[Isometry3<f64>], palm: &Isometry3<f64>, i: usize, j: usize) -> Option<f64> {
        let (a, b) = (&self.shapes[i], &self.shapes[j]);
        let (pa, pb) = (self.shape_pose(poses, palm, a), self.shape_pose(poses, palm, b));
        let ca = pa * a.center;
        let cb = pb * b.center;
        if (ca - cb).norm() > a.bound + b.bound {
            return None;
        }
        depth::penetration(a.support(), &pose(&pa), b.support(), &pose(&pb)).map(|hit| hit.depth)
    }

    /// The deepest probe of a shape: its depth and the nearest surface point.
    fn deepest_probe(
        &self,
        s: &LinkShape,
        world: &Isometry3<f64>,
        known: (f64, Point3<f64>),
        enough: Option<f64>,
    ) -> (f64, Point3<f64>) {
        let mut best = (f64::NEG_INFINITY, Point3::origin());
        // On one closed surface the signed distance is 1-Lipschitz, so a probe within `d`
        // of a point whose signed distance `d₀` is known has `d ≥ d₀ − |p − p₀|`: when even
        // that cannot beat the deepest probe so far, the probe is skipped (the last probe
        // asked about and the shape's centre are the known points). On an open mesh, or
        // one of several bodies that may overlap, the sign can flip away from the
        // surface, and every probe is asked about.
        let lipschitz = self.object.lipschitz;
        let (mut last_d, mut last_p) = known;
        let (center_d, center) = known;
        for p in &s.probes {
            let at = world * p.local;
            if lipschitz {
                let bound = p.radius - (last_d - (at - last_p).norm()).max(center_d - (at - center).norm());
                if bound < best.0 {
                    continue;
                }
            }
            let (d, surface) = self.object.nearest(&at);
            (last_d, last_p) = (d, at);
            if p.radius - d > best.0 {
                best = (p.radius - d, surface);
                if enough.is_some_and(|e| best.0 > e) {
                    break;
                }
            }
        }
        best
    }

    /// Whether a convex shape at `at_pose` meets a triangle of the mesh: parry's
    /// intersection test, triangle by triangle in the shape's bounding box, where a
    /// triangle wholly outside one of a link hull's face planes is skipped without GJK
    /// (the face that separated the last triangle is tried first).
    fn touches(&self, s: &LinkShape, at_pose: &Pose) -> Option<bool> {
        let mesh = &*self.object.mesh;
        let Some(hull) = s.shape().as_shape::<climb::ClimbingHull>() else {
            return Some(query::intersection_test(&Pose::IDENTITY, mesh, at_pose, s.shape()).ok()?.intersecting);
        };
        let aabb = s.shape.compute_aabb(at_pose);
        let mut hint = 0;
        for id in mesh.bvh().intersect_aabb(&aabb) {
            let triangle = mesh.triangle(id);
            let local = [triangle.a, triangle.b, triangle.c].map(|v| at_pose.inverse_transform_point(v));
            if hull.shallow(&local, 0.0, &mut hint) {
                continue;
            }
            if query::intersection_test(&Pose::IDENTITY, &triangle, at_pose, s.shape()).ok()?.intersecting {
                return Some(true);
            }
        }
        Some(false)
    }

    /// The deepest penetration of a mesh triangle into a convex shape at `at_pose`, and
    /// its point on the triangle, when some triangle sinks deeper than `floor` (m);
    /// `None` otherwise; with `enough`, the first found deeper than that. A triangle
    /// replaces the deepest so far only when deeper by more than [`depth::DEEPER_BY`],
    /// in the mesh's order, so a report (`skip` false: the depth of every triangle in the
    /// shape's bounding box is bracketed) and a check (`skip` true) take the same
    /// triangle, and with it the same point, whose distance to a contact decides a pad's
    /// allowance. With `skip`, a triangle is first bounded: pushing it out along a
    /// direction `u` by `h(u) − min u·v` (`h` the shape's support function, `v` its
    /// vertices) separates it, so its penetration depth is at most that. The
    /// directions tried are a link hull's face normals ([`climb::ClimbingHull::shallow`],
    /// the face that bounded the last triangle first), the triangle's own normal either
    /// way, and the direction from the shape's centre to the triangle. A triangle that
    /// one of them bounds within `floor`, or within the deepest found so far, cannot be
    /// the deepest beyond `floor` and is skipped.
    fn deepest_triangle(
        &self,
        s: &LinkShape,
        world: &Isometry3<f64>,
        at_pose: &Pose,
        floor: f64,
        enough: Option<f64>,
        skip: bool,
    ) -> Option<(f64, Point3<f64>)> {
        let mesh = &*self.object.mesh;
        let support = s.support();
        let hull = s.shape().as_shape::<climb::ClimbingHull>();
        let aabb = s.shape.compute_aabb(at_pose);
        let centre = point(&(world * s.center));
        let mut hint = 0;
        let mut best = None;
        let mut floor = floor;
        for id in mesh.bvh().intersect_aabb(&aabb) {
            let triangle = mesh.triangle(id);
            if skip && let Some(hull) = hull {
                let local = [triangle.a, triangle.b, triangle.c].map(|v| at_pose.inverse_transform_point(v));
                if hull.shallow(&local, floor, &mut hint) {
                    continue;
                }
            }
            if skip && sink_bound(support, at_pose, &triangle, centre, floor) <= floor {
                continue;
            }
            if let Some(hit) = depth::penetration(&triangle, &Pose::IDENTITY, support, at_pose)
                && hit.depth > floor + depth::DEEPER_BY
            {
                floor = hit.depth;
                best = Some((floor, back(hit.point)));
                if enough.is_some_and(|e| floor > e) {
                    break;
                }
            }
        }
        best
    }

    /// How deep a capsule piece (the axis from `a` to `b`, radius `radius`) is in the
    /// object, or `None` when its axis is more than `radius` + the tolerance outside.
    /// `sd` is the signed distance of some point of the axis (its side of the surface
    /// when the axis does not cross it).
    ///
    /// While the axis is outside, the depth is `radius − d(axis, surface)` from parry's
    /// exact segment–mesh closest points; an axis wholly deeper than `radius` + the
    /// tolerance is inside; where the axis crosses the surface, the deepest of probes
    /// `radius / 2` apart gives the depth.
    fn segment_hit(&self, a: Point3<f64>, b: Point3<f64>, radius: f64, sd: f64) -> Option<Hit> {
        let tol = self.config.penetration_tolerance;
        let mesh = &*self.object.mesh;
        let axis = parry3d_f64::shape::Segment::new(point(&a), point(&b));
        // parry's exact segment–mesh closest points, within r + tol.
        match query::closest_points(&Pose::IDENTITY, mesh, &Pose::IDENTITY, &axis, radius + tol).ok()? {
            // The axis is more than r + tol from the surface: clear, or wholly inside.
            query::ClosestPoints::Disjoint if sd >= 0.0 => None,
            query::ClosestPoints::Disjoint => {
                Some(Hit { depth: -sd + radius, surface: self.object.nearest(&a).1, inside: true })
            }
            query::ClosestPoints::WithinMargin(on_mesh, on_axis) => {
                let gap = on_mesh.distance(on_axis);
                // The axis does not cross the surface, so it lies on `sd`'s side.
                Some(if sd >= 0.0 {
                    Hit { depth: radius - gap, surface: back(on_mesh), inside: false }
                } else {
                    Hit { depth: radius + gap, surface: back(on_mesh), inside: gap >= radius }
                })
            }
            query::ClosestPoints::Intersecting => {
                let probes = axis_probes(a, b, radius);
                let mut best = (f64::NEG_INFINITY, a);
                for p in &probes {
                    let (d, surface) = self.object.nearest(&p.local);
                    if radius - d > best.0 {
                        best = (radius - d, surface);
                    }
                }
                Some(Hit { depth: best.0, surface: best.1, inside: false })
            }
        }
    }

    /// How deep a posed shape is in the object, or `None` when it is clear by more than
    /// its bounding radius.
    ///
    /// The centre's signed distance settles far and wholly-inside shapes. A ball's depth
    /// is then `r − sd(centre)`; a capsule's is `r − d(axis, surface)` from parry's exact
    /// segment–mesh distance while the axis is outside; other convex shapes use parry's
    /// distance and, when they touch, the deeper of the deepest probe and the deepest
    /// triangle in them (bracketed by [`depth::penetration`]).
    ///
    /// A report (`want` = [`Depth::Report`]) computes every depth over the whole mesh. A
    /// check computes the same verdict with less: for a convex shape, whether it meets the
    /// mesh at all ([`Self::touches`]), the probes with Lipschitz skipping, and only the
    /// triangles that could sink deeper than the probes ([`Self::deepest_triangle`]); a
    /// yes/no check ([`Depth::None`]) also stops at the first depth beyond every
    /// allowance.
    fn shape_hit(&self, s: &LinkShape, world: &Isometry3<f64>, want: Depth) -> Option<Hit> {
        let exact = want == Depth::Report;
        let tol = self.config.penetration_tolerance;
        let center = world * s.center;
        if self.object.box_distance(&center) > s.bound + tol {
            return None;
        }
        let (sd, surface) = self.object.nearest(&center);
        if sd > s.bound + tol {
            return None;
        }
        if sd < -s.bound {
            // Wholly inside: no triangle is touched, so parry would say "no intersection".
            return Some(Hit { depth: -sd + s.inner, surface, inside: true });
        }
        let mesh = &*self.object.mesh;
        let crossing = |(depth, surface): (f64, Point3<f64>)| Some(Hit { depth, surface, inside: false });
        match s.core {
            Core::Ball { radius } => Some(Hit { depth: radius - sd, surface, inside: false }),
            Core::Capsule { half, radius } => {
                let (a, b) = (world * Point3::new(0.0, 0.0, -half), world * Point3::new(0.0, 0.0, half));
                self.segment_hit(a, b, radius, sd)
            }
            Core::Convex => {
                let at_pose = pose(world);
                // How far the shape is from the surface: a report's exact distance; for a
                // check only whether it meets the surface at all ([`Self::touches`]).
                let clearance = if exact {
                    query::distance(&Pose::IDENTITY, mesh, &at_pose, s.shape()).ok()?.distance
                } else if self.touches(s, &at_pose)? {
                    0.0
                } else {
                    f64::INFINITY
                };
                if clearance > 0.0 {
                    return match (sd >= 0.0, exact) {
                        (false, _) => Some(Hit { depth: -sd + s.inner, surface, inside: true }),
                        (true, false) => None,
                        (true, true) => Some(Hit { depth: -clearance, surface, inside: false }),
                    };
                }
                // A check needs no deeper point than one beyond every allowance; a yes/no
                // check stops at the first one found.
                let beyond = self.config.pad_allowance.max(tol);
                let enough = (want == Depth::None).then_some(beyond);
                let (mut depth, mut at) = self.deepest_probe(s, world, (sd, center), enough);
                if !exact && depth > beyond {
                    return crossing((depth, at));
                }
                if exact {
                    if let Some(deeper) = self.deepest_triangle(s, world, &at_pose, depth, None, false) {
                        (depth, at) = deeper;
                    }
                } else if let Some(deeper) = self.deepest_triangle(s, world, &at_pose, depth.max(tol), enough, true) {
                    (depth, at) = deeper;
                }
                crossing((depth, at))
            }
        }
    }

    /// The tolerance for link `link` and, for a pad link, its assigned contact point.
    fn allowance(&self, link: usize, grasp: &Grasp, configuration: &HandConfiguration) -> Vec<Point3<f64>> {
        configuration
            .assignment
            .iter()
            .enumerate()
            .filter(|&(_, &finger)| self.pad_links.get(finger) == Some(&link))
            .filter_map(|(contact, _)| grasp.contacts().get(contact).map(|c| c.point()))
            .collect()
    }

    fn judge(
        &self,
        s: &LinkShape,
        hit: Hit,
        grasp: &Grasp,
        configuration: &HandConfiguration,
    ) -> (f64, Option<Collision>) {
        let name = &self.hand.model.links()[s.link].name;
        let contacts = self.allowance(s.link, grasp, configuration);
        let at_contact = contacts.iter().any(|c| (c - hit.surface).norm() <= self.config.pad_reach);
        let allowed = if at_contact && !hit.inside {
            self.config.pad_allowance.max(self.config.penetration_tolerance)
        } else {
            self.config.penetration_tolerance
        };
        let collision = (hit.depth > allowed).then(|| Collision {
            link: name.clone(),
            depth: hit.depth,
            kind: if hit.inside { CollisionKind::Inside } else { CollisionKind::Penetration },
        });
        (allowed, collision)
    }

    /// A capsule's verdict, piece by piece. The parts of its axis within
    /// `pad_reach` + its radius of an assigned contact may sink `pad_allowance`, the rest
    /// `penetration_tolerance`; the piece that sinks deeper than it may is the collision,
    /// with its own depth. Returns the allowance that applied and the collision.
    ///
    /// Most pieces are settled by cheap bounded distance queries (see
    /// [`Self::probe_piece`]); the others go to the exact segment–mesh test of
    /// [`Self::segment_hit`].
    fn capsule_verdict(
        &self,
        s: &LinkShape,
        world: &Isometry3<f64>,
        (half, radius): (f64, f64),
        contacts: &[Point3<f64>],
        depth: bool,
    ) -> (f64, Option<Collision>) {
        let tol = self.config.penetration_tolerance;
        let pad = self.config.pad_allowance.max(tol);
        let link = || self.hand.model.links()[s.link].name.clone();
        let center = world * s.center;
        if self.object.box_distance(&center) > s.bound + tol {
            return (tol, None);
        }
        let sd = self.object.signed_distance(&center);
        if sd > s.bound + tol {
            return (tol, None);
        }
        if sd < -s.bound {
            return (tol, Some(Collision { link: link(), depth: -sd + radius, kind: CollisionKind::Inside }));
        }
        let (a, b) = (world * Point3::new(0.0, 0.0, -half), world * Point3::new(0.0, 0.0, half));
        let axis = b - a;
        // Where the axis enters and leaves each contact's ball; the centre is a cut too,
        // the pieces being settled outward from it.
        let reach = self.config.pad_reach + radius;
        let mut cuts = vec![0.0, 0.5, 1.0];
        for c in contacts {
            let (aa, bb, cc) = (axis.norm_squared(), 2.0 * axis.dot(&(a - c)), (a - c).norm_squared() - reach * reach);
            let disc = bb * bb - 4.0 * aa * cc;
            if aa > 0.0 && disc > 0.0 {
                let root = disc.sqrt();
                let roots = [(-bb - root) / (2.0 * aa), (-bb + root) / (2.0 * aa)];
                cuts.extend(roots.into_iter().filter(|t| *t > 0.0 && *t < 1.0));
            }
        }
        cuts.sort_by(f64::total_cmp);
        let centre = cuts.iter().position(|&t| t == 0.5).unwrap_or(0);
        // (near end, far end) of each piece, in order away from the centre.
        let pieces = (centre..cuts.len() - 1)
            .map(|i| (cuts[i], cuts[i + 1]))
            .chain((1..=centre).rev().map(|i| (cuts[i], cuts[i - 1])));
        let mut widest = tol;
        let mut outside = sd >= 0.0;
        for (t0, t1) in pieces {
            let mid = a + axis * (0.5 * (t0 + t1));
            let allowed = if contacts.iter().any(|c| (mid - c).norm() <= reach) { pad } else { tol };
            widest = widest.max(allowed);
            let (near, far) = (a + axis * t0, a + axis * t1);
            // Every piece settled so far lies outside the surface, so `near` does.
            if outside {
                match self.probe_piece(near, far, radius, allowed) {
                    Piece::Clear => continue,
                    Piece::Collides(depth_at_least) if !depth => {
                        let kind = CollisionKind::Penetration;
                        return (allowed, Some(Collision { link: link(), depth: depth_at_least, kind }));
                    }
                    _ => {}
                }
            }
            outside = false;
            if let Some(hit) = self.segment_hit(near, far, radius, self.object.signed_distance(&near)) {
                let allowed = if hit.inside { tol } else { allowed };
                if hit.depth > allowed {
                    let kind = if hit.inside { CollisionKind::Inside } else { CollisionKind::Penetration };
                    return (allowed, Some(Collision { link: link(), depth: hit.depth, kind }));
                }
            }
        }
        (widest, None)
    }

    /// Settles a capsule piece of radius `radius` whose axis runs from `near` (outside
    /// the surface) to `far`, against a depth of `allowed`.
    ///
    /// The axis must stay `m = radius − allowed` from the surface. Probes spaced
    /// `δ ≤ min(radius / 2, m)` apart each ask whether the surface is within `m + δ/2`
    /// (a query that parry's BVH prunes hard): when it is not, every axis point within
    /// `δ/2` of the probe is at least `m` away, and the probe is outside because its
    /// neighbour toward `near` is and the surface is farther than `δ` from it. A probe
    /// closer than `m` proves a collision.
    fn probe_piece(&self, near: Point3<f64>, far: Point3<f64>, radius: f64, allowed: f64) -> Piece {
        let m = radius - allowed;
        if m <= 0.0 {
            return Piece::Unsure;
        }
        let length = (far - near).norm();
        let n = (length / (0.5 * radius).min(m)).ceil().max(1.0);
        let step = length / n;
        let within = m + 0.5 * step;
        let mut verdict = Piece::Clear;
        for j in 0..=n as usize {
            let probe = near + (far - near) * (j as f64 / n);
            match self.object.closest_within(&probe, within) {
                None => {}
                Some((_, _, sd)) if sd < m => return Piece::Collides(radius - sd),
                Some(_) => verdict = Piece::Unsure,
            }
        }
        verdict
    }

    /// One posed shape's depth (for [`Depth::Report`]; `-inf` when clear by more than its
    /// bounding radius, or not computed), the allowance that applied, and its collision.
    fn verdict(
        &self,
        s: &LinkShape,
        world: &Isometry3<f64>,
        grasp: &Grasp,
        configuration: &HandConfiguration,
        want: Depth,
    ) -> (f64, f64, Option<Collision>) {
        let far = f64::NEG_INFINITY;
        let exact = want == Depth::Report;
        let (depth, allowed, collision) = if let Core::Capsule { half, radius } = s.core {
            let contacts = self.allowance(s.link, grasp, configuration);
            let (allowed, collision) = self.capsule_verdict(s, world, (half, radius), &contacts, want != Depth::None);
            let depth = if exact { self.shape_hit(s, world, Depth::Report).map_or(far, |h| h.depth) } else { far };
            (depth, allowed, collision)
        } else {
            match self.shape_hit(s, world, want) {
                Some(hit) => {
                    let (allowed, collision) = self.judge(s, hit, grasp, configuration);
                    (hit.depth, allowed, collision)
                }
                None => (far, self.config.penetration_tolerance, None),
            }
        };
        match (collision, self.below_table(s, world)) {
            (None, Some(below)) => {
                let link = self.hand.model.links()[s.link].name.clone();
                let tol = self.config.penetration_tolerance;
                (depth, tol, Some(Collision { link, depth: below, kind: CollisionKind::BelowTable }))
            }
            (collision, _) => (depth, allowed, collision),
        }
    }

    /// How far a posed shape reaches below the table, when by more than the penetration
    /// tolerance: the table height less the lowest point of the shape (its support point
    /// along −z).
    fn below_table(&self, s: &LinkShape, world: &Isometry3<f64>) -> Option<f64> {
        let table = self.config.table?;
        let lowest = s.support().support_point(&pose(world), -Vector::Z).z;
        let below = table - lowest;
        (below > self.config.penetration_tolerance).then_some(below)
    }

    /// The links' poses; a palm pose with a NaN or an infinity is an error (every
    /// distance to it would be NaN, which compares as clear).
    fn poses(&self, configuration: &HandConfiguration) -> Result<Vec<Isometry3<f64>>, Error> {
        let palm = &configuration.object_from_palm;
        if let Some(&value) = palm.translation.vector.iter().chain(palm.rotation.coords.iter()).find(|x| !x.is_finite())
        {
            return Err(hand_kinematics::Error::NonFinite { what: "palm pose".into(), value }.into());
        }
        Ok(self.hand.model.forward(&configuration.joints)?)
    }

    /// Every link's depth and verdict, object and (if enabled) self-collision.
    pub fn report(&self, grasp: &Grasp, configuration: &HandConfiguration) -> Result<Vec<LinkReport>, Error> {
        let poses = self.poses(configuration)?;
        let palm = &configuration.object_from_palm;
        let mut reports: Vec<LinkReport> = Vec::new();
        for s in &self.shapes {
            let world = self.shape_pose(&poses, palm, s);
            let (depth, allowed, collision) = self.verdict(s, &world, grasp, configuration, Depth::Report);
            let name = &self.hand.model.links()[s.link].name;
            match reports.iter_mut().find(|r| &r.link == name) {
                Some(r) if depth > r.depth || (collision.is_some() && r.collision.is_none()) => {
                    r.depth = r.depth.max(depth);
                    if r.collision.is_none() {
                        r.collision = collision;
                        r.allowed = allowed;
                    }
                }
                Some(_) => {}
                None => reports.push(LinkReport { link: name.clone(), depth, allowed, collision }),
            }
        }
        for c in self.self_collisions(&poses, palm) {
            if let Some(r) = reports.iter_mut().find(|r| r.link == c.link)
                && r.collision.is_none()
            {
                r.collision = Some(c);
            }
        }
        Ok(reports)
    }

    /// The first collision found, or `Ok(None)` when the configuration is clear.
    pub fn first_collision(
        &self,
        grasp: &Grasp,
        configuration: &HandConfiguration,
    ) -> Result<Option<Collision>, Error> {
        let poses = self.poses(configuration)?;
        let palm = &configuration.object_from_palm;
        for s in &self.shapes {
            let world = self.shape_pose(&poses, palm, s);
            if let (_, _, Some(c)) = self.verdict(s, &world, grasp, configuration, Depth::Collision) {
                return Ok(Some(c));
            }
        }
        Ok(self.self_collisions(&poses, palm).next())
    }

    /// Whether the shapes on the links `l` with `links[l]` true are clear of the object
    /// (no self-collision test): for checking a hand part by part, e.g. one finger while
    /// a generator places it. `configuration.assignment` names the finger of each contact
    /// of `grasp`, as in [`CollisionChecker::check`]. The same verdict as
    /// [`Self::first_collision`] on those shapes, faster where a link collides: no depth
    /// is computed for it.
    pub fn is_clear_on(&self, grasp: &Grasp, configuration: &HandConfiguration, links: &[bool]) -> Result<bool, Error> {
        let poses = self.poses(configuration)?;
        let palm = &configuration.object_from_palm;
        for s in self.shapes.iter().filter(|s| links.get(s.link).copied().unwrap_or(false)) {
            let world = self.shape_pose(&poses, palm, s);
            if let (_, _, Some(_)) = self.verdict(s, &world, grasp, configuration, Depth::None) {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The overlaps of non-adjacent links beyond the tolerance (none unless enabled).
    fn self_collisions<'a>(
        &'a self,
        poses: &'a [Isometry3<f64>],
        palm: &'a Isometry3<f64>,
    ) -> impl Iterator<Item = Collision> + 'a {
        let links = self.hand.model.links();
        self.self_pairs.iter().filter_map(move |&(i, j)| {
            let depth = self.shape_overlap(poses, palm, i, j)?;
            (depth > self.config.penetration_tolerance).then(|| Collision {
                link: links[self.shapes[i].link].name.clone(),
                depth,
                kind: CollisionKind::SelfCollision { other: links[self.shapes[j].link].name.clone() },
            })
        })
    }
}

impl CollisionChecker for Checker {
    fn check(&self, grasp: &Grasp, configuration: &HandConfiguration) -> Result<(), Collision> {
        match self.first_collision(grasp, configuration) {
            Ok(None) => Ok(()),
            Ok(Some(c)) => Err(c),
            Err(e) => Err(Collision {
                link: self.hand.model.links()[self.hand.model.root()].name.clone(),
                depth: 0.0,
                kind: CollisionKind::InvalidConfiguration { detail: e.to_string() },
            }),
        }
    }
}

#[cfg(test)]
mod tests;
