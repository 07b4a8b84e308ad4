//! Arguments from Python, checked: positions of P, loads, the contact model.

use crate::error::input;
use cableloop::model::ContactModel;
use cableloop::record::{Recording, Viewer};
use cableloop::scene::{Simulation, Study};
use nalgebra::{Vector2, Vector3};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// `points` as positions of P (frame b [m]): anything NumPy reads as an (N, 2) array of
/// numbers; a non-finite entry is refused naming its row.
pub fn points(py: Python<'_>, points: &Bound<'_, PyAny>) -> PyResult<Vec<Vector2<f64>>> {
    Ok(rows(py, points, 2)?
        .chunks(2)
        .map(|r| Vector2::new(r[0], r[1]))
        .collect())
}

/// `points` as spatial positions of P (frame b [m]): an (N, 3) array, as [`points`].
pub fn points3(py: Python<'_>, points: &Bound<'_, PyAny>) -> PyResult<Vec<Vector3<f64>>> {
    Ok(rows(py, points, 3)?
        .chunks(3)
        .map(|r| Vector3::new(r[0], r[1], r[2]))
        .collect())
}

/// The rows of an (N, `dim`) array of finite numbers, flat.
fn rows(py: Python<'_>, points: &Bound<'_, PyAny>, dim: usize) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let array = np
        .call_method1("ascontiguousarray", (points,))
        .and_then(|a| a.call_method1("astype", ("float64",)))
        .map_err(|e| input(format!("points: not an array of numbers ({e})")))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape[1] != dim {
        let (names, kind) = if dim == 2 {
            ("x, y", "")
        } else {
            ("x, y, z", " (the scene is spatial)")
        };
        return Err(input(format!(
            "points: must be an (N, {dim}) array of positions {names} of P in frame b [m]{kind}, got shape {shape:?}"
        )));
    }
    let array: PyReadonlyArray2<f64> = array.extract()?;
    let view = array.as_array();
    let mut out = Vec::with_capacity(array.len());
    for (k, row) in view.rows().into_iter().enumerate() {
        if !row.iter().all(|v| v.is_finite()) {
            let text: Vec<String> = row.iter().map(f64::to_string).collect();
            return Err(input(format!(
                "points[{k}] = ({}): every coordinate must be a finite number",
                text.join(", ")
            )));
        }
        out.extend(row.iter().copied());
    }
    Ok(out)
}

/// One position of P: a sequence of two finite numbers.
pub fn point(p: &Bound<'_, PyAny>) -> PyResult<Vector2<f64>> {
    let v: Vec<f64> = p
        .extract()
        .map_err(|_| input("p: must be two numbers x, y (frame b [m])"))?;
    match v.as_slice() {
        [x, y] if x.is_finite() && y.is_finite() => Ok(Vector2::new(*x, *y)),
        _ => Err(input(format!(
            "p: must be two finite numbers x, y (frame b [m]), got {v:?}"
        ))),
    }
}

/// Loop tension differences δt [N]: `None` for the scene's study, a number, or a sequence.
pub fn delta_t(study: &Study, d: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
    let values: Vec<f64> = match d {
        None => return Ok(study.delta_t.values()),
        Some(d) if d.is_none() => return Ok(study.delta_t.values()),
        Some(d) => match d.extract::<f64>() {
            Ok(v) => vec![v],
            Err(_) => d
                .extract()
                .map_err(|_| input("delta_t: must be a number or a sequence of numbers [N]"))?,
        },
    };
    if values.is_empty() {
        return Err(input("delta_t: give at least one value [N]"));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(input(format!("delta_t: must be finite, got {v}")));
    }
    Ok(values)
}

/// The loops' loads of a spatial robot with `loops` loops: `None` for the scene's study (each
/// value on every loop), a number, or a sequence whose items are numbers (every loop alike)
/// or sequences of one δt per loop.
pub fn loads(
    study: &Study,
    d: Option<&Bound<'_, PyAny>>,
    loops: usize,
) -> PyResult<Vec<cableloop::model::Loads>> {
    use cableloop::model::Loads;
    let Some(d) = d.filter(|d| !d.is_none()) else {
        return Ok(study.delta_t.loads().to_vec());
    };
    if let Ok(v) = d.extract::<f64>() {
        return Ok(vec![Loads::every(finite(v)?)]);
    }
    let items: Vec<Bound<'_, PyAny>> = d
        .try_iter()
        .and_then(|it| it.collect::<PyResult<Vec<_>>>())
        .map_err(|_| input("delta_t: must be a number or a sequence [N]"))?;
    if items.is_empty() {
        return Err(input("delta_t: give at least one value [N]"));
    }
    items
        .iter()
        .map(|item| {
            let load = match item.extract::<f64>() {
                Ok(v) => Loads::every(finite(v)?),
                Err(_) => {
                    let v: Vec<f64> = item.extract().map_err(|_| {
                        input("delta_t: each item must be a number or one number per loop [N]")
                    })?;
                    Loads::per_loop(v.into_iter().map(finite).collect::<PyResult<_>>()?)
                }
            };
            load.check(loops)
                .map_err(|e| input(format!("delta_t: {e}")))?;
            Ok(load)
        })
        .collect()
}

fn finite(v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(input(format!("delta_t: must be finite, got {v}")))
    }
}

/// A sequence of exactly N numbers (`names` says which), or `None`.
pub fn sized<T: Copy, const N: usize>(
    v: Option<Vec<T>>,
    what: &str,
    names: &str,
) -> PyResult<Option<[T; N]>> {
    v.map(|v| {
        <[T; N]>::try_from(v.as_slice()).map_err(|_| {
            input(format!(
                "{what}: takes {N} numbers ({names}) on this scene, got {}",
                v.len()
            ))
        })
    })
    .transpose()
}

/// `"fixed"` or `"wrap"`; `None` for the scene's `simulation.contact`.
pub fn contact(settings: &Simulation, c: Option<&str>) -> PyResult<ContactModel> {
    match c {
        None => Ok(settings.contact),
        Some("fixed") => Ok(ContactModel::Fixed),
        Some("wrap") => Ok(ContactModel::Wrap),
        Some(other) => Err(input(format!(
            "contact: must be \"fixed\" or \"wrap\", got {other:?}"
        ))),
    }
}

/// Where a study's recording goes: its file in `out` (with `rrd`) and, with `connect` (`True`
/// for the viewer's local address, or a `rerun+http://HOST:PORT/proxy` URL) or `spawn`
/// (start `rerun`, or use the one already listening), a viewer it is streamed to.
pub fn recording(
    rrd: bool,
    connect: Option<&Bound<'_, PyAny>>,
    spawn: bool,
) -> PyResult<Recording> {
    use crate::error::IntoPy;
    let connect = match connect {
        None => None,
        Some(c) if c.is_none() => None,
        Some(c) => match c.extract::<bool>() {
            Ok(true) => Some(Viewer::default()),
            Ok(false) => None,
            Err(_) => {
                let url: String = c.extract().map_err(|_| {
                    input("connect: must be True or a viewer's URL (rerun+http://HOST:PORT/proxy)")
                })?;
                Some(Viewer::new(url).map_err(|e| input(format!("connect: {e}")))?)
            }
        },
    };
    let viewer = match (connect, spawn) {
        (Some(_), true) => return Err(input("connect and spawn: give one of them")),
        (Some(v), false) => Some(v),
        (None, true) => Some(cableloop::record::spawn_viewer().py_err()?),
        (None, false) => None,
    };
    Ok(Recording { file: rrd, viewer })
}
