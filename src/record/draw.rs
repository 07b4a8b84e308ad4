//! Logging the robot's drawing (from [`crate::report::sketch`]) as Rerun archetypes.

use super::columns::Columns;
use crate::report::sketch::{EE_POINTER, drum_outline, support_outline_p};
use nalgebra::Vector2;
use re_sdk_types::archetypes::{Arrows2D, LineStrips2D, Points2D};
use re_sdk_types::components::Color;
use rerun::{RecordingStream, RecordingStreamResult};

pub(crate) fn xy(v: &Vector2<f64>) -> [f32; 2] {
    [v.x as f32, v.y as f32]
}

pub(crate) fn strip(points: &[Vector2<f64>]) -> Vec<[f32; 2]> {
    points.iter().map(xy).collect()
}

/// The MP's bodies: the support dark (it must stand out from the light path it moves along),
/// the drum amber, the end-effector purple, H red, I (Approach 2's ICR) orange as that
/// approach's lines.
pub(crate) const SUPPORT: [u8; 4] = [50, 50, 60, 255];
pub(crate) const DRUM: [u8; 4] = [200, 140, 20, 255];
pub(crate) const END_EFFECTOR: [u8; 4] = [150, 60, 170, 255];
pub(crate) const COM: [u8; 4] = [210, 40, 40, 255];
pub(crate) const ICR: [u8; 4] = [230, 140, 0, 255];
/// The analytic poses' ghosts, in their models' colours in the plots ([`super::plot`]).
pub(crate) const GHOST1: [u8; 4] = [0, 114, 178, 150];
pub(crate) const GHOST2: [u8; 4] = [230, 159, 0, 150];
pub(crate) const GHOST_WRAP: [u8; 4] = [0, 158, 115, 150];
pub(crate) const SLACK: [u8; 4] = [120, 120, 120, 255];
/// The exit points A_i, the path and its via points (the planar and the spatial recordings
/// alike): light, behind the robot.
pub(crate) const EXIT: [u8; 4] = [90, 90, 90, 255];
pub(crate) const PATH: [u8; 4] = [185, 185, 200, 255];
pub(crate) const VIA: [u8; 4] = [150, 150, 175, 255];

/// The exits' labels, those of exits closer than `near` to one another merged into one label
/// at their mean (`A1, A2 (C1, C2)`): labels drawn at points a few centimetres apart (a loop's
/// two strands) print over each other. Each label with where it goes.
pub(crate) fn exit_labels<const D: usize>(
    exits: &[[f64; D]],
    names: &[String],
    near: f64,
) -> Vec<([f64; D], String)> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in 0..exits.len() {
        let close = |j: &usize| {
            let d2: f64 = (0..D).map(|k| (exits[i][k] - exits[*j][k]).powi(2)).sum();
            d2.sqrt() < near
        };
        match groups.iter_mut().find(|g| g.iter().any(close)) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
        .into_iter()
        .map(|g| {
            let mut at = [0.0; D];
            for &i in &g {
                for k in 0..D {
                    at[k] += exits[i][k] / g.len() as f64;
                }
            }
            let a: Vec<String> = g.iter().map(|i| format!("A{}", i + 1)).collect();
            let c: Vec<&str> = g.iter().map(|&i| names[i].as_str()).collect();
            (at, format!("{} ({})", a.join(", "), c.join(", ")))
        })
        .collect()
}

/// How far a point's label is moved from it, so that the labels of points that lie close
/// together (H and I, each by a via point) do not print over each other [m, frame b].
pub(crate) const LABEL_OFFSET: f64 = 0.09;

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
                .with_colors([COM])
                .with_radii([0.015]),
        );
        // H's label beside it (to the left; I's goes to the right), not on it.
        cols.style(
            &format!("{com}/label"),
            &Points2D::update_fields()
                .with_labels(["H"])
                .with_colors([COM])
                .with_radii([0.002]),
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

    /// The simulated MP at time `t` (its `config`) with every cable drawn from its exit to
    /// where it pulls (`pull_points_b`, frame b) and coloured by its tension.
    pub(crate) fn push_simulated(
        &self,
        cols: &mut Columns,
        robot: &crate::model::Robot,
        t: f64,
        config: &crate::sim::Config,
        (pull_points_b, tensions): (&[Vector2<f64>], &[f64]),
        t_max: f64,
    ) {
        self.push(cols, t, &config.p_b, (config.theta, config.phi, config.psi));
        let lines: Vec<_> = robot
            .cables
            .iter()
            .zip(pull_points_b)
            .map(|(c, to)| cable_polyline(c, to))
            .collect();
        let tensions: Vec<_> = tensions.iter().map(|&x| Some(x)).collect();
        push_cables(cols, robot, t, &lines, &tensions, t_max);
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
        let label = poses.com_b - Vector2::new(LABEL_OFFSET, 0.0);
        cols.point(&format!("{}/label", self.com), t, xy(&label));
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

/// A cable's tension as its label says it: `C3 93.9 N`, or `C3 slack`.
fn tension_text(name: &str, tension: Option<f64>) -> String {
    match tension {
        Some(x) if x > 0.0 => format!("{name} {x:.1} N"),
        _ => format!("{name} slack"),
    }
}

/// Every cable at time `t` from its exit point to where it pulls (`lines`, frame b),
/// coloured by its tension. Each is labelled with its tension, but a loop's two strands,
/// which run side by side, carry one label on the first for both (`C1 29.3 N, C2 49.3 N`):
/// two labels at their midpoints printed over each other.
/// A cable drawn from its exit to the point it pulls, `to_b`: straight, or first round its
/// pulley's groove from the entry point D to the tangent point B (the wrapped arc, in steps of
/// at most 10°).
pub(crate) fn cable_polyline(c: &crate::model::Cable, to_b: &Vector2<f64>) -> Vec<Vector2<f64>> {
    let Some(w) = c
        .pulley
        .as_ref()
        .and_then(|p| Some((p, p.wrap_to(to_b).ok()?)))
    else {
        return vec![c.a_b, *to_b];
    };
    let (p, w) = w;
    let steps = (w.wrap.to_degrees() / 10.0).ceil().max(1.0) as usize;
    let mut out: Vec<Vector2<f64>> = (0..=steps)
        .map(|k| {
            let phi = w.wrap * k as f64 / steps as f64;
            w.centre_b + (-w.towards_b * phi.cos() + p.axis_b * phi.sin()) * p.radius
        })
        .collect();
    out.push(*to_b);
    out
}

pub(crate) fn push_cables(
    cols: &mut Columns,
    robot: &crate::model::Robot,
    t: f64,
    lines: &[Vec<Vector2<f64>>],
    tensions: &[Option<f64>],
    t_max: f64,
) {
    for (i, c) in robot.cables.iter().enumerate() {
        let strands = robot.loops.iter().find_map(|l| {
            let [a, b] = l.strands;
            (i == a || i == b).then_some((a, b))
        });
        let label = match strands {
            Some((first, second)) if i == first => format!(
                "{}, {}",
                tension_text(&robot.cables[first].name, tensions[first]),
                tension_text(&robot.cables[second].name, tensions[second])
            ),
            Some(_) => String::new(),
            None => tension_text(&c.name, tensions[i]),
        };
        let color = match tensions[i] {
            Some(x) if x > 0.0 => tension_color(x, t_max),
            _ => Color::from(SLACK),
        };
        let strip = lines[i].iter().map(xy).collect();
        cols.labelled_strip(&cable_path(c), t, strip, color, label);
    }
}

/// The region a planar robot's view shows, in the view's coordinates (below `world`'s y-flip,
/// y points down): the exits and the path, with a margin of the MP's reach below the path and
/// beside everything, so that the robot fills the view instead of a fitted frame.
pub(crate) fn view_bounds(robot: &crate::model::Robot, path: &crate::model::Path) -> [f64; 4] {
    let reach = robot
        .cables
        .iter()
        .map(|c| c.b_p.norm())
        .chain([robot.h_p.norm()])
        .fold(0.0, f64::max)
        + 0.1;
    let points = robot
        .cables
        .iter()
        .map(|c| c.a_b)
        .chain(path.via_b.iter().copied());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        (x0, x1, y0, y1) = (x0.min(p.x), x1.max(p.x), y0.min(p.y), y1.max(p.y));
    }
    let margin = 0.45;
    [x0 - margin, x1 + margin, -(y1 + 0.35), -(y0 - reach)]
}

/// Logs the static scene: the flip of `world`, the frame with its exit points and pulleys, the
/// path.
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
    let names: Vec<String> = robot.cables.iter().map(|c| c.name.clone()).collect();
    let at: Vec<[f64; 2]> = robot.cables.iter().map(|c| [c.a_b.x, c.a_b.y]).collect();
    let labels = exit_labels(&at, &names, 0.25);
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
        &Points2D::new(exits).with_colors([EXIT]).with_radii([0.025]),
    )?;
    // The labels just above the exits (the frame's line runs through them).
    rec.log_static(
        "world/frame/exits/labels",
        &Points2D::new(
            labels
                .iter()
                .map(|(p, _)| [p[0] as f32, (p[1] + 2.0 * LABEL_OFFSET) as f32]),
        )
        .with_labels(labels.iter().map(|(_, l)| l.as_str()))
        .with_colors([EXIT])
        .with_radii([0.002]),
    )?;
    // Each pulley's groove, on the side of the path's first via point (where its plane puts
    // the centre for the MP there).
    for c in &robot.cables {
        let Some(p) = &c.pulley else { continue };
        let Some(w) = path.via_b.first().and_then(|v| p.wrap_to(v).ok()) else {
            continue;
        };
        let circle: Vec<[f32; 2]> = (0..=48)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 48.0;
                xy(&(w.centre_b + Vector2::new(a.cos(), a.sin()) * p.radius))
            })
            .collect();
        rec.log_static(
            format!("world/frame/pulleys/{}", c.name),
            &LineStrips2D::new([circle])
                .with_colors([Color::from_rgb(150, 150, 150)])
                .with_radii([0.003]),
        )?;
    }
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
