//! The core's integration tests in one test binary (one link instead of one per file),
//! a module per subject.
mod common;
mod pair_reference;

mod conservation;
mod determinism;
mod diffusion;
mod mdbc;
mod neighbour_lists;
mod numerics;
mod hybrid_bed;
mod pressure_split;
