//! Particle pressures the paper's way, per case: post-processing records,
//! per reference time, the fluid particles near the walls and ARC's surface
//! particles with their pressure range and rms about hydrostatic
//! (`wetbed_postproc::pressure`). The paper's "oscillations of about 1e6 Pa"
//! are such particle pressures, not the smoothed probe of [`crate::noise`],
//! so the report sets these beside the probe's noise.

use serde::Serialize;
use wetbed_postproc::pressure::{BoundaryPressures, PressureSpread};

use crate::study::{Case, Study};

/// One reference time of a case.
#[derive(Debug, Clone, Serialize)]
pub struct BoundaryPressureTime {
    /// Experiment time, s.
    pub t_exp: f64,
    /// Particles within 2 d0 of a wall or the gate (none: no particle is).
    pub wall: Option<PressureSpread>,
    /// ARC's surface particles (none: no particle is).
    pub surface: Option<PressureSpread>,
}

/// The largest pressures of one particle set over a case's times.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PressureExtremes {
    /// The largest |p| of any particle of the set at any time, Pa.
    pub largest_abs_pa: f64,
    /// The largest rms about hydrostatic over the times, Pa.
    pub largest_rms_pa: f64,
}

impl PressureExtremes {
    /// The extremes of `spreads` (none when it is empty).
    fn of<'a>(spreads: impl Iterator<Item = &'a PressureSpread>) -> Option<Self> {
        spreads.fold(None, |acc: Option<Self>, s| {
            let abs = s.min_pa.abs().max(s.max_pa.abs());
            let rms = s.rms_about_hydrostatic_pa;
            Some(match acc {
                None => Self {
                    largest_abs_pa: abs,
                    largest_rms_pa: rms,
                },
                Some(a) => Self {
                    largest_abs_pa: a.largest_abs_pa.max(abs),
                    largest_rms_pa: a.largest_rms_pa.max(rms),
                },
            })
        })
    }

    /// The larger of two optional extremes, field by field.
    pub fn max(a: Option<Self>, b: Option<Self>) -> Option<Self> {
        match (a, b) {
            (Some(a), Some(b)) => Some(Self {
                largest_abs_pa: a.largest_abs_pa.max(b.largest_abs_pa),
                largest_rms_pa: a.largest_rms_pa.max(b.largest_rms_pa),
            }),
            (a, b) => a.or(b),
        }
    }
}

/// A case's boundary pressures: `figures.json` `boundary_pressure`.
#[derive(Debug, Clone, Serialize)]
pub struct CaseBoundaryPressure {
    /// The case id.
    pub id: String,
    /// Every reference time that has pressures, in reference order.
    pub times: Vec<BoundaryPressureTime>,
    /// Near the walls over the times.
    pub wall: Option<PressureExtremes>,
    /// On the free surface over the times.
    pub surface: Option<PressureExtremes>,
}

/// The boundary pressures of `case` per time, when its metrics hold any
/// (files written before them do not).
pub fn case_boundary_pressure(case: &Case) -> Option<CaseBoundaryPressure> {
    let metrics = case.metrics.as_ref().filter(|_| case.row.is_ok())?;
    let times: Vec<(f64, BoundaryPressures)> = metrics
        .per_time
        .iter()
        .filter_map(|t| Some((t.t_exp, t.pressure?)))
        .collect();
    if times.is_empty() {
        return None;
    }
    Some(CaseBoundaryPressure {
        id: case.row.case_id.clone(),
        wall: PressureExtremes::of(times.iter().filter_map(|(_, p)| p.wall.as_ref())),
        surface: PressureExtremes::of(times.iter().filter_map(|(_, p)| p.surface.as_ref())),
        times: times
            .into_iter()
            .map(|(t_exp, p)| BoundaryPressureTime {
                t_exp,
                wall: p.wall,
                surface: p.surface,
            })
            .collect(),
    })
}

/// The boundary pressures of every finished case that has them, in study
/// order.
pub fn boundary_pressures(study: &Study) -> Vec<CaseBoundaryPressure> {
    study
        .cases
        .iter()
        .filter_map(case_boundary_pressure)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spread(min_pa: f64, max_pa: f64, rms: f64) -> PressureSpread {
        PressureSpread {
            particles: 10,
            min_pa,
            max_pa,
            rms_about_hydrostatic_pa: rms,
        }
    }

    /// |p| is largest at the -3e5 minimum of the second set (its maximum
    /// is 2e5); the rms largest in the first (4e4 against 1e4).
    #[test]
    fn extremes_are_the_largest_magnitude_and_rms() {
        let sets = [spread(-1e3, 1.5e5, 4e4), spread(-3e5, 2e5, 1e4)];
        let e = PressureExtremes::of(sets.iter()).unwrap();
        assert_eq!(e.largest_abs_pa, 3e5);
        assert_eq!(e.largest_rms_pa, 4e4);
        assert_eq!(PressureExtremes::of([].iter()), None);
        let other = PressureExtremes {
            largest_abs_pa: 1.0,
            largest_rms_pa: 5e4,
        };
        let both = PressureExtremes::max(Some(e), Some(other)).unwrap();
        assert_eq!((both.largest_abs_pa, both.largest_rms_pa), (3e5, 5e4));
        assert_eq!(PressureExtremes::max(None, Some(other)), Some(other));
    }
}
