//! Designs with noise (docs/taguchi.md, "Noise in a design"): one
//! `hmcvt run` simulates every inner run under each drawn noise condition
//! and goes on to the S/N ratios, the response tables and a confirmed
//! optimum; plain replicates are refused (the model is deterministic);
//! failed runs under noise are reported.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::e2e::{hmcvt, input_error, ok, root};

const L27_NOISE: &str = "designs/taguchi/f2n-f3p-planetary-l27-noise.json";

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hmcvt-e2e-noise-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The shipped Tables 3–6 design with three noise conditions and `edit`
/// applied, written to `dir/name`.
fn noisy(dir: &Path, name: &str, edit: impl FnOnce(&mut Value)) -> String {
    let text = std::fs::read_to_string(root().join("designs/f2n-f3p-groups-l9.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("published");
    v["indices"][0]["sn"] = json!("nominal_is_best_variance");
    v["noise"] = json!({
        "seed": 7,
        "replicates": 3,
        "factors": [
            { "parameter": "load_torque_nm", "distribution": { "uniform": { "low": -20.0, "high": 20.0 } } },
            { "parameter": "mu_scale", "distribution": { "normal": { "mean": 1.0, "sd": 0.05 } } }
        ]
    });
    edit(&mut v);
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p.display().to_string()
}

/// The lines of `text` from the one starting with `from` up to (without)
/// the first empty line after it.
fn section(text: &str, from: &str) -> String {
    let start = text
        .find(&format!("\n{from}"))
        .unwrap_or_else(|| panic!("no section {from:?} in\n{text}"));
    let rest = &text[start + 1..];
    rest[..rest.find("\n\n").unwrap_or(rest.len())].to_string()
}

#[test]
fn one_run_of_a_design_with_interactions_and_noise_reaches_a_confirmed_optimum() {
    let out = ok(&["run", L27_NOISE, "--format", "json"]);
    let r: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r["noise_conditions"].as_array().unwrap().len(), 3);
    let runs = r["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 27);
    let a = &r["analysis"];
    for (i, ix) in a["indices"].as_array().unwrap().iter().enumerate() {
        let rep = &ix["replicated"];
        assert!(rep.is_object(), "index {i} is replicated: {ix}");
        for (k, run) in runs.iter().enumerate() {
            // The run's response is the mean over its noise conditions, its
            // S/N the analysis's, and the analysis's replicates are its
            // values under each condition.
            let values: Vec<f64> = run["noise"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n["responses"][i].as_f64().unwrap())
                .collect();
            assert_eq!(values.len(), 3);
            let mean = values.iter().sum::<f64>() / 3.0;
            let got = run["responses"][i].as_f64().unwrap();
            assert!((got - mean).abs() <= 1e-12 * mean.abs().max(1.0), "run {k}");
            assert_eq!(rep["replicates"][k], json!(values), "run {k}");
            assert_eq!(run["sn"][i], rep["sn_ratios"][k], "run {k}");
        }
        assert_eq!(rep["sn_table"]["rows"].as_array().unwrap().len(), 4);
    }
    assert_eq!(
        a["indices"][0]["replicated"]["sn"],
        "nominal_is_best_variance"
    );
    // The noise really varies the responses (the outer array is not three
    // copies of one simulation).
    let first = &runs[0]["noise"];
    assert_ne!(first[0]["responses"], first[1]["responses"]);
    let c = &r["confirmation"];
    for ix in c["indices"].as_array().unwrap() {
        assert_eq!(ix["replicates"].as_array().unwrap().len(), 3, "{ix}");
        assert_eq!(ix["verdict"]["replicates"], 3, "{ix}");
        assert_eq!(ix["verdict"]["verdict"], "confirmed", "{ix}");
    }

    let table = ok(&["run", L27_NOISE]);
    insta::assert_snapshot!(
        "noise_l27_sections",
        [
            section(&table, "Noise conditions"),
            section(&table, "Per-run means and S/N ratios"),
            section(&table, "Response table for S/N ratios of IV"),
            section(&table, "Confirmation run"),
        ]
        .join("\n\n")
    );
}

#[test]
fn trace_and_html_show_the_noise_and_the_sn_ratios() {
    let dir = temp_dir("trace");
    let p = noisy(&dir, "noisy.json", |_| {});
    let traces = dir.join("traces");
    ok(&["run", &p, "--trace", traces.to_str().unwrap()]);
    let svg = std::fs::read_to_string(traces.join("sn-effects.svg")).unwrap();
    assert!(svg.contains("main effects of the S/N ratios"), "{svg}");
    assert!(traces.join("effects.svg").exists());
    // The page has the noise conditions, the per-run S/N ratios, the
    // response tables and the S/N main effects.
    let page = dir.join("noisy.html");
    ok(&["run", &p, "--html", page.to_str().unwrap()]);
    let html = std::fs::read_to_string(&page).unwrap();
    for expect in [
        "Noise conditions: 3 conditions drawn with seed 7",
        "Per-run means and S/N ratios",
        "Response table for S/N ratios (dB) of IV",
        "Main effects of the S/N ratios",
    ] {
        assert!(html.contains(expect), "{expect}");
    }
}

#[test]
fn plain_replicates_are_refused_because_the_model_is_deterministic() {
    let dir = temp_dir("plain");
    let p = noisy(&dir, "plain.json", |v| {
        v.as_object_mut().unwrap().remove("noise");
        v["indices"][0].as_object_mut().unwrap().remove("sn");
        v["replicates"] = json!(3);
    });
    input_error(
        &["run", &p],
        "plain.json: replicates: the model is deterministic, so 3 replicates of a run without noise are the same simulation",
    );
    let p = noisy(&dir, "sn.json", |v| {
        v.as_object_mut().unwrap().remove("noise");
    });
    input_error(
        &["run", &p],
        "sn.json: indices[0].sn: an S/N ratio needs replicates: declare \"noise\"",
    );
}

/// A noise error case: file name, the edit, the expected message.
type Case = (&'static str, fn(&mut Value), &'static str);

#[test]
fn noise_errors_name_the_file_and_the_place() {
    let dir = temp_dir("errors");
    let cases: [Case; 4] = [
        (
            "one.json",
            |v| v["noise"]["replicates"] = json!(1),
            "one.json: noise.replicates: 1 replicates, at least 2 (S/N ratios need a spread)",
        ),
        (
            "clutch.json",
            |v| v["noise"]["factors"][1]["clutches"] = json!(["C9"]),
            "clutch.json: noise.factors[1].clutches[0]: unknown clutch \"C9\"",
        ),
        (
            "sd.json",
            |v| v["noise"]["factors"][1]["distribution"]["normal"]["sd"] = json!(-1.0),
            "sd.json: noise.factors[1].distribution.normal.sd: -1 is not a finite number ≥ 0",
        ),
        (
            "many.json",
            |v| v["noise"]["replicates"] = json!(20000),
            "many.json: noise.replicates: 180000 simulations (noise conditions × runs), at most 100000",
        ),
    ];
    for (name, edit, expect) in cases {
        let p = noisy(&dir, name, edit);
        input_error(&["run", &p], expect);
        input_error(&["check", &p], expect);
    }
}

#[test]
fn a_run_that_fails_under_a_noise_condition_is_reported_not_dropped() {
    let dir = temp_dir("fail");
    let p = noisy(&dir, "fail.json", |v| {
        v["solver"] = json!({ "max_steps_per_phase": 150 })
    });
    let out = hmcvt(&["run", &p, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("1 of 9 runs failed (run 3): the array is unbalanced and not analysed"),
        "{stderr}"
    );
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    let run3 = &r["runs"][2];
    assert_eq!(run3["status"], "failed");
    assert!(
        run3["error"]
            .as_str()
            .unwrap()
            .starts_with("under noise condition 1: solver failed: more than 150 steps"),
        "{run3}"
    );
    assert_eq!(run3["noise"].as_array().unwrap().len(), 3);
    assert!(run3["noise"][0]["error"].is_string());
    assert_eq!(run3["responses"][0], Value::Null);
    assert!(r["analysis"].is_null());
    // --missing mean puts, under each condition, the other runs' mean in
    // its place, and the analysis goes on with replicates.
    let out = hmcvt(&["run", &p, "--format", "json", "--missing", "mean"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("index II: 1 missing run values replaced, under each noise condition, by the mean of the other runs under it"),
        "{stderr}"
    );
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rep = &r["analysis"]["indices"][1]["replicated"];
    // Run 3's value under condition c is the mean of the other runs' under c.
    for c in 0..3 {
        let others: Vec<f64> = r["runs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|x| x["run"] != 3)
            .map(|x| x["noise"][c]["responses"][1].as_f64().unwrap())
            .collect();
        let mean = others.iter().sum::<f64>() / others.len() as f64;
        let got = rep["replicates"][2][c].as_f64().unwrap();
        assert!((got - mean).abs() <= 1e-12 * mean.abs(), "condition {c}");
    }
}

#[test]
fn a_sweep_refuses_a_base_design_with_noise() {
    let dir = temp_dir("sweep");
    noisy(&dir, "base.json", |_| {});
    std::fs::write(
        dir.join("sweep.json"),
        r#"{"name": "s", "design": "base.json", "grid": []}"#,
    )
    .unwrap();
    let sweep = dir.join("sweep.json");
    input_error(
        &["plan", sweep.to_str().unwrap()],
        "design: base.json declares noise; a sweep's noise replicates go in the sweep file's \"noise\"",
    );
}

/// The noise of `noisy` as Taguchi's outer array: L4, three two-level noise
/// factors on its columns.
fn outer(v: &mut Value) {
    v["noise"] = json!({
        "array": "L4",
        "factors": [
            { "parameter": "load_torque_nm", "levels": [-20.0, 20.0] },
            { "parameter": "mu_scale", "levels": [0.95, 1.05] },
            { "parameter": "main_pressure_bar", "levels": [-1.0, 1.0] }
        ]
    });
}

#[test]
fn an_outer_array_of_noise_levels_gives_one_condition_per_row() {
    let dir = temp_dir("outer");
    let p = noisy(&dir, "outer.json", outer);
    let r: Value = serde_json::from_str(&ok(&["run", &p, "--format", "json"])).unwrap();
    let conditions = r["noise_conditions"].as_array().unwrap();
    // L4's rows 111, 122, 212, 221 at the factors' levels.
    let draws: Vec<Value> = conditions.iter().map(|c| c["draws"].clone()).collect();
    assert_eq!(
        draws,
        [
            json!([-20.0, 0.95, -1.0]),
            json!([-20.0, 1.05, 1.0]),
            json!([20.0, 0.95, 1.0]),
            json!([20.0, 1.05, -1.0])
        ]
    );
    assert_eq!(conditions[2]["operating"]["load_torque_nm"], 120.0);
    assert_eq!(conditions[0]["operating"]["main_pressure_bar"], 39.0);
    let rep = &r["analysis"]["indices"][3]["replicated"];
    assert_eq!(rep["replicates"][0].as_array().unwrap().len(), 4);
    assert_eq!(r["confirmation"]["indices"][3]["verdict"]["replicates"], 4);
    let table = ok(&["run", &p]);
    assert!(
        table.contains("the 4 rows of the outer array L4: load_torque_nm on column 1 at -20, 20; mu_scale on column 2 at 0.95, 1.05; main_pressure_bar on column 3 at -1, 1"),
        "{table}"
    );

    let cases: [Case; 4] = [
        (
            "levels.json",
            |v| v["noise"]["factors"][0]["levels"] = json!([1, 2, 3]),
            "levels.json: noise.factors[0].levels: 3 levels, but column 1 of L4(2^3) has 2",
        ),
        (
            "array.json",
            |v| v["noise"]["array"] = json!("L5"),
            "array.json: noise.array: unknown orthogonal array \"L5\"",
        ),
        (
            "scale.json",
            |v| v["noise"]["factors"][1]["levels"] = json!([0, 1]),
            "scale.json: noise.factors[1].levels[0]: 0 is not a finite number > 0 (a factor)",
        ),
        (
            "field.json",
            |v| v["noise"]["factors"][0]["distribution"] = json!({"normal": {"mean": 0, "sd": 1}}),
            "field.json: noise: factors[0].distribution: unknown field `distribution`",
        ),
    ];
    for (name, edit, expect) in cases {
        let p = noisy(&dir, name, |v| {
            outer(v);
            edit(v);
        });
        input_error(&["check", &p], expect);
    }
}
