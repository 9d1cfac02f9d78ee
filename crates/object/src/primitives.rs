//! Procedural test objects (fig. 6.12 and fig. 6.13 of the chapter), with analytic
//! volume and centre of mass where they exist.
//!
//! The chapter gives no dimensions; the ones here are hand-sized and documented per
//! object. Every object stands on `z = 0` with its axis along z.

use crate::Mesh;
use nalgebra::{Point3, Vector3};
use std::f64::consts::{PI, TAU};

/// Segments around the axis of a surface of revolution.
pub const REVOLUTION_SEGMENTS: usize = 128;

/// Exact values a primitive's mesh is checked against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Analytic {
    /// Volume of the smooth solid, in m³.
    pub volume: f64,
    /// Centre of mass of the smooth solid, in m.
    pub center_of_mass: Point3<f64>,
}

/// A named test object.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// File stem, e.g. `"cone2"`.
    pub name: &'static str,
    /// What it is and its dimensions.
    pub description: &'static str,
    /// The closed, outward-oriented mesh.
    pub mesh: Mesh,
    /// Exact volume and centre of mass of the smooth shape.
    pub analytic: Option<Analytic>,
}

/// Every bundled primitive, in the order of fig. 6.12 then the household objects.
pub fn all() -> Vec<Primitive> {
    vec![sphere(), cube(), cylinder(), cone(), cone2(), glass(), torus(), bottle(), mug()]
}

/// Revolves a profile `(r, z)` about the z axis. The profile must start and end on the
/// axis (`r = 0`) and may turn back down (a cavity, as in a glass).
pub fn revolve(profile: &[(f64, f64)], segments: usize) -> Mesh {
    let mut vertices = Vec::new();
    let mut rings: Vec<Vec<u32>> = Vec::new();
    for &(r, z) in profile {
        if r == 0.0 {
            vertices.push(Point3::new(0.0, 0.0, z));
            rings.push(vec![(vertices.len() - 1) as u32]);
        } else {
            let start = vertices.len() as u32;
            for j in 0..segments {
                let a = TAU * j as f64 / segments as f64;
                vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
            }
            rings.push((start..start + segments as u32).collect());
        }
    }
    let mut triangles = Vec::new();
    for w in rings.windows(2) {
        let (p, q) = (&w[0], &w[1]);
        for j in 0..segments {
            let k = (j + 1) % segments;
            match (p.len(), q.len()) {
                (1, 1) => {}
                (1, _) => triangles.push([p[0], q[j], q[k]]),
                (_, 1) => triangles.push([p[j], q[0], p[k]]),
                _ => {
                    triangles.push([p[j], q[j], q[k]]);
                    triangles.push([p[j], q[k], p[k]]);
                }
            }
        }
    }
    let mut mesh = Mesh::new(vertices, triangles).expect("valid by construction");
    mesh.orient();
    mesh
}

/// Exact volume and centre of mass of a profile revolved about z (Simpson's rule is exact
/// for the quadratic and cubic integrands of a piecewise-linear profile).
pub fn revolved_analytic(profile: &[(f64, f64)]) -> Analytic {
    let (mut volume, mut moment) = (0.0, 0.0);
    for w in profile.windows(2) {
        let ((r0, z0), (r1, z1)) = (w[0], w[1]);
        let dz = z1 - z0;
        let (rm, zm) = (0.5 * (r0 + r1), 0.5 * (z0 + z1));
        volume += PI * dz / 6.0 * (r0 * r0 + 4.0 * rm * rm + r1 * r1);
        moment += PI * dz / 6.0 * (z0 * r0 * r0 + 4.0 * zm * rm * rm + z1 * r1 * r1);
    }
    // A profile traversed clockwise in the (r, z) half-plane gives negative integrals.
    let sign = volume.signum();
    Analytic { volume: sign * volume, center_of_mass: Point3::new(0.0, 0.0, moment / volume) }
}

fn revolved(name: &'static str, description: &'static str, profile: &[(f64, f64)]) -> Primitive {
    Primitive {
        name,
        description,
        mesh: revolve(profile, REVOLUTION_SEGMENTS),
        analytic: Some(revolved_analytic(profile)),
    }
}

/// A sphere of radius 4 cm centred at z = 4 cm.
pub fn sphere() -> Primitive {
    let (r, n) = (0.04, 96);
    let profile: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let a = PI * i as f64 / n as f64;
            let rr = if i == 0 || i == n { 0.0 } else { r * a.sin() };
            (rr, r - r * a.cos())
        })
        .collect();
    Primitive {
        name: "sphere",
        description: "sphere, radius 40 mm, centre at z = 40 mm",
        mesh: revolve(&profile, REVOLUTION_SEGMENTS),
        analytic: Some(Analytic { volume: 4.0 / 3.0 * PI * r.powi(3), center_of_mass: Point3::new(0.0, 0.0, r) }),
    }
}

/// A cube of edge 6 cm standing on z = 0, centred on the axis.
pub fn cube() -> Primitive {
    let a = 0.03;
    let vertices: Vec<Point3<f64>> = (0..8)
        .map(|i| {
            Point3::new(
                if i & 1 == 1 { a } else { -a },
                if i & 2 == 2 { a } else { -a },
                if i & 4 == 4 { 2.0 * a } else { 0.0 },
            )
        })
        .collect();
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    let mut mesh = Mesh::new(vertices, triangles).expect("valid");
    mesh.orient();
    Primitive {
        name: "cube",
        description: "cube, edge 60 mm, standing on z = 0",
        mesh,
        analytic: Some(Analytic { volume: (2.0 * a).powi(3), center_of_mass: Point3::new(0.0, 0.0, a) }),
    }
}

/// A cylinder of radius 3 cm and height 10 cm.
pub fn cylinder() -> Primitive {
    let (r, h) = (0.03, 0.10);
    revolved("cylinder", "cylinder, radius 30 mm, height 100 mm", &[(0.0, 0.0), (r, 0.0), (r, h), (0.0, h)])
}

/// A cone of base radius 4 cm and height 8 cm.
pub fn cone() -> Primitive {
    revolved("cone", "cone, base radius 40 mm, height 80 mm", &[(0.0, 0.0), (0.04, 0.0), (0.0, 0.08)])
}

/// A flat cone ("Cone2" of fig. 6.12): base radius 5 cm, height 2.5 cm.
pub fn cone2() -> Primitive {
    revolved("cone2", "flat cone (Cone2), base radius 50 mm, height 25 mm", &[(0.0, 0.0), (0.05, 0.0), (0.0, 0.025)])
}

/// A champagne flute: foot, stem and a hollow bowl with a 2 mm wall.
pub fn glass() -> Primitive {
    revolved(
        "glass",
        "champagne glass: foot radius 35 mm, stem radius 4 mm, bowl to 210 mm high with a 2 mm wall",
        &GLASS_PROFILE,
    )
}

/// The glass's profile `(radius, height)` in m, revolved by [`glass`]: up the outside
/// from the foot's centre to the rim (the first ten points), then down the inside of the
/// bowl to the axis.
pub const GLASS_PROFILE: [(f64, f64); 15] = [
    (0.0, 0.0),
    (0.035, 0.0),
    (0.035, 0.003),
    (0.006, 0.008),
    (0.004, 0.012),
    (0.004, 0.085),
    (0.012, 0.095),
    (0.024, 0.115),
    (0.030, 0.150),
    (0.032, 0.210),
    (0.030, 0.210),
    (0.028, 0.150),
    (0.022, 0.117),
    (0.010, 0.100),
    (0.0, 0.097),
];

/// A solid bottle: body radius 3.5 cm, shoulder, neck radius 1.3 cm, 25 cm high.
pub fn bottle() -> Primitive {
    let profile = [
        (0.0, 0.0),
        (0.033, 0.0),
        (0.035, 0.002),
        (0.035, 0.170),
        (0.025, 0.195),
        (0.013, 0.210),
        (0.013, 0.245),
        (0.014, 0.250),
        (0.0, 0.250),
    ];
    revolved("bottle", "bottle, solid: body radius 35 mm to 170 mm, neck radius 13 mm, 250 mm high", &profile)
}

/// A torus: tube centre radius 5 cm, tube radius 1.5 cm, lying on z = 0.
pub fn torus() -> Primitive {
    let (big, small) = (0.05, 0.015);
    let mesh = tube(big, small, 0.0, TAU, REVOLUTION_SEGMENTS, 128, Vector3::new(0.0, 0.0, small), false);
    Primitive {
        name: "torus",
        description: "torus, tube centre radius 50 mm, tube radius 15 mm, lying on z = 0",
        mesh,
        analytic: Some(Analytic {
            volume: 2.0 * PI * PI * big * small * small,
            center_of_mass: Point3::new(0.0, 0.0, small),
        }),
    }
}

/// A mug: a cup of outer radius 4 cm, 9.5 cm high, 4 mm wall and 6 mm bottom, with a
/// half-ring handle in the xz plane whose capped ends stop short of the wall (a separate
/// closed component, so that volumes add exactly): the ends are cut square to the ring
/// where its centre line is 5.5 mm out from the wall, so their inner rims come nearest
/// it, sin(start)·(30 − 5) mm = 4.6 mm out.
pub fn mug() -> Primitive {
    let (ro, h, wall, bottom) = (0.04, 0.095, 0.004, 0.006);
    let cup_profile = [(0.0, 0.0), (ro, 0.0), (ro, h), (ro - wall, h), (ro - wall, bottom), (0.0, bottom)];
    let mut mesh = revolve(&cup_profile, REVOLUTION_SEGMENTS);
    let cup = revolved_analytic(&cup_profile);
    // Handle: a tube of radius 5 mm along a half circle of radius 30 mm centred on the
    // wall at mid height, bulging out along +x. The tube centre line meets the wall where
    // x = ro at angles ±90°; the tube is cut where the centre line is 5.5 mm outside the
    // wall (its tube radius and 0.5 mm more), square to the ring.
    let (ring, tube_r, gap): (f64, f64, f64) = (0.030, 0.005, 0.0005);
    let centre = Vector3::new(ro, 0.0, 0.5 * h);
    let start = ((gap + tube_r) / ring).asin();
    let sweep = PI - 2.0 * start;
    let handle = tube(ring, tube_r, start - PI / 2.0, sweep, 64, 32, centre, true);
    let handle_volume = PI * tube_r * tube_r * ring * sweep;
    // Centroid of an arc of radius ring spanning `sweep` about +x: ring·sin(sweep/2)/(sweep/2).
    let handle_x = ro + ring * (0.5 * sweep).sin() / (0.5 * sweep);
    mesh.append(&handle);
    let volume = cup.volume + handle_volume;
    let com = Point3::new(
        handle_volume * handle_x / volume,
        0.0,
        (cup.volume * cup.center_of_mass.z + handle_volume * 0.5 * h) / volume,
    );
    Primitive {
        name: "mug",
        description: "mug: cup radius 40 mm, 95 mm high, 4 mm wall, 6 mm bottom; half-ring handle (ring radius 30 mm, tube radius 5 mm) along +x, its ends 4.6 mm off the wall",
        mesh,
        analytic: Some(Analytic { volume, center_of_mass: com }),
    }
}

/// A tube of radius `small` along an arc of radius `big` in the plane spanned by x and
/// (for `vertical`) z, else y; from angle `start` over `sweep`. A partial arc is capped
/// with flat disks.
#[allow(clippy::too_many_arguments)]
fn tube(
    big: f64,
    small: f64,
    start: f64,
    sweep: f64,
    n_arc: usize,
    n_tube: usize,
    centre: Vector3<f64>,
    vertical: bool,
) -> Mesh {
    let closed = (sweep - TAU).abs() < 1e-12;
    let rings = if closed { n_arc } else { n_arc + 1 };
    let (e1, e2) = if vertical { (Vector3::x(), Vector3::z()) } else { (Vector3::x(), Vector3::y()) };
    let axis = e1.cross(&e2);
    let mut vertices = Vec::new();
    for i in 0..rings {
        let a = start + sweep * i as f64 / n_arc as f64;
        let radial = e1 * a.cos() + e2 * a.sin();
        for j in 0..n_tube {
            let b = TAU * j as f64 / n_tube as f64;
            let p = centre + radial * (big + small * b.cos()) + axis * (small * b.sin());
            vertices.push(Point3::from(p));
        }
    }
    let idx = |i: usize, j: usize| ((i % rings) * n_tube + j % n_tube) as u32;
    let mut triangles = Vec::new();
    for i in 0..n_arc {
        for j in 0..n_tube {
            triangles.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
            triangles.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
        }
    }
    if !closed {
        for (ring, a) in [(0, start), (rings - 1, start + sweep)] {
            let radial = e1 * a.cos() + e2 * a.sin();
            vertices.push(Point3::from(centre + radial * big));
            let c = (vertices.len() - 1) as u32;
            for j in 0..n_tube {
                triangles.push([c, idx(ring, j + 1), idx(ring, j)]);
            }
        }
    }
    let mut mesh = Mesh::new(vertices, triangles).expect("valid by construction");
    mesh.orient();
    mesh
}
