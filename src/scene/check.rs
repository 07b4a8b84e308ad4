//! The rules of one value, for the sections whose values are checked after reading because
//! other rules span several of their fields (the robot, the path, the mechanism, `[optimize]`,
//! `[interference]`): each names its field. The words are those of [`super::values`].

use super::SceneError;
use super::values;
use nalgebra::Vector2;

/// Tolerance for "the anchor lies on the drum" and "exit points are distinct" [m].
pub(super) const GEOMETRY_TOL: f64 = 1e-9;

/// A scene error at `field` (the file is named by [`super::Scene::from_file`]).
pub(super) fn fail<T>(
    field: impl Into<String>,
    problem: impl Into<String>,
) -> Result<T, SceneError> {
    Err(SceneError::at(field, problem))
}

fn named<T>(field: &str, r: Result<T, values::Broken>) -> Result<T, SceneError> {
    r.map_err(|b| SceneError::at(field, b.0))
}

pub(super) fn finite(field: &str, v: f64) -> Result<f64, SceneError> {
    named(field, values::finite(v))
}

pub(super) fn positive(field: &str, v: f64) -> Result<f64, SceneError> {
    named(field, values::positive(v))
}

pub(super) fn non_negative(field: &str, v: f64) -> Result<f64, SceneError> {
    named(field, values::non_negative(v))
}

/// A point whose coordinates are finite, each named `field[k]`.
pub(super) fn point(field: &str, v: [f64; 2]) -> Result<Vector2<f64>, SceneError> {
    for (k, c) in v.iter().enumerate() {
        finite(&format!("{field}[{k}]"), *c)?;
    }
    Ok(Vector2::new(v[0], v[1]))
}

/// The problem of a cable name that no `cables` entry has: the name, and the names there are.
pub(super) fn no_such_cable<'a>(name: &str, names: impl Iterator<Item = &'a String>) -> String {
    let names: Vec<String> = names.map(|n| format!("`{n}`")).collect();
    if names.is_empty() {
        format!("no cable is named `{name}` (`cables` has none)")
    } else {
        format!(
            "no cable is named `{name}` (`cables` names {})",
            names.join(", ")
        )
    }
}

/// A load list `field` that fits a robot with `loops` loops ([`values::DeltaTs::check`]); the
/// error names the item, `study.delta_t[1]`.
pub(super) fn loads(
    field: &str,
    list: &values::DeltaTs,
    loops: usize,
    per_loop: bool,
) -> Result<(), SceneError> {
    list.check(loops, per_loop)
        .map_err(|(k, problem)| SceneError::at(format!("{field}[{k}]"), problem))
}

/// The `[tensions]` section against the robot's class: required when the cables fix the pose
/// (determined or redundant: `cables` cables and `loops` loops holding `dofs` degrees of
/// freedom), `max` above `min`.
pub fn tensions(
    t: Option<&super::Tensions>,
    class: crate::model::RobotClass,
    (cables, loops, dofs): (usize, usize, usize),
) -> Result<Option<super::Tensions>, SceneError> {
    match (t, class) {
        (Some(t), _) if t.max.get() <= t.min.get() => Err(SceneError::at(
            "tensions.max",
            format!("must be above tensions.min = {} N", t.min.get()),
        )),
        (None, class) if class.fixes_pose() => Err(SceneError::at(
            "tensions",
            format!(
                "this robot is {class} ({cables} cables and {loops} loop(s) hold its {dofs} \
                 degrees of freedom): give its tension bounds, [tensions] min and max [N], for \
                 the tension distribution that sets its winches"
            ),
        )),
        (t, _) => Ok(t.copied()),
    }
}

/// E·A of cable `i` from its `modulus` and `section` (`None`: its stiffness is given, or the
/// default); refused naming the field when only one of them is given, or with `stiffness`.
pub fn axial(
    i: usize,
    has_stiffness: bool,
    modulus: Option<values::Positive>,
    section: Option<values::Positive>,
) -> Result<Option<f64>, SceneError> {
    match (has_stiffness, modulus, section) {
        (true, Some(_), _) | (true, _, Some(_)) => Err(SceneError::at(
            format!("cables[{i}].stiffness"),
            "give either stiffness [N/m] or modulus [Pa] and section [m²], not both",
        )),
        (false, Some(_), None) => Err(SceneError::at(
            format!("cables[{i}].section"),
            "is needed with modulus (the stiffness is E·A / L)",
        )),
        (false, None, Some(_)) => Err(SceneError::at(
            format!("cables[{i}].modulus"),
            "is needed with section (the stiffness is E·A / L)",
        )),
        (_, Some(e), Some(a)) => Ok(Some(e.get() * a.get())),
        _ => Ok(None),
    }
}
