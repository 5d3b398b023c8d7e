//! Writes the synthetic study of the tests into a directory and its report,
//! to look at the figures or try `.ci/check-report.sh` without running
//! simulations: `cargo run --release -p wetbed-reports --example
//! synthetic_study -- /tmp/synthetic`.

#[path = "../tests/common/mod.rs"]
#[allow(dead_code)]
mod common;

fn main() {
    let Some(dir) = std::env::args_os().nth(1) else {
        eprintln!("usage: synthetic_study STUDY_DIR");
        std::process::exit(2);
    };
    let dir = std::path::PathBuf::from(dir);
    common::write_synthetic_study(&dir);
    match wetbed_reports::write_report(&dir) {
        Ok(summary) => println!("{}", summary.index.display()),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
