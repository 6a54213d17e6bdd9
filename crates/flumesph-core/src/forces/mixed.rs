//! The mixed-precision pair loop (`numerics.precision = "mixed"`): the pair terms of
//! `super::lane_geometry` and `super::lane_terms` in f32. Three forms, picked at run time
//! from the CPU by `fluid_fn_for`: blocks of 16 neighbours in one AVX-512 register per field
//! (`lane::x16::F32x16`), blocks of 8 in one AVX2 register (`lane::x8::F32x8`), both through
//! `fluid_particle_wide`; and, elsewhere, the portable loop over `[f32; 8]` arrays (also
//! compiled for AVX2, for the shift in the continuity). The 16- and 8-lane forms sum in a
//! different order, so they agree to f32 rounding, not to the bit; the portable loop gives
//! its AVX2 build's bits.
//!
//! Each particle's neighbour-side data is one 64-byte record of 16 f32 (`Packed32`), so a
//! block is one aligned 512-bit load per record and a 16 × 16 transpose (AVX-512), or 16
//! aligned 256-bit loads and two 8 × 8 transposes (AVX), instead of one scalar load and
//! insert per field and neighbour.
//!
//! Precision: positions are stored as f32 pairs hi + lo (hi = f32(x), lo = f32(x − hi)),
//! and the separation is formed as (hi_a − hi_b) + (lo_a − lo_b) with the periodic shift
//! applied to the particle near the end of the period first: by Sterbenz's lemma hi_a −
//! hi_b is exact for nearby particles, so r_ab carries about 1e-9 m of error in a 0.2 m
//! flume, where f32(x) alone would carry 1.5e-8 m (1e-5 of Δx = 1.5 mm). P/ρ², τ/ρ², m/ρ
//! are computed in f64 and rounded once. The density is stored as ρ − ρ₀, so the density
//! diffusion's differences ρ_a − ρ_b keep f32's relative precision (ρ itself would lose
//! about 6e-5 kg/m³ to rounding, 1e-2 of a typical difference). Sums are per-lane f32 over at most a few tens of
//! terms, summed in f64; the centre particle's own velocity (dr/dt) and position (drag)
//! stay f64. Everything outside the pair loop (state, EOS, integration, filters) is f64.
use super::{geometry, pick_terms, terms, Acc, Block, Centre, FluidFn, Geometry, PairData, PairParams, Rates, RawFluidFn};
use crate::cpu::Isa;
use crate::eos::Eos;
use crate::kernel::Shape;
use crate::state::{ParticleKind, Particles};
use crate::pressure::hydrostatic_split::Split;
use crate::{tensile, Real};
use rayon::prelude::*;

const XH: usize = 0;
const XL: usize = 1;
const YH: usize = 2;
const YL: usize = 3;
const U: usize = 4;
const V: usize = 5;
const RHO: usize = 6;
const MASS: usize = 7;
const PRHO2: usize = 8;
const VOL: usize = 9;
const TXX: usize = 10;
const TXY: usize = 11;
const TYY: usize = 12;
const FLUID: usize = 13;
const C: usize = 14;
const TENS: usize = 15;

/// Lanes of the f32 loop.
const L: usize = 8;

/// Blocks whose kernel geometry is computed in one pass before their pair terms.
const G: usize = 4;

/// One particle's neighbour-side data in f32: x hi/lo, y hi/lo, u, v, ρ − ρ₀, m, P/ρ², m/ρ,
/// τxx/ρ², τxy/ρ², τyy/ρ², is-fluid, c, R (tensile).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct Packed32 {
    pub f: [f32; 16],
}

/// The mixed-precision data: the f32 records, each particle's f64 (x, y, u, v), and its
/// shift velocity of the last evaluation (numerics.shifting_continuity; zero otherwise),
/// kept beside the 64-byte records.
#[derive(Debug, Clone, Default)]
pub struct MixedData {
    pub recs: Vec<Packed32>,
    pub exact: Vec<[Real; 4]>,
    pub shift: Vec<[Real; 2]>,
}

#[inline(always)]
fn split(x: Real) -> (f32, f32) {
    let hi = x as f32;
    (hi, (x - hi as Real) as f32)
}

/// Fills the mixed data from the state (P already from the EOS); the shift velocities only
/// where the continuity equation reads them (`shift_rho`).
pub fn pack(particles: &Particles, eos: &Eos, reference: Option<Split>, data: &mut MixedData, shift_rho: bool) {
    let n = particles.len();
    data.recs.resize(n, Packed32::default());
    data.exact.resize(n, [0.0; 4]);
    data.shift.clear();
    if shift_rho {
        data.shift.extend(particles.shift_u.iter().zip(&particles.shift_v).map(|(&u, &v)| [u, v]));
    }
    data.recs.par_iter_mut().zip(data.exact.par_iter_mut()).enumerate().for_each(|(i, (d, e))| {
        let rho = particles.rho[i];
        let inv_rho2 = 1.0 / (rho * rho);
        let p_rho2 = super::pair_pressure(particles, reference, i) * inv_rho2;
        let (xh, xl) = split(particles.x[i]);
        let (yh, yl) = split(particles.y[i]);
        let fluid = if particles.kind[i] == ParticleKind::Fluid { 1.0 } else { 0.0 };
        let f = [
            xh,
            xl,
            yh,
            yl,
            particles.u[i] as f32,
            particles.v[i] as f32,
            (rho - eos.rho0) as f32,
            particles.mass[i] as f32,
            p_rho2 as f32,
            (particles.mass[i] / rho) as f32,
            (particles.tau_xx[i] * inv_rho2) as f32,
            (particles.tau_xy[i] * inv_rho2) as f32,
            (particles.tau_yy[i] * inv_rho2) as f32,
            fluid,
            eos.sound_speed(rho) as f32,
            tensile::coefficient(p_rho2) as f32,
        ];
        *d = Packed32 { f };
        *e = [particles.x[i], particles.y[i], particles.u[i], particles.v[i]];
    });
}

/// The 16 fields of 8 records as 16 columns of 8 lanes: with `AVX`, two aligned 256-bit
/// loads per record and two 8 × 8 transposes, else one scalar load per field and record.
#[inline(always)]
fn columns<const AVX: bool>(nb: &[&Packed32; L]) -> [[f32; L]; 16] {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        return columns_avx(nb);
    }
    std::array::from_fn(|j| std::array::from_fn(|k| nb[k].f[j]))
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn columns_avx(nb: &[&Packed32; L]) -> [[f32; L]; 16] {
    use std::arch::x86_64::*;
    let mut out = [[0.0f32; L]; 16];
    // SAFETY: runs only inlined into a loop compiled for AVX2 (run where the CPU has it);
    // every record is 64-byte aligned (repr align(64)), so both 32-byte halves are aligned
    // loads; the stores write whole 8-float rows of `out`.
    unsafe {
        for half in 0..2 {
            let r: [__m256; L] = std::array::from_fn(|k| _mm256_load_ps(nb[k].f.as_ptr().add(8 * half)));
            let t0 = _mm256_unpacklo_ps(r[0], r[1]);
            let t1 = _mm256_unpackhi_ps(r[0], r[1]);
            let t2 = _mm256_unpacklo_ps(r[2], r[3]);
            let t3 = _mm256_unpackhi_ps(r[2], r[3]);
            let t4 = _mm256_unpacklo_ps(r[4], r[5]);
            let t5 = _mm256_unpackhi_ps(r[4], r[5]);
            let t6 = _mm256_unpacklo_ps(r[6], r[7]);
            let t7 = _mm256_unpackhi_ps(r[6], r[7]);
            let u0 = _mm256_shuffle_ps::<0x44>(t0, t2);
            let u1 = _mm256_shuffle_ps::<0xEE>(t0, t2);
            let u2 = _mm256_shuffle_ps::<0x44>(t1, t3);
            let u3 = _mm256_shuffle_ps::<0xEE>(t1, t3);
            let u4 = _mm256_shuffle_ps::<0x44>(t4, t6);
            let u5 = _mm256_shuffle_ps::<0xEE>(t4, t6);
            let u6 = _mm256_shuffle_ps::<0x44>(t5, t7);
            let u7 = _mm256_shuffle_ps::<0xEE>(t5, t7);
            let cols = [
                _mm256_permute2f128_ps::<0x20>(u0, u4),
                _mm256_permute2f128_ps::<0x20>(u1, u5),
                _mm256_permute2f128_ps::<0x20>(u2, u6),
                _mm256_permute2f128_ps::<0x20>(u3, u7),
                _mm256_permute2f128_ps::<0x31>(u0, u4),
                _mm256_permute2f128_ps::<0x31>(u1, u5),
                _mm256_permute2f128_ps::<0x31>(u2, u6),
                _mm256_permute2f128_ps::<0x31>(u3, u7),
            ];
            for (j, c) in cols.iter().enumerate() {
                _mm256_storeu_ps(out[8 * half + j].as_mut_ptr(), *c);
            }
        }
    }
    out
}

/// The period as hi + lo, and half of it for the minimum-image test (no period: 0, 0, ∞).
#[inline(always)]
fn period_hi_lo(period: Option<Real>) -> (f32, f32, f32) {
    match period {
        Some(len) => {
            let (h, l) = split(len);
            (h, l, (0.5 * len) as f32)
        }
        None => (0.0, 0.0, f32::INFINITY),
    }
}

/// a − b from hi + lo f32 pairs, across a period held as hi + lo (`period_hi_lo`; ±`half` its
/// half): whichever of the two lies near the end of the period is shifted back by it before
/// the hi and the lo parts are differenced, so no f32 rounding of the sum comes in; no
/// period (0, ±∞) shifts neither. In x, and in the box in y.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn minimum_image_hi_lo<F: crate::lane::Lane>(ah: F, al: F, bh: F, bl: F, ph: F, pl: F, half: F, neg_half: F) -> F {
    let (zero, d) = (F::ZERO, ah - bh);
    let (sa, sla) = (half.select_lt(d, ph, zero), half.select_lt(d, pl, zero));
    let (sb, slb) = (d.select_lt(neg_half, ph, zero), d.select_lt(neg_half, pl, zero));
    ((ah - sa) - (bh - sb)) + ((al - sla) - (bl - slb))
}

/// The record that pads the last block of centre particle `af`: a massless dummy 1 km
/// above it, outside the support, so it adds zero.
#[inline(always)]
fn padding(af: &[f32; 16]) -> Packed32 {
    let mut dummy = Packed32::default();
    dummy.f[XH] = af[XH];
    dummy.f[YH] = af[YH] + 1.0e3;
    dummy.f[RHO] = af[RHO];
    dummy.f[C] = af[C];
    dummy
}

/// The f32 blocked pair loop of fluid particle a (`AVX`: gathered with AVX transposes).
#[inline(always)]
fn fluid_particle<const AVX: bool, K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool>(
    p: &PairParams,
    data: &MixedData,
    a: usize,
    nbrs: &[u32],
) -> Rates {
    let recs = &data.recs;
    let af = &recs[a].f;
    let rho0 = p.rho0 as f32;
    let shift_rho = p.shift_ah > 0.0 && p.shift_continuity;
    let shift_of = |i: usize| if shift_rho { [data.shift[i][0] as f32, data.shift[i][1] as f32] } else { [0.0; 2] };
    let centre = Centre::new(p, af[U], af[V], [rho0 + af[RHO], af[RHO]], af[PRHO2], af[TENS], af[C], [af[TXX], af[TXY], af[TYY]], shift_of(a));
    let mut acc = Acc::<f32, L>::new();
    let (lh, ll, half) = period_hi_lo(p.periodic.length);
    let (lyh, lyl, half_y) = period_hi_lo(p.periodic.height);
    let periodic_y = p.periodic.height.is_some();
    let (axh, axl, ayh, ayl) = (af[XH], af[XL], af[YH], af[YL]);
    let dummy = padding(af);
    let block = |chunk: &[u32]| {
        let nb: [&Packed32; L] = std::array::from_fn(|k| if k < chunk.len() { &recs[chunk[k] as usize] } else { &dummy });
        let col = columns::<AVX>(&nb);
        Block::<f32, L> {
            dx: std::array::from_fn(|k| minimum_image_hi_lo(axh, axl, col[XH][k], col[XL][k], lh, ll, half, -half)),
            dy: std::array::from_fn(|k| {
                if periodic_y {
                    minimum_image_hi_lo(ayh, ayl, col[YH][k], col[YL][k], lyh, lyl, half_y, -half_y)
                } else {
                    (ayh - col[YH][k]) + (ayl - col[YL][k])
                }
            }),
            u: col[U],
            v: col[V],
            rho: std::array::from_fn(|k| rho0 + col[RHO][k]),
            rho_dev: col[RHO],
            mass: col[MASS],
            p_rho2: col[PRHO2],
            vol: col[VOL],
            c: col[C],
            txx: col[TXX],
            txy: col[TXY],
            tyy: col[TYY],
            fluid: col[FLUID],
            su: std::array::from_fn(|k| chunk.get(k).map_or(0.0, |&b| shift_of(b as usize)[0])),
            sv: std::array::from_fn(|k| chunk.get(k).map_or(0.0, |&b| shift_of(b as usize)[1])),
        }
    };
    // Two passes over groups of G blocks: first every block's gather and kernel geometry
    // (short independent iterations, so several sqrt → divide chains overlap), then
    // their pair terms. One pass per block would leave the loop waiting on each chain.
    let mut blocks = [std::mem::MaybeUninit::<(Block<f32, L>, Geometry<f32, L>)>::uninit(); G];
    for group in nbrs.chunks(G * L) {
        let nblocks = group.len().div_ceil(L);
        for (slot, chunk) in blocks.iter_mut().zip(group.chunks(L)) {
            let blk = block(chunk);
            let geo = geometry::<f32, K, L>(&centre, &blk);
            slot.write((blk, geo));
        }
        for slot in &blocks[..nblocks] {
            // SAFETY: the first `nblocks` slots were written in the loop above.
            let (blk, geo) = unsafe { slot.assume_init_ref() };
            terms::<f32, L, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION>(&centre, blk, geo, &mut acc);
        }
    }
    let e = &data.exact[a];
    acc.finish(p, e[1], e[2], e[3], p.rho0 + af[RHO] as Real)
}

/// The 16 fields of 16 records as 16 vectors of 16 lanes: one aligned 512-bit load per
/// record (a record is one 64-byte line) and a 16 × 16 transpose in four rounds of 16
/// shuffles (AVX-512F). Columns the caller does not use are dropped by the compiler with
/// the shuffles of their last round.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn columns16(nb: &[&Packed32; 16]) -> [crate::lane::x16::F32x16; 16] {
    use crate::lane::x16::F32x16;
    use std::arch::x86_64::*;
    // SAFETY: runs only inlined into `wide16_avx512` (run where the CPU has AVX-512F); every
    // record is 64-byte aligned (repr align(64)) and 64 bytes long, so each load is one
    // aligned line.
    unsafe {
        let r: [__m512; 16] = std::array::from_fn(|k| _mm512_load_ps(nb[k].f.as_ptr()));
        // Round 1: pairs of rows interleaved within each 128-bit lane.
        let t: [__m512; 16] = std::array::from_fn(|i| {
            let (a, b) = (r[i & !1], r[i | 1]);
            if i % 2 == 0 {
                _mm512_unpacklo_ps(a, b)
            } else {
                _mm512_unpackhi_ps(a, b)
            }
        });
        // Round 2: u[4g + j], 128-bit lane k = rows 4g..4g+4 of field 4k + j.
        let u: [__m512; 16] = std::array::from_fn(|i| {
            let (g, j) = (i / 4, i % 4);
            let (a, b) = (t[4 * g + j / 2], t[4 * g + 2 + j / 2]);
            if j % 2 == 0 {
                _mm512_shuffle_ps::<0x44>(a, b)
            } else {
                _mm512_shuffle_ps::<0xEE>(a, b)
            }
        });
        // Rounds 3 and 4: the four row groups' 128-bit lanes gathered per field.
        let mut out = [F32x16(_mm512_setzero_ps()); 16];
        for j in 0..4 {
            let a = _mm512_shuffle_f32x4::<0x88>(u[j], u[4 + j]);
            let b = _mm512_shuffle_f32x4::<0xDD>(u[j], u[4 + j]);
            let c = _mm512_shuffle_f32x4::<0x88>(u[8 + j], u[12 + j]);
            let d = _mm512_shuffle_f32x4::<0xDD>(u[8 + j], u[12 + j]);
            out[j] = F32x16(_mm512_shuffle_f32x4::<0x88>(a, c));
            out[8 + j] = F32x16(_mm512_shuffle_f32x4::<0xDD>(a, c));
            out[4 + j] = F32x16(_mm512_shuffle_f32x4::<0x88>(b, d));
            out[12 + j] = F32x16(_mm512_shuffle_f32x4::<0xDD>(b, d));
        }
        out
    }
}

/// An f32 vector `Lane` that holds a whole block of neighbours: `F32x16` (AVX-512) or
/// `F32x8` (AVX2 + FMA).
#[cfg(target_arch = "x86_64")]
trait Wide: crate::lane::Lane {
    /// Neighbours per block.
    const N: usize;
    /// The 16 fields of the N records `nb` as 16 vectors.
    fn columns(nb: &[&Packed32]) -> [Self; 16];
}

#[cfg(target_arch = "x86_64")]
impl Wide for crate::lane::x16::F32x16 {
    const N: usize = 16;
    #[inline(always)]
    fn columns(nb: &[&Packed32]) -> [Self; 16] {
        columns16(nb.try_into().expect("a block of 16"))
    }
}

#[cfg(target_arch = "x86_64")]
impl Wide for crate::lane::x8::F32x8 {
    const N: usize = 8;
    #[inline(always)]
    fn columns(nb: &[&Packed32]) -> [Self; 16] {
        let c = columns_avx(nb.try_into().expect("a block of 8"));
        std::array::from_fn(|j| Self::from_array(c[j]))
    }
}

/// The f32 pair loop of fluid particle a with one vector register per field: each block
/// of `W::N` neighbours is a single "lane" of the generic pair arithmetic
/// (`super::lane_geometry`, `super::lane_terms`), so the same source as the portable loop
/// runs as vector code (written for the vector type, not left to the vectoriser: the AVX2
/// `F32x8` form is 5-15 % faster than the portable 8-lane loop, docs/performance.md, "The
/// 16-lane loop").
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn fluid_particle_wide<W: Wide, K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool>(
    p: &PairParams,
    data: &MixedData,
    a: usize,
    nbrs: &[u32],
) -> Rates {
    use super::{lane_geometry, lane_terms};
    let recs = &data.recs;
    let af = &recs[a].f;
    // f32 → f64 → f32 is exact, so `of` broadcasts the record's value unchanged.
    let s = |x: f32| W::of(x as f64);
    let rho0 = s(p.rho0 as f32);
    let centre = Centre::new(p, s(af[U]), s(af[V]), [rho0 + s(af[RHO]), s(af[RHO])], s(af[PRHO2]), s(af[TENS]), s(af[C]), [s(af[TXX]), s(af[TXY]), s(af[TYY])], [W::ZERO; 2]);
    let mut acc = Acc::<W, 1>::new();
    let (lh, ll, half) = period_hi_lo(p.periodic.length);
    let (lh, ll, half, neg_half) = (s(lh), s(ll), s(half), s(-half));
    let (lyh, lyl, half_y) = period_hi_lo(p.periodic.height);
    let (lyh, lyl, half_y, neg_half_y) = (s(lyh), s(lyl), s(half_y), s(-half_y));
    let periodic_y = p.periodic.height.is_some();
    let (axh, axl, ayh, ayl) = (s(af[XH]), s(af[XL]), s(af[YH]), s(af[YL]));
    let dummy = padding(af);
    // Every index is checked once here, so full blocks are gathered without bounds checks
    // (those checks and the padding branches inside the loop cost ≈ 5 % of it).
    assert!(nbrs.iter().all(|&b| (b as usize) < recs.len()), "neighbour index out of range");
    let mut nb: [&Packed32; 16] = [&dummy; 16];
    for chunk in nbrs.chunks(W::N) {
        if chunk.len() == W::N {
            for (slot, &b) in nb.iter_mut().zip(chunk) {
                // SAFETY: every index in `nbrs` was checked against `recs.len()` above.
                *slot = unsafe { recs.get_unchecked(b as usize) };
            }
        } else {
            for (k, slot) in nb[..W::N].iter_mut().enumerate() {
                *slot = chunk.get(k).map_or(&dummy, |&b| &recs[b as usize]);
            }
        }
        let col = W::columns(&nb[..W::N]);
        let dx = minimum_image_hi_lo(axh, axl, col[XH], col[XL], lh, ll, half, neg_half);
        let dy = if periodic_y { minimum_image_hi_lo(ayh, ayl, col[YH], col[YL], lyh, lyl, half_y, neg_half_y) } else { (ayh - col[YH]) + (ayl - col[YL]) };
        let rho = rho0 + col[RHO];
        let blk = Block::<W, 1> {
            dx: [dx],
            dy: [dy],
            u: [col[U]],
            v: [col[V]],
            rho: [rho],
            rho_dev: [col[RHO]],
            mass: [col[MASS]],
            p_rho2: [col[PRHO2]],
            vol: [col[VOL]],
            c: [col[C]],
            txx: [col[TXX]],
            txy: [col[TXY]],
            tyy: [col[TYY]],
            fluid: [col[FLUID]],
            su: [W::ZERO],
            sv: [W::ZERO],
        };
        let geo = lane_geometry::<W, K>(&centre, dx, dy, rho);
        lane_terms::<W, 1, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION, true>(&centre, &blk, 0, geo, &mut acc);
    }
    let e = &data.exact[a];
    acc.finish(p, e[1], e[2], e[3], p.rho0 + af[RHO] as Real)
}

/// `fluid_particle_wide` on 16 lanes, compiled for AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn wide16_avx512<K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool>(p: &PairParams, data: &MixedData, a: usize, nbrs: &[u32]) -> Rates {
    fluid_particle_wide::<crate::lane::x16::F32x16, K, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION>(p, data, a, nbrs)
}

/// `fluid_particle_wide` on 8 lanes, compiled for AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn wide8_avx2<K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool>(p: &PairParams, data: &MixedData, a: usize, nbrs: &[u32]) -> Rates {
    fluid_particle_wide::<crate::lane::x8::F32x8, K, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION>(p, data, a, nbrs)
}

/// The portable 8-lane loop compiled for AVX2 and FMA (its gathers as AVX transposes, its
/// fused multiply-adds as instructions rather than library calls): the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn lanes8_avx2<K: Shape, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool>(p: &PairParams, data: &MixedData, a: usize, nbrs: &[u32]) -> Rates {
    fluid_particle::<true, K, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION>(p, data, a, nbrs)
}

/// The loop of `isa` for the configured terms. The shift in the continuity gathers the
/// shift velocities, which only the 8-lane array loop does: it runs that loop on every
/// instruction set (compiled for AVX2 where the CPU has it).
fn raw_fn(p: &PairParams, isa: Isa) -> RawFluidFn<MixedData> {
    let shift_rho = p.shift_ah > 0.0 && p.shift_continuity;
    match isa {
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 | Isa::Avx2 if shift_rho => pick_terms!(lanes8_avx2, p),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => pick_terms!(wide16_avx512, p),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => pick_terms!(wide8_avx2, p),
        _ => pick_terms!(fluid_particle [false], p),
    }
}

impl PairData for MixedData {
    #[inline(always)]
    fn is_fluid(&self, a: usize) -> bool {
        self.recs[a].f[FLUID] > 0.0
    }

    /// The 16-lane loop on AVX-512F, the 8-lane vector loop on AVX2 and FMA, the portable
    /// 8-lane one elsewhere (`forces::pair_loop_name` names each).
    fn fluid_fn_for(p: &PairParams, isa: Isa) -> Option<FluidFn<Self>> {
        // SAFETY: the CPU has `isa` (checked first), the instruction set the loop is compiled for.
        isa.supported().then(|| unsafe { FluidFn::new(raw_fn(p, isa)) })
    }

    /// Continuity of a wall particle, in f64 from the exact positions and velocities.
    #[inline(always)]
    fn wall(&self, p: &PairParams, a: usize, nbrs: &[u32]) -> Rates {
        let ea = &self.exact[a];
        let shift_rho = p.shift_ah > 0.0 && p.shift_continuity;
        let mut drho = 0.0;
        for &b in nbrs {
            let eb = &self.exact[b as usize];
            let dx = p.periodic.dx(ea[0], eb[0]);
            let dy = p.periodic.dy(ea[1], eb[1]);
            let r2 = dx * dx + dy * dy;
            if r2 >= p.support2 {
                continue;
            }
            let f = p.kernel.f(r2.sqrt());
            // v_a = 0 for a wall; a fluid neighbour moves at v_b + u_s,b (numerics.shifting_continuity).
            let (ub, vb) = if shift_rho { (eb[2] + self.shift[b as usize][0], eb[3] + self.shift[b as usize][1]) } else { (eb[2], eb[3]) };
            drho += self.recs[b as usize].f[MASS] as Real * (-ub * dx - vb * dy) * f;
        }
        Rates { drho, ..Rates::default() }
    }
}
