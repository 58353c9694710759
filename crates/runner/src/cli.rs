//! The command line, as clap derive types.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Optimal clutch switching times for HMCVT shifts: orthogonal-array
/// experiments, range analysis, ANOVA and the comprehensive balance.
#[derive(Debug, Parser)]
#[command(name = "hmcvt", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List or print orthogonal arrays.
    #[command(subcommand_negates_reqs = true, args_conflicts_with_subcommands = true)]
    Array(ArrayArgs),
    /// Range analysis, ANOVA and comprehensive balance of measured or
    /// published responses.
    Analyze(AnalyzeArgs),
    /// Simulate every run of a design and analyse it.
    Run(RunArgs),
    /// Validate design files without running them.
    Check {
        /// Design files.
        #[arg(required = true)]
        designs: Vec<PathBuf>,
    },
    /// Run every shipped design from the embedded files and write the
    /// reports, with this model beside the study.
    Reproduce(ReproduceArgs),
    /// Simulate one shift with given clutch command times and print its
    /// shift-quality indices.
    Simulate(crate::simulate_cmd::SimulateArgs),
    /// Shift-quality indices of a measured (or simulated) trace, by the
    /// simulator's definitions.
    Indices(crate::indices_cmd::IndicesArgs),
    /// List the runs of a sweep file with their ids and the manifest hash.
    Plan(crate::sweep::cli::PlanArgs),
    /// Run a sweep, or one shard of it (resumable).
    Sweep(crate::sweep::cli::SweepArgs),
    /// Check a sweep's shard files and write its report.
    Merge(crate::sweep::cli::MergeArgs),
    /// Fit transmission parameters to published or measured figures
    /// (docs/calibrate.md).
    Calibrate(crate::calibrate::CalibrateArgs),
    /// Print a JSON Schema: design files and every report.
    Schema {
        /// Which document.
        #[arg(value_enum, default_value_t = SchemaKind::All)]
        what: SchemaKind,
    },
}

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Directory of the reports.
    #[arg(long, default_value = "reports")]
    pub out_dir: PathBuf,
    /// Parallel simulations (default: one per core). The reports do not
    /// depend on it.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Name every design as it runs and every file as it is written (on
    /// stderr).
    #[arg(long, short)]
    pub verbose: bool,
}

/// The documents `hmcvt schema` describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SchemaKind {
    /// All of them, one object keyed by kind.
    All,
    /// Design files (`designs/*.json` with `experiment`).
    Design,
    /// Continuous-run design files (`designs/*.json` with `continuous`).
    ContinuousDesign,
    /// The report of `hmcvt analyze --format json`.
    Analyze,
    /// The report of `hmcvt run --format json` and `reports/<design>.json`.
    Run,
    /// The report of a continuous run.
    Continuous,
    /// The report of `hmcvt simulate --format json`.
    Simulate,
    /// The report of `hmcvt indices --format json`.
    Indices,
    /// Sweep files (`designs/sweeps/*.json`).
    SweepFile,
    /// The report of `hmcvt merge` (`report.json` of a sweep directory).
    Sweep,
    /// Calibration files (`designs/calibration/*.json`).
    CalibrationFile,
    /// The report of `hmcvt calibrate` (`report.json` of its folder).
    Calibration,
}

#[derive(Debug, Args)]
pub struct ArrayArgs {
    #[command(subcommand)]
    pub list: Option<ArrayCommand>,
    /// The array to print, e.g. L9 or "L18(2^1 3^7)".
    #[arg(required = true)]
    pub name: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ArrayFormat::Table)]
    pub format: ArrayFormat,
}

#[derive(Debug, Subcommand)]
pub enum ArrayCommand {
    /// List every array the tool can build.
    List {
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
    /// The smallest array that holds the given factors.
    Choose {
        /// Level count of each factor, e.g. 3,3,3.
        #[arg(long)]
        levels: String,
        /// Blank columns to keep free for the error estimate.
        #[arg(long, default_value_t = 0)]
        blank: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ArrayFormat {
    Table,
    Json,
    Csv,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ListFormat {
    Table,
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    Table,
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReductionArg {
    /// Drop factors whose R is below half of the largest factor R.
    HalfOfLargest,
    /// Drop factors whose R does not exceed the blank column's R.
    AboveBlank,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PoolingArg {
    /// No pooling: error from blank and unassigned columns only.
    None,
    /// Pool every factor whose mean square is below the error mean square.
    BelowErrorMs,
    /// Pool the smallest factors until the error has half of the factor df.
    SmallestHalf,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Orthogonal array by name, e.g. L9.
    #[arg(long)]
    pub array: String,
    /// Factors in column order, `LABEL=name` separated by commas, e.g.
    /// "A=group 1,B=group 2,C=group 3".
    #[arg(long)]
    pub factors: String,
    /// Labels of blank columns, after the factors, e.g. D.
    #[arg(long, default_value = "")]
    pub blank: String,
    /// CSV of responses: a header of index names, one row per run in array
    /// order; an optional first column `test` or `run` numbers the runs.
    #[arg(long)]
    pub responses: PathBuf,
    /// Round K (and the mean) to N decimals before R and the intervals, as
    /// the study does.
    #[arg(long, value_name = "N")]
    pub round_k: Option<u32>,
    /// Goal per index, e.g. "I=smaller,II=larger,III=nominal:2.5"; indices
    /// not named are smaller-is-better.
    #[arg(long, default_value = "")]
    pub goals: String,
    /// Index weights for the comprehensive balance, "I=1,II=2" or "1,2,3,3"
    /// in index order. Default: the study's 1, 2, 3, 3 for four indices,
    /// otherwise equal weights.
    #[arg(long)]
    pub weights: Option<String>,
    /// Time of each level, e.g. "9.50,10.00,10.50" (s), for the switching
    /// sequence; without it the sequence is ordered by level number.
    #[arg(long)]
    pub level_times: Option<String>,
    /// The reduced-scheme rule.
    #[arg(long, value_enum, default_value_t = ReductionArg::HalfOfLargest)]
    pub reduction: ReductionArg,
    /// ANOVA pooling rule.
    #[arg(long, value_enum, default_value_t = PoolingArg::None)]
    pub pooling: PoolingArg,
    /// Published figures to compare with (JSON, see docs/published.md).
    #[arg(long)]
    pub published: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RunFormat {
    Table,
    Json,
    Markdown,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MissingArg {
    /// A failed run leaves the array unanalysed.
    Skip,
    /// Substitute the mean of the successful runs for a failed run.
    Mean,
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
    #[arg(long, value_enum, default_value_t = MissingArg::Skip)]
    pub missing: MissingArg,
    /// Run on this transmission file instead of the design's (e.g. a
    /// calibrated one, `designs/hmcvt-calibrated.json`).
    #[arg(long)]
    pub transmission: Option<PathBuf>,
}
