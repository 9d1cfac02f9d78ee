//! Looking at a grasp: the object, the posed hand's collision shapes and the contacts'
//! friction cones, as a software-rendered PNG (z-buffer, flat shading; no GPU, no
//! window) or a glTF 2.0 file with embedded buffers.

use crate::{Error, PlannedGrasp, Setup};
use hand_kinematics::{Geometry, Hand};
use nalgebra::{Isometry3, Point3, Vector3};
use std::f64::consts::PI;
use std::path::Path;

/// Height of a drawn friction cone, in m.
pub const CONE_HEIGHT: f64 = 0.03;

/// One coloured triangle mesh of the scene, in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// A name (`"object"`, a link name, `"cone thumb"`).
    pub name: String,
    /// Linear RGB in [0, 1].
    pub color: [f64; 3],
    /// Triangles, corners counter-clockwise seen from outside.
    pub triangles: Vec<[Point3<f64>; 3]>,
    /// Drawn over everything else (the friction cones, which sit inside the fingertips).
    pub overlay: bool,
}

/// A scene to draw or export.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The parts.
    pub parts: Vec<Part>,
}

fn finger_color(i: usize) -> [f64; 3] {
    const C: [[f64; 3]; 6] = [
        [0.85, 0.33, 0.10],
        [0.00, 0.45, 0.74],
        [0.47, 0.67, 0.19],
        [0.49, 0.18, 0.56],
        [0.93, 0.69, 0.13],
        [0.30, 0.75, 0.93],
    ];
    C[i % C.len()]
}

/// A cone with its apex at `apex`, opening along `axis` to `height` with half-angle `half`.
pub fn cone(apex: Point3<f64>, axis: Vector3<f64>, height: f64, half: f64, segments: usize) -> Vec<[Point3<f64>; 3]> {
    let a = axis.normalize();
    let (u, v) = basis(&a);
    let r = height * half.tan();
    let base = apex + a * height;
    let ring: Vec<Point3<f64>> = (0..segments)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / segments as f64;
            base + (u * t.cos() + v * t.sin()) * r
        })
        .collect();
    let mut out = Vec::new();
    for k in 0..segments {
        let (p, q) = (ring[k], ring[(k + 1) % segments]);
        out.push([apex, q, p]);
        out.push([base, p, q]);
    }
    out
}

/// A unit vector perpendicular to `a`.
pub fn perpendicular(a: &Vector3<f64>) -> Vector3<f64> {
    let t = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    a.cross(&t).normalize()
}

fn basis(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let u = perpendicular(a);
    (u, a.cross(&u))
}

fn box_triangles(size: [f64; 3]) -> Vec<[Point3<f64>; 3]> {
    let h = Vector3::from(size) / 2.0;
    let c = |x: f64, y: f64, z: f64| Point3::new(x * h.x, y * h.y, z * h.z);
    let faces: [([f64; 3], [f64; 3], [f64; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    let mut out = Vec::new();
    for (n, u, v) in faces {
        let p = |a: f64, b: f64| c(n[0] + a * u[0] + b * v[0], n[1] + a * u[1] + b * v[1], n[2] + a * u[2] + b * v[2]);
        out.push([p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0)]);
        out.push([p(-1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)]);
    }
    out
}

/// A solid of revolution about z from a profile of `(radius, z)` points, bottom to top.
fn revolve(profile: &[(f64, f64)], segments: usize) -> Vec<[Point3<f64>; 3]> {
    let at = |(r, z): (f64, f64), k: usize| {
        let t = 2.0 * PI * k as f64 / segments as f64;
        Point3::new(r * t.cos(), r * t.sin(), z)
    };
    let mut out = Vec::new();
    for w in profile.windows(2) {
        for k in 0..segments {
            let (a, b, c, d) = (at(w[0], k), at(w[0], k + 1), at(w[1], k + 1), at(w[1], k));
            if w[0].0 > 0.0 {
                out.push([a, b, c]);
            }
            if w[1].0 > 0.0 {
                out.push([a, c, d]);
            }
        }
    }
    out
}

fn sphere_profile(radius: f64, z0: f64, from: f64, to: f64, n: usize) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|i| {
            let t = from + (to - from) * i as f64 / n as f64;
            (radius * t.cos().abs(), z0 + radius * t.sin())
        })
        .collect()
}

/// The triangles of a URDF geometry in its shape frame.
pub fn geometry_triangles(g: &Geometry) -> Result<Vec<[Point3<f64>; 3]>, Error> {
    Ok(match g {
        Geometry::Box { size } => box_triangles(*size),
        Geometry::Cylinder { radius, length } => {
            let (r, h) = (*radius, length / 2.0);
            revolve(&[(0.0, -h), (r, -h), (r, h), (0.0, h)], 24)
        }
        Geometry::Sphere { radius } => revolve(&sphere_profile(*radius, 0.0, -PI / 2.0, PI / 2.0, 12), 24),
        Geometry::Capsule { radius, length } => {
            let h = length / 2.0;
            let mut p = sphere_profile(*radius, -h, -PI / 2.0, 0.0, 6);
            p.extend(sphere_profile(*radius, h, 0.0, PI / 2.0, 6));
            revolve(&p, 24)
        }
        Geometry::Mesh { path, scale } => {
            let m = object::Mesh::load(path, object::LoadOptions::default())
                .map_err(|source| Error::Object { path: path.clone(), source })?;
            (0..m.triangles().len())
                .map(|t| m.corners(t).map(|p| Point3::new(p.x * scale[0], p.y * scale[1], p.z * scale[2])))
                .collect()
        }
    })
}

impl Scene {
    /// The object, the hand posed at `q` and `object_from_palm`, and one friction cone
    /// per contact (apex at the contact, opening outward along the normal: the set of
    /// directions the finger may push from, reversed).
    pub fn new(
        mesh: &object::Mesh,
        hand: &Hand,
        q: &[f64],
        object_from_palm: &Isometry3<f64>,
        contacts: &[(grasp::Contact, Option<usize>)],
        mu: f64,
    ) -> Result<Self, Error> {
        let mut parts = vec![Part {
            name: "object".into(),
            color: [0.72, 0.72, 0.75],
            triangles: (0..mesh.triangles().len()).map(|t| mesh.corners(t)).collect(),
            overlay: false,
        }];
        let poses = hand.model.forward(q).map_err(|source| Error::Hand { path: hand.folder.clone(), source })?;
        // Colour a link by the finger whose tip it leads to, when it leads to one only.
        let (finger_links, _) = crate::stages::link_owners(hand);
        let finger_of = |link: usize| finger_links.iter().position(|own| own[link]);
        for (i, link) in hand.model.links().iter().enumerate() {
            let mut triangles = Vec::new();
            for s in &link.collision {
                let world = object_from_palm * poses[i] * s.origin;
                triangles.extend(geometry_triangles(&s.geometry)?.into_iter().map(|t| t.map(|p| world * p)));
            }
            if !triangles.is_empty() {
                let color = finger_of(i).map_or([0.35, 0.35, 0.38], |f| {
                    let c = finger_color(f);
                    [0.5 * c[0] + 0.25, 0.5 * c[1] + 0.25, 0.5 * c[2] + 0.25]
                });
                parts.push(Part { name: link.name.clone(), color, triangles, overlay: false });
            }
        }
        let half = mu.atan();
        for (k, (c, finger)) in contacts.iter().enumerate() {
            let name = finger.map_or(format!("cone {k}"), |f| format!("cone {}", hand.fingers[f].spec.name));
            parts.push(Part {
                name,
                color: finger_color(finger.unwrap_or(k)),
                triangles: cone(c.point(), c.normal().into_inner(), CONE_HEIGHT, half, 24),
                overlay: true,
            });
        }
        Ok(Self { parts })
    }

    /// The scene of a planned grasp.
    pub fn of_grasp(setup: &Setup, g: &PlannedGrasp) -> Result<Self, Error> {
        let c = &g.configuration;
        let contacts: Vec<_> = g.grasp.contacts().iter().zip(&c.assignment).map(|(x, &f)| (*x, Some(f))).collect();
        let mut scene =
            Self::new(&setup.mesh, &setup.hand, &c.joints, &c.object_from_palm, &contacts, setup.friction.mu())?;
        if let Some(z) = setup.options.collision.table {
            scene.add_table(z);
        }
        Ok(scene)
    }

    /// Adds a table at height `z`: a square a fifth wider than the scene on each side,
    /// drawn from both faces.
    pub fn add_table(&mut self, z: f64) {
        let (lo, hi) = self.bounds();
        let margin = 0.2 * (hi.x - lo.x).max(hi.y - lo.y);
        let corner = |x: f64, y: f64| Point3::new(x, y, z);
        let (x0, x1, y0, y1) = (lo.x - margin, hi.x + margin, lo.y - margin, hi.y + margin);
        let (a, b, c, d) = (corner(x0, y0), corner(x1, y0), corner(x1, y1), corner(x0, y1));
        self.parts.push(Part {
            name: "table".into(),
            color: [0.62, 0.52, 0.40],
            triangles: vec![[a, b, c], [a, c, d], [a, c, b], [a, d, c]],
            overlay: false,
        });
    }

    /// The bounding box of every part.
    pub fn bounds(&self) -> (Point3<f64>, Point3<f64>) {
        let mut lo = Point3::from([f64::INFINITY; 3]);
        let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
        for p in self.parts.iter().flat_map(|p| p.triangles.iter().flatten()) {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (lo, hi)
    }

    /// Renders a `width × height` RGB image: perspective from 35° azimuth and 25°
    /// elevation, the whole scene in view, flat Lambert shading, 2×2 supersampling;
    /// overlay parts are drawn last, hidden only by each other.
    pub fn render(&self, width: usize, height: usize) -> Vec<u8> {
        let ss = 2;
        let (w, h) = (width * ss, height * ss);
        let (lo, hi) = self.bounds();
        let center = nalgebra::center(&lo, &hi);
        let radius = ((hi - lo).norm() / 2.0).max(1e-6);
        let (az, el) = (35f64.to_radians(), 25f64.to_radians());
        let dir = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let fov = 35f64.to_radians();
        let distance = radius / (fov / 2.0).sin();
        let eye = center + dir * distance;
        let forward = -dir;
        let right = forward.cross(&Vector3::z()).normalize();
        let up = right.cross(&forward);
        let focal = (h.min(w) as f64 / 2.0) / (fov / 2.0).tan();
        let project = |p: &Point3<f64>| {
            let d = p - eye;
            let z = d.dot(&forward);
            (w as f64 / 2.0 + focal * d.dot(&right) / z, h as f64 / 2.0 - focal * d.dot(&up) / z, z)
        };
        let mut depth = vec![f64::INFINITY; w * h];
        let mut color = vec![[1.0f64, 1.0, 1.0]; w * h];
        let light = (dir + up * 0.5 + right * 0.3).normalize();
        let mut order: Vec<&Part> = self.parts.iter().filter(|p| !p.overlay).collect();
        let first_overlay = order.len();
        order.extend(self.parts.iter().filter(|p| p.overlay));
        for (index, part) in order.into_iter().enumerate() {
            if index == first_overlay {
                depth.fill(f64::INFINITY);
            }
            for t in &part.triangles {
                let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
                let Some(n) = n.try_normalize(1e-18) else { continue };
                // Two-sided: a normal facing away is flipped.
                let n = if n.dot(&(eye - t[0])) < 0.0 { -n } else { n };
                let shade = 0.35 + 0.65 * n.dot(&light).max(0.0);
                let rgb = part.color.map(|c| c * shade);
                let [a, b, c] = t.map(|p| project(&p));
                if a.2 <= 0.0 || b.2 <= 0.0 || c.2 <= 0.0 {
                    continue;
                }
                let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                if area.abs() < 1e-12 {
                    continue;
                }
                let x0 = a.0.min(b.0).min(c.0).floor().max(0.0) as usize;
                let x1 = (a.0.max(b.0).max(c.0).ceil().max(0.0) as usize).min(w - 1);
                let y0 = a.1.min(b.1).min(c.1).floor().max(0.0) as usize;
                let y1 = (a.1.max(b.1).max(c.1).ceil().max(0.0) as usize).min(h - 1);
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                        let w0 = ((b.0 - px) * (c.1 - py) - (b.1 - py) * (c.0 - px)) / area;
                        let w1 = ((c.0 - px) * (a.1 - py) - (c.1 - py) * (a.0 - px)) / area;
                        let w2 = 1.0 - w0 - w1;
                        if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                            continue;
                        }
                        // Perspective-correct depth: interpolate 1/z.
                        let z = 1.0 / (w0 / a.2 + w1 / b.2 + w2 / c.2);
                        let k = y * w + x;
                        if z < depth[k] {
                            depth[k] = z;
                            color[k] = rgb;
                        }
                    }
                }
            }
        }
        let mut out = vec![0u8; width * height * 3];
        for y in 0..height {
            for x in 0..width {
                let mut acc = [0.0; 3];
                for dy in 0..ss {
                    for dx in 0..ss {
                        let c = color[(y * ss + dy) * w + x * ss + dx];
                        for i in 0..3 {
                            acc[i] += c[i];
                        }
                    }
                }
                for i in 0..3 {
                    // Linear to sRGB.
                    let v = (acc[i] / (ss * ss) as f64).clamp(0.0, 1.0);
                    let s = if v <= 0.003_130_8 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
                    out[(y * width + x) * 3 + i] = (s * 255.0).round() as u8;
                }
            }
        }
        out
    }

    /// Writes [`Self::render`] as a PNG.
    pub fn write_png(&self, path: &Path, width: usize, height: usize) -> Result<(), Error> {
        if width == 0 || height == 0 {
            return Err(Error::Option { what: "image size", value: format!("{width}×{height}"), need: "non-zero" });
        }
        let io = |source| Error::Io { path: path.to_path_buf(), source };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width as u32, height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let png_err = |e: png::EncodingError| Error::Io { path: path.to_path_buf(), source: std::io::Error::other(e) };
        let mut writer = encoder.write_header().map_err(png_err)?;
        writer.write_image_data(&self.render(width, height)).map_err(png_err)?;
        writer.finish().map_err(png_err)
    }

    /// The scene as glTF 2.0 JSON: one mesh and node per part, flat normals, a
    /// material per colour, the buffer embedded as a base64 data URI; metres, z up as in
    /// the object frame (glTF viewers assume y up: the root node turns z up to y up).
    pub fn to_gltf(&self) -> String {
        let mut buffer: Vec<u8> = Vec::new();
        let (mut meshes, mut nodes, mut materials, mut accessors, mut views) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, part) in self.parts.iter().enumerate() {
            let start = buffer.len();
            let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
            let mut normals = Vec::new();
            for t in &part.triangles {
                let n = (t[1] - t[0]).cross(&(t[2] - t[0])).try_normalize(1e-18).unwrap_or(Vector3::z());
                for p in t {
                    for k in 0..3 {
                        let v = p[k] as f32;
                        lo[k] = lo[k].min(v);
                        hi[k] = hi[k].max(v);
                        buffer.extend_from_slice(&v.to_le_bytes());
                    }
                    normals.extend([n.x as f32, n.y as f32, n.z as f32]);
                }
            }
            let n_vertices = part.triangles.len() * 3;
            let normal_start = buffer.len();
            for v in normals {
                buffer.extend_from_slice(&v.to_le_bytes());
            }
            views.push(serde_json::json!({"buffer": 0, "byteOffset": start, "byteLength": normal_start - start}));
            views.push(
                serde_json::json!({"buffer": 0, "byteOffset": normal_start, "byteLength": buffer.len() - normal_start}),
            );
            accessors.push(serde_json::json!({"bufferView": 2 * i, "componentType": 5126, "count": n_vertices,
                "type": "VEC3", "min": lo, "max": hi}));
            accessors.push(serde_json::json!({"bufferView": 2 * i + 1, "componentType": 5126, "count": n_vertices,
                "type": "VEC3"}));
            materials.push(serde_json::json!({"name": part.name, "doubleSided": true,
                "pbrMetallicRoughness": {"baseColorFactor": [part.color[0], part.color[1], part.color[2], 1.0],
                "metallicFactor": 0.0, "roughnessFactor": 0.8}}));
            meshes.push(serde_json::json!({"name": part.name, "primitives": [{"attributes":
                {"POSITION": 2 * i, "NORMAL": 2 * i + 1}, "material": i}]}));
            nodes.push(serde_json::json!({"name": part.name, "mesh": i}));
        }
        let children: Vec<usize> = (1..=self.parts.len()).collect();
        let mut all_nodes = vec![serde_json::json!({"name": "object frame (z up)", "children": children,
            "rotation": [-std::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2]})];
        all_nodes.extend(nodes);
        let uri = format!("data:application/octet-stream;base64,{}", base64(&buffer));
        let doc = serde_json::json!({
            "asset": {"version": "2.0", "generator": "grasp-rs planner"},
            "scene": 0, "scenes": [{"nodes": [0]}], "nodes": all_nodes, "meshes": meshes,
            "materials": materials, "accessors": accessors, "bufferViews": views,
            "buffers": [{"byteLength": buffer.len(), "uri": uri}]
        });
        serde_json::to_string(&doc).expect("a JSON value serialises")
    }

    /// Writes [`Self::to_gltf`].
    pub fn write_gltf(&self, path: &Path) -> Result<(), Error> {
        std::fs::write(path, self.to_gltf()).map_err(|source| Error::Io { path: path.to_path_buf(), source })
    }
}

/// Standard base64 with padding (RFC 4648).
pub fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}
