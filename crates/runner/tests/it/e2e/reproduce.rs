//! `hmcvt reproduce`: the committed reports are what the tool writes, and
//! they say what the issue asks of them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::e2e::{hmcvt, ok, root};

/// A fresh directory under the system temp dir.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hmcvt-e2e-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file under `dir`, by its path relative to `dir` (`/`-separated).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else if p.is_file() {
                let rel = p
                    .strip_prefix(base)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

#[test]
fn regenerating_the_reports_changes_nothing() {
    let dir = scratch("reproduce");
    let out = hmcvt(&[
        "reproduce",
        "--out-dir",
        dir.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // stdout: the conclusions and where the report is; no per-file lines
    // without --verbose.
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.contains("Zhu et al., Tables 3–6: switching sequence"),
        "{stdout}"
    );
    assert!(
        stdout.contains("conclusions agree with the study"),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!("Report: {}", dir.join("index.html").display())),
        "{stdout}"
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fresh = files(&dir);
    let committed = files(&root().join("reports"));
    let names = |m: &BTreeMap<String, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(
        names(&fresh),
        names(&committed),
        "reports/ holds other files than `hmcvt reproduce` writes: regenerate with `hmcvt reproduce`"
    );
    for (name, bytes) in &fresh {
        assert!(
            committed[name] == *bytes,
            "reports/{name} is stale: regenerate with `hmcvt reproduce`"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_readme_sets_every_table_beside_the_study() {
    let readme = std::fs::read_to_string(root().join("reports/README.md")).unwrap();
    for table in [
        "Tables 3–6",
        "Table 7",
        "Tables 8–9",
        "Table 10",
        "Table 11",
        "Table 12",
        "Figure 11",
    ] {
        assert!(
            readme.contains(table),
            "{table} missing from reports/README.md"
        );
    }
    // The study's sequences stand beside this model's.
    assert!(readme.contains(
        "| Zhu et al., Tables 8–9: switching sequence | `group 3 → group 1 → group 2` |"
    ));
    assert!(readme.contains("| Zhu et al., Table 10: switching sequence | `C2, C8 → C4 → C5` |"));
    // Reproduced exactly from the study's own figures.
    assert!(
        readme.contains("| rounded to 2 decimals first | 92 | 88 | 0 | 4 | 0 |"),
        "{readme}"
    );
    assert!(readme.contains("sequence `C2, C8 → C4 → C5`, schedule C2, C8 (9.50 s) → C4 (10.00 s) → C5 (10.50 s); the study's conclusion `C2, C8 → C4 → C5`: reproduced."));
    assert!(readme.contains("The comprehensive balance of these recomputed schemes: `A3B3C2`, sequence `group 3 → group 1, group 2`."));
    // The study's conclusions follow from its own figures for Tables 3–6 and 10.
    assert!(readme.contains("| Zhu et al., Tables 3–6: switching sequence from the published responses | `group 3 → group 1, group 2` | C6, C7 (10.00 s) → C1, C2, C3, C4 (10.50 s) | **agree** |"));
    assert!(readme.contains("| Zhu et al., Table 10: switching sequence from the published schemes | `C2, C8 → C4 → C5` | C2, C8 (9.50 s) → C4 (10.00 s) → C5 (10.50 s) | **agree** |"));
    // The study's own errors (paper.md §6), each once.
    for e in [
        "13.83", "21.02", "25.50", "6.25", "1021.80", "12.90", "0.2067",
    ] {
        let section = readme.split("## The study's own errors").nth(1).unwrap();
        assert!(section.contains(e), "error {e} not listed");
    }
}

#[test]
fn every_report_validates_against_its_schema_and_the_schemas_are_current() {
    let mut validators = BTreeMap::new();
    for (kind, file) in [
        ("design", "design.json"),
        ("continuous-design", "continuous-design.json"),
        ("analyze", "analyze-report.json"),
        ("run", "run-report.json"),
        ("continuous", "continuous-report.json"),
        ("simulate", "simulate-report.json"),
        ("indices", "indices-report.json"),
        ("sweep-file", "sweep-file.json"),
        ("sweep", "sweep-report.json"),
        ("calibration-file", "calibration-file.json"),
        ("calibration", "calibration-report.json"),
    ] {
        let path = root().join("docs/schema").join(file);
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        assert_eq!(
            text,
            ok(&["schema", kind]),
            "docs/schema/{file} is stale: regenerate with `hmcvt schema {kind} > docs/schema/{file}`"
        );
        let schema: Value = serde_json::from_str(&text).unwrap();
        validators.insert(
            kind,
            jsonschema::validator_for(&schema).expect("a JSON Schema"),
        );
    }
    let check = |kind: &str, path: &Path| {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let errors: Vec<String> = validators[kind]
            .iter_errors(&v)
            .map(|e| format!("{}: {e}", e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", path.display());
        v
    };
    let mut seen = 0;
    for entry in std::fs::read_dir(root().join("reports")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "json") {
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            let kind = v["kind"].as_str().unwrap().to_string();
            let v = check(&kind, &p);
            assert_eq!(v["schema_version"], super::SCHEMA_VERSION);
            seen += 1;
        }
    }
    assert_eq!(seen, 7, "one report per shipped design");
    for entry in std::fs::read_dir(root().join("reports/reference")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "json") {
            check("run", &p);
        }
    }
    // The shipped calibrations and their committed reports.
    for name in ["f2n-f3p", "all"] {
        check(
            "calibration-file",
            &root().join(format!("designs/calibration/{name}.json")),
        );
        let r = check(
            "calibration",
            &root().join(format!("designs/calibration/results/{name}/report.json")),
        );
        assert_eq!(r["kind"], "calibration");
    }
    for entry in std::fs::read_dir(root().join("designs")).unwrap() {
        let p = entry.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        // Transmission files (`hmcvt-*.json`) are no designs.
        if p.extension().is_some_and(|e| e == "json") && !name.starts_with("hmcvt-") {
            let text = std::fs::read_to_string(&p).unwrap();
            let kind = if text.contains("\"continuous\"") {
                "continuous-design"
            } else {
                "design"
            };
            check(kind, &p);
        }
    }
    // The single-run commands' JSON too.
    let validate = |kind: &str, v: &Value| {
        let errors: Vec<String> = validators[kind]
            .iter_errors(v)
            .map(|e| format!("{}: {e}", e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{kind}: {errors:#?}");
    };
    let dir = scratch("schema-trace");
    let trace = dir.join("t.csv");
    let sim: Value = serde_json::from_str(&ok(&[
        "simulate",
        "--shift",
        "F2N-F3P",
        "--at",
        "C6,C7=9.5;C1,C3=10.0;C2,C4=10.5",
        "--trace",
        trace.to_str().unwrap(),
        "--format",
        "json",
    ]))
    .unwrap();
    validate("simulate", &sim);
    let ix: Value = serde_json::from_str(&ok(&[
        "indices",
        trace.to_str().unwrap(),
        "--format",
        "json",
    ]))
    .unwrap();
    validate("indices", &ix);
    let _ = std::fs::remove_dir_all(&dir);
    // `hmcvt schema` alone gives all of them.
    let all: Value = serde_json::from_str(&ok(&["schema"])).unwrap();
    assert_eq!(all.as_object().unwrap().len(), 11);
    for entry in std::fs::read_dir(root().join("designs/sweeps")).unwrap() {
        let p = entry.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        check(
            if text.contains("\"experiment\"") {
                "design"
            } else {
                "sweep-file"
            },
            &p,
        );
    }
}

#[test]
fn an_unwritable_out_dir_is_an_input_error() {
    let dir = scratch("reproduce-file");
    let file = dir.join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    let out = hmcvt(&["reproduce", "--out-dir", file.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr
            .lines()
            .last()
            .unwrap()
            .starts_with(&format!("error: {}: cannot create", file.display())),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
