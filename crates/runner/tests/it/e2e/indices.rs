//! `hmcvt indices`: the simulator's index definitions applied to a trace —
//! an analytic one whose indices are known in closed form, and one written
//! by `hmcvt simulate --trace`, which must give the simulated indices back.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::e2e::ok;
use crate::e2e::simulate::{self, temp_dir};

/// r/min per rad/s.
const RPM: f64 = 30.0 / std::f64::consts::PI;

/// An analytic shift, 0–2 s: the output speed dips by a raised cosine,
/// `n = 1000 − 50·(1 − cos 4π(t − 0.5))` r/min for 0.5 ≤ t ≤ 1 s, the
/// torque rises to 150 N·m the same way, the HM shaft turns at 1.5·n.
/// `keep(k)` selects the rows (k counts milliseconds).
fn analytic_csv(keep: impl Fn(usize) -> bool) -> String {
    let mut s = String::from("t,n_out,T_out,n_hm\n");
    for k in (0..=2000).filter(|&k| keep(k)) {
        let t = k as f64 * 1e-3;
        let bump = if (0.5..=1.0).contains(&t) {
            1.0 - (4.0 * std::f64::consts::PI * (t - 0.5)).cos()
        } else {
            0.0
        };
        let n = 1000.0 - 50.0 * bump;
        s.push_str(&format!(
            "{t:.3},{n:.6},{:.6},{:.6}\n",
            100.0 + 25.0 * bump,
            1.5 * n
        ));
    }
    s
}

const ANALYTIC_COLUMNS: &str = "time=t,output_speed=n_out,output_torque=T_out,hm_speed=n_hm";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn indices_json(args: &[&str]) -> Value {
    let mut v = vec!["indices"];
    v.extend_from_slice(args);
    v.extend(["--format", "json"]);
    serde_json::from_str(&ok(&v)).expect("valid JSON")
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key}: {v}"))
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: {got} vs {want} (tolerance {tol})"
    );
}

/// The analytic trace's indices, from the formulas: δ = 10 %, γ = 1.5, the
/// lowest speed 900 r/min at 0.75 s, the jerk peak
/// 50·(4π)² r/min/s² there (times the central difference's factor
/// (2 − 2cos 4πh)/(4πh)² for the span h the report states), the speed back
/// within 1 % of 1000 r/min at t = 0.5 + (2π − acos 0.8)/4π.
fn check_analytic(r: &Value, jerk_tol: f64, speed_tol: f64) {
    let i = &r["indices"];
    let w = 4.0 * std::f64::consts::PI;
    let h = f(r, "impact_span_s");
    let kernel = (2.0 - 2.0 * (w * h).cos()) / (w * h).powi(2);
    let jerk = 50.0 * w * w / RPM * kernel;
    close("n̄", f(i, "stable_output_speed_rpm"), 1000.0, 1e-6);
    close("T̄", f(i, "stable_output_torque_nm"), 100.0, 1e-6);
    close("δ", f(i, "speed_drop_percent"), 10.0, speed_tol / 10.0);
    close("γ", f(i, "load_coefficient"), 1.5, speed_tol / 100.0);
    close("min speed", f(i, "min_output_speed_rpm"), 900.0, speed_tol);
    close(
        "min speed at",
        f(i, "min_output_speed_at_s"),
        0.75,
        1e-3 + 1e-9,
    );
    close(
        "max torque at",
        f(i, "max_output_torque_at_s"),
        0.75,
        1e-3 + 1e-9,
    );
    close(
        "output jerk",
        f(i, "output_impact_rad_s3"),
        jerk,
        jerk_tol * jerk,
    );
    close(
        "HM jerk",
        f(i, "hm_shaft_impact_rad_s3"),
        1.5 * jerk,
        jerk_tol * 1.5 * jerk,
    );
    // Index III through the output/HM ratio 1/1.5 is Index IV again, and
    // both are the shaft jerk times the final drive's metres per radian.
    close("HM ratio", f(r, "hm_ratio"), 1.0 / 1.5, 1e-9);
    let ground = f(r, "ground_m_per_rad");
    close(
        "IV m/s³",
        f(i, "output_impact_m_s3"),
        f(i, "output_impact_rad_s3") * ground,
        1e-9,
    );
    close(
        "III m/s³",
        f(i, "hm_shaft_impact_m_s3"),
        f(i, "output_impact_m_s3"),
        jerk_tol * f(i, "output_impact_m_s3"),
    );
    let back = 0.5 + (2.0 * std::f64::consts::PI - 0.8f64.acos()) / w;
    close("shift time", f(i, "shift_time_s"), back - 0.5, 1e-3 + 1e-9);
    assert_eq!(i["clutches"], Value::Array(vec![]), "no clutch columns");
}

#[test]
fn analytic_trace() {
    let dir = temp_dir("analytic");
    let p = write(&dir, "shift.csv", &analytic_csv(|_| true));
    let path = p.to_str().unwrap();
    let args = ["--columns", ANALYTIC_COLUMNS, "--from-s", "0.5"];
    let r = indices_json(&[&[path][..], &args[..]].concat());
    assert_eq!(r["schema_version"], super::SCHEMA_VERSION);
    assert_eq!(r["kind"], "indices");
    assert_eq!(r["resampled"], false);
    assert_eq!(r["rows"], 2001);
    assert_eq!(r["stable_speed_source"], "mean of the last 100 samples");
    check_analytic(&r, 1e-4, 1e-4);
    let table = ok(&[&["indices", path][..], &args[..]].concat());
    insta::assert_snapshot!(table.replace(path, "shift.csv"));
}

/// Dropping every third row makes the steps uneven: the trace is
/// interpolated onto the simulator's 1 ms grid, and the indices stay within
/// what linear interpolation of 2 ms gaps costs.
#[test]
fn uneven_trace_is_resampled() {
    let dir = temp_dir("uneven");
    let p = write(&dir, "uneven.csv", &analytic_csv(|k| k % 3 != 1));
    let r = indices_json(&[
        p.to_str().unwrap(),
        "--columns",
        ANALYTIC_COLUMNS,
        "--from-s",
        "0.5",
    ]);
    assert_eq!(r["resampled"], true);
    assert_eq!(r["dt_s"], 0.001);
    assert_eq!(r["samples"], 2001);
    check_analytic(&r, 0.03, 0.01);
}

/// Given stable values override the means, and the window start moves the
/// shift time.
#[test]
fn stable_values_and_window_start() {
    let dir = temp_dir("stable");
    let p = write(&dir, "shift.csv", &analytic_csv(|_| true));
    let path = p.to_str().unwrap();
    let r = indices_json(&[
        path,
        "--columns",
        ANALYTIC_COLUMNS,
        "--stable-speed-rpm",
        "1100",
        "--stable-torque-nm",
        "120",
    ]);
    let i = &r["indices"];
    assert_eq!(r["stable_speed_source"], "given");
    close(
        "δ",
        f(i, "speed_drop_percent"),
        100.0 * 200.0 / 1100.0,
        1e-6,
    );
    close("γ", f(i, "load_coefficient"), 150.0 / 120.0, 1e-6);
    // 1000 r/min is outside 1 % of 1100 to the end: never back in the band.
    assert_eq!(i["shift_time_s"], Value::Null);
    assert_eq!(i["back_in_band"], false);
    close("window start", f(&r, "window_start_s"), 0.0, 1e-12);
}

/// The simulated shift's trace, as `hmcvt simulate --trace` writes it
/// (1 kHz, the index grid), read back with the default columns.
fn simulated() -> (Value, PathBuf) {
    let dir = temp_dir("roundtrip");
    let csv = dir.join("run.csv");
    let r = simulate::report(&["--trace", csv.to_str().unwrap()]);
    (r, csv)
}

/// Every figure of the report `r` against `want`, the simulator's indices.
///
/// The CSV rounds speeds and torques to 0.001, so a speed or torque may
/// move by 0.0005, δ by 100 · 0.0005/n̄ %, γ by 0.0005/T̄, and a central
/// difference over the span h by 4 · 0.0005 r/min / h².
fn check_same(r: &Value, want: &Value, relax_window: bool) {
    let got = &r["indices"];
    let h = f(r, "impact_span_s");
    let jerk_tol = 4.0 * 0.0005 / RPM / (h * h) + 1e-9;
    let ratio = |k: &str| f(want, k) / f(want, &k.replace("_m_s3", "_rad_s3"));
    for (k, tol) in [
        ("hm_shaft_impact_rad_s3", jerk_tol),
        ("output_impact_rad_s3", jerk_tol),
        (
            "hm_shaft_impact_m_s3",
            jerk_tol * ratio("hm_shaft_impact_m_s3"),
        ),
        ("output_impact_m_s3", jerk_tol * ratio("output_impact_m_s3")),
        // Speeds and torques are printed to 0.001.
        ("min_output_speed_rpm", 0.0005 + 1e-9),
        ("max_output_speed_rpm", 0.0005 + 1e-9),
        ("max_output_torque_nm", 0.0005 + 1e-9),
    ] {
        close(k, f(got, k), f(want, k), tol);
    }
    // The time of a peak may move to a neighbouring sample on a tie.
    for k in [
        "hm_shaft_impact_at_s",
        "output_impact_at_s",
        "min_output_speed_at_s",
        "max_output_speed_at_s",
        "max_output_torque_at_s",
    ] {
        close(k, f(got, k), f(want, k), 1e-3 + 1e-9);
    }
    if relax_window {
        return;
    }
    for (k, tol) in [
        (
            "speed_drop_percent",
            100.0 * 0.0005 / f(want, "stable_output_speed_rpm") + 1e-9,
        ),
        (
            "load_coefficient",
            0.0005 / f(want, "stable_output_torque_nm") + 1e-9,
        ),
        ("shift_time_s", 1e-3 + 1e-9),
    ] {
        close(k, f(got, k), f(want, k), tol);
    }
    // Slip power from the printed slip (0.0001 rad/s) and torque (0.001
    // N·m); friction work by the trapezoidal rule on the 1 ms grid, where
    // the simulator integrates exactly: within 0.5 % or 0.5 J.
    let (gc, wc) = (
        got["clutches"].as_array().unwrap(),
        want["clutches"].as_array().unwrap(),
    );
    assert_eq!(gc.len(), wc.len());
    for (g, w) in gc.iter().zip(wc) {
        assert_eq!(g["name"], w["name"]);
        let name = g["name"].as_str().unwrap();
        let (gw, ww) = (f(g, "friction_work_j"), f(w, "friction_work_j"));
        close(&format!("{name} work"), gw, ww, 0.5 + 5e-3 * ww.abs());
        let (gp, wp) = (f(g, "peak_slip_power_w"), f(w, "peak_slip_power_w"));
        close(&format!("{name} peak power"), gp, wp, 0.1 + 1e-4 * wp.abs());
    }
}

/// With the window starting at the first command and the simulator's
/// stable values, every index comes back within the CSV's rounding.
#[test]
fn simulated_trace_gives_the_simulated_indices() {
    let (sim, csv) = simulated();
    let want = &sim["indices"];
    let nbar = format!("{}", f(want, "stable_output_speed_rpm"));
    let tbar = format!("{}", f(want, "stable_output_torque_nm"));
    let r = indices_json(&[
        csv.to_str().unwrap(),
        "--from-s",
        "9.5",
        "--stable-speed-rpm",
        &nbar,
        "--stable-torque-nm",
        &tbar,
    ]);
    assert_eq!(r["resampled"], false);
    close("dt", f(&r, "dt_s"), 1e-3, 1e-12);
    check_same(&r, want, false);
}

/// With no options at all, the window starts at the trace's first sample
/// (the simulator's lead, before the first command) and n̄, T̄ are the mean
/// of the last 100 samples: the peaks are the same, and n̄ is within the
/// simulator's settle band (0.2 %) of its steady-state value.
#[test]
fn simulated_trace_reads_with_defaults() {
    let (sim, csv) = simulated();
    let want = &sim["indices"];
    let r = indices_json(&[csv.to_str().unwrap()]);
    close(
        "window start",
        f(&r, "window_start_s"),
        f(&sim, "start_s"),
        1e-9,
    );
    let got = &r["indices"];
    check_same(&r, want, true);
    let nbar = f(want, "stable_output_speed_rpm");
    close("n̄", f(got, "stable_output_speed_rpm"), nbar, 0.002 * nbar);
    // δ moves with n̄: δ' − δ ≈ (n*/n̄)·(n̄' − n̄)/n̄.
    let drop = f(want, "speed_drop_percent");
    close(
        "δ",
        f(got, "speed_drop_percent"),
        drop,
        0.2 * (1.0 + drop.abs() / 100.0) + 1e-6,
    );
}

fn input_error(args: &[&str], expect: &str) {
    let mut v = vec!["indices"];
    v.extend_from_slice(args);
    crate::e2e::input_error(&v, expect);
}

const HEADER: &str = "t_s,output_rpm,output_torque_nm,hm_output_rpm\n";

fn bad(name: &str, text: &str) -> String {
    let dir = temp_dir("errors");
    write(&dir, name, text).to_str().unwrap().to_string()
}

#[test]
fn bad_cell() {
    let p = bad(
        "cell.csv",
        &format!("{HEADER}0,1,2,3\n0.001,1,2x,3\n0.002,1,2,3\n"),
    );
    input_error(
        &[&p],
        &format!("{p}: row 3, column \"output_torque_nm\": \"2x\" is not a number"),
    );
    let p = bad(
        "inf.csv",
        &format!("{HEADER}0,1,2,3\n0.001,inf,2,3\n0.002,1,2,3\n"),
    );
    input_error(
        &[&p],
        &format!("{p}: row 3, column \"output_rpm\": \"inf\" is not a finite number"),
    );
    let p = bad("ragged.csv", &format!("{HEADER}0,1,2,3\n0.001,1,2\n"));
    input_error(&[&p], &format!("{p}: row 3: 3 cells, but the header has 4"));
    let p = bad(
        "time.csv",
        &format!("{HEADER}0,1,2,3\n0.002,1,2,3\n0.001,1,2,3\n"),
    );
    input_error(
        &[&p],
        &format!("{p}: row 4, column \"t_s\": time 0.001 does not increase"),
    );
}

#[test]
fn missing_column() {
    // The HM shaft column is optional, unless --columns names it.
    let p = bad("cols.csv", "t_s,output_rpm,output_torque_nm\n0,1,2\n");
    input_error(
        &[&p, "--columns", "hm_speed=hm_output_rpm"],
        &format!(
            "{p}: row 1: no column \"hm_output_rpm\" (the hm speed; name it with --columns hm_speed=COLUMN); columns: t_s, output_rpm, output_torque_nm"
        ),
    );
    let p = bad("renamed.csv", &format!("{HEADER}0,1,2,3\n"));
    input_error(
        &[&p, "--columns", "output_speed=n_out"],
        "no column \"n_out\" (the output speed",
    );
    input_error(
        &[&p, "--columns", "speed=n_out"],
        "--columns: unknown key \"speed\"; keys: time, output_speed, output_torque, hm_speed",
    );
    input_error(
        &[&p, "--columns", "time"],
        "--columns: \"time\": expected KEY=COLUMN",
    );
}

#[test]
fn too_few_rows() {
    let p = bad("two.csv", &format!("{HEADER}0,1,2,3\n0.001,1,2,3\n"));
    input_error(
        &[&p],
        &format!("{p}: 2 data row(s); the impact needs at least 3 samples"),
    );
    // At 1 kHz the ±h jerk difference needs 2·h/1 ms + 1 samples (h is
    // the simulator's span, at least a sample).
    let rows: String = (0..4).map(|k| format!("0.{k:03},1,2,3\n")).collect();
    let p = bad("four.csv", &format!("{HEADER}{rows}"));
    input_error(
        &[&p],
        &format!("{p}: 4 samples on a 1 ms grid; the impact (±"),
    );
    let p = bad("header.csv", HEADER);
    input_error(&[&p], &format!("{p}: no data rows"));
    let p = bad("empty.csv", "");
    input_error(&[&p], &format!("{p}: row 1: no header"));
}

/// A few rows far apart are not blown up into a grid that fills memory.
#[test]
fn sparse_trace_is_refused() {
    let p = bad(
        "sparse.csv",
        &format!("{HEADER}0,1,2,3\n1,1,2,3\n1e5,1,2,3\n"),
    );
    input_error(
        &[&p, "--time-unit", "s"],
        &format!("{p}: not uniformly sampled, and 0 s to 100000 s is more than"),
    );
    // Beyond any measured time: refused at its cell.
    let p = bad(
        "sparse.csv",
        &format!("{HEADER}0,1,2,3\n1,1,2,3\n1e12,1,2,3\n"),
    );
    input_error(
        &[&p],
        &format!("{p}: row 4, column \"t_s\": 1e12 is beyond ±1e6"),
    );
}

#[test]
fn bad_options() {
    let dir = temp_dir("options");
    let p = write(&dir, "shift.csv", &analytic_csv(|_| true));
    let p = p.to_str().unwrap();
    let c = ANALYTIC_COLUMNS;
    input_error(
        &[p, "--columns", c, "--from-s", "5"],
        "--from-s 5: after the trace's last sample (2 s)",
    );
    input_error(
        &[p, "--columns", c, "--stable-samples", "0"],
        "--stable-samples 0: must be at least 1",
    );
    input_error(
        &[p, "--columns", c, "--stable-speed-rpm", "NaN"],
        "--stable-speed-rpm NaN: not a finite number",
    );
    input_error(&["no/such.csv"], "no/such.csv: cannot read");
}

/// The same round trip on the other shift the study optimises, F(H) →
/// F1(P), Table 12 test 3.
#[test]
fn simulated_fh_f1p_trace_gives_the_simulated_indices() {
    let dir = temp_dir("fh");
    let csv = dir.join("fh.csv");
    let at = "C2,C8=9.5;C4=10.0;C5=10.5";
    let out = ok(&[
        "simulate",
        "--shift",
        "FH-F1P",
        "--at",
        at,
        "--trace",
        csv.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let sim: Value = serde_json::from_str(&out).unwrap();
    let want = &sim["indices"];
    let nbar = format!("{}", f(want, "stable_output_speed_rpm"));
    let tbar = format!("{}", f(want, "stable_output_torque_nm"));
    let r = indices_json(&[
        csv.to_str().unwrap(),
        "--from-s",
        "9.5",
        "--stable-speed-rpm",
        &nbar,
        "--stable-torque-nm",
        &tbar,
    ]);
    check_same(&r, want, false);
}
