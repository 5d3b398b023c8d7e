//! Disk room: `wetbed study` estimates what its
//! unfinished cases will write and refuses to start, with the estimate and
//! exit code 2, when the output disk has less room than that plus 10 %;
//! `--dry-run` prints the estimate. The free space is faked with
//! `WETBED_FAKE_FREE_BYTES` (src/study/disk.rs, README "Reliability").
//!
//! The estimate of the tiny matrix (`support::tiny_matrix`), by hand: each case dumps at t = 0, at
//! the two reference times minus the shift (0.113, 0.176 s) and at t_end
//! 0.18 s, 4 dumps of 739 particles (the tank and channel water of
//! d = 38 mm at res 3) at 69 B per row, plus 64 KiB of small files:
//! 4 x 739 x 69 + 65,536 = 269,500 B; post-processing 2 times x 2.5 MB =
//! 5,000,000 B. One case needs 5,269,500 B, with the margin
//! ceil(1.1 x 5,269,500) = 5,796,451 B (1.1 is not exact in binary: the
//! product is 5,796,450.000000001); four cases 21,078,000 B (21.1 MB),
//! 23.2 MB with the margin.

use std::path::Path;
use std::process::Output;

use crate::support::{Run, stderr, tiny_matrix, wetbed};

/// One case of the four.
const ONE_CASE: &str = "eos=morris,q=q0.1-0";

fn study(dir: &Path, free: Option<u64>, extra: &[&str]) -> Output {
    let mut cmd = wetbed();
    cmd.current_dir(dir)
        .args([
            "study",
            "--jobs",
            "1",
            "--matrix",
            "matrix.toml",
            "--out",
            "s",
        ])
        .args(extra)
        .env_remove("WETBED_FAKE_FREE_BYTES");
    if let Some(bytes) = free {
        cmd.env("WETBED_FAKE_FREE_BYTES", bytes.to_string());
    }
    cmd.run()
}

fn setup() -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("matrix.toml"), tiny_matrix()).unwrap();
    tmp
}

#[test]
fn dry_run_prints_the_estimate_and_the_room() {
    let tmp = setup();
    let out = study(tmp.path(), Some(50_000_000), &["--dry-run"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 4);
    let text = stderr(&out);
    assert!(
        text.contains(
            "disk: about 21.1 MB for 4 case(s) not yet complete: runs 1.08 MB, post-processing 20.0 MB; \
             s has 50.0 MB free, 23.2 MB needed with the 10 % margin"
        ),
        "{text}"
    );
}

#[test]
fn too_little_room_is_refused_with_the_estimate_and_nothing_is_written() {
    let tmp = setup();
    let out = study(tmp.path(), Some(1000), &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let text = stderr(&out);
    assert_eq!(text.trim_end().lines().count(), 1, "{text}");
    for part in [
        "s: not enough free disk space",
        "needs about 21.1 MB (4 case(s) not yet complete: runs 1.08 MB, post-processing 20.0 MB)",
        "plus a 10 % margin, 23.2 MB in all",
        "the disk has 1.00 kB free",
    ] {
        assert!(text.contains(part), "{part:?} missing from {text}");
    }
    assert!(
        !tmp.path().join("s").exists(),
        "the refused study wrote its directory"
    );
}

#[test]
fn the_margin_is_exact_and_complete_cases_need_nothing() {
    let tmp = setup();
    let filter = ["--filter", ONE_CASE];
    let out = study(tmp.path(), Some(5_796_450), &filter);
    assert_eq!(
        out.status.code(),
        Some(2),
        "one byte short: {}",
        stderr(&out)
    );
    let out = study(tmp.path(), Some(5_796_451), &filter);
    assert!(out.status.success(), "just enough: {}", stderr(&out));
    // Done: rerunning it needs no room at all.
    let out = study(tmp.path(), Some(0), &filter);
    assert!(out.status.success(), "nothing to write: {}", stderr(&out));
}

#[test]
fn a_malformed_fake_is_bad_input() {
    let tmp = setup();
    let mut cmd = wetbed();
    let out = cmd
        .current_dir(tmp.path())
        .args(["study", "--matrix", "matrix.toml", "--out", "s"])
        .env("WETBED_FAKE_FREE_BYTES", "lots")
        .run();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out)
            .contains("WETBED_FAKE_FREE_BYTES = \"lots\": expected a whole number of bytes")
    );
}
