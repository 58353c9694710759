//! The error type of `hmcvt-sim`.

use crate::integrate::SolveError;

/// Everything that can go wrong when a transmission is checked or a shift is
/// simulated. Messages are one line and name the offending part, so a caller
/// can prefix them with a file and a place.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A parameter is NaN or infinite.
    #[error("{what} is not a finite number")]
    NonFinite {
        /// Which parameter.
        what: String,
    },
    /// A parameter is outside its physical range (negative inertia, zero
    /// displacement, inner radius above outer radius, ...).
    #[error("{what} = {}: {why}", short(*value))]
    OutOfRange {
        /// Which parameter.
        what: String,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        why: String,
    },
    /// A name that does not refer to anything in the transmission.
    #[error("unknown {kind} \"{name}\"{context}")]
    Unknown {
        /// "body", "clutch", "range", "gear ratio", ...
        kind: &'static str,
        /// The name as given.
        name: String,
        /// Where it was used, e.g. " in clutch C3".
        context: String,
    },
    /// The same name is defined twice.
    #[error("duplicate {kind} \"{name}\"")]
    Duplicate {
        /// "body", "clutch", ...
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A ratio expression that does not parse.
    #[error("bad ratio expression \"{expr}\" in {context}: {why}")]
    BadRatio {
        /// The expression.
        expr: String,
        /// Where it was used.
        context: String,
        /// What is wrong.
        why: String,
    },
    /// An interpolation table that is too short, unsorted or of mismatched
    /// lengths.
    #[error("table {what}: {why}")]
    BadTable {
        /// Which table.
        what: String,
        /// What is wrong.
        why: String,
    },
    /// The permanent couplings contradict each other (they leave some body
    /// unable to move, or are linearly dependent).
    #[error("inconsistent couplings: {0}")]
    InconsistentCouplings(String),
    /// The two ranges of a shift do not give the same output speed at any
    /// displacement ratio the pump can reach.
    #[error(
        "ranges {from} and {to} are not synchronous: their output speeds do not meet for |e| <= {e_max}"
    )]
    NonSynchronous {
        /// From-range.
        from: String,
        /// To-range.
        to: String,
        /// The pump's largest displacement ratio.
        e_max: f64,
    },
    /// A shift that cannot be run as asked (same range twice, a sleeve change
    /// under load, a missing or superfluous command, ...).
    #[error("invalid shift: {0}")]
    InvalidShift(String),
    /// The steady state of a range cannot be computed or cannot be held
    /// (an unconstrained body without drag, a locked clutch over capacity,
    /// the engine outside its torque curve).
    #[error("no steady state in range {range}: {why}")]
    NoSteadyState {
        /// The range.
        range: String,
        /// Why.
        why: String,
    },
    /// The engine was pulled below its stall speed.
    #[error("engine stalled at t = {t_s} s ({speed_rpm:.0} r/min)")]
    EngineStalled {
        /// When, s (study clock).
        t_s: f64,
        /// Engine speed then, r/min.
        speed_rpm: f64,
    },
    /// A shaft speed grew beyond any physical value.
    #[error("the solution diverged at t = {t_s} s: {what}")]
    Diverged {
        /// When, s.
        t_s: f64,
        /// Which quantity.
        what: String,
    },
    /// The mode logic found no consistent clutch state (should not happen;
    /// reported rather than looped on).
    #[error("no consistent clutch mode at t = {t_s} s: {why}")]
    ModeResolution {
        /// When, s.
        t_s: f64,
        /// Why.
        why: String,
    },
    /// The run used up its work budget ([`crate::SolverSettings`]: steps
    /// and events of the whole run, and per simulated second): parameters
    /// that make the solution stiff or chatter would otherwise run for hours.
    #[error("the run exceeded its budget at t = {t_s} s: {what}")]
    Budget {
        /// When, s.
        t_s: f64,
        /// Which budget, with the count and the limit.
        what: String,
    },
    /// The ODE solver failed (step size underflow, too many steps, a
    /// non-finite state).
    #[error("solver failed: {0}")]
    Solver(#[from] SolveError),
    /// The embedded reference transmission file does not parse.
    #[error("transmission file does not parse: {0}")]
    Parse(String),
}

/// A number as a message shows it: `1e-300`, not 300 digits.
fn short(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Result alias of this crate.
pub type Result<T, E = SimError> = std::result::Result<T, E>;

/// `Ok(v)` if `v` is finite, else a [`SimError::NonFinite`] naming `what`.
pub(crate) fn finite(what: impl FnOnce() -> String, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SimError::NonFinite { what: what() })
    }
}

/// Checks `v` is finite and satisfies `ok`, else names the rule `why`.
pub(crate) fn check(
    what: impl Fn() -> String,
    v: f64,
    ok: impl FnOnce(f64) -> bool,
    why: &str,
) -> Result<f64> {
    finite(&what, v)?;
    if ok(v) {
        Ok(v)
    } else {
        Err(SimError::OutOfRange {
            what: what(),
            value: v,
            why: why.to_string(),
        })
    }
}
