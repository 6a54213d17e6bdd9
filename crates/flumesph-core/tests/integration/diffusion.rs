//! The density diffusion term (δ-SPH, `numerics.density_diffusion`): its coefficient and
//! sign against the analytic Laplacian, its conservation, and the Fourtakas et al. (2019)
//! hydrostatic correction.
use flumesph_core::config::DiffusionKind;
use flumesph_core::{ParticleKind, Particles, Real, Solver, SolverConfig};

/// A still lattice of nx × ny particles with density ρ(x, y).
fn lattice(nx: usize, ny: usize, dx: Real, rho: impl Fn(Real, Real) -> Real) -> Particles {
    let mut p = Particles::default();
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = ((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
            let r = rho(x, y);
            p.push(x, y, 0.0, 0.0, r, 1000.0 * dx * dx, ParticleKind::Fluid);
        }
    }
    p
}

fn config(dx: Real, kind: DiffusionKind, gravity: [Real; 2]) -> SolverConfig {
    let mut c = SolverConfig::with_dx(dx);
    c.gravity = gravity;
    c.threads = 1;
    c.density_diffusion = kind;
    c
}

/// dρ/dt of every particle of `p` under `c` (fresh solver: rates at t = 0).
fn drho(c: SolverConfig, p: &Particles) -> Vec<Real> {
    let s = Solver::new(c, p.clone()).unwrap();
    // The solver may reorder particles: return in the order of `p` (by id).
    let mut out = vec![0.0; p.len()];
    for (k, &id) in s.particles.id.iter().enumerate() {
        out[id as usize] = s.rates()[k].drho;
    }
    out
}

#[test]
fn diffusion_is_delta_h_c0_times_the_laplacian_of_rho() {
    // A Gaussian bump ρ = ρ₀ + A exp(−r²/σ²) at rest: only the diffusion term makes dρ/dt
    // (v = 0), and at the centre ∇²ρ = −4A/σ². With σ = 8Δx (h = 1.5Δx) the SPH Laplacian's
    // truncation error is O((h/σ)²) ≈ 4 % and the η² = 0.01h² regularisation about 1 %;
    // measured −2.7 %. Asserted within 5 %, and the sign (a bump decays).
    let dx = 1.0e-3;
    let (n, sigma, amp) = (48, 8.0e-3, 1.0);
    let centre = 24.0 * dx;
    let bump = |x: Real, y: Real| 1000.0 + amp * (-((x - centre).powi(2) + (y - centre).powi(2)) / (sigma * sigma)).exp();
    // Centre the bump on a particle.
    let p = lattice(n, n, dx, |x, y| bump(x - 0.5 * dx, y - 0.5 * dx));
    let c = config(dx, DiffusionKind::Molteni, [0.0, 0.0]);
    let (delta, h, c0) = (c.diffusion_delta, c.h, c.c0);
    let with = drho(c.clone(), &p);
    let without = drho(config(dx, DiffusionKind::None, [0.0, 0.0]), &p);
    let k = 24 * n + 24;
    assert!((p.x[k] - 0.5 * dx - centre).abs() < 1e-12 && (p.y[k] - 0.5 * dx - centre).abs() < 1e-12);
    let got = with[k] - without[k];
    let want = delta * h * c0 * (-4.0 * amp / (sigma * sigma));
    eprintln!("dρ/dt at the centre {got:.5e}, δhc₀∇²ρ = {want:.5e}, ratio {:.4}", got / want);
    assert!(got < 0.0);
    assert!((got / want - 1.0).abs() < 0.05, "{got} vs {want}");
}

#[test]
fn diffusion_conserves_the_volume_weighted_density() {
    // Each pair adds D V_b φ_ab F to a and D V_a φ_ba F to b with φ_ba = −φ_ab (the
    // hydrostatic part is linear in y_ab), so Σ_a V_a (dρ_a/dt)_diffusion = 0 to rounding.
    let dx = 1.0e-3;
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    let mut p = lattice(20, 15, dx, |_, _| 0.0);
    for k in 0..p.len() {
        p.x[k] += 0.2 * dx * (rnd() - 0.5);
        p.y[k] += 0.2 * dx * (rnd() - 0.5);
        p.rho[k] = 1000.0 * (1.0 + 0.01 * (rnd() - 0.5));
    }
    for kind in [DiffusionKind::Molteni, DiffusionKind::Fourtakas] {
        let with = drho(config(dx, kind, [0.0, -9.81]), &p);
        let without = drho(config(dx, DiffusionKind::None, [0.0, -9.81]), &p);
        let (mut sum, mut scale) = (0.0, 0.0);
        for k in 0..p.len() {
            let v = p.mass[k] / p.rho[k] * (with[k] - without[k]);
            sum += v;
            scale += v.abs();
        }
        eprintln!("{kind:?}: Σ V Δ(dρ/dt) = {sum:.3e} of Σ|·| = {scale:.3e}");
        assert!(scale > 0.0);
        assert!(sum.abs() < 1e-12 * scale, "{kind:?}: {sum} of {scale}");
    }
}

#[test]
fn fourtakas_leaves_a_hydrostatic_column_alone() {
    // ρ = ρ₀(1 + g(H − y)/c₀²), the linearised hydrostatic state: the Fourtakas term removes
    // exactly this density difference from every pair, so it adds nothing anywhere (rounding
    // of ρ ≈ 1000: ~1e-13 per pair). Molteni's term diffuses the same column where the
    // kernel is cut by the free surface and the bottom.
    let dx = 1.0e-3;
    let (g, c0, height) = (9.81, 60.0, 0.03);
    let p = lattice(20, 30, dx, |_, y| 1000.0 * (1.0 + g * (height - y) / (c0 * c0)));
    let without = drho(config(dx, DiffusionKind::None, [0.0, -g]), &p);
    let change = |kind| {
        let with = drho(config(dx, kind, [0.0, -g]), &p);
        with.iter().zip(&without).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max)
    };
    let (molteni, fourtakas) = (change(DiffusionKind::Molteni), change(DiffusionKind::Fourtakas));
    eprintln!("max |Δ dρ/dt|: Molteni {molteni:.3e}, Fourtakas {fourtakas:.3e} kg/m³/s");
    assert!(molteni > 1.0, "Molteni should diffuse the truncated column: {molteni}");
    assert!(fourtakas < 1e-8 * molteni, "{fourtakas} vs {molteni}");
}

