//! The Taguchi sections of the analyze and run reports: the interactions and
//! their two-way tables, the prediction at the recommended levels with
//! Taguchi's confidence interval, replicated responses (S/N ratios and
//! response tables) and the verdict of a confirmation run.
//!
//! Columns are 1-based here, as everywhere in the reports.

use schemars::JsonSchema;
use serde::Serialize;

/// A requested interaction and the columns that carry it.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct InteractionRef {
    /// `A×B`.
    pub label: String,
    /// The labels of its two factors.
    pub factors: [String; 2],
    /// 1-based columns of the array that carry it (one in a two-level
    /// array, two in a three-level one).
    pub columns: Vec<usize>,
}

impl From<&hmcvt_doe::Interaction> for InteractionRef {
    fn from(x: &hmcvt_doe::Interaction) -> Self {
        Self {
            label: x.label.clone(),
            factors: x.factors.clone(),
            columns: x.columns.iter().map(|c| c + 1).collect(),
        }
    }
}

/// The two-way table of an interaction for one index: the data of its
/// interaction plot.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TwoWayRef {
    /// The interaction, `A×B`.
    pub interaction: String,
    /// `means[i][j]`: mean response at level `i + 1` of the first factor and
    /// level `j + 1` of the second.
    pub means: Vec<Vec<f64>>,
}

/// One term of a prediction.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PredictionTermRef {
    /// Factor label, or interaction label `A×B`.
    pub label: String,
    /// 1-based level(s): one for a factor, two for an interaction.
    pub levels: Vec<usize>,
    /// Its contribution `K − ȳ` (for an interaction: cell mean − both main
    /// effects − ȳ).
    pub effect: f64,
    /// Degrees of freedom it counts in `n_eff`.
    pub df: usize,
}

/// The predicted mean at the recommended (balanced) levels, from the factors
/// the ANOVA did not pool, with Taguchi's confidence interval
/// `±sqrt(F(α; 1, ν_e)·V_e/n_eff)` (docs/taguchi.md).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PredictionRef {
    /// The 1-based level of every factor, in factor order.
    pub levels: Vec<usize>,
    /// Predicted mean.
    pub mean: f64,
    /// The terms in the prediction.
    pub terms: Vec<PredictionTermRef>,
    /// Factors left out because the ANOVA pooled them.
    pub left_out: Vec<String>,
    /// `N / (1 + Σ df)`.
    pub n_eff: f64,
    /// Risk α (0.05: 95 % confidence).
    pub alpha: f64,
    /// Error degrees of freedom `ν_e` (`null` without an error term).
    pub error_df: Option<usize>,
    /// Error mean square `V_e`.
    pub error_ms: Option<f64>,
    /// `F(α; 1, ν_e)`.
    pub f_critical: Option<f64>,
    /// `[lo, hi]` of the confidence interval of the mean.
    pub interval: Option<[f64; 2]>,
    /// Why there is no interval, when there is none.
    pub no_interval: Option<String>,
    /// Remarks (a pooled factor brought back by its interaction).
    pub notes: Vec<String>,
}

/// One factor of a response table.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ResponseRowRef {
    /// Factor label.
    pub label: String,
    /// Mean at each level.
    pub level_means: Vec<f64>,
    /// Largest − smallest level mean.
    pub delta: f64,
    /// 1 for the largest Delta; tied Deltas share a rank.
    pub rank: usize,
    /// Best levels, 1-based.
    pub best_levels: Vec<usize>,
}

/// A Minitab-style response table.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ResponseTableRef {
    /// `means` or `sn`.
    pub statistic: String,
    /// `smaller-is-better`, `larger-is-better` or `nominal-is-best`.
    pub goal: String,
    /// One row per factor.
    pub rows: Vec<ResponseRowRef>,
}

/// A replicated index: per-run means and S/N ratios with their response
/// tables. The index's own analysis (K/R, ANOVA) is of the per-run means.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ReplicatedRef {
    /// The S/N formula: `smaller_is_better`, `larger_is_better`,
    /// `nominal_is_best` or `nominal_is_best_variance`.
    pub sn: String,
    /// The replicates of every run, in run order.
    pub replicates: Vec<Vec<f64>>,
    /// S/N ratio of every run, dB.
    pub sn_ratios: Vec<f64>,
    /// Grand mean of the S/N ratios, dB.
    pub sn_mean: f64,
    /// Response table of the means.
    pub means_table: ResponseTableRef,
    /// Response table of the S/N ratios (larger is better).
    pub sn_table: ResponseTableRef,
}

/// The verdict of a confirmation run on one index.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct VerdictRef {
    /// Predicted mean (from [`PredictionRef`]).
    pub predicted: f64,
    /// Mean of the confirmation observations.
    pub observed: f64,
    /// Number of confirmation observations `r`.
    pub replicates: usize,
    /// `[lo, hi]` = predicted ± sqrt(F·V_e·(1/n_eff + 1/r)).
    pub interval: Option<[f64; 2]>,
    /// `confirmed`, `not_confirmed` or `no_interval`.
    pub verdict: String,
    /// Warnings, one sentence each: outside the physical domain, worse than
    /// the best run.
    pub warnings: Vec<String>,
}

impl From<&hmcvt_doe::Confirmation> for VerdictRef {
    fn from(c: &hmcvt_doe::Confirmation) -> Self {
        Self {
            predicted: c.predicted,
            observed: c.observed,
            replicates: c.replicates,
            interval: c.interval.map(|i| [i.lo, i.hi]),
            verdict: c.verdict.as_str().into(),
            warnings: c.flags.iter().map(hmcvt_doe::Flag::message).collect(),
        }
    }
}

impl PredictionRef {
    /// The report of a library prediction at `levels`.
    pub fn of(p: &hmcvt_doe::Prediction, levels: &[usize]) -> Self {
        Self {
            levels: levels.to_vec(),
            mean: p.mean,
            terms: p
                .terms
                .iter()
                .map(|t| PredictionTermRef {
                    label: t.label.clone(),
                    levels: t.levels.clone(),
                    effect: t.effect,
                    df: t.df,
                })
                .collect(),
            left_out: p.left_out.clone(),
            n_eff: p.n_eff,
            alpha: p.alpha,
            error_df: p.error.map(|e| e.df),
            error_ms: p.error.map(|e| e.ms),
            f_critical: p.error.map(|e| e.f_critical),
            interval: p.interval().map(|i| [i.lo, i.hi]),
            no_interval: p.no_interval.clone(),
            notes: p.notes.clone(),
        }
    }
}

impl ResponseTableRef {
    /// The report of a library response table.
    pub fn of(t: &hmcvt_doe::ResponseTable) -> Self {
        Self {
            statistic: match t.statistic {
                hmcvt_doe::Statistic::Means => "means".into(),
                hmcvt_doe::Statistic::SnRatio { .. } => "sn".into(),
            },
            goal: t.goal.as_str().into(),
            rows: t
                .rows
                .iter()
                .map(|r| ResponseRowRef {
                    label: r.label.clone(),
                    level_means: r.level_means.clone(),
                    delta: r.delta,
                    rank: r.rank,
                    best_levels: r.best_levels.clone(),
                })
                .collect(),
        }
    }
}
