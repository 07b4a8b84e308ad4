//! The robot's rules: the platform, the cables and the loops (Eq. 1–13's data), several of
//! which span fields (distinct exits, strands on their drum's rim, the side each is wound on).

use super::SceneError;
use super::check::{GEOMETRY_TOL, fail, non_negative, point, positive};
use super::file::SceneFile;
use crate::model::pulley::Pulley;
use crate::model::{Cable, CableLoop, Robot};
use nalgebra::Vector2;

/// The robot of a scene file; the loops' rules look at the path's via points (where the drum
/// model needs a tangent line, and the pose at which a strand's side is read).
pub(super) fn robot(raw: &SceneFile) -> Result<Robot, SceneError> {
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
        let pulley = match &c.pulley {
            Some(p) => {
                if p.reference.is_some() {
                    return fail(
                        f("pulley.reference"),
                        "a planar pulley has no swivel (its groove is in the robot's plane)",
                    );
                }
                let axis = Vector2::new(p.axis[0].get(), p.axis[1].get());
                if axis.norm() <= 1e-12 {
                    return fail(f("pulley.axis"), "must not be zero");
                }
                let k = axis.normalize();
                Some(Pulley {
                    entry_b: a_b,
                    axis_b: k,
                    radius: p.radius.get(),
                    // The plane has no swivel: the reference is k turned by +90°.
                    reference_b: Vector2::new(-k.y, k.x),
                })
            }
            None => None,
        };
        let b_p = point(&f("anchor"), c.anchor)?;
        let axial = super::check::axial(i, c.stiffness.is_some(), c.modulus, c.section)?;
        // A representative stiffness for E·A cables, as in space: over the straight length
        // with P at the first via point, the MP level (the time-step check's and Approach 1's
        // modes'; the held statics and the simulation take E·A / L).
        let stiffness = match (axial, raw.path.via.first()) {
            (Some(ea), Some(v)) => ea / (a_b - (Vector2::new(v[0], v[1]) + b_p)).norm().max(1e-9),
            (Some(ea), None) => ea,
            (None, _) => positive(
                &f("stiffness"),
                c.stiffness.unwrap_or(super::file::DEFAULT_STIFFNESS),
            )?,
        };
        cables.push(Cable {
            name: c.name.clone(),
            a_b,
            b_p,
            stiffness,
            axial,
            damping: non_negative(&f("damping"), c.damping)?,
            pulley,
        });
    }

    let mut loops: Vec<CableLoop> = Vec::with_capacity(raw.loops.len());
    for (j, l) in raw.loops.iter().enumerate() {
        let f = |name: &str| format!("loops[{j}].{name}");
        let mut strands = [0usize; 2];
        for (side, s) in l.strands.iter().enumerate() {
            let field = f(&format!("strands[{side}]"));
            let Some(i) = cables.iter().position(|c| &c.name == s) else {
                return fail(
                    field,
                    super::check::no_such_cable(s, cables.iter().map(|c| &c.name)),
                );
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
                            "strand `{}` (from cables[{i}].exit to cables[{i}].anchor, at \
                             path.via[0] with the MP level) turns the drum {} but the {} \
                             strand must turn it {} (δt = t_second − t_first); swap the strands",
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

    Ok(Robot {
        name: raw.name.clone().unwrap_or_else(|| "unnamed".into()),
        mass,
        h_p,
        g_b,
        cables,
        loops,
    })
}
