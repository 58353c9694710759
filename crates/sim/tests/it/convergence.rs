//! Tightening the solver tolerances tenfold moves no index by 1 % or more,
//! and on the reference, the compliant and the calibrated transmission every
//! index at the default settings is within 0.5 % of a reference solution at
//! rtol = atol = 1e-10.

use crate::common::{f2n_f3p, fh_f1p, rel};
use hmcvt_sim::*;

const COMPLIANT: &str = include_str!("../../../../designs/hmcvt-compliant.json");
const CALIBRATED: &str = include_str!("../../../../designs/hmcvt-calibrated.json");

fn indices_close(a: &ShiftIndices, b: &ShiftIndices, what: &str) {
    indices_within(a, b, 0.01, what);
}

/// Every index of `a` within `bound` (relative, with a floor near zero) of
/// `b`'s; the friction work and peak slip power of every clutch too.
fn indices_within(a: &ShiftIndices, b: &ShiftIndices, bound: f64, what: &str) {
    let pairs = [
        (
            "speed drop",
            a.speed_drop_percent,
            b.speed_drop_percent,
            1.0,
        ),
        (
            "load coefficient",
            a.load_coefficient,
            b.load_coefficient,
            1e-3,
        ),
        ("HM impact", a.hm_impact_rad_s3, b.hm_impact_rad_s3, 1e-3),
        (
            "output impact",
            a.output_impact_m_s3,
            b.output_impact_m_s3,
            1e-3,
        ),
        (
            "min speed",
            a.min_output_speed_rpm,
            b.min_output_speed_rpm,
            1.0,
        ),
        (
            "max torque",
            a.max_output_torque_nm,
            b.max_output_torque_nm,
            1.0,
        ),
        (
            "shift time",
            a.shift_time_s.unwrap_or(0.0),
            b.shift_time_s.unwrap_or(0.0),
            1e-3,
        ),
    ];
    for (name, x, y, floor) in pairs {
        assert!(rel(x, y, floor) < bound, "{what}: {name} {x} vs {y}");
    }
    for (ca, cb) in a.clutches.iter().zip(&b.clutches) {
        assert!(
            rel(ca.friction_work_j, cb.friction_work_j, 1.0) < bound,
            "{what}: {} work",
            ca.name
        );
        assert!(
            rel(ca.peak_slip_power_w, cb.peak_slip_power_w, 10.0) < bound,
            "{what}: {} power",
            ca.name
        );
    }
}

#[test]
fn indices_converge_with_the_tolerance() {
    let t = Transmission::reference();
    // The study's two shifts, the L9 run whose engine slides along its
    // full-load curve while C4 sits at capacity (run 5 of Tables 3–6: a
    // marginal case that once depended on the tolerance), and a tie-up.
    for shift in shifts() {
        let base = SimOptions::default();
        let tight = SimOptions {
            solver: base.solver.tightened(10.0),
            ..base.clone()
        };
        let a = simulate_with(&t, &shift, &base).unwrap();
        let b = simulate_with(&t, &shift, &tight).unwrap();
        assert!(
            b.stats.steps > a.stats.steps,
            "tighter tolerance, more steps"
        );
        let what = format!("{} {:?}", a.shift, shift.commands);
        indices_close(&a.indices, &b.indices, &what);
    }
}

/// The shifts of [`indices_converge_with_the_tolerance`].
fn shifts() -> [Shift; 4] {
    let study = OperatingCondition::shift_study();
    [
        f2n_f3p(),
        fh_f1p(),
        Shift::new("F2(N)", "F3(P)", study)
            .at(&["C1", "C3"], 10.0)
            .at(&["C2", "C4"], 10.0)
            .at(&["C6", "C7"], 10.5),
        Shift::new("F2(N)", "F3(P)", study)
            .at(&["C7"], 9.5)
            .at(&["C6", "C1", "C3", "C2", "C4"], 10.0),
    ]
}

/// The accuracy bound of the default solver settings (README
/// "Performance"): every index within 0.5 % of the solution at
/// rtol = atol = 1e-10, on every shipped transmission with its measuring
/// definitions (`SimOptions::for_transmission`). The shipped designs' runs
/// are checked the same way in `hmcvt-runner`'s `tests/it/accuracy.rs`.
#[test]
fn indices_are_within_half_a_percent_of_a_1e_10_solution() {
    let models = [
        ("reference", Transmission::reference()),
        ("compliant", Transmission::from_json(COMPLIANT).unwrap()),
        ("calibrated", Transmission::from_json(CALIBRATED).unwrap()),
    ];
    for (name, t) in &models {
        let base = SimOptions::for_transmission(t);
        let mut exact = base.clone();
        exact.solver.rtol = 1e-10;
        exact.solver.atol = 1e-10;
        for shift in shifts() {
            let a = simulate_with(t, &shift, &base).unwrap();
            let b = simulate_with(t, &shift, &exact).unwrap();
            assert!(
                b.stats.steps > a.stats.steps,
                "{name}: 1e-10 takes more steps"
            );
            let what = format!("{name} {} {:?}", a.shift, shift.commands);
            indices_within(&a.indices, &b.indices, 0.005, &what);
            assert!(
                rel(a.indices.hm_impact_m_s3, b.indices.hm_impact_m_s3, 1.0) < 0.005,
                "{what}: III {} vs {}",
                a.indices.hm_impact_m_s3,
                b.indices.hm_impact_m_s3
            );
        }
    }
}
