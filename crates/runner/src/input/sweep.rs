//! Sweep files (`designs/sweeps/*.json`): a base design × a grid of
//! operating conditions and parameter overrides × optional noise replicates.
//!
//! Every error names the file and the place in it as a JSON path, like the
//! design loader: `designs/sweeps/x.json: grid[1].values[0]: -5 is not …`.

use std::path::Path;

use hmcvt_sim::Transmission;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{input, num, one_line};
use crate::input::json::deserialize;
use crate::input::noise;
pub use crate::input::noise::{Distribution, Noise, NoiseFactor, Parameter};

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Short name: letters, digits, '-' or '_'.
    pub name: String,
    /// One-line title.
    #[serde(default)]
    pub title: String,
    /// The base design, relative to the sweep file.
    pub design: String,
    /// The axes of the condition grid; the first axis varies slowest.
    /// No axis: one condition, the design's own.
    #[serde(default)]
    pub grid: Vec<Axis>,
    /// Noise replicates of every condition (the outer array).
    #[serde(default)]
    pub noise: Option<Noise>,
}

/// One axis of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// What it changes.
    pub parameter: Parameter,
    /// For `kappa_scale` and `mu_scale`: the clutches (default: all).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clutches: Vec<String>,
    /// For `inertia_scale`: the bodies (default: all).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<String>,
    /// Its values, in grid order.
    pub values: Vec<f64>,
}

/// Most runs a sweep may have (ids are `u64`, but a plan must stay listable).
pub const MAX_RUNS: u64 = 1 << 40;

/// Most runs of one condition (replicates × design runs): a condition's
/// records are held in memory while it is analysed.
pub const MAX_RUNS_PER_CONDITION: u64 = crate::input::noise::MAX_SIMULATIONS;

/// Reads a sweep file.
pub fn read(path: &Path) -> anyhow::Result<(SweepFile, String)> {
    let origin = path.display().to_string();
    let text = crate::input::file::read_text(path, &origin)?;
    crate::input::kind::expect(
        &text,
        &origin,
        &[crate::input::kind::FileKind::Sweep],
        "a sweep file",
    )?;
    Ok((parse(&text, &origin)?, origin))
}

/// Parses sweep text (`origin` names it in errors); checks what can be
/// checked without the design ([`validate`] does the rest).
pub fn parse(text: &str, origin: &str) -> anyhow::Result<SweepFile> {
    let sweep: SweepFile = deserialize(text, origin)?;
    let bad = |place: &str, msg: String| input(format!("{origin}: {place}: {msg}"));
    if !crate::input::design::is_file_name(&sweep.name) {
        return Err(bad(
            "name",
            format!(
                "\"{}\" must be letters, digits, '-' or '_'",
                one_line(&sweep.name)
            ),
        ));
    }
    if sweep.design.is_empty() {
        return Err(bad("design", "names no design file".into()));
    }
    for (a, axis) in sweep.grid.iter().enumerate() {
        if axis.values.is_empty() {
            return Err(bad(&format!("grid[{a}].values"), "no values".into()));
        }
        for (j, &v) in axis.values.iter().enumerate() {
            check_value(axis.parameter, v)
                .map_err(|m| bad(&format!("grid[{a}].values[{j}]"), m))?;
            if axis.values[..j].contains(&v) {
                return Err(bad(
                    &format!("grid[{a}].values[{j}]"),
                    format!("{} is listed twice", num(v)),
                ));
            }
        }
        if axis.parameter.is_condition()
            && let Some(b) = sweep.grid[..a]
                .iter()
                .position(|o| o.parameter == axis.parameter)
        {
            return Err(bad(
                &format!("grid[{a}].parameter"),
                format!("{} is already set by grid[{b}]", axis.parameter.as_str()),
            ));
        }
    }
    if let Some(n) = &sweep.noise {
        noise::check(n, "noise", &bad)?;
    }
    Ok(sweep)
}

/// Checks the clutch and body names against the transmission and the run
/// count against [`MAX_RUNS`].
pub fn validate(
    sweep: &SweepFile,
    origin: &str,
    transmission: &Transmission,
    design_runs: usize,
) -> anyhow::Result<()> {
    let bad = |place: &str, msg: String| input(format!("{origin}: {place}: {msg}"));
    let selectors = sweep
        .grid
        .iter()
        .enumerate()
        .map(|(a, x)| (format!("grid[{a}]"), x.parameter, &x.clutches, &x.bodies))
        .chain(sweep.noise.iter().flat_map(|n| {
            n.factors.iter().enumerate().map(|(f, x)| {
                (
                    format!("noise.factors[{f}]"),
                    x.parameter,
                    &x.clutches,
                    &x.bodies,
                )
            })
        }));
    for (place, p, clutches, bodies) in selectors {
        noise::check_selector(&place, p, clutches, bodies, transmission, &bad)?;
    }
    let mut runs: u64 = design_runs as u64;
    for axis in &sweep.grid {
        runs = runs.saturating_mul(axis.values.len() as u64);
    }
    if let Some(n) = &sweep.noise {
        runs = runs.saturating_mul(n.replicates as u64);
    }
    let per_condition = (design_runs as u64)
        .saturating_mul(sweep.noise.as_ref().map_or(1, |n| n.replicates as u64));
    if per_condition > MAX_RUNS_PER_CONDITION {
        return Err(bad(
            "noise.replicates",
            format!(
                "{per_condition} runs per condition (replicates × design runs), at most {MAX_RUNS_PER_CONDITION}: a condition is analysed in memory"
            ),
        ));
    }
    if runs > MAX_RUNS {
        return Err(bad(
            "grid",
            format!("the sweep has more than {MAX_RUNS} runs"),
        ));
    }
    Ok(())
}

/// A grid value: a condition must be within the simulator's physical
/// domain (`hmcvt_sim::domain`), a scale a finite factor > 0.
fn check_value(p: Parameter, v: f64) -> Result<(), String> {
    use hmcvt_sim::domain;
    let bound = match p {
        Parameter::EngineSpeedRpm => Some(domain::SET_SPEED),
        Parameter::LoadTorqueNm => Some(domain::LOAD_TORQUE_FOR_INDICES),
        Parameter::MainPressureBar => Some(domain::MAIN_PRESSURE),
        Parameter::SpeedValveFlowLMin => Some(domain::VALVE_FLOW),
        _ => None,
    };
    match bound {
        Some(b) if !(v.is_finite() && v >= b.min && v <= b.max) => Err(format!(
            "{} is outside the physical domain [{}, {}] {} (docs/model.md, Domain)",
            num(v),
            num(b.min),
            num(b.max),
            b.unit
        )),
        None if !(v.is_finite() && v > 0.0) => {
            Err(format!("{} is not a finite number > 0", num(v)))
        }
        _ => Ok(()),
    }
}
