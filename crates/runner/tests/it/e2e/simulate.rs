//! `hmcvt simulate`: one shift of the study's F2(N) → F3(P), its printed
//! indices, trace and plot, and every way the input can be wrong.

use std::path::PathBuf;

use serde_json::Value;

use crate::e2e::{hmcvt, input_error, ok};

/// The study's Table 11 test 3 schedule for F2(N) → F3(P).
pub const AT: &str = "C6,C7=9.5;C1,C3=10.0;C2,C4=10.5";

pub fn temp_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("hmcvt-e2e-simulate-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The JSON report of `simulate` with `extra` arguments.
pub fn report(extra: &[&str]) -> Value {
    let mut args = vec![
        "simulate", "--shift", "F2N-F3P", "--at", AT, "--format", "json",
    ];
    args.extend_from_slice(extra);
    serde_json::from_str(&ok(&args)).expect("valid JSON")
}

#[test]
fn table_of_the_study_condition() {
    insta::assert_snapshot!(ok(&["simulate", "--shift", "F2N-F3P", "--at", AT]));
}

#[test]
fn json_report() {
    insta::assert_json_snapshot!(report(&[]));
}

/// `F2N`, `f2(n)` and `F2(N)->F3(P)` name the same shift, and the flags'
/// defaults are the study's shift condition.
#[test]
fn shift_spellings_and_default_condition_agree() {
    let base = report(&[]);
    assert_eq!(base["schema_version"], super::SCHEMA_VERSION);
    assert_eq!(base["kind"], "simulate");
    assert_eq!(
        (base["from"].as_str(), base["to"].as_str()),
        (Some("F2(N)"), Some("F3(P)"))
    );
    for shift in ["F2(N)->F3(P)", "f2n-f3p", "F2(N) → F3(P)"] {
        let out = ok(&["simulate", "--shift", shift, "--at", AT, "--format", "json"]);
        let r: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(r, base, "{shift}");
    }
    let explicit = report(&[
        "--engine-rpm",
        "1200",
        "--load-nm",
        "100",
        "--main-pressure-bar",
        "40",
        "--valve-flow-lpm",
        "4",
        "--transmission",
        "designs/hmcvt-reference.json",
    ]);
    assert_eq!(explicit, base);
}

/// The operating condition reaches the simulator: a heavier load gives a
/// different shift.
#[test]
fn condition_flags_change_the_run() {
    let base = report(&[]);
    let heavy = report(&["--load-nm", "150"]);
    assert_eq!(heavy["condition"]["load_torque_nm"], 150.0);
    assert_ne!(heavy["indices"], base["indices"]);
}

#[test]
fn trace_and_plot_files() {
    let dir = temp_dir("files");
    let (csv, svg) = (dir.join("run.csv"), dir.join("run.svg"));
    let r = report(&[
        "--trace",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--trace-rate-hz",
        "200",
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t_s,input_rpm,hm_output_rpm,output_rpm,output_torque_nm"));
    let times: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    // 200 Hz from the start of the run to its end.
    assert!((times[1] - times[0] - 0.005).abs() < 1e-9);
    assert!((times[0] - r["start_s"].as_f64().unwrap()).abs() < 1e-9);
    assert!((times[times.len() - 1] - r["end_s"].as_f64().unwrap()).abs() < 0.005 + 1e-9);
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg"), "{}", &plot[..plot.len().min(80)]);
    assert!(plot.contains("F2(N) → F3(P)"));
    // The trace does not change the indices.
    assert_eq!(r["indices"], report(&[])["indices"]);
}

/// A compliant transmission's trace ends with each compliance's twist and
/// torque; the columns before them are the rigid trace's.
#[test]
fn compliant_trace_has_compliance_columns() {
    let dir = temp_dir("compliant");
    let csv = dir.join("run.csv");
    let r = report(&[
        "--transmission",
        "designs/hmcvt-compliant.json",
        "--trace",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(r["transmission"], "hmcvt-compliant");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("t_s,input_rpm,hm_output_rpm,output_rpm,output_torque_nm"));
    assert!(
        header.ends_with(
            ",C8_torque_nm,driveline_twist_rad,driveline_torque_nm,hm_shaft_twist_rad,hm_shaft_torque_nm"
        ),
        "{header}"
    );
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let n = first.len();
    // At the start the driveline carries the load torque, wound up by T/k.
    assert!((first[n - 3] - 100.0).abs() < 1e-3, "{}", first[n - 3]);
    assert!(
        (first[n - 4] - 100.0 / 3000.0).abs() < 1e-6,
        "{}",
        first[n - 4]
    );
}

fn simulate_error(shift: &str, at: &str, expect: &str) {
    input_error(&["simulate", "--shift", shift, "--at", at], expect);
}

#[test]
fn unknown_shift() {
    simulate_error(
        "F9N-F3P",
        AT,
        "--shift \"F9N-F3P\": unknown range \"F9N\"; ranges: F3(N) (F3N), F3(P) (F3P)",
    );
    simulate_error("F2N", AT, "--shift \"F2N\": expected FROM-TO");
    simulate_error("F2N-F2N", AT, "from- and to-range are both F2(N)");
    simulate_error("F2N-R1N", AT, "changes the engagement sleeve");
}

#[test]
fn unknown_clutch_in_at() {
    simulate_error(
        "F2N-F3P",
        "C6,C9=9.5;C1,C3=10.0;C2,C4=10.5",
        "--at: group 1 \"C6,C9=9.5\": unknown clutch \"C9\"; clutches: C1, C2, C3, C4, C5, C6, C7, C8",
    );
    simulate_error(
        "F2N-F3P",
        "C6,C7=9.5;C1,C3=10.0;C2,C4,C5=10.5",
        "--at: group 3 \"C2,C4,C5=10.5\": clutch C5 does not switch in F2(N) -> F3(P); switching clutches: C1, C2, C3, C4, C6, C7",
    );
    simulate_error(
        "F2N-F3P",
        "C6,C7=9.5;C1,C3=10.0;C2,C4,C1=10.5",
        "clutch C1 is given twice",
    );
}

#[test]
fn missing_switching_clutch() {
    simulate_error(
        "F2N-F3P",
        "C6,C7=9.5;C1,C3=10.0;C2=10.5",
        "--at: no time for C4 (every switching clutch of F2(N) -> F3(P) needs one: C1, C2, C3, C4, C6, C7)",
    );
    simulate_error("FH-F1P", "C2,C8=10;C4=10.5", "--at: no time for C5");
}

#[test]
fn malformed_at() {
    simulate_error(
        "F2N-F3P",
        "C6,C7:9.5",
        "--at: group 1 \"C6,C7:9.5\": expected CLUTCHES=TIME",
    );
    simulate_error(
        "F2N-F3P",
        "C6,C7=9.5;C1,C3=ten",
        "--at: group 2 \"C1,C3=ten\": time \"ten\" is not a number",
    );
    simulate_error(
        "F2N-F3P",
        "C6,C7=NaN",
        "time \"NaN\" is not a finite number",
    );
    simulate_error("F2N-F3P", "C6,,C7=9.5", "empty clutch name");
}

#[test]
fn bad_condition_and_transmission() {
    let base = ["simulate", "--shift", "F2N-F3P", "--at", AT];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut v = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    input_error(
        &with(&["--engine-rpm=-5"]),
        "--engine-rpm -5: must be a finite number > 0",
    );
    input_error(
        &with(&["--valve-flow-lpm", "0"]),
        "--valve-flow-lpm 0: must be a finite number > 0",
    );
    input_error(
        &with(&["--trace-rate-hz", "0", "--trace", "/dev/null"]),
        "--trace-rate-hz 0: must be a number between 1 and 10000",
    );
    input_error(
        &with(&["--transmission", "no/such.json"]),
        "--transmission no/such.json: cannot read",
    );
}

/// Valid input the model cannot run through is a failure (status 1) with
/// the simulator's message, not an input error.
#[test]
fn failed_simulation_is_status_1() {
    let out = hmcvt(&[
        "simulate",
        "--shift",
        "F2N-F3P",
        "--at",
        AT,
        "--load-nm",
        "5000",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(out.stdout.is_empty());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: simulation of F2(N) -> F3(P) failed: "),
        "{stderr}"
    );
}
