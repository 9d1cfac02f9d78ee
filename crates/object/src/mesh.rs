//! Triangle meshes: construction, loading (OBJ, STL, PLY, COLLADA), welding and writing OBJ.

use crate::Error;
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// A triangle mesh in the object frame, in m. Triangles are counter-clockwise seen from
/// outside when the mesh is oriented (see [`Mesh::orient`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
}

/// How to read a mesh file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadOptions {
    /// Factor applied to every coordinate, e.g. 0.001 for files in mm.
    pub scale: f64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self { scale: 1.0 }
    }
}

/// The largest vertex coordinate a mesh may have, in m (10⁶ m): its volume and inertia,
/// up to the fifth power of a length, stay far from overflow.
pub const MAX_COORDINATE: f64 = 1e6;
/// The smallest bounding-box diagonal a mesh may have, in m (10⁻⁹ m): its area and
/// inertia stay far from underflow.
pub const MIN_EXTENT: f64 = 1e-9;

/// Appends the triangles of polygon `face`, whose corners index `vertices`.
fn triangulate_face(
    vertices: &[Point3<f64>],
    corners: &[u32],
    face: usize,
    out: &mut Vec<[u32; 3]>,
) -> Result<(), Error> {
    crate::polygon::triangulate(vertices, corners, out)
        .map_err(|crate::polygon::SelfCrossing| Error::SelfCrossingFace { face, corners: corners.len() })
}

impl Mesh {
    /// A mesh from vertices and triangles; checks that coordinates are finite and within
    /// [`MAX_COORDINATE`], the mesh at least [`MIN_EXTENT`] across, indices in range and
    /// that there is at least one triangle.
    pub fn new(vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, Error> {
        let mesh = Self::read(vertices, triangles)?;
        mesh.check_size()?;
        Ok(mesh)
    }

    /// The checks of [`Mesh::new`] but the size's, for a file's mesh in the file's units:
    /// [`Mesh::load`] checks the size once it has applied the scale.
    pub(crate) fn read(vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, Error> {
        if triangles.is_empty() {
            return Err(Error::Empty);
        }
        if let Some((index, v)) = vertices.iter().enumerate().find(|(_, v)| !v.iter().all(|x| x.is_finite())) {
            return Err(Error::NonFiniteVertex { index, value: [v.x, v.y, v.z] });
        }
        let n = vertices.len();
        if let Some((triangle, t)) = triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&i| i as usize >= n)) {
            return Err(Error::IndexOutOfRange { triangle, indices: *t, n_vertices: n });
        }
        Ok(Self { vertices, triangles })
    }

    /// The size checks of [`Mesh::new`], over the vertices the triangles use.
    pub(crate) fn check_size(&self) -> Result<(), Error> {
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for &index in self.triangles.iter().flatten() {
            let v = self.vertices[index as usize].coords;
            if let Some(&value) = v.iter().find(|x| x.abs() > MAX_COORDINATE) {
                return Err(Error::Coordinate { index: index as usize, value });
            }
            lo = lo.inf(&v);
            hi = hi.sup(&v);
        }
        let extent = (hi - lo).norm();
        if extent < MIN_EXTENT {
            return Err(Error::Extent { extent });
        }
        Ok(())
    }

    /// The vertices, in m.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The triangles as vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Point3<f64>; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// The (unnormalised) normal of triangle `t`, twice its area long, by the right-hand
    /// rule.
    pub fn area_normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.corners(t);
        (b - a).cross(&(c - a))
    }

    /// Reads an OBJ, STL, PLY or COLLADA (`.dae`) file (by extension, case-insensitive);
    /// polygons are triangulated by ear clipping (a convex one as the fan from its first
    /// corner), a polygon that crosses itself is an error, and identical vertices are
    /// merged.
    pub fn load(path: impl AsRef<Path>, options: LoadOptions) -> Result<Self, Error> {
        let path = path.as_ref();
        let name = path.display().to_string();
        if !(options.scale.is_finite() && options.scale > 0.0) {
            return Err(Error::Scale { scale: options.scale });
        }
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let mesh = match ext.as_deref() {
            Some("obj") => {
                let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: name.clone(), source })?;
                Self::read_obj(&text).map_err(|e| e.in_file(&name))?
            }
            Some("stl") => {
                let mut file = std::fs::File::open(path).map_err(|source| Error::Io { path: name.clone(), source })?;
                let stl = stl_io::read_stl(&mut file)
                    .map_err(|e| Error::Parse { path: name.clone(), message: e.to_string() })?;
                let vertices =
                    stl.vertices.iter().map(|v| Point3::new(v[0] as f64, v[1] as f64, v[2] as f64)).collect();
                let triangles = stl.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect();
                Self::read(vertices, triangles).map_err(|e| e.in_file(&name))?
            }
            Some("dae") => {
                let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: name.clone(), source })?;
                crate::collada::read_dae(&text).map_err(|e| e.in_file(&name))?
            }
            Some("ply") => {
                let file = std::fs::File::open(path).map_err(|source| Error::Io { path: name.clone(), source })?;
                Self::read_ply(&mut std::io::BufReader::new(file)).map_err(|e| e.in_file(&name))?
            }
            _ => return Err(Error::Format { path: name }),
        };
        let mesh = mesh.scaled(options.scale).welded();
        mesh.check_size().map_err(|e| e.in_file(&name))?;
        Ok(mesh)
    }

    /// Parses OBJ text: every object and group becomes part of one mesh.
    pub fn from_obj_str(text: &str) -> Result<Self, Error> {
        let mesh = Self::read_obj(text)?;
        mesh.check_size()?;
        Ok(mesh)
    }

    /// [`Mesh::from_obj_str`] in the file's units, its size not checked.
    fn read_obj(text: &str) -> Result<Self, Error> {
        // `tobj`'s own triangulation is a fan, wrong for non-convex faces.
        let options =
            tobj::LoadOptions { triangulate: false, single_index: false, ignore_points: true, ignore_lines: true };
        let mut reader = std::io::BufReader::new(text.as_bytes());
        let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| Ok((Vec::new(), Default::default())))
            .map_err(|e| Error::Parse { path: String::new(), message: e.to_string() })?;
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        let mut face = 0;
        for m in &models {
            let base = vertices.len() as u32;
            vertices.extend(m.mesh.positions.chunks_exact(3).map(|p| Point3::new(p[0], p[1], p[2])));
            let indices: Vec<u32> = m.mesh.indices.iter().map(|&i| i + base).collect();
            // No arities: every face is a triangle.
            let arities = if m.mesh.face_arities.is_empty() {
                vec![3; indices.len() / 3]
            } else {
                m.mesh.face_arities.iter().map(|&a| a as usize).collect()
            };
            let mut at = 0;
            for n in arities {
                let corners = indices.get(at..at + n).ok_or_else(|| Error::Parse {
                    path: String::new(),
                    message: format!("face {face} asks for corners {at}..{} of {}", at + n, indices.len()),
                })?;
                triangulate_face(&vertices, corners, face, &mut triangles)?;
                at += n;
                face += 1;
            }
        }
        Self::read(vertices, triangles).map(Self::welded)
    }

    /// Parses a PLY file (ASCII or binary): `vertex` elements with `x`, `y`, `z` and `face`
    /// elements with `vertex_indices` (or `vertex_index`); polygons are triangulated as
    /// [`Mesh::load`] says.
    pub fn from_ply_reader(reader: &mut impl std::io::Read) -> Result<Self, Error> {
        let mesh = Self::read_ply(reader)?;
        mesh.check_size()?;
        Ok(mesh)
    }

    /// [`Mesh::from_ply_reader`] in the file's units, its size not checked.
    fn read_ply(reader: &mut impl std::io::Read) -> Result<Self, Error> {
        use ply_rs_bw::ply::Property as P;
        let parse = |message: String| Error::Parse { path: String::new(), message };
        let ply = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new()
            .read_ply(reader)
            .map_err(|e| parse(e.to_string()))?;
        let scalar = |p: Option<&P>| -> Option<f64> {
            Some(match p? {
                P::Char(v) => f64::from(*v),
                P::UChar(v) => f64::from(*v),
                P::Short(v) => f64::from(*v),
                P::UShort(v) => f64::from(*v),
                P::Int(v) => f64::from(*v),
                P::UInt(v) => f64::from(*v),
                P::Float(v) => f64::from(*v),
                P::Double(v) => *v,
                _ => return None,
            })
        };
        let mut vertices = Vec::new();
        for (i, v) in ply.payload.get("vertex").map(Vec::as_slice).unwrap_or(&[]).iter().enumerate() {
            let c = |k: &str| scalar(v.get(k)).ok_or_else(|| parse(format!("vertex {i} has no numeric {k}")));
            vertices.push(Point3::new(c("x")?, c("y")?, c("z")?));
        }
        let mut triangles = Vec::new();
        for (i, f) in ply.payload.get("face").map(Vec::as_slice).unwrap_or(&[]).iter().enumerate() {
            let list: Vec<i64> = match f.get("vertex_indices").or_else(|| f.get("vertex_index")) {
                Some(P::ListChar(v)) => v.iter().map(|&x| i64::from(x)).collect(),
                Some(P::ListUChar(v)) => v.iter().map(|&x| i64::from(x)).collect(),
                Some(P::ListShort(v)) => v.iter().map(|&x| i64::from(x)).collect(),
                Some(P::ListUShort(v)) => v.iter().map(|&x| i64::from(x)).collect(),
                Some(P::ListInt(v)) => v.iter().map(|&x| i64::from(x)).collect(),
                Some(P::ListUInt(v)) => v.iter().map(|&x| i64::from(x)).collect(),
                _ => return Err(parse(format!("face {i} has no integer vertex_indices list"))),
            };
            if list.len() < 3 {
                return Err(parse(format!("face {i} has {} vertices", list.len())));
            }
            let idx: Vec<u32> = list
                .iter()
                .map(|&x| u32::try_from(x).map_err(|_| parse(format!("face {i} has index {x}"))))
                .collect::<Result<_, _>>()?;
            triangulate_face(&vertices, &idx, i, &mut triangles)?;
        }
        Self::read(vertices, triangles).map(Self::welded)
    }

    /// The mesh with every coordinate multiplied by `scale`.
    pub fn scaled(mut self, scale: f64) -> Self {
        if scale != 1.0 {
            for v in &mut self.vertices {
                v.coords *= scale;
            }
        }
        self
    }

    /// The mesh with bit-identical vertices merged and unused vertices dropped.
    pub fn welded(self) -> Self {
        let mut map: HashMap<[u64; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let mut remap = vec![u32::MAX; self.vertices.len()];
        let mut used = vec![false; self.vertices.len()];
        for t in &self.triangles {
            for &i in t {
                used[i as usize] = true;
            }
        }
        for (i, v) in self.vertices.iter().enumerate() {
            if !used[i] {
                continue;
            }
            // +0.0 and −0.0 are one point.
            let key = [v.x + 0.0, v.y + 0.0, v.z + 0.0].map(f64::to_bits);
            remap[i] = *map.entry(key).or_insert_with(|| {
                vertices.push(*v);
                (vertices.len() - 1) as u32
            });
        }
        let triangles = self.triangles.iter().map(|t| t.map(|i| remap[i as usize])).collect();
        Self { vertices, triangles }
    }

    /// The mesh moved by a rigid motion `x ↦ R x + t`.
    pub fn transformed(&self, rotation: &nalgebra::Rotation3<f64>, translation: &Vector3<f64>) -> Self {
        Self {
            vertices: self.vertices.iter().map(|v| rotation * v + translation).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Appends another mesh as a separate component.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// Reverses the winding of triangle `t`.
    pub(crate) fn flip(&mut self, t: usize) {
        self.triangles[t].swap(1, 2);
    }

    /// The mesh as OBJ text (`v` and `f` lines, 1-based indices).
    pub fn to_obj_string(&self, comment: &str) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        for line in comment.lines() {
            let _ = writeln!(s, "# {line}");
        }
        for v in &self.vertices {
            let _ = writeln!(s, "v {:.9} {:.9} {:.9}", v.x, v.y, v.z);
        }
        for t in &self.triangles {
            let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        s
    }

    /// The axis-aligned bounding box `(min, max)`, in m.
    pub fn bounding_box(&self) -> (Point3<f64>, Point3<f64>) {
        let mut lo = Point3::from([f64::INFINITY; 3]);
        let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        (lo, hi)
    }

    /// The total surface area, in m².
    pub fn area(&self) -> f64 {
        (0..self.triangles.len()).map(|t| 0.5 * self.area_normal(t).norm()).sum()
    }
}
