//! Integration tests of hmcvt-sim.

mod common;
mod compliance;
mod continuous;
mod convergence;
mod domain;
mod energy;
mod errors;
mod hm_impact;
mod kinematics;
mod lockup;
mod simulator;
