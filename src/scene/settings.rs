//! The sections of a scene whose every rule concerns one field: read and checked in one go
//! (their fields are [`super::values`] types), so each is one type, the file's and the
//! program's. Every default is the type's `Default`.
//!
//! - [`Study`]: what `cableloop run` computes;
//! - [`Simulation`]: the rapier2d simulation and its quasi-static settling;
//! - [`Dynamic`]: the timed run of `cableloop simulate`;
//! - [`Map`]: the workspace map of `cableloop map`;
//! - [`Compensate`]: the model-based compensation of `cableloop compensate`;
//! - [`Tensions`]: the tension bounds and distribution of a robot whose cables fix its pose.
//!
//! Where a default is another section's value (the map's region from the path, the loads of
//! the map and the compensation from the study) the field is optional and [`super::Scene`]
//! resolves it.

use super::values::{Count, DeltaTs, Finite, Grid, NonNegative, Positive, Region};
use crate::model::ContactModel;
use serde::Deserialize;

/// What `cableloop run` computes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Study {
    /// Loop tension differences δt = t2 − t1 [N], in the order given; default `[0]`.
    pub delta_t: DeltaTs,
}

impl Default for Study {
    fn default() -> Self {
        Self {
            delta_t: DeltaTs::zero(),
        }
    }
}

/// Settings of the rapier2d simulation and of its quasi-static settling.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    /// How loop strands meet the drum: `wrap` (default: the physical drum, strands leaving at
    /// their tangent points) or `fixed` (the paper's anchor points). The statics-based tools
    /// (`map`, `optimize`, `compensate`) take the same model by default.
    pub contact: ContactModel,
    /// Time step [s]; default 0.001.
    pub timestep: Positive,
    /// Extra linear and angular damping of every body while settling [1/s]; default 10
    /// (rapier's body damping: proportional to velocity, so it does not move the equilibrium).
    pub settle_damping: NonNegative,
    /// Settled when the kinetic energy is below this [J] (default 1e-12) …
    pub settle_kinetic_energy: Positive,
    /// … and every component of the residual wrench is below this [N, N·m] (default 1e-6).
    pub settle_residual: Positive,
    /// Steps allowed per settling (each winch correction settles again); default 20000.
    pub max_steps: Count<1>,
    /// Required |P − p| after the winch corrections [m]; default 1e-6.
    pub position_tolerance: Positive,
    /// Winch corrections allowed per pose; default 12.
    pub max_corrections: Count<1>,
    /// Settle by dynamic relaxation (default true): fictitious inertias, cables and gear
    /// softened with their forces kept, a longer time step, and the rest confirmed with the
    /// physical ones (see `sim::relax`); false: the physical dynamics at `timestep` throughout.
    pub relaxation: bool,
}

impl Default for Simulation {
    fn default() -> Self {
        let p = |v| Positive::new(v).expect("a positive default");
        Self {
            contact: ContactModel::default(),
            timestep: p(1e-3),
            settle_damping: NonNegative::new(10.0).expect("a non-negative default"),
            settle_kinetic_energy: p(1e-12),
            settle_residual: p(1e-6),
            max_steps: Count::new(20_000).expect("a count default"),
            position_tolerance: p(1e-6),
            max_corrections: Count::new(12).expect("a count default"),
            relaxation: true,
        }
    }
}

/// The timed run of `cableloop simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dynamic {
    /// Time for P to travel the whole path [s]; default 30.
    pub duration: Positive,
    /// Time P rests at every via point, in addition [s]; default 0 (P passes the via points,
    /// at rest for an instant).
    pub dwell: NonNegative,
    /// Loop tension difference the load moment imposes [N]; default 20.
    pub delta_t: Finite,
    /// End-effector turns out and back, relative to the support; default 2.
    pub ee_turns: Finite,
    /// Rows per simulated second written to dynamic.csv [Hz]; default 100.
    pub sample_rate: Positive,
    /// Body damping during the run [1/s]; default 0.5. The cables' damping cannot reach the
    /// MP's pendulum mode (it does not stretch them), so this stands for air and joint losses.
    pub body_damping: NonNegative,
}

impl Default for Dynamic {
    fn default() -> Self {
        let p = |v| Positive::new(v).expect("a positive default");
        let f = |v| Finite::new(v).expect("a finite default");
        Self {
            duration: p(30.0),
            dwell: NonNegative::new(0.0).expect("a non-negative default"),
            delta_t: f(20.0),
            ee_turns: f(2.0),
            sample_rate: p(100.0),
            body_damping: NonNegative::new(0.5).expect("a non-negative default"),
        }
    }
}

/// The workspace map of `cableloop map`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Map {
    /// [x0, x1, y0, y1] in frame b [m]; default: the path's bounding box grown by 0.4 m
    /// ([`super::Scene::map_region`]).
    pub region: Option<Region>,
    /// [nx, ny] grid points; default [121, 81].
    pub grid: Grid,
    /// δt values [N]; default: the study's ([`super::Scene::map_delta_t`]).
    pub delta_t: Option<DeltaTs>,
}

/// The model-based compensation of `cableloop compensate`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Compensate {
    /// Desired absolute end-effector orientation at the start and at the end of the path,
    /// linear in arc length between them [deg]; default `[0, 0]` (held level).
    pub ee_orientation: [Finite; 2],
    /// Loads, as loop tension differences δt [N]; default: the study's
    /// ([`super::Scene::compensate_delta_t`]).
    pub delta_t: Option<DeltaTs>,
    /// Path samples, equally spaced in arc length, both ends included; default 61.
    pub samples: Count<2>,
}

impl Default for Compensate {
    fn default() -> Self {
        let zero = Finite::new(0.0).expect("finite");
        Self {
            ee_orientation: [zero, zero],
            delta_t: None,
            samples: Count::new(61).expect("a count default"),
        }
    }
}

impl Compensate {
    /// The desired absolute end-effector orientation at normalised arc length `s` [rad].
    pub fn ee_at(&self, s: f64) -> f64 {
        let [a, b] = self.ee_orientation.map(|v| v.get().to_radians());
        a + (b - a) * s
    }
}

/// The tension bounds and the distribution method of a determined or redundant robot (its
/// cables fix the MP's pose, [`crate::model::RobotClass`]): `cableloop solve`'s tension
/// distribution, and the winch lengths set from it. Every cable takes the same bounds.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tensions {
    /// t_min [N].
    pub min: NonNegative,
    /// t_max [N] (above `min`, checked with the scene).
    pub max: Positive,
    /// The distribution that sets the winch lengths: `minimum-norm` (default) or
    /// `closed-form`; `solve` reports both.
    #[serde(default)]
    pub method: crate::solvers::distribution::Method,
}

impl Tensions {
    /// The bounds of `cables` cables.
    pub fn bounds(&self, cables: usize) -> crate::solvers::distribution::Bounds {
        crate::solvers::distribution::Bounds::uniform(cables, self.min.get(), self.max.get())
    }
}
