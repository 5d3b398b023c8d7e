//! `wetbed post --format vtk` on VTK dumps with one defect each.

use super::*;

/// The tiny run's two .vtp dumps in a folder of their own with a times file;
/// `edit` may replace the second one's bytes.
fn post_vtk(
    edit: impl Fn(&[u8]) -> Vec<u8>,
    columns: &str,
) -> (Output, PathBuf, tempfile::TempDir) {
    post_vtk_as("1.vtp", edit, columns)
}

/// [`post_vtk`] with the second file named `second` (`1.vtk` for a legacy
/// file: vtkio picks the format by the extension).
fn post_vtk_as(
    second: &str,
    edit: impl Fn(&[u8]) -> Vec<u8>,
    columns: &str,
) -> (Output, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let vtk = dir.path().join("vtk");
    std::fs::create_dir(&vtk).unwrap();
    std::fs::copy(run.join("dumps/00000.vtp"), vtk.join("0.vtp")).unwrap();
    let bytes = std::fs::read(run.join("dumps/00001.vtp")).unwrap();
    std::fs::write(vtk.join(second), edit(&bytes)).unwrap();
    let times = write(
        dir.path(),
        "times.txt",
        &format!("0.vtp 0\n{second} 0.05\n"),
    );
    let out = wetbed()
        .args([
            "post",
            "--format",
            "vtk",
            "--columns",
            columns,
            "--tank",
            "0,2",
        ])
        .args(["--reference", "stoker:0.093", "--shift", "0.043", "--times"])
        .arg(&times)
        .arg(&vtk)
        .run();
    (out, vtk.join(second), dir)
}

const VTK_COLUMNS: &str = "x=points[0],y=points[1],kind=kind,fluid=0";

#[test]
fn vtk_valid_is_read() {
    let (out, _, _dir) = post_vtk(<[u8]>::to_vec, VTK_COLUMNS);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn vtk_empty_file() {
    let (out, file, _dir) = post_vtk(|_| Vec::new(), VTK_COLUMNS);
    assert_bad_input(&out, &file, Some("not a readable VTK file"));
}

#[test]
fn vtk_truncated_file() {
    let (out, file, _dir) = post_vtk(|b| b[..b.len() / 2].to_vec(), VTK_COLUMNS);
    assert_bad_input(&out, &file, Some("not a readable VTK file"));
}

/// The second file's `p` array renamed `q`, the mapping asking for `p`.
#[test]
fn vtk_missing_array() {
    let rename = |b: &[u8]| {
        String::from_utf8_lossy(b)
            .replace("Name=\"p\"", "Name=\"q\"")
            .into_bytes()
    };
    let (out, file, _dir) = post_vtk(rename, &format!("{VTK_COLUMNS},p=p"));
    assert_bad_input(&out, &file, Some("no point-data array \"p\""));
}

/// A legacy ASCII file whose second point has `abc` for its y.
#[test]
fn vtk_non_numeric_value() {
    let legacy = "# vtk DataFile Version 3.0\nwetbed\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n0.4 0.01 0\n0.41 abc 0\n";
    let (out, file, _dir) = post_vtk_as("1.vtk", |_| legacy.as_bytes().to_vec(), VTK_COLUMNS);
    assert_bad_input(&out, &file, Some("not a readable VTK file"));
}

/// A legacy ASCII file whose second point's id is 1.5.
#[test]
fn vtk_fractional_particle_id() {
    let legacy = "# vtk DataFile Version 3.0\nwetbed\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n\
                  0.4 0.01 0\n0.41 0.01 0\nPOINT_DATA 2\nSCALARS id double 1\nLOOKUP_TABLE default\n0 1.5\n";
    let (out, file, _dir) = post_vtk_as(
        "1.vtk",
        |_| legacy.as_bytes().to_vec(),
        "x=points[0],y=points[1],id=id",
    );
    assert_bad_input(&out, &file, Some("fluid point 2: expected a particle id"));
}
