//! The analysis of a request: range analysis, ANOVA, comprehensive balance
//! and switching sequence of every index, as an [`AnalyzeReport`].

use hmcvt_doe::anova::{AnovaOptions, anova};
use hmcvt_doe::{
    Factor, Goal, RangeAnalysis, RangeOptions, Reduction, Role, WeightedIndex,
    comprehensive_balance, range_analysis, switching_sequence,
};

use super::compare::{Computed, compare};
use crate::contract::SCHEMA_VERSION;
use crate::contract::analyze::*;
use crate::error::cell;
use crate::error::input;

use super::request::Request;
use super::taguchi;

/// Runs the analysis and builds the report.
pub fn run(req: &Request) -> anyhow::Result<AnalyzeReport> {
    run_from(req, None)
}

/// [`run`] on responses read from the file `origin`: an index whose numbers
/// cannot be analysed is named as that file's column.
pub fn run_from(req: &Request, origin: Option<&str>) -> anyhow::Result<AnalyzeReport> {
    let place = |name: &str| match origin {
        Some(o) => format!("{o}: column \"{}\"", cell(name)),
        None => format!("index {}", cell(name)),
    };
    let mut analyses = Vec::with_capacity(req.goals.len());
    let mut indices = Vec::with_capacity(req.goals.len());
    for (i, name) in req.responses.names.iter().enumerate() {
        let y = &req.responses.values[i];
        let options = RangeOptions {
            goal: req.goals[i],
            ..req.options
        };
        let a = range_analysis(&req.array, &req.columns, y, &options)
            .map_err(|e| input(format!("{}: {e}", place(name))))?;
        let v = anova(
            &req.array,
            &req.columns,
            y,
            &AnovaOptions {
                pooling: req.pooling,
            },
        )
        .map_err(|e| input(format!("{}: {e}", place(name))))?;
        let mut report = index_report(name, req.weights[i], y, &a, &v);
        report.two_way =
            taguchi::two_way(req, i).map_err(|e| input(format!("{}: {e}", place(name))))?;
        report.replicated =
            taguchi::replicated(req, i).map_err(|e| input(format!("{}: {e}", place(name))))?;
        indices.push(report);
        analyses.push(a);
    }
    let factors = analyses
        .first()
        .map(Factor::of_analysis)
        .unwrap_or_default();
    let weighted: Vec<WeightedIndex> = req
        .responses
        .names
        .iter()
        .zip(&req.weights)
        .zip(&analyses)
        .map(|((n, &w), a)| WeightedIndex::from_analysis(n.clone(), w, a))
        .collect();
    let balance =
        comprehensive_balance(&factors, &weighted).map_err(|e| input(format!("balance: {e}")))?;
    let levels: Vec<usize> = balance.choices.iter().map(|c| c.level).collect();
    for (i, ix) in indices.iter_mut().enumerate() {
        ix.prediction = taguchi::prediction_ref(req, i, &levels);
        if let Some(Some(observed)) = req.confirmations.get(i) {
            ix.confirmation = Some(
                taguchi::verdict(req, i, &levels, observed, Default::default())
                    .map_err(|e| input(format!("--confirm: index {}: {e}", ix.name)))?,
            );
        }
    }
    let (times, ordered_by): (Vec<Vec<f64>>, &str) = match &req.level_times {
        Some(t) => (t.clone(), "level_times"),
        None => (
            factors
                .iter()
                .map(|f| (1..=f.levels).map(|l| l as f64).collect())
                .collect(),
            "level_numbers",
        ),
    };
    let sequence =
        switching_sequence(&balance, &times).map_err(|e| input(format!("sequence: {e}")))?;

    let comparison = match &req.published {
        None => None,
        Some((p, origin)) => {
            let rounded: Vec<RangeAnalysis> = req
                .responses
                .names
                .iter()
                .enumerate()
                .map(|(i, _)| {
                    let o = RangeOptions {
                        goal: req.goals[i],
                        round_k: Some(p.decimals),
                        ..req.options
                    };
                    range_analysis(&req.array, &req.columns, &req.responses.values[i], &o)
                })
                .collect::<Result<_, _>>()
                .map_err(|e| input(format!("{origin}: {e}")))?;
            let computed: Vec<Computed> = req
                .responses
                .names
                .iter()
                .zip(analyses.iter().zip(&rounded))
                .map(|(name, (a, r))| Computed {
                    name,
                    this_mode: a,
                    rounded: r,
                })
                .collect();
            Some(compare(p, origin, &computed)?)
        }
    };

    Ok(AnalyzeReport {
        schema_version: SCHEMA_VERSION,
        kind: "analyze".into(),
        array: ArrayRef {
            name: req.array.name().into(),
            runs: req.array.runs(),
            columns: req.array.columns(),
        },
        columns: req
            .columns
            .iter()
            .map(|c| ColumnRef {
                label: c.label.clone(),
                name: c.name.clone(),
                role: c.role,
                column: c.index + 1,
                levels: req.array.level_count(c.index).unwrap_or_default(),
                level_times: req.level_times.as_ref().and_then(|t| {
                    let f = req
                        .columns
                        .iter()
                        .filter(|d| d.role == Role::Factor)
                        .position(|d| d.label == c.label)?;
                    t.get(f).cloned()
                }),
            })
            .collect(),
        interactions: taguchi::interactions(req),
        runs: req
            .array
            .rows()
            .enumerate()
            .map(|(r, row)| RunRef {
                run: r + 1,
                levels: req
                    .columns
                    .iter()
                    .map(|c| row[c.index] as usize + 1)
                    .collect(),
            })
            .collect(),
        options: OptionsRef {
            round_k: req.options.round_k,
            reduction: match req.options.reduction {
                Reduction::HalfOfLargest => "half_of_largest".into(),
                Reduction::AboveBlank => "above_blank".into(),
            },
            pooling: req.pooling.as_str().into(),
            goals_from: req.sources.goals,
            weights_from: req.sources.weights,
            pooling_from: req.sources.pooling,
        },
        indices,
        balance: BalanceReport {
            notation: balance.notation(),
            choices: balance
                .choices
                .iter()
                .map(|c| ChoiceRef {
                    label: c.label.clone(),
                    name: c.name.clone(),
                    level: c.level,
                    reduced_votes: c.reduced_votes.clone(),
                    full_votes: c.full_votes.clone(),
                    voters: c.voters.clone(),
                    decided: serde_json::to_value(c.decided)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_string))
                        .unwrap_or_default(),
                })
                .collect(),
        },
        sequence: SequenceReport {
            notation: sequence.notation(),
            ordered_by: ordered_by.into(),
            steps: sequence
                .steps
                .iter()
                .map(|s| StepRef {
                    time: s.time,
                    factors: s.factors.clone(),
                })
                .collect(),
        },
        comparison,
    })
}

fn index_report(
    name: &str,
    weight: f64,
    y: &[f64],
    a: &RangeAnalysis,
    v: &hmcvt_doe::anova::Anova,
) -> IndexReport {
    let entries = |s: &hmcvt_doe::Scheme| {
        s.entries
            .iter()
            .map(|e| SchemeEntryRef {
                label: e.label.clone(),
                levels: e.levels.clone(),
                r: e.r,
                rank: e.rank,
            })
            .collect()
    };
    IndexReport {
        name: name.into(),
        goal: a.options.goal.into(),
        target: match a.options.goal {
            Goal::NominalIsBest { target } => Some(target),
            _ => None,
        },
        weight,
        responses: y.to_vec(),
        mean: a.mean,
        columns: a
            .columns
            .iter()
            .map(|c| ColumnStats {
                label: c.label.clone(),
                name: c.name.clone(),
                role: c.role,
                sums: c.sums.clone(),
                k: c.k.clone(),
                r: c.r,
                best_levels: c.best_levels.clone(),
            })
            .collect(),
        scheme: a.scheme.notation(),
        scheme_entries: entries(&a.scheme),
        reduced_scheme: a.reduced_scheme.notation(),
        reduced_scheme_entries: entries(&a.reduced_scheme),
        interval_all: [a.interval_all.lo, a.interval_all.hi],
        interval_reduced: [a.interval_reduced.lo, a.interval_reduced.hi],
        interval_scheme: [a.interval_scheme.lo, a.interval_scheme.hi],
        two_way: Vec::new(),
        replicated: None,
        prediction: None,
        confirmation: None,
        anova: AnovaReport {
            rows: v
                .rows
                .iter()
                .map(|r| AnovaRowRef {
                    label: r.label.clone(),
                    role: r.role,
                    ss: r.ss,
                    df: r.df,
                    ms: r.ms,
                    f: r.f,
                    p: r.p,
                    contribution_percent: r.contribution_percent,
                    pure_contribution_percent: r.pure_contribution_percent,
                    pooled: r.pooled,
                })
                .collect(),
            error: v.error.as_ref().map(|e| AnovaErrorRef {
                ss: e.ss,
                df: e.df,
                ms: e.ms,
                sources: e.sources.iter().map(|s| s.label.clone()).collect(),
            }),
            total_ss: v.total.ss,
            total_df: v.total.df,
            notes: v.notes.clone(),
        },
    }
}
