//! Design vectors: the free parameters of a scene's `[optimize]` section as one vector of
//! numbers, applied back to the scene file (parsed, and as TOML text that keeps the user's
//! comments).
//!
//! Moving a design parameter moves what is attached to it, so that the changed scene is still
//! valid and still the same robot otherwise:
//! - `loops[j].drum_centre`: the strands' anchors move with the drum; for the simulated loop the
//!   end-effector's axis moves too (it is geared to the drum), and so do the interference shapes
//!   on the drum and the end-effector;
//! - `loops[j].drum_radius`: the strands' anchors stay on the rim, on the same side of the drum;
//! - whenever the platform's CoM, the drum or the end-effector moves, the support's CoM is set
//!   so that the parts still add up to `platform.com` (`mechanism.support.com`).

use super::{DesignField, Optimize, SceneFile};
use crate::model::interference::Body;
use toml_edit::{Array, DocumentMut, Item, Value};

/// One free coordinate: index into [`Optimize::free`] and the coordinate within it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Coordinate {
    pub parameter: usize,
    pub axis: usize,
}

/// The coordinates that are free (lower < upper), in the order of `[optimize] free`.
pub fn coordinates(opt: &Optimize) -> Vec<Coordinate> {
    opt.free
        .iter()
        .enumerate()
        .flat_map(|(parameter, f)| {
            (0..f.field.dim())
                .filter(move |&axis| f.lower[axis] < f.upper[axis])
                .map(move |axis| Coordinate { parameter, axis })
        })
        .collect()
}

/// Lower and upper bounds of the design vector.
pub fn bounds(opt: &Optimize) -> (Vec<f64>, Vec<f64>) {
    coordinates(opt)
        .iter()
        .map(|c| {
            let f = &opt.free[c.parameter];
            (f.lower[c.axis], f.upper[c.axis])
        })
        .unzip()
}

/// The scene's design vector.
pub fn design_vector(opt: &Optimize, raw: &SceneFile) -> Vec<f64> {
    coordinates(opt)
        .iter()
        .map(|c| super::design_value(raw, opt.free[c.parameter].field)[c.axis])
        .collect()
}

fn add(a: &mut [f64; 2], d: [f64; 2]) {
    a[0] += d[0];
    a[1] += d[1];
}

/// The scene file with the design vector `x` applied (see the module's rules).
pub fn apply(raw: &SceneFile, opt: &Optimize, x: &[f64]) -> SceneFile {
    let coordinates = coordinates(opt);
    let changes = coordinates
        .iter()
        .zip(x)
        .map(|(c, &v)| (opt.free[c.parameter].field, c.axis, v));
    apply_coordinates(raw, changes)
}

/// The scene file with design fields set to new values (`value` has [`DesignField::dim`]
/// numbers, frames as in the scene file), the attached parts moved by the module's rules.
pub fn set_fields(raw: &SceneFile, changes: &[(DesignField, Vec<f64>)]) -> SceneFile {
    let coordinates = changes.iter().flat_map(|(field, value)| {
        value
            .iter()
            .enumerate()
            .map(move |(axis, &v)| (*field, axis, v))
    });
    apply_coordinates(raw, coordinates)
}

/// The one core of [`apply`] and [`set_fields`]: each `(field, axis, value)` in turn.
fn apply_coordinates(
    raw: &SceneFile,
    changes: impl Iterator<Item = (DesignField, usize, f64)>,
) -> SceneFile {
    let mut out = raw.clone();
    let mut moved_mass = false;
    for (field, axis, v) in changes {
        moved_mass |= apply_one(&mut out, field, axis, v);
    }
    if moved_mass {
        rebalance_support(&mut out);
    }
    tidy_changes(raw, &mut out);
    out
}

/// Sets one coordinate of one design field; whether a mass moved.
fn apply_one(out: &mut SceneFile, field: DesignField, axis: usize, v: f64) -> bool {
    let mut moved = false;
    match field {
        DesignField::Exit(i) => out.cables[i].exit[axis] = v,
        DesignField::Anchor(i) => out.cables[i].anchor[axis] = v,
        DesignField::Com => {
            out.platform.com[axis] = v;
            moved = true;
        }
        DesignField::DrumCentre(j) => {
            let mut d = [0.0; 2];
            d[axis] = v - out.loops[j].drum_centre[axis];
            out.loops[j].drum_centre[axis] = v;
            let strands = out.loops[j].strands.clone();
            for cable in out.cables.iter_mut().filter(|k| strands.contains(&k.name)) {
                add(&mut cable.anchor, d);
            }
            if j == 0 {
                if let Some(m) = out.mechanism.as_mut() {
                    add(&mut m.end_effector.centre, d);
                }
                move_shapes(out, d);
            }
            moved = true;
        }
        DesignField::DrumRadius(j) => {
            let l = &out.loops[j];
            let (centre, scale) = (l.drum_centre, v / l.drum_radius);
            let strands = l.strands.clone();
            out.loops[j].drum_radius = v;
            for cable in out.cables.iter_mut().filter(|k| strands.contains(&k.name)) {
                for (a, c) in cable.anchor.iter_mut().zip(centre) {
                    *a = c + (*a - c) * scale;
                }
            }
        }
    }
    moved
}

/// Rounds every changed design-touched value with [`tidy`], so that the file written is exactly
/// the design evaluated.
fn tidy_changes(raw: &SceneFile, out: &mut SceneFile) {
    let fix = |before: &[f64; 2], after: &mut [f64; 2]| {
        if before != after {
            after.iter_mut().for_each(|v| *v = tidy(*v));
        }
    };
    fix(&raw.platform.com, &mut out.platform.com);
    for (b, a) in raw.cables.iter().zip(out.cables.iter_mut()) {
        fix(&b.exit, &mut a.exit);
        fix(&b.anchor, &mut a.anchor);
    }
    for (b, a) in raw.loops.iter().zip(out.loops.iter_mut()) {
        fix(&b.drum_centre, &mut a.drum_centre);
        if b.drum_radius != a.drum_radius {
            a.drum_radius = tidy(a.drum_radius);
        }
    }
    if let (Some(b), Some(a)) = (&raw.mechanism, out.mechanism.as_mut()) {
        fix(&b.support.com, &mut a.support.com);
        fix(&b.end_effector.centre, &mut a.end_effector.centre);
    }
    if let (Some(b), Some(a)) = (&raw.interference, out.interference.as_mut()) {
        for (sb, sa) in b.shapes.iter().zip(a.shapes.iter_mut()) {
            if let (Some(cb), Some(ca)) = (&sb.centre, sa.centre.as_mut()) {
                fix(cb, ca);
            }
            if let (Some(pb), Some(pa)) = (&sb.polygon, sa.polygon.as_mut()) {
                for (vb, va) in pb.iter().zip(pa.iter_mut()) {
                    fix(vb, va);
                }
            }
        }
    }
}

/// Moves the interference shapes that ride on the drum or the end-effector by `d` (frame p).
fn move_shapes(out: &mut SceneFile, d: [f64; 2]) {
    let Some(i) = out.interference.as_mut() else {
        return;
    };
    for s in i.shapes.iter_mut() {
        if matches!(s.body, Body::Drum | Body::EndEffector) {
            if let Some(c) = s.centre.as_mut() {
                add(c, d);
            }
            if let Some(p) = s.polygon.as_mut() {
                p.iter_mut().for_each(|v| add(v, d));
            }
        }
    }
}

/// Sets `mechanism.support.com` so that the parts add up to `platform.com` again (the drum's
/// CoM is the first loop's drum centre, the end-effector's its centre).
fn rebalance_support(out: &mut SceneFile) {
    let (Some(m), Some(l)) = (out.mechanism.as_mut(), out.loops.first()) else {
        return;
    };
    let total = out.platform.mass;
    for k in 0..2 {
        let rest = m.drum.mass * l.drum_centre[k] + m.end_effector.mass * m.end_effector.centre[k];
        m.support.com[k] = (total * out.platform.com[k] - rest) / m.support.mass;
    }
}

/// A number as written: rounded to 1e-12 (far below the scene's 1e-9 geometry tolerance), so
/// that arithmetic noise such as −0.33749999999999997 reads −0.3375.
fn tidy(v: f64) -> f64 {
    let r = (v * 1e12).round() / 1e12;
    if r == 0.0 { 0.0 } else { r }
}

fn point(v: [f64; 2]) -> Value {
    let mut a = Array::new();
    a.push(v[0]);
    a.push(v[1]);
    Value::Array(a)
}

/// Sets `key` of an inline array or table item, keeping the comment after the value.
fn set(item: &mut Item, value: Value) -> Result<(), String> {
    let old = item
        .as_value()
        .ok_or_else(|| "is not a value".to_string())?;
    let decor = old.decor().clone();
    let mut value = value;
    *value.decor_mut() = decor;
    *item = Item::Value(value);
    Ok(())
}

/// The scene text `text` (parsed as `before`) rewritten with the values of `after`: every field
/// a design change can touch is written where it differs, comments and layout kept.
pub fn rewrite(text: &str, before: &SceneFile, after: &SceneFile) -> Result<String, String> {
    let mut doc: DocumentMut = text.parse().map_err(|e| format!("{e}"))?;
    let missing = |what: &str| format!("{what} is not in the file as a plain value");
    if before.platform.com != after.platform.com {
        set(&mut doc["platform"]["com"], point(after.platform.com))
            .map_err(|_| missing("platform.com"))?;
    }
    for (i, (b, a)) in before.cables.iter().zip(&after.cables).enumerate() {
        let table = doc["cables"]
            .as_array_of_tables_mut()
            .and_then(|t| t.get_mut(i))
            .ok_or_else(|| missing(&format!("cables[{i}]")))?;
        if b.exit != a.exit {
            set(&mut table["exit"], point(a.exit))
                .map_err(|_| missing(&format!("cables[{i}].exit")))?;
        }
        if b.anchor != a.anchor {
            set(&mut table["anchor"], point(a.anchor))
                .map_err(|_| missing(&format!("cables[{i}].anchor")))?;
        }
    }
    for (j, (b, a)) in before.loops.iter().zip(&after.loops).enumerate() {
        let table = doc["loops"]
            .as_array_of_tables_mut()
            .and_then(|t| t.get_mut(j))
            .ok_or_else(|| missing(&format!("loops[{j}]")))?;
        if b.drum_centre != a.drum_centre {
            set(&mut table["drum_centre"], point(a.drum_centre))
                .map_err(|_| missing(&format!("loops[{j}].drum_centre")))?;
        }
        if b.drum_radius != a.drum_radius {
            set(&mut table["drum_radius"], Value::from(a.drum_radius))
                .map_err(|_| missing(&format!("loops[{j}].drum_radius")))?;
        }
    }
    if let (Some(b), Some(a)) = (&before.mechanism, &after.mechanism) {
        if b.support.com != a.support.com {
            set(
                &mut doc["mechanism"]["support"]["com"],
                point(a.support.com),
            )
            .map_err(|_| missing("mechanism.support.com"))?;
        }
        if b.end_effector.centre != a.end_effector.centre {
            set(
                &mut doc["mechanism"]["end_effector"]["centre"],
                point(a.end_effector.centre),
            )
            .map_err(|_| missing("mechanism.end_effector.centre"))?;
        }
    }
    if let (Some(b), Some(a)) = (&before.interference, &after.interference) {
        for (k, (sb, sa)) in b.shapes.iter().zip(&a.shapes).enumerate() {
            if sb.centre == sa.centre && sb.polygon == sa.polygon {
                continue;
            }
            let table = doc["interference"]["shapes"]
                .as_array_of_tables_mut()
                .and_then(|t| t.get_mut(k))
                .ok_or_else(|| missing(&format!("interference.shapes[{k}]")))?;
            if let Some(c) = sa.centre {
                set(&mut table["centre"], point(c))
                    .map_err(|_| missing(&format!("interference.shapes[{k}].centre")))?;
            }
            if let Some(p) = &sa.polygon {
                let mut arr = Array::new();
                for v in p {
                    arr.push(point(*v));
                }
                set(&mut table["polygon"], Value::Array(arr))
                    .map_err(|_| missing(&format!("interference.shapes[{k}].polygon")))?;
            }
        }
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::tidy;

    #[test]
    fn tidy_rounds_noise_away() {
        assert_eq!(tidy(-0.33749999999999997), -0.3375);
        assert_eq!(tidy(0.1 + 0.2), 0.3);
        assert_eq!(tidy(-1e-14), 0.0);
        assert!(tidy(-1e-14).is_sign_positive());
        assert_eq!(tidy(0.186_123_456_789_4), 0.186_123_456_789);
    }
}
