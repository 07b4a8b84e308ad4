//! `map.csv` and the map heatmaps (PNG with a colour bar and the path drawn over it).

use super::ReportError;
use crate::model::ContactModel;
use crate::scene::Scene;
use crate::solvers::capacity::CapacityLimit;
use crate::study::{MapCell, MapSpec};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The rows of `map.csv` for `cells` (no header), formatted in parallel: the bytes of each
/// run of 4096 cells, in order, written one after the other (not joined into one buffer,
/// which was one more copy of every byte).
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
/// The file is a temporary one beside the target, its header written at creation, rows
/// appended as they come ([`map_rows`]) and written past the page cache in whole 4 MiB
/// buffers ([`super::direct`]; through the page cache, handed to the disk every 32 MB, where
/// the file system refuses that), then synced and renamed over the target — an interrupted map
/// never leaves a partial `map.csv`. [`map_csv`] makes the same bytes in memory.
pub struct MapCsvFile {
    path: std::path::PathBuf,
    tmp: tempfile::NamedTempFile,
    out: super::direct::BlockWriter,
    unsynced: usize,
}

impl MapCsvFile {
    /// Bytes written through the page cache between two hand-overs to the disk (where the
    /// file system refuses `O_DIRECT`, [`super::direct`]).
    const SYNC_EVERY: usize = 32 << 20;

    pub fn create(path: &Path, contact: ContactModel) -> Result<Self, ReportError> {
        let fail = |e: String| ReportError::new(path.display(), e);
        let tmp = super::temp_beside(path, ".csv").map_err(|e| fail(e.to_string()))?;
        let header = header_row(contact).map_err(|e| fail(e.to_string()))?;
        let mut file = Self {
            path: path.to_path_buf(),
            out: super::direct::BlockWriter::new(tmp.as_file()),
            tmp,
            unsynced: 0,
        };
        file.write(&header)?;
        Ok(file)
    }

    /// Appends rows.
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), ReportError> {
        let fail = |e: std::io::Error| ReportError::new(self.path.display(), e.to_string());
        self.out
            .write(self.tmp.as_file_mut(), bytes)
            .map_err(fail)?;
        if !self.out.is_direct() {
            self.unsynced += bytes.len();
            if self.unsynced >= Self::SYNC_EVERY {
                self.tmp.as_file().sync_data().map_err(fail)?;
                self.unsynced = 0;
            }
        }
        Ok(())
    }

    /// Writes the last bytes, syncs and renames the file over its target.
    pub fn finish(mut self) -> Result<(), ReportError> {
        let path = self.path;
        let fail = |e: std::io::Error| ReportError::new(path.display(), e.to_string());
        self.out.finish(self.tmp.as_file_mut()).map_err(fail)?;
        super::publish(self.tmp, &path).map_err(|e| ReportError::new(path.display(), e))
    }
}

/// The text of `map.csv` in memory (the same bytes [`MapCsvFile`] writes).
pub fn map_csv(cells: &[MapCell], contact: ContactModel) -> Result<Vec<u8>, ReportError> {
    let mut out = header_row(contact).map_err(|e| ReportError::new("map.csv", e))?;
    map_rows(cells)
        .iter()
        .for_each(|c| out.extend_from_slice(c));
    Ok(out)
}

/// The header row of `map.csv` as CSV bytes.
fn header_row(contact: ContactModel) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(contact)).map_err(|e| e.to_string())?;
    w.into_inner().map_err(|e| e.to_string())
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

/// The rows of `cells`, written as the `csv` crate writes them (fields joined by `,`, a field
/// quoted only where it holds `,`, `"`, CR or LF, with its quotes doubled; `\n` after each
/// row) but straight into the buffer: every field but two is a number, a flag or a count,
/// which never needs quotes, and the `csv` writer's per-field state machine and scan for
/// special bytes were 10 % of an Approach 2 map's instructions. The two text fields (a
/// cable's name, the interfering pairs) go through [`push_text`]; a unit test compares the
/// rows with the `csv` crate's on names that need quoting.
fn rows(cells: &[MapCell]) -> Vec<u8> {
    let mut out = Vec::with_capacity(cells.len() * 200);
    let num = |out: &mut Vec<u8>, v: Option<f64>| {
        push_value(out, v);
        out.push(b',');
    };
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let flag = |b: bool| if b { &b"true,"[..] } else { &b"false,"[..] };
    let (mut x, mut y, mut delta_t) = (
        Repeated::default(),
        Repeated::default(),
        Repeated::default(),
    );
    for c in cells {
        x.push(&mut out, c.p_b.x);
        y.push(&mut out, c.p_b.y);
        delta_t.push(&mut out, c.delta_t);
        for v in [
            deg(c.thetan1),
            deg(c.thetan2),
            deg(c.thetam1),
            deg(c.thetam2),
            deg(c.thetap1()),
            deg(c.thetap2()),
        ] {
            num(&mut out, v);
        }
        out.extend_from_slice(flag(c.taut));
        out.extend_from_slice(flag(c.stable));
        push_count(&mut out, c.equilibria);
        out.push(b',');
        num(&mut out, deg(c.theta2_minus_theta1()));
        num(&mut out, c.capacity);
        let limit = match &c.capacity_limit {
            Some(CapacityLimit::Slack(name)) => name.as_str(),
            Some(CapacityLimit::Fold) => "fold",
            Some(CapacityLimit::Unbounded) => "unbounded",
            None => "",
        };
        push_text(&mut out, limit);
        out.push(b',');
        if let Some(list) = c.interference.as_deref() {
            push_text(&mut out, &super::results::interference_cell(list));
        }
        out.push(b',');
        push_value(&mut out, c.lowest_frequency);
        out.push(b'\n');
    }
    out
}

/// A number of `map.csv`: through ryu, written as `Display` writes it (`decimal`); nothing
/// when it is missing or not finite.
fn push_value(out: &mut Vec<u8>, v: Option<f64>) {
    if let Some(v) = v.filter(|x| x.is_finite()) {
        super::decimal::push_display(out, v);
    }
}

/// One of the grid's columns (x, y, δt) as [`rows`] writes it, with the text of its last
/// value: in map order y and δt stay the same along a grid row and x along a point's δt, so
/// a value is formatted once per change instead of once per cell. The text is reused only
/// for the same bits, so the bytes are those of formatting every cell.
#[derive(Default)]
struct Repeated {
    bits: Option<u64>,
    text: Vec<u8>,
}

impl Repeated {
    /// `v` and the comma after it; nothing before the comma when `v` is not finite.
    fn push(&mut self, out: &mut Vec<u8>, v: f64) {
        if self.bits != Some(v.to_bits()) {
            self.text.clear();
            push_value(&mut self.text, Some(v));
            self.bits = Some(v.to_bits());
        }
        out.extend_from_slice(&self.text);
        out.push(b',');
    }
}

/// `n` in decimal.
fn push_count(out: &mut Vec<u8>, n: usize) {
    use std::io::Write as _;
    // Writing to a `Vec` cannot fail.
    let _ = write!(out, "{n}");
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

    /// The rows as the `csv` crate writes them, field by field: the reference [`rows`] is
    /// checked against.
    fn rows_by_csv(cells: &[MapCell]) -> Vec<u8> {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let text = |v: Option<f64>| {
            v.filter(|x| x.is_finite())
                .map(|v| format!("{v}"))
                .unwrap_or_default()
        };
        let deg = |v: Option<f64>| v.map(f64::to_degrees);
        for c in cells {
            let limit = match &c.capacity_limit {
                Some(CapacityLimit::Slack(name)) => name.clone(),
                Some(CapacityLimit::Fold) => "fold".into(),
                Some(CapacityLimit::Unbounded) => "unbounded".into(),
                None => String::new(),
            };
            let record = [
                text(Some(c.p_b.x)),
                text(Some(c.p_b.y)),
                text(Some(c.delta_t)),
                text(deg(c.thetan1)),
                text(deg(c.thetan2)),
                text(deg(c.thetam1)),
                text(deg(c.thetam2)),
                text(deg(c.thetap1())),
                text(deg(c.thetap2())),
                c.taut.to_string(),
                c.stable.to_string(),
                c.equilibria.to_string(),
                text(deg(c.theta2_minus_theta1())),
                text(c.capacity),
                limit,
                c.interference
                    .as_deref()
                    .map(super::super::results::interference_cell)
                    .unwrap_or_default(),
                text(c.lowest_frequency),
            ];
            w.write_record(&record).unwrap();
        }
        w.into_inner().unwrap()
    }

    fn cell(k: usize) -> MapCell {
        let a = 0.1 + k as f64 * 0.37;
        MapCell {
            p_b: Vector2::new(-1.5 + 0.003 * k as f64, 0.25 - a),
            delta_t: [0.0, 20.0, 2.5][k % 3],
            thetan1: (!k.is_multiple_of(4)).then_some(0.01 * a),
            thetan2: (!k.is_multiple_of(5)).then_some(-0.02 * a),
            thetam1: (!k.is_multiple_of(3)).then_some(0.011 * a),
            thetam2: Some(-0.019 * a),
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

    /// Cells in map order (y constant along a grid row, δt innermost), where the grid's
    /// columns repeat from one cell to the next and change at every row and point: the same
    /// bytes as the `csv` crate's. Reusing a column's text past a change (or formatting a
    /// repeat differently) fails the comparison, and so does a text kept for an equal value
    /// of other bits: δt = −0 follows δt = 0, which `Display` writes "-0" and "0".
    #[test]
    fn repeated_grid_columns_are_written_as_every_cell_is() {
        let mut cells = Vec::new();
        for j in 0..4 {
            for i in 0..5 {
                for (d, delta_t) in [20.0, 0.0, -0.0].into_iter().enumerate() {
                    let mut c = cell(cells.len());
                    c.p_b = Vector2::new(-1.5 + 0.1 * i as f64, 0.3 + 0.7 * j as f64);
                    c.delta_t = delta_t;
                    // A non-finite coordinate is written empty, and the next finite one again.
                    if (i, j, d) == (2, 1, 1) {
                        c.p_b.x = f64::NAN;
                    }
                    cells.push(c);
                }
            }
        }
        let ours = String::from_utf8(rows(&cells)).unwrap();
        assert!(ours.lines().any(|l| l.starts_with(",1,0,")));
        assert!(ours.lines().any(|l| l.contains(",-0,")));
        assert_eq!(ours, String::from_utf8(rows_by_csv(&cells)).unwrap());
    }

    /// Every field, present and missing, and text fields that need quotes (commas, quotes,
    /// CR, LF): the same bytes as the `csv` crate's. Without the quoting, or with a field
    /// dropped or out of order, the comparison fails.
    #[test]
    fn rows_are_written_as_the_csv_crate_writes_them() {
        let cells: Vec<MapCell> = (0..400).map(cell).collect();
        let ours = rows(&cells);
        let theirs = rows_by_csv(&cells);
        assert!(
            ours.windows(2).any(|w| w == b"\"\""),
            "no doubled quote was written"
        );
        assert_eq!(
            String::from_utf8(ours).unwrap(),
            String::from_utf8(theirs).unwrap()
        );
    }
}
