//! Studies built on the solvers: one pose with its physical branch ([`pose`]) and the scene's
//! path study over every δt ([`path`]), and the same study in the simulation ([`sim_path`]).

pub mod compensate;
pub mod dynamic;
pub mod interference;
pub mod map;
pub mod optimize;
pub mod path;
pub mod pose;
pub mod sim_path;

pub use compensate::{
    Compensation, CompensationRow, Method, compensation_rows, run_compensation,
    run_compensation_with,
};
pub use dynamic::{DynamicSample, DynamicStudy, run_dynamic_study};
pub use interference::{PathInterference, dynamic_interference, path_interference};
pub use map::{MapCell, MapSpec, run_map};
pub use path::{PathStudy, Track, ViaResult, run_path_study};
pub use pose::{
    Models, PoseAnswer, PoseQuery, RawPose, parasitic, solve_point, solve_pose, solve_query,
    solve_raw,
};
pub use sim_path::{SimStudy, SimTrack, run_sim_study, sim_study_poses};
