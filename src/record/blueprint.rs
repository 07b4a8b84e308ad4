//! The layout a recording opens with: the robot in 2-D beside its plots.
//!
//! The layout is written as Rerun's blueprint archetypes (viewport, containers, views, panels),
//! one chunk per entity of a blueprint store of its own, whose messages then go into the
//! recording ([`Blueprint::send`]). The chunks are built here, as `rerun::blueprint::Blueprint`
//! builds them through a `RecordingStream` of its own, but without one:
//! - in re_sdk 0.36.3 that call builds the blueprint in a `MemorySink` whose storage holds the
//!   sink's own `RecordingStream` (a reference cycle), so every call left two threads alive for
//!   the rest of the process (a batcher woken every 200 ms and its forwarder) with their
//!   buffers: a Python session or the recording benchmark gathered 1,000 such threads after
//!   500 recordings;
//! - a stream of our own (with a sink that only collects) started and joined those two threads
//!   for each recording, 0.85 ms before the first message reached the file writer, whose
//!   thread is the recording's critical path;
//! - a stream stamps every row with `log_time` as well as the `blueprint` timeline the viewer
//!   reads, and the second timeline cost the writer 2 M instructions per recording (its
//!   chunks' schemas and the footer's manifest, 4 % of the writer's work).

use re_sdk_types::AsComponents;
use re_sdk_types::blueprint::archetypes::{
    ContainerBlueprint, EntityBehavior, EyeControls3D, PanelBlueprint, PlotLegend, ScalarAxis,
    TimePanelBlueprint, ViewBlueprint, ViewContents, ViewportBlueprint, VisualBounds2D,
};
pub(crate) use re_sdk_types::blueprint::components::Corner2D;
use re_sdk_types::blueprint::components::{
    ColumnShare, ContainerKind, IncludedContent, PanelState, QueryExpression, RootContainer,
    RowShare, TimelineName, ViewClass,
};
use re_sdk_types::components::Name;
use re_sdk_types::datatypes::Range2D;
use re_sdk_types::datatypes::{Float32, Uuid};
use rerun::external::re_log_types::{
    BlueprintActivationCommand, SetStoreInfo, StoreId, StoreInfo, StoreKind, StoreSource,
};
use rerun::log::{Chunk, LogMsg, RowId};
use rerun::{RecordingStream, RecordingStreamResult, TimePoint, Timeline};

/// A view of the layout, in the viewer's terms: its class, title, origin and contents.
pub(crate) struct View {
    class: &'static str,
    name: String,
    origin: String,
    contents: Vec<String>,
    /// A 3-D view's eye: its position and the point it looks at (frame b).
    eye: Option<([f32; 3], [f32; 3])>,
    /// The eye's up direction (frame b), when the view's default will not do.
    eye_up: Option<[f32; 3]>,
    /// A time-series view's legend corner and vertical range.
    legend: Option<Corner2D>,
    y_range: Option<[f64; 2]>,
    /// A 2-D view's visible region `[x0, x1, y0, y1]`, in the view's coordinates.
    bounds: Option<[f64; 4]>,
    /// Entities drawn hidden (shown again from the viewer's blueprint panel).
    hidden: Vec<String>,
}

impl View {
    fn new(class: &'static str, name: impl Into<String>) -> Self {
        Self {
            class,
            name: name.into(),
            origin: "/".into(),
            contents: vec!["$origin/**".into()],
            eye: None,
            eye_up: None,
            legend: None,
            y_range: None,
            bounds: None,
            hidden: Vec::new(),
        }
    }

    /// A time-series view's legend in `corner`.
    #[must_use]
    pub fn legend(mut self, corner: Corner2D) -> Self {
        self.legend = Some(corner);
        self
    }

    /// A time-series view's vertical range `[lo, hi]`.
    #[must_use]
    pub fn y_range(mut self, range: [f64; 2]) -> Self {
        self.y_range = Some(range);
        self
    }

    /// A 2-D view framed on `[x0, x1, y0, y1]` (the view's coordinates: below `world`'s
    /// y-flip, y points down).
    #[must_use]
    pub fn bounds(mut self, bounds: [f64; 4]) -> Self {
        self.bounds = Some(bounds);
        self
    }

    /// `entity` drawn hidden until the user shows it (the blueprint panel's eye).
    #[must_use]
    pub fn hide(mut self, entity: impl Into<String>) -> Self {
        self.hidden.push(entity.into());
        self
    }

    /// A 3-D view's eye at `position`, looking at `target` (an orbit about it), frame b [m].
    #[must_use]
    pub fn eye(mut self, position: [f32; 3], target: [f32; 3]) -> Self {
        self.eye = Some((position, target));
        self
    }

    /// The 3-D view's eye turned so that `up` (frame b) points up (`None`: the viewer's
    /// default).
    #[must_use]
    pub fn eye_up(mut self, up: Option<[f32; 3]>) -> Self {
        self.eye_up = up;
        self
    }

    /// A 2-D spatial view.
    pub fn spatial_2d(name: impl Into<String>) -> Self {
        Self::new("2D", name)
    }

    /// A 3-D spatial view.
    pub fn spatial_3d(name: impl Into<String>) -> Self {
        Self::new("3D", name)
    }

    /// A time-series (plot) view.
    pub fn time_series(name: impl Into<String>) -> Self {
        Self::new("TimeSeries", name)
    }

    /// The entity the view is centred on (its space origin).
    #[must_use]
    pub fn origin(mut self, origin: impl Into<String>) -> Self {
        self.origin = origin.into();
        self
    }

    /// The entities it shows, as query expressions (default: `$origin/**`).
    #[must_use]
    pub fn contents<const N: usize>(mut self, contents: [&str; N]) -> Self {
        self.contents = contents.iter().map(|&c| c.to_owned()).collect();
        self
    }

    /// [`Self::contents`] from a list.
    #[must_use]
    pub fn contents_of(mut self, contents: &[String]) -> Self {
        self.contents = contents.to_vec();
        self
    }
}

/// A node of the layout: a container of nodes, or a view.
pub(crate) enum Layout {
    /// Left to right, with the columns' shares of the width.
    Horizontal(Vec<Layout>, Vec<f32>),
    /// Top to bottom, with the rows' shares of the height (none: equal).
    Vertical(Vec<Layout>, Vec<f32>),
    /// A grid, as square as the viewer makes it.
    Grid(Vec<Layout>),
    View(View),
}

impl From<View> for Layout {
    fn from(v: View) -> Self {
        Self::View(v)
    }
}

/// A whole layout: the root node, the panels folded away, and the time panel's timeline.
pub(crate) struct Blueprint {
    root: Layout,
    timeline: Option<&'static str>,
}

/// The messages of a blueprint store: its store info, then one chunk per entity, each one row
/// at `blueprint` = 0 (the timeline the viewer reads a blueprint on).
struct Store {
    id: StoreId,
    msgs: Vec<LogMsg>,
}

impl Store {
    fn new(id: StoreId, source: StoreSource) -> Self {
        let info = SetStoreInfo {
            row_id: *RowId::new(),
            info: StoreInfo::new(id.clone(), source),
        };
        Self {
            id,
            msgs: vec![LogMsg::SetStoreInfo(info)],
        }
    }

    /// Logs `archetype` at `path`.
    fn log(
        &mut self,
        path: impl AsRef<str>,
        archetype: &impl AsComponents,
    ) -> RecordingStreamResult<()> {
        let at = TimePoint::default().with(Timeline::new_sequence("blueprint"), 0);
        let chunk = Chunk::builder(path.as_ref())
            .with_archetype(RowId::new(), at, archetype)
            .build()?;
        self.msgs
            .push(LogMsg::ArrowMsg(self.id.clone(), chunk.to_arrow_msg()?));
        Ok(())
    }
}

/// The `n`-th id of a blueprint (ids only need to be unique within their blueprint store,
/// whose own id is random), and its hyphenated text, as the viewer reads it from entity paths.
fn node_id(n: u32) -> (Uuid, String) {
    let mut bytes = *b"cableloop-n\0\0\0\0\0";
    bytes[12..].copy_from_slice(&n.to_be_bytes());
    let hex: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
    let text = format!(
        "{}-{}-{}-{}-{}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    );
    (Uuid { bytes }, text)
}

impl Blueprint {
    pub fn new(root: impl Into<Layout>) -> Self {
        Self {
            root: root.into(),
            timeline: None,
        }
    }

    /// The timeline the time panel opens on.
    #[must_use]
    pub fn timeline(mut self, timeline: &'static str) -> Self {
        self.timeline = Some(timeline);
        self
    }

    /// Logs `node` and its children; returns its entity path (`container/…` or `view/…`).
    fn log_node(
        bp: &mut Store,
        node: &Layout,
        next: &mut u32,
    ) -> RecordingStreamResult<(String, Uuid)> {
        let (id, text) = node_id(*next);
        *next += 1;
        let (kind, children) = match node {
            Layout::View(v) => {
                let path = format!("view/{text}");
                let queries = v
                    .contents
                    .iter()
                    .map(|q| QueryExpression(q.as_str().into()));
                bp.log(format!("{path}/ViewContents"), &ViewContents::new(queries))?;
                if let Some((position, target)) = v.eye {
                    let mut eye = EyeControls3D::new()
                        .with_position(position)
                        .with_look_target(target);
                    if let Some(up) = v.eye_up {
                        eye = eye.with_eye_up(up);
                    }
                    bp.log(format!("{path}/EyeControls3D"), &eye)?;
                }
                if let Some(corner) = v.legend {
                    bp.log(
                        format!("{path}/PlotLegend"),
                        &PlotLegend::new().with_corner(corner),
                    )?;
                }
                if let Some(range) = v.y_range {
                    bp.log(
                        format!("{path}/ScalarAxis"),
                        &ScalarAxis::new().with_range(range),
                    )?;
                }
                if let Some([x0, x1, y0, y1]) = v.bounds {
                    bp.log(
                        format!("{path}/VisualBounds2D"),
                        &VisualBounds2D::new(Range2D {
                            x_range: [x0, x1].into(),
                            y_range: [y0, y1].into(),
                        }),
                    )?;
                }
                for entity in &v.hidden {
                    // Where the viewer reads an entity's behaviour in this view (the Python
                    // SDK's `overrides=`, rerun-sdk 0.36).
                    let entity = entity.trim_start_matches('/');
                    bp.log(
                        format!("{path}/ViewContents/overrides/{entity}/visualizers"),
                        &EntityBehavior::new().with_visible(false),
                    )?;
                }
                bp.log(
                    path.as_str(),
                    &ViewBlueprint::new(ViewClass(v.class.into()))
                        .with_display_name(Name(v.name.as_str().into()))
                        .with_space_origin(v.origin.as_str()),
                )?;
                return Ok((path, id));
            }
            Layout::Horizontal(c, _) => (ContainerKind::Horizontal, c),
            Layout::Vertical(c, _) => (ContainerKind::Vertical, c),
            Layout::Grid(c) => (ContainerKind::Grid, c),
        };
        let mut contents = Vec::with_capacity(children.len());
        for child in children {
            let (path, _) = Self::log_node(bp, child, next)?;
            contents.push(IncludedContent(path.as_str().into()));
        }
        let arch = ContainerBlueprint::new(kind).with_contents(contents);
        let arch = match node {
            Layout::Horizontal(_, s) if !s.is_empty() => {
                arch.with_col_shares(s.iter().map(|&x| ColumnShare(Float32(x))))
            }
            Layout::Vertical(_, s) if !s.is_empty() => {
                arch.with_row_shares(s.iter().map(|&x| RowShare(Float32(x))))
            }
            _ => arch,
        };
        let path = format!("container/{text}");
        bp.log(path.as_str(), &arch)?;
        Ok((path, id))
    }

    /// Sends the layout into `rec` as a blueprint that the viewer makes active and the default
    /// for cableloop's recordings.
    pub fn send(&self, rec: &RecordingStream) -> RecordingStreamResult<()> {
        // The recording's own source (the SDK and its compiler), as a stream would record it.
        let source = rec
            .store_info()
            .map_or(StoreSource::Unknown, |info| info.store_source);
        let mut bp = Store::new(
            StoreId::random(StoreKind::Blueprint, super::APPLICATION_ID),
            source,
        );
        let mut next = 0;
        let (_, root) = Self::log_node(&mut bp, &self.root, &mut next)?;
        bp.log(
            "viewport",
            &ViewportBlueprint::new().with_root_container(RootContainer(root)),
        )?;
        let folded = PanelBlueprint::new().with_state(PanelState::Collapsed);
        bp.log("blueprint_panel", &folded)?;
        bp.log("selection_panel", &folded)?;
        if let Some(t) = self.timeline {
            bp.log(
                "time_panel",
                &TimePanelBlueprint::new().with_timeline(TimelineName(t.into())),
            )?;
        }
        let activation = BlueprintActivationCommand {
            blueprint_id: bp.id,
            make_active: true,
            make_default: true,
        };
        rec.send_blueprint(bp.msgs, activation);
        Ok(())
    }
}

/// `cableloop run`: the robot (left, framed on `bounds`), θ, θp of each model (a row of the
/// paper's two approaches' Approach 1 beside the drum model, a row of Approach 2 beside the
/// simulation) and the tensions (right), on the `path` timeline.
pub(crate) fn run_blueprint(
    shown_delta_t: f64,
    plots: &super::run::RunPlots,
    bounds: [f64; 4],
) -> Blueprint {
    let [a1, wrap, a2, sim] = &plots.thetap;
    let pair = |a: &super::plot::Plot, b: &super::plot::Plot| {
        Layout::Horizontal(vec![a.half_view().into(), b.half_view().into()], vec![])
    };
    Blueprint::new(Layout::Horizontal(
        vec![
            View::spatial_2d(format!("robot (δt = {shown_delta_t} N)"))
                .contents(["/world/**"])
                .bounds(bounds)
                .into(),
            Layout::Vertical(
                vec![
                    plots.theta.view().into(),
                    pair(a1, wrap),
                    pair(a2, sim),
                    plots.tensions.view().into(),
                ],
                vec![],
            ),
        ],
        vec![0.5, 0.5],
    ))
    .timeline("path")
}

/// The robot's 2-D view (framed on `bounds`) beside `plots`, one above the other, on
/// `timeline`.
fn robot_and_plots(
    title: &str,
    bounds: [f64; 4],
    plots: &[super::plot::Plot],
    timeline: &'static str,
) -> Blueprint {
    Blueprint::new(Layout::Horizontal(
        vec![
            View::spatial_2d(title)
                .contents(["/world/**"])
                .bounds(bounds)
                .into(),
            Layout::Vertical(plots.iter().map(|p| p.view().into()).collect(), vec![]),
        ],
        vec![0.5, 0.5],
    ))
    .timeline(timeline)
}

/// `cableloop simulate`: the robot, θ beside the quasi-static θ, the tensions, the EE angle.
pub(crate) fn dynamic_blueprint(plots: &[super::plot::Plot], bounds: [f64; 4]) -> Blueprint {
    robot_and_plots("robot", bounds, plots, "sim_time")
}

/// `cableloop simulate --release-from`: the robot (titled with the mode), η, θ, tensions and
/// the energy.
pub(crate) fn ringdown_blueprint(
    title: &str,
    plots: &[super::plot::Plot],
    bounds: [f64; 4],
) -> Blueprint {
    robot_and_plots(title, bounds, plots, "sim_time")
}

/// `cableloop map`: one image view per layer (`(name, title, unit)`), each above its colour
/// bar.
pub(crate) fn map_blueprint(layers: &[(&str, &str, &str)]) -> Blueprint {
    let cells = layers.iter().map(|(name, title, unit)| {
        Layout::Vertical(
            vec![
                View::spatial_2d(*title)
                    .origin(format!("/maps/{name}"))
                    .contents(["$origin", "$origin/path"])
                    .into(),
                View::spatial_2d(format!("colour scale: {unit}"))
                    .origin(format!("/maps/{name}/scale"))
                    .bounds(super::map::BAR_BOUNDS)
                    .into(),
            ],
            vec![0.8, 0.2],
        )
    });
    Blueprint::new(Layout::Grid(cells.collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rerun::RecordingStreamBuilder;

    /// The dynamic run's layout with three plots without lines.
    fn test_blueprint() -> Blueprint {
        let plots =
            ["a", "b", "c"].map(|n| super::super::plot::Plot::new(n, format!("/plots/{n}")));
        dynamic_blueprint(&plots, [0.0, 1.0, -1.0, 0.0])
    }

    #[test]
    fn node_ids_are_distinct_uuids_in_the_viewers_text_form() {
        let (a, ta) = node_id(0);
        let (b, tb) = node_id(1);
        assert_ne!(a.bytes, b.bytes);
        assert_ne!(ta, tb);
        // 8-4-4-4-12 hexadecimal digits, the bytes in order.
        let groups: Vec<usize> = ta.split('-').map(str::len).collect();
        assert_eq!(groups, [8, 4, 4, 4, 12]);
        let hex: String = ta.split('-').collect();
        let back: Vec<u8> = (0..16)
            .map(|i| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).unwrap())
            .collect();
        assert_eq!(back, a.bytes);
    }

    /// What the viewer needs of a blueprint store, as the SDK's own `Blueprint::send` writes
    /// it: its store info first (a blueprint store, the recording's source), one chunk per
    /// entity with one row at `blueprint` = 0 and no other timeline (a stream of our own added
    /// `log_time` to each), the viewport naming a container that is logged, and the command
    /// that makes it the active and default blueprint last.
    #[test]
    fn a_blueprint_is_a_store_info_its_chunks_and_the_activation() {
        let (rec, storage) = RecordingStreamBuilder::new(super::super::APPLICATION_ID)
            .memory()
            .unwrap();
        test_blueprint().send(&rec).unwrap();
        rec.flush_blocking().unwrap();
        let source = rec.store_info().unwrap().store_source;
        let msgs: Vec<LogMsg> = storage
            .take()
            .into_iter()
            .filter(|m| m.store_id().kind() == StoreKind::Blueprint)
            .collect();
        let LogMsg::SetStoreInfo(info) = &msgs[0] else {
            panic!("the blueprint store does not start with its info");
        };
        let id = &info.info.store_id;
        assert_eq!(info.info.store_source, source);
        let LogMsg::BlueprintActivationCommand(cmd) = msgs.last().unwrap() else {
            panic!("the blueprint does not end with its activation");
        };
        assert!(cmd.blueprint_id == *id && cmd.make_active && cmd.make_default);
        let chunks: Vec<Chunk> = msgs[1..msgs.len() - 1]
            .iter()
            .map(|m| match m {
                LogMsg::ArrowMsg(store, arrow) if store == id => {
                    Chunk::from_arrow_msg(arrow).unwrap()
                }
                other => panic!("not a chunk of the blueprint store: {other:?}"),
            })
            .collect();
        // The robot's view (its contents, itself, its bounds), three plots (contents, legend,
        // view), 2 containers, the viewport, 3 panels.
        assert_eq!(chunks.len(), 3 + 3 * 3 + 2 + 1 + 3);
        for c in &chunks {
            assert_eq!(c.num_rows(), 1, "{}", c.entity_path());
            let names: Vec<String> = c.timelines().keys().map(|n| n.to_string()).collect();
            assert_eq!(names, ["blueprint"], "{}", c.entity_path());
            let time = c.timelines().values().next().unwrap().times_raw()[0];
            assert_eq!(time, 0, "{}", c.entity_path());
        }
        let paths: Vec<String> = chunks.iter().map(|c| c.entity_path().to_string()).collect();
        for p in [
            "/viewport",
            "/time_panel",
            "/blueprint_panel",
            "/selection_panel",
        ] {
            assert!(paths.iter().any(|x| x == p), "{p} missing from {paths:?}");
        }
        // The root container is the first node (id 0), which the viewport names.
        let root = format!("/container/{}", node_id(0).1);
        assert!(paths.contains(&root), "{root} missing from {paths:?}");
    }

    /// The reason this module exists: writing a blueprint leaves no thread behind (Rerun's own
    /// `Blueprint::send` leaves two per call; see the module's doc).
    #[cfg(target_os = "linux")]
    #[test]
    fn sending_a_blueprint_leaves_no_thread_behind() {
        let threads = || std::fs::read_dir("/proc/self/task").unwrap().count();
        let dir = tempfile::tempdir().unwrap();
        let rec = RecordingStreamBuilder::new(super::super::APPLICATION_ID)
            .save(dir.path().join("a.rrd"))
            .unwrap();
        let before = threads();
        for _ in 0..50 {
            test_blueprint().send(&rec).unwrap();
        }
        let after = threads();
        drop(rec);
        // Other tests run on threads of their own meanwhile (a few each); fifty leaking calls
        // would add 100.
        assert!(
            after < before + 20,
            "{before} threads before, {after} after fifty blueprints"
        );
    }
}
