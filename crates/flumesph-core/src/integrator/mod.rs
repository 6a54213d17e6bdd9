//! Time integration.
pub mod predictor_corrector;
