//! The output torque with the load on its own body behind the driveline
//! compliance: the transducer is the compliance, and the general form
//! (torque delivered into the load body) agrees with it.

use super::compliant;
use crate::common::f2n_f3p;
use hmcvt_sim::*;

fn traced(t: &Transmission) -> Trace {
    let opt = SimOptions {
        trace_rate_hz: Some(1000.0),
        ..SimOptions::default()
    };
    simulate_with(t, &f2n_f3p(), &opt).unwrap().trace.unwrap()
}

#[test]
fn the_transducer_is_the_driveline_compliance() {
    let tr = traced(&compliant());
    assert_eq!(tr.compliance_names, ["driveline", "hm_shaft"]);
    let mut peak: f64 = 0.0;
    for r in &tr.rows {
        // output = member A, ratio 1: the output delivers +T into it.
        assert!(
            (r.output_torque_nm - r.compliance_torque_nm[0]).abs() < 1e-9,
            "at {} s: {} vs {}",
            r.t_s,
            r.output_torque_nm,
            r.compliance_torque_nm[0]
        );
        peak = peak.max(r.output_torque_nm);
    }
    assert!(
        peak > 200.0,
        "the shift loads the driveline: peak {peak} N·m"
    );
}

#[test]
fn the_torque_into_the_load_body_is_the_same_where_no_compliance_is_the_transducer() {
    // The indices' output shaft moved to the range shaft: nothing joins it
    // to the wheels directly, so T_o is the torque delivered into the load
    // body, d·T_load + J_wheels·dω/dt — which is the driveline's torque,
    // the only element acting on the wheels.
    let mut t = compliant();
    t.shafts.output = "range_shaft".into();
    let tr = traced(&t);
    for r in tr.rows.iter().filter(|r| r.t_s > 9.4) {
        let (a, b) = (r.output_torque_nm, r.compliance_torque_nm[0]);
        assert!(
            (a - b).abs() < 1e-6 * b.abs().max(1.0),
            "at {} s: {a} vs {b}",
            r.t_s
        );
    }
}

#[test]
fn too_many_bodies_is_an_error_not_a_panic() {
    // Splitting shafts for compliances adds bodies; the model has a limit.
    let mut t = compliant();
    for k in 0..30 {
        let mut b = t.bodies[0].clone();
        b.name = format!("extra {k}");
        t.bodies.push(b);
    }
    let err = simulate(&t, &f2n_f3p()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("number of bodies = 41: at most 32"),
        "{err}"
    );
}
