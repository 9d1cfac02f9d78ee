//! Object geometry for grasp analysis (chapter §6.2.3, §6.5, §6.6.1): triangle meshes
//! from OBJ, STL and PLY files, validation and orientation, mass properties, area-weighted
//! surface sampling with outward normals, sharp edges for the planner's edge check, and
//! the procedural test objects of figs. 6.12–6.13.
//!
//! ```
//! use object::{Mesh, SurfaceSampler, primitives};
//! use rand::SeedableRng;
//! let cube = primitives::cube();
//! let report = cube.mesh.report();
//! assert!(report.is_closed_solid());
//! let mass = cube.mesh.mass_properties();
//! assert!((mass.volume.unwrap() - 0.06f64.powi(3)).abs() < 1e-12);
//! let sampler = SurfaceSampler::new(&cube.mesh).unwrap();
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let s = sampler.sample(&cube.mesh, &mut rng);
//! assert!((s.normal.norm() - 1.0).abs() < 1e-12);
//! ```

// Index loops over triangles read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod collada;
mod edges;
mod mass;
mod mesh;
mod polygon;
pub mod primitives;
mod sample;
mod topology;

pub use collada::from_dae_str;
pub use edges::{DEFAULT_SHARP_ANGLE, SharpEdges};
pub use mass::{MassMethod, MassProperties};
pub use mesh::{LoadOptions, MAX_COORDINATE, MIN_EXTENT, Mesh};
pub use polygon::STRAIGHT_TURN;
pub use sample::{SurfaceSample, SurfaceSampler};
pub use topology::{DEGENERATE_AREA, MeshReport};

/// The errors of mesh loading and construction.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The mesh has no triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {index} is not finite: {value:?}")]
    NonFiniteVertex { index: usize, value: [f64; 3] },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} has indices {indices:?}, but there are {n_vertices} vertices")]
    IndexOutOfRange { triangle: usize, indices: [u32; 3], n_vertices: usize },
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// The file could not be parsed.
    #[error("cannot parse {path}: {message}")]
    Parse { path: String, message: String },
    /// The file's extension is not a supported format.
    #[error("{path}: unsupported mesh format (use .obj, .stl, .ply or .dae)")]
    Format { path: String },
    /// The scale factor must be positive and finite.
    #[error("scale must be positive and finite, got {scale}")]
    Scale { scale: f64 },
    /// A vertex lies farther from the origin than [`MAX_COORDINATE`]: areas,
    /// volumes and inertias (up to the fifth power of a length) would overflow.
    #[error(
        "vertex {index} has a coordinate of {value:e} m, beyond ±{max:e} m (is the mesh in another unit? \
         set the scale)",
        max = mesh::MAX_COORDINATE
    )]
    Coordinate { index: usize, value: f64 },
    /// The mesh's bounding box is smaller across than [`MIN_EXTENT`]: its areas
    /// and inertias would underflow.
    #[error(
        "the mesh is {extent:e} m across, below {min:e} m (is the mesh in another unit? set the scale)",
        min = mesh::MIN_EXTENT
    )]
    Extent { extent: f64 },
    /// A polygon of the file crosses itself, so no set of triangles keeps to its outline.
    #[error("face {face} (a polygon of {corners} corners) crosses itself")]
    SelfCrossingFace { face: usize, corners: usize },
    /// An error in a named file.
    #[error("{path}: {source}")]
    InFile { path: String, source: Box<Error> },
}

impl Error {
    pub(crate) fn in_file(self, path: &str) -> Self {
        match self {
            Error::Parse { message, .. } => Error::Parse { path: path.to_string(), message },
            other => Error::InFile { path: path.to_string(), source: Box::new(other) },
        }
    }
}

#[cfg(test)]
mod tests;
