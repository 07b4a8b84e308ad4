//! Spatial scenes (`dimension = 3`): the file as written and its rules.
//!
//! The same sections as a planar scene with 3-vectors: `[platform]` (mass, `com` ^p h, gravity
//! in frame b), `[[cables]]` (`exit` ^b a_i, `anchor` ^p b_i, `stiffness`), `[[loops]]` (the
//! planar fields plus `drum_axis`, frame p), `[path]` (via points in frame b), `[study]` and
//! `[simulation]` (its `contact` is the statics' contact model), `[dynamic]` (the planar
//! section: its δt acts on every loop, its turns on every end-effector), `[interference]` (the
//! plane's section with solids: `hull` or a ball, and each shape's `loop`), `[optimize]` (the
//! plane's section, points with three coordinates), `[tensions]` (the tension bounds and
//! distribution method, required when the cables fix the pose: any number of cables and loops
//! is taken, [`crate::model::RobotClass`]). Each value is checked while it is read
//! ([`Finite`], [`Positive`]); the rules that span fields (names, strands on their drum's rim,
//! the tension bounds of a robot that needs them) are checked by [`SpatialScene::from_file`],
//! each naming its field.

use super::exact;
use super::values::{Finite, NonNegative, Positive};
use super::{Compensate, Dynamic, SceneError, Simulation, Study};
use crate::model::interference::Interference;
use crate::model::interference::space::{Checker, Solid};
use crate::model::pulley::Pulley;
use crate::model::spatial::{
    SpatialCable, SpatialLoop, SpatialLoopParts, SpatialMechanism, SpatialPart, SpatialRobot,
};
use nalgebra::{Matrix3, Unit, Vector3};
use serde::Deserialize;

/// A point or vector of a spatial scene, each coordinate finite.
pub type Point3 = [Finite; 3];

fn vector(v: &Point3) -> Vector3<f64> {
    Vector3::new(v[0].get(), v[1].get(), v[2].get())
}

/// `dimension`: 3 here.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "i64")]
pub struct Three;

impl TryFrom<i64> for Three {
    type Error = super::values::Broken;
    fn try_from(v: i64) -> Result<Self, Self::Error> {
        if v == 3 {
            Ok(Three)
        } else {
            Err(super::values::Broken(format!(
                "a spatial scene has dimension 3, got {v}"
            )))
        }
    }
}

/// A spatial scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialSceneFile {
    pub dimension: Three,
    #[serde(default)]
    pub name: Option<String>,
    pub platform: SpatialPlatformFile,
    pub cables: Vec<SpatialCableFile>,
    #[serde(default)]
    pub loops: Vec<SpatialLoopFile>,
    pub path: SpatialPathFile,
    #[serde(default)]
    pub study: Study,
    #[serde(default)]
    pub simulation: Simulation,
    /// The timed run of `cableloop simulate` (its δt acts on every loop, its turns on every
    /// end-effector).
    #[serde(default)]
    pub dynamic: Dynamic,
    /// The MP's parts for the simulation; without it the simulation is not available.
    #[serde(default)]
    pub mechanism: Option<SpatialMechanismFile>,
    /// The parts' solids for the interference checks (none without it).
    #[serde(default)]
    pub interference: Option<super::file::InterferenceFile<3>>,
    /// The model-based compensation of `cableloop compensate`.
    #[serde(default)]
    pub compensate: Compensate,
    /// The design optimisation of `cableloop optimize` (the planar section; points have three
    /// coordinates).
    #[serde(default)]
    pub optimize: Option<super::file::OptimizeFile>,
    /// The tension bounds and distribution; required when the cables fix the pose
    /// (determined or redundant robots), else unused.
    #[serde(default)]
    pub tensions: Option<super::Tensions>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialPlatformFile {
    /// m [kg].
    pub mass: Positive,
    /// ^p h [m], frame p.
    #[serde(deserialize_with = "exact::point")]
    pub com: Point3,
    /// g [m/s²], frame b.
    #[serde(deserialize_with = "exact::point")]
    pub gravity: Point3,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialCableFile {
    pub name: String,
    /// ^b a_i [m].
    #[serde(deserialize_with = "exact::point")]
    pub exit: Point3,
    /// ^p b_i [m].
    #[serde(deserialize_with = "exact::point")]
    pub anchor: Point3,
    /// [N/m]; default 1e5 (or give `modulus` and `section`).
    #[serde(default)]
    pub stiffness: Option<Positive>,
    /// E, Young's modulus of the cable [Pa], with `section`: the stiffness is E·A / L for an
    /// unstretched length L.
    #[serde(default)]
    pub modulus: Option<Positive>,
    /// A, the cable's (metallic or fibre) cross-section [m²], with `modulus`.
    #[serde(default)]
    pub section: Option<Positive>,
    /// [N·s/m] (simulation only); default 1000.
    #[serde(default = "default_damping")]
    pub damping: NonNegative,
    /// A swivel pulley entered at `exit` (none: the cable leaves from `exit`).
    #[serde(default)]
    pub pulley: Option<PulleyFile>,
}

/// A swivel pulley at a cable's exit.
pub type PulleyFile = super::file::PulleyFile<3>;

/// The default cable stiffness [N/m].
use super::file::DEFAULT_STIFFNESS;

fn default_damping() -> NonNegative {
    NonNegative::new(1000.0).expect("1000 ≥ 0")
}

/// An inertia tensor, rows of finite numbers [kg·m²].
pub type Inertia = [[Finite; 3]; 3];

/// The articulated MP for the simulation.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialMechanismFile {
    pub support: SpatialPartFile,
    /// One per `[[loops]]`, in order.
    #[serde(default)]
    pub loops: Vec<SpatialLoopPartsFile>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialPartFile {
    pub mass: Positive,
    /// Centre of mass, frame p [m].
    #[serde(deserialize_with = "exact::point")]
    pub com: Point3,
    /// About the centre of mass, frame p [kg·m²].
    #[serde(deserialize_with = "exact::matrix")]
    pub inertia: Inertia,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialLoopPartsFile {
    pub drum_mass: Positive,
    /// About the drum centre, frame p [kg·m²].
    #[serde(deserialize_with = "exact::matrix")]
    pub drum_inertia: Inertia,
    pub ee_mass: Positive,
    /// The end-effector's axis point and centre of mass, frame p [m].
    #[serde(deserialize_with = "exact::point")]
    pub ee_centre: Point3,
    /// The end-effector's axis, frame p.
    #[serde(deserialize_with = "exact::point")]
    pub ee_axis: Point3,
    /// About its centre, frame p [kg·m²].
    #[serde(deserialize_with = "exact::matrix")]
    pub ee_inertia: Inertia,
    /// n = ω_ee / ω_drum relative to the support (≠ 0).
    pub gear_ratio: Finite,
    /// [N·m/rad]; default 5000.
    #[serde(default = "default_gear_stiffness")]
    pub gear_stiffness: Positive,
    /// [N·m·s/rad]; default 3.
    #[serde(default = "default_gear_damping")]
    pub gear_damping: NonNegative,
}

fn default_gear_stiffness() -> Positive {
    Positive::new(5000.0).expect("5000 > 0")
}

fn default_gear_damping() -> NonNegative {
    NonNegative::new(3.0).expect("3 ≥ 0")
}

fn inertia(field: &str, m: &Inertia) -> Result<Matrix3<f64>, SceneError> {
    let i = Matrix3::from_fn(|r, c| m[r][c].get());
    if (i - i.transpose()).amax() > 1e-12 * i.amax().max(1e-300) {
        return Err(SceneError::at(field, "must be symmetric"));
    }
    let eig = i.symmetric_eigenvalues();
    if eig.min() <= 0.0 {
        return Err(SceneError::at(
            field,
            format!(
                "must be positive definite, its eigenvalues are {:?}",
                eig.as_slice()
            ),
        ));
    }
    Ok(i)
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialLoopFile {
    #[serde(default)]
    pub name: Option<String>,
    /// `[first, second]` by cable name; δt = t_second − t_first.
    #[serde(deserialize_with = "exact::strands")]
    pub strands: [String; 2],
    /// Drum centre ^p c [m].
    #[serde(deserialize_with = "exact::point")]
    pub drum_centre: Point3,
    /// r [m].
    pub drum_radius: Positive,
    /// The drum's axis, frame p (any length > 0); r δt turns the drum about it.
    #[serde(deserialize_with = "exact::point")]
    pub drum_axis: Point3,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialPathFile {
    /// Via points of P, frame b [m].
    #[serde(deserialize_with = "exact::points")]
    pub via: Vec<Point3>,
    #[serde(default)]
    pub via_names: Option<Vec<String>>,
}

/// A validated spatial scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialScene {
    pub robot: SpatialRobot,
    /// Via points of P, frame b [m], and their names.
    pub via_b: Vec<Vector3<f64>>,
    pub via_names: Vec<String>,
    pub study: Study,
    pub simulation: Simulation,
    pub dynamic: Dynamic,
    /// `None` without a `[mechanism]` section (no simulation then).
    pub mechanism: Option<SpatialMechanism>,
    /// `None` without an `[interference]` section (no checks then).
    pub interference: Option<Interference<Solid>>,
    pub compensate: Compensate,
    /// `None` without an `[optimize]` section.
    pub optimize: Option<super::Optimize>,
    /// The tension bounds and distribution (`Some` for a determined or redundant robot).
    pub tensions: Option<super::Tensions>,
}

/// Tolerance of "the anchor lies on the drum's rim" [m].
const RIM_TOL: f64 = 1e-9;

impl SpatialScene {
    /// Reads and validates a spatial scene's text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, SceneError> {
        Ok(Self::read(text, file)?.1)
    }

    /// Reads a spatial scene's text as written and validated; `file` names it in errors.
    pub fn read(text: &str, file: &str) -> Result<(SpatialSceneFile, Self), SceneError> {
        let raw: SpatialSceneFile = super::deserialize(text, file)?;
        let scene = Self::from_file(&raw).map_err(|e| e.in_file(file))?;
        Ok((raw, scene))
    }

    /// The rules that span fields.
    pub fn from_file(raw: &SpatialSceneFile) -> Result<Self, SceneError> {
        let fail = |field: String, problem: String| Err(SceneError::at(field, problem));
        let g_b = vector(&raw.platform.gravity);
        if g_b.norm() == 0.0 {
            return fail("platform.gravity".into(), "must not be zero".into());
        }
        if raw.cables.is_empty() {
            return fail("cables".into(), "at least one cable is needed".into());
        }
        let mut cables: Vec<SpatialCable> = Vec::new();
        for (i, c) in raw.cables.iter().enumerate() {
            if c.name.trim().is_empty() {
                return fail(format!("cables[{i}].name"), "must not be empty".into());
            }
            if let Some(j) = cables.iter().position(|o| o.name == c.name) {
                return fail(
                    format!("cables[{i}].name"),
                    format!("`{}` is already the name of cables[{j}]", c.name),
                );
            }
            let a_b = vector(&c.exit);
            if let Some(j) = cables.iter().position(|o| o.a_b == a_b) {
                return fail(
                    format!("cables[{i}].exit"),
                    format!(
                        "exit point {:?} coincides with cables[{j}].exit",
                        [a_b.x, a_b.y, a_b.z]
                    ),
                );
            }
            let pulley = match &c.pulley {
                Some(p) => Some(pulley(&format!("cables[{i}].pulley"), p, a_b)?),
                None => None,
            };
            let b_p = vector(&c.anchor);
            let axial = super::check::axial(i, c.stiffness.is_some(), c.modulus, c.section)?;
            // A representative stiffness for E·A cables: over the straight length with P at the
            // first via point, the MP level (the time-step check's; the statics and the
            // simulation take E·A / L).
            let stiffness = match (axial, raw.path.via.first()) {
                (Some(ea), Some(v)) => ea / (a_b - (vector(v) + b_p)).norm().max(1e-9),
                (Some(ea), None) => ea,
                (None, _) => c.stiffness.map_or(DEFAULT_STIFFNESS, |k| k.get()),
            };
            cables.push(SpatialCable {
                name: c.name.clone(),
                a_b,
                b_p,
                stiffness,
                axial,
                damping: c.damping.get(),
                pulley,
            });
        }
        let mut loops: Vec<SpatialLoop> = Vec::new();
        for (j, l) in raw.loops.iter().enumerate() {
            let mut strands = [0usize; 2];
            for (side, s) in l.strands.iter().enumerate() {
                let field = format!("loops[{j}].strands[{side}]");
                let Some(i) = cables.iter().position(|c| &c.name == s) else {
                    return fail(
                        field,
                        super::check::no_such_cable(s, cables.iter().map(|c| &c.name)),
                    );
                };
                if loops.iter().any(|o| o.strands.contains(&i)) || (side == 1 && strands[0] == i) {
                    return fail(field, format!("cable `{s}` is already a strand"));
                }
                strands[side] = i;
            }
            let axis = vector(&l.drum_axis);
            let Some(axis_p) = Unit::try_new(axis, 1e-12) else {
                return fail(format!("loops[{j}].drum_axis"), "must not be zero".into());
            };
            let c_p = vector(&l.drum_centre);
            let radius = l.drum_radius.get();
            for &i in &strands {
                let e = cables[i].b_p - c_p;
                let off_plane = e.dot(&axis_p);
                if (e.norm() - radius).abs() > RIM_TOL || off_plane.abs() > RIM_TOL {
                    return fail(
                        format!("cables[{i}].anchor"),
                        format!(
                            "a strand's anchor must lie on its drum's rim (loops[{j}].drum_radius \
                             = {radius} m from loops[{j}].drum_centre, in the plane normal to \
                             loops[{j}].drum_axis); it is {:.6} m from the centre and \
                             {off_plane:.6} m off that plane",
                            e.norm()
                        ),
                    );
                }
            }
            loops.push(SpatialLoop {
                name: l.name.clone().unwrap_or_else(|| format!("loop{}", j + 1)),
                strands,
                c_p,
                radius,
                axis_p,
            });
        }
        if raw.path.via.is_empty() {
            return fail("path.via".into(), "needs at least 1 via point".into());
        }
        let via_b: Vec<Vector3<f64>> = raw.path.via.iter().map(vector).collect();
        let via_names = match &raw.path.via_names {
            Some(n) if n.len() != via_b.len() => {
                return fail(
                    "path.via_names".into(),
                    format!("has {} names for {} via points", n.len(), via_b.len()),
                );
            }
            Some(n) => n.clone(),
            None => (1..=via_b.len()).map(|k| format!("V{k}")).collect(),
        };
        let robot = SpatialRobot {
            name: raw.name.clone().unwrap_or_default(),
            mass: raw.platform.mass.get(),
            h_p: vector(&raw.platform.com),
            g_b,
            cables,
            loops,
            planar: false,
        };
        super::check::loads("study.delta_t", &raw.study.delta_t, robot.loops.len(), true)?;
        let tensions = super::check::tensions(
            raw.tensions.as_ref(),
            robot.class(),
            (robot.cables.len(), robot.loops.len(), 6),
        )?;
        if let Some(d) = &raw.compensate.delta_t {
            super::check::loads("compensate.delta_t", d, robot.loops.len(), true)?;
        }
        let mechanism = match &raw.mechanism {
            Some(m) => Some(mechanism(m, &robot)?),
            None => None,
        };
        let interference = match &raw.interference {
            Some(i) => Some(super::interference::spatial_interference(
                i,
                &robot,
                mechanism.as_ref(),
            )?),
            None => None,
        };
        let optimize = match &raw.optimize {
            Some(o) => Some(super::optimize::optimize(
                o,
                raw,
                &raw.study.delta_t.values(),
            )?),
            None => None,
        };
        Ok(Self {
            robot,
            via_b,
            via_names,
            study: raw.study.clone(),
            simulation: raw.simulation,
            dynamic: raw.dynamic,
            mechanism,
            interference,
            compensate: raw.compensate.clone(),
            optimize,
            tensions,
        })
    }

    /// The path through the via points with `samples` samples (both ends included).
    pub fn path(&self, samples: usize) -> crate::model::Path<3> {
        crate::model::Path {
            via_b: self.via_b.clone(),
            via_names: self.via_names.clone(),
            samples,
        }
    }

    /// The compensation's loads: the scene's `compensate.delta_t`, or the study's [N].
    pub fn compensate_delta_t(&self) -> &super::values::DeltaTs {
        self.compensate
            .delta_t
            .as_ref()
            .unwrap_or(&self.study.delta_t)
    }

    /// The interference checker of the scene's `[interference]` section, if it has one.
    pub fn interference_checker(&self) -> Option<Checker> {
        self.interference
            .as_ref()
            .map(|i| Checker::new(&self.robot, i, self.mechanism.as_ref()))
    }
}

/// A cable's pulley entered at `entry_b`: the axis normalised, the reference made normal to it
/// (`field`.axis must not be zero, `field`.reference not along the axis).
fn pulley(field: &str, p: &PulleyFile, entry_b: Vector3<f64>) -> Result<Pulley<3>, SceneError> {
    let Some(k) = Unit::try_new(vector(&p.axis), 1e-12) else {
        return Err(SceneError::at(format!("{field}.axis"), "must not be zero"));
    };
    let normal = |v: Vector3<f64>| Unit::try_new(v - k.into_inner() * v.dot(&k), 1e-9);
    let reference = match &p.reference {
        Some(r) => normal(vector(r)).ok_or_else(|| {
            SceneError::at(
                format!("{field}.reference"),
                "must not be along the axis (it sets the swivel angle's zero, normal to it)",
            )
        })?,
        // Any normal: from whichever of x and z is further from the axis.
        None => normal(if k.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::z()
        })
        .expect("a unit vector off the axis"),
    };
    Ok(Pulley {
        entry_b,
        axis_b: k.into_inner(),
        radius: p.radius.get(),
        reference_b: reference.into_inner(),
    })
}

/// The mechanism's rules: one entry per loop, masses adding up to `platform.mass` and centres
/// of mass to `platform.com` (1e-9 relative), inertias symmetric positive definite, a non-zero
/// gear ratio and end-effector axis.
fn mechanism(
    m: &SpatialMechanismFile,
    robot: &SpatialRobot,
) -> Result<SpatialMechanism, SceneError> {
    if m.loops.len() != robot.loops.len() {
        return Err(SceneError::at(
            "mechanism.loops",
            format!(
                "has {} entries for {} [[loops]]: each loop needs its drum and end-effector",
                m.loops.len(),
                robot.loops.len()
            ),
        ));
    }
    let support = SpatialPart {
        mass: m.support.mass.get(),
        com_p: vector(&m.support.com),
        inertia_p: inertia("mechanism.support.inertia", &m.support.inertia)?,
    };
    let mut loops = Vec::new();
    for (j, (l, lp)) in m.loops.iter().zip(&robot.loops).enumerate() {
        let f = |name: &str| format!("mechanism.loops[{j}].{name}");
        let Some(ee_axis_p) = Unit::try_new(vector(&l.ee_axis), 1e-12) else {
            return Err(SceneError::at(f("ee_axis"), "must not be zero"));
        };
        if l.gear_ratio.get() == 0.0 {
            return Err(SceneError::at(f("gear_ratio"), "must not be zero"));
        }
        loops.push(SpatialLoopParts {
            drum: SpatialPart {
                mass: l.drum_mass.get(),
                com_p: lp.c_p,
                inertia_p: inertia(&f("drum_inertia"), &l.drum_inertia)?,
            },
            end_effector: SpatialPart {
                mass: l.ee_mass.get(),
                com_p: vector(&l.ee_centre),
                inertia_p: inertia(&f("ee_inertia"), &l.ee_inertia)?,
            },
            ee_axis_p,
            gear_ratio: l.gear_ratio.get(),
            gear_stiffness: l.gear_stiffness.get(),
            gear_damping: l.gear_damping.get(),
        });
    }
    let parts: Vec<&SpatialPart> = std::iter::once(&support)
        .chain(loops.iter().flat_map(|l| [&l.drum, &l.end_effector]))
        .collect();
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    if (mass - robot.mass).abs() > 1e-9 * robot.mass {
        return Err(SceneError::at(
            "mechanism",
            format!(
                "the parts' masses add up to {mass} kg, platform.mass is {} kg",
                robot.mass
            ),
        ));
    }
    let com = parts
        .iter()
        .fold(Vector3::zeros(), |a, p| a + p.com_p * p.mass)
        / mass;
    if (com - robot.h_p).norm() > 1e-9 * robot.h_p.norm().max(1.0) {
        return Err(SceneError::at(
            "mechanism",
            format!(
                "the parts' centre of mass is {:?} m, platform.com is {:?} m",
                com.as_slice(),
                robot.h_p.as_slice()
            ),
        ));
    }
    Ok(SpatialMechanism { support, loops })
}

impl SpatialScene {
    /// A planar scene as a spatial one in its plane (z = 0): its robot and mechanism lifted
    /// ([`SpatialRobot::lift`], [`SpatialMechanism::lift`]), its via points at z = 0, its
    /// study, simulation, dynamic run, compensation and tension settings as they are. What
    /// the lift does not carry: the interference checks (the planar outlines) and the design
    /// optimisation. The commands on a planar held robot (determined or redundant) run on it.
    #[must_use]
    pub fn lift(scene: &super::Scene) -> Self {
        Self {
            robot: SpatialRobot::lift(&scene.robot),
            via_b: (scene.path.via_b.iter())
                .map(|v| Vector3::new(v.x, v.y, 0.0))
                .collect(),
            via_names: scene.path.via_names.clone(),
            study: scene.study.clone(),
            simulation: scene.simulation,
            dynamic: scene.dynamic,
            mechanism: scene.mechanism.as_ref().map(SpatialMechanism::lift),
            interference: None,
            compensate: scene.compensate.clone(),
            optimize: None,
            tensions: scene.tensions,
        }
    }
}
