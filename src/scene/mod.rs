//! Scene files: robot, path and study, read from TOML and validated.
//!
//! ```no_run
//! let scene = cableloop::scene::Scene::load("scenes/cirp2018.toml").unwrap();
//! assert_eq!(scene.robot.cables.len(), 3);
//! ```
//!
//! - [`file`]: the file as written (serde), for the sections checked after reading;
//! - [`settings`]: the sections checked while they are read ([`Study`], [`Simulation`],
//!   [`Dynamic`], [`Map`], [`Compensate`]), one type each;
//! - [`values`]: the value types that check themselves (finite, positive, counts, loads,
//!   map regions and grids);
//! - the rules of the robot (`robot`), the path (`path`), the mechanism (`mechanism`),
//!   [`optimize`] and `interference`, each naming the field it checks;
//! - [`design`]: design vectors applied to a scene and written back into its text.

mod check;
pub mod design;
mod exact;
mod file;
mod interference;
mod mechanism;
pub mod optimize;
mod path;
mod robot;
pub mod settings;
pub mod spatial;
pub mod values;

pub use file::{
    CableFile, EndEffectorFile, FreeFile, InterferenceFile, LoopFile, MechanismFile, OptimizeFile,
    PartFile, PathFile, PlatformFile, SceneFile, ShapeFile, SupportFile,
};
pub use optimize::{DesignField, FreeParameter, Optimize, design_field, design_value};
pub use settings::{Compensate, Dynamic, Map, Simulation, Study, Tensions};
pub use spatial::{SpatialScene, SpatialSceneFile};
pub use values::{DeltaTs, Grid, Region};

pub use crate::model::ContactModel;
use crate::model::interference::Interference;
use crate::model::{Mechanism, Path, Robot};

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
    pub map: Map,
    pub compensate: Compensate,
    /// `None` without an `[optimize]` section.
    pub optimize: Option<Optimize>,
    /// `None` without an `[interference]` section (no checks then).
    pub interference: Option<Interference>,
    /// The tension bounds and distribution (`Some` for a determined or redundant robot).
    pub tensions: Option<Tensions>,
}

/// A scene that could not be read: the file, the field and the problem.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}: {field}: {problem}")]
pub struct SceneError {
    pub file: String,
    /// Dotted path of the offending field (`platform.mass`, `cables[2].exit`), or a position
    /// (`line 4, column 7`) for a syntax error.
    pub field: String,
    pub problem: String,
}

impl SceneError {
    /// A problem at `field`, its file not named yet.
    pub(crate) fn at(field: impl Into<String>, problem: impl Into<String>) -> Self {
        Self {
            file: String::new(),
            field: field.into(),
            problem: problem.into(),
        }
    }

    pub(crate) fn in_file(self, file: &str) -> Self {
        Self {
            file: file.to_string(),
            ..self
        }
    }
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Self, SceneError> {
        let (text, file) = read_text(path.as_ref())?;
        Self::from_toml(&text, &file)
    }

    /// Parses and validates scene text; `file` names it in errors. A spatial scene
    /// (`dimension = 3`) is refused with an error naming `dimension`: read it with
    /// [`AnyScene::from_toml`].
    pub fn from_toml(text: &str, file: &str) -> Result<Self, SceneError> {
        Self::from_file(&parse(text, file)?, file)
    }

    /// Validates a parsed scene; `file` names it in errors.
    pub fn from_file(raw: &SceneFile, file: &str) -> Result<Self, SceneError> {
        validate(raw).map_err(|e| e.in_file(file))
    }

    /// The map's region: the scene's `map.region`, or the path's bounding box grown by 0.4 m.
    pub fn map_region(&self) -> Region {
        self.map.region.unwrap_or_else(|| {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for v in &self.path.via_b {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            Region::new([lo[0] - 0.4, hi[0] + 0.4, lo[1] - 0.4, hi[1] + 0.4])
                .expect("a validated path spans a region")
        })
    }

    /// The map's loads: the scene's `map.delta_t`, or the study's [N].
    pub fn map_delta_t(&self) -> &DeltaTs {
        self.map.delta_t.as_ref().unwrap_or(&self.study.delta_t)
    }

    /// The compensation's loads: the scene's `compensate.delta_t`, or the study's [N].
    pub fn compensate_delta_t(&self) -> &DeltaTs {
        self.compensate
            .delta_t
            .as_ref()
            .unwrap_or(&self.study.delta_t)
    }

    /// The interference checker of the scene's `[interference]` section, if it has one.
    pub fn interference_checker(&self) -> Option<crate::model::interference::Checker> {
        self.interference.as_ref().map(|i| {
            let ee_axis_p = self
                .mechanism
                .as_ref()
                .map_or(nalgebra::Vector2::zeros(), |m| m.end_effector.com_p);
            crate::model::interference::Checker::new(&self.robot, i, ee_axis_p)
        })
    }
}

/// A scene of either dimension.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyScene {
    Planar(Box<Scene>),
    Spatial(Box<SpatialScene>),
}

impl AnyScene {
    /// Reads and validates a scene file of either dimension (its `dimension`, default 2).
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Self, SceneError> {
        let (text, file) = read_text(path.as_ref())?;
        Self::from_toml(&text, &file)
    }

    /// Parses and validates scene text of either dimension; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, SceneError> {
        match dimension(text, file)? {
            3 => Ok(Self::Spatial(Box::new(SpatialScene::from_toml(
                text, file,
            )?))),
            _ => Ok(Self::Planar(Box::new(Scene::from_toml(text, file)?))),
        }
    }
}

/// A scene file's text and its name for errors.
pub fn read_text(path: &std::path::Path) -> Result<(String, String), SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        field: "(file)".into(),
        problem: format!("cannot read: {e}"),
    })?;
    Ok((text, file))
}

/// The scene text's `dimension`: 2 (the default) or 3; the error names the field.
pub fn dimension(text: &str, file: &str) -> Result<u8, SceneError> {
    #[derive(serde::Deserialize)]
    struct Peek {
        #[serde(default)]
        dimension: Option<toml::Value>,
    }
    let peek: Peek = deserialize(text, file)?;
    let bad = |problem: String| SceneError {
        file: file.to_string(),
        field: "dimension".into(),
        problem,
    };
    match peek.dimension {
        None => Ok(2),
        Some(toml::Value::Integer(2)) => Ok(2),
        Some(toml::Value::Integer(3)) => Ok(3),
        Some(v) => Err(bad(format!("must be 2 (planar) or 3 (spatial), got {v}"))),
    }
}

/// Validates a parsed scene: the robot, the path, then the sections that depend on them.
fn validate(raw: &SceneFile) -> Result<Scene, SceneError> {
    let robot = robot::robot(raw)?;
    let path = path::path(&raw.path)?;
    let loops = robot.loops.len();
    check::loads("study.delta_t", &raw.study.delta_t, loops, false)?;
    if let Some(d) = &raw.map.delta_t {
        check::loads("map.delta_t", d, loops, false)?;
    }
    if let Some(d) = &raw.compensate.delta_t {
        check::loads("compensate.delta_t", d, loops, false)?;
    }
    let mechanism = match &raw.mechanism {
        Some(m) => Some(mechanism::mechanism(m, &robot)?),
        None => None,
    };
    let interference = match &raw.interference {
        Some(i) => Some(interference::interference(i, &robot, mechanism.as_ref())?),
        None => None,
    };
    let optimize = match &raw.optimize {
        Some(o) => Some(optimize::optimize(o, raw, &raw.study.delta_t.values())?),
        None => None,
    };
    let tensions = check::tensions(
        raw.tensions.as_ref(),
        robot.class(),
        (robot.cables.len(), loops, 3),
    )?;
    Ok(Scene {
        robot,
        path,
        study: raw.study.clone(),
        mechanism,
        simulation: raw.simulation,
        dynamic: raw.dynamic,
        map: raw.map.clone(),
        compensate: raw.compensate.clone(),
        optimize,
        interference,
        tensions,
    })
}

/// Parses scene text into the unvalidated [`SceneFile`], naming the field on failure. A
/// spatial scene's text is refused with an error naming `dimension`.
pub fn parse(text: &str, file: &str) -> Result<SceneFile, SceneError> {
    if dimension(text, file)? == 3 {
        return Err(SceneError {
            file: file.to_string(),
            field: "dimension".into(),
            problem: "this is a spatial scene (dimension = 3); a planar scene file (dimension 2) \
                      is read here"
                .into(),
        });
    }
    deserialize(text, file)
}

/// Deserialises scene text into `T`, naming the field on failure.
pub(crate) fn deserialize<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &str,
) -> Result<T, SceneError> {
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
        let message = inner.message();
        let field = if field != "." && !field.is_empty() {
            field
        } else if let Some(name) = message
            .strip_prefix("missing field `")
            .and_then(|m| m.strip_suffix('`'))
        {
            // A top-level field missing: name it rather than the start of the file.
            name.to_string()
        } else {
            position(text, inner.span())
        };
        err(field, message.to_string())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_missing_fields() {
        assert_eq!(position("a\nbc\nd", Some(4..5)), "line 2, column 3");
        assert_eq!(position("abc", None), "(document)");
        // A missing top-level field is named, a missing nested one names its table.
        let e = parse("[path]\nvia = []\n", "x.toml").unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.problem.as_str()),
            ("platform", "missing field `platform`")
        );
        let e = parse("[platform]\ncom = [0.0, 0.0]\n", "x.toml").unwrap_err();
        assert_eq!(e.field, "platform");
        assert_eq!(e.problem, "missing field `mass`");
        // A one-field rule is checked while reading.
        let e = parse(
            "[platform]\nmass = 1\ncom = [0.0, 0.0]\n[[cables]]\nname = \"a\"\nexit = [0, 1]\n\
             anchor = [0, 0]\n[path]\nvia = [[0, 0], [1, 0]]\n[simulation]\ntimestep = -1\n",
            "x.toml",
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.toml: simulation.timestep: must be > 0, got -1"
        );
    }
}
