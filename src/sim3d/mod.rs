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

mod cable;
pub mod dynamic;
pub mod settle;
pub mod world;

pub use dynamic::{DynamicRow3, run_dynamic3};
pub use settle::{Settled3, Settler3};
pub use world::{Config3, Pull3, Report3, SpatialWorld};
