//! The rapier3d simulation of the articulated spatial MP, knowing nothing of the analytic
//! answer: like [`crate::sim`], it depends on [`crate::model`] and the scene's settings only,
//! never on [`crate::solvers`].
//!
//! - [`world`]: support, drums on revolute joints, geared end-effectors, cables as tendon
//!   elements with winches, stepped together;
//! - [`settle`]: the quasi-static study of one pose (settling with kinetic damping, winch
//!   corrections from the measured position).
//! - [`dynamic`]: the timed run along the path (the planar run's laws).
//!
//! The ring-down (`simulate --release-from`) releases this world from a mode through the one
//! release loop of [`crate::study::modes`], as it does the planar world.

pub(crate) mod cable;
pub mod dynamic;
/// rapier's sets and step: [`crate::sim::engine`]'s source, compiled with rapier3d (loading
/// one file as two modules is the point: one source, two dimensions).
#[allow(clippy::duplicate_mod)]
#[path = "../sim/engine.rs"]
pub(crate) mod engine;
pub mod settle;
pub mod world;

/// The dimension of [`engine`]'s rapier.
use rapier3d_f64 as rapier;

pub use settle::{Settled3, Settler3};
pub use world::{Config3, Pull3, Report3, SpatialWorld};
