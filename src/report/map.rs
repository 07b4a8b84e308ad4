//! `map.csv` and the map heatmaps (PNG with a colour bar and the path drawn over it).

use super::ReportError;
use crate::model::ContactModel;
use crate::scene::Scene;
use crate::solvers::capacity::CapacityLimit;
use crate::study::{MapCell, MapSpec};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The rows of `map.csv` for `cells` (no header), formatted in parallel: the bytes of each run
/// of 4096 cells, in order.
pub fn map_rows(cells: &[MapCell]) -> Vec<Vec<u8>> {
    use rayon::prelude::*;
    cells.par_chunks(4096).map(rows).collect()
}

/// `map.csv` being written. Columns `x,y,delta_t,thetan1_deg,thetan2_deg,thetam1_deg,
/// thetam2_deg,thetap1_deg,thetap2_deg,taut,stable,equilibria,theta2_minus_theta1_deg,capacity,
/// capacity_limit,interference,lowest_frequency_hz`, one row per grid point and δt (rows of
/// constant y, x growing, δt innermost). Approach 1's columns are empty in an
/// Approach 2-only map. `interference` is `none`, or the interfering pairs joined by `;`
/// (`C3×support;C1×C2`), empty without shapes or without an equilibrium;
/// `lowest_frequency_hz` the MP's lowest natural frequency there, winches locked (empty
/// without the scene's `[mechanism]`). Under the drum model
/// (`contact` = `wrap`) every column computed by Approach 1 carries the suffix `_wrap`
/// (`thetan1_wrap_deg`, `taut_wrap`, `capacity_wrap`, …), as in `results.csv`, so the file
/// says which statics model gave it.
///
/// The file is a temporary one beside the target, its header written at creation and rows
/// appended as they come ([`map_rows`]), then synced and renamed over the target: an
/// interrupted map never leaves a partial `map.csv`. [`map_csv`] makes the same bytes in
/// memory.
pub struct MapCsvFile {
    path: PathBuf,
    tmp: tempfile::NamedTempFile,
}

impl MapCsvFile {
    pub fn create(path: &Path, contact: ContactModel) -> Result<Self, ReportError> {
        let tmp =
            super::temp_beside(path, ".csv").map_err(|e| ReportError::new(path.display(), e))?;
        let mut file = Self {
            path: path.to_path_buf(),
            tmp,
        };
        file.write(&header_row(contact)?)?;
        Ok(file)
    }

    /// Appends rows.
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), ReportError> {
        use std::io::Write as _;
        self.tmp
            .write_all(bytes)
            .map_err(|e| ReportError::new(self.path.display(), e))
    }

    /// Syncs the file and renames it over its target.
    pub fn finish(self) -> Result<(), ReportError> {
        super::publish(self.tmp, &self.path).map_err(|e| ReportError::new(self.path.display(), e))
    }
}

/// The text of `map.csv` in memory (the same bytes [`MapCsvFile`] writes).
pub fn map_csv(cells: &[MapCell], contact: ContactModel) -> Result<Vec<u8>, ReportError> {
    let mut out = header_row(contact)?;
    map_rows(cells)
        .iter()
        .for_each(|c| out.extend_from_slice(c));
    Ok(out)
}

/// The header row of `map.csv` as CSV bytes.
fn header_row(contact: ContactModel) -> Result<Vec<u8>, ReportError> {
    let fail = |e: String| ReportError::new("map.csv", e);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(contact))
        .map_err(|e| fail(e.to_string()))?;
    w.into_inner().map_err(|e| fail(e.to_string()))
}

/// The header of `map.csv` for Approach 1 under `contact`.
fn header(contact: ContactModel) -> Vec<String> {
    let w = contact.suffix();
    vec![
        "x".into(),
        "y".into(),
        "delta_t".into(),
        format!("thetan1{w}_deg"),
        "thetan2_deg".into(),
        format!("thetam1{w}_deg"),
        "thetam2_deg".into(),
        format!("thetap1{w}_deg"),
        "thetap2_deg".into(),
        format!("taut{w}"),
        format!("stable{w}"),
        format!("equilibria{w}"),
        format!("theta2_minus_theta1{w}_deg"),
        format!("capacity{w}"),
        format!("capacity_limit{w}"),
        format!("interference{w}"),
        format!("lowest_frequency{w}_hz"),
    ]
}

/// The rows of `cells` (no header), the bytes the `csv` crate's serializer writes for them
/// (fields joined by `,`; numbers in the shortest form that reads back as the same double,
/// through `ryu` as the crate formats them: `20.0`, `-0.0`, `1e-7`; a missing or non-finite
/// value empty; a text field quoted only where it holds `,`, `"`, CR or LF, its quotes
/// doubled; `\n` after each row), but written straight into the buffer. Kept because it
/// passes the project's rule for hand-written code: the `csv` writer's per-field state
/// machine made the 1000 × 1000 Approach 2 map 13 % slower in wall time (20 interleaved
/// pairs, benches/README.md). A unit test compares these rows with the crate's on every
/// kind of field, text that needs quotes included.
fn rows(cells: &[MapCell]) -> Vec<u8> {
    let mut out = Vec::with_capacity(cells.len() * 200);
    let mut number = ryu::Buffer::new();
    let mut num = |out: &mut Vec<u8>, v: Option<f64>| {
        if let Some(v) = v.filter(|x| x.is_finite()) {
            out.extend_from_slice(number.format_finite(v).as_bytes());
        }
        out.push(b',');
    };
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let flag = |b: bool| if b { &b"true,"[..] } else { &b"false,"[..] };
    for c in cells {
        for v in [Some(c.p_b.x), Some(c.p_b.y), Some(c.delta_t)] {
            num(&mut out, v);
        }
        for v in [
            c.thetan1,
            c.thetan2,
            c.thetam1,
            c.thetam2,
            c.thetap1(),
            c.thetap2(),
        ] {
            num(&mut out, deg(v));
        }
        out.extend_from_slice(flag(c.taut));
        out.extend_from_slice(flag(c.stable));
        out.extend_from_slice(itoa::Buffer::new().format(c.equilibria).as_bytes());
        out.push(b',');
        num(&mut out, deg(c.theta2_minus_theta1()));
        num(&mut out, c.capacity);
        push_text(&mut out, capacity_limit(c));
        out.push(b',');
        if let Some(list) = c.interference.as_deref() {
            push_text(&mut out, &super::results::interference_cell(list));
        }
        out.push(b',');
        num(&mut out, c.lowest_frequency);
        // `num` ends every number with a comma; the row's last one ends the row.
        out.pop();
        out.push(b'\n');
    }
    out
}

/// The `capacity_limit` cell: the slack cable's name, `fold`, `unbounded`, or nothing.
fn capacity_limit(c: &MapCell) -> &str {
    match &c.capacity_limit {
        Some(CapacityLimit::Slack(name)) => name.as_str(),
        Some(CapacityLimit::Fold) => "fold",
        Some(CapacityLimit::Unbounded) => "unbounded",
        None => "",
    }
}

/// A text field as the `csv` crate writes it by default (`QuoteStyle::Necessary`, doubled
/// quotes): in quotes where it holds a comma, a quote, CR or LF.
fn push_text(out: &mut Vec<u8>, text: &str) {
    let special = |b: &u8| matches!(b, b',' | b'"' | b'\r' | b'\n');
    if !text.as_bytes().iter().any(special) {
        out.extend_from_slice(text.as_bytes());
        return;
    }
    out.push(b'"');
    for &b in text.as_bytes() {
        if b == b'"' {
            out.push(b'"');
        }
        out.push(b);
    }
    out.push(b'"');
}

/// One mapped quantity on the grid: values row by row (y growing), `None` where undefined.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// File stem and entity name (`thetap`, `capacity`, …).
    pub name: String,
    pub title: String,
    /// Colour bar label with unit.
    pub unit: String,
    pub values: Vec<Option<f64>>,
}

/// The layers drawn for the map's last δt.
pub fn map_layers(spec: &MapSpec, cells: &[MapCell]) -> Vec<Layer> {
    let nd = spec.delta_t.len();
    let d = *spec.delta_t.last().unwrap_or(&0.0);
    let at: Vec<&MapCell> = cells.iter().skip(nd - 1).step_by(nd).collect();
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let mut layers = Vec::new();
    // The drum model says so in every title; the paper's model keeps the paper's names.
    let (tag, model) = match spec.contact {
        ContactModel::Fixed => ("", "Approach 1"),
        ContactModel::Wrap => (" (drum model)", "drum model"),
    };
    if spec.approach1 {
        let physical = |c: &MapCell, v: Option<f64>| v.filter(|_| c.taut && c.stable);
        layers.push(Layer {
            name: "thetap".into(),
            title: format!(
                "parasitic inclination θp1{tag}, δt = {d} N (grey: no taut stable equilibrium)"
            ),
            unit: "θp1 [°]".into(),
            values: at.iter().map(|c| physical(c, deg(c.thetap1()))).collect(),
        });
        layers.push(Layer {
            name: "capacity".into(),
            title: format!("loop capacity{tag}: largest δt before a cable goes slack"),
            unit: "capacity [N]".into(),
            values: at.iter().map(|c| c.capacity).collect(),
        });
        layers.push(Layer {
            name: "a2_error".into(),
            title: format!("Approach 2 error θm2 − θm1{tag}, δt = {d} N"),
            unit: "θm2 − θm1 [°]".into(),
            values: at
                .iter()
                .map(|c| physical(c, deg(c.theta2_minus_theta1())))
                .collect(),
        });
        layers.push(Layer {
            name: "equilibria".into(),
            title: format!("number of equilibria ({model}), δt = {d} N"),
            unit: "equilibria".into(),
            values: at.iter().map(|c| Some(c.equilibria as f64)).collect(),
        });
        if at.iter().any(|c| c.lowest_frequency.is_some()) {
            layers.push(Layer {
                name: "frequency".into(),
                title: format!(
                    "lowest natural frequency{tag} (winches locked), δt = {d} N (grey: no taut \
                     stable equilibrium)"
                ),
                unit: "f1 [Hz]".into(),
                values: at.iter().map(|c| c.lowest_frequency).collect(),
            });
        }
        if at.iter().any(|c| c.interference.is_some()) {
            layers.push(Layer {
                name: "interference".into(),
                title: format!(
                    "cable interferences{tag} at δt = {d} N: 0 = free (grey: no equilibrium)"
                ),
                unit: "interferences".into(),
                values: at
                    .iter()
                    .map(|c| c.interference.as_ref().map(|l| l.len() as f64))
                    .collect(),
            });
        }
    } else {
        layers.push(Layer {
            name: "thetap".into(),
            title: format!("parasitic inclination θp2 (Approach 2), δt = {d} N"),
            unit: "θp2 [°]".into(),
            values: at.iter().map(|c| deg(c.thetap2())).collect(),
        });
    }
    layers
}

/// A colour from the viridis-like ramp for x ∈ [0, 1].
pub fn ramp(x: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = x.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let u = x - k as f64;
    let c = |i: usize| (STOPS[k][i] + (STOPS[k + 1][i] - STOPS[k][i]) * u) as u8;
    [c(0), c(1), c(2)]
}

/// Grey for undefined cells.
pub const UNDEFINED: [u8; 3] = [200, 200, 200];

/// The range of a layer's defined values (a unit range when they are all equal).
pub fn value_range(values: &[Option<f64>]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

/// The layer as RGB pixels, top row first (y decreasing), `nx` × `ny`.
pub fn layer_rgb(spec: &MapSpec, layer: &Layer) -> Vec<u8> {
    let [nx, ny] = spec.grid;
    let (lo, hi) = value_range(&layer.values);
    let mut rgb = Vec::with_capacity(nx * ny * 3);
    for j in (0..ny).rev() {
        for i in 0..nx {
            let c = match layer.values[j * nx + i] {
                Some(v) if v.is_finite() => ramp((v - lo) / (hi - lo)),
                _ => UNDEFINED,
            };
            rgb.extend_from_slice(&c);
        }
    }
    rgb
}

/// Writes one PNG per layer, `map_<name>.png` in `dir`.
pub fn write_map_figures(
    dir: &Path,
    scene: &Scene,
    spec: &MapSpec,
    layers: &[Layer],
) -> Result<Vec<PathBuf>, ReportError> {
    let via: Vec<(f64, f64)> = scene.path.via_b.iter().map(|v| (v.x, v.y)).collect();
    let path = (via.as_slice(), scene.path.via_names.as_slice());
    write_layer_figures(dir, spec.region, spec.grid, path, layers)
}

/// One PNG per layer over the region `[x0, x1, y0, y1]` (frame b) on an `nx` × `ny` grid, with
/// the path (x, y of its via points, and their names) drawn over it: the figures of
/// [`write_map_figures`], and of a spatial map's plane.
pub fn write_layer_figures(
    dir: &Path,
    region: [f64; 4],
    grid: [usize; 2],
    (via, via_names): (&[(f64, f64)], &[String]),
    layers: &[Layer],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = Vec::new();
    for layer in layers {
        let path = dir.join(format!("map_{}.png", layer.name));
        super::figures::png(&path, |root| {
            let (main, bar) = root.split_horizontally(super::figures::SIZE.0 - 130);
            let [x0, x1, y0, y1] = region;
            let mut c = ChartBuilder::on(&main)
                .caption(&layer.title, (super::figures::FONT, 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            c.configure_mesh()
                .disable_mesh()
                .x_desc("x [m], frame b")
                .y_desc("y [m]")
                .label_style((super::figures::FONT, 14))
                .axis_desc_style((super::figures::FONT, 16))
                .draw()?;
            let [nx, ny] = grid;
            // At most 300 × 300 drawn cells (nearest grid point).
            let (dx, dy) = (nx.min(300), ny.min(300));
            let (lo, hi) = value_range(&layer.values);
            let (wx, wy) = ((x1 - x0) / dx as f64, (y1 - y0) / dy as f64);
            let mut rects = Vec::with_capacity(dx * dy);
            for b in 0..dy {
                for a in 0..dx {
                    let i = ((a as f64 + 0.5) / dx as f64 * nx as f64) as usize;
                    let j = ((b as f64 + 0.5) / dy as f64 * ny as f64) as usize;
                    let rgb = match layer.values[j.min(ny - 1) * nx + i.min(nx - 1)] {
                        Some(v) if v.is_finite() => ramp((v - lo) / (hi - lo)),
                        _ => UNDEFINED,
                    };
                    let (xa, ya) = (x0 + a as f64 * wx, y0 + b as f64 * wy);
                    rects.push(Rectangle::new(
                        [(xa, ya), (xa + wx, ya + wy)],
                        RGBColor(rgb[0], rgb[1], rgb[2]).filled(),
                    ));
                }
            }
            c.draw_series(rects)?;
            c.draw_series(LineSeries::new(via.to_vec(), WHITE.stroke_width(4)))?;
            c.draw_series(LineSeries::new(via.to_vec(), BLACK.stroke_width(2)))?;
            for (k, v) in via.iter().enumerate() {
                c.draw_series([Text::new(
                    via_names[k].clone(),
                    (v.0 + 0.02, v.1 + 0.03),
                    (super::figures::FONT, 14).into_font(),
                )])?;
            }
            let mut cb = ChartBuilder::on(&bar)
                .margin_top(40)
                .margin_bottom(50)
                .margin_right(10)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..1.0, lo..hi)?;
            cb.configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_desc(&layer.unit)
                .label_style((super::figures::FONT, 13))
                .axis_desc_style((super::figures::FONT, 15))
                .draw()?;
            let steps = 100;
            cb.draw_series((0..steps).map(|k| {
                let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
                let rgb = ramp(a);
                Rectangle::new(
                    [(0.0, lo + (hi - lo) * a), (1.0, lo + (hi - lo) * b)],
                    RGBColor(rgb[0], rgb[1], rgb[2]).filled(),
                )
            }))?;
            Ok(())
        })?;
        out.push(path);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// One row as the `csv` crate's serializer writes it: the reference [`rows`] is checked
    /// against.
    #[derive(serde::Serialize)]
    struct Row<'a> {
        x: Option<f64>,
        y: Option<f64>,
        delta_t: Option<f64>,
        thetan1_deg: Option<f64>,
        thetan2_deg: Option<f64>,
        thetam1_deg: Option<f64>,
        thetam2_deg: Option<f64>,
        thetap1_deg: Option<f64>,
        thetap2_deg: Option<f64>,
        taut: bool,
        stable: bool,
        equilibria: usize,
        theta2_minus_theta1_deg: Option<f64>,
        capacity: Option<f64>,
        capacity_limit: &'a str,
        interference: Option<String>,
        lowest_frequency_hz: Option<f64>,
    }

    fn rows_by_csv(cells: &[MapCell]) -> Vec<u8> {
        let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
        let deg = |v: Option<f64>| finite(v.map(f64::to_degrees));
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        for c in cells {
            w.serialize(Row {
                x: finite(Some(c.p_b.x)),
                y: finite(Some(c.p_b.y)),
                delta_t: finite(Some(c.delta_t)),
                thetan1_deg: deg(c.thetan1),
                thetan2_deg: deg(c.thetan2),
                thetam1_deg: deg(c.thetam1),
                thetam2_deg: deg(c.thetam2),
                thetap1_deg: deg(c.thetap1()),
                thetap2_deg: deg(c.thetap2()),
                taut: c.taut,
                stable: c.stable,
                equilibria: c.equilibria,
                theta2_minus_theta1_deg: deg(c.theta2_minus_theta1()),
                capacity: finite(c.capacity),
                capacity_limit: capacity_limit(c),
                interference: c
                    .interference
                    .as_deref()
                    .map(super::super::results::interference_cell),
                lowest_frequency_hz: finite(c.lowest_frequency),
            })
            .unwrap();
        }
        w.into_inner().unwrap()
    }

    fn cell(k: usize) -> MapCell {
        let a = 0.1 + k as f64 * 0.37;
        MapCell {
            p_b: Vector2::new(-1.5 + 0.003 * k as f64, 0.25 - a),
            delta_t: [0.0, 20.0, -0.0, 2.5][k % 4],
            thetan1: (!k.is_multiple_of(4)).then_some(0.01 * a),
            thetan2: (!k.is_multiple_of(5)).then_some(-0.02 * a),
            thetam1: match k % 3 {
                0 => None,
                1 => Some(f64::NAN),
                _ => Some(0.011 * a),
            },
            thetam2: Some(-0.019 * a * 10f64.powi(k as i32 % 40 - 20)),
            taut: k.is_multiple_of(2),
            stable: k.is_multiple_of(3),
            equilibria: k % 11,
            capacity: (!k.is_multiple_of(6)).then_some(1e3 / a),
            capacity_limit: match k % 5 {
                0 => None,
                1 => Some(CapacityLimit::Fold),
                2 => Some(CapacityLimit::Unbounded),
                3 => Some(CapacityLimit::Slack("C1".into())),
                // A scene's cable names are free text.
                _ => Some(CapacityLimit::Slack(
                    ["a,b", "say \"hi\"", "two\nlines", "x\ry"][k % 4].into(),
                )),
            },
            interference: match k % 4 {
                0 => None,
                1 => Some(vec![]),
                2 => Some(vec!["C3×support".into(), "C1×C2".into()]),
                _ => Some(vec!["C\"1×C,2".into()]),
            },
            lowest_frequency: (!k.is_multiple_of(7)).then_some(0.9 + a),
        }
    }

    /// Every field, present, missing and not finite, numbers over forty decades (plain and
    /// exponent forms), −0, and text fields that need quotes (commas, quotes, CR, LF): the
    /// same bytes as the `csv` crate's serializer. Without the quoting, with `Display`'s
    /// numbers instead of ryu's, or with a field dropped or out of order, the comparison
    /// fails.
    #[test]
    fn rows_are_written_as_the_csv_crate_serialises_them() {
        let cells: Vec<MapCell> = (0..400).map(cell).collect();
        let ours = String::from_utf8(rows(&cells)).unwrap();
        let theirs = String::from_utf8(rows_by_csv(&cells)).unwrap();
        assert!(ours.contains("\"\""), "no doubled quote was written");
        assert!(
            ours.contains("e-") && ours.contains("e1"),
            "no exponent form was written"
        );
        assert!(ours.contains(",-0.0,"), "no negative zero was written");
        assert_eq!(ours, theirs);
    }

    /// One cell written out by hand, as the README's map.csv section says it is written.
    #[test]
    fn a_row_is_written_as_the_readme_says() {
        let c = MapCell {
            p_b: Vector2::new(-1.5, f64::INFINITY),
            delta_t: 20.0,
            thetan1: Some(std::f64::consts::FRAC_PI_2),
            thetan2: None,
            thetam1: Some(f64::NAN),
            thetam2: Some(0.0),
            taut: true,
            stable: false,
            equilibria: 2,
            capacity: Some(83.5),
            capacity_limit: Some(CapacityLimit::Slack("C,1".into())),
            interference: Some(vec![]),
            lowest_frequency: Some(1e-7),
        };
        // θn1 = 90°; θp1 = θm1 − θn1 is NaN and θp2 has no θn2: both empty.
        assert_eq!(
            String::from_utf8(rows(&[c])).unwrap(),
            "-1.5,,20.0,90.0,,,0.0,,,true,false,2,,83.5,\"C,1\",none,1e-7\n"
        );
    }
}
