//! A [`RunReport`] as HTML: the page of `hmcvt run DESIGN --html FILE`, and
//! one design's section of `reports/index.html`.

use serde_json::Value;

use super::{Cell, Page, Table, num, opt, verdict};
use crate::contract::run::{Pair, RunReport};
use crate::input::design::Quantity;

/// A plot of the report, as written beside it.
#[derive(Debug, Clone)]
pub struct Plot {
    /// What it shows, under the figure.
    pub caption: String,
    /// What a screen reader says of it.
    pub alt: String,
    /// The SVG text.
    pub svg: String,
}

/// The plots of one design.
#[derive(Debug, Clone, Default)]
pub struct Plots {
    /// Main effects of the analysed indices.
    pub effects: Option<String>,
    /// Main effects of the S/N ratios (a design with noise).
    pub sn_effects: Option<String>,
    /// The shift of the confirmation run.
    pub confirmation: Option<Plot>,
    /// The shifts of an explicit-run design, in run order.
    pub runs: Vec<Plot>,
}

pub use crate::render::units::unit;

fn index_unit(r: &RunReport, name: &str) -> String {
    r.design
        .indices
        .iter()
        .find(|i| i.name == name)
        .map_or(String::new(), |i| unit(i.quantity).to_string())
}

fn quantity_name(q: Quantity) -> String {
    serde_json::to_value(q)
        .ok()
        .and_then(|v| v.as_str().map(|s| s.replace('_', " ")))
        .unwrap_or_default()
}

/// A figure of the side-by-side tables as text.
pub fn value(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), |x| num(x, 2)),
        Value::Array(a) => format!(
            "[{}]",
            a.iter()
                .map(|x| x.as_f64().map_or("—".into(), |x| num(x, 2)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Value::String(s) => s.clone(),
        Value::Null => "—".into(),
        other => other.to_string(),
    }
}

fn value_cell(v: &Value) -> Cell {
    match v {
        Value::String(s) => Cell::code(s),
        other => Cell::num(value(other)),
    }
}

fn condition_table(r: &RunReport) -> Table {
    let d = &r.design;
    let c = &d.condition;
    let mut t = Table::new(
        "Operating condition",
        [
            "Shift",
            "Engine (r/min)",
            "Load (N·m)",
            "Main pressure (bar)",
            "Valve flow (L/min)",
        ]
        .map(String::from)
        .to_vec(),
    );
    t.rows.push(vec![
        Cell::text(format!("{} → {}", d.shift.from, d.shift.to)),
        Cell::num(c.engine_speed_rpm.to_string()),
        Cell::num(c.load_torque_nm.to_string()),
        Cell::num(c.main_pressure_bar.to_string()),
        Cell::num(c.speed_valve_flow_l_min.to_string()),
    ]);
    t
}

fn runs_table(r: &RunReport) -> Table {
    let d = &r.design;
    let mut head = vec!["Run".to_string()];
    head.extend(
        d.factors
            .iter()
            .map(|f| format!("{} {} (s)", f.label, f.name)),
    );
    head.extend(
        d.indices
            .iter()
            .map(|i| format!("{}{}", i.name, unit(i.quantity))),
    );
    head.extend(
        [
            "Shift time (s)",
            "Min speed (r/min)",
            "Max torque (N·m)",
            "Score (rank sum)",
            "Status",
        ]
        .map(String::from),
    );
    let mut t = Table::new(
        "Runs: each factor column gives its clutches' command time",
        head,
    );
    for (k, run) in r.runs.iter().enumerate() {
        let mut row = vec![Cell::num(run.run.to_string())];
        for (f, &l) in d.factors.iter().zip(&run.levels) {
            row.push(Cell::num(
                f.level_times_s
                    .get(l.wrapping_sub(1))
                    .map_or("—".into(), |t| num(*t, 2)),
            ));
        }
        row.extend(run.responses.iter().map(|v| Cell::num(opt(*v, 4))));
        let f = run.figures.as_ref();
        row.push(Cell::num(opt(f.and_then(|f| f.indices.shift_time_s), 3)));
        row.push(Cell::num(opt(f.map(|f| f.indices.min_output_speed_rpm), 1)));
        row.push(Cell::num(opt(f.map(|f| f.indices.max_output_torque_nm), 1)));
        row.push(Cell::num(opt(r.ranking.score.get(k).copied().flatten(), 1)));
        row.push(Cell::text(match &run.error {
            Some(e) => format!("failed: {e}"),
            None => "ok".into(),
        }));
        t.rows.push(row);
    }
    let names: Vec<String> = d
        .indices
        .iter()
        .map(|i| {
            format!(
                "{} = {}{} (weight {})",
                i.name,
                quantity_name(i.quantity),
                unit(i.quantity),
                i.weight
            )
        })
        .collect();
    t.notes.push(format!("Indices: {}.", names.join("; ")));
    if let Some(b) = r.ranking.best_run {
        t.notes.push(format!(
            "Best run by the weighted index ranks (the smallest score): {b}."
        ));
    }
    t
}

fn responses_table(r: &RunReport, p: &[Pair], source: &str) -> Table {
    let names: Vec<&str> = r.design.indices.iter().map(|i| i.name.as_str()).collect();
    let mut head = vec!["Run".to_string()];
    for n in &names {
        let u = index_unit(r, n);
        head.push(format!("{n}{u}, study"));
        head.push(format!("{n}{u}, this model"));
    }
    let mut t = Table::new(
        format!("Responses per run: the study ({source}) and this model"),
        head,
    );
    for rec in &r.runs {
        let mut row = vec![Cell::num(rec.run.to_string())];
        for n in &names {
            match p
                .iter()
                .find(|x| x.run == Some(rec.run) && x.index.as_deref() == Some(*n))
            {
                Some(x) => {
                    row.push(value_cell(&x.study));
                    row.push(value_cell(&x.model));
                }
                None => row.extend([Cell::num("—"), Cell::num("—")]),
            }
        }
        t.rows.push(row);
    }
    t
}

fn pairs_table(caption: String, pairs: &[Pair]) -> Table {
    let mut t = Table::new(
        caption,
        ["Run", "Index", "Figure", "Study", "This model"]
            .map(String::from)
            .to_vec(),
    );
    for x in pairs {
        t.rows.push(vec![
            Cell::num(x.run.map_or(String::new(), |r| r.to_string())),
            Cell::text(x.index.clone().unwrap_or_default()),
            Cell::text(x.figure.replace('_', " ")),
            value_cell(&x.study),
            value_cell(&x.model),
        ]);
    }
    t
}

/// The study's range analysis beside this model's, one table per index.
fn analysis_tables(r: &RunReport, pairs: &[Pair], source: &str) -> Vec<Table> {
    let mut names: Vec<&str> = Vec::new();
    for x in pairs {
        if let Some(n) = x.index.as_deref()
            && !names.contains(&n)
        {
            names.push(n);
        }
    }
    names
        .into_iter()
        .map(|n| {
            let of: Vec<&Pair> = pairs
                .iter()
                .filter(|x| x.index.as_deref() == Some(n))
                .collect();
            let mut t = Table::new(
                format!("Index {n}{}: {source} beside this model", index_unit(r, n)),
                ["Figure", "Study", "This model"].map(String::from).to_vec(),
            );
            for (f, s, m) in crate::render::markdown::analysis_rows(&of) {
                let cell = |v: String| {
                    if f.contains("scheme") {
                        Cell::code(v.trim_matches('`'))
                    } else {
                        Cell::num(v)
                    }
                };
                t.rows.push(vec![Cell::text(f.clone()), cell(s), cell(m)]);
            }
            t
        })
        .collect()
}

/// One design's report into `p`, under a heading of `level` (3 for a
/// section of `reports/index.html`).
pub fn render(p: &mut Page, r: &RunReport, plots: &Plots, level: u8) {
    let sub = level + 1;
    p.table(&condition_table(r));
    super::taguchi::noise(p, r);
    for w in &r.warnings {
        p.para_class("warn", &format!("warning: {w}"));
    }
    if let Some(pb) = &r.published {
        p.heading(level, &format!("Beside the study ({})", pb.source));
        if let Some(s) = &pb.sequence {
            p.para_verdict(
                &format!(
                    "Switching sequence: the study {}, this model {}{}:",
                    s.study,
                    s.model,
                    s.model_schedule
                        .as_ref()
                        .map_or(String::new(), |x| format!(" (schedule {x})"))
                ),
                s.agree,
            );
        }
        if let Some(b) = &pb.best_run {
            p.para_verdict(
                &format!(
                    "Best run: the study {}, this model {}:",
                    b.study,
                    b.model.map_or("—".into(), |m| m.to_string())
                ),
                b.agree,
            );
        }
        p.list(
            &pb.notes
                .iter()
                .map(|n| format!("The study: {n}"))
                .collect::<Vec<_>>(),
        );
        if !pb.responses.is_empty() {
            p.table(&responses_table(r, &pb.responses, &pb.source));
        }
        if !pb.run_figures.is_empty() {
            p.table(&pairs_table(
                format!("Figures per run: the study ({}) and this model", pb.source),
                &pb.run_figures,
            ));
        }
        if !pb.analysis.is_empty() {
            p.raw("<div class=\"grid2\">\n");
            for t in analysis_tables(r, &pb.analysis, &pb.source) {
                p.raw("<div>\n");
                p.table(&t);
                p.raw("</div>\n");
            }
            p.raw("</div>\n");
        }
    }
    p.heading(level, "Runs");
    p.table(&runs_table(r));
    for plot in &plots.runs {
        p.figure(&plot.svg, &plot.caption, &plot.alt);
    }
    if let Some(a) = &r.analysis {
        p.heading(level, "Analysis of this model's runs");
        super::analysis::render(p, a, &|n| index_unit(r, n), plots.effects.as_deref(), sub);
        super::taguchi::replicated(p, a, plots.sn_effects.as_deref());
    }
    if let Some(c) = &r.confirmation {
        p.heading(
            level,
            &format!("Confirmation run {} (sequence {})", c.levels, c.sequence),
        );
        let mut header: Vec<String> = ["Index", "Predicted", "Simulated", "Best of the runs"]
            .map(String::from)
            .to_vec();
        header.extend(verdict::HEADER.map(String::from));
        let mut t = Table::new(
            "The balanced levels: predicted by the additive model, and simulated",
            header,
        );
        let mut warnings = Vec::new();
        for ix in &c.indices {
            let u = index_unit(r, &ix.name);
            let mut row = vec![
                Cell::text(format!("{}{u}", ix.name)),
                Cell::num(num(ix.predicted, 4)),
                Cell::num(opt(ix.simulated, 4)),
                Cell::num(opt(ix.best_of_runs, 4)),
            ];
            row.extend(verdict::cells(ix.verdict.as_ref()));
            t.rows.push(row);
            warnings.extend(verdict::warnings(&ix.name, ix.verdict.as_ref()));
        }
        t.notes.push(verdict::NOTE.into());
        t.notes.extend(warnings);
        t.notes.push(format!(
            "Commands: {}.",
            c.commands
                .iter()
                .map(|c| format!("{} at {} s", c.clutch, num(c.time_s, 2)))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        if let Some(e) = &c.error {
            t.notes.push(format!("The confirmation run failed: {e}"));
        }
        p.table(&t);
        if let Some(plot) = &plots.confirmation {
            p.figure(&plot.svg, &plot.caption, &plot.alt);
        }
    }
}

/// The page of `hmcvt run DESIGN --html FILE`.
pub fn page(r: &RunReport, plots: &Plots) -> String {
    let mut p = Page::new();
    render(&mut p, r, plots, 2);
    let lead = format!(
        "hmcvt run: design {} ({} runs{}).",
        r.design.name,
        r.runs.len(),
        if r.analysis.is_some() {
            ", analysed"
        } else {
            ""
        }
    );
    p.finish(&r.design.title, &lead)
}
