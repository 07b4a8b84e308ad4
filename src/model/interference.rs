//! Cable interference: each cable segment A_i–B_i against the MP's part shapes and the other
//! cables, with parry2d here and parry3d in [`space`] (one set of rules, [`find`], for both).
//!
//! A shape is given in frame p with the MP level and the drum and end-effector at their
//! reference (θ = φ = ψ = 0). A support shape moves with the MP; a drum (end-effector) shape
//! also turns by φ (ψ) about the drum's (end-effector's) axis. Three checks:
//!
//! - a cable against a shape it does not end on: distance below the clearance;
//! - a cable against a shape it ends on (`attached`): the segment from A_i to the point one
//!   clearance short of B_i must not enter the shape (the cable may touch the part only where
//!   it is fastened);
//! - two cables: segment–segment distance below the clearance.
//!
//! A loop's strands are never checked against a drum shape: they wind on it (the `fixed`
//! contact idealises where they leave it).

mod segment;
pub mod space;

use super::{Robot, rot_bp};
use crate::convert::{pose, to_glam};
use nalgebra::{SVector, Vector2};
use parry2d_f64::math::Pose;
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Segment, Shape};
use segment::At;
pub use segment::segment_distance;

/// The dimension of [`segment`]'s parry.
const DIM: usize = 2;

/// The body a shape moves with; read by its name in scene files (`support`, the default,
/// `drum` or `end_effector`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(try_from = "String")]
pub enum Body {
    #[default]
    Support,
    Drum,
    EndEffector,
}

impl TryFrom<String> for Body {
    type Error = String;
    fn try_from(name: String) -> Result<Self, String> {
        match name.as_str() {
            "support" => Ok(Self::Support),
            "drum" => Ok(Self::Drum),
            "end_effector" => Ok(Self::EndEffector),
            other => Err(format!(
                "`{other}` is not a body: support, drum or end_effector"
            )),
        }
    }
}

/// A part's outline, frame p at the reference configuration [m].
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// Convex polygon, vertices counter-clockwise.
    Polygon(Vec<Vector2<f64>>),
    Disc {
        centre_p: Vector2<f64>,
        radius: f64,
    },
}

/// One shape of the MP: its outline `O` is a planar [`Outline`] or a spatial [`space::Solid`].
#[derive(Debug, Clone, PartialEq)]
pub struct PartShape<O = Outline> {
    pub name: String,
    pub body: Body,
    /// The loop whose drum or end-effector a `drum` or `end_effector` shape rides on (index
    /// into the robot's loops; 0 for a support shape, and in the plane).
    pub loop_index: usize,
    pub outline: O,
    /// Indices of the cables that end on this shape.
    pub attached: Vec<usize>,
}

/// The scene's shapes and clearance, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Interference<O = Outline> {
    /// [m]
    pub clearance: f64,
    pub shapes: Vec<PartShape<O>>,
}

/// A shape placed at the pose being checked, as [`find`] asks it: the distance from a segment
/// (frame b) and whether a segment enters it.
pub(crate) trait Placed<const D: usize> {
    fn distance(&self, a: &SVector<f64, D>, b: &SVector<f64, D>) -> f64;
    fn entered(&self, a: &SVector<f64, D>, b: &SVector<f64, D>) -> bool;
}

/// The rules, in either dimension: each cable `i` (segment `ends[i]`, frame b) against each
/// shape it is not exempt from (`exempt[k]`, a loop's strands on its drum) — entering it for a
/// shape it ends on (the segment up to one clearance short of its anchor), else closer than
/// `clearance` — and against each later cable (`segment_distance` < `clearance`). Named
/// `C3×support` or `C1×C2`, in cable order.
pub(crate) fn find<const D: usize>(
    names: &[String],
    ends: &[(SVector<f64, D>, SVector<f64, D>)],
    shapes: &[(&PartShape<impl Sized>, &[usize], &dyn Placed<D>)],
    clearance: f64,
    segment_distance: impl Fn(
        &SVector<f64, D>,
        &SVector<f64, D>,
        &SVector<f64, D>,
        &SVector<f64, D>,
    ) -> f64,
) -> Vec<String> {
    let mut found = Vec::new();
    for (i, (a, b)) in ends.iter().enumerate() {
        for (s, exempt, placed) in shapes {
            if exempt.contains(&i) {
                continue;
            }
            let hit = if s.attached.contains(&i) {
                let length = (b - a).norm();
                length > clearance && {
                    let short = a + (b - a) * ((length - clearance) / length);
                    placed.entered(a, &short)
                }
            } else {
                placed.distance(a, b) < clearance
            };
            if hit {
                found.push(format!("{}×{}", names[i], s.name));
            }
        }
        for (j, (c, d)) in ends.iter().enumerate().skip(i + 1) {
            if segment_distance(a, b, c, d) < clearance {
                found.push(format!("{}×{}", names[i], names[j]));
            }
        }
    }
    found
}

/// A shape as parry sees it: in its body's frame, with the body's pivot at the origin.
struct Local {
    part: PartShape,
    shape: Box<dyn Shape>,
    /// Pivot (the body's axis) in frame p [m].
    pivot_p: Vector2<f64>,
    /// Where the shape's own origin is relative to the pivot before the body turns, frame p
    /// (zero for a polygon, whose vertices are kept relative to the pivot) [m].
    offset_p: Vector2<f64>,
    /// Cables not to check against this shape at all (loop strands on a drum shape).
    exempt: Vec<usize>,
}

/// Checks poses of one robot for interference (shapes built once).
pub struct Checker {
    robot: Robot,
    /// The cables' names, in order (how the results name them).
    names: Vec<String>,
    clearance: f64,
    shapes: Vec<Local>,
}

impl Checker {
    /// Builds the parry shapes of `interference` for `robot`, whose end-effector turns about
    /// `end_effector_axis_p` (frame p; the mechanism's end-effector centre).
    pub fn new(
        robot: &Robot,
        interference: &Interference,
        end_effector_axis_p: Vector2<f64>,
    ) -> Self {
        let strands: Vec<usize> = robot.loops.iter().flat_map(|l| l.strands).collect();
        let drum_axis_p = robot.loops.first().map_or(Vector2::zeros(), |l| l.c_p);
        let shapes = interference
            .shapes
            .iter()
            .map(|s| {
                let pivot_p = match s.body {
                    Body::Support => Vector2::zeros(),
                    Body::Drum => drum_axis_p,
                    Body::EndEffector => end_effector_axis_p,
                };
                let (shape, offset_p): (Box<dyn Shape>, _) = match &s.outline {
                    Outline::Polygon(v) => {
                        let local: Vec<_> = v.iter().map(|q| to_glam(&(q - pivot_p))).collect();
                        // Validation made sure the hull exists (see `convex`).
                        let hull = ConvexPolygon::from_convex_hull(&local);
                        let shape: Box<dyn Shape> = match hull {
                            Some(h) => Box::new(h),
                            None => Box::new(Ball::new(0.0)),
                        };
                        (shape, Vector2::zeros())
                    }
                    Outline::Disc { centre_p, radius } => {
                        (Box::new(Ball::new(*radius)), centre_p - pivot_p)
                    }
                };
                Local {
                    part: s.clone(),
                    shape,
                    pivot_p,
                    offset_p,
                    exempt: if s.body == Body::Drum {
                        strands.clone()
                    } else {
                        Vec::new()
                    },
                }
            })
            .collect();
        Self {
            robot: robot.clone(),
            names: robot.cables.iter().map(|c| c.name.clone()).collect(),
            clearance: interference.clearance,
            shapes,
        }
    }

    /// The interferences with P at `p_b` (frame b), the MP at θ, the drum at φ and the
    /// end-effector at ψ relative to the support [rad], named `C3×support` or `C1×C2`, in
    /// cable order. Empty when the pose is free.
    pub fn check(&self, p_b: &Vector2<f64>, theta: f64, phi: f64, psi: f64) -> Vec<String> {
        let rot = rot_bp(theta);
        let cables = &self.robot.cables;
        // From where each cable leaves the frame: its exit, or its pulley's tangent point.
        let ends: Vec<(Vector2<f64>, Vector2<f64>)> = cables
            .iter()
            .map(|c| {
                let to = p_b + rot * c.b_p;
                let from = c.pulley.as_ref().and_then(|p| p.wrap_to(&to).ok());
                (from.map_or(c.a_b, |w| w.exit_b), to)
            })
            .collect();
        let placed: Vec<At> = self
            .shapes
            .iter()
            .map(|s| {
                let turn = match s.part.body {
                    Body::Support => 0.0,
                    Body::Drum => phi,
                    Body::EndEffector => psi,
                };
                let origin_b = p_b + rot * (s.pivot_p + rot_bp(turn) * s.offset_p);
                At(s.shape.as_ref(), pose(&origin_b, theta + turn))
            })
            .collect();
        let shapes: Vec<(&PartShape, &[usize], &dyn Placed<2>)> = self
            .shapes
            .iter()
            .zip(&placed)
            .map(|(s, at)| (&s.part, s.exempt.as_slice(), at as &dyn Placed<2>))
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

/// Whether `points` are the vertices of a convex polygon with non-zero area (every point a
/// vertex of its convex hull).
pub fn convex(points: &[Vector2<f64>]) -> bool {
    let local: Vec<_> = points.iter().map(to_glam).collect();
    ConvexPolygon::from_convex_hull(&local).is_some_and(|h| h.points().len() == points.len())
}
