//! Sampling the object wrench space (eq. 6.4) and the mass wrench space (eq. 6.5).

use crate::Error;
use grasp::{TorqueReference, Wrench};
use nalgebra::{Point3, Vector3};
use object::{Mesh, SurfaceSampler};
use rand::Rng;

/// The most surface samples an OWS may have (10⁷): 10⁶ take 0.7 s and 0.2 GB, so 10⁸
/// would take on the order of 20 GB (extrapolated), most of this machine's memory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// How to sample an OWS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwsConfig {
    /// Number of surface samples.
    pub samples: usize,
    /// The reference point r in m; `None` means the mesh's centre of mass (the
    /// chapter's choice), or its surface centroid for an open mesh.
    pub reference: Option<[f64; 3]>,
    /// The torque length λ in m; `None` means the largest distance of a vertex from r.
    /// Q_BF does not depend on it; it only keeps the numbers well scaled.
    pub torque_length: Option<f64>,
}

impl Default for OwsConfig {
    fn default() -> Self {
        Self { samples: 5000, reference: None, torque_length: None }
    }
}

/// A sampled object wrench space: the wrenches of unit disturbance forces pushing into
/// the surface (along −n) at points drawn uniformly by area (eq. 6.4; the OWS is their
/// convex hull).
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectWrenchSpace {
    wrenches: Vec<Wrench>,
    reference: TorqueReference,
}

impl ObjectWrenchSpace {
    /// Samples the OWS of `mesh` (which should be oriented outward).
    pub fn sample(mesh: &Mesh, config: &OwsConfig, rng: &mut impl Rng) -> Result<Self, Error> {
        if config.samples == 0 {
            return Err(Error::NoSamples);
        }
        if config.samples > MAX_SAMPLES {
            return Err(Error::TooManySamples { samples: config.samples });
        }
        let sampler = SurfaceSampler::new(mesh).ok_or(Error::NoArea)?;
        let origin = match config.reference {
            Some(r) => r,
            None => {
                let c = mesh.mass_properties().center_of_mass;
                [c.x, c.y, c.z]
            }
        };
        let o = Point3::from(origin);
        let length = config
            .torque_length
            .unwrap_or_else(|| mesh.vertices().iter().map(|v| (v - o).norm()).fold(0.0, f64::max).max(1e-9));
        let reference = TorqueReference::new(origin, length)?;
        let wrenches = sampler
            .samples(mesh, config.samples, rng)
            .iter()
            .map(|s| {
                wrench::point_wrench([s.point.x, s.point.y, s.point.z], (-s.normal.into_inner()).into(), &reference)
            })
            .collect();
        Ok(Self { wrenches, reference })
    }

    /// An OWS from given wrenches (force in N, torque / λ in N).
    pub fn from_wrenches(wrenches: Vec<Wrench>, reference: TorqueReference) -> Self {
        Self { wrenches, reference }
    }

    /// The sampled wrenches, torques about r divided by λ.
    pub fn wrenches(&self) -> &[Wrench] {
        &self.wrenches
    }

    /// The reference point and torque length of the wrenches.
    pub fn reference(&self) -> &TorqueReference {
        &self.reference
    }

    /// The union with a mass wrench space (TWS = OWS ∪ MWS): its `samples` wrenches are
    /// appended.
    pub fn with_mass(&self, mws: &MassWrenchSpace, samples: usize) -> Self {
        let mut wrenches = self.wrenches.clone();
        wrenches.extend(mws.samples(samples, &self.reference));
        Self { wrenches, reference: self.reference }
    }
}

/// The mass wrench space of eq. (6.5): gravity of any direction acting at the centre of
/// mass `m`, `{(f, (m − r) × f) : ‖f‖ ≤ c·mass·g}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassWrenchSpace {
    center_of_mass: Point3<f64>,
    radius: f64,
}

impl MassWrenchSpace {
    /// Gravity `g` (m/s²) on a mass (kg) at `center_of_mass`, weighted by `c` against the
    /// unit disturbance force (1/N, so that `c·mass·g` is dimensionless like the OWS
    /// forces, which are 1 N).
    pub fn new(center_of_mass: [f64; 3], mass: f64, g: f64, c: f64) -> Result<Self, Error> {
        for (what, value) in [("mass", mass), ("g", g), ("c", c)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::MassParameter { what, value });
            }
        }
        Ok(Self { center_of_mass: Point3::from(center_of_mass), radius: c * mass * g })
    }

    /// The MWS of a closed mesh of uniform density (kg/m³), with g = 9.81 m/s².
    pub fn of_solid(mesh: &Mesh, density: f64, c: f64) -> Result<Self, Error> {
        let props = mesh.mass_properties();
        let volume = props.volume.ok_or_else(|| Error::NotSolid { reason: format!("{:?}", mesh.report()) })?;
        let m = props.center_of_mass;
        Self::new([m.x, m.y, m.z], density * volume, 9.81, c)
    }

    /// The largest gravity force, `c·mass·g`.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// `n` wrenches of the largest gravity force in directions spread evenly over the
    /// sphere (a Fibonacci lattice).
    pub fn samples(&self, n: usize, reference: &TorqueReference) -> Vec<Wrench> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f64;
                let f = Vector3::new(r * a.cos(), r * a.sin(), z) * self.radius;
                wrench::point_wrench(
                    [self.center_of_mass.x, self.center_of_mass.y, self.center_of_mass.z],
                    f.into(),
                    reference,
                )
            })
            .collect()
    }
}
