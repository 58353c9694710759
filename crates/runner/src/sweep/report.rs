//! The sweep report: JSON types, written as a stream, and its tables.
//!
//! `report.json` is one JSON object whose `conditions` array is written one
//! element (one line) at a time, as the conditions are analysed, so no
//! report of any size is ever held in memory. The bytes depend only on the
//! records, never on how the runs were sharded, threaded or resumed.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::TempPath;

use schemars::JsonSchema;
use serde::Serialize;

use super::file::{Axis, Noise};
use super::plan::Sweep;
use crate::error::input;
use crate::table::Style;

/// Version of the report format.
pub const SCHEMA_VERSION: u32 = 1;

/// The layout of `report.json`. The file is written as a stream (see
/// [`ReportWriter`]), never from a value of this type: the type exists for
/// its JSON Schema ([`schema`]), which the written files are tested against.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SweepReport {
    /// Version of this format, [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Always `"sweep"`.
    pub kind: String,
    /// What was swept.
    pub sweep: SweepRef,
    /// Every condition, in grid order.
    pub conditions: Vec<ConditionResult>,
    /// Neighbouring grid points with different optima.
    pub changes: Vec<Change>,
    /// The conclusions across conditions.
    pub summary: Summary,
}

/// The JSON Schema of `report.json`, pretty-printed with a final newline.
pub fn schema() -> String {
    let mut s =
        serde_json::to_string_pretty(&schemars::schema_for!(SweepReport)).unwrap_or_default();
    s.push('\n');
    s
}

/// The JSON Schema of sweep files, pretty-printed with a final newline.
pub fn file_schema() -> String {
    let mut s = serde_json::to_string_pretty(&schemars::schema_for!(super::file::SweepFile))
        .unwrap_or_default();
    s.push('\n');
    s
}

/// What was swept.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SweepRef {
    /// Sweep name.
    pub name: String,
    /// Title.
    pub title: String,
    /// The manifest hash.
    pub manifest: String,
    /// The base design's name.
    pub design: String,
    /// Its shift, e.g. `F2(N) → F3(P)`.
    pub shift: String,
    /// Total runs.
    pub runs: u64,
    /// Conditions (grid points).
    pub conditions: usize,
    /// Noise replicates per condition.
    pub replicates: usize,
    /// Runs of the design per replicate.
    pub design_runs: usize,
    /// The grid's axes.
    pub axes: Vec<Axis>,
    /// The noise factors.
    pub noise: Option<Noise>,
    /// The drawn noise values, `[replicate][factor]`.
    pub noise_draws: Vec<Vec<f64>>,
    /// The design's factors: (label, name).
    pub factors: Vec<(String, String)>,
    /// The design's indices.
    pub indices: Vec<String>,
}

/// The optimum of one analysis.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Optimum {
    /// Balanced levels, e.g. `A3B3C2`.
    pub levels: String,
    /// Their switching sequence.
    pub sequence: String,
    /// Range R of every factor, per index.
    pub ranges: Vec<IndexRanges>,
}

/// R of every factor for one index.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct IndexRanges {
    /// Index name.
    pub index: String,
    /// R per factor, in factor order.
    pub r: Vec<f64>,
}

/// One condition.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ConditionResult {
    /// Condition number, 0-based, grid order.
    pub condition: usize,
    /// The value of every axis.
    pub values: Vec<f64>,
    /// Failed runs (of all replicates).
    pub failed_runs: usize,
    /// Optimum of the responses averaged over the replicates.
    pub optimum: Option<Optimum>,
    /// Optimum of the runs' S/N ratios over the replicates.
    pub sn_optimum: Option<Optimum>,
    /// Why something is missing.
    pub warnings: Vec<String>,
}

/// Where the optimum changes between neighbouring grid points.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Change {
    /// Axis (0-based) along which the neighbours differ.
    pub axis: usize,
    /// The condition before and after.
    pub conditions: [usize; 2],
    /// The axis value before and after.
    pub values: [f64; 2],
    /// The optimum before and after.
    pub levels: [String; 2],
}

/// A level set that is optimal at some condition.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CandidateRef {
    /// Levels, e.g. `A3B3C2`.
    pub levels: String,
    /// Switching sequence.
    pub sequence: String,
    /// Conditions where it is the optimum of the mean responses.
    pub optimal_at: usize,
    /// Conditions where it is the S/N optimum.
    pub sn_optimal_at: usize,
    /// Mean score over the analysed conditions (0 best, 1 worst).
    pub mean_score: Option<f64>,
    /// Highest score over them.
    pub worst_score: Option<f64>,
    /// The condition of the highest score.
    pub worst_condition: Option<usize>,
}

/// The conclusions across conditions.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Summary {
    /// Conditions with an optimum.
    pub analysed: usize,
    /// Distinct optima.
    pub distinct_optima: usize,
    /// Neighbouring grid points with different optima.
    pub changes: usize,
    /// Every candidate, in order of first appearance.
    pub candidates: Vec<CandidateRef>,
    /// The candidate with the lowest mean score.
    pub best_on_average: Option<CandidateRef>,
    /// The candidate with the lowest worst score.
    pub best_worst_case: Option<CandidateRef>,
    /// S/N range analysis of every run over all conditions × replicates.
    pub robust: Option<Optimum>,
    /// Things the reader must know.
    pub warnings: Vec<String>,
}

/// The report files being written: JSON and Markdown, each through a
/// temporary file renamed when complete.
pub struct ReportWriter {
    json: BufWriter<File>,
    md: BufWriter<File>,
    md_rows: BufWriter<File>,
    paths: Vec<(TempPath, PathBuf)>,
    md_rows_path: TempPath,
    first: bool,
    style: Style,
}

/// Copies the temporary file `from` to the end of `to` and removes it.
fn append(to: &mut impl Write, from: &Path) -> anyhow::Result<()> {
    let mut f =
        File::open(from).map_err(|e| input(format!("{}: cannot read: {e}", from.display())))?;
    std::io::copy(&mut f, to)?;
    drop(f);
    let _ = std::fs::remove_file(from);
    Ok(())
}

fn indent(s: &str) -> String {
    s.replace('\n', "\n  ")
}

/// A new temporary file for `path` (exclusive, random name, removed unless
/// persisted) and a buffered writer on it.
fn create(path: &Path) -> anyhow::Result<(BufWriter<File>, TempPath)> {
    let (file, tmp) = crate::output::temp_file_for(path)?.into_parts();
    Ok((BufWriter::new(file), tmp))
}

impl ReportWriter {
    /// Starts `report.json` and `report.md` in `dir`.
    pub fn create(dir: &Path, head: &SweepRef) -> anyhow::Result<Self> {
        let json_path = dir.join("report.json");
        let md_path = dir.join("report.md");
        let (json, jt) = create(&json_path)?;
        let (md, mt) = create(&md_path)?;
        let (md_rows, md_rows_path) = create(&dir.join("report.md.rows"))?;
        let mut w = Self {
            json,
            md,
            md_rows,
            paths: vec![(jt, json_path), (mt, md_path)],
            md_rows_path,
            first: true,
            style: Style::Markdown,
        };
        let head_json = indent(&serde_json::to_string_pretty(head)?);
        write!(
            w.json,
            "{{\n  \"schema_version\": {SCHEMA_VERSION},\n  \"kind\": \"sweep\",\n  \"sweep\": {head_json},\n  \"conditions\": ["
        )?;
        let mut header: Vec<String> = vec!["condition".into()];
        header.extend(head.axes.iter().map(axis_label));
        header.extend(["optimum", "sequence", "S/N optimum", "S/N sequence"].map(String::from));
        writeln!(w.md_rows, "| {} |", header.join(" | "))?;
        writeln!(
            w.md_rows,
            "|{}",
            header.iter().map(|_| "---|").collect::<String>()
        )?;
        Ok(w)
    }

    /// Appends one condition.
    pub fn condition(&mut self, c: &ConditionResult) -> anyhow::Result<()> {
        let sep = if self.first { "" } else { "," };
        self.first = false;
        write!(self.json, "{sep}\n    {}", serde_json::to_string(c)?)?;
        let mut row: Vec<String> = vec![c.condition.to_string()];
        row.extend(c.values.iter().map(|v| v.to_string()));
        for o in [&c.optimum, &c.sn_optimum] {
            match o {
                Some(o) => {
                    row.push(o.levels.clone());
                    row.push(o.sequence.clone());
                }
                None => row.extend(["—".to_string(), "—".to_string()]),
            }
        }
        writeln!(self.md_rows, "| {} |", row.join(" | "))?;
        Ok(())
    }

    /// Ends the conditions, writes the changes and the summary, and renames
    /// the files into place.
    pub fn finish(
        mut self,
        head: &SweepRef,
        changes: impl Iterator<Item = Change>,
        summary: &Summary,
    ) -> anyhow::Result<()> {
        let close = if self.first { "]" } else { "\n  ]" };
        write!(self.json, "{close},\n  \"changes\": [")?;
        let mut first = true;
        let (mut md_changes, changes_path) = create(&self.md_rows_path.with_extension("changes"))?;
        for ch in changes {
            let sep = if first { "" } else { "," };
            first = false;
            write!(self.json, "{sep}\n    {}", serde_json::to_string(&ch)?)?;
            writeln!(
                md_changes,
                "| {} | {} → {} | {} → {} | {} → {} |",
                axis_label(&head.axes[ch.axis]),
                ch.values[0],
                ch.values[1],
                ch.conditions[0],
                ch.conditions[1],
                ch.levels[0],
                ch.levels[1]
            )?;
        }
        md_changes.flush()?;
        drop(md_changes);
        let close = if first { "]" } else { "\n  ]" };
        let summary_json = indent(&serde_json::to_string_pretty(summary)?);
        write!(self.json, "{close},\n  \"summary\": {summary_json}\n}}\n")?;

        let mut md = format!("# Sweep {} — {}\n\n", head.name, head.title);
        md.push_str(&overview(head, summary));
        md.push('\n');
        md.push_str(&summary_tables(summary, self.style));
        md.push_str("\n## Where the optimum changes\n\n");
        if first {
            md.push_str("Nowhere: one optimum over the whole grid.\n");
        } else {
            md.push_str("| axis | values | conditions | optimum |\n|---|---|---|---|\n");
        }
        self.md.write_all(md.as_bytes())?;
        append(&mut self.md, &changes_path)?;
        self.md.write_all(b"\n## Conditions\n\n")?;
        self.md_rows.flush()?;
        drop(self.md_rows);
        append(&mut self.md, &self.md_rows_path)?;
        self.json.flush()?;
        self.md.flush()?;
        for w in [self.json, self.md] {
            w.into_inner()
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .sync_all()?;
        }
        for (tmp, path) in self.paths {
            tmp.persist(&path)
                .map_err(|e| input(format!("{}: cannot write: {}", path.display(), e.error)))?;
        }
        Ok(())
    }

    /// Removes the temporary files of an unfinished report.
    pub fn abandon(self) {
        // Temporary paths remove their files when dropped.
        drop(self);
    }
}

/// `mu_scale (C6, C7)`.
pub fn axis_label(a: &Axis) -> String {
    let sel: Vec<&str> = a
        .clutches
        .iter()
        .chain(&a.bodies)
        .map(String::as_str)
        .collect();
    if sel.is_empty() {
        a.parameter.as_str().to_string()
    } else {
        format!("{} ({})", a.parameter.as_str(), sel.join(", "))
    }
}

/// The report's header for `sweep`.
pub fn head(sweep: &Sweep) -> SweepRef {
    let d = &sweep.loaded.design;
    SweepRef {
        name: sweep.file.name.clone(),
        title: sweep.file.title.clone(),
        manifest: sweep.hash.clone(),
        design: d.name.clone(),
        shift: format!("{} → {}", d.shift.from, d.shift.to),
        runs: sweep.runs(),
        conditions: sweep.conditions,
        replicates: sweep.replicates,
        design_runs: sweep.design_runs,
        axes: sweep.file.grid.clone(),
        noise: sweep.file.noise.clone(),
        noise_draws: if sweep.file.noise.is_some() {
            sweep.noise.clone()
        } else {
            Vec::new()
        },
        factors: d
            .factors
            .iter()
            .map(|f| (f.label.clone(), f.name.clone()))
            .collect(),
        indices: d.indices.iter().map(|i| i.name.clone()).collect(),
    }
}

/// A few lines: what was swept and the main conclusions.
pub fn overview(head: &SweepRef, s: &Summary) -> String {
    let mut o = format!(
        "{} ({}): {} conditions × {} replicates × {} runs = {} shifts; manifest {}\n",
        head.design,
        head.shift,
        head.conditions,
        head.replicates,
        head.design_runs,
        head.runs,
        head.manifest
    );
    o.push_str(&format!(
        "{} of {} conditions analysed; {} distinct optima; the optimum changes between {} pairs of neighbouring grid points\n",
        s.analysed, head.conditions, s.distinct_optima, s.changes
    ));
    for w in &s.warnings {
        o.push_str(&format!("warning: {w}\n"));
    }
    o
}

/// The conclusions and the candidates as tables.
pub fn summary_tables(s: &Summary, st: Style) -> String {
    let mut out = String::new();
    let mut t = st.table(vec![
        "".into(),
        "levels".into(),
        "sequence".into(),
        "score".into(),
    ]);
    let fmt = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.3}"));
    if let Some(c) = &s.best_on_average {
        t.add_row(vec![
            "best on average".into(),
            c.levels.clone(),
            c.sequence.clone(),
            format!("mean {}", fmt(c.mean_score)),
        ]);
    }
    if let Some(c) = &s.best_worst_case {
        t.add_row(vec![
            "best in the worst case".into(),
            c.levels.clone(),
            c.sequence.clone(),
            format!("worst {}", fmt(c.worst_score)),
        ]);
    }
    if let Some(r) = &s.robust {
        t.add_row(vec![
            "robust (S/N over all conditions)".into(),
            r.levels.clone(),
            r.sequence.clone(),
            String::new(),
        ]);
    }
    out.push_str(&st.heading("Conclusions"));
    out.push_str(&format!("{t}\n"));
    if st == Style::Markdown {
        out.push('\n');
    }
    let mut t = st.table(
        [
            "levels",
            "sequence",
            "optimal at",
            "S/N optimal at",
            "mean score",
            "worst score",
            "worst at",
        ]
        .map(String::from)
        .to_vec(),
    );
    for c in &s.candidates {
        t.add_row(vec![
            c.levels.clone(),
            c.sequence.clone(),
            c.optimal_at.to_string(),
            c.sn_optimal_at.to_string(),
            fmt(c.mean_score),
            fmt(c.worst_score),
            c.worst_condition.map_or("—".into(), |w| w.to_string()),
        ]);
    }
    out.push_str(&st.heading("Optima (score: 0 best on every index, 1 worst)"));
    out.push_str(&format!("{t}\n"));
    out
}
