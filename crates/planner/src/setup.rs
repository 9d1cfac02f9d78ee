//! The default pipeline for a hand folder and an object mesh: everything that is built
//! once per (hand, object) pair before planning starts.

use crate::stages::{ConeHeuristic, EdgeCheck, GripperConstraints, HandContacts, SurfaceContacts};
use crate::{Error, Stages};
use collision::{Checker, CollisionConfig, ObjectCollider};
use grasp::{Bounds, Friction, Grasp, Quality, QualityEvaluator, TorqueReference};
use hand_kinematics::{Hand, IkConfig, IkSolver};
use object::{Mesh, MeshReport, SharpEdges};
use ows_ellipsoid::{ObjectWrenchSpace, OwsConfig, OwsEllipsoid, OwsEvaluator};
use rand::SeedableRng;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};
use wrench::{Goal, Method, QualityConfig, SphereEvaluator};

/// The task wrench space of the quality stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskSpace {
    /// Q_BF against the OWS ellipsoid (§6.4), torques about the centre of mass; needs a
    /// closed mesh.
    Ows,
    /// The unit ball, torques about the centre of mass (or the bounding-box centre of
    /// an open mesh) with λ the largest vertex distance.
    Sphere,
}

impl TaskSpace {
    /// The name used in files (`grasp quality --tws`).
    pub fn name(self) -> &'static str {
        match self {
            TaskSpace::Ows => "ows",
            TaskSpace::Sphere => "sphere",
        }
    }
}

/// The quality threshold of stage 4.
#[derive(Debug, Clone, PartialEq)]
pub enum MinQuality {
    /// Certified force closure (Q > 0).
    ForceClosure,
    /// Q certified above this value.
    Value(f64),
    /// Q certified above the upper bound of the human-like grasp in this file (the
    /// `objects/*.human.json` form).
    Human(PathBuf),
}

/// Which contact generator stage 1 uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Generator {
    /// One contact per finger, found by posing the hand ([`crate::stages::HandContacts`]).
    Hand,
    /// Independent uniform contacts, as in the chapter.
    Uniform,
}

/// How to build the default pipeline. Every length in m, angle in rad.
#[derive(Debug, Clone, PartialEq)]
pub struct SetupOptions {
    /// Friction coefficient μ.
    pub mu: f64,
    /// Torsional friction length γ of soft fingers, in m ([`grasp::Friction::soft`]);
    /// `None` takes the hand sidecar's `torsion` (0, point contacts, by default).
    pub torsion: Option<f64>,
    /// Scale of the mesh file (0.001 for mm).
    pub scale: f64,
    /// The task wrench space.
    pub tws: TaskSpace,
    /// The quality threshold.
    pub min_quality: MinQuality,
    /// Relative tolerance of the reported quality bounds.
    pub rel_tol: f64,
    /// OWS surface samples and their seed (the same defaults as `grasp quality`, so that
    /// a plan's bounds can be checked there).
    pub ows_samples: usize,
    /// Seed of the OWS samples.
    pub ows_seed: u64,
    /// Smallest distance of a contact from a sharp edge (stage 5).
    pub edge_distance: f64,
    /// Dihedral angle above which an edge is sharp.
    pub sharp_angle: f64,
    /// The contact generator.
    pub generator: Generator,
    /// The IK settings.
    pub ik: IkConfig,
    /// The collision tolerances.
    pub collision: CollisionConfig,
    /// Skip the collision stage.
    pub no_collision: bool,
    /// A table the object stands on, which no link may reach below.
    pub table: Table,
}

/// A horizontal table under the object (see [`collision::CollisionConfig::table`]):
/// `Setup::load` resolves it into `SetupOptions::collision.table`, which `Table::None`
/// leaves as given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Table {
    /// None: the hand may approach from anywhere.
    #[default]
    None,
    /// At the object's lowest point (its bounding box's bottom): the object rests on it.
    Base,
    /// At this height in the object frame, in m (after `scale`).
    At(f64),
}

impl Default for SetupOptions {
    fn default() -> Self {
        Self {
            mu: 0.5,
            torsion: None,
            scale: 1.0,
            tws: TaskSpace::Ows,
            min_quality: MinQuality::ForceClosure,
            rel_tol: 1e-3,
            ows_samples: 5000,
            ows_seed: 1,
            edge_distance: 0.005,
            sharp_angle: object::DEFAULT_SHARP_ANGLE,
            generator: Generator::Hand,
            ik: IkConfig { restarts: 8, ..IkConfig::default() },
            collision: CollisionConfig::default(),
            no_collision: false,
            table: Table::None,
        }
    }
}

/// Relative tolerance of the screening quality evaluation (stage 4).
pub const SCREEN_REL_TOL: f64 = 1e-2;

/// The human-like grasp's quality, when it sets the threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanReference {
    /// The file.
    pub path: PathBuf,
    /// Its certified bounds.
    pub quality: Bounds,
}

/// Everything built once per (hand, object): the loaded files and the stage inputs.
pub struct Setup {
    /// The hand folder.
    pub hand_path: PathBuf,
    /// The object file.
    pub object_path: PathBuf,
    /// The hand.
    pub hand: Hand,
    /// The object mesh, oriented outward.
    pub mesh: Arc<Mesh>,
    /// Its validation report.
    pub report: MeshReport,
    /// The friction coefficient, and the fingers' torsional friction when they are soft.
    pub friction: Friction,
    /// The torque reference of the quality stage.
    pub reference: TorqueReference,
    /// The OWS ellipsoid (for [`TaskSpace::Ows`]).
    pub ellipsoid: Option<OwsEllipsoid>,
    /// The sharp edges.
    pub edges: Arc<SharpEdges>,
    /// The threshold of stage 4.
    pub min_quality: f64,
    /// The human-like grasp, when it sets the threshold.
    pub human: Option<HumanReference>,
    /// The options used.
    pub options: SetupOptions,
    /// The object's collision mesh (BVH and pseudo-normals).
    pub collider: Arc<ObjectCollider>,
    /// The collision checker.
    pub checker: Option<Arc<Checker>>,
    /// Wall time of the setup.
    pub elapsed: Duration,
    /// The hand's span: the largest fingertip distance over random configurations, in m.
    pub hand_span: f64,
}

fn check_positive(what: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::Option { what, value: value.to_string(), need: "a positive, finite number" })
    }
}

/// Loads a hand folder, insisting on its sidecar.
pub fn load_hand(path: &Path) -> Result<Hand, Error> {
    if !path.exists() {
        return Err(Error::Missing { what: "hand", path: path.to_path_buf() });
    }
    let sidecar = if path.is_dir() { path.join("hand.toml") } else { path.to_path_buf() };
    if sidecar.extension().is_some_and(|e| e == "urdf") || !sidecar.exists() {
        return Err(Error::NoSidecar { path: path.to_path_buf() });
    }
    Hand::load(&sidecar).map_err(|source| Error::Hand { path: path.to_path_buf(), source })
}

/// Loads and orients an object mesh.
pub fn load_object(path: &Path, scale: f64) -> Result<(Mesh, MeshReport), Error> {
    if !path.exists() {
        return Err(Error::Missing { what: "object", path: path.to_path_buf() });
    }
    let mut mesh = Mesh::load(path, object::LoadOptions { scale })
        .map_err(|source| Error::Object { path: path.to_path_buf(), source })?;
    mesh.orient();
    let report = mesh.report();
    Ok((mesh, report))
}

/// An object whose smallest bounding-box side is more than this many hand spans is
/// reported by [`Setup::size_warning`].
pub const TOO_LARGE_SPANS: f64 = 3.0;
/// An object whose largest bounding-box side is less than this fraction of the hand's
/// span is reported by [`Setup::size_warning`].
pub const TOO_SMALL_SPANS: f64 = 0.01;

/// A warning when an object with bounding-box sides `sides` (m, read at `scale`) is far
/// from the size of a hand of span `span` (m), as a mesh in the wrong unit makes it (the
/// planner then finds no grasp, and its rejections do not say why): the smallest side
/// above [`TOO_LARGE_SPANS`] spans, or the largest below [`TOO_SMALL_SPANS`] of one.
pub fn size_warning(sides: &nalgebra::Vector3<f64>, span: f64, scale: f64) -> Option<String> {
    // Three significant digits at any size.
    let m = |x: f64| if x >= 0.01 { format!("{x:.3}") } else { format!("{x:.3e}") };
    let box_text = format!("{} × {} × {} m", m(sides.x), m(sides.y), m(sides.z));
    let span_text = m(span);
    if sides.min() > TOO_LARGE_SPANS * span {
        Some(format!(
            "the object is {box_text} (at --scale {scale}), every side over {TOO_LARGE_SPANS} times the hand's span \
             of {span_text} m: no precision grasp can reach across it. If the mesh is not in m, give --scale \
             (0.001 for mm)"
        ))
    } else if sides.max() < TOO_SMALL_SPANS * span {
        Some(format!(
            "the object is {box_text} (at --scale {scale}), under {TOO_SMALL_SPANS} of the hand's span of {span_text} \
             m. If the mesh is in m, drop --scale or give 1"
        ))
    } else {
        None
    }
}

impl Setup {
    /// A warning when the object's size is far from the hand's, as a mesh in the wrong
    /// unit makes it: see [`size_warning`].
    pub fn size_warning(&self) -> Option<String> {
        let (lo, hi) = self.mesh.bounding_box();
        size_warning(&(hi - lo), self.hand_span, self.options.scale)
    }

    /// Loads the hand and object and builds every stage's input.
    pub fn load(hand_path: &Path, object_path: &Path, options: SetupOptions) -> Result<Self, Error> {
        let start = Instant::now();
        check_positive("mu", options.mu)?;
        check_positive("scale", options.scale)?;
        if !(options.rel_tol > 0.0 && options.rel_tol < 1.0) {
            return Err(Error::Option {
                what: "rel_tol",
                value: options.rel_tol.to_string(),
                need: "a number in (0, 1)",
            });
        }
        if !(options.edge_distance.is_finite() && options.edge_distance >= 0.0) {
            return Err(Error::Option {
                what: "edge distance",
                value: options.edge_distance.to_string(),
                need: "a non-negative, finite length in m",
            });
        }
        let friction = Friction::new(options.mu).map_err(Error::Grasp)?;
        let hand = load_hand(hand_path)?;
        let friction = Friction::soft(friction.mu(), options.torsion.unwrap_or(hand.torsion)).map_err(Error::Grasp)?;
        let (mesh, report) = load_object(object_path, options.scale)?;
        if options.tws == TaskSpace::Ows && !report.is_closed_solid() {
            return Err(Error::NotClosed { path: object_path.to_path_buf(), report: format!("{report:?}") });
        }
        let (ellipsoid, reference) = match options.tws {
            TaskSpace::Ows => {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(options.ows_seed);
                let cfg = OwsConfig { samples: options.ows_samples, reference: None, torque_length: None };
                let ows = ObjectWrenchSpace::sample(&mesh, &cfg, &mut rng)?;
                let e = OwsEllipsoid::new(&ows, None)?;
                let r = *e.reference();
                (Some(e), r)
            }
            TaskSpace::Sphere => {
                let c = if report.is_closed_solid() {
                    mesh.mass_properties().center_of_mass
                } else {
                    let (lo, hi) = mesh.bounding_box();
                    nalgebra::center(&lo, &hi)
                };
                let length = mesh.vertices().iter().map(|v| (v - c).norm()).fold(0.0, f64::max).max(1e-9);
                (None, TorqueReference::new([c.x, c.y, c.z], length).map_err(Error::Grasp)?)
            }
        };
        let edges = Arc::new(SharpEdges::new(&mesh, options.sharp_angle));
        let collider = ObjectCollider::new(&mesh)?;
        let mut options = options;
        options.collision.table = match options.table {
            Table::None => options.collision.table,
            Table::Base => Some(mesh.bounding_box().0.z),
            Table::At(z) => Some(z),
        };
        let checker = if options.no_collision {
            None
        } else {
            Some(Arc::new(Checker::new(hand.clone(), collider.clone(), options.collision)?))
        };
        let mut setup = Self {
            hand_path: hand_path.to_path_buf(),
            object_path: object_path.to_path_buf(),
            hand,
            mesh: Arc::new(mesh),
            report,
            friction,
            reference,
            ellipsoid,
            edges,
            min_quality: 0.0,
            human: None,
            options,
            collider: Arc::new(collider),
            checker,
            elapsed: Duration::ZERO,
            hand_span: 0.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(setup.options.ik.seed);
        setup.hand_span = setup.hand.span(&mut rng, hand_kinematics::SPAN_SAMPLES);
        match setup.options.min_quality.clone() {
            MinQuality::ForceClosure => {}
            MinQuality::Value(v) => {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(Error::Option {
                        what: "min quality",
                        value: v.to_string(),
                        need: "a non-negative, finite number",
                    });
                }
                setup.min_quality = v;
            }
            MinQuality::Human(path) => {
                let grasp = crate::output::read_first_grasp(&path)?;
                let bounds = match setup.evaluator(setup.options.rel_tol, Goal::Value).quality(&grasp).quality {
                    Quality::ForceClosure(b) => b,
                    q => {
                        return Err(Error::Human {
                            path,
                            detail: format!("the human-like grasp is not force closure ({q:?})"),
                        });
                    }
                };
                setup.min_quality = bounds.upper;
                setup.human = Some(HumanReference { path, quality: bounds });
            }
        }
        setup.elapsed = start.elapsed();
        Ok(setup)
    }

    /// The quality evaluator of the chosen task space with these tolerances.
    pub fn evaluator(&self, rel_tol: f64, goal: Goal) -> Box<dyn QualityEvaluator + Send + Sync> {
        let config = QualityConfig { rel_tol, goal, ..QualityConfig::default() };
        match &self.ellipsoid {
            Some(e) => Box::new(OwsEvaluator { friction: self.friction, ellipsoid: *e, config }),
            None => Box::new(
                SphereEvaluator::new(self.friction, self.reference, Method::Exact)
                    .expect("the exact method has no edge count to refuse")
                    .with_config(config),
            ),
        }
    }

    /// The IK solver of the setup.
    pub fn ik(&self) -> IkSolver {
        IkSolver::new(self.hand.clone(), self.options.ik)
    }

    /// The default stages.
    pub fn stages(&self) -> Result<Stages, Error> {
        let k = self.hand.fingers.len();
        let no_area = || Error::NoArea { path: self.object_path.clone() };
        let ik = Arc::new(self.ik());
        let generator: Box<dyn grasp::ContactGenerator + Send + Sync> = match self.options.generator {
            Generator::Hand => {
                let mut g = HandContacts::new(self.mesh.clone(), self.collider.clone(), Arc::new(self.hand.clone()))
                    .ok_or_else(no_area)?;
                g.checker = self.checker.clone();
                g.ik = Some(ik.clone());
                g.edges = Some((self.edges.clone(), self.options.edge_distance));
                g.constraints = Some(self.hand.constraints);
                Box::new(g)
            }
            Generator::Uniform => Box::new(SurfaceContacts::new(self.mesh.clone(), k).ok_or_else(no_area)?),
        };
        let collision: Box<dyn grasp::CollisionChecker + Send + Sync> = match &self.checker {
            Some(c) => Box::new(ArcChecker(c.clone())),
            None => Box::new(grasp::NoCollisionCheck),
        };
        Ok(Stages {
            generator,
            constraints: Box::new(GripperConstraints { constraints: self.hand.constraints }),
            force_closure: Box::new(ConeHeuristic { friction: self.friction }),
            quality: self.evaluator(SCREEN_REL_TOL, Goal::Threshold(self.min_quality)),
            min_quality: self.min_quality,
            measure: self.evaluator(self.options.rel_tol, Goal::Value),
            edges: Box::new(EdgeCheck { edges: self.edges.clone(), min_distance: self.options.edge_distance }),
            ik: Box::new(ArcIk(ik)),
            collision,
        })
    }

    /// The default planner.
    pub fn planner(&self) -> Result<crate::Planner, Error> {
        Ok(crate::Planner::new(self.stages()?))
    }

    /// The quality of a grasp with the reported tolerance (for re-checks).
    pub fn measure(&self, grasp: &Grasp) -> Quality {
        self.evaluator(self.options.rel_tol, Goal::Value).quality(grasp).quality
    }
}

struct ArcChecker(Arc<Checker>);

/// The IK solver shared by the contact generator (which slides pads onto the surface)
/// and the IK stage.
struct ArcIk(Arc<IkSolver>);

impl grasp::HandConfigurator for ArcIk {
    fn configure(&self, grasp: &Grasp) -> Result<grasp::HandConfiguration, grasp::Rejection> {
        self.0.configure(grasp)
    }

    fn configure_near(
        &self,
        grasp: &Grasp,
        hint: &grasp::HandConfiguration,
    ) -> Result<grasp::HandConfiguration, grasp::Rejection> {
        self.0.configure_near(grasp, hint)
    }
}

impl grasp::CollisionChecker for ArcChecker {
    fn check(&self, grasp: &Grasp, configuration: &grasp::HandConfiguration) -> Result<(), grasp::Collision> {
        self.0.check(grasp, configuration)
    }
}
