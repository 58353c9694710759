//! Taguchi signal-to-noise (S/N) ratios of replicated responses, in dB.
//!
//! When each run of an orthogonal array is repeated (under noise: other
//! operating conditions, tolerances, repeated simulations with perturbed
//! parameters), Taguchi condenses the replicates `y_1 … y_n` of a run into one
//! S/N ratio, always oriented so that *larger is better*. The S/N values are
//! then analysed like any response (range analysis, ANOVA).
//!
//! # Formulas
//!
//! With `ȳ` the mean and `s² = Σ (y_i − ȳ)²/(n − 1)` the sample variance:
//!
//! | kind | S/N (dB) | use when |
//! |---|---|---|
//! | [`SnKind::SmallerIsBetter`] | `−10·log10(Σ y_i²/n)` | the ideal value is zero and the response is non-negative: speed drop, dynamic load, impact (every index of the reference study) |
//! | [`SnKind::LargerIsBetter`] | `−10·log10(Σ (1/y_i²)/n)` | bigger is always better (a strength, an efficiency); no replicate may be zero |
//! | [`SnKind::NominalIsBest`] | `10·log10(ȳ²/s²)` | the response should hit a nonzero target and its spread scales with its mean (the mean is then adjusted to the target by a separate factor) |
//! | [`SnKind::NominalIsBestVariance`] | `−10·log10(s²)` | the target can be zero or the response can change sign (an offset, a timing error), or the spread does not scale with the mean |
//!
//! The sums are evaluated with the values scaled by their largest (or, for
//! larger-is-better, smallest) magnitude, so very large or very small
//! responses neither overflow nor underflow.
//!
//! # Errors
//!
//! Every kind rejects an empty input and non-finite values. Larger-is-better
//! rejects a zero value (its `1/y²` is infinite). Both nominal-is-best kinds
//! need at least two values (a variance needs two) and reject identical
//! replicates: zero variance means the noise had no effect at all in that run,
//! and the S/N would be infinite; either the noise factors were not varied or
//! the response is not resolved finely enough. [`SnKind::NominalIsBest`]
//! also rejects a zero mean (use [`SnKind::NominalIsBestVariance`]), and
//! smaller-is-better rejects all-zero values (a perfect run, S/N infinite).

use serde::{Deserialize, Serialize};

use crate::error::{DoeError, Result};

/// The S/N ratio to compute. Serialized in snake_case:
/// `smaller_is_better`, `larger_is_better`, `nominal_is_best`,
/// `nominal_is_best_variance`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schemars", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum SnKind {
    /// `−10·log10(mean(y²))`: the ideal value is zero.
    SmallerIsBetter,
    /// `−10·log10(mean(1/y²))`: bigger is better.
    LargerIsBetter,
    /// `10·log10(ȳ²/s²)`: hit a nonzero target, spread proportional to mean.
    NominalIsBest,
    /// `−10·log10(s²)`: hit a target that may be zero; variance only.
    NominalIsBestVariance,
}

impl SnKind {
    /// Every kind, in declaration order.
    pub const ALL: [SnKind; 4] = [
        SnKind::SmallerIsBetter,
        SnKind::LargerIsBetter,
        SnKind::NominalIsBest,
        SnKind::NominalIsBestVariance,
    ];

    /// The serialized (snake_case) name, e.g. `smaller_is_better`.
    pub fn as_str(self) -> &'static str {
        match self {
            SnKind::SmallerIsBetter => "smaller_is_better",
            SnKind::LargerIsBetter => "larger_is_better",
            SnKind::NominalIsBest => "nominal_is_best",
            SnKind::NominalIsBestVariance => "nominal_is_best_variance",
        }
    }
}

impl std::fmt::Display for SnKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for SnKind {
    type Err = DoeError;

    fn from_str(s: &str) -> Result<Self> {
        SnKind::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| {
                DoeError::Invalid(format!(
                    "unknown S/N kind \"{s}\" (use smaller_is_better, larger_is_better, \
                 nominal_is_best or nominal_is_best_variance)"
                ))
            })
    }
}

fn invalid(msg: String) -> DoeError {
    DoeError::Invalid(msg)
}

/// `log10(Σ x_i²/n)` without overflow or underflow: the values are scaled by
/// the largest magnitude `m` first. `None` if every value is zero.
fn log10_mean_square(values: impl Iterator<Item = f64> + Clone) -> Option<f64> {
    let m = values.clone().fold(0.0_f64, |m, x| m.max(x.abs()));
    if m == 0.0 {
        return None;
    }
    let (mut sum, mut n) = (0.0, 0usize);
    for x in values {
        let r = x / m;
        sum += r * r;
        n += 1;
    }
    Some(2.0 * m.log10() + (sum / n as f64).log10())
}

/// Mean and `log10` of the sample variance (n − 1), scaled as above. The
/// log is `None` if the variance is zero.
fn mean_and_log10_variance(values: &[f64]) -> (f64, Option<f64>) {
    let m = values.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    // m > 0 unless all values are zero, in which case the variance is zero.
    if m == 0.0 {
        return (0.0, None);
    }
    let n = values.len() as f64;
    let scaled_mean = values.iter().map(|&x| x / m).sum::<f64>() / n;
    let ss: f64 = values.iter().map(|&x| (x / m - scaled_mean).powi(2)).sum();
    let var = ss / (n - 1.0);
    let log_var = (var > 0.0).then(|| 2.0 * m.log10() + var.log10());
    (scaled_mean * m, log_var)
}

/// The S/N ratio (dB) of one run's replicates. See the
/// [module documentation](self) for the formulas and when to use which.
///
/// # Errors
///
/// [`DoeError::Invalid`] with a sentence saying what is wrong: no values, a
/// non-finite value, a zero value with larger-is-better, all values zero
/// with smaller-is-better, fewer than two values, identical values or a zero
/// mean with nominal-is-best.
pub fn sn_ratio(kind: SnKind, values: &[f64]) -> Result<f64> {
    if values.is_empty() {
        return Err(invalid(format!(
            "{kind}: no values to compute an S/N ratio from"
        )));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "{kind}: value {} is not a finite number",
            i + 1
        )));
    }
    let sn = match kind {
        SnKind::SmallerIsBetter => {
            let l = log10_mean_square(values.iter().copied()).ok_or_else(|| {
                invalid(format!(
                    "{kind}: every value is zero, a perfect result whose S/N ratio is infinite"
                ))
            })?;
            -10.0 * l
        }
        SnKind::LargerIsBetter => {
            if let Some(i) = values.iter().position(|&v| v == 0.0) {
                return Err(invalid(format!(
                    "{kind}: value {} is zero, and 1/y² of zero is infinite",
                    i + 1
                )));
            }
            // Scale by the smallest magnitude: 1/y for y far below 1 would
            // overflow when squared.
            let m = values.iter().fold(f64::INFINITY, |m, x| m.min(x.abs()));
            let l = log10_mean_square(values.iter().map(|&v| m / v))
                .ok_or_else(|| invalid(format!("{kind}: the values cannot be inverted")))?;
            -10.0 * (l - 2.0 * m.log10())
        }
        SnKind::NominalIsBest | SnKind::NominalIsBestVariance => {
            if values.len() < 2 {
                return Err(invalid(format!(
                    "{kind}: needs at least 2 values to estimate a variance, got {}",
                    values.len()
                )));
            }
            let (mean, log_var) = mean_and_log10_variance(values);
            let log_var = log_var.ok_or_else(|| {
                invalid(format!(
                    "{kind}: the values are all equal (zero variance), so the S/N ratio is \
                     infinite: the noise had no effect in this run, or the response is not \
                     resolved finely enough"
                ))
            })?;
            if kind == SnKind::NominalIsBestVariance {
                -10.0 * log_var
            } else {
                if mean == 0.0 {
                    return Err(invalid(format!(
                        "{kind}: the mean is zero, so ȳ²/s² is zero and its logarithm \
                         undefined; use nominal_is_best_variance for a zero target"
                    )));
                }
                10.0 * (2.0 * mean.abs().log10() - log_var)
            }
        }
    };
    if sn.is_finite() {
        Ok(sn)
    } else {
        Err(invalid(format!(
            "{kind}: the S/N ratio is out of the range of a number"
        )))
    }
}

/// One S/N ratio per run from a runs × replicates table (`replicates[run]`
/// holds that run's values; runs may have different numbers of replicates).
///
/// # Errors
///
/// [`DoeError::Invalid`] if the table has no runs, or the error of
/// [`sn_ratio`] for the first failing run, prefixed with its 1-based number.
pub fn sn_per_run(kind: SnKind, replicates: &[Vec<f64>]) -> Result<Vec<f64>> {
    if replicates.is_empty() {
        return Err(invalid(format!("{kind}: the replicate table has no runs")));
    }
    replicates
        .iter()
        .enumerate()
        .map(|(run, values)| {
            sn_ratio(kind, values).map_err(|e| invalid(format!("run {}: {e}", run + 1)))
        })
        .collect()
}
