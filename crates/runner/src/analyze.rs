//! `hmcvt analyze`: range analysis, ANOVA and balance of a response table.

use hmcvt_doe::anova::{AnovaOptions, Pooling, anova};
use hmcvt_doe::balance::STUDY_WEIGHTS;
use hmcvt_doe::{
    Column, Factor, Goal, OrthogonalArray, RangeAnalysis, RangeOptions, Reduction, Role,
    WeightedIndex, comprehensive_balance, range_analysis, switching_sequence,
};

use crate::cli::{AnalyzeArgs, PoolingArg, ReductionArg};
use crate::error::input;
use crate::json_input::cell;
use crate::published::{self, Computed};
use crate::report::*;
use crate::responses::{self, Responses};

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
    /// Times of the levels of each factor (in factor order), for the sequence.
    pub level_times: Option<Vec<Vec<f64>>>,
    /// Range options shared by every index (the goal is set per index).
    pub options: RangeOptions,
    /// ANOVA pooling.
    pub pooling: Pooling,
    /// Published figures and the file they came from.
    pub published: Option<(published::Published, String)>,
}

impl Request {
    /// Parses the command-line arguments and reads the files.
    pub fn from_args(args: &AnalyzeArgs) -> anyhow::Result<Self> {
        let array =
            hmcvt_doe::catalog::named(&args.array).map_err(|e| input(format!("--array: {e}")))?;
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
        let columns = hmcvt_doe::assign::assign_in_order(&array, &factors, &blanks)
            .map_err(|e| input(format!("--factors/--blank: {e}")))?;
        let responses = responses::read_csv(&args.responses)?;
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
        let pooling = match args.pooling {
            PoolingArg::None => Pooling::None,
            PoolingArg::BelowErrorMs => Pooling::BelowErrorMeanSquare,
            PoolingArg::SmallestHalf => Pooling::SmallestUntilHalf,
        };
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
            level_times,
            options,
            pooling,
            published,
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
        return Ok(if names.len() == STUDY_WEIGHTS.len() {
            STUDY_WEIGHTS.to_vec()
        } else {
            vec![1.0; names.len()]
        });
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
        if array.level_count(c.index) != times.len() {
            return Err(input(format!(
                "--level-times: {} times, but factor {} has {} levels",
                times.len(),
                c.label,
                array.level_count(c.index)
            )));
        }
    }
    Ok(times)
}

/// Runs the analysis and builds the report.
pub fn run(req: &Request) -> anyhow::Result<AnalyzeReport> {
    run_from(req, None)
}

/// [`run`] on responses read from the file `origin`: an index whose numbers
/// cannot be analysed is named as that file's column.
pub fn run_from(req: &Request, origin: Option<&str>) -> anyhow::Result<AnalyzeReport> {
    let place = |name: &str| match origin {
        Some(o) => format!("{o}: column \"{}\"", cell(name)),
        None => format!("index {}", cell(name)),
    };
    let mut analyses = Vec::with_capacity(req.goals.len());
    let mut indices = Vec::with_capacity(req.goals.len());
    for (i, name) in req.responses.names.iter().enumerate() {
        let y = &req.responses.values[i];
        let options = RangeOptions {
            goal: req.goals[i],
            ..req.options
        };
        let a = range_analysis(&req.array, &req.columns, y, &options)
            .map_err(|e| input(format!("{}: {e}", place(name))))?;
        let v = anova(
            &req.array,
            &req.columns,
            y,
            &AnovaOptions {
                pooling: req.pooling,
            },
        )
        .map_err(|e| input(format!("{}: {e}", place(name))))?;
        indices.push(index_report(name, req.weights[i], y, &a, &v));
        analyses.push(a);
    }
    let factors = analyses
        .first()
        .map(Factor::of_analysis)
        .unwrap_or_default();
    let weighted: Vec<WeightedIndex> = req
        .responses
        .names
        .iter()
        .zip(&req.weights)
        .zip(&analyses)
        .map(|((n, &w), a)| WeightedIndex::from_analysis(n.clone(), w, a))
        .collect();
    let balance =
        comprehensive_balance(&factors, &weighted).map_err(|e| input(format!("balance: {e}")))?;
    let (times, ordered_by): (Vec<Vec<f64>>, &str) = match &req.level_times {
        Some(t) => (t.clone(), "level_times"),
        None => (
            factors
                .iter()
                .map(|f| (1..=f.levels).map(|l| l as f64).collect())
                .collect(),
            "level_numbers",
        ),
    };
    let sequence =
        switching_sequence(&balance, &times).map_err(|e| input(format!("sequence: {e}")))?;

    let comparison = match &req.published {
        None => None,
        Some((p, origin)) => {
            let rounded: Vec<RangeAnalysis> = req
                .responses
                .names
                .iter()
                .enumerate()
                .map(|(i, _)| {
                    let o = RangeOptions {
                        goal: req.goals[i],
                        round_k: Some(p.decimals),
                        ..req.options
                    };
                    range_analysis(&req.array, &req.columns, &req.responses.values[i], &o)
                })
                .collect::<Result<_, _>>()
                .map_err(|e| input(format!("{origin}: {e}")))?;
            let computed: Vec<Computed> = req
                .responses
                .names
                .iter()
                .zip(analyses.iter().zip(&rounded))
                .map(|(name, (a, r))| Computed {
                    name,
                    this_mode: a,
                    rounded: r,
                })
                .collect();
            Some(published::compare(p, origin, &computed)?)
        }
    };

    Ok(AnalyzeReport {
        schema_version: SCHEMA_VERSION,
        kind: "analyze".into(),
        array: ArrayRef {
            name: req.array.name().into(),
            runs: req.array.runs(),
            columns: req.array.columns(),
        },
        columns: req
            .columns
            .iter()
            .map(|c| ColumnRef {
                label: c.label.clone(),
                name: c.name.clone(),
                role: role(c.role),
                column: c.index + 1,
                levels: req.array.level_count(c.index),
                level_times: req.level_times.as_ref().and_then(|t| {
                    let f = req
                        .columns
                        .iter()
                        .filter(|d| d.role == Role::Factor)
                        .position(|d| d.label == c.label)?;
                    t.get(f).cloned()
                }),
            })
            .collect(),
        runs: (0..req.array.runs())
            .map(|r| RunRef {
                run: r + 1,
                levels: req
                    .columns
                    .iter()
                    .map(|c| req.array.level(r, c.index) + 1)
                    .collect(),
            })
            .collect(),
        options: OptionsRef {
            round_k: req.options.round_k,
            reduction: match req.options.reduction {
                Reduction::HalfOfLargest => "half_of_largest".into(),
                Reduction::AboveBlank => "above_blank".into(),
            },
            pooling: req.pooling.as_str().into(),
        },
        indices,
        balance: BalanceReport {
            notation: balance.notation(),
            choices: balance
                .choices
                .iter()
                .map(|c| ChoiceRef {
                    label: c.label.clone(),
                    name: c.name.clone(),
                    level: c.level,
                    reduced_votes: c.reduced_votes.clone(),
                    full_votes: c.full_votes.clone(),
                    voters: c.voters.clone(),
                    decided: serde_json::to_value(c.decided)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_string))
                        .unwrap_or_default(),
                })
                .collect(),
        },
        sequence: SequenceReport {
            notation: sequence.notation(),
            ordered_by: ordered_by.into(),
            steps: sequence
                .steps
                .iter()
                .map(|s| StepRef {
                    time: s.time,
                    factors: s.factors.clone(),
                })
                .collect(),
        },
        comparison,
    })
}

fn role(r: Role) -> String {
    match r {
        Role::Factor => "factor".into(),
        Role::Blank => "blank".into(),
    }
}

fn index_report(
    name: &str,
    weight: f64,
    y: &[f64],
    a: &RangeAnalysis,
    v: &hmcvt_doe::anova::Anova,
) -> IndexReport {
    let entries = |s: &hmcvt_doe::Scheme| {
        s.entries
            .iter()
            .map(|e| SchemeEntryRef {
                label: e.label.clone(),
                levels: e.levels.clone(),
                r: e.r,
                rank: e.rank,
            })
            .collect()
    };
    IndexReport {
        name: name.into(),
        goal: a.options.goal.as_str().into(),
        target: match a.options.goal {
            Goal::NominalIsBest { target } => Some(target),
            _ => None,
        },
        weight,
        responses: y.to_vec(),
        mean: a.mean,
        columns: a
            .columns
            .iter()
            .map(|c| ColumnStats {
                label: c.label.clone(),
                name: c.name.clone(),
                role: role(c.role),
                sums: c.sums.clone(),
                k: c.k.clone(),
                r: c.r,
                best_levels: c.best_levels.clone(),
            })
            .collect(),
        scheme: a.scheme.notation(),
        scheme_entries: entries(&a.scheme),
        reduced_scheme: a.reduced_scheme.notation(),
        reduced_scheme_entries: entries(&a.reduced_scheme),
        interval_all: [a.interval_all.lo, a.interval_all.hi],
        interval_reduced: [a.interval_reduced.lo, a.interval_reduced.hi],
        interval_scheme: [a.interval_scheme.lo, a.interval_scheme.hi],
        anova: AnovaReport {
            rows: v
                .rows
                .iter()
                .map(|r| AnovaRowRef {
                    label: r.label.clone(),
                    role: role(r.role),
                    ss: r.ss,
                    df: r.df,
                    ms: r.ms,
                    f: r.f,
                    p: r.p,
                    contribution_percent: r.contribution_percent,
                    pure_contribution_percent: r.pure_contribution_percent,
                    pooled: r.pooled,
                })
                .collect(),
            error: v.error.as_ref().map(|e| AnovaErrorRef {
                ss: e.ss,
                df: e.df,
                ms: e.ms,
                sources: e.sources.iter().map(|s| s.label.clone()).collect(),
            }),
            total_ss: v.total.ss,
            total_df: v.total.df,
            notes: v.notes.clone(),
        },
    }
}
