//! This model's figures beside the study's, figure by figure.
//!
//! A simulation with chosen parameters is not expected to reproduce the
//! study's numbers; what matters is whether the conclusions agree. So this
//! module pairs figures without judging them, and states agreement only for
//! conclusions: the switching sequence and the best run.

use serde_json::{Value, json};

use crate::contract::analyze::AnalyzeReport;
use crate::contract::indices::IndexFigures;
use crate::contract::run::{
    BestRunPair, Confirmation, Pair, Ranking, RunRecord, SideBySide, TextPair,
};
use crate::input::design::Loaded;

/// The model's value of a Table-7 style run figure (the keys are
/// [`crate::input::design::RUN_FIGURES`], which a design's validation
/// checks).
fn run_figure(r: &RunRecord, key: &str) -> Option<f64> {
    figure(&r.figures.as_ref()?.indices, key)
}

fn figure(f: &IndexFigures, key: &str) -> Option<f64> {
    Some(match key {
        "min_output_speed_rpm" => f.min_output_speed_rpm,
        "min_output_speed_time_s" => f.min_output_speed_at_s?,
        "speed_drop_percent" => f.speed_drop_percent,
        "max_output_torque_nm" => f.max_output_torque_nm,
        "max_output_torque_time_s" => f.max_output_torque_at_s?,
        "load_coefficient" => f.load_coefficient,
        "hm_shaft_impact" => f.hm_shaft_impact_m_s3?,
        "hm_shaft_impact_time_s" => f.hm_shaft_impact_at_s?,
        "output_impact" => f.output_impact_m_s3,
        "output_impact_time_s" => f.output_impact_at_s?,
        "shift_time_s" => f.shift_time_s?,
        _ => return None,
    })
}

fn num(v: Option<f64>) -> Value {
    v.map_or(Value::Null, |x| json!(x))
}

/// Normalises a sequence for comparison: `C2,C8→C4` equals `C2, C8 → C4`.
fn normalise(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

/// The pairs for a design, `None` when the design has no published figures.
pub fn compare(
    loaded: &Loaded,
    records: &[RunRecord],
    analysis: Option<&AnalyzeReport>,
    ranking: &Ranking,
    confirmation: Option<&Confirmation>,
) -> Option<SideBySide> {
    let p = loaded.design.published.as_ref()?;
    let mut responses = Vec::new();
    if let Some(study) = &loaded.published_responses {
        for (r, rec) in records.iter().enumerate() {
            for (name, values) in study.names.iter().zip(&study.values) {
                let i = loaded.design.indices.iter().position(|ix| &ix.name == name);
                responses.push(Pair {
                    run: Some(rec.run),
                    index: Some(name.clone()),
                    figure: i.map_or("response".into(), |i| {
                        serde_json::to_value(loaded.design.indices[i].quantity)
                            .ok()
                            .and_then(|v| v.as_str().map(str::to_string))
                            .unwrap_or_default()
                    }),
                    study: json!(values[r]),
                    model: num(i.and_then(|i| rec.responses[i])),
                });
            }
        }
    }
    let mut run_figures = Vec::new();
    for (rec, figs) in records.iter().zip(&p.run_figures) {
        for (key, &v) in figs {
            run_figures.push(Pair {
                run: Some(rec.run),
                index: None,
                figure: key.clone(),
                study: json!(v),
                model: num(run_figure(rec, key)),
            });
        }
    }
    let mut pairs = Vec::new();
    if let (Some(study), Some(model)) = (&loaded.published_analysis, analysis) {
        for ix in &study.indices {
            let Some(m) = model.indices.iter().find(|m| m.name == ix.name) else {
                continue;
            };
            let mut push = |figure: String, s: Value, v: Value| {
                pairs.push(Pair {
                    run: None,
                    index: Some(ix.name.clone()),
                    figure,
                    study: s,
                    model: v,
                });
            };
            if let Some(mean) = ix.mean {
                push("mean".into(), json!(mean), json!(m.mean));
            }
            for (label, ks) in &ix.k {
                let col = m.columns.iter().find(|c| &c.label == label);
                for (l, k) in ks.iter().enumerate() {
                    push(
                        format!("k.{label}.{}", l + 1),
                        json!(k),
                        num(col.and_then(|c| c.k.get(l).copied())),
                    );
                }
            }
            for (label, r) in &ix.r {
                push(
                    format!("r.{label}"),
                    json!(r),
                    num(m.columns.iter().find(|c| &c.label == label).map(|c| c.r)),
                );
            }
            if let Some(s) = &ix.scheme {
                push("scheme".into(), json!(s), json!(m.scheme));
            }
            if let Some(s) = &ix.reduced_scheme {
                push("reduced_scheme".into(), json!(s), json!(m.reduced_scheme));
            }
            if let Some(iv) = ix.interval_all {
                push("interval_all".into(), json!(iv), json!(m.interval_all));
            }
            if let Some(iv) = ix.interval_reduced {
                push(
                    "interval_reduced".into(),
                    json!(iv),
                    json!(m.interval_reduced),
                );
            }
        }
    }
    let sequence = p.sequence.as_ref().map(|study| {
        let model = analysis
            .map(|a| a.sequence.notation.clone())
            .unwrap_or_else(|| "(not analysed)".into());
        // The study may name groups where the model names factors: compare
        // the confirmation run's whole schedule with the study's order.
        let schedule = confirmation.map(Confirmation::schedule);
        TextPair {
            agree: normalise(study) == normalise(&model)
                || schedule.as_ref().is_some_and(|s| {
                    crate::commands::run::sequence_match::agrees(loaded, study, s)
                }),
            study: study.clone(),
            model,
            model_schedule: schedule.map(|s| crate::commands::run::sequence_match::schedule(&s)),
        }
    });
    let best_run = p.best_run.map(|study| BestRunPair {
        study,
        model: ranking.best_run,
        agree: ranking.best_run == Some(study),
    });
    Some(SideBySide {
        source: p.source.clone(),
        responses,
        run_figures,
        analysis_unmatched: p.analysis_file.is_some() && analysis.is_none(),
        analysis: pairs,
        sequence,
        best_run,
        notes: p.notes.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::design::RUN_FIGURES;

    #[test]
    fn every_run_figure_a_design_may_give_has_a_model_figure() {
        let f = IndexFigures {
            stable_output_speed_rpm: 1.0,
            stable_output_torque_nm: 1.0,
            speed_drop_percent: 1.0,
            load_coefficient: 1.0,
            hm_shaft_impact_m_s3: Some(1.0),
            hm_shaft_impact_rad_s3: Some(1.0),
            hm_shaft_impact_at_s: Some(1.0),
            output_impact_m_s3: 1.0,
            output_impact_rad_s3: 1.0,
            output_impact_at_s: Some(1.0),
            shift_time_s: Some(1.0),
            left_band: true,
            back_in_band: true,
            min_output_speed_rpm: 1.0,
            min_output_speed_at_s: Some(1.0),
            max_output_speed_rpm: 1.0,
            max_output_speed_at_s: Some(1.0),
            max_output_torque_nm: 1.0,
            max_output_torque_at_s: Some(1.0),
            friction_work_j: Some(1.0),
            clutches: Vec::new(),
        };
        for key in RUN_FIGURES {
            assert_eq!(figure(&f, key), Some(1.0), "{key}");
        }
        assert_eq!(figure(&f, "shift_time"), None);
    }
}
