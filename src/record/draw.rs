//! Logging the robot's drawing (from [`crate::report::sketch`]) as Rerun archetypes.

use crate::report::sketch::Sketch;
use nalgebra::Vector2;
use rerun::{Arrows2D, Color, LineStrips2D, Points2D, RecordingStream, RecordingStreamResult};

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

/// Logs the MP at `base` (`world/mp`): support, drum with its mark, end-effector pointer, H.
pub(crate) fn log_mp(rec: &RecordingStream, base: &str, s: &Sketch) -> RecordingStreamResult<()> {
    rec.log(
        format!("{base}/support"),
        &LineStrips2D::new([strip(&s.support)])
            .with_colors([SUPPORT])
            .with_radii([0.006]),
    )?;
    rec.log(
        format!("{base}/drum"),
        &LineStrips2D::new([strip(&s.drum), strip(&s.drum_mark)])
            .with_colors([DRUM])
            .with_radii([0.004]),
    )?;
    if let Some([from, to]) = s.end_effector {
        rec.log(
            format!("{base}/end_effector"),
            &Arrows2D::from_vectors([xy(&(to - from))])
                .with_origins([xy(&from)])
                .with_colors([END_EFFECTOR])
                .with_radii([0.008]),
        )?;
    }
    rec.log(
        format!("{base}/com"),
        &Points2D::new([xy(&s.com)])
            .with_labels(["H"])
            .with_colors([COM])
            .with_radii([0.015]),
    )?;
    Ok(())
}

/// Logs a support outline only (a ghost pose).
pub(crate) fn log_ghost(
    rec: &RecordingStream,
    path: &str,
    s: &Sketch,
    color: [u8; 4],
) -> RecordingStreamResult<()> {
    rec.log(
        path,
        &LineStrips2D::new([strip(&s.support)])
            .with_colors([color])
            .with_radii([0.004]),
    )
}

/// Logs one cable from its exit point to where it pulls, coloured and labelled by tension.
pub(crate) fn log_cable(
    rec: &RecordingStream,
    name: &str,
    a_b: &Vector2<f64>,
    to_b: &Vector2<f64>,
    tension: Option<f64>,
    t_max: f64,
) -> RecordingStreamResult<()> {
    let (color, label) = match tension {
        Some(t) if t > 0.0 => (tension_color(t, t_max), format!("{name} {t:.1} N")),
        _ => (Color::from(SLACK), format!("{name} slack")),
    };
    rec.log(
        format!("world/cables/{name}"),
        &LineStrips2D::new([vec![xy(a_b), xy(to_b)]])
            .with_colors([color])
            .with_radii([0.005])
            .with_labels([label]),
    )
}

/// Logs the static scene: the flip of `world`, the frame with its exit points, the path.
pub(crate) fn log_static_scene(
    rec: &RecordingStream,
    robot: &crate::model::Robot,
    path: &crate::model::Path,
) -> RecordingStreamResult<()> {
    rec.log_static("world", &rerun::Transform3D::from_scale([1.0, -1.0, 1.0]))?;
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
                    .map(|(i, c)| format!("A{} ({})", i + 1, c.name)),
            )
            .with_colors([Color::from_rgb(110, 110, 110)])
            .with_radii([0.025]),
    )?;
    rec.log_static(
        "world/path",
        &LineStrips2D::new([strip(&path.via_b)])
            .with_colors([Color::from_rgb(110, 110, 160)])
            .with_radii([0.004]),
    )?;
    rec.log_static(
        "world/path/via",
        &Points2D::new(strip(&path.via_b))
            .with_labels(path.via_names.clone())
            .with_colors([Color::from_rgb(160, 160, 220)])
            .with_radii([0.015]),
    )?;
    Ok(())
}
