//! Matrices read from TOML files: axes in file order, fixed parameters,
//! parts, labels; every error names the file, the line and the column.

use super::*;

/// The TOML form of a matrix file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MatrixFile {
    name: Option<String>,
    #[serde(default)]
    description: String,
    reference: Option<String>,
    shift: Option<f64>,
    fixed: Option<toml::Spanned<FixedTable>>,
    #[serde(default, rename = "axis")]
    axes: Vec<AxisFile>,
}

/// The `[fixed]` table with the place of each value, so that a bad value
/// is reported at its own line.
type FixedTable = std::collections::BTreeMap<String, toml::Spanned<toml::Value>>;

/// One `[[axis]]` of a matrix file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    name: toml::Spanned<String>,
    prefix: Option<String>,
    labels: Option<toml::Spanned<Vec<String>>>,
    values: toml::Spanned<Vec<toml::Spanned<toml::Value>>>,
}

/// Reads a matrix from a TOML file (the format is in the README); every
/// error names the file and, where it can, the line and column.
pub fn from_toml_file(path: &Path, check: CaseCheck) -> Result<Matrix, MatrixError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        MatrixError(format!(
            "{}: cannot read the matrix file: {e}",
            path.display()
        ))
    })?;
    from_toml_str(&text, path, check)
}

/// Parses a matrix file's text; `path` is only used in messages and for the
/// default name (the file stem).
pub fn from_toml_str(text: &str, path: &Path, check: CaseCheck) -> Result<Matrix, MatrixError> {
    let at = |span: std::ops::Range<usize>, msg: String| {
        let (line, col) = wetbed_io::line_column(text, span.start);
        MatrixError(format!("{}:{line}:{col}: {msg}", path.display()))
    };
    let mut file: MatrixFile = toml::from_str(text).map_err(|e| match e.span() {
        Some(span) => at(span, e.message().to_string()),
        None => MatrixError(format!("{}: {}", path.display(), e.message())),
    })?;
    let (fixed_span, fixed_values) = match file.fixed.take() {
        Some(fixed) => (fixed.span(), fixed.into_inner()),
        None => (0..0, FixedTable::new()),
    };
    check_fixed_values(&fixed_values, check, &at)?;
    let fixed_table: toml::Table = fixed_values
        .into_iter()
        .map(|(key, value)| (key, value.into_inner()))
        .collect();
    let fixed = to_params(&toml::Value::Table(fixed_table));
    check(&fixed).map_err(|e| at(fixed_span, format!("[fixed]: {e}")))?;
    let matrix = from_parts(file, fixed, path, check, &at)?;
    // Generating the cases finds two cases with one id before any run.
    matrix
        .cases(check)
        .map_err(|e| MatrixError(format!("{}: {e}", path.display())))?;
    Ok(matrix)
}

/// Checks each `[fixed]` value on its own, in file order, so that an error
/// names the value's line: NaN and infinities first (TOML reads them, JSON
/// cannot hold them), then the case check of that one key.
fn check_fixed_values(
    values: &FixedTable,
    check: CaseCheck,
    at: &dyn Fn(std::ops::Range<usize>, String) -> MatrixError,
) -> Result<(), MatrixError> {
    let mut in_file_order: Vec<(&String, &toml::Spanned<toml::Value>)> = values.iter().collect();
    in_file_order.sort_by_key(|(_, value)| value.span().start);
    for (key, value) in in_file_order {
        if let Some(x) = value.get_ref().as_float().filter(|x| !x.is_finite()) {
            let msg = format!("[fixed]: {key} must be finite, not {x}");
            return Err(at(value.span(), msg));
        }
        let alone = Params::from_iter([(key.clone(), to_json(value.get_ref()))]);
        check(&alone).map_err(|e| at(value.span(), format!("[fixed]: {key}: {e}")))?;
    }
    Ok(())
}

/// The matrix from its parsed file and checked fixed parameters.
fn from_parts(
    file: MatrixFile,
    fixed: Params,
    path: &Path,
    check: CaseCheck,
    at: &dyn Fn(std::ops::Range<usize>, String) -> MatrixError,
) -> Result<Matrix, MatrixError> {
    let mut axes = Vec::with_capacity(file.axes.len());
    for axis in file.axes {
        axes.push(axis_from_file(axis, &fixed, check, at)?);
    }
    let name = file.name.unwrap_or_else(|| {
        path.file_stem()
            .map_or("matrix".into(), |s| s.to_string_lossy().into_owned())
    });
    let matrix = Matrix {
        name,
        description: file.description,
        fixed,
        axes,
        reference: file.reference,
        shift: file.shift,
        parts: Vec::new(),
    };
    reject_repeated_axes(&matrix)
        .map_err(|msg| MatrixError(format!("{}: {msg}", path.display())))?;
    Ok(matrix)
}

fn axis_from_file(
    axis: AxisFile,
    fixed: &Params,
    check: CaseCheck,
    at: &dyn Fn(std::ops::Range<usize>, String) -> MatrixError,
) -> Result<Axis, MatrixError> {
    let name = axis.name.get_ref().clone();
    let values_span = axis.values.span();
    let raw_values = axis.values.into_inner();
    if raw_values.is_empty() {
        return Err(at(values_span, format!("axis `{name}` has no values")));
    }
    let mut values = Vec::with_capacity(raw_values.len());
    for raw in raw_values {
        let span = raw.span();
        let params = match raw.into_inner() {
            toml::Value::Table(t) => to_params(&toml::Value::Table(t)),
            scalar => Params::from_iter([(name.clone(), to_json(&scalar))]),
        };
        let mut merged = fixed.clone();
        merged.extend(params.clone());
        check(&merged).map_err(|e| at(span, format!("axis `{name}`: {e}")))?;
        values.push(params);
    }
    let labels = match axis.labels {
        Some(labels) if labels.get_ref().len() != values.len() => {
            return Err(at(
                labels.span(),
                format!(
                    "axis `{name}` has {} labels for {} values",
                    labels.get_ref().len(),
                    values.len()
                ),
            ));
        }
        other => other.map(toml::Spanned::into_inner),
    };
    let prefix = axis.prefix.unwrap_or_default();
    Ok(Axis {
        name,
        prefix,
        labels,
        values,
    })
}

/// Two axes with one name would make `--filter` ambiguous.
fn reject_repeated_axes(matrix: &Matrix) -> Result<(), String> {
    for (i, a) in matrix.axes.iter().enumerate() {
        if matrix.axes[..i].iter().any(|b| b.name == a.name) {
            return Err(format!("the axis `{}` is given twice", a.name));
        }
    }
    Ok(())
}

fn to_json(value: &toml::Value) -> Value {
    serde_json::to_value(value).unwrap_or(Value::Null)
}

fn to_params(value: &toml::Value) -> Params {
    match to_json(value) {
        Value::Object(map) => map,
        _ => Params::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::tests::{any_case, no_bogus};

    /// New keys vary like any other: no code knows `kernel` or `shepard`.
    #[test]
    fn a_toml_matrix_varies_the_new_solver_keys() {
        let text = r#"
[fixed]
depth = 0.038

[[axis]]
name = "kernel"
values = ["cubic-spline", "wendland-c2"]

[[axis]]
name = "density_diffusion"
values = ["none", "molteni", "fourtakas"]

[[axis]]
name = "delta"
prefix = "delta"
values = [0.1, 0.05]

[[axis]]
name = "shepard"
prefix = "shepard"
values = [0, 30]

[[axis]]
name = "walls"
values = ["penalty", "dbc"]
"#;
        let m = from_toml_str(text, Path::new("new.toml"), any_case).unwrap();
        let cases = m.cases(any_case).unwrap();
        assert_eq!(cases.len(), 2 * 3 * 2 * 2 * 2);
        assert_eq!(cases[0].id, "cubic-spline_none_delta0.1_shepard0_penalty");
        assert_eq!(
            cases.last().unwrap().id,
            "wendland-c2_fourtakas_delta0.05_shepard30_dbc"
        );
    }

    const TINY: &str = r#"
name = "tiny"
description = "a test"
reference = "spheric-d38"
shift = 0.043

[fixed]
depth = 0.038
t_end = 0.2

[[axis]]
name = "eos"
values = ["gruneisen", "morris"]

[[axis]]
name = "q"
prefix = "q"
values = [{ q1 = 0.1, q2 = 0.0 }, { q1 = 1.0, q2 = 1.0 }]

[[axis]]
name = "h"
labels = ["hstatic", "hdyn"]
values = ["static", "dynamic"]
"#;

    #[test]
    fn a_toml_matrix_reads_axes_in_file_order() {
        let m = from_toml_str(TINY, Path::new("tiny.toml"), any_case).unwrap();
        assert_eq!(m.name, "tiny");
        assert_eq!(m.reference.as_deref(), Some("spheric-d38"));
        let ids: Vec<String> = m
            .cases(any_case)
            .unwrap()
            .into_iter()
            .map(|c| c.id)
            .collect();
        assert_eq!(
            ids,
            [
                "gruneisen_q0.1-0_hstatic",
                "gruneisen_q0.1-0_hdyn",
                "gruneisen_q1-1_hstatic",
                "gruneisen_q1-1_hdyn",
                "morris_q0.1-0_hstatic",
                "morris_q0.1-0_hdyn",
                "morris_q1-1_hstatic",
                "morris_q1-1_hdyn",
            ]
        );
    }

    #[test]
    fn a_bad_axis_value_names_file_line_and_column() {
        let text = TINY.replace("{ q1 = 1.0, q2 = 1.0 }", "{ q1 = 1.0, bogus = 1 }");
        let err = from_toml_str(&text, Path::new("m.toml"), no_bogus).unwrap_err();
        // TINY's line 18 (its leading newline makes line 1 empty); column 35 is
        // the `{` of the second table: 10 for `values = [`, 22 for the first
        // table, 2 for `, `.
        assert_eq!(
            err.0, "m.toml:18:35: axis `q`: unknown field `bogus`",
            "{err}"
        );
    }

    #[test]
    fn a_syntax_error_names_file_and_line() {
        let err =
            from_toml_str("[fixed]\ndepth = = 1\n", Path::new("m.toml"), any_case).unwrap_err();
        assert!(err.0.starts_with("m.toml:2:"), "{err}");
    }

    #[test]
    fn an_unknown_top_level_key_is_rejected() {
        let err = from_toml_str("nmae = \"x\"\n", Path::new("m.toml"), any_case).unwrap_err();
        assert!(
            err.0.starts_with("m.toml:1:1:") && err.0.contains("nmae"),
            "{err}"
        );
    }

    #[test]
    fn labels_must_match_the_values() {
        let text = TINY.replace("[\"hstatic\", \"hdyn\"]", "[\"hstatic\"]");
        let err = from_toml_str(&text, Path::new("m.toml"), any_case).unwrap_err();
        assert!(err.0.contains("1 labels for 2 values"), "{err}");
    }

    /// TINY's `[fixed]` is on line 7 (its leading newline makes line 1
    /// empty), `t_end` on line 9, so `bogus` on 10;
    /// its value starts at column 9 (`bogus = ` is 8 characters).
    #[test]
    fn a_bad_fixed_parameter_is_reported_at_its_line() {
        let text = TINY.replace("t_end = 0.2", "t_end = 0.2\nbogus = 3");
        let err = from_toml_str(&text, Path::new("m.toml"), no_bogus).unwrap_err();
        assert_eq!(err.0, "m.toml:10:9: [fixed]: bogus: unknown field `bogus`");
    }

    /// `depth` is on TINY's line 8; `nan` starts at column 9.
    #[test]
    fn a_non_finite_fixed_value_is_named() {
        for value in ["nan", "inf", "-inf"] {
            let text = TINY.replace("depth = 0.038", &format!("depth = {value}"));
            let err = from_toml_str(&text, Path::new("m.toml"), any_case).unwrap_err();
            assert!(
                err.0
                    .starts_with("m.toml:8:9: [fixed]: depth must be finite"),
                "{err}"
            );
        }
    }
}
