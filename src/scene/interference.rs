//! `[interference]`: the parts' shapes (convex polygons or discs, each on a body that exists)
//! and the cables that end on them.

use super::SceneError;
use super::check::{fail, non_negative, point, positive};
use super::file::InterferenceFile;
use crate::model::interference::{self, Body, Interference, Outline, PartShape};
use crate::model::{Mechanism, Robot};
use nalgebra::Vector2;

/// The interference checks of a scene file, for its `robot` (and `mechanism`, whose
/// end-effector axis an `end_effector` shape turns about).
pub(super) fn interference(
    i: &InterferenceFile,
    robot: &Robot,
    mechanism: Option<&Mechanism>,
) -> Result<Interference, SceneError> {
    let clearance = non_negative("interference.clearance", i.clearance.unwrap_or(0.005))?;
    let mut shapes: Vec<PartShape> = Vec::with_capacity(i.shapes.len());
    for (k, s) in i.shapes.iter().enumerate() {
        let at = |name: &str| format!("interference.shapes[{k}].{name}");
        if s.name.trim().is_empty() {
            return fail(at("name"), "must not be empty");
        }
        if let Some(j) = shapes.iter().position(|o| o.name == s.name) {
            return fail(
                at("name"),
                format!("`{}` is already interference.shapes[{j}]", s.name),
            );
        }
        let body = match s.body {
            Body::Drum if robot.loops.is_empty() => {
                return fail(at("body"), "`drum` needs a [[loops]] entry (its axis)");
            }
            Body::EndEffector if mechanism.is_none() => {
                return fail(
                    at("body"),
                    "`end_effector` needs the [mechanism] section (its axis is \
                     mechanism.end_effector.centre)",
                );
            }
            body => body,
        };
        let outline = match (&s.polygon, s.centre, s.radius) {
            (Some(v), None, None) => {
                if v.len() < 3 {
                    return fail(
                        at("polygon"),
                        format!("needs at least 3 vertices, got {}", v.len()),
                    );
                }
                let pts = v
                    .iter()
                    .enumerate()
                    .map(|(c, q)| point(&format!("{}[{c}]", at("polygon")), *q))
                    .collect::<Result<Vec<_>, _>>()?;
                if !interference::convex(&pts) {
                    return fail(
                        at("polygon"),
                        "must be convex with every point a corner and a non-zero area \
                         (split a concave part into several shapes)",
                    );
                }
                Outline::Polygon(pts)
            }
            (None, Some(c), Some(r)) => Outline::Disc {
                centre_p: point(&at("centre"), c)?,
                radius: positive(&at("radius"), r)?,
            },
            _ => {
                return fail(
                    at("polygon"),
                    "give either `polygon` or both `centre` and `radius`",
                );
            }
        };
        let mut attached = Vec::with_capacity(s.attached.len());
        for (c, name) in s.attached.iter().enumerate() {
            match robot.cables.iter().position(|x| &x.name == name) {
                Some(idx) => attached.push(idx),
                None => {
                    return fail(
                        format!("{}[{c}]", at("attached")),
                        super::check::no_such_cable(name, robot.cables.iter().map(|c| &c.name)),
                    );
                }
            }
        }
        shapes.push(PartShape {
            name: s.name.clone(),
            body,
            outline,
            attached,
        });
    }
    Ok(Interference {
        clearance,
        shapes,
        drum_axis_p: robot.loops.first().map_or(Vector2::zeros(), |l| l.c_p),
        end_effector_axis_p: mechanism.map_or(Vector2::zeros(), |m| m.end_effector.com_p),
    })
}
