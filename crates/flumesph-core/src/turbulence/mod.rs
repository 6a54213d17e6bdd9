//! Sub-particle-scale (SPS) turbulence: the eddy viscosity closures and the SPS stress.
pub mod mixing_length;
pub mod sps_stress;
