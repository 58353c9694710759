//! The energy balance of a run.

use serde::{Deserialize, Serialize};

/// `engine work = load work + friction work + leakage loss + damping loss +
/// lock-up loss + ΔE_kinetic + ΔE_hydraulic + ΔE_spring + residual`, all
/// in J. The damping loss and the spring energy are those of the
/// compliances (zero in a rigid drivetrain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    /// ∫ T_e·ω_e dt.
    pub engine_work_j: f64,
    /// ∫ (T_load + rolling)·|ω_o| dt.
    pub load_work_j: f64,
    /// Σ over clutches of ∫ T·Δω dt (friction and drag).
    pub friction_work_j: f64,
    /// Per clutch, in clutch order.
    pub friction_work_by_clutch_j: Vec<f64>,
    /// ∫ C_l·Δp² dt.
    pub leakage_loss_j: f64,
    /// Σ over compliances of ∫ d·(dφ/dt)² dt.
    #[serde(default)]
    pub damping_loss_j: f64,
    /// Kinetic energy lost in the momentum-keeping projection at lock-ups
    /// (vanishes with the event tolerance).
    pub lockup_loss_j: f64,
    /// ½ωᵀJω at the end minus at the start.
    pub kinetic_energy_change_j: f64,
    /// ½(V/βe)Δp² at the end minus at the start.
    pub hydraulic_energy_change_j: f64,
    /// Σ over compliances of ½kφ² at the end minus at the start.
    #[serde(default)]
    pub spring_energy_change_j: f64,
    /// What is left; zero up to the solver's error.
    pub residual_j: f64,
}

impl EnergyBalance {
    /// `|residual| / engine work`.
    pub fn relative_residual(&self) -> f64 {
        self.residual_j.abs() / self.engine_work_j.abs().max(f64::MIN_POSITIVE)
    }
}
