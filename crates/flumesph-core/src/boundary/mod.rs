//! Boundary treatments.
pub mod dynamic;
