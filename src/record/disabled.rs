//! The recordings of a build without the `rerun` feature: none. Each function has the
//! signature of the real one and returns [`RecordError::NotBuilt`].

use super::RecordError;
use super::Target;
use crate::scene::Scene;
use crate::study::{DynamicStudy, MapSpec, PathStudy, SimStudy};

/// See the `rerun` build's `write_run_recording`.
pub fn write_run_recording(
    _to: &Target,
    _scene: &Scene,
    _study: &PathStudy,
    _drum: &PathStudy,
    _sim: Option<&SimStudy>,
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_dynamic_recording`.
pub fn write_dynamic_recording(
    _to: &Target,
    _scene: &Scene,
    _dynamic: &DynamicStudy,
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_map_recording`.
pub fn write_map_recording(
    _to: &Target,
    _scene: &Scene,
    _spec: &MapSpec,
    _layers: &[crate::report::Layer],
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_ringdown_recording`.
pub fn write_ringdown_recording(
    _to: &Target,
    _scene: &Scene,
    _ring: &crate::study::modes::RingDown,
    _title: &str,
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_spatial_ringdown_recording`.
pub fn write_spatial_ringdown_recording(
    _to: &Target,
    _scene: &crate::scene::SpatialScene,
    _ring: &crate::study::modes::RingDown<
        crate::study::spatial::SpatialAnswer,
        crate::sim3d::Config3,
        nalgebra::Vector3<f64>,
    >,
    _title: &str,
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_spatial_recording`.
pub fn write_spatial_recording(
    _to: &Target,
    _scene: &crate::scene::SpatialScene,
    _rows: &[crate::study::spatial::SpatialRow],
    _sim: Option<crate::model::ContactModel>,
    _angle: &str,
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_spatial_map_recording`.
pub fn write_spatial_map_recording(
    _to: &Target,
    _scene: &crate::scene::SpatialScene,
    _cells: &[crate::study::spatial::SpatialMapCell],
    _loads: (&[crate::model::Loads], crate::model::ContactModel),
    _names: (&str, &str),
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}

/// See the `rerun` build's `write_spatial_dynamic_recording`.
pub fn write_spatial_dynamic_recording(
    _to: &Target,
    _scene: &crate::scene::SpatialScene,
    _study: &crate::study::DynamicStudy3,
) -> Result<(), RecordError> {
    Err(RecordError::NotBuilt)
}
