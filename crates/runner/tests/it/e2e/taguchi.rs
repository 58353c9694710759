//! Taguchi practice end to end: column assignment and interactions, the
//! triangular table, replicates, the confirmation verdict. The walk-through
//! of docs/taguchi.md is run by `console.rs` with every other doc.

use crate::e2e::{input_error, ok, root};
use serde_json::Value;

#[test]
fn array_interactions_prints_the_triangular_table() {
    let out = ok(&["array", "interactions", "L8"]);
    assert!(
        out.starts_with("L8(2^7): the interaction of columns (i) and j"),
        "{out}"
    );
    // Row (1): 1×2 → 3, 1×3 → 2, …; row (4): 4×5 → 1.
    assert!(out.contains("│ (1)    ┆ 3 ┆ 2 ┆ 5 ┆ 4 ┆ 7 ┆ 6 │"), "{out}");
    assert!(out.contains("│ (4)    ┆   ┆   ┆   ┆ 1 ┆ 2 ┆ 3 │"), "{out}");
    let json: Value =
        serde_json::from_str(&ok(&["array", "interactions", "L27", "--format", "json"])).unwrap();
    let pair = |a: u64, b: u64| {
        json["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["a"] == a && p["b"] == b)
            .map(|p| p["columns"].clone())
            .unwrap()
    };
    assert_eq!(pair(1, 2), serde_json::json!([3, 4]));
    assert_eq!(pair(1, 5), serde_json::json!([6, 7]));
    assert_eq!(pair(2, 5), serde_json::json!([8, 11]));
    input_error(
        &["array", "interactions", "L18"],
        "no column carries the interaction of columns 1 and 2",
    );
}

#[test]
fn array_choose_prints_an_assignment_the_design_accepts() {
    let out = ok(&["array", "choose", "--levels", "3,3,3,3,3"]);
    assert!(
        out.starts_with(
            "L18(2^1 3^7) (18 runs): factors in columns 2, 3, 4, 5, 6; free columns 1, 7, 8\n"
        ),
        "{out}"
    );
    assert!(out.contains("{\"label\": \"A\", \"column\": 2}"), "{out}");
    let out = ok(&[
        "array",
        "choose",
        "--levels",
        "3,3,3,3",
        "--interactions",
        "A×B,AxC",
        "--blank",
        "1",
    ]);
    assert!(
        out.starts_with(
            "L27(3^13) (27 runs): factors in columns 1, 2, 5, 8; A×B in 3, 4; A×C in 6, 7;"
        ),
        "{out}"
    );
    assert!(
        out.contains("\"interactions\": [\"A×B\", \"A×C\"]"),
        "{out}"
    );
    input_error(
        &[
            "array",
            "choose",
            "--levels",
            "3,3",
            "--interactions",
            "A+B",
        ],
        "--interactions: interaction \"A+B\"",
    );
}

/// The walk-through's design with `edit` applied, in a file of its own.
fn edited_design(name: &str, edit: impl FnOnce(&mut Value)) -> std::path::PathBuf {
    let text =
        std::fs::read_to_string(root().join("designs/taguchi/f2n-f3p-planetary-l27.json")).unwrap();
    let mut d: Value = serde_json::from_str(&text).unwrap();
    edit(&mut d);
    let dir = std::env::temp_dir().join(format!("hmcvt-e2e-taguchi-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("design.json");
    std::fs::write(&p, serde_json::to_string_pretty(&d).unwrap()).unwrap();
    p
}

#[test]
fn designs_name_columns_and_interactions_and_refuse_confounding() {
    // C on column 3 would sit on A×B.
    let p = edited_design("confounded", |d| d["factors"][2]["column"] = 3.into());
    let p = p.display().to_string();
    input_error(
        &["check", &p],
        "interactions: factor C is confounded with A×B: column 3 of L27(3^13) carries that interaction",
    );
    let p = edited_design("column", |d| d["factors"][0]["column"] = 14.into());
    let p = p.display().to_string();
    input_error(
        &["check", &p],
        "factors[0].column: column 14, but L27(3^13) has columns 1 to 13",
    );
    let p = edited_design("unknown", |d| {
        d["interactions"] = serde_json::json!(["A×Q"])
    });
    let p = p.display().to_string();
    input_error(&["check", &p], "interactions[0]: interaction \"A×Q\"");
    // Without explicit columns the search steps around A×B and A×C.
    let p = edited_design("search", |d| {
        for f in d["factors"].as_array_mut().unwrap() {
            f.as_object_mut().unwrap().remove("column");
        }
    });
    let p = p.display().to_string();
    let r: Value = serde_json::from_str(&ok(&["run", &p, "--format", "json"])).unwrap();
    let cols: Vec<(String, u64)> = r["analysis"]["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["label"].as_str().unwrap().to_string(),
                c["column"].as_u64().unwrap(),
            )
        })
        .collect();
    let want = [
        ("A", 1),
        ("B", 2),
        ("C", 5),
        ("D", 8),
        ("(A×B)1", 3),
        ("(A×B)2", 4),
        ("(A×C)1", 6),
        ("(A×C)2", 7),
    ];
    assert_eq!(cols, want.map(|(l, c)| (l.to_string(), c)));
}

/// Validates `report` against the committed schema `file`.
fn validate(file: &str, report: &Value) {
    let text = std::fs::read_to_string(root().join("docs/schema").join(file)).unwrap();
    let schema: Value = serde_json::from_str(&text).unwrap();
    let v = jsonschema::validator_for(&schema).unwrap();
    let errors: Vec<String> = v
        .iter_errors(report)
        .map(|e| format!("{}: {e}", e.instance_path))
        .collect();
    assert!(errors.is_empty(), "{file}: {errors:#?}");
}

#[test]
fn run_judges_the_confirmation_run_and_reports_interactions() {
    let r: Value = serde_json::from_str(&ok(&[
        "run",
        "designs/taguchi/f2n-f3p-planetary-l27.json",
        "--format",
        "json",
    ]))
    .unwrap();
    validate("run-report.json", &r);
    let a = &r["analysis"];
    assert_eq!(a["interactions"][0]["columns"], serde_json::json!([3, 4]));
    // The report's design says the same, in the same type.
    assert_eq!(r["design"]["interactions"], a["interactions"]);
    let rows = a["indices"][0]["anova"]["rows"].as_array().unwrap();
    let ab = rows.iter().find(|x| x["label"] == "A×B").unwrap();
    assert_eq!(
        (ab["role"].as_str(), ab["df"].as_u64()),
        (Some("interaction"), Some(4))
    );
    let two_way = &a["indices"][0]["two_way"][0];
    assert_eq!(two_way["interaction"], "A×B");
    assert_eq!(two_way["means"].as_array().unwrap().len(), 3);
    for ix in r["confirmation"]["indices"].as_array().unwrap() {
        let v = &ix["verdict"];
        let (lo, hi) = (
            v["interval"][0].as_f64().unwrap(),
            v["interval"][1].as_f64().unwrap(),
        );
        let observed = v["observed"].as_f64().unwrap();
        let inside = lo <= observed && observed <= hi;
        assert_eq!(
            v["verdict"],
            if inside { "confirmed" } else { "not_confirmed" },
            "{ix}"
        );
        assert_eq!(v["replicates"], 1);
    }
    // The terminal shows the verdict beside the prediction.
    let out = ok(&["run", "designs/taguchi/f2n-f3p-planetary-l27.json"]);
    assert!(out.contains("Taguchi prediction [95 % interval]"), "{out}");
    assert!(
        out.contains("A×B: mean I at each level of A and B (columns 3, 4)"),
        "{out}"
    );
}

#[test]
fn analyze_takes_columns_interactions_replicates_and_a_confirmation() {
    let args = [
        "analyze",
        "--array",
        "L8",
        "--factors",
        "A=C1,B=C2,C=C3",
        "--interactions",
        "AxB",
        "--blank",
        "e",
        "--responses",
        "designs/taguchi/l8-bench-replicates.csv",
        "--pooling",
        "below-error-ms",
        "--confirm",
        "I=8.1,7.9",
        "--format",
        "json",
    ];
    let r: Value = serde_json::from_str(&ok(&args)).unwrap();
    validate("analyze-report.json", &r);
    let ix = &r["indices"][0];
    assert_eq!(r["interactions"][0]["columns"], serde_json::json!([3]));
    assert_eq!(
        ix["replicated"]["replicates"][0],
        serde_json::json!([9.92, 10.15, 9.93])
    );
    assert_eq!(ix["replicated"]["sn"], "smaller_is_better");
    let ranks: Vec<u64> = ix["replicated"]["sn_table"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["rank"].as_u64().unwrap())
        .collect();
    assert_eq!(ranks, [2, 1, 3]);
    // Per-run means are the index's responses.
    assert!((ix["responses"][0].as_f64().unwrap() - 10.0).abs() < 1e-12);
    assert_eq!(ix["confirmation"]["verdict"], "confirmed");
    assert_eq!(ix["prediction"]["n_eff"], 1.6);
    // The balanced levels A1B1C2 are run 2, the best run: the confirmation
    // repeats it, so nothing says they do worse than it.
    assert_eq!(
        ix["confirmation"]["warnings"],
        serde_json::json!([
            "the recommended levels are run 2 of the array, its best run (7.85667): the confirmation repeats it"
        ])
    );
    // Far from the prediction: not confirmed.
    let mut far = args;
    far[14] = "I=10.3,10.1";
    let r: Value = serde_json::from_str(&ok(&far)).unwrap();
    assert_eq!(r["indices"][0]["confirmation"]["verdict"], "not_confirmed");
    // Explicit columns: C on 3 would be A×B.s.
    let mut bad: Vec<&str> = args[..13].to_vec();
    bad.extend(["--columns", "A=1,B=2,C=3"]);
    input_error(
        &bad,
        "--columns/--interactions: factor C is confounded with A×B",
    );
    // Plots of the interactions and the S/N main effects.
    let dir = std::env::temp_dir().join(format!("hmcvt-e2e-taguchi-{}-plots", std::process::id()));
    let d = dir.display().to_string();
    let mut with_plots: Vec<&str> = args[..13].to_vec();
    with_plots.extend(["--plots", &d]);
    ok(&with_plots);
    for (f, expect) in [
        ("interactions.svg", "A×B"),
        ("sn-effects.svg", "S/N ratio of I (dB)"),
    ] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains(expect), "{f}");
    }
}

/// The text elements of an SVG, trimmed, with their font size.
fn svg_texts(svg: &str) -> Vec<(f64, String)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (attrs, rest) = t.split_once('>')?;
            let body = rest.split("</text>").next()?.trim().to_string();
            let size = attrs
                .split("font-size=\"")
                .nth(1)?
                .split('"')
                .next()?
                .parse()
                .ok()?;
            Some((size, body))
        })
        .collect()
}

#[test]
fn the_interaction_plot_reads_levels_and_keeps_a_long_title_on_the_canvas() {
    let dir = std::env::temp_dir().join(format!("hmcvt-e2e-taguchi-{}-levels", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.display().to_string();
    ok(&[
        "run",
        "designs/taguchi/f2n-f3p-planetary-l27.json",
        "--trace",
        &d,
    ]);
    let svg = std::fs::read_to_string(dir.join("interactions.svg")).unwrap();
    let texts = svg_texts(&svg);
    // The x axis: the levels 1, 2, 3, nothing between them.
    let ticks: Vec<&str> = texts
        .iter()
        .filter(|(px, _)| *px == 11.0)
        .map(|(_, t)| t.as_str())
        .filter(|t| t.chars().all(|c| c.is_ascii_digit() || c == '.'))
        .collect();
    // (the x axis is drawn last, under the last panel; the y ticks before)
    assert_eq!(ticks[ticks.len() - 3..], ["1", "2", "3"], "ticks {ticks:?}");
    for fractional in ["1.25", "1.50", "1.75", "2.25", "2.50", "2.75"] {
        assert!(!ticks.contains(&fractional), "ticks {ticks:?}");
    }
    // The title (16 px, bold) wraps: every line fits the 900 px canvas at the
    // layout's 0.6 em per character, and together they are the whole title.
    let title: Vec<&str> = texts
        .iter()
        .filter(|(px, _)| *px == 16.0)
        .map(|(_, t)| t.as_str())
        .collect();
    assert!(title.len() >= 2, "{title:?}");
    for line in &title {
        assert!(
            line.chars().count() as f64 * 0.6 * 16.0 <= 900.0 - 2.0 * 12.0,
            "{line}"
        );
    }
    assert_eq!(
        title.join(" "),
        "F2(N) → F3(P): planetary clutches C1–C4 in an L27 with the interactions C1×C2 and C1×C3: interactions"
    );
}
