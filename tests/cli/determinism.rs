//! Determinism: the same case run and post-processed
//! twice on 2 threads and once on 1 thread (RAYON_NUM_THREADS) gives the
//! same bytes in every dump and every post-processing output, the same
//! metrics (mean error and per-time errors, bit for bit) and the same
//! run.json except its wall time. ARCHITECTURE.md ("Determinism") says what
//! guarantees it.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{D38_RES4, Run, SPHERIC_TIMES_SHIFTED, files_under, wetbed};

/// Runs and post-processes the d = 38 mm res-4 case (1,314 particles,
/// reduced c0, dumps at the eight SPHERIC times minus the 0.043 s shift:
/// about 2 s per run, 1 s per post) in `dir` on `threads` threads.
fn run_and_post(threads: usize, dir: &Path) {
    let on_threads = |cmd: &mut Command| {
        cmd.env("RAYON_NUM_THREADS", threads.to_string()).run_ok();
    };
    on_threads(
        wetbed()
            .args(["run", "--quiet"])
            .args(D38_RES4)
            .args(["--t-end", "0.55", "--dump-every", "0"])
            .args(["--at", SPHERIC_TIMES_SHIFTED, "--out"])
            .arg(dir),
    );
    on_threads(
        wetbed()
            .args(["post", "--reference", "spheric-d38"])
            .arg(dir),
    );
}

/// Every file under `dir` (relative paths, sorted) with its bytes.
fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    files_under(dir)
        .into_iter()
        .map(|path| {
            let bytes = std::fs::read(&path).unwrap();
            (path.strip_prefix(dir).unwrap().to_path_buf(), bytes)
        })
        .collect()
}

/// run.json without the wall time (the one value that may differ).
fn run_json_without_wall_time(dir: &Path) -> serde_json::Value {
    let mut run: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("run.json")).unwrap()).unwrap();
    run.as_object_mut().unwrap().remove("wall_time_s");
    run
}

/// The metrics as bits: the mean error, then each time's error.
fn error_bits(dir: &Path) -> Vec<u64> {
    let metrics: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("post/metrics.json")).unwrap()).unwrap();
    let mut bits = vec![metrics["mean_error"].as_f64().unwrap().to_bits()];
    for time in metrics["per_time"].as_array().unwrap() {
        bits.push(time["error"].as_f64().unwrap().to_bits());
    }
    bits
}

#[test]
fn runs_and_posts_on_1_and_2_threads_and_twice_are_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs: Vec<(usize, PathBuf)> = [(2, "two"), (2, "two-again"), (1, "one")]
        .into_iter()
        .map(|(threads, name)| (threads, tmp.path().join(name)))
        .collect();
    for (threads, dir) in &dirs {
        run_and_post(*threads, dir);
    }
    let reference = &dirs[0].1;
    let expected: Vec<(PathBuf, Vec<u8>)> = files(reference)
        .into_iter()
        .filter(|(p, _)| p != Path::new("run.json"))
        .collect();
    for must in [
        "dumps/00008.parquet",
        "post/metrics.json",
        "post/grid_07.parquet",
    ] {
        assert!(
            expected.iter().any(|(p, _)| p == Path::new(must)),
            "no {must}"
        );
    }
    for (threads, dir) in &dirs[1..] {
        let got: Vec<(PathBuf, Vec<u8>)> = files(dir)
            .into_iter()
            .filter(|(p, _)| p != Path::new("run.json"))
            .collect();
        let names = |v: &[(PathBuf, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
        assert_eq!(names(&got), names(&expected));
        for ((name, a), (_, b)) in got.iter().zip(&expected) {
            assert!(a == b, "{} differs on {threads} thread(s)", name.display());
        }
        assert_eq!(
            run_json_without_wall_time(dir),
            run_json_without_wall_time(reference)
        );
        assert_eq!(error_bits(dir), error_bits(reference));
    }
}
