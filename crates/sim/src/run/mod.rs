//! The hybrid run: phases of smooth integration between events, with the
//! clutch mode resolved (Karnopp stick-slip) at every phase boundary.
//!
//! At a boundary `t` (an event or a pressure/command breakpoint), with the
//! speeds continuous:
//!
//! 1. Candidates to be locked: the clutches locked before (in their lock
//!    order) and every clutch with clamping pressure whose slip is zero
//!    (|Δω| ≤ 10⁻⁵ rad/s: a located zero crossing ends a phase just past the
//!    root) unless the others already hold its slip at zero.
//! 2. Lock them all and compute their constraint torques. If some exceed
//!    their static capacity, release the most overloaded one (largest
//!    |T|/capacity, lowest index on a tie; a capacity event ends its phase
//!    just past |T| = capacity, so "at capacity" counts) with slip
//!    direction `−sign(T)`,
//!    and start again. Ends after at most one pass per clutch.
//! 3. A slipping clutch whose slip the locked ones hold at zero (redundant
//!    constraint) is *pinned*: it carries no friction torque and is not
//!    watched until the mode changes.
//! 4. A clutch that slips on from zero slip gets the direction of its free
//!    slip acceleration in the final mode (see `directions_at_zero_slip`).
//! 5. The speeds are projected onto the new constraints keeping momentum.
//! 6. The governor branch is chosen from the demand's level and trend in
//!    the resolved mode (see `engine.rs`).

//!
//! The driver ([`run`]) goes round the hybrid automaton one phase at a time,
//! each stage its own function:
//!
//! - **phase boundaries** ([`Schedule`]): the pressure and e-command
//!   breakpoints, the next one after `t`, the phase's inputs;
//! - **mode resolution** ([`resolve`], steps 1–4 above) and the boundary's
//!   switch ([`RunState::switch_mode`]: governor branch, step 5's
//!   projection, the mode changes logged);
//! - **event location**: the phase's event functions ([`watches`]), located
//!   by the solver (`crate::integrate`, *Event semantics*), and what an
//!   event ends ([`RunState::end_phase`]: stall, work budget, divergence);
//! - **phase integration** with **sampling** ([`sampling`]) from each
//!   accepted step's dense output.

mod resolve;
mod sampling;

use crate::condition::OperatingCondition;
use crate::energy::EnergyBalance;
use crate::engine::GovernorState;
use crate::error::{Result, SimError};
use crate::indices::{IndexSettings, ShiftIndices};
use crate::integrate::{Phase, PhaseEnd, Solver, Stats};
use crate::mode::ModeCache;
use crate::model::Model;
use crate::options::SimOptions;
use crate::pressure::PressureProfile;
use crate::steady::{self, SteadyState};
use crate::system::{Layout, PhaseSystem, Watch};
use crate::trace::Trace;
use resolve::{Automaton, Env, PhaseInputs};
use sampling::Sampler;
use serde::{Deserialize, Serialize};

/// Slip below which a clutch counts as synchronous, rad/s.
const V_TOL: f64 = 1e-5;
/// Speeds beyond this count as divergence, rad/s.
const W_LIMIT: f64 = 1e4;
const RPM: f64 = 30.0 / std::f64::consts::PI;

/// A clutch locking or unlocking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeChange {
    /// When, s.
    pub t_s: f64,
    /// Which clutch.
    pub clutch: String,
    /// `true`: locked; `false`: released into slip.
    pub locked: bool,
}

/// Work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunStats {
    /// Phases integrated.
    pub phases: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Phases that ended on an event.
    pub events: usize,
    /// Distinct clutch modes built.
    pub modes: usize,
}

/// One evaluation window (a shift inside a run).
pub(crate) struct WindowSpec {
    pub settings: IndexSettings,
    pub t_end: f64,
}

/// Early stop once the run has settled in `range` around `stable_rad_s`.
pub(crate) struct SettleSpec {
    pub range: usize,
    pub stable_rad_s: f64,
}

/// What to run.
pub(crate) struct Scenario {
    pub initial_range: usize,
    pub e0: f64,
    pub t0: f64,
    pub t_max: f64,
    /// Per clutch: (command time, engage?).
    pub commands: Vec<Vec<(f64, bool)>>,
    /// e command knots (t, e), linear between, constant outside; empty: e0.
    pub e_knots: Vec<(f64, f64)>,
    pub windows: Vec<WindowSpec>,
    pub settle: Option<SettleSpec>,
    pub condition: OperatingCondition,
}

pub(crate) struct RunResult {
    pub windows: Vec<ShiftIndices>,
    pub energy: EnergyBalance,
    pub changes: Vec<ModeChange>,
    pub stats: RunStats,
    pub trace: Option<Trace>,
    pub t_end: f64,
    pub settled: bool,
}

/// e command as `a + b·t` around `t_mid`.
fn e_linear(knots: &[(f64, f64)], e0: f64, t_mid: f64) -> (f64, f64) {
    if knots.is_empty() {
        return (e0, 0.0);
    }
    if t_mid <= knots[0].0 {
        return (knots[0].1, 0.0);
    }
    for w in knots.windows(2) {
        let ((ta, ea), (tb, eb)) = (w[0], w[1]);
        if t_mid < tb {
            if tb == ta {
                return (eb, 0.0);
            }
            let b = (eb - ea) / (tb - ta);
            return (ea - b * ta, b);
        }
    }
    (knots[knots.len() - 1].1, 0.0)
}

/// The pressure profiles and the phase boundaries they and the e command
/// set.
struct Schedule {
    profiles: Vec<PressureProfile>,
    /// Breakpoints inside `(t0, t_max)`, ascending, distinct.
    breaks: Vec<f64>,
    /// The last of them (`t0` if none): after it the inputs are constant.
    last_break: f64,
}

impl Schedule {
    fn new(model: &Model, sc: &Scenario, p_max: f64, q: f64) -> Self {
        let range = &model.ranges[sc.initial_range];
        let profiles: Vec<PressureProfile> = (0..model.clutches.len())
            .map(|i| {
                let p0 = if range.clutches >> i & 1 == 1 {
                    p_max
                } else {
                    0.0
                };
                PressureProfile::new(
                    &model.clutches[i].actuator,
                    sc.t0,
                    p0,
                    &sc.commands[i],
                    p_max,
                    q,
                )
            })
            .collect();
        let mut breaks: Vec<f64> = profiles
            .iter()
            .flat_map(|p| p.breakpoints().iter().copied())
            .collect();
        breaks.extend(sc.e_knots.iter().map(|k| k.0));
        breaks.retain(|&b| b > sc.t0 && b < sc.t_max);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let last_break = breaks.last().copied().unwrap_or(sc.t0);
        Self {
            profiles,
            breaks,
            last_break,
        }
    }

    /// End of the phase that starts at `t`: the next breakpoint, the
    /// horizon, or (settling runs, after the last breakpoint) `t + 0.1 s`.
    fn phase_end(&self, sc: &Scenario, t: f64) -> f64 {
        let t_next = self
            .breaks
            .iter()
            .copied()
            .find(|&b| b > t + 1e-12)
            .unwrap_or(sc.t_max);
        if sc.settle.is_some() && t >= self.last_break {
            t_next.min(t + 0.1)
        } else {
            t_next
        }
    }

    /// The clamping pressures and the e command of the phase around `t_mid`.
    fn inputs(&self, sc: &Scenario, t_mid: f64) -> PhaseInputs {
        PhaseInputs {
            clamp: self
                .profiles
                .iter()
                .map(|p| p.clamping_linear(t_mid))
                .collect(),
            e_cmd: e_linear(&sc.e_knots, sc.e0, t_mid),
        }
    }
}

/// The stored energies at the start, J (for the energy balance).
struct Stored {
    kinetic: f64,
    hydraulic: f64,
    spring: f64,
}

impl Stored {
    fn of(model: &Model, y: &[f64]) -> Self {
        let lay = Layout::of(model);
        Self {
            kinetic: model.kinetic_energy(&y[..lay.n]),
            hydraulic: model.hydro.stored_energy(y[lay.dp()] * 1e5),
            spring: model.spring_energy(&y[lay.twist(0)..lay.twist(0) + lay.nk]),
        }
    }
}

/// The run between phases: time, state, automaton, the modes, counters.
struct RunState<'c> {
    t: f64,
    y: Vec<f64>,
    a: Automaton,
    cache: &'c mut ModeCache,
    stats: RunStats,
    changes: Vec<ModeChange>,
    /// Kinetic energy the lock-up projections took, J.
    lockup_loss: f64,
}

impl<'c> RunState<'c> {
    /// At rest in the initial range's steady state, the modes in `cache`.
    fn start(
        model: &Model,
        sc: &Scenario,
        initial: &SteadyState,
        cache: &'c mut ModeCache,
    ) -> Self {
        cache.begin_run();
        let lay = Layout::of(model);
        let (n, nc) = (lay.n, lay.nc);
        let mut y = vec![0.0; lay.dim()];
        y[..n].copy_from_slice(&initial.speeds_rad_s);
        y[lay.dp()] = initial.delta_p_pa * 1e-5;
        y[lay.e()] = sc.e0;
        y[lay.x()] = initial.engine_torque_nm;
        // Each compliance starts wound up to the torque it carries at rest.
        for (i, phi) in initial.compliance_twists_rad.iter().enumerate() {
            y[lay.twist(i)] = *phi;
        }
        let a = Automaton {
            locked: steady::range_key(model, sc.initial_range).locked,
            dir: (0..nc)
                .map(|i| {
                    if model.clutches[i].slip(&y[..n]) < 0.0 {
                        -1.0
                    } else {
                        1.0
                    }
                })
                .collect(),
            pinned: 0,
            load_held: false,
            travel: initial.direction,
            governor: GovernorState::Regulating,
            slot: 0,
        };
        Self {
            t: sc.t0,
            y,
            a,
            cache,
            stats: RunStats::default(),
            changes: Vec::new(),
            lockup_loss: 0.0,
        }
    }

    /// The phase boundary at `t`: mode resolution, the governor branch from
    /// the demand's level and trend in the resolved mode (engine docs; at a
    /// branch change the engine torque is continuous, so the resolution
    /// stays valid), the momentum-keeping projection with its (tiny) energy
    /// loss booked, and the mode changes logged.
    fn switch_mode(&mut self, env: &Env<'_>, inputs: &PhaseInputs) -> Result<()> {
        let model = env.model;
        let lay = Layout::of(model);
        let n = lay.n;
        let before: Vec<usize> = self.a.locked.clone();
        env.resolve(self.cache, self.t, &self.y, &mut self.a, inputs)?;
        {
            let sys = env.system(self.cache, self.a.slot, &self.a, inputs);
            let f = sys.forces(self.t, &self.y, None);
            let eb = model.engine.body;
            let w_dot = self
                .cache
                .mode(self.a.slot)
                .acceleration_of(eb, &f.tau[..n]);
            self.a.governor = model.engine.next_state(
                self.a.governor,
                env.w_set,
                self.y[eb],
                self.y[lay.x()],
                w_dot,
            );
        }
        let ke_before = model.kinetic_energy(&self.y[..n]);
        self.cache.mode(self.a.slot).project(&mut self.y[..n]);
        self.lockup_loss += ke_before - model.kinetic_energy(&self.y[..n]);
        let t = self.t;
        let log = |c: usize, locked: bool| ModeChange {
            t_s: t,
            clutch: model.clutches[c].name.clone(),
            locked,
        };
        for &c in &self.a.locked {
            if !before.contains(&c) {
                self.changes.push(log(c, true));
            }
        }
        for &c in &before {
            if !self.a.locked.contains(&c) {
                self.changes.push(log(c, false));
            }
        }
        Ok(())
    }

    /// After a phase: its work counted, then the ways a phase can end the
    /// run (an engine stall, the work budget, a diverging speed).
    /// `stall_watch`: the phase ended on the stall event.
    fn end_phase(
        &mut self,
        model: &Model,
        opt: &SimOptions,
        t0: f64,
        phase: Phase,
        stall_watch: bool,
    ) -> Result<()> {
        let n = model.n_bodies();
        add_stats(&mut self.stats, phase.stats);
        self.stats.phases += 1;
        self.t = phase.t;
        self.y = phase.y;
        let t = self.t;
        if let PhaseEnd::Event { .. } = phase.end {
            self.stats.events += 1;
            if stall_watch || self.y[model.engine.body] < model.engine.stall_rad_s {
                return Err(SimError::EngineStalled {
                    t_s: t,
                    speed_rpm: self.y[model.engine.body] * RPM,
                });
            }
        }
        // The work budget, without a clock (see `crate::options::Budget`).
        let steps = self.stats.steps + self.stats.rejected;
        if let Some(what) = opt.solver.budget.exceeded(steps, self.stats.events, t - t0) {
            return Err(SimError::Budget { t_s: t, what });
        }
        if let Some(i) = self.y[..n].iter().position(|w| w.abs() > W_LIMIT) {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!("speed of body {}", model.body_names[i]),
            });
        }
        Ok(())
    }

    /// Whether a settling run has settled: past the last breakpoint, in the
    /// target range, the output in its band for the dwell.
    fn settled(
        &self,
        model: &Model,
        sc: &Scenario,
        opt: &SimOptions,
        schedule: &Schedule,
        in_band_since: Option<f64>,
    ) -> bool {
        let Some(s) = &sc.settle else {
            return false;
        };
        let target = steady::range_key(model, s.range);
        let mut now: Vec<usize> = self.a.locked.clone();
        now.sort_unstable();
        self.t >= schedule.last_break
            && now == target.locked
            && in_band_since
                .is_some_and(|since| self.t - since.max(schedule.last_break) >= opt.settle_dwell_s)
    }

    /// The energy balance of the run from the stored energies at its start.
    fn energy(&self, model: &Model, start: &Stored) -> EnergyBalance {
        let lay = Layout::of(model);
        let (n, nc, nk) = (lay.n, lay.nc, lay.nk);
        let y = &self.y;
        let fric: Vec<f64> = (0..nc).map(|i| y[lay.w_friction(i)] * 1e3).collect();
        let mut energy = EnergyBalance {
            engine_work_j: y[lay.w_engine()] * 1e3,
            load_work_j: y[lay.w_load()] * 1e3,
            friction_work_j: fric.iter().sum(),
            friction_work_by_clutch_j: fric,
            leakage_loss_j: y[lay.w_leak()] * 1e3,
            lockup_loss_j: self.lockup_loss,
            kinetic_energy_change_j: model.kinetic_energy(&y[..n]) - start.kinetic,
            hydraulic_energy_change_j: model.hydro.stored_energy(y[lay.dp()] * 1e5)
                - start.hydraulic,
            damping_loss_j: (0..nk).map(|i| y[lay.w_damping(i)] * 1e3).sum(),
            spring_energy_change_j: model.spring_energy(&y[lay.twist(0)..lay.twist(0) + nk])
                - start.spring,
            residual_j: 0.0,
        };
        energy.residual_j = energy.engine_work_j
            - energy.load_work_j
            - energy.friction_work_j
            - energy.leakage_loss_j
            - energy.lockup_loss_j
            - energy.kinetic_energy_change_j
            - energy.hydraulic_energy_change_j
            - energy.damping_loss_j
            - energy.spring_energy_change_j;
        energy
    }
}

/// The event functions of the phase `sys` (mode resolved, `a` its
/// automaton state): the slip of every clamped slipping clutch that is not
/// pinned, both capacity limits of every locked clutch with a reaction, the
/// governor's curves, the stall, and the load's stop or breakaway.
fn watches(sys: &mut PhaseSystem<'_>, a: &Automaton, t_mid: f64, t_load: f64) {
    let model = sys.model;
    for i in 0..model.clutches.len() {
        let locked = sys.locked >> i & 1 == 1;
        if !locked && a.pinned >> i & 1 == 0 && sys.clamping(i, t_mid) > 0.0 {
            sys.watches.push(Watch::Slip(i));
        }
    }
    for (li, &c) in a.locked.iter().enumerate() {
        if sys.mode.reactions[li].is_some() {
            for sign in [1.0, -1.0] {
                sys.watches.push(Watch::Capacity {
                    clutch: c,
                    li,
                    sign,
                });
            }
        }
    }
    match a.governor {
        GovernorState::Regulating => {
            sys.watches.push(Watch::FullLoad);
            sys.watches.push(Watch::Motoring);
        }
        GovernorState::FullLoad => sys.watches.push(Watch::FullLoad),
        GovernorState::Motoring => sys.watches.push(Watch::Motoring),
    }
    sys.watches.push(Watch::Stall);
    if sys.load_held {
        if sys.mode.load_reaction.is_some() {
            sys.watches.push(Watch::LoadBreakaway { sign: 1.0 });
            sys.watches.push(Watch::LoadBreakaway { sign: -1.0 });
        }
    } else if model.load.holding_torque(t_load) > 0.0 {
        sys.watches.push(Watch::LoadStop);
    }
}

fn check_options(opt: &SimOptions) -> Result<()> {
    for (what, v) in [
        ("sample_rate_hz", opt.sample_rate_hz),
        ("impact_span_s", opt.impact_span_s),
        ("horizon_s", opt.horizon_s),
    ] {
        crate::error::check(|| format!("options.{what}"), v, |v| v > 0.0, "must be > 0")?;
    }
    Ok(())
}

/// Runs `sc` on `model` with `solver`: phase after phase until the horizon
/// or settling (see the module docs). `cache` holds the modes of `model`
/// (empty, or from earlier runs on the same model).
pub(crate) fn run<S: Solver>(
    model: &Model,
    sc: &Scenario,
    opt: &SimOptions,
    solver: &mut S,
    cache: &mut ModeCache,
) -> Result<RunResult> {
    let (w_set, t_load, p_max, q) = sc.condition.si()?;
    check_options(opt)?;
    cache.ensure_range(model, sc.initial_range)?;
    let initial = steady::compute_in(
        model,
        sc.initial_range,
        cache.range(sc.initial_range),
        sc.e0,
        &sc.condition,
    )?;
    let env = Env {
        model,
        sleeves: model.ranges[sc.initial_range].sleeves,
        w_set,
        t_load,
    };
    let schedule = Schedule::new(model, sc, p_max, q);
    let mut st = RunState::start(model, sc, &initial, cache);
    let stored = Stored::of(model, &st.y);
    let stable = sc.settle.as_ref().map(|s| s.stable_rad_s);
    let mut sampler = Sampler::new(model, &sc.windows, &schedule.profiles, opt, sc.t0, stable);
    let mut settled = false;
    let mut first = true;
    while st.t < sc.t_max {
        let t_next = schedule.phase_end(sc, st.t);
        let t_mid = 0.5 * (st.t + t_next);
        let inputs = schedule.inputs(sc, t_mid);
        st.switch_mode(&env, &inputs)?;
        let mut sys = env.system(st.cache, st.a.slot, &st.a, &inputs);
        watches(&mut sys, &st.a, t_mid, t_load);
        if first {
            first = false;
            sampler.at_start(st.t, &st.y, &sys);
        }
        let phase = solver.integrate_phase(&sys, st.t, &st.y, t_next, &mut |step| {
            sampler.observe(step, &sys)
        })?;
        let stall_watch = match phase.end {
            PhaseEnd::Event { index } => sys.watches[index] == Watch::Stall,
            PhaseEnd::Horizon => false,
        };
        drop(sys);
        st.end_phase(model, opt, sc.t0, phase, stall_watch)?;
        if st.settled(model, sc, opt, &schedule, sampler.in_band_since) {
            settled = true;
            break;
        }
    }
    st.stats.modes = st.cache.used();
    let energy = st.energy(model, &stored);
    let (windows, trace) = sampler.finish();
    Ok(RunResult {
        windows,
        energy,
        changes: st.changes,
        stats: st.stats,
        trace,
        t_end: st.t,
        settled,
    })
}

fn add_stats(s: &mut RunStats, p: Stats) {
    s.steps += p.accepted;
    s.rejected += p.rejected;
    s.rhs_evals += p.rhs_evals;
}
