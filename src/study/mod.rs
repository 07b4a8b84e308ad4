//! Studies built on the solvers: one pose with its physical branch ([`pose`]) and the scene's
//! path study over every δt ([`path`]).

pub mod path;
pub mod pose;

pub use path::{PathStudy, Track, ViaResult, run_path_study};
pub use pose::{
    PoseAnswer, PoseQuery, RawPose, parasitic, solve_point, solve_pose, solve_query, solve_raw,
};
