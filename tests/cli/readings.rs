//! The two readings of the paper's (q1, q2) = (0.1, 0) at its physical
//! c0 (issue 13): d = 38 mm, res 4, c0 = 1484 m/s, CFL 0.9, the eight
//! SPHERIC times. As printed (`eq13`, q1 the linear c term) the flow is
//! honey and its bore stays near the gate; read as LS-DYNA's quadratic Q1
//! it reaches the experiment's front (0.986 m at t_exp 0.593 s) or passes it.

use std::path::Path;

use crate::support::{Run, SPHERIC_TIMES_SHIFTED, wetbed};

/// The most downstream x of `eta_07.csv` (t = 0.55 s) where the surface
/// stands `above` m over d = 0.038 m.
fn front_at_last_time(post: &Path, above: f64) -> f64 {
    let text = std::fs::read_to_string(post.join("eta_07.csv")).expect("post wrote eta_07.csv");
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let (x, eta) = line.split_once(',')?;
            Some((x.parse::<f64>().ok()?, eta.parse::<f64>().ok()?))
        })
        .filter(|&(_, eta)| eta > 0.038 + above)
        .map(|(x, _)| x)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn run_and_post(dir: &Path, convention: &str) -> std::path::PathBuf {
    let run = dir.join(convention);
    wetbed()
        .args(["run", "--depth", "0.038", "--res", "4", "--eos", "morris"])
        .args(["--q1", "0.1", "--q2", "0", "--q-convention", convention])
        .args(["--c0", "1484", "--cfl", "0.9", "--t-end", "0.55"])
        .args(["--at", SPHERIC_TIMES_SHIFTED, "--quiet", "--out"])
        .arg(&run)
        .run_ok();
    wetbed()
        .args(["post", "--reference", "spheric-d38", "--shift", "0.043"])
        .arg(&run)
        .run_ok();
    run.join("post")
}

#[test]
fn the_two_readings_of_q1_q2_part_the_fronts() {
    let tmp = tempfile::tempdir().unwrap();
    // The bore: 2 cm above d. (At 1 cm the honey flow's slowly lifted bed
    // reads some 20 cm further on: see README, "Reproducing the paper".)
    let printed = front_at_last_time(&run_and_post(tmp.path(), "eq13"), 0.02);
    assert!(printed < 0.65, "eq13 bore at {printed} m");
    let ls_dyna = front_at_last_time(&run_and_post(tmp.path(), "ls-dyna"), 0.01);
    assert!(ls_dyna > 0.95, "ls-dyna front at {ls_dyna} m");
}
