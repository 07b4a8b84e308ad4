//! `[optimize]`: the free design parameters, their bounds (which must hold the scene's own
//! design) and the settings of the search.

use super::SceneError;
use super::check::{fail, finite, non_negative, positive};
use super::design::{DesignFile, place};
use super::file::OptimizeFile;

/// A design parameter `cableloop optimize` may change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignField {
    /// `cables[i].exit`: A_i, frame b.
    Exit(usize),
    /// `cables[i].anchor` of a plain cable: B_i, frame p.
    Anchor(usize),
    /// `platform.com`: H, frame p.
    Com,
    /// `loops[j].drum_centre`, frame p (the strands' anchors move with it).
    DrumCentre(usize),
    /// `loops[j].drum_radius` (the strands' anchors stay on the rim, on the same side).
    DrumRadius(usize),
}

impl DesignField {
    /// Scalars this field contributes to the design vector in a space of dimension `space`.
    pub fn dim(&self, space: usize) -> usize {
        match self {
            Self::DrumRadius(_) => 1,
            _ => space,
        }
    }
}

/// One free parameter with its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// The scene field as written (`cables[2].anchor`).
    pub name: String,
    pub field: DesignField,
    /// One bound per coordinate, lower ≤ upper; the scene's value lies between them.
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

/// The design optimisation, validated (see [`OptimizeFile`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Optimize {
    pub free: Vec<FreeParameter>,
    /// [N]
    pub delta_t: f64,
    /// [N]
    pub tension_margin: f64,
    /// Largest allowed |θn| [rad], if any.
    pub max_natural_inclination: Option<f64>,
    pub samples: usize,
    pub seed: u64,
    pub particles: usize,
    pub iterations: usize,
    pub polish_iterations: usize,
}

/// Reads a design field's name as written in a scene (`cables[2].anchor`, `platform.com`,
/// `loops[0].drum_radius`); the error says why another name is not one.
pub fn design_field<F: DesignFile>(name: &str, raw: &F) -> Result<DesignField, String> {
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
    let (cables, strands) = (raw.cable_names(), raw.strands());
    if let Some((i, tail)) = indexed("cables") {
        if i >= cables.len() {
            return Err(format!("`{name}`: the scene has {} cables", cables.len()));
        }
        return match tail.as_str() {
            "exit" => Ok(DesignField::Exit(i)),
            "anchor" => {
                let strand = strands.iter().position(|l| l.contains(&cables[i]));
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
        if j >= strands.len() {
            return Err(format!("`{name}`: the scene has {} loops", strands.len()));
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
pub fn design_value<F: DesignFile>(raw: &F, field: DesignField) -> Vec<f64> {
    // A field [`design_field`] read names a value the file has.
    raw.get(place(field)).unwrap_or_default()
}

pub(super) fn optimize<F: DesignFile>(
    o: &OptimizeFile,
    raw: &F,
    study: &[f64],
) -> Result<Optimize, SceneError> {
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
        let dim = field.dim(F::DIM);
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
                // The bound the design lies beyond.
                return fail(
                    at(if v < lo { "lower" } else { "upper" }),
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
