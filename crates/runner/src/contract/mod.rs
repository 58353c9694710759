//! The JSON reports: the tool's interface, one module per report kind.
//!
//! These types are separate from the library types they are filled from, so
//! a refactoring inside `hmcvt-doe` or `hmcvt-sim` does not change the JSON;
//! every report carries [`SCHEMA_VERSION`] and its JSON Schema is committed
//! in `docs/schema/` (`hmcvt schema`; a test fails when it goes stale). The
//! renderers ([`crate::render`]) read only these types, so a table, a page
//! and the JSON cannot disagree.

pub mod analyze;
pub mod calibration;
pub mod continuous;
pub mod design;
pub mod indices;
pub mod published;
pub mod run;
pub mod simulate;
pub mod sweep;
pub mod taguchi;

/// Version of the report formats. Bump it on any incompatible change.
pub const SCHEMA_VERSION: u32 = 2;
