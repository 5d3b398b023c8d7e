//! One output time of a run: the fluid particles as structure-of-arrays.

use crate::PostError;
use std::collections::HashMap;

/// The fluid particles of one dump, structure-of-arrays, SI units.
///
/// Only fluid particles are kept (wall and gate particles are walls, not
/// fluid). Fields a foreign dump lacks are NaN.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot {
    /// Simulation time, s.
    pub time: f64,
    /// Particle id, stable over the run (row number when the dump has none).
    pub id: Vec<u32>,
    /// Horizontal position, m.
    pub x: Vec<f64>,
    /// Vertical position, m.
    pub y: Vec<f64>,
    /// Horizontal velocity, m/s.
    pub vx: Vec<f64>,
    /// Vertical velocity, m/s.
    pub vy: Vec<f64>,
    /// Pressure, Pa.
    pub p: Vec<f64>,
    /// Density, kg/m^3.
    pub rho: Vec<f64>,
}

impl Snapshot {
    /// A snapshot of particles at rest at the given positions (ids = row,
    /// p = 0, rho = 1000): the building block of synthetic tests and the bench.
    pub fn at_rest(time: f64, x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len();
        assert_eq!(n, y.len(), "x and y must have the same length");
        Snapshot {
            time,
            id: (0..n as u32).collect(),
            x,
            y,
            vx: vec![0.0; n],
            vy: vec![0.0; n],
            p: vec![0.0; n],
            rho: vec![1000.0; n],
        }
    }

    /// Number of fluid particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no fluid particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Checks that every column has one value per particle and that every
    /// position is finite; `source` names the file in the error.
    pub fn validate(&self, source: &std::path::Path) -> Result<(), PostError> {
        let n = self.len();
        let columns = [
            ("id", self.id.len()),
            ("y", self.y.len()),
            ("vx", self.vx.len()),
            ("vy", self.vy.len()),
            ("p", self.p.len()),
            ("rho", self.rho.len()),
        ];
        if let Some((name, len)) = columns.iter().find(|(_, len)| *len != n) {
            return Err(PostError::input(
                source,
                format!("column {name} has {len} values, x has {n}"),
            ));
        }
        if n == 0 {
            return Err(PostError::input(source, "no fluid particles"));
        }
        if let Some(i) = (0..n).find(|&i| !self.x[i].is_finite() || !self.y[i].is_finite()) {
            return Err(PostError::input(
                source,
                format!(
                    "particle {} (row {}) has a non-finite position ({}, {})",
                    self.id[i],
                    i + 1,
                    self.x[i],
                    self.y[i]
                ),
            ));
        }
        Ok(())
    }

    /// The state at time `t` between two dumps, every field linear in time,
    /// particles matched by id (those missing from either dump are left out).
    ///
    /// Used when no dump lies at `t_exp - shift`: the two nearest dumps are
    /// blended, `t` must lie between their times.
    pub fn lerp_by_id(a: &Snapshot, b: &Snapshot, t: f64) -> Result<Snapshot, PostError> {
        let span = b.time - a.time;
        if span <= 0.0 || t < a.time || t > b.time {
            return Err(PostError::Invalid(format!(
                "cannot interpolate to t = {t} s between dumps at {} s and {} s",
                a.time, b.time
            )));
        }
        let w = (t - a.time) / span;
        let row_in_b: HashMap<u32, usize> =
            b.id.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        let mut out = Snapshot {
            time: t,
            ..Snapshot::default()
        };
        let blend = |u: f64, v: f64| u + w * (v - u);
        for (i, id) in a.id.iter().enumerate() {
            let Some(&k) = row_in_b.get(id) else { continue };
            out.id.push(*id);
            out.x.push(blend(a.x[i], b.x[k]));
            out.y.push(blend(a.y[i], b.y[k]));
            out.vx.push(blend(a.vx[i], b.vx[k]));
            out.vy.push(blend(a.vy[i], b.vy[k]));
            out.p.push(blend(a.p[i], b.p[k]));
            out.rho.push(blend(a.rho[i], b.rho[k]));
        }
        Ok(out)
    }

    /// Median distance to the nearest neighbour: an estimate of the
    /// particle spacing d0 for foreign dumps that do not state it, m.
    pub fn estimate_spacing(&self) -> f64 {
        let grid = crate::neighbours::CellGrid::new(&self.x, &self.y, self.bbox_cell());
        let mut nearest: Vec<f64> = (0..self.len())
            .map(|i| {
                let mut best = f64::INFINITY;
                grid.for_each_near(self.x[i], self.y[i], |j| {
                    if j != i {
                        let d = (self.x[j] - self.x[i]).hypot(self.y[j] - self.y[i]);
                        if d > 0.0 && d < best {
                            best = d;
                        }
                    }
                });
                best
            })
            .filter(|d| d.is_finite())
            .collect();
        if nearest.is_empty() {
            return f64::NAN;
        }
        let mid = nearest.len() / 2;
        *nearest.select_nth_unstable_by(mid, f64::total_cmp).1
    }

    /// A cell size for the spacing estimate: about four particles per cell
    /// on average over the bounding box.
    fn bbox_cell(&self) -> f64 {
        let (x0, x1) = min_max(&self.x);
        let (y0, y1) = min_max(&self.y);
        let area = ((x1 - x0) * (y1 - y0)).max(f64::MIN_POSITIVE);
        (4.0 * area / self.len().max(1) as f64).sqrt().max(1e-9)
    }
}

/// Smallest and largest value of a slice (NaN-free input).
pub(crate) fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 x 10 lattice at 0.01 m, sheared so rows are 0.012 m apart:
    /// every nearest neighbour is the horizontal one, 0.01 m away.
    #[test]
    fn the_spacing_estimate_is_the_median_nearest_neighbour() {
        let (x, y): (Vec<f64>, Vec<f64>) = (0..100)
            .map(|k| {
                (
                    (k % 10) as f64 * 0.01 + (k / 10) as f64 * 0.003,
                    (k / 10) as f64 * 0.012,
                )
            })
            .unzip();
        assert!((Snapshot::at_rest(0.0, x, y).estimate_spacing() - 0.01).abs() < 1e-12);
    }
}
