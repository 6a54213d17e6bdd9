//! The kernel-gradient-corrected pressure gradient (Bonet & Lok 1999, Comput. Methods Appl.
//! Mech. Eng. 180, 97-115, in the difference form of Randles & Libersky 1996), for
//! `numerics.pressure_gradient = "corrected"`:
//!   −(∇P/ρ)_a = −(1/ρ_a) B_a Σ_b V_b (P_b − P_a) ∇_a W_ab,
//!   B_a = M_a⁻¹,  M_a = Σ_b V_b (r_b − r_a) ⊗ ∇_a W_ab,
//! over fluid and wall neighbours, V_b = m_b/ρ_b. It is exact for any linear pressure field on
//! any particle arrangement: a hydrostatic pressure gives ρ g and nothing else, where the
//! symmetric form −Σ_b m_b (P_a/ρ_a² + P_b/ρ_b²) ∇_a W_ab adds 2(P_a/ρ_a)∇C_a, the kernel's
//! zero-order residue ∇C = Σ_b V_b ∇W_ab ≠ 0 between disordered particles times the pressure,
//! the numerical stress docs/research.md measures (Wang & Hu 2025, arXiv 2507.18210, trace
//! the dissipation of free-surface SPH to that product). The price: the pair forces are not
//! antisymmetric, so momentum is conserved only as far as the gradient is accurate, and a
//! uniform pressure no longer pushes crowded particles apart; the transport-velocity shift
//! (shifting.rs) keeps them ordered instead. At the free surface the difference form is
//! unstable (a standing wave's surface row broke up within 0.015 s at Δx = 2.5 mm): particles
//! whose ∇·r is below `numerics.shifting_surface` (1.9; 2 inside the fluid), the band whose
//! kernel the surface truncates, keep the symmetric form, where P → 0 and the residue's
//! product with it is small anyway.
//!
//! With ∇_a W_ab = F r_ab (r_ab = r_a − r_b), M_a = −Σ_b V_b F r_ab ⊗ r_ab is symmetric: the
//! pair loop sums its three entries and G = Σ_b V_b (P_b − P_a) F r_ab; `acceleration` solves
//! the 2 × 2 system. Where the support is too empty for M to be inverted safely (det M below
//! `MIN_DET` of the full support's 1: a particle alone or in a thin sheet of spray), B = I.
use crate::lane::Lane;
use crate::Real;

/// det M below which B = I (the full support's M is the identity, det 1; a flat free surface
/// halves one eigenvalue, det ≈ 0.5).
pub const MIN_DET: Real = 0.1;

/// Adds one pair to lane k of the sums (m_xx, m_xy, m_yy) and (G_x, G_y): `vol` V_b, `dp`
/// P_b − P_a, `fdx`, `fdy` the kernel gradient F r_ab, `dx`, `dy` r_ab.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn add_pair<F: Lane, const L: usize>(m: &mut [[F; L]; 3], g: &mut [[F; L]; 2], k: usize, vol: F, dp: F, dx: F, dy: F, fdx: F, fdy: F) {
    let vfdx = vol * fdx;
    m[0][k] = (-vfdx).mul_add(dx, m[0][k]);
    m[1][k] = (-vfdx).mul_add(dy, m[1][k]);
    m[2][k] = (-(vol * fdy)).mul_add(dy, m[2][k]);
    let vdp = vol * dp;
    g[0][k] = vdp.mul_add(fdx, g[0][k]);
    g[1][k] = vdp.mul_add(fdy, g[1][k]);
}

/// −(1/ρ_a) M⁻¹ G, m/s² (B = I where det M < MIN_DET).
#[inline(always)]
pub fn acceleration(m: [Real; 3], g: [Real; 2], rho: Real) -> [Real; 2] {
    let det = m[0] * m[2] - m[1] * m[1];
    let (gx, gy) = if det >= MIN_DET {
        ((m[2] * g[0] - m[1] * g[1]) / det, (m[0] * g[1] - m[1] * g[0]) / det)
    } else {
        (g[0], g[1])
    };
    [-gx / rho, -gy / rho]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Kernel;
    use crate::config::KernelKind;

    #[test]
    fn a_linear_pressure_gives_its_gradient_on_a_disordered_patch() {
        // particles jittered by up to ±0.3 Δx around a lattice, P = 100 + 3000 x − 9810 y:
        // the corrected sum gives ∇P/ρ exactly (to rounding), the plain difference sum not
        let dx = 1e-3;
        let kernel = Kernel::new(KernelKind::WendlandC2, 1.5 * dx);
        let mut pts = Vec::new();
        let mut s: u64 = 7;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real - 0.5
        };
        for j in -4..=4 {
            for i in -4..=4 {
                pts.push(((i as Real + 0.6 * rnd()) * dx, (j as Real + 0.6 * rnd()) * dx));
            }
        }
        let pressure = |x: Real, y: Real| 100.0 + 3000.0 * x - 9810.0 * y;
        let (rho, vol) = (1000.0, dx * dx);
        let a = pts[pts.len() / 2];
        let (mut m, mut g) = ([[0.0]; 3], [[0.0]; 2]);
        for &b in &pts {
            let (rx, ry) = (a.0 - b.0, a.1 - b.1);
            let r = (rx * rx + ry * ry).sqrt();
            if r == 0.0 || r >= kernel.support() {
                continue;
            }
            let f = kernel.f(r);
            add_pair::<Real, 1>(&mut m, &mut g, 0, vol, pressure(b.0, b.1) - pressure(a.0, a.1), rx, ry, f * rx, f * ry);
        }
        let (m, g) = (m.map(|v| v[0]), g.map(|v| v[0]));
        let acc = acceleration(m, g, rho);
        assert!((acc[0] + 3.0).abs() < 1e-9 && (acc[1] - 9.81).abs() < 1e-9, "{acc:?}");
        let plain = acceleration([1.0, 0.0, 1.0], g, rho);
        assert!((plain[1] - 9.81).abs() > 1e-3, "the disorder must matter uncorrected: {plain:?}");
        // an empty support: B = I
        assert_eq!(acceleration([0.0; 3], [2.0, 4.0], 2.0), [-1.0, -2.0]);
    }
}
