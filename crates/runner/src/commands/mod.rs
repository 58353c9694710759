//! The subcommands: each module owns its clap arguments and its command
//! function, which reads the inputs, computes and returns what it prints.

pub mod analyze;
pub(crate) mod array;
pub(crate) mod array_columns;
pub mod calibrate;
pub(crate) mod check;
pub(crate) mod format;
pub mod indices;
pub mod noise;
pub mod ranges;
pub mod reproduce;
pub mod run;
pub mod schema;
pub mod sheet;
pub mod simulate;
pub mod sweep;
