//! The dynamic run with the quasi-static answer beside it, in either dimension.
//!
//! The simulation runs first, alone ([`crate::sim::run_dynamic`]); then, at each row's
//! *measured* P, the statics under the run's contact model gives the natural pose (δt = 0)
//! and the loaded one (the run's δt), so that a row shows how far the moving MP is from the
//! quasi-static one, and its rotation from the natural pose the parasitic inclination while
//! the end-effectors turn. In the plane the statics is Approach 1 (the paper's anchors for
//! `fixed`, the drum model for `wrap`) and the pose is θ; in space the statics over SO(3) and
//! the pose is ^bR_p (the loaded one only for a robot with loops).

use super::modes::{ModeAnswer, ModesError, Ringing, modes_at, modes_at_spatial};
use super::pose::{Models, PoseAnswer, solve_query};
use super::spatial::{SpatialAnswer, solve_loaded};
use crate::model::{Loads, path};
use crate::scene::{ContactModel, Dynamic, Scene, Simulation, SpatialScene};
use crate::sim::dynamic::{Drive, Driven};
use crate::sim::{Config, DynamicRow, Settler, SimError, SimWorld, run_dynamic};
use crate::sim3d::{Config3, Settler3, SpatialWorld};
use nalgebra::{Rotation3, SVector, Vector2, Vector3};
use rayon::prelude::*;

/// One row of the dynamic run and the statics at its measured P: the orientation `Q` of the
/// support (θ in the plane, ^bR_p in space) at the natural and the loaded equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicSample<Q = f64, C = Config, V = Vector2<f64>> {
    pub row: DynamicRow<C, V>,
    /// The physical equilibrium at δt = 0 at the measured P (in the plane θ_n1) [rad].
    pub natural: Option<Q>,
    /// The physical equilibrium under the run's δt (in the plane θ_m1; in space the natural
    /// one for a robot without loops).
    pub loaded: Option<Q>,
}

/// The dynamic run with the statics of its contact model beside each row.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicStudy<Q = f64, C = Config, V = Vector2<f64>> {
    /// The simulation's contact model, and the statics'.
    pub contact: ContactModel,
    pub samples: Vec<DynamicSample<Q, C, V>>,
}

/// The dynamic study of a scene in `N` dimensions.
pub type StudyOf<S, const N: usize> =
    DynamicStudy<<S as Simulated<N>>::Orientation, <S as Simulated<N>>::Config, SVector<f64, N>>;

/// The spatial dynamic study.
pub type DynamicStudy3 = DynamicStudy<Rotation3<f64>, Config3, Vector3<f64>>;

/// What the simulation's studies need of a scene in `N` dimensions: its settler, path and run,
/// the statics at a measured P and the modes at a pose. The dynamic study
/// ([`run_dynamic_study`]) and the ring-down ([`super::modes::ring_down`]) are written once
/// for both.
pub trait Simulated<const N: usize>: Sync {
    /// The simulation's configuration (P, the support's orientation, φ, ψ).
    type Config: Clone + Send + Sync + HasP<N>;
    type World: Driven<Config = Self::Config, Point = SVector<f64, N>>
        + Ringing<Config = Self::Config, Point = SVector<f64, N>>;
    type Settler: Drive<Config = Self::Config, World = Self::World>;
    /// The support's orientation the statics gives.
    type Orientation: Send + Sync;
    /// The statics' answer at a pose.
    type Pose;
    /// A settler under `contact`, its time step checked with the MP at `start_b` (in space,
    /// where the cables' directions are taken).
    fn settler(
        &self,
        contact: ContactModel,
        start_b: &SVector<f64, N>,
    ) -> Result<Self::Settler, SimError>;
    fn via_b(&self) -> &[SVector<f64, N>];
    fn simulation(&self) -> &Simulation;
    fn dynamic(&self) -> &Dynamic;
    fn dynamic_mut(&mut self) -> &mut Dynamic;
    /// The dynamic run's settler: its feed-forward table settles from the path's end.
    fn dynamic_settler(&self, contact: ContactModel) -> Result<Self::Settler, SimError> {
        let via = self.via_b();
        self.settler(contact, &path::point_on(via, &path::cumulative(via), 1.0))
    }
    /// The units of work the dynamic run reports ([`crate::sim::dynamic::progress_units`]).
    fn dynamic_units(&self) -> usize {
        crate::sim::dynamic::progress_units(
            self.dynamic(),
            self.via_b().len(),
            self.simulation().timestep.get(),
        )
    }
    /// The natural and the loaded physical equilibrium at `p_b` under `loads`.
    fn statics_at(
        &self,
        contact: ContactModel,
        p_b: &SVector<f64, N>,
        loads: &Loads,
    ) -> (Option<Self::Orientation>, Option<Self::Orientation>);
    /// The modes at P = `p_b` under the loops' `loads`, at the physical equilibrium of
    /// `contact` ([`modes_at`], [`modes_at_spatial`]).
    fn modes(
        &self,
        contact: ContactModel,
        p_b: &SVector<f64, N>,
        loads: &Loads,
    ) -> Result<ModeAnswer<Self::Pose, Self::Config>, ModesError>;
}

/// The dynamic run of `scene` under `contact` and the loops' `loads` with the statics of the
/// same contact model beside each row.
pub fn run_dynamic_study<S: Simulated<N>, const N: usize>(
    scene: &S,
    contact: ContactModel,
    loads: &Loads,
    progress: crate::Progress,
) -> Result<StudyOf<S, N>, SimError> {
    let settler = scene.dynamic_settler(contact)?;
    let (rows, _) = run_dynamic(settler, scene.dynamic(), scene.via_b(), loads, progress)?;
    let samples = rows
        .into_par_iter()
        .map(|row| {
            let (natural, loaded) = scene.statics_at(contact, row.config.p(), loads);
            DynamicSample {
                natural,
                loaded,
                row,
            }
        })
        .collect();
    Ok(DynamicStudy { contact, samples })
}

/// A configuration's P, frame b.
pub trait HasP<const N: usize> {
    fn p(&self) -> &SVector<f64, N>;
}

impl HasP<2> for Config {
    fn p(&self) -> &Vector2<f64> {
        &self.p_b
    }
}

impl HasP<3> for Config3 {
    fn p(&self) -> &Vector3<f64> {
        &self.p_b
    }
}

impl Simulated<2> for Scene {
    type Config = Config;
    type World = SimWorld;
    type Settler = Settler;
    type Orientation = f64;
    type Pose = PoseAnswer;
    fn settler(&self, contact: ContactModel, _: &Vector2<f64>) -> Result<Settler, SimError> {
        let mechanism = self.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        Settler::new(&self.robot, mechanism, &self.simulation, contact)
    }
    fn via_b(&self) -> &[Vector2<f64>] {
        &self.path.via_b
    }
    fn simulation(&self) -> &Simulation {
        &self.simulation
    }
    fn dynamic(&self) -> &Dynamic {
        &self.dynamic
    }
    fn dynamic_mut(&mut self) -> &mut Dynamic {
        &mut self.dynamic
    }
    /// Approach 1's θ_n1 and θ_m1.
    fn statics_at(
        &self,
        contact: ContactModel,
        p_b: &Vector2<f64>,
        loads: &Loads,
    ) -> (Option<f64>, Option<f64>) {
        let q = solve_query(&self.robot, Models::approach1(contact), p_b, loads.of(0)).ok();
        (
            q.as_ref().and_then(|q| q.natural.theta1()),
            q.as_ref().and_then(|q| q.loaded.theta1()),
        )
    }
    fn modes(
        &self,
        contact: ContactModel,
        p_b: &Vector2<f64>,
        loads: &Loads,
    ) -> Result<ModeAnswer, ModesError> {
        let mech = self.mechanism.as_ref().ok_or(ModesError::NoMechanism)?;
        modes_at(&self.robot, mech, contact, p_b, loads.of(0))
    }
}

impl Simulated<3> for SpatialScene {
    type Config = Config3;
    type World = SpatialWorld;
    type Settler = Settler3;
    type Orientation = Rotation3<f64>;
    type Pose = SpatialAnswer;
    fn settler(&self, contact: ContactModel, start_b: &Vector3<f64>) -> Result<Settler3, SimError> {
        let mechanism = self.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        Settler3::new(&self.robot, mechanism, contact, &self.simulation, start_b)
    }
    fn via_b(&self) -> &[Vector3<f64>] {
        &self.via_b
    }
    fn simulation(&self) -> &Simulation {
        &self.simulation
    }
    fn dynamic(&self) -> &Dynamic {
        &self.dynamic
    }
    fn dynamic_mut(&mut self) -> &mut Dynamic {
        &mut self.dynamic
    }
    fn statics_at(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        loads: &Loads,
    ) -> (Option<Rotation3<f64>>, Option<Rotation3<f64>>) {
        let deltas = if self.robot.loops.is_empty() {
            vec![Loads::every(0.0)]
        } else {
            vec![Loads::every(0.0), loads.clone()]
        };
        let answers = solve_loaded(&self.robot, contact, p_b, &deltas);
        let rot = |k: usize| answers.get(k).and_then(|a| a.physical()).map(|e| e.rot_bp);
        (rot(0), rot(deltas.len() - 1))
    }
    fn modes(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        loads: &Loads,
    ) -> Result<ModeAnswer<SpatialAnswer, Config3>, ModesError> {
        let mech = self.mechanism.as_ref().ok_or(ModesError::NoMechanism)?;
        Ok(modes_at_spatial(&self.robot, mech, contact, p_b, loads))
    }
}
