//! Plots a person can read: each time-series view with its lines' names and colours, and its
//! legend where the lines are not.
//!
//! Rerun draws a plot's legend inside the plot, in the corner its blueprint names; by default
//! the bottom left, over whatever data are there. [`Plot::view`] looks at the lines' values
//! and puts the legend in a corner that none of them crosses; where every corner is crossed it
//! opens the vertical range above the data by the legend's height and puts the legend there.
//!
//! Colours say the same thing in every plot of a recording: [`model_color`] one per statics
//! model or the simulation (the robot view's ghosts use the same), [`delta_t_color`] one per
//! δt of the study (a plot of one model over every δt), [`cable_color`] one per cable.

use super::blueprint::View;
use super::columns::Columns;
use re_sdk_types::archetypes::SeriesLines;
use re_sdk_types::blueprint::components::Corner2D;
use re_sdk_types::components::Color;

/// The Okabe–Ito palette (distinct for colour-blind readers), yellow left out (unreadable on
/// the viewer's light background).
const PALETTE: [[u8; 3]; 7] = [
    [0, 114, 178],   // blue
    [230, 159, 0],   // orange
    [0, 158, 115],   // green
    [213, 94, 0],    // vermillion
    [204, 121, 167], // purple
    [86, 180, 233],  // sky blue
    [120, 120, 120], // grey
];

/// What a line shows, for its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Model {
    /// The simulation (the settled or moving MP).
    Sim,
    /// Approach 1, the paper's fixed anchors (the spatial statics with fixed anchors too).
    Fixed,
    /// Approach 2, the paper's ICR.
    Approach2,
    /// The drum model (strands on the drum), planar or spatial.
    Drum,
}

/// The colour of a reference line (the natural pose beside the loaded one).
pub(crate) const GREY: [u8; 4] = [120, 120, 120, 255];

/// The colour of a model in every plot and of its ghost in the robot view.
pub(crate) fn model_color(m: Model) -> [u8; 4] {
    let [r, g, b] = match m {
        Model::Sim => [40, 40, 40],
        Model::Fixed => PALETTE[0],
        Model::Approach2 => PALETTE[1],
        Model::Drum => PALETTE[2],
    };
    [r, g, b, 255]
}

/// The colour of the `k`-th δt of a study (δt = 0 first when it is there).
pub(crate) fn delta_t_color(k: usize) -> [u8; 4] {
    let [r, g, b] = PALETTE[k % PALETTE.len()];
    [r, g, b, 255]
}

/// The colour of cable `i` in the tension plots.
pub(crate) fn cable_color(i: usize) -> [u8; 4] {
    delta_t_color(i)
}

/// One line of a plot: its entity, its name in the legend, its colour and its values at the
/// times of the timeline (`None`: no value there).
pub(crate) struct Series {
    pub path: String,
    pub name: String,
    pub color: [u8; 4],
    pub values: Vec<(f64, Option<f64>)>,
}

impl Series {
    pub(crate) fn new(
        path: impl Into<String>,
        name: impl Into<String>,
        color: [u8; 4],
        values: impl IntoIterator<Item = (f64, Option<f64>)>,
    ) -> Self {
        Self {
            path: path.into(),
            name: name.into(),
            color,
            values: values.into_iter().collect(),
        }
    }
}

/// A time-series view (its title, the entity it is rooted at) and its lines.
pub(crate) struct Plot {
    pub title: String,
    pub origin: String,
    /// The view's contents as query expressions (default: everything under the origin).
    pub contents: Vec<String>,
    pub series: Vec<Series>,
}

/// The legend's box as fractions of the plot's width and height: ~22 px per entry in a plot
/// ~160 px high, ~7 px per character of its longest name in one `width_px` wide (~520 px for
/// the viewer's plots beside the robot at 1600 × 1000).
fn legend_box(series: &[Series], width_px: f64) -> (f64, f64) {
    let longest = series
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let width = (0.08 + longest as f64 * 7.0 / width_px).min(0.95);
    let height = (0.06 + series.len() as f64 * 22.0 / 160.0).min(0.9);
    (width, height)
}

/// Where the legend of `series` goes, and the vertical range that leaves it free: a corner no
/// line crosses within the legend's box, else the top, the range opened above the data.
fn placement(series: &[Series], width_px: f64) -> (Corner2D, Option<[f64; 2]>) {
    let points: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.values.iter().filter_map(|&(t, v)| Some((t, v?))))
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .collect();
    let Some((t0, t1, v0, v1)) = points.iter().fold(None, |acc, &(t, v)| {
        Some(match acc {
            None => (t, t, v, v),
            Some((a, b, c, d)) => (
                f64::min(a, t),
                f64::max(b, t),
                f64::min(c, v),
                f64::max(d, v),
            ),
        })
    }) else {
        return (Corner2D::RightTop, None);
    };
    let span_t = (t1 - t0).max(f64::MIN_POSITIVE);
    // The viewer's own range has a small margin round the data.
    let margin = 0.05 * (v1 - v0).max(1e-9 * v1.abs().max(1.0));
    let (lo, hi) = (v0 - margin, v1 + margin);
    let (w, h) = legend_box(series, width_px);
    let crossed = |corner: Corner2D, lo: f64, hi: f64| {
        let (left, top) = match corner {
            Corner2D::LeftTop => (true, true),
            Corner2D::RightTop => (false, true),
            Corner2D::LeftBottom => (true, false),
            Corner2D::RightBottom => (false, false),
        };
        points.iter().any(|&(t, v)| {
            let x = (t - t0) / span_t;
            let y = (v - lo) / (hi - lo);
            let in_x = if left { x <= w } else { x >= 1.0 - w };
            let in_y = if top { y >= 1.0 - h } else { y <= h };
            in_x && in_y
        })
    };
    let corners = [
        Corner2D::RightTop,
        Corner2D::LeftTop,
        Corner2D::RightBottom,
        Corner2D::LeftBottom,
    ];
    if let Some(&c) = corners.iter().find(|&&c| !crossed(c, lo, hi)) {
        return (c, Some([lo, hi]));
    }
    // The data take the lower 1 − h of the plot, the legend the rest above them.
    let top = hi + (hi - lo) * h / (1.0 - h);
    (Corner2D::RightTop, Some([lo, top]))
}

/// The tensions plot: one line per cable, `(entity path, cable name, values)`, in the cables'
/// colours.
pub(crate) fn tensions(
    lines: impl IntoIterator<Item = (String, String, Vec<(f64, Option<f64>)>)>,
) -> Plot {
    lines.into_iter().enumerate().fold(
        Plot::new("tensions [N]", "/plots/tension"),
        |plot, (i, (path, name, values))| {
            plot.with(Series::new(
                path,
                format!("{name} [N]"),
                cable_color(i),
                values,
            ))
        },
    )
}

impl Plot {
    pub(crate) fn new(title: impl Into<String>, origin: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            origin: origin.into(),
            contents: vec!["$origin/**".into()],
            series: Vec::new(),
        }
    }

    /// The view's contents (query expressions), when not everything under its origin.
    #[must_use]
    pub(crate) fn contents<const N: usize>(mut self, contents: [&str; N]) -> Self {
        self.contents = contents.iter().map(|&c| c.to_owned()).collect();
        self
    }

    /// Adds a line.
    #[must_use]
    pub(crate) fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The view of this plot, its legend placed off the lines.
    pub(crate) fn view(&self) -> View {
        self.view_of_width(520.0)
    }

    /// [`Self::view`] for a plot half as wide (two side by side).
    pub(crate) fn half_view(&self) -> View {
        self.view_of_width(260.0)
    }

    fn view_of_width(&self, width_px: f64) -> View {
        let (corner, range) = placement(&self.series, width_px);
        let view = View::time_series(self.title.as_str())
            .origin(self.origin.as_str())
            .contents_of(&self.contents)
            .legend(corner);
        match range {
            Some(r) => view.y_range(r),
            None => view,
        }
    }

    /// The lines' names, colours and values into `cols`.
    pub(crate) fn log(&self, cols: &mut Columns) {
        for s in &self.series {
            cols.style(
                &s.path,
                &SeriesLines::new()
                    .with_names([s.name.as_str()])
                    .with_colors([Color::from_unmultiplied_rgba(
                        s.color[0], s.color[1], s.color[2], s.color[3],
                    )]),
            );
            cols.series(&s.path, s.values.iter().copied());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn placement_(series: &[Series]) -> (Corner2D, Option<[f64; 2]>) {
        placement(series, 520.0)
    }

    fn line(name: &str, f: impl Fn(f64) -> f64) -> Series {
        Series::new(
            "p",
            name,
            [0; 4],
            (0..=100).map(|k| (k as f64, Some(f(k as f64)))),
        )
    }

    /// A rising line leaves the top left free; U-shaped lines leave the bottom corners; a
    /// rising and a falling line cross every corner, and the range opens above them.
    #[test]
    fn the_legend_goes_where_the_lines_are_not() {
        let (c, r) = placement_(&[line("θ [°]", |t| -10.0 + 0.2 * t)]);
        assert_eq!(c, Corner2D::LeftTop);
        assert_eq!(r, Some([-11.0, 11.0]));
        let u = |t: f64| (t - 50.0).powi(2) / 2500.0;
        let (c, r) = placement_(&[line("a", u), line("b", |t| 0.9 * u(t))]);
        assert_eq!(c, Corner2D::RightBottom);
        assert_eq!(r, Some([-0.05, 1.05]));
        let lines = [
            line("rising", |t| t / 100.0),
            line("falling", |t| 1.0 - t / 100.0),
        ];
        let (c, r) = placement_(&lines);
        let [lo, hi] = r.unwrap();
        let (_, h) = legend_box(&lines, 520.0);
        assert_eq!(c, Corner2D::RightTop);
        assert!(hi > 1.5, "no room opened above the lines: {hi}");
        // Every value sits below the legend's box.
        assert!(
            lines
                .iter()
                .flat_map(|s| &s.values)
                .all(|&(_, v)| { (v.unwrap() - lo) / (hi - lo) < 1.0 - h })
        );
    }
}
