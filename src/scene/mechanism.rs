//! The mechanism's rules: one loop (one drum), positive masses and inertias, a non-zero gear
//! ratio, and parts that add up to the platform's mass and centre of mass.

use super::SceneError;
use super::check::{GEOMETRY_TOL, fail, finite, non_negative, point, positive};
use super::file::MechanismFile;
use crate::model::{Mechanism, Part, Robot};
use nalgebra::Vector2;

/// The mechanism of a scene file, for its `robot`.
pub(super) fn mechanism(m: &MechanismFile, robot: &Robot) -> Result<Mechanism, SceneError> {
    let [lp] = robot.loops.as_slice() else {
        return fail(
            "mechanism",
            format!(
                "the simulated MP has one drum, so the scene needs exactly one [[loops]] entry; \
                 it has {}",
                robot.loops.len()
            ),
        );
    };
    let part = |name: &str, mass: f64, com_p: Vector2<f64>, inertia: f64| {
        Ok::<_, SceneError>(Part {
            mass: positive(&format!("mechanism.{name}.mass"), mass)?,
            com_p,
            inertia: positive(&format!("mechanism.{name}.inertia"), inertia)?,
        })
    };
    let support = part(
        "support",
        m.support.mass,
        point("mechanism.support.com", m.support.com)?,
        m.support.inertia,
    )?;
    let drum = part("drum", m.drum.mass, lp.c_p, m.drum.inertia)?;
    let end_effector = part(
        "end_effector",
        m.end_effector.mass,
        point("mechanism.end_effector.centre", m.end_effector.centre)?,
        m.end_effector.inertia,
    )?;
    let gear_ratio = finite("mechanism.gear_ratio", m.gear_ratio)?;
    if gear_ratio == 0.0 {
        return fail("mechanism.gear_ratio", "must not be zero");
    }
    let mech = Mechanism {
        support,
        drum,
        end_effector,
        gear_ratio,
        gear_stiffness: positive("mechanism.gear_stiffness", m.gear_stiffness)?,
        gear_damping: non_negative("mechanism.gear_damping", m.gear_damping)?,
    };
    let total = mech.total_mass();
    if (total - robot.mass).abs() > 1e-9 * robot.mass {
        return fail(
            "mechanism",
            format!(
                "the parts' masses add up to {total} kg but platform.mass is {} kg",
                robot.mass
            ),
        );
    }
    let com = mech.com_p();
    if (com - robot.h_p).norm() > GEOMETRY_TOL {
        return fail(
            "mechanism",
            format!(
                "the parts' centre of mass is [{}, {}] m but platform.com is [{}, {}] m",
                com.x, com.y, robot.h_p.x, robot.h_p.y
            ),
        );
    }
    Ok(mech)
}
