//! The predicted mean at chosen levels, Taguchi's confidence interval of it,
//! and the verdict of a confirmation run.
//!
//! # The prediction
//!
//! Only the terms that stand out from the error enter the prediction: the
//! factors (and interactions) that the ANOVA did **not** pool. With grand
//! mean `ȳ` and `K_f,l` the mean response of the runs at level `l` of
//! factor `f`,
//!
//! `μ̂ = ȳ + Σ_f (K_f,l − ȳ)`
//!
//! over those factors. A pooled factor's effect is indistinguishable from
//! noise, so it is left out (its level does not change the prediction), and
//! blank columns never enter. When an interaction `A×B` is not pooled, its
//! effect `ȳ_AiBj − K_A,i − K_B,j + ȳ` (the two-way cell mean less both main
//! effects) is added, and `A` and `B` enter too even if they were pooled
//! (a note says so), so that with `A`, `B` and `A×B` the prediction holds the
//! cell mean: `μ̂ = ȳ_AiBj + Σ_others (K − ȳ)`.
//!
//! # The confidence interval (Taguchi)
//!
//! `CI = ±sqrt(F(α; 1, ν_e) · V_e · (1/n_eff + 1/r))`
//!
//! * `V_e`, `ν_e`: the error mean square and its degrees of freedom from the
//!   ANOVA passed in, *after* its pooling rule ([`crate::anova::Pooling`]);
//!   the runner uses the rule the user chose for the ANOVA table, so the
//!   interval and the printed table agree;
//! * `F(α; 1, ν_e)`: the upper-α critical value of the F distribution with
//!   1 and `ν_e` degrees of freedom (α = 0.05 for 95 % confidence);
//! * `n_eff = N / (1 + Σ df)`: Taguchi's effective number of replications,
//!   `N` the number of runs of the array and `Σ df` the degrees of freedom of
//!   the terms in the prediction (a three-level `A×B` counts 4);
//! * `r`: the number of confirmation runs averaged. For the interval of the
//!   predicted *mean* itself the `1/r` term is dropped
//!   ([`Prediction::interval`]); a confirmation run uses
//!   [`Prediction::confirmation_interval`].
//!
//! Every run counts once in `N`: a run's value is either its single response
//! or the mean of its replicates, and `V_e` is then the variance of such a
//! value. A confirmation "run" is of the same kind (the same number of
//! replicates averaged), and `r` counts those.
//!
//! ## When there is no interval
//!
//! With `ν_e = 0` (every column of a saturated array holds a factor and
//! nothing was pooled: the study's Table 9) there is no estimate of the
//! experiment's variance, so no interval can be scaled; [`Prediction::error`]
//! is `None` and [`Prediction::no_interval`] says why and what to do (pool
//! with a rule, leave a column blank, or replicate the runs). Likewise when
//! `V_e = 0`: an interval of width zero would reject every observation.
//!
//! # Confirmation
//!
//! [`confirm`] compares the mean of `r` confirmation observations with the
//! prediction: [`Verdict::Confirmed`] when it lies inside
//! `μ̂ ± CI(r)`, [`Verdict::NotConfirmed`] when it lies outside (the additive
//! model does not hold at these levels: an interaction or a nonlinearity the
//! array cannot see), [`Verdict::NoInterval`] when there is no interval. It
//! also flags ([`Flag`]) a prediction outside the response's physical domain
//! (a non-negative index predicted negative: a sure sign the additive model
//! is extrapolating) and recommended levels whose result is worse than the
//! best run of the array itself.
//!
//! # Cross-check
//!
//! The formula is Taguchi's as given by Roy (*A Primer on the Taguchi
//! Method*, ch. 6) and Ross (*Taguchi Techniques for Quality Engineering*,
//! ch. 9), `n_eff = N/(1 + f_A + f_B)` (Taguchi's formula for the effective
//! number of replications). The integration tests check it on a worked
//! L9 example with the F value of the textbook tables,
//! `F(0.05; 1, 4) = 7.71`.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

use crate::anova::{Anova, ZERO_TOLERANCE};
use crate::array::OrthogonalArray;
use crate::assign::{Assignment, Column, Role, check_assignment};
use crate::error::{DoeError, Result};
use crate::interaction::two_way_table;
use crate::range::{Goal, Interval};

/// Options of [`predict`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct PredictionOptions {
    /// Risk α of the interval: 0.05 for 95 % confidence. Must lie in (0, 1).
    pub alpha: f64,
}

impl Default for PredictionOptions {
    fn default() -> Self {
        Self { alpha: 0.05 }
    }
}

/// One term of a prediction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PredictionTerm {
    /// The factor's label, or the interaction's (`A×B`).
    pub label: String,
    /// 1-based levels: one for a factor, the levels of both factors for an
    /// interaction.
    pub levels: Vec<usize>,
    /// Its contribution to the prediction: `K − ȳ` (or `ȳ_AiBj − ȳ`).
    pub effect: f64,
    /// Degrees of freedom it counts in `n_eff`.
    pub df: usize,
}

/// The error the interval is scaled with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PredictionError {
    /// Error mean square `V_e` (positive).
    pub ms: f64,
    /// Error degrees of freedom `ν_e` (at least 1).
    pub df: usize,
    /// `F(α; 1, ν_e)`.
    pub f_critical: f64,
}

/// The predicted mean at chosen levels. See the [module documentation](self).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prediction {
    /// Predicted mean `μ̂`.
    pub mean: f64,
    /// Grand mean `ȳ` of the responses.
    pub grand_mean: f64,
    /// The terms in the prediction, in column order (interactions after the
    /// factors).
    pub terms: Vec<PredictionTerm>,
    /// Labels of the factors left out because the ANOVA pooled them.
    pub left_out: Vec<String>,
    /// Number of runs `N`.
    pub runs: usize,
    /// The risk α of the interval.
    pub alpha: f64,
    /// `N / (1 + Σ df)`.
    pub n_eff: f64,
    /// The error, `None` when no interval can be formed.
    pub error: Option<PredictionError>,
    /// Why there is no interval, when there is none.
    pub no_interval: Option<String>,
    /// Remarks, e.g. a pooled factor brought back by its interaction.
    pub notes: Vec<String>,
    /// The 1-based run of the array at the predicted levels (the first, if
    /// several), `None` when no run has them.
    pub run: Option<usize>,
}

impl Prediction {
    /// Half-width `sqrt(F·V_e·(1/n_eff + 1/r))`; `r = None` drops the `1/r`
    /// term. `None` without an error term or for `r = Some(0)`.
    pub fn half_width(&self, r: Option<usize>) -> Option<f64> {
        let e = self.error?;
        let extra = match r {
            None => 0.0,
            Some(0) => return None,
            Some(r) => 1.0 / r as f64,
        };
        let w = (e.f_critical * e.ms * (1.0 / self.n_eff + extra)).sqrt();
        w.is_finite().then_some(w)
    }

    /// The confidence interval of the predicted mean, `μ̂ ± sqrt(F·V_e/n_eff)`.
    pub fn interval(&self) -> Option<Interval> {
        self.around(self.half_width(None)?)
    }

    /// The interval a mean of `r` confirmation runs should fall in,
    /// `μ̂ ± sqrt(F·V_e·(1/n_eff + 1/r))`; `None` for `r = 0`.
    pub fn confirmation_interval(&self, r: usize) -> Option<Interval> {
        self.around(self.half_width(Some(r))?)
    }

    fn around(&self, w: f64) -> Option<Interval> {
        let i = Interval {
            lo: self.mean - w,
            hi: self.mean + w,
        };
        (i.lo.is_finite() && i.hi.is_finite()).then_some(i)
    }
}

/// The reason given when the ANOVA has no error term.
pub const NO_ERROR_DF: &str = "no interval: the ANOVA has no error degrees of freedom (every \
                               column holds a factor and none was pooled), so nothing estimates \
                               the experiment's variance; pool with a rule, leave a column \
                               blank or replicate the runs";

/// The reason given when the error mean square is zero.
pub const ZERO_ERROR_MS: &str = "no interval: the error mean square is zero, and an interval of \
                                 width zero would reject every observation";

/// The predicted mean at `levels` (1-based, one per factor of the assignment
/// in its order) and its confidence interval from `anova`, which must be the
/// ANOVA of the same `response` over the same columns.
///
/// # Errors
///
/// [`DoeError`] for an invalid assignment, a response vector that does not
/// fit the array, a wrong number of levels or a level out of range, an
/// `anova` of other columns or another number of runs, or α outside (0, 1).
///
/// # Example
///
/// ```
/// use hmcvt_doe::{Column, named, anova::{anova, AnovaOptions}};
/// use hmcvt_doe::{assign::Assignment, predict::{predict, PredictionOptions}};
///
/// let l9 = named("L9")?;
/// let columns = vec![
///     Column::factor("A", "a", 0),
///     Column::factor("B", "b", 1),
///     Column::blank("e1", 2),
///     Column::blank("e2", 3),
/// ];
/// let y = [10.0, 12.0, 14.0, 11.0, 13.5, 15.0, 12.5, 14.5, 16.5];
/// let table = anova(&l9, &columns, &y, &AnovaOptions::default())?;
/// let assignment = Assignment::of_columns(columns);
/// let p = predict(&l9, &assignment, &y, &table, &[1, 1], &PredictionOptions::default())?;
/// // n_eff = 9 / (1 + 2 + 2)
/// assert!((p.n_eff - 1.8).abs() < 1e-12);
/// let ci = p.interval().expect("two blank columns give an error term");
/// assert!(ci.lo < p.mean && p.mean < ci.hi);
/// # Ok::<(), hmcvt_doe::DoeError>(())
/// ```
pub fn predict(
    array: &OrthogonalArray,
    assignment: &Assignment,
    response: &[f64],
    anova: &Anova,
    levels: &[usize],
    options: &PredictionOptions,
) -> Result<Prediction> {
    let columns = &assignment.columns;
    check_assignment(array, columns)?;
    if response.len() != array.runs() {
        return Err(DoeError::ResponseCount {
            runs: array.runs(),
            got: response.len(),
        });
    }
    if let Some(run) = response.iter().position(|y| !y.is_finite()) {
        return Err(DoeError::NonFiniteResponse { run: run + 1 });
    }
    if !(options.alpha > 0.0 && options.alpha < 1.0) {
        return Err(DoeError::Invalid(format!(
            "the risk α must lie between 0 and 1 (exclusive), got {}",
            options.alpha
        )));
    }
    if anova.runs != array.runs() || !same_terms(anova, columns) {
        return Err(DoeError::Invalid(
            "the ANOVA given is not the ANOVA of these columns".into(),
        ));
    }
    let factors: Vec<&Column> = assignment.factors().collect();
    if levels.len() != factors.len() {
        return Err(DoeError::Invalid(format!(
            "{} levels given for {} factors",
            levels.len(),
            factors.len()
        )));
    }
    for (c, &l) in factors.iter().zip(levels) {
        let count = array.count_at(c.index);
        if l == 0 || l > count {
            return Err(DoeError::Invalid(format!(
                "factor {} has no level {l} (levels 1 to {count})",
                c.label
            )));
        }
    }
    let level_of = |label: &str| {
        factors
            .iter()
            .position(|c| c.label == label)
            .map(|i| (factors[i], levels[i]))
    };
    let row_of = |label: &str, role: Role| {
        anova
            .rows
            .iter()
            .find(|r| r.label == label && r.role == role)
    };
    // The interactions in the model, and the factors they bring in.
    let mut model_interactions = Vec::new();
    for x in &assignment.interactions {
        let Some(row) = row_of(&x.label, Role::Interaction) else {
            return Err(DoeError::Invalid(format!(
                "interaction {} has no columns in the assignment",
                x.label
            )));
        };
        let (Some(a), Some(b)) = (level_of(&x.factors[0]), level_of(&x.factors[1])) else {
            return Err(DoeError::Invalid(format!(
                "interaction {}: its factors are not both assigned",
                x.label
            )));
        };
        if !row.pooled {
            model_interactions.push((x, row, a, b));
        }
    }
    let n = array.runs();
    let grand_mean = response.iter().sum::<f64>() / n as f64;
    let mut terms = Vec::new();
    let mut left_out = Vec::new();
    let mut notes = Vec::new();
    for (c, &l) in factors.iter().zip(levels) {
        let Some(row) = row_of(&c.label, Role::Factor) else {
            continue;
        };
        let needed_by: Vec<&str> = model_interactions
            .iter()
            .filter(|(x, ..)| x.factors.contains(&c.label))
            .map(|(x, ..)| x.label.as_str())
            .collect();
        if row.pooled && needed_by.is_empty() {
            left_out.push(c.label.clone());
            continue;
        }
        if row.pooled {
            notes.push(format!(
                "{} was pooled but enters the prediction with {}",
                c.label,
                needed_by.join(", ")
            ));
        }
        let k = level_mean(array, c.index, l - 1, response);
        terms.push(PredictionTerm {
            label: c.label.clone(),
            levels: vec![l],
            effect: k - grand_mean,
            df: row.df,
        });
    }
    for (x, row, (ca, la), (cb, lb)) in model_interactions {
        let cell = two_way_table(array, ca, cb, response)?.means[la - 1][lb - 1];
        let ka = level_mean(array, ca.index, la - 1, response);
        let kb = level_mean(array, cb.index, lb - 1, response);
        terms.push(PredictionTerm {
            label: x.label.clone(),
            levels: vec![la, lb],
            effect: cell - ka - kb + grand_mean,
            df: row.df,
        });
    }
    let mean = grand_mean + terms.iter().map(|t| t.effect).sum::<f64>();
    if !mean.is_finite() {
        return Err(DoeError::Invalid(
            "the responses are too large: the prediction overflows".into(),
        ));
    }
    let df_terms: usize = terms.iter().map(|t| t.df).sum();
    let n_eff = n as f64 / (1 + df_terms) as f64;
    let (error, no_interval) = scale(anova, options)?;
    let run = array
        .rows()
        .position(|row| {
            factors
                .iter()
                .zip(levels)
                .all(|(c, &l)| row.get(c.index).is_some_and(|&x| usize::from(x) + 1 == l))
        })
        .map(|i| i + 1);
    Ok(Prediction {
        mean,
        grand_mean,
        terms,
        left_out,
        runs: n,
        alpha: options.alpha,
        n_eff,
        error,
        no_interval,
        notes,
        run,
    })
}

/// Whether the ANOVA's rows are the terms of these columns: one per factor
/// and blank, one per interaction (its columns gathered by name).
fn same_terms(anova: &Anova, columns: &[Column]) -> bool {
    let mut expected: Vec<(String, Role, Vec<usize>)> = Vec::new();
    for c in columns {
        if c.role == Role::Interaction
            && let Some(t) = expected
                .iter_mut()
                .find(|t| t.1 == Role::Interaction && t.0 == c.name)
        {
            t.2.push(c.index);
            continue;
        }
        let label = if c.role == Role::Interaction {
            c.name.clone()
        } else {
            c.label.clone()
        };
        expected.push((label, c.role, vec![c.index]));
    }
    anova.rows.len() == expected.len()
        && anova
            .rows
            .iter()
            .zip(&expected)
            .all(|(r, (l, role, cols))| r.label == *l && r.role == *role && r.columns == *cols)
}

/// The error the interval is scaled with, or why there is none.
fn scale(
    anova: &Anova,
    options: &PredictionOptions,
) -> Result<(Option<PredictionError>, Option<String>)> {
    let e = match &anova.error {
        None => return Ok((None, Some(NO_ERROR_DF.to_string()))),
        Some(e) => e,
    };
    if e.ss <= ZERO_TOLERANCE * anova.total.ss || e.ms <= 0.0 {
        return Ok((None, Some(ZERO_ERROR_MS.to_string())));
    }
    let f = FisherSnedecor::new(1.0, e.df as f64)
        .map_err(|err| DoeError::Invalid(format!("F distribution: {err}")))?;
    let f_critical = f.inverse_cdf(1.0 - options.alpha);
    if f_critical.is_finite() && f_critical > 0.0 {
        Ok((
            Some(PredictionError {
                ms: e.ms,
                df: e.df,
                f_critical,
            }),
            None,
        ))
    } else {
        Ok((
            None,
            Some(format!(
                "no interval: the critical value F({}; 1, {}) could not be computed",
                options.alpha, e.df
            )),
        ))
    }
}

/// Mean response of the runs at 0-based `level` of column `col`.
fn level_mean(array: &OrthogonalArray, col: usize, level: usize, response: &[f64]) -> f64 {
    let (sum, count) = response
        .iter()
        .enumerate()
        .filter(|&(run, _)| array.level_at(run, col) == level)
        .fold((0.0, 0usize), |(s, c), (_, &y)| (s + y, c + 1));
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}

/// The physical domain of a response: bounds it cannot cross (a non-negative
/// index has `min = Some(0.0)`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
pub struct Domain {
    /// Smallest physically possible value, if any.
    pub min: Option<f64>,
    /// Largest physically possible value, if any.
    pub max: Option<f64>,
}

impl Domain {
    /// The domain of a non-negative quantity, `[0, ∞)`.
    pub const NON_NEGATIVE: Domain = Domain {
        min: Some(0.0),
        max: None,
    };
}

/// The outcome of a confirmation run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The observed mean lies inside the confirmation interval.
    Confirmed,
    /// The observed mean lies outside it.
    NotConfirmed,
    /// No interval exists (see [`Prediction::no_interval`]), so nothing can
    /// be decided.
    NoInterval,
}

impl Verdict {
    /// The snake_case name, e.g. `not_confirmed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Confirmed => "confirmed",
            Verdict::NotConfirmed => "not_confirmed",
            Verdict::NoInterval => "no_interval",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Confirmed => "confirmed",
            Verdict::NotConfirmed => "not confirmed",
            Verdict::NoInterval => "no verdict (no interval)",
        })
    }
}

/// Which value a flag is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Subject {
    /// The predicted mean.
    Predicted,
    /// The observed mean of the confirmation runs.
    Observed,
}

impl Subject {
    fn as_str(self) -> &'static str {
        match self {
            Subject::Predicted => "predicted",
            Subject::Observed => "observed",
        }
    }
}

/// A warning about a confirmation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Flag {
    /// The value lies below the domain's minimum.
    BelowDomain {
        /// Predicted or observed.
        subject: Subject,
        /// The value.
        value: f64,
        /// The bound it crosses.
        min: f64,
    },
    /// The value lies above the domain's maximum.
    AboveDomain {
        /// Predicted or observed.
        subject: Subject,
        /// The value.
        value: f64,
        /// The bound it crosses.
        max: f64,
    },
    /// The recommended levels are a run of the array: the confirmation
    /// repeats that run. When it is the best run, no `WorseThanBestRun`
    /// flag is raised (the levels are the best run; a difference between
    /// them is the model's error or the replicates' spread, not the levels').
    RecommendedIsRun {
        /// 1-based run.
        run: usize,
        /// Its response.
        response: f64,
        /// Whether it is the best run of the array.
        best: bool,
    },
    /// The recommended levels do worse than the best run of the array.
    WorseThanBestRun {
        /// Predicted or observed.
        subject: Subject,
        /// The value.
        value: f64,
        /// 1-based number of the best run.
        run: usize,
        /// Its response.
        best: f64,
    },
}

/// `x` to six significant digits, trailing zeros dropped (`2255.52`,
/// `-5.10386`, `47.41`).
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (5 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl Flag {
    /// The warning as one sentence (numbers to six significant digits).
    pub fn message(&self) -> String {
        match *self {
            Flag::BelowDomain {
                subject,
                value,
                min,
            } => format!(
                "the {} value {} is below the physical minimum {}: the additive model is \
                 extrapolating",
                subject.as_str(),
                short(value),
                short(min)
            ),
            Flag::AboveDomain {
                subject,
                value,
                max,
            } => format!(
                "the {} value {} is above the physical maximum {}: the additive model is \
                 extrapolating",
                subject.as_str(),
                short(value),
                short(max)
            ),
            Flag::RecommendedIsRun {
                run,
                response,
                best: true,
            } => format!(
                "the recommended levels are run {run} of the array, its best run ({}): the \
                 confirmation repeats it",
                short(response)
            ),
            Flag::RecommendedIsRun {
                run,
                response,
                best: false,
            } => format!(
                "the recommended levels are run {run} of the array ({})",
                short(response)
            ),
            Flag::WorseThanBestRun {
                subject,
                value,
                run,
                best,
            } => format!(
                "the {} value {} is worse than run {run} of the array ({}): the recommended \
                 levels do not beat the best run",
                subject.as_str(),
                short(value),
                short(best)
            ),
        }
    }
}

/// The confirmation of a prediction by observed runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confirmation {
    /// The predicted mean `μ̂`.
    pub predicted: f64,
    /// Mean of the confirmation observations.
    pub observed: f64,
    /// Number of confirmation observations `r`.
    pub replicates: usize,
    /// `μ̂ ± sqrt(F·V_e·(1/n_eff + 1/r))`, when an interval exists.
    pub interval: Option<Interval>,
    /// Confirmed, not confirmed, or no interval.
    pub verdict: Verdict,
    /// Warnings: values outside the physical domain, levels worse than the
    /// best run.
    pub flags: Vec<Flag>,
}

/// What a confirmation is judged against besides the interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConfirmationCheck<'a> {
    /// The response's goal, to tell the best run of the array.
    pub goal: Option<Goal>,
    /// The responses of the array's runs (in run order), to find the best run;
    /// empty to skip that check.
    pub runs: &'a [f64],
    /// The response's physical domain.
    pub domain: Domain,
}

/// Judges `observed` (one value per confirmation run, `r ≥ 1`) against
/// `prediction`. See the [module documentation](self).
///
/// # Errors
///
/// [`DoeError::Invalid`] for no observations, a non-finite observation or
/// run response, or a goal with a non-finite target.
///
/// # Example
///
/// ```
/// use hmcvt_doe::{Column, Goal, named, anova::{anova, AnovaOptions}};
/// use hmcvt_doe::predict::{ConfirmationCheck, Domain, Flag, PredictionOptions, Verdict, confirm, predict};
///
/// let l9 = named("L9")?;
/// let columns = [
///     Column::factor("A", "a", 0),
///     Column::factor("B", "b", 1),
///     Column::blank("e1", 2),
///     Column::blank("e2", 3),
/// ];
/// let y = [10.0, 12.0, 14.0, 11.0, 13.5, 15.0, 12.5, 14.5, 16.5];
/// let table = anova(&l9, &columns, &y, &AnovaOptions::default())?;
/// let assignment = hmcvt_doe::assign::Assignment::of_columns(columns.to_vec());
/// let p = predict(&l9, &assignment, &y, &table, &[1, 1], &PredictionOptions::default())?;
/// let check = ConfirmationCheck {
///     goal: Some(Goal::SmallerIsBetter),
///     runs: &y,
///     domain: Domain::NON_NEGATIVE,
/// };
/// let c = confirm(&p, &[p.mean - 0.1], &check)?;
/// assert_eq!(c.verdict, Verdict::Confirmed);
/// // A1 B1 is run 1, the best run: the confirmation repeats it.
/// assert_eq!(
///     c.flags,
///     [Flag::RecommendedIsRun { run: 1, response: 10.0, best: true }]
/// );
/// # Ok::<(), hmcvt_doe::DoeError>(())
/// ```
pub fn confirm(
    prediction: &Prediction,
    observed: &[f64],
    check: &ConfirmationCheck<'_>,
) -> Result<Confirmation> {
    if observed.is_empty() {
        return Err(DoeError::Invalid(
            "a confirmation needs at least one observation".into(),
        ));
    }
    if let Some(i) = observed.iter().position(|y| !y.is_finite()) {
        return Err(DoeError::Invalid(format!(
            "confirmation observation {} is not a finite number",
            i + 1
        )));
    }
    if let Some(run) = check.runs.iter().position(|y| !y.is_finite()) {
        return Err(DoeError::NonFiniteResponse { run: run + 1 });
    }
    if let Some(Goal::NominalIsBest { target }) = check.goal
        && !target.is_finite()
    {
        return Err(DoeError::Invalid(
            "the nominal-is-best target is not finite".into(),
        ));
    }
    let r = observed.len();
    let mean = observed.iter().sum::<f64>() / r as f64;
    if !mean.is_finite() {
        return Err(DoeError::Invalid(
            "the confirmation observations are too large: their sum overflows".into(),
        ));
    }
    let interval = prediction.confirmation_interval(r);
    let verdict = match interval {
        None => Verdict::NoInterval,
        Some(i) if i.lo <= mean && mean <= i.hi => Verdict::Confirmed,
        Some(_) => Verdict::NotConfirmed,
    };
    let mut flags = Vec::new();
    for (subject, value) in [
        (Subject::Predicted, prediction.mean),
        (Subject::Observed, mean),
    ] {
        if let Some(min) = check.domain.min
            && value < min
        {
            flags.push(Flag::BelowDomain {
                subject,
                value,
                min,
            });
        }
        if let Some(max) = check.domain.max
            && value > max
        {
            flags.push(Flag::AboveDomain {
                subject,
                value,
                max,
            });
        }
    }
    if let Some(goal) = check.goal
        && let Some((run, best)) = best_run(goal, check.runs)
    {
        // The levels of run N are as good as run N: only a better run counts.
        let own = prediction
            .run
            .and_then(|n| check.runs.get(n - 1).map(|&y| (n, y)));
        if let Some((n, y)) = own {
            let is_best = goal.badness(y) <= goal.badness(best);
            flags.push(Flag::RecommendedIsRun {
                run: n,
                response: y,
                best: is_best,
            });
            if is_best {
                return Ok(Confirmation {
                    predicted: prediction.mean,
                    observed: mean,
                    replicates: r,
                    interval,
                    verdict,
                    flags,
                });
            }
        }
        for (subject, value) in [
            (Subject::Predicted, prediction.mean),
            (Subject::Observed, mean),
        ] {
            if goal.badness(value) > goal.badness(best) {
                flags.push(Flag::WorseThanBestRun {
                    subject,
                    value,
                    run,
                    best,
                });
            }
        }
    }
    Ok(Confirmation {
        predicted: prediction.mean,
        observed: mean,
        replicates: r,
        interval,
        verdict,
        flags,
    })
}

/// The 1-based number and response of the best run (the first of equals).
fn best_run(goal: Goal, runs: &[f64]) -> Option<(usize, f64)> {
    runs.iter()
        .copied()
        .enumerate()
        .fold(None, |best: Option<(usize, f64)>, (i, y)| match best {
            Some((_, b)) if goal.badness(b) <= goal.badness(y) => best,
            _ => Some((i, y)),
        })
        .map(|(i, y)| (i + 1, y))
}
