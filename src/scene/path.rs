//! The path's rules: at least two via points, finite, consecutive ones distinct; a name for
//! each; at least two samples.

use super::SceneError;
use super::check::{GEOMETRY_TOL, fail, point};
use super::file::PathFile;
use crate::model::Path;
use nalgebra::Vector2;

/// The path of a scene file.
pub(super) fn path(raw: &PathFile) -> Result<Path, SceneError> {
    let via = &raw.via;
    if via.len() < 2 {
        return fail(
            "path.via",
            format!("needs at least 2 via points, got {}", via.len()),
        );
    }
    let mut via_b: Vec<Vector2<f64>> = Vec::with_capacity(via.len());
    for (k, v) in via.iter().enumerate() {
        let p = point(&format!("path.via[{k}]"), *v)?;
        if let Some(prev) = via_b.last()
            && (p - prev).norm() <= GEOMETRY_TOL
        {
            return fail(
                format!("path.via[{k}]"),
                format!(
                    "repeats the previous via point path.via[{}] (a zero-length segment)",
                    k - 1
                ),
            );
        }
        via_b.push(p);
    }
    let via_names = match &raw.via_names {
        Some(names) if names.len() != via.len() => {
            return fail(
                "path.via_names",
                format!("has {} names for {} via points", names.len(), via.len()),
            );
        }
        Some(names) => names.clone(),
        None => (1..=via.len()).map(|k| format!("V{k}")).collect(),
    };
    if raw.samples < 2 {
        return fail("path.samples", format!("must be >= 2, got {}", raw.samples));
    }

    Ok(Path {
        via_b,
        via_names,
        samples: raw.samples,
    })
}
