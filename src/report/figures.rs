//! PNG figures with plotters: the paper's Figs. 4–6 reproduced, and the robot at the via
//! points. Written atomically (a temporary PNG beside the target, then renamed).

use super::ReportError;
use super::sketch::sketch;
use crate::model::angle_diff;
use crate::scene::Scene;
use crate::study::{PathStudy, SimStudy, parasitic};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

pub(super) const FONT: &str = "sans-serif";
pub(super) const SIZE: (u32, u32) = (900, 560);
static FONT_ONCE: Once = Once::new();

pub(super) fn register_font() {
    FONT_ONCE.call_once(|| {
        // DejaVu Sans, bundled (assets/fonts, with its licence) so that figures do not depend
        // on the machine's fonts.
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, bytes);
    });
}

pub(super) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// Why a drawing failed (plotters' errors, whatever their backend type), for [`png`] to name
/// the file. Not itself a `std::error::Error`, so that any error converts into it with `?`.
#[derive(Debug)]
pub(super) struct DrawError(String);

impl<E: std::error::Error> From<E> for DrawError {
    fn from(e: E) -> Self {
        Self(e.to_string())
    }
}

/// What a drawing step returns.
pub(super) type Drawn = Result<(), DrawError>;
/// δt [N] and θp of Approach 1, Approach 2 and the drum model along the path [deg].
type Curves = (f64, Vec<Option<f64>>, Vec<Option<f64>>, Vec<Option<f64>>);

/// Dash and gap of the drum model's dotted curves [px].
const DOT: (u32, u32) = (2, 4);

/// A legend sample of a dotted curve: four short dashes along 24 px.
fn dotted_sample<'a>(
    x: i32,
    y: i32,
    colour: RGBColor,
) -> impl IntoDynElement<'a, BitMapBackend<'a>, (i32, i32)> {
    let style = colour.stroke_width(2);
    let dash = |k: i32| PathElement::new([(6 * k, 0), (6 * k + 3, 0)], style);
    EmptyElement::at((x, y)) + dash(0) + dash(1) + dash(2) + dash(3)
}

/// Renders `draw` into `path` through a temporary file beside it.
pub(super) fn png(path: &Path, draw: impl FnOnce(&Area) -> Drawn) -> Result<(), ReportError> {
    register_font();
    let fail = |e: String| ReportError::new(path.display(), e);
    let tmp = super::temp_beside(path, ".png").map_err(|e| fail(e.to_string()))?;
    {
        let root = BitMapBackend::new(tmp.path(), SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        draw(&root).map_err(|e| fail(e.0))?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    super::publish(tmp, path).map_err(|e| fail(e.to_string()))
}

pub(super) fn range(values: impl Iterator<Item = f64>, pad: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let span = (hi - lo).max(1e-9);
    (lo - pad * span)..(hi + pad * span)
}

pub(super) fn series(s: &[f64], v: &[Option<f64>]) -> Vec<(f64, f64)> {
    s.iter()
        .zip(v)
        .filter_map(|(s, v)| v.filter(|x| x.is_finite()).map(|v| (*s, v)))
        .collect()
}

const C1: RGBColor = RGBColor(31, 119, 180);
const C2: RGBColor = RGBColor(255, 127, 14);
const C3: RGBColor = RGBColor(44, 160, 44);
const C4: RGBColor = RGBColor(148, 103, 189);
pub(super) const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// A chart of the figures: f64 axes on the bitmap backend.
pub(super) type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The two approaches' θ along the path: Approach 1 solid, Approach 2 dashed, labelled
/// `<symbol>1 (Approach 1)` and `<symbol>2 (Approach 2)`.
fn draw_approaches(
    c: &mut Chart,
    s: &[f64],
    a1: &[Option<f64>],
    a2: &[Option<f64>],
    symbol: &str,
) -> Drawn {
    c.draw_series(LineSeries::new(series(s, a1), C1.stroke_width(2)))?
        .label(format!("{symbol}1 (Approach 1)"))
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], C1.stroke_width(2)));
    c.draw_series(DashedLineSeries::new(
        series(s, a2),
        8,
        6,
        C2.stroke_width(2),
    ))?
    .label(format!("{symbol}2 (Approach 2)"))
    .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], C2.stroke_width(2)));
    Ok(())
}

/// The legend, lower right, on a white box.
pub(super) fn legend<'a, 'b: 'a>(c: &mut Chart<'a, 'b>, font_size: u32) -> Drawn {
    c.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font((FONT, font_size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Marks the via points on a chart's x axis (s).
pub(super) fn via_marks(c: &mut Chart, via: &[(String, f64)], y: std::ops::Range<f64>) -> Drawn {
    let chart = c;
    for (name, s) in via {
        chart.draw_series(LineSeries::new(
            [(*s, y.start), (*s, y.end)],
            RGBColor(200, 200, 200).stroke_width(1),
        ))?;
        chart.draw_series([Text::new(
            name.clone(),
            (*s + 0.005, y.end - 0.06 * (y.end - y.start)),
            (FONT, 15).into_font().color(&RGBColor(120, 120, 120)),
        )])?;
    }
    Ok(())
}

/// Writes `fig4_natural.png`, `fig5_loaded.png`, `fig6_parasitic.png` and `poses.png` into
/// `dir`; returns their paths. Fig. 5 and the poses are for the study's display δt
/// ([`PathStudy::display_delta_t`]), as in the recording. Figs. 5 and 6 draw the drum model
/// (`drum`) beside the paper's two approaches.
pub fn write_figures(
    dir: &Path,
    scene: &Scene,
    study: &PathStudy,
    drum: &PathStudy,
    sim: Option<&SimStudy>,
) -> Result<Vec<PathBuf>, ReportError> {
    let shown_delta_t = study.display_delta_t();
    let s: Vec<f64> = study.samples.iter().map(|x| x.s).collect();
    let via = scene.path.via_labels();
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let nat = &study.natural.answers;
    let n1: Vec<Option<f64>> = nat.iter().map(|a| deg(a.theta1())).collect();
    let n2: Vec<Option<f64>> = nat.iter().map(|a| deg(a.theta2())).collect();
    let diff: Vec<Option<f64>> = nat
        .iter()
        .map(|a| Some(angle_diff(a.theta1()?, a.theta2()?).to_degrees()))
        .collect();
    let mut written = Vec::new();

    let fig4 = dir.join("fig4_natural.png");
    png(&fig4, |root| {
        let (top, bottom) = root.split_vertically(SIZE.1 * 62 / 100);
        let y = range(n1.iter().chain(&n2).flatten().copied(), 0.08);
        let mut c = ChartBuilder::on(&top)
            .caption(
                "Fig. 4 — natural inclination θn along the path (δt = 0)",
                (FONT, 22),
            )
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, y.clone())?;
        c.configure_mesh()
            .y_desc("θn [°]")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .draw()?;
        via_marks(&mut c, &via, y)?;
        draw_approaches(&mut c, &s, &n1, &n2, "θn")?;
        legend(&mut c, 16)?;
        let y = range(diff.iter().flatten().copied(), 0.15);
        let mut c = ChartBuilder::on(&bottom)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, y.clone())?;
        c.configure_mesh()
            .x_desc("s, normalised arc length along V1..V7")
            .y_desc("θn1 − θn2 [°]")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .y_label_formatter(&|v| format!("{v:.4}"))
            .draw()?;
        c.draw_series(LineSeries::new(series(&s, &diff), C3.stroke_width(2)))?;
        Ok(())
    })?;
    written.push(fig4);

    let j = study.display_track();
    let track = &study.loaded[j];
    let m1: Vec<Option<f64>> = track.answers.iter().map(|a| deg(a.theta1())).collect();
    let m2: Vec<Option<f64>> = track.answers.iter().map(|a| deg(a.theta2())).collect();
    let mw: Vec<Option<f64>> = drum.loaded[j]
        .answers
        .iter()
        .map(|a| deg(a.theta1()))
        .collect();
    let msim: Vec<Option<f64>> = match sim {
        Some(sm) => sm.loaded[j]
            .samples
            .iter()
            .map(|r| r.ok().then(|| r.config.theta.to_degrees()))
            .collect(),
        None => vec![None; s.len()],
    };
    let fig5 = dir.join("fig5_loaded.png");
    png(&fig5, |root| {
        let y = range(
            m1.iter()
                .chain(&m2)
                .chain(&mw)
                .chain(&msim)
                .flatten()
                .copied(),
            0.08,
        );
        let mut c = ChartBuilder::on(root)
            .caption(
                format!("Fig. 5 — MP orientation θm along the path, δt = {shown_delta_t} N"),
                (FONT, 22),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, y.clone())?;
        c.configure_mesh()
            .x_desc("s, normalised arc length along V1..V7")
            .y_desc("θm [°]")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .draw()?;
        via_marks(&mut c, &via, y)?;
        draw_approaches(&mut c, &s, &m1, &m2, "θm")?;
        c.draw_series(DashedLineSeries::new(
            series(&s, &mw),
            DOT.0,
            DOT.1,
            C4.stroke_width(3),
        ))?
        .label("θm1 wrap (drum model)")
        .legend(|(x, y)| dotted_sample(x, y, C4));
        let every: Vec<(f64, f64)> = series(&s, &msim).into_iter().step_by(10).collect();
        if !every.is_empty() {
            c.draw_series(every.iter().map(|p| Circle::new(*p, 4, C3.stroke_width(2))))?
                .label("θ simulated (rapier2d, every 10th sample)")
                .legend(|(x, y)| Circle::new((x + 12, y), 4, C3.stroke_width(2)));
        }
        legend(&mut c, 16)?;
        Ok(())
    })?;
    written.push(fig5);

    let fig6 = dir.join("fig6_parasitic.png");
    let loaded: Vec<&crate::study::Track> =
        study.loaded.iter().filter(|t| t.delta_t != 0.0).collect();
    let curves: Vec<Curves> = loaded
        .iter()
        .map(|t| {
            let (p1, p2): (Vec<_>, Vec<_>) = t
                .answers
                .iter()
                .zip(nat)
                .map(|(a, n)| {
                    let (p1, p2) = parasitic(n, a);
                    (deg(p1), deg(p2))
                })
                .unzip();
            let pw = drum
                .loaded
                .iter()
                .find(|w| w.delta_t == t.delta_t)
                .map(|w| {
                    w.answers
                        .iter()
                        .zip(&drum.natural.answers)
                        .map(|(a, n)| deg(parasitic(n, a).0))
                        .collect()
                })
                .unwrap_or_default();
            (t.delta_t, p1, p2, pw)
        })
        .collect();
    png(&fig6, |root| {
        // Room below 0 for the legend.
        let top = curves
            .iter()
            .flat_map(|(_, a, b, w)| a.iter().chain(b).chain(w))
            .flatten()
            .copied()
            .fold(0.0, f64::max);
        let y = range([-0.45 * top, top].into_iter(), 0.05);
        let mut c = ChartBuilder::on(root)
            .caption(
                "Fig. 6 — parasitic inclination θp = θm − θn along the path",
                (FONT, 22),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, y.clone())?;
        c.configure_mesh()
            .x_desc("s, normalised arc length along V1..V7")
            .y_desc("θp [°]")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .y_label_formatter(&|v| format!("{:.1}", if v.abs() < 1e-9 { 0.0 } else { *v }))
            .draw()?;
        via_marks(&mut c, &via, y.clone())?;
        for (k, (d, p1, p2, pw)) in curves.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            c.draw_series(LineSeries::new(series(&s, p1), color.stroke_width(2)))?
                .label(format!("δt = {d} N, Approach 1"))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], color.stroke_width(2))
                });
            c.draw_series(DashedLineSeries::new(
                series(&s, p2),
                6,
                5,
                color.stroke_width(1),
            ))?;
            c.draw_series(DashedLineSeries::new(
                series(&s, pw),
                DOT.0,
                DOT.1,
                color.stroke_width(2),
            ))?;
        }
        c.draw_series(DashedLineSeries::new(
            [(0.0, y.end), (0.0, y.end)],
            6,
            5,
            BLACK.stroke_width(1),
        ))?
        .label("dashed: Approach 2")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(1)));
        c.draw_series(DashedLineSeries::new(
            [(0.0, y.end), (0.0, y.end)],
            DOT.0,
            DOT.1,
            BLACK.stroke_width(2),
        ))?
        .label("dotted: drum model (Approach 1, wrap)")
        .legend(|(x, y)| dotted_sample(x, y, BLACK));
        legend(&mut c, 15)?;
        Ok(())
    })?;
    written.push(fig6);

    let poses = dir.join("poses.png");
    let ee_p = scene.mechanism.map(|m| m.end_effector.com_p);
    let robot = &scene.robot;
    png(&poses, |root| {
        let xs = robot
            .cables
            .iter()
            .map(|c| c.a_b.x)
            .chain(scene.path.via_b.iter().map(|v| v.x));
        let ys = robot
            .cables
            .iter()
            .map(|c| c.a_b.y)
            .chain(scene.path.via_b.iter().map(|v| v.y));
        let (x, y) = (
            range(xs, 0.06),
            range(ys.chain([scene.path.via_b[0].y - 0.5]), 0.06),
        );
        // Equal scales: widen the narrower range.
        let (w, h) = (SIZE.0 as f64 - 90.0, SIZE.1 as f64 - 100.0);
        let scale = ((x.end - x.start) / w).max((y.end - y.start) / h);
        let (cx, cy) = ((x.start + x.end) / 2.0, (y.start + y.end) / 2.0);
        let x = (cx - scale * w / 2.0)..(cx + scale * w / 2.0);
        let y = (cy - scale * h / 2.0)..(cy + scale * h / 2.0);
        let mut c = ChartBuilder::on(root)
            .caption(
                format!(
                    "The {} MP at V1..V{} (δt = {shown_delta_t} N)",
                    if sim.is_some() {
                        "simulated"
                    } else {
                        "Approach 1"
                    },
                    scene.path.via_b.len()
                ),
                (FONT, 22),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(x, y)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("x [m], frame b")
            .y_desc("y [m]")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()?;
        let pts = |v: &[nalgebra::Vector2<f64>]| v.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>();
        c.draw_series(LineSeries::new(
            pts(&scene.path.via_b),
            RGBColor(150, 150, 200).stroke_width(1),
        ))?;
        for (k, p_b) in scene.path.via_b.iter().enumerate() {
            let settled = sim
                .and_then(|sm| sm.loaded[j].via.get(k))
                .filter(|r| r.ok());
            let pose = match settled {
                Some(r) => Some((r.config.p_b, r.config.theta, r.config.phi, r.config.psi)),
                None => study.via[k].loaded[j].theta1().map(|t| (*p_b, t, 0.0, 0.0)),
            };
            let Some((p, theta, phi, psi)) = pose else {
                continue;
            };
            let sk = sketch(robot, ee_p, &p, theta, phi, psi);
            for (i, cable) in robot.cables.iter().enumerate() {
                c.draw_series(LineSeries::new(
                    [
                        (cable.a_b.x, cable.a_b.y),
                        (sk.anchors[i].x, sk.anchors[i].y),
                    ],
                    PALETTE[i % PALETTE.len()].mix(0.6).stroke_width(1),
                ))?;
            }
            c.draw_series(LineSeries::new(pts(&sk.support), BLACK.stroke_width(2)))?;
            c.draw_series(LineSeries::new(
                pts(&sk.drum),
                RGBColor(200, 140, 0).stroke_width(2),
            ))?;
            if let Some([a, b]) = sk.end_effector {
                c.draw_series(LineSeries::new(
                    [(a.x, a.y), (b.x, b.y)],
                    C3.stroke_width(3),
                ))?;
            }
            c.draw_series([Circle::new((sk.com.x, sk.com.y), 3, BLACK.filled())])?;
            c.draw_series([Text::new(
                format!("{} {:.2}°", scene.path.via_names[k], theta.to_degrees()),
                (p.x - 0.25, p.y - 0.42),
                (FONT, 14).into_font(),
            )])?;
        }
        for (i, cable) in robot.cables.iter().enumerate() {
            c.draw_series([Circle::new((cable.a_b.x, cable.a_b.y), 4, BLACK.filled())])?;
            // Neighbouring exits (A1, A2 are 6 cm apart) get their labels on either side.
            let left = robot
                .cables
                .iter()
                .any(|o| o.a_b.x > cable.a_b.x && (o.a_b - cable.a_b).norm() < 0.3);
            c.draw_series([Text::new(
                format!("A{}", i + 1),
                (
                    cable.a_b.x + if left { -0.22 } else { 0.03 },
                    cable.a_b.y + 0.14,
                ),
                (FONT, 15).into_font(),
            )])?;
        }
        Ok(())
    })?;
    written.push(poses);
    Ok(written)
}
