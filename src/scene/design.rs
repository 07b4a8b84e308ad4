//! Design vectors: the free parameters of a scene's `[optimize]` section as one vector of
//! numbers, applied back to the scene file (parsed, and as TOML text that keeps the user's
//! comments), in either dimension: the rules are written once over [`DesignFile`], which
//! planar and spatial scene files implement (where each value is, how it is written).
//!
//! Moving a design parameter moves what is attached to it, so that the changed scene is still
//! valid and still the same robot otherwise:
//! - `loops[j].drum_centre`: the strands' anchors move with the drum; for a simulated loop (in
//!   the plane the first, in space each) the end-effector's axis moves too (it is geared to the
//!   drum), and so do the interference shapes on that loop's drum and end-effector;
//! - `loops[j].drum_radius`: the strands' anchors stay on the rim, on the same side of the drum;
//! - whenever the platform's CoM, a drum or an end-effector moves, the support's CoM is set
//!   so that the parts still add up to `platform.com` (`mechanism.support.com`).

use super::spatial::{Point3, SpatialSceneFile};
use super::values::{Finite, Positive};
use super::{DesignField, Optimize, SceneFile};
use crate::model::interference::Body;
use toml_edit::{Array, DocumentMut, Item, Value};

/// A value in a scene file that a design change can set: a point (its coordinates, frames as
/// in the file), a radius, or a shape's list of points (flattened, `DIM` numbers a point).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// `platform.com`.
    Com,
    /// `cables[i].exit`.
    Exit(usize),
    /// `cables[i].anchor`.
    Anchor(usize),
    /// `loops[j].drum_centre`.
    DrumCentre(usize),
    /// `loops[j].drum_radius`.
    DrumRadius(usize),
    /// `mechanism.support.com`.
    SupportCom,
    /// Loop j's end-effector centre (`mechanism.end_effector.centre` in the plane, where only
    /// the first loop has one; `mechanism.loops[j].ee_centre` in space).
    EeCentre(usize),
    /// `interference.shapes[k].centre`.
    ShapeCentre(usize),
    /// `interference.shapes[k].polygon` (plane) or `.hull` (space).
    ShapePoints(usize),
}

/// One step of a value's path in the TOML document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    Name(&'static str),
    At(usize),
}

/// The articulated parts' masses: the platform's (total), the support's, and each other part's
/// mass with the place of its centre (drums, end-effectors) [kg].
#[derive(Debug, Clone, PartialEq)]
pub struct Parts {
    pub total: f64,
    pub support: f64,
    pub others: Vec<(f64, Place)>,
}

/// A scene file of either dimension as the design rules see it: the values they read and set,
/// where each is written in the text, and which parts ride on which loop.
pub trait DesignFile: Clone {
    /// The space's dimension: numbers in a point.
    const DIM: usize;
    fn cable_names(&self) -> Vec<&str>;
    /// Each loop's `[first, second]` strand names.
    fn strands(&self) -> Vec<[&str; 2]>;
    /// The value at `at`, `None` where the file has none.
    fn get(&self, at: Place) -> Option<Vec<f64>>;
    /// Sets the value at `at` (which [`Self::get`] has).
    fn set(&mut self, at: Place, v: &[f64]);
    /// Every place the file has that a design change can touch.
    fn places(&self) -> Vec<Place>;
    /// Where `at` is written in the text.
    fn path(at: Place) -> Vec<Key>;
    /// The articulated parts, where the file has them.
    fn parts(&self) -> Option<Parts>;
    /// What moves with loop j's drum centre: its end-effector's centre and the interference
    /// shapes on its drum and end-effector.
    fn riding(&self, j: usize) -> Vec<Place>;
}

/// The scene's place of a design field.
pub fn place(field: DesignField) -> Place {
    match field {
        DesignField::Exit(i) => Place::Exit(i),
        DesignField::Anchor(i) => Place::Anchor(i),
        DesignField::Com => Place::Com,
        DesignField::DrumCentre(j) => Place::DrumCentre(j),
        DesignField::DrumRadius(j) => Place::DrumRadius(j),
    }
}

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
            (0..f.lower.len())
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
pub fn design_vector<F: DesignFile>(opt: &Optimize, raw: &F) -> Vec<f64> {
    coordinates(opt)
        .iter()
        .map(|c| super::design_value(raw, opt.free[c.parameter].field)[c.axis])
        .collect()
}

/// The scene file with the design vector `x` applied (see the module's rules).
pub fn apply<F: DesignFile>(raw: &F, opt: &Optimize, x: &[f64]) -> F {
    let coordinates = coordinates(opt);
    let changes = coordinates
        .iter()
        .zip(x)
        .map(|(c, &v)| (opt.free[c.parameter].field, c.axis, v));
    apply_coordinates(raw, changes)
}

/// The scene file with design fields set to new values (`value` has one number per
/// coordinate, frames as in the scene file), the attached parts moved by the module's rules.
pub fn set_fields<F: DesignFile>(raw: &F, changes: &[(DesignField, Vec<f64>)]) -> F {
    let coordinates = changes.iter().flat_map(|(field, value)| {
        value
            .iter()
            .enumerate()
            .map(move |(axis, &v)| (*field, axis, v))
    });
    apply_coordinates(raw, coordinates)
}

/// The one core of [`apply`] and [`set_fields`]: each `(field, axis, value)` in turn.
fn apply_coordinates<F: DesignFile>(
    raw: &F,
    changes: impl Iterator<Item = (DesignField, usize, f64)>,
) -> F {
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

/// Adds `d` to coordinate `axis` of every point at `at`.
fn shift<F: DesignFile>(out: &mut F, at: Place, axis: usize, d: f64) {
    if let Some(mut v) = out.get(at) {
        v.iter_mut()
            .skip(axis)
            .step_by(F::DIM)
            .for_each(|c| *c += d);
        out.set(at, &v);
    }
}

/// The cable indices of loop j's strands.
fn strand_cables<F: DesignFile>(out: &F, j: usize) -> Vec<usize> {
    let strands = out.strands()[j].map(str::to_string);
    let names = out.cable_names();
    (0..names.len())
        .filter(|&i| strands.iter().any(|s| s == names[i]))
        .collect()
}

/// Sets one coordinate of one design field; whether a mass moved.
fn apply_one<F: DesignFile>(out: &mut F, field: DesignField, axis: usize, v: f64) -> bool {
    let at = place(field);
    let Some(mut value) = out.get(at) else {
        return false;
    };
    match field {
        DesignField::Exit(_) | DesignField::Anchor(_) | DesignField::Com => {
            value[axis] = v;
            out.set(at, &value);
            matches!(field, DesignField::Com)
        }
        DesignField::DrumCentre(j) => {
            let d = v - value[axis];
            value[axis] = v;
            out.set(at, &value);
            for i in strand_cables(out, j) {
                shift(out, Place::Anchor(i), axis, d);
            }
            for p in out.riding(j) {
                shift(out, p, axis, d);
            }
            true
        }
        DesignField::DrumRadius(j) => {
            let Some(centre) = out.get(Place::DrumCentre(j)) else {
                return false;
            };
            let scale = v / value[0];
            out.set(at, &[v]);
            for i in strand_cables(out, j) {
                if let Some(mut a) = out.get(Place::Anchor(i)) {
                    for (a, c) in a.iter_mut().zip(&centre) {
                        *a = c + (*a - c) * scale;
                    }
                    out.set(Place::Anchor(i), &a);
                }
            }
            false
        }
    }
}

/// Rounds every changed number of the design-touched values with [`tidy`], so that the file
/// written is exactly the design evaluated (a coordinate that did not change keeps every digit:
/// a closed bound on it still holds).
fn tidy_changes<F: DesignFile>(raw: &F, out: &mut F) {
    for at in raw.places() {
        let (Some(before), Some(mut after)) = (raw.get(at), out.get(at)) else {
            continue;
        };
        if before != after {
            for (a, b) in after.iter_mut().zip(&before) {
                if a != b {
                    *a = tidy(*a);
                }
            }
            out.set(at, &after);
        }
    }
}

/// Sets `mechanism.support.com` so that the parts add up to `platform.com` again.
fn rebalance_support<F: DesignFile>(out: &mut F) {
    let (
        Some(Parts {
            total,
            support,
            others,
        }),
        Some(com),
        Some(mut s),
    ) = (out.parts(), out.get(Place::Com), out.get(Place::SupportCom))
    else {
        return;
    };
    let centres: Vec<(f64, Vec<f64>)> = others
        .iter()
        .filter_map(|&(m, at)| Some((m, out.get(at)?)))
        .collect();
    for k in 0..F::DIM {
        let rest = centres.iter().fold(0.0, |r, (m, c)| r + m * c[k]);
        s[k] = (total * com[k] - rest) / support;
    }
    out.set(Place::SupportCom, &s);
}

/// A number as written: rounded to 1e-12 (far below the scene's 1e-9 geometry tolerance), so
/// that arithmetic noise such as −0.33749999999999997 reads −0.3375.
fn tidy(v: f64) -> f64 {
    let r = (v * 1e12).round() / 1e12;
    if r == 0.0 { 0.0 } else { r }
}

/// A value as TOML: a number for a radius, an array for a point, an array of points for a
/// shape's list.
fn toml_value<F: DesignFile>(at: Place, v: &[f64]) -> Value {
    let point = |p: &[f64]| {
        let mut a = Array::new();
        p.iter().for_each(|c| a.push(*c));
        Value::Array(a)
    };
    match at {
        Place::DrumRadius(_) => Value::from(v[0]),
        Place::ShapePoints(_) => {
            let mut arr = Array::new();
            v.chunks(F::DIM).for_each(|p| arr.push(point(p)));
            Value::Array(arr)
        }
        _ => point(v),
    }
}

/// `at`'s name as written (`cables[2].anchor`).
fn name<F: DesignFile>(at: Place) -> String {
    let mut out = String::new();
    for k in F::path(at) {
        match k {
            Key::Name(n) if out.is_empty() => out.push_str(n),
            Key::Name(n) => {
                out.push('.');
                out.push_str(n);
            }
            Key::At(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// Sets the value of an item, keeping the comment after the value.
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
pub fn rewrite<F: DesignFile>(text: &str, before: &F, after: &F) -> Result<String, String> {
    let mut doc: DocumentMut = text.parse().map_err(|e| format!("{e}"))?;
    for at in before.places() {
        let Some(v) = after.get(at).filter(|a| before.get(at).as_ref() != Some(a)) else {
            continue;
        };
        let missing = || format!("{} is not in the file as a plain value", name::<F>(at));
        let mut item = doc.as_item_mut();
        for k in F::path(at) {
            item = match k {
                Key::Name(n) => item.get_mut(n),
                Key::At(i) => item.get_mut(i),
            }
            .ok_or_else(missing)?;
        }
        set(item, toml_value::<F>(at, &v)).map_err(|_| missing())?;
    }
    Ok(doc.to_string())
}

/// A point of a planar scene file as a vector.
fn plain(p: &[f64; 2]) -> Vec<f64> {
    p.to_vec()
}

fn set_plain(p: &mut [f64; 2], v: &[f64]) {
    p.copy_from_slice(&v[..2]);
}

impl DesignFile for SceneFile {
    const DIM: usize = 2;

    fn cable_names(&self) -> Vec<&str> {
        self.cables.iter().map(|c| c.name.as_str()).collect()
    }

    fn strands(&self) -> Vec<[&str; 2]> {
        self.loops
            .iter()
            .map(|l| [l.strands[0].as_str(), l.strands[1].as_str()])
            .collect()
    }

    fn get(&self, at: Place) -> Option<Vec<f64>> {
        let shape = |k: usize| self.interference.as_ref()?.shapes.get(k);
        Some(match at {
            Place::Com => plain(&self.platform.com),
            Place::Exit(i) => plain(&self.cables.get(i)?.exit),
            Place::Anchor(i) => plain(&self.cables.get(i)?.anchor),
            Place::DrumCentre(j) => plain(&self.loops.get(j)?.drum_centre),
            Place::DrumRadius(j) => vec![self.loops.get(j)?.drum_radius],
            Place::SupportCom => plain(&self.mechanism.as_ref()?.support.com),
            Place::EeCentre(0) => plain(&self.mechanism.as_ref()?.end_effector.centre),
            Place::EeCentre(_) => return None,
            Place::ShapeCentre(k) => plain(shape(k)?.centre.as_ref()?),
            Place::ShapePoints(k) => shape(k)?.polygon.as_ref()?.concat(),
        })
    }

    fn set(&mut self, at: Place, v: &[f64]) {
        match at {
            Place::Com => set_plain(&mut self.platform.com, v),
            Place::Exit(i) => set_plain(&mut self.cables[i].exit, v),
            Place::Anchor(i) => set_plain(&mut self.cables[i].anchor, v),
            Place::DrumCentre(j) => set_plain(&mut self.loops[j].drum_centre, v),
            Place::DrumRadius(j) => self.loops[j].drum_radius = v[0],
            Place::SupportCom => {
                if let Some(m) = self.mechanism.as_mut() {
                    set_plain(&mut m.support.com, v)
                }
            }
            Place::EeCentre(_) => {
                if let Some(m) = self.mechanism.as_mut() {
                    set_plain(&mut m.end_effector.centre, v)
                }
            }
            Place::ShapeCentre(k) => {
                if let Some(c) =
                    shape_mut(&mut self.interference, k).and_then(|s| s.centre.as_mut())
                {
                    set_plain(c, v)
                }
            }
            Place::ShapePoints(k) => {
                if let Some(p) =
                    shape_mut(&mut self.interference, k).and_then(|s| s.polygon.as_mut())
                {
                    p.iter_mut()
                        .zip(v.chunks(2))
                        .for_each(|(p, c)| set_plain(p, c));
                }
            }
        }
    }

    fn places(&self) -> Vec<Place> {
        every_place(
            self,
            self.cables.len(),
            self.loops.len(),
            1,
            shapes(&self.interference),
        )
    }

    fn path(at: Place) -> Vec<Key> {
        let ee = vec![
            Key::Name("mechanism"),
            Key::Name("end_effector"),
            Key::Name("centre"),
        ];
        common_path(at, ee, "polygon")
    }

    fn parts(&self) -> Option<Parts> {
        let m = self.mechanism.as_ref()?;
        self.loops.first()?;
        Some(Parts {
            total: self.platform.mass,
            support: m.support.mass,
            others: vec![
                (m.drum.mass, Place::DrumCentre(0)),
                (m.end_effector.mass, Place::EeCentre(0)),
            ],
        })
    }

    fn riding(&self, j: usize) -> Vec<Place> {
        if j != 0 {
            return Vec::new();
        }
        let mut out = vec![Place::EeCentre(0)];
        if let Some(i) = &self.interference {
            for (k, s) in i.shapes.iter().enumerate() {
                if matches!(s.body, Body::Drum | Body::EndEffector) {
                    out.extend([Place::ShapeCentre(k), Place::ShapePoints(k)]);
                }
            }
        }
        out
    }
}

fn finite(v: &Point3) -> Vec<f64> {
    v.iter().map(|c| c.get()).collect()
}

/// Sets a spatial point; a coordinate that is not finite (which the finite bounds and scales
/// of a design cannot make) keeps its value.
fn set_finite(p: &mut Point3, v: &[f64]) {
    for (c, x) in p.iter_mut().zip(v) {
        if let Ok(f) = Finite::new(*x) {
            *c = f;
        }
    }
}

fn set_array(p: &mut [f64; 3], v: &[f64]) {
    p.copy_from_slice(&v[..3]);
}

impl DesignFile for SpatialSceneFile {
    const DIM: usize = 3;

    fn cable_names(&self) -> Vec<&str> {
        self.cables.iter().map(|c| c.name.as_str()).collect()
    }

    fn strands(&self) -> Vec<[&str; 2]> {
        self.loops
            .iter()
            .map(|l| [l.strands[0].as_str(), l.strands[1].as_str()])
            .collect()
    }

    fn get(&self, at: Place) -> Option<Vec<f64>> {
        let shape = |k: usize| self.interference.as_ref()?.shapes.get(k);
        Some(match at {
            Place::Com => finite(&self.platform.com),
            Place::Exit(i) => finite(&self.cables.get(i)?.exit),
            Place::Anchor(i) => finite(&self.cables.get(i)?.anchor),
            Place::DrumCentre(j) => finite(&self.loops.get(j)?.drum_centre),
            Place::DrumRadius(j) => vec![self.loops.get(j)?.drum_radius.get()],
            Place::SupportCom => finite(&self.mechanism.as_ref()?.support.com),
            Place::EeCentre(j) => finite(&self.mechanism.as_ref()?.loops.get(j)?.ee_centre),
            Place::ShapeCentre(k) => shape(k)?.centre.as_ref()?.to_vec(),
            Place::ShapePoints(k) => shape(k)?.hull.as_ref()?.concat(),
        })
    }

    fn set(&mut self, at: Place, v: &[f64]) {
        match at {
            Place::Com => set_finite(&mut self.platform.com, v),
            Place::Exit(i) => set_finite(&mut self.cables[i].exit, v),
            Place::Anchor(i) => set_finite(&mut self.cables[i].anchor, v),
            Place::DrumCentre(j) => set_finite(&mut self.loops[j].drum_centre, v),
            Place::DrumRadius(j) => {
                if let Ok(r) = Positive::new(v[0]) {
                    self.loops[j].drum_radius = r;
                }
            }
            Place::SupportCom => {
                if let Some(m) = self.mechanism.as_mut() {
                    set_finite(&mut m.support.com, v)
                }
            }
            Place::EeCentre(j) => {
                if let Some(l) = self.mechanism.as_mut().and_then(|m| m.loops.get_mut(j)) {
                    set_finite(&mut l.ee_centre, v)
                }
            }
            Place::ShapeCentre(k) => {
                if let Some(c) =
                    shape_mut(&mut self.interference, k).and_then(|s| s.centre.as_mut())
                {
                    set_array(c, v)
                }
            }
            Place::ShapePoints(k) => {
                if let Some(p) = shape_mut(&mut self.interference, k).and_then(|s| s.hull.as_mut())
                {
                    p.iter_mut()
                        .zip(v.chunks(3))
                        .for_each(|(p, c)| set_array(p, c));
                }
            }
        }
    }

    fn places(&self) -> Vec<Place> {
        let ees = self.mechanism.as_ref().map_or(0, |m| m.loops.len());
        every_place(
            self,
            self.cables.len(),
            self.loops.len(),
            ees,
            shapes(&self.interference),
        )
    }

    fn path(at: Place) -> Vec<Key> {
        let j = if let Place::EeCentre(j) = at { j } else { 0 };
        let ee = vec![
            Key::Name("mechanism"),
            Key::Name("loops"),
            Key::At(j),
            Key::Name("ee_centre"),
        ];
        common_path(at, ee, "hull")
    }

    fn parts(&self) -> Option<Parts> {
        let m = self.mechanism.as_ref()?;
        let mut parts = Vec::new();
        for (j, l) in m.loops.iter().enumerate() {
            parts.push((l.drum_mass.get(), Place::DrumCentre(j)));
            parts.push((l.ee_mass.get(), Place::EeCentre(j)));
        }
        Some(Parts {
            total: self.platform.mass.get(),
            support: m.support.mass.get(),
            others: parts,
        })
    }

    fn riding(&self, j: usize) -> Vec<Place> {
        let mut out = vec![Place::EeCentre(j)];
        let names: Vec<String> = self
            .loops
            .iter()
            .enumerate()
            .map(|(k, l)| l.name.clone().unwrap_or_else(|| format!("loop{}", k + 1)))
            .collect();
        if let Some(i) = &self.interference {
            for (k, s) in i.shapes.iter().enumerate() {
                let on = match &s.loop_name {
                    Some(n) => names.iter().position(|m| m == n) == Some(j),
                    None => j == 0,
                };
                if on && matches!(s.body, Body::Drum | Body::EndEffector) {
                    out.extend([Place::ShapeCentre(k), Place::ShapePoints(k)]);
                }
            }
        }
        out
    }
}

fn shape_mut<const N: usize>(
    i: &mut Option<super::file::InterferenceFile<N>>,
    k: usize,
) -> Option<&mut super::file::ShapeFile<N>> {
    i.as_mut()?.shapes.get_mut(k)
}

/// How many shapes an `[interference]` section has.
fn shapes<const N: usize>(i: &Option<super::file::InterferenceFile<N>>) -> usize {
    i.as_ref().map_or(0, |i| i.shapes.len())
}

/// Every place of a file with these counts that it has a value at.
fn every_place<F: DesignFile>(
    file: &F,
    cables: usize,
    loops: usize,
    end_effectors: usize,
    shapes: usize,
) -> Vec<Place> {
    let mut out = vec![Place::Com, Place::SupportCom];
    out.extend((0..cables).flat_map(|i| [Place::Exit(i), Place::Anchor(i)]));
    out.extend((0..loops).flat_map(|j| [Place::DrumCentre(j), Place::DrumRadius(j)]));
    out.extend((0..end_effectors).map(Place::EeCentre));
    out.extend((0..shapes).flat_map(|k| [Place::ShapeCentre(k), Place::ShapePoints(k)]));
    out.retain(|&at| file.get(at).is_some());
    out
}

fn shape_path(k: usize, field: &'static str) -> Vec<Key> {
    vec![
        Key::Name("interference"),
        Key::Name("shapes"),
        Key::At(k),
        Key::Name(field),
    ]
}

/// Where `at` is written: `ee` is the end-effector centre's path, `points` the name of a
/// shape's list of points.
fn common_path(at: Place, ee: Vec<Key>, points: &'static str) -> Vec<Key> {
    let indexed = |table: &'static str, i: usize, field: &'static str| {
        vec![Key::Name(table), Key::At(i), Key::Name(field)]
    };
    match at {
        Place::Com => vec![Key::Name("platform"), Key::Name("com")],
        Place::Exit(i) => indexed("cables", i, "exit"),
        Place::Anchor(i) => indexed("cables", i, "anchor"),
        Place::DrumCentre(j) => indexed("loops", j, "drum_centre"),
        Place::DrumRadius(j) => indexed("loops", j, "drum_radius"),
        Place::SupportCom => vec![
            Key::Name("mechanism"),
            Key::Name("support"),
            Key::Name("com"),
        ],
        Place::ShapeCentre(k) => shape_path(k, "centre"),
        Place::ShapePoints(k) => shape_path(k, points),
        Place::EeCentre(_) => ee,
    }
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
