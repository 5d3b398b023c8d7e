//! Foreign CSV dumps: a header line and numeric rows, with a column
//! mapping; and the DualSPHysics PartVTK `-savecsv` layout.
//!
//! Parsed by hand, line by line, because the errors must say which line
//! and column hold the bad cell; every line is read with a bound
//! ([`MAX_LINE_BYTES`]), so a foreign binary or a 2 GB header line is
//! refused without being held in memory.

use super::{ColumnMap, MAX_LINE_BYTES, read_lines};
use crate::{PostError, Snapshot};
use std::collections::HashMap;
use std::path::Path;

/// Reads a CSV dump with the mapping `map`: the first line that is not
/// blank or a `#` comment is the header; separator `map.separator` or
/// guessed (`;`, then `,`, then whitespace).
pub fn read_csv_dump(path: &Path, map: &ColumnMap) -> Result<Snapshot, PostError> {
    let text = read_lines(path, MAX_LINE_BYTES, usize::MAX)?;
    let mut lines = text
        .iter()
        .map(String::as_str)
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_at, header)) = lines.next() else {
        return Err(PostError::input(
            path,
            "empty file: expected a header line naming the columns",
        ));
    };
    parse_rows(path, map, header_at, header, lines)
}

/// Reads a DualSPHysics PartVTK CSV: a line `TimeStep [s];Np;...`, its
/// values on the next line (the time first), a blank line, the header
/// `Pos.x [m];Pos.y [m];Pos.z [m];Idp;Vel.x [m/s];...;Type;` and rows that
/// end in `;`. Returns the time (s) and the fluid particles (Type 3), with
/// z as the vertical axis.
pub fn read_dualsphysics_csv(path: &Path) -> Result<(f64, Snapshot), PostError> {
    let text = read_lines(path, MAX_LINE_BYTES, usize::MAX)?;
    let time = time_of_lines(path, &text)?;
    let map = ColumnMap::preset(super::Preset::DualSphysics);
    let mut lines = text
        .iter()
        .map(String::as_str)
        .enumerate()
        .skip(2)
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((header_at, header)) = lines.next() else {
        return Err(PostError::input(
            path,
            "no header line after the time lines",
        ));
    };
    let mut snap = parse_rows(path, &map, header_at, header, lines)?;
    snap.time = time;
    Ok((time, snap))
}

/// The time of a DualSPHysics PartVTK CSV: the first value on line 2,
/// under `TimeStep [s]` on line 1.
pub fn dualsphysics_time(path: &Path) -> Result<f64, PostError> {
    time_of_lines(path, &read_lines(path, MAX_LINE_BYTES, 2)?)
}

/// The time of a DualSPHysics PartVTK CSV from its first lines.
fn time_of_lines(path: &Path, lines: &[String]) -> Result<f64, PostError> {
    let mut lines = lines.iter().map(String::as_str);
    let first = lines.next().unwrap_or("");
    if !first.trim_start().starts_with("TimeStep") {
        return Err(PostError::input(
            path,
            format!(
                "line 1: expected the DualSPHysics line `TimeStep [s];Np;...`, found {first:?}"
            ),
        ));
    }
    let cell = lines
        .next()
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_string();
    cell.parse::<f64>()
        .ok()
        .filter(|t| t.is_finite())
        .ok_or_else(|| {
            PostError::input(
                path,
                format!("line 2, column 1: expected the time in s, found {cell:?}"),
            )
        })
}

/// Splits a line at the separator, trims blanks and quotes, and drops the
/// one empty field a trailing separator leaves.
fn split_fields(line: &str, sep: Option<char>) -> Vec<&str> {
    let mut fields: Vec<&str> = match sep {
        Some(c) => line.split(c).map(|f| f.trim().trim_matches('"')).collect(),
        None => line.split_whitespace().collect(),
    };
    if fields.len() > 1 && fields.last() == Some(&"") {
        fields.pop();
    }
    fields
}

fn guess_separator(header: &str) -> Option<char> {
    [';', ',', '\t'].into_iter().find(|&c| header.contains(c))
}

/// The header's column index of every mapped name.
fn locate(path: &Path, header_line: usize, names: &[&str], name: &str) -> Result<usize, PostError> {
    names.iter().position(|n| *n == name).ok_or_else(|| {
        PostError::input(
            path,
            format!(
                "line {}: no column {name:?} in the header (it has {}); map it with --columns",
                header_line + 1,
                names
                    .iter()
                    .map(|n| format!("{n:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

/// How many of [`ColumnMap::fields`] come first and are the position (x,
/// y): these must be finite, the others may hold NaN for "not given".
const POSITION_FIELDS: usize = 2;

/// Parses the rows after the header into a snapshot; every error names the
/// file's line (0-based `at` + 1, header and comments counted) and column.
fn parse_rows<'a>(
    path: &Path,
    map: &ColumnMap,
    header_at: usize,
    header: &str,
    rows: impl Iterator<Item = (usize, &'a str)>,
) -> Result<Snapshot, PostError> {
    let sep = map.separator.or_else(|| guess_separator(header));
    let names = split_fields(header, sep);
    let fields = map.fields();
    let mut slots: Vec<Option<usize>> = Vec::with_capacity(8);
    for (_, name) in &fields {
        slots.push(
            name.map(|n| locate(path, header_at, &names, n))
                .transpose()?,
        );
    }
    let id_col = map
        .id
        .as_deref()
        .map(|n| locate(path, header_at, &names, n))
        .transpose()?;
    let kind_col = map
        .kind
        .as_deref()
        .map(|n| locate(path, header_at, &names, n))
        .transpose()?;
    let mut columns: [Vec<f64>; 6] = Default::default();
    let mut ids = Vec::new();
    // The 0-based line of each id seen so far: an id must not repeat.
    let mut line_of_id: HashMap<u32, usize> = HashMap::new();
    let mut kept = 0u32;
    for (at, line) in rows {
        let cells = split_fields(line, sep);
        if cells.len() != names.len() {
            return Err(PostError::input(
                path,
                format!(
                    "line {}: {} fields, the header (line {}) has {}",
                    at + 1,
                    cells.len(),
                    header_at + 1,
                    names.len()
                ),
            ));
        }
        let number = |col: usize| -> Result<f64, PostError> {
            cells[col].parse::<f64>().map_err(|_| {
                PostError::input(
                    path,
                    format!(
                        "line {}, column {} ({:?}): expected a number, found {:?}",
                        at + 1,
                        col + 1,
                        names[col],
                        cells[col]
                    ),
                )
            })
        };
        if let Some(k) = kind_col
            && !map.fluid.contains(&number(k)?)
        {
            continue;
        }
        for (k, (slot, column)) in slots.iter().zip(columns.iter_mut()).enumerate() {
            column.push(match slot {
                Some(col) => {
                    let v = number(*col)?;
                    if k < POSITION_FIELDS && !v.is_finite() {
                        return Err(PostError::input(
                            path,
                            format!(
                                "line {}, column {} ({:?}): a position must be finite, found {v}",
                                at + 1,
                                col + 1,
                                names[*col]
                            ),
                        ));
                    }
                    v
                }
                None => f64::NAN,
            });
        }
        ids.push(match id_col {
            Some(col) => {
                let v = number(col)?;
                if v < 0.0 || v > u32::MAX as f64 || v.fract() != 0.0 {
                    return Err(PostError::input(
                        path,
                        format!(
                            "line {}, column {}: expected a particle id, found {v}",
                            at + 1,
                            col + 1
                        ),
                    ));
                }
                let id = v as u32;
                if let Some(first) = line_of_id.insert(id, at) {
                    return Err(PostError::input(
                        path,
                        format!(
                            "line {}, column {}: particle id {id} repeats the id of line {}",
                            at + 1,
                            col + 1,
                            first + 1
                        ),
                    ));
                }
                id
            }
            None => kept,
        });
        kept += 1;
    }
    if ids.is_empty() {
        return Err(PostError::input(
            path,
            "no particle rows (or none of a fluid kind) after the header",
        ));
    }
    let [x, y, vx, vy, p, rho] = columns;
    let snap = Snapshot {
        time: f64::NAN,
        id: ids,
        x,
        y,
        vx,
        vy,
        p,
        rho,
    };
    snap.validate(path)?;
    Ok(snap)
}
