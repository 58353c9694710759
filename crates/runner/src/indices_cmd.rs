//! `hmcvt indices`: the shift-quality indices of a measured (or simulated)
//! trace, by the simulator's own definitions.

use std::path::PathBuf;

use clap::Args;
use schemars::JsonSchema;
use serde::Serialize;

use crate::cli::ReportFormat;
use crate::error::input;
use crate::indices_csv::{self, Columns};
use crate::indices_report::{self, IndexFigures};
use crate::indices_trace::{MeasureOptions, Place, measure};
use crate::report::SCHEMA_VERSION;
use crate::table::Style;

/// Default number of final samples the stable values average (0.1 s at
/// the simulator's 1 kHz).
pub const STABLE_SAMPLES: usize = 100;

/// Arguments of `hmcvt indices`.
#[derive(Debug, Args)]
pub struct IndicesArgs {
    /// The trace: CSV with a header row, one sample per row.
    pub trace: PathBuf,
    /// Column of each signal, `KEY=COLUMN` separated by commas; keys
    /// `time` (s), `output_speed` (r/min), `output_torque` (N·m),
    /// `hm_speed` (r/min). Keys not given keep the names
    /// `hmcvt simulate --trace` writes: t_s, output_rpm, output_torque_nm,
    /// hm_output_rpm.
    #[arg(long, default_value = "")]
    pub columns: String,
    /// Start of the window (the first clutch command), s. Default: the
    /// first sample. The shift time is measured from it.
    #[arg(long)]
    pub from_s: Option<f64>,
    /// Stable output speed n̄, r/min. Default: the mean of the last
    /// `--stable-samples` samples.
    #[arg(long)]
    pub stable_speed_rpm: Option<f64>,
    /// Stable output torque T̄, N·m. Default: the mean of the last
    /// `--stable-samples` samples.
    #[arg(long)]
    pub stable_torque_nm: Option<f64>,
    /// How many final samples the default stable values (and the HM shaft
    /// ratio) average.
    #[arg(long, default_value_t = STABLE_SAMPLES)]
    pub stable_samples: usize,
    /// Transmission file whose final drive converts shaft jerk into vehicle
    /// jerk (default: the embedded reference).
    #[arg(long)]
    pub transmission: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
}

/// The JSON of `hmcvt indices`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct IndicesReport {
    /// Version of this format.
    pub schema_version: u32,
    /// Always `"indices"`.
    pub kind: String,
    /// The trace file, as given.
    pub trace: String,
    /// Data rows read.
    pub rows: usize,
    /// Whether the trace was interpolated onto the simulator's 1 ms grid
    /// (it was not uniformly sampled).
    pub resampled: bool,
    /// Spacing of the samples the indices were computed on, s.
    pub dt_s: f64,
    /// Samples on that grid.
    pub samples: usize,
    /// Window start, s.
    pub window_start_s: f64,
    /// Span h of the impact's central difference, s (the simulator's).
    pub impact_span_s: f64,
    /// Where n̄ came from: `given` or `mean of the last N samples`.
    pub stable_speed_source: String,
    /// Where T̄ came from.
    pub stable_torque_source: String,
    /// Output speed / HM shaft speed over the last samples (the gearing
    /// that expresses Index III as vehicle jerk).
    pub hm_ratio: f64,
    /// Ground speed per output shaft rad (wheel radius / axle ratio), m.
    pub ground_m_per_rad: f64,
    /// The indices.
    pub indices: IndexFigures,
}

fn finite(flag: &str, v: Option<f64>) -> anyhow::Result<()> {
    match v {
        Some(x) if !x.is_finite() => Err(input(format!("{flag} {x}: not a finite number"))),
        _ => Ok(()),
    }
}

/// Smallest magnitude of n̄ (r/min) and T̄ (N·m).
pub const MIN_STABLE: f64 = 1.0;

/// Runs `hmcvt indices` and returns what it prints.
pub fn run(a: &IndicesArgs) -> anyhow::Result<String> {
    let columns = Columns::parse(&a.columns)?;
    finite("--from-s", a.from_s)?;
    finite("--stable-speed-rpm", a.stable_speed_rpm)?;
    finite("--stable-torque-nm", a.stable_torque_nm)?;
    // δ and γ are relative to n̄ and T̄.
    for (flag, v) in [
        ("--stable-speed-rpm", a.stable_speed_rpm),
        ("--stable-torque-nm", a.stable_torque_nm),
    ] {
        if let Some(x) = v
            && !(MIN_STABLE..=crate::indices_csv::MAX_CELL).contains(&x.abs())
        {
            return Err(input(format!(
                "{flag} {}: its magnitude must be between {MIN_STABLE} and {:e} (the speed drop and the load coefficient are relative to it)",
                crate::json_input::num(x),
                crate::indices_csv::MAX_CELL
            )));
        }
    }
    if a.stable_samples == 0 {
        return Err(input("--stable-samples 0: must be at least 1"));
    }
    let t = crate::simulate_cmd::transmission(a.transmission.as_ref())?;
    let fd = &t.load.final_drive;
    let ground = fd.wheel_radius_m / fd.axle_ratio;
    let origin = a.trace.display().to_string();
    let tr = indices_csv::read(&a.trace, &columns)?;
    let opts = MeasureOptions {
        from_s: a.from_s,
        stable_speed_rpm: a.stable_speed_rpm,
        stable_torque_nm: a.stable_torque_nm,
        stable_samples: a.stable_samples,
        ground_m_per_rad: ground,
        impact_span_s: hmcvt_sim::SimOptions::for_transmission(&t).impact_span_s,
    };
    let m = measure(&tr, &opts).map_err(|(place, msg)| match place {
        Place::File => input(format!("{origin}: {msg}")),
        Place::FromS => input(format!("--from-s {}: {msg}", opts.from_s.unwrap_or(0.0))),
    })?;
    let source = |given: Option<f64>| match given {
        Some(_) => "given".to_string(),
        None => format!("mean of the last {} samples", m.stable_samples),
    };
    let report = IndicesReport {
        schema_version: SCHEMA_VERSION,
        kind: "indices".into(),
        trace: origin,
        rows: tr.t_s.len(),
        resampled: m.resampled,
        dt_s: m.dt_s,
        samples: m.samples,
        window_start_s: m.window_start_s,
        impact_span_s: opts.impact_span_s,
        stable_speed_source: source(a.stable_speed_rpm),
        stable_torque_source: source(a.stable_torque_nm),
        hm_ratio: m.hm_ratio,
        ground_m_per_rad: ground,
        indices: IndexFigures::from(&m.indices),
    };
    Ok(match a.format {
        ReportFormat::Json => serde_json::to_string_pretty(&report)? + "\n",
        ReportFormat::Table => render(&report, Style::Terminal),
    })
}

/// The heading lines, then the indices.
pub fn render(r: &IndicesReport, st: Style) -> String {
    let grid = if r.resampled {
        format!(
            "not uniformly sampled: interpolated onto the simulator's {} ms grid",
            r.dt_s * 1e3
        )
    } else {
        format!("uniformly sampled every {:.4} ms", r.dt_s * 1e3)
    };
    let mut out = st.heading(&format!(
        "{}: {} rows, {}; {} samples; window from {:.3} s",
        r.trace, r.rows, grid, r.samples, r.window_start_s
    ));
    out.push_str(&st.heading(&format!(
        "n̄: {}; T̄: {}; output/HM shaft ratio {:.5}",
        r.stable_speed_source, r.stable_torque_source, r.hm_ratio
    )));
    out.push_str(&indices_report::render(&r.indices, st));
    out
}
