//! The design file format: what `designs/*.json` with `experiment` holds
//! (docs/design.md); its JSON Schema is printed by `hmcvt schema design`.

use std::collections::BTreeMap;

use hmcvt_doe::Goal;
use hmcvt_sim::{OperatingCondition, Transmission};

use super::goal;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::input;

/// A design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Short name, used for report file names (`reports/<name>.json`).
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Longer description.
    #[serde(default)]
    pub description: String,
    /// The shift studied.
    pub shift: ShiftSpec,
    /// Operating condition of every run.
    pub condition: OperatingCondition,
    /// The transmission: the embedded reference (default) or a file.
    #[serde(default)]
    pub transmission: TransmissionRef,
    /// Which runs are made.
    pub experiment: Experiment,
    /// The factors. Without `column`s and `interactions` they take the
    /// array's columns 1, 2, 3, … in order; otherwise each factor keeps its
    /// `column` and the others take the lowest free columns with their level
    /// count that keep the interactions' columns free (docs/taguchi.md).
    pub factors: Vec<FactorSpec>,
    /// Interactions of two factors whose columns are reserved and analysed,
    /// e.g. `"A×B"` (also `"AxB"`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interactions: Vec<String>,
    /// Labels of blank columns, on the lowest columns left after the factors
    /// (and interactions).
    #[serde(default)]
    pub blank_columns: Vec<String>,
    /// Clutches commanded at the same time in every run.
    #[serde(default)]
    pub fixed: Vec<FixedCommand>,
    /// When given, every level time and fixed time counts from the first
    /// command, which is at this time on the simulator's clock, s (the
    /// earliest of them is then 0). Without it, times are on the
    /// simulator's clock (the study's).
    #[serde(default)]
    pub first_command_s: Option<f64>,
    /// The indices analysed, in report order.
    pub indices: Vec<IndexSpec>,
    /// The ANOVA pooling rule: `none` (the default: the error is the blank
    /// and unassigned columns), `below_error_mean_square` (Taguchi's:
    /// factors whose mean square is below the error's join it, from the
    /// smallest) or `smallest_until_half` (Roy's). A saturated array (no
    /// free column, like the study's L9s) gets a confidence interval only
    /// with pooling (docs/taguchi.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pooling: Option<hmcvt_doe::Pooling>,
    /// Noise conditions: drawn with the sweep's noise factors (`{"seed",
    /// "replicates", "factors"}`), or the rows of an outer orthogonal array
    /// (`{"array": "L4", "factors": [{"parameter", "levels"}]}`). Every run
    /// is simulated under each; each index's response of a run is their
    /// mean, with an S/N ratio over them (docs/taguchi.md). Without it every
    /// run is simulated once: the model is deterministic, so plain
    /// replicates would be identical.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<super::noise::DesignNoise>,
    /// A run ends at the latest this long after its last command, s (it
    /// ends earlier once settled). Default: the simulator's.
    #[serde(default)]
    pub horizon_after_last_command_s: Option<f64>,
    /// Solver settings that differ from the simulator's defaults.
    #[serde(default)]
    pub solver: Option<SolverSpec>,
    /// What the study published for this design.
    #[serde(default)]
    pub published: Option<PublishedFigures>,
}

/// Solver settings of a design; each one left out keeps the simulator's
/// default (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Relative tolerance of the step-size control.
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the step-size control.
    #[serde(default)]
    pub atol: Option<f64>,
    /// Largest step, s.
    #[serde(default)]
    pub h_max_s: Option<f64>,
    /// Most accepted steps in one phase (between two events) before the run
    /// is given up as failed.
    #[serde(default)]
    pub max_steps_per_phase: Option<usize>,
}

/// A shift: from one range of the transmission to another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShiftSpec {
    /// Range before the shift, e.g. `F2(N)`.
    pub from: String,
    /// Range after the shift, e.g. `F3(P)`.
    pub to: String,
}

/// Where the transmission description comes from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TransmissionRef {
    /// The reference layout compiled into the tool (`designs/hmcvt-reference.json`).
    #[default]
    Embedded,
    /// A transmission file, relative to the design file.
    Path(String),
}

impl TransmissionRef {
    /// The transmission it names; `read(place, rel)` reads a file relative
    /// to the design.
    pub fn load(
        &self,
        read: &impl Fn(&str, &str) -> anyhow::Result<(String, String)>,
    ) -> anyhow::Result<Transmission> {
        match self {
            TransmissionRef::Embedded => Ok(Transmission::reference()),
            TransmissionRef::Path(p) => {
                let (name, t) = read("transmission.path", p)?;
                Transmission::from_json(&t).map_err(|e| input(format!("{name}: {e}")))
            }
        }
    }
}

/// The runs of an experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Experiment {
    /// An orthogonal array by name (`L9`); factors and blank columns take its
    /// columns in order.
    Array(String),
    /// Explicit runs: the 1-based level of every factor in each run.
    Runs(Vec<Vec<usize>>),
}

/// A factor: clutches that switch together, and the time of each level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// Label in schemes, a run of letters (`A`).
    pub label: String,
    /// The 1-based column of the array it takes (as `hmcvt array choose`
    /// prints it); by default the next one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column: Option<usize>,
    /// Name in sequences (`group 1`).
    pub name: String,
    /// The clutches commanded at this factor's time.
    pub clutches: Vec<String>,
    /// Command time of each level, s on the study's clock.
    pub level_times_s: Vec<f64>,
}

/// Clutches commanded at one fixed time in every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FixedCommand {
    /// The clutches.
    pub clutches: Vec<String>,
    /// Command time, s on the study's clock.
    pub time_s: f64,
}

/// A shift-quality index to analyse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IndexSpec {
    /// Name in tables (`I`).
    pub name: String,
    /// What is measured.
    pub quantity: Quantity,
    /// What is best.
    #[serde(default = "goal::smaller", with = "goal")]
    #[schemars(schema_with = "goal::schema")]
    pub goal: Goal,
    /// Weight in the comprehensive balance.
    #[serde(default = "one")]
    pub weight: f64,
    /// With `noise`: the S/N ratio over the noise conditions. Default: the
    /// goal's (`smaller_is_better`, `larger_is_better`, `nominal_is_best`);
    /// `nominal_is_best_variance` (−10·log10 s²) for a nominal target of 0
    /// or values of both signs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sn: Option<hmcvt_doe::SnKind>,
}

impl IndexSpec {
    /// The S/N formula of this index: its own, or its goal's.
    pub fn sn_kind(&self) -> hmcvt_doe::SnKind {
        use hmcvt_doe::{Goal, SnKind};
        self.sn.unwrap_or(match self.goal {
            Goal::SmallerIsBetter => SnKind::SmallerIsBetter,
            Goal::LargerIsBetter => SnKind::LargerIsBetter,
            Goal::NominalIsBest { .. } => SnKind::NominalIsBest,
        })
    }
}

fn one() -> f64 {
    1.0
}

/// A measured quantity of a shift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Index I: output speed drop δ, % (signed: negative when the speed rises).
    SpeedDropPercent,
    /// Index II: dynamic load coefficient γ = T_max / T_stable.
    LoadCoefficient,
    /// Index III: maximum impact of the HM power output shaft.
    HmShaftImpact,
    /// Index IV: maximum impact of the output shaft.
    OutputImpact,
    /// Shift time, s.
    ShiftTimeS,
    /// Lowest output speed, r/min.
    MinOutputSpeedRpm,
    /// Highest output torque, N·m.
    MaxOutputTorqueNm,
    /// Friction work of all clutches, J.
    FrictionWorkJ,
}

/// What the study published for a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PublishedFigures {
    /// Where the figures come from (`Tables 3-6`).
    pub source: String,
    /// The study's responses: a response CSV (as `hmcvt analyze` reads),
    /// relative to the design file, one row per run.
    #[serde(default)]
    pub responses_file: Option<String>,
    /// The study's range analysis (K, R, schemes, intervals): a
    /// published-figures file (docs/analyze.md), relative to the design file.
    #[serde(default)]
    pub analysis_file: Option<String>,
    /// Other printed figures per run (`min_output_speed_rpm`, …), run order.
    #[serde(default)]
    pub run_figures: Vec<BTreeMap<String, f64>>,
    /// The study's conclusion as a switching sequence (`C2, C8 → C4 → C5`).
    #[serde(default)]
    pub sequence: Option<String>,
    /// The run the study found best (1-based).
    #[serde(default)]
    pub best_run: Option<usize>,
    /// Anything else worth saying beside the figures.
    #[serde(default)]
    pub notes: Vec<String>,
    /// Inconsistencies in the study's own figures for this design
    /// (`paper.md` §6), for the list of the study's errors.
    #[serde(default)]
    pub inconsistencies: Vec<String>,
}
