//! Spatial scenes from Python: `Scene.solve` over SO(3) into NumPy arrays named as the CLI's
//! JSON, and `run`, `simulate` and `map` through [`cableloop::job::spatial`] (the CLI's calls).

use crate::columns::columns;
use crate::error::IntoPy;
use crate::scene::PyScene;
use crate::studies::write_into;
use crate::watch::watched;
use cableloop::Watch;
use cableloop::job;
use cableloop::model::spatial::SpatialRobot;
use cableloop::model::{ContactModel, Loads};
use cableloop::record::{self, Recording};
use cableloop::report;
use cableloop::scene::SpatialScene;
use cableloop::solvers::spatial::{quaternion_wxyz, rotation_angle, rotation_vector, rpy};
use cableloop::study::spatial::{
    SpatialAnswer, SpatialMapSpec, answer_interference, over_pulleys, solve_loaded,
};
use nalgebra::Vector3;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::path::PathBuf;

const NAN: f64 = f64::NAN;

/// One statics model's arrays, filled point by point (N points, D loads, m cables).
struct Statics {
    suffix: &'static str,
    rpy: Vec<f64>,
    quaternion: Vec<f64>,
    angle: Vec<f64>,
    parasitic: Vec<f64>,
    parasitic_vector: Vec<f64>,
    tensions: Vec<f64>,
    lengths: Vec<f64>,
    residual: Vec<f64>,
    hessian_min_eig: Vec<f64>,
    taut: Vec<bool>,
    stable: Vec<bool>,
    slack: Vec<bool>,
    equilibria: Vec<i64>,
    /// With pulleys: B (3 per cable), β and σ per cable [m, deg], NaN for a cable without one.
    pulley_exit: Vec<f64>,
    pulley_wrap: Vec<f64>,
    swivel: Vec<f64>,
}

impl Statics {
    fn new(suffix: &'static str) -> Self {
        Self {
            suffix,
            rpy: Vec::new(),
            quaternion: Vec::new(),
            angle: Vec::new(),
            parasitic: Vec::new(),
            parasitic_vector: Vec::new(),
            tensions: Vec::new(),
            lengths: Vec::new(),
            residual: Vec::new(),
            hessian_min_eig: Vec::new(),
            taut: Vec::new(),
            stable: Vec::new(),
            slack: Vec::new(),
            equilibria: Vec::new(),
            pulley_exit: Vec::new(),
            pulley_wrap: Vec::new(),
            swivel: Vec::new(),
        }
    }

    /// One point's answers, one per δt: the physical equilibrium's fields (NaN without one)
    /// and, without one, the slack cables `solve`'s JSON names (`no_physical_slack`).
    fn push(&mut self, robot: &SpatialRobot, answers: &[SpatialAnswer]) {
        let m = robot.cables.len();
        for a in answers {
            self.equilibria.push(a.equilibria.len() as i64);
            let slack = a.no_physical_slack(robot).unwrap_or_default();
            self.slack
                .extend(robot.cables.iter().map(|c| slack.contains(&c.name)));
            let states = a
                .physical()
                .and_then(|e| over_pulleys(robot, a.contact, &a.p_b, &e.rot_bp));
            if robot.cables.iter().any(|c| c.pulley.is_some()) {
                for k in 0..m {
                    let s = states.as_ref().and_then(|v| v[k]);
                    self.pulley_exit
                        .extend(s.map_or([NAN; 3], |s| [s.exit_b.x, s.exit_b.y, s.exit_b.z]));
                    self.pulley_wrap
                        .push(s.map_or(NAN, |s| s.wrap.to_degrees()));
                    self.swivel.push(s.map_or(NAN, |s| s.swivel.to_degrees()));
                }
            }
            let Some(e) = a.physical() else {
                self.rpy.extend([NAN; 3]);
                self.quaternion.extend([NAN; 4]);
                self.angle.push(NAN);
                self.parasitic.push(NAN);
                self.parasitic_vector.extend([NAN; 3]);
                self.tensions.extend(std::iter::repeat_n(NAN, m));
                self.lengths.extend(std::iter::repeat_n(NAN, m));
                self.residual.push(NAN);
                self.hessian_min_eig.push(NAN);
                self.taut.push(false);
                self.stable.push(false);
                continue;
            };
            self.rpy.extend(rpy(&e.rot_bp).map(f64::to_degrees));
            self.quaternion.extend(quaternion_wxyz(&e.rot_bp));
            self.angle.push(rotation_angle(&e.rot_bp).to_degrees());
            let parasitic = a.parasitic();
            self.parasitic
                .push(parasitic.map_or(NAN, |r| rotation_angle(&r).to_degrees()));
            let v = parasitic.map_or(Vector3::repeat(NAN), |r| rotation_vector(&r));
            self.parasitic_vector
                .extend([v.x, v.y, v.z].map(f64::to_degrees));
            self.tensions.extend(&e.tensions);
            self.lengths.extend(&e.lengths);
            self.residual.push(e.residual);
            self.hessian_min_eig.push(if e.hessian_min_eig.is_finite() {
                e.hessian_min_eig
            } else {
                NAN
            });
            self.taut.push(e.taut);
            self.stable.push(e.stable);
        }
    }

    fn into_dict(
        self,
        py: Python<'_>,
        out: &Bound<'_, PyDict>,
        n: usize,
        d: usize,
        m: usize,
    ) -> PyResult<()> {
        let name = |k: &str| format!("{k}{}", self.suffix);
        crate::solve::put(py, out, &name("rpy_deg"), self.rpy, &[n, d, 3])?;
        crate::solve::put(py, out, &name("quaternion"), self.quaternion, &[n, d, 4])?;
        crate::solve::put(py, out, &name("angle_deg"), self.angle, &[n, d])?;
        crate::solve::put(py, out, &name("parasitic_deg"), self.parasitic, &[n, d])?;
        crate::solve::put(
            py,
            out,
            &name("parasitic_vector_deg"),
            self.parasitic_vector,
            &[n, d, 3],
        )?;
        crate::solve::put(py, out, &name("tensions"), self.tensions, &[n, d, m])?;
        crate::solve::put(py, out, &name("lengths"), self.lengths, &[n, d, m])?;
        crate::solve::put(py, out, &name("residual"), self.residual, &[n, d])?;
        crate::solve::put(
            py,
            out,
            &name("hessian_min_eig"),
            self.hessian_min_eig,
            &[n, d],
        )?;
        crate::solve::put(py, out, &name("taut"), self.taut, &[n, d])?;
        crate::solve::put(py, out, &name("stable"), self.stable, &[n, d])?;
        crate::solve::put(py, out, &name("slack"), self.slack, &[n, d, m])?;
        crate::solve::put(py, out, &name("equilibria"), self.equilibria, &[n, d])?;
        if !self.pulley_wrap.is_empty() {
            crate::solve::put(
                py,
                out,
                &name("pulley_exit"),
                self.pulley_exit,
                &[n, d, m, 3],
            )?;
            crate::solve::put(
                py,
                out,
                &name("pulley_wrap_deg"),
                self.pulley_wrap,
                &[n, d, m],
            )?;
            crate::solve::put(py, out, &name("swivel_deg"), self.swivel, &[n, d, m])?;
        }
        Ok(())
    }
}

/// `delta_t` into `out`: (D,) when every load is one δt for every loop, else (D, L), each
/// loop's δt.
/// `InputError` unless the scene's robot is under-constrained (the commands built on the
/// geometrico-static search; a determined or redundant robot's statics is `solve`'s).
pub fn under_constrained(scene: &SpatialScene) -> PyResult<()> {
    cableloop::solvers::spatial::check_architecture(&scene.robot)
        .map_err(|e| crate::error::input(e.to_string()))
}

pub fn put_loads(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    loads: &[Loads],
    loops: usize,
) -> PyResult<()> {
    let d = loads.len();
    match loads
        .iter()
        .map(Loads::uniform)
        .collect::<Option<Vec<f64>>>()
    {
        Some(v) => crate::solve::put(py, out, "delta_t", v, &[d]),
        None => {
            let flat = loads
                .iter()
                .flat_map(|l| (0..loops).map(|j| l.of(j)))
                .collect();
            crate::solve::put(py, out, "delta_t", flat, &[d, loops])
        }
    }
}

/// The dynamic run's loads: `dynamic.delta_t` on every loop, or `delta_t` (a number, or one
/// per loop).
pub fn dynamic_loads(scene: &SpatialScene, delta_t: Option<&Bound<'_, PyAny>>) -> PyResult<Loads> {
    let Some(d) = delta_t.filter(|d| !d.is_none()) else {
        return Ok(Loads::every(scene.dynamic.delta_t.get()));
    };
    let list = pyo3::types::PyList::new(d.py(), [d])?;
    Ok(crate::input::loads(&scene.study, Some(list.as_any()), scene.robot.loops.len())?.remove(0))
}

/// `Scene.solve` on a spatial scene (see its doc).
pub fn solve<'py>(
    py: Python<'py>,
    scene: &SpatialScene,
    points: &Bound<'py, PyAny>,
    delta_t: Option<&Bound<'py, PyAny>>,
    which: crate::solve::Which,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let pts = crate::input::points3(py, points)?;
    let robot = &scene.robot;
    let deltas = crate::input::loads(&scene.study, delta_t, robot.loops.len())?;
    let wrap = which.wrap && !robot.loops.is_empty();
    let (n, d, m) = (pts.len(), deltas.len(), robot.cables.len());
    type Answers = (Option<Vec<SpatialAnswer>>, Option<Vec<SpatialAnswer>>);
    let answers: Vec<Answers> = watched(py, progress, Some(n), "points", |w| {
        pts.par_iter()
            .map(|p| {
                w.go_on()?;
                w.tick();
                let at = |c| solve_loaded(robot, c, p, &deltas);
                Ok((
                    which.fixed.then(|| at(ContactModel::Fixed)),
                    wrap.then(|| at(ContactModel::Wrap)),
                ))
            })
            .collect::<Result<Vec<_>, cableloop::Error>>()
    })?
    .py_err()?;
    let mut fixed = which.fixed.then(|| Statics::new(""));
    let mut drum = wrap.then(|| Statics::new("_wrap"));
    for (f, w) in &answers {
        if let (Some(c), Some(a)) = (fixed.as_mut(), f) {
            c.push(robot, a);
        }
        if let (Some(c), Some(a)) = (drum.as_mut(), w) {
            c.push(robot, a);
        }
    }
    let out = PyDict::new(py);
    let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    crate::solve::put(py, &out, "p", flat, &[n, 3])?;
    put_loads(py, &out, &deltas, robot.loops.len())?;
    out.set_item(
        "cables",
        robot
            .cables
            .iter()
            .map(|c| c.name.clone())
            .collect::<Vec<_>>(),
    )?;
    for c in [fixed, drum].into_iter().flatten() {
        c.into_dict(py, &out, n, d, m)?;
    }
    // With `[interference]`: each physical equilibrium's pairs (None without one), (N, D)
    // nested lists, as the JSON's `interference` of each statics object.
    if let Some(k) = scene.interference_checker() {
        for (w, pick) in [("", 0), ("_wrap", 1)] {
            let lists: Option<Vec<Vec<Option<Vec<String>>>>> = answers
                .iter()
                .map(|a| {
                    let at = if pick == 0 {
                        a.0.as_ref()
                    } else {
                        a.1.as_ref()
                    }?;
                    Some(at.iter().map(|x| answer_interference(&k, x)).collect())
                })
                .collect();
            if let Some(l) = lists {
                out.set_item(format!("interference{w}"), l)?;
            }
        }
    }
    Ok(out)
}

impl PyScene {
    /// `Scene.run` on a spatial scene: the statics at every via point and δt under both
    /// contact models and (with `sim`) the rapier3d simulation, as `cableloop run`.
    #[allow(clippy::too_many_arguments)]
    pub fn run_spatial<'py>(
        &self,
        py: Python<'py>,
        scene: &SpatialScene,
        out: Option<PathBuf>,
        sim: bool,
        contact: Option<&str>,
        rec: &Recording,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let contact = sim
            .then(|| crate::input::contact(&scene.simulation, contact))
            .transpose()?;
        let poses = contact.map(|_| scene.via_b.len() * scene.study.delta_t.len());
        let outcome = watched(py, progress, poses, "simulation", |w| {
            job::spatial::run_spatial(scene, contact, w)
        })?
        .py_err()?;
        let csv = report::spatial_results_csv(&scene.robot, &outcome.rows, outcome.sim).py_err()?;
        let d = PyDict::new(py);
        d.set_item("results", columns(py, &csv)?)?;
        write_into(
            &d,
            out.as_deref(),
            rec,
            |dir| py.detach(|| outcome.write(dir, scene, rec)),
            |to| {
                py.detach(|| {
                    record::write_spatial_recording(to, scene, &outcome.rows, outcome.sim, "θp")
                })
            },
            &outcome.notes,
        )?;
        Ok(d)
    }
}

/// The map of a spatial scene: `region` (x0, x1, y0, y1, z0, z1) and `grid` (nx, ny, nz)
/// default as the CLI's (the via points' box grown by 0.2 m at their mean height; 21 × 21 × 1),
/// `delta_t` the scene's study.
pub fn map_spec(
    scene: &SpatialScene,
    region: Option<[f64; 6]>,
    grid: Option<[usize; 3]>,
    delta_t: Option<&Bound<'_, PyAny>>,
    contact: Option<&str>,
) -> PyResult<SpatialMapSpec> {
    let region = region.unwrap_or_else(|| SpatialMapSpec::default_region(scene));
    if region.iter().any(|v| !v.is_finite()) {
        return Err(crate::error::input(format!(
            "region: every bound must be finite, got {region:?}"
        )));
    }
    let grid = grid.unwrap_or(SpatialMapSpec::DEFAULT_GRID);
    if grid.contains(&0) {
        return Err(crate::error::input(format!(
            "grid: every count must be at least 1, got {grid:?}"
        )));
    }
    let delta_t = crate::input::loads(&scene.study, delta_t, scene.robot.loops.len())?;
    Ok(SpatialMapSpec {
        region,
        grid,
        delta_t,
        contact: crate::input::contact(&scene.simulation, contact)?,
    })
}

/// A spatial map: the equilibria of an under-constrained robot, or a held robot's
/// wrench-feasible layer.
enum MapOutcome {
    Equilibria(job::spatial::SpatialMapOutcome),
    Held(job::held::HeldMapOutcome),
}

impl MapOutcome {
    fn spec(&self) -> &SpatialMapSpec {
        match self {
            Self::Equilibria(o) => &o.spec,
            Self::Held(o) => &o.spec,
        }
    }

    fn csv(&self) -> &[u8] {
        match self {
            Self::Equilibria(o) => &o.csv,
            Self::Held(o) => &o.csv,
        }
    }

    fn write(
        &self,
        dir: &std::path::Path,
        scene: &SpatialScene,
        rec: &Recording,
    ) -> Result<job::Written, cableloop::Error> {
        match self {
            Self::Equilibria(o) => o.write(dir, scene, rec),
            Self::Held(o) => o.write(dir, scene, rec),
        }
    }

    fn record(&self, scene: &SpatialScene, to: &record::Target) -> Result<(), record::RecordError> {
        match self {
            Self::Equilibria(o) => o.record(scene, to),
            Self::Held(o) => o.record(scene, to),
        }
    }
}

/// `Scene.map` on a spatial scene: map.csv's columns shaped (nz, ny, nx, D) with the axes (on
/// a determined or redundant robot the wrench-feasible layer's, `cableloop map`'s).
pub fn map<'py>(
    py: Python<'py>,
    scene: &SpatialScene,
    spec: SpatialMapSpec,
    out: Option<PathBuf>,
    rec: &Recording,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let rows = spec.grid[1] * spec.grid[2];
    let outcome = watched(py, progress, Some(rows), "map", |w| {
        if scene.robot.class().fixes_pose() {
            job::held::map_held(scene, spec, w).map(MapOutcome::Held)
        } else {
            job::spatial::run_spatial_map(scene, spec, w).map(MapOutcome::Equilibria)
        }
    })?
    .py_err()?;
    let s = outcome.spec();
    let [nx, ny, nz] = s.grid;
    let d = PyDict::new(py);
    let shape = [nz, ny, nx, s.delta_t.len()];
    d.set_item(
        "map",
        crate::studies::grid_shaped(py, &columns(py, outcome.csv())?, &shape)?,
    )?;
    let axes = PyDict::new(py);
    let x: Vec<f64> = (0..nx).map(|i| s.point(i, 0, 0).x).collect();
    let y: Vec<f64> = (0..ny).map(|j| s.point(0, j, 0).y).collect();
    let z: Vec<f64> = (0..nz).map(|k| s.point(0, 0, k).z).collect();
    axes.set_item("x", x.into_pyarray(py))?;
    axes.set_item("y", y.into_pyarray(py))?;
    axes.set_item("z", z.into_pyarray(py))?;
    put_loads(py, &axes, &s.delta_t, scene.robot.loops.len())?;
    d.set_item("axes", axes)?;
    d.set_item("grid", (nx, ny, nz))?;
    d.set_item("region", s.region.to_vec())?;
    write_into(
        &d,
        out.as_deref(),
        rec,
        |dir| py.detach(|| outcome.write(dir, scene, rec)),
        |to| py.detach(|| outcome.record(scene, to)),
        &[],
    )?;
    Ok(d)
}
