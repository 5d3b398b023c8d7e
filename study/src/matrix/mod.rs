//! Parameter matrices: named axes of case parameters over fixed ones, the
//! built-in matrices of the paper, and matrices read from TOML files.
//!
//! A matrix is a table of fixed case parameters (keys of
//! `wetbed_solver::CaseConfig`) and a list of axes. Every axis value is a
//! table of parameters too: a scalar axis such as `res = [4, 5]` sets one key
//! per value, a paired axis such as the paper's `(q1, q2)` has tables as
//! values and sets both keys at once. A case is one choice per axis; its
//! parameters are the fixed table with the chosen values merged over it,
//! and the solver's defaults fill the rest when it is deserialised. Any
//! `CaseConfig` key can be an axis (`walls`, `kernel`, `density_diffusion`,
//! `delta`, `shepard`, `preset`, ...): nothing here knows the keys.
//!
//! # Parts: a union of products
//!
//! A matrix is the full product of its axes unless it lists `parts`. Each
//! part picks, per axis, the indices of the values it combines; the matrix
//! is the union of the parts' products. The `open-questions` matrix is the
//! product walls x viscosity x resolution x c0 plus the `modern` preset at
//! each resolution: the preset sets walls, viscosity and c0 itself, so its
//! part picks the empty value `{}` (no parameter) on those axes.
//!
//! # Case ids
//!
//! A case id is the tokens of its axes, in axis order, joined by `_`, e.g.
//! `gruneisen_q0.1-0_res10_wall1_hdyn`. An axis with a single value is fixed
//! and gives no token. A value's token is the axis's `labels` entry when the
//! axis has labels, else the axis `prefix` followed by the value rendered:
//! a string as itself, a number in its shortest form (`1.0` is `1`), a
//! table's values in the order of their sorted keys joined by `-`. A value
//! that sets no parameter (`{}`), or whose label is empty, gives no token
//! (so `modern_res6`, not `modern_-_res6`). Any character outside
//! `A-Z a-z 0-9 . + -` becomes `-`, so an id is a safe directory name
//! everywhere. A matrix whose ids collide is rejected, and so is one with
//! an id that still cannot be a folder name ([`folder_name_problem`]: a
//! leading dot, `..`, more than 255 bytes), naming the axis value. Ids do
//! not depend on `--filter` or `--shard`, so the same case keeps its
//! directory whatever
//! part of the matrix is run; adding parts or axes with one value leaves
//! the ids of a matrix unchanged.

mod builtins;
mod file;

pub use builtins::{BUILT_IN, built_in, reduced_c0};
pub use file::{from_toml_file, from_toml_str};

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// Case parameters: a JSON table with the keys of `wetbed_solver::CaseConfig`.
pub type Params = Map<String, Value>;

/// Checks that a parameter table is a valid case (the solver's `CaseConfig`
/// accepts it); the error says what is wrong.
pub type CaseCheck = fn(&Params) -> Result<(), String>;

/// One axis of a matrix: the values one or more parameters take in turn.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Axis {
    /// The axis name: the parameter key for a scalar axis, a label such as
    /// `q` for a paired axis. `--filter` uses it.
    pub name: String,
    /// What the case-id token starts with (`res` gives `res4`).
    pub prefix: String,
    /// Explicit case-id tokens, one per value (overrides prefix + value).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub labels: Option<Vec<String>>,
    /// The parameter tables the axis takes, in order.
    pub values: Vec<Params>,
}

/// A parameter matrix: fixed parameters, axes, and how cases are judged.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Matrix {
    /// Name shown by `--list` and stored in `study.json`.
    pub name: String,
    /// One line saying what the matrix is for.
    pub description: String,
    /// Parameters every case shares.
    pub fixed: Params,
    /// The axes, in case-id order.
    pub axes: Vec<Axis>,
    /// The reference the post-processing compares with (a name such as
    /// `spheric-d38`, or a file); `None` leaves the choice to the user.
    pub reference: Option<String>,
    /// Time shift t_exp - t_sim of the comparison, s (`None`: post's default).
    pub shift: Option<f64>,
    /// The sub-products that make the matrix; empty: the whole product.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub parts: Vec<Part>,
}

/// One sub-product of a matrix: for each axis, in axis order, the indices
/// of the values this part combines.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Part(pub Vec<Vec<usize>>);

/// One case of a matrix: its id, the axis values chosen and its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The stable case id (see the module doc).
    pub id: String,
    /// Index of the chosen value on each axis, in axis order.
    pub choice: Vec<usize>,
    /// Fixed parameters with the chosen axis values merged over them.
    pub params: Params,
}

/// A matrix that cannot be used, with where the problem is.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixError(pub String);

impl fmt::Display for MatrixError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MatrixError {}

impl Axis {
    /// A scalar axis: parameter `key` takes each of `values`.
    pub fn scalar(key: &str, prefix: &str, values: Vec<Value>) -> Self {
        let values = values
            .into_iter()
            .map(|v| Params::from_iter([(key.to_string(), v)]))
            .collect();
        Axis {
            name: key.to_string(),
            prefix: prefix.to_string(),
            labels: None,
            values,
        }
    }

    /// The parameter keys this axis sets (sorted, each once).
    pub fn keys(&self) -> Vec<&str> {
        let mut keys: Vec<&str> = self
            .values
            .iter()
            .flat_map(|v| v.keys().map(String::as_str))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        keys
    }

    /// The value `index` as a user writes it: the scalar itself for a
    /// one-key value, the table's values joined by `-` otherwise.
    pub fn render(&self, index: usize) -> String {
        render_table(&self.values[index])
    }

    /// The case-id token of value `index`; empty for a value that sets no
    /// parameter or is labelled "" (it is then left out of the id).
    pub fn token(&self, index: usize) -> String {
        let raw = match &self.labels {
            Some(labels) => labels[index].clone(),
            None if self.values[index].is_empty() => String::new(),
            None => format!("{}{}", self.prefix, self.render(index)),
        };
        filesystem_safe(&raw)
    }

    /// The axis with the empty value `{}` appended: the choice of a part
    /// to which the axis does not apply (it sets nothing, gives no token).
    pub fn with_empty_value(mut self) -> Self {
        self.values.push(Params::new());
        if let Some(labels) = &mut self.labels {
            labels.push(String::new());
        }
        self
    }
}

/// Renders a JSON value for an id or a filter: strings bare, numbers in their
/// shortest form, arrays and tables as their items joined by `-`.
pub fn render_value(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => format!("{x}"),
            _ => n.to_string(),
        },
        Value::Bool(b) => b.to_string(),
        Value::Null => "none".to_string(),
        Value::Array(items) => items.iter().map(render_value).collect::<Vec<_>>().join("-"),
        Value::Object(table) => render_table(table),
    }
}

/// A table's values in sorted-key order joined by `-` (serde_json keeps the
/// keys sorted, which makes the rendering independent of how it was written).
fn render_table(table: &Params) -> String {
    table
        .values()
        .map(render_value)
        .collect::<Vec<_>>()
        .join("-")
}

/// The longest case id, bytes: most file systems hold file names of at
/// most 255 bytes.
pub const MAX_ID_BYTES: usize = 255;

/// Why a case id cannot be the name of its folder under `cases/`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FolderNameProblem {
    /// No characters at all.
    Empty,
    /// A leading dot: a hidden folder (and `.`, `..`, the trash names).
    HiddenName,
    /// A `/` or NUL, which no file name can hold.
    Separator,
    /// `..`, a path's way up.
    ParentStep,
    /// More bytes than [`MAX_ID_BYTES`].
    TooLong(usize),
}

impl fmt::Display for FolderNameProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FolderNameProblem::Empty => f.write_str("it is empty"),
            FolderNameProblem::HiddenName => f.write_str("it starts with a dot: a hidden folder"),
            FolderNameProblem::Separator => f.write_str("it contains `/` or NUL"),
            FolderNameProblem::ParentStep => f.write_str("it contains `..`"),
            FolderNameProblem::TooLong(n) => {
                write!(
                    f,
                    "it is {n} bytes long, more than the {MAX_ID_BYTES} of a file name"
                )
            }
        }
    }
}

/// Why `id` cannot be a case folder's name; `None` when it can.
pub fn folder_name_problem(id: &str) -> Option<FolderNameProblem> {
    if id.is_empty() {
        Some(FolderNameProblem::Empty)
    } else if id.starts_with('.') {
        Some(FolderNameProblem::HiddenName)
    } else if id.contains(['/', '\0']) {
        Some(FolderNameProblem::Separator)
    } else if id.contains("..") {
        Some(FolderNameProblem::ParentStep)
    } else if id.len() > MAX_ID_BYTES {
        Some(FolderNameProblem::TooLong(id.len()))
    } else {
        None
    }
}

/// Replaces every character that is not safe in a file name on every system.
fn filesystem_safe(raw: &str) -> String {
    raw.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '+' | '-') {
                c
            } else {
                '-'
            }
        })
        .collect()
}

impl Matrix {
    /// The axes with more than one value: the ones that make the case ids.
    fn varying_axes(&self) -> impl Iterator<Item = (usize, &Axis)> {
        self.axes
            .iter()
            .enumerate()
            .filter(|(_, a)| a.values.len() > 1)
    }

    /// The parts of the matrix: its own, or the whole product as one part.
    fn effective_parts(&self) -> Vec<Part> {
        if !self.parts.is_empty() {
            return self.parts.clone();
        }
        Part::whole(&self.axes).into_iter().collect::<Vec<Part>>()
    }

    /// Number of cases (the sum over the parts of their products).
    pub fn len(&self) -> usize {
        self.effective_parts()
            .iter()
            .map(|p| p.0.iter().map(Vec::len).product::<usize>())
            .sum()
    }

    /// Whether the matrix has no case.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every case, part by part, in axis order (the last axis varies
    /// fastest), each checked with `check`. Fails on an invalid case, a part
    /// that does not fit the axes, or colliding ids.
    pub fn cases(&self, check: CaseCheck) -> Result<Vec<Case>, MatrixError> {
        let mut cases = Vec::with_capacity(self.len());
        for (k, part) in self.effective_parts().iter().enumerate() {
            self.check_part(k, part)?;
            let count: usize = part.0.iter().map(Vec::len).product();
            let mut position = vec![0; self.axes.len()];
            for _ in 0..count {
                let choice: Vec<usize> = part.0.iter().zip(&position).map(|(p, &i)| p[i]).collect();
                cases.push(self.case(&choice, check)?);
                advance(&mut position, &part.0);
            }
        }
        self.reject_duplicate_ids(&cases)?;
        Ok(cases)
    }

    /// A part must pick at least one existing value of every axis.
    fn check_part(&self, k: usize, part: &Part) -> Result<(), MatrixError> {
        let fits = part.0.len() == self.axes.len()
            && part.0.iter().zip(&self.axes).all(|(picks, axis)| {
                !picks.is_empty() && picks.iter().all(|&i| i < axis.values.len())
            });
        match fits {
            true => Ok(()),
            false => Err(MatrixError(format!(
                "matrix `{}`: part {} does not pick one or more existing values of each of its {} axes",
                self.name,
                k + 1,
                self.axes.len()
            ))),
        }
    }

    /// The axes as `--list` shows them: `eos (3) x q (2) x res (4)`, or per
    /// part, each named by the tokens of its single choices
    /// (`walls (2) x ... + modern: res (3)`).
    pub fn axes_summary(&self) -> String {
        let part_summary = |part: &Part| {
            let varying: Vec<String> = self
                .axes
                .iter()
                .zip(&part.0)
                .filter(|(_, picks)| picks.len() > 1)
                .map(|(a, picks)| format!("{} ({})", a.name, picks.len()))
                .collect();
            let named: Vec<String> = self
                .axes
                .iter()
                .zip(&part.0)
                .filter(|(a, picks)| picks.len() == 1 && a.values.len() > 1)
                .map(|(a, picks)| a.token(picks[0]))
                .filter(|t| !t.is_empty())
                .collect();
            let varying = varying.join(" x ");
            match named.is_empty() {
                true => varying,
                false => format!("{}: {varying}", named.join("_")),
            }
        };
        if self.parts.is_empty() {
            let all: Vec<String> = self
                .axes
                .iter()
                .map(|a| format!("{} ({})", a.name, a.values.len()))
                .collect();
            return all.join(" x ");
        }
        self.parts
            .iter()
            .map(part_summary)
            .collect::<Vec<_>>()
            .join(" + ")
    }

    /// The case for one choice of axis values.
    fn case(&self, choice: &[usize], check: CaseCheck) -> Result<Case, MatrixError> {
        let mut params = self.fixed.clone();
        for (axis, &i) in self.axes.iter().zip(choice) {
            params.extend(axis.values[i].clone());
        }
        let tokens: Vec<(&Axis, usize, String)> = self
            .varying_axes()
            .map(|(k, a)| (a, choice[k], a.token(choice[k])))
            .filter(|(_, _, t)| !t.is_empty())
            .collect();
        let id = if tokens.is_empty() {
            "base".to_string()
        } else {
            let texts: Vec<&str> = tokens.iter().map(|(_, _, t)| t.as_str()).collect();
            texts.join("_")
        };
        self.check_folder_name(&id, &tokens)?;
        check(&params)
            .map_err(|e| MatrixError(format!("matrix `{}`, case {id}: {e}", self.name)))?;
        Ok(Case {
            id,
            choice: choice.to_vec(),
            params,
        })
    }

    /// Refuses an id that cannot be a case folder's name, naming the axis
    /// value whose token makes it so (the longest token for a long id).
    fn check_folder_name(
        &self,
        id: &str,
        tokens: &[(&Axis, usize, String)],
    ) -> Result<(), MatrixError> {
        let Some(problem) = folder_name_problem(id) else {
            return Ok(());
        };
        let culprit = match problem {
            FolderNameProblem::HiddenName => tokens.first(),
            FolderNameProblem::TooLong(_) => tokens.iter().max_by_key(|(_, _, t)| t.len()),
            _ => tokens
                .iter()
                .find(|(_, _, t)| folder_name_problem(t) == Some(problem)),
        };
        let source = match culprit {
            Some((axis, i, token)) => format!(
                ": axis `{}` value `{}` gives the token `{token}`; change the axis's prefix or labels",
                axis.name,
                axis.render(*i)
            ),
            None => String::new(),
        };
        Err(MatrixError(format!(
            "matrix `{}`: the case id `{id}` cannot be a folder name ({problem}){source}",
            self.name
        )))
    }

    fn reject_duplicate_ids(&self, cases: &[Case]) -> Result<(), MatrixError> {
        let mut ids: Vec<&Case> = cases.iter().collect();
        ids.sort_by(|a, b| a.id.cmp(&b.id));
        for pair in ids.windows(2) {
            if pair[0].id == pair[1].id {
                return Err(MatrixError(format!(
                    "matrix `{}`: two cases share the id `{}` ({} and {}); give the axes \
                     distinct prefixes or labels",
                    self.name,
                    pair[0].id,
                    Value::Object(pair[0].params.clone()),
                    Value::Object(pair[1].params.clone()),
                )));
            }
        }
        Ok(())
    }
}

impl Part {
    /// The whole product of `axes` as one part (`None` when an axis has no
    /// values: the matrix is then empty).
    pub fn whole(axes: &[Axis]) -> Option<Part> {
        let picks: Vec<Vec<usize>> = axes.iter().map(|a| (0..a.values.len()).collect()).collect();
        picks.iter().all(|p| !p.is_empty()).then_some(Part(picks))
    }
}

/// Steps a mixed-radix counter over lists of picks (last list fastest).
fn advance(position: &mut [usize], picks: &[Vec<usize>]) {
    for k in (0..picks.len()).rev() {
        position[k] += 1;
        if position[k] < picks[k].len() {
            return;
        }
        position[k] = 0;
    }
}

/// A list of JSON values.
fn json_list<T: Into<Value> + Copy>(values: &[T]) -> Vec<Value> {
    values.iter().map(|&v| v.into()).collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Accepts any table: these tests are about the matrix, not the solver.
    pub(crate) fn any_case(_: &Params) -> Result<(), String> {
        Ok(())
    }

    /// Rejects the key `bogus`, as the solver's `deny_unknown_fields` would.
    pub(crate) fn no_bogus(params: &Params) -> Result<(), String> {
        match params.contains_key("bogus") {
            true => Err("unknown field `bogus`".to_string()),
            false => Ok(()),
        }
    }

    #[test]
    fn the_empty_value_gives_no_token_and_sets_nothing() {
        let axis = Axis::scalar("delta", "delta", json_list(&[0.1])).with_empty_value();
        assert_eq!(
            (axis.token(0), axis.token(1)),
            ("delta0.1".to_string(), String::new())
        );
        assert!(axis.values[1].is_empty());
    }

    #[test]
    fn a_part_that_does_not_fit_the_axes_is_rejected() {
        let mut m = built_in("quick").unwrap();
        m.parts = vec![Part(vec![vec![0], vec![5], vec![0]])];
        let err = m.cases(any_case).unwrap_err();
        assert!(err.0.contains("part 1 does not pick"), "{err}");
    }

    #[test]
    fn numbers_render_in_shortest_form() {
        assert_eq!(render_value(&Value::from(1.0)), "1");
        assert_eq!(render_value(&Value::from(0.1)), "0.1");
        assert_eq!(render_value(&Value::from(10)), "10");
        assert_eq!(
            render_value(&serde_json::json!({"q2": 0.0, "q1": 0.1})),
            "0.1-0"
        );
    }

    #[test]
    fn unsafe_characters_become_dashes() {
        let axis = Axis::scalar("reference", "", vec![Value::from("a/b c:d")]);
        assert_eq!(axis.token(0), "a-b-c-d");
    }

    #[test]
    fn ids_that_cannot_be_folder_names_are_found() {
        assert_eq!(folder_name_problem("res4_q1"), None);
        assert_eq!(folder_name_problem(""), Some(FolderNameProblem::Empty));
        assert_eq!(
            folder_name_problem(".res4"),
            Some(FolderNameProblem::HiddenName)
        );
        assert_eq!(
            folder_name_problem(".."),
            Some(FolderNameProblem::HiddenName)
        );
        for id in ["a/b", "a\0b"] {
            assert_eq!(folder_name_problem(id), Some(FolderNameProblem::Separator));
        }
        assert_eq!(
            folder_name_problem("a..b"),
            Some(FolderNameProblem::ParentStep)
        );
        // 255 bytes fit a file name; 128 two-byte characters (256 bytes) do not.
        assert_eq!(folder_name_problem(&"a".repeat(255)), None);
        assert_eq!(
            folder_name_problem(&"é".repeat(128)),
            Some(FolderNameProblem::TooLong(256))
        );
    }

    /// A prefix `.` makes every id hidden: refused, naming the first axis.
    #[test]
    fn a_dot_prefix_is_refused_naming_the_axis_and_value() {
        let text = "[[axis]]\nname = \"res\"\nprefix = \".\"\nvalues = [4, 5]\n\n\
                    [[axis]]\nname = \"eos\"\nvalues = [\"morris\", \"tait\"]\n";
        let err = from_toml_str(text, Path::new("dot.toml"), any_case).unwrap_err();
        assert!(
            err.0
                .starts_with("dot.toml: matrix `dot`: the case id `.4_morris`"),
            "{err}"
        );
        assert!(err.0.contains("starts with a dot"), "{err}");
        assert!(
            err.0.contains("axis `res` value `4` gives the token `.4`"),
            "{err}"
        );
    }

    /// `..` inside a later token and an over-long label are found in the
    /// token that holds them.
    #[test]
    fn a_parent_step_or_a_long_label_is_refused_at_its_axis() {
        let mut m = built_in("quick").unwrap();
        m.axes[2].labels = Some(vec!["r..4".into(), "r5".into()]);
        let err = m.cases(any_case).unwrap_err();
        assert!(err.0.contains("contains `..`"), "{err}");
        assert!(
            err.0
                .contains("axis `res` value `4` gives the token `r..4`"),
            "{err}"
        );
        m.axes[2].labels = Some(vec!["r".repeat(250), "r5".into()]);
        let err = m.cases(any_case).unwrap_err();
        // The first case: `gruneisen_q0.1-0_` (17 bytes) and the 250 of the label.
        assert!(
            err.0.contains("is 267 bytes long, more than the 255"),
            "{err}"
        );
        assert!(err.0.contains("axis `res` value `4`"), "{err}");
    }

    #[test]
    fn colliding_ids_are_rejected() {
        let mut m = built_in("quick").unwrap();
        m.axes.push(Axis::scalar("res", "", json_list(&[1, 2])));
        m.axes
            .push(Axis::scalar("dump_every", "", json_list(&[1, 2])));
        m.axes[2].labels = Some(vec!["x".into(), "x".into()]);
        m.axes[3].labels = Some(vec!["y".into(), "y".into()]);
        let err = m.cases(any_case).unwrap_err();
        assert!(err.0.contains("share the id"), "{err}");
    }
}
