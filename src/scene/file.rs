//! The scene file as written on disk (TOML, read with serde).
//!
//! These types mirror the file one to one; nothing here is validated yet. [`super::Scene::load`]
//! turns them into the checked [`crate::model::Robot`], [`crate::model::Path`] and
//! [`super::Study`]. Units are SI throughout (m, kg, N, N/m, m/s²); the README's schema table
//! lists every field with its unit and frame.

use serde::Deserialize;

/// A whole scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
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
    pub study: StudyFile,
}

/// The moving platform taken as one rigid body (support, drum and end-effector together).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    /// Total mass m of the MP [kg].
    pub mass: f64,
    /// Centre of mass H in frame p, `h_p` [m].
    pub com: [f64; 2],
    /// Gravity acceleration in frame b [m/s²]; default `[0, -9.81]`.
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
}

/// One cable: a plain cable, or one strand of a loop.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableFile {
    /// Unique name (`C1`, `C2`, …).
    pub name: String,
    /// Exit point A_i in frame b [m].
    pub exit: [f64; 2],
    /// Anchor point B_i in frame p [m].
    pub anchor: [f64; 2],
    /// Axial stiffness of the whole cable [N/m]; default 1e5.
    #[serde(default = "default_stiffness")]
    pub stiffness: f64,
}

/// A cable loop wound round a drum on the MP.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopFile {
    #[serde(default)]
    pub name: Option<String>,
    /// The two strands, by cable name: `[first, second]`; δt = t_second − t_first.
    pub strands: [String; 2],
    /// Drum centre in frame p [m].
    pub drum_centre: [f64; 2],
    /// Drum radius r_p [m].
    pub drum_radius: f64,
}

/// The prescribed path of P, a polyline through via points.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathFile {
    /// Via points V_1..V_n of P in frame b [m].
    pub via: Vec<[f64; 2]>,
    /// Labels of the via points; default `V1..Vn`.
    #[serde(default)]
    pub via_names: Option<Vec<String>>,
    /// Number of samples, equally spaced in arc length, both ends included; default 301.
    #[serde(default = "default_samples")]
    pub samples: usize,
}

/// What `cableloop run` computes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Loop tension differences δt = t2 − t1 to study [N].
    #[serde(default = "default_delta_t")]
    pub delta_t: Vec<f64>,
}

impl Default for StudyFile {
    fn default() -> Self {
        Self {
            delta_t: default_delta_t(),
        }
    }
}

fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}
fn default_stiffness() -> f64 {
    1e5
}
fn default_samples() -> usize {
    301
}
fn default_delta_t() -> Vec<f64> {
    vec![0.0]
}
