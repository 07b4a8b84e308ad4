//! A CSV that the library wrote (results.csv, map.csv, dynamic.csv, …) read back as a dict of
//! NumPy columns, keyed by the CSV's header: the very bytes the CLI writes, so every number is
//! the one in the file to the last digit (Rust prints the shortest text that reads back as
//! the same double).
//!
//! A column of `true`/`false` becomes a bool array; one of integers an int64 array; one of
//! numbers a float64 array with NaN for an empty cell; any other (cable names, statuses) a
//! list of str.

use crate::error::input;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The columns of `csv` (with a header row) in a new dict.
pub fn columns<'py>(py: Python<'py>, csv: &[u8]) -> PyResult<Bound<'py, PyDict>> {
    let (header, cells) = py
        .detach(|| split(csv))
        .map_err(|e| input(format!("reading back the CSV: {e}")))?;
    let out = PyDict::new(py);
    for (name, cells) in header.into_iter().zip(cells) {
        match typed(&cells) {
            Typed::Bool(v) => out.set_item(name, v.into_pyarray(py))?,
            Typed::Int(v) => out.set_item(name, v.into_pyarray(py))?,
            Typed::Float(v) => out.set_item(name, v.into_pyarray(py))?,
            Typed::Text => out.set_item(name, cells)?,
        }
    }
    Ok(out)
}

/// The header and the cells column by column.
fn split(csv: &[u8]) -> Result<(Vec<String>, Vec<Vec<String>>), csv::Error> {
    let mut reader = csv::ReaderBuilder::new().from_reader(csv);
    let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); header.len()];
    for record in reader.records() {
        let record = record?;
        for (column, cell) in cells.iter_mut().zip(record.iter()) {
            column.push(cell.to_string());
        }
    }
    Ok((header, cells))
}

enum Typed {
    Bool(Vec<bool>),
    Int(Vec<i64>),
    Float(Vec<f64>),
    Text,
}

fn typed(cells: &[String]) -> Typed {
    let all = |f: fn(&str) -> bool| !cells.is_empty() && cells.iter().all(|c| f(c));
    if all(|c| c == "true" || c == "false") {
        return Typed::Bool(cells.iter().map(|c| c == "true").collect());
    }
    if all(|c| c.parse::<i64>().is_ok()) {
        return Typed::Int(
            cells
                .iter()
                .map(|c| c.parse().unwrap_or_default())
                .collect(),
        );
    }
    if cells
        .iter()
        .all(|c| c.is_empty() || c.parse::<f64>().is_ok())
    {
        return Typed::Float(
            cells
                .iter()
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect(),
        );
    }
    Typed::Text
}
