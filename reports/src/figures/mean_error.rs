//! Figure 9: the mean error per EOS x viscosity pair, grouped by each
//! parameter that varies, as numbers (for `figures.json`) and as bars.

use serde::Serialize;

use super::{BuiltFigure, FigureKind, file_stem, group_label};
use crate::plot::{Bar, BarGroup, BarPanel, Figure, Panel};
use crate::study::{Case, PAIR_PARAMS, RESOLUTION_PARAM, Study};

/// One bar of Figure 9 with the cases behind it.
#[derive(Debug, Clone, Serialize)]
pub struct MeanErrorBar {
    /// EOS x viscosity pair.
    pub pair: String,
    /// Mean of the cases' mean errors (fraction); `None` if none finished.
    pub mean_error: Option<f64>,
    /// Smallest and largest mean error among the cases.
    pub min: Option<f64>,
    /// Largest mean error among the cases.
    pub max: Option<f64>,
    /// Lower end of the error band (fraction): the mean over the bar's
    /// cases of their `mean_error_low`; `None` unless every case has a band.
    pub low: Option<f64>,
    /// Upper end of the error band (fraction), likewise from `mean_error_high`.
    pub high: Option<f64>,
    /// The metric's floor (fraction): the mean over the bar's cases of
    /// their `mean_error_floor`, the error a perfect simulation at their d0
    /// would score; `None` unless every case has one.
    pub floor: Option<f64>,
    /// Ids of the finished cases averaged.
    pub cases: Vec<String>,
    /// Ids of the cases in the slot that failed or have no error.
    pub failed: Vec<String>,
}

/// The bars of one group of Figure 9 (one value of the grouping axis).
#[derive(Debug, Clone, Serialize)]
pub struct MeanErrorGroup {
    /// The value of the grouping parameter.
    pub value: String,
    /// One bar per EOS x viscosity pair.
    pub bars: Vec<MeanErrorBar>,
}

/// Figure 9 grouped by one parameter, as numbers.
#[derive(Debug, Clone, Serialize)]
pub struct MeanErrorNumbers {
    /// The grouping parameter (`res`, `wall_scale`, `h`, ...; empty: all cases).
    pub axis: String,
    /// Groups in axis order.
    pub groups: Vec<MeanErrorGroup>,
}

/// Mean of finite values; `None` when there is none.
fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The other varying parameters that group the cases exactly as `axis`
/// does (a preset changes several at once), named in the Figure 9 title.
pub fn same_grouping(study: &Study, axis: &str) -> Vec<String> {
    if axis.is_empty() {
        return Vec::new();
    }
    let own = study.partition(axis);
    study
        .axes
        .iter()
        .map(|a| a.name.clone())
        .filter(|n| n != axis && !PAIR_PARAMS.contains(&n.as_str()))
        .filter(|n| study.partition(n) == own)
        .collect()
}

/// The axes Figure 9 is grouped by: resolution first (even when the study
/// holds one resolution, as the paper's figure is grouped by it), then every
/// other varying parameter outside the EOS x viscosity pair, leaving out
/// one that groups the cases as an earlier one does (see [`same_grouping`]);
/// with none, one group of all cases.
pub fn fig9_axes(study: &Study) -> Vec<String> {
    let has_resolution = study
        .cases
        .iter()
        .any(|c| c.row.params.contains_key(RESOLUTION_PARAM));
    let mut axes: Vec<String> = has_resolution
        .then(|| RESOLUTION_PARAM.to_owned())
        .into_iter()
        .collect();
    let candidates = study
        .axes
        .iter()
        .map(|a| a.name.clone())
        .filter(|n| !PAIR_PARAMS.contains(&n.as_str()) && n != RESOLUTION_PARAM);
    for name in candidates {
        let grouping = study.partition(&name);
        if !axes.iter().any(|kept| study.partition(kept) == grouping) {
            axes.push(name);
        }
    }
    if axes.is_empty() {
        axes.push(String::new());
    }
    axes
}

/// The numbers of Figure 9 grouped by `axis` (empty: one group of all
/// cases): per group and pair, the mean of the finished cases' mean errors.
pub fn fig9_numbers(study: &Study, axis: &str) -> MeanErrorNumbers {
    let values = study.values_of(axis);
    let groups = values
        .into_iter()
        .map(|value| {
            let bars = study
                .pairs
                .iter()
                .map(|pair| {
                    let slot: Vec<&Case> = study
                        .cases
                        .iter()
                        .filter(|c| {
                            c.pair() == *pair && (axis.is_empty() || c.param(axis) == value)
                        })
                        .collect();
                    let (scored, failed): (Vec<&Case>, Vec<&Case>) =
                        slot.into_iter().partition(|c| c.mean_error().is_some());
                    let errors: Vec<f64> = scored.iter().filter_map(|c| c.mean_error()).collect();
                    let bands: Option<Vec<(f64, f64)>> =
                        scored.iter().map(|c| c.error_band()).collect();
                    let (lows, highs): (Vec<f64>, Vec<f64>) =
                        bands.unwrap_or_default().into_iter().unzip();
                    let floors: Option<Vec<f64>> =
                        scored.iter().map(|c| c.row.mean_error_floor).collect();
                    MeanErrorBar {
                        pair: pair.clone(),
                        mean_error: mean(&errors),
                        min: errors.iter().copied().reduce(f64::min),
                        max: errors.iter().copied().reduce(f64::max),
                        low: mean(&lows),
                        high: mean(&highs),
                        floor: floors.and_then(|f| mean(&f)),
                        cases: scored.iter().map(|c| c.row.case_id.clone()).collect(),
                        failed: failed.iter().map(|c| c.row.case_id.clone()).collect(),
                    }
                })
                .collect();
            MeanErrorGroup { value, bars }
        })
        .collect();
    MeanErrorNumbers {
        axis: axis.to_owned(),
        groups,
    }
}

/// Figure 9 drawn from its numbers: bars in percent with their values.
pub fn fig9_figure(study: &Study, numbers: &MeanErrorNumbers) -> BuiltFigure {
    let percent = |v: Option<f64>| v.map(|v| 100.0 * v);
    let groups = numbers
        .groups
        .iter()
        .map(|g| BarGroup {
            label: group_label(&numbers.axis, &g.value),
            bars: g
                .bars
                .iter()
                .map(|b| Bar {
                    series: b.pair.clone(),
                    value: percent(b.mean_error),
                    low: percent(b.low),
                    high: percent(b.high),
                    floor: percent(b.floor),
                })
                .collect(),
        })
        .collect();
    let same = same_grouping(study, &numbers.axis);
    let by = if numbers.axis.is_empty() {
        "all cases".to_owned()
    } else if same.is_empty() {
        format!("by {}", numbers.axis)
    } else {
        format!("by {} (= by {})", numbers.axis, same.join(", "))
    };
    let has_band = numbers
        .groups
        .iter()
        .flat_map(|g| &g.bars)
        .any(|b| b.low.is_some());
    let has_floor = numbers
        .groups
        .iter()
        .flat_map(|g| &g.bars)
        .any(|b| b.floor.is_some());
    let several = numbers
        .groups
        .iter()
        .flat_map(|g| &g.bars)
        .any(|b| b.cases.len() > 1);
    BuiltFigure {
        figure: Figure {
            stem: file_stem(&format!(
                "fig9_{}",
                if numbers.axis.is_empty() {
                    "all"
                } else {
                    &numbers.axis
                }
            )),
            title: format!("Mean error per EOS x viscosity pair, {by} (cf. paper Figure 9)"),
            panels: vec![Panel::Bars(BarPanel {
                caption: String::new(),
                x_label: if numbers.axis.is_empty() {
                    String::new()
                } else {
                    format!("grouped by {}", numbers.axis)
                },
                y_label: "mean error (%)".to_owned(),
                series: study.pairs.clone(),
                groups,
                decimals: 1,
            })],
            columns: 1,
            panel_size: (1300, 620),
        },
        kind: FigureKind::MeanError,
        case_id: None,
        caption: format!(
            "Mean overlap error (docs/metric.md §5.6) per EOS x viscosity pair, {by}.{}{}{}",
            if has_floor {
                " The pale foot of each bar, under its black line, is the metric's floor at the cases' particle spacing: the experiment's own water sampled as particles at that d0 and scored against itself (`wetbed calibrate`). That much of the bar is the instrument's; only the rest is the simulation's."
            } else {
                ""
            },
            if has_band {
                " Whiskers: the error band, the lowest and highest of the mean errors against the experimental profile as digitised and moved down and up by its digitising scatter (post's profile offset, 0.7 cm by default)."
            } else {
                ""
            },
            if several {
                " Where a bar holds several cases (other parameters varied), it is their average; figures.json lists the cases, min and max."
            } else {
                ""
            }
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_of_nothing_is_none() {
        assert_eq!(mean(&[]), None);
        // (0.1 + 0.2 + 0.6) / 3 = 0.3
        assert!((mean(&[0.1, 0.2, 0.6]).unwrap() - 0.3).abs() < 1e-12);
    }
}
