//! `wetbed post` on wetbed's own runs with a broken Parquet dump or
//! run.json, Stoker times out of order, and a post that fails half way.

use super::*;

/// `wetbed post RUN` judged at t_sim = 0.05 s (Stoker at 0.093 s, shift 0.043 s).
fn post_run(run: &Path) -> Output {
    wetbed()
        .args(["post", "--reference", "stoker:0.093", "--shift", "0.043"])
        .arg(run)
        .run()
}

/// The dump at 0.05 s replaced by `bytes` must be refused naming it, and
/// leave no metrics.
fn assert_dump_rejected(bytes: &[u8], place: Option<&str>) {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let dump = run.join("dumps/00001.parquet");
    std::fs::write(&dump, bytes).unwrap();
    assert_bad_input(&post_run(&run), &dump, place);
    assert!(!run.join("post/metrics.json").exists());
}

/// The real dump at 0.05 s, rewritten through polars with `edit`.
fn edited_dump(edit: impl Fn(polars::prelude::DataFrame) -> polars::prelude::DataFrame) -> Vec<u8> {
    use polars::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let file = std::fs::File::open(run.join("dumps/00001.parquet")).unwrap();
    let mut frame = edit(ParquetReader::new(file).finish().unwrap());
    let mut bytes = Vec::new();
    ParquetWriter::new(&mut bytes).finish(&mut frame).unwrap();
    bytes
}

#[test]
fn tiny_run_is_post_processed() {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let out = post_run(&run);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn parquet_empty_file() {
    assert_dump_rejected(b"", Some("not a readable Parquet dump"));
}

#[test]
fn parquet_truncated_file() {
    let whole = edited_dump(|f| f);
    assert_dump_rejected(
        &whole[..whole.len() / 2],
        Some("not a readable Parquet dump"),
    );
}

#[test]
fn parquet_missing_column() {
    let bytes = edited_dump(|f| f.drop("rho").unwrap());
    assert_dump_rejected(&bytes, Some("rho"));
}

#[test]
fn parquet_non_numeric_column() {
    use polars::prelude::*;
    let bytes = edited_dump(|mut f| {
        let text: Vec<String> = (0..f.height()).map(|i| format!("p{i}")).collect();
        f.replace("x", Column::new("x".into(), text)).unwrap();
        f
    });
    assert_dump_rejected(&bytes, Some("x"));
}

/// Line 1 `{`; the dumps list is pretty-printed by the solver, the second
/// entry's file on its own line: swapping the two times puts dump 1 before
/// dump 0.
#[test]
fn run_json_dumps_out_of_order() {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let path = run.join("run.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    json["dumps"][1]["time"] = serde_json::json!(0.0);
    json["dumps"][0]["time"] = serde_json::json!(0.05);
    let text = serde_json::to_string_pretty(&json).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("dumps/00001.parquet"))
        .unwrap()
        + 1;
    std::fs::write(&path, text).unwrap();
    assert_bad_input(
        &post_run(&run),
        &path,
        Some(&format!("line {line}: dump 1")),
    );
}

#[test]
fn run_json_truncated() {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let path = run.join("run.json");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, &text[..text.len() / 2]).unwrap();
    assert_bad_input(&post_run(&run), &path, Some("line "));
}

#[test]
fn run_json_wrong_type() {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let path = run.join("run.json");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(
        &path,
        text.replacen("\"time\": 0.05", "\"time\": \"late\"", 1),
    )
    .unwrap();
    assert_bad_input(&post_run(&run), &path, Some("line "));
}

#[test]
fn stoker_times_out_of_order() {
    let dir = tempfile::tempdir().unwrap();
    let run = tiny_run(dir.path());
    let out = wetbed()
        .args([
            "post",
            "--reference",
            "stoker:0.093,0.05",
            "--shift",
            "0.043",
        ])
        .arg(&run)
        .run();
    let stderr = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(
            "item 2 '0.05' is not after item 1 (0.093 s): list the times in increasing order"
        ),
        "{stderr}"
    );
}

#[test]
fn parquet_duplicated_particle_id() {
    use polars::prelude::*;
    let bytes = edited_dump(|mut f| {
        let mut ids: Vec<u32> = f
            .column("id")
            .unwrap()
            .u32()
            .unwrap()
            .to_vec()
            .into_iter()
            .flatten()
            .collect();
        ids[1] = ids[0];
        f.replace("id", Column::new("id".into(), ids)).unwrap();
        f
    });
    assert_dump_rejected(
        &bytes,
        Some("fluid row 2: particle id 0 repeats the id of fluid row 1"),
    );
}

/// A post that fails half way (the run ends before the later reference
/// times) writes nothing: its outputs are staged and published only when
/// every time succeeded, so an earlier post's results are left as they were.
#[test]
fn a_post_that_fails_half_way_leaves_post_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("short");
    let out = wetbed()
        .args([
            "run", "--quiet", "--depth", "0.038", "--res", "3", "--c0", "12.1", "--t-end", "0.3",
            "--out",
        ])
        .arg(&run)
        .run();
    assert!(out.status.success(), "{}", stderr(&out));
    let post = run.join("post");
    std::fs::create_dir_all(&post).unwrap();
    let earlier = write(&post, "metrics.json", "{\"earlier\": true}");
    let out = wetbed()
        .args(["post", "--reference", "spheric-d38", "--shift", "0.043"])
        .arg(&run)
        .run();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("no dump within the time tolerance"));
    assert_eq!(files_under(&post), vec![earlier.clone()], "post/ changed");
    assert_eq!(
        std::fs::read_to_string(&earlier).unwrap(),
        "{\"earlier\": true}"
    );
}
