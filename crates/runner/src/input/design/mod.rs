//! Design files (`designs/*.json`): load, validate, expand into runs.
//!
//! A design says which shift is studied under which operating condition,
//! which clutches switch together as one factor and at which level times,
//! which clutches are commanded at fixed times, which runs are made (an
//! orthogonal array by name, or explicit runs), which shift-quality indices
//! are analysed with which goal and weight, and optionally what the study
//! published for it. The format is documented in `docs/design.md` and its
//! JSON Schema is printed by `hmcvt schema`.
//!
//! Every error names the file and the place in it, as a JSON path:
//! `designs/x.json: factors[2].clutches[0]: unknown clutch "C9"`.

pub mod continuous;
mod goal;
mod load;
mod loaded;
mod noise;
mod numbers;
mod runs;
mod shifted;
mod types;
mod validate;

pub use load::{AnyDesign, load, load_any, load_transmission, parse, reader};
pub use loaded::{Loaded, RunPlan};
pub use noise::{DesignNoise, OuterArray, OuterFactor};
pub use numbers::RUN_FIGURES;
pub use shifted::{SameSchedule, same_schedules};
pub use types::{
    Design, Experiment, FactorSpec, FixedCommand, IndexSpec, PublishedFigures, Quantity, ShiftSpec,
    SolverSpec, TransmissionRef,
};
pub(crate) use validate::is_file_name;
