//! Rerun recordings (`.rrd`): the robot as one entity tree, the plots, and a blueprint.
//!
//! Entity tree (frame b, metres; see the README's "Viewing results"):
//! - `world` — carries a y-flip for the viewer's 2-D view, whose y axis points down: the data
//!   under it are in frame b as they are, and appear with y up;
//! - `world/frame`, `world/frame/exits` (A_i, labelled), `world/path`, `world/path/via`
//!   (V1..Vn, labelled) — static;
//! - `world/mp/{support,drum,end_effector,com,icr}` — the simulated MP (or Approach 1's when
//!   there is no simulation), `world/cables/<name>` — coloured by tension and labelled with it;
//! - `world/ghosts/{approach1,approach2,approach1_wrap}` — the analytic poses' support
//!   outlines (the paper's two approaches and the drum model);
//! - the support, drum and end-effector (and the ghosts) are rigid bodies: each outline is
//!   logged once in the body's own frame (the support's in frame p) and posed in frame b at
//!   every sample by a `Transform3D` (`draw::MpDrawing`);
//! - `plots/...` — scalars on the same timeline.
//!
//! Timelines: `path` (the sample index along the path) for `cableloop run`, `sim_time` (seconds
//! of simulated time) for `cableloop simulate`.

//!
//! Built without the `rerun` feature the module keeps its functions, which then write nothing
//! and return [`RecordError::NotBuilt`] (`disabled`), so that callers need no `cfg` of their
//! own.

#[cfg(feature = "rerun")]
mod blueprint;
#[cfg(feature = "rerun")]
mod columns;
#[cfg(not(feature = "rerun"))]
mod disabled;
#[cfg(feature = "rerun")]
mod draw;
#[cfg(feature = "rerun")]
mod dynamic;
#[cfg(feature = "rerun")]
mod map;
#[cfg(feature = "rerun")]
mod ringdown;
#[cfg(feature = "rerun")]
mod run;
#[cfg(feature = "rerun")]
mod sink;
#[cfg(feature = "rerun")]
mod spatial;
#[cfg(feature = "rerun")]
mod spatial_dynamic;

#[cfg(not(feature = "rerun"))]
pub use disabled::{
    write_dynamic_recording, write_map_recording, write_ringdown_recording, write_run_recording,
    write_spatial_dynamic_recording, write_spatial_map_recording, write_spatial_recording,
};
#[cfg(feature = "rerun")]
pub use dynamic::write_dynamic_recording;
#[cfg(feature = "rerun")]
pub use map::write_map_recording;
#[cfg(feature = "rerun")]
pub use ringdown::write_ringdown_recording;
#[cfg(feature = "rerun")]
pub use run::write_run_recording;
#[cfg(feature = "rerun")]
pub use spatial::{write_spatial_map_recording, write_spatial_recording};
#[cfg(feature = "rerun")]
pub use spatial_dynamic::write_spatial_dynamic_recording;

#[cfg(feature = "rerun")]
use std::path::Path;

/// A recording that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{path}: {message}")]
    Write { path: String, message: String },
    /// The crate was built without the `rerun` feature: no recordings at all.
    #[error("built without the `rerun` feature")]
    NotBuilt,
}

/// Application id of every cableloop recording.
#[cfg(feature = "rerun")]
pub const APPLICATION_ID: &str = "cableloop";

#[cfg(feature = "rerun")]
/// Writes a recording atomically: into a temporary file beside `path`, flushed, then renamed,
/// so that an interrupted run never leaves a truncated recording at `path`. The file is written
/// by [`sink::RrdSink`] (Rerun's format; the encoding off the writer's thread).
pub(crate) fn save_atomic(
    path: &Path,
    log: impl FnOnce(&rerun::RecordingStream) -> rerun::RecordingStreamResult<()>,
) -> Result<(), RecordError> {
    let fail = |message: String| RecordError::Write {
        path: path.display().to_string(),
        message,
    };
    let tmp = crate::report::temp_beside(path, ".rrd.tmp")
        .map_err(|e| fail(format!("cannot create a temporary file: {e}")))?;
    let file = tmp
        .as_file()
        .try_clone()
        .map_err(|e| fail(format!("cannot open the temporary file: {e}")))?;
    let early = file
        .try_clone()
        .map_err(|e| fail(format!("cannot open the temporary file: {e}")))?;
    let (sink, finished) = sink::RrdSink::new(file, Some(early))
        .map_err(|e| fail(format!("cannot start the writer: {e}")))?;
    // The builder's store info (application id, a new recording id, the SDK as source) and
    // batcher settings, as `RecordingStreamBuilder::save` would use them; the builder's
    // `enabled` (the `RERUN` variable) is not asked: a recording asked for is written.
    let (_enabled, store_info, properties, batcher, hooks, _blueprint) =
        rerun::RecordingStreamBuilder::new(APPLICATION_ID).into_args();
    let rec = rerun::RecordingStream::new(store_info, properties, batcher, hooks, Box::new(sink))
        .map_err(|e| fail(e.to_string()))?;
    log(&rec).map_err(|e| fail(e.to_string()))?;
    rec.flush_blocking().map_err(|e| fail(e.to_string()))?;
    // Dropping the stream drops the sink, which joins its writer: the footer is written then.
    drop(rec);
    match finished.result() {
        Some(Ok(())) => {}
        Some(Err(e)) => return Err(fail(e)),
        None => return Err(fail("the recording's writer did not finish".into())),
    }
    crate::report::publish(tmp, path)
        .map_err(|e| fail(format!("cannot rename the temporary file: {e}")))
}
