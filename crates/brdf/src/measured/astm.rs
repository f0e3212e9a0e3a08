//! The Cornell gonioreflectometer's text files in the ASTM E1392 layout (`.astm`).
//!
//! # The format
//!
//! ```text
//! LAB_NAME Cornell University, Program of Computer Graphics
//! SAMPLE_NAME Blue Lucite
//! NUM_POINTS 1439
//! VARS theta_i,phi_i,theta_s,phi_s,400nm,410nm,…,700nm
//!
//! 0.872665,0.000000,0.573513,0.000000,0.014369,0.018226,…
//! ```
//!
//! - a header of `KEY value` lines (the key is the first word, the value the rest of the line;
//!   blank lines are skipped), kept in [`Measurement::header`];
//! - `NUM_POINTS n`, the number of rows, and `VARS`, the comma-separated column names, which
//!   ends the header: `theta_i,phi_i,theta_s,phi_s` (angles in radians; see
//!   [`scattered`](super::scattered) for the directions) then one column per wavelength,
//!   written `400nm` (or `400`);
//! - then exactly `n` rows of comma-separated numbers, one value per column.
//!
//! Errors name the file and the line: a missing or repeated `NUM_POINTS` or `VARS`, a
//! `NUM_POINTS` that is not a positive integer, a header line that is not `KEY value`, columns
//! other than the four angles and wavelengths, a row with the wrong number of fields, a field
//! that is not a number, NaN or infinite, an angle out of range, fewer or more rows than
//! `NUM_POINTS`. Other header keys are descriptive (laboratory, sample, date) and kept as they
//! are.

use std::path::Path;

use super::scattered::{Builder, Measurement, text_of};
use crate::BrdfError;

/// The four angle columns that must open `VARS`.
const ANGLE_COLUMNS: [&str; 4] = ["theta_i", "phi_i", "theta_s", "phi_s"];

/// The most rows a file may declare (a gonioreflectometer measures thousands).
pub const MAX_POINTS: usize = 10_000_000;

/// Reads a `.astm` file.
pub fn load(path: &Path) -> Result<Measurement, BrdfError> {
    let bytes = std::fs::read(path).map_err(|e| BrdfError::io(path, e))?;
    parse(&bytes, path)
}

/// Parses the bytes of a `.astm` file; `path` is only used in messages.
pub fn parse(bytes: &[u8], path: &Path) -> Result<Measurement, BrdfError> {
    let text = text_of(bytes, path)?;
    let err = |line: usize, m: String| BrdfError::format(path, format!("line {line}: {m}"));
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l.trim()));
    let mut header: Vec<(String, String)> = Vec::new();
    let mut num_points: Option<(usize, usize)> = None;
    let mut vars: Option<(usize, Vec<String>)> = None;
    let mut last_line = 0;
    for (n, line) in lines.by_ref() {
        last_line = n;
        if line.is_empty() {
            continue;
        }
        let (key, value) = match line.split_once(char::is_whitespace) {
            Some((k, v)) => (k, v.trim()),
            None => (line, ""),
        };
        let is_key = key.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
            && key.starts_with(|c: char| c.is_ascii_uppercase());
        if !is_key {
            let what = if line.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.') {
                "a data row before the VARS line (VARS must name the columns first)".to_string()
            } else {
                format!("`{}` is not a header line `KEY value`", shorten(line))
            };
            return Err(err(n, what));
        }
        match key {
            "NUM_POINTS" => {
                if let Some((first, _)) = num_points {
                    return Err(err(n, format!("NUM_POINTS repeated (first on line {first})")));
                }
                let count = value.parse::<usize>().ok().filter(|&c| (1..=MAX_POINTS).contains(&c));
                let Some(count) = count else {
                    return Err(err(
                        n,
                        format!(
                            "NUM_POINTS `{}`: expected a whole number from 1 to {MAX_POINTS}",
                            shorten(value)
                        ),
                    ));
                };
                num_points = Some((n, count));
            }
            "VARS" => {
                vars = Some((n, value.split(',').map(|s| s.trim().to_string()).collect()));
                break;
            }
            _ => {}
        }
        header.push((key.to_string(), value.to_string()));
    }
    let Some((vars_line, columns)) = vars else {
        return Err(err(
            last_line.max(1),
            "the file ends without a VARS line naming the columns".into(),
        ));
    };
    let Some((_, expected_rows)) = num_points else {
        return Err(err(vars_line, "VARS reached without a NUM_POINTS line before it".into()));
    };
    if columns.len() < 5 {
        return Err(err(
            vars_line,
            format!(
                "VARS has {} column(s); expected theta_i,phi_i,theta_s,phi_s and at least one wavelength",
                columns.len()
            ),
        ));
    }
    for (k, want) in ANGLE_COLUMNS.iter().enumerate() {
        if !columns[k].eq_ignore_ascii_case(want) {
            return Err(err(
                vars_line,
                format!("VARS column {} is `{}`, expected `{want}`", k + 1, shorten(&columns[k])),
            ));
        }
    }
    let mut wavelengths = Vec::with_capacity(columns.len() - 4);
    for (k, c) in columns.iter().enumerate().skip(4) {
        let number = c.strip_suffix("nm").unwrap_or(c).trim();
        match number.parse::<f64>() {
            Ok(l) if l.is_finite() => wavelengths.push(l),
            _ => {
                return Err(err(
                    vars_line,
                    format!(
                        "VARS column {} is `{}`: expected a wavelength such as `400nm`",
                        k + 1,
                        shorten(c)
                    ),
                ));
            }
        }
    }
    header.push(("VARS".to_string(), columns.join(",")));
    let mut builder = Builder::new(path, header, wavelengths, vars_line)?;
    let name = |k: usize| match columns.get(k) {
        Some(c) => format!("field {} ({c})", k + 1),
        None => format!("field {}", k + 1),
    };
    let mut row = Vec::with_capacity(builder.row_len());
    for (n, line) in lines {
        last_line = n;
        if line.is_empty() {
            continue;
        }
        if builder.rows() == expected_rows {
            return Err(err(n, format!("a row beyond the {expected_rows} declared by NUM_POINTS")));
        }
        row.clear();
        for (k, field) in line.split(',').enumerate() {
            let field = field.trim();
            if k >= builder.row_len() {
                break;
            }
            match field.parse::<f64>() {
                Ok(v) => row.push(v),
                Err(_) => {
                    return Err(err(
                        n,
                        format!("{} `{}` is not a number", name(k), shorten(field)),
                    ));
                }
            }
        }
        let fields = line.split(',').count();
        if fields != builder.row_len() {
            return Err(err(
                n,
                format!("{fields} fields, expected {} (the columns of VARS)", builder.row_len()),
            ));
        }
        builder.push(n, &row, &name)?;
    }
    if builder.rows() < expected_rows {
        return Err(err(
            last_line.max(vars_line),
            format!(
                "the file ends after {} of the {expected_rows} rows declared by NUM_POINTS \
                 (truncated?)",
                builder.rows()
            ),
        ));
    }
    builder.finish(last_line)
}

/// At most 40 characters of `s`, for messages.
pub(crate) fn shorten(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push('…');
    }
    out
}
