//! A simulated trace as CSV (the columns `hmcvt indices` reads), with the
//! CRLF line ends of RFC 4180 like every CSV the tool writes.

use hmcvt_sim::Trace;

/// A trace as CSV: time, the three measured shaft speeds, output torque,
/// e, Δp, then pressure, slip and torque of every clutch, then (only when
/// the transmission has compliances) twist and torque of every compliance.
pub fn trace_csv(trace: &Trace) -> String {
    let mut s = String::from(
        "t_s,input_rpm,hm_output_rpm,output_rpm,output_torque_nm,engine_torque_nm,e,delta_p_bar",
    );
    for c in &trace.clutch_names {
        s.push_str(&format!(",{c}_pressure_bar,{c}_slip_rad_s,{c}_torque_nm"));
    }
    for c in &trace.compliance_names {
        s.push_str(&format!(",{c}_twist_rad,{c}_torque_nm"));
    }
    s.push_str("\r\n");
    for r in &trace.rows {
        s.push_str(&format!(
            "{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{:.5},{:.3}",
            r.t_s,
            r.input_rpm,
            r.hm_output_rpm,
            r.output_rpm,
            r.output_torque_nm,
            r.engine_torque_nm,
            r.e,
            r.delta_p_bar
        ));
        for k in 0..trace.clutch_names.len() {
            s.push_str(&format!(
                ",{:.3},{:.4},{:.3}",
                r.clutch_pressure_bar.get(k).copied().unwrap_or(f64::NAN),
                r.clutch_slip_rad_s.get(k).copied().unwrap_or(f64::NAN),
                r.clutch_torque_nm.get(k).copied().unwrap_or(f64::NAN)
            ));
        }
        for k in 0..trace.compliance_names.len() {
            s.push_str(&format!(
                ",{:.6},{:.3}",
                r.compliance_twist_rad.get(k).copied().unwrap_or(f64::NAN),
                r.compliance_torque_nm.get(k).copied().unwrap_or(f64::NAN)
            ));
        }
        s.push_str("\r\n");
    }
    s
}
