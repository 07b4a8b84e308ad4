//! The dynamic mode: P travels the path while the loop's motors turn the end-effector out and
//! back, against the load moment.
//!
//! The run starts from the settled pose at the path's start (see [`super::settle`]) and then
//! follows, for τ = t / T over the duration T:
//! - P along the path segment by segment, at rest at every via point (a polyline's corner
//!   cannot be turned at speed): on each segment the cycloidal law f(u) = u − sin(2πu)/(2π),
//!   the segments' times in proportion to the square roots of their lengths (the same peak
//!   acceleration on each); with `dynamic.dwell` > 0, P also rests that long at every via
//!   point, the end-effector holding still too, so that the MP's swing dies out and the
//!   quasi-static answer can be read there;
//! - the end-effector relative to the support at ψ(τ) = 2π N (1 − cos 2πτ)/2, N turns out at
//!   τ = ½ and back at τ = 1, so the drum at φ = φ_0 + ψ/n;
//! - winch lengths from a feed-forward table made by the simulation itself: before the run,
//!   the MP is settled (quasi-statically, under the same δt) at [`FEEDFORWARD_POINTS`] points
//!   equally spaced in s, the settled winch lengths are relabelled to the start's drum angle
//!   and interpolated in s (cubic Hermite, so the winch speeds are continuous,
//!   [`FeedForward`]); the loop's differential σ r φ(τ) is added to the strands. No analytic θ enters. (Feeding the
//!   measured θ back into the inverse model instead excites the MP's pendulum mode.)

use super::SimError;
use super::settle::Settler;
use super::world::{Config, SimWorld};
use crate::model::{Loads, path};
use crate::scene::Dynamic;
use nalgebra::{SVector, Vector2};
use std::f64::consts::TAU;

/// Number of settled poses in the feed-forward table.
pub const FEEDFORWARD_POINTS: usize = 61;

/// One row of the dynamic run, planar (`C` = [`Config`], `V` = [`Vector2`]) or spatial
/// ([`crate::sim3d::Config3`], [`nalgebra::Vector3`]); the per-loop columns hold one value per
/// loop (one on the planar robot).
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicRow<C = Config, V = Vector2<f64>> {
    /// Simulated time [s].
    pub time: f64,
    /// Commanded normalised arc length.
    pub s: f64,
    /// P is resting at a via point (see [`run_phase`]).
    pub resting: bool,
    /// Commanded P, frame b [m].
    pub p_cmd_b: V,
    /// Each end-effector's commanded rotation relative to the support, counted like the
    /// measured ψ (from the settled start's) [rad].
    pub psi_cmd: Vec<f64>,
    /// Measured configuration (P, the support's orientation, φ, ψ).
    pub config: C,
    /// Tensions [N].
    pub tensions: Vec<f64>,
    /// Each loop's measured t_second − t_first [N].
    pub delta_t_measured: Vec<f64>,
    /// Each loop's gear error ψ − n φ [rad].
    pub gear_error: Vec<f64>,
    /// Kinetic energy [J].
    pub kinetic_energy: f64,
    /// Unstretched winch lengths [m].
    pub rest_lengths: Vec<f64>,
    /// Where each cable pulls on the MP (B_i, the tangent point on a drum), frame b [m].
    pub pull_points_b: Vec<V>,
}

/// The cycloidal rest-to-rest law f(u) = u − sin(2πu)/(2π) on u ∈ [0, 1].
pub fn cycloid(u: f64) -> f64 {
    u - (TAU * u).sin() / TAU
}

/// The time law of P: the normalised arc length s at τ = t / T ∈ [0, 1], at rest at every via
/// point (`via_s`, the via points' normalised arc lengths, from 0 to 1).
pub fn path_law(tau: f64, via_s: &[f64]) -> f64 {
    let weights: Vec<f64> = via_s.windows(2).map(|w| (w[1] - w[0]).sqrt()).collect();
    let total: f64 = weights.iter().sum();
    let mut t0 = 0.0;
    for (k, w) in weights.iter().enumerate() {
        let t1 = t0 + w / total;
        if tau <= t1 || k + 1 == weights.len() {
            let u = ((tau - t0) / (t1 - t0)).clamp(0.0, 1.0);
            return via_s[k] + (via_s[k + 1] - via_s[k]) * cycloid(u);
        }
        t0 = t1;
    }
    1.0
}

/// Where the run is at time `t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunPhase {
    /// Normalised arc length of P.
    pub s: f64,
    /// P is resting at a via point.
    pub resting: bool,
    /// The clock of the end-effector's law, τ ∈ [0, 1]: with rests, the travelling time of the
    /// segments before plus the segment's share by P's cycloid, over the travel's duration; it
    /// stands still while P rests.
    pub tau: f64,
}

/// The time law of P with rests: P rests `dwell` seconds at every via point (the first before
/// it leaves, the last after it arrives) and travels the segments by [`path_law`] in
/// `duration` seconds in all, the end-effector turning only while P travels. With no rest it is
/// [`path_law`] at τ = t / duration.
pub fn run_phase(t: f64, duration: f64, dwell: f64, via_s: &[f64]) -> RunPhase {
    if dwell <= 0.0 {
        let tau = (t / duration).min(1.0);
        return RunPhase {
            s: path_law(tau, via_s),
            resting: false,
            tau,
        };
    }
    let weights: Vec<f64> = via_s.windows(2).map(|w| (w[1] - w[0]).sqrt()).collect();
    let total: f64 = weights.iter().sum();
    let (mut t0, mut travelled) = (0.0, 0.0);
    for (k, w) in weights.iter().enumerate() {
        if t < t0 + dwell {
            return RunPhase {
                s: via_s[k],
                resting: true,
                tau: travelled / duration,
            };
        }
        let travel = duration * w / total;
        if t < t0 + dwell + travel {
            let u = (t - t0 - dwell) / travel;
            return RunPhase {
                s: via_s[k] + (via_s[k + 1] - via_s[k]) * cycloid(u),
                resting: false,
                // The end-effector's clock runs by the same cycloid as P on the segment, so
                // that it starts and stops with P at rest (a clock running at a constant rate
                // between rests stopped ψ dead at each rest, and the drum's impulse spiked the
                // strands' tensions).
                tau: (travelled + travel * cycloid(u)) / duration,
            };
        }
        t0 += dwell + travel;
        travelled += travel;
    }
    RunPhase {
        s: 1.0,
        resting: true,
        tau: 1.0,
    }
}

/// The whole run's length [s]: the travel, and a rest at every via point.
pub fn run_length(dynamic: &Dynamic, via_points: usize) -> f64 {
    dynamic.duration.get() + dynamic.dwell.get() * via_points as f64
}

/// The end-effector's commanded rotation ψ(τ) for `turns` turns out and back [rad].
pub fn ee_law(tau: f64, turns: f64) -> f64 {
    TAU * turns * 0.5 * (1.0 - (TAU * tau).cos())
}

/// The winches' command: a feed-forward table of rest lengths settled at [`FEEDFORWARD_POINTS`]
/// values of s equally spaced on [0, 1], interpolated by cubic Hermite (Catmull–Rom) in s, plus
/// each loop's differential for the end-effectors' turn. The interpolation is C¹, so that the
/// winch speeds have no jumps at the table's knots (linear interpolation made the cable damping
/// spike there). Shared by the planar and the spatial dynamic runs.
pub struct FeedForward {
    /// `table[j][i]`: cable i's rest length at s = j / (points − 1), every drum at its
    /// reference angle [m].
    table: Vec<Vec<f64>>,
    /// σ_i r_l / n_l for a strand i of loop l, 0 for a plain cable: the winch length that turns
    /// the end-effector by one radian relative to the support at constant stretch [m/rad].
    drive: Vec<f64>,
    /// The previous command, for the winch rates.
    previous: Option<Vec<f64>>,
    /// The time step [s].
    dt: f64,
}

/// One settled pose of the table: the winch lengths and the drums' angles φ_l relative to the
/// support that the settling ended at.
pub struct Entry {
    pub rest_lengths: Vec<f64>,
    pub drum_angles: Vec<f64>,
}

impl FeedForward {
    /// The command from the table's settled `entries` (at least 2, s from 0 to 1), each
    /// relabelled to the drums at `reference` (the start's φ): a strand i of loop l
    /// (`strands[i]` = `Some((l, σ_i r_l))`) gets L_i + σ_i r_l (φ_ref − φ_l), the winch length
    /// that holds the same stretch with the drum there (ℓ_i holds + σ_i r φ). A drum is free to
    /// settle at any angle (the loop's strand lengths fix only its balance), and warm-started
    /// settles drift along the table: without this relabelling the drift passed into the
    /// end-effector, which came back from its turns 8.4° off its start on the default scene.
    /// `gear_ratio[l]` is loop l's n; `dt` the run's time step.
    pub fn new(
        entries: Vec<Entry>,
        strands: &[Option<(usize, f64)>],
        reference: &[f64],
        gear_ratio: &[f64],
        dt: f64,
    ) -> Self {
        debug_assert!(entries.len() >= 2);
        let table = entries
            .into_iter()
            .map(|e| {
                e.rest_lengths
                    .iter()
                    .zip(strands)
                    .map(|(l, s)| match s {
                        Some((lp, sr)) => l + sr * (reference[*lp] - e.drum_angles[*lp]),
                        None => *l,
                    })
                    .collect()
            })
            .collect();
        let drive = strands
            .iter()
            .map(|s| s.map_or(0.0, |(lp, sr)| sr / gear_ratio[lp]))
            .collect();
        Self {
            table,
            drive,
            previous: None,
            dt,
        }
    }

    /// The winches at the next step, P at `s` and the end-effectors turned by `psi` from the
    /// start: the rest lengths [m] and their rates [m/s] (zero at the first step).
    pub fn winches(&mut self, s: f64, psi: f64) -> (Vec<f64>, Vec<f64>) {
        let rest: Vec<f64> = self
            .lookup(s)
            .iter()
            .zip(&self.drive)
            .map(|(l, d)| l + d * psi)
            .collect();
        let rate = match &self.previous {
            Some(before) => rest
                .iter()
                .zip(before)
                .map(|(l, b)| (l - b) / self.dt)
                .collect(),
            None => vec![0.0; rest.len()],
        };
        self.previous = Some(rest.clone());
        (rest, rate)
    }

    /// The table's rest lengths at `s` (clamped to [0, 1]).
    fn lookup(&self, s: f64) -> Vec<f64> {
        let t = &self.table;
        let m = t.len();
        let h = 1.0 / (m - 1) as f64;
        let slope = |j: usize, i: usize| -> f64 {
            let (a, b) = (j.saturating_sub(1), (j + 1).min(m - 1));
            (t[b][i] - t[a][i]) / ((b - a) as f64 * h)
        };
        let x = s.clamp(0.0, 1.0) * (m - 1) as f64;
        let j = (x.floor() as usize).min(m - 2);
        let u = x - j as f64;
        let (h00, h10) = (
            2.0 * u.powi(3) - 3.0 * u * u + 1.0,
            u.powi(3) - 2.0 * u * u + u,
        );
        let (h01, h11) = (-2.0 * u.powi(3) + 3.0 * u * u, u.powi(3) - u * u);
        (0..t[j].len())
            .map(|i| {
                h00 * t[j][i]
                    + h10 * h * slope(j, i)
                    + h01 * t[j + 1][i]
                    + h11 * h * slope(j + 1, i)
            })
            .collect()
    }
}

/// The run's clock: its steps of `dt` over [`run_length`] and which of them are recorded (one
/// per 1/`sample_rate` s, and the last).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    pub dt: f64,
    /// Steps in the run; the instants are k dt for k = 0..=steps.
    pub steps: usize,
    /// Every how many steps a row is recorded.
    pub every: usize,
}

impl Clock {
    pub fn new(dynamic: &Dynamic, via_points: usize, dt: f64) -> Self {
        Self {
            dt,
            steps: (run_length(dynamic, via_points) / dt).round() as usize,
            every: ((1.0 / (dynamic.sample_rate.get() * dt)).round() as usize).max(1),
        }
    }

    /// The time of instant `k` [s].
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// Instant `k` is a row of the run.
    pub fn recorded(&self, k: usize) -> bool {
        k.is_multiple_of(self.every) || k == self.steps
    }

    /// The number of rows.
    pub fn rows(&self) -> usize {
        self.steps / self.every + 1 + usize::from(!self.steps.is_multiple_of(self.every))
    }
}

/// Units of work [`run_dynamic`] reports to its progress: each pose of the feed-forward table,
/// then each recorded instant.
pub fn progress_units(dynamic: &Dynamic, via_points: usize, dt: f64) -> usize {
    FEEDFORWARD_POINTS + Clock::new(dynamic, via_points, dt).rows()
}

/// What the dynamic run needs of a dimension's settler: the feed-forward table's poses settled
/// one after the other, then the world it leaves, set for the run.
pub trait Drive {
    type Config: Clone;
    type Settled;
    type World: Driven<Config = Self::Config>;
    /// Settles P = `p_b`, the table's pose at `s`, under `loads`; its table entry. A pose that
    /// does not settle is an error naming the table, `s` and P.
    fn table_entry<const N: usize>(
        &mut self,
        s: f64,
        p_b: &SVector<f64, N>,
        loads: &Loads,
    ) -> Result<(Entry, Self::Settled), SimError>;
    /// Settles P = `p_b` under `loads` with every cable taut, its configuration; a pose that
    /// does not settle, or a slack cable, is [`SimError::Unsettled`] naming `what`.
    fn settle_taut<const N: usize>(
        &mut self,
        p_b: &SVector<f64, N>,
        loads: &Loads,
        what: String,
    ) -> Result<Self::Config, SimError>;
    /// The settled start's end-effector angles ψ_l relative to the support [rad].
    fn start_psi(start: &Self::Settled) -> Vec<f64>;
    /// The world the settler leaves at the settled pose, as it settled there.
    fn into_settled(self) -> Self::World;
    /// That world set for the run, its bodies damped by `body_damping`.
    fn into_run(self, body_damping: f64) -> Self::World;
}

/// What the dynamic run needs of a dimension's world while it runs.
pub trait Driven {
    type Config;
    type Point;
    fn timestep(&self) -> f64;
    /// What drives the end-effectors.
    fn drives(&self) -> Drives;
    fn set_winches(&mut self, rest: &[f64], rate: &[f64]);
    /// The instant the world is at, under the winches just set: with `record`, what a row
    /// reads; then one step, unless it is the `last` instant.
    fn instant(&mut self, record: bool, last: bool) -> Result<Option<Instant<Self>>, SimError>;
    /// Each loop's gear error ψ_l − n_l φ_l at `config` [rad].
    fn gear_errors(&self, config: &Self::Config) -> Vec<f64>;
}

/// What a row of the run reads of the world `W` at an instant.
pub struct Instant<W: Driven + ?Sized> {
    pub config: W::Config,
    pub tensions: Vec<f64>,
    pub kinetic_energy: f64,
    pub pull_points_b: Vec<W::Point>,
}

/// What drives a robot's end-effectors, from the world's own description of it.
pub struct Drives {
    /// Per cable, `Some((l, σ_i r_l))` for a strand of loop l, `None` for a plain cable.
    pub strands: Vec<Option<(usize, f64)>>,
    /// Per loop, its gear ratio n_l.
    pub gear_ratio: Vec<f64>,
    /// Per loop, its strands [first, second].
    pub loops: Vec<[usize; 2]>,
}

/// The rows of a dynamic run with its settled start.
pub type Run<D, const N: usize> = (
    Vec<DynamicRow<<D as Drive>::Config, SVector<f64, N>>>,
    <D as Drive>::Settled,
);

/// Runs the dynamic mode along the polyline `via_b` (at least 2 via points) under the loops'
/// `loads`, from the `settler` of either dimension; `progress` is called once per
/// feed-forward pose and once per recorded instant ([`progress_units`]). Returns the rows and
/// the settled start.
pub fn run_dynamic<D: Drive, const N: usize>(
    mut settler: D,
    dynamic: &Dynamic,
    via_b: &[SVector<f64, N>],
    loads: &Loads,
    progress: crate::Progress,
) -> Result<Run<D, N>, SimError>
where
    D::World: Driven<Point = SVector<f64, N>>,
{
    if via_b.len() < 2 {
        return Err(SimError::Architecture(
            "path.via: the dynamic run needs at least 2 via points".into(),
        ));
    }
    let acc = path::cumulative(via_b);
    let point_at = |s: f64| path::point_on(via_b, &acc, s);
    // The feed-forward table, settled from the end back to the start so that the settler is
    // left at the start pose.
    let mut entries = Vec::with_capacity(FEEDFORWARD_POINTS);
    let mut start = None;
    for j in (0..FEEDFORWARD_POINTS).rev() {
        let s = j as f64 / (FEEDFORWARD_POINTS - 1) as f64;
        let (entry, settled) = settler.table_entry(s, &point_at(s), loads)?;
        entries.push(entry);
        progress.tick();
        progress.go_on()?;
        start = Some(settled);
    }
    entries.reverse();
    let start = start.expect("FEEDFORWARD_POINTS > 0");
    let start_phi = entries[0].drum_angles.clone();
    let start_psi = D::start_psi(&start);
    let mut world = settler.into_run(dynamic.body_damping.get());
    let dt = world.timestep();
    let Drives {
        strands,
        gear_ratio,
        loops,
    } = world.drives();
    let mut feed = FeedForward::new(entries, &strands, &start_phi, &gear_ratio, dt);
    let clock = Clock::new(dynamic, via_b.len(), dt);
    let via_s = path::normalised(via_b);
    let mut rows = Vec::with_capacity(clock.rows());
    for k in 0..=clock.steps {
        let time = clock.time(k);
        let phase = run_phase(time, dynamic.duration.get(), dynamic.dwell.get(), &via_s);
        let psi = ee_law(phase.tau, dynamic.ee_turns.get());
        let (rest, rate) = feed.winches(phase.s, psi);
        world.set_winches(&rest, &rate);
        // A row is the state an instant starts from, under the winches commanded for the step.
        let Some(at) = world.instant(clock.recorded(k), k == clock.steps)? else {
            continue;
        };
        rows.push(DynamicRow {
            time,
            s: phase.s,
            resting: phase.resting,
            p_cmd_b: point_at(phase.s),
            psi_cmd: start_psi.iter().map(|p0| p0 + psi).collect(),
            delta_t_measured: loops
                .iter()
                .map(|[first, second]| at.tensions[*second] - at.tensions[*first])
                .collect(),
            gear_error: world.gear_errors(&at.config),
            kinetic_energy: at.kinetic_energy,
            pull_points_b: at.pull_points_b,
            tensions: at.tensions,
            rest_lengths: rest,
            config: at.config,
        });
        progress.tick();
        progress.go_on()?;
    }
    Ok((rows, start))
}

/// The planar settler's table: each pose settled and every cable taut, or an error naming it.
impl Drive for Settler {
    type Config = Config;
    type Settled = super::Settled;
    type World = SimWorld;
    fn table_entry<const N: usize>(
        &mut self,
        s: f64,
        p_b: &SVector<f64, N>,
        loads: &Loads,
    ) -> Result<(Entry, super::Settled), SimError> {
        let settled = self.settle(&Vector2::new(p_b[0], p_b[1]), loads.of(0))?;
        if !settled.ok() {
            return Err(SimError::Unsettled {
                what: format!(
                    "the dynamic run's start table at s = {s:.3} (P = [{:.4}, {:.4}], δt = {} N)",
                    settled.target_b.x, settled.target_b.y, settled.delta_t
                ),
                slack: settled.slack.clone(),
            });
        }
        let entry = Entry {
            rest_lengths: settled.rest_lengths.clone(),
            drum_angles: vec![settled.config.phi],
        };
        Ok((entry, settled))
    }
    fn settle_taut<const N: usize>(
        &mut self,
        p_b: &SVector<f64, N>,
        loads: &Loads,
        what: String,
    ) -> Result<Config, SimError> {
        let settled = self.settle(&Vector2::new(p_b[0], p_b[1]), loads.of(0))?;
        if !settled.ok() {
            let slack = settled.slack;
            return Err(SimError::Unsettled { what, slack });
        }
        Ok(settled.config)
    }
    fn start_psi(start: &super::Settled) -> Vec<f64> {
        vec![start.config.psi]
    }
    fn into_settled(self) -> SimWorld {
        self.into_world()
    }
    fn into_run(self, body_damping: f64) -> SimWorld {
        let mut world = self.into_world();
        world.set_body_damping(body_damping);
        world
    }
}

impl Driven for SimWorld {
    type Config = Config;
    type Point = Vector2<f64>;
    fn timestep(&self) -> f64 {
        SimWorld::timestep(self)
    }
    fn drives(&self) -> Drives {
        let strands: Vec<Option<(usize, f64)>> = self
            .cables
            .iter()
            .map(|c| match c.attachment {
                super::Attachment::Strand { sigma, radius, .. } => Some((0, sigma * radius)),
                super::Attachment::Support => None,
            })
            .collect();
        let first = |sigma: f64| {
            self.cables.iter().position(|c| {
                matches!(c.attachment, super::Attachment::Strand { sigma: s, .. } if s == sigma)
            })
        };
        let pair = first(1.0).zip(first(-1.0)).map(|(a, b)| [a, b]);
        Drives {
            strands,
            gear_ratio: vec![self.gear.ratio],
            loops: pair.into_iter().collect(),
        }
    }
    fn set_winches(&mut self, rest: &[f64], rate: &[f64]) {
        for ((c, l), r) in self.cables.iter_mut().zip(rest).zip(rate) {
            c.winch.rest_length = *l;
            c.winch.rate = *r;
        }
    }
    fn instant(&mut self, record: bool, last: bool) -> Result<Option<Instant<Self>>, SimError> {
        let state = self.state();
        let at = record.then(|| {
            let report = self.evaluate(&state);
            Instant {
                config: state.config,
                tensions: report.tensions(),
                kinetic_energy: report.kinetic_energy,
                pull_points_b: report.pulls.iter().map(|p| p.geometry.point_b).collect(),
            }
        });
        if !last {
            self.step()?;
        }
        Ok(at)
    }
    fn gear_errors(&self, config: &Config) -> Vec<f64> {
        vec![self.gear.error(config.psi, config.phi)]
    }
}
