//! Human-like grasps, one per object (`objects/<name>.human.json`), in the contact form
//! of `grasp quality`'s input, with the Cutkosky grasp type and why each contact is where
//! it is.

use crate::Error;
use grasp::{Contact, Grasp};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One contact of a human-like grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HumanContact {
    /// The point on the surface, in m, in the object frame.
    pub point: [f64; 3],
    /// The outward surface normal there.
    pub normal: [f64; 3],
    /// The finger, e.g. "thumb".
    pub finger: String,
    /// Why the contact is there.
    pub why: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Contacts {
    contacts: Vec<HumanContact>,
}

/// A human-like grasp file: readable by `grasp quality --input` as it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HumanGrasp {
    /// The object's name.
    pub object: String,
    /// The grasp type in Cutkosky's taxonomy, e.g. "four-finger precision (prismatic)".
    pub grasp_type: String,
    /// Where the type sits in the taxonomy.
    pub taxonomy: String,
    /// The friction coefficient the file is meant for.
    pub mu: f64,
    grasps: Vec<Contacts>,
}

impl HumanGrasp {
    /// A human grasp from its contacts.
    pub fn new(object: &str, grasp_type: &str, taxonomy: &str, mu: f64, contacts: Vec<HumanContact>) -> Self {
        Self {
            object: object.into(),
            grasp_type: grasp_type.into(),
            taxonomy: taxonomy.into(),
            mu,
            grasps: vec![Contacts { contacts }],
        }
    }

    /// Reads a file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(crate::io(path))?;
        let h: Self = serde_json::from_str(&text)
            .map_err(|e| Error::Parse { path: path.display().to_string(), message: e.to_string() })?;
        if h.grasps.len() != 1 {
            return Err(Error::Parse {
                path: path.display().to_string(),
                message: format!("a human grasp file holds one grasp, found {}", h.grasps.len()),
            });
        }
        h.grasp().map_err(|e| Error::Parse { path: path.display().to_string(), message: e.to_string() })?;
        Ok(h)
    }

    /// The contacts.
    pub fn contacts(&self) -> &[HumanContact] {
        &self.grasps[0].contacts
    }

    /// The grasp, validated.
    pub fn grasp(&self) -> Result<Grasp, Error> {
        let err = |e: grasp::Error| Error::Parse { path: self.object.clone(), message: e.to_string() };
        let contacts =
            self.contacts().iter().map(|c| Contact::new(c.point, c.normal)).collect::<Result<_, _>>().map_err(err)?;
        Grasp::new(contacts).map_err(err)
    }

    /// The JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("serialisable") + "\n"
    }
}

/// The hits of a ray with the mesh: (distance along the ray, triangle), by
/// Möller–Trumbore over every triangle (an offline tool: a few thousand triangles).
fn ray_hits(mesh: &object::Mesh, origin: nalgebra::Point3<f64>, dir: nalgebra::Vector3<f64>) -> Vec<(f64, usize)> {
    let mut hits = Vec::new();
    for t in 0..mesh.triangles().len() {
        let [a, b, c] = mesh.corners(t);
        let (e1, e2) = (b - a, c - a);
        let p = dir.cross(&e2);
        let det = e1.dot(&p);
        if det.abs() < 1e-15 {
            continue;
        }
        let s = origin - a;
        let u = s.dot(&p) / det;
        let q = s.cross(&e1);
        let v = dir.dot(&q) / det;
        if !(0.0..=1.0).contains(&u) || v < 0.0 || u + v > 1.0 {
            continue;
        }
        let dist = e2.dot(&q) / det;
        if dist > 0.0 {
            hits.push((dist, t));
        }
    }
    hits
}

fn hit_point(
    mesh: &object::Mesh,
    origin: nalgebra::Point3<f64>,
    dir: nalgebra::Vector3<f64>,
    (dist, t): (f64, usize),
) -> ([f64; 3], [f64; 3]) {
    let point = origin + dir * dist;
    let normal = mesh.area_normal(t).normalize();
    ([point.x, point.y, point.z], [normal.x, normal.y, normal.z])
}

/// Where a ray from the point `(0, 0, z)` on the object's axis, along the horizontal
/// azimuth `azimuth` (rad from +x), leaves the mesh for the last time: the point on the
/// outer surface and that triangle's outward normal. `None` when the ray misses.
pub fn place_on_axis_ray(mesh: &object::Mesh, azimuth: f64, z: f64) -> Option<([f64; 3], [f64; 3])> {
    let origin = nalgebra::Point3::new(0.0, 0.0, z);
    let dir = nalgebra::Vector3::new(azimuth.cos(), azimuth.sin(), 0.0);
    // The first triangle of the farthest hit: a ray through an edge keeps one normal.
    let last = ray_hits(mesh, origin, dir).into_iter().reduce(|a, b| if b.0 > a.0 { b } else { a })?;
    Some(hit_point(mesh, origin, dir, last))
}

/// Where a vertical ray from below, at distance `radius` from the axis along `azimuth`,
/// first meets the mesh: a point on the object's underside and its outward normal.
pub fn place_from_below(mesh: &object::Mesh, azimuth: f64, radius: f64) -> Option<([f64; 3], [f64; 3])> {
    let origin = nalgebra::Point3::new(radius * azimuth.cos(), radius * azimuth.sin(), -1.0);
    let dir = nalgebra::Vector3::z();
    let first = ray_hits(mesh, origin, dir).into_iter().min_by(|a, b| a.0.total_cmp(&b.0))?;
    Some(hit_point(mesh, origin, dir, first))
}

/// Places one contact of a spec: a non-negative `z` is a side contact by
/// [`place_on_axis_ray`]; a negative one is a contact on the underside, `−z` from the
/// axis, by [`place_from_below`].
pub fn place(mesh: &object::Mesh, azimuth_deg: f64, z: f64) -> Option<([f64; 3], [f64; 3])> {
    if z >= 0.0 {
        place_on_axis_ray(mesh, azimuth_deg.to_radians(), z)
    } else {
        place_from_below(mesh, azimuth_deg.to_radians(), -z)
    }
}

/// The bundled objects' human-like grasps: (object, grasp type, taxonomy, contacts as
/// (finger, azimuth in degrees, height in m — negative: on the underside at that
/// distance from the axis — and why)).
#[allow(clippy::type_complexity)]
pub fn bundled_specs() -> Vec<(&'static str, &'static str, &'static str, Vec<(&'static str, f64, f64, &'static str)>)> {
    const PRISMATIC: &str = "Cutkosky (1989): precision → prismatic → thumb–3 finger";
    const OPPOSE: &str = "opposes the three fingers across the object";
    vec![
        (
            "sphere",
            "four-finger precision sphere",
            "Cutkosky (1989): precision → circular → sphere (4-finger precision)",
            vec![
                ("thumb", 180.0, 0.040, "on the equator, opposing the middle finger"),
                ("index", 50.0, 0.048, "spread 50° from the middle finger and a little above, as the fingers fan out"),
                ("middle", 0.0, 0.040, "on the equator, opposite the thumb"),
                ("ring", -50.0, 0.032, "spread 50° the other way and a little below"),
            ],
        ),
        (
            "cube",
            "four-finger precision, prismatic",
            PRISMATIC,
            vec![
                ("thumb", 180.0, 0.030, "centre of the −x face, opposing the fingers"),
                ("index", 10.0, 0.050, "upper part of the +x face, the fingers stacked vertically"),
                ("middle", 0.0, 0.030, "centre of the +x face, opposite the thumb"),
                ("ring", -10.0, 0.010, "lower part of the +x face"),
            ],
        ),
        (
            "cylinder",
            "four-finger precision, prismatic",
            PRISMATIC,
            vec![
                ("thumb", 180.0, 0.050, OPPOSE),
                ("index", 25.0, 0.070, "2 cm above the middle finger, wrapped 25° round the side"),
                ("middle", 0.0, 0.050, "half height, opposite the thumb"),
                ("ring", -25.0, 0.030, "2 cm below the middle finger, 25° round the other way"),
            ],
        ),
        (
            "cone",
            "four-finger precision, thumb underneath",
            "Cutkosky (1989): precision → circular → tripod, with the thumb moved under the base: at μ = 0.5 the cone's 26.6° slope equals the friction angle, so a tripod from the side is only marginally force closure",
            vec![
                ("thumb", 0.0, -0.002, "under the base at its centre, pushing up against the three fingers"),
                ("index", 120.0, 0.03, "on the side, 120° from the middle finger"),
                ("middle", 0.0, 0.03, "on the side"),
                ("ring", -120.0, 0.03, "on the side, 120° the other way: the three fingers balance each other"),
            ],
        ),
        (
            "cone2",
            "four-finger precision disk, thumb underneath",
            "Cutkosky (1989): precision → circular → disk (4-finger precision); the flat cone's slope is too shallow for a tripod from the side at μ = 0.5, so the thumb pushes up on the base",
            vec![
                (
                    "thumb",
                    0.0,
                    -0.023,
                    "under the base, below the centroid of the three fingertips, pushing up against them",
                ),
                ("index", 60.0, 0.008, "on the sloped top near the rim, 60° round"),
                ("middle", 0.0, 0.008, "on the sloped top near the rim, on the thumb's side of the axis"),
                ("ring", -60.0, 0.008, "on the sloped top near the rim, 60° the other way"),
            ],
        ),
        (
            "glass",
            "four-finger precision on the bowl, prismatic",
            PRISMATIC,
            vec![
                ("thumb", 180.0, 0.160, "on the bowl's outer wall, opposing the fingers"),
                ("index", 25.0, 0.175, "on the bowl, above the middle finger"),
                ("middle", 0.0, 0.160, "on the bowl, opposite the thumb"),
                ("ring", -25.0, 0.145, "on the bowl, below the middle finger where it narrows"),
            ],
        ),
        (
            "bottle",
            "four-finger precision, prismatic",
            PRISMATIC,
            vec![
                ("thumb", 180.0, 0.100, OPPOSE),
                ("index", 25.0, 0.120, "2 cm above the middle finger"),
                ("middle", 0.0, 0.100, "on the body, opposite the thumb"),
                ("ring", -25.0, 0.080, "2 cm below the middle finger"),
            ],
        ),
        (
            "torus",
            "four-finger precision disk",
            "Cutkosky (1989): precision → circular → disk (4-finger precision)",
            vec![
                ("thumb", 180.0, 0.015, "on the outer rim, opposing the fingers"),
                ("index", 50.0, 0.020, "on the outer rim, 50° round and slightly above the tube's equator"),
                ("middle", 0.0, 0.015, "on the outer rim, opposite the thumb"),
                ("ring", -50.0, 0.010, "on the outer rim, 50° the other way and slightly below"),
            ],
        ),
        (
            "mug",
            "four-finger precision on the cup, prismatic",
            PRISMATIC,
            vec![
                ("thumb", 90.0, 0.050, "on the cup's side at +y, clear of the handle at +x"),
                ("index", -65.0, 0.065, "on the far side, above the middle finger"),
                ("middle", -90.0, 0.050, "on the far side at −y, opposite the thumb"),
                ("ring", -115.0, 0.035, "on the far side, below the middle finger"),
            ],
        ),
    ]
}
