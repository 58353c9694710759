//! `hmcvt analyze` on the study's published responses (Tables 3–6).

use serde_json::Value;

use crate::e2e::{ok, root, study_args};

fn report(extra: &[&str]) -> Value {
    let mut args = study_args(extra);
    args.extend(["--format", "json"]);
    serde_json::from_str(&ok(&args)).expect("valid JSON")
}

fn schemes(r: &Value, key: &str) -> Vec<String> {
    r["indices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i[key].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn schemes_and_sequence_reproduce_in_both_modes() {
    for extra in [&[][..], &["--round-k", "2"][..]] {
        let r = report(extra);
        assert_eq!(
            schemes(&r, "scheme"),
            ["C1B3A3", "B3C2(C2B3)A3", "B3A3C3", "A3C2B2"]
        );
        assert_eq!(
            schemes(&r, "reduced_scheme"),
            ["C1B3", "B3C2(C2B3)", "B3A3", "A3C2"]
        );
        assert_eq!(r["balance"]["notation"], "A3B3C2");
        assert_eq!(r["sequence"]["notation"], "group 3 → group 1, group 2");
    }
}

/// The figures that differ from the study with K rounded: exactly the ones
/// paper.md §6 lists as the study's errors.
#[test]
fn rounded_mode_reproduces_every_figure_but_the_studys_errors() {
    let r = report(&["--round-k", "2"]);
    let c = &r["comparison"];
    assert_eq!(c["differs"], 0);
    assert_eq!(c["rounding"], 0);
    assert_eq!(c["checked"], 92);
    let flagged: Vec<(String, String, f64, f64)> = c["flagged"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            assert_eq!(f["status"], "known_error");
            (
                f["index"].as_str().unwrap().to_string(),
                f["figure"].as_str().unwrap().to_string(),
                f["published"].as_f64().unwrap(),
                f["computed"].as_f64().unwrap(),
            )
        })
        .collect();
    let want = [
        ("III", "interval_reduced.hi", 25.50, 28.73),
        ("IV", "mean", 13.83, 13.38),
        ("IV", "interval_all.hi", 21.02, 20.90),
        ("IV", "interval_reduced.hi", 6.25, 7.54),
    ];
    assert_eq!(flagged.len(), want.len(), "{flagged:?}");
    for ((i, f, p, v), (wi, wf, wp, wv)) in flagged.iter().zip(want) {
        assert_eq!((i.as_str(), f.as_str()), (wi, wf));
        assert!(
            (p - wp).abs() < 1e-9 && (v - wv).abs() < 1e-9,
            "{i} {f}: {p} {v}"
        );
    }
    // The study's III and IV reduced intervals are ours with every scheme
    // factor fixed.
    let iv = |i: usize| r["indices"][i]["interval_scheme"][1].as_f64().unwrap();
    assert!((iv(2) - 25.50).abs() < 1e-9 && (iv(3) - 6.25).abs() < 1e-9);
}

#[test]
fn exact_mode_explains_every_difference() {
    let r = report(&[]);
    let c = &r["comparison"];
    assert_eq!(c["differs"], 0, "{:#}", c["flagged"]);
    assert_eq!(c["known_errors"], 4);
    // Table 4's blank R (0.2067 unrounded, printed 0.20) is a rounding effect.
    let d = c["flagged"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["index"] == "II" && f["figure"] == "r.D")
        .expect("R of D in Table 4 is flagged in exact mode");
    assert_eq!(d["status"], "rounding");
    assert_eq!(d["computed"], 0.21);
    // JSON numbers are unrounded.
    let k = r["indices"][0]["columns"][1]["k"][2].as_f64().unwrap();
    assert!((k - 40.75 / 3.0).abs() < 1e-12, "{k}");
}

#[test]
fn json_validates_against_the_documented_schema() {
    let schema_text = std::fs::read_to_string(root().join("docs/schema/analyze-report.json"))
        .expect("docs/schema/analyze-report.json");
    assert_eq!(
        schema_text,
        ok(&["schema", "analyze"]),
        "docs/schema/analyze-report.json is stale: regenerate with `hmcvt schema analyze`"
    );
    let schema: Value = serde_json::from_str(&schema_text).unwrap();
    let validator = jsonschema::validator_for(&schema).expect("a valid JSON Schema");
    for extra in [&[][..], &["--round-k", "2"][..]] {
        let r = report(extra);
        let errors: Vec<String> = validator
            .iter_errors(&r)
            .map(|e| format!("{}: {e}", e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{errors:#?}");
        assert_eq!(r["schema_version"], super::SCHEMA_VERSION);
        for key in [
            "mean",
            "columns",
            "scheme",
            "reduced_scheme",
            "interval_all",
            "interval_reduced",
        ] {
            assert!(!r["indices"][0][key].is_null(), "{key}");
        }
    }
    // The schema is not vacuous: a report missing a required key fails.
    let mut broken = report(&[]);
    broken["indices"][0]
        .as_object_mut()
        .unwrap()
        .remove("scheme");
    assert!(!validator.is_valid(&broken));
}

#[test]
fn table_output_snapshot() {
    insta::assert_snapshot!(
        "analyze_tables_3_6_rounded",
        ok(&study_args(&["--round-k", "2"]))
    );
}

#[test]
fn table_9_without_blank_column_says_there_is_no_error() {
    // Four factors in an L9: no error degrees of freedom (as in Table 9).
    let out = ok(&[
        "analyze",
        "--array",
        "L9",
        "--factors",
        "A=C1,B=C2,C=C3,D=C4",
        "--responses",
        "designs/paper/tables-3-6.csv",
        "--level-times",
        "10.50,11.00,11.50",
    ]);
    assert!(out.contains("no error degrees of freedom"), "{out}");
}
