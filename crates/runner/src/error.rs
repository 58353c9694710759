//! The one error the binary treats specially: bad input.
//!
//! Anything the user can fix (a file, a flag, a cell) is an [`InputError`]:
//! one line that names the file and the place, exit status 2. Everything
//! else is an internal failure, exit status 1.

use std::fmt;

/// A problem with the user's input, already phrased as one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Shorthand: an `anyhow::Error` carrying an [`InputError`].
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// A simulator error about one parameter as the place and the rule,
/// `load_torque_nm: 0: outside the physical domain [1, 10000] N·m`, so a
/// caller can put a file and a path in front of it; other errors as they
/// are.
pub fn sim_place(e: &hmcvt_sim::SimError) -> String {
    match e {
        hmcvt_sim::SimError::OutOfRange { what, value, why } => {
            format!("{what}: {}: {why}", crate::json_input::num(*value))
        }
        e => e.to_string(),
    }
}
