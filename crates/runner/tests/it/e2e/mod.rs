//! End-to-end tests of the `hmcvt` binary: real processes, real files.
//!
//! The binary is `CARGO_BIN_EXE_hmcvt`, which cargo builds for this test
//! target before it runs, so `cargo test -p hmcvt-runner` always tests the
//! current code.

mod analyze;
mod array;
mod calibrate;
mod console;
mod design;
mod docs;
mod errors;
mod exports;
mod hostile;
mod indices;
mod noise;
mod pooling;
mod reproduce;
mod run;
mod simulate;
mod sweep;
mod taguchi;
mod traps;

use std::path::{Path, PathBuf};

/// The reports' `schema_version` (`contract::SCHEMA_VERSION`); a bump must
/// be made here too, on purpose.
pub const SCHEMA_VERSION: u64 = 2;
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Path of the `hmcvt` binary cargo built for these tests.
pub fn hmcvt_path() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_hmcvt"))
}

/// Runs `hmcvt` with `args` from the repository root.
pub fn hmcvt(args: &[&str]) -> Output {
    Command::new(hmcvt_path())
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .expect("run hmcvt")
}

/// Stdout of a run that must succeed.
pub fn ok(args: &[&str]) -> String {
    let out = hmcvt(args);
    assert!(
        out.status.success(),
        "hmcvt {args:?} failed with {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 stdout")
}

/// Runs `args` and checks an input error: exit status 2, nothing on stdout,
/// one stderr line containing `expect`, no panic.
pub fn input_error(args: &[&str], expect: &str) {
    let out = hmcvt(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "nothing on stdout");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(
        stderr.contains(expect),
        "{stderr:?} should contain {expect:?}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// The study's Tables 3–6 analysis command line, with extra arguments.
pub fn study_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "analyze",
        "--array",
        "L9",
        "--factors",
        "A=group 1,B=group 2,C=group 3",
        "--blank",
        "D",
        "--responses",
        "designs/paper/tables-3-6.csv",
        "--level-times",
        "9.50,10.00,10.50",
        "--published",
        "designs/paper/tables-3-6.published.json",
    ];
    // The study's weights (III = IV > II > I), unless the test gives its
    // own: analyze's default is equal weights.
    if !extra.contains(&"--weights") {
        v.extend_from_slice(&["--weights", "1,2,3,3"]);
    }
    v.extend_from_slice(extra);
    v
}
