//! Column-wise logging: a recording's rows gathered entity by entity while the study is walked,
//! then sent with one `send_columns` call per entity (Rerun's columnar API) instead of one
//! `log` per entity and sample. The data are the same as row-wise logging (every row at its
//! time on the timeline, nothing where a value is missing); what is saved is the per-call
//! cost of thousands of small chunks.
//!
//! An entity's style, the components that do not change along the timeline (colours, radii,
//! a series' name, fixed labels), travels in the same chunk as its rows, repeated on each row
//! ([`Columns::style`]): one chunk per entity instead of a static chunk beside the temporal
//! one. What a viewer shows is the same (a style on every row is the style at every time); what
//! it saves is the per-chunk work of Rerun's file writer (encoding a chunk's schema, indexing it
//! in the footer): `recording.rrd` has 55 chunks instead of 90.

use re_sdk_types::archetypes::{Arrows2D, LineStrips2D, Points2D, Scalars};
use re_sdk_types::components::Color;
use re_sdk_types::{AsComponents, SerializedComponentBatch, SerializedComponentColumn};
use rerun::RecordingStream;
use rerun::external::arrow::compute::concat;
use rerun::log::TimeColumn;
use std::collections::BTreeMap;

/// The timeline the rows are indexed on.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Timeline {
    /// A sequence (the sample number along the path), `path`.
    Sequence(&'static str),
    /// A duration in seconds (simulated time), `sim_time`.
    Seconds(&'static str),
}

impl Timeline {
    fn column(self, times: &[f64]) -> TimeColumn {
        match self {
            Self::Sequence(name) => TimeColumn::new_sequence(name, times.iter().map(|&t| t as i64)),
            Self::Seconds(name) => TimeColumn::new_duration_secs(name, times.iter().copied()),
        }
    }
}

/// Line strips of one entity: the strips of each row, and optionally one colour and one label
/// per row (one strip per row then).
#[derive(Default)]
struct StripRows {
    times: Vec<f64>,
    strips: Vec<Vec<[f32; 2]>>,
    lengths: Vec<usize>,
    colors: Vec<Color>,
    labels: Vec<String>,
}

/// Arrows of one entity: times, origins and vectors.
type ArrowRows = (Vec<f64>, Vec<[f32; 2]>, Vec<[f32; 2]>);

/// Rows gathered per entity path.
#[derive(Default)]
pub(crate) struct Columns {
    scalars: BTreeMap<String, (Vec<f64>, Vec<f64>)>,
    strips: BTreeMap<String, StripRows>,
    points: BTreeMap<String, (Vec<f64>, Vec<[f32; 2]>)>,
    arrows: BTreeMap<String, ArrowRows>,
    styles: BTreeMap<String, Vec<SerializedComponentBatch>>,
}

/// The rows of `path` in `map`, created on first use.
fn rows<'a, T: Default>(map: &'a mut BTreeMap<String, T>, path: &str) -> &'a mut T {
    if !map.contains_key(path) {
        map.insert(path.to_owned(), T::default());
    }
    map.get_mut(path).expect("inserted above")
}

/// `batch` on each of `rows` rows: a column whose every row holds the whole batch.
fn repeated(
    batch: &SerializedComponentBatch,
    rows: usize,
) -> Result<SerializedComponentColumn, re_sdk_types::SerializationError> {
    let values = concat(&vec![batch.array.as_ref(); rows])?;
    SerializedComponentBatch::new(values, batch.descriptor.clone())
        .partitioned(std::iter::repeat_n(batch.array.len(), rows))
}

impl Columns {
    /// The style of the entity at `path`: components of an archetype (`update_fields()` with
    /// the style's fields) that hold at every time. They are sent with the entity's rows,
    /// repeated on each ([`Self::send`]); an entity that gets no rows is not sent at all. A
    /// style names none of the components its rows carry.
    pub fn style(&mut self, path: &str, style: &impl AsComponents) {
        rows(&mut self.styles, path).extend(style.as_serialized_batches());
    }

    /// The style columns of `path` for `n` rows (none without a style).
    fn style_columns(
        styles: &mut BTreeMap<String, Vec<SerializedComponentBatch>>,
        path: &str,
        n: usize,
    ) -> Result<Vec<SerializedComponentColumn>, re_sdk_types::SerializationError> {
        styles
            .remove(path)
            .unwrap_or_default()
            .iter()
            .map(|b| repeated(b, n))
            .collect()
    }

    /// A scalar at time `t`; nothing when `value` is missing or not finite.
    pub fn scalar(&mut self, path: &str, t: f64, value: Option<f64>) {
        if let Some(v) = value.filter(|v| v.is_finite()) {
            let (times, values) = rows(&mut self.scalars, path);
            times.push(t);
            values.push(v);
        }
    }

    /// Line strips at time `t`, styled by the entity's static components.
    pub fn strips(&mut self, path: &str, t: f64, strips: Vec<Vec<[f32; 2]>>) {
        let r = rows(&mut self.strips, path);
        r.times.push(t);
        r.lengths.push(strips.len());
        r.strips.extend(strips);
    }

    /// One line strip at time `t` with its own colour and label.
    pub fn labelled_strip(
        &mut self,
        path: &str,
        t: f64,
        strip: Vec<[f32; 2]>,
        color: Color,
        label: String,
    ) {
        let r = rows(&mut self.strips, path);
        r.times.push(t);
        r.lengths.push(1);
        r.strips.push(strip);
        r.colors.push(color);
        r.labels.push(label);
    }

    /// One point at time `t`, styled by the entity's static components.
    pub fn point(&mut self, path: &str, t: f64, at: [f32; 2]) {
        let (times, points) = rows(&mut self.points, path);
        times.push(t);
        points.push(at);
    }

    /// One arrow at time `t`, styled by the entity's static components.
    pub fn arrow(&mut self, path: &str, t: f64, origin: [f32; 2], vector: [f32; 2]) {
        let (times, origins, vectors) = rows(&mut self.arrows, path);
        times.push(t);
        origins.push(origin);
        vectors.push(vector);
    }

    /// Sends every entity's rows on `timeline` with its style, one `send_columns` call (one
    /// chunk) per entity.
    pub fn send(
        mut self,
        rec: &RecordingStream,
        timeline: Timeline,
    ) -> rerun::RecordingStreamResult<()> {
        let styles = &mut self.styles;
        for (path, (times, values)) in self.scalars {
            let ones = vec![1; times.len()];
            let style = Self::style_columns(styles, &path, times.len())?;
            let data = Scalars::update_fields()
                .with_scalars(values)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&times)], data.chain(style))?;
        }
        for (path, r) in self.strips {
            let mut strips = LineStrips2D::update_fields().with_strips(r.strips);
            if !r.colors.is_empty() {
                strips = strips.with_colors(r.colors).with_labels(r.labels);
            }
            let style = Self::style_columns(styles, &path, r.times.len())?;
            let data = strips.columns(r.lengths)?;
            rec.send_columns(path, [timeline.column(&r.times)], data.chain(style))?;
        }
        for (path, (times, points)) in self.points {
            let ones = vec![1; times.len()];
            let style = Self::style_columns(styles, &path, times.len())?;
            let data = Points2D::update_fields()
                .with_positions(points)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&times)], data.chain(style))?;
        }
        for (path, (times, origins, vectors)) in self.arrows {
            let ones = vec![1; times.len()];
            let style = Self::style_columns(styles, &path, times.len())?;
            let data = Arrows2D::update_fields()
                .with_origins(origins)
                .with_vectors(vectors)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&times)], data.chain(style))?;
        }
        Ok(())
    }
}
