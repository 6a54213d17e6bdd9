//! The rough bed of packed spheres (paper §2.5).
pub mod drag;
