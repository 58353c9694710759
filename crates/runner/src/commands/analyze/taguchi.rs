//! The Taguchi parts of an analysis (docs/taguchi.md): the interactions and
//! their two-way tables, the replicated indices (S/N ratios and response
//! tables), the prediction at the recommended levels with its confidence
//! interval, and the verdict of confirmation observations.

use hmcvt_doe::anova::{AnovaOptions, anova};
use hmcvt_doe::predict::{ConfirmationCheck, Domain, PredictionOptions, confirm, predict};
use hmcvt_doe::replicate::{ReplicatedOptions, replicated_analysis};
use hmcvt_doe::{Assignment, Prediction, two_way_table};

use super::request::Request;
use crate::contract::taguchi::{
    InteractionRef, PredictionRef, ReplicatedRef, ResponseTableRef, TwoWayRef, VerdictRef,
};

/// The assignment of a request: its columns and interactions.
fn assignment(req: &Request) -> Assignment {
    Assignment {
        columns: req.columns.clone(),
        interactions: req.interactions.clone(),
    }
}

/// The interactions, 1-based.
pub(crate) fn interactions(req: &Request) -> Vec<InteractionRef> {
    req.interactions.iter().map(InteractionRef::from).collect()
}

/// The two-way tables of index `i`.
pub(crate) fn two_way(req: &Request, i: usize) -> anyhow::Result<Vec<TwoWayRef>> {
    let y = &req.responses.values[i];
    req.interactions
        .iter()
        .map(|x| {
            let col = |l: &str| {
                req.columns
                    .iter()
                    .find(|c| c.label == l)
                    .ok_or_else(|| anyhow::anyhow!("interaction {}: no factor {l}", x.label))
            };
            let t = two_way_table(&req.array, col(&x.factors[0])?, col(&x.factors[1])?, y)?;
            Ok(TwoWayRef {
                interaction: x.label.clone(),
                means: t.means,
            })
        })
        .collect()
}

/// The replicated analysis of index `i`, when it has replicates.
pub(crate) fn replicated(req: &Request, i: usize) -> anyhow::Result<Option<ReplicatedRef>> {
    let Some(Some(rep)) = req.replicates.get(i) else {
        return Ok(None);
    };
    let options = ReplicatedOptions {
        range: hmcvt_doe::RangeOptions {
            goal: req.goals[i],
            ..req.options
        },
        sn: rep.sn,
    };
    let a = replicated_analysis(&req.array, &req.columns, &rep.values, &options)?;
    Ok(Some(ReplicatedRef {
        sn: rep.sn.as_str().into(),
        replicates: a.replicates.clone(),
        sn_ratios: a.sn.clone(),
        sn_mean: a.sn_analysis.mean,
        means_table: ResponseTableRef::of(&a.means_table),
        sn_table: ResponseTableRef::of(&a.sn_table),
    }))
}

/// The prediction of index `i` at the 1-based factor `levels`, from the
/// request's ANOVA (same pooling as the report's table).
pub(crate) fn prediction(req: &Request, i: usize, levels: &[usize]) -> anyhow::Result<Prediction> {
    let y = &req.responses.values[i];
    let table = anova(
        &req.array,
        &req.columns,
        y,
        &AnovaOptions {
            pooling: req.pooling,
        },
    )?;
    Ok(predict(
        &req.array,
        &assignment(req),
        y,
        &table,
        levels,
        &PredictionOptions::default(),
    )?)
}

/// The report of [`prediction`].
pub(crate) fn prediction_ref(req: &Request, i: usize, levels: &[usize]) -> Option<PredictionRef> {
    prediction(req, i, levels)
        .ok()
        .map(|p| PredictionRef::of(&p, levels))
}

/// The verdict of `observed` confirmation values of index `i` at `levels`:
/// against the prediction's interval, the index's physical `domain` and the
/// best run of the array.
pub(crate) fn verdict(
    req: &Request,
    i: usize,
    levels: &[usize],
    observed: &[f64],
    domain: Domain,
) -> anyhow::Result<VerdictRef> {
    let p = prediction(req, i, levels)?;
    let check = ConfirmationCheck {
        goal: Some(req.goals[i]),
        runs: &req.responses.values[i],
        domain,
    };
    Ok(VerdictRef::from(&confirm(&p, observed, &check)?))
}
