//! Output files: `results.csv`, `summary.json`, `summary.md` and the JSON lines of
//! `cableloop solve`. Every file is written atomically ([`write_atomic`]).

mod atomic;
mod compensation;
mod dynamic;
mod figures;
mod map;
mod optimize;
mod results;
pub mod sketch;
mod solve_json;
mod summary;

pub use atomic::{publish, temp_beside, write_atomic};
pub use compensation::{
    compensation_csv, compensation_table, status as compensation_status, write_compensation_figure,
};
pub use dynamic::dynamic_csv;
pub use figures::write_figures;
pub use map::{Layer, layer_rgb, map_layers, ramp, value_range, write_map_csv, write_map_figures};
pub use optimize::{
    optimize_csv, optimize_table, optimize_trace_csv, optimized_toml, write_optimize_figures,
};
pub use results::results_csv;
pub use solve_json::{point_lines, query_json};
pub use summary::{SimPathRow, SimPose, SimSummary, Summary, summary, summary_markdown};

/// A CSV cell: the number in Rust's shortest round-trip form, empty for `None` or a
/// non-finite value (no NaN is ever written).
pub(crate) fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map(|x| x.to_string())
        .unwrap_or_default()
}

/// Radians to degrees, keeping `None` as `None`.
pub(crate) fn deg(v: Option<f64>) -> Option<f64> {
    v.map(f64::to_degrees)
}
