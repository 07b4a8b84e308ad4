//! `Scene.solve`: many positions of P at once, both statics models and Approach 2, into NumPy
//! arrays named like the CLI's columns.

use crate::error::{IntoPy, input};
use crate::input;
use crate::scene::PyScene;
use cableloop::model::{ContactModel, Robot};
use cableloop::study::{self, Models, PoseQuery, parasitic};
use nalgebra::Vector2;
use numpy::IntoPyArray;
use numpy::ndarray::{Array, IxDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// Which statics models a solve computes.
#[derive(Clone, Copy)]
pub struct Which {
    pub fixed: bool,
    pub wrap: bool,
}

impl Which {
    pub fn parse(c: Option<&str>) -> PyResult<Self> {
        match c {
            None | Some("both") => Ok(Self {
                fixed: true,
                wrap: true,
            }),
            Some("fixed") => Ok(Self {
                fixed: true,
                wrap: false,
            }),
            Some("wrap") => Ok(Self {
                fixed: false,
                wrap: true,
            }),
            Some(other) => Err(input(format!(
                "contact: must be \"fixed\", \"wrap\" or \"both\", got {other:?}"
            ))),
        }
    }
}

/// One point's answers: the paper's approaches and the drum model, one query per δt.
struct Answer {
    paper: Option<Vec<PoseQuery>>,
    drum: Option<Vec<PoseQuery>>,
}

/// Every point solved (in parallel); `watch` ticks once per point and stops the rest when
/// asked to.
fn solve_all(
    robot: &Robot,
    points: &[Vector2<f64>],
    deltas: &[f64],
    which: Which,
    watch: cableloop::Progress,
) -> Result<Vec<Answer>, cableloop::Error> {
    let drum = Models::approach1(ContactModel::Wrap);
    let paper = Models::PAPER;
    // Approach 2 rides with the paper's model; alone with the drum model it is computed too.
    let drum_only = Models::with_approach2(ContactModel::Wrap);
    points
        .par_iter()
        .map(|p| {
            watch.go_on()?;
            watch.tick();
            Ok(Answer {
                paper: which
                    .fixed
                    .then(|| study::solve_point(robot, paper, p, deltas))
                    .transpose()?,
                drum: which
                    .wrap
                    .then(|| {
                        let m = if which.fixed { drum } else { drum_only };
                        study::solve_point(robot, m, p, deltas)
                    })
                    .transpose()?,
            })
        })
        .collect()
}

/// Flat buffers of one model's columns, filled point by point.
struct Columns {
    n: usize,
    d: usize,
    m: usize,
    suffix: &'static str,
    theta1: Vec<f64>,
    thetap1: Vec<f64>,
    thetan1: Vec<f64>,
    tensions: Vec<f64>,
    lengths: Vec<f64>,
    residual: Vec<f64>,
    hessian_min_eig: Vec<f64>,
    taut: Vec<bool>,
    stable: Vec<bool>,
    slack: Vec<bool>,
    equilibria: Vec<i64>,
    no_tangent: Vec<bool>,
    /// With pulleys: B (2 per cable) and β per cable [m, deg], NaN for a cable without one.
    pulley_exit: Vec<f64>,
    pulley_wrap: Vec<f64>,
}

const NAN: f64 = f64::NAN;

fn deg(v: Option<f64>) -> f64 {
    v.map_or(NAN, f64::to_degrees)
}

impl Columns {
    fn new(n: usize, d: usize, m: usize, suffix: &'static str) -> Self {
        Self {
            n,
            d,
            m,
            suffix,
            theta1: Vec::with_capacity(n * d),
            thetap1: Vec::with_capacity(n * d),
            thetan1: Vec::with_capacity(n),
            tensions: Vec::with_capacity(n * d * m),
            lengths: Vec::with_capacity(n * d * m),
            residual: Vec::with_capacity(n * d),
            hessian_min_eig: Vec::with_capacity(n * d),
            taut: Vec::with_capacity(n * d),
            stable: Vec::with_capacity(n * d),
            slack: Vec::with_capacity(n * d * m),
            equilibria: Vec::with_capacity(n * d),
            no_tangent: Vec::with_capacity(n * m),
            pulley_exit: Vec::new(),
            pulley_wrap: Vec::new(),
        }
    }

    fn push(&mut self, robot: &Robot, queries: &[PoseQuery]) {
        let m = self.m;
        let natural = queries.first().map(|q| &q.natural);
        self.thetan1.push(deg(natural.and_then(|a| a.theta1())));
        let no_tangent = natural.map(|a| a.no_tangent.as_slice()).unwrap_or(&[]);
        self.no_tangent
            .extend(robot.cables.iter().map(|c| no_tangent.contains(&c.name)));
        for q in queries {
            let a = &q.loaded;
            let e = a.equilibrium();
            self.theta1.push(deg(a.theta1()));
            self.thetap1.push(deg(parasitic(&q.natural, a).0));
            match e {
                Some(e) => {
                    self.tensions.extend_from_slice(&e.tensions);
                    self.lengths.extend_from_slice(&e.lengths);
                    self.residual.push(e.residual);
                    self.hessian_min_eig.push(e.hessian_min_eig);
                }
                None => {
                    self.tensions.extend(std::iter::repeat_n(NAN, m));
                    self.lengths.extend(std::iter::repeat_n(NAN, m));
                    self.residual.push(NAN);
                    self.hessian_min_eig.push(NAN);
                }
            }
            if robot.cables.iter().any(|c| c.pulley.is_some()) {
                for k in 0..m {
                    let p = e.and_then(|e| e.pulleys.get(k).copied().flatten());
                    self.pulley_exit
                        .extend(p.map_or([NAN; 2], |(b, _)| [b.x, b.y]));
                    self.pulley_wrap
                        .push(p.map_or(NAN, |(_, w)| w.to_degrees()));
                }
            }
            self.taut.push(e.is_some());
            self.stable.push(e.is_some_and(|e| e.stable));
            self.slack
                .extend(robot.cables.iter().map(|c| a.slack.contains(&c.name)));
            self.equilibria.push(a.equilibria.len() as i64);
        }
    }

    fn into_dict(self, py: Python<'_>, out: &Bound<'_, PyDict>) -> PyResult<()> {
        let (n, d, m, w) = (self.n, self.d, self.m, self.suffix);
        put(py, out, &format!("theta1{w}_deg"), self.theta1, &[n, d])?;
        put(py, out, &format!("thetap1{w}_deg"), self.thetap1, &[n, d])?;
        put(py, out, &format!("thetan1{w}_deg"), self.thetan1, &[n])?;
        put(py, out, &format!("tensions{w}"), self.tensions, &[n, d, m])?;
        put(py, out, &format!("lengths{w}"), self.lengths, &[n, d, m])?;
        put(py, out, &format!("residual{w}"), self.residual, &[n, d])?;
        put(
            py,
            out,
            &format!("hessian_min_eig{w}"),
            self.hessian_min_eig,
            &[n, d],
        )?;
        put(py, out, &format!("taut{w}"), self.taut, &[n, d])?;
        put(py, out, &format!("stable{w}"), self.stable, &[n, d])?;
        put(py, out, &format!("slack{w}"), self.slack, &[n, d, m])?;
        put(py, out, &format!("equilibria{w}"), self.equilibria, &[n, d])?;
        if !w.is_empty() {
            put(py, out, &format!("no_tangent{w}"), self.no_tangent, &[n, m])?;
        }
        if !self.pulley_wrap.is_empty() {
            let exit = format!("pulley_exit{w}");
            put(py, out, &exit, self.pulley_exit, &[n, d, m, 2])?;
            let wrap = format!("pulley_wrap_deg{w}");
            put(py, out, &wrap, self.pulley_wrap, &[n, d, m])?;
        }
        Ok(())
    }
}

/// Approach 2's columns.
struct Approach2 {
    theta2: Vec<f64>,
    thetap2: Vec<f64>,
    thetan2: Vec<f64>,
    roots2: Vec<i64>,
    icr: Vec<f64>,
}

impl Approach2 {
    fn new(n: usize, d: usize) -> Self {
        Self {
            theta2: Vec::with_capacity(n * d),
            thetap2: Vec::with_capacity(n * d),
            thetan2: Vec::with_capacity(n),
            roots2: Vec::with_capacity(n * d),
            icr: Vec::with_capacity(n * d * 2),
        }
    }

    fn push(&mut self, queries: &[PoseQuery]) {
        self.thetan2
            .push(deg(queries.first().and_then(|q| q.natural.theta2())));
        for q in queries {
            let a = &q.loaded;
            self.theta2.push(deg(a.theta2()));
            self.thetap2.push(deg(parasitic(&q.natural, a).1));
            self.roots2
                .push(a.approach2.as_ref().map_or(0, |s| s.roots.len() as i64));
            let icr = a.root2().and_then(|r| r.icr_b);
            self.icr.extend(icr.map_or([NAN, NAN], |i| [i.x, i.y]));
        }
    }
}

/// A flat buffer as an array of `shape` in the dict (no copy: NumPy takes the buffer).
pub fn put<T: numpy::Element>(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    name: &str,
    flat: Vec<T>,
    shape: &[usize],
) -> PyResult<()> {
    let array =
        Array::from_shape_vec(IxDyn(shape), flat).map_err(|e| input(format!("{name}: {e}")))?;
    out.set_item(name, array.into_pyarray(py))
}

#[pymethods]
impl PyScene {
    /// Solves positions of P: Approach 1 (all equilibria, the physical one chosen), Approach 2
    /// (all real roots), and θn at δt = 0, for every δt; like `cableloop solve --points`.
    ///
    /// Arguments: `points` an (N, 2) array of positions of P, frame b [m] (NaN or inf
    /// refused); `delta_t` a number or a sequence [N] (default the scene's study); `contact`
    /// `"both"` (default, like the CLI), `"fixed"` (the paper's anchor points) or `"wrap"`
    /// (the strands on the drum: keys with the suffix `_wrap`).
    ///
    /// Returns a dict of NumPy arrays, D = len(delta_t), m = cables:
    /// - `p` (N, 2), `delta_t` (D,), `cables` (names);
    /// - `theta1_deg`, `thetap1_deg` (N, D): Approach 1's θ of the physical equilibrium and
    ///   θp = θm − θn [deg]; `thetan1_deg` (N,): θn [deg];
    /// - `theta2_deg`, `thetap2_deg` (N, D), `thetan2_deg` (N,): the same by Approach 2;
    ///   `roots2` (N, D) its real roots' count, `icr` (N, D, 2) the ICR of its root, frame b [m];
    /// - `tensions`, `lengths` (N, D, m) [N, m]; `residual` (N, D) of Eq. (11);
    ///   `hessian_min_eig` (N, D) the potential's Hessian's smallest eigenvalue [N·m];
    /// - `taut`, `stable` (N, D) bool; `slack` (N, D, m) bool: the cables the branch would
    ///   need in compression where no equilibrium is physical; `equilibria` (N, D) how many;
    /// - the drum model: the same Approach 1 keys with `_wrap` (`theta1_wrap_deg`, …) and
    ///   `no_tangent_wrap` (N, m) the strands with no tangent line at some orientation;
    /// - with pulleys (the JSON's `pulleys`): `pulley_exit` (N, D, m, 2) where each cable
    ///   leaves its pulley (frame b, m) and `pulley_wrap_deg` (N, D, m), NaN for a cable
    ///   without one (`pulley_exit_wrap`, `pulley_wrap_deg_wrap` for the drum model, as in
    ///   space);
    /// - with the scene's `[interference]`, `interference`: N × D nested lists of the pairs
    ///   at Approach 1's θ (`["C1×C2"]`, the CLI's `interference`), None without a physical
    ///   equilibrium.
    ///
    /// NaN exactly where the CLI writes an empty cell (no physical equilibrium, no root).
    /// The GIL is released while the points are solved in parallel.
    ///
    /// **On a spatial scene** `points` is (N, 3) and the arrays are those of `cableloop
    /// solve`'s JSON: `rpy_deg` (N, D, 3), `quaternion` (N, D, 4) [w, x, y, z], `angle_deg`,
    /// `parasitic_deg` (N, D) (the parasitic rotation's angle), `parasitic_vector_deg`
    /// (N, D, 3) (its rotation vector), `tensions`, `lengths` (N, D, m), `residual`,
    /// `hessian_min_eig`, `taut`, `stable`, `equilibria` (N, D), `slack` (N, D, m)
    /// (`no_physical_slack`), and the drum model's with `_wrap` (robots with loops). On a
    /// robot with several loops an item of `delta_t` may be one δt per loop (`[[10, 0], 10]`,
    /// as `--delta-t 10,0`); `delta_t` comes back (D, L) then, each loop's δt. With the scene's
    /// `[interference]`, `interference` (and `interference_wrap`): N × D nested lists of the
    /// physical equilibrium's pairs (`["C1×C2"]`), None without one. With pulleys (the JSON's
    /// `pulleys`): `pulley_exit` (N, D, m, 3) where each cable leaves its pulley (frame b, m),
    /// `pulley_wrap_deg` and `swivel_deg` (N, D, m), NaN for a cable without one.
    ///
    /// **On a determined or redundant robot** (`robot_class`) each point is a desired pose,
    /// the MP at `rpy_deg` (roll, pitch, yaw about b's fixed axes [deg], default level; the CLI's
    /// `--rpy`), and the arrays are the held robot's of `cableloop solve`'s JSON: `class`,
    /// `winch_lengths`, `winch_tensions` (N, m) and `winch_margin`, `redundancy` (N,) (the
    /// distribution at δt = 0 that set the winches; NaN, −1 without one),
    /// `distribution_minimum_norm`, `distribution_closed_form` (N, D, m) and `margin_…`
    /// (N, D) at the desired pose under each δt (NaN where none), and the rest with the
    /// winches held: `p_rest`, `rpy_deg` (N, D, 3), `quaternion` (N, D, 4), `tilt_deg`,
    /// `displacement` (N, D), `drum_deg` (N, D, L), `tensions` (N, D, m), `taut`, `stable`
    /// (N, D); `_wrap` after each for the drum model.
    #[pyo3(signature = (points, delta_t = None, contact = None, progress = true, rpy_deg = None))]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        delta_t: Option<&Bound<'py, PyAny>>,
        contact: Option<&str>,
        progress: bool,
        rpy_deg: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let which = Which::parse(contact)?;
        let scene = match &self.body {
            crate::scene::Body::Spatial { scene: s, .. }
                if s.robot.class().fixes_pose() && s.tensions.is_some() =>
            {
                let t = s.tensions.as_ref().expect("checked");
                return crate::held::solve(py, s, t, points, delta_t, which, rpy_deg, progress);
            }
            crate::scene::Body::Planar { scene: s, .. } if s.robot.class().fixes_pose() => {
                // A planar held robot: its lift into z = 0, held in the plane's coordinates.
                let lifted = cableloop::scene::SpatialScene::lift(s);
                let t = lifted
                    .tensions
                    .ok_or_else(|| input("the scene has no [tensions]"))?;
                return crate::held::solve(
                    py, &lifted, &t, points, delta_t, which, rpy_deg, progress,
                );
            }
            _ if rpy_deg.is_some() => {
                return Err(input(
                    "rpy_deg sets the desired orientation of a robot whose winches fix its \
                     pose; this one is under-constrained: its orientation follows from P",
                ));
            }
            crate::scene::Body::Planar { scene, .. } => scene,
            crate::scene::Body::Spatial { scene: s, .. } => {
                crate::spatial::under_constrained(s)?;
                return crate::spatial::solve(py, s, points, delta_t, which, progress);
            }
        };
        let pts = input::points(py, points)?;
        let deltas = input::delta_t(&scene.study, delta_t)?;
        let robot = &scene.robot;
        let (n, d, m) = (pts.len(), deltas.len(), robot.cables.len());
        let checker = scene.interference_checker();
        let (fixed, wrap, a2, interference) =
            crate::watch::watched(py, progress, Some(n), "points", |w| {
                || -> Result<_, cableloop::Error> {
                    let answers = solve_all(robot, &pts, &deltas, which, w)?;
                    let mut fixed = which.fixed.then(|| Columns::new(n, d, m, ""));
                    let mut wrap = which.wrap.then(|| Columns::new(n, d, m, "_wrap"));
                    let mut a2 = Approach2::new(n, d);
                    for a in &answers {
                        if let (Some(c), Some(q)) = (fixed.as_mut(), a.paper.as_deref()) {
                            c.push(robot, q);
                        }
                        if let (Some(c), Some(q)) = (wrap.as_mut(), a.drum.as_deref()) {
                            c.push(robot, q);
                        }
                        if let Some(q) = a.paper.as_deref().or(a.drum.as_deref()) {
                            a2.push(q);
                        }
                    }
                    // As the CLI's `interference`: at Approach 1's θ, drum and end-effector at
                    // their reference; None without an equilibrium.
                    let interference: Option<Vec<Vec<Option<Vec<String>>>>> =
                        checker.as_ref().and_then(|k| {
                            answers
                                .iter()
                                .map(|a| {
                                    let qs = a.paper.as_deref()?;
                                    Some(
                                        qs.iter()
                                            .map(|q| {
                                                let l = &q.loaded;
                                                l.theta1().map(|th| k.check(&l.p_b, th, 0.0, 0.0))
                                            })
                                            .collect(),
                                    )
                                })
                                .collect()
                        });
                    Ok((fixed, wrap, a2, interference))
                }()
            })?
            .py_err()?;
        let out = PyDict::new(py);
        let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
        put(py, &out, "p", flat, &[n, 2])?;
        put(py, &out, "delta_t", deltas, &[d])?;
        out.set_item(
            "cables",
            robot
                .cables
                .iter()
                .map(|c| c.name.clone())
                .collect::<Vec<_>>(),
        )?;
        if let Some(c) = fixed {
            c.into_dict(py, &out)?;
        }
        put(py, &out, "theta2_deg", a2.theta2, &[n, d])?;
        put(py, &out, "thetap2_deg", a2.thetap2, &[n, d])?;
        put(py, &out, "thetan2_deg", a2.thetan2, &[n])?;
        put(py, &out, "roots2", a2.roots2, &[n, d])?;
        put(py, &out, "icr", a2.icr, &[n, d, 2])?;
        if let Some(c) = wrap {
            c.into_dict(py, &out)?;
        }
        if let Some(l) = interference {
            out.set_item("interference", l)?;
        }
        Ok(out)
    }
}

/// The Rust library's own time [s] for the work of `Scene.solve(points, delta_t)` with both
/// models: `cableloop::study::solve_points`, the answers dropped (for the speed benchmark,
/// `python/benches/solve.py`).
#[pyfunction]
#[pyo3(signature = (scene, points, delta_t = None))]
pub fn rust_solve_seconds(
    py: Python<'_>,
    scene: &PyScene,
    points: &Bound<'_, PyAny>,
    delta_t: Option<&Bound<'_, PyAny>>,
) -> PyResult<f64> {
    let (_, planar) = scene.planar("rust_solve_seconds")?;
    let pts = input::points(py, points)?;
    let deltas = input::delta_t(&planar.study, delta_t)?;
    py.detach(|| {
        let start = std::time::Instant::now();
        study::solve_points(
            &planar.robot,
            &pts,
            &deltas,
            |_, a| std::hint::black_box(a.paper.len()),
            |_| Ok::<(), cableloop::Error>(()),
        )?;
        Ok::<f64, cableloop::Error>(start.elapsed().as_secs_f64())
    })
    .py_err()
}
