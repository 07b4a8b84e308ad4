//! Logging the robot's drawing (from [`crate::report::sketch`]) as Rerun archetypes.

use super::columns::Columns;
use crate::report::sketch::Sketch;
use nalgebra::Vector2;
use re_sdk_types::archetypes::{Arrows2D, LineStrips2D, Points2D, SeriesLines};
use re_sdk_types::components::Color;
use rerun::{RecordingStream, RecordingStreamResult};

pub(crate) fn xy(v: &Vector2<f64>) -> [f32; 2] {
    [v.x as f32, v.y as f32]
}

pub(crate) fn strip(points: &[Vector2<f64>]) -> Vec<[f32; 2]> {
    points.iter().map(xy).collect()
}

pub(crate) const SUPPORT: [u8; 4] = [90, 110, 160, 255];
pub(crate) const DRUM: [u8; 4] = [240, 190, 60, 255];
pub(crate) const END_EFFECTOR: [u8; 4] = [80, 200, 120, 255];
pub(crate) const COM: [u8; 4] = [220, 70, 70, 255];
pub(crate) const ICR: [u8; 4] = [255, 120, 200, 255];
pub(crate) const GHOST1: [u8; 4] = [90, 170, 255, 160];
pub(crate) const GHOST2: [u8; 4] = [255, 150, 60, 160];
pub(crate) const GHOST_WRAP: [u8; 4] = [80, 220, 140, 160];
pub(crate) const SLACK: [u8; 4] = [120, 120, 120, 255];
/// The exit points A_i, the path and its via points (the planar and the spatial recordings
/// alike).
pub(crate) const EXIT: [u8; 4] = [110, 110, 110, 255];
pub(crate) const PATH: [u8; 4] = [110, 110, 160, 255];
pub(crate) const VIA: [u8; 4] = [160, 160, 220, 255];

/// The label of the exit point of cable `i` named `name`: `A1 (C1)`.
pub(crate) fn exit_label(i: usize, name: &str) -> String {
    format!("A{} ({name})", i + 1)
}

/// Tension colour: blue at 0, through green, to red at `t_max`.
pub(crate) fn tension_color(t: f64, t_max: f64) -> Color {
    let x = (t / t_max.max(1e-9)).clamp(0.0, 1.0);
    let (r, g, b) = if x < 0.5 {
        let u = x / 0.5;
        (40.0 + 40.0 * u, 110.0 + 110.0 * u, 255.0 - 155.0 * u)
    } else {
        let u = (x - 0.5) / 0.5;
        (80.0 + 175.0 * u, 220.0 - 170.0 * u, 100.0 - 60.0 * u)
    };
    Color::from_rgb(r as u8, g as u8, b as u8)
}

/// The MP's styles at `base` (`world/mp`): support, drum, end-effector pointer, H.
pub(crate) fn mp_style(cols: &mut Columns, base: &str) {
    cols.style(
        &format!("{base}/support"),
        &LineStrips2D::update_fields()
            .with_colors([SUPPORT])
            .with_radii([0.006]),
    );
    cols.style(
        &format!("{base}/drum"),
        &LineStrips2D::update_fields()
            .with_colors([DRUM])
            .with_radii([0.004]),
    );
    cols.style(
        &format!("{base}/end_effector"),
        &Arrows2D::update_fields()
            .with_colors([END_EFFECTOR])
            .with_radii([0.008]),
    );
    cols.style(
        &format!("{base}/com"),
        &Points2D::update_fields()
            .with_labels(["H"])
            .with_colors([COM])
            .with_radii([0.015]),
    );
}

/// The MP at `base` at time `t` (styles: [`mp_style`]): support, drum with its mark,
/// end-effector pointer, H.
pub(crate) fn push_mp(cols: &mut Columns, base: &str, t: f64, s: &Sketch) {
    cols.strips(&format!("{base}/support"), t, vec![strip(&s.support)]);
    cols.strips(
        &format!("{base}/drum"),
        t,
        vec![strip(&s.drum), strip(&s.drum_mark)],
    );
    if let Some([from, to]) = s.end_effector {
        cols.arrow(
            &format!("{base}/end_effector"),
            t,
            xy(&from),
            xy(&(to - from)),
        );
    }
    cols.point(&format!("{base}/com"), t, xy(&s.com));
}

/// A ghost pose's style at `path`.
pub(crate) fn ghost_style(cols: &mut Columns, path: &str, color: [u8; 4]) {
    cols.style(
        path,
        &LineStrips2D::update_fields()
            .with_colors([color])
            .with_radii([0.004]),
    );
}

/// A support outline only (a ghost pose, in frame b) at time `t`.
pub(crate) fn push_ghost(cols: &mut Columns, path: &str, t: f64, support_b: &[Vector2<f64>]) {
    cols.strips(path, t, vec![strip(support_b)]);
}

/// The cables' style (their width).
pub(crate) fn cable_style(cols: &mut Columns, robot: &crate::model::Robot) {
    for c in &robot.cables {
        cols.style(
            &format!("world/cables/{}", c.name),
            &LineStrips2D::update_fields().with_radii([0.005]),
        );
    }
}

/// The name of the time series at `path`, as its plot's legend shows it.
pub(crate) fn series_style(cols: &mut Columns, path: &str, name: &str) {
    cols.style(path, &SeriesLines::new().with_names([name]));
}

/// One cable at time `t` from its exit point to where it pulls, coloured and labelled by
/// tension.
pub(crate) fn push_cable(
    cols: &mut Columns,
    name: &str,
    t: f64,
    (a_b, to_b): (&Vector2<f64>, &Vector2<f64>),
    tension: Option<f64>,
    t_max: f64,
) {
    let (color, label) = match tension {
        Some(x) if x > 0.0 => (tension_color(x, t_max), format!("{name} {x:.1} N")),
        _ => (Color::from(SLACK), format!("{name} slack")),
    };
    cols.labelled_strip(
        &format!("world/cables/{name}"),
        t,
        vec![xy(a_b), xy(to_b)],
        color,
        label,
    );
}

/// Logs the static scene: the flip of `world`, the frame with its exit points, the path.
pub(crate) fn log_static_scene(
    rec: &RecordingStream,
    robot: &crate::model::Robot,
    path: &crate::model::Path,
) -> RecordingStreamResult<()> {
    rec.log_static(
        "world",
        &re_sdk_types::archetypes::Transform3D::from_scale([1.0, -1.0, 1.0]),
    )?;
    let exits: Vec<[f32; 2]> = robot.cables.iter().map(|c| xy(&c.a_b)).collect();
    let (lo, hi) = robot
        .cables
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c.a_b.x), hi.max(c.a_b.x))
        });
    let top = robot
        .cables
        .iter()
        .map(|c| c.a_b.y)
        .fold(f64::NEG_INFINITY, f64::max);
    rec.log_static(
        "world/frame",
        &LineStrips2D::new([vec![
            [(lo - 0.1) as f32, top as f32],
            [(hi + 0.1) as f32, top as f32],
        ]])
        .with_colors([Color::from_rgb(150, 150, 150)])
        .with_radii([0.01]),
    )?;
    rec.log_static(
        "world/frame/exits",
        &Points2D::new(exits)
            .with_labels(
                robot
                    .cables
                    .iter()
                    .enumerate()
                    .map(|(i, c)| exit_label(i, &c.name)),
            )
            .with_colors([EXIT])
            .with_radii([0.025]),
    )?;
    rec.log_static(
        "world/path",
        &LineStrips2D::new([strip(&path.via_b)])
            .with_colors([PATH])
            .with_radii([0.004]),
    )?;
    rec.log_static(
        "world/path/via",
        &Points2D::new(strip(&path.via_b))
            .with_labels(path.via_names.clone())
            .with_colors([VIA])
            .with_radii([0.015]),
    )?;
    Ok(())
}
