//! Text and Markdown rendering of a [`RunReport`].

use comfy_table::Cell;
use hmcvt_doe::Goal;
use serde_json::Value;

use super::{maybe, num};
use crate::contract::run::{Pair, RunReport};
use crate::render::table::{self, Style};

fn value(v: &Value, d: usize) -> Cell {
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| Cell::new(n), |x| num(x, d)),
        Value::Array(a) => Cell::new(format!(
            "[{}]",
            a.iter()
                .map(|x| x.as_f64().map_or("—".into(), |x| format!("{x:.d$}")))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        Value::String(s) => Cell::new(s),
        Value::Null => Cell::new("—"),
        other => Cell::new(other.to_string()),
    }
}

/// The report of one design.
pub fn render(r: &RunReport, st: Style) -> String {
    let d = &r.design;
    let mut out = String::new();
    if st == Style::Markdown {
        out.push_str(&format!("### {}\n\n", d.title));
    } else {
        out.push_str(&format!("{}\n", d.title));
    }
    let c = &d.condition;
    out.push_str(
        &st.table_with_notes(
            &st.table(vec![
                "Shift".into(),
                "Engine".into(),
                "Load".into(),
                "Main pressure".into(),
                "Valve flow".into(),
            ])
            .add_row(vec![
                format!("{} → {}", d.shift.from, d.shift.to),
                format!("{} r/min", c.engine_speed_rpm),
                format!("{} N·m", c.load_torque_nm),
                format!("{} bar", c.main_pressure_bar),
                format!("{} L/min", c.speed_valve_flow_l_min),
            ])
            .clone(),
            &[],
        ),
    );
    out.push('\n');
    let noise = super::noise::noise_table(r, st);
    if !noise.is_empty() {
        out.push_str(&noise);
        out.push('\n');
    }
    out.push_str(&runs_table(r, st));
    // On a terminal the warnings go to stderr (the command prints them); a
    // Markdown report is a document and keeps them.
    if st == Style::Markdown && !r.warnings.is_empty() {
        out.push('\n');
        let w: Vec<String> = r.warnings.iter().map(|w| format!("warning: {w}")).collect();
        for line in w {
            out.push_str(&line);
            out.push_str(if st == Style::Markdown { "  \n" } else { "\n" });
        }
    }
    if let Some(a) = &r.analysis {
        out.push('\n');
        out.push_str(&table::analyze::render(a, st));
    }
    if let Some(c) = &r.confirmation {
        out.push('\n');
        let mut t = st.table(
            [
                "Index",
                "Predicted",
                "Simulated",
                "Best of the runs",
                "Taguchi prediction [95 % interval]",
                "Verdict",
            ]
            .map(String::from)
            .to_vec(),
        );
        let mut warnings = Vec::new();
        for ix in &c.indices {
            let (interval, verdict) = match &ix.verdict {
                Some(v) => (
                    match v.interval {
                        Some(i) => format!(
                            "{:.4} [{:.4}, {:.4}]",
                            v.predicted + 0.0,
                            i[0] + 0.0,
                            i[1] + 0.0
                        ),
                        None => format!("{:.4} (no interval)", v.predicted + 0.0),
                    },
                    v.verdict.replace('_', " "),
                ),
                None => ("—".into(), "—".into()),
            };
            t.add_row(vec![
                Cell::new(&ix.name),
                num(ix.predicted, 4),
                maybe(ix.simulated, 4),
                maybe(ix.best_of_runs, 4),
                Cell::new(interval),
                Cell::new(verdict),
            ]);
            if let Some(v) = &ix.verdict {
                warnings.extend(
                    v.warnings
                        .iter()
                        .map(|w| format!("warning: {}: {w}", ix.name)),
                );
            }
        }
        let mut notes = vec![format!(
            "commands: {}",
            c.commands
                .iter()
                .map(|c| format!("{} {:.2} s", c.clutch, c.time_s))
                .collect::<Vec<_>>()
                .join(", ")
        )];
        notes.push(
            "Predicted: the additive model over every factor (the study's); the interval is \
             around Taguchi's prediction from the factors the ANOVA keeps (docs/taguchi.md)"
                .into(),
        );
        if let Some(n) = c
            .indices
            .first()
            .map(|ix| ix.replicates.len())
            .filter(|&n| n > 0)
        {
            notes.push(format!(
                "with noise: Simulated is the mean over the {n} noise conditions, and the verdict takes the {n} values as replicates"
            ));
        }
        notes.extend(warnings);
        if let Some(e) = &c.error {
            notes.push(format!("the confirmation run failed: {e}"));
        }
        out.push_str(&st.heading(&format!("Confirmation run {} ({})", c.levels, c.sequence)));
        out.push_str(&st.table_with_notes(&t, &notes));
    }
    if let Some(p) = &r.published {
        out.push('\n');
        out.push_str(&published(p, st));
    }
    out
}

/// A column heading with its unit: two lines on a terminal (the table stays
/// narrow), one in Markdown.
fn head(name: &str, unit: &str, st: Style) -> String {
    match (st, unit.trim()) {
        (_, "") => name.to_string(),
        (Style::Terminal, u) => format!("{name}\n{u}"),
        (Style::Markdown, u) => format!("{name} {u}"),
    }
}

fn runs_table(r: &RunReport, st: Style) -> String {
    let d = &r.design;
    let mut header = vec!["Run".to_string()];
    header.extend(d.factors.iter().map(|f| head(&f.label, "(s)", st)));
    header.extend(
        d.indices
            .iter()
            .map(|i| head(&i.name, crate::render::units::unit(i.quantity), st)),
    );
    header.extend([
        head("Shift", "(s)", st),
        head("Min speed", "(r/min)", st),
        head("Max torque", "(N·m)", st),
        "Score".to_string(),
        "Status".to_string(),
    ]);
    let mut t = st.table(header);
    let mut failures = Vec::new();
    for (k, run) in r.runs.iter().enumerate() {
        let mut row = vec![Cell::new(run.run)];
        // A factor's command time is that of its clutches in this run.
        for f in &d.factors {
            let t = run
                .commands
                .iter()
                .find(|c| f.clutches.contains(&c.clutch))
                .map(|c| c.time_s);
            row.push(maybe(t, 2));
        }
        row.extend(run.responses.iter().map(|v| maybe(*v, 4)));
        let f = run.figures.as_ref();
        row.push(maybe(f.and_then(|f| f.indices.shift_time_s), 3));
        row.push(maybe(f.map(|f| f.indices.min_output_speed_rpm), 1));
        row.push(maybe(f.map(|f| f.indices.max_output_torque_nm), 1));
        row.push(maybe(r.ranking.score[k], 1));
        row.push(Cell::new(match &run.error {
            Some(e) => {
                failures.push(format!("run {} failed: {e}", run.run));
                "failed"
            }
            None => "ok",
        }));
        t.add_row(row);
    }
    let factors: Vec<String> = d
        .factors
        .iter()
        .map(|f| {
            let clutches = f.clutches.join(", ");
            if f.name == clutches {
                format!("{} = {}", f.label, f.name)
            } else {
                format!("{} = {} ({clutches})", f.label, f.name)
            }
        })
        .collect();
    let mut notes = vec![format!(
        "factor columns: command time, s — {}",
        factors.join("; ")
    )];
    for i in &d.indices {
        let quantity = serde_json::to_value(i.quantity)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        let goal = match i.goal {
            Goal::SmallerIsBetter => "smaller-is-better".to_string(),
            Goal::LargerIsBetter => "larger-is-better".to_string(),
            Goal::NominalIsBest { target } => format!("nominal-is-best {target}"),
        };
        notes.push(format!(
            "index {} = {quantity}: {goal}, weight {}",
            i.name, i.weight
        ));
    }
    notes.extend(failures);
    if let Some(b) = r.ranking.best_run {
        notes.push(format!("best run by weighted index ranks: {b}"));
    }
    format!("{}{}", st.heading("Runs"), st.table_with_notes(&t, &notes))
}

fn pairs_table(pairs: &[Pair], st: Style, with_run: bool) -> String {
    let mut header = Vec::new();
    if with_run {
        header.push("Run".to_string());
    }
    header.extend(["Index", "Figure", "Study", "This model"].map(String::from));
    let mut t = st.table(header);
    for p in pairs {
        let mut row = Vec::new();
        if with_run {
            row.push(Cell::new(p.run.map_or(String::new(), |r| r.to_string())));
        }
        row.push(Cell::new(p.index.clone().unwrap_or_default()));
        row.push(Cell::new(&p.figure));
        row.push(value(&p.study, 2));
        row.push(value(&p.model, 2));
        t.add_row(row);
    }
    st.table_with_notes(&t, &[])
}

fn published(p: &crate::contract::run::SideBySide, st: Style) -> String {
    let mut out = st.heading(&format!("Beside the study ({})", p.source));
    let mut lines = Vec::new();
    if let Some(s) = &p.sequence {
        lines.push(format!(
            "switching sequence: study {}, this model {} — {}",
            s.study,
            s.model,
            if s.agree { "agree" } else { "differ" }
        ));
    }
    if let Some(b) = &p.best_run {
        lines.push(format!(
            "best run: study {}, this model {} — {}",
            b.study,
            b.model.map_or("none".into(), |m| m.to_string()),
            if b.agree { "agree" } else { "differ" }
        ));
    }
    for n in &p.notes {
        lines.push(format!("study: {n}"));
    }
    for l in &lines {
        out.push_str(l);
        out.push_str(if st == Style::Markdown { "  \n" } else { "\n" });
    }
    if !p.responses.is_empty() {
        out.push('\n');
        out.push_str(&st.heading("Responses per run"));
        out.push_str(&pairs_table(&p.responses, st, true));
    }
    if !p.run_figures.is_empty() {
        out.push('\n');
        out.push_str(&st.heading("Figures per run"));
        out.push_str(&pairs_table(&p.run_figures, st, true));
    }
    if !p.analysis.is_empty() {
        out.push('\n');
        out.push_str(&st.heading("Range analysis"));
        out.push_str(&pairs_table(&p.analysis, st, false));
    } else if p.analysis_unmatched {
        out.push_str(
            "the study's range analysis has no counterpart: this design was not analysed\n",
        );
    }
    out
}
