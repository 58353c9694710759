//! The arguments of `hmcvt run`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RunFormat {
    Table,
    Json,
    Markdown,
    /// The runs table as CSV (RFC 4180, units in the header).
    Csv,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The design file.
    pub design: PathBuf,
    /// Parallel simulations (default: one per core). The output does not
    /// depend on it.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = RunFormat::Table)]
    pub format: RunFormat,
    /// Write the report to this file instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write each run's trace (CSV) and plot (SVG) into this directory.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Also write the report as one self-contained HTML page (tables and
    /// plots inlined; open it in a browser).
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
    /// Treatment of failed runs of an orthogonal array.
    #[arg(long, value_enum, default_value_t = Missing::Skip)]
    pub missing: Missing,
    /// ANOVA pooling rule, instead of the design's `pooling` (default:
    /// none; the report header says which).
    #[arg(long, value_enum)]
    pub pooling: Option<crate::commands::analyze::args::PoolingArg>,
    /// Run on this transmission file instead of the design's (e.g. a
    /// calibrated one, `designs/hmcvt-calibrated.json`).
    #[arg(long)]
    pub transmission: Option<PathBuf>,
}

/// What to do with a failed run of an orthogonal array (`--missing`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Missing {
    /// A failed run leaves the array unanalysed.
    #[default]
    Skip,
    /// Substitute the mean of the successful runs for a failed run.
    Mean,
}
