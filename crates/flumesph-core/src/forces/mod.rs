//! One force evaluation: every pair term of the momentum, continuity and XSPH equations
//! in a single pass over each particle's neighbour list (the terms themselves live in
//! their own modules: viscosity/, turbulence/, tensile.rs, xsph.rs, bed/drag.rs).
//!
//! dv_a/dt = − Σ_b m_b (P_b/ρ_b² + P_a/ρ_a² [+ R_ab f_ab⁴]) ∇_a W_ab      pressure (+ tensile)
//!           + Lo & Shao laminar term | − Σ_b m_b Π_ab ∇_a W_ab             viscosity
//!           + Σ_b m_b (τ_b/ρ_b² + τ_a/ρ_a²) · ∇_a W_ab                      SPS stress
//!           + g + f_body + f_drag
//! dρ_a/dt = Σ_b m_b v_ab · ∇_a W_ab [+ δ-SPH density diffusion, see `PairParams::diffusion`]
//! Also per particle: the velocity gradient (for the next SPS stress), ∇·r (free surface),
//! and max_b |h v_ab·r_ab/(r²+η²)| (time step).
//!
//! Gather form: each particle sums over its own list, so every pair is evaluated from
//! both sides. The pair terms are antisymmetric by construction (same expression with
//! a ↔ b and r_ab → −r_ab), which is what conserves momentum.
pub mod mixed;
mod f64_loop;
mod pair;
pub(crate) use pair::{geometry, lane_geometry, lane_terms, terms, Acc, Block, Centre, Geometry};

pub use crate::rates::Rates;
use rayon::prelude::*;

use crate::config::{Precision, SolverConfig, TurbulenceKind, ViscosityKind};
use crate::cpu::Isa;
use crate::eos::Eos;
use crate::kernel::Kernel;
use crate::neighbours::{NeighbourList, Periodic};
use crate::state::{ParticleKind, Particles};
use crate::diffusion::molteni_colagrossi_2009;
use crate::pressure::hydrostatic_split::Split;
use crate::{bed, tensile, Real};

/// What the neighbour side of a pair needs, packed so one gather loads it all.
/// The first eight fields (one 64-byte cache line with the alignment) are all that the
/// laminar pair loop reads; the SPS stress sits in the second line.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct NeighbourData {
    pub x: Real,
    pub y: Real,
    pub u: Real,
    pub v: Real,
    pub rho: Real,
    pub mass: Real,
    /// P/ρ².
    pub p_rho2: Real,
    /// m/ρ.
    pub vol: Real,
    /// τ/ρ² components.
    pub txx: Real,
    pub txy: Real,
    pub tyy: Real,
    pub is_fluid: Real,
    /// Sound speed (artificial viscosity only).
    pub c: Real,
    /// Tensile coefficient R of this particle.
    pub tensile: Real,
    /// Shift velocity of the last evaluation (numerics.shifting_continuity; zero otherwise).
    pub su: Real,
    pub sv: Real,
}

/// Fills the packed neighbour data from the state (P already from the EOS; the pair loop's
/// P/ρ² less the hydrostatic reference where `split` is on, pressure/hydrostatic_split.rs).
pub fn pack(particles: &Particles, eos: &Eos, split: Option<Split>, data: &mut Vec<NeighbourData>) {
    let n = particles.len();
    data.resize(n, NeighbourData::default());
    data.par_iter_mut().enumerate().for_each(|(i, d)| {
        let rho = particles.rho[i];
        let inv_rho2 = 1.0 / (rho * rho);
        let p_rho2 = pair_pressure(particles, split, i) * inv_rho2;
        *d = NeighbourData {
            x: particles.x[i],
            y: particles.y[i],
            u: particles.u[i],
            v: particles.v[i],
            rho,
            mass: particles.mass[i],
            p_rho2,
            vol: particles.mass[i] / rho,
            tensile: tensile::coefficient(p_rho2),
            c: eos.sound_speed(rho),
            txx: particles.tau_xx[i] * inv_rho2,
            txy: particles.tau_xy[i] * inv_rho2,
            tyy: particles.tau_yy[i] * inv_rho2,
            is_fluid: if particles.kind[i] == ParticleKind::Fluid {
                1.0
            } else {
                0.0
            },
            su: particles.shift_u[i],
            sv: particles.shift_v[i],
        };
    });
}

/// The pressure of particle i that the pair loop sees: P, or P − P_r(y) under the split.
#[inline(always)]
pub(crate) fn pair_pressure(particles: &Particles, split: Option<Split>, i: usize) -> Real {
    match split {
        Some(s) => particles.p[i] - s.pressure(particles.y[i]),
        None => particles.p[i],
    }
}

/// Constant parameters of the pair loop.
#[derive(Debug, Clone, Copy)]
pub struct PairParams {
    pub kernel: Kernel,
    pub periodic: Periodic,
    pub support2: Real,
    pub h: Real,
    pub eta2: Real,
    pub nu0: Real,
    pub laminar: bool,
    pub artificial_alpha: Real,
    pub tensile: bool,
    pub inv_w_dx: Real,
    pub sps: bool,
    pub xsph_epsilon: Real,
    /// Particle shifting: A·h (m; 0: off) and the free-surface ∇·r threshold (shifting.rs).
    pub shift_ah: Real,
    pub shift_surface: Real,
    /// The continuity sum includes the shift velocities (NeighbourData su, sv).
    pub shift_continuity: bool,
    /// The speed the shift scales with: None, the particle's own (Skillen et al.); Some(c₀),
    /// the sound speed (the transport-velocity form, shifting.rs).
    pub shift_speed: Option<Real>,
    /// The kernel-gradient-corrected pressure gradient in place of the symmetric one
    /// (pressure/corrected_gradient.rs).
    pub corrected_pressure: bool,
    /// The hydrostatic reference of the split pressure term (pressure/hydrostatic_split.rs).
    pub split: Option<Split>,
    pub gravity: [Real; 2],
    pub body_force: [Real; 2],
    pub drag: Option<DragParams>,
    /// Reference density ρ₀ (the mixed loop stores ρ − ρ₀).
    pub rho0: Real,
    /// D of the density diffusion (diffusion/molteni_colagrossi_2009.rs; 0: off).
    pub diffusion: Real,
    /// H of the density diffusion: ρ₀ g_y/c₀² (Fourtakas; the gravity component along y
    /// only: in the periodic flume the streamwise component drives the flow without a
    /// pressure gradient), 0 (Molteni).
    pub diffusion_hyd: Real,
    /// The instruction set the fluid pair loop is compiled for (`numerics.pair_loop`,
    /// resolved against this CPU; `config.check` refuses one the CPU lacks).
    pub isa: Isa,
}

#[derive(Debug, Clone, Copy)]
pub struct DragParams {
    pub diameter: Real,
    pub roughness_height: Real,
    /// The drag acts at y ≤ layer_top (h_d, or a hybrid bed's porous layer top), m.
    pub layer_top: Real,
    pub cd: Real,
    pub length: Real,
    pub unit_width: Real,
}

impl PairParams {
    /// Whether the continuity equation carries the shift velocities
    /// (numerics.shifting_continuity with shifting on).
    pub fn shift_rho(&self) -> bool {
        self.shift_ah > 0.0 && self.shift_continuity
    }

    pub fn new(config: &SolverConfig, kernel: Kernel) -> Self {
        let (diffusion, diffusion_hyd) = molteni_colagrossi_2009::coefficients(config);
        let drag = config.bed_drag.enabled.then(|| DragParams {
            diameter: config.bed_drag.sphere_diameter,
            roughness_height: config.bed_drag.roughness_height,
            layer_top: config.bed_drag.layer_top.unwrap_or(config.bed_drag.roughness_height),
            cd: config.bed_drag.drag_coefficient,
            length: if config.bed_drag.resolution_independent {
                bed::drag::REFERENCE_DX
            } else {
                config.dx
            },
            unit_width: config.bed_drag.unit_width,
        });
        PairParams {
            kernel,
            periodic: Periodic {
                length: config.periodic_length,
                height: config.periodic_height,
            },
            support2: kernel.support() * kernel.support(),
            h: config.h,
            eta2: 0.01 * config.h * config.h,
            nu0: config.nu,
            laminar: config.viscosity == ViscosityKind::Laminar,
            artificial_alpha: if config.viscosity == ViscosityKind::Artificial {
                config.artificial_alpha
            } else {
                0.0
            },
            tensile: config.tensile_correction,
            inv_w_dx: 1.0 / kernel.w(config.dx),
            sps: config.turbulence != TurbulenceKind::None,
            xsph_epsilon: config.xsph_epsilon,
            shift_ah: config.shifting * config.h,
            shift_surface: config.shifting_surface,
            shift_continuity: config.shifting > 0.0 && config.shifting_continuity,
            corrected_pressure: config.pressure_gradient == crate::config::PressureGradient::Corrected,
            split: config
                .split_surface
                .filter(|_| config.pressure_gradient == crate::config::PressureGradient::Split)
                .map(|surface| Split { surface, rho0_g: config.rho0 * -config.gravity[1], h: config.h }),
            shift_speed: (config.shifting_speed == crate::config::ShiftSpeed::Sound).then_some(config.c0),
            gravity: config.gravity,
            body_force: config.body_force,
            drag,
            rho0: config.rho0,
            diffusion,
            diffusion_hyd,
            isa: Isa::resolve(config.pair_loop).unwrap_or(Isa::Portable),
        }
    }
}

/// Packed data the pair loop can read: the f64 `[NeighbourData]` or the
/// mixed-precision `mixed::MixedData`. `fluid_fn_for` picks the monomorphised loop for the
/// active terms and an instruction set.
pub trait PairData: Sync {
    fn is_fluid(&self, a: usize) -> bool;
    /// The fluid pair loop compiled for `isa`, for the terms `p` turns on; `None` where this
    /// CPU lacks `isa` (tests force each loop with it).
    fn fluid_fn_for(p: &PairParams, isa: Isa) -> Option<FluidFn<Self>>;
    /// The loop of `p.isa` (resolved from `numerics.pair_loop` against this CPU).
    fn fluid_fn(p: &PairParams) -> FluidFn<Self> {
        Self::fluid_fn_for(p, p.isa).unwrap_or_else(|| panic!("this CPU lacks the {} pair loop", p.isa.name()))
    }
    /// A wall particle's rates (continuity only).
    fn wall(&self, p: &PairParams, a: usize, nbrs: &[u32]) -> Rates;
}

/// A fluid particle's pair loop as compiled: the function of particle a and its
/// neighbour list. Unsafe because a vector loop may only run where the CPU has its
/// instruction set.
pub(crate) type RawFluidFn<D> = unsafe fn(&PairParams, &D, usize, &[u32]) -> Rates;

/// A fluid particle's pair loop (particle a, its neighbour list), compiled once per
/// kernel, set of active terms and instruction set, and checked to run on this CPU: only
/// `PairData::fluid_fn_for` makes one, after `Isa::supported`.
pub struct FluidFn<D: ?Sized>(RawFluidFn<D>);

impl<D: ?Sized> Clone for FluidFn<D> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<D: ?Sized> Copy for FluidFn<D> {}

impl<D: ?Sized> FluidFn<D> {
    /// # Safety
    /// `f` needs no instruction set that this CPU lacks.
    pub(crate) unsafe fn new(f: RawFluidFn<D>) -> Self {
        FluidFn(f)
    }

    #[inline(always)]
    pub fn call(self, p: &PairParams, data: &D, a: usize, nbrs: &[u32]) -> Rates {
        // SAFETY: `new`'s contract: the CPU runs this loop.
        unsafe { (self.0)(p, data, a, nbrs) }
    }
}

/// Expands to the monomorphised `$f::<$k, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION[, extra…]>` for
/// the configured terms and kernel of `$p`.
/// `pick_terms!(f, p; extra, …)` appends further const conditions (the f64 loop's EXTRAS);
/// `pick_terms!(f [W, …], p)` puts generic arguments first (the lane type, its lanes).
macro_rules! pick_terms {
    ($f:ident $([$($w:tt)*])?, $p:expr $(; $extra:expr)*) => {{
        macro_rules! by_terms {
            ($k:ty) => {
                $crate::forces::pick_consts!($f [$($($w)* ,)?], $k; ; $p.tensile, $p.artificial_alpha > 0.0, $p.laminar, $p.sps, $p.diffusion > 0.0 $(, $extra)*)
            };
        }
        match $p.kernel.kind {
            $crate::config::KernelKind::CubicSpline => by_terms!($crate::kernel::CubicSplineShape),
            $crate::config::KernelKind::WendlandC2 => by_terms!($crate::kernel::WendlandC2Shape),
        }
    }};
}

/// `pick_terms`' selection, one condition at a time: `pick_consts!(f [leading type], kernel;
/// consts chosen so far; conditions left)` branches on the first condition left.
macro_rules! pick_consts {
    ($f:ident [$($w:tt)*], $k:ty; $($done:expr),*; ) => { $f::<$($w)* $k, $($done),*> as _ };
    ($f:ident [$($w:tt)*], $k:ty; $($done:expr),*; $c:expr $(, $rest:expr)*) => {
        if $c {
            $crate::forces::pick_consts!($f [$($w)*], $k; $($done,)* true; $($rest),*)
        } else {
            $crate::forces::pick_consts!($f [$($w)*], $k; $($done,)* false; $($rest),*)
        }
    };
}
pub(crate) use pick_consts;
pub(crate) use pick_terms;

impl PairData for [NeighbourData] {
    #[inline(always)]
    fn is_fluid(&self, a: usize) -> bool {
        self[a].is_fluid > 0.0
    }
    /// The portable loop, or the AVX2 + FMA one (`lane::x4::F64x4`) for AVX2 and AVX-512
    /// alike: both do the same IEEE operations lane by lane, so every CPU gives the same bits.
    fn fluid_fn_for(p: &PairParams, isa: Isa) -> Option<FluidFn<Self>> {
        if !isa.supported() {
            return None;
        }
        let f = match isa {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 | Isa::Avx512 => f64_loop::avx2_fn(p),
            _ => f64_loop::portable_fn(p),
        };
        // SAFETY: the CPU has `isa` (checked above), the instruction set `f` is compiled for.
        Some(unsafe { FluidFn::new(f) })
    }
    #[inline(always)]
    fn wall(&self, p: &PairParams, a: usize, nbrs: &[u32]) -> Rates {
        wall_particle(p, &self[a], nbrs, self)
    }
}

/// What the pair loop of `precision` runs on `isa` (reported by `flumesph bench` and in
/// summary.json).
pub fn pair_loop_name(precision: Precision, isa: Isa) -> &'static str {
    match (precision, isa) {
        (Precision::F64, Isa::Portable) => "f64, blocks of 4 neighbours (portable)",
        (Precision::F64, _) => "f64, blocks of 4 neighbours, AVX2 (F64x4)",
        (Precision::Mixed, Isa::Portable) => "f32, blocks of 8 neighbours (portable)",
        (Precision::Mixed, Isa::Avx2) => "f32, blocks of 8 neighbours (AVX2)",
        (Precision::Mixed, Isa::Avx512) => "f32, blocks of 16 neighbours (AVX-512)",
    }
}

/// Evaluates the rates of every particle.
pub fn evaluate<D: PairData + ?Sized>(params: &PairParams, list: &NeighbourList, data: &D, rates: &mut Vec<Rates>) {
    evaluate_with(params, list, data, D::fluid_fn(params), rates);
}

/// `evaluate` with a given fluid pair loop (tests run the loops that `fluid_fn` does not
/// pick on this CPU with it, from `PairData::fluid_fn_for`).
pub fn evaluate_with<D: PairData + ?Sized>(params: &PairParams, list: &NeighbourList, data: &D, fluid: FluidFn<D>, rates: &mut Vec<Rates>) {
    let n = list.len();
    rates.resize(n, Rates::default());
    let chunk = crate::neighbours::CHUNK;
    rates.par_chunks_mut(chunk).zip(list.chunks.par_iter()).for_each(|(out, nchunk)| {
        for (local, r) in out.iter_mut().enumerate() {
            let a = nchunk.start + local;
            *r = particle_rates(params, fluid, a, nchunk.of(local), data);
        }
    });
}

/// Per-particle fields written by `evaluate_then` in the same parallel pass as the rates.
pub struct PostFields<'a> {
    pub tau_xx: &'a mut [Real],
    pub tau_xy: &'a mut [Real],
    pub tau_yy: &'a mut [Real],
    pub nu_t: &'a mut [Real],
}

/// `evaluate`, then `post(a, rates_a)` for each particle while its rates are still in
/// cache; a `Some([τxx, τxy, τyy, ν_t])` is stored in `fields`. Used for the SPS stress of
/// the next evaluation, which saves a pass over all particles per evaluation. Safe because
/// the pair loop reads only the packed `data`, never `fields`.
pub fn evaluate_then<D: PairData + ?Sized, F>(
    params: &PairParams,
    list: &NeighbourList,
    data: &D,
    rates: &mut Vec<Rates>,
    fields: PostFields<'_>,
    post: F,
) where
    F: Fn(usize, &Rates) -> Option<[Real; 4]> + Sync,
{
    let n = list.len();
    rates.resize(n, Rates::default());
    let chunk = crate::neighbours::CHUNK;
    let fluid = D::fluid_fn(params);
    let PostFields { tau_xx, tau_xy, tau_yy, nu_t } = fields;
    rates
        .par_chunks_mut(chunk)
        .zip(list.chunks.par_iter())
        .zip(tau_xx.par_chunks_mut(chunk))
        .zip(tau_xy.par_chunks_mut(chunk))
        .zip(tau_yy.par_chunks_mut(chunk))
        .zip(nu_t.par_chunks_mut(chunk))
        .for_each(|(((((out, nchunk), txx), txy), tyy), nut)| {
            for (local, r) in out.iter_mut().enumerate() {
                let a = nchunk.start + local;
                *r = particle_rates(params, fluid, a, nchunk.of(local), data);
                if let Some([sxx, sxy, syy, nt]) = post(a, r) {
                    txx[local] = sxx;
                    txy[local] = sxy;
                    tyy[local] = syy;
                    nut[local] = nt;
                }
            }
        });
}

#[inline(always)]
fn particle_rates<D: PairData + ?Sized>(params: &PairParams, fluid: FluidFn<D>, a: usize, nbrs: &[u32], data: &D) -> Rates {
    if data.is_fluid(a) {
        fluid.call(params, data, a, nbrs)
    } else {
        data.wall(params, a, nbrs)
    }
}

#[inline(always)]
fn wall_particle(p: &PairParams, a: &NeighbourData, nbrs: &[u32], data: &[NeighbourData]) -> Rates {
    let mut drho = 0.0;
    for &b in nbrs {
        let nb = &data[b as usize];
        let dx = p.periodic.dx(a.x, nb.x);
        let dy = p.periodic.dy(a.y, nb.y);
        let r2 = dx * dx + dy * dy;
        if r2 >= p.support2 {
            continue;
        }
        let f = p.kernel.f(r2.sqrt());
        // v_a = 0 for a wall; a fluid neighbour moves at v_b + u_s,b (u_s zero unless
        // numerics.shifting_continuity), so the wall's density sees the shift too.
        drho += nb.mass * (-(nb.u + nb.su) * dx - (nb.v + nb.sv) * dy) * f;
    }
    Rates { drho, ..Rates::default() }
}
