//! Text of the Taguchi parts of an index (docs/taguchi.md): the prediction
//! at the balanced levels with its confidence interval, the verdict of
//! confirmation observations, the two-way tables of the interactions, and
//! the response tables of a replicated index.

use comfy_table::{Cell, CellAlignment};

use super::Style;
use super::num;
use crate::contract::analyze::{AnalyzeReport, IndexReport};
use crate::contract::taguchi::{PredictionRef, ResponseTableRef, VerdictRef};

/// Everything of this module for one index, empty when there is nothing.
pub fn index_extras(report: &AnalyzeReport, ix: &IndexReport, d: usize, st: Style) -> String {
    let mut out = String::new();
    if let Some(p) = &ix.prediction {
        out.push_str(&prediction_line(report, p, d));
        out.push('\n');
    }
    if let Some(v) = &ix.confirmation {
        out.push_str(&verdict_lines(v, d));
    }
    for t in &ix.two_way {
        let Some(x) = report
            .interactions
            .iter()
            .find(|x| x.label == t.interaction)
        else {
            continue;
        };
        let mut header = vec![format!("{} \\ {}", x.factors[0], x.factors[1])];
        header.extend(
            (1..=t.means.first().map_or(0, Vec::len)).map(|j| format!("{}{j}", x.factors[1])),
        );
        let mut table = st.table(header);
        for (i, row) in t.means.iter().enumerate() {
            let mut cells = vec![Cell::new(format!("{}{}", x.factors[0], i + 1))];
            cells.extend(row.iter().map(|&m| num(m, d)));
            table.add_row(cells);
        }
        out.push_str(&st.heading(&format!(
            "{}: mean {} at each level of {} and {} (columns {})",
            x.label,
            ix.name,
            x.factors[0],
            x.factors[1],
            x.columns
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )));
        out.push_str(&format!("{table}\n"));
    }
    if let Some(r) = &ix.replicated {
        out.push_str(&response_table(
            &format!("Response table for means of {}", ix.name),
            &r.means_table,
            d,
            st,
        ));
        out.push_str(&response_table(
            &format!(
                "Response table for S/N ratios of {} ({}, dB)",
                ix.name, r.sn
            ),
            &r.sn_table,
            d,
            st,
        ));
    }
    out
}

/// The per-run means and S/N ratios of the replicated indices (Minitab's
/// worksheet columns MEAN1 and SNRA1), empty when no index is replicated.
pub fn per_run_table(report: &AnalyzeReport, d: usize, st: Style) -> String {
    let reps: Vec<(&IndexReport, &crate::contract::taguchi::ReplicatedRef)> = report
        .indices
        .iter()
        .filter_map(|ix| ix.replicated.as_ref().map(|r| (ix, r)))
        .collect();
    let Some((_, first)) = reps.first() else {
        return String::new();
    };
    let mut header = vec!["Run".to_string()];
    for (ix, _) in &reps {
        header.push(format!("mean {}", ix.name));
        header.push(format!("S/N {}", ix.name));
    }
    let mut table = st.table(header);
    for run in 0..first.sn_ratios.len() {
        let mut cells = vec![Cell::new(run + 1)];
        for (ix, r) in &reps {
            cells.push(ix.responses.get(run).map_or(Cell::new("—"), |&m| num(m, d)));
            cells.push(r.sn_ratios.get(run).map_or(Cell::new("—"), |&x| num(x, 2)));
        }
        table.add_row(cells);
    }
    let n: Vec<usize> = reps
        .iter()
        .flat_map(|(_, r)| r.replicates.iter().map(Vec::len))
        .collect();
    let n = match (n.iter().min(), n.iter().max()) {
        (Some(a), Some(b)) if a == b => a.to_string(),
        (Some(a), Some(b)) => format!("{a} to {b}"),
        _ => "0".into(),
    };
    format!(
        "{}{table}\n",
        st.heading(&format!(
            "Per-run means and S/N ratios (dB) of {n} replicates per run"
        ))
    )
}

/// `prediction at A3B3C2: 12.3456 ± 2.3456 (95 % CI, …)`.
fn prediction_line(report: &AnalyzeReport, p: &PredictionRef, d: usize) -> String {
    let levels = report.balance.notation.clone();
    let terms: Vec<&str> = p.terms.iter().map(|t| t.label.as_str()).collect();
    let model = if terms.is_empty() {
        "the grand mean".to_string()
    } else {
        terms.join(" + ")
    };
    let pooled = if p.left_out.is_empty() {
        String::new()
    } else {
        format!("; pooled, left out: {}", p.left_out.join(", "))
    };
    match (p.interval, p.error_df, p.error_ms, p.f_critical) {
        (Some(iv), Some(df), Some(ms), Some(f)) => format!(
            "prediction at {levels}: {:.d$} ± {:.d$} ({:.0} % CI [{:.d$}, {:.d$}]; model {model}; \
             V_e = {}, ν_e = {df}, F = {:.3}, n_eff = {:.3}{pooled})",
            p.mean + 0.0,
            (iv[1] - p.mean) + 0.0,
            (1.0 - p.alpha) * 100.0,
            iv[0] + 0.0,
            iv[1] + 0.0,
            significant(ms),
            f,
            p.n_eff
        ),
        _ => format!(
            "prediction at {levels}: {:.d$} (model {model}{pooled}); {}",
            p.mean + 0.0,
            p.no_interval.as_deref().unwrap_or("no interval")
        ),
    }
}

fn significant(x: f64) -> String {
    format!("{x:.4}")
}

fn verdict_lines(v: &VerdictRef, d: usize) -> String {
    let mut s = match v.interval {
        Some(iv) => format!(
            "confirmation: observed {:.d$} (mean of {}) against [{:.d$}, {:.d$}]: {}\n",
            v.observed + 0.0,
            v.replicates,
            iv[0] + 0.0,
            iv[1] + 0.0,
            v.verdict.replace('_', " ")
        ),
        None => format!(
            "confirmation: observed {:.d$} (mean of {}): no verdict without an interval\n",
            v.observed + 0.0,
            v.replicates
        ),
    };
    for w in &v.warnings {
        s.push_str(&format!("warning: {w}\n"));
    }
    s
}

/// Minitab's layout: a row per level, then Delta and Rank; a column per
/// factor.
fn response_table(title: &str, t: &ResponseTableRef, d: usize, st: Style) -> String {
    let mut header = vec!["Level".to_string()];
    header.extend(t.rows.iter().map(|r| r.label.clone()));
    let mut table = st.table(header);
    let levels = t
        .rows
        .iter()
        .map(|r| r.level_means.len())
        .max()
        .unwrap_or(0);
    for l in 0..levels {
        let mut cells = vec![Cell::new(l + 1)];
        cells.extend(
            t.rows
                .iter()
                .map(|r| r.level_means.get(l).map_or(Cell::new(""), |&m| num(m, d))),
        );
        table.add_row(cells);
    }
    let mut delta = vec![Cell::new("Delta")];
    delta.extend(t.rows.iter().map(|r| num(r.delta, d)));
    table.add_row(delta);
    let mut rank = vec![Cell::new("Rank")];
    rank.extend(
        t.rows
            .iter()
            .map(|r| Cell::new(r.rank).set_alignment(CellAlignment::Right)),
    );
    table.add_row(rank);
    format!("{}{table}\n", st.heading(&format!("{title}, {}", t.goal)))
}
