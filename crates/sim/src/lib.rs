//! # hmcvt-sim
//!
//! The shift simulator of hmcvt: a pure, deterministic model of the study's
//! tractor hydromechanical CVT (paper.md §1–3) and its shift-quality
//! indices. No IO, no threads, no global state: the same inputs give the
//! same bits on any machine. `docs/model.md` states every equation, sign
//! convention and parameter.
//!
//! ## The model's pieces
//!
//! - **The transmission as data** ([`Transmission`], serde; the study's
//!   layout is embedded as [`Transmission::reference`] from
//!   `designs/hmcvt-reference.json`): rigid bodies with inertias, permanent
//!   couplings (gear pairs, the planetary constraint
//!   `ω_s + k·ω_r − (k+1)·ω_c = 0`), wet clutches and dog sleeves joining two
//!   bodies through ratios, the pump-controlled motor, the engine with its
//!   governor, the load (bench dynamometer and the tractor's inertia), and
//!   every range of the study's Table 1 as a set of engaged clutches.
//! - **Constrained dynamics** (internal; `docs/model.md` §2): couplings, sleeves and locked
//!   clutches are velocity constraints; each clutch mode is a null-space
//!   reduction (built once per mode and cached), which gives the
//!   accelerations, the torque in every locked clutch and the
//!   momentum-keeping projection at a lock-up. Redundant constraints (a
//!   tie-up) are dropped deterministically, never inverted. The study's 37
//!   clutch conditions ([`clutch_conditions`]) are just locked sets.
//! - **Torsional compliance** (optional `compliances`, SimulationX /
//!   Modelica `SpringDamper`): a spring `k` and damper `d` between two
//!   members, torque `T = k·φ + d·dφ/dt` on the twist `φ`, which is a state
//!   appended after the energy quadratures (a rigid transmission keeps its
//!   state and its bits). A force element, not a constraint: the bodies it
//!   joins are separate degrees of freedom; in a steady state it is rigid and
//!   wound up to `T/k`. `designs/hmcvt-compliant.json` puts the output
//!   driveline (4 Hz) and the HM output shaft on springs.
//! - **Stick-slip clutches** (Karnopp / Modelica `Clutch` semantics): a
//!   slipping clutch carries `(2/3)·π·(R1³ − R2³)·Z·μ(|Δω|)·p`, against its
//!   slip; a locked one its constraint torque up to `μ_s·K·p`.
//! - **Clutch pressure control** (paper eq. 10): delayed command, fill
//!   volume at the speed-valve flow, rise `κ_on = Q/C_h` to the main
//!   pressure, fall `κ_off`, kiss point. Piecewise linear, so its
//!   breakpoints are phase boundaries.
//! - **The hybrid integrator** ([`integrate`]): adaptive Dormand–Prince
//!   5(4) for a rigid transmission and, for one with damped compliances, an
//!   implicit–explicit Runge–Kutta pair implicit in the dampers only
//!   ([`integrate::Auto`]), with dense output and event location behind the
//!   [`integrate::Solver`] trait. Within a phase the mode is fixed and the right-hand side smooth;
//!   slip zero crossings, capacity limits, governor limits and stall are
//!   events.
//! - **Shifts and indices** ([`simulate`], [`ShiftIndices`]): a shift starts
//!   from the from-range's steady state ([`steady_state`]) at the
//!   synchronous displacement ratio ([`synchronous_ratio`]), integrates to
//!   settling or a horizon, and measures the study's indices I–IV, the shift
//!   time, extremes and per-clutch friction work on a fixed sample grid, so
//!   they do not depend on the solver's steps. [`simulate_continuous`] runs
//!   the study's Figure 11 sequence.
//!
//! ## Example
//!
//! ```
//! use hmcvt_sim::{OperatingCondition, Shift, Transmission, simulate};
//!
//! let t = Transmission::reference();
//! // F2(N) -> F3(P) at 1200 r/min, 100 N·m, 40 bar, 4 L/min: group 3
//! // (C6 off, C7 on) at 9.5 s, groups 1 and 2 at 10.0 s.
//! let shift = Shift::new("F2(N)", "F3(P)", OperatingCondition::shift_study())
//!     .at(&["C6", "C7"], 9.5)
//!     .at(&["C1", "C3", "C2", "C4"], 10.0);
//! let o = simulate(&t, &shift)?;
//! let i = &o.indices;
//! assert!((i.stable_output_speed_rpm / 1148.0 - 1.0).abs() < 0.02);
//! assert!(i.speed_drop_percent.abs() < 50.0 && i.load_coefficient > 1.0);
//! // Energy is accounted for: engine work = load + losses + stored.
//! assert!(o.energy.relative_residual() < 1e-3);
//! println!(
//!     "δ = {:.1} %, γ = {:.2}, IV = {:.1} m/s³, shift time {:?} s",
//!     i.speed_drop_percent, i.load_coefficient, i.output_impact_m_s3, i.shift_time_s
//! );
//! # Ok::<(), hmcvt_sim::SimError>(())
//! ```

pub mod integrate;

mod clutch;
mod compliance;
pub mod condition;
pub mod conditions;
mod continuous;
#[cfg(test)]
mod cross_check;
pub mod domain;
mod energy;
mod engine;
pub mod error;
mod hydrostatic;
pub mod indices;
mod load;
mod mode;
mod model;
mod options;
mod pressure;
mod ratio;
pub mod reference;
mod run;
mod shift;
pub mod steady;
mod system;
mod table;
mod trace;
pub mod transmission;

pub use condition::OperatingCondition;
pub use conditions::{ClutchCondition, clutch_conditions};
pub use continuous::{ContinuousOutcome, ContinuousRun, RangeChange, Stages, simulate_continuous};
pub use energy::EnergyBalance;
pub use error::{Result, SimError};
pub use indices::ShiftIndices;
pub use options::{Budget, SimOptions, SolverSettings};
pub use run::{ModeChange, RunStats};
pub use shift::{
    ClutchCommand, Outcome, Shift, Simulator, simulate, simulate_with, simulate_with_solver,
};
pub use steady::SteadyState;
pub use trace::{Trace, TraceRow};
pub use transmission::Transmission;

/// r/min per rad/s.
pub const RPM_PER_RAD_S: f64 = 30.0 / std::f64::consts::PI;

/// Steady state of `range` at displacement ratio `e` under `condition`.
pub fn steady_state(
    transmission: &Transmission,
    range: &str,
    e: f64,
    condition: &OperatingCondition,
) -> Result<SteadyState> {
    let model = model::Model::new(transmission)?;
    let r = model.range(range)?;
    steady::compute(&model, r, e, condition)
}

/// The displacement ratio at which `from` and `to` give the same steady
/// output speed (the synchronous switching point).
pub fn synchronous_ratio(
    transmission: &Transmission,
    from: &str,
    to: &str,
    condition: &OperatingCondition,
) -> Result<f64> {
    let model = model::Model::new(transmission)?;
    steady::synchronous_e(&model, model.range(from)?, model.range(to)?, condition)
}
