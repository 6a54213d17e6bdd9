//! Errors of the core. The binding crate maps them to Python exceptions in one place.
use std::fmt;

use crate::Real;

#[derive(Debug, Clone, PartialEq)]
pub enum CoreError {
    /// A configuration or geometry value the solver cannot use.
    InvalidConfig { field: String, message: String },
    /// A checkpoint that cannot be restored into this solver.
    Checkpoint(String),
    /// The run blew up: which quantity, where and when.
    Instability {
        time: Real,
        step: u64,
        particle: u64,
        field: String,
        value: Real,
        hint: String,
    },
}

impl CoreError {
    pub fn config(field: &str, message: impl Into<String>) -> Self {
        CoreError::InvalidConfig {
            field: field.to_string(),
            message: message.into(),
        }
    }
}

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoreError::InvalidConfig { field, message } => write!(f, "{field}: {message}"),
            CoreError::Checkpoint(message) => write!(f, "{message}"),
            // the hint is a field of its own: the command line prints it on its own line
            CoreError::Instability { time, step, particle, field, value, .. } => write!(
                f,
                "instability at t = {time:.6} s (step {step}): particle {particle} has {field} = {value:e}"
            ),
        }
    }
}

impl std::error::Error for CoreError {}
