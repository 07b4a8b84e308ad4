//! The rapier sets of one world and its step, written once for both dimensions: this file is
//! compiled twice, as `sim::engine` with rapier2d and as `sim3d::engine` with rapier3d (the
//! parent module names the dimension's crate `rapier`), as rapier builds one source tree with
//! `dim2` or `dim3`. No colliders and no contacts: the bodies meet only through their joints.

use super::rapier::prelude::{
    CCDSolver, ColliderSet, DefaultBroadPhase, ImpulseJointSet, IntegrationParameters,
    IslandManager, MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodySet, SoftBodySet,
    Vector,
};

/// Every set rapier steps, the gravity and the integration parameters.
pub(crate) struct Rapier {
    pub(crate) bodies: RigidBodySet,
    colliders: ColliderSet,
    pub(crate) impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    ccd: CCDSolver,
    soft_bodies: SoftBodySet,
    pub(crate) params: IntegrationParameters,
    pub(crate) gravity: Vector,
}

impl Rapier {
    /// A world of `bodies` held together by `impulse_joints` under `gravity` (frame b).
    pub(crate) fn new(
        bodies: RigidBodySet,
        impulse_joints: ImpulseJointSet,
        params: IntegrationParameters,
        gravity: Vector,
    ) -> Self {
        Self {
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints,
            multibody_joints: MultibodyJointSet::new(),
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            soft_bodies: SoftBodySet::new(),
            params,
            gravity,
        }
    }

    /// One step of `params.dt` with the forces and torques the bodies hold.
    pub(crate) fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}
