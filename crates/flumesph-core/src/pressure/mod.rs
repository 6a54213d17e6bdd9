//! The pressure-gradient term: the symmetric SPH form (in the pair loop, forces/pair.rs),
//! its kernel-gradient-corrected difference form (`corrected_gradient`), or the symmetric
//! form on the pressure less a hydrostatic reference (`hydrostatic_split`).
pub mod corrected_gradient;
pub mod hydrostatic_split;
