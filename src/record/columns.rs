//! Column-wise logging: a recording's rows gathered entity by entity while the study is walked,
//! then sent with one `send_columns` call per entity (Rerun's columnar API) instead of one
//! `log` per entity and sample. The data are the same as row-wise logging (every row at its
//! time on the timeline, nothing where a value is missing); what is saved is the per-call
//! cost of thousands of small chunks.
//!
//! An entity's style, the components that do not change along the timeline (colours, radii,
//! a series' name, fixed labels), travels in the same chunk as its rows, on the first row only
//! and null (not logged) on the others ([`Columns::style`]): one chunk per entity instead of a
//! static chunk beside the temporal one. What a viewer shows is the same as with the style on
//! every row: Rerun joins an entity's components by latest-at, so a component logged at the
//! entity's first time holds at every later time, and its time-series view takes a series'
//! name from the first row that has one, bootstrapping a zoomed range by latest-at
//! (`re_view_time_series::series_query::collect_series_name`, 0.36). What it saves is the
//! per-chunk work of Rerun's file writer (encoding a chunk's schema, indexing it in the
//! footer: `recording.rrd` has 55 chunks instead of 90) and the bytes of a style repeated on
//! every row (a series' name was a quarter of the recording's bytes before compression).

use re_sdk_types::archetypes::{LineStrips2D, Points2D, Scalars, Transform3D};
use re_sdk_types::components::{Color, RotationAxisAngle};
use re_sdk_types::datatypes::Angle;
use re_sdk_types::{AsComponents, SerializedComponentBatch, SerializedComponentColumn};
use rerun::RecordingStream;
use rerun::external::arrow::array::{Array, ListArray};
use rerun::external::arrow::buffer::{NullBuffer, OffsetBuffer};
use rerun::external::arrow::datatypes::Field;
use rerun::log::TimeColumn;
use std::collections::{BTreeMap, HashMap};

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

/// Labelled line strips of one entity: one strip per row, with its colour and label.
#[derive(Default)]
struct StripRows {
    times: Vec<f64>,
    strips: Vec<Vec<[f32; 2]>>,
    colors: Vec<Color>,
    labels: Vec<String>,
}

/// Planar poses of one entity: times, translations and rotations about z [m, rad].
type PoseRows = (Vec<f64>, Vec<[f32; 3]>, Vec<f32>);

/// Rows gathered per entity path.
#[derive(Default)]
pub(crate) struct Columns {
    scalars: Table<(Vec<f64>, Vec<f64>)>,
    strips: Table<StripRows>,
    points: Table<(Vec<f64>, Vec<[f32; 2]>)>,
    poses: Table<PoseRows>,
    styles: BTreeMap<String, Vec<SerializedComponentBatch>>,
}

/// The rows of each entity path, found by one hash of the path per sample (a `BTreeMap` of
/// paths compared a dozen strings per sample, a fifth of the recording's calling thread), and
/// handed out sorted by path, the order the chunks are sent in.
struct Table<T> {
    index: HashMap<String, usize>,
    rows: Vec<(String, T)>,
}

impl<T> Default for Table<T> {
    fn default() -> Self {
        Self {
            index: HashMap::new(),
            rows: Vec::new(),
        }
    }
}

impl<T: Default> Table<T> {
    /// The rows of `path`, created on first use.
    fn rows(&mut self, path: &str) -> &mut T {
        let k = match self.index.get(path) {
            Some(&k) => k,
            None => {
                self.index.insert(path.to_owned(), self.rows.len());
                self.rows.push((path.to_owned(), T::default()));
                self.rows.len() - 1
            }
        };
        &mut self.rows[k].1
    }

    /// Every path's rows, sorted by path.
    fn sorted(self) -> Vec<(String, T)> {
        let mut rows = self.rows;
        rows.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        rows
    }
}

/// `batch` on the first of `rows` rows and null on the others: a column in which the style
/// is logged once, at the entity's first time (an empty list instead of null would log "no
/// value" on every later row).
fn on_first_row(batch: &SerializedComponentBatch, rows: usize) -> SerializedComponentColumn {
    let field = Field::new_list_field(batch.array.data_type().clone(), true);
    let lengths = (0..rows).map(|k| if k == 0 { batch.array.len() } else { 0 });
    let logged = (0..rows).map(|k| k == 0);
    let list = ListArray::new(
        field.into(),
        OffsetBuffer::from_lengths(lengths),
        batch.array.clone(),
        Some(NullBuffer::from_iter(logged)),
    );
    SerializedComponentColumn::new(list, batch.descriptor.clone())
}

impl Columns {
    /// The style of the entity at `path`: components of an archetype (`update_fields()` with
    /// the style's fields) that hold at every time. They are sent with the entity's rows, on
    /// the first ([`Self::send`]); an entity that gets no rows is not sent at all. A style
    /// names none of the components its rows carry.
    pub fn style(&mut self, path: &str, style: &impl AsComponents) {
        self.styles
            .entry(path.to_owned())
            .or_default()
            .extend(style.as_serialized_batches());
    }

    /// The style columns of `path` for `n` rows (none without a style).
    fn style_columns(
        styles: &mut BTreeMap<String, Vec<SerializedComponentBatch>>,
        path: &str,
        n: usize,
    ) -> Vec<SerializedComponentColumn> {
        styles
            .remove(path)
            .unwrap_or_default()
            .iter()
            .map(|b| on_first_row(b, n))
            .collect()
    }

    /// A whole series at once: `(t, value)` rows, the missing and non-finite values left out;
    /// the path is looked up once. A series without a single value is not created.
    pub fn series(&mut self, path: &str, rows: impl IntoIterator<Item = (f64, Option<f64>)>) {
        let (times, values): (Vec<f64>, Vec<f64>) = rows
            .into_iter()
            .filter_map(|(t, value)| Some((t, value.filter(|v| v.is_finite())?)))
            .unzip();
        if !times.is_empty() {
            let (all_times, all_values) = self.scalars.rows(path);
            all_times.extend(times);
            all_values.extend(values);
        }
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
        let r = self.strips.rows(path);
        r.times.push(t);
        r.strips.push(strip);
        r.colors.push(color);
        r.labels.push(label);
    }

    /// One point at time `t`, styled by the entity's static components.
    pub fn point(&mut self, path: &str, t: f64, at: [f32; 2]) {
        let (times, points) = self.points.rows(path);
        times.push(t);
        points.push(at);
    }

    /// The pose of the entity's own frame in its parent's at time `t`: the origin at `at`, the
    /// axes turned by `angle` about z [m, rad]. Rerun applies it to the entity's geometry and
    /// to its children's (a `Transform3D`: translation and axis–angle rotation).
    pub fn pose(&mut self, path: &str, t: f64, at: [f32; 2], angle: f64) {
        let (times, translations, angles) = self.poses.rows(path);
        times.push(t);
        translations.push([at[0], at[1], 0.0]);
        angles.push(angle as f32);
    }

    /// Sends every entity's rows on `timeline` with its style, one `send_columns` call (one
    /// chunk) per entity.
    pub fn send(
        mut self,
        rec: &RecordingStream,
        timeline: Timeline,
    ) -> rerun::RecordingStreamResult<()> {
        let styles = &mut self.styles;
        for (path, (times, values)) in self.scalars.sorted() {
            let ones = vec![1; times.len()];
            let style = Self::style_columns(styles, &path, times.len());
            let data = Scalars::update_fields()
                .with_scalars(values)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&times)], data.chain(style))?;
        }
        for (path, r) in self.strips.sorted() {
            let ones = vec![1; r.times.len()];
            let style = Self::style_columns(styles, &path, r.times.len());
            let data = LineStrips2D::update_fields()
                .with_strips(r.strips)
                .with_colors(r.colors)
                .with_labels(r.labels)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&r.times)], data.chain(style))?;
        }
        for (path, (times, points)) in self.points.sorted() {
            let ones = vec![1; times.len()];
            let style = Self::style_columns(styles, &path, times.len());
            let data = Points2D::update_fields()
                .with_positions(points)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&times)], data.chain(style))?;
        }
        for (path, (times, translations, angles)) in self.poses.sorted() {
            let ones = vec![1; times.len()];
            let style = Self::style_columns(styles, &path, times.len());
            let rotations = angles
                .iter()
                .map(|&a| RotationAxisAngle::new([0.0, 0.0, 1.0], Angle::from_radians(a)));
            let data = Transform3D::update_fields()
                .with_many_translation(translations)
                .with_many_rotation_axis_angle(rotations)
                .columns(ones)?;
            rec.send_columns(path, [timeline.column(&times)], data.chain(style))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use re_sdk_types::archetypes::SeriesLines;

    /// The style is the whole batch on row 0, and every later row is null, i.e. not logged, so
    /// that latest-at finds row 0's value at every time. A style repeated on every row fails
    /// the null count and an empty list on later rows fails the validity check.
    #[test]
    fn a_style_is_logged_on_the_first_row_and_absent_on_the_others() {
        let style = SeriesLines::new().with_names(["θ Approach 1 [°]"]);
        let batch = &style.as_serialized_batches()[0];
        let column = on_first_row(batch, 4);
        let list = &column.list_array;
        assert_eq!(list.len(), 4);
        assert!(list.is_valid(0));
        assert_eq!(list.value(0).as_ref(), batch.array.as_ref());
        assert_eq!(list.null_count(), 3);
        assert!((1..4).all(|k| list.is_null(k) && list.value_length(k) == 0));
        assert_eq!(column.descriptor, batch.descriptor);
        // One row: the style alone, no nulls. No rows: an empty column, not one row.
        let one = on_first_row(batch, 1).list_array;
        assert_eq!((one.len(), one.null_count()), (1, 0));
        assert_eq!(on_first_row(batch, 0).list_array.len(), 0);
    }
}
