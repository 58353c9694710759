//! Text tables of an analysis, laid out as the study prints them.

use comfy_table::{Cell, CellAlignment};

use super::Style;
use super::num;
use crate::contract::analyze::{AnalyzeReport, IndexReport};
use crate::contract::published::{Comparison, Status};
use crate::input::published::Figure;
use hmcvt_doe::Role;

fn interval(iv: [f64; 2], d: usize) -> String {
    format!("[{:.d$}, {:.d$}]", iv[0] + 0.0, iv[1] + 0.0)
}

/// Decimals to print: the rounding asked for, else four.
fn decimals(report: &AnalyzeReport) -> usize {
    report.options.round_k.map_or(4, |d| d as usize)
}

/// The whole analysis as text.
pub fn render(report: &AnalyzeReport, st: Style) -> String {
    let d = decimals(report);
    let mut out = String::new();
    let end = if st == Style::Markdown { "  \n" } else { "\n" };
    for line in crate::render::settings::header_lines(report) {
        out.push_str(&line);
        out.push_str(end);
    }
    out.push('\n');
    let per_run = super::taguchi::per_run_table(report, d, st);
    if !per_run.is_empty() {
        out.push_str(&per_run);
        out.push('\n');
    }
    for ix in &report.indices {
        out.push_str(&index_table(report, ix, d, st));
        out.push_str(&super::taguchi::index_extras(report, ix, d, st));
        out.push('\n');
    }
    out.push_str(&summary_table(report, d, st));
    out.push('\n');
    for ix in &report.indices {
        out.push_str(&anova_table(ix, st));
        out.push('\n');
    }
    out.push_str(&balance_table(report, st));
    if let Some(c) = &report.comparison {
        out.push('\n');
        out.push_str(&comparison_table(c, st));
    }
    out
}

fn index_table(report: &AnalyzeReport, ix: &IndexReport, d: usize, st: Style) -> String {
    let mut header = vec!["Test".to_string()];
    header.extend(report.columns.iter().map(|c| match c.role {
        Role::Blank => format!("{} (blank)", c.label),
        _ if c.name != c.label => format!("{} {}", c.label, c.name),
        _ => c.label.clone(),
    }));
    header.push(ix.name.clone());
    let mut t = st.table(header);
    for (run, y) in report.runs.iter().zip(&ix.responses) {
        let mut row = vec![Cell::new(run.run)];
        row.extend(
            run.levels
                .iter()
                .map(|l| Cell::new(l).set_alignment(CellAlignment::Center)),
        );
        row.push(num(*y, d));
        t.add_row(row);
    }
    let levels = ix.columns.iter().map(|c| c.k.len()).max().unwrap_or(0);
    for l in 0..levels {
        let mut row = vec![Cell::new(format!("K{}", l + 1))];
        row.extend(
            ix.columns
                .iter()
                .map(|c| c.k.get(l).map_or(Cell::new(""), |&k| num(k, d))),
        );
        row.push(Cell::new(""));
        t.add_row(row);
    }
    let mut row = vec![Cell::new("R")];
    row.extend(ix.columns.iter().map(|c| num(c.r, d)));
    row.push(Cell::new(""));
    t.add_row(row);
    let target = ix
        .target
        .map(|t| format!(", target {t}"))
        .unwrap_or_default();
    let notes = vec![
        format!("mean K̄ = {:.d$}", ix.mean),
        format!(
            "scheme {}   reduced {}",
            ix.scheme,
            if ix.reduced_scheme.is_empty() {
                "(none)"
            } else {
                &ix.reduced_scheme
            }
        ),
        format!(
            "interval, all schemes {}   reduced scheme {}   every scheme factor fixed {}",
            interval(ix.interval_all, d),
            interval(ix.interval_reduced, d),
            interval(ix.interval_scheme, d)
        ),
    ];
    format!(
        "{}{}",
        st.heading(&format!(
            "Index {} ({}{}, weight {})",
            ix.name, ix.goal, target, ix.weight
        )),
        st.table_with_notes(&t, &notes)
    )
}

fn summary_table(report: &AnalyzeReport, d: usize, st: Style) -> String {
    let mut header = vec!["Index".to_string()];
    header.extend(report.columns.iter().map(|c| format!("R {}", c.label)));
    header.extend(["Scheme", "Reduced", "Interval all", "Interval reduced"].map(String::from));
    let mut t = st.table(header);
    for ix in &report.indices {
        let mut row = vec![Cell::new(&ix.name)];
        row.extend(ix.columns.iter().map(|c| num(c.r, d)));
        row.push(Cell::new(&ix.scheme));
        row.push(Cell::new(&ix.reduced_scheme));
        row.push(Cell::new(interval(ix.interval_all, d)));
        row.push(Cell::new(interval(ix.interval_reduced, d)));
        t.add_row(row);
    }
    format!("{}{}", st.heading("Summary"), st.table_with_notes(&t, &[]))
}

fn anova_table(ix: &IndexReport, st: Style) -> String {
    let mut t = st.table(
        [
            "Source",
            "SS",
            "df",
            "MS",
            "F",
            "p",
            "Contribution %",
            "Pooled",
        ]
        .map(String::from)
        .to_vec(),
    );
    let opt = |x: Option<f64>, d: usize| {
        x.map_or(Cell::new("—").set_alignment(CellAlignment::Right), |v| {
            num(v, d)
        })
    };
    for r in &ix.anova.rows {
        let source = if r.role == Role::Blank {
            format!("{} (blank)", r.label)
        } else {
            r.label.clone()
        };
        t.add_row(vec![
            Cell::new(source),
            num(r.ss, 4),
            Cell::new(r.df),
            num(r.ms, 4),
            opt(r.f, 3),
            opt(r.p, 4),
            num(r.contribution_percent, 2),
            Cell::new(if r.pooled { "yes" } else { "" }),
        ]);
    }
    if let Some(e) = &ix.anova.error {
        t.add_row(vec![
            Cell::new(format!("error ({})", e.sources.join(", "))),
            num(e.ss, 4),
            Cell::new(e.df),
            num(e.ms, 4),
            Cell::new(""),
            Cell::new(""),
            Cell::new(""),
            Cell::new(""),
        ]);
    }
    t.add_row(vec![
        Cell::new("total"),
        num(ix.anova.total_ss, 4),
        Cell::new(ix.anova.total_df),
        Cell::new(""),
        Cell::new(""),
        Cell::new(""),
        num(100.0, 2),
        Cell::new(""),
    ]);
    let notes: Vec<String> = ix
        .anova
        .notes
        .iter()
        .map(|n| format!("note: {n}"))
        .collect();
    format!(
        "{}{}",
        st.heading(&format!("ANOVA of index {}", ix.name)),
        st.table_with_notes(&t, &notes)
    )
}

fn balance_table(report: &AnalyzeReport, st: Style) -> String {
    let levels = report
        .balance
        .choices
        .iter()
        .map(|c| c.reduced_votes.len())
        .max()
        .unwrap_or(0);
    let mut header = vec!["Factor".to_string()];
    header.extend((1..=levels).map(|l| format!("votes level {l}")));
    header.extend(["Chosen", "Voters", "Decided by"].map(String::from));
    let mut t = st.table(header);
    for c in &report.balance.choices {
        let mut row = vec![Cell::new(if c.name != c.label {
            format!("{} {}", c.label, c.name)
        } else {
            c.label.clone()
        })];
        row.extend((0..levels).map(|l| {
            c.reduced_votes.get(l).map_or(Cell::new(""), |&v| {
                Cell::new(format!("{v}")).set_alignment(CellAlignment::Right)
            })
        }));
        row.push(Cell::new(format!("{}{}", c.label, c.level)));
        row.push(Cell::new(c.voters.join(", ")));
        row.push(Cell::new(c.decided.replace('_', " ")));
        t.add_row(row);
    }
    let weights: Vec<String> = report
        .indices
        .iter()
        .map(|i| format!("{}={}", i.name, i.weight))
        .collect();
    let steps: Vec<String> = report
        .sequence
        .steps
        .iter()
        .map(|s| match report.sequence.ordered_by.as_str() {
            "level_times" => format!("{} at {:.2} s", s.factors.join(", "), s.time),
            _ => format!("{} at level {}", s.factors.join(", "), s.time),
        })
        .collect();
    let notes = vec![
        format!("balanced levels {}", report.balance.notation),
        format!("switching sequence {}", report.sequence.notation),
        format!("  ({})", steps.join("; ")),
    ];
    format!(
        "{}{}",
        st.heading(&format!(
            "Comprehensive balance (weights {}; votes of the reduced schemes)",
            weights.join(", ")
        )),
        st.table_with_notes(&t, &notes)
    )
}

fn comparison_table(c: &Comparison, st: Style) -> String {
    let mut s = st.heading(&format!(
        "Published figures ({}): {} checked, {} reproduced, {} only with K rounded first, {} known errors of the study, {} unexplained",
        c.source, c.checked, c.matching, c.rounding, c.known_errors, c.differs
    ));
    if c.flagged.is_empty() {
        return s;
    }
    let mut t = st.table(
        [
            "Table",
            "Index",
            "Figure",
            "Published",
            "Computed",
            "Status",
            "Note",
        ]
        .map(String::from)
        .to_vec(),
    );
    let mut notes: Vec<String> = Vec::new();
    let d = c.decimals as usize;
    let fig = |f: &Figure| match f {
        Figure::Number(x) => num(*x, d),
        Figure::Text(s) => Cell::new(s),
    };
    for f in &c.flagged {
        let note = match &f.explanation {
            Some(e) => match notes.iter().position(|n| n == e) {
                Some(i) => format!("[{}]", i + 1),
                None => {
                    notes.push(e.clone());
                    format!("[{}]", notes.len())
                }
            },
            None => String::new(),
        };
        t.add_row(vec![
            Cell::new(&f.table),
            Cell::new(&f.index),
            Cell::new(&f.figure),
            fig(&f.published),
            fig(&f.computed),
            Cell::new(match f.status {
                Status::Match => "match",
                Status::Rounding => "rounding",
                Status::KnownError => "study's error",
                Status::Differs => "DIFFERS",
            }),
            Cell::new(note),
        ]);
    }
    let notes: Vec<String> = notes
        .iter()
        .enumerate()
        .map(|(i, n)| format!("[{}] {n}", i + 1))
        .collect();
    s.push_str(&st.table_with_notes(&t, &notes));
    s
}
