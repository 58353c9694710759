//! The confirmation run: the balanced levels simulated and set beside the
//! additive model's prediction and the best of the runs.

use hmcvt_doe::Goal;
use hmcvt_doe::predict::Domain;
use hmcvt_sim::Outcome;

use super::figures::{commands, figures, quantity};
use super::noise::simulate;
use crate::commands::analyze::{Request, taguchi};
use crate::contract::analyze::AnalyzeReport;
use crate::contract::run::NoiseCondition;
use crate::contract::run::{Confirmation, PredictedSimulated, RunRecord};
use crate::input::design::{Loaded, Quantity};
use hmcvt_doe::Role;

/// The physical domain of an index: what it cannot be, whatever the levels.
fn domain(q: Quantity) -> Domain {
    match q {
        // A speed cannot drop by more than all of it; it may rise (δ < 0).
        Quantity::SpeedDropPercent => Domain {
            min: None,
            max: Some(100.0),
        },
        Quantity::LoadCoefficient
        | Quantity::HmShaftImpact
        | Quantity::OutputImpact
        | Quantity::ShiftTimeS
        | Quantity::FrictionWorkJ => Domain::NON_NEGATIVE,
        Quantity::MinOutputSpeedRpm | Quantity::MaxOutputTorqueNm => Domain::default(),
    }
}

pub(super) fn confirm(
    loaded: &Loaded,
    conditions: &[(NoiseCondition, Loaded)],
    a: &AnalyzeReport,
    records: &[RunRecord],
    options: &hmcvt_sim::SimOptions,
    req: &Request,
) -> anyhow::Result<(Confirmation, Result<Outcome, String>)> {
    let d = &loaded.design;
    let levels: Vec<usize> = a.balance.choices.iter().map(|c| c.level).collect();
    let plan = loaded.plan_at(records.len() + 1, &levels)?;
    // One outcome per noise condition (one without noise).
    let mut outcomes: Vec<Result<Outcome, String>> =
        simulate(loaded, conditions, std::slice::from_ref(&plan), options, 1)?
            .into_iter()
            .map(|mut row| row.pop().unwrap_or_else(|| Err("no outcome".into())))
            .collect();
    let noisy = !conditions.is_empty();
    let indices = d
        .indices
        .iter()
        .zip(&a.indices)
        .enumerate()
        .map(|(i, (spec, ix))| {
            // Additive model over the factors; blank columns are noise.
            let predicted = ix.mean
                + ix.columns
                    .iter()
                    .filter(|c| c.role == Role::Factor)
                    .zip(&levels)
                    .map(|(c, &l)| c.k[l - 1] - ix.mean)
                    .sum::<f64>();
            let goal: Goal = spec.goal;
            let best_of_runs = records
                .iter()
                .filter_map(|r| r.responses[i])
                .reduce(|x, y| match goal {
                    Goal::SmallerIsBetter => x.min(y),
                    Goal::LargerIsBetter => x.max(y),
                    Goal::NominalIsBest { target } => {
                        if (x - target).abs() <= (y - target).abs() {
                            x
                        } else {
                            y
                        }
                    }
                });
            let values: Vec<Option<f64>> = outcomes
                .iter()
                .map(|o| o.as_ref().ok().and_then(|o| quantity(o, spec.quantity)))
                .collect();
            let observed: Option<Vec<f64>> = values.iter().copied().collect();
            let simulated = observed
                .as_ref()
                .map(|v| v.iter().sum::<f64>() / v.len() as f64);
            let verdict = observed
                .and_then(|y| taguchi::verdict(req, i, &levels, &y, domain(spec.quantity)).ok());
            PredictedSimulated {
                name: spec.name.clone(),
                predicted,
                simulated,
                best_of_runs,
                verdict,
                replicates: if noisy { values } else { Vec::new() },
            }
        })
        .collect();
    let c = Confirmation {
        levels: a.balance.notation.clone(),
        sequence: a.sequence.notation.clone(),
        commands: commands(&plan),
        indices,
        error: outcomes
            .iter()
            .enumerate()
            .find_map(|(k, o)| o.as_ref().err().map(|e| (k, e)))
            .map(|(k, e)| {
                if noisy {
                    format!("under noise condition {}: {e}", k + 1)
                } else {
                    e.clone()
                }
            }),
        // With noise each condition has its own figures: none stands for all.
        figures: if noisy {
            None
        } else {
            outcomes[0].as_ref().ok().map(figures)
        },
    };
    // The plot shows the design's own confirmation run, or noise condition 1's.
    Ok((c, outcomes.swap_remove(0)))
}
