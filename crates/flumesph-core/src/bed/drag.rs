//! Sphere-bed drag force (Gabreil et al. 2018, Eq. 14-16): F_d = ½ ρ C_d A_d U_d², acting on
//! fluid particles inside the roughness layer 0 ≤ y ≤ h_d. Spheres of diameter D (r = D/2)
//! have their tops at y = h_d; at height y the half chord of the sphere section is
//! l_r(y) = [r² − (y + r − h_d)²]^½ and a particle strip of height Δx sees the area
//! A_d = 2 l_r Δx (per unit width b). Spread over the particle's volume Δx·Δx·b, the
//! acceleration is
//! f_drag,a = −C_d l_r(y_a) u_a |u_a| / (Δx b)          (paper form, default)
//! Summed over a column of particles, this drag per unit bed area is
//! ρ C_d Σ_j l_r(y_j) u_j² ≈ (ρ C_d/Δx) ∫₀^{h_d} l_r u² dy: it grows as 1/Δx. The
//! resolution-independent variant replaces the particle's Δx in the denominator by a fixed
//! length Δx_ref (default the paper's 1.5 mm), f = −C_d l_r u|u| / (Δx_ref b), so the drag
//! per unit bed area does not change with Δx and equals the paper's at Δx = Δx_ref.
//! C_d [-] (0.8), D [m], h_d [m], b [m], u [m/s].
use crate::Real;

/// The paper's particle spacing, where the two forms of the drag coincide, m.
pub const REFERENCE_DX: Real = 0.0015;

/// Half chord l_r(y) of a sphere of radius `r` whose top is at `h_d`, m (0 outside).
#[inline(always)]
pub fn half_chord(y: Real, r: Real, h_d: Real) -> Real {
    if y < 0.0 || y > h_d {
        return 0.0;
    }
    let z = y + r - h_d;
    let s = r * r - z * z;
    if s > 0.0 {
        s.sqrt()
    } else {
        0.0
    }
}

/// Streamwise drag acceleration on a fluid particle, m/s².
#[inline(always)]
pub fn acceleration(y: Real, u: Real, d: Real, h_d: Real, cd: Real, dx: Real, b: Real) -> Real {
    let lr = half_chord(y, 0.5 * d, h_d);
    -cd * lr * u * u.abs() / (dx * b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_chord_hand_values() {
        // D = 25 mm, h_d = 10 mm: sphere centre at y = h_d − r = −2.5 mm.
        let (r, hd) = (0.0125, 0.010);
        assert!(half_chord(hd, r, hd) < 1e-9); // the top: zero chord (to rounding of r² − z²)
                                               // y = 0 → z = y + r − h_d = 2.5 mm above the centre → l_r = (12.5² − 2.5²)^½ mm.
        assert!(
            (half_chord(0.0, r, hd) - (0.0125f64.powi(2) - 0.0025f64.powi(2)).sqrt()).abs() < 1e-15
        );
        // y = 5 mm → z = 7.5 mm → l_r = (12.5² − 7.5²)^½ = 10 mm.
        assert!((half_chord(0.005, r, hd) - 0.010).abs() < 1e-15);
        assert_eq!(half_chord(0.011, r, hd), 0.0);
        assert_eq!(half_chord(-0.001, r, hd), 0.0);
    }

    #[test]
    fn acceleration_hand_value() {
        // y = 5 mm, u = 0.2 m/s, C_d = 0.8, Δx = 1.5 mm, b = 1 m:
        // l_r = 10 mm → f = −0.8·0.010·0.04/0.0015 = −0.213333 m/s².
        let f = acceleration(0.005, 0.2, 0.025, 0.010, 0.8, 0.0015, 1.0);
        assert!((f + 0.21333333333333333).abs() < 1e-12, "{f}");
        assert!(acceleration(0.005, -0.2, 0.025, 0.010, 0.8, 0.0015, 1.0) > 0.0); // opposes u
        assert_eq!(
            acceleration(0.012, 0.2, 0.025, 0.010, 0.8, 0.0015, 1.0),
            0.0
        );
    }
}
