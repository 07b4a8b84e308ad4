//! Logging the robot's drawing (from [`crate::report::sketch`]) as Rerun archetypes.

use super::columns::Columns;
use crate::report::sketch::{EE_POINTER, drum_outline, support_outline_p};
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

/// The MP drawn under `base` (`world/mp`) as rigid bodies, each logged once in its own frame
/// and moved by a pose per sample (Rerun's `Transform3D`, applied by the viewer):
/// - `base/support` — the support outline in frame p, posed at (P, θ) in frame b;
/// - `base/drum` — the drum circle and its mark in the drum's frame (origin C, x along the
///   mark), posed at (C in b, θ + φ);
/// - `base/end_effector` — the pointer in the end-effector's frame (origin at its axis E, x
///   along it), posed at (E in b, θ + ψ);
/// - `base/com` — H, a point in frame b.
///
/// Only the poses travel with every sample (a translation and an angle per body), not the
/// outlines: the drum's circle alone was 139 of `recording.rrd`'s 779 KB before compression.
pub(crate) struct MpDrawing {
    support: String,
    drum: Option<(String, Vector2<f64>)>,
    end_effector: Option<(String, Vector2<f64>)>,
    com: String,
    h_p: Vector2<f64>,
}

impl MpDrawing {
    /// Logs the bodies' outlines and styles (with the entities' rows, on their first) for
    /// `robot` with the end-effector's axis at `ee_p` (frame p), when it has one.
    pub(crate) fn new(
        cols: &mut Columns,
        base: &str,
        robot: &crate::model::Robot,
        ee_p: Option<Vector2<f64>>,
    ) -> Self {
        let support = format!("{base}/support");
        cols.style(
            &support,
            &LineStrips2D::update_fields()
                .with_strips([strip(&support_outline_p(robot, ee_p))])
                .with_colors([SUPPORT])
                .with_radii([0.006]),
        );
        let drum = robot.loops.first().map(|l| {
            let path = format!("{base}/drum");
            let (circle, mark) = drum_outline(l.radius);
            cols.style(
                &path,
                &LineStrips2D::update_fields()
                    .with_strips([strip(&circle), strip(&mark)])
                    .with_colors([DRUM])
                    .with_radii([0.004]),
            );
            (path, l.c_p)
        });
        let end_effector = ee_p.map(|e_p| {
            let path = format!("{base}/end_effector");
            cols.style(
                &path,
                &Arrows2D::update_fields()
                    .with_origins([[0.0, 0.0]])
                    .with_vectors([[EE_POINTER as f32, 0.0]])
                    .with_colors([END_EFFECTOR])
                    .with_radii([0.008]),
            );
            (path, e_p)
        });
        let com = format!("{base}/com");
        cols.style(
            &com,
            &Points2D::update_fields()
                .with_labels(["H"])
                .with_colors([COM])
                .with_radii([0.015]),
        );
        Self {
            support,
            drum,
            end_effector,
            com,
            h_p: robot.h_p,
        }
    }

    /// Where each body's frame is in frame b with the support at (`p_b`, θ), the drum turned
    /// by φ and the end-effector by ψ relative to the support [m, rad]; H in frame b.
    fn poses(&self, p_b: &Vector2<f64>, (theta, phi, psi): (f64, f64, f64)) -> MpPoses {
        let rot = crate::model::rot_bp(theta);
        MpPoses {
            support: (*p_b, theta),
            drum: self
                .drum
                .as_ref()
                .map(|(_, c_p)| (p_b + rot * c_p, theta + phi)),
            end_effector: self
                .end_effector
                .as_ref()
                .map(|(_, e_p)| (p_b + rot * e_p, theta + psi)),
            com_b: p_b + rot * self.h_p,
        }
    }

    /// The MP at time `t` with the support at (`p_b`, θ), the drum turned by φ and the
    /// end-effector by ψ relative to the support [m, rad].
    pub(crate) fn push(
        &self,
        cols: &mut Columns,
        t: f64,
        p_b: &Vector2<f64>,
        angles: (f64, f64, f64),
    ) {
        let poses = self.poses(p_b, angles);
        let (at, angle) = poses.support;
        cols.pose(&self.support, t, xy(&at), angle);
        if let (Some((path, _)), Some((at, angle))) = (&self.drum, poses.drum) {
            cols.pose(path, t, xy(&at), angle);
        }
        if let (Some((path, _)), Some((at, angle))) = (&self.end_effector, poses.end_effector) {
            cols.pose(path, t, xy(&at), angle);
        }
        cols.point(&self.com, t, xy(&poses.com_b));
    }
}

/// Each body's frame in frame b: its origin [m] and the angle of its x axis [rad].
struct MpPoses {
    support: (Vector2<f64>, f64),
    drum: Option<(Vector2<f64>, f64)>,
    end_effector: Option<(Vector2<f64>, f64)>,
    com_b: Vector2<f64>,
}

/// A ghost pose at `path`: the support outline `outline_p` (frame p) in `color`, logged once
/// and posed per sample by [`push_ghost`].
pub(crate) fn ghost_style(
    cols: &mut Columns,
    path: &str,
    outline_p: &[Vector2<f64>],
    color: [u8; 4],
) {
    cols.style(
        path,
        &LineStrips2D::update_fields()
            .with_strips([strip(outline_p)])
            .with_colors([color])
            .with_radii([0.004]),
    );
}

/// A ghost pose at time `t`: the support at (`p_b`, θ) in frame b.
pub(crate) fn push_ghost(cols: &mut Columns, path: &str, t: f64, p_b: &Vector2<f64>, theta: f64) {
    cols.pose(path, t, xy(p_b), theta);
}

/// The cables' style (their width).
pub(crate) fn cable_style(cols: &mut Columns, robot: &crate::model::Robot) {
    for c in &robot.cables {
        cols.style(
            &cable_path(c),
            &LineStrips2D::update_fields().with_radii([0.005]),
        );
    }
}

/// The entity path of a cable: `world/cables/<name>`.
pub(crate) fn cable_path(cable: &crate::model::Cable) -> String {
    format!("world/cables/{}", cable.name)
}

/// The name of the time series at `path`, as its plot's legend shows it.
pub(crate) fn series_style(cols: &mut Columns, path: &str, name: &str) {
    cols.style(path, &SeriesLines::new().with_names([name]));
}

/// One cable at time `t` from its exit point to where it pulls, coloured and labelled by
/// tension: `path` is its entity path ([`cable_path`]), `name` its name in the label.
pub(crate) fn push_cable(
    cols: &mut Columns,
    (path, name): (&str, &str),
    t: f64,
    (a_b, to_b): (&Vector2<f64>, &Vector2<f64>),
    tension: Option<f64>,
    t_max: f64,
) {
    let (color, label) = match tension {
        Some(x) if x > 0.0 => (tension_color(x, t_max), format!("{name} {x:.1} N")),
        _ => (Color::from(SLACK), format!("{name} slack")),
    };
    cols.labelled_strip(path, t, vec![xy(a_b), xy(to_b)], color, label);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::sketch::sketch;
    use crate::scene::Scene;

    /// A body's point `v` (its own frame) posed at (`at`, `angle`), as the viewer applies a
    /// `Transform3D` of a translation and a rotation about z: at + R(angle)·v.
    fn posed((at, angle): (Vector2<f64>, f64), v: &Vector2<f64>) -> Vector2<f64> {
        at + crate::model::rot_bp(angle) * v
    }

    fn assert_same(what: &str, got: &[Vector2<f64>], want: &[Vector2<f64>]) {
        assert_eq!(got.len(), want.len(), "{what}");
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).norm() < 1e-12, "{what}: {g:?} against {w:?}");
        }
    }

    /// Each body's outline, logged once in its own frame and posed per sample, lands where the
    /// PNG figures' `sketch` draws it in frame b (computed there directly, without frames):
    /// the support at (P, θ), the drum's circle and mark at (C, θ + φ), the end-effector's
    /// pointer at (E, θ + ψ), H. θ, φ, ψ differ, so a body turned by the wrong angle (the
    /// drum by θ alone, say) or posed at the wrong origin fails.
    #[test]
    fn each_body_posed_in_frame_b_is_where_the_sketch_draws_it() {
        let scene =
            Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap();
        let robot = &scene.robot;
        let ee_p = scene.mechanism.map(|m| m.end_effector.com_p);
        let mp = MpDrawing::new(&mut Columns::default(), "world/mp", robot, ee_p);
        let (p_b, theta, phi, psi) = (Vector2::new(0.31, -0.42), 0.3, 1.1, -0.7);
        let poses = mp.poses(&p_b, (theta, phi, psi));
        let s = sketch(robot, ee_p, &p_b, theta, phi, psi);

        let support: Vec<_> = support_outline_p(robot, ee_p)
            .iter()
            .map(|v| posed(poses.support, v))
            .collect();
        assert_same("support", &support, &s.support);

        let drum = poses.drum.expect("the scene has a loop");
        let r = robot.loops[0].radius;
        let (circle, mark) = drum_outline(r);
        // The circle turns with the drum (its vertices are not the sketch's, which does not
        // turn it), so it is compared as a circle: every vertex at r from the sketch's centre.
        let centre_b = s.drum_mark[0];
        for v in &circle {
            let d = (posed(drum, v) - centre_b).norm();
            assert!(
                (d - r).abs() < 1e-12,
                "drum circle: a vertex at {d} m from C, not {r}"
            );
        }
        assert_eq!(circle.len(), s.drum.len());
        let mark: Vec<_> = mark.iter().map(|v| posed(drum, v)).collect();
        assert_same("drum mark", &mark, &s.drum_mark);

        let ee = poses.end_effector.expect("the scene has a mechanism");
        let pointer = [
            posed(ee, &Vector2::zeros()),
            posed(ee, &Vector2::new(EE_POINTER, 0.0)),
        ];
        assert_same("end-effector", &pointer, &s.end_effector.unwrap());
        assert_same("H", &[poses.com_b], &[s.com]);
    }
}
