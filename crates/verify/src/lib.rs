//! Numerical verdicts on BRDFs.
#![doc = "(crate docs are completed below)"]

pub mod directions;
pub mod integrate;
