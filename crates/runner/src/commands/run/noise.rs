//! A design with noise (docs/taguchi.md, "Noise in a design"): the outer
//! array of drawn noise conditions. Every run is simulated under each
//! condition; a run's response is the mean over the conditions, its S/N
//! ratio is taken over them by its index's goal, and a run that fails under
//! any condition is a failed run whose errors are all reported.

use hmcvt_doe::sn_ratio;
use hmcvt_sim::{Outcome, SimOptions};

use super::args::Missing;
use super::figures::{figures, quantity};
use super::parallel::simulate_all;
use crate::commands::noise::Point;
use crate::contract::run::{NoiseCondition, NoiseRun, RunRecord, RunStatus};
use crate::input::design::{IndexSpec, Loaded, RunPlan};

/// The design under each of its noise conditions (empty without noise):
/// a condition value offset by its draw, a scale multiplied by it.
pub(super) fn conditions(loaded: &Loaded) -> anyhow::Result<Vec<(NoiseCondition, Loaded)>> {
    let Some(n) = &loaded.design.noise else {
        return Ok(Vec::new());
    };
    let base = &loaded.transmission;
    Ok(Point::design_points(n, loaded.design.condition, base)?
        .into_iter()
        .enumerate()
        .map(|(k, (d, p))| {
            let mut l = loaded.clone();
            l.transmission = p.apply(base);
            l.design.condition = p.operating;
            let c = NoiseCondition {
                condition: k + 1,
                draws: d,
                operating: p.operating,
            };
            (c, l)
        })
        .collect())
}

/// `outcomes[condition][plan]`: `plans` simulated under every condition;
/// without noise one row, the design as it is.
pub(super) fn simulate(
    loaded: &Loaded,
    conditions: &[(NoiseCondition, Loaded)],
    plans: &[RunPlan],
    options: &SimOptions,
    jobs: usize,
) -> anyhow::Result<Vec<Vec<Result<Outcome, String>>>> {
    if conditions.is_empty() {
        return Ok(vec![simulate_all(loaded, plans, options, jobs)?]);
    }
    conditions
        .iter()
        .map(|(_, l)| simulate_all(l, plans, options, jobs))
        .collect()
}

/// The record of run `plan` from its outcome under each noise condition.
pub(super) fn record(
    plan: &RunPlan,
    indices: &[IndexSpec],
    outcomes: &[&Result<Outcome, String>],
    commands: Vec<crate::contract::run::CommandRef>,
) -> RunRecord {
    let noise: Vec<NoiseRun> = outcomes
        .iter()
        .enumerate()
        .map(|(c, o)| match o {
            Ok(o) => NoiseRun {
                condition: c + 1,
                error: None,
                responses: indices.iter().map(|ix| quantity(o, ix.quantity)).collect(),
                figures: Some(figures(o)),
            },
            Err(e) => NoiseRun {
                condition: c + 1,
                error: Some(e.clone()),
                responses: vec![None; indices.len()],
                figures: None,
            },
        })
        .collect();
    let failed: Vec<&NoiseRun> = noise.iter().filter(|n| n.error.is_some()).collect();
    let error = failed.first().map(|first| {
        let mut e = format!(
            "under noise condition {}: {}",
            first.condition,
            first.error.as_deref().unwrap_or_default()
        );
        if failed.len() > 1 {
            let others: Vec<String> = failed[1..]
                .iter()
                .map(|n| n.condition.to_string())
                .collect();
            e.push_str(&format!(
                " (it fails under noise condition{} {} too)",
                if others.len() == 1 { "" } else { "s" },
                others.join(", ")
            ));
        }
        e
    });
    let values = |i: usize| -> Option<Vec<f64>> {
        noise
            .iter()
            .map(|n| n.responses[i])
            .collect::<Option<Vec<f64>>>()
    };
    let responses = (0..indices.len())
        .map(|i| values(i).map(|v| v.iter().sum::<f64>() / v.len() as f64))
        .collect();
    let sn = indices
        .iter()
        .enumerate()
        .map(|(i, ix)| {
            values(i)
                .and_then(|v| sn_ratio(ix.sn_kind(), &v).ok())
                .filter(|x| x.is_finite())
        })
        .collect();
    RunRecord {
        run: plan.run,
        levels: plan.levels.clone(),
        commands,
        status: if error.is_some() {
            RunStatus::Failed
        } else {
            RunStatus::Ok
        },
        error,
        responses,
        figures: None,
        noise,
        sn,
    }
}

/// Per index, the replicate table of the runs (`table[run][condition]`)
/// and the per-run means, for the analysis: `None` for an index where a run
/// has no value under a condition, unless `missing` is
/// [`Missing::Mean`], which puts the mean of the other runs under that
/// condition in its place.
pub(super) fn tables(records: &[RunRecord], i: usize, missing: Missing) -> Option<Vec<Vec<f64>>> {
    let conditions = records.first()?.noise.len();
    let column: Vec<Option<f64>> = (0..conditions)
        .map(|c| {
            let known: Vec<f64> = records
                .iter()
                .filter_map(|r| r.noise.get(c).and_then(|n| n.responses[i]))
                .collect();
            (missing == Missing::Mean && !known.is_empty())
                .then(|| known.iter().sum::<f64>() / known.len() as f64)
        })
        .collect();
    records
        .iter()
        .map(|r| {
            (0..conditions)
                .map(|c| r.noise.get(c).and_then(|n| n.responses[i]).or(column[c]))
                .collect::<Option<Vec<f64>>>()
        })
        .collect()
}

/// A warning for each index that the noise does not reach: the same value
/// under every condition in every successful run, so its S/N ratios say
/// nothing about robustness.
pub(super) fn unreached(records: &[RunRecord], indices: &[IndexSpec]) -> Vec<String> {
    indices
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let mut ok = records.iter().filter(|r| r.status == RunStatus::Ok).peekable();
            ok.peek().is_some()
                && ok.all(|r| {
                    let v: Vec<f64> = r.noise.iter().filter_map(|n| n.responses[*i]).collect();
                    v.windows(2).all(|w| w[0] == w[1])
                })
        })
        .map(|(_, ix)| {
            format!(
                "noise: index {} is the same under every noise condition in every run, so its S/N ratios say nothing about robustness (the noise factors do not reach it)",
                ix.name
            )
        })
        .collect()
}

/// A warning for each index whose S/N ratio is `nominal_is_best`
/// (10·log10(ȳ²/s²)) while its target is 0: that ratio grows with the mean,
/// so it rewards what the target calls bad.
pub(super) fn sn_mismatch(indices: &[IndexSpec]) -> Vec<String> {
    indices
        .iter()
        .filter(|ix| {
            ix.sn_kind() == hmcvt_doe::SnKind::NominalIsBest
                && matches!(ix.goal, hmcvt_doe::Goal::NominalIsBest { target } if target == 0.0)
        })
        .map(|ix| {
            format!(
                "noise: index {}'s S/N ratio is nominal_is_best, 10·log10(ȳ²/s²), which grows with the mean, but its target is 0; \"sn\": \"nominal_is_best_variance\" (−10·log10 s²) measures the spread alone",
                ix.name
            )
        })
        .collect()
}
