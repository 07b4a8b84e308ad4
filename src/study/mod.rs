//! Studies built on the solvers and the simulation:
//!
//! - [`pose`]: one pose with its physical branch, for a statics model ([`Models`]);
//! - [`points`]: many poses at once (`cableloop solve`), and the simulation settling them;
//! - [`path`]: the scene's path study over every δt; [`sim_path`]: the same in the simulation;
//! - [`dynamic`]: the dynamic run with the matching statics beside it, in either dimension;
//! - [`interference`]: the interference of a run or a dynamic run, checked once;
//! - [`modes`]: the MP's natural frequencies at a pose, and the simulation released from a
//!   mode;
//! - [`map`]: workspace maps; [`optimize`]: design optimisation; [`compensate`]: model-based
//!   compensation run in the simulation;
//! - [`held`]: poses held by the winches (determined and redundant robots): tension
//!   distribution, the winch lengths it sets, and the rest under each load.

pub mod compensate;
pub mod dynamic;
pub mod held;
pub mod interference;
pub mod map;
pub mod modes;
pub mod optimize;
pub mod path;
pub mod points;
pub mod pose;
pub mod sim_path;
pub mod spatial;

pub use compensate::{
    Compensated, Compensation, CompensationRow, Method, Status, compensation_rows,
    run_compensation, run_compensation_with,
};
pub use dynamic::{DynamicSample, DynamicStudy, DynamicStudy3, Simulated, run_dynamic_study};
pub use interference::{PathInterference, dynamic_interference, path_interference};
pub use map::{MapCell, MapSpec, run_map, run_map_batches};
pub use path::{PathStudy, Track, ViaResult, run_path_study};
pub use points::{PointAnswer, settle_points, solve_points};
pub use pose::{
    Models, PoseAnswer, PoseQuery, RawPose, parasitic, solve_point, solve_pose, solve_query,
    solve_raw,
};
pub use sim_path::{SimStudy, SimTrack, run_sim_study, sim_study_poses};
