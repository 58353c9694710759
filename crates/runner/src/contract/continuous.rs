//! The report of a continuous run: the figures of every range change, the
//! energy balance and the solver's work.

use schemars::JsonSchema;
use serde::Serialize;

use crate::contract::design::ContinuousSummary;
use crate::contract::run::{Figures, RunStatus};

/// The report of a continuous run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ContinuousReport {
    /// Version of this format.
    pub schema_version: u32,
    /// Always `"continuous"`.
    pub kind: String,
    /// The design: what of it the report's reader needs.
    pub design: ContinuousSummary,
    /// Whether the simulation finished.
    pub status: RunStatus,
    /// The simulator's error when the run failed.
    pub error: Option<String>,
    /// Every range change in time order.
    pub range_changes: Vec<RangeChangeRef>,
    /// Energy balance over the whole run.
    pub energy: Option<EnergyRef>,
    /// Solver work of the whole run.
    pub solver: Option<SolverRef>,
}

/// Solver work of a run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SolverRef {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Phases (a new phase starts at every event).
    pub phases: usize,
}

/// One range change of the run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RangeChangeRef {
    /// `F(H) -> F1(P)`.
    pub shift: String,
    /// When the clutches were commanded, s.
    pub at_s: f64,
    /// Its figures, judged over the hold after the change.
    pub figures: Figures,
}

/// The energy balance of the run, J.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct EnergyRef {
    /// Work of the engine.
    pub engine_work_j: f64,
    /// Work on the load.
    pub load_work_j: f64,
    /// Friction work of the clutches.
    pub friction_work_j: f64,
    /// Leakage loss of the hydrostatic unit.
    pub leakage_loss_j: f64,
    /// Residual of the balance relative to the engine work.
    pub relative_residual: f64,
}
