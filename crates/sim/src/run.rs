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

use crate::condition::OperatingCondition;
use crate::energy::EnergyBalance;
use crate::engine::GovernorState;
use crate::error::{Result, SimError};
use crate::indices::{IndexMeter, IndexSettings, Sample, ShiftIndices};
use crate::integrate::{DenseStep, PhaseEnd, Solver, Stats};
use crate::mode::{ModeCache, ModeKey};
use crate::model::Model;
use crate::options::SimOptions;
use crate::pressure::PressureProfile;
use crate::steady;
use crate::system::{Layout, PhaseSystem, Watch};
use crate::trace::{Trace, TraceRow};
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

/// Mutable automaton state between phases.
struct Automaton {
    locked: Vec<usize>,
    load_held: bool,
    travel: f64,
    dir: Vec<f64>,
    pinned: u64,
    governor: GovernorState,
    slot: usize,
}

struct Env<'a> {
    model: &'a Model,
    sleeves: u64,
    w_set: f64,
    t_load: f64,
}

impl Env<'_> {
    fn system<'b>(
        &'b self,
        cache: &'b ModeCache,
        slot: usize,
        a: &Automaton,
        clamp: &[(f64, f64)],
        e_cmd: (f64, f64),
    ) -> PhaseSystem<'b> {
        let mode = cache.mode(slot);
        let locked = mode.key.locked.iter().fold(0u64, |m, &i| m | 1 << i);
        PhaseSystem {
            model: self.model,
            mode,
            locked,
            pinned: a.pinned,
            dir: a.dir.clone(),
            clamp: clamp.to_vec(),
            e_cmd,
            governor: a.governor,
            w_set: self.w_set,
            t_load: self.t_load,
            travel: a.travel,
            load_held: mode.key.load_held,
            watches: Vec::new(),
        }
    }

    /// Karnopp mode resolution at `t` (see the module docs).
    // Clutch indices address bit masks, slips and clutch rows at once.
    #[allow(clippy::needless_range_loop)]
    fn resolve(
        &self,
        cache: &mut ModeCache,
        t: f64,
        y: &[f64],
        a: &mut Automaton,
        clamp: &[(f64, f64)],
        e_cmd: (f64, f64),
    ) -> Result<()> {
        let m = self.model;
        let n = m.n_bodies();
        let nc = m.clutches.len();
        let w = &y[..n];
        let cap = |i: usize| {
            let (p0, p1) = clamp[i];
            m.clutches[i].static_capacity((p0 + p1 * t).max(0.0))
        };
        let slip: Vec<f64> = m.clutches.iter().map(|c| c.slip(w)).collect();
        let w_load = w[m.load.body];
        let hold_cap = m.load.holding_torque(self.t_load);
        let mut released = 0u64;
        let mut load_released = false;
        let key = |cands: &[usize], held: bool| ModeKey {
            sleeves: self.sleeves,
            locked: cands.to_vec(),
            load_held: held,
        };
        for _pass in 0..=nc + 1 {
            // 1. candidates
            let mut cands: Vec<usize> = a
                .locked
                .iter()
                .copied()
                .filter(|&i| cap(i) > 0.0 && released >> i & 1 == 0)
                .collect();
            let mut held =
                !load_released && hold_cap > 0.0 && (a.load_held || w_load.abs() <= V_TOL);
            let mut slot = cache.get(m, key(&cands, held))?;
            for i in 0..nc {
                if cands.contains(&i)
                    || released >> i & 1 == 1
                    || cap(i) <= 0.0
                    || slip[i].abs() > V_TOL
                {
                    continue;
                }
                if cache.mode(slot).spans_clutch(i) {
                    continue;
                }
                cands.push(i);
                slot = cache.get(m, key(&cands, held))?;
            }
            if held && cache.mode(slot).load_reaction.is_none() {
                // The clutches already hold the output still.
                held = false;
                slot = cache.get(m, key(&cands, held))?;
            }
            // 2. overload test
            a.pinned = 0;
            a.load_held = held;
            let sys = self.system(cache, slot, a, clamp, e_cmd);
            let f = sys.forces(t, y, None);
            let mut worst: Option<(Option<usize>, f64, f64)> = None;
            for (li, &c) in cands.iter().enumerate() {
                let lam = sys.reaction(li, &f);
                let ratio = lam.abs() / cap(c);
                if ratio >= 1.0 && worst.is_none_or(|(_, _, r)| ratio > r) {
                    worst = Some((Some(c), lam, ratio));
                }
            }
            if held {
                let lam = cache.mode(slot).load_reaction(&f.tau[..n]);
                let ratio = lam.abs() / hold_cap;
                if ratio >= 1.0 && worst.is_none_or(|(_, _, r)| ratio > r) {
                    worst = Some((None, lam, ratio));
                }
            }
            match worst {
                Some((Some(c), lam, _)) => {
                    released |= 1 << c;
                    a.dir[c] = if lam > 0.0 { -1.0 } else { 1.0 };
                }
                Some((None, lam, _)) => {
                    load_released = true;
                    a.travel = if lam > 0.0 { -1.0 } else { 1.0 };
                }
                None => {
                    // 3. directions and pinned clutches
                    let mode = cache.mode(slot);
                    for i in 0..nc {
                        if cands.contains(&i) {
                            continue;
                        }
                        if mode.spans_clutch(i) {
                            a.pinned |= 1 << i;
                        } else if slip[i].abs() > V_TOL {
                            a.dir[i] = slip[i].signum();
                        }
                    }
                    if !held && w_load.abs() > V_TOL {
                        a.travel = w_load.signum();
                    }
                    a.locked = cands;
                    a.slot = slot;
                    self.directions_at_zero_slip(cache, t, y, a, clamp, e_cmd, &slip);
                    return Ok(());
                }
            }
        }
        Err(SimError::ModeResolution {
            t_s: t,
            why: "the release loop did not settle".into(),
        })
    }
}

impl Env<'_> {
    /// Step 4: slip directions of the clutches that slip from zero slip
    /// (released at capacity, or clamped at zero slip without being able
    /// to hold).
    ///
    /// The direction chosen while releasing comes from the constraint
    /// torque of a trial mode, in which clutches released later in the loop
    /// were still locked and redundant ones not yet pinned; in the final
    /// mode the rest of the drivetrain may drive the slip the other way.
    /// A friction torque set against the wrong direction would then drive
    /// the slip away from zero, unwatched (the slip event only looks for
    /// the crossing from the `dir` side). So, in the final mode, each such
    /// clutch gets the direction of its *free* slip acceleration — the one
    /// without its own friction torque, which only retards a slip below
    /// its holding torque (Karnopp). Gauss–Seidel passes in index order,
    /// at most one per clutch: deterministic.
    #[allow(clippy::too_many_arguments)]
    fn directions_at_zero_slip(
        &self,
        cache: &ModeCache,
        t: f64,
        y: &[f64],
        a: &mut Automaton,
        clamp: &[(f64, f64)],
        e_cmd: (f64, f64),
        slip: &[f64],
    ) {
        let m = self.model;
        let n = m.n_bodies();
        let nc = m.clutches.len();
        let locked = a.locked.iter().fold(0u64, |acc, &i| acc | 1 << i);
        let at_zero: Vec<usize> = (0..nc)
            .filter(|&i| locked >> i & 1 == 0 && a.pinned >> i & 1 == 0 && slip[i].abs() <= V_TOL)
            .collect();
        if at_zero.is_empty() {
            return;
        }
        let mode = cache.mode(a.slot);
        let mut acc = vec![0.0; n];
        let mut tau_own = vec![0.0; n];
        let mut acc_own = vec![0.0; n];
        for _pass in 0..at_zero.len() {
            let mut changed = false;
            for &i in &at_zero {
                let sys = self.system(cache, a.slot, a, clamp, e_cmd);
                let f = sys.forces(t, y, None);
                mode.accelerations(&f.tau[..n], &mut acc);
                let c = &m.clutches[i];
                let own = c.slipping_torque(a.dir[i], slip[i], sys.clamping(i, t));
                tau_own.iter_mut().for_each(|x| *x = 0.0);
                c.apply(own, &mut tau_own);
                mode.accelerations(&tau_own, &mut acc_own);
                let free = c.slip(&acc) - c.slip(&acc_own);
                if free != 0.0 && free.signum() != a.dir[i] {
                    a.dir[i] = free.signum();
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
}

/// Runs `sc` on `model` with `solver`.
pub(crate) fn run<S: Solver>(
    model: &Model,
    sc: &Scenario,
    opt: &SimOptions,
    solver: &mut S,
) -> Result<RunResult> {
    let (w_set, t_load, p_max, q) = sc.condition.si()?;
    for (what, v) in [
        ("sample_rate_hz", opt.sample_rate_hz),
        ("impact_span_s", opt.impact_span_s),
        ("horizon_s", opt.horizon_s),
    ] {
        crate::error::check(|| format!("options.{what}"), v, |v| v > 0.0, "must be > 0")?;
    }
    let lay = Layout::of(model);
    let (n, nc, nk) = (lay.n, lay.nc, lay.nk);
    let initial = steady::compute(model, sc.initial_range, sc.e0, &sc.condition)?;
    let range = &model.ranges[sc.initial_range];
    let env = Env {
        model,
        sleeves: range.sleeves,
        w_set,
        t_load,
    };

    let mut y = vec![0.0; lay.dim()];
    y[..n].copy_from_slice(&initial.speeds_rad_s);
    y[lay.dp()] = initial.delta_p_pa * 1e-5;
    y[lay.e()] = sc.e0;
    y[lay.x()] = initial.engine_torque_nm;
    // Each compliance starts wound up to the torque it carries at rest.
    for (i, phi) in initial.compliance_twists_rad.iter().enumerate() {
        y[lay.twist(i)] = *phi;
    }
    let profiles: Vec<PressureProfile> = (0..nc)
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

    let mut cache = ModeCache::default();
    let mut a = Automaton {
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
    let ke0 = model.kinetic_energy(&y[..n]);
    let eh0 = model.hydro.stored_energy(y[lay.dp()] * 1e5);
    let twists = lay.twist(0)..lay.twist(0) + nk;
    let es0 = model.spring_energy(&y[twists.clone()]);

    let dt = 1.0 / opt.sample_rate_hz;
    let mut meters: Vec<IndexMeter> = sc
        .windows
        .iter()
        .map(|w| IndexMeter::new(w.settings.clone()))
        .collect();
    let mut fw_start: Vec<Option<Vec<f64>>> = vec![None; sc.windows.len()];
    let mut fw_end: Vec<Vec<f64>> = vec![vec![0.0; nc]; sc.windows.len()];
    let mut next_k = (sc.t0 / dt - 1e-9).ceil() as i64;
    let trace_dt = opt.trace_rate_hz.map(|r| 1.0 / r);
    let mut next_trace = trace_dt
        .map(|d| (sc.t0 / d - 1e-9).ceil() as i64)
        .unwrap_or(0);
    let mut trace = trace_dt.map(|d| Trace {
        dt_s: d,
        body_names: model.body_names.clone(),
        clutch_names: model.clutches.iter().map(|c| c.name.clone()).collect(),
        compliance_names: model.compliances.iter().map(|c| c.name.clone()).collect(),
        rows: Vec::new(),
    });
    let mut in_band_since: Option<f64> = None;
    // Scratch of the sampling, reused by every phase.
    let fw_range = lay.w_friction(0)..lay.w_friction(0) + nc;
    let n_sampled = lay.x() + 1;
    let mut fric = vec![0.0; nc];
    let mut ys = vec![0.0; lay.dim()];
    let mut fw_buf = vec![0.0; nc];
    let mut fw_pending: Vec<Option<f64>> = vec![None; sc.windows.len()];
    let stable = sc.settle.as_ref().map(|s| s.stable_rad_s);
    let settle_band = opt.settle_band;
    // Whether the sample at `ts` counts for window `k`'s friction work.
    let in_window = |k: usize, ts: f64| {
        let w = &sc.windows[k];
        ts <= w.t_end + 1e-9 && ts >= w.settings.window_start_s - 1e-9
    };
    let mut stats = RunStats::default();
    let mut changes = Vec::new();
    let mut lockup_loss = 0.0;
    let mut t = sc.t0;
    let mut settled = false;
    let mut first = true;

    while t < sc.t_max {
        let mut t_next = breaks
            .iter()
            .copied()
            .find(|&b| b > t + 1e-12)
            .unwrap_or(sc.t_max);
        if sc.settle.is_some() && t >= last_break {
            t_next = t_next.min(t + 0.1);
        }
        let t_mid = 0.5 * (t + t_next);
        let clamp: Vec<(f64, f64)> = profiles.iter().map(|p| p.clamping_linear(t_mid)).collect();
        let e_cmd = e_linear(&sc.e_knots, sc.e0, t_mid);
        let before: Vec<usize> = a.locked.clone();
        env.resolve(&mut cache, t, &y, &mut a, &clamp, e_cmd)?;
        // The governor branch from the demand's level and trend in the
        // resolved mode (engine docs); at a branch change the engine torque
        // is continuous, so the resolution above stays valid.
        {
            let sys = env.system(&cache, a.slot, &a, &clamp, e_cmd);
            let f = sys.forces(t, &y, None);
            let eb = model.engine.body;
            let w_dot = cache.mode(a.slot).acceleration_of(eb, &f.tau[..n]);
            a.governor = model
                .engine
                .next_state(a.governor, w_set, y[eb], y[lay.x()], w_dot);
        }
        // Momentum-keeping projection, its (tiny) energy loss booked.
        let ke_before = model.kinetic_energy(&y[..n]);
        cache.mode(a.slot).project(&mut y[..n]);
        lockup_loss += ke_before - model.kinetic_energy(&y[..n]);
        for &c in &a.locked {
            if !before.contains(&c) {
                changes.push(ModeChange {
                    t_s: t,
                    clutch: model.clutches[c].name.clone(),
                    locked: true,
                });
            }
        }
        for &c in &before {
            if !a.locked.contains(&c) {
                changes.push(ModeChange {
                    t_s: t,
                    clutch: model.clutches[c].name.clone(),
                    locked: false,
                });
            }
        }

        let mut sys = env.system(&cache, a.slot, &a, &clamp, e_cmd);
        for i in 0..nc {
            let locked = sys.locked >> i & 1 == 1;
            if !locked && a.pinned >> i & 1 == 0 && sys.clamping(i, t_mid) > 0.0 {
                sys.watches.push(Watch::Slip(i));
            }
        }
        for (li, &c) in a.locked.iter().enumerate() {
            if sys.mode.reactions[li].is_some() {
                sys.watches.push(Watch::Capacity {
                    clutch: c,
                    li,
                    sign: 1.0,
                });
                sys.watches.push(Watch::Capacity {
                    clutch: c,
                    li,
                    sign: -1.0,
                });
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

        // Samples on the fixed grid, from the dense output. A sample needs
        // the speeds, Δp, e and x (`ys[..lay.x() + 1]`, for the forces); the
        // friction work only at a window's first and last sample, so it is
        // read from the dense output just there (`fw_pending`).
        // Returns whether the sample is in some window.
        let mut sample = |ts: f64, ys: &[f64], sys: &PhaseSystem<'_>| -> bool {
            // Torque and slip powers count only inside a window (before it
            // the meters keep just the speeds, for the jerk's span).
            let in_window = sc
                .windows
                .iter()
                .any(|w| ts >= w.settings.window_start_s - 1e-9 && ts <= w.t_end + 1e-9);
            let out = ys[model.output];
            let torque = if in_window {
                let mut tau = [0.0; crate::system::MAX_BODIES];
                sys.forces_into(ts, ys, Some(&mut fric), 1.0, &mut tau[..n]);
                // Only the load body's acceleration is needed (one row of P).
                sys.measured_torque_at(ys, &tau[..n])
            } else {
                f64::NAN
            };
            let mut inside = false;
            for (k, meter) in meters.iter_mut().enumerate() {
                let wspec = &sc.windows[k];
                if ts > wspec.t_end + 1e-9 {
                    continue;
                }
                meter.push(&Sample {
                    t_s: ts,
                    output_rad_s: out,
                    output_torque_nm: torque,
                    hm_rad_s: ys[model.hm_output],
                    slip_power_w: &fric,
                });
                inside |= ts >= wspec.settings.window_start_s - 1e-9;
            }
            if let Some(nbar) = stable {
                if (out - nbar).abs() <= settle_band * nbar.abs() {
                    in_band_since.get_or_insert(ts);
                } else {
                    in_band_since = None;
                }
            }
            inside
        };
        let record = |ts: f64, ys: &[f64], sys: &PhaseSystem<'_>, tr: &mut Trace| {
            let f = sys.forces(ts, ys, None);
            let mut acc = vec![0.0; n];
            sys.accelerations(&f, &mut acc);
            let li_of = |c: usize| sys.mode.key.locked.iter().position(|&x| x == c);
            tr.rows.push(TraceRow {
                t_s: ts,
                input_rpm: ys[model.input] * RPM,
                hm_output_rpm: ys[model.hm_output] * RPM,
                output_rpm: ys[model.output] * RPM,
                output_torque_nm: sys.measured_torque(ys, &f, &acc),
                engine_torque_nm: f.engine_torque,
                e: ys[lay.e()],
                delta_p_bar: ys[lay.dp()],
                body_rpm: ys[..n].iter().map(|w| w * RPM).collect(),
                clutch_pressure_bar: profiles.iter().map(|p| p.pressure(ts) * 1e-5).collect(),
                clutch_slip_rad_s: model.clutches.iter().map(|c| c.slip(&ys[..n])).collect(),
                clutch_torque_nm: (0..nc)
                    .map(|c| match li_of(c) {
                        Some(li) => sys.reaction(li, &f),
                        None if sys.pinned >> c & 1 == 1 => {
                            -model.clutches[c].drag * model.clutches[c].slip(&ys[..n])
                        }
                        None => model.clutches[c].slipping_torque(
                            sys.dir[c],
                            model.clutches[c].slip(&ys[..n]),
                            sys.clamping(c, ts),
                        ),
                    })
                    .collect(),
                clutch_locked: (0..nc).map(|c| li_of(c).is_some()).collect(),
                compliance_twist_rad: ys[twists.clone()].to_vec(),
                compliance_torque_nm: model
                    .compliances
                    .iter()
                    .enumerate()
                    .map(|(i, c)| c.torque(ys[lay.twist(i)], &ys[..n]))
                    .collect(),
            });
        };
        if first {
            first = false;
            if (next_k as f64 * dt - t).abs() < 1e-9 {
                let inside = sample(t, &y, &sys);
                let fw = &y[fw_range.clone()];
                for k in (0..sc.windows.len()).filter(|&k| inside && in_window(k, t)) {
                    if fw_start[k].is_none() {
                        fw_start[k] = Some(fw.to_vec());
                    }
                    fw_end[k].copy_from_slice(fw);
                }
                next_k += 1;
            }
            if let (Some(d), Some(tr)) = (trace_dt, trace.as_mut())
                && (next_trace as f64 * d - t).abs() < 1e-9
            {
                record(t, &y, &sys, tr);
                next_trace += 1;
            }
        }
        let phase = solver.integrate_phase(&sys, t, &y, t_next, &mut |step: &dyn DenseStep| {
            let t1 = step.t1();
            while (next_k as f64) * dt <= t1 + 1e-12 {
                let ts = next_k as f64 * dt;
                step.eval_range(ts, 0, &mut ys[..n_sampled]);
                if nk > 0 {
                    step.eval_range(ts, twists.start, &mut ys[twists.clone()]);
                }
                let inside = sample(ts, &ys, &sys);
                for k in (0..fw_pending.len()).filter(|&k| inside && in_window(k, ts)) {
                    if fw_start[k].is_none() {
                        step.eval_range(ts, fw_range.start, &mut fw_buf);
                        fw_start[k] = Some(fw_buf.clone());
                        fw_end[k].copy_from_slice(&fw_buf);
                        fw_pending[k] = None;
                    } else {
                        fw_pending[k] = Some(ts);
                    }
                }
                next_k += 1;
            }
            // The friction work at each window's last sample in this step.
            let mut done = f64::NAN;
            for k in 0..fw_pending.len() {
                if let Some(ts) = fw_pending[k].take() {
                    if ts != done {
                        step.eval_range(ts, fw_range.start, &mut fw_buf);
                        done = ts;
                    }
                    fw_end[k].copy_from_slice(&fw_buf);
                }
            }
            if let (Some(d), Some(tr)) = (trace_dt, trace.as_mut()) {
                while (next_trace as f64) * d <= t1 + 1e-12 {
                    let ts = next_trace as f64 * d;
                    step.eval(ts, &mut ys);
                    record(ts, &ys, &sys, tr);
                    next_trace += 1;
                }
            }
        })?;
        add_stats(&mut stats, phase.stats);
        stats.phases += 1;
        t = phase.t;
        y = phase.y;
        if let PhaseEnd::Event { index } = phase.end {
            stats.events += 1;
            if sys.watches[index] == Watch::Stall || y[model.engine.body] < model.engine.stall_rad_s
            {
                return Err(SimError::EngineStalled {
                    t_s: t,
                    speed_rpm: y[model.engine.body] * RPM,
                });
            }
        }
        // The work budget, without a clock (see `crate::options::Budget`).
        let steps = stats.steps + stats.rejected;
        if let Some(what) = opt.solver.budget.exceeded(steps, stats.events, t - sc.t0) {
            return Err(SimError::Budget { t_s: t, what });
        }
        if let Some(i) = y[..n].iter().position(|w| w.abs() > W_LIMIT) {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!("speed of body {}", model.body_names[i]),
            });
        }
        if let Some(s) = &sc.settle {
            let target = steady::range_key(model, s.range);
            let mut now: Vec<usize> = a.locked.clone();
            now.sort_unstable();
            if t >= last_break
                && now == target.locked
                && in_band_since
                    .is_some_and(|since| t - since.max(last_break) >= opt.settle_dwell_s)
            {
                settled = true;
                break;
            }
        }
    }
    stats.modes = cache.len();

    let fric: Vec<f64> = (0..nc).map(|i| y[lay.w_friction(i)] * 1e3).collect();
    let mut energy = EnergyBalance {
        engine_work_j: y[lay.w_engine()] * 1e3,
        load_work_j: y[lay.w_load()] * 1e3,
        friction_work_j: fric.iter().sum(),
        friction_work_by_clutch_j: fric,
        leakage_loss_j: y[lay.w_leak()] * 1e3,
        lockup_loss_j: lockup_loss,
        kinetic_energy_change_j: model.kinetic_energy(&y[..n]) - ke0,
        hydraulic_energy_change_j: model.hydro.stored_energy(y[lay.dp()] * 1e5) - eh0,
        damping_loss_j: (0..nk).map(|i| y[lay.w_damping(i)] * 1e3).sum(),
        spring_energy_change_j: model.spring_energy(&y[twists.clone()]) - es0,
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
    let windows = meters
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let start = fw_start[k].clone().unwrap_or_else(|| vec![0.0; nc]);
            let work: Vec<f64> = fw_end[k]
                .iter()
                .zip(&start)
                .map(|(e, s)| (e - s) * 1e3)
                .collect();
            m.finish(&work)
        })
        .collect();
    Ok(RunResult {
        windows,
        energy,
        changes,
        stats,
        trace,
        t_end: t,
        settled,
    })
}

fn add_stats(s: &mut RunStats, p: Stats) {
    s.steps += p.accepted;
    s.rejected += p.rejected;
    s.rhs_evals += p.rhs_evals;
}
