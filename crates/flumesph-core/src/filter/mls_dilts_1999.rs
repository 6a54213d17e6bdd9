//! Moving-least-squares density filter (Dilts 1999, Int. J. Numer. Meth. Eng. 44,
//! 1115-1155; Colagrossi & Landrini 2003, J. Comput. Phys. 191, 448-475):
//! ρ_a ← Σ_b m_b W^MLS_ab, W^MLS_ab = [β₀ + β₁ₓ x_ab + β₁ᵧ y_ab] W_ab, β = A⁻¹ (1, 0, 0)ᵀ,
//! A = Σ_b W_ab (m_b/ρ_b) Ã_ab, Ã_ab = [[1, x_ab, y_ab], [x_ab, x_ab², x_ab y_ab], [y_ab, x_ab y_ab, y_ab²]].
//! Because ρ_a is linear in β, one pass accumulates A and Σ m_b W (1, x_ab, y_ab).
//! Coordinates are scaled by 1/h so that A is dimensionless and its conditioning can be
//! judged by one threshold: when det A < `DET_MIN`·A₀₀³ (an isolated or nearly collinear
//! neighbourhood, e.g. a splash), the caller falls back to Shepard.
use crate::Real;

/// Relative determinant below which A is treated as singular. In the bulk of a lattice
/// with h = 1.5Δx, det A / A₀₀³ ≈ 0.09 (cubic spline); at a flat free surface ≈ 0.02.
pub const DET_MIN: Real = 1e-4;

#[derive(Debug, Clone, Copy, Default)]
pub struct Sums {
    /// A₀₀, A₀₁, A₀₂, A₁₁, A₁₂, A₂₂ (scaled by 1/h).
    pub a: [Real; 6],
    /// Σ m W, Σ m W x/h, Σ m W y/h.
    pub m_w: Real,
    pub m_wx: Real,
    pub m_wy: Real,
}

impl Sums {
    #[inline(always)]
    /// Adds neighbour b (mass, volume, r_ab = (dx, dy), W_ab) with `inv_h` = 1/h.
    pub fn add(&mut self, mass: Real, vol: Real, dx: Real, dy: Real, w: Real, inv_h: Real) {
        let x = dx * inv_h;
        let y = dy * inv_h;
        let vw = vol * w;
        self.a[0] += vw;
        self.a[1] += vw * x;
        self.a[2] += vw * y;
        self.a[3] += vw * x * x;
        self.a[4] += vw * x * y;
        self.a[5] += vw * y * y;
        let mw = mass * w;
        self.m_w += mw;
        self.m_wx += mw * x;
        self.m_wy += mw * y;
    }
}

/// The MLS density, or None when A is near-singular.
#[inline(always)]
pub fn density(s: &Sums) -> Option<Real> {
    let [a00, a01, a02, a11, a12, a22] = s.a;
    // First column of the cofactor matrix of the symmetric A.
    let c00 = a11 * a22 - a12 * a12;
    let c01 = -(a01 * a22 - a12 * a02);
    let c02 = a01 * a12 - a11 * a02;
    let det = a00 * c00 + a01 * c01 + a02 * c02;
    if !(det > DET_MIN * a00 * a00 * a00) {
        return None;
    }
    let (b0, b1, b2) = (c00 / det, c01 / det, c02 / det);
    Some(b0 * s.m_w + b1 * s.m_wx + b2 * s.m_wy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_linear_density_field() {
        // MLS is exact for a linear density: particles on a lattice with ρ(x, y) = ρ₀(1 + αx + βy),
        // mass m = ρ V. The reconstruction at the centre gives ρ(0, 0) to rounding.
        let (dx, h) = (1.0e-3, 1.5e-3);
        let k = crate::kernel::Kernel::new(crate::config::KernelKind::CubicSpline, h);
        let rho_at = |x: Real, y: Real| 1000.0 * (1.0 + 20.0 * x - 35.0 * y);
        let mut s = Sums::default();
        for i in -4..=4 {
            for j in -4..=1 {
                // one-sided in y: a free surface just above the centre
                let (x, y) = (i as Real * dx, j as Real * dx);
                let r = (x * x + y * y).sqrt();
                let rho = rho_at(x, y);
                let vol = dx * dx;
                s.add(rho * vol, vol, -x, -y, k.w(r), 1.0 / h);
            }
        }
        let rho = density(&s).unwrap();
        assert!((rho - rho_at(0.0, 0.0)).abs() < 1e-9 * 1000.0, "{rho}");
        // Shepard is not exact one-sided on a gradient.
        assert!((super::super::shepard::density(&s) - rho_at(0.0, 0.0)).abs() > 1e-4);
    }

    #[test]
    fn singular_falls_back() {
        let mut s = Sums::default();
        s.add(1.0, 1e-3, 0.0, 0.0, 1.0, 1.0);
        assert!(density(&s).is_none());
    }
}
