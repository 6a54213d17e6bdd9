//! Density diffusion in the continuity equation (δ-SPH): Molteni & Colagrossi (2009), and
//! Fourtakas et al. (2019), which removes the hydrostatic part of the density difference.
pub mod molteni_colagrossi_2009;
