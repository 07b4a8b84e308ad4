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
mod plot;
#[cfg(feature = "rerun")]
mod ringdown;
#[cfg(feature = "rerun")]
pub(crate) mod run;
#[cfg(feature = "rerun")]
mod spatial;
#[cfg(feature = "rerun")]
mod spatial_dynamic;
mod target;

#[cfg(not(feature = "rerun"))]
pub use disabled::{
    write_dynamic_recording, write_map_recording, write_ringdown_recording, write_run_recording,
    write_spatial_dynamic_recording, write_spatial_map_recording, write_spatial_recording,
    write_spatial_ringdown_recording,
};
#[cfg(feature = "rerun")]
pub use dynamic::write_dynamic_recording;
#[cfg(feature = "rerun")]
pub use map::write_map_recording;
#[cfg(feature = "rerun")]
pub use ringdown::{write_ringdown_recording, write_spatial_ringdown_recording};
#[cfg(feature = "rerun")]
pub use run::write_run_recording;
#[cfg(feature = "rerun")]
pub use spatial::{write_spatial_map_recording, write_spatial_recording};
#[cfg(feature = "rerun")]
pub use spatial_dynamic::write_spatial_dynamic_recording;
pub use target::{DEFAULT_CONNECT_URL, Recording, Target, Viewer, spawn_viewer};

/// A recording that could not be written or streamed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{path}: {message}")]
    Write { path: String, message: String },
    /// The viewer given by `--connect` could not be reached, or the stream to it broke.
    #[error("cannot stream to the viewer at {url}: {message}")]
    Stream { url: String, message: String },
    /// No viewer to start (`--spawn` without `rerun` on PATH): bad input.
    #[error("{0}")]
    NoViewer(String),
    /// The crate was built without the `rerun` feature: no recordings at all.
    #[error("built without the `rerun` feature")]
    NotBuilt,
}

impl RecordError {
    /// Whether the error is the user's to fix before the command can run (exit status 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Self::NoViewer(_))
    }
}

/// Application id of every cableloop recording.
#[cfg(feature = "rerun")]
pub const APPLICATION_ID: &str = "cableloop";

/// How long a stream to a viewer may take to deliver what was logged.
#[cfg(feature = "rerun")]
const STREAM_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// Logs one recording (`log` sends it to a stream) to each of `to`'s destinations: the file
/// first, written atomically ([`save_file`]), then the viewer ([`stream`]), so that a viewer
/// that cannot be reached still leaves the file in place. Each destination gets its own
/// stream from Rerun's `RecordingStreamBuilder`, so an error names the one that failed.
#[cfg(feature = "rerun")]
pub(crate) fn save(
    to: &Target,
    log: impl Fn(&rerun::RecordingStream) -> rerun::RecordingStreamResult<()>,
) -> Result<(), RecordError> {
    if let Some(path) = &to.file {
        save_file(path, &log)?;
    }
    if let Some(viewer) = &to.viewer {
        stream(viewer, &log)?;
    }
    Ok(())
}

/// Writes a recording through Rerun's own file sink (`RecordingStreamBuilder::save`) into a
/// temporary file beside `path`, then renames it over `path`: an interrupted run never leaves
/// a truncated recording at `path`.
///
/// The sink writes on a thread of its own. A failed write of the data (a full disk) ends
/// that thread, and the flush after logging reports it. The footer (the chunks' index) is
/// written when the stream is dropped, and the SDK only logs a failure there; so the file must
/// have grown past the flushed data by then, or the recording fails.
#[cfg(feature = "rerun")]
fn save_file(
    path: &std::path::Path,
    log: impl Fn(&rerun::RecordingStream) -> rerun::RecordingStreamResult<()>,
) -> Result<(), RecordError> {
    let fail = |message: String| RecordError::Write {
        path: path.display().to_string(),
        message,
    };
    let tmp = crate::report::temp_beside(path, ".rrd.tmp")
        .map_err(|e| fail(format!("cannot create a temporary file: {e}")))?;
    // `enabled(true)`: the `RERUN` environment variable does not turn off a file asked for.
    let rec = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
        .enabled(true)
        .save(tmp.path())
        .map_err(|e| fail(e.to_string()))?;
    log(&rec).map_err(|e| fail(e.to_string()))?;
    rec.flush_blocking().map_err(|e| fail(e.to_string()))?;
    let flushed = file_len(tmp.path());
    // The last handle: dropping it joins the sink's thread, which writes the footer.
    drop(rec);
    if file_len(tmp.path()) <= flushed {
        return Err(fail("the recording's footer was not written".into()));
    }
    crate::report::publish(tmp, path)
        .map_err(|e| fail(format!("cannot rename the temporary file: {e}")))
}

#[cfg(feature = "rerun")]
fn file_len(path: &std::path::Path) -> u64 {
    std::fs::metadata(path).map_or(0, |m| m.len())
}

/// Streams a recording to a running viewer over gRPC (`RecordingStreamBuilder::
/// connect_grpc_opts`) and waits until it has been delivered: a viewer that is not there
/// fails after the SDK's connection timeout (5 s) with an error naming its address.
#[cfg(feature = "rerun")]
fn stream(
    viewer: &Viewer,
    log: impl Fn(&rerun::RecordingStream) -> rerun::RecordingStreamResult<()>,
) -> Result<(), RecordError> {
    let fail = |message: String| RecordError::Stream {
        url: viewer.url().to_owned(),
        message,
    };
    let rec = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
        .enabled(true)
        .connect_grpc_opts(viewer.url())
        .map_err(|e| fail(e.to_string()))?;
    log(&rec).map_err(|e| fail(e.to_string()))?;
    rec.flush_with_timeout(STREAM_TIMEOUT).map_err(|e| {
        fail(format!(
            "{e} (is a viewer running there? start one with `rerun`, or pass --spawn)"
        ))
    })
}
