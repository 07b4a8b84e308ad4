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

/// Work in progress, as its caller watches it: [`Watch::tick`] once per unit of work done (a
/// settled pose, a map row, a recorded instant, an evaluation of the objective), from any
/// thread; each study says what its unit is and how many there are. The long loops also ask
/// [`Watch::cancelled`] where they tick, and end with [`Cancelled`] when it says so (the
/// Python package's Ctrl-C). Any `Fn() + Sync` closure is a watch that never cancels.
pub trait Watch: Sync {
    /// One unit of work done.
    fn tick(&self);
    /// Whether the caller asked the work to stop.
    fn cancelled(&self) -> bool {
        false
    }
    /// [`Cancelled`] once the caller asked the work to stop.
    fn go_on(&self) -> Result<(), Cancelled> {
        if self.cancelled() {
            Err(Cancelled)
        } else {
            Ok(())
        }
    }
}

impl<F: Fn() + Sync> Watch for F {
    fn tick(&self) {
        self()
    }
}

/// How work reports that it is getting on, and learns that it should stop (see [`Watch`]).
pub type Progress<'a> = &'a dyn Watch;

/// Work stopped because its caller asked it to ([`Watch::cancelled`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted")]
pub struct Cancelled;
