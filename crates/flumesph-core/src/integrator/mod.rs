//! Time integration.
pub mod predictor_corrector;
pub mod verlet;
