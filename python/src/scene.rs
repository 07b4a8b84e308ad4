//! `cableloop.Scene`: a validated scene, its fields, and design changes that return a new one.

use crate::error::{input, scene_error};
use cableloop::scene::design::DesignFile;
use cableloop::scene::{
    self, DesignField, Scene, SceneError, SceneFile, Simulation, SpatialScene, SpatialSceneFile,
    Study, design,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// A validated scene (robot, path, study, mechanism, …), read from a TOML scene file, planar
/// (`dimension = 2`, the default) or spatial (`dimension = 3`).
///
/// Immutable: `with_design` returns a new, validated scene. Units are SI (m, kg, N, N/m);
/// points of the fixed frame b and of the platform frame p are (x, y) rows, (x, y, z) on a
/// spatial scene.
#[pyclass(name = "Scene", module = "cableloop", frozen)]
pub struct PyScene {
    /// The scene text as read (comments kept).
    pub text: String,
    /// The name of the scene in errors and reports (its path, or `<string>`).
    pub file: String,
    pub body: Body,
}

/// The scene of either dimension.
pub enum Body {
    /// The file as parsed (for design changes) and the validated scene.
    Planar {
        raw: Box<SceneFile>,
        scene: Box<Scene>,
    },
    Spatial {
        raw: Box<SpatialSceneFile>,
        scene: Box<SpatialScene>,
    },
}

impl PyScene {
    pub fn new(text: String, file: String) -> Result<Self, SceneError> {
        let body = match scene::dimension(&text, &file)? {
            3 => {
                let (raw, scene) = SpatialScene::read(&text, &file)?;
                Body::Spatial {
                    raw: Box::new(raw),
                    scene: Box::new(scene),
                }
            }
            _ => {
                let raw = scene::parse(&text, &file)?;
                let scene = Scene::from_file(&raw, &file)?;
                Body::Planar {
                    raw: Box::new(raw),
                    scene: Box::new(scene),
                }
            }
        };
        Ok(Self { text, file, body })
    }

    /// The planar scene and its file, or `InputError` naming `what` on a spatial one.
    pub fn planar(&self, what: &str) -> PyResult<(&SceneFile, &Scene)> {
        match &self.body {
            Body::Planar { raw, scene } => Ok((raw, scene)),
            Body::Spatial { .. } => Err(input(format!(
                "{what}: not built for spatial scenes yet (solve, modes, run, simulate, map, \
                 compensate, optimize, design and with_design take them)"
            ))),
        }
    }

    /// The scene's `[study]` and `[simulation]`, of either dimension.
    pub fn settings(&self) -> (&Study, &Simulation) {
        match &self.body {
            Body::Planar { scene, .. } => (&scene.study, &scene.simulation),
            Body::Spatial { scene: s, .. } => (&s.study, &s.simulation),
        }
    }

    /// The scene's dimension, 2 or 3.
    pub fn dim(&self) -> usize {
        match self.body {
            Body::Planar { .. } => 2,
            Body::Spatial { .. } => 3,
        }
    }
}

/// Rows of `dim` numbers as an (n, dim) array.
fn rows<'py>(py: Python<'py>, dim: usize, flat: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
    let n = flat.len() / dim;
    Array2::from_shape_vec((n, dim), flat)
        .expect("dim numbers per row")
        .into_pyarray(py)
}

#[pymethods]
impl PyScene {
    /// Reads and validates a scene file; raises `SceneError` naming the field, or `OSError`
    /// (`FileNotFoundError`, …) for a file that cannot be read.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        let file = path.display().to_string();
        // A file that cannot be read is an OSError (FileNotFoundError, PermissionError, …) as
        // Python's own `open` raises it; one that does not validate a SceneError.
        // `OSError(errno, strerror, filename)` is the subclass of its errno, as `open` raises.
        let text = std::fs::read_to_string(&path).map_err(|e| {
            // Python's wording: without Rust's " (os error 2)".
            let text = e.to_string();
            let strerror = text.split(" (os error").next().unwrap_or(&text).to_string();
            pyo3::exceptions::PyOSError::new_err((
                e.raw_os_error().unwrap_or(0),
                strerror,
                file.clone(),
            ))
        })?;
        Self::new(text, file).map_err(scene_error)
    }

    /// Parses and validates scene text; `name` names it in errors (default `<string>`).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(text: String, name: &str) -> PyResult<Self> {
        Self::new(text, name.to_string()).map_err(scene_error)
    }

    /// The scene's TOML text (after `with_design`, the rewritten text, comments kept).
    #[getter]
    fn toml(&self) -> &str {
        &self.text
    }

    /// Where the scene came from (its path, or the name given to `from_toml`).
    #[getter]
    fn file(&self) -> &str {
        &self.file
    }

    /// The scene file as written, as nested dicts and lists (fields left out take their
    /// defaults, which the README's schema table lists).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value: toml::Value =
            toml::from_str(&self.text).map_err(|e| input(format!("{}: {e}", self.file)))?;
        let json = serde_json::to_string(&value).map_err(|e| input(e.to_string()))?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The scene's dimension: 2 (planar) or 3 (spatial).
    #[getter]
    fn dimension(&self) -> usize {
        self.dim()
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        match &self.body {
            Body::Planar { scene, .. } => &scene.robot.name,
            Body::Spatial { scene: s, .. } => &s.robot.name,
        }
    }

    /// The robot's class from its cables and loops: `under-constrained` (the orientation
    /// follows from P: every study here), `determined` or `redundant` (the winches fix the
    /// pose: `cableloop solve` gives its tension distribution and elasto-geometric statics).
    #[getter]
    fn robot_class(&self) -> &'static str {
        match &self.body {
            Body::Planar { scene, .. } => scene.robot.class().as_str(),
            Body::Spatial { scene: s, .. } => s.robot.class().as_str(),
        }
    }

    /// Cable names, in scene order (C1 is `cables[0]`).
    #[getter]
    fn cables(&self) -> Vec<String> {
        match &self.body {
            Body::Planar { scene, .. } => {
                scene.robot.cables.iter().map(|c| c.name.clone()).collect()
            }
            Body::Spatial { scene: s, .. } => {
                s.robot.cables.iter().map(|c| c.name.clone()).collect()
            }
        }
    }

    /// Mass of the moving platform [kg].
    #[getter]
    fn mass(&self) -> f64 {
        match &self.body {
            Body::Planar { scene, .. } => scene.robot.mass,
            Body::Spatial { scene: s, .. } => s.robot.mass,
        }
    }

    /// Gravity acceleration, frame b [m/s²]: (x, y), or (x, y, z) on a spatial scene.
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        match &self.body {
            Body::Planar { scene, .. } => PyTuple::new(py, scene.robot.g_b.iter()),
            Body::Spatial { scene: s, .. } => PyTuple::new(py, s.robot.g_b.iter()),
        }
    }

    /// Centre of mass H of the platform, frame p [m]: (x, y), or (x, y, z).
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        match &self.body {
            Body::Planar { scene, .. } => PyTuple::new(py, scene.robot.h_p.iter()),
            Body::Spatial { scene: s, .. } => PyTuple::new(py, s.robot.h_p.iter()),
        }
    }

    /// Cable exits A_i, frame b [m]: an (m, 2) array, (m, 3) on a spatial scene.
    #[getter]
    fn exits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        match &self.body {
            Body::Planar { raw, .. } => {
                rows(py, 2, raw.cables.iter().flat_map(|c| c.exit).collect())
            }
            Body::Spatial { scene: s, .. } => rows(
                py,
                3,
                s.robot
                    .cables
                    .iter()
                    .flat_map(|c| c.a_b.iter().copied().collect::<Vec<_>>())
                    .collect(),
            ),
        }
    }

    /// Cable anchors B_i on the platform, frame p [m]: an (m, 2) array, (m, 3) on a spatial
    /// scene (a loop strand's anchor is where it meets the drum's rim in the paper's model).
    #[getter]
    fn anchors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        match &self.body {
            Body::Planar { raw, .. } => {
                rows(py, 2, raw.cables.iter().flat_map(|c| c.anchor).collect())
            }
            Body::Spatial { scene: s, .. } => rows(
                py,
                3,
                s.robot
                    .cables
                    .iter()
                    .flat_map(|c| c.b_p.iter().copied().collect::<Vec<_>>())
                    .collect(),
            ),
        }
    }

    /// The cable loops: one dict each with `strands` (cable names), `drum_centre` (frame p [m])
    /// and `drum_radius` [m]; on a spatial scene also `name` and `drum_axis` (frame p).
    #[getter]
    fn loops<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        match &self.body {
            Body::Planar { raw, .. } => raw
                .loops
                .iter()
                .map(|l| {
                    let d = PyDict::new(py);
                    d.set_item("strands", l.strands.clone())?;
                    d.set_item("drum_centre", (l.drum_centre[0], l.drum_centre[1]))?;
                    d.set_item("drum_radius", l.drum_radius)?;
                    Ok(d)
                })
                .collect(),
            Body::Spatial { scene: s, .. } => s
                .robot
                .loops
                .iter()
                .map(|l| {
                    let d = PyDict::new(py);
                    let names = l.strands.map(|i| s.robot.cables[i].name.clone());
                    d.set_item("name", l.name.clone())?;
                    d.set_item("strands", names.to_vec())?;
                    d.set_item("drum_centre", PyTuple::new(py, l.c_p.iter())?)?;
                    d.set_item("drum_axis", PyTuple::new(py, l.axis_p.iter())?)?;
                    d.set_item("drum_radius", l.radius)?;
                    Ok(d)
                })
                .collect(),
        }
    }

    /// The path's via points, frame b [m]: a (k, 2) array, (k, 3) on a spatial scene.
    #[getter]
    fn via_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        match &self.body {
            Body::Planar { scene, .. } => rows(
                py,
                2,
                scene.path.via_b.iter().flat_map(|v| [v.x, v.y]).collect(),
            ),
            Body::Spatial { scene: s, .. } => rows(
                py,
                3,
                s.via_b.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
            ),
        }
    }

    /// The via points' labels (`V1`, …).
    #[getter]
    fn via_names(&self) -> Vec<String> {
        match &self.body {
            Body::Planar { scene, .. } => scene.path.via_names.clone(),
            Body::Spatial { scene: s, .. } => s.via_names.clone(),
        }
    }

    /// The study's loads [N]: each a δt for every loop, or a list of one δt per loop.
    #[getter]
    fn delta_t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyList>> {
        let list = pyo3::types::PyList::empty(py);
        for l in self.settings().0.delta_t.loads() {
            match l.uniform() {
                Some(d) => list.append(d)?,
                None => list.append(l.values().to_vec())?,
            }
        }
        Ok(list)
    }

    /// The scene's contact model of the loop: `"fixed"` (the paper's anchors) or `"wrap"`
    /// (the strands leave the drum at their tangent points).
    #[getter]
    fn contact(&self) -> &'static str {
        self.settings().1.contact.name()
    }

    /// Whether the scene has a `[mechanism]` (needed by the simulation).
    #[getter]
    fn has_mechanism(&self) -> bool {
        match &self.body {
            Body::Planar { scene, .. } => scene.mechanism.is_some(),
            Body::Spatial { scene: s, .. } => s.mechanism.is_some(),
        }
    }

    /// Every design field with its value: `cables[i].exit` (frame b), `cables[i].anchor` of a
    /// plain cable (frame p), `platform.com` (frame p), `loops[j].drum_centre` (frame p),
    /// `loops[j].drum_radius` [m]. The names `with_design` and `[optimize] free` take.
    #[getter]
    fn design<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        match &self.body {
            Body::Planar { raw, .. } => design_dict(py, &**raw),
            Body::Spatial { raw, .. } => design_dict(py, &**raw),
        }
    }

    /// A new scene with design fields changed, e.g.
    /// `scene.with_design({"cables[2].exit": [0.9, 1.6], "loops[0].drum_radius": 0.05})`.
    ///
    /// Values in the frames of `design` (three coordinates a point on a spatial scene). What is
    /// attached moves with a field (a drum's strands and end-effector with `drum_centre`, the
    /// strands' anchors with `drum_radius`, the support's CoM with any mass), as in `cableloop
    /// optimize`. The new scene is validated: `SceneError` names the field that broke; an
    /// unknown name raises `InputError`.
    fn with_design(&self, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let text = match &self.body {
            Body::Planar { raw, .. } => redesigned(&self.text, &**raw, changes)?,
            Body::Spatial { raw, .. } => redesigned(&self.text, &**raw, changes)?,
        };
        Self::new(text, self.file.clone()).map_err(scene_error)
    }

    fn __repr__(&self) -> String {
        let (cables, loops, via) = match &self.body {
            Body::Planar { scene, .. } => (
                scene.robot.cables.len(),
                scene.robot.loops.len(),
                scene.path.via_b.len(),
            ),
            Body::Spatial { scene: s, .. } => {
                (s.robot.cables.len(), s.robot.loops.len(), s.via_b.len())
            }
        };
        let kind = if self.dim() == 3 { "spatial, " } else { "" };
        format!(
            "Scene({:?}: {kind}{cables} cables, {loops} loop(s), {via} via points)",
            self.file
        )
    }
}

/// The names of every design field of a scene, in the order of `design`.
fn design_names<F: DesignFile>(raw: &F) -> Vec<String> {
    let mut names = vec!["platform.com".to_string()];
    let strands = raw.strands();
    for (i, c) in raw.cable_names().into_iter().enumerate() {
        names.push(format!("cables[{i}].exit"));
        if !strands.iter().any(|l| l.contains(&c)) {
            names.push(format!("cables[{i}].anchor"));
        }
    }
    for j in 0..strands.len() {
        names.push(format!("loops[{j}].drum_centre"));
        names.push(format!("loops[{j}].drum_radius"));
    }
    names
}

/// `Scene.design` of a scene file of either dimension.
fn design_dict<'py, F: DesignFile>(py: Python<'py>, raw: &F) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for name in design_names(raw) {
        let field = scene::design_field(&name, raw).map_err(input)?;
        let v = scene::design_value(raw, field);
        match v.as_slice() {
            [r] => d.set_item(name, *r)?,
            v => d.set_item(name, v.to_vec())?,
        }
    }
    Ok(d)
}

/// The text of `text` (parsed as `raw`) with `Scene.with_design`'s changes.
fn redesigned<F: DesignFile>(text: &str, raw: &F, changes: &Bound<'_, PyDict>) -> PyResult<String> {
    let mut parsed: Vec<(DesignField, Vec<f64>)> = Vec::new();
    for (k, v) in changes.iter() {
        let name: String = k
            .extract()
            .map_err(|_| input("with_design: names must be strings"))?;
        let field = scene::design_field(name.trim(), raw)
            .map_err(|e| input(format!("with_design: {e}")))?;
        let value: Vec<f64> = match v.extract::<f64>() {
            Ok(x) => vec![x],
            Err(_) => v
                .extract()
                .map_err(|_| input(format!("with_design: `{name}` must be numbers")))?,
        };
        let dim = field.dim(F::DIM);
        if value.len() != dim || value.iter().any(|x| !x.is_finite()) {
            return Err(input(format!(
                "with_design: `{name}` takes {dim} finite number(s), got {value:?}"
            )));
        }
        parsed.push((field, value));
    }
    let after = design::set_fields(raw, &parsed);
    design::rewrite(text, raw, &after).map_err(|e| input(format!("with_design: {e}")))
}
