//! The study's continuous shifting run (its Figure 11): the displacement
//! ratio sweeps each range and the clutches switch at every range change.
//!
//! Stage `j` lasts `stage_s`. It holds `e` at its entry value for `hold_s`
//! (the shift into it completes), ramps linearly to its exit value (the
//! synchronous `e` of the next range change) over `ramp_s`, and holds it
//! until the stage ends, when every clutch that differs between the two
//! ranges is commanded. The first stage enters at `start_e`, the last exits
//! at `final_e`.

use crate::condition::OperatingCondition;
use crate::energy::EnergyBalance;
use crate::error::{Result, SimError, check};
use crate::indices::ShiftIndices;
use crate::integrate::Auto;
use crate::model::Model;
use crate::options::SimOptions;
use crate::run::{self, ModeChange, RunStats, Scenario, WindowSpec};
use crate::shift::index_settings;
use crate::steady;
use crate::trace::Trace;
use crate::transmission::Transmission;
use serde::{Deserialize, Serialize};

/// A continuous run through a sequence of ranges: where it drives, and
/// under which operating condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContinuousRun {
    /// Operating condition.
    pub condition: OperatingCondition,
    /// The drive through the ranges.
    pub stages: Stages,
}

/// The stages of a continuous run: the ranges in driving order and the
/// timing of the displacement ratio inside each (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schemars", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Stages {
    /// Ranges in driving order, e.g. `F(H)`, `F1(P)`, ….
    pub ranges: Vec<String>,
    /// Start of the run, s.
    pub start_s: f64,
    /// Length of every stage, s; the clutches switch at each stage end.
    pub stage_s: f64,
    /// Time the displacement ratio is held after a range change, s.
    pub hold_s: f64,
    /// Time of the linear ramp of e to the next synchronous value, s.
    pub ramp_s: f64,
    /// e at the start of the first stage.
    pub start_e: f64,
    /// e at the end of the last stage.
    pub final_e: f64,
}

impl ContinuousRun {
    /// The study's Figure 11: F(H) → F1(P) → F1(N) → F2(P) → F2(N) → F3(P) →
    /// F3(N), 10 s per stage, at 1500 r/min, 150 N·m, 50 bar, 5 L/min.
    pub fn figure_11() -> Self {
        Self {
            condition: OperatingCondition::continuous_study(),
            stages: Stages {
                ranges: ["F(H)", "F1(P)", "F1(N)", "F2(P)", "F2(N)", "F3(P)", "F3(N)"]
                    .map(String::from)
                    .to_vec(),
                start_s: 0.0,
                stage_s: 10.0,
                hold_s: 2.0,
                ramp_s: 7.0,
                start_e: -0.1,
                final_e: -0.9,
            },
        }
    }
}

/// One range change of a continuous run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RangeChange {
    /// `"F(H) -> F1(P)"`.
    pub shift: String,
    /// Command time, s.
    pub at_s: f64,
    /// Synchronous e.
    pub e: f64,
    /// Indices over `[at_s, at_s + hold_s]`.
    pub indices: ShiftIndices,
}

/// The result of a continuous run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContinuousOutcome {
    /// Per range change.
    pub shifts: Vec<RangeChange>,
    /// Energy balance over the whole run.
    pub energy: EnergyBalance,
    /// Lock-ups and releases.
    pub mode_changes: Vec<ModeChange>,
    /// Solver work.
    pub stats: RunStats,
    /// The trace, when asked for.
    pub trace: Option<Trace>,
}

/// Simulates a continuous run with the default solver.
pub fn simulate_continuous(
    transmission: &Transmission,
    run_spec: &ContinuousRun,
    options: &SimOptions,
) -> Result<ContinuousOutcome> {
    let model = Model::new(transmission)?;
    let c = &run_spec.condition;
    for (what, v) in [
        ("stage_s", run_spec.stages.stage_s),
        ("hold_s", run_spec.stages.hold_s),
        ("ramp_s", run_spec.stages.ramp_s),
    ] {
        check(
            || format!("continuous run {what}"),
            v,
            |v| v > 0.0,
            "must be > 0",
        )?;
    }
    if run_spec.stages.hold_s + run_spec.stages.ramp_s > run_spec.stages.stage_s {
        return Err(SimError::InvalidShift(
            "hold_s + ramp_s exceeds stage_s".into(),
        ));
    }
    let ranges: Vec<usize> = run_spec
        .stages
        .ranges
        .iter()
        .map(|r| model.range(r))
        .collect::<Result<_>>()?;
    if ranges.len() < 2 {
        return Err(SimError::InvalidShift(
            "a continuous run needs at least two ranges".into(),
        ));
    }
    let nc = model.clutches.len();
    let mut commands: Vec<Vec<(f64, bool)>> = vec![Vec::new(); nc];
    let mut knots = Vec::new();
    let mut windows = Vec::new();
    let mut changes = Vec::new();
    let mut e_in = run_spec.stages.start_e;
    for (j, w) in ranges.windows(2).enumerate() {
        let (from, to) = (&model.ranges[w[0]], &model.ranges[w[1]]);
        if from.sleeves != to.sleeves || from.clutches == to.clutches {
            return Err(SimError::InvalidShift(format!(
                "{} -> {} is not a powered range change",
                from.name, to.name
            )));
        }
        let t_j = run_spec.stages.start_s + j as f64 * run_spec.stages.stage_s;
        let t_sw = t_j + run_spec.stages.stage_s;
        let mf = steady::range_mode(&model, w[0])?;
        let mt = steady::range_mode(&model, w[1])?;
        let e_sync = steady::synchronous_e_in(&model, (w[0], &mf), (w[1], &mt), c)?;
        knots.extend([
            (t_j, e_in),
            (t_j + run_spec.stages.hold_s, e_in),
            (
                t_j + run_spec.stages.hold_s + run_spec.stages.ramp_s,
                e_sync,
            ),
        ]);
        for (i, cmds) in commands.iter_mut().enumerate() {
            if (from.clutches ^ to.clutches) >> i & 1 == 1 {
                cmds.push((t_sw, to.clutches >> i & 1 == 1));
            }
        }
        let stable = steady::compute_in(&model, w[1], &mt, e_sync, c)?;
        windows.push(WindowSpec {
            settings: index_settings(&model, &mf, &mt, t_sw, &stable, options),
            t_end: t_sw + run_spec.stages.hold_s,
        });
        changes.push((format!("{} -> {}", from.name, to.name), t_sw, e_sync));
        e_in = e_sync;
    }
    let last = run_spec.stages.start_s + (ranges.len() - 1) as f64 * run_spec.stages.stage_s;
    knots.extend([
        (last, e_in),
        (last + run_spec.stages.hold_s, e_in),
        (
            last + run_spec.stages.hold_s + run_spec.stages.ramp_s,
            run_spec.stages.final_e,
        ),
    ]);
    let sc = Scenario {
        initial_range: ranges[0],
        e0: run_spec.stages.start_e,
        t0: run_spec.stages.start_s,
        t_max: last + run_spec.stages.stage_s,
        commands,
        e_knots: knots,
        windows,
        settle: None,
        condition: *c,
    };
    let mut solver = Auto::new(options.solver.tolerances());
    let mut modes = crate::mode::ModeCache::default();
    let r = run::run(&model, &sc, options, &mut solver, &mut modes)?;
    Ok(ContinuousOutcome {
        shifts: changes
            .into_iter()
            .zip(r.windows)
            .map(|((shift, at_s, e), indices)| RangeChange {
                shift,
                at_s,
                e,
                indices,
            })
            .collect(),
        energy: r.energy,
        mode_changes: r.changes,
        stats: r.stats,
        trace: r.trace,
    })
}
