//! The parry leaf of the interference rules, written once for both dimensions: this file is
//! compiled twice, as `interference::segment` with parry2d and as `interference::space::segment`
//! with parry3d; its parent names the dimension (`DIM`) and brings in its parry crate's `Pose`,
//! `query`, `Segment` and `Shape` and its `to_glam` conversion.

use super::{DIM, Placed, Pose, Segment, Shape, query, to_glam};
use nalgebra::SVector;

/// A part's shape placed in frame b.
pub(super) struct At<'a>(pub &'a dyn Shape, pub Pose);

impl Placed<DIM> for At<'_> {
    fn distance(&self, a: &SVector<f64, DIM>, b: &SVector<f64, DIM>) -> f64 {
        let seg = Segment::new(to_glam(a), to_glam(b));
        query::distance(&Pose::IDENTITY, &seg, &self.1, self.0)
            .map_or(f64::INFINITY, |d| d.distance)
    }
    fn entered(&self, a: &SVector<f64, DIM>, b: &SVector<f64, DIM>) -> bool {
        let seg = Segment::new(to_glam(a), to_glam(b));
        query::intersection_test(&Pose::IDENTITY, &seg, &self.1, self.0)
            .is_ok_and(|x| x.intersecting)
    }
}

/// Distance between the segments [a, b] and [c, d] (parry's segment–segment query).
pub fn segment_distance(
    a: &SVector<f64, DIM>,
    b: &SVector<f64, DIM>,
    c: &SVector<f64, DIM>,
    d: &SVector<f64, DIM>,
) -> f64 {
    let s1 = Segment::new(to_glam(a), to_glam(b));
    let s2 = Segment::new(to_glam(c), to_glam(d));
    query::distance(&Pose::IDENTITY, &s1, &Pose::IDENTITY, &s2)
        .map_or(f64::INFINITY, |d| d.distance)
}
