//! Design files: the shipped designs load with the study's schedules, and
//! every bad file gets one line that names the file and the JSON path.
//!
//! Everything goes through `design::parse` with an in-memory `read`, so the
//! files a design names (responses, analysis, transmission) can be replaced
//! or left out per case.

use std::collections::BTreeMap;

use hmcvt_runner::error::InputError;
use hmcvt_runner::input::design::{self, Loaded};
use proptest::prelude::*;
use serde_json::{Value, json};

/// The shipped designs, by their name in the repository.
const DESIGNS: &[(&str, &str)] = &[
    (
        "designs/f2n-f3p-bench.json",
        include_str!("../../../../designs/f2n-f3p-bench.json"),
    ),
    (
        "designs/f2n-f3p-group3-schemes.json",
        include_str!("../../../../designs/f2n-f3p-group3-schemes.json"),
    ),
    (
        "designs/f2n-f3p-groups-l9.json",
        include_str!("../../../../designs/f2n-f3p-groups-l9.json"),
    ),
    (
        "designs/f2n-f3p-planetary-l9.json",
        include_str!("../../../../designs/f2n-f3p-planetary-l9.json"),
    ),
    (
        "designs/fh-f1p-bench.json",
        include_str!("../../../../designs/fh-f1p-bench.json"),
    ),
    (
        "designs/fh-f1p-l9.json",
        include_str!("../../../../designs/fh-f1p-l9.json"),
    ),
];

/// The files the designs refer to.
const DATA: &[(&str, &str)] = &[
    (
        "designs/paper/tables-3-6.csv",
        include_str!("../../../../designs/paper/tables-3-6.csv"),
    ),
    (
        "designs/paper/tables-3-6.published.json",
        include_str!("../../../../designs/paper/tables-3-6.published.json"),
    ),
    (
        "designs/paper/table-9.published.json",
        include_str!("../../../../designs/paper/table-9.published.json"),
    ),
    (
        "designs/paper/table-10.published.json",
        include_str!("../../../../designs/paper/table-10.published.json"),
    ),
    (
        "designs/hmcvt-reference.json",
        include_str!("../../../../designs/hmcvt-reference.json"),
    ),
];

const L9: &str = "designs/f2n-f3p-groups-l9.json";
const T7: &str = "designs/f2n-f3p-group3-schemes.json";
const PLANETARY: &str = "designs/f2n-f3p-planetary-l9.json";
const FH: &str = "designs/fh-f1p-l9.json";

fn shipped(origin: &str) -> &'static str {
    DESIGNS
        .iter()
        .find(|(n, _)| *n == origin)
        .unwrap_or_else(|| panic!("{origin} is not a shipped design"))
        .1
}

/// Parses `text` as `origin` (a file in `designs/`), serving the files it
/// names from [`DATA`] with `overrides` (name, text) on top; a name whose
/// text is `None` is missing. Records every `read(place, rel)` call.
fn parse_with(
    text: &str,
    origin: &str,
    overrides: &[(&str, Option<String>)],
    reads: &mut Vec<(String, String)>,
) -> anyhow::Result<Loaded> {
    let mut files: BTreeMap<String, Option<String>> = DATA
        .iter()
        .map(|(n, t)| (n.to_string(), Some(t.to_string())))
        .collect();
    for (n, t) in overrides {
        files.insert(n.to_string(), t.clone());
    }
    let calls = std::cell::RefCell::new(Vec::new());
    let result = design::parse(text, origin, |place, rel| {
        calls
            .borrow_mut()
            .push((place.to_string(), rel.to_string()));
        let name = format!("designs/{rel}");
        match files.get(&name) {
            Some(Some(t)) => Ok((name, t.clone())),
            _ => Err(hmcvt_runner::error::input(format!(
                "{origin}: {place}: cannot read {name}: not found"
            ))),
        }
    });
    reads.extend(calls.into_inner());
    result
}

fn parse(text: &str, origin: &str) -> anyhow::Result<Loaded> {
    parse_with(text, origin, &[], &mut Vec::new())
}

/// The message of an error the loader must give (a design's Debug is long).
fn error(r: anyhow::Result<Loaded>) -> String {
    match r {
        Ok(d) => panic!("{} loaded, but it should not", d.origin),
        Err(e) => {
            assert!(e.downcast_ref::<InputError>().is_some(), "input error: {e}");
            e.to_string()
        }
    }
}

fn load_shipped(origin: &str) -> Loaded {
    parse(shipped(origin), origin).unwrap_or_else(|e| panic!("{origin}: {e}"))
}

/// One run as `levels | clutch=time ...`, times as Rust prints them.
fn schedule(d: &Loaded) -> Vec<String> {
    d.runs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            assert_eq!(r.run, i + 1, "runs are numbered in order");
            let levels: String = r.levels.iter().map(|l| l.to_string()).collect();
            let cmds: Vec<String> = r.commands.iter().map(|(c, t)| format!("{c}={t}")).collect();
            format!("{levels} | {}", cmds.join(" "))
        })
        .collect()
}

/// The standard L9(3^4), 1-based, columns 1–4.
const L9_ROWS: [&str; 9] = [
    "1111", "1222", "1333", "2123", "2231", "2312", "3132", "3213", "3321",
];

#[test]
fn every_shipped_design_is_tested() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        // Transmission files (`hmcvt-*.json`) are no designs.
        .filter(|n| n.ends_with(".json") && !n.starts_with("hmcvt-"))
        .map(|n| format!("designs/{n}"))
        .collect();
    on_disk.sort();
    // `hmcvt reproduce` runs every one of them, compiled in.
    let mut embedded: Vec<String> = hmcvt_runner::input::embedded::DESIGNS
        .iter()
        .map(|n| n.to_string())
        .collect();
    embedded.sort();
    assert_eq!(
        on_disk, embedded,
        "embedded::DESIGNS lists every designs/*.json"
    );
    // The array and explicit-run designs are tested here; the continuous one
    // in `continuous.rs`.
    let arrays: Vec<String> = on_disk
        .iter()
        .filter(|n| {
            !hmcvt_runner::input::design::continuous::is_continuous(
                hmcvt_runner::input::embedded::text(n).unwrap(),
            )
        })
        .cloned()
        .collect();
    let listed: Vec<String> = DESIGNS.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(arrays, listed, "DESIGNS lists every array design");
    for (name, text) in DESIGNS {
        assert_eq!(
            std::fs::read_to_string(dir.join(name.trim_start_matches("designs/"))).unwrap(),
            *text
        );
        let e = hmcvt_runner::input::embedded::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(e.runs, load_shipped(name).runs, "{name} embedded");
    }
}

#[test]
fn the_reference_transmission_is_not_a_design() {
    let text = DATA
        .iter()
        .find(|(n, _)| *n == "designs/hmcvt-reference.json")
        .unwrap()
        .1;
    let e = error(parse(text, "designs/hmcvt-reference.json"));
    assert!(
        e.starts_with(
            "designs/hmcvt-reference.json: gear_ratios: unknown field `gear_ratios`, expected one of `name`, "
        ),
        "{e}"
    );
}

#[test]
fn groups_l9_tables_3_to_6() {
    let d = load_shipped(L9);
    assert_eq!(d.origin, L9);
    assert_eq!(d.design.name, "f2n-f3p-groups-l9");
    assert_eq!(
        (d.design.shift.from.as_str(), d.design.shift.to.as_str()),
        ("F2(N)", "F3(P)")
    );
    assert_eq!(d.array.runs(), 9);
    assert_eq!(d.array.columns(), 4);
    assert!(d.orthogonal);
    let cols: Vec<(String, String, usize)> = d
        .columns
        .iter()
        .map(|c| (c.label.clone(), c.name.clone(), c.index))
        .collect();
    assert_eq!(
        cols,
        [
            ("A", "group 1", 0),
            ("B", "group 2", 1),
            ("C", "group 3", 2),
            ("D", "D", 3)
        ]
        .map(|(l, n, i)| (l.to_string(), n.to_string(), i))
    );
    for (r, row) in L9_ROWS.iter().enumerate() {
        for (c, ch) in row.chars().enumerate() {
            assert_eq!(
                d.array.level(r, c).map(|l| l + 1),
                ch.to_digit(10).map(|d| d as usize)
            );
        }
    }
    assert_eq!(
        schedule(&d),
        [
            "111 | C1=9.5 C2=9.5 C3=9.5 C4=9.5 C6=9.5 C7=9.5",
            "122 | C1=9.5 C2=10 C3=9.5 C4=10 C6=10 C7=10",
            "133 | C1=9.5 C2=10.5 C3=9.5 C4=10.5 C6=10.5 C7=10.5",
            "212 | C1=10 C2=9.5 C3=10 C4=9.5 C6=10 C7=10",
            "223 | C1=10 C2=10 C3=10 C4=10 C6=10.5 C7=10.5",
            "231 | C1=10 C2=10.5 C3=10 C4=10.5 C6=9.5 C7=9.5",
            "313 | C1=10.5 C2=9.5 C3=10.5 C4=9.5 C6=10.5 C7=10.5",
            "321 | C1=10.5 C2=10 C3=10.5 C4=10 C6=9.5 C7=9.5",
            "332 | C1=10.5 C2=10.5 C3=10.5 C4=10.5 C6=10 C7=10",
        ]
    );
    let idx: Vec<(&str, f64)> = d
        .design
        .indices
        .iter()
        .map(|i| (i.name.as_str(), i.weight))
        .collect();
    assert_eq!(idx, [("I", 1.0), ("II", 2.0), ("III", 3.0), ("IV", 3.0)]);

    let r = d
        .published_responses
        .as_ref()
        .expect("Tables 3-6 responses");
    assert_eq!(r.names, ["I", "II", "III", "IV"]);
    assert_eq!(r.runs(), 9);
    assert_eq!(r.values[0][0], 18.28);
    assert_eq!(r.values[3][8], 5.85);
    let a = d.published_analysis.as_ref().expect("Tables 3-6 analysis");
    let tables: Vec<&str> = a.indices.iter().map(|i| i.table.as_str()).collect();
    assert_eq!(tables, ["Table 3", "Table 4", "Table 5", "Table 6"]);
    assert_eq!(a.indices[0].scheme.as_deref(), Some("C1B3A3"));
    assert_eq!(a.known_errors.len(), 4);
    let p = d.design.published.as_ref().unwrap();
    assert_eq!(p.sequence.as_deref(), Some("group 3 → group 1, group 2"));
    assert_eq!(p.best_run, None);
}

#[test]
fn group3_schemes_table_7() {
    let d = load_shipped(T7);
    assert_eq!(d.array.runs(), 3);
    assert!(!d.orthogonal, "three explicit runs are no orthogonal array");
    assert_eq!(
        schedule(&d),
        [
            "12 | C1=10 C2=10 C3=10 C4=10 C6=9 C7=9.5",
            "22 | C1=10 C2=10 C3=10 C4=10 C6=9.5 C7=9.5",
            "21 | C1=10 C2=10 C3=10 C4=10 C6=9.5 C7=9",
        ]
    );
    assert!(d.published_responses.is_none());
    assert!(d.published_analysis.is_none());
    let p = d.design.published.as_ref().unwrap();
    assert_eq!(p.best_run, Some(2));
    assert_eq!(p.run_figures.len(), 3);
    assert_eq!(p.run_figures[1]["min_output_speed_rpm"], 1021.8);
    assert_eq!(p.run_figures[2]["output_impact"], 13.03);
    assert_eq!(p.notes.len(), 1);
    assert_eq!(p.inconsistencies.len(), 1, "paper.md §6 on Table 7");
}

#[test]
fn planetary_l9_tables_8_and_9() {
    let d = load_shipped(PLANETARY);
    assert!(d.orthogonal);
    let labels: Vec<&str> = d.columns.iter().map(|c| c.label.as_str()).collect();
    assert_eq!(labels, ["A", "B", "C", "D"], "no blank column");
    let t = |l: char| ["10.5", "11", "11.5"][l.to_digit(10).unwrap() as usize - 1];
    let expect: Vec<String> = L9_ROWS
        .iter()
        .map(|row| {
            let l: Vec<char> = row.chars().collect();
            format!(
                "{row} | C1={} C2={} C3={} C4={} C6=10 C7=10",
                t(l[0]),
                t(l[1]),
                t(l[2]),
                t(l[3])
            )
        })
        .collect();
    assert_eq!(schedule(&d), expect);
    assert!(d.published_responses.is_none(), "Table 8 is not shipped");
    let a = d.published_analysis.as_ref().expect("Table 9");
    assert!(a.indices.iter().all(|i| i.table == "Table 9"));
    assert_eq!(
        d.design.published.as_ref().unwrap().sequence.as_deref(),
        Some("group 3 → group 1 → group 2")
    );
}

#[test]
fn fh_f1p_l9_table_10() {
    let d = load_shipped(FH);
    assert_eq!(
        (d.design.shift.from.as_str(), d.design.shift.to.as_str()),
        ("F(H)", "F1(P)")
    );
    assert!(d.orthogonal);
    let t = |c: char| ["9.5", "10", "10.5"][c.to_digit(10).unwrap() as usize - 1];
    let expect: Vec<String> = L9_ROWS
        .iter()
        .map(|row| {
            let l: Vec<char> = row.chars().collect();
            // Factors A–D are C2, C4, C5, C8; commands in clutch order.
            format!(
                "{row} | C2={} C4={} C5={} C8={}",
                t(l[0]),
                t(l[1]),
                t(l[2]),
                t(l[3])
            )
        })
        .collect();
    assert_eq!(schedule(&d), expect);
    let a = d.published_analysis.as_ref().expect("Table 10");
    assert_eq!(a.indices[0].reduced_scheme.as_deref(), Some("A1C3"));
    assert_eq!(
        d.design.published.as_ref().unwrap().sequence.as_deref(),
        Some("C2, C8 → C4 → C5")
    );
}

#[test]
fn bench_schedules_tables_11_and_12() {
    let d = load_shipped("designs/f2n-f3p-bench.json");
    assert!(!d.orthogonal);
    assert_eq!(
        schedule(&d),
        [
            "123 | C1=9.5 C2=10 C3=9.5 C4=10 C6=10.5 C7=10.5",
            "312 | C1=10.5 C2=9.5 C3=10.5 C4=9.5 C6=10 C7=10",
            "231 | C1=10 C2=10.5 C3=10 C4=10.5 C6=9.5 C7=9.5",
        ]
    );
    assert_eq!(d.design.published.as_ref().unwrap().best_run, Some(3));

    let d = load_shipped("designs/fh-f1p-bench.json");
    assert!(!d.orthogonal);
    assert_eq!(
        schedule(&d),
        [
            "231 | C2=10 C4=10.5 C5=9.5 C8=10",
            "312 | C2=10.5 C4=9.5 C5=10 C8=10.5",
            "123 | C2=9.5 C4=10 C5=10.5 C8=9.5",
        ]
    );
    assert_eq!(d.design.published.as_ref().unwrap().best_run, Some(3));
}

#[test]
fn referenced_files_are_read_relative_to_the_design_with_their_place() {
    let mut reads = Vec::new();
    parse_with(shipped(L9), L9, &[], &mut reads).unwrap();
    assert_eq!(
        reads,
        [
            ("published.responses_file", "paper/tables-3-6.csv"),
            ("published.analysis_file", "paper/tables-3-6.published.json"),
        ]
        .map(|(p, r)| (p.to_string(), r.to_string()))
    );
    // A transmission by path is read and used.
    let mut v: Value = serde_json::from_str(shipped(T7)).unwrap();
    v["transmission"] = json!({ "path": "hmcvt-reference.json" });
    let mut reads = Vec::new();
    let d = parse_with(&v.to_string(), T7, &[], &mut reads).unwrap();
    assert_eq!(
        reads[0],
        ("transmission.path".into(), "hmcvt-reference.json".into())
    );
    assert_eq!(d.transmission.clutches.len(), 8);
    v["transmission"] = json!("embedded");
    parse(&v.to_string(), T7).unwrap();
}

#[test]
fn load_reads_from_disk_and_names_missing_files() {
    let dir = std::env::temp_dir().join(format!("hmcvt-it-design-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("paper")).unwrap();
    for (name, text) in DESIGNS.iter().chain(DATA) {
        std::fs::write(dir.join(name.trim_start_matches("designs/")), text).unwrap();
    }
    let path = dir.join("f2n-f3p-groups-l9.json");
    let d = design::load(&path).unwrap();
    assert_eq!(d.origin, path.display().to_string());
    assert_eq!(d.published_responses.unwrap().runs(), 9);

    let mut v: Value = serde_json::from_str(shipped(L9)).unwrap();
    v["published"]["responses_file"] = json!("paper/nope.csv");
    let bad = dir.join("missing-responses.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    assert_eq!(
        error(design::load(&bad)),
        format!(
            "{}: published.responses_file: cannot read {}: No such file or directory (os error 2)",
            bad.display(),
            dir.join("paper/nope.csv").display()
        )
    );
    assert_eq!(
        error(design::load(&dir.join("nope.json"))),
        format!(
            "{}: cannot read: No such file or directory (os error 2)",
            dir.join("nope.json").display()
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// How a case changes a shipped design.
enum Edit {
    /// Replace the first occurrence of a text (which must occur).
    Text(&'static str, &'static str),
    /// Change the parsed JSON, then serialise it.
    Json(Box<dyn Fn(&mut Value)>),
}

fn json(f: impl Fn(&mut Value) + 'static) -> Edit {
    Edit::Json(Box::new(f))
}

/// One error case: the design, its edit, files served instead of the
/// shipped ones, and the whole expected message.
struct Case {
    origin: &'static str,
    edit: Edit,
    files: Vec<(&'static str, Option<String>)>,
    expect: String,
}

impl Case {
    /// Serves `text` as the file `name`.
    fn serving(mut self, name: &'static str, text: &str) -> Self {
        self.files.push((name, Some(text.to_string())));
        self
    }

    /// The message names another file than the design.
    fn not_prefixed(mut self) -> Self {
        self.expect = self.expect[self.origin.len() + 2..].to_string();
        self
    }
}

fn case(origin: &'static str, edit: Edit, expect: &str) -> Case {
    Case {
        origin,
        edit,
        files: Vec::new(),
        expect: if expect == "Ok" {
            expect.to_string()
        } else {
            format!("{origin}: {expect}")
        },
    }
}

/// Runs every case and reports every mismatch at once.
fn check(cases: Vec<Case>) {
    let mut failures = Vec::new();
    for (n, c) in cases.iter().enumerate() {
        let base = shipped(c.origin);
        let text = match &c.edit {
            Edit::Text(from, to) => {
                assert!(
                    base.contains(from),
                    "case {n}: {from:?} not in {}",
                    c.origin
                );
                base.replacen(from, to, 1)
            }
            Edit::Json(f) => {
                let mut v: Value = serde_json::from_str(base).unwrap();
                f(&mut v);
                serde_json::to_string_pretty(&v).unwrap()
            }
        };
        let got = match parse_with(&text, c.origin, &c.files, &mut Vec::new()) {
            Ok(_) => "Ok".to_string(),
            Err(e) => {
                if e.downcast_ref::<InputError>().is_none() {
                    failures.push(format!("case {n}: not an input error: {e}"));
                }
                e.to_string()
            }
        };
        if got != c.expect {
            failures.push(format!(
                "case {n}:\n  expected {:?}\n       got {got:?}",
                c.expect
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

const CLUTCHES: &str = "C1, C2, C3, C4, C5, C6, C7, C8";
const RANGES: &str = "F3(N), F3(P), F2(N), F2(P), F1(N), F1(P), F(H), R(H), R1(P), R1(N)";

#[test]
fn clutches_and_ranges() {
    check(vec![
        case(
            L9,
            json(|v| v["factors"][2]["clutches"][0] = json!("C9")),
            &format!("factors[2].clutches[0]: unknown clutch \"C9\" (known: {CLUTCHES})"),
        ),
        case(
            L9,
            json(|v| v["factors"][0]["clutches"][1] = json!("S1")),
            &format!("factors[0].clutches[1]: unknown clutch \"S1\" (known: {CLUTCHES})"),
        ),
        case(
            T7,
            json(|v| v["fixed"][1]["clutches"][0] = json!("c2")),
            &format!("fixed[1].clutches[0]: unknown clutch \"c2\" (known: {CLUTCHES})"),
        ),
        case(
            L9,
            json(|v| v["shift"]["from"] = json!("F4(N)")),
            &format!("shift.from: unknown range \"F4(N)\" (known: {RANGES})"),
        ),
        case(
            L9,
            json(|v| v["shift"]["to"] = json!("F3P")),
            &format!("shift.to: unknown range \"F3P\" (known: {RANGES})"),
        ),
        case(
            L9,
            json(|v| v["shift"]["to"] = json!("F2(N)")),
            "shift.to: is the same range as shift.from",
        ),
        // C5 is engaged neither in F2(N) nor in F3(P).
        case(
            L9,
            json(|v| v["factors"][2]["clutches"] = json!(["C6", "C7", "C5"])),
            "factors[2].clutches[2]: clutch C5 does not switch in F2(N) → F3(P)",
        ),
        // F3(N) → F3(P) keeps C6 and C7 as they are.
        case(
            L9,
            json(|v| v["shift"]["from"] = json!("F3(N)")),
            "factors[2].clutches[0]: clutch C6 does not switch in F3(N) → F3(P)",
        ),
        case(
            L9,
            json(|v| v["factors"][2]["clutches"] = json!(["C6"])),
            "factors: clutch C7 switches in F2(N) → F3(P) but has no command time (add it to a factor or to fixed)",
        ),
        case(
            PLANETARY,
            json(|v| v["fixed"] = json!([])),
            "factors: clutch C6 switches in F2(N) → F3(P) but has no command time (add it to a factor or to fixed)",
        ),
        case(
            T7,
            json(|v| v["fixed"][1]["clutches"] = json!(["C2", "C4", "C7"])),
            "fixed[1].clutches[2]: clutch C7 is already commanded by factors[1].clutches[0]",
        ),
        case(
            L9,
            json(|v| v["factors"][1]["clutches"] = json!(["C2", "C2"])),
            "factors[1].clutches[1]: clutch C2 is already commanded by factors[1].clutches[0]",
        ),
        case(
            L9,
            json(|v| v["factors"][0]["clutches"] = json!([])),
            "factors[0].clutches: names no clutch",
        ),
    ]);
}

#[test]
fn types_missing_and_unknown_keys() {
    check(vec![
        case(
            L9,
            Edit::Text(
                "\"engine_speed_rpm\": 1200.0",
                "\"engine_speed_rpm\": \"1200\"",
            ),
            "condition.engine_speed_rpm: expected a number, found the string \"1200\" (line 10, column 30)",
        ),
        case(
            L9,
            Edit::Text("\"label\": \"C\"", "\"label\": 3"),
            "factors[2].label: expected a string, found the number 3 (line 46, column 16)",
        ),
        case(
            L9,
            Edit::Text("\"C6\",", "[\"C6\"],"),
            "factors[2].clutches[0]: expected a string, found a list (line 49, column 8)",
        ),
        case(
            L9,
            Edit::Text("\"array\": \"L9\"", "\"array\": 9"),
            "experiment.array: expected a string, found the number 9 (line 16, column 14)",
        ),
        case(
            T7,
            Edit::Text(
                "[\n        1,\n        2\n      ],",
                "[\n        1,\n        -2\n      ],",
            ),
            "experiment.runs[0][1]: invalid value: integer `-2`, expected usize (line 19, column 10)",
        ),
        case(
            T7,
            Edit::Text(
                "[\n        1,\n        2\n      ],",
                "[\n        1,\n        1.5\n      ],",
            ),
            "experiment.runs[0][1]: expected a whole number ≥ 0, found the number 1.5 (line 19, column 11)",
        ),
        case(
            L9,
            Edit::Text("\"goal\": \"smaller\"", "\"goal\": \"least\""),
            "indices[1].goal: unknown goal \"least\"; a goal is \"smaller\", \"larger\" or {\"nominal\": TARGET} (line 74, column 21)",
        ),
        case(
            L9,
            Edit::Text("\"load_coefficient\"", "\"load\""),
            "indices[1].quantity: unknown variant `load`, expected one of `speed_drop_percent`, `load_coefficient`, `hm_shaft_impact`, `output_impact`, `shift_time_s`, `min_output_speed_rpm`, `max_output_torque_nm`, `friction_work_j` (line 73, column 24)",
        ),
        case(
            L9,
            Edit::Text("\"array\": \"L9\"", "\"orthogonal\": \"L9\""),
            "experiment: unknown variant `orthogonal`, expected `array` or `runs` (line 16, column 16)",
        ),
        case(
            L9,
            Edit::Text(
                "  \"title\": \"F2(N) → F3(P): clutch groups 1–3 in an L9 (Tables 3–6)\",\n",
                "",
            ),
            "missing field `title` (line 101, column 1)",
        ),
        case(
            L9,
            Edit::Text("    \"load_torque_nm\": 100.0,\n", ""),
            "condition: missing field `load_torque_nm` (line 13, column 3)",
        ),
        case(
            L9,
            Edit::Text("\"level_times_s\"", "\"levels\""),
            "factors[0].levels: unknown field `levels`, expected one of `label`, `column`, `name`, `clutches`, `level_times_s` (line 26, column 14)",
        ),
        case(
            L9,
            Edit::Text("\"blank_columns\"", "\"blanks\""),
            "blanks: unknown field `blanks`, expected one of `name`, `title`, `description`, `shift`, `condition`, `transmission`, `experiment`, `factors`, `interactions`, `blank_columns`, `fixed`, `first_command_s`, `indices`, `pooling`, `noise`, `horizon_after_last_command_s`, `solver`, `published` (line 59, column 10)",
        ),
        case(
            L9,
            Edit::Text("\"sequence\"", "\"sequences\""),
            "published.sequences: unknown field `sequences`, expected one of `source`, `responses_file`, `analysis_file`, `run_figures`, `sequence`, `best_run`, `notes`, `inconsistencies` (line 94, column 15)",
        ),
        case(
            L9,
            Edit::Text("{", ""),
            "expected an object {...}, found the string \"name\" (line 2, column 8)",
        ),
        case(
            L9,
            Edit::Text("\"D\"\n  ],", "\"D\",\n  ],"),
            "blank_columns: trailing comma (line 61, column 3)",
        ),
        case(
            L9,
            Edit::Text("\"name\"", "\"name\" \"x\""),
            "expected `:` (line 2, column 10)",
        ),
    ]);
    // Not JSON at all, or nothing after the design.
    assert_eq!(
        error(parse("", L9)),
        format!("{L9}: EOF while parsing a value (line 1, column 0)")
    );
    assert_eq!(
        error(parse(&format!("{}\n{{}}", shipped(L9)), L9)),
        format!("{L9}: trailing characters (line 104, column 1)")
    );
    // Trailing white space is fine.
    parse(&format!("{}\n\n  ", shipped(L9)), L9).unwrap();
}

#[test]
fn numbers() {
    check(vec![
        // JSON has no NaN or infinity; a literal too large for f64 is refused
        // by the parser, with its place.
        case(
            L9,
            Edit::Text("\"load_torque_nm\": 100.0", "\"load_torque_nm\": 1e999"),
            "condition.load_torque_nm: number out of range (line 11, column 27)",
        ),
        case(
            L9,
            Edit::Text("\"load_torque_nm\": 100.0", "\"load_torque_nm\": NaN"),
            "condition.load_torque_nm: expected value (line 11, column 23)",
        ),
        case(
            L9,
            Edit::Text("\"engine_speed_rpm\": 1200.0", "\"engine_speed_rpm\": 0"),
            "condition.engine_speed_rpm: 0 is not a finite number > 0",
        ),
        case(
            L9,
            Edit::Text(
                "\"engine_speed_rpm\": 1200.0",
                "\"engine_speed_rpm\": -1200",
            ),
            "condition.engine_speed_rpm: -1200 is not a finite number > 0",
        ),
        case(
            L9,
            Edit::Text("\"load_torque_nm\": 100.0", "\"load_torque_nm\": -0.5"),
            "condition.load_torque_nm: -0.5 is not a finite number ≥ 0",
        ),
        case(
            L9,
            Edit::Text("\"main_pressure_bar\": 40.0", "\"main_pressure_bar\": 0.0"),
            "condition.main_pressure_bar: 0 is not a finite number > 0",
        ),
        case(
            L9,
            Edit::Text(
                "\"speed_valve_flow_l_min\": 4.0",
                "\"speed_valve_flow_l_min\": -4",
            ),
            "condition.speed_valve_flow_l_min: -4 is not a finite number > 0",
        ),
        case(
            L9,
            json(|v| v["factors"][0]["level_times_s"][1] = json!(1e300)),
            "factors[0].level_times_s[1]: 1e300 is not a time between 0 and 10000 s",
        ),
        case(
            L9,
            json(|v| v["factors"][2]["level_times_s"][0] = json!(-9.5)),
            "factors[2].level_times_s[0]: -9.5 is not a time between 0 and 10000 s",
        ),
        case(
            T7,
            json(|v| v["fixed"][1]["time_s"] = json!(10000.5)),
            "fixed[1].time_s: 10000.5 is not a time between 0 and 10000 s",
        ),
        case(
            L9,
            json(|v| v["horizon_after_last_command_s"] = json!(-1.0)),
            "horizon_after_last_command_s: -1 is not a duration between 0 and 600 s",
        ),
        case(
            L9,
            json(|v| v["horizon_after_last_command_s"] = json!(0)),
            "horizon_after_last_command_s: 0 is not a duration between 0 and 600 s",
        ),
        case(
            L9,
            json(|v| v["horizon_after_last_command_s"] = json!(1e300)),
            "horizon_after_last_command_s: 1e300 is not a duration between 0 and 600 s",
        ),
        case(
            L9,
            json(|v| v["indices"][1]["weight"] = json!(-2)),
            "indices[1].weight: -2 is not a weight ≥ 0",
        ),
        case(
            L9,
            Edit::Text("\"weight\": 2.0", "\"weight\": -1e999"),
            "indices[1].weight: number out of range (line 75, column 22)",
        ),
        case(
            T7,
            json(|v| v["published"]["run_figures"][0]["output_impact"] = json!(-1e300)),
            "Ok",
        ),
        // A figure the model has no counterpart for was silently dropped.
        case(
            T7,
            json(|v| v["published"]["run_figures"][1]["min_output_speed"] = json!(1021.8)),
            "published.run_figures[1]: unknown figure \"min_output_speed\" (one of min_output_speed_rpm, min_output_speed_time_s, speed_drop_percent, max_output_torque_nm, max_output_torque_time_s, load_coefficient, hm_shaft_impact, hm_shaft_impact_time_s, output_impact, output_impact_time_s, shift_time_s)",
        ),
        case(
            L9,
            json(|v| v["indices"][0]["goal"] = json!({ "nominal": "x" })),
            "indices[0].goal.nominal: expected a number, found the string \"x\" (line 59, column 22)",
        ),
        // The trap of issue 10: serde said "invalid type: unit variant,
        // expected newtype variant".
        case(
            L9,
            json(|v| v["indices"][0]["goal"] = json!("nominal")),
            "indices[0].goal: \"nominal\" needs a target value, e.g. {\"nominal\": 2.5}; a goal is \"smaller\", \"larger\" or {\"nominal\": TARGET} (line 58, column 23)",
        ),
        case(
            L9,
            json(|v| v["indices"][0]["goal"] = json!({ "smaller": null })),
            "indices[0].goal: \"smaller\" takes no value: write \"goal\": \"smaller\"; a goal is \"smaller\", \"larger\" or {\"nominal\": TARGET} (line 59, column 17)",
        ),
        case(
            L9,
            json(|v| v["experiment"] = json!("array")),
            "experiment: \"array\" needs a value, e.g. {\"array\": …} (line 12, column 23)",
        ),
    ]);
    // A condition outside the physical domain (docs/model.md, Domain) is
    // refused at load time with its path and range: a load of 0 made γ
    // infinite, 1e-300 made it 2e302.
    check(vec![
        case(
            L9,
            json(|v| v["condition"]["load_torque_nm"] = json!(1e300)),
            "condition.load_torque_nm: 1e300: outside the physical domain [1, 10000] N·m (docs/model.md, Domain)",
        ),
        case(
            L9,
            json(|v| v["condition"]["load_torque_nm"] = json!(0)),
            "condition.load_torque_nm: 0: outside the physical domain [1, 10000] N·m (docs/model.md, Domain)",
        ),
        case(
            L9,
            json(|v| v["condition"]["load_torque_nm"] = json!(1e-300)),
            "condition.load_torque_nm: 1e-300: outside the physical domain [1, 10000] N·m (docs/model.md, Domain)",
        ),
        case(
            L9,
            json(|v| v["condition"]["engine_speed_rpm"] = json!(1e5)),
            "condition.engine_speed_rpm: 100000: outside the physical domain [500, 3000] r/min (docs/model.md, Domain)",
        ),
    ]);
    // Values on the bounds load; a nominal goal with its target loads.
    let mut v: Value = serde_json::from_str(shipped(L9)).unwrap();
    v["condition"]["load_torque_nm"] = json!(1e4);
    v["indices"][0]["goal"] = json!({ "nominal": 2.5 });
    v["horizon_after_last_command_s"] = json!(600.0);
    let d = parse(&v.to_string(), L9).unwrap();
    assert_eq!(d.design.condition.load_torque_nm, 1e4);
    assert_eq!(d.design.horizon_after_last_command_s, Some(600.0));
}

#[test]
fn arrays_levels_and_runs() {
    check(vec![
        case(
            L9,
            json(|v| v["factors"][1]["level_times_s"] = json!([9.5, 10.0])),
            "factors[1].level_times_s: 2 times, but column 2 of L9(3^4) has 3 levels (give the factors their columns: `hmcvt array choose --levels …` prints them)",
        ),
        case(
            L9,
            json(|v| v["factors"][1]["level_times_s"] = json!([9.5])),
            "factors[1].level_times_s: needs at least 2 levels",
        ),
        case(
            T7,
            json(|v| {
                v["factors"][0]["level_times_s"] =
                    json!((0..300).map(f64::from).collect::<Vec<_>>())
            }),
            "factors[0].level_times_s: 300 levels, at most 255",
        ),
        case(
            PLANETARY,
            json(|v| v["blank_columns"] = json!(["E"])),
            "factors: 4 factors and 1 blank columns, but L9(3^4) has only 4 columns",
        ),
        case(
            L9,
            json(|v| v["experiment"]["array"] = json!("L4")),
            "factors: 3 factors and 1 blank columns, but L4(2^3) has only 3 columns",
        ),
        case(
            L9,
            json(|v| {
                v["experiment"]["array"] = json!("L4");
                v["blank_columns"] = json!([]);
            }),
            "factors[0].level_times_s: 3 times, but column 1 of L4(2^3) has 2 levels (give the factors their columns: `hmcvt array choose --levels …` prints them)",
        ),
        case(
            L9,
            json(|v| v["experiment"]["array"] = json!("L10")),
            "experiment.array: unknown orthogonal array \"L10\" (see `hmcvt array list`)",
        ),
        case(
            T7,
            json(|v| v["experiment"]["runs"][2][1] = json!(3)),
            "experiment.runs[2][1]: level 3, but factor Y has levels 1 to 2",
        ),
        case(
            T7,
            json(|v| v["experiment"]["runs"][0][0] = json!(0)),
            "experiment.runs[0][0]: level 0, but factor X has levels 1 to 2",
        ),
        case(
            T7,
            json(|v| v["experiment"]["runs"][1] = json!([1, 2, 1])),
            "experiment.runs[1]: 3 levels for 2 factors",
        ),
        case(
            T7,
            json(|v| v["experiment"]["runs"] = json!([])),
            "experiment.runs: no runs",
        ),
        case(
            T7,
            json(|v| v["blank_columns"] = json!(["Z"])),
            "blank_columns: explicit runs have no blank columns",
        ),
        case(
            T7,
            json(|v| {
                v["factors"] = json!([]);
                v["fixed"][0]["clutches"] = json!(["C1", "C3", "C6", "C7"]);
            }),
            "factors: a design needs at least one factor",
        ),
        case(
            L9,
            json(|v| v["indices"] = json!([])),
            "indices: a design needs at least one index",
        ),
    ]);
}

#[test]
fn names_and_labels() {
    check(vec![
        case(
            L9,
            json(|v| v["name"] = json!("groups l9")),
            "name: \"groups l9\" must be letters, digits, '-' or '_' (it names report files)",
        ),
        case(
            L9,
            json(|v| v["name"] = json!("../x")),
            "name: \"../x\" must be letters, digits, '-' or '_' (it names report files)",
        ),
        case(
            L9,
            json(|v| v["name"] = json!("")),
            "name: \"\" must be letters, digits, '-' or '_' (it names report files)",
        ),
        case(
            L9,
            json(|v| v["factors"][1]["label"] = json!("A")),
            "factors[1].label: \"A\" is used twice",
        ),
        case(
            L9,
            json(|v| v["factors"][0]["label"] = json!("A1")),
            "factors[0].label: \"A1\" must be a run of letters",
        ),
        case(
            L9,
            json(|v| v["factors"][0]["label"] = json!("")),
            "factors[0].label: \"\" must be a run of letters",
        ),
        case(
            L9,
            json(|v| v["blank_columns"] = json!(["A"])),
            "blank_columns[0]: \"A\" must be a new run of letters",
        ),
        case(
            L9,
            json(|v| v["blank_columns"] = json!(["D "])),
            "blank_columns[0]: \"D \" must be a new run of letters",
        ),
        case(
            L9,
            json(|v| v["indices"][3]["name"] = json!("I")),
            "indices[3].name: \"I\" is used twice",
        ),
        case(
            L9,
            json(|v| v["indices"][2]["name"] = json!("")),
            "indices[2].name: \"\" must be a non-empty name without control characters",
        ),
        case(
            L9,
            json(|v| v["factors"][2]["name"] = json!("group\n3")),
            "factors[2].name: \"group\\n3\" must be a non-empty name without control characters",
        ),
        // A control character in a name is escaped: the message stays one line.
        case(
            L9,
            json(|v| v["factors"][2]["clutches"][0] = json!("C\n9")),
            &format!("factors[2].clutches[0]: unknown clutch \"C\\n9\" (known: {CLUTCHES})"),
        ),
        case(
            L9,
            json(|v| v["shiftx\r"] = json!(1)),
            "shiftx\\r: unknown field `shiftx\\r`, expected one of `name`, `title`, `description`, `shift`, `condition`, `transmission`, `experiment`, `factors`, `interactions`, `blank_columns`, `fixed`, `first_command_s`, `indices`, `pooling`, `noise`, `horizon_after_last_command_s`, `solver`, `published` (line 101, column 12)",
        ),
    ]);
}

#[test]
fn published_figures() {
    let renamed = DATA[0].1.replacen("IV", "V", 1);
    check(vec![
        case(
            L9,
            json(|v| v["published"]["responses_file"] = json!("paper/nope.csv")),
            "published.responses_file: cannot read designs/paper/nope.csv: not found",
        ),
        case(
            L9,
            json(|v| v["published"]["analysis_file"] = json!("paper/nope.json")),
            "published.analysis_file: cannot read designs/paper/nope.json: not found",
        ),
        case(
            L9,
            json(|v| v["transmission"] = json!({ "path": "nope.json" })),
            "transmission.path: cannot read designs/nope.json: not found",
        ),
        case(
            L9,
            Edit::Text("\"paper/tables-3-6.csv\"", "\"paper/short.csv\""),
            "published.responses_file: designs/paper/short.csv has 2 data rows, but the design has 9 runs",
        )
        .serving("designs/paper/short.csv", "test,I,II,III,IV\n1,1,1,1,1\n2,1,1,1,1\n"),
        case(
            L9,
            Edit::Text("\"paper/tables-3-6.csv\"", "\"paper/renamed.csv\""),
            "published.responses_file: index \"V\" of designs/paper/renamed.csv is not an index of the design",
        )
        .serving("designs/paper/renamed.csv", &renamed),
        // Tables 3-6 responses name a subset of the design's indices: fine.
        case(
            L9,
            json(|v| {
                let ix = v["indices"].as_array_mut().unwrap();
                ix.push(json!({ "name": "V", "quantity": "shift_time_s" }));
            }),
            "Ok",
        ),
        case(
            T7,
            json(|v| v["published"]["run_figures"].as_array_mut().unwrap().truncate(2)),
            "published.run_figures: 2 entries for 3 runs",
        ),
        case(
            T7,
            json(|v| v["published"]["best_run"] = json!(4)),
            "published.best_run: run 4 does not exist (1 to 3)",
        ),
        case(
            T7,
            json(|v| v["published"]["best_run"] = json!(0)),
            "published.best_run: run 0 does not exist (1 to 3)",
        ),
        case(
            T7,
            json(|v| v["published"]["run_figures"][1]["output_impact"] = json!("8.48")),
            "published.run_figures[1].output_impact: expected a number, found the string \"8.48\" (line 123, column 31)",
        ),
        case(
            L9,
            json(|v| {
                v["published"]["source"].take();
            }),
            "published.source: expected a string, found null (line 95, column 18)",
        ),
        case(
            L9,
            json(|v| v["published"]["analysis_file"] = json!("paper/renamed.json")),
            "published.analysis_file: indices[3].name \"V\" of designs/paper/renamed.json is not an index of the design",
        )
        .serving(
            "designs/paper/renamed.json",
            &DATA[1].1.replacen("\"name\": \"IV\"", "\"name\": \"V\"", 1),
        ),
        // Errors inside a file the design names start with that file.
        case(
            L9,
            json(|_| ()),
            "designs/paper/tables-3-6.csv: row 2, column \"III\": \"x\" is not a number",
        )
        .serving("designs/paper/tables-3-6.csv", "test,I,II,III,IV\n1,1,1,x,1\n")
        .not_prefixed(),
        case(
            L9,
            json(|_| ()),
            "designs/paper/tables-3-6.published.json: source: expected a string, found the number 1 (line 1, column 12)",
        )
        .serving("designs/paper/tables-3-6.published.json", "{\"source\": 1}")
        .not_prefixed(),
    ]);

    // A broken transmission file: its own one-line error.
    let mut v: Value = serde_json::from_str(shipped(L9)).unwrap();
    v["transmission"] = json!({ "path": "t.json" });
    let msg = error(parse_with(
        &v.to_string(),
        L9,
        &[("designs/t.json", Some("{}".to_string()))],
        &mut Vec::new(),
    ));
    assert!(msg.starts_with("designs/t.json: "), "{msg}");
    assert_eq!(msg.lines().count(), 1, "{msg}");
}

// ---------------------------------------------------------------------------
// Property test: mutated designs give a valid design or a path-named error.

/// A step of a JSON path.
#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Idx(usize),
}

/// Every node of `v` with its path, root first.
fn nodes(v: &Value, path: &mut Vec<Seg>, out: &mut Vec<(Vec<Seg>, Value)>) {
    out.push((path.clone(), v.clone()));
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                path.push(Seg::Key(k.clone()));
                nodes(c, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                path.push(Seg::Idx(i));
                nodes(c, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Seg]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match s {
        Seg::Key(k) => &mut v[k.as_str()],
        Seg::Idx(i) => &mut v[*i],
    })
}

/// Marks a node whose value becomes a number literal too large for f64.
const HUGE: &str = "@huge-number@";

#[derive(Debug, Clone)]
enum Op {
    Delete,
    Replace(Value),
    InsertKey(String, Value),
    Overflow,
    Reverse,
    Duplicate(prop::sample::Index),
    Truncate(prop::sample::Index),
    Rotate(prop::sample::Index),
}

const STRINGS: &[&str] = &[
    "C1",
    "C2",
    "C5",
    "C6",
    "C7",
    "C8",
    "C9",
    "S1",
    "F2(N)",
    "F3(P)",
    "F(H)",
    "F1(P)",
    "R(H)",
    "F4(N)",
    "L4",
    "L8",
    "L9",
    "L18",
    "L16(4^5)",
    "L27",
    "smaller",
    "larger",
    "nominal",
    "embedded",
    "speed_drop_percent",
    "output_impact",
    "hmcvt-reference.json",
    "paper/tables-3-6.csv",
    "paper/table-9.published.json",
    "",
    "A",
    "D",
    "Z",
    "I",
    "IV",
    "a b",
    "x\ny",
    "`",
    "\"",
    "ü→",
];

const KEYS: &[&str] = &[
    "name",
    "clutches",
    "level_times_s",
    "time_s",
    "array",
    "runs",
    "path",
    "nominal",
    "extra",
    "x",
];

fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![
            0.0,
            -0.0,
            -1.0,
            0.5,
            1.0,
            2.0,
            2.5,
            3.0,
            9.5,
            10.0,
            1e4,
            10000.5,
            1e15,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
        ])
        .prop_map(Value::from),
        prop::sample::select(vec![-1_i64, 0, 1, 2, 3, 4, 9, 255, 256, 300, i64::MIN])
            .prop_map(Value::from),
        Just(Value::from(u64::MAX)),
    ]
}

fn any_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        number(),
        prop::sample::select(STRINGS).prop_map(Value::from),
    ];
    leaf.prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::btree_map(prop::sample::select(KEYS), inner, 0..3).prop_map(|m| {
                Value::Object(m.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
            }),
        ]
    })
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => Just(Op::Delete),
        3 => any_json().prop_map(Op::Replace),
        2 => number().prop_map(Op::Replace),
        2 => prop::sample::select(STRINGS).prop_map(|s| Op::Replace(s.into())),
        1 => (prop::sample::select(KEYS), any_json()).prop_map(|(k, v)| Op::InsertKey(k.into(), v)),
        1 => Just(Op::Overflow),
        1 => Just(Op::Reverse),
        1 => any::<prop::sample::Index>().prop_map(Op::Duplicate),
        1 => any::<prop::sample::Index>().prop_map(Op::Truncate),
        1 => any::<prop::sample::Index>().prop_map(Op::Rotate),
    ]
}

/// Applies `op` to the node `pick` selects (among the nodes it suits).
fn apply(v: &mut Value, op: &Op, pick: prop::sample::Index) {
    let mut all = Vec::new();
    nodes(v, &mut Vec::new(), &mut all);
    let suits = |n: &(Vec<Seg>, Value)| match op {
        Op::Delete => !n.0.is_empty(),
        Op::Replace(_) => true,
        Op::InsertKey(..) => n.1.is_object(),
        Op::Overflow => n.1.is_number(),
        _ => n.1.is_array(),
    };
    let candidates: Vec<&(Vec<Seg>, Value)> = all.iter().filter(|n| suits(n)).collect();
    if candidates.is_empty() {
        return;
    }
    let path = &pick.get(&candidates).0;
    match op {
        Op::Delete => {
            let (last, parent) = path.split_last().unwrap();
            match (at(v, parent), last) {
                (Value::Object(m), Seg::Key(k)) => {
                    m.remove(k);
                }
                (Value::Array(a), Seg::Idx(i)) => {
                    a.remove(*i);
                }
                _ => unreachable!(),
            }
        }
        Op::Replace(x) => *at(v, path) = x.clone(),
        Op::InsertKey(k, x) => {
            if let Value::Object(m) = at(v, path) {
                m.insert(k.clone(), x.clone());
            }
        }
        Op::Overflow => *at(v, path) = Value::from(HUGE),
        Op::Reverse | Op::Duplicate(_) | Op::Truncate(_) | Op::Rotate(_) => {
            let Value::Array(a) = at(v, path) else {
                unreachable!()
            };
            if a.is_empty() {
                return;
            }
            let n = a.len();
            match op {
                Op::Reverse => a.reverse(),
                Op::Duplicate(i) => {
                    let i = i.index(n);
                    a.insert(i, a[i].clone());
                }
                Op::Truncate(i) => a.truncate(i.index(n)),
                Op::Rotate(i) => a.rotate_left(i.index(n)),
                _ => unreachable!(),
            }
        }
    }
}

/// Whether `s` reads as a JSON path: `a.b[2].c`.
fn is_path(s: &str) -> bool {
    let mut chars = s.chars().peekable();
    let mut first = true;
    while let Some(c) = chars.next() {
        match c {
            '[' => {
                let mut digits = 0;
                while chars.peek().is_some_and(char::is_ascii_digit) {
                    chars.next();
                    digits += 1;
                }
                if digits == 0 || chars.next() != Some(']') {
                    return false;
                }
            }
            '.' if !first => {
                if !chars.peek().is_some_and(|c| c.is_alphabetic() || *c == '_') {
                    return false;
                }
            }
            c if c.is_alphanumeric() || c == '_' => {
                if first && !(c.is_alphabetic() || c == '_') {
                    return false;
                }
            }
            _ => return false,
        }
        first = false;
    }
    !first
}

/// Whether a serde message ends with its position.
fn has_position(s: &str) -> bool {
    s.rsplit_once(" (line ").is_some_and(|(_, pos)| {
        pos.strip_suffix(')')
            .and_then(|p| p.split_once(", column "))
            .is_some_and(|(l, c)| l.parse::<usize>().is_ok() && c.parse::<usize>().is_ok())
    })
}

/// The invariants of a design the loader accepted.
fn check_valid(d: &Loaded) {
    let t = &d.transmission;
    let engaged = |r: &str| -> Vec<String> {
        t.ranges
            .iter()
            .find(|x| x.name == r)
            .expect("a known range")
            .engaged
            .clone()
    };
    let (from, to) = (engaged(&d.design.shift.from), engaged(&d.design.shift.to));
    let switching: Vec<&str> = t
        .clutches
        .iter()
        .map(|c| c.name.as_str())
        .filter(|c| from.iter().any(|e| e == c) != to.iter().any(|e| e == c))
        .collect();
    assert!(!switching.is_empty());
    assert_eq!(d.runs.len(), d.array.runs());
    assert!(!d.runs.is_empty());
    assert_eq!(
        d.columns.len(),
        d.design.factors.len() + d.design.blank_columns.len()
    );
    for r in &d.runs {
        let names: Vec<&str> = r.commands.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(
            names, switching,
            "run {}: one command per switching clutch",
            r.run
        );
        assert_eq!(r.levels.len(), d.design.factors.len());
        for (f, &l) in d.design.factors.iter().zip(&r.levels) {
            assert!((1..=f.level_times_s.len()).contains(&l));
            for c in &f.clutches {
                let t = r.commands.iter().find(|x| &x.0 == c).unwrap().1;
                assert_eq!(t, f.level_times_s[l - 1]);
            }
        }
        for (c, t) in &r.commands {
            assert!(t.is_finite() && *t >= 0.0, "run {}: {c}={t}", r.run);
        }
    }
    if let Some(h) = d.design.horizon_after_last_command_s {
        assert!(h.is_finite() && h > 0.0);
    }
    let c = &d.design.condition;
    for v in [
        c.engine_speed_rpm,
        c.load_torque_nm,
        c.main_pressure_bar,
        c.speed_valve_flow_l_min,
    ] {
        assert!(v.is_finite() && v >= 0.0);
    }
    assert!(
        d.design
            .indices
            .iter()
            .all(|i| i.weight.is_finite() && i.weight >= 0.0)
    );
    if let Some(r) = &d.published_responses {
        assert_eq!(r.runs(), d.runs.len());
    }
}

/// The invariants of an error message.
fn check_error(origin: &str, e: &anyhow::Error) {
    let msg = e.to_string();
    assert!(
        e.downcast_ref::<InputError>().is_some(),
        "not an input error: {msg}"
    );
    assert!(!msg.contains(['\n', '\r']), "one line: {msg:?}");
    let own = msg.strip_prefix(&format!("{origin}: "));
    let Some(rest) = own else {
        // Errors inside a file the design names start with that file.
        let named = DATA.iter().any(|(n, _)| msg.starts_with(&format!("{n}: ")));
        assert!(named, "starts with the file: {msg:?}");
        return;
    };
    assert!(!rest.is_empty());
    let placed = rest
        .split_once(": ")
        .is_some_and(|(p, m)| is_path(p) && !m.is_empty());
    assert!(
        placed || has_position(rest),
        "names a place or a position: {msg:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn mutated_designs_load_or_name_the_place(
        which in 0..DESIGNS.len(),
        edits in prop::collection::vec((op(), any::<prop::sample::Index>()), 1..4),
    ) {
        let (origin, text) = DESIGNS[which];
        let mut v: Value = serde_json::from_str(text).unwrap();
        for (op, pick) in &edits {
            apply(&mut v, op, *pick);
        }
        let text = serde_json::to_string_pretty(&v)
            .unwrap()
            .replace(&format!("\"{HUGE}\""), "1e999");
        match parse(&text, origin) {
            Ok(d) => check_valid(&d),
            Err(e) => check_error(origin, &e),
        }
    }

    #[test]
    fn mutated_continuous_designs_load_or_name_the_place(
        edits in prop::collection::vec((op(), any::<prop::sample::Index>()), 1..4),
    ) {
        let origin = "designs/continuous-fig11.json";
        let text = hmcvt_runner::input::embedded::text(origin).unwrap();
        let mut v: Value = serde_json::from_str(text).unwrap();
        for (op, pick) in &edits {
            apply(&mut v, op, *pick);
        }
        let text = serde_json::to_string_pretty(&v)
            .unwrap()
            .replace(&format!("\"{HUGE}\""), "1e999");
        let read = |place: &str, rel: &str| -> anyhow::Result<(String, String)> {
            Err(hmcvt_runner::error::input(format!("{origin}: {place}: cannot read {rel}")))
        };
        match hmcvt_runner::input::design::continuous::parse(&text, origin, read) {
            Ok(d) => {
                let c = &d.design.continuous;
                prop_assert!(c.ranges.len() >= 2);
                prop_assert!(c.stage_s > 0.0 && c.hold_s + c.ramp_s <= c.stage_s);
                prop_assert!(d.design.trace_rate_hz.is_finite());
            }
            Err(e) => check_error(origin, &e),
        }
    }
}

#[test]
fn the_overflow_marker_becomes_a_literal() {
    let text = serde_json::to_string(&json!({ "x": HUGE })).unwrap();
    assert_eq!(
        text.replace(&format!("\"{HUGE}\""), "1e999"),
        "{\"x\":1e999}"
    );
}
