//! Mass properties by the divergence theorem, with a documented fallback for open meshes.

use crate::Mesh;
use nalgebra::{Matrix3, Point3};

/// How [`MassProperties`] were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassMethod {
    /// A closed, consistently wound mesh: volume integrals by the divergence theorem.
    Solid,
    /// The mesh is open or inconsistently wound: no volume exists. The centre of mass
    /// is the area-weighted surface centroid (the mean of the triangles' corners for a
    /// mesh of no area) and the inertia that of a thin shell of unit area density;
    /// `volume` is `None`.
    SurfaceFallback,
}

/// Volume, centre of mass and inertia of a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Enclosed volume in m³, for a solid.
    pub volume: Option<f64>,
    /// Centre of mass in the object frame, in m (uniform density).
    pub center_of_mass: Point3<f64>,
    /// Inertia tensor about the centre of mass per unit density: m⁵ for a solid (multiply
    /// by density in kg/m³), m⁴ for the surface fallback (multiply by kg/m²).
    pub inertia: Matrix3<f64>,
    /// Surface area in m².
    pub area: f64,
    /// How the values were found.
    pub method: MassMethod,
}

impl Mesh {
    /// Mass properties: exact for a closed solid mesh (oriented outward, see
    /// [`Mesh::orient`]), the surface fallback otherwise.
    pub fn mass_properties(&self) -> MassProperties {
        let report = self.report();
        let area = self.area();
        if report.is_closed_solid()
            && let Some(p) = self.solid_properties(area)
        {
            return p;
        }
        self.surface_properties(area)
    }

    fn solid_properties(&self, area: f64) -> Option<MassProperties> {
        // Each triangle with the origin spans a signed tetrahedron: volume det/6, centroid
        // (a+b+c)/4 and second moment ∫ x xᵀ = det/120 · A (J + I) Aᵀ with A = [a b c]
        // and J the all-ones matrix.
        let mut volume = 0.0;
        let mut first = nalgebra::Vector3::zeros();
        let mut second = Matrix3::zeros();
        let k = Matrix3::new(2.0, 1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 2.0);
        for t in 0..self.triangles().len() {
            let [a, b, c] = self.corners(t);
            let m = Matrix3::from_columns(&[a.coords, b.coords, c.coords]);
            let det = m.determinant();
            volume += det / 6.0;
            first += det / 24.0 * (a.coords + b.coords + c.coords);
            second += det / 120.0 * m * k * m.transpose();
        }
        if !(volume.is_finite() && volume > 0.0) {
            return None;
        }
        let com = first / volume;
        let central = second - volume * com * com.transpose();
        let inertia = Matrix3::identity() * central.trace() - central;
        Some(MassProperties {
            volume: Some(volume),
            center_of_mass: Point3::from(com),
            inertia,
            area,
            method: MassMethod::Solid,
        })
    }

    fn surface_properties(&self, area: f64) -> MassProperties {
        // A thin shell: each triangle's second moment about the origin is
        // area/12 · (Σ v vᵀ + s sᵀ) with s the sum of its corners.
        let mut first = nalgebra::Vector3::zeros();
        let mut second = Matrix3::zeros();
        for t in 0..self.triangles().len() {
            let [a, b, c] = self.corners(t);
            let w = 0.5 * self.area_normal(t).norm();
            let s = a.coords + b.coords + c.coords;
            first += w / 3.0 * s;
            second += w / 12.0
                * (a.coords * a.coords.transpose()
                    + b.coords * b.coords.transpose()
                    + c.coords * c.coords.transpose()
                    + s * s.transpose());
        }
        // A mesh of no area at all (every triangle on a line) has no surface centroid;
        // its corners' mean stands in for it.
        let com = if area > 0.0 {
            first / area
        } else {
            let corners = self.triangles().iter().flatten().map(|&i| self.vertices()[i as usize].coords);
            corners.sum::<nalgebra::Vector3<f64>>() / (3 * self.triangles().len()) as f64
        };
        let central = second - area * com * com.transpose();
        let inertia = Matrix3::identity() * central.trace() - central;
        MassProperties {
            volume: None,
            center_of_mass: Point3::from(com),
            inertia,
            area,
            method: MassMethod::SurfaceFallback,
        }
    }
}
