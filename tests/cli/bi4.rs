//! `wetbed post --format dualsphysics-bi4` from the command line, on the
//! shared DualSPHysics 5.0 fixture beside the repository
//! (`../shared/fixtures/dualsphysics-5.0-d38-dp0.0063/bi4/`). The reader's
//! own tests (every bad input, both routes equal) are in
//! `postproc/tests/bi4.rs`.

use std::path::Path;
use std::process::Output;

use crate::support::{Run, assert_bad_input, bi4_fixture, metrics, wetbed};

/// Posts `dir` against Stoker profiles 0.043 s after the fixture's frames
/// (at 0.100022, 0.200026 and 0.300044 s), shift 0.043 s.
fn post(dir: &Path, out: &Path) -> Output {
    wetbed()
        .args([
            "post",
            "--format",
            "dualsphysics-bi4",
            "--tank",
            "0,2",
            "--reference",
            "stoker:0.143022,0.243026,0.343044",
            "--shift",
            "0.043",
            "--out",
        ])
        .arg(out)
        .arg(dir)
        .run()
}

/// The frames' own times and the head's Dp reach metrics.json.
#[test]
fn post_reads_a_dualsphysics_output_folder() {
    let out = tempfile::tempdir().unwrap();
    let output = post(&bi4_fixture(), out.path());
    crate::support::assert_success(&output);
    let metrics = metrics(out.path());
    assert_eq!(metrics["d0"], 0.0063);
    let t_sim: Vec<f64> = metrics["per_time"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["t_sim"].as_f64().unwrap())
        .collect();
    assert_eq!(t_sim.len(), 3);
    for (t, frame) in t_sim.iter().zip([0.100022, 0.200026, 0.300044]) {
        assert!((t - frame).abs() < 1e-6, "t_sim {t}");
    }
}

/// A truncated frame: exit 2, one line naming the file, no output.
#[test]
fn a_truncated_frame_exits_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["Part_Head.ibi4", "Part_0002.bi4"] {
        std::fs::copy(bi4_fixture().join(name), dir.path().join(name)).unwrap();
    }
    let frame = dir.path().join("Part_0002.bi4");
    let bytes = std::fs::read(&frame).unwrap();
    std::fs::write(&frame, &bytes[..bytes.len() / 2]).unwrap();
    let out = dir.path().join("post");
    let output = post(dir.path(), &out);
    assert_bad_input(&output, &frame, Some("truncated file"));
    assert!(!out.exists(), "output written for a bad input");
}

const HEAD: &str = "Part_Head.ibi4";
const FRAME: &str = "Part_0002.bi4";

/// The offset of the data of value `name` of type code `ty` in a
/// JBinaryData file (a name is its u32 length and its bytes, then the type
/// code, then the data).
fn value_at(bytes: &[u8], name: &str, ty: i32) -> usize {
    let pattern = [
        &(name.len() as u32).to_le_bytes()[..],
        name.as_bytes(),
        &ty.to_le_bytes(),
    ]
    .concat();
    let at = bytes
        .windows(pattern.len())
        .position(|w| w == pattern)
        .unwrap_or_else(|| panic!("value {name} not in the file"));
    at + pattern.len()
}

/// `bytes` with `value` written at the data of value `name` (type `ty`).
fn with_value(bytes: &[u8], name: &str, ty: i32, value: &[u8]) -> Vec<u8> {
    let at = value_at(bytes, name, ty);
    let mut edited = bytes.to_vec();
    edited[at..at + value.len()].copy_from_slice(value);
    edited
}

/// The head and one frame of the fixture with one defect each (empty,
/// truncated, wrong magic or file code, bytes left over, NaN values, an
/// unknown format version): `wetbed post` exits 2 with one line that
/// names the file and says what is wrong, and writes nothing. The
/// reader's own tests go through every place; these check the command's
/// promise.
#[test]
fn a_bad_head_or_frame_exits_2_naming_the_file() {
    let head = std::fs::read(bi4_fixture().join(HEAD)).unwrap();
    let frame = std::fs::read(bi4_fixture().join(FRAME)).unwrap();
    let mut wrong_magic = frame.clone();
    wrong_magic[0] = b'X';
    let mut left_over = frame.clone();
    left_over.extend_from_slice(b"abc");
    let nan = f64::NAN.to_le_bytes();
    let cases: Vec<(&str, &str, Vec<u8>, &str)> = vec![
        ("empty head", HEAD, Vec::new(), "empty file"),
        ("empty frame", FRAME, Vec::new(), "empty file"),
        ("cut head", HEAD, head[..500].to_vec(), "truncated file"),
        (
            "magic",
            FRAME,
            wrong_magic,
            "expected the JBinaryData magic",
        ),
        (
            "head as frame",
            FRAME,
            head.clone(),
            "expected \"JPartDataBi4\"",
        ),
        (
            "left over",
            FRAME,
            left_over,
            "3 bytes after the end of item JPartDataBi4",
        ),
        (
            "NaN time",
            FRAME,
            with_value(&frame, "TimeStep", 12, &nan),
            "value TimeStep is NaN",
        ),
        (
            "NaN B",
            HEAD,
            with_value(&head, "B", 12, &nan),
            "value B is NaN",
        ),
        (
            "version",
            HEAD,
            with_value(&head, "FmtVersion", 8, &180_325u32.to_le_bytes()),
            "FmtVersion 180325: expected 180324",
        ),
    ];
    for (what, name, bytes, says) in cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(HEAD), &head).unwrap();
        std::fs::write(dir.path().join(FRAME), &frame).unwrap();
        let file = dir.path().join(name);
        std::fs::write(&file, bytes).unwrap();
        let out = dir.path().join("post");
        let output = post(dir.path(), &out);
        eprintln!("{what}: {}", crate::support::stderr(&output).trim_end());
        assert_bad_input(&output, &file, Some(says));
        assert!(!out.exists(), "{what}: output written for a bad input");
    }
}

/// A folder without its head: exit 2, one line naming the folder.
#[test]
fn a_folder_without_its_head_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(bi4_fixture().join(FRAME), dir.path().join(FRAME)).unwrap();
    let output = post(dir.path(), &dir.path().join("post"));
    assert_bad_input(&output, dir.path(), Some("no Part_Head.ibi4"));
}
