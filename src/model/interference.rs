//! Cable interference: each cable segment A_i–B_i against the MP's part shapes and the other
//! cables, with parry2d.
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

use super::{Robot, rot_bp};
use crate::convert::{pose, to_glam};
use nalgebra::Vector2;
use parry2d_f64::math::Pose;
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Segment, Shape};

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

/// One shape of the MP.
#[derive(Debug, Clone, PartialEq)]
pub struct PartShape {
    pub name: String,
    pub body: Body,
    pub outline: Outline,
    /// Indices of the cables that end on this shape.
    pub attached: Vec<usize>,
}

/// The scene's shapes and clearance, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Interference {
    /// [m]
    pub clearance: f64,
    pub shapes: Vec<PartShape>,
    /// Axis of the drum and of the end-effector, frame p [m] (where their shapes turn).
    pub drum_axis_p: Vector2<f64>,
    pub end_effector_axis_p: Vector2<f64>,
}

/// A shape as parry sees it: in its body's frame, with the body's pivot at the origin.
struct Local {
    shape: Box<dyn Shape>,
    /// Pivot (the body's axis) in frame p [m].
    pivot_p: Vector2<f64>,
    /// Where the shape's own origin is relative to the pivot before the body turns, frame p
    /// (zero for a polygon, whose vertices are kept relative to the pivot) [m].
    offset_p: Vector2<f64>,
    body: Body,
    name: String,
    attached: Vec<usize>,
    /// Cables not to check against this shape at all (loop strands on a drum shape).
    exempt: Vec<usize>,
}

/// Checks poses of one robot for interference (shapes built once).
pub struct Checker {
    robot: Robot,
    clearance: f64,
    shapes: Vec<Local>,
}

impl Checker {
    /// Builds the parry shapes of `interference` for `robot`.
    pub fn new(robot: &Robot, interference: &Interference) -> Self {
        let strands: Vec<usize> = robot.loops.iter().flat_map(|l| l.strands).collect();
        let shapes = interference
            .shapes
            .iter()
            .map(|s| {
                let pivot_p = match s.body {
                    Body::Support => Vector2::zeros(),
                    Body::Drum => interference.drum_axis_p,
                    Body::EndEffector => interference.end_effector_axis_p,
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
                    shape,
                    pivot_p,
                    offset_p,
                    body: s.body,
                    name: s.name.clone(),
                    attached: s.attached.clone(),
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
        let ends: Vec<(Vector2<f64>, Vector2<f64>)> =
            cables.iter().map(|c| (c.a_b, p_b + rot * c.b_p)).collect();
        let identity = Pose::IDENTITY;
        let mut found = Vec::new();
        for (i, (a, b)) in ends.iter().enumerate() {
            for s in &self.shapes {
                if s.exempt.contains(&i) {
                    continue;
                }
                let turn = match s.body {
                    Body::Support => 0.0,
                    Body::Drum => phi,
                    Body::EndEffector => psi,
                };
                let origin_b = p_b + rot * (s.pivot_p + rot_bp(turn) * s.offset_p);
                let at = pose(&origin_b, theta + turn);
                let hit = if s.attached.contains(&i) {
                    let length = (b - a).norm();
                    if length <= self.clearance {
                        false
                    } else {
                        let short = a + (b - a) * ((length - self.clearance) / length);
                        let seg = Segment::new(to_glam(a), to_glam(&short));
                        query::intersection_test(&identity, &seg, &at, s.shape.as_ref())
                            .is_ok_and(|x| x.intersecting)
                    }
                } else {
                    let seg = Segment::new(to_glam(a), to_glam(b));
                    query::distance(&identity, &seg, &at, s.shape.as_ref())
                        .is_ok_and(|d| d.distance < self.clearance)
                };
                if hit {
                    found.push(format!("{}×{}", cables[i].name, s.name));
                }
            }
            for (j, (c, d)) in ends.iter().enumerate().skip(i + 1) {
                if segment_distance(a, b, c, d) < self.clearance {
                    found.push(format!("{}×{}", cables[i].name, cables[j].name));
                }
            }
        }
        found
    }
}

/// Distance between segments [a, b] and [c, d] (parry's segment–segment query).
pub fn segment_distance(
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    c: &Vector2<f64>,
    d: &Vector2<f64>,
) -> f64 {
    let s1 = Segment::new(to_glam(a), to_glam(b));
    let s2 = Segment::new(to_glam(c), to_glam(d));
    query::distance(&Pose::IDENTITY, &s1, &Pose::IDENTITY, &s2)
        .map_or(f64::INFINITY, |d| d.distance)
}

/// Whether `points` are the vertices of a convex polygon with non-zero area (every point a
/// vertex of its convex hull).
pub fn convex(points: &[Vector2<f64>]) -> bool {
    let local: Vec<_> = points.iter().map(to_glam).collect();
    ConvexPolygon::from_convex_hull(&local).is_some_and(|h| h.points().len() == points.len())
}
