//! The f64 pair loop: neighbours gathered in blocks of 4 from the packed records
//! (`NeighbourData`), then the generic pair terms of forces/mod.rs on each lane.
use super::{lane_geometry, lane_terms, Acc, Block, Centre, NeighbourData, PairParams};
use crate::kernel::Shape;
use crate::rates::Rates;
use crate::Real;
#[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
use crate::lane::{x4::F64x4, Lane};

/// Lanes of the f64 blocked pair loop: neighbours are gathered in blocks of `LANES` into
/// struct-of-arrays scratch, then every lane runs the same branch-free arithmetic (the
/// generic `lane_geometry`/`lane_terms`, as the mixed loop) so the compiler emits vector
/// instructions (one ymm register per field). Tested against the O(N²) reference kept in
/// the test code (tests/integration/pair_reference), the mixed loop against this one.
const LANES: usize = 4;

// `columns4` reads fields by position: the blocks are 4 lanes, and NeighbourData keeps
// x, y, u, v | ρ, m, P/ρ², V | τxx, τxy, τyy, fluid in this order.
const _: () = {
    use std::mem::offset_of;
    const R: usize = std::mem::size_of::<Real>();
    assert!(LANES == 4);
    assert!(offset_of!(NeighbourData, x) == 0 && offset_of!(NeighbourData, v) == 3 * R);
    assert!(offset_of!(NeighbourData, rho) == 4 * R && offset_of!(NeighbourData, vol) == 7 * R);
    assert!(offset_of!(NeighbourData, txx) == 8 * R && offset_of!(NeighbourData, is_fluid) == 11 * R);
    assert!(offset_of!(NeighbourData, su) == 14 * R && offset_of!(NeighbourData, sv) == 15 * R);
    assert!(std::mem::size_of::<NeighbourData>() == 16 * R);
};

/// Fields j, j+1, j+2, j+3 of four neighbours' records, each as four lanes: one 4 × 4
/// transpose of four 32-byte loads instead of sixteen scalar gathers.
#[inline(always)]
fn columns4(nb: &[&NeighbourData; LANES], j: usize) -> [[Real; LANES]; 4] {
    debug_assert!(j + 4 <= 16);
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
    {
        columns4_x4(nb, j).map(F64x4::to_array)
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma")))]
    {
        let field = |d: &NeighbourData, m: usize| -> Real {
            // SAFETY: NeighbourData is repr(C) with 16 Real fields, so fields j..j+4 (j ≤ 12)
            // lie inside each record.
            unsafe { *(d as *const NeighbourData).cast::<Real>().add(m) }
        };
        std::array::from_fn(|m| std::array::from_fn(|k| field(nb[k], j + m)))
    }
}

/// `columns4` as registers.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
#[inline(always)]
fn columns4_x4(nb: &[&NeighbourData; LANES], j: usize) -> [F64x4; 4] {
    debug_assert!(j + 4 <= 16);
    // SAFETY: AVX is enabled at compile time; NeighbourData is repr(C) with 16 Real fields,
    // so fields j..j+4 (j ≤ 12) lie inside each record.
    unsafe {
        use std::arch::x86_64::*;
        let row = |k: usize| _mm256_loadu_pd((nb[k] as *const NeighbourData).cast::<Real>().add(j));
        let (r0, r1, r2, r3) = (row(0), row(1), row(2), row(3));
        let t0 = _mm256_unpacklo_pd(r0, r1);
        let t1 = _mm256_unpackhi_pd(r0, r1);
        let t2 = _mm256_unpacklo_pd(r2, r3);
        let t3 = _mm256_unpackhi_pd(r2, r3);
        [
            F64x4(_mm256_permute2f128_pd(t0, t2, 0x20)),
            F64x4(_mm256_permute2f128_pd(t1, t3, 0x20)),
            F64x4(_mm256_permute2f128_pd(t0, t2, 0x31)),
            F64x4(_mm256_permute2f128_pd(t1, t3, 0x31)),
        ]
    }
}

/// The sums of the head of this module in blocks of `LANES` neighbours, the portable form:
/// an array of `LANES` scalars per field, left to the compiler's vectoriser (the summation
/// order differs from a plain loop, so results agree with one to rounding, and are still
/// independent of the thread count).
#[inline(always)]
pub(super) fn fluid_particle_lanes<K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool, const EXTRAS: bool>(
    p: &PairParams,
    data: &[NeighbourData],
    a: usize,
    nbrs: &[u32],
) -> Rates {
    let a = &data[a];
    // f64 takes the density differences of ρ itself (reference density 0).
    let centre = Centre::new(p, a.u, a.v, [a.rho, a.rho], a.p_rho2, a.tensile, a.c, [a.txx, a.txy, a.tyy], [a.su, a.sv]);
    let mut acc = Acc::<Real, LANES>::new();
    let z = [0.0; LANES];
    // EXTRAS: XSPH or shifting is on (a compile-time false drops their sums from the loop,
    // ≈ 5 % of the force stage with both off: docs/performance.md, "How the numbers moved").
    let shift_rho = EXTRAS && p.shift_ah > 0.0 && p.shift_continuity;
    let (period, half_period) = match p.periodic.length {
        Some(l) => (l, 0.5 * l),
        None => (0.0, Real::INFINITY),
    };
    // A massless dummy 1 km above pads the last block: outside the support, adds zero.
    let dummy = NeighbourData { x: a.x, y: a.y + 1.0e3, rho: a.rho, c: a.c, ..NeighbourData::default() };
    for chunk in nbrs.chunks(LANES) {
        let nb: [&NeighbourData; LANES] = std::array::from_fn(|k| if k < chunk.len() { &data[chunk[k] as usize] } else { &dummy });
        let [x, y, u, v] = columns4(&nb, 0);
        let [rho, mass, p_rho2, vol] = columns4(&nb, 4);
        let [txx, txy, tyy, fluid] = if SPS || (EXTRAS && p.xsph_epsilon > 0.0) || DIFFUSION { columns4(&nb, 8) } else { [z; 4] };
        let [_, _, su, sv] = if shift_rho { columns4(&nb, 12) } else { [z; 4] };
        let blk = Block::<Real, LANES> {
            dx: std::array::from_fn(|k| {
                let d0 = a.x - x[k];
                if d0 > half_period { d0 - period } else if d0 < -half_period { d0 + period } else { d0 }
            }),
            dy: std::array::from_fn(|k| a.y - y[k]),
            u,
            v,
            rho,
            rho_dev: rho,
            mass,
            p_rho2,
            vol,
            c: if ARTIFICIAL { std::array::from_fn(|k| nb[k].c) } else { z },
            txx,
            txy,
            tyy,
            fluid,
            su,
            sv,
        };
        for k in 0..LANES {
            let geo = lane_geometry::<Real, K>(&centre, blk.dx[k], blk.dy[k], blk.rho[k]);
            lane_terms::<Real, LANES, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION, EXTRAS>(&centre, &blk, k, geo, &mut acc);
        }
    }
    acc.finish(p, a.y, a.u, a.v)
}

/// `fluid_particle_lanes` with one AVX2 register per field: each block of 4 neighbours is a
/// single "lane" (`F64x4`) of the generic pair arithmetic, written as vector code rather than
/// left to the vectoriser. Each register lane does what the portable loop's lane does, so
/// the two give the same bits (tests/integration/numerics.rs).
#[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
#[inline(always)]
pub(super) fn fluid_particle_x4<K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool, const EXTRAS: bool>(
    p: &PairParams,
    data: &[NeighbourData],
    a: usize,
    nbrs: &[u32],
) -> Rates {
    let a = &data[a];
    let s = F64x4::splat;
    let centre = Centre::new(p, s(a.u), s(a.v), [s(a.rho), s(a.rho)], s(a.p_rho2), s(a.tensile), s(a.c), [s(a.txx), s(a.txy), s(a.tyy)], [s(a.su), s(a.sv)]);
    let mut acc = Acc::<F64x4, 1>::new();
    let z = F64x4::ZERO;
    let shift_rho = EXTRAS && p.shift_ah > 0.0 && p.shift_continuity;
    let (period, half_period) = match p.periodic.length {
        Some(l) => (l, 0.5 * l),
        None => (0.0, Real::INFINITY),
    };
    let (period, half, neg_half) = (s(period), s(half_period), s(-half_period));
    let (ax, ay) = (s(a.x), s(a.y));
    let dummy = NeighbourData { x: a.x, y: a.y + 1.0e3, rho: a.rho, c: a.c, ..NeighbourData::default() };
    for chunk in nbrs.chunks(LANES) {
        let nb: [&NeighbourData; LANES] = std::array::from_fn(|k| if k < chunk.len() { &data[chunk[k] as usize] } else { &dummy });
        let [x, y, u, v] = columns4_x4(&nb, 0);
        let [rho, mass, p_rho2, vol] = columns4_x4(&nb, 4);
        let [txx, txy, tyy, fluid] = if SPS || (EXTRAS && p.xsph_epsilon > 0.0) || DIFFUSION { columns4_x4(&nb, 8) } else { [z; 4] };
        let [_, _, su, sv] = if shift_rho { columns4_x4(&nb, 12) } else { [z; 4] };
        // as the portable loop: d − L beyond +L/2, d + L below −L/2
        let d0 = ax - x;
        let dx = half.select_lt(d0, d0 - period, d0.select_lt(neg_half, d0 + period, d0));
        let dy = ay - y;
        let blk = Block::<F64x4, 1> {
            dx: [dx],
            dy: [dy],
            u: [u],
            v: [v],
            rho: [rho],
            rho_dev: [rho],
            mass: [mass],
            p_rho2: [p_rho2],
            vol: [vol],
            c: [if ARTIFICIAL { F64x4::from_array(std::array::from_fn(|k| nb[k].c)) } else { z }],
            txx: [txx],
            txy: [txy],
            tyy: [tyy],
            fluid: [fluid],
            su: [su],
            sv: [sv],
        };
        let geo = lane_geometry::<F64x4, K>(&centre, dx, dy, rho);
        lane_terms::<F64x4, 1, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION, EXTRAS>(&centre, &blk, 0, geo, &mut acc);
    }
    acc.finish(p, a.y, a.u, a.v)
}
