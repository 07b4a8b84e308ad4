//! cableloop: a testbed for cable-driven parallel robots with cable loops.
//!
//! The reference is Lessanibahri, Cardou & Caro, *Parasitic Inclinations in Cable-Driven
//! Parallel Robots using Cable Loops*, CIRP Design 2018. Data flows one way:
//! [`scene`] (input) → [`model`] (geometry, statics) → [`solvers`] (Approaches 1 and 2) →
//! [`study`] (branches, paths) → [`report`] (files) → the `cableloop` CLI.
//!
//! Frames are part of a name: `a_b` is point A in frame b (the fixed frame), `b_p` is point B
//! in frame p (the moving platform), `rot_bp` is ^bR_p. Angles are in radians inside the
//! library and in degrees in the files it writes.

pub mod convert;
pub mod model;
#[cfg(feature = "rerun")]
pub mod record;
pub mod report;
pub mod scene;
pub mod sim;
pub mod solvers;
pub mod study;
