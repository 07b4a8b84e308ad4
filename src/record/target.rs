//! Where a recording goes: its `.rrd` file, a running Rerun viewer, or both (the flags of
//! Rerun's own examples: `--connect [URL]`, `--spawn`; the file unless `--no-rrd`).

use super::RecordError;
use std::path::{Path, PathBuf};

/// The viewer's local address, where `rerun` listens by default (and where Rerun's SDKs
/// connect when given no URL).
pub const DEFAULT_CONNECT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// A Rerun viewer (or `rerun --serve-grpc`/`--save` server) to stream to: its gRPC proxy
/// URL, `rerun+http://HOST:PORT/proxy`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Viewer {
    url: String,
}

impl Viewer {
    /// The viewer at `url`; the URL must name a gRPC proxy (`rerun://`, `rerun+http://` or
    /// `rerun+https://`, ending in `/proxy`), the only kind a recording can be streamed to.
    pub fn new(url: impl Into<String>) -> Result<Self, String> {
        let url = url.into();
        let scheme = ["rerun://", "rerun+http://", "rerun+https://"]
            .iter()
            .any(|s| url.starts_with(s));
        if !scheme || !url.trim_end_matches('/').ends_with("/proxy") {
            return Err(format!(
                "expected a viewer's gRPC address such as {DEFAULT_CONNECT_URL}, got {url:?}"
            ));
        }
        Ok(Self { url })
    }

    /// The URL the stream connects to.
    pub fn url(&self) -> &str {
        &self.url
    }
}

impl Default for Viewer {
    fn default() -> Self {
        Self {
            url: DEFAULT_CONNECT_URL.into(),
        }
    }
}

/// Where a command's recordings go: `file` (written atomically, its name chosen by the
/// command) and `viewer` (streamed live). Both off: no recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recording {
    /// Write the `.rrd` file.
    pub file: bool,
    /// Stream to this viewer too.
    pub viewer: Option<Viewer>,
}

impl Default for Recording {
    /// The file, no viewer.
    fn default() -> Self {
        Self {
            file: true,
            viewer: None,
        }
    }
}

impl Recording {
    /// The file alone (`true`) or nothing (`false`): what `--no-rrd` chooses without a viewer.
    pub fn file(file: bool) -> Self {
        Self { file, viewer: None }
    }

    /// Whether anything is recorded.
    pub fn any(&self) -> bool {
        self.file || self.viewer.is_some()
    }

    /// The target of the recording `name` in `dir`.
    pub fn target(&self, dir: &Path, name: &str) -> Target {
        Target {
            file: self.file.then(|| dir.join(name)),
            viewer: self.viewer.clone(),
        }
    }
}

/// One recording's destinations: the file's path and the viewer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Target {
    pub file: Option<PathBuf>,
    pub viewer: Option<Viewer>,
}

impl Target {
    /// The file at `path` alone.
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Self {
            file: Some(path.into()),
            viewer: None,
        }
    }
}

/// Starts a Rerun viewer (`rerun` on PATH, from `pip install rerun-sdk==0.36.3`) listening
/// on the default port, or finds the one already listening there, and returns it. A missing
/// `rerun` is [`RecordError::NoViewer`] (bad input: exit status 2).
#[cfg(feature = "rerun")]
pub fn spawn_viewer() -> Result<Viewer, RecordError> {
    let opts = rerun::SpawnOptions {
        wait_for_bind: true,
        ..Default::default()
    };
    match rerun::spawn(&opts) {
        Ok(info) => Ok(Viewer {
            url: format!("rerun+http://127.0.0.1:{}/proxy", info.port),
        }),
        Err(
            rerun::SpawnError::ExecutableNotFoundInPath { .. }
            | rerun::SpawnError::ExecutableNotFound { .. },
        ) => Err(RecordError::NoViewer(
            "--spawn: no `rerun` on PATH; install the viewer with `pip install \
             rerun-sdk==0.36.3`, or start one yourself and pass --connect"
                .into(),
        )),
        Err(e) => Err(RecordError::NoViewer(format!("--spawn: {e}"))),
    }
}

/// Without the `rerun` feature there is no viewer to start.
#[cfg(not(feature = "rerun"))]
pub fn spawn_viewer() -> Result<Viewer, RecordError> {
    Err(RecordError::NotBuilt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_viewer_url_names_a_grpc_proxy() {
        assert_eq!(Viewer::default().url(), DEFAULT_CONNECT_URL);
        assert!(Viewer::new("rerun+http://10.0.0.2:9000/proxy").is_ok());
        assert!(Viewer::new("rerun://example.org/proxy/").is_ok());
        for bad in [
            "http://127.0.0.1:9876/proxy",
            "rerun+http://127.0.0.1:9876",
            "9876",
        ] {
            let e = Viewer::new(bad).unwrap_err();
            assert!(e.contains(DEFAULT_CONNECT_URL) && e.contains(bad), "{e}");
        }
    }

    #[test]
    fn a_recording_targets_its_file_and_viewer() {
        let r = Recording {
            file: false,
            viewer: Some(Viewer::default()),
        };
        let t = r.target(Path::new("out"), "map.rrd");
        assert_eq!(t.file, None);
        assert_eq!(t.viewer, Some(Viewer::default()));
        assert!(r.any() && !Recording::file(false).any());
        assert_eq!(
            Recording::default().target(Path::new("out"), "x.rrd").file,
            Some(PathBuf::from("out/x.rrd"))
        );
    }
}
