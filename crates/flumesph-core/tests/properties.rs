//! Properties of the assembled solver: zero force on a uniform lattice, momentum
//! conservation, exact mass conservation, thread-count independence, and the optimised
//! neighbour-list evaluation against an O(N²) reference.
use flumesph_core::config::{DiffusionKind, FilterKind, IntegratorKind, KernelKind, TurbulenceKind, ViscosityKind};
use flumesph_core::forces::{self, PairParams};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{ParticleKind, Particles, Real, Solver, SolverConfig};

mod pair_reference;

/// Deterministic pseudo-random numbers in [0, 1) (64-bit LCG, Knuth's constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> Real {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as Real / (1u64 << 53) as Real
    }
}

/// A patch of fluid on a jittered lattice with random velocities and densities.
fn random_patch(nx: usize, ny: usize, dx: Real, seed: u64) -> Particles {
    let mut rng = Lcg(seed);
    let mut p = Particles::default();
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as Real + 0.5 + 0.2 * (rng.next() - 0.5)) * dx;
            let y = (j as Real + 0.5 + 0.2 * (rng.next() - 0.5)) * dx;
            let rho = 1000.0 * (1.0 + 0.01 * (rng.next() - 0.5));
            p.push(
                x,
                y,
                0.1 * (rng.next() - 0.5),
                0.1 * (rng.next() - 0.5),
                rho,
                rho * dx * dx,
                ParticleKind::Fluid,
            );
        }
    }
    p
}

fn config_all_terms(dx: Real, kernel: KernelKind) -> SolverConfig {
    let mut c = SolverConfig::with_dx(dx);
    c.kernel = kernel;
    c.gravity = [0.0, 0.0];
    c.turbulence = TurbulenceKind::Smagorinsky;
    c.smagorinsky_cs = 2.0;
    c.xsph_epsilon = 0.0;
    c.density_band = 0.5;
    c.density_diffusion = DiffusionKind::Fourtakas;
    c.threads = 1;
    c
}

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

fn run_with_threads(threads: usize) -> Particles {
    let dx = 1.0e-3;
    let mut c = config_all_terms(dx, KernelKind::CubicSpline);
    c.threads = threads;
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 4;
    c.gravity = [0.05, -9.81];
    c.xsph_epsilon = 0.3;
    let spec = GeometrySpec::Flume {
        length: 0.04,
        depth: 0.015,
    };
    let mut s = Solver::from_geometry(c, &spec, 2, &InitialVelocity::Uniform { u: 0.1 }).unwrap();
    for _ in 0..40 {
        s.step().unwrap();
    }
    s.particles.clone()
}

#[test]
fn serial_and_parallel_give_the_same_bits() {
    // Every particle's sums are gathered by one thread in list order, so the thread
    // count cannot change the result: demand bit equality.
    let a = run_with_threads(1);
    let b = run_with_threads(2);
    let c = run_with_threads(3);
    for other in [&b, &c] {
        assert_eq!(a.x, other.x);
        assert_eq!(a.u, other.u);
        assert_eq!(a.v, other.v);
        assert_eq!(a.rho, other.rho);
        assert_eq!(a.id, other.id);
    }
}

#[test]
fn neighbour_list_matches_all_pairs_reference() {
    // The solver's pair loop (blocked, over the Verlet list) against the O(N²) reference
    // kept in the test code (tests/pair_reference), on random patches: both kernels, a
    // closed patch and a periodic strip whose pairs wrap, and four sets of terms. The same
    // sums in another order: agree to 1e-12 of each value (+ 1e-12 absolute).
    let dx = 1.0e-3;
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for periodic in [false, true] {
            let mut c = config_all_terms(dx, kind);
            // with particle shifting (its ∇C sum and its velocity terms); the patch's edges
            // are free surface (∇·r below the threshold, not shifted), its interior is shifted
            c.shifting = 2.0;
            let (nx, ny) = if periodic { (40, 6) } else { (12, 10) };
            if periodic {
                c.periodic_length = Some(nx as Real * dx);
            }
            let mut s = Solver::new(c.clone(), random_patch(nx, ny, dx, 3)).unwrap();
            for _ in 0..5 {
                s.step().unwrap();
            }
            let params = PairParams::new(&s.config, *s.kernel());
            let mut list = flumesph_core::neighbours::NeighbourList::default();
            let mut p = s.particles.clone();
            list.rebuild(&mut p, c.support(), c.neighbour_skin, flumesph_core::neighbours::Periodic { length: c.periodic_length });
            let mut data = Vec::new();
            forces::pack(&p, s.eos(), &mut data);
            // As configured (laminar, SPS, diffusion, shifting); artificial viscosity and the
            // tensile correction instead of the laminar term; shifting off (the f64 loop's
            // EXTRAS = false); XSPH.
            let mut artificial = params;
            (artificial.laminar, artificial.artificial_alpha, artificial.tensile) = (false, 0.1, true);
            let mut plain = params;
            plain.shift_ah = 0.0;
            let mut xsph = plain;
            xsph.xsph_epsilon = 0.3;
            // the shift in the continuity sum (no velocity correction), with made-up shift
            // velocities of the last evaluation in the records
            let mut ale = params;
            ale.shift_continuity = true;
            let mut data_ale = data.clone();
            for (k, d) in data_ale.iter_mut().enumerate() {
                (d.su, d.sv) = (0.01 * (k as Real).sin(), 0.01 * (1.7 * k as Real).cos());
            }
            let shifted = |r: &[forces::Rates]| r.iter().zip(&p.u).filter(|(r, u)| r.vx != **u).count();
            for (terms, pv) in [("configured", params), ("artificial+tensile", artificial), ("no shifting", plain), ("xsph", xsph), ("shift in continuity", ale)] {
                let data = if pv.shift_continuity { &data_ale } else { &data };
                let reference = pair_reference::evaluate(&pv, dx, data);
                let mut rates = Vec::new();
                forces::evaluate(&pv, &list, &data[..], &mut rates);
                if terms == "configured" {
                    assert!(shifted(&reference) > p.len() / 4, "too few particles shifted to test the shift");
                }
                for (k, (r, q)) in reference.iter().zip(&rates).enumerate() {
                    for (name, a, b) in [
                        ("ax", r.ax, q.ax),
                        ("ay", r.ay, q.ay),
                        ("drho", r.drho, q.drho),
                        ("du/dx", r.grad[0], q.grad[0]),
                        ("du/dy", r.grad[1], q.grad[1]),
                        ("dv/dx", r.grad[2], q.grad[2]),
                        ("dv/dy", r.grad[3], q.grad[3]),
                        ("div_r", r.div_r, q.div_r),
                        ("mu_max", r.mu_max, q.mu_max),
                        ("vx", r.vx, q.vx),
                        ("vy", r.vy, q.vy),
                        ("shift x", r.shift[0], q.shift[0]),
                        ("shift y", r.shift[1], q.shift[1]),
                    ] {
                        assert!(
                            (a - b).abs() <= 1e-12 * (1.0 + a.abs()),
                            "{kind:?} periodic={periodic} {terms}, particle {k} {name}: reference {a} vs {b}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_restored_checkpoint_continues_with_the_same_bits() {
    // Mixing length with the column depth (bins between updates), drag, MLS and SPS lag:
    // every piece of carried state (with Verlet, φ^{n−1} too). Save at step 23 (not a
    // multiple of the filter, depth or Verlet intervals), continue both the original and a
    // fresh solver loaded from the bytes.
    for integrator in [IntegratorKind::PredictorCorrector, IntegratorKind::Verlet] {
        restored_checkpoint_case(integrator, false);
    }
    // with the shift in the continuity equation, the last evaluation's shift velocities
    // are carried state too
    restored_checkpoint_case(IntegratorKind::Verlet, true);
}

fn restored_checkpoint_case(integrator: IntegratorKind, shift_continuity: bool) {
    let dx = 1.0e-3;
    let mut c = config_all_terms(dx, KernelKind::CubicSpline);
    if shift_continuity {
        (c.kernel, c.shifting, c.shifting_continuity) = (KernelKind::WendlandC2, 2.0, true);
    }
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 4;
    c.gravity = [0.05, -9.81];
    c.turbulence = flumesph_core::config::TurbulenceKind::MixingLength;
    c.mixing_length.depth_update_interval = 5;
    c.mixing_length.total_depth = 0.015;
    c.bed_drag.enabled = true;
    c.bed_drag.roughness_height = 0.004;
    c.integrator = integrator;
    c.verlet_interval = 10;
    let spec = GeometrySpec::Flume { length: 0.04, depth: 0.015 };
    let init = InitialVelocity::Uniform { u: 0.1 };
    let mut a = Solver::from_geometry(c.clone(), &spec, 2, &init).unwrap();
    for _ in 0..23 {
        a.step().unwrap();
    }
    let bytes = a.save_state();
    let mut other = c.clone();
    other.threads = 2;
    let mut b = Solver::from_geometry(other, &spec, 2, &init).unwrap();
    b.load_state(&bytes).unwrap();
    assert_eq!(b.save_state(), bytes, "save ∘ load is the identity");
    // what the outputs read right after a resume is what the uninterrupted run reads: the
    // probe's shear stress takes the last evaluation's velocity gradient, the particles' ∇·r
    // its divergence (with them zero the resumed run's first stress profile differed)
    let (xs, ys): (Vec<Real>, Vec<Real>) = (0..12).map(|k| (0.003 * k as Real + 0.001, 0.002 + 0.001 * k as Real)).unzip();
    let (pa, pb) = (a.probe(&xs, &ys), b.probe(&xs, &ys));
    assert_eq!(pa.tau_xy, pb.tau_xy);
    assert!(pa.tau_xy.iter().any(|t| *t != 0.0));
    let div = |s: &Solver| s.rates().iter().map(|r| r.div_r).collect::<Vec<Real>>();
    assert_eq!(div(&a), div(&b));
    for _ in 0..30 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!((a.time, a.steps, a.dt), (b.time, b.steps, b.dt));
    assert_eq!(a.particles.x, b.particles.x);
    assert_eq!(a.particles.u, b.particles.u);
    assert_eq!(a.particles.rho, b.particles.rho);
    assert_eq!(a.particles.tau_xy, b.particles.tau_xy);
    assert_eq!(a.particles.rho_prev, b.particles.rho_prev);
    assert_eq!(a.particles.shift_u, b.particles.shift_u);
    assert_eq!(a.particles.id, b.particles.id);
    if shift_continuity {
        assert!(a.particles.shift_u.iter().any(|s| *s != 0.0), "nothing was shifted");
    }
    // damaged or foreign checkpoints are refused without touching the state
    let before = b.save_state();
    assert!(b.load_state(&bytes[..bytes.len() - 3]).is_err());
    assert!(b.load_state(b"not a checkpoint").is_err());
    let mut foreign = c.clone();
    foreign.cfl = 0.2;
    let mut f = Solver::from_geometry(foreign, &spec, 2, &init).unwrap();
    assert!(f.load_state(&bytes).is_err());
    assert_eq!(b.save_state(), before);
}

/// rms over particles of one rate field.
fn rms(v: impl Iterator<Item = Real>) -> Real {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (s / n.max(1) as Real).sqrt()
}

#[test]
fn mixed_precision_matches_the_f64_reference() {
    // The f32 pair loop against the f64 one on the same state and list, for both
    // kernels, a closed patch far from the origin (x ≈ 0.15 m, where f32(x) alone would
    // lose 1e-5 of Δx) and a 0.2 m periodic strip whose pairs wrap. Inputs rounded to
    // f32 (2⁻²⁴ ≈ 6e-8 relative) in sums of ~30 terms: errors of a few 1e-7 of the
    // field's rms per particle, observed up to 1.2e-6 (printed with --nocapture);
    // asserted at 1e-5. A hi-only f32 position would give ~1e-5 on its own.
    let dx = 5.0e-3;
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for periodic in [false, true] {
            let mut c = config_all_terms(dx, kind);
            c.gravity = [0.03, -9.81];
            let (nx, ny) = if periodic { (40, 6) } else { (12, 10) };
            let mut p = random_patch(nx, ny, dx, 11);
            if periodic {
                c.periodic_length = Some(nx as Real * dx);
            } else {
                for x in p.x.iter_mut() {
                    *x += 0.15;
                }
            }
            let mut s = Solver::new(c.clone(), p).unwrap();
            for _ in 0..5 {
                s.step().unwrap();
            }
            let params = PairParams::new(&s.config, *s.kernel());
            let mut p = s.particles.clone();
            let mut list = flumesph_core::neighbours::NeighbourList::default();
            list.rebuild(&mut p, c.support(), c.neighbour_skin, flumesph_core::neighbours::Periodic { length: c.periodic_length });
            let mut d64 = Vec::new();
            forces::pack(&p, s.eos(), &mut d64);
            let mut d32 = forces::mixed::MixedData::default();
            forces::mixed::pack(&p, s.eos(), &mut d32);
            // As configured (laminar + SPS + diffusion), and with artificial viscosity and
            // the tensile correction in place of the laminar term.
            let mut pa = params;
            (pa.laminar, pa.artificial_alpha, pa.tensile) = (false, 0.1, true);
            let mut r32 = Vec::new();
            for (terms, pv) in [("laminar", params), ("artificial+tensile", pa)] {
                let (mut r64, mut r8) = (Vec::new(), Vec::new());
                forces::evaluate(&pv, &list, &d64[..], &mut r64);
                forces::evaluate(&pv, &list, &d32, &mut r32);
                // The portable 8-lane loop too (and the AVX2 one where the build has AVX2),
                // whichever `evaluate` picked.
                forces::evaluate_with(&pv, &list, &d32, forces::mixed::lanes8_fn(&pv), &mut r8);
                #[allow(unused_mut)]
                let mut loops = vec![("fluid_fn", &r32), ("lanes8", &r8)];
                #[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
                let mut rv = Vec::new();
                #[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
                {
                    forces::evaluate_with(&pv, &list, &d32, forces::mixed::wide8_fn(&pv), &mut rv);
                    loops.push(("wide8", &rv));
                }
                let fields: [(&str, fn(&forces::Rates) -> Real); 8] = [
                    ("ax", |r| r.ax),
                    ("ay", |r| r.ay),
                    ("drho", |r| r.drho),
                    ("du/dx", |r| r.grad[0]),
                    ("du/dy", |r| r.grad[1]),
                    ("dv/dy", |r| r.grad[3]),
                    ("div_r", |r| r.div_r),
                    ("mu_max", |r| r.mu_max),
                ];
                for (name, get) in fields {
                    let scale = rms(r64.iter().map(get));
                    assert!(scale > 0.0, "{name}: zero field");
                    for &(lanes, r) in &loops {
                        let worst = r64.iter().zip(r).map(|(a, b)| (get(a) - get(b)).abs()).fold(0.0, Real::max) / scale;
                        eprintln!("{kind:?} periodic={periodic} {terms} {lanes} {name}: max error {worst:.2e} of rms");
                        assert!(worst < 1e-5, "{kind:?} periodic={periodic} {terms} {lanes} {name}: max error {worst:.2e} of rms");
                    }
                }
            }
            // dr/dt stays the f64 velocity exactly (no XSPH, no shifting here).
            for (k, r) in r32.iter().enumerate() {
                if p.kind[k] == ParticleKind::Fluid {
                    assert_eq!(r.vx, p.u[k]);
                }
            }
            // With particle shifting, its velocity (dr/dt − v) and the velocity correction
            // follow the f64 loop to the same accuracy.
            let mut ps = params;
            ps.shift_ah = 2.0 * c.h;
            let (mut s64, mut s32) = (Vec::new(), Vec::new());
            forces::evaluate(&ps, &list, &d64[..], &mut s64);
            forces::evaluate(&ps, &list, &d32, &mut s32);
            let shifted = s64.iter().zip(&p.u).filter(|(r, u)| r.vx != **u).count();
            assert!(shifted > p.len() / 4, "only {shifted} of {} particles shifted", p.len());
            let fields: [(&str, fn(&forces::Rates) -> Real); 2] = [("vy", |r| r.vy), ("ax", |r| r.ax)];
            for (name, get) in fields {
                let scale = rms(s64.iter().map(get));
                let worst = s64.iter().zip(&s32).map(|(a, b)| (get(a) - get(b)).abs()).fold(0.0, Real::max) / scale;
                eprintln!("{kind:?} periodic={periodic} shifted {name}: max error {worst:.2e} of rms");
                assert!(worst < 1e-5, "{kind:?} periodic={periodic} shifted {name}: max error {worst:.2e} of rms");
            }
            let dvx = s64.iter().zip(&s32).zip(&p.u).map(|((a, b), u)| ((a.vx - u) - (b.vx - u)).abs()).fold(0.0, Real::max);
            let sx = rms(s64.iter().zip(&p.u).map(|(a, u)| a.vx - u));
            assert!(dvx < 1e-5 * sx, "shift vx: {dvx:.2e} of rms {sx:.2e}");
        }
    }
}

#[test]
fn verlet_follows_the_predictor_corrector_on_a_flume() {
    // An inertia-dominated flume (c₀ = 60 m/s, ν = 10⁻⁶): both schemes are second order in
    // Δt and take the same Δt here, so over 400 steps (≈ 4 ms) the states may differ by
    // O(Δt²) per unit time. Measured: max |Δu| = 2.9e-7 m/s (1.5e-6 of U), mean u equal to
    // 2.5e-8 m/s. Asserted: 1e-5 and 1e-6 m/s (a dropped, doubled or mis-timed term misses
    // by more than 1e-4).
    let mut runs = Vec::new();
    for integrator in [IntegratorKind::PredictorCorrector, IntegratorKind::Verlet] {
        let mut c = SolverConfig::with_dx(0.002);
        c.threads = 1;
        c.integrator = integrator;
        c.gravity = [0.04, -9.81];
        let spec = GeometrySpec::Flume { length: 0.04, depth: 0.02 };
        let mut s = Solver::from_geometry(c, &spec, 2, &InitialVelocity::Uniform { u: 0.2 }).unwrap();
        for _ in 0..400 {
            s.step().unwrap();
        }
        runs.push(s);
    }
    let (pc, vt) = (&runs[0], &runs[1]);
    assert_eq!(pc.particles.id, vt.particles.id);
    let du = pc.particles.u.iter().zip(&vt.particles.u).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max);
    let mean = |s: &Solver| s.particles.u.iter().sum::<Real>() / s.particles.len() as Real;
    eprintln!("max |du| = {du:.3e} m/s, mean u {} vs {}", mean(pc), mean(vt));
    assert!(du < 1e-5, "max |du| = {du}");
    assert!((mean(pc) - mean(vt)).abs() < 1e-6, "{} vs {}", mean(pc), mean(vt));
}

/// Standard deviation of the nearest-neighbour distance (in Δx) of the particles whose
/// whole support lies inside the patch (x periodic with period `period`, y in [y_lo, y_hi]).
fn nearest_neighbour_spread(p: &Particles, dx: Real, period: Real, y_lo: Real, y_hi: Real) -> Real {
    let n = p.len();
    let mut d = Vec::new();
    for a in 0..n {
        if p.y[a] < y_lo || p.y[a] > y_hi {
            continue;
        }
        let mut best = Real::INFINITY;
        for b in 0..n {
            if a != b {
                let mut ddx = (p.x[a] - p.x[b]).abs();
                ddx = ddx.min(period - ddx);
                best = best.min(ddx.hypot(p.y[a] - p.y[b]));
            }
        }
        d.push(best / dx);
    }
    let mean = d.iter().sum::<Real>() / d.len() as Real;
    (d.iter().map(|x| (x - mean).powi(2)).sum::<Real>() / d.len() as Real).sqrt()
}

#[test]
fn shifting_restores_a_disordered_patch() {
    // A periodic strip, 16 rows deep with free surfaces above and below, no gravity, moving
    // at a uniform 0.2 m/s (the shift scales with |v|), the lattice jittered by ±0.4 Δx, at
    // ρ₀ (no pressure to rearrange it). Without shifting the patch just translates; particle
    // shifting (A = 2) moves the particles down ∇C towards a uniform distribution. Measured
    // over 1500 steps (17 ms): the spread of the nearest-neighbour distance in the interior
    // stays 0.177 Δx without and falls to 0.057 Δx with shifting (0.101 after 400 steps).
    // Asserted: with shifting below half of without.
    let dx = 1.0e-3;
    let (nx, ny) = (24, 16);
    let mut spread = Vec::new();
    for a in [0.0, 2.0] {
        let mut c = SolverConfig::with_dx(dx);
        c.kernel = KernelKind::WendlandC2;
        c.tensile_correction = false;
        c.gravity = [0.0, 0.0];
        c.c0 = 20.0;
        c.threads = 1;
        c.periodic_length = Some(nx as Real * dx);
        c.shifting = a;
        // A jitter this strong scatters ∇·r in the interior, and with the default surface
        // threshold 1.9 part of the interior is not shifted at first (the assertion below
        // failed with it); this test is about the shift, not the threshold
        c.shifting_surface = 1.5;
        let mut rng = Lcg(5);
        let mut p = Particles::default();
        for j in 0..ny {
            for i in 0..nx {
                let x = (i as Real + 0.5 + 0.8 * (rng.next() - 0.5)) * dx;
                let y = (j as Real + 0.5 + 0.8 * (rng.next() - 0.5)) * dx;
                p.push(x.rem_euclid(nx as Real * dx), y, 0.2, 0.0, 1000.0, 1000.0 * dx * dx, ParticleKind::Fluid);
            }
        }
        let before = nearest_neighbour_spread(&p, dx, nx as Real * dx, 4.0 * dx, (ny as Real - 4.0) * dx);
        let mut s = Solver::new(c, p).unwrap();
        for _ in 0..1500 {
            s.step().unwrap();
        }
        let after = nearest_neighbour_spread(&s.particles, dx, nx as Real * dx, 4.0 * dx, (ny as Real - 4.0) * dx);
        eprintln!("A = {a}: nearest-neighbour spread {before:.3} → {after:.3} Δx after {:.2e} s", s.time);
        spread.push(after);
    }
    assert!(spread[1] < 0.5 * spread[0], "spread with shifting {} vs without {}", spread[1], spread[0]);
}

#[test]
fn skipped_wall_lists_leave_the_fluid_lists_alone() {
    // Under the modified DBC the walls' lists are not built (their continuity sum is unused):
    // every fluid particle must still list exactly the same neighbours, walls none.
    let c = SolverConfig::with_dx(1.0e-3);
    let spec = GeometrySpec::Flume { length: 0.02, depth: 0.01 };
    let s = Solver::from_geometry(c.clone(), &spec, 6, &InitialVelocity::Uniform { u: 0.1 }).unwrap();
    let periodic = flumesph_core::neighbours::Periodic { length: s.config.periodic_length };
    let lists = |skip: bool| {
        let mut p = s.particles.clone();
        let mut list = flumesph_core::neighbours::NeighbourList::default();
        list.skip_wall_lists = skip;
        list.rebuild(&mut p, c.support(), c.neighbour_skin, periodic);
        let per: Vec<Vec<u32>> = (0..p.len())
            .map(|a| {
                let chunk = &list.chunks[a / flumesph_core::neighbours::CHUNK];
                chunk.of(a - chunk.start).to_vec()
            })
            .collect();
        (p.kind.clone(), per)
    };
    let (kind, all) = lists(false);
    let (_, skipped) = lists(true);
    let mut wall_entries = 0;
    for (a, k) in kind.iter().enumerate() {
        if *k == ParticleKind::Fluid {
            assert_eq!(all[a], skipped[a], "fluid particle {a}");
        } else {
            wall_entries += all[a].len();
            assert!(skipped[a].is_empty(), "wall particle {a}");
        }
    }
    assert!(wall_entries > 0, "the walls near the fluid do have lists when built");
}

#[test]
fn the_shift_in_the_continuity_sum_is_minus_rho_times_its_divergence() {
    // numerics.shifting_continuity: dρ_a/dt += Σ_b m_b (u_s,a − u_s,b)·∇_a W_ab, the SPH form
    // of −ρ ∇·u_s. On a regular lattice at rest (ρ₀, no pressure gradient, so the material
    // terms vanish) with a prescribed shift field u_s = (α x, β y), ∇·u_s = α + β, so every
    // interior particle must get dρ/dt = −ρ₀ (α + β). Measured: within 0.3 % (the lattice
    // sum of r_ab ∂W/∂r V_b, Wendland C2 at h = 1.5 Δx); asserted within 1 %. The optimised
    // list loop and the O(N²) reference must agree to 1e-12, and without the option the term
    // must be absent (dρ/dt = 0).
    let dx = 1.0e-3;
    let (alpha, beta) = (3.0, -1.0);
    for on in [true, false] {
        let mut c = config_all_terms(dx, KernelKind::WendlandC2);
        c.shifting = 2.0;
        c.shifting_continuity = on;
        c.turbulence = TurbulenceKind::None;
        c.density_diffusion = DiffusionKind::None;
        let mut p = Particles::default();
        let n = 16;
        for j in 0..n {
            for i in 0..n {
                let (x, y) = ((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                p.push(x, y, 0.0, 0.0, 1000.0, 1000.0 * dx * dx, ParticleKind::Fluid);
            }
        }
        // set after construction: the solver's first evaluation keeps its own shift (zero at rest)
        let mut s = Solver::new(c.clone(), p).unwrap();
        let p = &mut s.particles;
        for k in 0..p.len() {
            p.shift_u[k] = alpha * p.x[k];
            p.shift_v[k] = beta * p.y[k];
        }
        let params = PairParams::new(&s.config, *s.kernel());
        assert_eq!(params.shift_continuity, on);
        let mut data = Vec::new();
        forces::pack(&s.particles, s.eos(), &mut data);
        let reference = pair_reference::evaluate(&params, dx, &data);
        let mut list = flumesph_core::neighbours::NeighbourList::default();
        let mut q = s.particles.clone();
        list.rebuild(&mut q, c.support(), c.neighbour_skin, flumesph_core::neighbours::Periodic { length: None });
        let mut data2 = Vec::new();
        forces::pack(&q, s.eos(), &mut data2);
        let mut rates = Vec::new();
        forces::evaluate(&params, &list, &data2[..], &mut rates);
        let pos: std::collections::BTreeMap<u32, usize> = s.particles.id.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        let (mut interior, mut worst) = (0, 0.0 as Real);
        for (k, r) in rates.iter().enumerate() {
            let id = pos[&q.id[k]];
            assert!((r.drho - reference[id].drho).abs() <= 1e-12 * (1.0 + r.drho.abs()), "{} vs {}", r.drho, reference[id].drho);
            let margin = 3.5 * dx; // beyond the support 2h = 3 Δx from the edges
            let inside = q.x[k] > margin && q.x[k] < n as Real * dx - margin && q.y[k] > margin && q.y[k] < n as Real * dx - margin;
            if inside {
                interior += 1;
                let expect = if on { -1000.0 * (alpha + beta) } else { 0.0 };
                worst = worst.max((r.drho - expect).abs() / (1000.0 * (alpha + beta)));
                assert!((r.drho - expect).abs() <= 0.01 * 1000.0 * (alpha + beta), "on={on}: dρ/dt {} vs {expect}", r.drho);
            }
        }
        eprintln!("shifting_continuity={on}: {interior} interior particles, worst error {:.2e} of ρ₀|∇·u_s|", worst);
        assert!(interior >= 64, "{interior}");
    }
}
