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
