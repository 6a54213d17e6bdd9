//! Sub-particle-scale (SPS) turbulence: the eddy viscosity closures, the SPS stress, and the
//! closure as the solver applies it.
pub mod closure;
pub mod mixing_length;
pub mod sps_stress;
