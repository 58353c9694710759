//! An optional sampled trace of a run, for plots and checks.

use serde::{Deserialize, Serialize};

/// One row of a trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Time, s (study clock).
    pub t_s: f64,
    /// Input shaft speed, r/min.
    pub input_rpm: f64,
    /// HM output shaft speed, r/min.
    pub hm_output_rpm: f64,
    /// Output shaft speed, r/min.
    pub output_rpm: f64,
    /// Output shaft torque at the transducer, N·m.
    pub output_torque_nm: f64,
    /// Engine torque, N·m.
    pub engine_torque_nm: f64,
    /// Displacement ratio e.
    pub e: f64,
    /// Loop pressure difference, bar.
    pub delta_p_bar: f64,
    /// Every body's speed, r/min, in body order.
    pub body_rpm: Vec<f64>,
    /// Oil pressure per clutch, bar.
    pub clutch_pressure_bar: Vec<f64>,
    /// Slip per clutch, rad/s.
    pub clutch_slip_rad_s: Vec<f64>,
    /// Torque per clutch (on member A), N·m.
    pub clutch_torque_nm: Vec<f64>,
    /// Whether each clutch is locked.
    pub clutch_locked: Vec<bool>,
    /// Twist per compliance, rad (empty in a rigid drivetrain).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliance_twist_rad: Vec<f64>,
    /// Torque `T = k·φ + d·dφ/dt` per compliance, N·m.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliance_torque_nm: Vec<f64>,
}

/// A sampled trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Sample spacing, s.
    pub dt_s: f64,
    /// Body names (columns of `body_rpm`).
    pub body_names: Vec<String>,
    /// Clutch names (columns of the clutch vectors).
    pub clutch_names: Vec<String>,
    /// Compliance names (columns of the compliance vectors).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliance_names: Vec<String>,
    /// Rows in time order.
    pub rows: Vec<TraceRow>,
}

impl Trace {
    /// Output shaft impact series, rad/s³, on the trace's rows (`None` at
    /// the ends); see [`crate::indices::impact_series`].
    pub fn output_impact(&self, span_s: f64) -> Vec<Option<f64>> {
        let w: Vec<f64> = self
            .rows
            .iter()
            .map(|r| r.output_rpm / crate::RPM_PER_RAD_S)
            .collect();
        crate::indices::impact_series(&w, self.dt_s, span_s)
    }
}
