//! The report's page with hostile case ids and parameter values (`<i>`,
//! `<script>`, quotes, `&`, `../`): everything the page shows is escaped,
//! and every link on it leads to its own anchor or file. A case id that
//! cannot be a folder name (`../`) is refused before anything runs.

use std::collections::BTreeSet;
use std::path::Path;

use crate::support::{Run, assert_exit_2, dualsphysics_csv_fixture, tiny_matrix, wetbed, write};

/// Two case ids that differ only in characters a file name cannot hold,
/// both with quotes and an entity, and a label parameter with a script
/// and a path.
const IDS: [&str; 2] = ["<i>\"q'&amp;", ">i<\"q'&amp;"];
const LABEL: &str = "<script>alert(\"x\")</script> ../../etc";

/// The values of attribute `name` (`href`, `src`, `id`) on the page.
fn attributes(html: &str, name: &str) -> Vec<String> {
    let marker = format!(" {name}=\"");
    html.match_indices(&marker)
        .map(|(at, _)| {
            let rest = &html[at + marker.len()..];
            rest[..rest.find('"').expect("a closed attribute")].to_owned()
        })
        .collect()
}

/// Every link of `report/index.html` resolves: `#x` to an element with
/// id `x`, others to a file beside the page (none leaves the study).
fn assert_links_resolve(report: &Path, html: &str) {
    let ids: BTreeSet<String> = attributes(html, "id").into_iter().collect();
    let links = [attributes(html, "href"), attributes(html, "src")].concat();
    for link in links {
        if let Some(anchor) = link.strip_prefix('#') {
            assert!(ids.contains(anchor), "no element for {link:?}");
        } else {
            assert!(!link.contains("://"), "{link}: not relative");
            let file = report.join(&link);
            assert!(file.is_file(), "{link}: no such file");
        }
    }
}

#[test]
fn hostile_ids_and_values_are_escaped_and_their_links_resolve() {
    let dir = tempfile::tempdir().unwrap();
    let row = |id: &str| {
        format!(
            "\"{}\",{},dualsphysics-csv,\"0,2\",\"{}\"\n",
            id.replace('"', "\"\""),
            dualsphysics_csv_fixture().display(),
            LABEL.replace('"', "\"\"")
        )
    };
    let runs = write(
        dir.path(),
        "runs.csv",
        &format!(
            "id,folder,format,tank,label\n{}{}",
            row(IDS[0]),
            row(IDS[1])
        ),
    );
    let study = dir.path().join("study");
    wetbed()
        .args(["study", "--reference", "stoker:0.143,0.243", "--import"])
        .arg(&runs)
        .arg("--out")
        .arg(&study)
        .run_ok();
    wetbed().arg("report").arg(&study).run_ok();
    let report = study.join("report");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    for raw in [IDS[0], IDS[1], "<script", "<i>"] {
        if let Some(at) = html.find(raw) {
            let around = &html[at.saturating_sub(80)..(at + 40).min(html.len())];
            panic!("{raw:?} is on the page unescaped: ...{around}...");
        }
    }
    assert!(
        html.contains("&lt;i&gt;&quot;q&#39;&amp;amp;"),
        "the id, escaped"
    );
    assert!(
        html.contains("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; ../../etc"),
        "the label, escaped"
    );
    assert_links_resolve(&report, &html);
    // Each case keeps its own anchor and figures.
    let anchors: BTreeSet<String> = attributes(&html, "id")
        .into_iter()
        .filter(|id| id.starts_with("case-"))
        .collect();
    assert_eq!(anchors.len(), 2, "{anchors:?}");
    let case_figures: BTreeSet<String> = attributes(&html, "src")
        .into_iter()
        .filter(|src| src.starts_with("figures/case_"))
        .collect();
    assert_eq!(case_figures.len(), 2, "{case_figures:?}");
}

/// An axis prefix that makes the ids climb out of `cases/`: exit 2 before
/// anything is written.
#[test]
fn a_case_id_with_a_path_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let text = tiny_matrix().replace("prefix = \"q\"", "prefix = \"../q\"");
    let matrix = write(dir.path(), "matrix.toml", &text);
    let out = dir.path().join("study");
    let run = wetbed()
        .args(["study", "--matrix"])
        .arg(&matrix)
        .arg("--out")
        .arg(&out)
        .run();
    assert_exit_2(&run, "cannot be a folder name", true);
    assert!(!out.exists(), "something was written");
}
