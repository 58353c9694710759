//! The arguments of `hmcvt analyze`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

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

impl PoolingArg {
    /// The library's rule.
    pub fn pooling(self) -> hmcvt_doe::Pooling {
        match self {
            PoolingArg::None => hmcvt_doe::Pooling::None,
            PoolingArg::BelowErrorMs => hmcvt_doe::Pooling::BelowErrorMeanSquare,
            PoolingArg::SmallestHalf => hmcvt_doe::Pooling::SmallestUntilHalf,
        }
    }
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
    /// The 1-based column of some factors, e.g. "A=2,B=3" (the others take
    /// the lowest free columns); see docs/taguchi.md.
    #[arg(long)]
    pub columns: Option<String>,
    /// Interactions whose columns are reserved and analysed, e.g. "A×B,AxC".
    #[arg(long)]
    pub interactions: Option<String>,
    /// S/N formula of replicated indices (columns I.1, I.2, …), e.g.
    /// "I=nominal_is_best_variance"; default: the one of the index's goal.
    #[arg(long)]
    pub sn: Option<String>,
    /// Confirmation observations at the balanced levels, e.g. "I=1.2,1.3;II=4";
    /// each is judged against Taguchi's confidence interval.
    #[arg(long)]
    pub confirm: Option<String>,
    /// Write the interaction plot (`interactions.svg`) and the S/N main
    /// effects (`sn-effects.svg`), when there are any, into this directory.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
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
    /// ANOVA pooling rule (default: none; the report header says which).
    #[arg(long, value_enum)]
    pub pooling: Option<PoolingArg>,
    /// Published figures to compare with (JSON, see docs/published.md).
    #[arg(long)]
    pub published: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = AnalyzeFormat::Table)]
    pub format: AnalyzeFormat,
}

/// Output format of `hmcvt analyze`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AnalyzeFormat {
    Table,
    Json,
    /// The response tables (level means, delta, rank per index) as CSV.
    Csv,
}
