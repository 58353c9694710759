//! Every CSV the tool writes has the line ends of RFC 4180, CRLF: the run
//! sheet, the arrays, the run and response tables, and the traces.

use crate::e2e::ok;

/// Whether every line of `text` ends with CRLF (and there is at least one).
fn crlf_only(what: &str, text: &str) {
    assert!(text.ends_with("\r\n"), "{what}: ends with CRLF");
    let bare = text
        .match_indices('\n')
        .filter(|(i, _)| *i == 0 || text.as_bytes()[i - 1] != b'\r')
        .count();
    assert_eq!(bare, 0, "{what}: {bare} bare LF line ends");
}

#[test]
fn every_csv_export_has_crlf_line_ends() {
    crlf_only("sheet", &ok(&["sheet", "designs/f2n-f3p-groups-l9.json"]));
    crlf_only("array", &ok(&["array", "L9", "--format", "csv"]));
    crlf_only(
        "run --format csv",
        &ok(&["run", "designs/f2n-f3p-bench.json", "--format", "csv"]),
    );
    crlf_only(
        "analyze --format csv",
        &ok(&[
            "analyze",
            "--array",
            "L9",
            "--factors",
            "A,B,C",
            "--blank",
            "D",
            "--responses",
            "designs/paper/tables-3-6.csv",
            "--format",
            "csv",
        ]),
    );
    let dir = std::env::temp_dir().join(format!("hmcvt-e2e-exports-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("shift.csv");
    ok(&[
        "simulate",
        "--shift",
        "F2N-F3P",
        "--at",
        "C6,C7=9.5;C1,C3=10.0;C2,C4=10.5",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    crlf_only(
        "simulate --trace",
        &std::fs::read_to_string(&trace).unwrap(),
    );
    // The traces still read back.
    let out = ok(&["indices", trace.to_str().unwrap(), "--from-s", "9.5"]);
    assert!(out.contains("shift time"), "{out}");
    let traces = dir.join("traces");
    ok(&[
        "run",
        "designs/f2n-f3p-bench.json",
        "--trace",
        traces.to_str().unwrap(),
    ]);
    crlf_only(
        "run --trace",
        &std::fs::read_to_string(traces.join("run-01.csv")).unwrap(),
    );
}
