//! A simulated (or measured) shift's figures as the reports give them.

use hmcvt_sim::Outcome;

use crate::contract::indices::IndexFigures;
use crate::contract::run::{CommandRef, Figures};
use crate::input::design::{Quantity, RunPlan};

/// The value of a design quantity in a simulated shift; `None` where the
/// shift does not define it (no shift time when the speed never left its band).
pub fn quantity(o: &Outcome, q: Quantity) -> Option<f64> {
    quantity_of(&o.indices, q)
}

/// The value of a design quantity in a shift's indices (simulated or
/// measured from a trace).
pub fn quantity_of(i: &hmcvt_sim::ShiftIndices, q: Quantity) -> Option<f64> {
    Some(match q {
        Quantity::SpeedDropPercent => i.speed_drop_percent,
        Quantity::LoadCoefficient => i.load_coefficient,
        Quantity::HmShaftImpact => i.hm_impact_m_s3,
        Quantity::OutputImpact => i.output_impact_m_s3,
        Quantity::ShiftTimeS => i.shift_time_s?,
        Quantity::MinOutputSpeedRpm => i.min_output_speed_rpm,
        Quantity::MaxOutputTorqueNm => i.max_output_torque_nm,
        Quantity::FrictionWorkJ => i.clutches.iter().map(|c| c.friction_work_j).sum(),
    })
}

pub(super) fn figures(o: &Outcome) -> Figures {
    figures_of(&o.indices, o.e, o.settled, Some(&o.stats))
}

/// The report figures of a shift's indices (also for the range changes of a
/// continuous run).
pub fn figures_of(
    i: &hmcvt_sim::ShiftIndices,
    e: f64,
    settled: bool,
    stats: Option<&hmcvt_sim::RunStats>,
) -> Figures {
    Figures {
        e,
        indices: IndexFigures::from(i),
        settled,
        steps: stats.map(|s| s.steps),
        rhs_evals: stats.map(|s| s.rhs_evals),
    }
}

pub(super) fn commands(plan: &RunPlan) -> Vec<CommandRef> {
    plan.commands
        .iter()
        .map(|(c, t)| CommandRef {
            clutch: c.clone(),
            time_s: *t,
        })
        .collect()
}
