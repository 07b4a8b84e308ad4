//! Validation of a parsed scene: every rule names the field it checks.

use super::{
    Compensate, DesignField, Dynamic, FreeParameter, MapSettings, Optimize, Scene, SceneFile,
    Simulation, Study,
};
use crate::model::interference::{self, Body, Interference, Outline, PartShape};
use crate::model::{Cable, CableLoop, Mechanism, Part, Path, Robot};
use nalgebra::Vector2;

/// A field and what is wrong with it.
pub type Invalid = (String, String);

/// Tolerance for "the anchor lies on the drum" and "exit points are distinct" [m].
const GEOMETRY_TOL: f64 = 1e-9;

fn fail<T>(field: impl Into<String>, problem: impl Into<String>) -> Result<T, Invalid> {
    Err((field.into(), problem.into()))
}

fn finite(field: &str, v: f64) -> Result<f64, Invalid> {
    if v.is_finite() {
        Ok(v)
    } else {
        fail(field, format!("must be a finite number, got {v}"))
    }
}

fn positive(field: &str, v: f64) -> Result<f64, Invalid> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        fail(field, format!("must be > 0, got {v}"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, Invalid> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        fail(field, format!("must be >= 0, got {v}"))
    }
}

fn point(field: &str, v: [f64; 2]) -> Result<Vector2<f64>, Invalid> {
    for (k, c) in v.iter().enumerate() {
        finite(&format!("{field}[{k}]"), *c)?;
    }
    Ok(Vector2::new(v[0], v[1]))
}

pub(super) fn validate(raw: &SceneFile) -> Result<Scene, Invalid> {
    let mass = positive("platform.mass", raw.platform.mass)?;
    let h_p = point("platform.com", raw.platform.com)?;
    let g_b = point("platform.gravity", raw.platform.gravity)?;
    if g_b.norm() == 0.0 {
        return fail("platform.gravity", "must not be zero");
    }

    if raw.cables.is_empty() {
        return fail("cables", "at least one cable is needed");
    }
    let mut cables: Vec<Cable> = Vec::with_capacity(raw.cables.len());
    for (i, c) in raw.cables.iter().enumerate() {
        let f = |name: &str| format!("cables[{i}].{name}");
        if c.name.trim().is_empty() {
            return fail(f("name"), "must not be empty");
        }
        if let Some(j) = cables.iter().position(|o| o.name == c.name) {
            return fail(
                f("name"),
                format!("`{}` is already the name of cables[{j}]", c.name),
            );
        }
        let a_b = point(&f("exit"), c.exit)?;
        if let Some(j) = cables
            .iter()
            .position(|o| (o.a_b - a_b).norm() <= GEOMETRY_TOL)
        {
            return fail(
                f("exit"),
                format!("exit point {:?} coincides with cables[{j}].exit", c.exit),
            );
        }
        cables.push(Cable {
            name: c.name.clone(),
            a_b,
            b_p: point(&f("anchor"), c.anchor)?,
            stiffness: positive(&f("stiffness"), c.stiffness)?,
            damping: non_negative(&f("damping"), c.damping)?,
        });
    }

    let mut loops: Vec<CableLoop> = Vec::with_capacity(raw.loops.len());
    for (j, l) in raw.loops.iter().enumerate() {
        let f = |name: &str| format!("loops[{j}].{name}");
        let mut strands = [0usize; 2];
        for (side, s) in l.strands.iter().enumerate() {
            let field = f(&format!("strands[{side}]"));
            let Some(i) = cables.iter().position(|c| &c.name == s) else {
                return fail(field, format!("no cable is named `{s}`"));
            };
            if let Some(k) = loops.iter().position(|o| o.strands.contains(&i)) {
                return fail(
                    field,
                    format!("cable `{s}` is already a strand of loops[{k}]"),
                );
            }
            strands[side] = i;
        }
        if strands[0] == strands[1] {
            return fail(f("strands"), "the two strands must be different cables");
        }
        let c_p = point(&f("drum_centre"), l.drum_centre)?;
        let radius = positive(&f("drum_radius"), l.drum_radius)?;
        for (side, &i) in strands.iter().enumerate() {
            let dist = (cables[i].b_p - c_p).norm();
            if (dist - radius).abs() > GEOMETRY_TOL {
                return fail(
                    format!("cables[{i}].anchor"),
                    format!(
                        "strand {} of loops[{j}] must leave the drum on its rim: \
                         |anchor - drum_centre| = {dist} m but drum_radius = {radius} m",
                        side + 1
                    ),
                );
            }
        }
        let mid = (cables[strands[0]].b_p + cables[strands[1]].b_p) * 0.5;
        if (mid - c_p).norm() > GEOMETRY_TOL {
            return fail(
                f("strands"),
                format!(
                    "the anchors of `{}` and `{}` must be diametrically opposite on the drum \
                     (their midpoint is [{}, {}], the drum centre [{}, {}])",
                    l.strands[0], l.strands[1], mid.x, mid.y, c_p.x, c_p.y
                ),
            );
        }
        // The drum model needs a tangent line from every exit: an exit inside the drum circle
        // at a via point (MP level) means the radius is not that of a drum the strand leaves.
        for (k, v) in raw.path.via.iter().enumerate() {
            let c_b = Vector2::new(v[0], v[1]) + c_p;
            for &i in &strands {
                let d = (cables[i].a_b - c_b).norm();
                if d <= radius {
                    return fail(
                        f("drum_radius"),
                        format!(
                            "{radius} m puts the exit of strand `{}` inside the drum ({d} m from \
                             its centre with P at path.via[{k}] and the MP level): no tangent \
                             line leaves the drum for it",
                            cables[i].name
                        ),
                    );
                }
            }
        }
        // Eq. (9)–(12) take the loop's moment on the drum as r (t_second − t_first): the first
        // strand must pull the drum clockwise and the second counter-clockwise. Checked with
        // the MP level (θ = 0) at the first via point.
        if let Some(v) = raw.path.via.first() {
            let p_b = Vector2::new(v[0], v[1]);
            for (side, &i) in strands.iter().enumerate() {
                let c = &cables[i];
                let arm = c.b_p - c_p;
                let pull = c.a_b - p_b - c.b_p;
                let turn = arm.x * pull.y - arm.y * pull.x;
                let wanted = if side == 0 { -1.0 } else { 1.0 };
                // The strand is wound on the side its anchor is on; with the anchor, the drum
                // centre and the exit in line there is no side to read (|sin| of the angle
                // between the anchor's radius and the pull below 1e-9).
                if turn.abs() <= 1e-9 * arm.norm() * pull.norm() {
                    return fail(
                        format!("cables[{i}].anchor"),
                        format!(
                            "the side strand `{}` is wound on cannot be read from its anchor: \
                             the anchor, the drum centre and the exit are in line (at \
                             path.via[0] with the MP level); move the anchor round the rim to \
                             the side the strand leaves the drum",
                            c.name
                        ),
                    );
                }
                if turn * wanted <= 0.0 {
                    return fail(
                        f("strands"),
                        format!(
                            "strand `{}` turns the drum {} but the {} strand must turn it {} \
                             (δt = t_second − t_first); swap the strands",
                            c.name,
                            if turn < 0.0 {
                                "clockwise"
                            } else {
                                "counter-clockwise"
                            },
                            if side == 0 { "first" } else { "second" },
                            if side == 0 {
                                "clockwise"
                            } else {
                                "counter-clockwise"
                            },
                        ),
                    );
                }
            }
        }
        loops.push(CableLoop {
            name: l.name.clone().unwrap_or_else(|| format!("loop{}", j + 1)),
            strands,
            c_p,
            radius,
        });
    }

    let via = &raw.path.via;
    if via.len() < 2 {
        return fail(
            "path.via",
            format!("needs at least 2 via points, got {}", via.len()),
        );
    }
    let mut via_b: Vec<Vector2<f64>> = Vec::with_capacity(via.len());
    for (k, v) in via.iter().enumerate() {
        let p = point(&format!("path.via[{k}]"), *v)?;
        if let Some(prev) = via_b.last()
            && (p - prev).norm() <= GEOMETRY_TOL
        {
            return fail(
                format!("path.via[{k}]"),
                "repeats the previous via point (a zero-length segment)",
            );
        }
        via_b.push(p);
    }
    let via_names = match &raw.path.via_names {
        Some(names) if names.len() != via.len() => {
            return fail(
                "path.via_names",
                format!("has {} names for {} via points", names.len(), via.len()),
            );
        }
        Some(names) => names.clone(),
        None => (1..=via.len()).map(|k| format!("V{k}")).collect(),
    };
    if raw.path.samples < 2 {
        return fail(
            "path.samples",
            format!("must be >= 2, got {}", raw.path.samples),
        );
    }

    if raw.study.delta_t.is_empty() {
        return fail("study.delta_t", "must list at least one value");
    }
    for (k, d) in raw.study.delta_t.iter().enumerate() {
        finite(&format!("study.delta_t[{k}]"), *d)?;
    }

    let robot = Robot {
        name: raw.name.clone().unwrap_or_else(|| "unnamed".into()),
        mass,
        h_p,
        g_b,
        cables,
        loops,
    };
    let mechanism = match &raw.mechanism {
        Some(m) => Some(mechanism(m, &robot)?),
        None => None,
    };
    let interference = match &raw.interference {
        Some(i) => Some(interference(i, &robot, mechanism.as_ref())?),
        None => None,
    };
    Ok(Scene {
        compensate: compensate(&raw.compensate, &raw.study.delta_t)?,
        optimize: match &raw.optimize {
            Some(o) => Some(optimize(o, raw, &raw.study.delta_t)?),
            None => None,
        },
        interference,
        mechanism,
        simulation: simulation(&raw.simulation)?,
        dynamic: dynamic(&raw.dynamic)?,
        map: map(&raw.map, &raw.path.via, &raw.study.delta_t)?,
        robot,
        path: Path {
            via_b,
            via_names,
            samples: raw.path.samples,
        },
        study: Study {
            delta_t: raw.study.delta_t.clone(),
        },
    })
}

fn mechanism(m: &super::MechanismFile, robot: &Robot) -> Result<Mechanism, Invalid> {
    let [lp] = robot.loops.as_slice() else {
        return fail(
            "mechanism",
            format!(
                "the simulated MP has one drum, so the scene needs exactly one [[loops]] entry; \
                 it has {}",
                robot.loops.len()
            ),
        );
    };
    let part = |name: &str, mass: f64, com_p: Vector2<f64>, inertia: f64| {
        Ok::<_, Invalid>(Part {
            mass: positive(&format!("mechanism.{name}.mass"), mass)?,
            com_p,
            inertia: positive(&format!("mechanism.{name}.inertia"), inertia)?,
        })
    };
    let support = part(
        "support",
        m.support.mass,
        point("mechanism.support.com", m.support.com)?,
        m.support.inertia,
    )?;
    let drum = part("drum", m.drum.mass, lp.c_p, m.drum.inertia)?;
    let end_effector = part(
        "end_effector",
        m.end_effector.mass,
        point("mechanism.end_effector.centre", m.end_effector.centre)?,
        m.end_effector.inertia,
    )?;
    let gear_ratio = finite("mechanism.gear_ratio", m.gear_ratio)?;
    if gear_ratio == 0.0 {
        return fail("mechanism.gear_ratio", "must not be zero");
    }
    let mech = Mechanism {
        support,
        drum,
        end_effector,
        gear_ratio,
        gear_stiffness: positive("mechanism.gear_stiffness", m.gear_stiffness)?,
        gear_damping: non_negative("mechanism.gear_damping", m.gear_damping)?,
    };
    let total = mech.total_mass();
    if (total - robot.mass).abs() > 1e-9 * robot.mass {
        return fail(
            "mechanism",
            format!(
                "the parts' masses add up to {total} kg but platform.mass is {} kg",
                robot.mass
            ),
        );
    }
    let com = mech.com_p();
    if (com - robot.h_p).norm() > GEOMETRY_TOL {
        return fail(
            "mechanism",
            format!(
                "the parts' centre of mass is [{}, {}] m but platform.com is [{}, {}] m",
                com.x, com.y, robot.h_p.x, robot.h_p.y
            ),
        );
    }
    Ok(mech)
}

fn simulation(s: &super::SimulationFile) -> Result<Simulation, Invalid> {
    let count = |field: &str, v: usize| {
        if v == 0 {
            fail(field, "must be >= 1")
        } else {
            Ok(v)
        }
    };
    Ok(Simulation {
        contact: s.contact,
        timestep: positive("simulation.timestep", s.timestep)?,
        settle_damping: non_negative("simulation.settle_damping", s.settle_damping)?,
        settle_kinetic_energy: positive(
            "simulation.settle_kinetic_energy",
            s.settle_kinetic_energy,
        )?,
        settle_residual: positive("simulation.settle_residual", s.settle_residual)?,
        max_steps: count("simulation.max_steps", s.max_steps)?,
        position_tolerance: positive("simulation.position_tolerance", s.position_tolerance)?,
        max_corrections: count("simulation.max_corrections", s.max_corrections)?,
    })
}

fn dynamic(d: &super::DynamicFile) -> Result<Dynamic, Invalid> {
    Ok(Dynamic {
        duration: positive("dynamic.duration", d.duration)?,
        delta_t: finite("dynamic.delta_t", d.delta_t)?,
        ee_turns: finite("dynamic.ee_turns", d.ee_turns)?,
        sample_rate: positive("dynamic.sample_rate", d.sample_rate)?,
        body_damping: non_negative("dynamic.body_damping", d.body_damping)?,
    })
}

/// Checks a map region and grid (also used for the command line's overrides).
pub fn map_region(field: &str, r: [f64; 4]) -> Result<[f64; 4], Invalid> {
    for (k, v) in r.iter().enumerate() {
        finite(&format!("{field}[{k}]"), *v)?;
    }
    if !(r[0] < r[1] && r[2] < r[3]) {
        return fail(field, format!("needs x0 < x1 and y0 < y1, got {r:?}"));
    }
    Ok(r)
}

/// Checks a map grid.
pub fn map_grid(field: &str, g: [usize; 2]) -> Result<[usize; 2], Invalid> {
    if g[0] < 2 || g[1] < 2 {
        return fail(field, format!("needs at least 2 × 2 points, got {g:?}"));
    }
    if g[0].saturating_mul(g[1]) > 25_000_000 {
        return fail(
            field,
            format!("{} points is more than the 25 million allowed", g[0] * g[1]),
        );
    }
    Ok(g)
}

fn map(m: &super::MapFile, via: &[[f64; 2]], study: &[f64]) -> Result<MapSettings, Invalid> {
    let region = match m.region {
        Some(r) => map_region("map.region", r)?,
        None => {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for v in via {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            [lo[0] - 0.4, hi[0] + 0.4, lo[1] - 0.4, hi[1] + 0.4]
        }
    };
    let grid = map_grid("map.grid", m.grid.unwrap_or([121, 81]))?;
    let delta_t = m.delta_t.clone().unwrap_or_else(|| study.to_vec());
    if delta_t.is_empty() {
        return fail("map.delta_t", "must list at least one value");
    }
    for (k, d) in delta_t.iter().enumerate() {
        finite(&format!("map.delta_t[{k}]"), *d)?;
    }
    Ok(MapSettings {
        region,
        grid,
        delta_t,
    })
}

fn deltas(field: &str, d: &[f64]) -> Result<Vec<f64>, Invalid> {
    if d.is_empty() {
        return fail(field, "must list at least one value");
    }
    for (k, v) in d.iter().enumerate() {
        finite(&format!("{field}[{k}]"), *v)?;
    }
    Ok(d.to_vec())
}

fn compensate(c: &super::CompensateFile, study: &[f64]) -> Result<Compensate, Invalid> {
    let ee = c.ee_orientation.unwrap_or([0.0, 0.0]);
    for (k, v) in ee.iter().enumerate() {
        finite(&format!("compensate.ee_orientation[{k}]"), *v)?;
    }
    let samples = c.samples.unwrap_or(61);
    if samples < 2 {
        return fail("compensate.samples", format!("must be >= 2, got {samples}"));
    }
    Ok(Compensate {
        ee_orientation: [ee[0].to_radians(), ee[1].to_radians()],
        delta_t: deltas("compensate.delta_t", c.delta_t.as_deref().unwrap_or(study))?,
        samples,
    })
}

/// Reads `cables[2].anchor`-style field names.
fn design_field(name: &str, raw: &SceneFile) -> Result<DesignField, String> {
    let indexed = |prefix: &str| -> Option<(usize, String)> {
        let rest = name.strip_prefix(prefix)?.strip_prefix('[')?;
        let (index, tail) = rest.split_once(']')?;
        Some((index.parse().ok()?, tail.strip_prefix('.')?.to_string()))
    };
    let known = "one of cables[i].exit, cables[i].anchor, platform.com, \
                 loops[j].drum_centre, loops[j].drum_radius";
    if name == "platform.com" {
        return Ok(DesignField::Com);
    }
    if let Some((i, tail)) = indexed("cables") {
        if i >= raw.cables.len() {
            return Err(format!(
                "`{name}`: the scene has {} cables",
                raw.cables.len()
            ));
        }
        return match tail.as_str() {
            "exit" => Ok(DesignField::Exit(i)),
            "anchor" => {
                let strand = raw
                    .loops
                    .iter()
                    .position(|l| l.strands.iter().any(|s| s == &raw.cables[i].name));
                match strand {
                    Some(j) => Err(format!(
                        "`{name}` is a strand of loops[{j}] and must stay on the drum's rim; \
                         free loops[{j}].drum_centre or loops[{j}].drum_radius instead"
                    )),
                    None => Ok(DesignField::Anchor(i)),
                }
            }
            _ => Err(format!("`{name}` is not a design parameter ({known})")),
        };
    }
    if let Some((j, tail)) = indexed("loops") {
        if j >= raw.loops.len() {
            return Err(format!("`{name}`: the scene has {} loops", raw.loops.len()));
        }
        return match tail.as_str() {
            "drum_centre" => Ok(DesignField::DrumCentre(j)),
            "drum_radius" => Ok(DesignField::DrumRadius(j)),
            _ => Err(format!("`{name}` is not a design parameter ({known})")),
        };
    }
    Err(format!("`{name}` is not a design parameter ({known})"))
}

/// The scene's current value of a design field.
pub fn design_value(raw: &SceneFile, field: DesignField) -> Vec<f64> {
    match field {
        DesignField::Exit(i) => raw.cables[i].exit.to_vec(),
        DesignField::Anchor(i) => raw.cables[i].anchor.to_vec(),
        DesignField::Com => raw.platform.com.to_vec(),
        DesignField::DrumCentre(j) => raw.loops[j].drum_centre.to_vec(),
        DesignField::DrumRadius(j) => vec![raw.loops[j].drum_radius],
    }
}

fn optimize(o: &super::OptimizeFile, raw: &SceneFile, study: &[f64]) -> Result<Optimize, Invalid> {
    if o.free.is_empty() {
        return fail("optimize.free", "must name at least one design parameter");
    }
    let mut free: Vec<FreeParameter> = Vec::with_capacity(o.free.len());
    for (k, f) in o.free.iter().enumerate() {
        let at = |name: &str| format!("optimize.free[{k}].{name}");
        let field = design_field(f.parameter.trim(), raw).or_else(|e| fail(at("parameter"), e))?;
        if let Some(j) = free.iter().position(|p| p.field == field) {
            return fail(
                at("parameter"),
                format!("`{}` is already optimize.free[{j}]", f.parameter),
            );
        }
        let dim = field.dim();
        for (name, b) in [("lower", &f.lower), ("upper", &f.upper)] {
            if b.len() != dim {
                return fail(
                    at(name),
                    format!("`{}` needs {dim} number(s), got {}", f.parameter, b.len()),
                );
            }
            for (c, v) in b.iter().enumerate() {
                finite(&format!("{}[{c}]", at(name)), *v)?;
            }
        }
        let value = design_value(raw, field);
        for (c, ((lo, hi), v)) in f.lower.iter().zip(&f.upper).zip(&value).enumerate() {
            if lo > hi {
                return fail(
                    at("lower"),
                    format!("lower[{c}] = {lo} is above upper[{c}] = {hi}"),
                );
            }
            if !(lo <= v && v <= hi) {
                return fail(
                    at("lower"),
                    format!(
                        "the scene's {}[{c}] = {v} lies outside [{lo}, {hi}]; the bounds must \
                         contain the design to start from",
                        f.parameter
                    ),
                );
            }
        }
        if matches!(field, DesignField::DrumRadius(_)) && f.lower[0] <= 0.0 {
            return fail(at("lower"), "a drum radius must stay > 0");
        }
        free.push(FreeParameter {
            name: f.parameter.trim().to_string(),
            field,
            lower: f.lower.clone(),
            upper: f.upper.clone(),
        });
    }
    if free
        .iter()
        .all(|p| p.lower.iter().zip(&p.upper).all(|(l, u)| l == u))
    {
        return fail(
            "optimize.free",
            "every bound is closed (lower = upper): nothing is free",
        );
    }
    let delta_t = match o.delta_t {
        Some(d) => finite("optimize.delta_t", d)?,
        None => study.iter().copied().fold(0.0, f64::max),
    };
    if delta_t == 0.0 {
        return fail(
            "optimize.delta_t",
            "must not be 0: θp is zero there (give a design δt or a study δt ≠ 0)",
        );
    }
    let at_least = |field: &str, v: Option<usize>, default: usize, min: usize| {
        let v = v.unwrap_or(default);
        if v < min {
            fail(field, format!("must be >= {min}, got {v}"))
        } else {
            Ok(v)
        }
    };
    Ok(Optimize {
        free,
        delta_t,
        tension_margin: non_negative("optimize.tension_margin", o.tension_margin.unwrap_or(1.0))?,
        max_natural_inclination: match o.max_natural_inclination {
            Some(v) => Some(positive("optimize.max_natural_inclination", v)?.to_radians()),
            None => None,
        },
        samples: at_least("optimize.samples", o.samples, 61, 2)?,
        seed: o.seed.unwrap_or(2018),
        particles: at_least("optimize.particles", o.particles, 24, 2)?,
        iterations: at_least("optimize.iterations", o.iterations, 40, 1)?,
        polish_iterations: at_least("optimize.polish_iterations", o.polish_iterations, 150, 0)?,
    })
}

fn interference(
    i: &super::InterferenceFile,
    robot: &Robot,
    mechanism: Option<&Mechanism>,
) -> Result<Interference, Invalid> {
    let clearance = non_negative("interference.clearance", i.clearance.unwrap_or(0.005))?;
    let mut shapes: Vec<PartShape> = Vec::with_capacity(i.shapes.len());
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
        let body = match s.body.as_deref().unwrap_or("support") {
            "support" => Body::Support,
            "drum" if robot.loops.is_empty() => {
                return fail(at("body"), "`drum` needs a [[loops]] entry (its axis)");
            }
            "drum" => Body::Drum,
            "end_effector" if mechanism.is_none() => {
                return fail(
                    at("body"),
                    "`end_effector` needs the [mechanism] section (its axis is \
                     mechanism.end_effector.centre)",
                );
            }
            "end_effector" => Body::EndEffector,
            other => {
                return fail(
                    at("body"),
                    format!("`{other}` is not a body: support, drum or end_effector"),
                );
            }
        };
        let outline = match (&s.polygon, s.centre, s.radius) {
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
                Outline::Polygon(pts)
            }
            (None, Some(c), Some(r)) => Outline::Disc {
                centre_p: point(&at("centre"), c)?,
                radius: positive(&at("radius"), r)?,
            },
            _ => {
                return fail(
                    at("polygon"),
                    "give either `polygon` or both `centre` and `radius`",
                );
            }
        };
        let mut attached = Vec::with_capacity(s.attached.len());
        for (c, name) in s.attached.iter().enumerate() {
            match robot.cables.iter().position(|x| &x.name == name) {
                Some(idx) => attached.push(idx),
                None => {
                    return fail(
                        format!("{}[{c}]", at("attached")),
                        format!("no cable is named `{name}`"),
                    );
                }
            }
        }
        shapes.push(PartShape {
            name: s.name.clone(),
            body,
            outline,
            attached,
        });
    }
    Ok(Interference {
        clearance,
        shapes,
        drum_axis_p: robot.loops.first().map_or(Vector2::zeros(), |l| l.c_p),
        end_effector_axis_p: mechanism.map_or(Vector2::zeros(), |m| m.end_effector.com_p),
    })
}
