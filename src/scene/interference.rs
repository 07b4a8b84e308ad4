//! `[interference]`: the parts' shapes (convex polygons or discs in the plane, convex hulls or
//! balls in space, each on a body that exists) and the cables that end on them.

use super::SceneError;
use super::check::{fail, non_negative, point, positive};
use super::file::{InterferenceFile, ShapeFile};
use crate::model::interference::space::Solid;
use crate::model::interference::{self, Body, Interference, Outline, PartShape};
use crate::model::spatial::{SpatialMechanism, SpatialRobot};
use crate::model::{Mechanism, Robot};
use nalgebra::Vector3;

/// The interference checks of a scene file, for its `robot` (and `mechanism`, whose
/// end-effector axis an `end_effector` shape turns about).
pub(super) fn interference(
    i: &InterferenceFile,
    robot: &Robot,
    mechanism: Option<&Mechanism>,
) -> Result<Interference, SceneError> {
    let cables: Vec<&String> = robot.cables.iter().map(|c| &c.name).collect();
    let ee = (mechanism.is_some(), "mechanism.end_effector.centre");
    let loops: Vec<&str> = robot.loops.iter().map(|l| l.name.as_str()).collect();
    shapes(i, &cables, &loops, ee, |s, at| {
        if s.hull.is_some() {
            return fail(
                at("hull"),
                "is a spatial scene's solid: give `polygon` in the plane",
            );
        }
        match (&s.polygon, s.centre, s.radius) {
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
                Ok(Outline::Polygon(pts))
            }
            (None, Some(c), Some(r)) => Ok(Outline::Disc {
                centre_p: point(&at("centre"), c)?,
                radius: positive(&at("radius"), r)?,
            }),
            _ => fail(
                at("polygon"),
                "give either `polygon` or both `centre` and `radius`",
            ),
        }
    })
}

/// The interference checks of a spatial scene file, for its `robot` and `mechanism`: the
/// plane's rules with solids (`hull`: at least 4 points with a volume, or `centre` and
/// `radius`: a ball) and, for a drum or end-effector shape, the loop it rides on (`loop`, by
/// name; default the first).
pub(super) fn spatial_interference(
    i: &InterferenceFile<3>,
    robot: &SpatialRobot,
    mechanism: Option<&SpatialMechanism>,
) -> Result<Interference<Solid>, SceneError> {
    let cables: Vec<&String> = robot.cables.iter().map(|c| &c.name).collect();
    let ee = (
        mechanism.is_some(),
        "mechanism.loops[j].ee_axis through ee_centre",
    );
    let loops: Vec<&str> = robot.loops.iter().map(|l| l.name.as_str()).collect();
    shapes(i, &cables, &loops, ee, |s, at| {
        if s.polygon.is_some() {
            return fail(
                at("polygon"),
                "a spatial scene's shape is a solid: the convex `hull` of its points, or a ball \
                 (`centre` and `radius`)",
            );
        }
        let point3 = |field: &str, v: [f64; 3]| -> Result<Vector3<f64>, SceneError> {
            for (c, x) in v.iter().enumerate() {
                super::check::finite(&format!("{field}[{c}]"), *x)?;
            }
            Ok(Vector3::new(v[0], v[1], v[2]))
        };
        match (&s.hull, s.centre, s.radius) {
            (Some(v), None, None) => {
                if v.len() < 4 {
                    return fail(
                        at("hull"),
                        format!("needs at least 4 points, got {}", v.len()),
                    );
                }
                let pts = v
                    .iter()
                    .enumerate()
                    .map(|(c, q)| point3(&format!("{}[{c}]", at("hull")), *q))
                    .collect::<Result<Vec<_>, _>>()?;
                let solid = Solid::Hull(pts);
                if !solid.has_volume() {
                    return fail(
                        at("hull"),
                        "its points lie in one plane (or on one line): a solid needs a volume",
                    );
                }
                Ok(solid)
            }
            (None, Some(c), Some(r)) => Ok(Solid::Ball {
                centre_p: point3(&at("centre"), c)?,
                radius: positive(&at("radius"), r)?,
            }),
            _ => fail(
                at("hull"),
                "give either `hull` or both `centre` and `radius`",
            ),
        }
    })
}

/// The rules of either dimension's section: the clearance, each shape's name (given, unique),
/// body (a drum needs a loop, an end-effector the mechanism: `ee` is whether there is one and
/// where its axis is read), loop (by name among `loops`, on a spatial robot only: a planar shape rides on the
/// first loop) and attached cables (among `cables`); `outline` reads the shape itself (`at`
/// names one of its fields).
fn shapes<const N: usize, O>(
    i: &InterferenceFile<N>,
    cables: &[&String],
    loops: &[&str],
    ee: (bool, &str),
    outline: impl Fn(&ShapeFile<N>, &dyn Fn(&str) -> String) -> Result<O, SceneError>,
) -> Result<Interference<O>, SceneError> {
    let clearance = non_negative("interference.clearance", i.clearance.unwrap_or(0.005))?;
    let mut shapes: Vec<PartShape<O>> = Vec::with_capacity(i.shapes.len());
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
        let loop_index = match (&s.loop_name, s.body) {
            (Some(_), _) if N == 2 => {
                return fail(
                    at("loop"),
                    "is read on spatial scenes only (the plane's shapes ride on the first loop)",
                );
            }
            (Some(_), Body::Support) => {
                return fail(at("loop"), "a support shape rides on no loop");
            }
            (Some(name), _) => match loops.iter().position(|l| l == name) {
                Some(j) => j,
                None => {
                    return fail(
                        at("loop"),
                        format!(
                            "no loop is named `{name}` (the loops: {})",
                            loops.join(", ")
                        ),
                    );
                }
            },
            (None, _) => 0,
        };
        match (s.body, ee) {
            (Body::Drum, _) if loops.is_empty() => {
                return fail(at("body"), "`drum` needs a [[loops]] entry (its axis)");
            }
            (Body::EndEffector, (false, axis)) => {
                return fail(
                    at("body"),
                    format!("`end_effector` needs the [mechanism] section (its axis is {axis})"),
                );
            }
            _ => {}
        }
        let outline = outline(s, &at)?;
        let attached = s
            .attached
            .iter()
            .enumerate()
            .map(|(c, name)| {
                cables.iter().position(|x| *x == name).ok_or_else(|| {
                    SceneError::at(
                        format!("{}[{c}]", at("attached")),
                        super::check::no_such_cable(name, cables.iter().copied()),
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        shapes.push(PartShape {
            name: s.name.clone(),
            body: s.body,
            loop_index,
            outline,
            attached,
        });
    }
    Ok(Interference { clearance, shapes })
}
