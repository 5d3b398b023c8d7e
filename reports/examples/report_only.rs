//! Redraws the report of an existing study directory with this crate alone
//! (handy while the binary does not build): `cargo run --release -p
//! wetbed-reports --example report_only -- STUDY_DIR`.

fn main() {
    let Some(dir) = std::env::args_os().nth(1) else {
        eprintln!("usage: report_only STUDY_DIR");
        std::process::exit(2);
    };
    match wetbed_reports::write_report(std::path::Path::new(&dir)) {
        Ok(summary) => println!("{} ({} figures)", summary.index.display(), summary.figures),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
