//! Run sources by name, as the command line and an imported sweep's table
//! give them: the format's name, a column mapping, a times file, the tank.

use std::path::PathBuf;

use super::{ColumnMap, DumpFormat, Preset, SourceOptions};

/// The dump formats `--format` (and an imported sweep's `format` column)
/// take.
pub const FORMATS: [&str; 5] = [
    "wetbed",
    "csv",
    "dualsphysics-csv",
    "dualsphysics-bi4",
    "vtk",
];

impl SourceOptions {
    /// How to open a run: its format (one of [`FORMATS`]), the column
    /// mapping of csv and vtk dumps, a times file and the tank walls.
    pub fn named(
        format: &str,
        columns: Option<&str>,
        times: Option<PathBuf>,
        tank: Option<(f64, f64)>,
    ) -> Result<SourceOptions, String> {
        let map = |preset| match columns {
            Some(spec) => {
                ColumnMap::parse(spec, ColumnMap::preset(preset)).map_err(|e| e.to_string())
            }
            None => Ok(ColumnMap::preset(preset)),
        };
        let format = match format {
            "wetbed" => DumpFormat::Wetbed,
            "csv" => DumpFormat::Csv(map(Preset::Plain)?),
            "dualsphysics-csv" => DumpFormat::DualSphysicsCsv,
            "dualsphysics-bi4" => DumpFormat::DualSphysicsBi4,
            "vtk" => DumpFormat::Vtk(map(Preset::Vtk)?),
            other => {
                return Err(format!(
                    "unknown format {other:?}: expected one of {}",
                    FORMATS.join(", ")
                ));
            }
        };
        Ok(SourceOptions {
            format,
            times,
            tank,
        })
    }
}

/// `n` comma-separated finite numbers (`0,2`, `0.1, 0.3`).
pub fn parse_number_list(s: &str, n: usize) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("{t:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(format!("expected {n} comma-separated numbers, found {s:?}"));
    }
    Ok(v)
}

/// `X0,X1` of `--tank`: the walls at x = X0 and x = X1, m.
pub fn parse_tank(s: &str) -> Result<(f64, f64), String> {
    let v = parse_number_list(s, 2)?;
    Ok((v[0], v[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tank_is_two_finite_numbers() {
        assert_eq!(parse_tank("0, 2"), Ok((0.0, 2.0)));
        assert!(parse_tank("0").is_err());
        assert!(parse_tank("0,nan").is_err());
        assert!(
            parse_tank("0,x")
                .unwrap_err()
                .contains("\"x\" is not a number")
        );
    }

    #[test]
    fn an_unknown_format_lists_the_known_ones() {
        let err = SourceOptions::named("xml", None, None, None).unwrap_err();
        assert!(err.contains("expected one of wetbed, csv"), "{err}");
    }
}
