//! Dump readers: good files, and malformed ones giving errors that name
//! the file and the problem.

use polars::prelude::*;
use std::path::{Path, PathBuf};
use wetbed_postproc::read::{
    ColumnMap, Preset, read_csv_dump, read_dualsphysics_csv, read_vtk_dump, read_wetbed_dump,
};

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(rel)
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn plain() -> ColumnMap {
    ColumnMap::preset(Preset::Plain)
}

/// The error text, which must name the file.
fn error_of<T: std::fmt::Debug>(
    result: Result<T, wetbed_postproc::PostError>,
    path: &Path,
) -> String {
    let text = result.unwrap_err().to_string();
    assert!(
        text.contains(&path.display().to_string()),
        "no file name in {text:?}"
    );
    text
}

#[test]
fn a_plain_csv_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        &dir,
        "a.csv",
        "x,y,vx,vy,p,rho\n0.1,0.2,1,2,3,1000\n0.3,0.4,5,6,7,1001\n",
    );
    let snap = read_csv_dump(&path, &plain()).unwrap();
    assert_eq!(snap.x, vec![0.1, 0.3]);
    assert_eq!(snap.vy, vec![2.0, 6.0]);
    assert_eq!(snap.id, vec![0, 1]);
}

#[test]
fn a_column_mapping_renames_and_filters() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "a.csv", "# a comment\nX;Z;T\n0.1;0.2;1\n0.3;0.4;0\n");
    let map = ColumnMap::parse("x=X,y=Z,kind=T,fluid=1", plain()).unwrap();
    let map = ColumnMap {
        vx: None,
        vy: None,
        p: None,
        rho: None,
        ..map
    };
    let snap = read_csv_dump(&path, &map).unwrap();
    assert_eq!((snap.x.clone(), snap.y.clone()), (vec![0.1], vec![0.2]));
    assert!(snap.p[0].is_nan());
    assert!(ColumnMap::parse("speed=U", plain()).is_err());
}

/// A TOML column map with its own separator; an unknown key is refused.
#[test]
fn a_toml_column_map_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let toml = write(
        &dir,
        "map.toml",
        "x = \"X\"\ny = \"Y\"\np = \"P\"\nseparator = \"|\"\n",
    );
    let map = ColumnMap::parse(toml.to_str().unwrap(), plain()).unwrap();
    let path = write(&dir, "a.csv", "X|Y|P\n0.1|0.2|3\n");
    let snap = read_csv_dump(&path, &map).unwrap();
    assert_eq!((snap.x[0], snap.y[0], snap.p[0]), (0.1, 0.2, 3.0));
    assert!(snap.vx[0].is_nan());
    let bad = write(&dir, "bad.toml", "x = \"X\"\ny = \"Y\"\nspeed = \"U\"\n");
    assert!(error_of(ColumnMap::parse(bad.to_str().unwrap(), plain()), &bad).contains("speed"));
}

#[test]
fn a_missing_column_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "a.csv", "x,y,vx,vy,rho\n0.1,0.2,1,2,1000\n");
    let text = error_of(read_csv_dump(&path, &plain()), &path);
    assert!(
        text.contains("line 1") && text.contains("no column \"p\""),
        "{text}"
    );
}

#[test]
fn a_non_numeric_cell_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        &dir,
        "a.csv",
        "x,y,vx,vy,p,rho\n0.1,0.2,1,2,3,1000\n0.3,abc,5,6,7,1001\n",
    );
    let text = error_of(read_csv_dump(&path, &plain()), &path);
    assert!(
        text.contains("line 3, column 2") && text.contains("\"abc\""),
        "{text}"
    );
}

/// The NaN is y (column 2) of the first row, the file's line 2.
#[test]
fn a_nan_position_is_refused_at_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "a.csv", "x,y,vx,vy,p,rho\n0.1,NaN,1,2,3,1000\n");
    let text = error_of(read_csv_dump(&path, &plain()), &path);
    assert!(
        text.contains("line 2, column 2") && text.contains("must be finite"),
        "{text}"
    );
}

/// Id 7 is on line 3 (after a comment and the header) and again on line 5.
#[test]
fn a_duplicated_particle_id_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = "# ids\nid,x,y\n7,0.1,0.2\n8,0.3,0.4\n7,0.5,0.6\n";
    let path = write(&dir, "a.csv", text);
    let map = ColumnMap::parse("x=x,y=y,id=id", plain()).unwrap();
    let map = ColumnMap {
        vx: None,
        vy: None,
        p: None,
        rho: None,
        ..map
    };
    let text = error_of(read_csv_dump(&path, &map), &path);
    assert!(
        text.contains("line 5, column 1: particle id 7 repeats the id of line 3"),
        "{text}"
    );
}

#[test]
fn an_empty_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "a.csv", "");
    assert!(error_of(read_csv_dump(&path, &plain()), &path).contains("empty file"));
    let header_only = write(&dir, "b.csv", "x,y,vx,vy,p,rho\n");
    assert!(
        error_of(read_csv_dump(&header_only, &plain()), &header_only).contains("no particle rows")
    );
    let parquet = write(&dir, "c.parquet", "");
    assert!(error_of(read_wetbed_dump(&parquet), &parquet).contains("not a readable Parquet"));
}

#[test]
fn a_short_row_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "a.csv", "x,y,vx,vy,p,rho\n0.1,0.2,1,2,3\n");
    assert!(error_of(read_csv_dump(&path, &plain()), &path).contains("line 2: 5 fields"));
}

/// A Parquet dump without `p`, and one with a NaN position.
#[test]
fn malformed_parquet_dumps_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let dump = |name: &str, y0: f64, with_p: bool| {
        let mut cols = vec![
            Column::new("id".into(), vec![0u32, 1]),
            Column::new("kind".into(), vec![0u8, 0]),
            Column::new("x".into(), vec![0.1, 0.2]),
            Column::new("y".into(), vec![y0, 0.2]),
            Column::new("vx".into(), vec![0.0, 0.0]),
            Column::new("vy".into(), vec![0.0, 0.0]),
            Column::new("rho".into(), vec![1000.0, 1000.0]),
        ];
        if with_p {
            cols.push(Column::new("p".into(), vec![0.0, 0.0]));
        }
        let mut df = DataFrame::new_infer_height(cols).unwrap();
        let path = dir.path().join(name);
        ParquetWriter::new(std::fs::File::create(&path).unwrap())
            .finish(&mut df)
            .unwrap();
        path
    };
    let good = dump("good.parquet", 0.1, true);
    assert_eq!(read_wetbed_dump(&good).unwrap().len(), 2);
    let no_p = dump("no_p.parquet", 0.1, false);
    assert!(error_of(read_wetbed_dump(&no_p), &no_p).contains("no column `p`"));
    let nan = dump("nan.parquet", f64::NAN, true);
    assert!(error_of(read_wetbed_dump(&nan), &nan).contains("non-finite position"));
}

/// The DualSPHysics fixture: time from line 2, z vertical, the two
/// Type 0 bed particles dropped, ids from Idp; the same particles as the
/// wetbed dump it was written from (to the 8 digits it prints).
#[test]
fn the_dualsphysics_csv_matches_its_source_dump() {
    let (time, snap) = read_dualsphysics_csv(&fixture("dualsphysics/partfluid_0005.csv")).unwrap();
    let source = read_wetbed_dump(&fixture("wetbed-d38-res4/dumps/00005.parquet")).unwrap();
    assert_eq!(time, 0.176);
    assert_eq!(snap.len(), source.len());
    assert_eq!(snap.id, source.id);
    for i in 0..snap.len() {
        assert!((snap.y[i] - source.y[i]).abs() <= 1e-7 * source.y[i].abs().max(1e-3));
        assert!((snap.p[i] - source.p[i]).abs() <= 1e-7 * source.p[i].abs().max(1.0));
    }
}

/// A .vtp written with vtkio and read back, with a mapped velocity array.
#[test]
fn a_vtp_file_is_read_with_a_mapping() {
    use vtkio::model::*;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.vtp");
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points: vec![0.1f64, 0.0, 0.2, 0.3, 0.0, 0.4].into(),
            verts: None,
            lines: None,
            polys: None,
            strips: None,
            data: Attributes {
                point: vec![
                    Attribute::DataArray(DataArray {
                        name: "Vel".into(),
                        elem: ElementType::Vectors,
                        data: vec![1.0f64, 0.0, 2.0, 3.0, 0.0, 4.0].into(),
                    }),
                    Attribute::DataArray(
                        DataArray::scalars("Press", 1).with_data(vec![5.0f64, 6.0]),
                    ),
                ],
                cell: vec![],
            },
        }),
    };
    let legacy = dir.path().join("a.vtk");
    // Legacy binary VTK is big-endian by the format's definition.
    Vtk {
        byte_order: ByteOrder::BigEndian,
        ..vtk.clone()
    }
    .export(&legacy)
    .unwrap();
    vtk.export(&path).unwrap();
    let map = ColumnMap::parse(
        "vx=Vel[0],vy=Vel[2],p=Press",
        ColumnMap::preset(Preset::Vtk),
    )
    .unwrap();
    for file in [&path, &legacy] {
        let snap = read_vtk_dump(file, &map).unwrap();
        assert_eq!(snap.y, vec![0.2, 0.4], "z is vertical in an x-z file");
        assert_eq!(snap.vy, vec![2.0, 4.0]);
        assert_eq!(snap.p, vec![5.0, 6.0]);
    }
    let bad = ColumnMap::parse("p=Pressure", ColumnMap::preset(Preset::Vtk)).unwrap();
    assert!(
        error_of(read_vtk_dump(&path, &bad), &path).contains("no point-data array \"Pressure\"")
    );
}
