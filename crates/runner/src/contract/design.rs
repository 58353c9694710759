//! What a report says of its design: enough to read the report without the
//! design file, in the terms the design used, resolved where the loader
//! resolved them (the array's name, every factor's column, the transmission
//! simulated). Not the input type: a report does not carry the design's file
//! references (`transmission.path`, `published.*_file`), which mean nothing
//! beside the report.

use hmcvt_sim::{OperatingCondition, Stages};
use schemars::JsonSchema;
use serde::Serialize;

use crate::contract::taguchi::InteractionRef;
use crate::input::design::continuous::{ContinuousPublished, LoadedContinuous};
use crate::input::design::{
    DesignNoise, FactorSpec, FixedCommand, IndexSpec, Loaded, ShiftSpec, SolverSpec,
};

/// The design of a report.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct DesignSummary {
    /// Short name (report file names are `<name>.json`, …).
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Longer description.
    pub description: String,
    /// The shift studied.
    pub shift: ShiftSpec,
    /// Operating condition of every run.
    pub condition: OperatingCondition,
    /// The transmission simulated (its name).
    pub transmission: String,
    /// The orthogonal array of the runs (`L9(3^4)`), `null` for explicit runs.
    pub array: Option<String>,
    /// The factors; `column` is the array column each one took.
    pub factors: Vec<FactorSpec>,
    /// Interactions analysed, with the columns that carry them.
    pub interactions: Vec<InteractionRef>,
    /// Labels of blank columns.
    pub blank_columns: Vec<String>,
    /// Clutches commanded at the same time in every run.
    pub fixed: Vec<FixedCommand>,
    /// When given, level and fixed times count from the first command, which
    /// is at this time on the simulator's clock, s.
    pub first_command_s: Option<f64>,
    /// The indices analysed, in report order, with goals and weights.
    pub indices: Vec<IndexSpec>,
    /// The design's ANOVA pooling rule (`null`: none asked; the analysis
    /// states the rule it used and who set it).
    pub pooling: Option<hmcvt_doe::Pooling>,
    /// The design's noise, as written (the drawn conditions are the report's
    /// `noise_conditions`).
    pub noise: Option<DesignNoise>,
    /// A run ends at the latest this long after its last command, s (`null`:
    /// the simulator's default).
    pub horizon_after_last_command_s: Option<f64>,
    /// Solver settings that differ from the simulator's defaults.
    pub solver: Option<SolverSpec>,
    /// Where the study's figures for this design come from, if it has any.
    pub published_source: Option<String>,
}

impl From<&Loaded> for DesignSummary {
    fn from(l: &Loaded) -> Self {
        let d = &l.design;
        let factors = d
            .factors
            .iter()
            .map(|f| FactorSpec {
                column: l
                    .columns
                    .iter()
                    .find(|c| c.role == hmcvt_doe::Role::Factor && c.label == f.label)
                    .map(|c| c.index + 1)
                    .or(f.column),
                ..f.clone()
            })
            .collect();
        Self {
            name: d.name.clone(),
            title: d.title.clone(),
            description: d.description.clone(),
            shift: d.shift.clone(),
            condition: d.condition,
            transmission: l.transmission.name.clone(),
            array: match d.experiment {
                crate::input::design::Experiment::Array(_) => Some(l.array.name().to_string()),
                crate::input::design::Experiment::Runs(_) => None,
            },
            factors,
            interactions: l.interactions.iter().map(InteractionRef::from).collect(),
            blank_columns: d.blank_columns.clone(),
            fixed: d.fixed.clone(),
            first_command_s: d.first_command_s,
            indices: d.indices.clone(),
            pooling: d.pooling,
            noise: d.noise.clone(),
            horizon_after_last_command_s: d.horizon_after_last_command_s,
            solver: d.solver,
            published_source: d.published.as_ref().map(|p| p.source.clone()),
        }
    }
}

/// The design of a continuous-run report.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ContinuousSummary {
    /// Short name.
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Longer description.
    pub description: String,
    /// Operating condition of the whole run.
    pub condition: OperatingCondition,
    /// The transmission simulated (its name).
    pub transmission: String,
    /// The drive through the ranges.
    pub continuous: Stages,
    /// Trace sample rate of the plot, Hz.
    pub trace_rate_hz: f64,
    /// What the study published about this run.
    pub published: Option<ContinuousPublished>,
}

impl From<&LoadedContinuous> for ContinuousSummary {
    fn from(l: &LoadedContinuous) -> Self {
        let d = &l.design;
        Self {
            name: d.name.clone(),
            title: d.title.clone(),
            description: d.description.clone(),
            condition: d.condition,
            transmission: l.transmission.name.clone(),
            continuous: d.continuous.clone(),
            trace_rate_hz: d.trace_rate_hz,
            published: d.published.clone(),
        }
    }
}
