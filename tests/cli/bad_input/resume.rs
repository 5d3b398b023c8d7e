//! `wetbed run --resume` with bad checkpoints and run directories.

use super::*;

/// A finished run of 0.05 s with checkpoints on (deleted at its end).
fn run_with_checkpoint(dir: &Path) -> PathBuf {
    let run = small_run(dir, &["--checkpoint-every", "0.01"]);
    assert!(
        !run.join("checkpoint").exists(),
        "a finished run deletes its checkpoint"
    );
    run
}

/// A real checkpoint: a res-4 run in `dir/killed`, killed as soon as its
/// first checkpoint is there (renamed into place, so whole).
fn checkpoint_bytes(dir: &Path) -> Vec<u8> {
    let run = dir.join("killed");
    let mut child = wetbed()
        .args([
            "run",
            "--quiet",
            "--depth",
            "0.038",
            "--res",
            "4",
            "--eos",
            "morris",
            "--c0",
            "12.1",
            "--t-end",
            "0.55",
            "--checkpoint-every",
            "0.01",
        ])
        .arg("--out")
        .arg(&run)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let path = run.join("checkpoint");
    while !path.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before its first checkpoint"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    std::fs::read(&path).unwrap()
}

#[test]
fn resume_with_a_corrupted_checkpoint_names_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = checkpoint_bytes(dir.path());
    let run = dir.path().join("killed");
    let path = run.join("checkpoint");
    let middle = bytes.len() / 2;
    bytes[middle] ^= 1;
    std::fs::write(&path, &bytes).unwrap();
    let out = wetbed()
        .args(["run", "--quiet", "--resume"])
        .arg(&run)
        .run();
    assert_bad_input(&out, &path, Some("checksum mismatch"));
    std::fs::write(&path, &bytes[..bytes.len() / 3]).unwrap();
    let out = wetbed()
        .args(["run", "--quiet", "--resume"])
        .arg(&run)
        .run();
    assert_bad_input(&out, &path, Some("truncated"));
    std::fs::write(&path, b"").unwrap();
    let out = wetbed()
        .args(["run", "--quiet", "--resume"])
        .arg(&run)
        .run();
    assert_bad_input(&out, &path, Some("not a wetbed checkpoint"));
}

#[test]
fn resume_refuses_flags_that_change_the_case() {
    let dir = tempfile::tempdir().unwrap();
    checkpoint_bytes(dir.path());
    let run = dir.path().join("killed");
    let out = wetbed()
        .args(["run", "--quiet", "--res", "5", "--resume"])
        .arg(&run)
        .run();
    assert_bad_input(&out, &run, Some("drop the flags that change it"));
    let out = wetbed()
        .args(["run", "--quiet", "--out", "x", "--resume"])
        .arg(&run)
        .run();
    assert_eq!(out.status.code(), Some(2), "--out and --resume together");
}

#[test]
fn resume_of_an_empty_directory_is_bad_input_and_of_a_finished_run_does_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = wetbed().args(["run", "--resume"]).arg(dir.path()).run();
    assert_bad_input(&out, dir.path(), Some("nothing to resume"));
    let run = run_with_checkpoint(dir.path());
    let before = std::fs::read(run.join("run.json")).unwrap();
    let out = wetbed().args(["run", "--resume"]).arg(&run).run();
    assert!(out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("the run is finished; nothing to resume")
    );
    assert_eq!(std::fs::read(run.join("run.json")).unwrap(), before);
}
