//! Output files, every one written atomically ([`write_atomic`]):
//!
//! - `results`: `results.csv` of `cableloop run`;
//! - `summary`: `summary.json` and `summary.md`;
//! - `solve_json`: the JSON lines of `cableloop solve`; `modes`: those of `cableloop modes`;
//! - `dynamic`: `dynamic.csv` of `cableloop simulate`; `ringdown`: `ringdown.csv` of its
//!   `--release-from`;
//! - `map`: `map.csv` and the map heatmaps;
//! - `compensation`, `optimize`: the files of `cableloop compensate` and `optimize`;
//! - `figures`: the paper's Figs. 4–6 and the poses (plotters); [`sketch`]: the robot's
//!   drawing geometry, shared with the recordings;
//! - `warnings`: what the commands say on stderr about interference;
//! - [`ReportError`]: an output that could not be made.

mod atomic;
mod compensation;
mod dynamic;
mod error;
mod figures;
mod held_json;
mod held_map;
mod held_results;
mod map;
mod modes;
mod optimize;
mod results;
mod ringdown;
pub mod sketch;
mod solve_json;
mod spatial_dynamic;
mod spatial_json;
mod spatial_map;
mod spatial_results;
mod summary;
mod warnings;

pub use atomic::{make_dir, publish, temp_beside, write_atomic, write_file};
pub use compensation::{compensation_csv, compensation_table, write_compensation_figure};
pub use dynamic::dynamic_csv;
pub use error::ReportError;
pub use figures::write_figures;
pub use held_json::held_point_lines;
pub use held_map::held_map_csv;
pub use held_results::{held_results_csv, write_held_figure};
pub use map::{
    Layer, MapCsvFile, UNDEFINED, layer_rgb, map_csv, map_layers, map_rows, ramp, value_range,
    write_layer_figures, write_map_figures,
};
pub use modes::{mode_json, spatial_mode_json};
pub use optimize::{
    optimize_csv, optimize_table, optimize_trace_csv, optimized_toml, write_optimize_figures,
};
pub use results::results_csv;
pub use ringdown::{ringdown_csv, spatial_ringdown_csv};
pub use solve_json::{point_lines, query_json};
pub use spatial_dynamic::spatial_dynamic_csv;
pub use spatial_json::spatial_point_lines;
pub use spatial_map::spatial_map_csv;
pub use spatial_results::spatial_results_csv;
pub use summary::{
    SimPathRow, SimPose, SimSummary, Summary, summary, summary_json, summary_markdown,
};
pub use warnings::{dynamic_interference_warning, path_interference_warnings};

/// A CSV cell: the number in Rust's shortest round-trip form, empty for `None` or a
/// non-finite value (no NaN is ever written).
pub(crate) fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map(|x| x.to_string())
        .unwrap_or_default()
}

/// A `slack` cell: the names of the cables whose tension is not positive, `;`-separated.
pub(crate) fn slack_cell<'a>(tensions: &[f64], names: impl IntoIterator<Item = &'a str>) -> String {
    let slack: Vec<&str> = tensions
        .iter()
        .zip(names)
        .filter(|(t, _)| **t <= 0.0)
        .map(|(_, n)| n)
        .collect();
    slack.join(";")
}

/// Radians to degrees, keeping `None` as `None`.
pub(crate) fn deg(v: Option<f64>) -> Option<f64> {
    v.map(f64::to_degrees)
}
