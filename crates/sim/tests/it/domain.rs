//! The physical domain (docs/model.md, Domain) and the run budget: absurd
//! numbers are refused with the place and the range, and no run works
//! without bound.

use crate::common::f2n_f3p;
use hmcvt_sim::*;

/// Each edit of the reference must be refused naming `what`.
fn refused(edit: impl Fn(&mut Transmission), what: &str) {
    let mut t = Transmission::reference();
    edit(&mut t);
    match t.validate() {
        Err(SimError::OutOfRange { what: w, why, .. }) => {
            assert_eq!(w, what);
            assert!(
                why.contains("physical domain") || why.contains("coefficient"),
                "{what}: {why}"
            );
        }
        other => panic!("{what}: {other:?}"),
    }
    assert!(simulate(&t, &f2n_f3p()).is_err(), "{what}");
}

#[test]
fn absurd_transmissions_are_refused_at_load_time() {
    // The cases: each passed `check` and then hung or gave absurd
    // indices.
    refused(
        |t| t.hydrostatic_unit.displacement_cm3_per_rev = 1e9,
        "hydrostatic_unit.displacement_cm3_per_rev",
    );
    refused(
        |t| t.hydrostatic_unit.loop_volume_l = 1e6,
        "hydrostatic_unit.loop_volume_l",
    );
    refused(
        |t| t.hydrostatic_unit.bulk_modulus_bar = 1e-9,
        "hydrostatic_unit.bulk_modulus_bar",
    );
    refused(
        |t| t.load.final_drive.wheel_radius_m = 1e6,
        "load.final_drive.wheel_radius_m",
    );
    refused(
        |t| {
            t.gear_ratios.insert("i1".into(), 1e6);
        },
        "gear ratio i1",
    );
    refused(
        |t| {
            let m = t.friction_materials.get_mut("wet_paper").unwrap();
            m.kinetic.coefficient = vec![10.0; m.kinetic.coefficient.len()];
        },
        "friction material wet_paper: kinetic.coefficient[0]",
    );
    // A table falling with slip (negative damping: friction work came out
    // negative).
    refused(
        |t| {
            let m = t.friction_materials.get_mut("wet_paper").unwrap();
            m.kinetic.coefficient = vec![0.12, 0.1, 0.08, 0.05, 0.02, 0.01];
        },
        "friction material wet_paper: kinetic.coefficient[2]",
    );
    refused(
        |t| t.bodies[0].inertia_kg_m2 = 1e9,
        "body input: inertia_kg_m2",
    );
    refused(
        |t| t.clutches[0].outer_radius_m = 50.0,
        "clutch C1: outer_radius_m",
    );
}

#[test]
fn the_reference_and_its_bounds_are_inside_the_domain() {
    let mut t = Transmission::reference();
    t.validate().unwrap();
    // A value on a bound is allowed.
    t.hydrostatic_unit.displacement_cm3_per_rev = domain::DISPLACEMENT.max;
    t.validate().unwrap();
    t.hydrostatic_unit.displacement_cm3_per_rev = domain::DISPLACEMENT.max * 1.001;
    assert!(t.validate().is_err());
}

#[test]
fn the_message_names_the_place_and_the_range() {
    let mut t = Transmission::reference();
    t.hydrostatic_unit.bulk_modulus_bar = 1e-9;
    assert_eq!(
        t.validate().unwrap_err().to_string(),
        "hydrostatic_unit.bulk_modulus_bar = 1e-9: outside the physical domain [100, 25000] bar (docs/model.md, Domain)"
    );
}

#[test]
fn a_sign_flipped_ratio_is_an_error_not_a_negative_gamma() {
    // i1 drives C1 and C2: flipped, F3(P) turns the output backwards and
    // γ came out as −0.15.
    let mut t = Transmission::reference();
    let i1 = t.gear_ratios["i1"];
    t.gear_ratios.insert("i1".into(), -i1);
    let r = simulate(&t, &f2n_f3p());
    assert!(
        matches!(&r, Err(SimError::NoSteadyState { range, why }) if range == "F3(P)" && why.contains("backward")),
        "{r:?}"
    );
}

#[test]
fn load_torque_for_indices_is_at_least_one_newton_metre() {
    let mut c = OperatingCondition::shift_study();
    domain::check_condition_for_indices(&c).unwrap();
    for bad in [0.0, 1e-300, -1.0, 1e9, f64::NAN] {
        c.load_torque_nm = bad;
        assert!(domain::check_condition_for_indices(&c).is_err(), "{bad}");
    }
}

#[test]
fn the_step_budget_ends_a_run_with_a_typed_error() {
    // 10 µs steps, 10⁵ per simulated second, against a budget of 1 000 +
    // 10 000 per simulated second: the run ends after its first phase.
    let opt = SimOptions {
        solver: SolverSettings {
            h_max_s: 1e-5,
            h_min_s: 5e-6,
            budget: Budget {
                grace_steps: 1_000,
                steps_per_s: 10_000.0,
                ..Budget::default()
            },
            ..SolverSettings::default()
        },
        ..SimOptions::default()
    };
    let r = simulate_with(&Transmission::reference(), &f2n_f3p(), &opt);
    match r {
        Err(SimError::Budget { what, .. }) => assert!(what.contains("too stiff"), "{what}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_event_and_total_budgets_end_a_run() {
    let tight = |budget: Budget| SimOptions {
        solver: SolverSettings {
            budget,
            ..SolverSettings::default()
        },
        ..SimOptions::default()
    };
    let d = Budget::default();
    let events = simulate_with(
        &Transmission::reference(),
        &f2n_f3p(),
        &tight(Budget { max_events: 2, ..d }),
    );
    assert!(
        matches!(&events, Err(SimError::Budget { what, .. }) if what.contains("events")),
        "{events:?}"
    );
    let steps = simulate_with(
        &Transmission::reference(),
        &f2n_f3p(),
        &tight(Budget { max_steps: 50, ..d }),
    );
    assert!(
        matches!(&steps, Err(SimError::Budget { what, .. }) if what.contains("the most of a run")),
        "{steps:?}"
    );
    // The default budget leaves the reference shift alone.
    let ok = simulate(&Transmission::reference(), &f2n_f3p()).unwrap();
    let b = Budget::default();
    assert!(
        b.exceeded(
            ok.stats.steps + ok.stats.rejected,
            ok.stats.events,
            ok.end_s - ok.start_s
        )
        .is_none()
    );
}
