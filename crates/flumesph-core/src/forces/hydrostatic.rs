//! numerics.hydrostatic_split: the pair term takes the pressure less its hydrostatic part,
//! and the hydrostatic part's force is added exactly.
//!
//! −∇P/ρ = −∇P′/ρ − ∇P_h/ρ with P_h(y) = ρ₀ g cosθ (H − y)⁺ below the laid-out surface H.
//! The symmetric pair term Σ_b m_b (P_a/ρ_a² + P_b/ρ_b²)∇_a W_ab is exact for a uniform
//! pressure only on an ordered arrangement: on a disordered and sheared one the pairs lean
//! along the shear, and the band-mean pressure pushes the faster layer back, a stress that
//! grows with the pressure (docs/validation.md, "The resolved bed"). On P′ = P − P_h it
//! acts on what is left of the pressure (waves, the dynamic part), and −∇P_h/ρ_a =
//! ρ₀ g cosθ/ρ_a (y_a < H) holds the water up with no pair in it. The pair forces stay
//! antisymmetric (momentum is conserved between particles); the added force is along y only.
//! H is fixed: taken from the state instead (the mean column top, each evaluation) the layer
//! ran away (docs/validation.md).
use crate::Real;

/// The hydrostatic part taken out of the pair term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatic {
    /// ρ₀ g cosθ, Pa/m.
    pub rho0_g: Real,
    /// H, m above the flume bed.
    pub surface: Real,
}

impl Hydrostatic {
    /// From ρ₀, the bed-normal gravity component g_y (negative) and H; None when off.
    pub fn new(split: bool, rho0: Real, gravity_y: Real, surface: Option<Real>) -> Option<Self> {
        match (split, surface) {
            (true, Some(h)) => Some(Hydrostatic { rho0_g: -rho0 * gravity_y, surface: h }),
            _ => None,
        }
    }

    /// P_h at height y, Pa.
    #[inline(always)]
    pub fn pressure(&self, y: Real) -> Real {
        self.rho0_g * (self.surface - y).max(0.0)
    }

    /// −(1/ρ) ∂P_h/∂y at height y for a particle of density ρ, m/s².
    #[inline(always)]
    pub fn support(&self, y: Real, rho: Real) -> Real {
        if y < self.surface {
            self.rho0_g / rho
        } else {
            0.0
        }
    }
}

/// The pressure the pair term sees for a particle at height y with pressure P. A wall
/// pushes and never pulls: with the whole pressure its density is kept at ρ ≥ ρ₀
/// (boundary/dynamic.rs), so P ≥ 0; with the split its P − P_h is kept ≥ 0 likewise.
#[inline(always)]
pub fn pair_pressure(split: Option<Hydrostatic>, p: Real, y: Real, wall: bool) -> Real {
    match split {
        Some(h) if wall => (p - h.pressure(y)).max(0.0),
        Some(h) => p - h.pressure(y),
        None => p,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn takes_out_the_hydrostatic_pressure_and_gives_back_its_force() {
        let h = Hydrostatic::new(true, 1000.0, -9.81, Some(0.05)).unwrap();
        assert!((h.pressure(0.01) - 1000.0 * 9.81 * 0.04).abs() < 1e-9);
        assert_eq!(h.pressure(0.06), 0.0);
        // −(1/ρ)∂P_h/∂y = ρ₀g/ρ below H, nothing above; with ρ = ρ₀ it cancels g cosθ
        assert!((h.support(0.01, 1000.0) - 9.81).abs() < 1e-12);
        assert_eq!(h.support(0.051, 1000.0), 0.0);
        // a particle at the hydrostatic pressure of its height sees none in the pair term
        assert!(pair_pressure(Some(h), 1000.0 * 9.81 * 0.02, 0.03, false).abs() < 1e-9);
        assert_eq!(pair_pressure(None, 12.5, 0.03, false), 12.5);
        // below its hydrostatic pressure a fluid particle pulls, a wall does not
        assert!((pair_pressure(Some(h), 0.0, 0.03, false) + 1000.0 * 9.81 * 0.02).abs() < 1e-9);
        assert_eq!(pair_pressure(Some(h), 0.0, 0.03, true), 0.0);
        assert!(Hydrostatic::new(false, 1000.0, -9.81, Some(0.05)).is_none());
        assert!(Hydrostatic::new(true, 1000.0, -9.81, None).is_none());
    }
}
