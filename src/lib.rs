//! cableloop: a testbed for cable-driven parallel robots with cable loops.
//!
//! The reference is Lessanibahri, Cardou & Caro, *Parasitic Inclinations in Cable-Driven
//! Parallel Robots using Cable Loops*, CIRP Design 2018. Data flows one way:
//! [`scene`] (input) → [`model`] (geometry, contact models, statics, stability) →
//! [`solvers`] (Approaches 1 and 2, the drum model, the loop capacity) and, beside them and
//! blind to them, [`sim`] (the rapier2d simulation) → [`study`] (branches, paths, maps,
//! design, compensation) → [`report`] (files) and [`record`] (Rerun recordings) → the
//! `cableloop` CLI (`src/cli`, one module per command). [`convert`] is the one place where
//! glam (rapier's math) meets our nalgebra types; [`Error`] is the one error type of the
//! crate's callers, and decides the exit status.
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

/// The allocator of every program built on the library (feature `mimalloc`, on by default).
/// A recording hands each chunk's buffers from the thread that builds them to the sink's
/// encoders and its writer, which free them: on glibc's malloc 5 % of a recording's CPU was
/// `_int_free` alone, beside arena-lock waits; on mimalloc a recording takes 1–3 ms less (README,
/// "Performance"). It costs memory: mimalloc keeps a heap per thread.
#[cfg(feature = "mimalloc")]
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// How long work reports that it is getting on: called once per unit of work done (a settled
/// pose, a map row, a recorded instant, an evaluation of the objective), from any thread. Each
/// study says what its unit is and how many there are.
pub type Progress<'a> = &'a (dyn Fn() + Sync);
