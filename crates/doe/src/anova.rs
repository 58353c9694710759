//! Analysis of variance (ANOVA) of one response over an orthogonal array.
//!
//! Range analysis (K/R) ranks the factors; ANOVA says how much of the
//! response's variation each factor explains and whether that is more than
//! the experiment's own noise. The study behind hmcvt reports ranges only;
//! this module adds the classical Taguchi ANOVA table so that a ranking can
//! be checked against an error estimate where one exists.
//!
//! # Formulas
//!
//! With `N` runs, responses `y_i` and grand mean `ȳ`:
//!
//! * total sum of squares `SS_T = Σ_i (y_i − ȳ)²`, with `N − 1` degrees of
//!   freedom;
//! * for an assigned column with `s` levels, level means `K_l` (mean of the
//!   response over the `n_l` runs at level `l`):
//!   `SS = Σ_l n_l·(K_l − ȳ)²`, which for a balanced column (`n_l = N/s`) is
//!   the textbook `SS = (N/s)·Σ_l (K_l − ȳ)²`; `df = s − 1`; `MS = SS/df`;
//! * the *unassigned residual* `SS_T − Σ SS_assigned` with
//!   `df = N − 1 − Σ df_assigned`: the columns of the array that hold nothing,
//!   plus whatever a non-saturated design leaves over. For a saturated design
//!   (every column assigned) it is zero up to rounding; a residual with
//!   `|residual| < 1e-9·SS_T` is treated as exactly zero;
//! * the error term `SS_e`, `df_e`, `MS_e = SS_e/df_e` collects the blank
//!   columns ([`Role::Blank`]), the unassigned residual and every pooled
//!   factor;
//! * for every factor that is not pooled, `F = MS/MS_e` and
//!   `p = P(F(df, df_e) > F)` from the Fisher–Snedecor distribution;
//! * percent contribution `ρ = SS/SS_T·100`, and, when an error exists, the
//!   *pure* contribution `ρ' = (SS − df·MS_e)/SS_T·100`, which takes away the
//!   part of a factor's sum of squares that noise alone would produce. `ρ'`
//!   is negative for a factor weaker than the error (a hint to pool it). The
//!   error's pure contribution is `(SS_e + Σ df_f·MS_e)/SS_T·100` over the
//!   factors that are not pooled, so the pure contributions of the factors and
//!   the error add up to 100 %.
//!
//! # Interactions
//!
//! Columns with [`Role::Interaction`] (see [`mod@crate::assign`]) are analysed
//! like factors, except that the columns of one interaction (same
//! [`Column::name`], the interaction's label `A×B`) form **one** term: its sum
//! of squares and degrees of freedom are the sums over its columns (a
//! three-level `A×B` occupies two columns and has 4 degrees of freedom). An
//! interaction is tested, pooled and given contributions exactly like a
//! factor; below, "factor" means factor or interaction.
//!
//! # When there is no error
//!
//! If every column of a saturated array holds a factor (the study's Table 9:
//! four factors in an L9, no blank column), `df_e = 0`: there is nothing to
//! test against. F and p are then `None` (never a division by zero or NaN)
//! and [`Anova::notes`] says so: pool the smallest factor (see [`Pooling`]) or
//! replicate the runs. Likewise, if the error sum of squares is zero (below
//! `1e-9·SS_T`), F and p are `None` with a note instead of an infinite F.
//!
//! # Pooling rules
//!
//! Pooling moves factors whose effect is indistinguishable from noise into
//! the error term, which gains their degrees of freedom. Pooled factors stay
//! in the table with [`AnovaRow::pooled`] set and no F, p or `ρ'`. The rule is
//! selected by [`Pooling`]:
//!
//! * [`Pooling::None`]: the error is the blank columns plus the unassigned
//!   residual, nothing else.
//! * [`Pooling::BelowErrorMeanSquare`] (Taguchi's rule): take the factor with
//!   the smallest mean square; if its MS is below the current error MS, pool
//!   it, recompute the error MS and repeat; stop at the first factor that is
//!   not below. Factors are pooled one at a time, so a factor is pooled only if
//!   it is weaker than the error *in force when its turn comes* (pooling all
//!   factors below the initial error MS at once can empty the table). If no
//!   error exists to start from, the factor with the smallest MS is pooled
//!   first to create one (a note says so), then the rule proceeds.
//! * [`Pooling::SmallestUntilHalf`] (Roy's "pool up to half the degrees of
//!   freedom"): take the factors in ascending order of SS and pool each while
//!   the error degrees of freedom after pooling stay at most half of the total
//!   degrees of freedom, `df_e + df_f ≤ (N − 1)/2`; stop at the first factor
//!   that would exceed it. For an L9 (8 df) the error grows to at most 4 df:
//!   with one blank column one factor is pooled, with none (Table 9) two.
//!
//! Ties (equal MS or SS) are broken by the order of the columns as given.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

use crate::array::OrthogonalArray;
use crate::assign::{Column, Role, check_assignment};
use crate::error::{DoeError, Result};

/// Relative size (of `SS_T`) below which a residual or error sum of squares
/// counts as zero.
pub(crate) const ZERO_TOLERANCE: f64 = 1e-9;

/// The note given when no error degrees of freedom exist.
pub const NO_ERROR_NOTE: &str = "no error degrees of freedom: every column holds a factor; \
                                 pool the smallest factor or replicate the runs";

/// Which factors are pooled into the error term. See the
/// [module documentation](self) for the exact rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schemars", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Pooling {
    /// No pooling: the error is the blank columns plus the unassigned residual.
    #[default]
    None,
    /// Taguchi's rule: pool, one at a time from the smallest, every factor
    /// whose mean square is below the current error mean square.
    BelowErrorMeanSquare,
    /// Roy's rule: pool the factors with the smallest sums of squares while
    /// the error degrees of freedom stay at most half of the total.
    SmallestUntilHalf,
}

impl Pooling {
    /// Every rule, in declaration order.
    pub const ALL: [Pooling; 3] = [
        Pooling::None,
        Pooling::BelowErrorMeanSquare,
        Pooling::SmallestUntilHalf,
    ];

    /// The serialized (snake_case) name, e.g. `below_error_mean_square`.
    pub fn as_str(self) -> &'static str {
        match self {
            Pooling::None => "none",
            Pooling::BelowErrorMeanSquare => "below_error_mean_square",
            Pooling::SmallestUntilHalf => "smallest_until_half",
        }
    }
}

impl std::fmt::Display for Pooling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Pooling {
    type Err = DoeError;

    fn from_str(s: &str) -> Result<Self> {
        Pooling::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| {
                DoeError::Invalid(format!(
                    "unknown pooling rule \"{s}\" (use none, below_error_mean_square or \
                 smallest_until_half)"
                ))
            })
    }
}

/// Options of [`anova`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct AnovaOptions {
    /// The pooling rule; [`Pooling::None`] by default.
    pub pooling: Pooling,
}

/// One term of the ANOVA table: a factor, a blank column, or an interaction
/// with all its columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnovaRow {
    /// Short label, e.g. `A`.
    pub label: String,
    /// Descriptive name, e.g. `group 1`.
    pub name: String,
    /// Factor or blank. Blank columns are always part of the error.
    pub role: Role,
    /// 0-based columns of the array (as in [`Column::index`]): one for a
    /// factor or blank, every column of an interaction (two in a three-level
    /// array).
    pub columns: Vec<usize>,
    /// Sum of squares `Σ_l n_l·(K_l − ȳ)²` (summed over an interaction's
    /// columns).
    pub ss: f64,
    /// Degrees of freedom, levels − 1 (summed over an interaction's columns:
    /// 4 for a three-level `A×B`).
    pub df: usize,
    /// Mean square `SS/df`.
    pub ms: f64,
    /// `MS/MS_e` for a factor that is not pooled, when an error with a
    /// nonzero mean square exists; `None` otherwise.
    pub f: Option<f64>,
    /// Upper-tail probability of `f` under `F(df, df_e)`; `None` with `f`.
    pub p: Option<f64>,
    /// `SS/SS_T·100`.
    pub contribution_percent: f64,
    /// `(SS − df·MS_e)/SS_T·100` for a factor that is not pooled, when an
    /// error exists; `None` for blanks, pooled factors and without error.
    pub pure_contribution_percent: Option<f64>,
    /// Whether this factor was pooled into the error (always `false` for a
    /// blank column, which is error by assignment).
    pub pooled: bool,
}

/// Where a part of the error term comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorSourceKind {
    /// A blank column.
    Blank,
    /// A factor pooled by the pooling rule.
    Pooled,
    /// The columns left unassigned and any other residual.
    Unassigned,
}

/// One contribution to the error term.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorSource {
    /// The column's label, or `unassigned` for the residual.
    pub label: String,
    /// Blank column, pooled factor or unassigned residual.
    pub kind: ErrorSourceKind,
    /// Its sum of squares.
    pub ss: f64,
    /// Its degrees of freedom.
    pub df: usize,
}

/// The error term of the table (present only when `df > 0`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorTerm {
    /// Error sum of squares `SS_e`.
    pub ss: f64,
    /// Error degrees of freedom `df_e` (at least 1).
    pub df: usize,
    /// Error mean square `MS_e = SS_e/df_e`.
    pub ms: f64,
    /// `SS_e/SS_T·100`.
    pub contribution_percent: f64,
    /// `(SS_e + Σ df_f·MS_e)/SS_T·100` over the factors not pooled.
    pub pure_contribution_percent: f64,
    /// What the error is made of, in column order, the residual last.
    pub sources: Vec<ErrorSource>,
}

/// The total row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnovaTotal {
    /// `SS_T = Σ (y − ȳ)²`.
    pub ss: f64,
    /// `N − 1`.
    pub df: usize,
}

/// The ANOVA table of one response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Anova {
    /// Name of the array, e.g. `L9`.
    pub array: String,
    /// Number of runs `N`.
    pub runs: usize,
    /// Grand mean `ȳ`.
    pub mean: f64,
    /// The pooling rule applied.
    pub pooling: Pooling,
    /// One row per assigned column, in the order given.
    pub rows: Vec<AnovaRow>,
    /// The error term, `None` when there are no error degrees of freedom.
    pub error: Option<ErrorTerm>,
    /// The total row.
    pub total: AnovaTotal,
    /// Human-readable remarks: missing error, pooled factors, degenerate data.
    pub notes: Vec<String>,
}

impl Anova {
    /// The row with this label.
    pub fn row(&self, label: &str) -> Option<&AnovaRow> {
        self.rows.iter().find(|r| r.label == label)
    }

    /// Labels of the pooled factors, in column order.
    pub fn pooled(&self) -> Vec<&str> {
        self.rows
            .iter()
            .filter(|r| r.pooled)
            .map(|r| r.label.as_str())
            .collect()
    }
}

/// Sum of squares of column `col`: `Σ_l n_l·(K_l − ȳ)²`.
fn column_ss(array: &OrthogonalArray, col: usize, response: &[f64], mean: f64) -> f64 {
    let s = array.count_at(col);
    let mut sums = vec![0.0; s];
    let mut counts = vec![0usize; s];
    for (run, &y) in response.iter().enumerate() {
        let l = array.level_at(run, col);
        sums[l] += y;
        counts[l] += 1;
    }
    sums.iter()
        .zip(&counts)
        .filter(|&(_, &n)| n > 0)
        .map(|(&sum, &n)| {
            let k = sum / n as f64;
            n as f64 * (k - mean) * (k - mean)
        })
        .sum()
}

/// Upper-tail probability of `f` under `F(d1, d2)`, `None` if undefined.
fn f_sf(f: f64, d1: usize, d2: usize) -> Option<f64> {
    let dist = FisherSnedecor::new(d1 as f64, d2 as f64).ok()?;
    let p = dist.sf(f);
    p.is_finite().then_some(p.clamp(0.0, 1.0))
}

/// Formats a number for notes.
fn num(x: f64) -> String {
    format!("{x:.4}")
}

/// ANOVA of `response` (one value per run, in run order) over `array` with
/// the given column assignment. See the [module documentation](self) for
/// the formulas, the error term and the pooling rules.
///
/// The steps, each a function of its own: check the inputs; the grand mean
/// and total sum of squares; one row per assigned column; the unassigned
/// residual; the error before pooling; pooling; the F ratios, p-values and
/// pure contributions with the error term.
///
/// # Errors
///
/// * the assignment is invalid ([`check_assignment`]);
/// * [`DoeError::ResponseCount`] if `response.len() != array.runs()`;
/// * [`DoeError::NonFiniteResponse`] (1-based run) for a NaN or infinite
///   response;
/// * [`DoeError::Invalid`] if the responses are so large that their sums of
///   squares overflow.
pub fn anova(
    array: &OrthogonalArray,
    columns: &[Column],
    response: &[f64],
    options: &AnovaOptions,
) -> Result<Anova> {
    check_inputs(array, columns, response)?;
    let mut notes = Vec::new();
    let totals = totals(response, &mut notes)?;
    let mut rows = column_rows(array, columns, response, &totals, &mut notes);
    let df_total = array.runs() - 1;
    let residual = residual(&rows, &totals, df_total, &mut notes);
    let mut error = initial_error(&rows, &residual);
    pool(&mut rows, options.pooling, &mut error, df_total, &mut notes);
    let error = finish(&mut rows, &error, &residual, &totals, &mut notes);
    Ok(Anova {
        array: array.name().to_string(),
        runs: array.runs(),
        mean: totals.mean,
        pooling: options.pooling,
        rows,
        error,
        total: AnovaTotal {
            ss: totals.ss,
            df: df_total,
        },
        notes,
    })
}

/// The assignment is valid and the responses are one finite value per run.
fn check_inputs(array: &OrthogonalArray, columns: &[Column], response: &[f64]) -> Result<()> {
    check_assignment(array, columns)?;
    if response.len() != array.runs() {
        return Err(DoeError::ResponseCount {
            runs: array.runs(),
            got: response.len(),
        });
    }
    if let Some(i) = response.iter().position(|y| !y.is_finite()) {
        return Err(DoeError::NonFiniteResponse { run: i + 1 });
    }
    Ok(())
}

/// Grand mean and total sum of squares of the responses.
struct Totals {
    mean: f64,
    /// `SS_T`; exactly zero for a constant response.
    ss: f64,
}

impl Totals {
    /// `ss/SS_T·100`, zero when the response does not vary.
    fn percent(&self, ss: f64) -> f64 {
        if self.ss > 0.0 {
            ss / self.ss * 100.0
        } else {
            0.0
        }
    }

    /// Sums of squares below this are zero.
    fn zero(&self) -> f64 {
        ZERO_TOLERANCE * self.ss
    }
}

/// Step 1: the grand mean and `SS_T` (errors on overflow; a note when the
/// response does not vary).
fn totals(response: &[f64], notes: &mut Vec<String>) -> Result<Totals> {
    let mean = response.iter().sum::<f64>() / response.len() as f64;
    if !mean.is_finite() {
        return Err(DoeError::Invalid(
            "the responses are too large: their sum overflows".to_string(),
        ));
    }
    let constant = response.iter().all(|&y| y == response[0]);
    let ss = if constant {
        0.0
    } else {
        response
            .iter()
            .map(|&y| (y - mean) * (y - mean))
            .sum::<f64>()
    };
    if !ss.is_finite() {
        return Err(DoeError::Invalid(
            "the responses are too large: their sum of squares overflows".to_string(),
        ));
    }
    if ss == 0.0 {
        notes.push(
            "the response does not vary: every sum of squares is zero and no F can be formed"
                .to_string(),
        );
    }
    Ok(Totals { mean, ss })
}

/// Step 2: one row per term with its SS, df and MS (F, p and pooling still
/// open): a row per factor and blank column, one per interaction gathering
/// its columns (by [`Column::name`]); a note for every unbalanced column.
fn column_rows(
    array: &OrthogonalArray,
    columns: &[Column],
    response: &[f64],
    totals: &Totals,
    notes: &mut Vec<String>,
) -> Vec<AnovaRow> {
    let mut rows: Vec<AnovaRow> = Vec::with_capacity(columns.len());
    for c in columns {
        let ss = if totals.ss > 0.0 {
            column_ss(array, c.index, response, totals.mean)
        } else {
            0.0
        };
        let df = array.count_at(c.index) - 1;
        let term = rows.iter_mut().find(|r| {
            c.role == Role::Interaction && r.role == Role::Interaction && r.label == c.name
        });
        match term {
            Some(row) => {
                row.ss += ss;
                row.df += df;
                row.ms = row.ss / row.df as f64;
                row.contribution_percent = totals.percent(row.ss);
                row.columns.push(c.index);
            }
            None => rows.push(AnovaRow {
                label: if c.role == Role::Interaction {
                    c.name.clone()
                } else {
                    c.label.clone()
                },
                name: c.name.clone(),
                role: c.role,
                columns: vec![c.index],
                ss,
                df,
                ms: ss / df as f64,
                f: None,
                p: None,
                contribution_percent: totals.percent(ss),
                pure_contribution_percent: None,
                pooled: false,
            }),
        }
        if !array.is_balanced(c.index) {
            notes.push(format!(
                "column {} ({}) is not balanced: its levels occur unequally often",
                c.index + 1,
                c.label
            ));
        }
    }
    rows
}

/// A sum of squares with its degrees of freedom.
#[derive(Debug, Clone, Copy)]
struct Part {
    ss: f64,
    df: usize,
}

impl Part {
    /// Adds a row's sum of squares and degrees of freedom.
    fn absorb(&mut self, row: &AnovaRow) {
        self.ss += row.ss;
        self.df += row.df;
    }

    /// `ss/df` (only called with `df > 0`).
    fn ms(&self) -> f64 {
        self.ss / self.df as f64
    }
}

/// Step 3: what the assigned columns leave of `SS_T` and of the `N − 1`
/// degrees of freedom, set to zero (with a note) when it is negative or has
/// no degrees of freedom to carry it.
fn residual(rows: &[AnovaRow], totals: &Totals, df_total: usize, notes: &mut Vec<String>) -> Part {
    let df_assigned: usize = rows.iter().map(|r| r.df).sum();
    let ss_assigned: f64 = rows.iter().map(|r| r.ss).sum();
    let mut ss = totals.ss - ss_assigned;
    if ss.abs() < totals.zero() {
        ss = 0.0;
    }
    let df = df_total.checked_sub(df_assigned).unwrap_or_else(|| {
        notes.push(format!(
            "the assigned columns have {df_assigned} degrees of freedom but the runs only \
             {df_total}: the columns cannot all be orthogonal"
        ));
        0
    });
    if ss < 0.0 || (df == 0 && ss > 0.0) {
        notes.push(format!(
            "the sums of squares of the assigned columns do not add up to the total (residual \
             {} with {df} degrees of freedom): the columns are not mutually orthogonal, \
             so the table is only indicative",
            num(ss)
        ));
        ss = 0.0;
    }
    Part { ss, df }
}

/// Step 4: the error before pooling, the blank columns plus the residual.
fn initial_error(rows: &[AnovaRow], residual: &Part) -> Part {
    let mut error = Part {
        ss: rows
            .iter()
            .filter(|r| r.role == Role::Blank)
            .map(|r| r.ss)
            .sum::<f64>(),
        df: rows
            .iter()
            .filter(|r| r.role == Role::Blank)
            .map(|r| r.df)
            .sum(),
    };
    if residual.df > 0 {
        error.ss += residual.ss;
        error.df += residual.df;
    }
    error
}

/// The factor row not yet pooled with the smallest `key`; ties go to the
/// first in column order.
fn smallest_unpooled(rows: &[AnovaRow], key: fn(&AnovaRow) -> f64) -> Option<usize> {
    (0..rows.len())
        .filter(|&i| rows[i].role != Role::Blank && !rows[i].pooled)
        .min_by(|&a, &b| key(&rows[a]).total_cmp(&key(&rows[b])))
}

/// Marks row `i` pooled and adds it to the error.
fn pool_row(rows: &mut [AnovaRow], i: usize, error: &mut Part) {
    rows[i].pooled = true;
    error.absorb(&rows[i]);
}

/// Step 5: pooling by the rule (see the module documentation), with a note
/// for every factor pooled.
fn pool(
    rows: &mut [AnovaRow],
    pooling: Pooling,
    error: &mut Part,
    df_total: usize,
    notes: &mut Vec<String>,
) {
    match pooling {
        Pooling::None => {}
        Pooling::BelowErrorMeanSquare => pool_below_error_ms(rows, error, notes),
        Pooling::SmallestUntilHalf => pool_smallest_until_half(rows, error, df_total, notes),
    }
    let mut factors = rows.iter().filter(|r| r.role != Role::Blank).peekable();
    if factors.peek().is_some() && factors.all(|r| r.pooled) {
        notes.push("every factor was pooled: none stands out from the error".to_string());
    }
}

/// Taguchi's rule: seed an error if there is none, then pool the smallest
/// mean square while it is below the error mean square.
fn pool_below_error_ms(rows: &mut [AnovaRow], error: &mut Part, notes: &mut Vec<String>) {
    let seed = if error.df == 0 {
        smallest_unpooled(rows, |r| r.ms)
    } else {
        None
    };
    if let Some(i) = seed {
        pool_row(rows, i, error);
        notes.push(format!(
            "no error to compare with: pooled {}, the factor with the smallest mean \
             square, to create one",
            rows[i].label
        ));
    }
    while error.df > 0 {
        let ms_e = error.ms();
        match smallest_unpooled(rows, |r| r.ms) {
            Some(i) if rows[i].ms < ms_e => {
                notes.push(format!(
                    "pooled {}: mean square {} below the error mean square {}",
                    rows[i].label,
                    num(rows[i].ms),
                    num(ms_e)
                ));
                pool_row(rows, i, error);
            }
            _ => break,
        }
    }
}

/// Roy's rule: pool the smallest sums of squares while the error keeps at
/// most half of the total degrees of freedom.
fn pool_smallest_until_half(
    rows: &mut [AnovaRow],
    error: &mut Part,
    df_total: usize,
    notes: &mut Vec<String>,
) {
    while let Some(i) = smallest_unpooled(rows, |r| r.ss) {
        if 2 * (error.df + rows[i].df) > df_total {
            break;
        }
        notes.push(format!(
            "pooled {}: smallest remaining sum of squares ({}), error degrees of freedom \
             {} of {df_total} total",
            rows[i].label,
            num(rows[i].ss),
            error.df + rows[i].df
        ));
        pool_row(rows, i, error);
    }
}

/// Step 6: with an error, F, p and pure contributions of the factors that
/// are not pooled and the error term with its sources; without one, the
/// note [`NO_ERROR_NOTE`].
fn finish(
    rows: &mut [AnovaRow],
    error: &Part,
    residual: &Part,
    totals: &Totals,
    notes: &mut Vec<String>,
) -> Option<ErrorTerm> {
    if error.df == 0 {
        notes.push(NO_ERROR_NOTE.to_string());
        return None;
    }
    let ms_e = error.ms();
    let error_is_zero = error.ss <= totals.zero();
    if error_is_zero && totals.ss > 0.0 {
        notes.push(
            "the error sum of squares is zero: F is undefined (the blank columns and \
             residual show no variation)"
                .to_string(),
        );
    }
    let mut df_factors = 0;
    let mut overflow = false;
    for row in rows
        .iter_mut()
        .filter(|r| r.role != Role::Blank && !r.pooled)
    {
        df_factors += row.df;
        row.pure_contribution_percent = Some(totals.percent(row.ss - row.df as f64 * ms_e));
        if !error_is_zero {
            let f = row.ms / ms_e;
            if f.is_finite() {
                row.f = Some(f);
                row.p = f_sf(f, row.df, error.df);
            } else {
                overflow = true;
            }
        }
    }
    if overflow {
        notes.push("an F ratio overflowed and is left out".to_string());
    }
    Some(ErrorTerm {
        ss: error.ss,
        df: error.df,
        ms: ms_e,
        contribution_percent: totals.percent(error.ss),
        pure_contribution_percent: totals.percent(error.ss + df_factors as f64 * ms_e),
        sources: error_sources(rows, residual),
    })
}

/// What the error is made of: blank columns and pooled factors in column
/// order, the unassigned residual last.
fn error_sources(rows: &[AnovaRow], residual: &Part) -> Vec<ErrorSource> {
    let mut sources: Vec<ErrorSource> = rows
        .iter()
        .filter(|r| r.role == Role::Blank || r.pooled)
        .map(|r| ErrorSource {
            label: r.label.clone(),
            kind: if r.role == Role::Blank {
                ErrorSourceKind::Blank
            } else {
                ErrorSourceKind::Pooled
            },
            ss: r.ss,
            df: r.df,
        })
        .collect();
    if residual.df > 0 {
        sources.push(ErrorSource {
            label: "unassigned".to_string(),
            kind: ErrorSourceKind::Unassigned,
            ss: residual.ss,
            df: residual.df,
        });
    }
    sources
}
