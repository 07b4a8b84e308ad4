//! cableloop: a testbed for cable-driven parallel robots with cable loops.
//!
//! The reference is Lessanibahri, Cardou & Caro, *Parasitic Inclinations in Cable-Driven
//! Parallel Robots using Cable Loops*, CIRP Design 2018. Data flows one way:
//! [`scene`] (input) → [`model`] (geometry, contact models, statics, stability) →
//! [`solvers`] (Approaches 1 and 2, the drum model, the loop capacity, the search over SO(3))
//! and, beside them and blind to them, [`sim`] (the rapier2d simulation) and [`sim3d`] (the
//! rapier3d one) → [`study`] (branches, paths, maps, design, compensation; each returns its
//! own errors) → [`report`] (files) and [`record`] (Rerun recordings, to a file or a live
//! viewer) → [`job`] (a command's work as one call, shared by the `cableloop` CLI in
//! `src/cli`, one module per command, and the Python package). [`convert`] is the one place
//! where glam (rapier's math) meets our nalgebra types; [`Error`] is the one error type of
//! the crate's callers, and decides the exit status.
//!
//! Frames are part of a name: `a_b` is point A in frame b (the fixed frame), `b_p` is point B
//! in frame p (the moving platform), `rot_bp` is ^bR_p. Angles are in radians inside the
//! library and in degrees in the files it writes.

pub mod convert;
pub mod error;
pub mod job;
pub mod model;
pub mod record;
pub mod report;
pub mod scene;
pub mod sim;
pub mod sim3d;
pub mod solvers;
pub mod study;

pub use error::Error;

/// How long work reports that it is getting on: called once per unit of work done (a settled
/// pose, a map row, a recorded instant, an evaluation of the objective), from any thread. Each
/// study says what its unit is and how many there are.
pub type Progress<'a> = &'a (dyn Fn() + Sync);
