//! Mixing-length eddy viscosity of the paper (Gabreil et al. 2018, Eq. 12-13; Nezu &
//! Nakagawa 1993; Stansby 2003): ν_t = l_m² |S| with
//! l_m = κ y for 0 < y/H ≤ λ/κ, l_m = λ H for λ/κ < y/H (κ = 0.41, λ = 0.09),
//! y [m] above the zero-velocity level (the datum), H [m] the total depth above it.
use crate::Real;

/// l_m(y; H), m. Below the datum l_m = 0.
#[inline(always)]
pub fn mixing_length(y: Real, depth: Real, kappa: Real, lambda: Real) -> Real {
    if y <= 0.0 || depth <= 0.0 {
        0.0
    } else if y <= (lambda / kappa) * depth {
        kappa * y
    } else {
        lambda * depth
    }
}

#[inline(always)]
pub fn nu_t(y: Real, depth: Real, kappa: Real, lambda: Real, s: Real) -> Real {
    let l = mixing_length(y, depth, kappa, lambda);
    l * l * s
}

/// The highest fluid particle of each x-bin plus `half_dy`, −∞ where a bin holds none. Bins
/// are `bin_width` wide from `x0`; a particle left of the first bin counts in it, one right of
/// the last in the last. The statistics' surface elevation reads this too (flumesph.statistics).
#[allow(clippy::too_many_arguments)]
pub fn column_tops(x: &[Real], y: &[Real], is_fluid: &[bool], bin_width: Real, x0: Real, nbins: usize, half_dy: Real, out: &mut Vec<Real>) {
    out.clear();
    out.resize(nbins, Real::NEG_INFINITY);
    for i in 0..x.len() {
        if !is_fluid[i] {
            continue;
        }
        let b = (((x[i] - x0) / bin_width).floor().max(0.0) as usize).min(nbins - 1);
        out[b] = out[b].max(y[i] + half_dy);
    }
}

/// Local column depth: the free surface of each x-bin taken as the highest fluid
/// particle in the bin plus Δx/2 (the particle's own half-cell, `column_tops`), then the
/// maximum over the bin and its two neighbours so that one particle dipping below the
/// surface does not open a hole. Bins are `bin_width` wide; periodic in x when `periodic` is
/// set.
#[allow(clippy::too_many_arguments)]
pub fn column_surface(
    x: &[Real],
    y: &[Real],
    is_fluid: &[bool],
    bin_width: Real,
    x0: Real,
    nbins: usize,
    periodic: bool,
    half_dx: Real,
    out: &mut Vec<Real>,
) {
    column_tops(x, y, is_fluid, bin_width, x0, nbins, half_dx, out);
    let raw = out.clone();
    for b in 0..nbins {
        let left = if b > 0 {
            raw[b - 1]
        } else if periodic {
            raw[nbins - 1]
        } else {
            raw[b]
        };
        let right = if b + 1 < nbins {
            raw[b + 1]
        } else if periodic {
            raw[0]
        } else {
            raw[b]
        };
        out[b] = raw[b].max(left).max(right);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_values() {
        // H = 0.05 m: switch at y = (0.09/0.41)·0.05 = 0.010976 m.
        let (k, l, h) = (0.41, 0.09, 0.05);
        assert!((mixing_length(0.005, h, k, l) - 0.00205).abs() < 1e-15);
        assert!((mixing_length(0.02, h, k, l) - 0.0045).abs() < 1e-15);
        assert!((mixing_length(0.05, h, k, l) - 0.0045).abs() < 1e-15);
        assert_eq!(mixing_length(-0.001, h, k, l), 0.0);
        // Continuous at the switch.
        let ys = (l / k) * h;
        assert!(
            (mixing_length(ys, h, k, l) - mixing_length(ys * (1.0 + 1e-12), h, k, l)).abs() < 1e-12
        );
        // ν_t = l_m² |S|: y = 0.005, |S| = 10/s → (0.00205)²·10.
        assert!((nu_t(0.005, h, k, l, 10.0) - 0.00205f64.powi(2) * 10.0).abs() < 1e-18);
    }
}
