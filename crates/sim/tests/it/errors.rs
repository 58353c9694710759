//! Bad parameters give typed errors; failing runs return errors.

use crate::common::{f2n_f3p, study};
use hmcvt_sim::integrate::SolveError;
use hmcvt_sim::*;

#[test]
fn negative_inertia() {
    let mut t = Transmission::reference();
    t.bodies[3].inertia_kg_m2 = -0.01;
    let e = t.validate().unwrap_err();
    assert!(
        matches!(&e, SimError::OutOfRange { what, .. } if what.contains("sun")),
        "{e}"
    );
    assert!(matches!(
        simulate(&t, &f2n_f3p()),
        Err(SimError::OutOfRange { .. })
    ));
}

#[test]
fn unknown_clutch() {
    let t = Transmission::reference();
    let s = Shift::new("F2(N)", "F3(P)", study()).at(&["C9"], 9.5);
    assert!(
        matches!(simulate(&t, &s), Err(SimError::Unknown { kind: "clutch", name, .. }) if name == "C9")
    );
    let mut t2 = t.clone();
    t2.ranges[0].engaged.push("C11".into());
    assert!(matches!(
        t2.validate(),
        Err(SimError::Unknown { kind: "clutch", .. })
    ));
    let missing = Shift::new("F2(N)", "F3(P)", study()).at(&["C6", "C7"], 9.5);
    assert!(matches!(
        simulate(&t, &missing),
        Err(SimError::InvalidShift(_))
    ));
    assert!(matches!(
        simulate(&t, &Shift::new("F2(N)", "F9", study())),
        Err(SimError::Unknown { kind: "range", .. })
    ));
}

#[test]
fn non_synchronous_ratios() {
    let mut t = Transmission::reference();
    t.gear_ratios.insert("i10".into(), 0.3); // F3 far too fast to meet F2
    assert!(matches!(
        simulate(&t, &f2n_f3p()),
        Err(SimError::NonSynchronous { .. })
    ));
}

#[test]
fn nan_parameters() {
    let mut t = Transmission::reference();
    t.gear_ratios.insert("i4".into(), f64::NAN);
    assert!(matches!(t.validate(), Err(SimError::NonFinite { .. })));
    let mut t = Transmission::reference();
    t.hydrostatic_unit.bulk_modulus_bar = f64::NAN;
    assert!(matches!(t.validate(), Err(SimError::NonFinite { .. })));
    let t = Transmission::reference();
    let mut s = f2n_f3p();
    s.condition.load_torque_nm = f64::NAN;
    assert!(matches!(simulate(&t, &s), Err(SimError::NonFinite { .. })));
    let mut s = f2n_f3p();
    s.commands[0].time_s = f64::INFINITY;
    assert!(matches!(simulate(&t, &s), Err(SimError::NonFinite { .. })));
}

#[test]
fn solver_failures_are_errors() {
    // check(settings, expected failure) on the real shift.
    fn check(solver: SolverSettings, want: fn(&SolveError) -> bool, what: &str) {
        let t = Transmission::reference();
        let opt = SimOptions {
            solver,
            ..SimOptions::default()
        };
        match simulate_with(&t, &f2n_f3p(), &opt) {
            Err(SimError::Solver(e)) => assert!(want(&e), "{what}: {e}"),
            other => panic!("{what}: {other:?}"),
        }
    }
    let d = SolverSettings::default();
    check(
        SolverSettings { max_steps: 20, ..d },
        |e| matches!(e, SolveError::TooManySteps { .. }),
        "20 steps per phase",
    );
    // A tolerance no step of at least h_min can meet: the controller asks
    // for ever smaller steps until it falls below h_min.
    check(
        SolverSettings {
            rtol: 1e-15,
            atol: 1e-15,
            h_min_s: 1e-3,
            ..d
        },
        |e| matches!(e, SolveError::StepSizeUnderflow { .. }),
        "unreachable tolerance",
    );
    check(
        SolverSettings {
            h_max_s: 1e-6,
            h_min_s: 5e-7,
            ..d
        },
        |e| matches!(e, SolveError::TooManySteps { .. }),
        "microsecond steps",
    );
    check(
        SolverSettings {
            rtol: f64::NAN,
            ..d
        },
        |e| matches!(e, SolveError::Invalid(_)),
        "NaN tolerance",
    );
}

#[test]
fn a_stalling_engine_is_an_error() {
    // A weak engine and a long tie-up of C6 and C7.
    let mut t = Transmission::reference();
    t.engine.full_load.torque_nm = vec![130.0; t.engine.full_load.speed_rpm.len()];
    let s = Shift::new("F2(N)", "F3(P)", study())
        .at(&["C7"], 9.5)
        .at(&["C6", "C1", "C3", "C2", "C4"], 11.5);
    let r = simulate(&t, &s);
    assert!(matches!(r, Err(SimError::EngineStalled { .. })), "{r:?}");
}

#[test]
fn an_engine_that_cannot_carry_the_load_has_no_steady_state() {
    let t = Transmission::reference();
    let mut s = f2n_f3p();
    s.condition.load_torque_nm = 5000.0;
    assert!(matches!(
        simulate(&t, &s),
        Err(SimError::NoSteadyState { .. })
    ));
}

#[test]
fn an_engine_beyond_any_physical_speed_is_refused() {
    // An engine governed to 200 000 r/min with the torque to get there used
    // to run until the shafts diverged; its curve is now outside the
    // physical domain and refused before any run.
    let mut t = Transmission::reference();
    t.engine.full_load.speed_rpm = vec![0.0, 1e6];
    t.engine.full_load.torque_nm = vec![1e4, 1e4];
    let r = simulate(&t, &f2n_f3p());
    assert!(
        matches!(&r, Err(SimError::OutOfRange { what, .. }) if what == "engine.full_load.speed_rpm[1]"),
        "{r:?}"
    );
}

#[test]
fn every_failure_is_a_typed_error_not_a_panic() {
    // A data-driven sweep of broken inputs: each must come back as `Err`.
    let base = Transmission::reference();
    type Edit = fn(&mut Transmission, &mut Shift);
    let cases: [(&str, Edit); 8] = [
        ("negative clutch radius", |t, _| {
            t.clutches[0].outer_radius_m = -0.1
        }),
        ("NaN friction", |t, _| {
            t.friction_materials
                .get_mut("wet_paper")
                .unwrap()
                .static_coefficient = f64::NAN
        }),
        ("zero displacement", |t, _| {
            t.hydrostatic_unit.displacement_cm3_per_rev = 0.0
        }),
        ("unknown actuator", |t, _| {
            t.clutches[2].actuator = "nope".into()
        }),
        ("negative vehicle mass", |t, _| {
            t.load.vehicle.as_mut().unwrap().mass_kg = -1.0
        }),
        ("e beyond the pump", |_, s| s.e = Some(3.0)),
        ("zero main pressure", |_, s| {
            s.condition.main_pressure_bar = 0.0
        }),
        ("NaN e", |_, s| s.e = Some(f64::NAN)),
    ];
    for (what, edit) in cases {
        let (mut t, mut s) = (base.clone(), f2n_f3p());
        edit(&mut t, &mut s);
        assert!(simulate(&t, &s).is_err(), "{what} was accepted");
    }
}
