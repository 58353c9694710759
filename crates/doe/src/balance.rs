//! Comprehensive balance of several indices and the switching sequence.
//!
//! When the indices disagree on a factor's best level, the study weighs them
//! (III = IV > II > I). Here every index has a weight; the default weights of
//! the study's four indices are 1, 2, 3, 3 ([`STUDY_WEIGHTS`]).
//!
//! # Rule
//!
//! 1. Each index votes, with its weight, for the best level of every factor
//!    of its *reduced* scheme. A factor whose best levels tie (`D2(3)`) splits
//!    the vote equally between them.
//! 2. A factor takes the level with the largest vote.
//! 3. Tie between levels: the votes of the *full* schemes (same weights)
//!    decide among the tied levels; if they tie too, the lowest level wins
//!    (for switching times: the earliest).
//! 4. Fallback for a factor that no reduced scheme contains: the full-scheme
//!    votes decide, then the lowest level. The choice records which rule
//!    decided it ([`Decided`]).
//!
//! # Sequence
//!
//! Given the time of every level of every factor, the chosen levels order the
//! factors by time; factors at the same time (within 1e-9 s) are joined:
//! `C2, C8 → C4 → C5`. Inside a group factors keep column order.

use crate::assign::Role;
use crate::error::{DoeError, Result};
use crate::range::{RangeAnalysis, Scheme};

/// The study's weights of its indices I, II, III, IV.
pub const STUDY_WEIGHTS: [f64; 4] = [1.0, 2.0, 3.0, 3.0];

/// A factor's best levels as one scheme states them: what an index votes for.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Vote {
    /// The factor's label.
    pub label: String,
    /// Its best levels, 1-based (several when the scheme shows a level tie).
    pub levels: Vec<usize>,
}

impl Scheme {
    /// The scheme's votes, in scheme order.
    pub fn votes(&self) -> Vec<Vote> {
        self.entries
            .iter()
            .map(|e| Vote {
                label: e.label.clone(),
                levels: e.levels.clone(),
            })
            .collect()
    }
}

/// Parses a scheme in the study's notation, `A1C3B1D2`, `B3C2(C2B3)A3` or
/// `A3B3C3D2(3)`, into its votes. Labels are runs of letters, levels runs of
/// digits; a parenthesised group of factors must repeat the tied factors just
/// before it (in any order) and adds nothing.
pub fn parse_scheme(notation: &str) -> Result<Vec<Vote>> {
    let bad = |why: &str| DoeError::Invalid(format!("scheme \"{notation}\": {why}"));
    let chars: Vec<char> = notation.chars().filter(|c| !c.is_whitespace()).collect();
    let mut votes: Vec<Vote> = Vec::new();
    let mut i = 0;
    let read_entry = |i: &mut usize| -> Result<Vote> {
        let start = *i;
        while *i < chars.len() && chars[*i].is_alphabetic() {
            *i += 1;
        }
        let label: String = chars[start..*i].iter().collect();
        let lstart = *i;
        while *i < chars.len() && chars[*i].is_ascii_digit() {
            *i += 1;
        }
        let digits: String = chars[lstart..*i].iter().collect();
        if label.is_empty() || digits.is_empty() {
            return Err(bad("expected a factor label followed by its level"));
        }
        let mut levels = vec![
            digits
                .parse::<usize>()
                .map_err(|_| bad("level too large"))?,
        ];
        if *i < chars.len()
            && chars[*i] == '('
            && chars.get(*i + 1).is_some_and(char::is_ascii_digit)
        {
            let close = chars[*i..]
                .iter()
                .position(|&c| c == ')')
                .ok_or_else(|| bad("unclosed parenthesis"))?;
            let inner: String = chars[*i + 1..*i + close].iter().collect();
            for part in inner.split(',') {
                levels.push(part.parse::<usize>().map_err(|_| bad("bad tied level"))?);
            }
            *i += close + 1;
        }
        if levels.contains(&0) {
            return Err(bad("levels are 1-based"));
        }
        Ok(Vote { label, levels })
    };
    while i < chars.len() {
        if chars[i] == '(' {
            let close = chars[i..]
                .iter()
                .position(|&c| c == ')')
                .ok_or_else(|| bad("unclosed parenthesis"))?;
            let inner: String = chars[i + 1..i + close].iter().collect();
            let group = parse_scheme(&inner)?;
            let j = group.len();
            if j == 0 || j > votes.len() {
                return Err(bad("a tie group must repeat the factors before it"));
            }
            let tail = &votes[votes.len() - j..];
            let mut a: Vec<&Vote> = tail.iter().collect();
            let mut b: Vec<&Vote> = group.iter().collect();
            a.sort_by(|x, y| x.label.cmp(&y.label));
            b.sort_by(|x, y| x.label.cmp(&y.label));
            if a != b {
                return Err(bad("a tie group must repeat the factors before it"));
            }
            i += close + 1;
        } else {
            let v = read_entry(&mut i)?;
            if votes.iter().any(|w| w.label == v.label) {
                return Err(bad(&format!("factor {} appears twice", v.label)));
            }
            votes.push(v);
        }
    }
    Ok(votes)
}

/// One index entering the balance: its weight and the votes of its full and
/// reduced schemes.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedIndex {
    /// The index's name, e.g. `I`.
    pub name: String,
    /// Its weight (≥ 0).
    pub weight: f64,
    /// Votes of its full scheme.
    pub scheme: Vec<Vote>,
    /// Votes of its reduced scheme.
    pub reduced: Vec<Vote>,
}

impl WeightedIndex {
    /// The index as a range analysis found it.
    pub fn from_analysis(name: impl Into<String>, weight: f64, analysis: &RangeAnalysis) -> Self {
        Self {
            name: name.into(),
            weight,
            scheme: analysis.scheme.votes(),
            reduced: analysis.reduced_scheme.votes(),
        }
    }
}

/// A factor to balance: label, name and level count.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Factor {
    /// Label used in schemes.
    pub label: String,
    /// Descriptive name used in sequences.
    pub name: String,
    /// Number of levels.
    pub levels: usize,
}

impl Factor {
    /// The factors of a range analysis, in column order (blanks left out).
    pub fn of_analysis(analysis: &RangeAnalysis) -> Vec<Factor> {
        analysis
            .columns
            .iter()
            .filter(|c| c.role == Role::Factor)
            .map(|c| Factor {
                label: c.label.clone(),
                name: c.name.clone(),
                levels: c.k.len(),
            })
            .collect()
    }
}

/// Which rule decided a factor's level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Decided {
    /// The reduced-scheme votes alone.
    ReducedVotes,
    /// Reduced votes tied; the full-scheme votes decided.
    FullSchemeTieBreak,
    /// No reduced scheme held the factor; the full-scheme votes decided.
    FullSchemeFallback,
    /// Nothing decided; the lowest level was taken.
    LowestLevel,
}

/// The chosen level of one factor.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FactorChoice {
    /// The factor's label.
    pub label: String,
    /// The factor's name.
    pub name: String,
    /// Chosen level, 1-based.
    pub level: usize,
    /// Weighted reduced-scheme votes per level (index 0 = level 1).
    pub reduced_votes: Vec<f64>,
    /// Weighted full-scheme votes per level.
    pub full_votes: Vec<f64>,
    /// The indices whose reduced scheme voted for the chosen level.
    pub voters: Vec<String>,
    /// Which rule decided.
    pub decided: Decided,
}

/// The comprehensive balance: one level per factor.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Balance {
    /// The weights used, by index name.
    pub weights: Vec<(String, f64)>,
    /// One choice per factor, in the order the factors were given.
    pub choices: Vec<FactorChoice>,
}

impl Balance {
    /// The choices in the study's notation, in factor order, e.g. `A3B3C2`.
    pub fn notation(&self) -> String {
        self.choices
            .iter()
            .map(|c| format!("{}{}", c.label, c.level))
            .collect()
    }
}

/// Balances the indices over `factors`.
pub fn comprehensive_balance(factors: &[Factor], indices: &[WeightedIndex]) -> Result<Balance> {
    if indices.is_empty() {
        return Err(DoeError::Invalid(
            "the balance needs at least one index".into(),
        ));
    }
    for ix in indices {
        if !(ix.weight.is_finite() && ix.weight >= 0.0) {
            return Err(DoeError::Invalid(format!(
                "weight of index {} must be a finite number ≥ 0",
                ix.name
            )));
        }
        for v in ix.scheme.iter().chain(&ix.reduced) {
            let f = factors.iter().find(|f| f.label == v.label).ok_or_else(|| {
                DoeError::Invalid(format!("index {}: unknown factor {}", ix.name, v.label))
            })?;
            if let Some(&l) = v.levels.iter().find(|&&l| l == 0 || l > f.levels) {
                return Err(DoeError::Invalid(format!(
                    "index {}: factor {} has no level {l}",
                    ix.name, v.label
                )));
            }
        }
    }
    // Votes are sums of weights: each must stay finite.
    if !indices.iter().map(|ix| ix.weight).sum::<f64>().is_finite() {
        return Err(DoeError::Invalid(
            "the weights are too large: their sum overflows".into(),
        ));
    }
    let mut choices = Vec::with_capacity(factors.len());
    for f in factors {
        let s = f.levels;
        let mut reduced = vec![0.0; s];
        let mut full = vec![0.0; s];
        let mut voters_per_level: Vec<Vec<String>> = vec![Vec::new(); s];
        let mut in_reduced = false;
        for ix in indices {
            if let Some(v) = ix.reduced.iter().find(|v| v.label == f.label) {
                in_reduced = true;
                for &l in &v.levels {
                    reduced[l - 1] += ix.weight / v.levels.len() as f64;
                    voters_per_level[l - 1].push(ix.name.clone());
                }
            }
            if let Some(v) = ix.scheme.iter().find(|v| v.label == f.label) {
                for &l in &v.levels {
                    full[l - 1] += ix.weight / v.levels.len() as f64;
                }
            }
        }
        let all: Vec<usize> = (0..s).collect();
        // The sets are never empty for finite votes; the fallback to the
        // lowest level only keeps this function total.
        let first = |set: &[usize]| set.first().copied().unwrap_or(0);
        let (level, decided) = if in_reduced {
            let top = argmax_set(&reduced, &all);
            if top.len() == 1 {
                (top[0], Decided::ReducedVotes)
            } else {
                let by_full = argmax_set(&full, &top);
                if by_full.len() == 1 {
                    (by_full[0], Decided::FullSchemeTieBreak)
                } else {
                    (first(&by_full), Decided::LowestLevel)
                }
            }
        } else {
            let by_full = argmax_set(&full, &all);
            if by_full.len() == 1 && full[by_full[0]] > 0.0 {
                (by_full[0], Decided::FullSchemeFallback)
            } else {
                (first(&by_full), Decided::LowestLevel)
            }
        };
        choices.push(FactorChoice {
            label: f.label.clone(),
            name: f.name.clone(),
            level: level + 1,
            reduced_votes: reduced,
            full_votes: full,
            voters: voters_per_level[level].clone(),
            decided,
        });
    }
    Ok(Balance {
        weights: indices.iter().map(|i| (i.name.clone(), i.weight)).collect(),
        choices,
    })
}

/// The levels among `candidates` with the largest vote (ties within 1e-12),
/// lowest first.
fn argmax_set(votes: &[f64], candidates: &[usize]) -> Vec<usize> {
    let best = candidates
        .iter()
        .map(|&l| votes[l])
        .fold(f64::NEG_INFINITY, f64::max);
    candidates
        .iter()
        .copied()
        .filter(|&l| best - votes[l] <= 1e-12)
        .collect()
}

/// A switching sequence: groups of factors in time order.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sequence {
    /// Each step: its time and the names of the factors switching then.
    pub steps: Vec<SequenceStep>,
}

/// Factors switching at one time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SequenceStep {
    /// The time, in the unit of the level times (s for clutch commands).
    pub time: f64,
    /// Names of the factors, in column order.
    pub factors: Vec<String>,
}

impl Sequence {
    /// The sequence as the study writes it: `C2, C8 → C4 → C5`.
    pub fn notation(&self) -> String {
        self.steps
            .iter()
            .map(|s| s.factors.join(", "))
            .collect::<Vec<_>>()
            .join(" → ")
    }
}

impl std::fmt::Display for Sequence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.notation())
    }
}

/// Orders the balance's choices by time. `level_times[i]` gives the time of
/// each level of the `i`-th factor of `balance.choices`.
pub fn switching_sequence(balance: &Balance, level_times: &[Vec<f64>]) -> Result<Sequence> {
    if level_times.len() != balance.choices.len() {
        return Err(DoeError::Invalid(format!(
            "{} factors but level times for {}",
            balance.choices.len(),
            level_times.len()
        )));
    }
    let mut timed: Vec<(f64, usize)> = Vec::with_capacity(level_times.len());
    for (i, (c, times)) in balance.choices.iter().zip(level_times).enumerate() {
        let t = *times.get(c.level - 1).ok_or_else(|| {
            DoeError::Invalid(format!(
                "factor {} has no time for level {}",
                c.label, c.level
            ))
        })?;
        if !t.is_finite() {
            return Err(DoeError::Invalid(format!(
                "factor {}: level time is not finite",
                c.label
            )));
        }
        timed.push((t, i));
    }
    timed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut steps: Vec<SequenceStep> = Vec::new();
    for (t, i) in timed {
        let name = balance.choices[i].name.clone();
        match steps.last_mut() {
            Some(s) if (t - s.time).abs() <= 1e-9 => s.factors.push(name),
            _ => steps.push(SequenceStep {
                time: t,
                factors: vec![name],
            }),
        }
    }
    Ok(Sequence { steps })
}
