//! The optimised neighbour-list evaluation against an O(N²) all-pairs reference, and the
//! wall lists the modified DBC skips.
use flumesph_core::config::KernelKind;
use flumesph_core::forces::{self, PairParams};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{ParticleKind, Real, Solver, SolverConfig};

use crate::common::*;
use crate::pair_reference;

#[test]
fn neighbour_list_matches_all_pairs_reference() {
    // The solver's pair loop (blocked, over the Verlet list) against the O(N²) reference
    // kept in the test code (tests/integration/pair_reference), on random patches: both kernels, a
    // closed patch, a periodic strip whose pairs wrap and a doubly periodic box whose pairs
    // wrap in x and y, and the sets of terms below. The same
    // sums in another order: agree to 1e-12 of each value (+ 1e-12 absolute).
    let dx = 1.0e-3;
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for (periodic, box_) in [(false, false), (true, false), (true, true)] {
            let mut c = config_all_terms(dx, kind);
            // with particle shifting (its ∇C sum and its velocity terms); the patch's edges
            // are free surface (∇·r below the threshold, not shifted), its interior is shifted
            c.shifting = 2.0;
            let (nx, ny) = if box_ { (14, 13) } else if periodic { (40, 6) } else { (12, 10) };
            if periodic {
                c.periodic_length = Some(nx as Real * dx);
            }
            if box_ {
                // no free surface in the box: the shift in its transport-velocity form
                c.periodic_height = Some(ny as Real * dx);
                c.shifting_speed = flumesph_core::config::ShiftSpeed::Sound;
                c.gravity = [0.0, 0.0];
            }
            let mut s = Solver::new(c.clone(), random_patch(nx, ny, dx, 3)).unwrap();
            for _ in 0..5 {
                s.step().unwrap();
            }
            let params = PairParams::new(&s.config, *s.kernel());
            let mut list = flumesph_core::neighbours::NeighbourList::default();
            let mut p = s.particles.clone();
            list.rebuild(&mut p, c.support(), c.neighbour_skin, flumesph_core::neighbours::Periodic { length: c.periodic_length, height: c.periodic_height });
            let mut data = Vec::new();
            forces::pack(&p, s.eos(), None, &mut data);
            // As configured (laminar, SPS, diffusion, shifting); artificial viscosity and the
            // tensile correction instead of the laminar term; shifting off (the f64 loop's
            // EXTRAS = false); XSPH.
            let mut artificial = params;
            (artificial.laminar, artificial.artificial_alpha, artificial.tensile) = (false, 0.1, true);
            let mut plain = params;
            plain.shift_ah = 0.0;
            let mut xsph = plain;
            xsph.xsph_epsilon = 0.3;
            // the kernel-gradient-corrected pressure gradient, with the transport-velocity shift
            let mut corrected = params;
            (corrected.corrected_pressure, corrected.shift_speed) = (true, Some(10.0));
            // the shift in the continuity sum (no velocity correction), with made-up shift
            // velocities of the last evaluation in the records
            let mut ale = params;
            ale.shift_continuity = true;
            let mut data_ale = data.clone();
            for (k, d) in data_ale.iter_mut().enumerate() {
                (d.su, d.sv) = (0.01 * (k as Real).sin(), 0.01 * (1.7 * k as Real).cos());
            }
            let shifted = |r: &[forces::Rates]| r.iter().zip(&p.u).filter(|(r, u)| r.vx != **u).count();
            for (terms, pv) in [("configured", params), ("artificial+tensile", artificial), ("no shifting", plain), ("xsph", xsph), ("shift in continuity", ale), ("corrected pressure", corrected)] {
                let data = if pv.shift_continuity { &data_ale } else { &data };
                let reference = pair_reference::evaluate(&pv, dx, data);
                let mut rates = Vec::new();
                forces::evaluate(&pv, &list, &data[..], &mut rates);
                if terms == "configured" {
                    assert!(shifted(&reference) > p.len() / 4, "too few particles shifted to test the shift");
                }
                // rounding is relative to the sums' largest terms: in the box, with no free
                // surface, each particle's pressure terms cancel to a small rest, so a field's
                // tolerance scales with its largest value over the particles
                let mut largest = std::collections::HashMap::new();
                for pass in 0..2 {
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
                        let top: &mut Real = largest.entry(name).or_insert(0.0);
                        if pass == 0 {
                            *top = top.max(a.abs());
                            continue;
                        }
                        let scale = if box_ { *top } else { a.abs() };
                        assert!(
                            (a - b).abs() <= 1e-12 * (1.0 + scale),
                            "{kind:?} periodic={periodic} box={box_} {terms}, particle {k} {name}: reference {a} vs {b}"
                        );
                    }
                }
                }
            }
        }
    }
}
#[test]
fn skipped_wall_lists_leave_the_fluid_lists_alone() {
    // Under the modified DBC the walls' lists are not built (their continuity sum is unused):
    // every fluid particle must still list exactly the same neighbours, walls none.
    let c = SolverConfig::with_dx(1.0e-3);
    let spec = GeometrySpec::Flume { length: 0.02, depth: 0.01 };
    let s = Solver::from_geometry(c.clone(), &spec, 6, &InitialVelocity::Uniform { u: 0.1 }).unwrap();
    let periodic = flumesph_core::neighbours::Periodic { length: s.config.periodic_length, height: s.config.periodic_height };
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
