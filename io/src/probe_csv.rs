//! The pressure probe's series (`probe.csv` in a run folder): a header
//! `time_s,pressure_pa`, then one `time,pressure` row per sample, with full
//! precision, `NaN` where no fluid reached the probe.

use std::io::Write as _;
use std::path::Path;

use crate::read_error::{ReadError, read_text};

/// The header line.
pub const HEADER: &str = "time_s,pressure_pa";

/// The largest probe file read, bytes (some 2.5 million samples).
pub const MAX_BYTES: u64 = 128 << 20;

/// A probe's samples: times (s) and pressures (Pa, NaN where no fluid
/// reached the probe), in the order recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProbeSeries {
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Pressures, Pa.
    pub pressures: Vec<f64>,
}

impl ProbeSeries {
    /// The file's text.
    pub fn to_csv(&self) -> String {
        let mut text = format!("{HEADER}\n");
        for (t, p) in self.times.iter().zip(&self.pressures) {
            text.push_str(&format!("{t},{p}\n"));
        }
        text
    }

    /// Writes the series to `path` atomically.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        crate::write_atomically(path, |out| out.write_all(self.to_csv().as_bytes()))
            .map_err(|e| e.into_error(|io| io))
    }

    /// Reads a probe file; a row that is not two numbers is an error naming
    /// its line. Blank lines are passed over.
    pub fn read(path: &Path) -> Result<ProbeSeries, ReadError> {
        let text = read_text(path, MAX_BYTES, "probe file")?;
        Self::parse(&text).map_err(|message| ReadError::invalid(path, message))
    }

    /// Parses a probe file's text.
    pub fn parse(text: &str) -> Result<ProbeSeries, String> {
        let mut series = ProbeSeries::default();
        for (k, line) in text.lines().enumerate().skip(1) {
            if line.trim().is_empty() {
                continue;
            }
            let sample = line
                .split_once(',')
                .and_then(|(t, p)| Some((t.trim().parse().ok()?, p.trim().parse().ok()?)));
            let Some((t, p)) = sample else {
                return Err(format!(
                    "line {}: expected `{HEADER}` (two numbers), got {line:?}",
                    k + 1
                ));
            };
            series.times.push(t);
            series.pressures.push(p);
        }
        Ok(series)
    }

    /// The samples up to time `until` (s).
    pub fn until(mut self, until: f64) -> ProbeSeries {
        let keep = self.times.iter().take_while(|t| **t <= until).count();
        self.times.truncate(keep);
        self.pressures.truncate(keep);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_series_reads_back_as_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probe.csv");
        let series = ProbeSeries {
            times: vec![0.0, 1e-4, 2.000_000_1e-4],
            pressures: vec![1.5, f64::NAN, 0.1 + 0.2],
        };
        series.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            "time_s,pressure_pa\n0,1.5\n0.0001,NaN\n0.00020000001,0.30000000000000004\n"
        );
        let back = ProbeSeries::read(&path).unwrap();
        assert_eq!(back.times, series.times);
        assert!(back.pressures[1].is_nan());
        assert_eq!(back.until(1e-4).times, vec![0.0, 1e-4]);
    }

    #[test]
    fn a_bad_row_names_its_line() {
        let err = ProbeSeries::parse("time_s,pressure_pa\n0,1\n0.1;2\n").unwrap_err();
        assert!(err.starts_with("line 3: expected"), "{err}");
    }
}
