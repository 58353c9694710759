//! Continuous-run design files: the study's Figure 11, a drive through a
//! sequence of ranges with the displacement ratio swept inside each stage.
//!
//! Such a file has a top-level `continuous` object instead of `experiment`
//! and `factors`; [`is_continuous`] tells the two kinds apart. The run is
//! one simulation (`crate::commands::run::continuous`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use hmcvt_sim::{ContinuousRun, OperatingCondition, Stages, Transmission};

use super::types::TransmissionRef;
use crate::error::input;

/// A continuous-run design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContinuousDesign {
    /// Short name, used for report file names.
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Longer description.
    #[serde(default)]
    pub description: String,
    /// Operating condition of the whole run.
    pub condition: OperatingCondition,
    /// The transmission: the embedded reference (default) or a file.
    #[serde(default)]
    pub transmission: TransmissionRef,
    /// The drive through the ranges.
    pub continuous: Stages,
    /// Trace sample rate for the plot, Hz (at least 100 so the impact, a
    /// 10 ms second difference, can be drawn).
    #[serde(default = "default_trace_rate")]
    pub trace_rate_hz: f64,
    /// What the study published about this run.
    #[serde(default)]
    pub published: Option<ContinuousPublished>,
}

fn default_trace_rate() -> f64 {
    200.0
}

/// Longest continuous run, s.
pub const MAX_LENGTH_S: f64 = 600.0;

/// The study's account of the run: it publishes a figure, not numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContinuousPublished {
    /// Where.
    pub source: String,
    /// What the study says the figure shows.
    #[serde(default)]
    pub notes: Vec<String>,
}

/// A loaded continuous design.
#[derive(Debug, Clone)]
pub struct LoadedContinuous {
    /// As written.
    pub design: ContinuousDesign,
    /// The file it came from.
    pub origin: String,
    /// The transmission it runs on.
    pub transmission: Transmission,
}

/// Whether design text is a continuous-run design (has a top-level
/// `continuous` key). Text that is no JSON object is not.
pub fn is_continuous(text: &str) -> bool {
    serde_json::from_str::<serde_json::Map<String, serde_json::Value>>(text)
        .is_ok_and(|m| m.contains_key("continuous"))
}

/// Parses and validates a continuous design; `read(place, rel)` reads a file
/// it refers to.
pub fn parse(
    text: &str,
    origin: &str,
    read: impl Fn(&str, &str) -> anyhow::Result<(String, String)>,
) -> anyhow::Result<LoadedContinuous> {
    let design: ContinuousDesign = crate::input::json::deserialize(text, origin)?;
    let bad = |place: &str, msg: String| input(format!("{origin}: {place}: {msg}"));
    let transmission = design.transmission.load(&read)?;
    if design.name.is_empty()
        || !design
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-')
    {
        return Err(bad(
            "name",
            format!(
                "\"{}\" must be letters, digits and '-' (it names report files)",
                design.name.escape_default()
            ),
        ));
    }
    let c = &design.continuous;
    if c.ranges.len() < 2 {
        return Err(bad("continuous.ranges", "needs at least two ranges".into()));
    }
    for (i, r) in c.ranges.iter().enumerate() {
        if !transmission.ranges.iter().any(|t| &t.name == r) {
            let known: Vec<&str> = transmission
                .ranges
                .iter()
                .map(|t| t.name.as_str())
                .collect();
            return Err(bad(
                &format!("continuous.ranges[{i}]"),
                format!(
                    "unknown range \"{}\" (known: {})",
                    r.escape_default(),
                    known.join(", ")
                ),
            ));
        }
    }
    let positive = [
        ("continuous.stage_s", c.stage_s),
        ("trace_rate_hz", design.trace_rate_hz),
    ];
    for (place, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(place, format!("{v} must be a finite number > 0")));
        }
    }
    let non_negative = [
        ("continuous.hold_s", c.hold_s),
        ("continuous.ramp_s", c.ramp_s),
    ];
    for (place, v) in non_negative {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad(place, format!("{v} must be a finite number ≥ 0")));
        }
    }
    hmcvt_sim::domain::check_condition_for_indices(&design.condition).map_err(|e| {
        input(format!(
            "{origin}: condition.{}",
            crate::error::sim_place(&e)
        ))
    })?;
    // The trace is held in memory: bound the run's length and rows.
    let length_s = c.stage_s * c.ranges.len() as f64;
    if length_s > MAX_LENGTH_S {
        return Err(bad(
            "continuous.stage_s",
            format!(
                "{} stages of {} s run {} s, at most {MAX_LENGTH_S} s",
                c.ranges.len(),
                crate::error::num(c.stage_s),
                crate::error::num(length_s)
            ),
        ));
    }
    if length_s * design.trace_rate_hz > crate::input::limits::MAX_TRACE_ROWS {
        return Err(bad(
            "trace_rate_hz",
            format!(
                "{} s at {} Hz is more than {} trace rows",
                crate::error::num(length_s),
                crate::error::num(design.trace_rate_hz),
                crate::input::limits::MAX_TRACE_ROWS
            ),
        ));
    }
    if c.hold_s + c.ramp_s > c.stage_s {
        return Err(bad(
            "continuous.ramp_s",
            format!(
                "hold {} s + ramp {} s do not fit in a stage of {} s",
                c.hold_s, c.ramp_s, c.stage_s
            ),
        ));
    }
    for (place, v) in [
        ("continuous.start_s", c.start_s),
        ("continuous.start_e", c.start_e),
        ("continuous.final_e", c.final_e),
    ] {
        if !v.is_finite() {
            return Err(bad(place, format!("{v} must be a finite number")));
        }
    }
    if design.trace_rate_hz < 100.0 || design.trace_rate_hz > 10_000.0 {
        return Err(bad(
            "trace_rate_hz",
            format!("{} must be between 100 and 10000", design.trace_rate_hz),
        ));
    }
    Ok(LoadedContinuous {
        design,
        origin: origin.to_string(),
        transmission,
    })
}

impl LoadedContinuous {
    /// The simulator's description of the run.
    pub fn run(&self) -> ContinuousRun {
        ContinuousRun {
            condition: self.design.condition,
            stages: self.design.continuous.clone(),
        }
    }
}
