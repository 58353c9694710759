//! `reports/README.md`: this model beside the study, point by point.
//!
//! Three parts. First what is reproduced exactly: the range analysis of the
//! study's own published responses (Tables 3–6) and the comprehensive
//! balance of its own published schemes (Tables 3–6, 9, 10). Then every
//! design simulated with this model, its figures beside the study's, and the
//! conclusions compared. Last the study's own errors.

use std::fmt::Write as _;

use hmcvt_doe::balance::{Factor, WeightedIndex, comprehensive_balance, parse_scheme};
use hmcvt_doe::switching_sequence;
use serde_json::Value;

use crate::design::Loaded;
use crate::published::Status;
use crate::reproduce::Done;
use crate::run_report::{Pair, RunReport};
use crate::sequence_match;

fn f2(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x:.2}")
}

fn value(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), f2),
        Value::Array(a) => format!(
            "[{}]",
            a.iter()
                .map(|x| x.as_f64().map_or("—".into(), f2))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Value::String(s) => format!("`{s}`"),
        Value::Null => "—".into(),
        other => other.to_string(),
    }
}

fn yes_no(agree: bool) -> &'static str {
    if agree { "**agree**" } else { "**differ**" }
}

/// One row of the conclusions table.
pub struct Conclusion {
    /// Which table and which conclusion.
    pub question: String,
    /// The study's (Markdown: a sequence in backticks).
    pub study: String,
    /// The model's.
    pub model: String,
    /// Whether they agree.
    pub agree: bool,
}

/// Every conclusion `reports/README.md` and `reports/index.html` compare.
pub struct Conclusions {
    /// This model (the calibrated one) against the study.
    pub model: Vec<Conclusion>,
    /// The uncalibrated reference against the study, the same questions.
    pub reference: Vec<Conclusion>,
    /// The study's conclusions recomputed from its own published figures.
    pub own: Vec<Conclusion>,
    /// The study's own errors, one Markdown line each.
    pub errors: Vec<String>,
}

/// The conclusions of the finished designs.
pub fn conclusions(done: &[Done]) -> anyhow::Result<Conclusions> {
    let mut c = Conclusions {
        model: Vec::new(),
        reference: Vec::new(),
        own: Vec::new(),
        errors: Vec::new(),
    };
    let mut errors = String::new();
    for d in done {
        if let Done::Runs(loaded, run, beside) = d {
            c.reference.extend(conclusions_of(&beside.reference));
            c.model.extend(conclusions_of(&run.report));
            if loaded.published_responses.is_some() || loaded.published_analysis.is_some() {
                exact_section(loaded, &mut errors, &mut c.own)?;
            }
            errors.push_str(&study_errors(loaded));
        }
    }
    c.errors = errors
        .lines()
        .map(|l| l.strip_prefix("- ").unwrap_or(l).to_string())
        .collect();
    Ok(c)
}

/// The conclusions a report compares with the study: its switching
/// sequence and its best run.
fn conclusions_of(r: &RunReport) -> Vec<Conclusion> {
    let mut out = Vec::new();
    let Some(p) = &r.published else {
        return out;
    };
    let source = &p.source;
    if let Some(seq) = &p.sequence {
        out.push(Conclusion {
            question: format!("{source}: switching sequence"),
            study: format!("`{}`", seq.study),
            model: seq
                .model_schedule
                .clone()
                .unwrap_or_else(|| format!("`{}`", seq.model)),
            agree: seq.agree,
        });
    }
    if let Some(b) = &p.best_run {
        out.push(Conclusion {
            question: format!("{source}: best run"),
            study: b.study.to_string(),
            model: b.model.map_or("—".into(), |m| m.to_string()),
            agree: b.agree,
        });
    }
    out
}

/// The conclusions of two models side by side (same questions, in order).
fn two_model_table(first: &str, a: &[Conclusion], second: &str, b: &[Conclusion]) -> String {
    let mut s =
        format!("| Question | Study | {first} | | {second} | |\n|---|---|---|---|---|---|\n");
    for (x, y) in a.iter().zip(b) {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            x.question,
            x.study,
            x.model,
            yes_no(x.agree),
            y.model,
            yes_no(y.agree)
        );
    }
    s
}

/// A Markdown table of conclusions, the study's beside `other`.
fn conclusions_table(other: &str, rows: &[Conclusion]) -> String {
    let mut s = format!("| Question | Study | {other} | |\n|---|---|---|---|\n");
    for c in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            c.question,
            c.study,
            c.model,
            yes_no(c.agree)
        );
    }
    s
}

/// Renders the README from the finished designs; `files` are the report
/// files written beside it.
pub fn render(done: &[Done], files: &[String]) -> anyhow::Result<String> {
    let mut out = String::new();
    let mut conclusions: Vec<Conclusion> = Vec::new();
    let mut own: Vec<Conclusion> = Vec::new();
    let mut ref_conclusions: Vec<Conclusion> = Vec::new();
    let mut body = String::new();
    let mut exact = String::new();
    let mut errors = String::new();
    for d in done {
        match d {
            Done::Runs(loaded, run, beside) => {
                ref_conclusions.extend(conclusions_of(&beside.reference));
                if loaded.published_responses.is_some() || loaded.published_analysis.is_some() {
                    exact.push_str(&exact_section(loaded, &mut errors, &mut own)?);
                }
                body.push_str(&design_section(
                    loaded,
                    &run.report,
                    files,
                    &mut conclusions,
                ));
                errors.push_str(&study_errors(loaded));
            }
            Done::Continuous(loaded, c) => {
                let name = &loaded.design.name;
                writeln!(body, "## {}\n", loaded.design.title)?;
                writeln!(
                    body,
                    "Files: [`{name}.md`]({name}.md), [`{name}.json`]({name}.json), [`{name}.svg`]({name}.svg).\n"
                )?;
                body.push_str(&crate::continuous_table::render(
                    &c.report,
                    crate::table::Style::Markdown,
                ));
                body.push('\n');
            }
        }
    }

    writeln!(out, "# This model beside the study\n")?;
    writeln!(
        out,
        "Generated by `hmcvt reproduce` from the designs compiled into the tool (`designs/`); do not edit, regenerate. \
The study simulated its HMCVT in SimulationX with parameters it does not publish; this model's parameters are chosen and documented in [`docs/model.md`](../docs/model.md). \
So its figures are not expected to equal the study's: what is compared is the conclusions, and the range analysis of the study's own published figures, which is reproduced exactly.\n"
    )?;
    writeln!(
        out,
        "The same report as one page, with its plots beside the tables: [`index.html`](index.html) (self-contained; open it in a browser).\n"
    )?;
    writeln!(out, "## Conclusions\n")?;
    writeln!(
        out,
        "\"This model\" is the calibrated transmission [`designs/hmcvt-calibrated.json`](../designs/hmcvt-calibrated.json) (`hmcvt calibrate designs/calibration/all.json`, [docs/calibrate.md](../docs/calibrate.md)); the uncalibrated reference (`designs/hmcvt-reference.json`) stands beside it, its reports in [`reference/`](reference/).\n"
    )?;
    out.push_str(&two_model_table(
        "This model (calibrated)",
        &conclusions,
        "Reference (uncalibrated)",
        &ref_conclusions,
    ));
    let agree = conclusions.iter().filter(|c| c.agree).count();
    let ref_agree = ref_conclusions.iter().filter(|c| c.agree).count();
    writeln!(
        out,
        "\n{agree} of {} conclusions agree on the calibrated model, {ref_agree} of {} on the reference. A sequence agrees when the model's whole schedule (its confirmation run, fixed clutches included) follows the study's order; a best run agrees when the weighted index ranks pick the same run.\n",
        conclusions.len(),
        ref_conclusions.len()
    )?;
    out.push_str(&calibration_section(done)?);
    writeln!(
        out,
        "Do the study's conclusions follow from its own published figures, under this tool's range analysis and balance (weights 1, 2, 3, 3)?\n"
    )?;
    out.push_str(&conclusions_table("Recomputed", &own));
    writeln!(
        out,
        "\nWhere this model's figures differ from the study's, [`docs/model.md`](../docs/model.md) (§12, and §14 for the calibration: what it reaches and why indices III and IV stay apart) says which modelling choices drive the difference.\n"
    )?;
    writeln!(
        out,
        "## Reproduced exactly: the study's range analysis of its own figures\n"
    )?;
    out.push_str(&exact);
    out.push_str(&body);
    writeln!(out, "## The study's own errors\n")?;
    writeln!(
        out,
        "Found by recomputing the study's tables from its printed figures (`docs/analyze.md`); the corrected values are this tool's.\n"
    )?;
    out.push_str(&errors);
    Ok(out)
}

/// Range analysis of the published responses and balance of the published
/// schemes.
fn exact_section(
    loaded: &Loaded,
    errors: &mut String,
    own: &mut Vec<Conclusion>,
) -> anyhow::Result<String> {
    let mut s = String::new();
    let p = loaded.design.published.as_ref();
    let source = p.map_or("", |p| p.source.as_str());
    if let (Some(resp), Some(pubd)) = (&loaded.published_responses, &loaded.published_analysis) {
        writeln!(
            s,
            "### {source}: range analysis of the published responses\n"
        )?;
        let mut rows = Vec::new();
        for round in [None, Some(pubd.decimals)] {
            let mut req = crate::run::request(loaded, resp.clone());
            req.options.round_k = round;
            req.published = Some((pubd.clone(), source.to_string()));
            let a = crate::analyze::run(&req)?;
            let c = a.comparison.as_ref().expect("published figures were given");
            rows.push((round, a.clone(), c.clone()));
        }
        writeln!(
            s,
            "| K | figures checked | equal | equal only with K rounded first | the study's errors | unexplained |"
        )?;
        writeln!(s, "|---|---|---|---|---|---|")?;
        for (round, _, c) in &rows {
            writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} |",
                round.map_or("exact".into(), |d| format!("rounded to {d} decimals first")),
                c.checked,
                c.matching,
                c.rounding,
                c.known_errors,
                c.differs
            )?;
        }
        let (_, a, c) = rows.last().expect("two rows");
        writeln!(
            s,
            "\n| Index | Scheme (study) | Scheme (recomputed) | Reduced (study) | Reduced (recomputed) |"
        )?;
        writeln!(s, "|---|---|---|---|---|")?;
        for ix in &pubd.indices {
            let m = a.indices.iter().find(|m| m.name == ix.name);
            writeln!(
                s,
                "| {} ({}) | {} | {} | {} | {} |",
                ix.name,
                ix.table,
                ix.scheme.as_deref().unwrap_or("—"),
                m.map_or("—", |m| m.scheme.as_str()),
                ix.reduced_scheme.as_deref().unwrap_or("—"),
                m.map_or("—", |m| m.reduced_scheme.as_str())
            )?;
        }
        let flagged: Vec<_> = c
            .flagged
            .iter()
            .filter(|f| f.status == Status::KnownError || f.status == Status::Differs)
            .collect();
        if !flagged.is_empty() {
            writeln!(
                s,
                "\nWith K rounded first every printed figure is reproduced except these, the study's errors:\n"
            )?;
            writeln!(s, "| Index | Table | Figure | Printed | Correct | Why |")?;
            writeln!(s, "|---|---|---|---|---|---|")?;
            let shown = |x: &crate::published::Figure| match x {
                crate::published::Figure::Number(v) => format!("{v:.*}", c.decimals as usize),
                crate::published::Figure::Text(t) => t.clone(),
            };
            for f in flagged {
                writeln!(
                    s,
                    "| {} | {} | {} | {} | {} | {} |",
                    f.index,
                    f.table,
                    f.figure,
                    shown(&f.published),
                    shown(&f.computed),
                    f.explanation.as_deref().unwrap_or("")
                )?;
            }
        }
        writeln!(
            s,
            "\nThe comprehensive balance of these recomputed schemes: `{}`, sequence `{}`.\n",
            a.balance.notation, a.sequence.notation
        )?;
        if let Some(study) = p.and_then(|p| p.sequence.as_deref()) {
            let levels: Vec<usize> = a.balance.choices.iter().map(|c| c.level).collect();
            let plan = loaded.plan_at(0, &levels)?;
            own.push(Conclusion {
                question: format!("{source}: switching sequence from the published responses"),
                study: format!("`{study}`"),
                model: sequence_match::schedule(&plan.commands),
                agree: sequence_match::agrees(loaded, study, &plan.commands),
            });
        }
    } else if let Some(pubd) = &loaded.published_analysis {
        writeln!(s, "### {source}: balance of the published schemes\n")?;
        writeln!(
            s,
            "The study prints no responses for this design, only R, the schemes and the intervals. The comprehensive balance of its published schemes (the same rule and weights as for this model's):\n"
        )?;
        s.push_str(&published_balance(loaded, pubd, errors, own)?);
    }
    Ok(s)
}

/// The balance and sequence of the study's own schemes.
fn published_balance(
    loaded: &Loaded,
    p: &crate::published::Published,
    errors: &mut String,
    own: &mut Vec<Conclusion>,
) -> anyhow::Result<String> {
    let d = &loaded.design;
    let factors: Vec<Factor> = d
        .factors
        .iter()
        .map(|f| Factor {
            label: f.label.clone(),
            name: f.name.clone(),
            levels: f.level_times_s.len(),
        })
        .collect();
    let mut indices = Vec::new();
    for spec in &d.indices {
        let Some(ix) = p.indices.iter().find(|i| i.name == spec.name) else {
            continue;
        };
        let (Some(full), Some(red)) = (&ix.scheme, &ix.reduced_scheme) else {
            continue;
        };
        // A blank column is no factor: it takes no vote.
        let keep = |v: Vec<hmcvt_doe::balance::Vote>| -> Vec<_> {
            v.into_iter()
                .filter(|v| factors.iter().any(|f| f.label == v.label))
                .collect()
        };
        indices.push(WeightedIndex {
            name: spec.name.clone(),
            weight: spec.weight,
            scheme: keep(parse_scheme(full)?),
            reduced: keep(parse_scheme(red)?),
        });
    }
    let b = comprehensive_balance(&factors, &indices)?;
    let times: Vec<Vec<f64>> = d.factors.iter().map(|f| f.level_times_s.clone()).collect();
    let seq = switching_sequence(&b, &times)?;
    let levels: Vec<usize> = b.choices.iter().map(|c| c.level).collect();
    let plan = loaded.plan_at(0, &levels)?;
    let mut s = format!(
        "| Index | Scheme | Reduced | Weight |\n|---|---|---|---|\n{}",
        indices
            .iter()
            .zip(&d.indices)
            .map(|(w, spec)| {
                let ix = p.indices.iter().find(|i| i.name == spec.name);
                format!(
                    "| {} | {} | {} | {} |\n",
                    w.name,
                    ix.and_then(|i| i.scheme.as_deref()).unwrap_or("—"),
                    ix.and_then(|i| i.reduced_scheme.as_deref()).unwrap_or("—"),
                    w.weight
                )
            })
            .collect::<String>()
    );
    let study = d.published.as_ref().and_then(|p| p.sequence.as_deref());
    write!(
        s,
        "\nBalance `{}`, sequence `{}`, schedule {}",
        b.notation(),
        seq.notation(),
        sequence_match::schedule(&plan.commands)
    )?;
    if let Some(study) = study {
        let ok = sequence_match::agrees(loaded, study, &plan.commands);
        own.push(Conclusion {
            question: format!(
                "{}: switching sequence from the published schemes",
                d.published.as_ref().map_or("", |p| p.source.as_str())
            ),
            study: format!("`{study}`"),
            model: sequence_match::schedule(&plan.commands),
            agree: ok,
        });
        if !ok {
            writeln!(
                errors,
                "- {}: the comprehensive balance of the study's own reduced schemes (weights {}) gives `{}`, schedule {}; the study's stated sequence `{study}` does not follow from them.",
                d.published.as_ref().map_or("", |p| p.source.as_str()),
                d.indices
                    .iter()
                    .map(|i| i.weight.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                b.notation(),
                sequence_match::schedule(&plan.commands)
            )?;
        }
        write!(
            s,
            "; the study's conclusion `{study}`: {}.",
            if ok { "reproduced" } else { "not reproduced" }
        )?;
    }
    s.push_str("\n\n");
    Ok(s)
}

/// Figure ids of the analysis pairs in display order, K rows joined.
pub(crate) fn analysis_rows(pairs: &[&Pair]) -> Vec<(String, String, String)> {
    let mut rows: Vec<(String, String, String)> = Vec::new();
    let mut k_rows: Vec<(String, Vec<String>, Vec<String>)> = Vec::new();
    for p in pairs {
        if let Some(rest) = p.figure.strip_prefix("k.") {
            let label = rest.split('.').next().unwrap_or(rest).to_string();
            match k_rows.iter_mut().find(|(l, _, _)| *l == label) {
                Some((_, s, m)) => {
                    s.push(value(&p.study));
                    m.push(value(&p.model));
                }
                None => k_rows.push((label, vec![value(&p.study)], vec![value(&p.model)])),
            }
        }
    }
    for p in pairs {
        if p.figure == "mean" {
            rows.push(("mean K̄".into(), value(&p.study), value(&p.model)));
        }
    }
    for (label, s, m) in k_rows {
        rows.push((
            format!("K1–K{} {label}", s.len()),
            s.join(" / "),
            m.join(" / "),
        ));
    }
    for p in pairs {
        let name = match p.figure.as_str() {
            f if f.starts_with("r.") => format!("R {}", &f[2..]),
            "scheme" => "scheme".into(),
            "reduced_scheme" => "reduced scheme".into(),
            "interval_all" => "interval, all".into(),
            "interval_reduced" => "interval, reduced".into(),
            _ => continue,
        };
        rows.push((name, value(&p.study), value(&p.model)));
    }
    rows
}

fn design_section(
    loaded: &Loaded,
    r: &RunReport,
    files: &[String],
    conclusions: &mut Vec<Conclusion>,
) -> String {
    let d = &loaded.design;
    let name = &d.name;
    let mut s = format!("## {}\n\n", d.title);
    let links: Vec<String> = files
        .iter()
        .filter(|f| {
            f.strip_prefix(name.as_str())
                .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('-'))
        })
        .map(|f| format!("[`{f}`]({f})"))
        .collect();
    let _ = writeln!(s, "Files: {}.\n", links.join(", "));
    for w in &r.warnings {
        let _ = writeln!(s, "> warning: {w}\n");
    }
    let failed = r.runs.iter().filter(|x| x.status != "ok").count();
    if failed > 0 {
        let _ = writeln!(
            s,
            "{failed} of {} runs failed; see the report.\n",
            r.runs.len()
        );
    }
    let Some(p) = &r.published else {
        return s;
    };
    conclusions.extend(conclusions_of(r));
    let source = &p.source;
    if !p.responses.is_empty() {
        let names: Vec<&str> = d.indices.iter().map(|i| i.name.as_str()).collect();
        let _ = writeln!(s, "Responses per run, the study ({source}) / this model:\n");
        let _ = writeln!(
            s,
            "| Run | {} |\n|---|{}",
            names.join(" | "),
            "---|".repeat(names.len())
        );
        for rec in &r.runs {
            let cells: Vec<String> = names
                .iter()
                .map(|n| {
                    p.responses
                        .iter()
                        .find(|x| x.run == Some(rec.run) && x.index.as_deref() == Some(*n))
                        .map_or("—".into(), |x| {
                            format!("{} / {}", value(&x.study), value(&x.model))
                        })
                })
                .collect();
            let _ = writeln!(s, "| {} | {} |", rec.run, cells.join(" | "));
        }
        s.push('\n');
    }
    if !p.run_figures.is_empty() {
        let _ = writeln!(s, "Figures per run ({source}):\n");
        let _ = writeln!(
            s,
            "| Run | Figure | Study | This model |\n|---|---|---|---|"
        );
        for x in &p.run_figures {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                x.run.map_or(String::new(), |r| r.to_string()),
                x.figure.replace('_', " "),
                value(&x.study),
                value(&x.model)
            );
        }
        s.push('\n');
    }
    if !p.analysis.is_empty() {
        let _ = writeln!(
            s,
            "Range analysis ({source}), the study beside this model:\n"
        );
        let mut names: Vec<&str> = Vec::new();
        for x in &p.analysis {
            if let Some(n) = x.index.as_deref()
                && !names.contains(&n)
            {
                names.push(n);
            }
        }
        for n in names {
            let pairs: Vec<&Pair> = p
                .analysis
                .iter()
                .filter(|x| x.index.as_deref() == Some(n))
                .collect();
            let _ = writeln!(s, "| Index {n} | Study | This model |\n|---|---|---|");
            for (f, st, m) in analysis_rows(&pairs) {
                let _ = writeln!(s, "| {f} | {st} | {m} |");
            }
            s.push('\n');
        }
    }
    if let Some(seq) = &p.sequence {
        let _ = writeln!(
            s,
            "Switching sequence: the study `{}`, this model `{}`{}: {}.\n",
            seq.study,
            seq.model,
            seq.model_schedule
                .as_ref()
                .map_or(String::new(), |x| format!(" (schedule {x})")),
            if seq.agree { "agree" } else { "differ" }
        );
    }
    if let Some(b) = &p.best_run {
        let model = b.model.map_or("—".into(), |m| m.to_string());
        let _ = writeln!(
            s,
            "Best run: the study {}, this model {model} (weighted index ranks, scores {}): {}.\n",
            b.study,
            r.ranking
                .score
                .iter()
                .map(|x| x.map_or("—".into(), |v| format!("{v:.1}")))
                .collect::<Vec<_>>()
                .join(" / "),
            if b.agree { "agree" } else { "differ" }
        );
    }
    if let Some(c) = &r.confirmation {
        let _ = writeln!(
            s,
            "Confirmation run at the balanced levels `{}` (sequence `{}`):\n",
            c.levels, c.sequence
        );
        let _ = writeln!(
            s,
            "| Index | Predicted (additive model) | Simulated | Best of the runs |\n|---|---|---|---|"
        );
        for i in &c.indices {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                i.name,
                f2(i.predicted),
                i.simulated.map_or("—".into(), f2),
                i.best_of_runs.map_or("—".into(), f2)
            );
        }
        s.push('\n');
    }
    for n in &p.notes {
        let _ = writeln!(s, "- {n}");
    }
    if !p.notes.is_empty() {
        s.push('\n');
    }
    s
}

/// The study's errors a design's published files record.
fn study_errors(loaded: &Loaded) -> String {
    let mut s = String::new();
    if let Some(p) = &loaded.design.published {
        for n in &p.inconsistencies {
            let _ = writeln!(s, "- {}: {n}", p.source);
        }
    }
    let Some(p) = &loaded.published_analysis else {
        return s;
    };
    for e in &p.known_errors {
        let table = p
            .indices
            .iter()
            .find(|i| i.name == e.index)
            .map_or("", |i| i.table.as_str());
        let _ = writeln!(
            s,
            "- {table}, index {}, {}: {}",
            e.index, e.figure, e.explanation
        );
    }
    s
}

/// The designs a calibration file of the embedded set fits (its `targets`),
/// as embedded design paths.
fn fitted_designs(calibration: &str) -> Vec<String> {
    let Some(text) = crate::embedded::text(calibration) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<Value>(text) else {
        return Vec::new();
    };
    let base = std::path::Path::new(calibration)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    v.get("targets")
        .and_then(Value::as_array)
        .map(|ts| {
            ts.iter()
                .filter_map(|t| t.get("design").and_then(Value::as_str))
                .map(|d| crate::embedded::join(base, d))
                .collect()
        })
        .unwrap_or_default()
}

/// The three models' standings, and the held-out figures of the first
/// calibration.
fn calibration_section(done: &[Done]) -> anyhow::Result<String> {
    use crate::calibrate::standing::markdown_table;
    let st = standings(done);
    let mut s = String::new();
    writeln!(s, "## The models against the study\n")?;
    writeln!(
        s,
        "Measured on the shipped designs. ρ: Spearman rank correlation of the model's per-run responses with the study's (as each index's goal judges them: |δ| for index I, nominal-the-best at 0), one figure per design; L9 mean / K̄: the model's grand mean over the study's; ρ of R: rank correlation of the factors' ranges with the study's (Tables 9, 10 publish no per-run responses).\n"
    )?;
    s.push_str(&markdown_table(&st.models));
    writeln!(
        s,
        "\nHeld out: the first calibration fits only {}; the other designs were never seen by it:\n",
        st.fitted
            .iter()
            .map(|f| format!("`{f}`"))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    s.push_str(&markdown_table(&st.held_out));
    s.push('\n');
    Ok(s)
}

/// The three models' standings against the study, and the first
/// calibration's on its fitted and held-out designs.
pub struct Standings {
    /// Reference, first calibration, this model.
    pub models: Vec<(String, crate::calibrate::standing::Standing)>,
    /// The designs the first calibration fits.
    pub fitted: Vec<String>,
    /// The first calibration on its fitted and held-out designs, and the
    /// reference on the same held-out ones.
    pub held_out: Vec<(String, crate::calibrate::standing::Standing)>,
}

/// The standings of the finished designs.
pub fn standings(done: &[Done]) -> Standings {
    use crate::calibrate::standing::Standing;
    let runs: Vec<(&Loaded, &RunReport, &crate::reproduce::Beside)> = done
        .iter()
        .filter_map(|d| match d {
            Done::Runs(l, r, b) => Some((l.as_ref(), &r.report, b.as_ref())),
            Done::Continuous(..) => None,
        })
        .collect();
    let fitted = fitted_designs(crate::embedded::FIT_CALIBRATION);
    let is_fitted = |l: &Loaded| fitted.iter().any(|f| f == &l.origin);
    let rows = vec![
        (
            "Reference (uncalibrated)".to_string(),
            Standing::of(runs.iter().map(|(l, _, b)| (*l, &b.reference))),
        ),
        (
            "Calibrated on Tables 3–7 (`designs/calibration/f2n-f3p.json`)".to_string(),
            Standing::of(runs.iter().map(|(l, _, b)| (*l, &b.fit))),
        ),
        (
            "Calibrated on all (`designs/calibration/all.json`): this model".to_string(),
            Standing::of(runs.iter().map(|(l, r, _)| (*l, *r))),
        ),
    ];
    let split = vec![
        (
            "Tables 3–7 model, fitted designs".to_string(),
            Standing::of(
                runs.iter()
                    .filter(|(l, ..)| is_fitted(l))
                    .map(|(l, _, b)| (*l, &b.fit)),
            ),
        ),
        (
            "Tables 3–7 model, held-out designs".to_string(),
            Standing::of(
                runs.iter()
                    .filter(|(l, ..)| !is_fitted(l))
                    .map(|(l, _, b)| (*l, &b.fit)),
            ),
        ),
        (
            "Reference, the same held-out designs".to_string(),
            Standing::of(
                runs.iter()
                    .filter(|(l, ..)| !is_fitted(l))
                    .map(|(l, _, b)| (*l, &b.reference)),
            ),
        ),
    ];
    Standings {
        models: rows,
        fitted,
        held_out: split,
    }
}
