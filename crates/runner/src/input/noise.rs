//! Noise factors: what a sweep's outer replicates and a design's `noise`
//! vary (load torque, engine speed, pressures, clutch friction and
//! actuator rates, inertias), and their distributions (docs/taguchi.md,
//! docs/scale-out.md). The draws themselves are made by the commands
//! (`commands::noise`), bit-identical on every platform.

use hmcvt_sim::Transmission;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{num, one_line};

/// What a grid axis or a noise factor changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Engine governor set speed, r/min.
    EngineSpeedRpm,
    /// Load torque at the output shaft, N·m.
    LoadTorqueNm,
    /// Main circuit pressure, bar.
    MainPressureBar,
    /// Speed-valve flow, L/min.
    SpeedValveFlowLMin,
    /// Factor on the pressure rise and fall rates κ_on and κ_off of the
    /// clutches' actuators.
    KappaScale,
    /// Factor on the static and kinetic friction coefficients μ of the
    /// clutches' linings.
    MuScale,
    /// Factor on the moments of inertia of bodies.
    InertiaScale,
}

impl Parameter {
    /// The snake_case name, as in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            Parameter::EngineSpeedRpm => "engine_speed_rpm",
            Parameter::LoadTorqueNm => "load_torque_nm",
            Parameter::MainPressureBar => "main_pressure_bar",
            Parameter::SpeedValveFlowLMin => "speed_valve_flow_l_min",
            Parameter::KappaScale => "kappa_scale",
            Parameter::MuScale => "mu_scale",
            Parameter::InertiaScale => "inertia_scale",
        }
    }

    /// Whether it is an operating-condition value (set by the grid, offset
    /// by noise) rather than a scale factor (multiplied).
    pub fn is_condition(self) -> bool {
        matches!(
            self,
            Parameter::EngineSpeedRpm
                | Parameter::LoadTorqueNm
                | Parameter::MainPressureBar
                | Parameter::SpeedValveFlowLMin
        )
    }

    pub(crate) fn on_clutches(self) -> bool {
        matches!(self, Parameter::KappaScale | Parameter::MuScale)
    }
}

/// Noise replicates: every condition is run `replicates` times, replicate r
/// with the same drawn noise values in every condition and run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    /// Seed of the draws.
    pub seed: u64,
    /// Replicates per condition, at least 2 (and at most 100 000 runs per
    /// condition with the design's runs).
    #[schemars(range(min = 2, max = MAX_SIMULATIONS))]
    pub replicates: usize,
    /// The noise factors.
    pub factors: Vec<NoiseFactor>,
}

/// One noise factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoiseFactor {
    /// What it changes: a scale is multiplied by the draw, a condition value
    /// is offset by it.
    pub parameter: Parameter,
    /// For `kappa_scale` and `mu_scale`: the clutches (default: all).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clutches: Vec<String>,
    /// For `inertia_scale`: the bodies (default: all).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<String>,
    /// The distribution of the draws.
    pub distribution: Distribution,
}

/// A distribution of noise draws.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, ≥ 0.
        sd: f64,
    },
    /// Uniform on [low, high).
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end, ≥ low.
        high: f64,
    },
}

/// Most simulations of one noise block: a sweep condition's (replicates ×
/// design runs) or a design's, held in memory while they are analysed.
pub const MAX_SIMULATIONS: u64 = 100_000;

/// Checks a noise block at `place` (`noise`): at least 2 replicates, at
/// least one factor, finite distributions; `bad(place, message)` makes the
/// error.
pub fn check(
    n: &Noise,
    place: &str,
    bad: &impl Fn(&str, String) -> anyhow::Error,
) -> anyhow::Result<()> {
    if n.replicates < 2 {
        return Err(bad(
            &format!("{place}.replicates"),
            format!(
                "{} replicates, at least 2 (S/N ratios need a spread)",
                n.replicates
            ),
        ));
    }
    if n.factors.is_empty() {
        return Err(bad(&format!("{place}.factors"), "no noise factor".into()));
    }
    for (f, nf) in n.factors.iter().enumerate() {
        let place = format!("{place}.factors[{f}].distribution");
        match nf.distribution {
            Distribution::Normal { mean, sd } => {
                if !mean.is_finite() {
                    return Err(bad(&format!("{place}.normal.mean"), not_finite(mean)));
                }
                if !sd.is_finite() || sd < 0.0 {
                    return Err(bad(
                        &format!("{place}.normal.sd"),
                        format!("{} is not a finite number ≥ 0", num(sd)),
                    ));
                }
            }
            Distribution::Uniform { low, high } => {
                if !low.is_finite() {
                    return Err(bad(&format!("{place}.uniform.low"), not_finite(low)));
                }
                if !high.is_finite() || high < low {
                    return Err(bad(
                        &format!("{place}.uniform.high"),
                        format!("{} is not a finite number ≥ low ({})", num(high), num(low)),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Checks what a grid axis or noise factor at `place` selects: clutches
/// only for the clutch scales, bodies only for the inertia scale, and every
/// name known to `transmission`.
pub fn check_selector(
    place: &str,
    p: Parameter,
    clutches: &[String],
    bodies: &[String],
    transmission: &Transmission,
    bad: &impl Fn(&str, String) -> anyhow::Error,
) -> anyhow::Result<()> {
    if !p.on_clutches() && !clutches.is_empty() {
        return Err(bad(
            &format!("{place}.clutches"),
            format!("{} applies to no clutch", p.as_str()),
        ));
    }
    if p != Parameter::InertiaScale && !bodies.is_empty() {
        return Err(bad(
            &format!("{place}.bodies"),
            format!("{} applies to no body", p.as_str()),
        ));
    }
    for (j, c) in clutches.iter().enumerate() {
        if !transmission.clutches.iter().any(|k| &k.name == c) {
            let known: Vec<&str> = transmission
                .clutches
                .iter()
                .map(|k| k.name.as_str())
                .collect();
            return Err(bad(
                &format!("{place}.clutches[{j}]"),
                format!(
                    "unknown clutch \"{}\" (known: {})",
                    one_line(c),
                    known.join(", ")
                ),
            ));
        }
    }
    for (j, b) in bodies.iter().enumerate() {
        if !transmission.bodies.iter().any(|k| &k.name == b) {
            return Err(bad(
                &format!("{place}.bodies[{j}]"),
                format!("unknown body \"{}\"", one_line(b)),
            ));
        }
    }

    Ok(())
}

fn not_finite(v: f64) -> String {
    format!("{} is not finite", num(v))
}
