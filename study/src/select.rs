//! Narrowing a matrix: `--filter key=value,...` and `--shard K/N`.
//!
//! A filter term names an axis (`eos=morris`, `q=0.1-0`, `h=hdyn`) or a
//! parameter set by an axis's tables (`q1=0.1`). Terms with the same key are
//! alternatives (`res=4,res=5`), terms with different keys must all hold.
//! Numbers compare by value (`res=4` matches `4` and `4.0`). An axis value
//! that sets nothing (the part of a matrix the axis does not apply to, e.g.
//! the unfiltered cases of `density_diffusion`) is written `default`.
//!
//! A shard is the K-th of N disjoint parts: the cases sorted by id, every
//! N-th starting at K (1-based). The parts cover the selection exactly once
//! and do not depend on the order in which the cases were listed.

use std::fmt;
use std::str::FromStr;

use serde_json::Value;

use super::matrix::{Axis, Case, Matrix, render_value};

/// A parsed `--filter`: (key, accepted values) in the order given.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Filter {
    terms: Vec<(String, Vec<String>)>,
}

/// A parsed `--shard K/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which part, 1-based.
    pub k: usize,
    /// How many parts.
    pub n: usize,
}

/// A filter or shard that does not fit the matrix or does not parse.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectError(pub String);

impl fmt::Display for SelectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SelectError {}

impl FromStr for Filter {
    type Err = SelectError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let mut filter = Filter::default();
        for (column, term) in term_positions(text) {
            let (key, value) = term
                .split_once('=')
                .map(|(k, v)| (k.trim(), v.trim()))
                .filter(|(k, v)| !k.is_empty() && !v.is_empty())
                .ok_or_else(|| {
                    SelectError(format!(
                        "--filter, column {column}: expected key=value, found `{term}`"
                    ))
                })?;
            match filter.terms.iter_mut().find(|(k, _)| k == key) {
                Some((_, values)) => values.push(value.to_string()),
                None => filter
                    .terms
                    .push((key.to_string(), vec![value.to_string()])),
            }
        }
        Ok(filter)
    }
}

/// The comma-separated terms of a filter with their 1-based columns.
fn term_positions(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut column = 1;
    text.split(',').map(move |term| {
        let at = column;
        column += term.chars().count() + 1;
        (at, term)
    })
}

impl Filter {
    /// The cases of `matrix` the filter keeps. A key that is not an axis (or
    /// a key of one), or a value that no case has, is an error that lists
    /// what the matrix offers.
    pub fn apply(&self, matrix: &Matrix, cases: Vec<Case>) -> Result<Vec<Case>, SelectError> {
        let mut tests = Vec::with_capacity(self.terms.len());
        for (key, values) in &self.terms {
            tests.push(term_test(matrix, key, values)?);
        }
        Ok(cases
            .into_iter()
            .filter(|case| tests.iter().all(|t| t.accepts(case)))
            .collect())
    }
}

/// One filter key resolved against a matrix: which axis, which of its values.
struct TermTest {
    axis: usize,
    accepted: Vec<bool>,
}

impl TermTest {
    fn accepts(&self, case: &Case) -> bool {
        self.accepted[case.choice[self.axis]]
    }
}

fn term_test(matrix: &Matrix, key: &str, wanted: &[String]) -> Result<TermTest, SelectError> {
    let (axis_index, axis) = find_axis(matrix, key)?;
    let accepted: Vec<bool> = (0..axis.values.len())
        .map(|i| wanted.iter().any(|w| value_matches(axis, i, key, w)))
        .collect();
    for w in wanted {
        if !(0..axis.values.len()).any(|i| value_matches(axis, i, key, w)) {
            let offered: Vec<String> = (0..axis.values.len())
                .map(|i| offered(axis, i, key))
                .collect();
            return Err(SelectError(format!(
                "--filter {key}={w}: no case of matrix `{}` has it; the values of {key} are {}",
                matrix.name,
                offered.join(", ")
            )));
        }
    }
    Ok(TermTest {
        axis: axis_index,
        accepted,
    })
}

/// The axis a filter key refers to: by name, or by a key its tables set.
fn find_axis<'m>(matrix: &'m Matrix, key: &str) -> Result<(usize, &'m Axis), SelectError> {
    let by_name = matrix.axes.iter().enumerate().find(|(_, a)| a.name == key);
    let by_key = || {
        matrix
            .axes
            .iter()
            .enumerate()
            .find(|(_, a)| a.keys().contains(&key))
    };
    by_name.or_else(by_key).ok_or_else(|| {
        let axes: Vec<String> = matrix.axes.iter().map(describe_axis).collect();
        SelectError(format!(
            "--filter: `{key}` is not an axis of matrix `{}`; its axes are {}",
            matrix.name,
            if axes.is_empty() {
                "none".to_string()
            } else {
                axes.join(", ")
            }
        ))
    })
}

/// `res` for a scalar axis, `q (q1, q2)` for a paired one.
fn describe_axis(axis: &Axis) -> String {
    let keys = axis.keys();
    if keys == [axis.name.as_str()] {
        axis.name.clone()
    } else {
        format!("{} ({})", axis.name, keys.join(", "))
    }
}

/// How a filter names the axis value that sets no parameter.
const UNSET: &str = "default";

/// What a filter value may be written as, for the error message.
fn offered(axis: &Axis, index: usize, key: &str) -> String {
    if axis.values[index].is_empty() {
        return UNSET.to_string();
    }
    axis.values[index]
        .get(key)
        .map_or_else(|| axis.render(index), render_value)
}

/// Does value `index` of `axis` match `wanted` for the filter key `key`?
/// A parameter key compares with the parameter; the axis name also accepts
/// the value as rendered in ids and the id token itself.
fn value_matches(axis: &Axis, index: usize, key: &str, wanted: &str) -> bool {
    let by_member = axis.values[index]
        .get(key)
        .is_some_and(|v| scalar_matches(v, wanted));
    let by_axis = key == axis.name && (wanted == axis.render(index) || wanted == axis.token(index));
    let by_unset = axis.values[index].is_empty() && wanted == UNSET;
    by_member || by_axis || by_unset
}

fn scalar_matches(value: &Value, wanted: &str) -> bool {
    match (value, wanted.parse::<f64>()) {
        (Value::Number(n), Ok(w)) => n.as_f64() == Some(w),
        _ => render_value(value) == wanted,
    }
}

impl FromStr for Shard {
    type Err = SelectError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let bad = |why: &str| SelectError(format!("--shard `{text}`: {why}"));
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 2/8"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(bad("expected 1 <= K <= N (K is 1-based)"));
        }
        Ok(Shard { k, n })
    }
}

impl Shard {
    /// The cases of this part: sorted by id, those whose index mod N is K-1.
    pub fn select(&self, mut cases: Vec<Case>) -> Vec<Case> {
        cases.sort_by(|a, b| a.id.cmp(&b.id));
        cases
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % self.n == self.k - 1)
            .map(|(_, c)| c)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::{Params, built_in};

    fn any_case(_: &Params) -> Result<(), String> {
        Ok(())
    }

    fn paper_cases() -> (Matrix, Vec<Case>) {
        let m = built_in("paper").unwrap();
        let cases = m.cases(any_case).unwrap();
        (m, cases)
    }

    fn filtered(text: &str) -> Result<Vec<Case>, SelectError> {
        let (m, cases) = paper_cases();
        text.parse::<Filter>()?.apply(&m, cases)
    }

    #[test]
    fn res_4_keeps_a_quarter_of_the_paper_matrix() {
        // 144 cases / 4 resolutions = 36.
        let cases = filtered("res=4").unwrap();
        assert_eq!(cases.len(), 36);
        assert!(cases.iter().all(|c| c.params["res"] == 4));
    }

    #[test]
    fn terms_with_different_keys_all_hold_and_equal_keys_are_alternatives() {
        // 144 / 3 EOS / 4 res = 12; two resolutions give 24.
        assert_eq!(filtered("eos=morris,res=4").unwrap().len(), 12);
        assert_eq!(filtered("eos=morris,res=4,res=10").unwrap().len(), 24);
    }

    #[test]
    fn paired_axes_filter_by_name_token_or_member_key() {
        // 144 / 2 viscosity pairs = 72, whichever way the pair is named.
        for text in ["q=0.1-0", "q=q0.1-0", "q1=0.1", "q2=0"] {
            assert_eq!(filtered(text).unwrap().len(), 72, "{text}");
        }
    }

    #[test]
    fn labelled_axes_filter_by_value_or_label() {
        assert_eq!(filtered("h=dynamic").unwrap().len(), 72);
        assert_eq!(filtered("h=hdyn").unwrap().len(), 72);
        assert_eq!(filtered("wall_scale=0.5").unwrap().len(), 48);
    }

    #[test]
    fn an_unknown_key_lists_the_axes() {
        let err = filtered("depth=0.018").unwrap_err();
        assert_eq!(
            err.0,
            "--filter: `depth` is not an axis of matrix `paper`; its axes are eos, q (q1, q2), \
             res, wall_scale, h"
        );
    }

    #[test]
    fn a_value_no_case_has_lists_the_values() {
        let err = filtered("res=7").unwrap_err();
        assert!(
            err.0.ends_with("the values of res are 4, 5, 6, 10"),
            "{err}"
        );
    }

    /// open-questions: 4 delta-SPH cases (Molteni, Fourtakas at both c0)
    /// and 2 Shepard cases among 57; the others set neither.
    #[test]
    fn default_selects_the_cases_an_axis_does_not_apply_to() {
        let m = built_in("open-questions").unwrap();
        let cases = m.cases(any_case).unwrap();
        let count = |text: &str| {
            let f = text.parse::<Filter>().unwrap();
            f.apply(&m, cases.clone()).map(|c| c.len())
        };
        assert_eq!(count("density_diffusion=default"), Ok(53));
        assert_eq!(count("shepard=default"), Ok(55));
        assert_eq!(
            count("density_diffusion=default,shepard=default,walls=dbc,res=6,c0=1484,q1=0.1"),
            Ok(1)
        );
        let err = count("density_diffusion=none").unwrap_err();
        assert!(
            err.0
                .ends_with("the values of density_diffusion are molteni, fourtakas, default"),
            "{err}"
        );
    }

    #[test]
    fn a_malformed_term_names_its_column() {
        let err = "eos=morris,res".parse::<Filter>().unwrap_err();
        assert_eq!(
            err.0,
            "--filter, column 12: expected key=value, found `res`"
        );
    }

    #[test]
    fn shards_cover_the_matrix_exactly_once() {
        let (_, cases) = paper_cases();
        let mut seen: Vec<String> = (1..=5)
            .flat_map(|k| Shard { k, n: 5 }.select(cases.clone()))
            .map(|c| c.id)
            .collect();
        assert_eq!(seen.len(), 144);
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), 144);
    }

    #[test]
    fn shard_parsing_rejects_nonsense() {
        assert_eq!("2/3".parse::<Shard>().unwrap(), Shard { k: 2, n: 3 });
        for bad in ["0/3", "4/3", "1/0", "3", "a/b"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
