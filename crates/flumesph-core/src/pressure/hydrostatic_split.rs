//! `numerics.pressure_gradient = "split"`: the symmetric pressure term on what is left of P
//! after a hydrostatic reference P_r(y), with −∇P_r/ρ added exactly:
//!
//!   dv_a/dt = −Σ_b m_b (P'_a/ρ_a² + P'_b/ρ_b²) ∇_a W_ab − (1/ρ_a) dP_r/dy(y_a) ŷ,
//!   P' = P − P_r(y),  P_r(y) = ρ₀ g cosθ s(y_r − y),
//!
//! with y_r the still-water surface at start lowered by `split_margin` (m), and s the ramp
//! s(d) = 0 (d ≤ 0), d²/(2h) (0 < d < h), d − h/2 (d ≥ h), so that P_r and its gradient are
//! continuous. In the continuum the two parts add up to −∇P/ρ whatever P_r is. Between
//! disordered particles the symmetric form adds 2P times the kernel's zero-order residue
//! Σ V_b ∇W_ab (docs/research.md, "Lattice friction over the drag bed"); here that error is
//! carried by P' (of order ρ₀ g cosθ · margin below y_r) instead of the full hydrostatic
//! pressure. The pair terms stay antisymmetric, so momentum along the bed is conserved; the
//! reference acts along y only. The margin keeps P' positive (no tensile clumping) under
//! the surface's waves and the acoustic noise. Walls (mDBC) carry the same reference, so their
//! pressure seen by the fluid is P'_w.
use crate::Real;

/// The reference of a flume: y_r, m; ρ₀ g cosθ, Pa/m; the ramp width h, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split {
    pub surface: Real,
    pub rho0_g: Real,
    pub h: Real,
}

impl Split {
    /// P_r(y), Pa.
    #[inline(always)]
    pub fn pressure(&self, y: Real) -> Real {
        let d = self.surface - y;
        let s = if d <= 0.0 {
            0.0
        } else if d < self.h {
            0.5 * d * d / self.h
        } else {
            d - 0.5 * self.h
        };
        self.rho0_g * s
    }

    /// −(1/ρ) dP_r/dy at y, m/s² (along +y).
    #[inline(always)]
    pub fn acceleration(&self, y: Real, rho: Real) -> Real {
        let d = (self.surface - y).clamp(0.0, self.h);
        self.rho0_g * (d / self.h) / rho
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_is_continuous_and_its_force_is_its_gradient() {
        let s = Split { surface: 0.1, rho0_g: 9810.0, h: 0.004 };
        let rho = 1000.0;
        for i in 0..400 {
            let y = 0.08 + i as Real * 1.0e-4;
            let e = 1.0e-7;
            let dpdy = (s.pressure(y + e) - s.pressure(y - e)) / (2.0 * e);
            // a central difference across the ramp's ends (y_r, y_r − h), where the curvature
            // jumps by 1/h, is off by up to ρ₀g e/(4hρ) ≈ 6·10⁻⁵ m/s²
            assert!((s.acceleration(y, rho) + dpdy / rho).abs() < 1.0e-4, "y {y}");
        }
        // deep down: the hydrostatic pressure of the surface y_r − h/2, and ρ₀g/ρ
        assert!((s.pressure(0.0) - 9810.0 * (0.1 - 0.002)).abs() < 1e-9);
        assert_eq!(s.acceleration(0.0, rho), 9.81);
        assert_eq!((s.pressure(0.2), s.acceleration(0.2, rho)), (0.0, 0.0));
    }
}
