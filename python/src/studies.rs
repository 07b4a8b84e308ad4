//! The studies of the CLI's commands as methods of `Scene`, through [`cableloop::job`] (the
//! calls the CLI makes): each returns a dict of the study's tables as NumPy columns (named
//! like the CSV's header) and, when `out` is given, writes the same files the command writes,
//! recordings included.

use crate::columns::columns;
use crate::error::{IntoPy, input};
use crate::input;
use crate::scene::{Body, PyScene};
use crate::watch::watched;
use cableloop::job::compensate::Named;
use cableloop::job::{self, Written};
use cableloop::record::{Recording, Target};
use cableloop::report;
use cableloop::scene::values::Positive;
use cableloop::scene::{DeltaTs, Grid, Region};
use cableloop::study::optimize::Designed;
use cableloop::study::{self, MapSpec};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// Creates `out` and runs `write` into it (the files, and the recording as `rec` says); the
/// files written and the notes go into `dict`. Without `out` a recording asked for a viewer
/// is streamed there alone (`stream`).
pub(crate) fn write_into(
    dict: &Bound<'_, PyDict>,
    out: Option<&Path>,
    rec: &Recording,
    write: impl FnOnce(&Path) -> Result<Written, cableloop::Error>,
    stream: impl FnOnce(&Target) -> Result<(), cableloop::record::RecordError>,
    notes: &[String],
) -> PyResult<()> {
    let written = match out {
        Some(dir) => {
            report::make_dir(dir).py_err()?;
            Some((dir, write(dir).py_err()?))
        }
        None => {
            if let Some(viewer) = &rec.viewer {
                let to = Target {
                    file: None,
                    viewer: Some(viewer.clone()),
                };
                stream(&to).py_err()?;
            }
            None
        }
    };
    put_written(dict, written, notes)
}

/// [`write_into`] for a study that writes no recording.
fn write_files(
    dict: &Bound<'_, PyDict>,
    out: Option<&Path>,
    write: impl FnOnce(&Path) -> Result<Written, cableloop::Error>,
    notes: &[String],
) -> PyResult<()> {
    write_into(dict, out, &Recording::file(false), write, |_| Ok(()), notes)
}

/// The notes, and the paths of what was written into a directory, into `dict`.
pub(crate) fn put_written(
    dict: &Bound<'_, PyDict>,
    written: Option<(&Path, Written)>,
    notes: &[String],
) -> PyResult<()> {
    let mut all = notes.to_vec();
    let mut files: Vec<String> = Vec::new();
    if let Some((dir, w)) = written {
        all.extend(w.notes);
        files = w
            .files
            .iter()
            .map(|f| dir.join(f).display().to_string())
            .collect();
    }
    dict.set_item("notes", all)?;
    dict.set_item("files", files)?;
    Ok(())
}

/// The map's columns (flat, in map.csv's order: y outer, x, δt innermost) shaped as its grid,
/// (ny, nx, D); text columns as NumPy arrays of str objects.
pub(crate) fn grid_shaped<'py>(
    py: Python<'py>,
    flat: &Bound<'py, PyDict>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyDict>> {
    let np = py.import("numpy")?;
    let out = PyDict::new(py);
    for (name, column) in flat.iter() {
        let kwargs = PyDict::new(py);
        if column.is_instance_of::<pyo3::types::PyList>() {
            kwargs.set_item("dtype", "object")?;
        }
        let array = np.call_method("asarray", (column,), Some(&kwargs))?;
        out.set_item(name, array.call_method1("reshape", (shape,))?)?;
    }
    Ok(out)
}

fn json<'py>(py: Python<'py>, bytes: &[u8]) -> PyResult<Bound<'py, PyAny>> {
    let text = std::str::from_utf8(bytes).map_err(|e| input(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

#[pymethods]
impl PyScene {
    /// The scene's whole study along its path, like `cableloop run`: Approaches 1 and 2, the
    /// drum model and (with `sim`) the rapier2d simulation settling every sample under
    /// `contact` (`"fixed"`/`"wrap"`, default the scene's).
    ///
    /// Returns `{"results": {column: array} of results.csv (one row per path sample and δt;
    /// θ [deg], tensions [N], lengths [m]; NaN for an empty cell), "summary": summary.json as a
    /// dict, "notes": [str], "files": [paths written]}`. With `out` (a directory) writes
    /// results.csv, summary.json, summary.md, the figures and (with `rrd`) recording.rrd.
    /// `connect` (`True`, or a viewer's URL `rerun+http://HOST:PORT/proxy`) streams the
    /// recording to a running Rerun viewer; `spawn` starts one (`rerun` on PATH) first.
    #[pyo3(signature = (out = None, sim = true, contact = None, rrd = true, connect = None, spawn = false, progress = true))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        out: Option<PathBuf>,
        sim: bool,
        contact: Option<&str>,
        rrd: bool,
        connect: Option<&Bound<'py, PyAny>>,
        spawn: bool,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rec = input::recording(rrd, connect, spawn)?;
        let scene = match &self.body {
            Body::Planar { scene, .. } => scene,
            Body::Spatial { scene: s, .. } => {
                crate::spatial::under_constrained(s)?;
                return self.run_spatial(py, s, out, sim, contact, &rec, progress);
            }
        };
        let contact = sim
            .then(|| input::contact(&scene.simulation, contact))
            .transpose()?;
        let poses = contact.map(|_| study::sim_study_poses(scene, scene.path.sample().len()));
        let outcome = watched(py, progress, poses, "simulation", |w| {
            job::run_path(scene, &self.file, contact, w)
        })?
        .py_err()?;
        let d = PyDict::new(py);
        d.set_item("results", columns(py, &outcome.results_csv)?)?;
        d.set_item("summary", json(py, &outcome.summary_json)?)?;
        write_into(
            &d,
            out.as_deref(),
            &rec,
            |dir| py.detach(|| outcome.write(dir, scene, &rec)),
            |to| py.detach(|| outcome.record(scene, to)),
            &outcome.notes,
        )?;
        Ok(d)
    }

    /// The dynamic mode, like `cableloop simulate`: P travels the path while the end-effector
    /// turns out and back (the scene's `[dynamic]`; `duration` [s] overrides its length).
    ///
    /// Returns `{"dynamic": {column: array} of dynamic.csv (one row per 1/sample_rate s),
    /// "notes", "files"}`; with `out` writes dynamic.csv and (with `rrd`) dynamic.rrd.
    /// `connect` and `spawn` stream the recording to a viewer, as in `run`.
    /// `delta_t` [N] overrides `dynamic.delta_t` (on a spatial robot with several loops, a
    /// sequence of one δt per loop).
    #[pyo3(signature = (out = None, contact = None, duration = None, rrd = true, connect = None, spawn = false, progress = true, delta_t = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        out: Option<PathBuf>,
        contact: Option<&str>,
        duration: Option<f64>,
        rrd: bool,
        connect: Option<&Bound<'py, PyAny>>,
        spawn: bool,
        progress: bool,
        delta_t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rec = input::recording(rrd, connect, spawn)?;
        let duration = duration
            .map(|s| Positive::new(s).map_err(|b| input(format!("duration: {}", b.0))))
            .transpose()?;
        let mut scene = match &self.body {
            Body::Planar { scene, .. } => scene.as_ref().clone(),
            Body::Spatial { scene: s, .. } => {
                crate::spatial::under_constrained(s)?;
                let loads = crate::spatial::dynamic_loads(s, delta_t)?;
                let s = s.as_ref().clone();
                return simulate(py, s, out, contact, duration, &loads, &rec, progress);
            }
        };
        if let Some(d) = delta_t.filter(|d| !d.is_none()) {
            let v: f64 = d
                .extract()
                .map_err(|_| input("delta_t: must be a number [N] on a planar scene"))?;
            scene.dynamic.delta_t = cableloop::scene::values::Finite::new(v)
                .map_err(|b| input(format!("delta_t: {}", b.0)))?;
        }
        let loads = cableloop::model::Loads::every(scene.dynamic.delta_t.get());
        simulate(py, scene, out, contact, duration, &loads, &rec, progress)
    }

    /// A workspace map, like `cableloop map`: θn, θm, θp, taut/stable, equilibria, Approach 2's
    /// error, the loop capacity, interference and the lowest natural frequency over a grid of
    /// positions of P. `region` (x0, x1, y0, y1) frame b [m], `grid` (nx, ny) and `delta_t`
    /// default to the scene's `[map]`; `approach2_only` skips Approach 1; `contact` is
    /// Approach 1's statics model (`"wrap"` adds `_wrap` to its columns).
    ///
    /// Returns `{"map": {column: array} of map.csv's columns shaped as the grid, (ny, nx, D):
    /// `map[c][j, i, k]` is the cell at (axes["x"][i], axes["y"][j]) and axes["delta_t"][k]
    /// (text columns as arrays of str objects), "axes": {"x": (nx,), "y": (ny,), "delta_t":
    /// (D,)}, "grid": (nx, ny), "region": (x0, x1, y0, y1), "notes", "files"}`; with `out`
    /// writes map.csv, the heatmaps and (with `rrd`) map.rrd. `connect` and `spawn` stream
    /// the recording to a viewer, as in `run`. Every long call shows a tqdm bar (when tqdm is
    /// installed and it takes over a second; `progress=False` turns it off) and stops at
    /// Ctrl-C with `KeyboardInterrupt`.
    #[pyo3(signature = (region = None, grid = None, delta_t = None, approach2_only = false, contact = None, out = None, rrd = true, connect = None, spawn = false, progress = true))]
    #[allow(clippy::too_many_arguments)]
    fn map<'py>(
        &self,
        py: Python<'py>,
        region: Option<Vec<f64>>,
        grid: Option<Vec<usize>>,
        delta_t: Option<&Bound<'py, PyAny>>,
        approach2_only: bool,
        contact: Option<&str>,
        out: Option<PathBuf>,
        rrd: bool,
        connect: Option<&Bound<'py, PyAny>>,
        spawn: bool,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rec = input::recording(rrd, connect, spawn)?;
        let scene = match &self.body {
            Body::Planar { scene, .. } if scene.robot.class().fixes_pose() => {
                // A planar held robot: its lift mapped over the plane z = 0.
                if approach2_only {
                    return Err(input(
                        "approach2_only: Approach 2 takes under-constrained robots; this one's \
                         winches fix its pose",
                    ));
                }
                let region = match input::sized(region, "region", "x0, x1, y0, y1")? {
                    Some(r) => Some(Region::new(r).map_err(|b| input(format!("region: {}", b.0)))?),
                    None => None,
                };
                let grid = match input::sized(grid, "grid", "nx, ny")? {
                    Some(g) => Some(Grid::new(g).map_err(|b| input(format!("grid: {}", b.0)))?),
                    None => None,
                };
                let delta_t = match delta_t {
                    Some(d) if !d.is_none() => Some(input::delta_t(&scene.study, Some(d))?),
                    _ => None,
                };
                let contact = input::contact(&scene.simulation, contact)?;
                let spec = cableloop::study::spatial::SpatialMapSpec::in_plane(
                    scene, region, grid, delta_t, contact,
                );
                let lifted = cableloop::scene::SpatialScene::lift(scene);
                return crate::spatial::map(py, &lifted, spec, out, &rec, progress);
            }
            Body::Planar { scene, .. } => scene,
            Body::Spatial { scene: s, .. } => {
                if !s.robot.class().fixes_pose() {
                    crate::spatial::under_constrained(s)?;
                }
                if approach2_only {
                    return Err(input(
                        "approach2_only: Approach 2 is planar; a spatial scene has no ICR map",
                    ));
                }
                let region = input::sized(region, "region", "x0, x1, y0, y1, z0, z1")?;
                let grid = input::sized(grid, "grid", "nx, ny, nz")?;
                let spec = crate::spatial::map_spec(s, region, grid, delta_t, contact)?;
                return crate::spatial::map(py, s, spec, out, &rec, progress);
            }
        };
        let region = match input::sized(region, "region", "x0, x1, y0, y1")? {
            Some(r) => Region::new(r).map_err(|b| input(format!("region: {}", b.0)))?,
            None => scene.map_region(),
        };
        let grid = match input::sized(grid, "grid", "nx, ny")? {
            Some(g) => Grid::new(g).map_err(|b| input(format!("grid: {}", b.0)))?,
            None => scene.map.grid,
        };
        let delta_t = match delta_t {
            Some(d) if !d.is_none() => DeltaTs::new(input::delta_t(&scene.study, Some(d))?)
                .map_err(|b| input(format!("delta_t: {}", b.0)))?,
            _ => scene.map_delta_t().clone(),
        };
        let spec = MapSpec {
            region: region.bounds(),
            grid: grid.size(),
            delta_t: delta_t.values(),
            approach1: !approach2_only,
            contact: input::contact(&scene.simulation, contact)?,
            mechanism: scene.mechanism,
        };
        let rows = spec.grid[1];
        // With `out`, the CLI's path: map.csv written while the grid is mapped, and its
        // columns read back from the file; without, the same bytes made in memory.
        let (outcome, csv, written) = match out.as_deref() {
            Some(dir) => {
                report::make_dir(dir).py_err()?;
                let (o, w) = watched(py, progress, Some(rows), "map", |w| {
                    job::run_map_into(dir, scene, spec, &rec, w)
                })?
                .py_err()?;
                let path = dir.join("map.csv");
                let csv = std::fs::read(&path).map_err(|e| {
                    crate::error::Error::new_err(format!("{}: {e}", path.display()))
                })?;
                (o, csv, Some((dir, w)))
            }
            None => {
                let o = watched(py, progress, Some(rows), "map", |w| {
                    job::run_map(scene, spec, w)
                })?
                .py_err()?;
                let csv = py.detach(|| o.csv()).py_err()?;
                if let Some(viewer) = &rec.viewer {
                    let to = Target {
                        file: None,
                        viewer: Some(viewer.clone()),
                    };
                    py.detach(|| o.record(scene, &to)).py_err()?;
                }
                (o, csv, None)
            }
        };
        let d = PyDict::new(py);
        let spec = &outcome.spec;
        let [nx, ny] = spec.grid;
        d.set_item(
            "map",
            grid_shaped(py, &columns(py, &csv)?, &[ny, nx, spec.delta_t.len()])?,
        )?;
        // The grid's axes, the very coordinates of the cells (map.csv's x, y, δt).
        let axes = PyDict::new(py);
        let x: Vec<f64> = (0..nx).map(|i| spec.point(i, 0).x).collect();
        let y: Vec<f64> = (0..ny).map(|j| spec.point(0, j).y).collect();
        axes.set_item("x", x.into_pyarray(py))?;
        axes.set_item("y", y.into_pyarray(py))?;
        axes.set_item("delta_t", spec.delta_t.clone().into_pyarray(py))?;
        d.set_item("axes", axes)?;
        d.set_item("grid", (nx, ny))?;
        d.set_item("region", spec.region.to_vec())?;
        put_written(&d, written, &[])?;
        Ok(d)
    }

    /// Model-based compensation, like `cableloop compensate`: the motor commands for the
    /// scene's `[compensate]` end-effector orientation computed naively, with Approach 2 (planar
    /// scenes) and with Approach 1 (in space: the statics over SO(3)), each held in the
    /// simulation.
    ///
    /// Returns `{"compensation": {column: array} of compensation.csv, "table": str (the
    /// table the CLI prints), "notes", "files"}`; with `out` writes compensation.csv and
    /// compensation.png.
    #[pyo3(signature = (out = None, contact = None, progress = true))]
    fn compensate<'py>(
        &self,
        py: Python<'py>,
        out: Option<PathBuf>,
        contact: Option<&str>,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let contact = input::contact(self.settings().1, contact)?;
        match &self.body {
            Body::Planar { scene, .. } => compensate(py, &**scene, contact, out, progress),
            Body::Spatial { scene: s, .. } => {
                crate::spatial::under_constrained(s)?;
                compensate(py, &**s, contact, out, progress)
            }
        }
    }

    /// Design optimisation, like `cableloop optimize`: the free parameters of the scene's
    /// `[optimize]` chosen to minimise the worst |θp| along the path, re-checked in the
    /// simulation with `sim`.
    ///
    /// Returns `{"scene": the optimised Scene, "toml": optimized.toml's text, "optimize":
    /// {column: array} of optimize.csv, "trace": the same of optimize_trace.csv, "table": str,
    /// "notes", "files"}`; with `out` writes optimized.toml, optimize.csv, optimize_trace.csv
    /// and the figures.
    #[pyo3(signature = (out = None, sim = true, contact = None, progress = true))]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        out: Option<PathBuf>,
        sim: bool,
        contact: Option<&str>,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let contact = input::contact(self.settings().1, contact)?;
        match &self.body {
            Body::Planar { raw, scene } => {
                optimize(py, self, &**raw, &**scene, contact, out, sim, progress)
            }
            Body::Spatial { raw, scene } => {
                crate::spatial::under_constrained(scene)?;
                optimize(py, self, &**raw, &**scene, contact, out, sim, progress)
            }
        }
    }
}

/// `Scene.optimize` on a scene of either dimension.
#[allow(clippy::too_many_arguments)]
fn optimize<'py, S: Designed + Named>(
    py: Python<'py>,
    this: &PyScene,
    raw: &S::File,
    scene: &S,
    contact: cableloop::model::ContactModel,
    out: Option<PathBuf>,
    sim: bool,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let evaluations = scene
        .optimize()
        .map(cableloop::study::optimize::evaluations);
    let outcome = watched(py, progress, evaluations, "optimising", |w| {
        job::run_optimize(&this.text, raw, scene, &this.file, contact, sim, w)
    })?
    .py_err()?;
    let d = PyDict::new(py);
    let optimised =
        PyScene::new(outcome.toml.clone(), this.file.clone()).map_err(crate::error::scene_error)?;
    d.set_item("scene", Py::new(py, optimised)?)?;
    d.set_item("toml", outcome.toml.as_str())?;
    d.set_item("optimize", columns(py, &outcome.csv)?)?;
    d.set_item("trace", columns(py, &outcome.trace_csv)?)?;
    d.set_item("table", outcome.table.as_str())?;
    let write = |dir: &Path| py.detach(|| outcome.write(dir, scene));
    write_files(&d, out.as_deref(), write, &outcome.notes)?;
    Ok(d)
}

/// `Scene.compensate` on a scene of either dimension.
fn compensate<'py, const D: usize, S>(
    py: Python<'py>,
    scene: &S,
    contact: cableloop::model::ContactModel,
    out: Option<PathBuf>,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>>
where
    S: cableloop::study::Compensated<D> + cableloop::job::compensate::Named,
{
    let rows = study::compensation_rows(scene);
    let outcome = watched(py, progress, Some(rows), "compensation", |w| {
        job::run_compensate(scene, contact, w)
    })?
    .py_err()?;
    let d = PyDict::new(py);
    d.set_item("compensation", columns(py, &outcome.csv)?)?;
    d.set_item("table", outcome.table.as_str())?;
    let write = |dir: &Path| py.detach(|| outcome.write(dir, scene));
    write_files(&d, out.as_deref(), write, &outcome.notes)?;
    Ok(d)
}

/// `Scene.simulate` on a scene of either dimension: the dynamic run under the loops' `loads`,
/// as `cableloop simulate`.
#[allow(clippy::too_many_arguments)]
fn simulate<'py, const N: usize, S: job::dynamic::Published<N>>(
    py: Python<'py>,
    mut scene: S,
    out: Option<PathBuf>,
    contact: Option<&str>,
    duration: Option<Positive>,
    loads: &cableloop::model::Loads,
    rec: &Recording,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(d) = duration {
        scene.dynamic_mut().duration = d;
    }
    let contact = input::contact(scene.simulation(), contact)?;
    let units = scene.dynamic_units();
    let outcome = watched(py, progress, Some(units), "dynamic run", |w| {
        job::run_dynamic(&scene, contact, loads, w)
    })?
    .py_err()?;
    let d = PyDict::new(py);
    d.set_item("dynamic", columns(py, &outcome.csv)?)?;
    write_into(
        &d,
        out.as_deref(),
        rec,
        |dir| py.detach(|| outcome.write(dir, &scene, rec)),
        |to| py.detach(|| outcome.record(&scene, to)),
        &outcome.notes,
    )?;
    Ok(d)
}
