//! The Parquet dump (ARCHITECTURE.md contract 3).

use std::path::Path;

use polars::prelude::*;

use super::{DumpSnapshot, write_atomically};
use crate::error::SolverError;

/// The dump's columns, in order.
pub const COLUMNS: [&str; 10] = ["id", "kind", "x", "y", "vx", "vy", "rho", "p", "h", "m"];

/// Writes one dump: `id` u32, `kind` u8, `x y vx vy rho p h m` f64, one row
/// per particle in id order; atomically.
pub fn write_parquet(path: &Path, s: &DumpSnapshot) -> Result<(), SolverError> {
    let mut frame = df!(
        "id" => &s.id,
        "kind" => &s.kind,
        "x" => &s.x,
        "y" => &s.y,
        "vx" => &s.vx,
        "vy" => &s.vy,
        "rho" => &s.rho,
        "p" => &s.p,
        "h" => &s.h,
        "m" => &s.m,
    )
    .map_err(|e| SolverError::output(path, e))?;
    write_atomically(path, |out| {
        ParquetWriter::new(out)
            .finish(&mut frame)
            .map(|_| ())
            .map_err(|e| e.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_and_types_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("00000.parquet");
        let s = DumpSnapshot {
            id: vec![0, 1],
            kind: vec![0, 0],
            x: vec![0.1, 0.2],
            y: vec![0.01, 0.02],
            vx: vec![0.0, 1.0],
            vy: vec![0.0, -1.0],
            rho: vec![1000.0, 1001.0],
            p: vec![0.0, 121.0],
            h: vec![0.0054; 2],
            m: vec![0.02; 2],
        };
        write_parquet(&path, &s).unwrap();
        let frame = ParquetReader::new(std::fs::File::open(&path).unwrap())
            .finish()
            .unwrap();
        let names: Vec<String> = frame
            .get_column_names()
            .iter()
            .map(|n| n.to_string())
            .collect();
        assert_eq!(names, COLUMNS);
        assert_eq!(frame.column("id").unwrap().dtype(), &DataType::UInt32);
        assert_eq!(frame.column("kind").unwrap().dtype(), &DataType::UInt8);
        assert_eq!(
            frame.column("rho").unwrap().f64().unwrap().get(1),
            Some(1001.0)
        );
        assert!(!dir.path().join(".00000.parquet.tmp").exists());
    }
}
