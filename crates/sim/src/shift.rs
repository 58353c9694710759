//! One shift: its description, and the outcome of simulating it.

use crate::condition::OperatingCondition;
use crate::energy::EnergyBalance;
use crate::error::{Result, SimError, finite};
use crate::indices::{IndexSettings, ShiftIndices};
use crate::integrate::{Auto, Solver};
use crate::mode::{Mode, ModeCache};
use crate::model::Model;
use crate::options::SimOptions;
use crate::run::{self, ModeChange, RunStats, Scenario, SettleSpec, WindowSpec};
use crate::steady;
use crate::trace::Trace;
use crate::transmission::Transmission;
use serde::{Deserialize, Serialize};

/// When a clutch is commanded (study clock, s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClutchCommand {
    /// Clutch name.
    pub clutch: String,
    /// TCU command time, s. Whether it engages or releases follows from
    /// the from- and to-range.
    pub time_s: f64,
}

/// A shift between two ranges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shift {
    /// From-range (a name of the transmission's ranges).
    pub from: String,
    /// To-range.
    pub to: String,
    /// One command per switching clutch (engaged in exactly one of the two
    /// ranges).
    pub commands: Vec<ClutchCommand>,
    /// Operating condition.
    pub condition: OperatingCondition,
    /// Displacement ratio held during the shift; `None`: the synchronous
    /// value where both ranges give the same output speed.
    #[serde(default)]
    pub e: Option<f64>,
}

impl Shift {
    /// A shift with no commands yet.
    pub fn new(from: &str, to: &str, condition: OperatingCondition) -> Self {
        Self {
            from: from.into(),
            to: to.into(),
            commands: Vec::new(),
            condition,
            e: None,
        }
    }

    /// Adds commands at `time_s` for each of `clutches`.
    pub fn at(mut self, clutches: &[&str], time_s: f64) -> Self {
        for c in clutches {
            self.commands.push(ClutchCommand {
                clutch: (*c).into(),
                time_s,
            });
        }
        self
    }
}

/// The result of one simulated shift.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// `"F2(N) -> F3(P)"`.
    pub shift: String,
    /// Displacement ratio held.
    pub e: f64,
    /// The shift-quality indices.
    pub indices: ShiftIndices,
    /// Energy balance over the run.
    pub energy: EnergyBalance,
    /// Lock-ups and releases, in time order.
    pub mode_changes: Vec<ModeChange>,
    /// Solver work.
    pub stats: RunStats,
    /// Start of the run, s.
    pub start_s: f64,
    /// End of the run, s.
    pub end_s: f64,
    /// Whether it ended settled (else at the horizon).
    pub settled: bool,
    /// The trace, when asked for.
    pub trace: Option<Trace>,
}

/// Simulates `shift` with the default options and solver ([`Auto`]).
pub fn simulate(transmission: &Transmission, shift: &Shift) -> Result<Outcome> {
    simulate_with(transmission, shift, &SimOptions::default())
}

/// Simulates `shift` with `options` and the default solver.
pub fn simulate_with(
    transmission: &Transmission,
    shift: &Shift,
    options: &SimOptions,
) -> Result<Outcome> {
    let mut solver = Auto::new(options.solver.tolerances());
    simulate_with_solver(transmission, shift, options, &mut solver)
}

/// Simulates `shift` with `options` and any [`Solver`].
pub fn simulate_with_solver<S: Solver>(
    transmission: &Transmission,
    shift: &Shift,
    options: &SimOptions,
    solver: &mut S,
) -> Result<Outcome> {
    Simulator::new(transmission)?.simulate_with_solver(shift, options, solver)
}

/// A transmission prepared for many shifts: its model compiled once and the
/// clutch modes (constraint bases, accelerations per torque) kept from one
/// shift to the next, so a design's runs, a calibration's evaluation or a
/// benchmark pay for them once. Every outcome equals [`simulate_with`]'s
/// bit for bit (a mode is a function of the model and its key alone, see
/// [`crate::mode::ModeCache`]); `RunStats::modes` still counts the modes
/// each shift used. Not shared between threads: one per worker.
#[derive(Debug)]
pub struct Simulator {
    model: Model,
    modes: ModeCache,
}

impl Simulator {
    /// `transmission` compiled (the errors of [`simulate`]'s model checks).
    pub fn new(transmission: &Transmission) -> Result<Self> {
        Ok(Self {
            model: Model::new(transmission)?,
            modes: ModeCache::default(),
        })
    }

    /// [`simulate_with`] on this transmission.
    pub fn simulate(&mut self, shift: &Shift, options: &SimOptions) -> Result<Outcome> {
        let mut solver = Auto::new(options.solver.tolerances());
        self.simulate_with_solver(shift, options, &mut solver)
    }

    /// [`simulate_with_solver`] on this transmission.
    pub fn simulate_with_solver<S: Solver>(
        &mut self,
        shift: &Shift,
        options: &SimOptions,
        solver: &mut S,
    ) -> Result<Outcome> {
        let model = &self.model;
        let (sc, e) = scenario(model, shift, options, &mut self.modes)?;
        let r = run::run(model, &sc, options, solver, &mut self.modes)?;
        Ok(outcome(shift, e, &sc, r))
    }
}

fn outcome(shift: &Shift, e: f64, sc: &Scenario, r: run::RunResult) -> Outcome {
    Outcome {
        shift: format!("{} -> {}", shift.from, shift.to),
        e,
        indices: r.windows.into_iter().next().expect("one window"),
        energy: r.energy,
        mode_changes: r.changes,
        stats: r.stats,
        start_s: sc.t0,
        end_s: r.t_end,
        settled: r.settled,
        trace: r.trace,
    }
}

/// The fixed speed ratio `ω_output/ω_HM` of `range`'s gearing, `None` when
/// the range leaves the HM shaft free (the hydraulic ranges F(H)/R(H)):
/// the HM shaft's and the output's rows of the null space of the range's
/// constraints are parallel exactly when the gearing ties the two shafts.
fn hm_gearing(model: &Model, mode: &Mode) -> Option<f64> {
    let (hm, out) = (model.hm_output, model.output);
    let (mut hh, mut ho, mut oo) = (0.0, 0.0, 0.0);
    for v in &mode.null {
        hh += v[hm] * v[hm];
        ho += v[hm] * v[out];
        oo += v[out] * v[out];
    }
    // Cauchy–Schwarz: ho² = hh·oo iff the rows are parallel.
    (hh > 0.0 && oo > 0.0 && (hh * oo - ho * ho) <= 1e-9 * hh * oo).then(|| ho / hh)
}

/// Index settings for a window starting at `t_start` of the shift `from` →
/// `to`.
///
/// Index III is converted to vehicle jerk through the gearing that ties the
/// HM shaft to the output: the to-range's, or the from-range's when the
/// to-range is hydraulic and leaves the HM shaft free (its steady speed
/// there is set by the drag of open clutches and says nothing about any
/// gearing). Only when neither range ties them is the steady speed ratio
/// of the to-range used.
pub(crate) fn index_settings(
    model: &Model,
    from: &Mode,
    to: &Mode,
    t_start: f64,
    stable: &steady::SteadyState,
    opt: &SimOptions,
) -> IndexSettings {
    let ground = model.load.ground_per_rad();
    let w = &stable.speeds_rad_s;
    let hm_ratio = hm_gearing(model, to)
        .or_else(|| hm_gearing(model, from))
        .unwrap_or(if w[model.hm_output] != 0.0 {
            w[model.output] / w[model.hm_output]
        } else {
            0.0
        });
    IndexSettings {
        dt_s: 1.0 / opt.sample_rate_hz,
        impact_span_s: opt.impact_span_s,
        shift_band: opt.shift_band,
        window_start_s: t_start,
        stable_output_rad_s: w[model.output],
        stable_output_torque_nm: stable.output_torque_nm,
        output_ground_m_per_rad: ground,
        hm_ground_m_per_rad: ground * hm_ratio,
        clutch_names: model.clutches.iter().map(|c| c.name.clone()).collect(),
    }
}

/// The run of `shift`, and its `e`; the ranges' rigid modes from `modes`.
fn scenario(
    model: &Model,
    shift: &Shift,
    opt: &SimOptions,
    modes: &mut ModeCache,
) -> Result<(Scenario, f64)> {
    let from = model.range(&shift.from)?;
    let to = model.range(&shift.to)?;
    let (rf, rt) = (&model.ranges[from], &model.ranges[to]);
    if from == to {
        return Err(SimError::InvalidShift(format!(
            "from- and to-range are both {}",
            rf.name
        )));
    }
    if rf.sleeves != rt.sleeves {
        return Err(SimError::InvalidShift(format!(
            "{} -> {} changes the engagement sleeve, which needs neutral",
            rf.name, rt.name
        )));
    }
    let nc = model.clutches.len();
    let mut commands: Vec<Vec<(f64, bool)>> = vec![Vec::new(); nc];
    for c in &shift.commands {
        let i = model.clutch(
            &c.clutch,
            &format!(" in the commands of {} -> {}", rf.name, rt.name),
        )?;
        let t = finite(|| format!("command time of {}", c.clutch), c.time_s)?;
        let (was, will) = (rf.clutches >> i & 1 == 1, rt.clutches >> i & 1 == 1);
        if was == will {
            return Err(SimError::InvalidShift(format!(
                "clutch {} does not switch in {} -> {}",
                c.clutch, rf.name, rt.name
            )));
        }
        if !commands[i].is_empty() {
            return Err(SimError::InvalidShift(format!(
                "clutch {} is commanded twice",
                c.clutch
            )));
        }
        commands[i].push((t, will));
    }
    for (i, cmds) in commands.iter().enumerate() {
        let switching = (rf.clutches ^ rt.clutches) >> i & 1 == 1;
        if switching && cmds.is_empty() {
            return Err(SimError::InvalidShift(format!(
                "clutch {} switches in {} -> {} but has no command",
                model.clutches[i].name, rf.name, rt.name
            )));
        }
    }
    let times: Vec<f64> = commands.iter().flatten().map(|c| c.0).collect();
    if times.is_empty() {
        return Err(SimError::InvalidShift("no clutch switches".into()));
    }
    let first = times.iter().copied().fold(f64::INFINITY, f64::min);
    let last = times.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    crate::domain::check_schedule(first, last)?;
    // The two ranges' modes, built once for the synchronous e, the steady
    // state and the gearing of index III.
    modes.ensure_range(model, from)?;
    modes.ensure_range(model, to)?;
    let (mf, mt) = (modes.range(from), modes.range(to));
    let e = match shift.e {
        Some(e) => finite(|| "shift.e".into(), e)?,
        None => steady::synchronous_e_in(model, (from, mf), (to, mt), &shift.condition)?,
    };
    let stable = steady::compute_in(model, to, mt, e, &shift.condition)?;
    crate::domain::check_stable(
        &model.ranges[to].name,
        stable.speeds_rad_s[model.output],
        stable.output_torque_nm,
    )?;
    let t0 = first - opt.lead_s;
    let t_max = last + opt.horizon_s;
    let settings = index_settings(model, mf, mt, first, &stable, opt);
    Ok((
        Scenario {
            initial_range: from,
            e0: e,
            t0,
            t_max,
            commands,
            e_knots: Vec::new(),
            windows: vec![WindowSpec {
                settings,
                t_end: t_max,
            }],
            settle: Some(SettleSpec {
                range: to,
                stable_rad_s: stable.speeds_rad_s[model.output],
            }),
            condition: shift.condition,
        },
        e,
    ))
}
