//! The request of `hmcvt analyze`: its arguments parsed and its files read.

use hmcvt_doe::anova::Pooling;
use hmcvt_doe::{Column, Goal, OrthogonalArray, RangeOptions, Reduction, Role};

use crate::contract::analyze::SettingSource;
use crate::error::input;
use crate::input::published;
use crate::input::responses::{self, Responses};

use super::args::{AnalyzeArgs, PoolingArg, ReductionArg};

/// Everything `analyze` needs, parsed and checked.
pub struct Request {
    /// The array.
    pub array: OrthogonalArray,
    /// The column assignment.
    pub columns: Vec<Column>,
    /// The responses.
    pub responses: Responses,
    /// Goal per index.
    pub goals: Vec<Goal>,
    /// Weight per index.
    pub weights: Vec<f64>,
    /// Who set the goals and the weights (printed in every report header).
    pub sources: Sources,
    /// Times of the levels of each factor (in factor order), for the sequence.
    pub level_times: Option<Vec<Vec<f64>>>,
    /// Range options shared by every index (the goal is set per index).
    pub options: RangeOptions,
    /// ANOVA pooling.
    pub pooling: Pooling,
    /// Published figures and the file they came from.
    pub published: Option<(published::Published, String)>,
    /// The interactions asked for, with their columns.
    pub interactions: Vec<hmcvt_doe::Interaction>,
    /// Per index: its replicates, when the responses hold them (the index's
    /// values are then the per-run means).
    pub replicates: Vec<Option<super::taguchi_args::Replicated>>,
    /// Per index: confirmation observations at the balanced levels.
    pub confirmations: Vec<Option<Vec<f64>>>,
}

/// Who set the goals and the weights of a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sources {
    /// The goals.
    pub goals: SettingSource,
    /// The weights.
    pub weights: SettingSource,
    /// The ANOVA pooling rule.
    pub pooling: SettingSource,
}

impl Sources {
    /// Goals and weights from a design file; its pooling rule from
    /// `pooling` (`--pooling`), else the design, else the default.
    pub fn design(design: Option<Pooling>, pooling: Option<Pooling>) -> Self {
        Self {
            goals: SettingSource::Design,
            weights: SettingSource::Design,
            pooling: match (pooling, design) {
                (Some(_), _) => SettingSource::CommandLine,
                (None, Some(_)) => SettingSource::Design,
                (None, None) => SettingSource::Default,
            },
        }
    }
}

impl Request {
    /// Parses the command-line arguments and reads the files.
    pub fn from_args(args: &AnalyzeArgs) -> anyhow::Result<Self> {
        let array =
            crate::input::array::named(&args.array).map_err(|e| input(format!("--array: {e}")))?;
        let factors = parse_factors(&args.factors)?;
        let blanks: Vec<String> = args
            .blank
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect();
        let wanted = factors.len() + blanks.len();
        if wanted > array.columns() {
            return Err(input(format!(
                "--factors/--blank: {} factors and {} blank columns, but {} has only {} columns",
                factors.len(),
                blanks.len(),
                array.name(),
                array.columns()
            )));
        }
        let (columns, interactions) = super::taguchi_args::assignment(
            &array,
            &factors,
            &blanks,
            args.columns.as_deref(),
            args.interactions.as_deref(),
        )?;
        let (responses, replicates) = super::taguchi_args::replicates(
            responses::read_csv(&args.responses)?,
            &args.responses.display().to_string(),
        )?;
        if responses.runs() != array.runs() {
            return Err(input(format!(
                "{}: {} data rows, but {} has {} runs (one row per run, in array order)",
                args.responses.display(),
                responses.runs(),
                array.name(),
                array.runs()
            )));
        }
        let goals = parse_goals(&args.goals, &responses.names)?;
        let weights = parse_weights(args.weights.as_deref(), &responses.names)?;
        let replicates = super::taguchi_args::sn_kinds(
            args.sn.as_deref(),
            &responses.names,
            &goals,
            replicates,
        )?;
        let confirmations =
            super::taguchi_args::confirmations(args.confirm.as_deref(), &responses.names)?;
        let level_times = match &args.level_times {
            None => None,
            Some(s) => {
                let t = parse_level_times(s, &array, &columns)?;
                let n = columns.iter().filter(|c| c.role == Role::Factor).count();
                Some(vec![t; n])
            }
        };
        if args.round_k.is_some_and(|d| d > 12) {
            return Err(input("--round-k: at most 12 decimals"));
        }
        let options = RangeOptions {
            goal: Goal::SmallerIsBetter,
            round_k: args.round_k,
            reduction: match args.reduction {
                ReductionArg::HalfOfLargest => Reduction::HalfOfLargest,
                ReductionArg::AboveBlank => Reduction::AboveBlank,
            },
        };
        if options.reduction == Reduction::AboveBlank && blanks.is_empty() {
            return Err(input(
                "--reduction above-blank: needs a blank column (--blank)",
            ));
        }
        let pooling = args.pooling.map_or(Pooling::None, PoolingArg::pooling);
        let published = match &args.published {
            None => None,
            Some(p) => Some((published::read(p)?, p.display().to_string())),
        };
        Ok(Self {
            array,
            columns,
            responses,
            goals,
            weights,
            sources: Sources {
                goals: if args.goals.trim().is_empty() {
                    SettingSource::Default
                } else {
                    SettingSource::CommandLine
                },
                weights: if args.weights.is_some() {
                    SettingSource::CommandLine
                } else {
                    SettingSource::Default
                },
                pooling: if args.pooling.is_some() {
                    SettingSource::CommandLine
                } else {
                    SettingSource::Default
                },
            },
            level_times,
            options,
            pooling,
            published,
            interactions,
            replicates,
            confirmations,
        })
    }
}

/// `"A=group 1,B=group 2"` → `[("A", "group 1"), …]`; a bare label names itself.
fn parse_factors(s: &str) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for (i, part) in s.split(',').enumerate() {
        let part = part.trim();
        let (label, name) = match part.split_once('=') {
            Some((l, n)) => (l.trim(), n.trim()),
            None => (part, part),
        };
        if label.is_empty() || !label.chars().all(char::is_alphabetic) {
            return Err(input(format!(
                "--factors: item {}: \"{part}\": a factor is LABEL=name with a label of letters, e.g. A=group 1",
                i + 1
            )));
        }
        if name.is_empty() {
            return Err(input(format!(
                "--factors: item {}: factor {label} has an empty name",
                i + 1
            )));
        }
        out.push((label.to_string(), name.to_string()));
    }
    Ok(out)
}

/// `"I=smaller,II=nominal:2.5"` → a goal per index.
fn parse_goals(s: &str, names: &[String]) -> anyhow::Result<Vec<Goal>> {
    let mut goals = vec![Goal::SmallerIsBetter; names.len()];
    for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (name, goal) = part.split_once('=').ok_or_else(|| {
            input(format!(
                "--goals: \"{part}\": expected INDEX=smaller|larger|nominal:TARGET"
            ))
        })?;
        let i = names.iter().position(|n| n == name.trim()).ok_or_else(|| {
            input(format!(
                "--goals: no index \"{}\" in the responses",
                name.trim()
            ))
        })?;
        goals[i] = match goal.trim() {
            "smaller" => Goal::SmallerIsBetter,
            "larger" => Goal::LargerIsBetter,
            g => match g.strip_prefix("nominal:").map(|t| t.trim().parse::<f64>()) {
                Some(Ok(target)) if target.is_finite() => Goal::NominalIsBest { target },
                _ => {
                    return Err(input(format!(
                        "--goals: \"{part}\": expected smaller, larger or nominal:TARGET"
                    )));
                }
            },
        };
    }
    Ok(goals)
}

/// Weights by name (`I=1,II=2`) or in order (`1,2,3,3`).
fn parse_weights(s: Option<&str>, names: &[String]) -> anyhow::Result<Vec<f64>> {
    let Some(s) = s else {
        // Equal, whatever the count: the study's 1, 2, 3, 3 are its own
        // choice (`--weights 1,2,3,3`), not a default.
        return Ok(vec![1.0; names.len()]);
    };
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let number = |t: &str| -> anyhow::Result<f64> {
        match t.parse::<f64>() {
            Ok(w) if w.is_finite() && w >= 0.0 => Ok(w),
            _ => Err(input(format!(
                "--weights: \"{t}\" is not a weight (a number ≥ 0)"
            ))),
        }
    };
    if parts.iter().all(|p| !p.contains('=')) {
        if parts.len() != names.len() {
            return Err(input(format!(
                "--weights: {} weights for {} indices",
                parts.len(),
                names.len()
            )));
        }
        let w: Vec<f64> = parts
            .iter()
            .map(|p| number(p))
            .collect::<anyhow::Result<_>>()?;
        return finite_sum(w);
    }
    let mut weights = vec![1.0; names.len()];
    for p in parts {
        let (name, w) = p
            .split_once('=')
            .ok_or_else(|| input(format!("--weights: \"{p}\": expected INDEX=WEIGHT")))?;
        let i = names.iter().position(|n| n == name.trim()).ok_or_else(|| {
            input(format!(
                "--weights: no index \"{}\" in the responses",
                name.trim()
            ))
        })?;
        weights[i] = number(w.trim())?;
    }
    finite_sum(weights)
}

/// The weights, if their sum (a vote count) is finite.
fn finite_sum(w: Vec<f64>) -> anyhow::Result<Vec<f64>> {
    if w.iter().sum::<f64>().is_finite() {
        Ok(w)
    } else {
        Err(input(
            "--weights: the weights are too large: their sum overflows",
        ))
    }
}

fn parse_level_times(
    s: &str,
    array: &OrthogonalArray,
    columns: &[Column],
) -> anyhow::Result<Vec<f64>> {
    let times: Vec<f64> = s
        .split(',')
        .map(|t| match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(input(format!(
                "--level-times: \"{}\" is not a time",
                t.trim()
            ))),
        })
        .collect::<anyhow::Result<_>>()?;
    for c in columns.iter().filter(|c| c.role == Role::Factor) {
        let levels = array.level_count(c.index).unwrap_or_default();
        if levels != times.len() {
            return Err(input(format!(
                "--level-times: {} times, but factor {} has {levels} levels",
                times.len(),
                c.label,
            )));
        }
    }
    Ok(times)
}
