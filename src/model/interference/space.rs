//! Cable interference on a spatial robot, with parry3d: the rules of [`super::find`] with the
//! MP's parts as convex solids in frame p.
//!
//! A shape is given in frame p with the MP at ^bR_p = I and every drum and end-effector at its
//! reference (φ_j = ψ_j = 0). A support shape moves with the MP; a drum shape of loop j also
//! turns by φ_j about that drum's axis (^p k_j through ^p c_j), an end-effector shape by ψ_j about
//! that end-effector's axis (through its centre of mass). A cable is the segment from its exit
//! A_i to its anchor P + R ^p b_i, as in the plane (the drum model's tangent point lies on the
//! drum, whose own shape the loop's strands are never checked against).

use super::{Body, Interference, PartShape, Placed, find};
use crate::convert::dim3::{pose, to_glam};
use crate::model::spatial::{SpatialMechanism, SpatialRobot};
use nalgebra::{Rotation3, Unit, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, ConvexPolyhedron, Segment, Shape};
use segment::At;
pub use segment::segment_distance;

/// parry's segment queries: [`super::segment`]'s source, compiled with parry3d.
#[allow(clippy::duplicate_mod)]
#[path = "segment.rs"]
mod segment;

/// The dimension of [`segment`]'s parry.
const DIM: usize = 3;

/// A part's solid, frame p at the reference configuration [m].
#[derive(Debug, Clone, PartialEq)]
pub enum Solid {
    /// The convex hull of these points (at least 4, not all in one plane).
    Hull(Vec<Vector3<f64>>),
    Ball {
        centre_p: Vector3<f64>,
        radius: f64,
    },
}

impl Solid {
    /// Whether a hull has a volume (parry3d builds it and its mass is > 0); a ball always has.
    pub fn has_volume(&self) -> bool {
        match self {
            Self::Hull(points) => hull(points, &Vector3::zeros())
                .is_some_and(|h| h.mass_properties(1.0).mass() > 1e-15),
            Self::Ball { .. } => true,
        }
    }
}

fn hull(points: &[Vector3<f64>], pivot_p: &Vector3<f64>) -> Option<ConvexPolyhedron> {
    let local: Vec<_> = points.iter().map(|q| to_glam(&(q - pivot_p))).collect();
    ConvexPolyhedron::from_convex_hull(&local)
}

/// A shape as parry sees it: in its body's frame, the body's pivot at the origin.
struct Local {
    part: PartShape<Solid>,
    shape: Box<dyn Shape>,
    /// A point of the body's axis, frame p [m].
    pivot_p: Vector3<f64>,
    /// The body's axis, frame p (the support's: any).
    axis_p: Unit<Vector3<f64>>,
    /// The shape's own origin relative to the pivot before the body turns, frame p [m].
    offset_p: Vector3<f64>,
    /// Cables not checked against this shape (a loop's strands on its own drum).
    exempt: Vec<usize>,
}

/// Checks poses of one spatial robot for interference (shapes built once).
pub struct Checker {
    names: Vec<String>,
    a_b: Vec<Vector3<f64>>,
    /// Each cable's pulley at its exit, if any.
    pulleys: Vec<Option<crate::model::pulley::Pulley<3>>>,
    b_p: Vec<Vector3<f64>>,
    clearance: f64,
    shapes: Vec<Local>,
}

impl Checker {
    /// Builds the parry3d shapes of `interference` for `robot`; an end-effector shape turns
    /// about its loop's end-effector axis in `mechanism` (validation made sure there is one).
    pub fn new(
        robot: &SpatialRobot,
        interference: &Interference<Solid>,
        mechanism: Option<&SpatialMechanism>,
    ) -> Self {
        let shapes = interference
            .shapes
            .iter()
            .map(|s| {
                let j = s.loop_index;
                let (pivot_p, axis_p) = match s.body {
                    Body::Support => (Vector3::zeros(), Vector3::z_axis()),
                    Body::Drum => robot
                        .loops
                        .get(j)
                        .map_or((Vector3::zeros(), Vector3::z_axis()), |l| (l.c_p, l.axis_p)),
                    Body::EndEffector => mechanism
                        .and_then(|m| m.loops.get(j))
                        .map_or((Vector3::zeros(), Vector3::z_axis()), |p| {
                            (p.end_effector.com_p, p.ee_axis_p)
                        }),
                };
                let (shape, offset_p): (Box<dyn Shape>, _) = match &s.outline {
                    // Validation made sure the hull has a volume (`Solid::has_volume`).
                    Solid::Hull(points) => match hull(points, &pivot_p) {
                        Some(h) => (Box::new(h), Vector3::zeros()),
                        None => (Box::new(Ball::new(0.0)), Vector3::zeros()),
                    },
                    Solid::Ball { centre_p, radius } => {
                        (Box::new(Ball::new(*radius)), centre_p - pivot_p)
                    }
                };
                let exempt = match (s.body, robot.loops.get(j)) {
                    (Body::Drum, Some(l)) => l.strands.to_vec(),
                    _ => Vec::new(),
                };
                Local {
                    part: s.clone(),
                    shape,
                    pivot_p,
                    axis_p,
                    offset_p,
                    exempt,
                }
            })
            .collect();
        Self {
            names: robot.cables.iter().map(|c| c.name.clone()).collect(),
            a_b: robot.cables.iter().map(|c| c.a_b).collect(),
            pulleys: robot.cables.iter().map(|c| c.pulley).collect(),
            b_p: robot.cables.iter().map(|c| c.b_p).collect(),
            clearance: interference.clearance,
            shapes,
        }
    }

    /// The interferences with P at `p_b` (frame b), the support at `rot_bp`, drum j at
    /// `phi[j]` and end-effector j at `psi[j]` relative to the support [rad] (a missing entry
    /// is 0), named `C3×support` or `C1×C2`, in cable order. Empty when the pose is free.
    pub fn check(
        &self,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        phi: &[f64],
        psi: &[f64],
    ) -> Vec<String> {
        // Each cable from where it leaves the frame (its pulley's tangent point, with one) to
        // its anchor.
        let ends: Vec<(Vector3<f64>, Vector3<f64>)> = self
            .a_b
            .iter()
            .zip(&self.b_p)
            .zip(&self.pulleys)
            .map(|((a, b), pulley)| {
                let to = p_b + rot_bp * b;
                let from = pulley
                    .and_then(|p| p.wrap_to(&to).ok())
                    .map_or(*a, |w| w.exit_b);
                (from, to)
            })
            .collect();
        let placed: Vec<At> = self
            .shapes
            .iter()
            .map(|s| {
                let j = s.part.loop_index;
                let turn = match s.part.body {
                    Body::Support => 0.0,
                    Body::Drum => phi.get(j).copied().unwrap_or(0.0),
                    Body::EndEffector => psi.get(j).copied().unwrap_or(0.0),
                };
                let spin = Rotation3::from_axis_angle(&s.axis_p, turn);
                let origin_b = p_b + rot_bp * (s.pivot_p + spin * s.offset_p);
                At(s.shape.as_ref(), pose(&origin_b, &(rot_bp * spin)))
            })
            .collect();
        let shapes: Vec<(&PartShape<Solid>, &[usize], &dyn Placed<3>)> = self
            .shapes
            .iter()
            .zip(&placed)
            .map(|(s, at)| (&s.part, s.exempt.as_slice(), at as &dyn Placed<3>))
            .collect();
        find(
            &self.names,
            &ends,
            &shapes,
            self.clearance,
            segment_distance,
        )
    }
}
