//! A planar robot as a spatial robot in its plane: every point at z = 0, gravity in the
//! plane, each drum's and end-effector's axis along z, each pulley's groove in the plane.
//!
//! The statics of a robot whose winches fix its pose (determined or redundant: tension
//! distribution, winch lengths, elasto-geometric statics) are written once, over
//! [`SpatialRobot`]; a planar scene's robot takes them through this lift with
//! [`SpatialRobot::planar`] set, so that they keep to the plane's coordinates (x, y and the
//! rotation about z, the drums' angles) and its balance rows (the force in the plane, the
//! moment about z, the drums'). The sign conventions agree: a counter-clockwise θ or φ in the
//! plane is a positive rotation about +z (the lifted `scenes/cirp2018_3d.toml` reproduces every
//! planar equilibrium, `tests/spatial.rs`).

use super::pulley::Pulley;
use super::spatial::{
    SpatialCable, SpatialLoop, SpatialLoopParts, SpatialMechanism, SpatialPart, SpatialRobot,
};
use super::{Mechanism, Part, Robot};
use nalgebra::{Matrix3, Unit, Vector2, Vector3};

/// (x, y) at z = 0.
fn point(v: &Vector2<f64>) -> Vector3<f64> {
    Vector3::new(v.x, v.y, 0.0)
}

impl SpatialRobot {
    /// The planar `robot` in the plane z = 0 of frames b and p, marked [`Self::planar`].
    #[must_use]
    pub fn lift(robot: &Robot) -> Self {
        let cables = robot
            .cables
            .iter()
            .map(|c| SpatialCable {
                name: c.name.clone(),
                a_b: point(&c.a_b),
                b_p: point(&c.b_p),
                stiffness: c.stiffness,
                axial: c.axial,
                damping: c.damping,
                pulley: c.pulley.as_ref().map(|p| Pulley {
                    entry_b: point(&p.entry_b),
                    axis_b: point(&p.axis_b),
                    radius: p.radius,
                    reference_b: point(&p.reference_b),
                }),
            })
            .collect();
        let loops = robot
            .loops
            .iter()
            .map(|l| SpatialLoop {
                name: l.name.clone(),
                strands: l.strands,
                c_p: point(&l.c_p),
                radius: l.radius,
                axis_p: Vector3::z_axis(),
            })
            .collect();
        Self {
            name: robot.name.clone(),
            mass: robot.mass,
            h_p: point(&robot.h_p),
            g_b: point(&robot.g_b),
            cables,
            loops,
            planar: true,
        }
    }
}

/// A flat part's inertia tensor from its inertia I about the plane's normal: I about z and
/// I/2 about x and y (a disc's; a plate's two in-plane moments add up to I too).
fn part(p: &Part) -> SpatialPart {
    let i = p.inertia;
    SpatialPart {
        mass: p.mass,
        com_p: point(&p.com_p),
        inertia_p: Matrix3::from_diagonal(&Vector3::new(i / 2.0, i / 2.0, i)),
    }
}

impl SpatialMechanism {
    /// The planar `mechanism` in the plane z = 0 (flat parts, [`part`]), its drum and
    /// end-effector turning about z.
    #[must_use]
    pub fn lift(mechanism: &Mechanism) -> Self {
        Self {
            support: part(&mechanism.support),
            loops: vec![SpatialLoopParts {
                drum: part(&mechanism.drum),
                end_effector: part(&mechanism.end_effector),
                ee_axis_p: Unit::new_normalize(Vector3::z()),
                gear_ratio: mechanism.gear_ratio,
                gear_stiffness: mechanism.gear_stiffness,
                gear_damping: mechanism.gear_damping,
            }],
        }
    }
}
