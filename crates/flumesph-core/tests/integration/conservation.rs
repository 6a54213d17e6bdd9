//! Conservation by the assembled pair terms: zero net force on a uniform lattice, momentum
//! conserved by the pair sums (also with the shift in the continuity equation), mass exactly
//! constant.
use flumesph_core::config::{FilterKind, KernelKind, ViscosityKind};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{ParticleKind, Particles, Real, Solver, SolverConfig};

use crate::common::*;

#[test]
fn uniform_pressure_lattice_has_zero_net_force() {
    // A lattice at uniform density ρ = 1005 kg/m³ (P ≈ 1.8 kPa), no gravity: every interior
    // neighbourhood is symmetric, so Σ_b m_b (P_a/ρ_a² + P_b/ρ_b² + R f⁴) ∇_a W_ab = 0 to
    // rounding. Scale: the acceleration the same pressure would give one-sided, P/(ρΔx).
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        let dx = 1.0e-3;
        let mut c = SolverConfig::with_dx(dx);
        c.kernel = kind;
        c.gravity = [0.0, 0.0];
        c.threads = 1;
        let mut p = Particles::default();
        for j in 0..20 {
            for i in 0..20 {
                p.push(
                    (i as Real + 0.5) * dx,
                    (j as Real + 0.5) * dx,
                    0.0,
                    0.0,
                    1005.0,
                    1005.0 * dx * dx,
                    ParticleKind::Fluid,
                );
            }
        }
        let s = Solver::new(c, p).unwrap();
        let (rates, p) = (s.rates(), &s.particles);
        let pressure = s.eos().pressure(1005.0);
        let scale = pressure / 1005.0 / dx; // a one-sided pressure gradient, m/s²
        let mut worst: Real = 0.0;
        for i in 0..p.len() {
            let (x, y) = (p.x[i], p.y[i]);
            if x > 0.006 && x < 0.014 && y > 0.006 && y < 0.014 {
                worst = worst.max(rates[i].ax.abs()).max(rates[i].ay.abs());
            }
        }
        assert!(
            worst < 1e-10 * scale,
            "{kind:?}: |a| = {worst} vs scale {scale}"
        );
        assert!(p.p[0] > 1000.0);
    }
}

#[test]
fn momentum_is_conserved_by_the_pair_terms() {
    // Free fluid patch, no gravity, no walls: Σ_a m_a dv_a/dt = 0 because every pair term
    // is antisymmetric. Tolerance: rounding of ~N·k terms of magnitude max|m a|.
    for kernel in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for viscosity in [ViscosityKind::Laminar, ViscosityKind::Artificial] {
            let dx = 1.0e-3;
            let mut c = config_all_terms(dx, kernel);
            c.viscosity = viscosity;
            let mut s = Solver::new(c, random_patch(20, 15, dx, 7)).unwrap();
            for _ in 0..3 {
                s.step().unwrap(); // so that the lagged SPS stress is non-zero
            }
            let (rates, p) = (s.rates(), &s.particles);
            let (mut fx, mut fy, mut fmax) = (0.0, 0.0, 0.0 as Real);
            for i in 0..p.len() {
                fx += p.mass[i] * rates[i].ax;
                fy += p.mass[i] * rates[i].ay;
                fmax = fmax
                    .max((p.mass[i] * rates[i].ax).abs())
                    .max((p.mass[i] * rates[i].ay).abs());
            }
            let tol = 1e-12 * fmax * p.len() as Real;
            assert!(
                fx.abs() < tol && fy.abs() < tol,
                "{kernel:?} {viscosity:?}: Σ m a = ({fx:e}, {fy:e}), max {fmax:e}"
            );
            assert!(p.tau_xy.iter().any(|t| *t != 0.0));
        }
    }
}

#[test]
fn the_shift_in_the_continuity_equation_keeps_momentum() {
    // With numerics.shifting_continuity a shifted particle carries its mass and its momentum
    // along u_s, so there is no velocity correction and Σ_a m_a dv_a/dt stays 0 (tolerance as
    // above). With the correction (u_s·∇)v (the option off) the same patch gets a net force
    // Σ m (u_s·∇)v: asserted above 1e-6 of Σ |m a|, so this test can tell the two apart.
    let dx = 1.0e-3;
    for continuity in [true, false] {
        let mut c = config_all_terms(dx, KernelKind::WendlandC2);
        c.shifting = 2.0;
        c.shifting_continuity = continuity;
        let mut s = Solver::new(c, random_patch(20, 15, dx, 7)).unwrap();
        for _ in 0..3 {
            s.step().unwrap();
        }
        let (rates, p) = (s.rates(), &s.particles);
        let (mut fx, mut fy, mut fabs, mut fmax) = (0.0, 0.0, 0.0, 0.0 as Real);
        for i in 0..p.len() {
            let (x, y) = (p.mass[i] * rates[i].ax, p.mass[i] * rates[i].ay);
            (fx, fy, fabs, fmax) = (fx + x, fy + y, fabs + x.abs() + y.abs(), fmax.max(x.abs()).max(y.abs()));
        }
        let shifted = rates.iter().filter(|r| r.shift != [0.0, 0.0]).count();
        assert!(shifted > p.len() / 4, "{shifted} of {} shifted", p.len());
        let net = fx.abs() + fy.abs();
        if continuity {
            assert!(net < 1e-12 * fmax * p.len() as Real, "Σ m a = ({fx:e}, {fy:e}), max {fmax:e}");
        } else {
            assert!(net > 1e-6 * fabs, "the correction should leave a net force: Σ m a = ({fx:e}, {fy:e}) of {fabs:e}");
        }
    }
}

#[test]
fn mass_is_exactly_constant() {
    let dx = 1.0e-3;
    let mut c = config_all_terms(dx, KernelKind::CubicSpline);
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 5;
    c.gravity = [0.0, -9.81];
    let spec = GeometrySpec::Tank {
        length: 0.03,
        height: 0.03,
        fluid_blocks: vec![flumesph_core::geometry::Block {
            x: [0.0, 0.015],
            y: [0.0, 0.02],
        }],
    };
    let mut s = Solver::from_geometry(c, &spec, 2, &InitialVelocity::Rest).unwrap();
    let before = s.particles.mass.clone();
    let ids = s.particles.id.clone();
    let total: Real = before.iter().sum();
    for _ in 0..50 {
        s.step().unwrap();
    }
    // Masses never change; particles are reordered, so compare by id.
    let mut by_id = vec![0.0; before.len()];
    for (k, &id) in s.particles.id.iter().enumerate() {
        by_id[id as usize] = s.particles.mass[k];
    }
    let mut orig = vec![0.0; before.len()];
    for (k, &id) in ids.iter().enumerate() {
        orig[id as usize] = before[k];
    }
    assert_eq!(by_id, orig);
    let diag = s.diagnostics();
    assert!((diag.total_mass - total).abs() <= 1e-12 * total);
    assert_eq!(diag.n_fluid + diag.n_wall, before.len());
}
