//! The JSON contract of `hmcvt run` and `hmcvt reproduce`.
//!
//! Like [`crate::contract::analyze`], these types are the interface, separate from the
//! simulator's own types. Every report carries [`crate::contract::SCHEMA_VERSION`].

use schemars::JsonSchema;
use serde::Serialize;

use crate::contract::analyze::AnalyzeReport;
use crate::contract::design::DesignSummary;
use crate::contract::indices::IndexFigures;
use crate::input::design::SameSchedule;

/// The report of one design.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RunReport {
    /// Version of this format.
    pub schema_version: u32,
    /// Always `"run"`.
    pub kind: String,
    /// The design: what of it the report's reader needs.
    pub design: DesignSummary,
    /// Every run, in run order, failed ones included.
    pub runs: Vec<RunRecord>,
    /// Range analysis, ANOVA, balance and sequence of the simulated indices;
    /// `null` when the runs do not form an orthogonal array or runs failed.
    pub analysis: Option<AnalyzeReport>,
    /// Ranking of the runs by the weighted indices (every design).
    pub ranking: Ranking,
    /// The balanced levels simulated, against the additive model's prediction.
    pub confirmation: Option<Confirmation>,
    /// This model's figures beside the study's.
    pub published: Option<SideBySide>,
    /// Runs that are one schedule shifted in time: they simulate the same
    /// shift (empty when there are none).
    pub same_schedule: Vec<SameSchedule>,
    /// The design's noise conditions (absent without noise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub noise_conditions: Vec<NoiseCondition>,
    /// Things the reader must know: failed runs, skipped analyses.
    pub warnings: Vec<String>,
}

/// One simulated run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RunRecord {
    /// 1-based run number.
    pub run: usize,
    /// 1-based level of every factor.
    pub levels: Vec<usize>,
    /// Command time of every switching clutch.
    pub commands: Vec<CommandRef>,
    /// Whether the simulation finished.
    pub status: RunStatus,
    /// The simulator's error, for a failed run.
    pub error: Option<String>,
    /// The design's indices in design order (`null` for a failed run).
    pub responses: Vec<Option<f64>>,
    /// Every figure of the shift (`null` for a failed run, and with noise,
    /// where each noise condition has its own).
    pub figures: Option<Figures>,
    /// With the design's noise: the run under each noise condition, in
    /// draw order (absent without noise). `responses` are then their means.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub noise: Vec<NoiseRun>,
    /// With the design's noise: each index's S/N ratio over the noise
    /// conditions, dB, by its goal (`null` when a condition failed or the
    /// ratio is undefined; absent without noise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sn: Vec<Option<f64>>,
}

/// One run under one noise condition.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct NoiseRun {
    /// 1-based noise condition.
    pub condition: usize,
    /// The simulator's error, when it failed.
    pub error: Option<String>,
    /// The design's indices in design order.
    pub responses: Vec<Option<f64>>,
    /// Every figure of the shift (`null` when it failed).
    pub figures: Option<Figures>,
}

/// One drawn noise condition of a design.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct NoiseCondition {
    /// 1-based condition.
    pub condition: usize,
    /// The value of every noise factor (its draw, or its level in the outer
    /// array's row), in the design's order: an offset of a condition value,
    /// a factor on a scale.
    pub draws: Vec<f64>,
    /// The operating condition it runs at.
    pub operating: hmcvt_sim::OperatingCondition,
}

/// Whether a simulation finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// It finished; its figures are in the report.
    Ok,
    /// The simulator gave up; the report holds its error.
    Failed,
}

/// A clutch command.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct CommandRef {
    /// Clutch name.
    pub clutch: String,
    /// Command time, s on the study's clock.
    pub time_s: f64,
}

/// The figures of one simulated shift: its indices, the one type
/// `hmcvt simulate` and `hmcvt indices` report too ([`IndexFigures`], its
/// fields inline in the JSON), and what the simulation says of itself.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Figures {
    /// Displacement ratio held during the shift (the synchronous value).
    pub e: f64,
    /// Every index of the shift.
    #[serde(flatten)]
    pub indices: IndexFigures,
    /// Whether the run settled before its horizon.
    pub settled: bool,
    /// Accepted integration steps (`null` for a range change inside a
    /// continuous run, whose solver work is the whole run's).
    pub steps: Option<usize>,
    /// Right-hand-side evaluations (`null` likewise).
    pub rhs_evals: Option<usize>,
}

/// Runs ranked by their weighted index ranks (rule in `docs/design.md`).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Ranking {
    /// Weighted rank sum per run (smaller is better; `null` for a failed run).
    pub score: Vec<Option<f64>>,
    /// The best run (1-based), `null` if every run failed.
    pub best_run: Option<usize>,
}

/// The confirmation run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Confirmation {
    /// The balanced levels, e.g. `A3B3C2`.
    pub levels: String,
    /// The switching sequence they give.
    pub sequence: String,
    /// Its commands.
    pub commands: Vec<CommandRef>,
    /// Per index: predicted by the additive model, and simulated.
    pub indices: Vec<PredictedSimulated>,
    /// The simulator's error if the confirmation run failed.
    pub error: Option<String>,
    /// Its figures.
    pub figures: Option<Figures>,
}

impl Confirmation {
    /// Its commands as `(clutch, time_s)`, as plans and plots take them.
    pub fn schedule(&self) -> Vec<(String, f64)> {
        self.commands
            .iter()
            .map(|c| (c.clutch.clone(), c.time_s))
            .collect()
    }
}

/// One index of the confirmation run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PredictedSimulated {
    /// Index name.
    pub name: String,
    /// Additive-model prediction at the balanced levels.
    pub predicted: f64,
    /// Simulated value (`null` if the run failed).
    pub simulated: Option<f64>,
    /// Best simulated value among the array's runs.
    pub best_of_runs: Option<f64>,
    /// The simulated value judged against Taguchi's prediction and
    /// confidence interval at the balanced levels (`IndexReport.prediction`;
    /// r = 1): confirmed or not, with warnings. `null` if the run failed.
    pub verdict: Option<crate::contract::taguchi::VerdictRef>,
    /// With noise: the confirmation run's value under each noise condition
    /// (`simulated` is their mean; absent without noise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub replicates: Vec<Option<f64>>,
}

/// This model's figures beside the study's.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SideBySide {
    /// Where the study's figures come from.
    pub source: String,
    /// Per-run responses: `[run][index]` study and model (when the study printed them).
    pub responses: Vec<Pair>,
    /// Other per-run figures (Table 7).
    pub run_figures: Vec<Pair>,
    /// Range-analysis figures (R, schemes, intervals).
    pub analysis: Vec<Pair>,
    /// Whether the study published a range analysis this design's report
    /// has no counterpart for (the runs were not analysed).
    pub analysis_unmatched: bool,
    /// The study's sequence and this model's.
    pub sequence: Option<TextPair>,
    /// The study's best run and this model's.
    pub best_run: Option<BestRunPair>,
    /// The study's remarks.
    pub notes: Vec<String>,
}

/// A figure, the study's and this model's.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Pair {
    /// Run (1-based) for per-run figures.
    pub run: Option<usize>,
    /// Index name, when the figure belongs to one.
    pub index: Option<String>,
    /// Figure id (`speed_drop_percent`, `r.A`, `scheme`, …).
    pub figure: String,
    /// The study's value (a number or a scheme).
    pub study: serde_json::Value,
    /// This model's value.
    pub model: serde_json::Value,
}

/// A textual conclusion, the study's and this model's.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TextPair {
    /// The study's.
    pub study: String,
    /// This model's.
    pub model: String,
    /// This model's whole schedule (the confirmation run's commands, fixed
    /// clutches included), when there is one.
    pub model_schedule: Option<String>,
    /// Whether they agree: the same notation, or the model's schedule
    /// follows the study's order.
    pub agree: bool,
}

/// The best run, the study's and this model's.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct BestRunPair {
    /// The study's.
    pub study: usize,
    /// This model's (`null` if every run failed).
    pub model: Option<usize>,
    /// Whether they are the same.
    pub agree: bool,
}
