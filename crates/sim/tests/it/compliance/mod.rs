//! Torsional compliance: a two-inertia oscillator against its closed form,
//! the energy balance, the rigid limit, the steady state at rest, bad
//! compliances, and the shipped designs' shifts on `hmcvt-compliant.json`.

use crate::common::{f2n_f3p, fh_f1p, rel, study};
use hmcvt_sim::*;

mod designs;
mod transducer;

const COMPLIANT: &str = include_str!("../../../../../designs/hmcvt-compliant.json");

pub(crate) fn compliant() -> Transmission {
    Transmission::from_json(COMPLIANT).unwrap()
}

/// Engine body `a` drives member `m` through clutch K1 (range "one") or K2
/// (ratio 2, range "two"); `m` drives the loaded body `b` through the
/// spring-damper `s` (k, d). Between K1's release and K2's engagement `m`
/// and `b` coast, free, and the twist the load wound up rings down.
fn oscillator(j_m: f64, j_b: f64, k: f64, d: f64) -> Transmission {
    let json = format!(
        r#"{{
  "name": "two-inertia oscillator",
  "gear_ratios": {{ "two": 2.0 }},
  "bodies": [
    {{ "name": "a", "inertia_kg_m2": 0.5 }},
    {{ "name": "m", "inertia_kg_m2": {j_m} }},
    {{ "name": "b", "inertia_kg_m2": {j_b} }},
    {{ "name": "pump", "inertia_kg_m2": 0.001 }},
    {{ "name": "motor", "inertia_kg_m2": 0.001 }}
  ],
  "gear_pairs": [ {{ "name": "pump", "a": "a", "b": "pump", "ratio": "1" }} ],
  "friction_materials": {{ "flat": {{ "static_coefficient": 0.13, "kinetic": {{ "slip_speed_rad_s": [0.0], "coefficient": [0.1] }} }} }},
  "actuators": {{ "v": {{ "delay_s": 0.02, "fill_volume_l": 0.01, "compliance_l_per_bar": 0.002, "release_rate_bar_s": 100000.0, "kiss_pressure_bar": 1.0 }} }},
  "clutches": [
    {{ "name": "K1", "a": {{ "body": "a" }}, "b": {{ "body": "m" }}, "outer_radius_m": 0.08, "inner_radius_m": 0.06, "friction_surfaces": 2, "material": "flat", "actuator": "v", "drag_nm_s_per_rad": 0.0 }},
    {{ "name": "K2", "a": {{ "body": "a", "ratio": "two" }}, "b": {{ "body": "m" }}, "outer_radius_m": 0.08, "inner_radius_m": 0.06, "friction_surfaces": 2, "material": "flat", "actuator": "v", "drag_nm_s_per_rad": 0.0 }}
  ],
  "compliances": [
    {{ "name": "s", "a": {{ "body": "m" }}, "b": {{ "body": "b" }}, "stiffness_nm_per_rad": {k}, "damping_nm_s_per_rad": {d} }}
  ],
  "hydrostatic_unit": {{ "pump": "pump", "motor": "motor", "displacement_cm3_per_rev": 10.0, "max_displacement_ratio": 1.0, "loop_volume_l": 0.1, "bulk_modulus_bar": 10000.0, "leakage_l_per_min_per_bar": 0.01, "displacement_lag_s": 0.1 }},
  "engine": {{ "body": "a", "inertia_kg_m2": 0.0, "governor_proportional_nm_s_per_rad": 1e-12, "governor_integral_nm_per_rad": 0.0,
    "full_load": {{ "speed_rpm": [0, 5000], "torque_nm": [1000, 1000] }}, "motoring": {{ "speed_rpm": [0, 5000], "torque_nm": [-1000, -1000] }}, "stall_speed_rpm": 10 }},
  "load": {{ "body": "b", "dynamometer_inertia_kg_m2": 0.0, "final_drive": {{ "axle_ratio": 1.0, "wheel_radius_m": 1.0 }} }},
  "shafts": {{ "input": "a", "hm_output": "m", "output": "b" }},
  "ranges": [ {{ "name": "one", "engaged": ["K1"] }}, {{ "name": "two", "engaged": ["K2"] }} ]
}}"#
    );
    Transmission::from_json(&json).unwrap()
}

/// Twist rate `ω_m − ω_b` (rad/s) of the coasting interval of the
/// oscillator, sampled at 20 kHz.
fn ring_down(t: &Transmission, load_nm: f64) -> (f64, Vec<f64>) {
    let cond = OperatingCondition {
        engine_speed_rpm: 1000.0,
        load_torque_nm: load_nm,
        main_pressure_bar: 40.0,
        speed_valve_flow_l_min: 6.0,
    };
    let shift = Shift {
        e: Some(0.0),
        ..Shift::new("one", "two", cond)
            .at(&["K1"], 1.0)
            .at(&["K2"], 3.0)
    };
    let opt = SimOptions {
        trace_rate_hz: Some(20_000.0),
        horizon_s: 0.5,
        ..SimOptions::default()
    };
    let o = simulate_with(t, &shift, &opt).unwrap();
    let tr = o.trace.unwrap();
    let release = o
        .mode_changes
        .iter()
        .find(|m| m.clutch == "K1" && !m.locked)
        .expect("K1 lets go")
        .t_s;
    let rate: Vec<f64> = tr
        .rows
        .iter()
        .filter(|r| r.t_s > release + 1e-3 && r.t_s < release + 0.6)
        .map(|r| (r.body_rpm[1] - r.body_rpm[2]) / RPM_PER_RAD_S)
        .collect();
    (tr.dt_s, rate)
}

/// Period and logarithmic decrement per period of a ring-down, from its
/// zero crossings (interpolated) and the peaks of |x| between them.
fn period_and_decrement(dt: f64, x: &[f64]) -> (f64, f64) {
    let mut zeros = Vec::new();
    for k in 1..x.len() {
        if x[k - 1] != 0.0 && x[k - 1].signum() != x[k].signum() {
            zeros.push((k - 1) as f64 * dt + dt * x[k - 1] / (x[k - 1] - x[k]));
        }
    }
    assert!(zeros.len() >= 7, "too few zero crossings: {}", zeros.len());
    let period = 2.0 * (zeros[6] - zeros[0]) / 6.0;
    let peak = |a: f64, b: f64| {
        x.iter()
            .enumerate()
            .filter(|(k, _)| (*k as f64 * dt) > a && (*k as f64 * dt) < b)
            .map(|(_, v)| v.abs())
            .fold(0.0, f64::max)
    };
    let (p1, p3) = (peak(zeros[0], zeros[1]), peak(zeros[2], zeros[3]));
    (period, (p1 / p3).ln())
}

#[test]
fn two_inertias_ring_at_the_analytic_frequency_and_decay() {
    let (j_m, j_b, k) = (0.05f64, 0.5f64, 500.0f64);
    let j_red = j_m * j_b / (j_m + j_b);
    let w_n = (k * (1.0 / j_m + 1.0 / j_b)).sqrt();
    for zeta in [0.02, 0.1] {
        let d = 2.0 * zeta * (k * j_red).sqrt();
        let (dt, rate) = ring_down(&oscillator(j_m, j_b, k, d), 20.0);
        let (period, decrement) = period_and_decrement(dt, &rate);
        let w_d = w_n * (1.0 - zeta * zeta).sqrt();
        let expect_period = 2.0 * std::f64::consts::PI / w_d;
        let expect_decrement = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
        assert!(
            rel(period, expect_period, 0.0) < 2e-3,
            "ζ = {zeta}: period {period} s, analytic {expect_period} s"
        );
        assert!(
            rel(decrement, expect_decrement, 0.0) < 0.02,
            "ζ = {zeta}: decrement {decrement}, analytic {expect_decrement}"
        );
    }
}

#[test]
fn an_undamped_pair_keeps_its_amplitude_and_closes_the_energy_balance() {
    let t = oscillator(0.05, 0.5, 500.0, 0.0);
    let (dt, rate) = ring_down(&t, 20.0);
    let (_, decrement) = period_and_decrement(dt, &rate);
    assert!(decrement.abs() < 1e-3, "decrement {decrement}");
    let cond = OperatingCondition {
        engine_speed_rpm: 1000.0,
        load_torque_nm: 20.0,
        main_pressure_bar: 40.0,
        speed_valve_flow_l_min: 6.0,
    };
    let shift = Shift {
        e: Some(0.0),
        ..Shift::new("one", "two", cond)
            .at(&["K1"], 1.0)
            .at(&["K2"], 1.5)
    };
    let o = simulate(&t, &shift).unwrap();
    assert!(o.energy.relative_residual() < 1e-6, "{:?}", o.energy);
    assert_eq!(o.energy.damping_loss_j, 0.0);
}

fn check_balance(t: &Transmission, shift: &Shift) -> Outcome {
    let o = simulate(t, shift).unwrap();
    let e = &o.energy;
    assert!(
        e.relative_residual() < 1e-3,
        "{}: residual {} J of {} J",
        o.shift,
        e.residual_j,
        e.engine_work_j
    );
    assert!(e.damping_loss_j > 0.0, "the dampers dissipate");
    assert!(e.friction_work_by_clutch_j.iter().all(|w| *w >= -1e-9));
    o
}

#[test]
fn energy_balance_closes_with_compliance() {
    let t = compliant();
    check_balance(&t, &f2n_f3p());
    check_balance(&t, &fh_f1p());
    // A tie-up: C7 engages a second before C6 lets go.
    check_balance(
        &t,
        &Shift::new("F2(N)", "F3(P)", study())
            .at(&["C7"], 9.5)
            .at(&["C6", "C1", "C3", "C2", "C4"], 10.5),
    );
    // The wound-up springs: a spring energy change that is not zero (the
    // to-range carries another torque in the HM shaft).
    let o = check_balance(
        &t,
        &Shift::new("F1(N)", "F2(P)", study())
            .at(&["C1", "C3"], 9.5)
            .at(&["C2", "C4"], 10.0)
            .at(&["C5", "C6"], 10.5),
    );
    assert!(o.energy.spring_energy_change_j.abs() > 1e-3);
}

/// The compliant transmission with every stiffness × `scale` and every
/// damping × √scale (the damping ratios kept).
fn stiffened(scale: f64) -> Transmission {
    let mut t = compliant();
    for c in &mut t.compliances {
        c.stiffness_nm_per_rad *= scale;
        c.damping_nm_s_per_rad *= scale.sqrt();
    }
    t
}

#[test]
fn stiff_compliances_give_the_rigid_models_indices() {
    let rigid = Transmission::reference();
    let stiff = stiffened(100.0);
    for shift in [f2n_f3p(), fh_f1p()] {
        let a = simulate(&rigid, &shift).unwrap().indices;
        let b = simulate(&stiff, &shift).unwrap().indices;
        let soft = simulate(&compliant(), &shift).unwrap().indices;
        let name = format!("{} -> {}", shift.from, shift.to);
        assert!(
            (a.speed_drop_percent - b.speed_drop_percent).abs() < 0.2,
            "{name}: I {} vs {}",
            a.speed_drop_percent,
            b.speed_drop_percent
        );
        assert!(
            rel(a.load_coefficient, b.load_coefficient, 0.0) < 0.02,
            "{name}: II"
        );
        assert!(
            rel(a.hm_impact_m_s3, b.hm_impact_m_s3, 0.0) < 0.03,
            "{name}: III"
        );
        assert!(
            rel(a.output_impact_m_s3, b.output_impact_m_s3, 0.0) < 0.05,
            "{name}: IV {} vs {}",
            a.output_impact_m_s3,
            b.output_impact_m_s3
        );
        assert!(
            rel(a.output_impact_m_s3, soft.output_impact_m_s3, 0.0)
                > rel(a.output_impact_m_s3, b.output_impact_m_s3, 0.0),
            "{name}: the soft driveline is further from the rigid IV than the stiff one"
        );
    }
}

#[test]
fn a_range_at_steady_state_stays_still_with_its_springs_wound_up() {
    let t = compliant();
    let c = study();
    let e = synchronous_ratio(&t, "F2(N)", "F3(P)", &c).unwrap();
    let s = steady_state(&t, "F2(N)", e, &c).unwrap();
    // The driveline carries the load torque, wound up by T/k.
    let (name, torque) = &s.compliance_torques_nm[0];
    assert_eq!(name, "driveline");
    assert!(
        (torque - 100.0).abs() < 1e-6,
        "driveline carries {torque} N·m"
    );
    let k = t.compliances[0].stiffness_nm_per_rad;
    assert!((s.compliance_twists_rad[0] - 100.0 / k).abs() < 1e-12);
    // The speeds are the rigid model's.
    let r = steady_state(&Transmission::reference(), "F2(N)", e, &c).unwrap();
    assert!(rel(s.output_speed_rpm, r.output_speed_rpm, 1.0) < 1e-9);
    assert!(
        s.compliance_torques_nm[1].1.abs() > 10.0,
        "the HM shaft carries torque"
    );

    // Before the first command takes effect (lead 0.2 s + valve delay) the
    // run stays where it started: no acceleration, constant twist.
    let opt = SimOptions {
        trace_rate_hz: Some(1000.0),
        ..SimOptions::default()
    };
    let o = simulate_with(&t, &f2n_f3p(), &opt).unwrap();
    let tr = o.trace.unwrap();
    let quiet: Vec<&TraceRow> = tr.rows.iter().filter(|r| r.t_s < 9.5 + 0.049).collect();
    assert!(quiet.len() > 200);
    let first = quiet[0];
    for r in &quiet {
        for (a, b) in r.body_rpm.iter().zip(&first.body_rpm) {
            assert!(
                (a - b).abs() < 1e-6,
                "a speed moved at {} s: {a} vs {b}",
                r.t_s
            );
        }
        for (k, (a, b)) in r
            .compliance_twist_rad
            .iter()
            .zip(&s.compliance_twists_rad)
            .enumerate()
        {
            assert!((a - b).abs() < 1e-9, "twist {k} moved at {} s", r.t_s);
        }
        assert!((r.output_torque_nm - 100.0).abs() < 1e-3);
    }
}

#[test]
fn bad_compliances_are_typed_errors_naming_them() {
    let check = |edit: &dyn Fn(&mut Transmission), want: &str| {
        let mut t = compliant();
        edit(&mut t);
        let err = simulate(&t, &f2n_f3p()).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(want), "{msg} should contain {want}");
        assert!(
            matches!(
                err,
                SimError::Unknown { .. }
                    | SimError::OutOfRange { .. }
                    | SimError::NonFinite { .. }
                    | SimError::Duplicate { .. }
                    | SimError::InconsistentCouplings(_)
                    | SimError::BadRatio { .. }
            ),
            "{err:?}"
        );
    };
    check(
        &|t| t.compliances[0].b.body = "axle".into(),
        "unknown body \"axle\" in compliance driveline",
    );
    check(
        &|t| t.compliances[1].stiffness_nm_per_rad = 0.0,
        "compliance hm_shaft: stiffness_nm_per_rad = 0: must be > 0",
    );
    check(
        &|t| t.compliances[0].stiffness_nm_per_rad = -5.0,
        "compliance driveline: stiffness_nm_per_rad = -5",
    );
    check(
        &|t| t.compliances[0].damping_nm_s_per_rad = -1.0,
        "compliance driveline: damping_nm_s_per_rad = -1: must be >= 0",
    );
    check(
        &|t| t.compliances[0].damping_nm_s_per_rad = f64::NAN,
        "compliance driveline: damping_nm_s_per_rad is not a finite number",
    );
    check(
        &|t| t.compliances[0].stiffness_nm_per_rad = f64::INFINITY,
        "compliance driveline: stiffness_nm_per_rad is not a finite number",
    );
    check(
        &|t| t.compliances[0].a.ratio = "i99".into(),
        "compliance driveline",
    );
    check(
        &|t| t.compliances[0].b.body = "output".into(),
        "compliance driveline joins body output to itself",
    );
    check(
        &|t| {
            let c = t.compliances[0].clone();
            t.compliances.push(c);
        },
        "duplicate compliance \"driveline\"",
    );
}

#[test]
fn a_rigid_file_serializes_without_compliances() {
    let t = Transmission::reference();
    let json = serde_json::to_string(&t).unwrap();
    assert!(!json.contains("compliances"));
    let c = compliant();
    let back = Transmission::from_json(&serde_json::to_string(&c).unwrap()).unwrap();
    assert_eq!(back, c);
}
