//! Steady state of a range, computed directly, and the synchronous
//! displacement ratio of a shift.
//!
//! In a range the locked set is fixed and no engaged clutch slips, so every
//! torque is linear in the unknowns — the free speeds `q` (`ω = N·q`), `Δp`
//! and the engine torque `T_e` — for a given `e`:
//!
//! - `Nᵀ·τ(ω, Δp, T_e) = 0` (no acceleration; open clutches drag),
//! - `e·D·ω_P − D·ω_M − C_l·Δp = 0` (no pressure change),
//! - `ω_engine = ω_set` (isochronous governor, its integrator holds `T_e`).
//!
//! One LU solve. The synchronous `e` of a shift is where the two ranges'
//! steady output speeds meet (bracketed, then Illinois regula falsi).
//!
//! A compliance transmits its torque with zero twist rate, so in a steady
//! state it acts as a rigid joint ([`Mode::rigid`]): the speeds follow as
//! if the drivetrain were rigid, and the torque `T` it carries — the
//! constraint torque of its row — gives its twist `φ0 = T/k`, from which a
//! shift starts at rest in equilibrium.

use crate::condition::OperatingCondition;
use crate::error::{Result, SimError};
use crate::mode::{Mode, ModeKey};
use crate::model::Model;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The steady state of a range at one `e`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SteadyState {
    /// Range name.
    pub range: String,
    /// Displacement ratio.
    pub e: f64,
    /// Body speeds, rad/s, in the transmission's body order.
    pub speeds_rad_s: Vec<f64>,
    /// Loop pressure difference, Pa.
    pub delta_p_pa: f64,
    /// Engine torque, N·m.
    pub engine_torque_nm: f64,
    /// Output shaft speed, r/min.
    pub output_speed_rpm: f64,
    /// HM output shaft speed, r/min.
    pub hm_output_speed_rpm: f64,
    /// Output shaft torque at the transducer, N·m.
    pub output_torque_nm: f64,
    /// Torque of each engaged clutch (on its member A), N·m, by name.
    pub clutch_torques_nm: Vec<(String, f64)>,
    /// Torque `T` of each compliance, N·m, by name (transmission order).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliance_torques_nm: Vec<(String, f64)>,
    /// Twist `φ0 = T/k` of each compliance, rad (transmission order).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliance_twists_rad: Vec<f64>,
    /// Direction of travel (+1 / −1) the load opposes.
    pub direction: f64,
}

const RPM: f64 = 30.0 / std::f64::consts::PI;

/// The range's steady kinematics: its mode with the compliances rigid.
pub(crate) fn range_mode(model: &Model, range: usize) -> Result<Mode> {
    Mode::rigid(model, range_key(model, range))
}

/// The range's mode: its sleeves and clutches (index order).
pub(crate) fn range_key(model: &Model, range: usize) -> ModeKey {
    let r = &model.ranges[range];
    ModeKey {
        sleeves: r.sleeves,
        locked: (0..model.clutches.len())
            .filter(|i| r.clutches >> i & 1 == 1)
            .collect(),
        load_held: false,
    }
}

fn solve(
    model: &Model,
    mode: &Mode,
    e: f64,
    w_set: f64,
    load: f64,
    dir: f64,
) -> Option<(Vec<f64>, f64, f64)> {
    let n = model.n_bodies();
    let dof = mode.dof;
    let h = &model.hydro;
    let d = h.displacement_m3_rad;
    // Unknowns: q (dof), Δp, T_e.
    let m = dof + 2;
    let mut a = DMatrix::<f64>::zeros(m, m);
    let mut b = DVector::<f64>::zeros(m);
    // Drag stiffness A_w = −Σ drag·c cᵀ of the clutches not locked.
    let mut aw = DMatrix::<f64>::zeros(n, n);
    for (i, c) in model.clutches.iter().enumerate() {
        if mode.key.locked.contains(&i) {
            continue;
        }
        let row = c.row(n);
        for r in 0..n {
            for k in 0..n {
                aw[(r, k)] -= c.drag * row[r] * row[k];
            }
        }
    }
    let nmat = DMatrix::from_fn(n, dof, |r, c| mode.null[c][r]);
    let nt_aw_n = nmat.transpose() * &aw * &nmat;
    let mut tau_dp = vec![0.0; n];
    tau_dp[h.pump] += -e * d;
    tau_dp[h.motor] += d;
    let mut tau_load = vec![0.0; n];
    tau_load[model.load.body] += model.load.torque(dir, load);
    for i in 0..dof {
        for k in 0..dof {
            a[(i, k)] = nt_aw_n[(i, k)];
        }
        a[(i, dof)] = (0..n).map(|r| mode.null[i][r] * tau_dp[r]).sum();
        a[(i, dof + 1)] = mode.null[i][model.engine.body];
        b[i] = -(0..n).map(|r| mode.null[i][r] * tau_load[r]).sum::<f64>();
    }
    for k in 0..dof {
        a[(dof, k)] = e * d * mode.null[k][h.pump] - d * mode.null[k][h.motor];
        a[(dof + 1, k)] = mode.null[k][model.engine.body];
    }
    a[(dof, dof)] = -h.leakage_m3_s_pa;
    b[dof + 1] = w_set;
    // Scale rows so the singularity test is meaningful across units.
    for r in 0..m {
        let s = (0..m).map(|c| a[(r, c)].abs()).fold(0.0, f64::max);
        if s > 0.0 {
            for c in 0..m {
                a[(r, c)] /= s;
            }
            b[r] /= s;
        }
    }
    let lu = a.clone().lu();
    let x = lu.solve(&b)?;
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let resid = (&a * &x - &b).amax();
    if resid > 1e-8 * (1.0 + b.amax()) {
        return None;
    }
    let w: Vec<f64> = (0..n)
        .map(|r| (0..dof).map(|k| mode.null[k][r] * x[k]).sum())
        .collect();
    Some((w, x[dof], x[dof + 1]))
}

/// Steady state of range `range` at displacement ratio `e`.
pub(crate) fn compute(
    model: &Model,
    range: usize,
    e: f64,
    cond: &OperatingCondition,
) -> Result<SteadyState> {
    let mode = range_mode(model, range)?;
    compute_in(model, range, &mode, e, cond)
}

/// [`compute`] with the range's mode ([`range_mode`]) already built.
pub(crate) fn compute_in(
    model: &Model,
    range: usize,
    mode: &Mode,
    e: f64,
    cond: &OperatingCondition,
) -> Result<SteadyState> {
    let (w_set, load, p_max, _) = cond.si()?;
    let name = model.ranges[range].name.clone();
    let fail = |why: String| SimError::NoSteadyState {
        range: name.clone(),
        why,
    };
    if !e.is_finite() {
        return Err(SimError::NonFinite {
            what: "displacement ratio e".into(),
        });
    }
    if e.abs() > model.hydro.e_max * (1.0 + 1e-12) {
        return Err(fail(format!(
            "|e| = {} exceeds the pump's {}",
            e.abs(),
            model.hydro.e_max
        )));
    }
    let free = || fail("a body can turn freely (no drag, no constraint)".into());
    // Direction of travel from the unloaded solution, then the loaded one.
    let (w0, _, _) = solve(model, mode, e, w_set, 0.0, 1.0).ok_or_else(free)?;
    let dir = if w0[model.load.body] < 0.0 { -1.0 } else { 1.0 };
    let (w, dp, te) = solve(model, mode, e, w_set, load, dir).ok_or_else(free)?;

    let eng = &model.engine;
    let (full, mot) = (eng.full_load.eval(w_set), eng.motoring.eval(w_set));
    if te > full || te < mot {
        return Err(fail(format!(
            "the engine would need {te:.1} N·m at {:.0} r/min, outside [{mot:.1}, {full:.1}]",
            w_set * RPM
        )));
    }
    // Locked clutch torques from the full torque vector.
    let n = model.n_bodies();
    let mut tau = vec![0.0; n];
    tau[eng.body] += te;
    tau[model.hydro.pump] += model.hydro.pump_torque(e, dp);
    tau[model.hydro.motor] += model.hydro.motor_torque(dp);
    tau[model.load.body] += model.load.torque(dir, load);
    for (i, c) in model.clutches.iter().enumerate() {
        if !mode.key.locked.contains(&i) {
            c.apply(-c.drag * c.slip(&w), &mut tau);
        }
    }
    let mut clutch_torques = Vec::new();
    for (li, &ci) in mode.key.locked.iter().enumerate() {
        let c = &model.clutches[ci];
        let t = mode.reaction(li, &tau);
        let cap = c.static_capacity((p_max - c.actuator.kiss_pa).max(0.0));
        if t.abs() > cap {
            return Err(fail(format!(
                "clutch {} would carry {:.1} N·m, above its static capacity {cap:.1} N·m",
                c.name,
                t.abs()
            )));
        }
        clutch_torques.push((c.name.clone(), t));
    }
    let compliance_torques: Vec<(String, f64)> = model
        .compliances
        .iter()
        .enumerate()
        .map(|(i, c)| (c.name.clone(), mode.compliance_torque(i, &tau)))
        .collect();
    let twists = model
        .compliances
        .iter()
        .zip(&compliance_torques)
        .map(|(c, (_, t))| c.twist_for(*t))
        .collect();
    Ok(SteadyState {
        range: name,
        e,
        output_speed_rpm: w[model.output] * RPM,
        hm_output_speed_rpm: w[model.hm_output] * RPM,
        output_torque_nm: model.load.measured_torque(dir, load, 0.0),
        speeds_rad_s: w,
        delta_p_pa: dp,
        engine_torque_nm: te,
        clutch_torques_nm: clutch_torques,
        compliance_torques_nm: compliance_torques,
        compliance_twists_rad: twists,
        direction: dir,
    })
}

/// The `e` at which ranges `from` and `to` have the same steady output speed.
pub(crate) fn synchronous_e(
    model: &Model,
    from: usize,
    to: usize,
    cond: &OperatingCondition,
) -> Result<f64> {
    let (mf, mt) = (range_mode(model, from)?, range_mode(model, to)?);
    synchronous_e_in(model, (from, &mf), (to, &mt), cond)
}

/// [`synchronous_e`] with the two ranges' modes already built.
pub(crate) fn synchronous_e_in(
    model: &Model,
    (from, mf): (usize, &Mode),
    (to, mt): (usize, &Mode),
    cond: &OperatingCondition,
) -> Result<f64> {
    let e_max = model.hydro.e_max;
    let nonsync = || SimError::NonSynchronous {
        from: model.ranges[from].name.clone(),
        to: model.ranges[to].name.clone(),
        e_max,
    };
    let f = |e: f64| -> Result<f64> {
        Ok(compute_in(model, from, mf, e, cond)?.output_speed_rpm
            - compute_in(model, to, mt, e, cond)?.output_speed_rpm)
    };
    // Bracket on a grid; the speeds are close to affine in e, so one
    // sign change is expected.
    const GRID: usize = 8;
    let mut prev = (-e_max, f(-e_max)?);
    let mut bracket = None;
    if prev.1 == 0.0 {
        return Ok(prev.0);
    }
    for k in 1..=GRID {
        let e = -e_max + 2.0 * e_max * k as f64 / GRID as f64;
        let v = f(e)?;
        if v == 0.0 {
            return Ok(e);
        }
        if v.signum() != prev.1.signum() {
            bracket = Some((prev, (e, v)));
            break;
        }
        prev = (e, v);
    }
    let ((mut a, mut fa), (mut b, mut fb)) = bracket.ok_or_else(nonsync)?;
    // Illinois: keep a bracket [a, b], halve the stale end's weight.
    for _ in 0..200 {
        let c = b - fb * (b - a) / (fb - fa);
        let fc = f(c)?;
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = c;
        fb = fc;
        if fc.abs() < 1e-12 || (b - a).abs() < 1e-14 {
            return Ok(c);
        }
    }
    Ok(0.5 * (a + b))
}
