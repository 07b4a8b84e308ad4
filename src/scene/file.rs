//! The scene file as written on disk (TOML, read with serde).
//!
//! These types mirror the file one to one. The sections whose rules span several fields (the
//! robot: platform, cables and loops; the path; the mechanism; `[optimize]`;
//! `[interference]`) are checked after reading, by [`super::Scene::from_file`], into
//! [`crate::model::Robot`], [`crate::model::Path`] and the other checked types; the sections
//! whose every rule concerns one field ([`super::settings`]) are checked while they are read.
//! Units are SI throughout (m, kg, N, N/m, m/s²); the README's schema table lists every field
//! with its unit and frame.

use super::exact;
use super::settings::{Compensate, Dynamic, Map, Simulation, Study};
use super::values::{Finite, Positive};
use crate::model::interference::Body;
use serde::Deserialize;

/// A whole scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// 2 (the default); a spatial scene (3) is read by [`super::spatial`].
    #[serde(default)]
    pub dimension: Option<super::values::Two>,
    /// Free text shown in reports.
    #[serde(default)]
    pub name: Option<String>,
    pub platform: PlatformFile,
    /// Every cable, plain or loop strand, in order; C1 is `cables[0]`.
    pub cables: Vec<CableFile>,
    /// Cable loops; each names two of `cables` as its strands.
    #[serde(default)]
    pub loops: Vec<LoopFile>,
    pub path: PathFile,
    #[serde(default)]
    pub study: Study,
    /// The MP's parts for the simulation; without it the simulation is not available.
    #[serde(default)]
    pub mechanism: Option<MechanismFile>,
    #[serde(default)]
    pub simulation: Simulation,
    #[serde(default)]
    pub dynamic: Dynamic,
    #[serde(default)]
    pub map: Map,
    #[serde(default)]
    pub compensate: Compensate,
    #[serde(default)]
    pub optimize: Option<OptimizeFile>,
    #[serde(default)]
    pub interference: Option<InterferenceFile>,
    /// The tension bounds and distribution; required when the cables fix the pose
    /// (determined or redundant robots), else unused.
    #[serde(default)]
    pub tensions: Option<super::Tensions>,
}

/// The design optimisation of `cableloop optimize`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeFile {
    /// The free design parameters and their bounds.
    pub free: Vec<FreeFile>,
    /// Design δt at which the worst |θp| is minimised [N]; default: the largest study δt.
    #[serde(default)]
    pub delta_t: Option<f64>,
    /// Every tension at every path sample and every study δt must be at least this [N];
    /// default 1.
    #[serde(default)]
    pub tension_margin: Option<f64>,
    /// Largest allowed natural inclination |θn| at any path sample [deg]; default: no limit.
    #[serde(default)]
    pub max_natural_inclination: Option<f64>,
    /// Path samples used by the objective; default 61.
    #[serde(default)]
    pub samples: Option<usize>,
    /// Seed of the particle swarm's random numbers; default 2018.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Particles of the swarm; default 24.
    #[serde(default)]
    pub particles: Option<usize>,
    /// Iterations of the swarm; default 40.
    #[serde(default)]
    pub iterations: Option<usize>,
    /// Iterations of the Nelder–Mead polish; default 150.
    #[serde(default)]
    pub polish_iterations: Option<usize>,
}

/// One free design parameter.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeFile {
    /// The scene field: `cables[i].exit`, `cables[i].anchor` (plain cables), `platform.com`,
    /// `loops[j].drum_centre` (the strands' anchors move with it) or `loops[j].drum_radius`.
    pub parameter: String,
    /// Lower bound, one number per coordinate (2 for a point, 3 in space, 1 for a radius).
    pub lower: Vec<f64>,
    /// Upper bound, as `lower`.
    pub upper: Vec<f64>,
}

/// Shapes of the MP's parts and the clearance the cables need, in a scene of dimension `N`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterferenceFile<const N: usize = 2> {
    /// Smallest allowed distance from a cable to a shape it does not end on, and between two
    /// cables [m]; default 0.005.
    #[serde(default)]
    pub clearance: Option<f64>,
    #[serde(default)]
    pub shapes: Vec<ShapeFile<N>>,
}

/// One part's outline (a solid in space), in frame p (the end-effector's turns with the
/// end-effector).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeFile<const N: usize = 2> {
    /// Name used in reports (`C3×support`).
    pub name: String,
    /// `support` (default), `drum` or `end_effector`: the body the shape moves with.
    #[serde(default)]
    pub body: Body,
    /// On a spatial robot, the loop whose drum or end-effector carries the shape (its name;
    /// default the first loop).
    #[serde(default, rename = "loop")]
    pub loop_name: Option<String>,
    /// In the plane, a convex polygon, counter-clockwise or not, frame p at θ = 0 [m] …
    #[serde(default, deserialize_with = "exact::optional_points")]
    pub polygon: Option<Vec<[f64; N]>>,
    /// … in space the convex hull of these points, frame p at R = I [m] …
    #[serde(default, deserialize_with = "exact::optional_points")]
    pub hull: Option<Vec<[f64; N]>>,
    /// … or a disc (a ball in space): centre (frame p) and radius [m].
    #[serde(default, deserialize_with = "exact::optional_point")]
    pub centre: Option<[f64; N]>,
    #[serde(default)]
    pub radius: Option<f64>,
    /// Cables that end on this shape: checked only for entering it, not for clearance.
    #[serde(default)]
    pub attached: Vec<String>,
}

/// The moving platform taken as one rigid body (support, drum and end-effector together).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    /// Total mass m of the MP [kg].
    pub mass: f64,
    /// Centre of mass H in frame p, `h_p` [m].
    #[serde(deserialize_with = "exact::point")]
    pub com: [f64; 2],
    /// Gravity acceleration in frame b [m/s²]; default `[0, -9.81]`.
    #[serde(default = "default_gravity", deserialize_with = "exact::point")]
    pub gravity: [f64; 2],
}

/// One cable: a plain cable, or one strand of a loop.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableFile {
    /// Unique name (`C1`, `C2`, …).
    pub name: String,
    /// Exit point A_i in frame b [m].
    #[serde(deserialize_with = "exact::point")]
    pub exit: [f64; 2],
    /// Anchor point B_i in frame p [m].
    #[serde(deserialize_with = "exact::point")]
    pub anchor: [f64; 2],
    /// Axial stiffness of the whole cable [N/m]; default 1e5 (or give `modulus` and
    /// `section`).
    #[serde(default)]
    pub stiffness: Option<f64>,
    /// E, Young's modulus of the cable [Pa], with `section`: the stiffness is E·A / L for an
    /// unstretched length L.
    #[serde(default)]
    pub modulus: Option<super::values::Positive>,
    /// A, the cable's cross-section [m²], with `modulus`.
    #[serde(default)]
    pub section: Option<super::values::Positive>,
    /// Axial damping of the whole cable (simulation only) [N·s/m]; default 1000.
    #[serde(default = "default_damping")]
    pub damping: f64,
    /// A pulley entered at `exit`, in the robot's plane (none: the cable leaves from `exit`).
    #[serde(default)]
    pub pulley: Option<PulleyFile>,
}

/// A pulley at a cable's exit ([`crate::model::pulley`]), in a scene of dimension `N`: in space
/// a swivel pulley, in the plane the same with its groove in the robot's plane (its swivel
/// locked by symmetry, so no `reference`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PulleyFile<const N: usize = 2> {
    /// The axis k, frame b, any length > 0: the cable's direction of travel where it enters
    /// the groove at the exit.
    #[serde(deserialize_with = "exact::point")]
    pub axis: [Finite; N],
    /// The groove's radius r > 0 [m].
    pub radius: Positive,
    /// In space, the direction the swivel angle is measured from, frame b (its part normal to
    /// `axis`); default: any direction normal to `axis`. Not read in the plane.
    #[serde(default, deserialize_with = "exact::optional_point")]
    pub reference: Option<[Finite; N]>,
}

/// A cable loop wound round a drum on the MP.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopFile {
    #[serde(default)]
    pub name: Option<String>,
    /// The two strands, by cable name: `[first, second]`; δt = t_second − t_first.
    #[serde(deserialize_with = "exact::strands")]
    pub strands: [String; 2],
    /// Drum centre in frame p [m].
    #[serde(deserialize_with = "exact::point")]
    pub drum_centre: [f64; 2],
    /// Drum radius r_p [m].
    pub drum_radius: f64,
}

/// The prescribed path of P, a polyline through via points.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathFile {
    /// Via points V_1..V_n of P in frame b [m].
    #[serde(deserialize_with = "exact::points")]
    pub via: Vec<[f64; 2]>,
    /// Labels of the via points; default `V1..Vn`.
    #[serde(default)]
    pub via_names: Option<Vec<String>>,
    /// Number of samples, equally spaced in arc length, both ends included; default 301.
    #[serde(default = "default_samples")]
    pub samples: usize,
}

/// Inertial data of one part of the MP.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartFile {
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about the part's centre of mass [kg·m²].
    pub inertia: f64,
}

/// The support: carries the cable anchors; its centre of mass is anywhere.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportFile {
    pub mass: f64,
    /// Centre of mass of the support alone, frame p [m].
    #[serde(deserialize_with = "exact::point")]
    pub com: [f64; 2],
    pub inertia: f64,
}

/// The end-effector: turns about `centre`, where its centre of mass is.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndEffectorFile {
    pub mass: f64,
    pub inertia: f64,
    /// Axis (and centre of mass) of the end-effector, frame p [m].
    #[serde(deserialize_with = "exact::point")]
    pub centre: [f64; 2],
}

/// The articulated MP of the paper's Fig. 1: support, drum (on the loop's drum centre) and
/// end-effector geared to the drum. Masses and centres of mass must add up to `platform`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismFile {
    pub support: SupportFile,
    /// The drum turns about the loop's `drum_centre`, where its centre of mass is.
    pub drum: PartFile,
    pub end_effector: EndEffectorFile,
    /// n = ω_ee / ω_drum relative to the support; default −1.
    #[serde(default = "default_gear_ratio")]
    pub gear_ratio: f64,
    /// Gear mesh stiffness at the end-effector [N·m/rad]; default 5000.
    #[serde(default = "default_gear_stiffness")]
    pub gear_stiffness: f64,
    /// Gear mesh damping at the end-effector [N·m·s/rad]; default 3.
    #[serde(default = "default_gear_damping")]
    pub gear_damping: f64,
}

fn default_damping() -> f64 {
    1000.0
}
fn default_gear_ratio() -> f64 {
    -1.0
}
fn default_gear_stiffness() -> f64 {
    5e3
}
fn default_gear_damping() -> f64 {
    3.0
}
fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}
/// A cable's axial stiffness without `stiffness` or `modulus` and `section` [N/m].
pub const DEFAULT_STIFFNESS: f64 = 1e5;
fn default_samples() -> usize {
    301
}
