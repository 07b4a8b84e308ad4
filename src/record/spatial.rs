//! `DIR/recording.rrd` of `cableloop run` on a spatial scene: the robot in a 3-D view, one
//! pose (via point × δt) per step of the `pose` timeline, with the plots beside it.
//!
//! Entity tree (frame b, metres):
//! - `world` — its view coordinates (z up, or y up when gravity lies along y);
//! - `world/frame/exits` (A_i, labelled), `world/path`, `world/path/via` — static;
//! - `world/mp/{support,com,drums,end_effectors}` — the simulated MP (or the statics' physical
//!   equilibrium without the simulation): the support as the polygon of its anchors with
//!   spokes to H, each drum as its rim with a mark turning with it, each end-effector as a
//!   disc with a pointer;
//! - `world/cables/<name>` — from A_i (over its pulley's groove to where it leaves it, with a
//!   pulley) to where the cable pulls, coloured by tension, labelled;
//! - `world/frame/pulleys/<name>` — each pulley's groove, swivelled to the pose;
//! - `world/ghosts/{statics,statics_wrap}` — the analytic poses' support polygons;
//! - `plots/parasitic/{statics,statics_wrap,sim}/dt<δt>`, `plots/tension/<name>`,
//!   `plots/sim_error` — scalars on the same timeline.

use super::blueprint::{Blueprint, Layout, View};
use super::draw::{
    COM, DRUM, END_EFFECTOR, EXIT, GHOST_WRAP, GHOST1, PATH, SLACK, SUPPORT, VIA, exit_labels,
    tension_color,
};
use super::plot::{Model, Plot, Series, delta_t_color, model_color};
use super::{RecordError, Target, save};
use crate::model::{ContactModel, Loads};
use crate::scene::SpatialScene;
use crate::solvers::spatial;
use crate::study::spatial::SpatialRow;
use nalgebra::{Rotation3, Unit, Vector3};
use re_sdk_types::archetypes::{LineStrips3D, Points3D, ViewCoordinates};
use re_sdk_types::components::Color;

pub(super) fn p3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

pub(super) fn dt_name(d: f64) -> String {
    format!("dt{d}").replace('.', "_")
}

/// `dt10` for δt = 10 N on every loop, `dt10_and_0` for (10, 0): an entity path's part.
fn loads_name(l: &Loads) -> String {
    match l.uniform() {
        Some(d) => dt_name(d),
        None => {
            let v: Vec<String> = l.values().iter().map(|d| d.to_string()).collect();
            format!("dt{}", v.join("_and_")).replace('.', "_")
        }
    }
}

/// A circle of radius `r` about `centre` normal to `axis` (frame b), 33 points.
pub(super) fn circle(centre: &Vector3<f64>, axis: &Vector3<f64>, r: f64) -> Vec<[f32; 3]> {
    let k = Unit::new_normalize(*axis);
    let helper = if k.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = k.cross(&helper).normalize();
    let e2 = k.cross(&e1);
    (0..=32)
        .map(|i| {
            let a = i as f64 / 32.0 * std::f64::consts::TAU;
            p3(&(centre + (e1 * a.cos() + e2 * a.sin()) * r))
        })
        .collect()
}

/// A 3-D view's eye: its position, the point it looks at, and its up direction where the
/// viewer's default would not do (a planar robot seen face on), frame b.
pub(super) type Eye = ([f32; 3], [f32; 3], Option<[f32; 3]>);

/// A spatial recording's layout: the robot in a 3-D view (its eye from [`eye`]) beside the
/// `plots`, one above the other, on `timeline`.
pub(super) fn robot_beside(eye: Eye, plots: Vec<Layout>, timeline: &'static str) -> Blueprint {
    robot_titled_beside("robot", eye, plots, timeline)
}

/// [`robot_beside`] with the robot view headed `title`.
pub(super) fn robot_titled_beside(
    title: &str,
    eye: Eye,
    plots: Vec<Layout>,
    timeline: &'static str,
) -> Blueprint {
    Blueprint::new(Layout::Horizontal(
        vec![
            View::spatial_3d(title)
                .contents(["/world/**"])
                .eye(eye.0, eye.1)
                .eye_up(eye.2)
                .into(),
            Layout::Vertical(plots, vec![]),
        ],
        vec![0.5, 0.5],
    ))
    .timeline(timeline)
}

/// The support polygon (anchors in order, closed) at (`p_b`, `rot`).
pub(super) fn support_polygon(
    scene: &SpatialScene,
    p_b: &Vector3<f64>,
    rot: &Rotation3<f64>,
) -> Vec<[f32; 3]> {
    let mut poly: Vec<[f32; 3]> = scene
        .robot
        .cables
        .iter()
        .map(|c| p3(&(p_b + rot * c.b_p)))
        .collect();
    if let Some(first) = poly.first().copied() {
        poly.push(first);
    }
    poly
}

/// An eye for the robot's 3-D view: [`eye`] over the path and the exits, so that every cable
/// is seen whole.
pub(super) fn robot_eye(scene: &SpatialScene) -> Eye {
    let points: Vec<Vector3<f64>> = scene
        .via_b
        .iter()
        .copied()
        .chain(scene.robot.cables.iter().map(|c| c.a_b))
        .collect();
    eye_at(scene, &points, 1.3)
}

/// An eye for the 3-D view that frames the MP over `points` (the path and the exits, a map's
/// grid): it looks at their centre from the side and above (away from gravity; a planar
/// robot's face on), as far as
/// `distance` times the larger of their extent and the MP's (a view fitted to the whole frame
/// showed GRAB's MP as a speck).
fn eye_at(scene: &SpatialScene, points: &[Vector3<f64>], distance: f64) -> Eye {
    let (lo, hi) = points.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), v| (lo.inf(v), hi.sup(v)),
    );
    let centre = (lo + hi) / 2.0;
    let mp = scene
        .robot
        .cables
        .iter()
        .map(|c| (c.b_p - scene.robot.h_p).norm())
        .fold(0.0, f64::max);
    let reach = distance * (hi - lo).norm().max(4.0 * mp);
    let up = -scene.robot.g_b.normalize();
    let side = if up.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let across = up.cross(&side).normalize();
    // A planar robot (a planar scene's lift) is seen face on, from +z, x to the right.
    let dir = if scene.robot.planar {
        (Vector3::z() + up * 0.1).normalize()
    } else {
        (side * 0.6 - across * 0.8 + up * 0.5).normalize()
    };
    let up_set = scene.robot.planar.then(|| p3(&up));
    (p3(&(centre + dir * reach)), p3(&centre), up_set)
}

/// What does not move: the view coordinates of `world` (z up, or y up when gravity lies
/// along y), the exits A_i (labelled), the path and its via points.
pub(super) fn log_static_scene(
    rec: &rerun::RecordingStream,
    scene: &SpatialScene,
) -> rerun::RecordingStreamResult<()> {
    let robot = &scene.robot;
    let z_up = robot.g_b.z.abs() >= robot.g_b.y.abs();
    rec.log_static(
        "world",
        &if z_up {
            ViewCoordinates::RIGHT_HAND_Z_UP()
        } else {
            ViewCoordinates::RIGHT_HAND_Y_UP()
        },
    )?;
    rec.log_static(
        "world/frame/exits",
        &Points3D::new(robot.cables.iter().map(|c| p3(&c.a_b)))
            .with_colors([EXIT])
            .with_radii([0.02]),
    )?;
    // One label for exits a few centimetres apart (a loop's strands), just above them.
    let up = -robot.g_b.normalize() * 0.08;
    let at: Vec<[f64; 3]> = robot
        .cables
        .iter()
        .map(|c| [c.a_b.x, c.a_b.y, c.a_b.z])
        .collect();
    let names: Vec<String> = robot.cables.iter().map(|c| c.name.clone()).collect();
    let labels = exit_labels(&at, &names, 0.25);
    rec.log_static(
        "world/frame/exits/labels",
        &Points3D::new(
            labels
                .iter()
                .map(|(p, _)| p3(&(Vector3::new(p[0], p[1], p[2]) + up))),
        )
        .with_labels(labels.iter().map(|(_, l)| l.as_str()))
        .with_colors([EXIT])
        .with_radii([0.001]),
    )?;
    rec.log_static(
        "world/path",
        &LineStrips3D::new([scene.via_b.iter().map(p3).collect::<Vec<_>>()])
            .with_colors([PATH])
            .with_radii([0.004]),
    )?;
    rec.log_static(
        "world/path/via",
        &Points3D::new(scene.via_b.iter().map(p3))
            .with_labels(scene.via_names.clone())
            .with_colors([VIA])
            .with_radii([0.012]),
    )
}

/// The cables at a pose: from A_i to where each pulls (`to_b`), coloured by tension (grey when
/// slack), labelled with it.
pub(super) fn log_cables(
    rec: &rerun::RecordingStream,
    scene: &SpatialScene,
    to_b: &[Vector3<f64>],
    tensions: &[f64],
    t_max: f64,
) -> rerun::RecordingStreamResult<()> {
    let robot = &scene.robot;
    let text = |i: usize| {
        let t = tensions[i];
        if t > 0.0 {
            format!("{} {t:.1} N", robot.cables[i].name)
        } else {
            format!("{} slack", robot.cables[i].name)
        }
    };
    for (i, (c, to)) in robot.cables.iter().zip(to_b).enumerate() {
        let t = tensions[i];
        let color = if t > 0.0 {
            tension_color(t, t_max)
        } else {
            Color::from_unmultiplied_rgba(SLACK[0], SLACK[1], SLACK[2], SLACK[3])
        };
        // A loop's strands run side by side: one label, on the first, for both.
        let label = match robot.loops.iter().find(|l| l.strands.contains(&i)) {
            Some(l) if l.strands[0] == i => format!("{}, {}", text(i), text(l.strands[1])),
            Some(_) => String::new(),
            None => text(i),
        };
        // Over its pulley: from the entry point D round the groove to B, then the free span.
        let mut strip = vec![p3(&c.a_b)];
        if let (Some(p), Some(w)) = (&c.pulley, robot.pulley_wrap(i, to)) {
            let on_groove =
                |g: f64| w.centre_b + (-w.towards_b * g.cos() + p.axis_b * g.sin()) * p.radius;
            const ARC: usize = 16;
            strip.extend((1..=ARC).map(|k| p3(&on_groove(w.wrap * k as f64 / ARC as f64))));
            let rim: Vec<[f32; 3]> = (0..=48)
                .map(|k| p3(&on_groove(std::f64::consts::TAU * k as f64 / 48.0)))
                .collect();
            rec.log(
                format!("world/frame/pulleys/{}", c.name),
                &LineStrips3D::new([rim])
                    .with_colors([Color::from_rgb(90, 90, 90)])
                    .with_radii([0.002]),
            )?;
        }
        strip.push(p3(to));
        rec.log(
            format!("world/cables/{}", c.name),
            &LineStrips3D::new([strip])
                .with_colors([color])
                .with_radii([0.004])
                .with_labels([label]),
        )?;
    }
    Ok(())
}

/// The spatial run's plots on the `pose` timeline: the parasitic inclination's angle of each
/// model (the statics with fixed anchors, the drum model, the simulation) over every δt, one
/// colour per δt; the tensions (of the simulation, else the statics); the simulation's angle
/// from the statics. The last two are the tensions and the error.
fn run_plots(scene: &SpatialScene, rows: &[SpatialRow], sim: bool, angle: &str) -> Vec<Plot> {
    let robot = &scene.robot;
    let deltas: Vec<&Loads> = scene
        .study
        .delta_t
        .loads()
        .iter()
        .filter(|d| !d.is_zero())
        .collect();
    let mut models = vec![("statics", format!("{angle} [°], fixed anchors"))];
    if !robot.loops.is_empty() {
        models.push(("statics_wrap", format!("{angle} [°], drum model")));
    }
    if sim {
        models.push(("sim", format!("{angle} [°], simulation")));
    }
    let mut plots = Vec::new();
    for (m, title) in models {
        let mut plot = Plot::new(title, format!("/plots/parasitic/{m}"));
        for (colour, &d) in deltas.iter().enumerate() {
            let values = rows.iter().enumerate().map(|(k, r)| {
                let v = (&r.loads == d).then(|| match m {
                    "statics" => r.fixed.parasitic().map(|p| spatial::rotation_angle(&p)),
                    "statics_wrap" => r
                        .wrap
                        .as_ref()
                        .and_then(|a| a.parasitic())
                        .map(|p| spatial::rotation_angle(&p)),
                    // The simulation's own natural pose: δt = 0 at the same via point.
                    _ => {
                        let natural = rows
                            .iter()
                            .find(|x| x.via == r.via && x.loads.is_zero())
                            .and_then(|x| x.sim.as_ref())
                            .and_then(|s| s.as_ref().ok());
                        let settled = r.sim.as_ref().and_then(|s| s.as_ref().ok());
                        settled.zip(natural).map(|(s, n)| {
                            spatial::angle_between(&s.config.rot_bp, &n.config.rot_bp)
                        })
                    }
                });
                (k as f64, v.flatten().map(f64::to_degrees))
            });
            plot = plot.with(Series::new(
                format!("plots/parasitic/{m}/{}", loads_name(d)),
                format!("{m}, δt = {d} N"),
                delta_t_color(colour),
                values,
            ));
        }
        plots.push(plot);
    }
    let contact = scene.simulation.contact;
    let tensions = super::plot::tensions(robot.cables.iter().enumerate().map(|(i, c)| {
        let values = rows.iter().enumerate().map(|(k, r)| {
            let settled = r.sim.as_ref().and_then(|s| s.as_ref().ok());
            let t = match settled {
                Some(s) => Some(s.tensions[i]),
                None => r.answer(contact).physical().map(|e| e.tensions[i]),
            };
            (k as f64, t)
        });
        (
            format!("plots/tension/{}", c.name),
            c.name.clone(),
            values.collect(),
        )
    }));
    let error = Plot::new("simulation − statics [°]", "/plots/sim_error").with(Series::new(
        "plots/sim_error",
        "sim_error",
        model_color(Model::Sim),
        rows.iter().enumerate().map(|(k, r)| {
            let settled = r.sim.as_ref().and_then(|s| s.as_ref().ok());
            let e = settled
                .zip(r.answer(contact).physical())
                .map(|(s, e)| spatial::angle_between(&s.config.rot_bp, &e.rot_bp).to_degrees());
            (k as f64, e)
        }),
    ));
    plots.push(tensions);
    plots.push(error);
    plots
}

/// Writes the recording of a spatial path study; `angle` names the plotted angle in the
/// plots' titles (`θp`, the parasitic inclination; a held robot's `tilt`).
pub fn write_spatial_recording(
    to: &Target,
    scene: &SpatialScene,
    rows: &[SpatialRow],
    sim: Option<ContactModel>,
    angle: &str,
) -> Result<(), RecordError> {
    let robot = &scene.robot;
    let contact = sim.unwrap_or(scene.simulation.contact);
    let t_max = rows
        .iter()
        .filter_map(|r| r.fixed.physical())
        .flat_map(|e| e.tensions.iter().copied())
        .fold(1.0, f64::max);
    let plots = run_plots(scene, rows, sim.is_some(), angle);
    save(to, |rec| {
        let mut views: Vec<Layout> = Vec::new();
        let parasitic: Vec<Layout> = plots[..plots.len() - 2]
            .iter()
            .map(|p| p.half_view().into())
            .collect();
        views.push(Layout::Horizontal(parasitic, vec![]));
        views.extend(plots[plots.len() - 2..].iter().map(|p| p.view().into()));
        robot_beside(robot_eye(scene), views, "pose").send(rec)?;
        log_static_scene(rec, scene)?;
        let mut cols = super::columns::Columns::default();
        for p in &plots {
            p.log(&mut cols);
        }
        cols.send(rec, super::columns::Timeline::Sequence("pose"))?;
        for (k, r) in rows.iter().enumerate() {
            rec.set_time_sequence("pose", k as i64);
            let analytic = r.answer(contact).physical();
            let settled = r.sim.as_ref().and_then(|s| s.as_ref().ok());
            let drawn = match settled {
                Some(s) => Some((
                    s.config.p_b,
                    s.config.rot_bp,
                    s.config.phi.clone(),
                    s.config.psi.clone(),
                    s.tensions.clone(),
                )),
                None => analytic.map(|e| {
                    let n = robot.loops.len();
                    (
                        r.p_b,
                        e.rot_bp,
                        vec![0.0; n],
                        vec![0.0; n],
                        e.tensions.clone(),
                    )
                }),
            };
            if let Some((p, rot, phi, psi, tensions)) = drawn {
                log_mp(rec, scene, &p, &rot, &phi, &psi)?;
                let to: Vec<Vector3<f64>> = robot
                    .cables
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        robot
                            .line(contact, i, &p, &rot)
                            .map_or(p + rot * c.b_p, |l| l.at_b)
                    })
                    .collect();
                log_cables(rec, scene, &to, &tensions, t_max)?;
            }
            for (name, answer, color) in [
                ("statics", Some(&r.fixed), GHOST1),
                ("statics_wrap", r.wrap.as_ref(), GHOST_WRAP),
            ] {
                if let Some(e) = answer.and_then(|a| a.physical()) {
                    rec.log(
                        format!("world/ghosts/{name}"),
                        &LineStrips3D::new([support_polygon(scene, &r.p_b, &e.rot_bp)])
                            .with_colors([Color::from_unmultiplied_rgba(
                                color[0], color[1], color[2], color[3],
                            )])
                            .with_radii([0.003]),
                    )?;
                }
            }
        }
        Ok(())
    })
}

/// The MP at a pose: support polygon and spokes, H, drums with their marks, end-effectors.
#[allow(clippy::too_many_arguments)]
/// [`log_mp`] at a simulated configuration (P, ^bR_p, each drum's φ and end-effector's ψ).
pub(super) fn log_config(
    rec: &rerun::RecordingStream,
    scene: &SpatialScene,
    c: &crate::sim3d::Config3,
) -> rerun::RecordingStreamResult<()> {
    log_mp(rec, scene, &c.p_b, &c.rot_bp, &c.phi, &c.psi)
}

fn log_mp(
    rec: &rerun::RecordingStream,
    scene: &SpatialScene,
    p: &Vector3<f64>,
    rot: &Rotation3<f64>,
    phi: &[f64],
    psi: &[f64],
) -> rerun::RecordingStreamResult<()> {
    let robot = &scene.robot;
    let h = p + rot * robot.h_p;
    let mut strips = vec![support_polygon(scene, p, rot)];
    for c in &robot.cables {
        strips.push(vec![p3(&h), p3(&(p + rot * c.b_p))]);
    }
    let rgba = |c: [u8; 4]| Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3]);
    rec.log(
        "world/mp/support",
        &LineStrips3D::new(strips)
            .with_colors([rgba(SUPPORT)])
            .with_radii([0.005]),
    )?;
    rec.log(
        "world/mp/com",
        &Points3D::new([p3(&h)])
            .with_labels(["H"])
            .with_colors([rgba(COM)])
            .with_radii([0.012]),
    )?;
    let mut drums = Vec::new();
    let mut ees = Vec::new();
    for (j, lp) in robot.loops.iter().enumerate() {
        let k = rot * lp.axis_p.into_inner();
        let c = p + rot * lp.c_p;
        drums.push(circle(&c, &k, lp.radius));
        // A mark from the centre to the rim, turning with the drum.
        let e = rot
            * Rotation3::from_axis_angle(&lp.axis_p, phi[j])
            * (robot.cables[lp.strands[0]].b_p - lp.c_p);
        drums.push(vec![p3(&c), p3(&(c + e))]);
        if let Some(parts) = scene.mechanism.as_ref().and_then(|m| m.loops.get(j)) {
            let ke = rot * parts.ee_axis_p.into_inner();
            let ce = p + rot * parts.end_effector.com_p;
            let radius = 0.06;
            ees.push(circle(&ce, &ke, radius));
            let helper = if parts.ee_axis_p.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            let e0 = parts.ee_axis_p.cross(&helper).normalize() * radius;
            let pointer = rot * Rotation3::from_axis_angle(&parts.ee_axis_p, psi[j]) * e0;
            ees.push(vec![p3(&ce), p3(&(ce + pointer))]);
        }
    }
    if !drums.is_empty() {
        rec.log(
            "world/mp/drums",
            &LineStrips3D::new(drums)
                .with_colors([rgba(DRUM)])
                .with_radii([0.003]),
        )?;
    }
    if !ees.is_empty() {
        rec.log(
            "world/mp/end_effectors",
            &LineStrips3D::new(ees)
                .with_colors([rgba(END_EFFECTOR)])
                .with_radii([0.004]),
        )?;
    }
    Ok(())
}

/// Writes `map.rrd` of a spatial map: the frame's exits and the path, and for each δt the
/// grid's points coloured by the cells' `parasitic` angle (viridis from the smallest to
/// the largest defined value over every δt; grey where there is no physical equilibrium), one
/// entity per δt, `world/map/dt<δt>`: the last δt shown, the others hidden in the blueprint
/// (shown again with the eye in the viewer's blueprint panel, one layer over the other being
/// unreadable), and the colour bar below the view. `(title, scale)` name that angle in the
/// view's title and on the colour bar: the parasitic inclination's, or a held robot's tilt.
pub fn write_spatial_map_recording(
    to: &Target,
    scene: &SpatialScene,
    cells: &[crate::study::spatial::SpatialMapCell],
    (delta_t, contact): (&[Loads], ContactModel),
    (title, scale): (&str, &str),
) -> Result<(), RecordError> {
    let values: Vec<f64> = cells.iter().filter_map(|c| c.parasitic).collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = if hi > lo { hi - lo } else { 1.0 };
    let grid: Vec<Vector3<f64>> = cells.iter().map(|c| c.p_b).collect();
    // Framed on the grid, close: a view fitted to the frame showed the grid as a speck.
    let view = eye_at(scene, &grid, 0.9);
    // Dots as large as a third of the grid's smallest spacing.
    let spacing = grid
        .iter()
        .skip(1)
        .map(|p| (p - grid[0]).norm())
        .filter(|d| *d > 1e-9)
        .fold(f64::INFINITY, f64::min);
    let radius = if spacing.is_finite() {
        spacing / 3.0
    } else {
        0.01
    };
    let shown = delta_t.len().saturating_sub(1);
    let shown_load = delta_t.get(shown).map_or("0".into(), |l| l.to_string());
    let contact = match contact {
        ContactModel::Wrap => "drum model",
        ContactModel::Fixed => "fixed anchors",
    };
    // With `[interference]`, one more layer per δt, hidden: red where a cable interferes.
    let checks = cells.iter().any(|c| c.interference.is_some());
    save(to, |rec| {
        let hidden = if checks {
            "the other δt and the interference layers hidden"
        } else {
            "the other δt hidden"
        };
        let mut map_view = View::spatial_3d(format!(
            "{title}, δt = {shown_load} N ({contact}; {hidden}: the blueprint panel shows \
             them)"
        ))
        .contents(["/world/**"])
        .eye(view.0, view.1)
        .eye_up(view.2);
        for (_, d) in delta_t.iter().enumerate().filter(|(k, _)| *k != shown) {
            map_view = map_view.hide(format!("/world/map/{}", loads_name(d)));
        }
        if checks {
            for d in delta_t {
                map_view = map_view.hide(format!("/world/interference/{}", loads_name(d)));
            }
        }
        Blueprint::new(Layout::Vertical(
            vec![
                map_view.into(),
                View::spatial_2d(format!("colour scale: {scale} [°] (every δt)"))
                    .origin("/legend/scale")
                    .bounds(super::map::BAR_BOUNDS)
                    .into(),
            ],
            vec![0.85, 0.15],
        ))
        .send(rec)?;
        log_static_scene(rec, scene)?;
        for (k, d) in delta_t.iter().enumerate() {
            let at: Vec<_> = cells.iter().filter(|c| c.load == k).collect();
            let colors: Vec<Color> = at
                .iter()
                .map(|c| match c.parasitic {
                    Some(v) => {
                        let [r, g, b] = crate::report::ramp((v - lo) / span);
                        Color::from_rgb(r, g, b)
                    }
                    None => Color::from_rgb(200, 200, 200),
                })
                .collect();
            rec.log_static(
                format!("world/map/{}", loads_name(d)),
                &Points3D::new(at.iter().map(|c| p3(&c.p_b)))
                    .with_colors(colors)
                    .with_radii([radius as f32]),
            )?;
            if checks {
                // Red: a cable interferes; green: free; grey: no physical equilibrium.
                let colours: Vec<Color> = at
                    .iter()
                    .map(|c| match c.interference.as_ref().and_then(|i| i.as_ref()) {
                        Some(l) if !l.is_empty() => Color::from_rgb(230, 60, 60),
                        Some(_) => Color::from_rgb(90, 170, 110),
                        None => Color::from_rgb(200, 200, 200),
                    })
                    .collect();
                rec.log_static(
                    format!("world/interference/{}", loads_name(d)),
                    &Points3D::new(at.iter().map(|c| p3(&c.p_b)))
                        .with_colors(colours)
                        .with_radii([radius as f32]),
                )?;
            }
        }
        let range = if values.is_empty() {
            (0.0, 1.0)
        } else {
            (lo.to_degrees(), (lo + span).to_degrees())
        };
        let undefined = cells.iter().any(|c| c.parasitic.is_none());
        super::map::log_colour_bar(
            rec,
            "legend/scale",
            range,
            undefined.then_some("no physical equilibrium"),
        )
    })
}
