//! wetbed's own dump: one Parquet file per output time (contract 3).

use crate::{PostError, Snapshot};
use polars::prelude::*;
use std::path::Path;

/// Kind code of fluid particles in a wetbed dump.
const FLUID: u8 = 0;

/// Reads a wetbed dump and keeps its fluid particles (`kind` 0). Missing
/// columns, nulls and wrong types are errors naming the file and column.
pub fn read_wetbed_dump(path: &Path) -> Result<Snapshot, PostError> {
    let file = std::fs::File::open(path).map_err(|e| PostError::io(path, e))?;
    let df = ParquetReader::new(file)
        .finish()
        .map_err(|e| PostError::input(path, format!("not a readable Parquet dump: {e}")))?;
    let kind: Vec<u8> = column(&df, "kind", path, &DataType::UInt8, |c| {
        Ok(c.u8()?.to_vec())
    })?;
    let id: Vec<u32> = column(&df, "id", path, &DataType::UInt32, |c| {
        Ok(c.u32()?.to_vec())
    })?;
    let f = |name: &str| {
        column(&df, name, path, &DataType::Float64, |c| {
            Ok(c.f64()?.to_vec())
        })
    };
    let (x, y, vx, vy, p, rho) = (f("x")?, f("y")?, f("vx")?, f("vy")?, f("p")?, f("rho")?);
    let fluid: Vec<usize> = (0..kind.len()).filter(|&i| kind[i] == FLUID).collect();
    let pick = |v: &[f64]| fluid.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let snap = Snapshot {
        time: f64::NAN,
        id: fluid.iter().map(|&i| id[i]).collect(),
        x: pick(&x),
        y: pick(&y),
        vx: pick(&vx),
        vy: pick(&vy),
        p: pick(&p),
        rho: pick(&rho),
    };
    snap.validate(path)?;
    Ok(snap)
}

/// One column cast to `dtype`, without nulls, as a Vec.
fn column<T>(
    df: &DataFrame,
    name: &str,
    path: &Path,
    dtype: &DataType,
    get: impl Fn(&Column) -> PolarsResult<Vec<Option<T>>>,
) -> Result<Vec<T>, PostError> {
    let col = df.column(name).map_err(|_| {
        let have: Vec<String> = df
            .get_column_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        PostError::input(
            path,
            format!("no column `{name}` (the dump has {})", have.join(", ")),
        )
    })?;
    let cast = col.cast(dtype).map_err(|e| {
        PostError::input(
            path,
            format!("column `{name}`: cannot read it as {dtype}: {e}"),
        )
    })?;
    let values = get(&cast).map_err(|e| PostError::input(path, format!("column `{name}`: {e}")))?;
    values
        .into_iter()
        .enumerate()
        .map(|(row, v)| {
            v.ok_or_else(|| {
                PostError::input(
                    path,
                    format!("column `{name}`, row {}: missing or not a number", row + 1),
                )
            })
        })
        .collect()
}
