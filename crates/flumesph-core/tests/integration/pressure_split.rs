//! The split pressure term (pressure/hydrostatic_split.rs) on a still, jittered column: the
//! same flow as the symmetric form (the reference's gradient is added exactly), momentum
//! along x still conserved by the pair sums, and the zero-order error of the disordered
//! particles, which the symmetric form multiplies by the whole hydrostatic pressure, carried
//! by the pressure less the reference.
use flumesph_core::config::{KernelKind, PressureGradient};
use flumesph_core::{ParticleKind, Particles, Real, Solver, SolverConfig};

use crate::common::Lcg;

/// Rates of a column 60 Δx deep and 40 Δx long at rest, its particles jittered by ±0.1 Δx,
/// densities hydrostatic: (x, y, m, a_x, a_y) per fluid particle.
fn column(gradient: PressureGradient) -> (Vec<[Real; 5]>, Real) {
    let dx = 1.0e-3;
    let (nx, ny) = (40, 60);
    let depth = ny as Real * dx;
    let mut c = SolverConfig::with_dx(dx);
    c.kernel = KernelKind::WendlandC2;
    c.gravity = [0.0, -9.81];
    c.threads = 1;
    c.pressure_gradient = gradient;
    c.split_margin = 2.0 * c.h; // 3 mm: the reference ends 3 mm below the surface
    c.split_surface = Some(c.split_surface_below(depth));
    let mut rng = Lcg(11);
    let probe = Solver::new(SolverConfig { pressure_gradient: PressureGradient::Symmetric, ..c.clone() }, Particles::default()).unwrap();
    let eos = *probe.eos();
    let mut p = Particles::default();
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as Real + 0.5 + 0.2 * (rng.next() - 0.5)) * dx;
            let y = (j as Real + 0.5 + 0.2 * (rng.next() - 0.5)) * dx;
            let rho = eos.density(1000.0 * 9.81 * (depth - y));
            p.push(x, y, 0.0, 0.0, rho, rho * dx * dx, ParticleKind::Fluid);
        }
    }
    let s = Solver::new(c, p).unwrap();
    let (r, q) = (s.rates(), &s.particles);
    (
        (0..q.len()).map(|i| [q.x[i], q.y[i], q.mass[i], r[i].ax, r[i].ay]).collect(),
        depth,
    )
}

#[test]
fn the_split_term_conserves_momentum_and_carries_less_lattice_error_than_the_symmetric_one() {
    let (sym, depth) = column(PressureGradient::Symmetric);
    let (split, _) = column(PressureGradient::Split);
    let dx = 1.0e-3;
    // Σ m a_x of the pair sums: zero to rounding for both (no walls, no x-forcing)
    for (name, rates) in [("symmetric", &sym), ("split", &split)] {
        let (net, scale): (Real, Real) = rates.iter().fold((0.0, 0.0), |(n, s), r| (n + r[2] * r[3], s + (r[2] * r[3]).abs()));
        assert!(net.abs() < 1e-12 * scale, "{name}: Σ m a_x = {net} of Σ |m a_x| = {scale}");
    }
    // the interior, away from the open sides (x), the bottom and the surface band
    let interior = |r: &&[Real; 5]| r[0] > 6.0 * dx && r[0] < 34.0 * dx && r[1] > 6.0 * dx && r[1] < depth - 12.0 * dx;
    let rms = |rates: &Vec<[Real; 5]>, k: usize| {
        let v: Vec<Real> = rates.iter().filter(interior).map(|r| r[k]).collect();
        (v.iter().map(|a| a * a).sum::<Real>() / v.len() as Real).sqrt()
    };
    // The x error: the symmetric form's is the hydrostatic pressure (up to 590 Pa here) times
    // the jitter's residue; the split's the same residue times P − P_r (ρ₀ g·2h ≈ 29 Pa plus
    // the EOS's curvature), so at least 5 times smaller over this interior (measured: 20.7 against 2.2 m/s², 9.3×).
    let (ex_sym, ex_split) = (rms(&sym, 3), rms(&split, 3));
    assert!(ex_split < ex_sym / 5.0, "rms a_x: split {ex_split} vs symmetric {ex_sym} m/s²");
    // and in y the column is held against gravity better by as much (a_y = 0 at rest;
    // measured 23.9 against 2.5 m/s²)
    let (ey_sym, ey_split) = (rms(&sym, 4), rms(&split, 4));
    assert!(ey_split < ey_sym / 5.0, "rms a_y: split {ey_split} vs symmetric {ey_sym} m/s²");
}
