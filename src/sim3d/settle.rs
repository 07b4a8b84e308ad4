//! Settling the spatial MP: the planar settle's loop ([`crate::sim::settle`]) in 3-D.
//!
//! For a target p of P and a loop load δt:
//! 1. **Inverse model** (which does not know the orientation): the winch lengths are the
//!    effective lengths at (p, I) with the drums at their reference on a cold start; on a warm
//!    start the MP starts at the previous pose's *measured* orientation and drum angles, and
//!    the winches keep the previous pose's stretch: L ← L_prev + ℓ(p, R_prev) − ℓ(P_prev, R_prev).
//! 2. **Settle**: step with body damping and **kinetic damping** (every body stopped at each
//!    peak of the total kinetic energy, the dynamic-relaxation rule, while that energy is above
//!    10⁴ times the threshold) until the kinetic energy and every component of the residual
//!    wrench are below the scene's thresholds.
//! 3. **Correct** from the measured error of P alone: L ← L + ℓ(p, R_m, φ_m) − ℓ(P_m, R_m, φ_m),
//!    the MP moved by p − P_m keeping its orientation and drum angles, and settle again until
//!    |P − p| is below the tolerance.
//!
//! Nothing here reads [`crate::solvers`]: the orientation is what rapier3d settles to.

use super::world::{Config3, Report3, SpatialWorld};
use crate::model::spatial::{SpatialMechanism, SpatialRobot};
use crate::model::{ContactModel, Loads};
use crate::scene::Simulation;
use crate::sim::SimError;
use nalgebra::{Rotation3, Vector3};

/// Kinetic damping acts while the kinetic energy is above this multiple of the settling
/// threshold.
const KINETIC_DAMPING_ABOVE: f64 = 1e4;

/// The settled state of one spatial pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Settled3 {
    pub target_b: Vector3<f64>,
    /// The loops' δt.
    pub loads: Loads,
    /// Measured configuration.
    pub config: Config3,
    /// Measured tensions [N].
    pub tensions: Vec<f64>,
    pub rest_lengths: Vec<f64>,
    pub steps: usize,
    pub corrections: usize,
    pub kinetic_energy: f64,
    pub residual: f64,
    /// |P − p| [m].
    pub position_error: f64,
    /// Cables with no tension at the end.
    pub slack: Vec<String>,
}

/// Settles poses one after the other, each warm-started from the previous one's measured
/// orientation.
pub struct Settler3 {
    world: SpatialWorld,
    settings: Simulation,
    /// The previous pose's measured configuration and winch lengths.
    warm: Option<(Config3, Vec<f64>)>,
}

/// Checks that the time step integrates the spatial MP's stiffest modes stably, as the planar
/// simulation does ([`crate::sim::check_timestep`]): per loop the drum and the end-effector on
/// the strands and the gear (inertias about their axes), the whole MP's translation on the
/// cables, and its three rotation modes about H on the cables with their modal damping, the
/// cables' directions taken where the settling starts (P at `p_b`, level MP): K = Σ k m mᵀ,
/// C = Σ c m mᵀ with m = (X − H) × u, against the inertia tensor about H. (Every lever
/// |b − h| about the axis of least inertia bounds these from above, but refuses GRAB's 1 ms
/// step, which runs stably.)
pub fn check_timestep(
    robot: &SpatialRobot,
    mech: &SpatialMechanism,
    world: &SpatialWorld,
    p_b: &Vector3<f64>,
    dt: f64,
) -> Result<(), SimError> {
    use crate::sim::world::{check_modes, drum_pair_modes, oscillator};
    use nalgebra::Matrix3;
    let h = robot.h_p;
    let parts = std::iter::once(&mech.support)
        .chain(mech.loops.iter().flat_map(|l| [&l.drum, &l.end_effector]));
    let i_h = parts.fold(Matrix3::zeros(), |acc, p| {
        let d = p.com_p - h;
        acc + p.inertia_p + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.mass
    });
    let k_all: f64 = robot.cables.iter().map(|c| c.stiffness).sum();
    let c_all: f64 = robot.cables.iter().map(|c| c.damping).sum();
    let mut modes = vec![(
        "MP translation on the cables",
        oscillator(k_all, c_all, robot.mass),
    )];
    // The rotation modes: L⁻¹ K L⁻ᵀ with I_H = L Lᵀ.
    let (mut k_rot, mut c_rot) = (Matrix3::zeros(), Matrix3::zeros());
    for (c, line) in robot.cables.iter().zip(world.lines_at(p_b)) {
        if let Some((at_b, u_b)) = line {
            let m = (at_b - (p_b + h)).cross(&u_b);
            k_rot += m * m.transpose() * c.stiffness;
            c_rot += m * m.transpose() * c.damping;
        }
    }
    if let Some(chol) = i_h.cholesky() {
        let l = chol.l();
        let l_inv = l.try_inverse().unwrap_or_else(Matrix3::identity);
        let a = l_inv * k_rot * l_inv.transpose();
        let eig = a.symmetric_eigen();
        for k in 0..3 {
            let omega = eig.eigenvalues[k].max(0.0).sqrt();
            if omega == 0.0 {
                continue;
            }
            let v = l_inv.transpose() * eig.eigenvectors.column(k);
            let zeta = v.dot(&(c_rot * v)) / (2.0 * omega * v.dot(&(i_h * v)));
            modes.push(("MP rotation on the cables", (omega, zeta)));
        }
    }
    for (lp, parts) in robot.loops.iter().zip(&mech.loops) {
        let about =
            |i: &Matrix3<f64>, k: &nalgebra::Unit<Vector3<f64>>| k.dot(&(i * k.into_inner()));
        let strands = |f: &dyn Fn(&crate::model::spatial::SpatialCable) -> f64| -> f64 {
            lp.strands.iter().map(|&i| f(&robot.cables[i])).sum()
        };
        let [a, b] = drum_pair_modes(
            (strands(&|c| c.stiffness), strands(&|c| c.damping)),
            lp.radius,
            parts.gear_ratio,
            (parts.gear_stiffness, parts.gear_damping),
            (
                about(&parts.drum.inertia_p, &lp.axis_p),
                about(&parts.end_effector.inertia_p, &parts.ee_axis_p),
            ),
        );
        modes.push(("a drum and its end-effector (gear and strands)", a));
        modes.push(("a drum and its end-effector (gear and strands)", b));
    }
    // The stiffest first: the error names the mode that limits the step most.
    modes.sort_by(|x, y| y.1.0.total_cmp(&x.1.0));
    check_modes(dt, &modes)
}

impl Settler3 {
    /// A settler for `robot` with `mechanism` under `contact`; refuses a time step too long
    /// for the MP's stiffest mode ([`check_timestep`], the cables' directions taken at
    /// `start_b`, the first pose to settle).
    pub fn new(
        robot: &SpatialRobot,
        mechanism: &SpatialMechanism,
        contact: ContactModel,
        settings: &Simulation,
        start_b: &Vector3<f64>,
    ) -> Result<Self, SimError> {
        let mut world = SpatialWorld::new(robot, mechanism, contact, settings.timestep.get());
        check_timestep(robot, mechanism, &world, start_b, settings.timestep.get())?;
        world.set_damping(settings.settle_damping.get());
        Ok(Self {
            world,
            settings: *settings,
            warm: None,
        })
    }

    /// The world (its cables' lengths at a configuration are the inverse model's).
    pub fn world(&self) -> &SpatialWorld {
        &self.world
    }

    /// The world, left at the last settled pose (the dynamic run's start).
    pub fn into_world(self) -> SpatialWorld {
        self.world
    }

    /// Steps until quiet: kinetic energy and residual below the thresholds, velocities zeroed
    /// at each peak of the kinetic energy. The last report, or an error after `max_steps`.
    fn run_until_settled(&mut self) -> Result<(Report3, bool), SimError> {
        let s = &self.settings;
        let mut last = f64::INFINITY;
        let mut rising = false;
        for _ in 0..s.max_steps.get() {
            let report = self.world.step()?;
            let ke = report.kinetic_energy;
            if ke < s.settle_kinetic_energy.get() && report.residual_max() < s.settle_residual.get()
            {
                return Ok((report, true));
            }
            // Kinetic damping while the motion is large; below that, stopping at every peak of
            // a kinetic energy at rounding level would freeze the MP short of its equilibrium.
            if rising && ke < last && ke > KINETIC_DAMPING_ABOVE * s.settle_kinetic_energy.get() {
                self.world.stop();
                rising = false;
                last = 0.0;
                continue;
            }
            rising = ke > last;
            last = ke;
        }
        Ok((self.world.evaluate()?, false))
    }

    /// Settles the MP at P = `p_b` under loop load `delta_t` (every loop). A pose that cannot
    /// be settled ([`SimError::is_unsettled`]) names itself, P and δt.
    pub fn settle(&mut self, p_b: &Vector3<f64>, delta_t: f64) -> Result<Settled3, SimError> {
        self.settle_loaded(p_b, &Loads::every(delta_t))
    }

    /// [`Self::settle`] with each loop's own δt.
    pub fn settle_loaded(
        &mut self,
        p_b: &Vector3<f64>,
        delta_t: &Loads,
    ) -> Result<Settled3, SimError> {
        self.settle_pose(p_b, delta_t).map_err(|e| match e {
            SimError::NoTangent {
                strand,
                over_pulley,
                ..
            } => SimError::NoTangent {
                over_pulley,
                what: format!(
                    "P = ({:.4}, {:.4}, {:.4}) m, δt = {delta_t} N",
                    p_b.x, p_b.y, p_b.z
                ),
                strand,
            },
            e => e,
        })
    }

    /// Holds the winch lengths `rest` under `loads` with no correction, the MP placed at rest in
    /// `start`, until it is quiet (kinetic energy and residual below the thresholds): where
    /// those commands put the MP (the compensation's check). The settled state and whether it
    /// became quiet within `max_steps` (not an error when it did not).
    pub fn settle_commanded(
        &mut self,
        rest: &[f64],
        start: &Config3,
        loads: &Loads,
    ) -> Result<(Settled3, bool), SimError> {
        let steps0 = self.world.steps();
        self.world.set_rest_lengths(rest);
        self.world.set_loads(loads);
        self.world.place(start);
        let (report, quiet) = self.run_until_settled()?;
        let slack = self.slack(&report);
        let settled = self.read_out(&start.p_b, loads, steps0, 0, &report, slack);
        Ok((settled, quiet))
    }

    /// The cables without tension in `report`, by name.
    fn slack(&self, report: &Report3) -> Vec<String> {
        report
            .pulls
            .iter()
            .zip(&self.world.robot().cables)
            .filter(|(p, _)| p.tension <= 0.0)
            .map(|(_, c)| c.name.clone())
            .collect()
    }

    /// The settled state now, `report` its last step, for the target `target_b` under `loads`,
    /// `steps0` the world's step count when the pose began.
    fn read_out(
        &self,
        target_b: &Vector3<f64>,
        loads: &Loads,
        steps0: usize,
        corrections: usize,
        report: &Report3,
        slack: Vec<String>,
    ) -> Settled3 {
        let config = self.world.config();
        Settled3 {
            target_b: *target_b,
            loads: loads.clone(),
            tensions: report.tensions(),
            rest_lengths: self.world.rest_lengths().to_vec(),
            steps: self.world.steps() - steps0,
            corrections,
            kinetic_energy: report.kinetic_energy,
            residual: report.residual_max(),
            position_error: (config.p_b - target_b).norm(),
            slack,
            config,
        }
    }

    fn settle_pose(&mut self, p_b: &Vector3<f64>, delta_t: &Loads) -> Result<Settled3, SimError> {
        let steps0 = self.world.steps();
        let n = self.world.robot().loops.len();
        let (start, rest) = match self.warm.take() {
            Some((prev, prev_rest)) => {
                let start = Config3 {
                    p_b: *p_b,
                    ..prev.clone()
                };
                // Keep the previous pose's stretch: L ← L_prev + ℓ(p, R_prev) − ℓ(P_prev, R_prev).
                let here = self.world.lengths(&start)?;
                let there = self.world.lengths(&prev)?;
                let rest = prev_rest
                    .iter()
                    .zip(here.iter().zip(&there))
                    .map(|(l, (h, t))| l + h - t)
                    .collect();
                (start, rest)
            }
            None => {
                let start = Config3 {
                    p_b: *p_b,
                    rot_bp: Rotation3::identity(),
                    phi: vec![0.0; n],
                    psi: vec![0.0; n],
                };
                let rest = self.world.lengths(&start)?;
                (start, rest)
            }
        };
        self.world.set_rest_lengths(&rest);
        self.world.set_loads(delta_t);
        self.world.place(&start);
        let mut corrections = 0;
        loop {
            let (report, quiet) = self.run_until_settled()?;
            let m = self.world.config();
            let error = (m.p_b - p_b).norm();
            let slack = self.slack(&report);
            let done = quiet && error < self.settings.position_tolerance.get();
            if done || corrections >= self.settings.max_corrections.get() || !quiet {
                if !done {
                    return Err(SimError::Unsettled {
                        what: format!(
                            "P = ({:.4}, {:.4}, {:.4}) m, δt = {delta_t} N (|P − p| = {error:.2e} m \
                             after {corrections} corrections, kinetic energy {:.2e} J)",
                            p_b.x, p_b.y, p_b.z, report.kinetic_energy
                        ),
                        slack,
                    });
                }
                self.warm = Some((m, self.world.rest_lengths().to_vec()));
                return Ok(self.read_out(p_b, delta_t, steps0, corrections, &report, slack));
            }
            // Correct the winches from the measured error of P, and move the MP there.
            let at_target = Config3 {
                p_b: *p_b,
                ..m.clone()
            };
            let here = self.world.lengths(&m)?;
            let there = self.world.lengths(&at_target)?;
            let rest: Vec<f64> = self
                .world
                .rest_lengths()
                .iter()
                .zip(here.iter().zip(&there))
                .map(|(l, (h, t))| l + t - h)
                .collect();
            self.world.set_rest_lengths(&rest);
            self.world.place(&at_target);
            corrections += 1;
        }
    }
}
