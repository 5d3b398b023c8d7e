//! Rewrites a wetbed dump in the DualSPHysics PartVTK `-savecsv` layout:
//! the provenance of `tests/fixtures/dualsphysics/partfluid_0005.csv`.
//!
//! `cargo run --release -p wetbed-postproc --example dump_to_dualsphysics_csv [DUMP] [TIME] [OUT]`
//!
//! Layout (as the issue describes PartVTK's CSV): a `TimeStep [s];Np;...`
//! line with its values on the next line, a blank line, the header, and
//! `;`-terminated rows of `%15.7E` numbers with leading blanks; the run is
//! 2D in the x-z plane (Pos.y = 0) and the fluid has Type 3. Two bed
//! particles (Type 0) are added so the reader's filter has work to do.

use std::fmt::Write as _;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let dump = args
        .next()
        .map(PathBuf::from)
        .unwrap_or(fixtures.join("wetbed-d38-res4/dumps/00005.parquet"));
    let time: f64 = args.next().map(|t| t.parse()).transpose()?.unwrap_or(0.176);
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or(fixtures.join("dualsphysics/partfluid_0005.csv"));
    let snap = wetbed_postproc::read::read_wetbed_dump(&dump)?;
    let e = sci;
    let mut text = String::new();
    writeln!(text, "TimeStep [s];Np;Nbound;Nfluid;")?;
    writeln!(text, "{};{};2;{};", e(time), snap.len() + 2, snap.len())?;
    writeln!(text)?;
    writeln!(
        text,
        "Pos.x [m];Pos.y [m];Pos.z [m];Idp;Vel.x [m/s];Vel.y [m/s];Vel.z [m/s];Rhop [kg/m^3];Press [Pa];Type;"
    )?;
    for (k, x) in [0.5, 1.5].iter().enumerate() {
        let id = 1_000_000 + k;
        writeln!(
            text,
            "{};{};{};{id};{};{};{};{};{};0;",
            e(*x),
            e(0.0),
            e(-0.002),
            e(0.0),
            e(0.0),
            e(0.0),
            e(1000.0),
            e(0.0)
        )?;
    }
    for i in 0..snap.len() {
        writeln!(
            text,
            "{};{};{};{};{};{};{};{};{};3;",
            e(snap.x[i]),
            e(0.0),
            e(snap.y[i]),
            snap.id[i],
            e(snap.vx[i]),
            e(0.0),
            e(snap.vy[i]),
            e(snap.rho[i]),
            e(snap.p[i])
        )?;
    }
    std::fs::write(&out, text)?;
    println!("{} particles -> {}", snap.len(), out.display());
    Ok(())
}

/// `%15.7E` as C prints it: two-digit signed exponent, leading blanks.
fn sci(v: f64) -> String {
    let (mut mantissa, mut exp) = (v, 0i32);
    if v != 0.0 {
        exp = v.abs().log10().floor() as i32;
        mantissa = v / 10f64.powi(exp);
        if format!("{:.7}", mantissa.abs()).starts_with("10") {
            exp += 1;
            mantissa = v / 10f64.powi(exp);
        }
    }
    format!(
        "{:>15}",
        format!(
            "{mantissa:.7}E{}{:02}",
            if exp < 0 { '-' } else { '+' },
            exp.abs()
        )
    )
}
