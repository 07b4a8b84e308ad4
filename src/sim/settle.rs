//! Settling: the quasi-static study of one pose.
//!
//! For a target position p of P and a tension difference δt:
//! 1. **Inverse model** (which does not know θ): the winch lengths are the effective cable
//!    lengths at (p, θ_ref) with the drum at its reference, θ_ref being 0 on a cold start or the
//!    previous pose's *measured* θ on a warm start (then the previous pose's stretch is kept:
//!    L ← L_prev + ℓ(p, θ_prev) − ℓ(P_prev, θ_prev)).
//! 2. **Settle**: step with extra body damping (rapier's linear and angular damping, which is
//!    proportional to velocity and so leaves the equilibrium where it is) until the kinetic
//!    energy and every component of the residual wrench are below the scene's thresholds —
//!    by default in the fictitious dynamics of [`super::relax`] (softened cables and gear,
//!    raised inertias, a longer step: the same equilibria in some twenty times fewer steps).
//! 3. **Correct** from the measured error of P alone: L ← L + ℓ(p, θ_m, φ_m) − ℓ(P_m, θ_m, φ_m),
//!    with the MP moved by p − P_m (keeping θ_m, φ_m, ψ_m), and settle again, until
//!    |P − p| is below the tolerance.
//! 4. **Confirm** (after a relaxation): the MP stopped, the physical model put back with every
//!    force kept, and stepped until quiet under the same thresholds.
//!
//! The answer at P = p does not depend on the cables' stiffness; with a loose position
//! tolerance the MP rests where the relaxation's correction left it (a physical equilibrium
//! for the winch lengths reported), not where uncorrected physical cables would sag to — that
//! is [`Settler::settle_commanded`]'s question.

use super::SimError;
use super::relax::Relaxation;
use super::world::{Config, SimWorld};
use crate::model::{Mechanism, Robot};
use crate::scene::{ContactModel, Simulation};
use nalgebra::Vector2;

/// The settled state of one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// Target p, frame b [m].
    pub target_b: Vector2<f64>,
    /// Imposed δt [N].
    pub delta_t: f64,
    /// Measured configuration (P, θ, φ, ψ).
    pub config: Config,
    /// Measured tensions [N].
    pub tensions: Vec<f64>,
    /// Measured t_second − t_first of the loop [N].
    pub delta_t_measured: f64,
    /// Winch lengths at the end [m].
    pub rest_lengths: Vec<f64>,
    /// Steps and simulated time spent on this pose [s].
    pub steps: usize,
    pub sim_time: f64,
    /// Winch corrections made.
    pub corrections: usize,
    /// Kinetic energy and residual wrench at the end [J, N].
    pub kinetic_energy: f64,
    pub residual: f64,
    /// |P − p| [m].
    pub position_error: f64,
    /// Kinetic energy and residual fell below the thresholds and |P − p| below the tolerance.
    pub settled: bool,
    /// Cables with no tension at the end.
    pub slack: Vec<String>,
}

impl Settled {
    /// Settled, and every cable taut: the pose is a physical answer.
    pub fn ok(&self) -> bool {
        self.settled && self.slack.is_empty()
    }
}

/// Settles poses one after another, each warm-started from the last.
pub struct Settler {
    world: SimWorld,
    settings: Simulation,
    strands: [usize; 2],
    names: Vec<String>,
    /// Last settled configuration and winch lengths, for the warm start.
    warm: Option<(Config, Vec<f64>)>,
    /// θ_ref of the next cold start [rad].
    theta_ref: f64,
    /// The robot and mechanism, for the relaxation of each pose.
    robot: Robot,
    mechanism: Mechanism,
}

impl Settler {
    /// A settler for `robot` with its `mechanism`; `contact` overrides the scene's model.
    pub fn new(
        robot: &Robot,
        mechanism: &Mechanism,
        settings: &Simulation,
        contact: ContactModel,
    ) -> Result<Self, SimError> {
        let at = Config {
            p_b: Vector2::zeros(),
            theta: 0.0,
            phi: 0.0,
            psi: 0.0,
        };
        let world = SimWorld::new(robot, mechanism, settings, contact, &at)?;
        Ok(Self {
            world,
            settings: *settings,
            strands: robot.loops[0].strands,
            names: robot.cables.iter().map(|c| c.name.clone()).collect(),
            warm: None,
            theta_ref: 0.0,

            robot: robot.clone(),
            mechanism: *mechanism,
        })
    }

    /// The world, for inspection.
    pub fn world(&self) -> &SimWorld {
        &self.world
    }

    /// Forgets the warm start: the next pose starts cold, its inverse model at θ_ref [rad].
    pub fn cold_start(&mut self, theta_ref: f64) {
        self.warm = None;
        self.theta_ref = theta_ref;
    }

    fn set_rest_lengths(&mut self, lengths: &[f64]) {
        for (c, l) in self.world.cables.iter_mut().zip(lengths) {
            c.winch.rest_length = *l;
            c.winch.rate = 0.0;
        }
    }

    fn rest_lengths(&self) -> Vec<f64> {
        self.world
            .cables
            .iter()
            .map(|c| c.winch.rest_length)
            .collect()
    }

    /// The winch lengths `rest` corrected for moving the MP from `from` to `to`: each changed
    /// by the change of its cable's effective length, so the stretches stay as they were
    /// (the warm start and the correction from P's error are this one rule).
    fn moved_rest(&self, rest: &[f64], from: &Config, to: &Config) -> Vec<f64> {
        let (now, before) = (self.world.lengths(to), self.world.lengths(from));
        rest.iter()
            .zip(now.iter().zip(&before))
            .map(|(l, (a, b))| l + a - b)
            .collect()
    }

    /// Steps until settled or out of steps; returns whether it settled.
    fn run_until_settled(&mut self) -> Result<bool, SimError> {
        for _ in 0..self.settings.max_steps.get() {
            let r = self.world.step()?;
            if r.kinetic_energy < self.settings.settle_kinetic_energy.get()
                && r.residual < self.settings.settle_residual.get()
            {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Settles the MP with P at `p_b` under the load of `delta_t` [N].
    pub fn settle(&mut self, p_b: &Vector2<f64>, delta_t: f64) -> Result<Settled, SimError> {
        let (steps0, time0) = (self.world.steps(), self.world.time());
        let (start, rest) = match self.warm.take() {
            Some((prev, prev_rest)) => {
                let start = Config { p_b: *p_b, ..prev };
                let rest = self.moved_rest(&prev_rest, &prev, &start);
                (start, rest)
            }
            None => {
                let start = Config {
                    p_b: *p_b,
                    theta: self.theta_ref,
                    phi: 0.0,
                    psi: 0.0,
                };
                (start, self.world.lengths(&start))
            }
        };
        let relaxation = self.settings.relaxation.then(|| {
            let s = &self.settings;
            let lengths = self.world.lengths(&start);
            Relaxation::softened(&self.robot, &self.mechanism, s.timestep.get(), &lengths)
        });
        self.begin(&start, &rest, delta_t, relaxation.as_ref());
        let mut corrections = 0;
        let mut quiet;
        let mut slack_settles = 0;
        loop {
            quiet = self.run_until_settled()?;
            let state = self.world.state();
            let measured = state.config;
            let error = (measured.p_b - p_b).norm();
            // A cable that stays slack after a correction will not come back by more of them.
            let slack = self
                .world
                .evaluate(&state)
                .pulls
                .iter()
                .any(|p| p.tension <= 0.0);
            slack_settles = if slack { slack_settles + 1 } else { 0 };
            if error < self.settings.position_tolerance.get()
                || corrections == self.settings.max_corrections.get()
                || slack_settles >= 2
            {
                break;
            }
            let target = Config {
                p_b: *p_b,
                ..measured
            };
            let rest = self.moved_rest(&self.rest_lengths(), &measured, &target);
            self.set_rest_lengths(&rest);
            self.world.place(&target);
            corrections += 1;
        }
        if relaxation.is_some() {
            quiet = self.confirm()?;
        }
        let out = self.read_out(
            p_b,
            delta_t,
            (steps0, time0),
            corrections,
            quiet,
            Some(self.settings.position_tolerance.get()),
        );
        if out.ok() {
            self.warm = Some((out.config, out.rest_lengths.clone()));
            self.theta_ref = out.config.theta;
        }
        Ok(out)
    }

    /// Puts the MP at rest at `start` with the winches at `rest` (physical lengths), under the
    /// load of `delta_t`, with the settling damping on and, if given, the relaxation.
    fn begin(
        &mut self,
        start: &Config,
        rest: &[f64],
        delta_t: f64,
        relaxation: Option<&Relaxation>,
    ) {
        self.world.set_relaxation(None);
        self.world.place(start);
        self.set_rest_lengths(rest);
        self.world.set_relaxation(relaxation);
        self.world.set_delta_t(delta_t);
        self.world
            .set_body_damping(self.settings.settle_damping.get());
    }

    /// Ends a relaxation: the MP stopped where it is, the physical model put back with every
    /// force kept, and stepped until it is quiet (at once, if the relaxation ended at an
    /// equilibrium); see [`super::relax`].
    fn confirm(&mut self) -> Result<bool, SimError> {
        self.world.stop();
        self.world.set_relaxation(None);
        self.run_until_settled()
    }

    /// The [`Settled`] record of the world as it is now: steps counted `since` (steps, time),
    /// settled when `quiet` and, if a tolerance is given, |P − target| below it.
    fn read_out(
        &self,
        target_b: &Vector2<f64>,
        delta_t: f64,
        since: (usize, f64),
        corrections: usize,
        quiet: bool,
        position_tolerance: Option<f64>,
    ) -> Settled {
        let state = self.world.state();
        let report = self.world.evaluate(&state);
        let tensions = report.tensions();
        let slack: Vec<String> = tensions
            .iter()
            .zip(&self.names)
            .filter(|(t, _)| **t <= 0.0)
            .map(|(_, n)| n.clone())
            .collect();
        let position_error = (state.config.p_b - target_b).norm();
        let [s1, s2] = self.strands;
        Settled {
            target_b: *target_b,
            delta_t,
            config: state.config,
            delta_t_measured: tensions[s2] - tensions[s1],
            tensions,
            rest_lengths: self.rest_lengths(),
            steps: self.world.steps() - since.0,
            sim_time: self.world.time() - since.1,
            corrections,
            kinetic_energy: report.kinetic_energy,
            residual: report.residual_max(),
            position_error,
            settled: quiet && position_tolerance.is_none_or(|tol| position_error < tol),
            slack,
        }
    }
}

impl Settler {
    /// Settles the MP under the load of `delta_t` [N] with the winches held at `rest` [m]
    /// (scene order) and no correction of any kind: what the robot does with these motor
    /// commands. The MP starts at rest at `start`; the target reported is `start.p_b`. The warm
    /// start of [`Self::settle`] is left as it was.
    pub fn settle_commanded(
        &mut self,
        rest: &[f64],
        start: &Config,
        delta_t: f64,
    ) -> Result<Settled, SimError> {
        let since = (self.world.steps(), self.world.time());
        let relaxation = self.settings.relaxation.then(|| {
            let dt = self.settings.timestep.get();
            Relaxation::new(&self.robot, &self.mechanism, dt, 1.0)
        });
        self.begin(start, rest, delta_t, relaxation.as_ref());
        let mut quiet = self.run_until_settled()?;
        if relaxation.is_some() {
            quiet = self.confirm()?;
        }
        Ok(self.read_out(&start.p_b, delta_t, since, 0, quiet, None))
    }

    /// Gives up the settler for its world (to go on from the settled state).
    pub fn into_world(mut self) -> SimWorld {
        self.world.set_relaxation(None);
        self.world
    }
}
