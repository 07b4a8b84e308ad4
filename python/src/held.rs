//! `Scene.solve` on a determined or redundant spatial robot (`cableloop::study::held`): the
//! arrays of `cableloop solve`'s JSON for a pose held by the winches, and `Scene.map` through
//! [`cableloop::job::held`] (the CLI's calls).

use crate::error::IntoPy;
use crate::solve::put;
use crate::watch::watched;
use cableloop::Watch;
use cableloop::model::ContactModel;
use cableloop::scene::{SpatialScene, Tensions};
use cableloop::solvers::distribution::{Distribution, Method, NoDistribution};
use cableloop::solvers::spatial::{angle_between, quaternion_wxyz, rpy};
use cableloop::study::held::{HeldAnswer, solve_held};
use nalgebra::Rotation3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

const NAN: f64 = f64::NAN;

/// One contact model's arrays, filled point by point (N points, D loads, m cables, L loops).
#[derive(Default)]
struct Held {
    winch_lengths: Vec<f64>,
    winch_tensions: Vec<f64>,
    winch_margin: Vec<f64>,
    redundancy: Vec<i64>,
    /// Per method in [`Method::ALL`]'s order: tensions (N, D, m), margin (N, D).
    distribution: [Vec<f64>; 2],
    margin: [Vec<f64>; 2],
    p_rest: Vec<f64>,
    rpy_deg: Vec<f64>,
    quaternion: Vec<f64>,
    tilt_deg: Vec<f64>,
    displacement: Vec<f64>,
    drum_deg: Vec<f64>,
    tensions: Vec<f64>,
    taut: Vec<bool>,
    stable: Vec<bool>,
}

fn tensions_or_nan(d: &Result<Distribution, NoDistribution>, m: usize) -> (Vec<f64>, f64) {
    match d {
        Ok(d) => (d.tensions.as_slice().to_vec(), d.margin),
        Err(_) => (vec![NAN; m], NAN),
    }
}

impl Held {
    fn push(&mut self, a: &HeldAnswer, m: usize, loops: usize) {
        match &a.winches {
            Ok(w) => {
                self.winch_lengths.extend(&w.lengths);
                self.winch_tensions.extend(w.distribution.tensions.iter());
                self.winch_margin.push(w.distribution.margin);
                self.redundancy.push(w.distribution.redundancy as i64);
            }
            Err(_) => {
                self.winch_lengths.extend(vec![NAN; m]);
                self.winch_tensions.extend(vec![NAN; m]);
                self.winch_margin.push(NAN);
                self.redundancy.push(-1);
            }
        }
        for load in &a.loads {
            for (k, (_, d)) in load.distributions.iter().enumerate() {
                let (t, margin) = tensions_or_nan(d, m);
                self.distribution[k].extend(t);
                self.margin[k].push(margin);
            }
            match &load.rest {
                Some(Ok(e)) => {
                    let (p, rot) = (&e.pose.p_b, &e.pose.rot_bp);
                    self.p_rest.extend([p.x, p.y, p.z]);
                    self.rpy_deg.extend(rpy(rot).map(f64::to_degrees));
                    self.quaternion.extend(quaternion_wxyz(rot));
                    self.tilt_deg
                        .push(angle_between(rot, &a.rot_bp).to_degrees());
                    self.displacement.push((p - a.p_b).norm());
                    self.drum_deg
                        .extend(e.pose.phi.iter().map(|f| f.to_degrees()));
                    self.tensions.extend(&e.tensions);
                    self.taut.push(e.slack.is_empty());
                    self.stable.push(e.stable);
                }
                _ => {
                    self.p_rest.extend([NAN; 3]);
                    self.rpy_deg.extend([NAN; 3]);
                    self.quaternion.extend([NAN; 4]);
                    self.tilt_deg.push(NAN);
                    self.displacement.push(NAN);
                    self.drum_deg.extend(vec![NAN; loops]);
                    self.tensions.extend(vec![NAN; m]);
                    self.taut.push(false);
                    self.stable.push(false);
                }
            }
        }
    }

    fn into_dict(
        self,
        py: Python<'_>,
        out: &Bound<'_, PyDict>,
        w: &str,
        [n, d, m, l]: [usize; 4],
    ) -> PyResult<()> {
        put(
            py,
            out,
            &format!("winch_lengths{w}"),
            self.winch_lengths,
            &[n, m],
        )?;
        put(
            py,
            out,
            &format!("winch_tensions{w}"),
            self.winch_tensions,
            &[n, m],
        )?;
        put(
            py,
            out,
            &format!("winch_margin{w}"),
            self.winch_margin,
            &[n],
        )?;
        put(py, out, &format!("redundancy{w}"), self.redundancy, &[n])?;
        let [t0, t1] = self.distribution;
        let [m0, m1] = self.margin;
        for (method, t, margin) in [(Method::ALL[0], t0, m0), (Method::ALL[1], t1, m1)] {
            let name = method.as_str().replace('-', "_");
            put(py, out, &format!("distribution_{name}{w}"), t, &[n, d, m])?;
            put(py, out, &format!("margin_{name}{w}"), margin, &[n, d])?;
        }
        put(py, out, &format!("p_rest{w}"), self.p_rest, &[n, d, 3])?;
        put(py, out, &format!("rpy_deg{w}"), self.rpy_deg, &[n, d, 3])?;
        put(
            py,
            out,
            &format!("quaternion{w}"),
            self.quaternion,
            &[n, d, 4],
        )?;
        put(py, out, &format!("tilt_deg{w}"), self.tilt_deg, &[n, d])?;
        put(
            py,
            out,
            &format!("displacement{w}"),
            self.displacement,
            &[n, d],
        )?;
        put(py, out, &format!("drum_deg{w}"), self.drum_deg, &[n, d, l])?;
        put(py, out, &format!("tensions{w}"), self.tensions, &[n, d, m])?;
        put(py, out, &format!("taut{w}"), self.taut, &[n, d])?;
        put(py, out, &format!("stable{w}"), self.stable, &[n, d])
    }
}

/// `Scene.solve` on a held robot (see its doc): at each point, the MP at `rpy_deg` (default
/// level).
#[allow(clippy::too_many_arguments)]
pub fn solve<'py>(
    py: Python<'py>,
    scene: &SpatialScene,
    tensions: &Tensions,
    points: &Bound<'py, PyAny>,
    delta_t: Option<&Bound<'py, PyAny>>,
    which: crate::solve::Which,
    rpy_deg: Option<[f64; 3]>,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    // A planar robot's lift takes (N, 2) points, in the plane z = 0.
    let pts = match scene.robot.planar {
        true => (crate::input::points(py, points)?.iter())
            .map(|p| nalgebra::Vector3::new(p.x, p.y, 0.0))
            .collect(),
        false => crate::input::points3(py, points)?,
    };
    let robot = &scene.robot;
    let deltas = crate::input::loads(&scene.study, delta_t, robot.loops.len())?;
    let wrap = which.wrap && !robot.loops.is_empty();
    let [r, p, y] = rpy_deg.unwrap_or([0.0; 3]);
    if ![r, p, y].iter().all(|v| v.is_finite()) {
        return Err(crate::error::input("rpy_deg: three finite angles [deg]"));
    }
    let rot_bp = Rotation3::from_euler_angles(r.to_radians(), p.to_radians(), y.to_radians());
    type Answers = (Option<HeldAnswer>, Option<HeldAnswer>);
    let answers: Vec<Answers> = watched(py, progress, Some(pts.len()), "points", |w| {
        pts.par_iter()
            .map(|p| {
                w.go_on()?;
                w.tick();
                let at = |c| solve_held(robot, tensions, c, p, &rot_bp, &deltas);
                Ok((
                    which.fixed.then(|| at(ContactModel::Fixed)),
                    wrap.then(|| at(ContactModel::Wrap)),
                ))
            })
            .collect::<Result<Vec<_>, cableloop::Error>>()
    })?
    .py_err()?;
    let (n, d, m, l) = (
        pts.len(),
        deltas.len(),
        robot.cables.len(),
        robot.loops.len(),
    );
    let mut fixed = which.fixed.then(Held::default);
    let mut drum = wrap.then(Held::default);
    for (f, w) in &answers {
        if let (Some(c), Some(a)) = (fixed.as_mut(), f) {
            c.push(a, m, l);
        }
        if let (Some(c), Some(a)) = (drum.as_mut(), w) {
            c.push(a, m, l);
        }
    }
    let out = PyDict::new(py);
    let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    put(py, &out, "p", flat, &[n, 3])?;
    crate::spatial::put_loads(py, &out, &deltas, l)?;
    out.set_item("class", robot.class().as_str())?;
    out.set_item("rpy_deg_desired", (r, p, y))?;
    out.set_item(
        "cables",
        robot
            .cables
            .iter()
            .map(|c| c.name.clone())
            .collect::<Vec<_>>(),
    )?;
    for (c, w) in [(fixed, ""), (drum, "_wrap")] {
        if let Some(c) = c {
            c.into_dict(py, &out, w, [n, d, m, l])?;
        }
    }
    Ok(out)
}
