//! The numerics options against their references: mixed precision against f64, each
//! instruction set's pair loop against the portable one, Verlet against the predictor-corrector,
//! and the particle shift.
use flumesph_core::config::{DiffusionKind, IntegratorKind, KernelKind, TurbulenceKind};
use flumesph_core::cpu::Isa;
use flumesph_core::forces::{self, PairData, PairParams};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::neighbours::NeighbourList;
use flumesph_core::{ParticleKind, Particles, Real, Solver, SolverConfig};

use crate::common::*;
use crate::pair_reference;

/// rms over particles of one rate field.
fn rms(v: impl Iterator<Item = Real>) -> Real {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (s / n.max(1) as Real).sqrt()
}

/// Every rate field of a particle, for exact comparisons.
fn rate_fields(r: &forces::Rates) -> [Real; 13] {
    [r.ax, r.ay, r.drho, r.vx, r.vy, r.grad[0], r.grad[1], r.grad[2], r.grad[3], r.div_r, r.mu_max, r.shift[0], r.shift[1]]
}

/// The rates of every particle from the pair loop compiled for `isa` (one this CPU runs).
fn forced_rates<D: PairData + ?Sized>(pv: &PairParams, list: &NeighbourList, data: &D, isa: Isa) -> Vec<forces::Rates> {
    let mut r = Vec::new();
    let f = D::fluid_fn_for(pv, isa).expect("a loop this CPU runs");
    forces::evaluate_with(pv, list, data, f, &mut r);
    r
}

/// Every rate of every particle equal to the bit.
fn assert_same_bits(a: &[forces::Rates], b: &[forces::Rates], what: &str) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let (x, y) = (rate_fields(x), rate_fields(y));
        assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()), "{what}: particle {i} differs: {x:?} against {y:?}");
    }
}

#[test]
fn every_f64_loop_this_cpu_runs_gives_the_same_bits() {
    // Each instruction set's f64 loop (portable array-of-4, one AVX2 register per field on
    // AVX2 and AVX-512 CPUs), forced in one process: lane by lane the same IEEE operations,
    // so every rate is equal to the bit, for both kernels, closed and periodic patches, and
    // each family of terms: laminar + SPS + diffusion; artificial viscosity + tensile
    // correction; XSPH + shifting (with the shift in the continuity). So f64 results do not
    // depend on the CPU's vector width.
    let dx = 5.0e-3;
    let isas = Isa::available();
    eprintln!("this CPU runs {isas:?}");
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for periodic in [false, true] {
            let (s, p, list, params) = stepped_patch(dx, kind, periodic);
            let mut data = Vec::new();
            forces::pack(&p, s.eos(), None, &mut data);
            let mut art = params;
            (art.laminar, art.artificial_alpha, art.tensile) = (false, 0.1, true);
            let mut extras = params;
            (extras.xsph_epsilon, extras.shift_ah, extras.shift_continuity) = (0.5, 0.5 * dx * dx, true);
            for (terms, pv) in [("laminar+sps+diffusion", params), ("artificial+tensile", art), ("xsph+shift", extras)] {
                let portable = forced_rates(&pv, &list, &data[..], Isa::Portable);
                for &isa in &isas[1..] {
                    assert_same_bits(&forced_rates(&pv, &list, &data[..], isa), &portable, &format!("{isa:?} {kind:?} periodic={periodic} {terms}"));
                }
            }
        }
    }
}

#[test]
fn the_eight_lane_mixed_loops_give_the_same_bits() {
    // The mixed precision's 8-lane loops: the portable array loop, the AVX2 register loop
    // (`F32x8`) and, with the shift in the continuity, the array loop compiled for AVX2. Each
    // lane runs the same IEEE operations in the same order, and the lanes are summed in the
    // same order, so every rate is equal to the bit: an AVX2-only CPU and a CPU without AVX2
    // give the same mixed results. The 16-lane AVX-512 loop sums in another order and agrees
    // to f32 rounding (`mixed_precision_matches_the_f64_reference`).
    let dx = 5.0e-3;
    if !Isa::Avx2.supported() {
        eprintln!("this CPU has no AVX2: only the portable loop to compare");
        return;
    }
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for periodic in [false, true] {
            let (s, mut p, list, params) = stepped_patch(dx, kind, periodic);
            for i in 0..p.len() {
                if p.kind[i] == ParticleKind::Fluid {
                    (p.shift_u[i], p.shift_v[i]) = (2e-3 * (3.0 * p.y[i] / dx).sin(), 1e-3 * (2.0 * p.x[i] / dx).cos());
                }
            }
            let mut art = params;
            (art.laminar, art.artificial_alpha, art.tensile) = (false, 0.1, true);
            let mut shifted = params;
            (shifted.shift_ah, shifted.shift_continuity) = (2.0 * s.config.h, true);
            for (terms, pv) in [("laminar+sps+diffusion", params), ("artificial+tensile", art), ("shift in the continuity", shifted)] {
                let mut d32 = forces::mixed::MixedData::default();
                forces::mixed::pack(&p, s.eos(), None, &mut d32, pv.shift_rho());
                let (portable, avx2) = (forced_rates(&pv, &list, &d32, Isa::Portable), forced_rates(&pv, &list, &d32, Isa::Avx2));
                assert_same_bits(&avx2, &portable, &format!("{kind:?} periodic={periodic} {terms}"));
            }
        }
    }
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
            let (s, p, list, params) = stepped_patch(dx, kind, periodic);
            let mut d64 = Vec::new();
            forces::pack(&p, s.eos(), None, &mut d64);
            let mut d32 = forces::mixed::MixedData::default();
            forces::mixed::pack(&p, s.eos(), None, &mut d32, params.shift_rho());
            // As configured (laminar + SPS + diffusion), and with artificial viscosity and
            // the tensile correction in place of the laminar term.
            let mut pa = params;
            (pa.laminar, pa.artificial_alpha, pa.tensile) = (false, 0.1, true);
            let mut r32 = Vec::new();
            for (terms, pv) in [("laminar", params), ("artificial+tensile", pa)] {
                let mut r64 = Vec::new();
                forces::evaluate(&pv, &list, &d64[..], &mut r64);
                forces::evaluate(&pv, &list, &d32, &mut r32);
                // Every loop this CPU runs (portable, AVX2, AVX-512), whichever `evaluate` picked.
                let forced: Vec<(Isa, Vec<forces::Rates>)> = Isa::available()
                    .into_iter()
                    .map(|isa| (isa, forced_rates(&pv, &list, &d32, isa)))
                    .collect();
                let mut loops = vec![("fluid_fn", &r32)];
                loops.extend(forced.iter().map(|(isa, r)| (isa.name(), r)));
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
            ps.shift_ah = 2.0 * s.config.h;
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
            // With the shift in the continuity (shift velocities of a previous evaluation on
            // the particles), the continuity sums of fluid and walls follow the f64 loop too.
            let mut pc = ps;
            pc.shift_continuity = true;
            let mut q = p.clone();
            for i in 0..q.len() {
                if q.kind[i] == ParticleKind::Fluid {
                    (q.shift_u[i], q.shift_v[i]) = (2e-3 * (3.0 * q.y[i] / dx).sin(), 1e-3 * (2.0 * q.x[i] / dx).cos());
                }
            }
            let (mut q64, mut q32) = (Vec::new(), forces::mixed::MixedData::default());
            forces::pack(&q, s.eos(), None, &mut q64);
            forces::mixed::pack(&q, s.eos(), None, &mut q32, pc.shift_rho());
            let (mut c64, mut c32, mut off) = (Vec::new(), Vec::new(), Vec::new());
            forces::evaluate(&pc, &list, &q64[..], &mut c64);
            forces::evaluate(&pc, &list, &q32, &mut c32);
            forces::evaluate(&ps, &list, &q64[..], &mut off);
            let term = rms(c64.iter().zip(&off).map(|(a, b)| a.drho - b.drho));
            let scale = rms(c64.iter().map(|r| r.drho));
            assert!(term > 1e-3 * scale, "the shift term is not in the sum ({term:.2e} of {scale:.2e})");
            let worst = c64.iter().zip(&c32).map(|(a, b)| (a.drho - b.drho).abs()).fold(0.0, Real::max) / scale;
            eprintln!("{kind:?} periodic={periodic} shift in continuity drho: max error {worst:.2e} of rms");
            assert!(worst < 1e-5, "{kind:?} periodic={periodic} shift in continuity drho: max error {worst:.2e} of rms");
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
        forces::pack(&s.particles, s.eos(), None, &mut data);
        let reference = pair_reference::evaluate(&params, dx, &data);
        let mut list = flumesph_core::neighbours::NeighbourList::default();
        let mut q = s.particles.clone();
        list.rebuild(&mut q, c.support(), c.neighbour_skin, flumesph_core::neighbours::Periodic::default());
        let mut data2 = Vec::new();
        forces::pack(&q, s.eos(), None, &mut data2);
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

#[test]
fn the_box_is_periodic_in_y_and_mixed_precision_wraps_there_too() {
    // The Taylor-Green vortex in a 20 × 20 box: the pair loop over the list (both loops)
    // sees every particle's full support across both periods, so the box's top and bottom
    // rows feel the same pressure as the middle ones. The mixed loop, whose y-separations wrap
    // with hi/lo f32 periods as its x-separations, follows the f64 loop to 1e-5 of each field's
    // rms (the accuracy of mixed_precision_matches_the_f64_reference).
    let dx = 0.05;
    let mut c = SolverConfig::with_dx(dx);
    (c.gravity, c.c0, c.nu, c.background_pressure) = ([0.0, 0.0], 10.0, 0.01, 1000.0);
    let spec = GeometrySpec::Box { length: 1.0, height: 1.0 };
    let mut s = Solver::from_geometry(c, &spec, 1, &InitialVelocity::TaylorGreen { u: 1.0, length: 1.0 }).unwrap();
    assert_eq!((s.config.periodic_length, s.config.periodic_height), (Some(1.0), Some(1.0)));
    for _ in 0..5 {
        s.step().unwrap();
    }
    let params = PairParams::new(&s.config, *s.kernel());
    let mut list = NeighbourList::default();
    let mut p = s.particles.clone();
    list.rebuild(&mut p, s.config.support(), s.config.neighbour_skin, flumesph_core::neighbours::Periodic { length: Some(1.0), height: Some(1.0) });
    // every particle sees the same number of neighbours: the lattice, wrapped both ways
    let counts: Vec<usize> = list.chunks.iter().flat_map(|ch| (0..ch.offsets.len() - 1).map(move |k| ch.of(k).len())).collect();
    let (lo, hi) = (counts.iter().min().unwrap(), counts.iter().max().unwrap());
    assert!(hi - lo <= 4, "neighbour counts {lo}..{hi}: an edge row lost its images");
    let mut d64 = Vec::new();
    forces::pack(&p, s.eos(), None, &mut d64);
    let mut d32 = forces::mixed::MixedData::default();
    forces::mixed::pack(&p, s.eos(), None, &mut d32, params.shift_rho());
    // and with the corrected pressure gradient (pressure/corrected_gradient.rs): its sums
    // follow the f64 loop to the same accuracy
    let mut corrected = params;
    corrected.corrected_pressure = true;
    let (mut c64, mut c32) = (Vec::new(), Vec::new());
    forces::evaluate(&corrected, &list, &d64[..], &mut c64);
    forces::evaluate(&corrected, &list, &d32, &mut c32);
    for (name, get) in [("ax", (|r: &forces::Rates| r.ax) as fn(&forces::Rates) -> Real), ("ay", |r| r.ay)] {
        let scale = rms(c64.iter().map(get));
        let worst = c64.iter().zip(&c32).map(|(a, b)| (get(a) - get(b)).abs()).fold(0.0, Real::max) / scale;
        assert!(worst < 1e-5, "box, corrected {name}: mixed vs f64 max error {worst:.2e} of rms");
    }
    let (mut r64, mut r32) = (Vec::new(), Vec::new());
    forces::evaluate(&params, &list, &d64[..], &mut r64);
    forces::evaluate(&params, &list, &d32, &mut r32);
    // drho = −ρ ∇·v nearly cancels in this incompressible flow (its rms is ~1/300 of one
    // pair's ρ₀U/Δx), so its f32 rounding is measured against that pair term instead
    let pair_drho = 1000.0 * 1.0 / dx;
    let fields: [(&str, fn(&forces::Rates) -> Real); 3] = [("ax", |r| r.ax), ("ay", |r| r.ay), ("drho", |r| r.drho)];
    for (name, get) in fields {
        let scale = if name == "drho" { pair_drho } else { rms(r64.iter().map(get)) };
        let worst = r64.iter().zip(&r32).map(|(a, b)| (get(a) - get(b)).abs()).fold(0.0, Real::max) / scale;
        assert!(worst < 1e-5, "box {name}: mixed vs f64 max error {worst:.2e} of rms");
    }
    // the vortex's pressure gradient: ay at the top row's particles as large as in the middle
    // (no one-sided support at y = 0 or 1 m): |a| within the lattice's rms × 3
    let amax = r64.iter().map(|r| (r.ax * r.ax + r.ay * r.ay).sqrt()).fold(0.0, Real::max);
    let arms = rms(r64.iter().map(|r| (r.ax * r.ax + r.ay * r.ay).sqrt()));
    assert!(amax < 3.0 * arms, "largest acceleration {amax:.3e} against rms {arms:.3e}: an edge feels a wall");
}
