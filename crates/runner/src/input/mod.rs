//! The files the tool reads, each parsed into a typed value whose errors
//! name the file and the place in it (exit status 2).

pub mod array;
pub mod calibration;
pub mod design;
pub mod embedded;
pub(crate) mod file;
pub(crate) mod fnv;
pub(crate) mod json;
pub mod kind;
pub(crate) mod limits;
pub mod noise;
pub mod published;
pub mod responses;
pub mod sweep;
