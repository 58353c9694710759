//! The Taguchi arguments of `hmcvt analyze`: `--columns` and
//! `--interactions` (the column assignment), replicate columns of the
//! responses file (`I.1, I.2, …`), `--sn` and `--confirm`.

use hmcvt_doe::assign::{AssignmentRequest, BlankRequest, FactorRequest, InteractionRequest};
use hmcvt_doe::{Column, Goal, Interaction, OrthogonalArray, SnKind};

use crate::error::input;
use crate::input::responses::Responses;

/// The replicates of one index.
#[derive(Debug, Clone, PartialEq)]
pub struct Replicated {
    /// The S/N formula.
    pub sn: hmcvt_doe::SnKind,
    /// `values[run]`: that run's replicates.
    pub values: Vec<Vec<f64>>,
}

/// A replicate table: `table[run]` holds that run's replicates.
type Table = Vec<Vec<f64>>;

/// The S/N formula that goes with a goal (what `--sn` overrides).
fn sn_of(goal: Goal) -> SnKind {
    match goal {
        Goal::SmallerIsBetter => SnKind::SmallerIsBetter,
        Goal::LargerIsBetter => SnKind::LargerIsBetter,
        Goal::NominalIsBest { .. } => SnKind::NominalIsBest,
    }
}

/// The columns of the factors and blanks: in order (columns 1, 2, 3, …)
/// without `--columns` and `--interactions`, otherwise by
/// [`hmcvt_doe::assign()`]: `--columns "A=2,B=3"` fixes columns (1-based),
/// the other factors take the lowest free columns with the level count of
/// the column they would take in order, around the interactions' columns.
pub(super) fn assignment(
    array: &OrthogonalArray,
    factors: &[(String, String)],
    blanks: &[String],
    columns: Option<&str>,
    interactions: Option<&str>,
) -> anyhow::Result<(Vec<Column>, Vec<Interaction>)> {
    if columns.is_none() && interactions.is_none() {
        let c = hmcvt_doe::assign::assign_in_order(array, factors, blanks)
            .map_err(|e| input(format!("--factors/--blank: {e}")))?;
        return Ok((c, Vec::new()));
    }
    let mut fixed: Vec<Option<usize>> = vec![None; factors.len()];
    for part in columns
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
    {
        let bad = || {
            input(format!(
                "--columns: \"{part}\": expected LABEL=COLUMN with a factor label and a column \
                 from 1 to {} of {}",
                array.columns(),
                array.name()
            ))
        };
        let (label, col) = part.split_once('=').ok_or_else(bad)?;
        let i = factors
            .iter()
            .position(|(l, _)| l == label.trim())
            .ok_or_else(bad)?;
        let c: usize = col.trim().parse().map_err(|_| bad())?;
        if c == 0 || c > array.columns() {
            return Err(bad());
        }
        fixed[i] = Some(c - 1);
    }
    let labels: Vec<&str> = factors.iter().map(|(l, _)| l.as_str()).collect();
    let interactions = interactions
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| {
            InteractionRequest::parse(t, &labels).map_err(|e| input(format!("--interactions: {e}")))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let request = AssignmentRequest {
        factors: factors
            .iter()
            .zip(&fixed)
            .enumerate()
            .map(|(i, ((label, name), &column))| {
                let levels = column
                    .or(Some(i))
                    .and_then(|c| array.level_count(c))
                    .unwrap_or(0);
                FactorRequest {
                    label: label.clone(),
                    name: name.clone(),
                    levels: levels.min(255) as u8,
                    column,
                }
            })
            .collect(),
        interactions,
        blanks: blanks
            .iter()
            .map(|b| BlankRequest::new(b.clone()))
            .collect(),
    };
    let a = hmcvt_doe::assign(array, &request)
        .map_err(|e| input(format!("--columns/--interactions: {e}")))?;
    Ok((a.columns, a.interactions))
}

/// Gathers replicate columns `NAME.1`, `NAME.2`, … (numbered from 1 without
/// gaps) into one index `NAME` whose values are the per-run means; other
/// columns stay as they are. Returns the responses and, per index, its
/// replicates.
pub(super) fn replicates(
    r: Responses,
    origin: &str,
) -> anyhow::Result<(Responses, Vec<Option<Table>>)> {
    let split = |n: &str| -> Option<(String, usize)> {
        let (base, k) = n.rsplit_once('.')?;
        let k: usize = k.parse().ok()?;
        (!base.is_empty() && k >= 1).then(|| (base.to_string(), k))
    };
    let mut names: Vec<String> = Vec::new();
    let mut groups: Vec<Vec<(usize, usize)>> = Vec::new();
    for (col, n) in r.names.iter().enumerate() {
        let (base, k) = split(n).map_or((n.clone(), 0), |(b, k)| (b, k));
        match names.iter().position(|m| *m == base) {
            Some(i) if k > 0 && groups[i].iter().all(|&(_, kk)| kk > 0) => groups[i].push((col, k)),
            Some(_) => {
                return Err(input(format!(
                    "{origin}: row 1: index \"{base}\" is both a column and replicate columns"
                )));
            }
            None => {
                names.push(base);
                groups.push(vec![(col, k)]);
            }
        }
    }
    let mut values = Vec::with_capacity(names.len());
    let mut reps = Vec::with_capacity(names.len());
    for (name, g) in names.iter().zip(&groups) {
        if g.len() == 1 && g[0].1 == 0 {
            values.push(r.values[g[0].0].clone());
            reps.push(None);
            continue;
        }
        let mut ks: Vec<usize> = g.iter().map(|&(_, k)| k).collect();
        ks.sort_unstable();
        if ks != (1..=ks.len()).collect::<Vec<_>>() {
            return Err(input(format!(
                "{origin}: row 1: the replicates of \"{name}\" are numbered {ks:?}; number them \
                 {name}.1, {name}.2, … without gaps"
            )));
        }
        let runs = r.runs();
        let table: Vec<Vec<f64>> = (0..runs)
            .map(|run| g.iter().map(|&(c, _)| r.values[c][run]).collect())
            .collect();
        let means =
            hmcvt_doe::run_means(&table).map_err(|e| input(format!("{origin}: {name}: {e}")))?;
        values.push(means);
        reps.push(Some(table));
    }
    Ok((Responses { names, values }, reps))
}

/// The S/N formula of each replicated index: `--sn "I=nominal_is_best_variance"`,
/// otherwise the one that goes with its goal.
pub(super) fn sn_kinds(
    s: Option<&str>,
    names: &[String],
    goals: &[Goal],
    replicates: Vec<Option<Table>>,
) -> anyhow::Result<Vec<Option<Replicated>>> {
    let mut kinds: Vec<SnKind> = goals.iter().map(|&g| sn_of(g)).collect();
    for part in s
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
    {
        let (name, kind) = part
            .split_once('=')
            .ok_or_else(|| input(format!("--sn: \"{part}\": expected INDEX=KIND")))?;
        let i = names.iter().position(|n| n == name.trim()).ok_or_else(|| {
            input(format!(
                "--sn: no index \"{}\" in the responses",
                name.trim()
            ))
        })?;
        if replicates[i].is_none() {
            return Err(input(format!(
                "--sn: index \"{}\" has no replicate columns ({0}.1, {0}.2, …)",
                names[i]
            )));
        }
        kinds[i] = kind
            .trim()
            .parse()
            .map_err(|e| input(format!("--sn: {e}")))?;
    }
    Ok(replicates
        .into_iter()
        .zip(kinds)
        .map(|(r, sn)| r.map(|values| Replicated { sn, values }))
        .collect())
}

/// `--confirm "I=1.2,1.3;II=4.5"`: confirmation observations per index at
/// the balanced levels.
pub(super) fn confirmations(
    s: Option<&str>,
    names: &[String],
) -> anyhow::Result<Vec<Option<Vec<f64>>>> {
    let mut out = vec![None; names.len()];
    for part in s
        .unwrap_or("")
        .split(';')
        .map(str::trim)
        .filter(|p| !p.is_empty())
    {
        let (name, vals) = part.split_once('=').ok_or_else(|| {
            input(format!(
                "--confirm: \"{part}\": expected INDEX=VALUE[,VALUE…]"
            ))
        })?;
        let i = names.iter().position(|n| n == name.trim()).ok_or_else(|| {
            input(format!(
                "--confirm: no index \"{}\" in the responses",
                name.trim()
            ))
        })?;
        let v: Vec<f64> = vals
            .split(',')
            .map(|t| match t.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(input(format!(
                    "--confirm: \"{}\" is not a number",
                    t.trim()
                ))),
            })
            .collect::<anyhow::Result<_>>()?;
        out[i] = Some(v);
    }
    Ok(out)
}
