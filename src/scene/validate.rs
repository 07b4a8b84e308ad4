//! Validation of a parsed scene: every rule names the field it checks.

use super::{Dynamic, MapSettings, Scene, SceneFile, Simulation, Study};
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
    Ok(Scene {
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
