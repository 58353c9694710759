//! Cross-check of our Dormand–Prince against the published
//! `differential-equations` crate on the HMCVT's own ODE: one fixed-mode
//! phase of a real F2(N) → F3(P) shift (group 1 still locked, C6 released,
//! C7 slipping on its pressure ramp), with the engine governor, the
//! hydrostatic loop, the e lag and the energy quadratures all live.

use crate::condition::OperatingCondition;
use crate::engine::GovernorState;
use crate::integrate::{DenseStep, Dopri5, OdeSystem, Solver, Tolerances};
use crate::mode::{Mode, ModeKey};
use crate::model::Model;
use crate::steady;
use crate::system::{Layout, PhaseSystem};
use crate::transmission::Transmission;
use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};

/// The phase as a `differential-equations` ODE (same right-hand side).
struct Theirs<'a>(&'a PhaseSystem<'a>);

impl ODE<f64, Vec<f64>> for Theirs<'_> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        self.0.rhs(t, y, dydt);
    }
}

#[test]
fn a_phase_of_a_real_shift_agrees_with_differential_equations() {
    let t = Transmission::reference();
    let model = Model::new(&t).unwrap();
    let cond = OperatingCondition::shift_study();
    let (w_set, t_load, _, _) = cond.si().unwrap();
    let from = model.range("F2(N)").unwrap();
    let to = model.range("F3(P)").unwrap();
    let e = steady::synchronous_e(&model, from, to, &cond).unwrap();
    let s0 = steady::compute(&model, from, e, &cond).unwrap();
    let (c1, c3, c7) = (
        model.clutch("C1", "").unwrap(),
        model.clutch("C3", "").unwrap(),
        model.clutch("C7", "").unwrap(),
    );
    let mode = Mode::new(
        &model,
        ModeKey {
            sleeves: model.ranges[from].sleeves,
            locked: vec![c1, c3],
            load_held: false,
        },
    )
    .unwrap();
    let lay = Layout::of(&model);
    let n = lay.n;
    let mut y0 = vec![0.0; lay.dim()];
    y0[..n].copy_from_slice(&s0.speeds_rad_s);
    y0[lay.dp()] = s0.delta_p_pa * 1e-5;
    y0[lay.e()] = e;
    y0[lay.x()] = s0.engine_torque_nm;
    // C7's clamping pressure rises at 100 bar/s from the kiss point at t = 0.
    let mut clamp = vec![(0.0, 0.0); model.clutches.len()];
    clamp[c7] = (0.0, 1e7);
    let dir: Vec<f64> = model
        .clutches
        .iter()
        .map(|c| if c.slip(&y0[..n]) < 0.0 { -1.0 } else { 1.0 })
        .collect();
    let sys = PhaseSystem {
        model: &model,
        mode: &mode,
        locked: 1 << c1 | 1 << c3,
        pinned: 0,
        dir,
        clamp,
        e_cmd: (e, 0.0),
        governor: GovernorState::Regulating,
        w_set,
        t_load,
        travel: 1.0,
        load_held: false,
        watches: Vec::new(),
    };
    let t_end = 0.25;
    // The phase stays smooth: C7 keeps slipping the same way.
    let ours_at = |rtol: f64| {
        let mut s = Dopri5::new(Tolerances {
            rtol,
            atol: rtol,
            ..Tolerances::default()
        });
        let p = s
            .integrate_phase(&sys, 0.0, &y0, t_end, &mut |_: &dyn DenseStep| {})
            .unwrap();
        assert_eq!(p.t, t_end);
        p.y
    };
    let sol = IVP::ode(&Theirs(&sys), 0.0, t_end, y0.clone())
        .method(ExplicitRungeKutta::dop853().rtol(1e-13).atol(1e-13))
        .solve()
        .unwrap_or_else(|e| panic!("reference solver failed: {e:?}"));
    let reference = sol.y.last().unwrap().clone();
    let slip7 = model.clutches[c7].slip(&reference[..n]);
    assert!(
        slip7.abs() > 1.0 && slip7.signum() == sys.dir[c7],
        "C7 still slips at the end: {slip7}"
    );
    // Something happens: the output and the HM shaft change speed.
    assert!((reference[model.hm_output] - y0[model.hm_output]).abs() > 5.0);
    let diff = |y: &[f64]| {
        y.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs() / (1.0 + b.abs()))
            .fold(0.0, f64::max)
    };
    let mut prev = f64::INFINITY;
    for rtol in [1e-6, 1e-8, 1e-10] {
        let d = diff(&ours_at(rtol));
        assert!(d < 100.0 * rtol, "rtol {rtol}: max rel. diff {d:e}");
        assert!(d < prev, "no improvement at rtol {rtol}: {d:e} vs {prev:e}");
        prev = d;
    }
    // Their Dormand–Prince at the same tolerance lands in the same band.
    let sol5 = IVP::ode(&Theirs(&sys), 0.0, t_end, y0.clone())
        .method(ExplicitRungeKutta::dopri5().rtol(1e-8).atol(1e-8))
        .solve()
        .unwrap();
    let theirs = diff(sol5.y.last().unwrap());
    let ours = diff(&ours_at(1e-8));
    assert!(
        ours < 10.0 * theirs.max(1e-12) && theirs < 10.0 * ours.max(1e-12),
        "ours {ours:e} vs theirs {theirs:e}"
    );
}
