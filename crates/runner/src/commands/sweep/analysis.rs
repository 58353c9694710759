//! Analysis across conditions, one condition at a time.
//!
//! Records arrive in id order, so a condition's runs (all its replicates)
//! are contiguous: [`Aggregator`] holds one condition's records, analyses it
//! when it is complete and keeps only small per-condition results (the index
//! of its optimum) and per-run S/N accumulators.
//!
//! Per condition:
//! - the runner's design analysis ([`crate::commands::analyze`]: range analysis,
//!   comprehensive balance, switching sequence) of the responses averaged
//!   over the noise replicates: the optimal levels and sequence;
//! - with noise replicates, the same analysis of the runs' S/N ratios
//!   (hmcvt-doe's, larger S/N is better): the robust optimum there.
//!
//! Across conditions (the conditions × replicates as Taguchi's outer array):
//! the S/N range analysis of every run over all of them (`robust`), and the
//! candidates (every level set that is optimal somewhere) scored at every
//! condition by the additive model of that condition's range analysis: the
//! best on average and the best in the worst case (`score.rs`).

use std::collections::BTreeMap;

use hmcvt_doe::Goal;

use super::plan::Sweep;
use super::record::Record;
use super::replicates::{mean_over_replicates, range_options, replicate_table, sn_table};
use crate::commands::analyze::{self, Request};
use crate::contract::analyze::AnalyzeReport;
use crate::contract::sweep::{ConditionResult, IndexRanges, Optimum};
use crate::input::responses::Responses;
use hmcvt_doe::Role;

/// No optimum at a condition (not analysed).
pub const NONE: u32 = u32::MAX;

/// A level set that is optimal somewhere.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// 1-based level per factor.
    pub levels: Vec<usize>,
    /// `A3B3C2`.
    pub notation: String,
    /// The switching sequence of these levels.
    pub sequence: String,
}

/// Streams conditions through the analysis.
pub struct Aggregator<'a> {
    sweep: &'a Sweep,
    block: Vec<Record>,
    condition: usize,
    /// Distinct optima, in order of first appearance.
    pub candidates: Vec<Candidate>,
    index: BTreeMap<Vec<usize>, u32>,
    /// Candidate optimal at each condition (mean responses), or [`NONE`].
    pub optimum: Vec<u32>,
    /// Candidate optimal at each condition by S/N, or [`NONE`].
    pub sn_optimum: Vec<u32>,
    /// Per index, per run: the sums of its S/N ratio over everything.
    acc: Vec<Vec<Sums>>,
}

/// Running sums of one run's values of one index.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    n: u64,
    sum: f64,
    sq: f64,
    inv_sq: f64,
    zero: bool,
}

impl<'a> Aggregator<'a> {
    /// An aggregator for `sweep`.
    pub fn new(sweep: &'a Sweep) -> Self {
        let ni = sweep.loaded.design.indices.len();
        Self {
            sweep,
            block: Vec::with_capacity(sweep.replicates * sweep.design_runs),
            condition: 0,
            candidates: Vec::new(),
            index: BTreeMap::new(),
            optimum: Vec::with_capacity(sweep.conditions),
            sn_optimum: Vec::with_capacity(sweep.conditions),
            acc: vec![vec![Sums::default(); sweep.design_runs]; ni],
        }
    }

    /// Takes the next record (records must come in id order without gaps);
    /// returns the condition it completes, if it completes one.
    pub fn push(&mut self, r: &Record) -> anyhow::Result<Option<ConditionResult>> {
        self.block.push(r.clone());
        if self.block.len() < self.sweep.replicates * self.sweep.design_runs {
            return Ok(None);
        }
        let res = self.analyse_block()?;
        self.block.clear();
        self.condition += 1;
        Ok(Some(res))
    }

    fn candidate(&mut self, a: &AnalyzeReport) -> u32 {
        let levels: Vec<usize> = a.balance.choices.iter().map(|c| c.level).collect();
        if let Some(&k) = self.index.get(&levels) {
            return k;
        }
        let k = self.candidates.len() as u32;
        self.candidates.push(Candidate {
            levels: levels.clone(),
            notation: a.balance.notation.clone(),
            sequence: a.sequence.notation.clone(),
        });
        self.index.insert(levels, k);
        k
    }

    fn analyse_block(&mut self) -> anyhow::Result<ConditionResult> {
        let s = self.sweep;
        let c = self.condition;
        let mut res = ConditionResult {
            condition: c,
            values: s.axis_values(c),
            optimum: None,
            sn_optimum: None,
            failed_runs: self.block.iter().filter(|r| r.error.is_some()).count(),
            warnings: Vec::new(),
        };
        let (mut opt, mut sn_opt) = (NONE, NONE);
        match replicate_table(s, &self.block) {
            Err(w) => res.warnings.push(w),
            Ok(table) => {
                // Only complete conditions feed the robust analysis, so that
                // every run has the same outer array.
                for (acc, runs) in self.acc.iter_mut().zip(&table) {
                    for (a, values) in acc.iter_mut().zip(runs) {
                        for &y in values {
                            a.n += 1;
                            a.sum += y;
                            a.sq += y * y;
                            if y == 0.0 {
                                a.zero = true;
                            } else {
                                a.inv_sq += 1.0 / (y * y);
                            }
                        }
                    }
                }
                let means = mean_over_replicates(&table);
                match analysis(s, means, false) {
                    Ok(a) => {
                        opt = self.candidate(&a);
                        res.optimum = Some(optimum_of(&a));
                    }
                    Err(e) => res.warnings.push(format!("not analysed: {e}")),
                }
                if s.replicates > 1 {
                    match sn_table(s, &table).and_then(|sn| analysis(s, sn, true)) {
                        Ok(a) => {
                            sn_opt = self.candidate(&a);
                            res.sn_optimum = Some(optimum_of(&a));
                        }
                        Err(e) => res.warnings.push(format!("S/N not analysed: {e}")),
                    }
                }
            }
        }
        self.optimum.push(opt);
        self.sn_optimum.push(sn_opt);
        Ok(res)
    }

    /// The S/N range analysis of every run over all analysed conditions and
    /// their replicates; `Err` says why there is none.
    pub fn robust(&self) -> Result<Optimum, String> {
        let s = self.sweep;
        let mut values = Vec::with_capacity(self.acc.len());
        for (i, ix) in s.loaded.design.indices.iter().enumerate() {
            let mut col = Vec::with_capacity(s.design_runs);
            for (
                k,
                &Sums {
                    n,
                    sum,
                    sq,
                    inv_sq: inv,
                    zero,
                },
            ) in self.acc[i].iter().enumerate()
            {
                if n == 0 {
                    return Err(format!("index {}: run {} has no value", ix.name, k + 1));
                }
                let nf = n as f64;
                let sn = match ix.goal {
                    Goal::SmallerIsBetter => -10.0 * (sq / nf).log10(),
                    Goal::LargerIsBetter if zero => {
                        return Err(format!(
                            "index {}: run {} has a zero value (infinite S/N)",
                            ix.name,
                            k + 1
                        ));
                    }
                    Goal::LargerIsBetter => -10.0 * (inv / nf).log10(),
                    Goal::NominalIsBest { .. } => {
                        let mean = sum / nf;
                        let var = (sq - nf * mean * mean) / (nf - 1.0);
                        10.0 * (mean * mean / var).log10()
                    }
                };
                if !sn.is_finite() {
                    return Err(format!(
                        "index {}: run {}: the S/N ratio is not finite",
                        ix.name,
                        k + 1
                    ));
                }
                col.push(sn);
            }
            values.push(col);
        }
        analysis(s, values, true)
            .map(|a| optimum_of(&a))
            .map_err(|e| e.to_string())
    }
}

/// The design analysis of `values[index][run]`; S/N values are
/// larger-is-better.
fn analysis(s: &Sweep, values: Vec<Vec<f64>>, sn: bool) -> anyhow::Result<AnalyzeReport> {
    let l = &s.loaded;
    let d = &l.design;
    let req = Request {
        array: l.array.clone(),
        columns: l.columns.clone(),
        responses: Responses {
            names: d.indices.iter().map(|i| i.name.clone()).collect(),
            values,
        },
        goals: d
            .indices
            .iter()
            .map(|i| if sn { Goal::LargerIsBetter } else { i.goal })
            .collect(),
        weights: d.indices.iter().map(|i| i.weight).collect(),
        sources: crate::commands::analyze::Sources::design(d.pooling, None),
        level_times: Some(d.factors.iter().map(|f| f.level_times_s.clone()).collect()),
        options: range_options(),
        pooling: d.pooling.unwrap_or_default(),
        published: None,
        interactions: l.interactions.clone(),
        replicates: Vec::new(),
        confirmations: Vec::new(),
    };
    analyze::run(&req)
}

fn optimum_of(a: &AnalyzeReport) -> Optimum {
    Optimum {
        levels: a.balance.notation.clone(),
        sequence: a.sequence.notation.clone(),
        ranges: a
            .indices
            .iter()
            .map(|ix| IndexRanges {
                index: ix.name.clone(),
                r: ix
                    .columns
                    .iter()
                    .filter(|c| c.role == Role::Factor)
                    .map(|c| c.r)
                    .collect(),
            })
            .collect(),
    }
}
