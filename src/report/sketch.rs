//! Drawing geometry of the robot, shared by the Rerun recordings and the PNG figures.
//!
//! Every point is in frame b [m]. The support is drawn as the rectangle (frame p) that bounds
//! the anchors B_i, the drum, the end-effector's axis, the centre of mass H and P, with a
//! 2 cm margin; Table 1 gives no outline of its own.

use crate::model::{Robot, rot_bp};
use nalgebra::Vector2;

/// Margin of the support outline round the points it bounds [m].
const MARGIN: f64 = 0.02;
/// Length of the end-effector pointer [m].
pub const EE_POINTER: f64 = 0.12;
/// Segments of the drum circle.
const CIRCLE_SEGMENTS: usize = 48;
/// The drum circle's points on the unit circle, closed, computed once for every drawing of the
/// drum (the recordings' outline, each pose of the figures).
static UNIT_CIRCLE: std::sync::LazyLock<Vec<Vector2<f64>>> = std::sync::LazyLock::new(|| {
    (0..=CIRCLE_SEGMENTS)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / CIRCLE_SEGMENTS as f64;
            Vector2::new(a.cos(), a.sin())
        })
        .collect()
});

/// The robot drawn at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Sketch {
    /// Closed outline of the support (first point repeated at the end).
    pub support: Vec<Vector2<f64>>,
    /// Closed drum circle.
    pub drum: Vec<Vector2<f64>>,
    /// From the drum centre to a mark on its rim that turns with it.
    pub drum_mark: [Vector2<f64>; 2],
    /// From the end-effector's axis along its orientation, when the scene has a mechanism.
    pub end_effector: Option<[Vector2<f64>; 2]>,
    /// Centre of mass H.
    pub com: Vector2<f64>,
    /// P.
    pub p: Vector2<f64>,
    /// Anchor points B_i.
    pub anchors: Vec<Vector2<f64>>,
}

/// The support outline in frame p (closed).
pub fn support_outline_p(robot: &Robot, ee_p: Option<Vector2<f64>>) -> Vec<Vector2<f64>> {
    let mut pts: Vec<Vector2<f64>> = robot.cables.iter().map(|c| c.b_p).collect();
    pts.push(Vector2::zeros());
    pts.push(robot.h_p);
    for l in &robot.loops {
        pts.push(l.c_p + Vector2::new(l.radius, l.radius));
        pts.push(l.c_p - Vector2::new(l.radius, l.radius));
    }
    pts.extend(ee_p);
    let (mut lo, mut hi) = (pts[0], pts[0]);
    for p in &pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    lo -= Vector2::new(MARGIN, MARGIN);
    hi += Vector2::new(MARGIN, MARGIN);
    vec![
        lo,
        Vector2::new(hi.x, lo.y),
        hi,
        Vector2::new(lo.x, hi.y),
        lo,
    ]
}

/// The drum's outline in its own frame (origin at its centre C, x axis along its mark): the
/// closed circle of `radius` and the mark from C to the rim [m].
pub fn drum_outline(radius: f64) -> (Vec<Vector2<f64>>, [Vector2<f64>; 2]) {
    let circle = UNIT_CIRCLE.iter().map(|u| u * radius).collect();
    (circle, [Vector2::zeros(), Vector2::new(radius, 0.0)])
}

/// The robot with the support at (`p_b`, θ), the (first) drum turned by φ and the
/// end-effector (axis `ee_p` in frame p) by ψ relative to the support [m, rad].
pub fn sketch(
    robot: &Robot,
    ee_p: Option<Vector2<f64>>,
    p_b: &Vector2<f64>,
    theta: f64,
    phi: f64,
    psi: f64,
) -> Sketch {
    let rot = rot_bp(theta);
    let to_b = |v: &Vector2<f64>| p_b + rot * v;
    let support = support_outline_p(robot, ee_p).iter().map(to_b).collect();
    let (drum, drum_mark) = match robot.loops.first() {
        Some(l) => {
            let c = to_b(&l.c_p);
            let circle = UNIT_CIRCLE.iter().map(|u| c + u * l.radius).collect();
            let a = theta + phi;
            (circle, [c, c + Vector2::new(a.cos(), a.sin()) * l.radius])
        }
        None => (Vec::new(), [*p_b, *p_b]),
    };
    let end_effector = ee_p.map(|e| {
        let e_b = to_b(&e);
        let a = theta + psi;
        [e_b, e_b + Vector2::new(a.cos(), a.sin()) * EE_POINTER]
    });
    Sketch {
        support,
        drum,
        drum_mark,
        end_effector,
        com: to_b(&robot.h_p),
        p: *p_b,
        anchors: robot.cables.iter().map(|c| to_b(&c.b_p)).collect(),
    }
}
