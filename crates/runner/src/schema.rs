//! `hmcvt schema`: JSON Schemas (schemars) of the files the tool reads and
//! the reports it writes, so other tools can consume them. The committed
//! copies live in `docs/schema/`; a test keeps them current.

use schemars::{JsonSchema, schema_for};

use crate::cli::SchemaKind;
use crate::continuous_design::{ContinuousDesign, ContinuousReport};
use crate::design::Design;
use crate::report::AnalyzeReport;
use crate::run_report::RunReport;

/// Every kind but `All`, with its file name under `docs/schema/`.
pub const KINDS: [(SchemaKind, &str); 11] = [
    (SchemaKind::Design, "design.json"),
    (SchemaKind::ContinuousDesign, "continuous-design.json"),
    (SchemaKind::Analyze, "analyze-report.json"),
    (SchemaKind::Run, "run-report.json"),
    (SchemaKind::Continuous, "continuous-report.json"),
    (SchemaKind::Simulate, "simulate-report.json"),
    (SchemaKind::Indices, "indices-report.json"),
    (SchemaKind::SweepFile, "sweep-file.json"),
    (SchemaKind::Sweep, "sweep-report.json"),
    (SchemaKind::CalibrationFile, "calibration-file.json"),
    (SchemaKind::Calibration, "calibration-report.json"),
];

fn value<T: JsonSchema>() -> serde_json::Value {
    serde_json::to_value(schema_for!(T)).unwrap_or_default()
}

fn of(kind: SchemaKind) -> serde_json::Value {
    match kind {
        SchemaKind::Design => value::<Design>(),
        SchemaKind::ContinuousDesign => value::<ContinuousDesign>(),
        SchemaKind::Analyze => value::<AnalyzeReport>(),
        SchemaKind::Run => value::<RunReport>(),
        SchemaKind::Continuous => value::<ContinuousReport>(),
        SchemaKind::Simulate => value::<crate::simulate_cmd::SimulateReport>(),
        SchemaKind::Indices => value::<crate::indices_cmd::IndicesReport>(),
        SchemaKind::SweepFile => value::<crate::sweep::file::SweepFile>(),
        SchemaKind::Sweep => value::<crate::sweep::report::SweepReport>(),
        SchemaKind::CalibrationFile => value::<crate::calibrate::file::CalibrationFile>(),
        SchemaKind::Calibration => value::<crate::calibrate::report::CalibrationReport>(),
        SchemaKind::All => serde_json::Value::Object(
            KINDS
                .iter()
                .map(|(k, file)| (file.trim_end_matches(".json").to_string(), of(*k)))
                .collect(),
        ),
    }
}

/// The schema of `kind`, pretty-printed with a final newline.
pub fn render(kind: SchemaKind) -> String {
    let mut s = serde_json::to_string_pretty(&of(kind)).unwrap_or_default();
    s.push('\n');
    s
}
