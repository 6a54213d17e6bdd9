//! Viscous terms of the momentum equation.
pub mod lo_shao_2002;
pub mod monaghan_1992;
