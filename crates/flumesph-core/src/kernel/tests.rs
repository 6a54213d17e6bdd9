use super::*;

const KINDS: [KernelKind; 2] = [KernelKind::CubicSpline, KernelKind::WendlandC2];

/// Lattice points (i dx + ox, j dx + oy) within 2h of the origin, each of area dx².
fn lattice(dx: Real, h: Real, ox: Real, oy: Real) -> Vec<(Real, Real)> {
    let n = (2.0 * h / dx).ceil() as i64 + 2;
    let mut pts = Vec::new();
    for i in -n..=n {
        for j in -n..=n {
            pts.push((i as Real * dx + ox, j as Real * dx + oy));
        }
    }
    pts
}

#[test]
fn normalisation_on_a_lattice() {
    // Σ W V ≈ 1 with V = Δx². For h = 1.5Δx the lattice quadrature of a smooth
    // compact kernel is accurate to well below 1 % (measured: < 0.3 % for both kernels,
    // any offset); 1 % leaves room without hiding a wrong α_D (which would be off by tens of %).
    for kind in KINDS {
        for (ox, oy) in [(0.0, 0.0), (0.3e-3, 0.1e-3), (0.5e-3, 0.5e-3)] {
            let dx = 1.0e-3;
            let k = Kernel::new(kind, 1.5 * dx);
            let sum: Real = lattice(dx, k.h, ox, oy)
                .iter()
                .map(|&(x, y)| k.w((x * x + y * y).sqrt()) * dx * dx)
                .sum();
            assert!(
                (sum - 1.0).abs() < 1e-2,
                "{kind:?} offset ({ox},{oy}): Σ W V = {sum}"
            );
        }
    }
}

#[test]
fn zero_first_moment_on_a_lattice() {
    // Σ ∇W V = 0 by symmetry on a lattice centred on the point: exact to rounding.
    for kind in KINDS {
        let dx = 1.0e-3;
        let k = Kernel::new(kind, 1.5 * dx);
        let (mut gx, mut gy) = (0.0, 0.0);
        for (x, y) in lattice(dx, k.h, 0.0, 0.0) {
            let r = (x * x + y * y).sqrt();
            // ∇_a W_ab at a = origin, r_ab = −(x, y).
            gx += k.f(r) * (-x) * dx * dx;
            gy += k.f(r) * (-y) * dx * dx;
        }
        let scale = k.f(0.5 * dx).abs() * dx * dx * dx;
        assert!(
            gx.abs() < 1e-12 * scale * 1e3 && gy.abs() < 1e-12 * scale * 1e3,
            "{kind:?}: ({gx}, {gy})"
        );
    }
}

#[test]
fn gradient_matches_finite_differences() {
    // Central differences with step 1e-6 h: truncation error ~ (1e-6)² relative, far
    // below the 1e-6 tolerance (away from the cubic spline's q = 1 knot, where W'' jumps).
    for kind in KINDS {
        let h = 1.0e-3;
        let k = Kernel::new(kind, h);
        for q in [0.05, 0.3, 0.7, 0.95, 1.05, 1.4, 1.9] {
            let r = q * h;
            let d = 1e-6 * h;
            let dwdr = (k.w(r + d) - k.w(r - d)) / (2.0 * d);
            let f = k.f(r) * r;
            assert!(
                (dwdr - f).abs() <= 1e-6 * f.abs().max(1e-3 * k.w(0.0) / h),
                "{kind:?} q={q}: {dwdr} vs {f}"
            );
            let (w, f2) = k.w_f(r);
            assert!((w - k.w(r)).abs() <= 1e-14 * k.w(0.0));
            assert!((f2 - k.f(r)).abs() <= 1e-14 * k.f(0.0).abs());
        }
        assert_eq!(k.w(2.0 * h), 0.0);
        assert_eq!(k.f(2.0 * h), 0.0);
    }
}

#[test]
fn integral_is_one() {
    // ∫ W dA = 1 by radial quadrature (midpoint, 20000 rings): error ~ 1e-8.
    for kind in KINDS {
        let h = 1.0;
        let k = Kernel::new(kind, h);
        let n = 20000;
        let dr = 2.0 * h / n as Real;
        let s: Real = (0..n)
            .map(|i| {
                let r = (i as Real + 0.5) * dr;
                k.w(r) * 2.0 * std::f64::consts::PI * r * dr
            })
            .sum();
        assert!((s - 1.0).abs() < 1e-6, "{kind:?}: ∫W = {s}");
    }
}

#[test]
fn branch_free_shapes_match_the_reference_form() {
    for q in [0.0001, 0.2, 0.99, 1.0, 1.01, 1.7, 1.999, 2.0, 2.5] {
        let (w, f) = CubicSplineShape::w_f(q, 1.0 / q);
        assert!((w - cubic_spline::shape(q)).abs() < 1e-14 && (f - cubic_spline::shape_f(q)).abs() < 1e-12, "cubic q={q}");
        let (w, f) = WendlandC2Shape::w_f(q, 1.0 / q);
        assert!((w - wendland_c2::shape(q)).abs() < 1e-14 && (f - wendland_c2::shape_f(q)).abs() < 1e-12, "wendland q={q}");
    }
}
