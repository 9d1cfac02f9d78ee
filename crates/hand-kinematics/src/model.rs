//! A hand's kinematic tree from URDF: links, joints with limits and mimic couplings,
//! collision and visual geometry, validated on load.

use crate::Error;
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The joint types a hand may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis within limits, in rad.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis within limits, in m.
    Prismatic,
    /// No motion.
    Fixed,
}

/// A mimic coupling: `q = multiplier · q_target + offset` (URDF defaults 1 and 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// The joint followed (an index into [`HandModel::joints`]).
    pub joint: usize,
    /// Dimensionless for like joint types.
    pub multiplier: f64,
    /// In rad or m.
    pub offset: f64,
}

/// One joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Child joint frame in the parent link frame at `q = 0`.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower limit (rad or m); `-∞` for continuous joints.
    pub lower: f64,
    /// Upper limit (rad or m); `+∞` for continuous joints.
    pub upper: f64,
    /// The coupling, for a mimic joint.
    pub mimic: Option<Mimic>,
    /// Index into the independent joint vector, for a movable joint that is not a mimic.
    pub dof: Option<usize>,
}

/// A collision or visual shape in its link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The geometry.
    pub geometry: Geometry,
}

/// URDF geometry, in m.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box with these full side lengths.
    Box { size: [f64; 3] },
    /// A cylinder along z.
    Cylinder { radius: f64, length: f64 },
    /// A capsule along z: `length` between the centres of its end spheres.
    Capsule { radius: f64, length: f64 },
    /// A sphere.
    Sphere { radius: f64 },
    /// A mesh file, resolved against the URDF's folder, with per-axis scale.
    Mesh { path: PathBuf, scale: [f64; 3] },
}

/// One link.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// The joint whose child this link is; `None` for the root.
    pub parent_joint: Option<usize>,
    /// Collision shapes.
    pub collision: Vec<Shape>,
    /// Visual shapes.
    pub visual: Vec<Shape>,
}

/// A validated kinematic tree.
#[derive(Debug, Clone, PartialEq)]
pub struct HandModel {
    name: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
    root: usize,
    order: Vec<usize>,
    dofs: Vec<usize>,
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [r, pi, y] = p.rpy.0;
    Isometry3::from_parts(Translation3::from(Vector3::from(p.xyz.0)), UnitQuaternion::from_euler_angles(r, pi, y))
}

/// Resolves a URDF mesh reference against the URDF's folder: `package://NAME/rest` is
/// looked up as `rest` in the folder and its ancestors, `file://` paths and relative
/// paths directly.
pub fn resolve_mesh_path(filename: &str, base: &Path) -> PathBuf {
    if let Some(rest) = filename.strip_prefix("package://") {
        let rest = rest.split_once('/').map_or(rest, |(_, r)| r);
        let mut dir = Some(base);
        while let Some(d) = dir {
            let candidate = d.join(rest);
            if candidate.exists() {
                return candidate;
            }
            dir = d.parent();
        }
        return base.join(rest);
    }
    let path = filename.strip_prefix("file://").unwrap_or(filename);
    let p = Path::new(path);
    if p.is_absolute() { p.to_path_buf() } else { base.join(p) }
}

fn finite(what: String, values: &[f64]) -> Result<(), Error> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(Error::NonFinite { what, value }),
        None => Ok(()),
    }
}

/// The largest length a hand file may give, in m: a link offset, a collision shape's
/// size, a prismatic joint's travel or a fingertip's offset. Hands are well under a
/// metre; a file with kilometre offsets has the wrong unit or a typo, and with lengths
/// near f64's range, forward kinematics and the IK's squared distances overflow.
pub const MAX_LENGTH: f64 = 100.0;

/// `values` are finite and within ±[`MAX_LENGTH`] (m).
pub(crate) fn length(what: String, values: &[f64]) -> Result<(), Error> {
    finite(what.clone(), values)?;
    match values.iter().find(|x| x.abs() > MAX_LENGTH) {
        Some(&value) => Err(Error::TooLong { what, value }),
        None => Ok(()),
    }
}

fn geometry(g: &urdf_rs::Geometry, base: &Path, link: &str) -> Result<Geometry, Error> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(Error::BadGeometry { link: link.to_string(), what: what.to_string(), value: v })
        }
    };
    // A size, in m (a mesh's scale is a ratio and only has to be positive).
    let extent = |what: &str, v: f64| {
        let v = positive(what, v)?;
        if v > MAX_LENGTH { Err(Error::TooLong { what: format!("link {link:?}: {what}"), value: v }) } else { Ok(v) }
    };
    Ok(match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box {
            size: [extent("box size", size.0[0])?, extent("box size", size.0[1])?, extent("box size", size.0[2])?],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Geometry::Cylinder { radius: extent("radius", *radius)?, length: extent("length", *length)? }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            Geometry::Capsule { radius: extent("radius", *radius)?, length: extent("length", *length)? }
        }
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: extent("radius", *radius)? },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let s = scale.as_ref().map_or([1.0; 3], |v| v.0);
            for v in s {
                positive("mesh scale", v)?;
            }
            Geometry::Mesh { path: resolve_mesh_path(filename, base), scale: s }
        }
    })
}

impl HandModel {
    /// Reads and validates a URDF file; mesh paths resolve against its folder.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.display().to_string(), source })?;
        Self::from_urdf_str(&text, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses and validates URDF text; mesh paths resolve against `base`.
    pub fn from_urdf_str(text: &str, base: &Path) -> Result<Self, Error> {
        let robot = urdf_rs::read_from_string(text)?;
        let mut link_index = HashMap::new();
        let mut links = Vec::new();
        for l in &robot.links {
            if link_index.insert(l.name.clone(), links.len()).is_some() {
                return Err(Error::DuplicateLink { name: l.name.clone() });
            }
            let shapes = |items: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)>| -> Result<Vec<Shape>, Error> {
                items
                    .into_iter()
                    .map(|(o, g)| Ok(Shape { origin: pose(o), geometry: geometry(g, base, &l.name)? }))
                    .collect()
            };
            links.push(Link {
                name: l.name.clone(),
                parent_joint: None,
                collision: shapes(l.collision.iter().map(|c| (&c.origin, &c.geometry)).collect())?,
                visual: shapes(l.visual.iter().map(|v| (&v.origin, &v.geometry)).collect())?,
            });
        }
        let mut joint_index = HashMap::new();
        let mut joints = Vec::new();
        for j in &robot.joints {
            if joint_index.insert(j.name.clone(), joints.len()).is_some() {
                return Err(Error::DuplicateJoint { name: j.name.clone() });
            }
            let kind = match &j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                other => {
                    return Err(Error::UnsupportedJoint {
                        name: j.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    });
                }
            };
            let find = |name: &str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| Error::UnknownLink { joint: j.name.clone(), link: name.to_string() })
            };
            let (parent, child) = (find(&j.parent.link)?, find(&j.child.link)?);
            finite(format!("joint {} origin", j.name), &j.origin.rpy.0)?;
            length(format!("joint {} origin", j.name), &j.origin.xyz.0)?;
            finite(format!("joint {} axis", j.name), &j.axis.xyz.0)?;
            let axis = Vector3::from(j.axis.xyz.0);
            let axis = if kind == JointKind::Fixed {
                Unit::new_normalize(if axis.norm() > 0.0 { axis } else { Vector3::x() })
            } else {
                Unit::try_new(axis, 1e-9).ok_or_else(|| Error::ZeroAxis { joint: j.name.clone() })?
            };
            let (lower, upper) = match kind {
                JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                JointKind::Fixed => (0.0, 0.0),
                _ => {
                    let (lo, hi) = (j.limit.lower, j.limit.upper);
                    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                        return Err(Error::BadLimits { joint: j.name.clone(), lower: lo, upper: hi });
                    }
                    if kind == JointKind::Prismatic {
                        length(format!("joint {} limit", j.name), &[lo, hi])?;
                    }
                    (lo, hi)
                }
            };
            if links[child].parent_joint.is_some() {
                return Err(Error::MultipleParents { link: links[child].name.clone() });
            }
            links[child].parent_joint = Some(joints.len());
            joints.push(Joint {
                name: j.name.clone(),
                kind,
                parent,
                child,
                origin: pose(&j.origin),
                axis,
                lower,
                upper,
                mimic: None,
                dof: None,
            });
        }
        // Mimics, after every joint is known.
        for (i, j) in robot.joints.iter().enumerate() {
            if let Some(m) = &j.mimic {
                let target = *joint_index.get(&m.joint).ok_or_else(|| Error::UnknownJoint {
                    name: m.joint.clone(),
                    context: format!("mimic of joint {}", j.name),
                })?;
                let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
                finite(format!("joint {} mimic", j.name), &[multiplier, offset])?;
                if joints[i].kind != JointKind::Fixed {
                    joints[i].mimic = Some(Mimic { joint: target, multiplier, offset });
                }
            }
        }
        for i in 0..joints.len() {
            // Follow mimic chains to an independent joint; a loop is an error.
            let mut seen = vec![i];
            let mut k = i;
            while let Some(m) = joints[k].mimic {
                if seen.contains(&m.joint) {
                    return Err(Error::MimicCycle { joint: joints[i].name.clone() });
                }
                if joints[m.joint].kind == JointKind::Fixed {
                    return Err(Error::UnknownJoint {
                        name: joints[m.joint].name.clone(),
                        context: format!("mimic of joint {} targets a fixed joint", joints[k].name),
                    });
                }
                seen.push(m.joint);
                k = m.joint;
            }
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&l| links[l].parent_joint.is_none()).collect();
        let root = match roots[..] {
            [r] => r,
            [] => return Err(Error::NoRoot),
            _ => return Err(Error::MultipleRoots { roots: roots.iter().map(|&r| links[r].name.clone()).collect() }),
        };
        // Topological order from the root; a link not reached lies on a cycle.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (i, j) in joints.iter().enumerate() {
            children[j.parent].push(i);
        }
        let mut order = Vec::with_capacity(joints.len());
        let mut reached = vec![false; links.len()];
        reached[root] = true;
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            for &j in &children[l] {
                order.push(j);
                reached[joints[j].child] = true;
                stack.push(joints[j].child);
            }
        }
        if let Some(l) = (0..links.len()).find(|&l| !reached[l]) {
            return Err(Error::Cycle { link: links[l].name.clone() });
        }
        let mut dofs = Vec::new();
        for &j in &order {
            if joints[j].kind != JointKind::Fixed && joints[j].mimic.is_none() {
                joints[j].dof = Some(dofs.len());
                dofs.push(j);
            }
        }
        Ok(Self { name: robot.name, links, joints, root, order, dofs })
    }

    /// The robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The links.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The joints.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The root link.
    pub fn root(&self) -> usize {
        self.root
    }

    /// The independent joints, in the order of the joint vector.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// The number of independent joints.
    pub fn n_dofs(&self) -> usize {
        self.dofs.len()
    }

    /// The joints between `link` and the root, `link`'s own parent joint first.
    pub fn joints_above(&self, mut link: usize) -> Vec<usize> {
        let mut joints = Vec::new();
        while let Some(j) = self.links.get(link).and_then(|l| l.parent_joint) {
            joints.push(j);
            link = self.joints[j].parent;
        }
        joints
    }

    /// Links without children: fingertip candidates.
    pub fn leaf_links(&self) -> Vec<usize> {
        (0..self.links.len()).filter(|&l| !self.joints.iter().any(|j| j.parent == l)).collect()
    }

    /// The index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Result<usize, Error> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| Error::UnknownLink { joint: String::new(), link: name.to_string() })
    }

    /// The index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize, Error> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownJoint { name: name.to_string(), context: "no such joint".into() })
    }

    /// Every joint's value from the independent joint vector `q` (mimics applied).
    pub fn joint_values(&self, q: &[f64]) -> Result<Vec<f64>, Error> {
        if q.len() != self.dofs.len() {
            return Err(Error::JointCount { expected: self.dofs.len(), got: q.len() });
        }
        finite("joint vector".into(), q)?;
        Ok((0..self.joints.len()).map(|j| self.value_of(j, q)).collect())
    }

    /// The lower and upper limits of the independent joints.
    pub fn limits(&self) -> Vec<(f64, f64)> {
        self.dofs.iter().map(|&j| (self.joints[j].lower, self.joints[j].upper)).collect()
    }

    /// A joint vector drawn uniformly within the limits (continuous joints in [−π, π)).
    pub fn random_configuration(&self, rng: &mut impl rand::Rng) -> Vec<f64> {
        use rand::RngExt;
        self.limits()
            .iter()
            .map(|&(lo, hi)| {
                if lo.is_finite() && hi.is_finite() {
                    rng.random_range(lo..=hi)
                } else {
                    rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
                }
            })
            .collect()
    }

    /// Does `q` respect every joint's limits, mimics included, to within `tolerance`?
    pub fn within_limits(&self, q: &[f64], tolerance: f64) -> Result<bool, Error> {
        let v = self.joint_values(q)?;
        Ok(self
            .joints
            .iter()
            .zip(&v)
            .all(|(j, &x)| j.kind == JointKind::Fixed || (x >= j.lower - tolerance && x <= j.upper + tolerance)))
    }

    /// The pose of every link in the root frame, for independent joint values `q`.
    pub fn forward(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>, Error> {
        let v = self.joint_values(q)?;
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        for &j in &self.order {
            let joint = &self.joints[j];
            let motion = match joint.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&joint.axis, v[j]))
                }
                JointKind::Prismatic => Isometry3::from_parts(
                    Translation3::from(joint.axis.into_inner() * v[j]),
                    UnitQuaternion::identity(),
                ),
                JointKind::Fixed => Isometry3::identity(),
            };
            poses[joint.child] = poses[joint.parent] * joint.origin * motion;
        }
        Ok(poses)
    }

    /// Brings the pose of `link` and of its ancestors in `poses` (from
    /// [`forward`](Self::forward)) up to date for the independent joint values `q`,
    /// leaving every other link as it was: for a motion of one finger's joints, the
    /// fingertip's pose at a fraction of a full pass.
    pub fn update_chain(&self, q: &[f64], poses: &mut [Isometry3<f64>], link: usize) -> Result<(), Error> {
        if q.len() != self.dofs.len() {
            return Err(Error::JointCount { expected: self.dofs.len(), got: q.len() });
        }
        if poses.len() != self.links.len() || link >= self.links.len() {
            return Err(Error::PoseCount { links: self.links.len(), poses: poses.len(), link });
        }
        let mut path = [0usize; 32];
        let (mut n, mut l) = (0, link);
        while let Some(j) = self.links[l].parent_joint {
            if n == path.len() {
                // A chain this deep: the full pass.
                let all = self.forward(q)?;
                poses.copy_from_slice(&all);
                return Ok(());
            }
            path[n] = j;
            n += 1;
            l = self.joints[j].parent;
        }
        for &j in path[..n].iter().rev() {
            let joint = &self.joints[j];
            let x = self.value_of(j, q);
            if !x.is_finite() {
                return Err(Error::NonFinite { what: "joint vector".into(), value: x });
            }
            let motion = match joint.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&joint.axis, x))
                }
                JointKind::Prismatic => {
                    Isometry3::from_parts(Translation3::from(joint.axis.into_inner() * x), UnitQuaternion::identity())
                }
                JointKind::Fixed => Isometry3::identity(),
            };
            poses[joint.child] = poses[joint.parent] * joint.origin * motion;
        }
        Ok(())
    }

    /// Joint `j`'s value from the independent joint vector (mimics applied).
    fn value_of(&self, j: usize, q: &[f64]) -> f64 {
        match (self.joints[j].kind, self.joints[j].mimic, self.joints[j].dof) {
            (JointKind::Fixed, _, _) => 0.0,
            (_, Some(m), _) => m.multiplier * self.value_of(m.joint, q) + m.offset,
            (_, None, Some(d)) => q[d],
            (_, None, None) => 0.0,
        }
    }

    /// The 6 × n Jacobian of a point fixed on `link` (given in the link frame) in the root
    /// frame: rows 0–2 the point's linear velocity, rows 3–5 the link's angular velocity,
    /// per unit rate of each independent joint (mimic couplings included).
    pub fn jacobian(&self, q: &[f64], link: usize, point: &Vector3<f64>) -> Result<nalgebra::DMatrix<f64>, Error> {
        Ok(self.jacobian_at(&self.forward(q)?, link, point))
    }

    /// [`jacobian`](Self::jacobian) from link poses already computed by
    /// [`forward`](Self::forward), so that several points share one FK pass.
    pub fn jacobian_at(&self, poses: &[Isometry3<f64>], link: usize, point: &Vector3<f64>) -> nalgebra::DMatrix<f64> {
        let p = poses[link] * nalgebra::Point3::from(*point);
        let mut jac = nalgebra::DMatrix::zeros(6, self.dofs.len());
        let mut l = link;
        while let Some(j) = self.links[l].parent_joint {
            let joint = &self.joints[j];
            if joint.kind != JointKind::Fixed {
                // The joint frame is the child's frame at the joint value.
                let frame = poses[joint.child];
                let axis = frame.rotation * joint.axis.into_inner();
                let (lin, ang) = match joint.kind {
                    JointKind::Prismatic => (axis, Vector3::zeros()),
                    _ => (axis.cross(&(p - frame.translation.vector).coords), axis),
                };
                // d q_joint / d q_dof through the mimic chain.
                let (dof, gain) = self.driver(j);
                for r in 0..3 {
                    jac[(r, dof)] += gain * lin[r];
                    jac[(r + 3, dof)] += gain * ang[r];
                }
            }
            l = joint.parent;
        }
        jac
    }

    /// The independent joint driving joint `j`, and the product of mimic multipliers.
    fn driver(&self, mut j: usize) -> (usize, f64) {
        let mut gain = 1.0;
        while let Some(m) = self.joints[j].mimic {
            gain *= m.multiplier;
            j = m.joint;
        }
        (self.joints[j].dof.expect("an independent movable joint"), gain)
    }
}
