//! The HTML page: one self-contained file (inline CSS, relative image
//! links, no scripts, nothing fetched from the network).

use std::fmt::Write;

use crate::figures::BuiltFigure;
use crate::plot::FigureFiles;
use crate::study::{Case, Study, short_value, value_text};
use wetbed_postproc::TimeMetrics;

/// The page's style sheet.
const CSS: &str = "
body { font-family: 'DejaVu Sans', Verdana, sans-serif; margin: 2em auto; max-width: 1500px; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 2px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .95em; color: #444; margin-top: .3em; }
table { border-collapse: collapse; margin: .8em 0; font-size: .92em; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: right; }
th { background: #f0f0f0; } td.text, th.text { text-align: left; }
tr.failed td { background: #fdecea; } .failed-reason { color: #a31515; font-weight: bold; }
.warnings { background: #fff8e1; border: 1px solid #f0c36d; padding: .5em 1em; }
section.case { border-top: 1px solid #ddd; margin-top: 2em; }
nav a { margin-right: 1em; }
";

/// Escapes text for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A number in percent with one decimal, or a dash.
pub(crate) fn percent(value: Option<f64>) -> String {
    value
        .filter(|v| v.is_finite())
        .map_or("–".to_owned(), |v| format!("{:.1}", 100.0 * v))
}

/// A number with `decimals` decimals, or a dash.
pub(crate) fn number(value: Option<f64>, decimals: usize) -> String {
    value
        .filter(|v| v.is_finite())
        .map_or("–".to_owned(), |v| format!("{v:.decimals$}"))
}

/// An id usable as an HTML anchor for a case.
pub fn case_anchor(id: &str) -> String {
    format!("case-{}", crate::figures::file_stem(id))
}

/// A drawn figure and the files it was written to.
pub struct Drawn<'a> {
    /// What was drawn.
    pub built: &'a BuiltFigure,
    /// Where, relative to the report directory.
    pub files: FigureFiles,
}

/// Builds the page.
pub struct Page<'a> {
    study: &'a Study,
    out: String,
}

impl<'a> Page<'a> {
    /// Starts the page of `study`.
    pub fn new(study: &'a Study) -> Self {
        // The directory's own name, also for `.` or `..` (canonical path).
        let dir = std::fs::canonicalize(&study.dir).unwrap_or_else(|_| study.dir.clone());
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut out = String::new();
        let _ = write!(
            out,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>wetbed study report: {}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>wetbed study report: {}</h1>\n",
            escape(&name),
            escape(&name)
        );
        Self { study, out }
    }

    /// The summary: counts, reference, links to the machine-readable files.
    pub fn summary(&mut self) {
        let s = self.study;
        let ok = s.cases.iter().filter(|c| c.row.is_ok()).count();
        let failed = s.cases.len() - ok;
        let reference = s.reference.as_ref().map_or("none".to_owned(), |r| {
            format!("{} ({})", r.name, r.description)
        });
        let spacing = s
            .cases
            .iter()
            .find_map(|c| Some(c.metrics.as_ref()?.grid_spacing));
        let _ = write!(
            self.out,
            "<p>{} cases: {ok} finished, {failed} failed. Reference: {}. Channel depth: {} m. Time shift: {:.3} s. Error grid spacing: {} m.</p>\n\
             <p>Machine-readable: <a href=\"../study.csv\">study.csv</a>, <a href=\"../study.parquet\">study.parquet</a>, <a href=\"figures.json\">figures.json</a> (every figure and the numbers of Figure 9).</p>\n\
             <nav><a href=\"#fig9\">Figure 9</a><a href=\"#surfaces\">Figures 5-8</a><a href=\"#field\">Figure 3</a><a href=\"#time\">Error and front</a><a href=\"#convergence\">Convergence</a><a href=\"#pressure\">Pressure</a><a href=\"#scorecard\">Scorecard</a><a href=\"#questions\">Open questions</a><a href=\"#cases\">Cases</a></nav>\n",
            s.cases.len(),
            escape(&reference),
            number(s.depth, 3),
            s.shift,
            number(spacing, 4),
        );
        if !s.warnings.is_empty() {
            self.out
                .push_str("<div class=\"warnings\"><p>Warnings:</p><ul>\n");
            for w in &s.warnings {
                let _ = writeln!(self.out, "<li>{}</li>", escape(w));
            }
            self.out.push_str("</ul></div>\n");
        }
    }

    /// A section heading with an anchor and an introduction.
    pub fn section(&mut self, anchor: &str, title: &str, intro: &str) {
        let _ = writeln!(
            self.out,
            "<h2 id=\"{anchor}\">{}</h2>\n<p>{}</p>",
            escape(title),
            escape(intro)
        );
    }

    /// A figure: the PNG (linking to the SVG) and its caption.
    pub fn figure(&mut self, drawn: &Drawn) {
        let (png, svg) = (
            escape(&format!("figures/{}", drawn.files.png)),
            escape(&format!("figures/{}", drawn.files.svg)),
        );
        let _ = writeln!(
            self.out,
            "<figure><a href=\"{svg}\"><img src=\"{png}\" alt=\"{}\"></a><figcaption>{} <a href=\"{png}\">PNG</a> · <a href=\"{svg}\">SVG</a></figcaption></figure>",
            escape(&drawn.built.figure.title),
            escape(&drawn.built.caption)
        );
    }

    /// A sub-heading inside a section.
    pub fn subheading(&mut self, text: &str) {
        let _ = writeln!(self.out, "<h3>{}</h3>", escape(text));
    }

    /// A paragraph of text.
    pub fn paragraph(&mut self, text: &str) {
        let _ = writeln!(self.out, "<p>{}</p>", escape(text));
    }

    /// A bulleted list of sentences.
    pub fn list(&mut self, items: &[String]) {
        self.out.push_str("<ul>\n");
        for item in items {
            let _ = writeln!(self.out, "<li>{}</li>", escape(item));
        }
        self.out.push_str("</ul>\n");
    }

    /// A table: a header row and text cells (the first column left-aligned).
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        self.aligned_table(header, rows, 1);
    }

    /// A table of text, every column left-aligned.
    pub fn text_table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        self.aligned_table(header, rows, header.len());
    }

    /// A table whose first `left` columns are left-aligned.
    fn aligned_table(&mut self, header: &[&str], rows: &[Vec<String>], left: usize) {
        self.out.push_str("<table>\n<tr>");
        for (i, h) in header.iter().enumerate() {
            let class = if i < left { " class=\"text\"" } else { "" };
            let _ = write!(self.out, "<th{class}>{}</th>", escape(h));
        }
        self.out.push_str("</tr>\n");
        for row in rows {
            self.out.push_str("<tr>");
            for (i, cell) in row.iter().enumerate() {
                let class = if i < left { " class=\"text\"" } else { "" };
                let _ = write!(self.out, "<td{class}>{}</td>", escape(cell));
            }
            self.out.push_str("</tr>\n");
        }
        self.out.push_str("</table>\n");
    }

    /// The table of cases sorted by mean error, with the varying parameters.
    pub fn case_table(&mut self) {
        let s = self.study;
        self.out.push_str("<table>\n<tr><th>rank</th><th class=\"text\">case</th><th class=\"text\">status</th><th>mean error (%)</th><th>error band (%)</th><th>pressure noise (Pa)</th>");
        for axis in &s.axes {
            let _ = write!(self.out, "<th class=\"text\">{}</th>", escape(&axis.name));
        }
        self.out
            .push_str("<th>particles</th><th>steps</th><th>wall time (s)</th></tr>\n");
        for (rank, case) in s.cases.iter().enumerate() {
            let row = &case.row;
            let class = if row.is_ok() { "" } else { " class=\"failed\"" };
            let _ = write!(
                self.out,
                "<tr{class}><td>{}</td><td class=\"text\"><a href=\"#{}\">{}</a></td><td class=\"text\">{}</td><td>{}</td>",
                rank + 1,
                case_anchor(&row.case_id),
                escape(&row.case_id),
                escape(&row.status),
                percent(case.mean_error())
            );
            let band = case.error_band().map_or("–".to_owned(), |(lo, hi)| {
                format!("{} to {}", percent(Some(lo)), percent(Some(hi)))
            });
            let noise = number(row.pressure_noise_pa, 0);
            let _ = write!(self.out, "<td>{band}</td><td>{noise}</td>");
            // Numbers to 4 significant digits here; the case's own table
            // below gives every parameter in full.
            for axis in &s.axes {
                let value = row.params.get(&axis.name).map(short_value);
                let _ = write!(
                    self.out,
                    "<td class=\"text\">{}</td>",
                    escape(&value.unwrap_or_default())
                );
            }
            let _ = writeln!(
                self.out,
                "<td>{}</td><td>{}</td><td>{}</td></tr>",
                row.particles,
                row.steps,
                number(Some(row.wall_time_s), 1)
            );
        }
        self.out.push_str("</table>\n");
    }

    /// A case's section: status, parameters, numbers per time, figures.
    pub fn case_section(&mut self, case: &Case, figures: &[Drawn]) {
        let row = &case.row;
        let _ = writeln!(
            self.out,
            "<section class=\"case\" id=\"{}\">\n<h3>{}</h3>",
            case_anchor(&row.case_id),
            escape(&row.case_id)
        );
        if row.is_ok() {
            let _ = writeln!(
                self.out,
                "<p>Mean error {} % (error band {}), {} particles, {} steps, {} s wall time, pressure noise at the probe {} Pa.</p>",
                percent(case.mean_error()),
                case.error_band().map_or("–".to_owned(), |(lo, hi)| format!(
                    "{} to {} %",
                    percent(Some(lo)),
                    percent(Some(hi))
                )),
                row.particles,
                row.steps,
                number(Some(row.wall_time_s), 1),
                number(row.pressure_noise_pa, 0)
            );
        } else {
            let _ = writeln!(
                self.out,
                "<p class=\"failed-reason\">Failed: {}</p>",
                escape(row.failure.as_deref().unwrap_or("no reason recorded"))
            );
        }
        self.out.push_str(
            "<table><tr><th class=\"text\">parameter</th><th class=\"text\">value</th></tr>\n",
        );
        for (name, value) in &row.params {
            let _ = writeln!(
                self.out,
                "<tr><td class=\"text\">{}</td><td class=\"text\">{}</td></tr>",
                escape(name),
                escape(&value_text(value))
            );
        }
        self.out.push_str("</table>\n");
        if let Some(metrics) = case.metrics.as_ref().filter(|m| !m.per_time.is_empty()) {
            self.time_table(&metrics.per_time);
        }
        for drawn in figures {
            self.figure(drawn);
        }
        self.out.push_str("</section>\n");
    }

    /// The numbers of every reference time of a case.
    fn time_table(&mut self, per_time: &[TimeMetrics]) {
        self.out.push_str("<table><tr><th>t_exp (s)</th><th>t_sim (s)</th><th>error (%)</th><th>profile moved down (%)</th><th>profile moved up (%)</th><th>experiment nodes</th><th>mismatched nodes</th><th>front sim (m)</th><th>front exp (m)</th></tr>\n");
        for t in per_time {
            let _ = writeln!(
                self.out,
                "<tr><td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                t.t_exp,
                t.t_sim,
                percent(Some(t.error)),
                percent(t.error_down),
                percent(t.error_up),
                t.exp_nodes,
                t.mismatch_nodes,
                number(t.front_sim, 3),
                number(t.front_exp, 3)
            );
        }
        self.out.push_str("</table>\n");
    }

    /// Closes the page and returns its text.
    pub fn finish(mut self) -> String {
        self.out.push_str("<p><small>Written by wetbed-reports ");
        self.out.push_str(env!("CARGO_PKG_VERSION"));
        self.out.push_str(
            ". Figures use the bundled DejaVu Sans font.</small></p>\n</body>\n</html>\n",
        );
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_characters() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"
        );
    }
}
