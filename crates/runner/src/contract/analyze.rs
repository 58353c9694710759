//! The JSON contract of `hmcvt analyze`: report types and their schema.
//!
//! These types are the interface other tools consume, so they are separate
//! from the library types they are filled from: a refactoring inside
//! `hmcvt-doe` must not change the JSON. Every number is unrounded (or, with
//! `--round-k`, exactly what the rounded computation produced).

use hmcvt_doe::{Goal, Role};
use schemars::JsonSchema;
use serde::Serialize;

use crate::contract::published::Comparison;
use crate::contract::taguchi::{
    InteractionRef, PredictionRef, ReplicatedRef, TwoWayRef, VerdictRef,
};

/// The report of one `hmcvt analyze` call.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct AnalyzeReport {
    /// Version of this format.
    pub schema_version: u32,
    /// Always `"analyze"`.
    pub kind: String,
    /// The array analysed.
    pub array: ArrayRef,
    /// The assigned columns, in the order given: factors, interaction
    /// columns, blank columns.
    pub columns: Vec<ColumnRef>,
    /// The interactions asked for (none: left out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interactions: Vec<InteractionRef>,
    /// The runs: 1-based levels of the assigned columns.
    pub runs: Vec<RunRef>,
    /// How the analysis was done.
    pub options: OptionsRef,
    /// One analysis per index, in the order of the responses file.
    pub indices: Vec<IndexReport>,
    /// The comprehensive balance over all indices.
    pub balance: BalanceReport,
    /// The switching sequence of the balanced levels.
    pub sequence: SequenceReport,
    /// Comparison with published figures, when `--published` was given.
    pub comparison: Option<Comparison>,
}

/// An orthogonal array.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ArrayRef {
    /// Name, e.g. `L9(3^4)`.
    pub name: String,
    /// Number of runs.
    pub runs: usize,
    /// Number of columns.
    pub columns: usize,
}

/// One assigned column.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ColumnRef {
    /// Label used in schemes.
    pub label: String,
    /// Descriptive name.
    pub name: String,
    /// A factor, an interaction or a blank column.
    pub role: Role,
    /// 1-based column of the array.
    pub column: usize,
    /// Number of levels.
    pub levels: usize,
    /// Time of each level (s), when level times were given.
    pub level_times: Option<Vec<f64>>,
}

/// One run of the design.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RunRef {
    /// 1-based run number.
    pub run: usize,
    /// 1-based level of every assigned column.
    pub levels: Vec<usize>,
}

/// Options of the analysis.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct OptionsRef {
    /// K and the mean were rounded to this many decimals first; `null` = exact.
    pub round_k: Option<u32>,
    /// Reduced-scheme rule: `half_of_largest` or `above_blank`.
    pub reduction: String,
    /// ANOVA pooling rule.
    pub pooling: String,
    /// Who set the goals: `command_line` (`--goals`; indices it does not
    /// name are smaller-is-better), `design`, or `default` (every index
    /// smaller-is-better).
    pub goals_from: SettingSource,
    /// Who set the weights: `command_line` (`--weights`), `design`, or
    /// `default` (equal weights).
    pub weights_from: SettingSource,
    /// Who set the pooling rule: `command_line` (`--pooling`), `design`
    /// (its `pooling`), or `default` (none).
    pub pooling_from: SettingSource,
}

/// Who set a setting of the analysis, so that no default is hidden.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SettingSource {
    /// A command-line option.
    CommandLine,
    /// The design file.
    Design,
    /// The tool's default.
    Default,
}

/// The analysis of one index.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct IndexReport {
    /// Index name from the responses header.
    pub name: String,
    /// What is best.
    pub goal: GoalKind,
    /// Target of a nominal-is-best index.
    pub target: Option<f64>,
    /// Weight in the comprehensive balance.
    pub weight: f64,
    /// The responses, in run order.
    pub responses: Vec<f64>,
    /// Grand mean.
    pub mean: f64,
    /// Level statistics per assigned column.
    pub columns: Vec<ColumnStats>,
    /// Scheme in the study's notation, e.g. `B3C2(C2B3)A3`.
    pub scheme: String,
    /// The scheme's factors in order.
    pub scheme_entries: Vec<SchemeEntryRef>,
    /// Reduced scheme in the study's notation.
    pub reduced_scheme: String,
    /// The reduced scheme's factors in order.
    pub reduced_scheme_entries: Vec<SchemeEntryRef>,
    /// `[lo, hi]` of the additive prediction over every level combination.
    pub interval_all: [f64; 2],
    /// `[lo, hi]` with the reduced scheme's factors fixed, all else free.
    pub interval_reduced: [f64; 2],
    /// `[lo, hi]` with every scheme factor fixed, blank columns free.
    pub interval_scheme: [f64; 2],
    /// Analysis of variance.
    pub anova: AnovaReport,
    /// Two-way tables of the interactions (none: left out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub two_way: Vec<TwoWayRef>,
    /// Replicates, S/N ratios and response tables, when the responses file
    /// holds replicates of this index (left out otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicated: Option<ReplicatedRef>,
    /// The predicted mean at the balanced levels with Taguchi's confidence
    /// interval.
    pub prediction: Option<PredictionRef>,
    /// The verdict of the confirmation observations (`analyze --confirm`;
    /// left out without them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub confirmation: Option<VerdictRef>,
}

/// Level statistics of one column for one index.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ColumnStats {
    /// Column label.
    pub label: String,
    /// Column name.
    pub name: String,
    /// A factor, an interaction or a blank column.
    pub role: Role,
    /// Sum of the responses per level.
    pub sums: Vec<f64>,
    /// Mean response per level (K1, K2, …).
    pub k: Vec<f64>,
    /// Range `max K − min K`.
    pub r: f64,
    /// Best levels, 1-based (several on a tie).
    pub best_levels: Vec<usize>,
}

/// One factor of a scheme.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SchemeEntryRef {
    /// Factor label.
    pub label: String,
    /// Best levels, 1-based.
    pub levels: Vec<usize>,
    /// Its R.
    pub r: f64,
    /// R-tie group, 0 for the largest R; equal ranks are tied.
    pub rank: usize,
}

/// ANOVA of one index.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct AnovaReport {
    /// One row per assigned column.
    pub rows: Vec<AnovaRowRef>,
    /// The error term, `null` when there are no error degrees of freedom.
    pub error: Option<AnovaErrorRef>,
    /// Total sum of squares about the mean.
    pub total_ss: f64,
    /// Total degrees of freedom, N − 1.
    pub total_df: usize,
    /// Remarks, e.g. why F is missing.
    pub notes: Vec<String>,
}

/// One ANOVA row.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct AnovaRowRef {
    /// Column label.
    pub label: String,
    /// A factor, an interaction or a blank column.
    pub role: Role,
    /// Sum of squares.
    pub ss: f64,
    /// Degrees of freedom.
    pub df: usize,
    /// Mean square.
    pub ms: f64,
    /// F ratio against the error, `null` without error.
    pub f: Option<f64>,
    /// p-value of F, `null` without error.
    pub p: Option<f64>,
    /// SS / total SS, %.
    pub contribution_percent: f64,
    /// (SS − df·MS_error) / total SS, %.
    pub pure_contribution_percent: Option<f64>,
    /// Pooled into the error.
    pub pooled: bool,
}

/// The ANOVA error term.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct AnovaErrorRef {
    /// Sum of squares.
    pub ss: f64,
    /// Degrees of freedom.
    pub df: usize,
    /// Mean square.
    pub ms: f64,
    /// Labels of the columns it is made of.
    pub sources: Vec<String>,
}

/// The comprehensive balance.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct BalanceReport {
    /// The chosen levels in the study's notation, e.g. `A3B3C2`.
    pub notation: String,
    /// One choice per factor.
    pub choices: Vec<ChoiceRef>,
}

/// The chosen level of one factor.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ChoiceRef {
    /// Factor label.
    pub label: String,
    /// Factor name.
    pub name: String,
    /// Chosen level, 1-based.
    pub level: usize,
    /// Weighted reduced-scheme votes per level.
    pub reduced_votes: Vec<f64>,
    /// Weighted full-scheme votes per level.
    pub full_votes: Vec<f64>,
    /// Indices whose reduced scheme chose this level.
    pub voters: Vec<String>,
    /// The rule that decided: `reduced_votes`, `full_scheme_tie_break`,
    /// `full_scheme_fallback` or `lowest_level`.
    pub decided: String,
}

/// The switching sequence.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SequenceReport {
    /// E.g. `C2, C8 → C4 → C5`.
    pub notation: String,
    /// `level_times` when times were given, otherwise `level_numbers`.
    pub ordered_by: String,
    /// The steps in time order.
    pub steps: Vec<StepRef>,
}

/// Factors switching together.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct StepRef {
    /// Time (s), or the level number when no times were given.
    pub time: f64,
    /// Factor names.
    pub factors: Vec<String>,
}

/// What is best for an index (a nominal index's target is beside it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum GoalKind {
    /// The smallest response is best.
    SmallerIsBetter,
    /// The largest response is best.
    LargerIsBetter,
    /// The response closest to the target is best.
    NominalIsBest,
}

impl From<Goal> for GoalKind {
    fn from(g: Goal) -> Self {
        match g {
            Goal::SmallerIsBetter => Self::SmallerIsBetter,
            Goal::LargerIsBetter => Self::LargerIsBetter,
            Goal::NominalIsBest { .. } => Self::NominalIsBest,
        }
    }
}

impl std::fmt::Display for GoalKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::SmallerIsBetter => "smaller-is-better",
            Self::LargerIsBetter => "larger-is-better",
            Self::NominalIsBest => "nominal-is-best",
        })
    }
}
