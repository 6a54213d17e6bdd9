//! Boundary treatments.
pub mod dynamic;
pub mod modified;
