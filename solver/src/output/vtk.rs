//! A dump as VTK XML PolyData (.vtp): one vertex per particle, for ParaView.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, IOBuffer, Piece,
    PolyDataPiece, Version, VertexNumbers, Vtk,
};

use super::{DumpSnapshot, write_atomically};
use crate::error::SolverError;

/// Writes the snapshot as PolyData with point arrays id, kind, velocity, rho, p, h, m; atomically.
pub fn write_vtp(path: &Path, s: &DumpSnapshot) -> Result<(), SolverError> {
    let n = s.x.len();
    let points: Vec<f64> = (0..n).flat_map(|i| [s.x[i], s.y[i], 0.0]).collect();
    let velocity: Vec<f64> = (0..n).flat_map(|i| [s.vx[i], s.vy[i], 0.0]).collect();
    let scalar = |name: &str, data: IOBuffer| {
        Attribute::DataArray(DataArray {
            name: name.into(),
            elem: ElementType::Scalars {
                num_comp: 1,
                lookup_table: None,
            },
            data,
        })
    };
    let piece = PolyDataPiece {
        points: points.into(),
        verts: Some(VertexNumbers::XML {
            connectivity: (0..n as u64).collect(),
            offsets: (1..=n as u64).collect(),
        }),
        lines: None,
        polys: None,
        strips: None,
        data: Attributes {
            point: vec![
                scalar("id", s.id.clone().into()),
                scalar("kind", s.kind.clone().into()),
                Attribute::DataArray(DataArray {
                    name: "velocity".into(),
                    elem: ElementType::Vectors,
                    data: velocity.into(),
                }),
                scalar("rho", s.rho.clone().into()),
                scalar("p", s.p.clone().into()),
                scalar("h", s.h.clone().into()),
                scalar("m", s.m.clone().into()),
            ],
            cell: Vec::new(),
        },
    };
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: String::from("wetbed dump"),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::PolyData {
            meta: None,
            pieces: vec![Piece::Inline(Box::new(piece))],
        },
        file_path: None,
    };
    write_atomically(path, |out| vtk.write_xml(out).map_err(|e| e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_polydata_that_reads_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("00001.vtp");
        let s = DumpSnapshot {
            id: vec![0, 1, 2],
            kind: vec![0; 3],
            x: vec![0.0, 0.1, 0.2],
            y: vec![0.0; 3],
            vx: vec![1.0; 3],
            vy: vec![0.0; 3],
            rho: vec![1000.0; 3],
            p: vec![0.0; 3],
            h: vec![0.005; 3],
            m: vec![0.02; 3],
        };
        write_vtp(&path, &s).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("PolyData") && text.contains("NumberOfPoints=\"3\""),
            "{text}"
        );
        let back = Vtk::import(&path).unwrap();
        assert!(matches!(back.data, DataSet::PolyData { .. }));
    }
}
