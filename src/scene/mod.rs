//! Scene files: robot, path and study, read from TOML and validated.
//!
//! ```no_run
//! let scene = cableloop::scene::Scene::load("scenes/cirp2018.toml").unwrap();
//! assert_eq!(scene.robot.cables.len(), 3);
//! ```

pub mod design;
mod file;
mod validate;

pub use validate::{design_value, map_grid, map_region};

pub use file::{
    CableFile, CompensateFile, ContactModel, DynamicFile, EndEffectorFile, FreeFile,
    InterferenceFile, LoopFile, MapFile, MechanismFile, OptimizeFile, PartFile, PathFile,
    PlatformFile, SceneFile, ShapeFile, SimulationFile, StudyFile, SupportFile,
};

use crate::model::interference::Interference;
use crate::model::{Mechanism, Path, Robot};
use std::fmt;

/// What a scene asks `cableloop run` to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// Loop tension differences δt = t2 − t1 [N], in the order given.
    pub delta_t: Vec<f64>,
}

/// Settings of the simulation, validated (see [`SimulationFile`] for each field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    pub contact: ContactModel,
    /// [s]
    pub timestep: f64,
    /// [1/s]
    pub settle_damping: f64,
    /// [J]
    pub settle_kinetic_energy: f64,
    /// [N, N·m]
    pub settle_residual: f64,
    pub max_steps: usize,
    /// [m]
    pub position_tolerance: f64,
    pub max_corrections: usize,
}

/// The dynamic run, validated (see [`DynamicFile`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamic {
    /// [s]
    pub duration: f64,
    /// [N]
    pub delta_t: f64,
    pub ee_turns: f64,
    /// [Hz]
    pub sample_rate: f64,
    /// [1/s]
    pub body_damping: f64,
}

/// The workspace map, validated (see [`MapFile`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MapSettings {
    /// [x0, x1, y0, y1], frame b [m], x0 < x1, y0 < y1.
    pub region: [f64; 4],
    /// [nx, ny], each ≥ 2.
    pub grid: [usize; 2],
    /// [N]
    pub delta_t: Vec<f64>,
}

/// The compensation study, validated (see [`CompensateFile`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Compensate {
    /// Desired end-effector orientation at s = 0 and s = 1 [rad].
    pub ee_orientation: [f64; 2],
    /// [N]
    pub delta_t: Vec<f64>,
    /// ≥ 2.
    pub samples: usize,
}

impl Compensate {
    /// The desired absolute end-effector orientation at normalised arc length `s` [rad].
    pub fn ee_at(&self, s: f64) -> f64 {
        self.ee_orientation[0] + (self.ee_orientation[1] - self.ee_orientation[0]) * s
    }
}

/// A design parameter `cableloop optimize` may change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignField {
    /// `cables[i].exit`: A_i, frame b.
    Exit(usize),
    /// `cables[i].anchor` of a plain cable: B_i, frame p.
    Anchor(usize),
    /// `platform.com`: H, frame p.
    Com,
    /// `loops[j].drum_centre`, frame p (the strands' anchors move with it).
    DrumCentre(usize),
    /// `loops[j].drum_radius` (the strands' anchors stay on the rim, on the same side).
    DrumRadius(usize),
}

impl DesignField {
    /// Scalars this field contributes to the design vector.
    pub fn dim(&self) -> usize {
        match self {
            Self::DrumRadius(_) => 1,
            _ => 2,
        }
    }
}

/// One free parameter with its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// The scene field as written (`cables[2].anchor`).
    pub name: String,
    pub field: DesignField,
    /// One bound per coordinate, lower ≤ upper; the scene's value lies between them.
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

/// The design optimisation, validated (see [`OptimizeFile`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Optimize {
    pub free: Vec<FreeParameter>,
    /// [N]
    pub delta_t: f64,
    /// [N]
    pub tension_margin: f64,
    /// Largest allowed |θn| [rad], if any.
    pub max_natural_inclination: Option<f64>,
    pub samples: usize,
    pub seed: u64,
    pub particles: usize,
    pub iterations: usize,
    pub polish_iterations: usize,
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub robot: Robot,
    pub path: Path,
    pub study: Study,
    /// The MP's parts; `None` when the scene has no `[mechanism]` (no simulation then).
    pub mechanism: Option<Mechanism>,
    pub simulation: Simulation,
    pub dynamic: Dynamic,
    pub map: MapSettings,
    pub compensate: Compensate,
    /// `None` without an `[optimize]` section.
    pub optimize: Option<Optimize>,
    /// `None` without an `[interference]` section (no checks then).
    pub interference: Option<Interference>,
}

/// A scene that could not be read: the file, the field and the problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneError {
    pub file: String,
    /// Dotted path of the offending field (`platform.mass`, `cables[2].exit`), or a position
    /// (`line 4, column 7`) for a syntax error.
    pub field: String,
    pub problem: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file, self.field, self.problem)
    }
}

impl std::error::Error for SceneError {}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: file.clone(),
            field: "(file)".into(),
            problem: format!("cannot read: {e}"),
        })?;
        Self::from_toml(&text, &file)
    }

    /// Parses and validates scene text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, SceneError> {
        Self::from_file(&parse(text, file)?, file)
    }

    /// Validates a parsed scene; `file` names it in errors.
    pub fn from_file(raw: &SceneFile, file: &str) -> Result<Self, SceneError> {
        validate::validate(raw).map_err(|(field, problem)| SceneError {
            file: file.to_string(),
            field,
            problem,
        })
    }
}

/// Parses scene text into the unvalidated [`SceneFile`], naming the field on failure.
pub fn parse(text: &str, file: &str) -> Result<SceneFile, SceneError> {
    let err = |field: String, problem: String| SceneError {
        file: file.to_string(),
        field,
        problem,
    };
    let de = toml::Deserializer::parse(text)
        .map_err(|e| err(position(text, e.span()), e.message().to_string()))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let field = if field == "." || field.is_empty() {
            position(text, inner.span())
        } else {
            field
        };
        err(field, inner.message().to_string())
    })
}

fn position(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    match span {
        Some(r) => {
            let before = &text[..r.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}")
        }
        None => "(document)".into(),
    }
}
