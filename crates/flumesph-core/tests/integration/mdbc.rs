//! The modified dynamic boundary condition (`numerics.boundary = "mdbc"`): the wall particles
//! of still water carry its hydrostatic density, the fluid stays put, and the result does not
//! depend on the thread count. The extrapolation itself (exact for a linear density field)
//! is unit-tested in boundary/modified.rs.
use flumesph_core::config::{BoundaryKind, DiffusionKind, FilterKind};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{ParticleKind, Particles, Real, Solver, SolverConfig};

const DX: Real = 2.0e-3;
const DEPTH: Real = 0.03;
const LAYERS: usize = 6;

fn still_water(threads: usize) -> Solver {
    still_water_with(threads, BoundaryKind::Modified)
}

fn still_water_with(threads: usize, boundary: BoundaryKind) -> Solver {
    let mut c = SolverConfig::with_dx(DX);
    c.gravity = [0.0, -9.81];
    c.threads = threads;
    c.boundary = boundary;
    c.density_diffusion = DiffusionKind::Fourtakas;
    c.density_filter = FilterKind::None;
    let spec = GeometrySpec::Flume { length: 0.04, depth: DEPTH };
    Solver::from_geometry(c, &spec, LAYERS, &InitialVelocity::Rest).unwrap()
}

#[test]
fn still_water_walls_carry_the_hydrostatic_density() {
    let mut s = still_water(1);
    let (rho0, c0) = (s.config.rho0, s.config.c0);
    // δρ under a hydrostatic column (linear EOS limit: ρ₀ g (H − y)/c₀²): 0.082 kg/m³ at the bed.
    let hydro = |y: Real| rho0 * 9.81 * (DEPTH - y) / (c0 * c0);
    // Row k of the walls (k = 0 on the bed line, Δx/2 apart) or LAYERS for the first fluid row.
    let row = |p: &Particles, i: usize| -> Option<usize> {
        if p.kind[i] == ParticleKind::Wall {
            Some((-p.y[i] / (0.5 * DX)).round() as usize)
        } else if p.y[i] < 0.6 * DX {
            Some(LAYERS)
        } else {
            None
        }
    };
    // Time means over 0.05-0.1 s: 25 acoustic periods 4H/c₀ of the column.
    while s.time < 0.05 {
        s.step().unwrap();
    }
    let (mut sum, mut count) = (vec![0.0; LAYERS + 1], vec![0.0; LAYERS + 1]);
    while s.time < 0.1 {
        s.step().unwrap();
        let p = &s.particles;
        for i in 0..p.len() {
            if let Some(k) = row(p, i) {
                sum[k] += p.rho[i] - rho0;
                count[k] += 1.0;
            }
        }
    }
    // Each layer's mean δρ against the hydrostatic value at its height. Measured (2 mm,
    // 6 layers, Fourtakas diffusion): 0.72 (top layer) to 0.99 (deepest), the first fluid
    // row itself at 0.79 (next to a particle wall part of the weight is carried through the
    // kernel sum's deficiency, so the column needs less compression). The same test under
    // DBC: the top layer sits at the clamp (ratio 0), the next ones at 0.5-1.8. Asserted:
    // 0.6-1.4.
    for k in 0..LAYERS {
        let y = -(k as Real) * 0.5 * DX;
        let mean = sum[k] / count[k];
        eprintln!("wall layer y = {:.1} mm: mean δρ {mean:.5} kg/m³, hydrostatic {:.5}", y * 1e3, hydro(y));
        let ratio = mean / hydro(y);
        assert!(ratio > 0.6 && ratio < 1.4, "layer {k}: δρ {mean} against {} (ratio {ratio})", hydro(y));
    }
    eprintln!("first fluid row: mean δρ {:.5}, hydrostatic {:.5}", sum[LAYERS] / count[LAYERS], hydro(0.5 * DX));
    let p = &s.particles;
    let first: Vec<usize> = (0..p.len()).filter(|&i| row(p, i) == Some(LAYERS)).collect();
    let y1 = first.iter().map(|&i| p.y[i]).sum::<Real>() / first.len() as Real;
    eprintln!("first fluid row at {:.4} mm (start {:.4})", y1 * 1e3, 0.5 * DX * 1e3);
    // No gap and no sinking into the wall: measured 0.021Δx lower than at the start.
    assert!((y1 - 0.5 * DX).abs() < 0.15 * DX, "{y1}");
    let p = &s.particles;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == ParticleKind::Fluid).collect();
    let vmax = fluid.iter().map(|&i| p.u[i].hypot(p.v[i])).fold(0.0, Real::max);
    let ymin = fluid.iter().map(|&i| p.y[i]).fold(Real::INFINITY, Real::min);
    eprintln!("max fluid speed {vmax:.2e} m/s, lowest fluid particle {:.3} mm", ymin * 1e3);
    // Free-fall speed over one Δx is (2 g Δx)^½ = 0.2 m/s: the fluid must stay far below it.
    assert!(vmax < 0.01, "{vmax}");
    assert!(ymin > 0.25 * DX, "{ymin}");
}

#[test]
fn mdbc_gives_the_same_bits_on_any_thread_count() {
    let run = |threads| {
        let mut s = still_water(threads);
        s.config.gravity = [0.05, -9.81];
        for _ in 0..40 {
            s.step().unwrap();
        }
        s.particles.clone()
    };
    let (a, b): (Particles, Particles) = (run(1), run(2));
    assert_eq!(a.x, b.x);
    assert_eq!(a.u, b.u);
    assert_eq!(a.rho, b.rho);
}

#[test]
fn mdbc_without_a_geometry_is_refused() {
    let mut c = SolverConfig::with_dx(DX);
    c.boundary = BoundaryKind::Modified;
    let mut p = Particles::default();
    p.push(0.0, 0.0, 0.0, 0.0, 1000.0, 1e-3, ParticleKind::Fluid);
    let err = Solver::new(c.clone(), p).err().expect("refused").to_string();
    assert!(err.contains("numerics.boundary"), "{err}");
    // Two layers do not fill the kernel's reach (h = 1.5Δx needs 6): refused, field named.
    let flume = GeometrySpec::Flume { length: 0.04, depth: DEPTH };
    let err = Solver::from_geometry(c.clone(), &flume, 2, &InitialVelocity::Rest).err().expect("refused").to_string();
    assert!(err.contains("numerics.wall_layers") && err.contains("at least 6"), "{err}");
    // A tank has corners: refused with the same field named.
    let tank = GeometrySpec::Tank {
        length: 0.02,
        height: 0.02,
        fluid_blocks: vec![flumesph_core::geometry::Block { x: [0.0, 0.01], y: [0.0, 0.01] }],
    };
    let err = Solver::from_geometry(c, &tank, 6, &InitialVelocity::Rest).err().expect("refused").to_string();
    assert!(err.contains("numerics.boundary") && err.contains("tank"), "{err}");
}
