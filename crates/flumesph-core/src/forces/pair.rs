//! The pair arithmetic, each term written once and generic over the lane type F
//! (`lane.rs`): a block of neighbours (`Block`), the particle a and the loop's constants
//! (`Centre`), the kernel geometry of a pair (`lane_geometry`), its terms (`lane_terms`,
//! the sums of forces/mod.rs's head) and their per-lane sums (`Acc`). The f64 and mixed
//! loops (f64_loop.rs, mixed.rs) gather the blocks and run these.
use crate::diffusion::molteni_colagrossi_2009;
use crate::kernel::Shape;
use crate::lane::Lane;
use crate::rates::Rates;
use crate::viscosity::{lo_shao_2002, monaghan_1992};
use crate::pressure::corrected_gradient;
use crate::{bed, shifting, tensile, xsph, Real};

use super::PairParams;

/// One neighbour block of the pair loop in struct-of-arrays form: `L` lanes of the
/// separations r_a − r_b (already minimum-image, in the loop's type F) and of the
/// neighbour fields. Every lane runs the same branch-free arithmetic: with F a scalar the
/// compiler vectorises across the L lanes; with F a vector register (`lane::x4`, `x8`,
/// `x16`) L is 1 and each lane is a whole block of neighbours.
#[derive(Clone, Copy)]
pub(crate) struct Block<F: Lane, const L: usize> {
    pub dx: [F; L],
    pub dy: [F; L],
    pub u: [F; L],
    pub v: [F; L],
    pub rho: [F; L],
    /// ρ_b minus the loop's reference density, for the density diffusion's differences:
    /// ρ₀ in f32 (the differences without the rounding of ρ), 0 in f64.
    pub rho_dev: [F; L],
    pub mass: [F; L],
    pub p_rho2: [F; L],
    pub vol: [F; L],
    pub c: [F; L],
    pub txx: [F; L],
    pub txy: [F; L],
    pub tyy: [F; L],
    pub fluid: [F; L],
    /// Shift velocity of the last evaluation (numerics.shifting_continuity).
    pub su: [F; L],
    pub sv: [F; L],
}

/// The particle a of a pair loop, and the loop's constants, in type F.
#[derive(Clone, Copy)]
pub(crate) struct Centre<F: Lane> {
    pub u: F,
    pub v: F,
    pub rho: F,
    /// ρ_a minus the loop's reference density (as `Block::rho_dev`).
    pub rho_dev: F,
    pub p_rho2: F,
    pub tensile: F,
    pub c: F,
    pub txx: F,
    pub txy: F,
    pub tyy: F,
    pub su: F,
    pub sv: F,
    alpha_w: F,
    alpha_f: F,
    inv_h: F,
    support2: F,
    eta2: F,
    h: F,
    inv_w_dx: F,
    alpha_av: F,
    eps: F,
    lam: F,
    diff: F,
    hyd: F,
    xsph: bool,
    shift: bool,
    /// The shift in the continuity equation (numerics.shifting_continuity).
    shift_rho: bool,
    /// The kernel-gradient-corrected pressure gradient (pressure/corrected_gradient.rs), and
    /// P_a for its differences.
    corrected: bool,
    pressure: F,
}

impl<F: Lane> Centre<F> {
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    /// `rho` is ρ_a, `rho_dev` ρ_a minus the loop's reference density; `shift` the shift
    /// velocity of the last evaluation.
    pub fn new(p: &PairParams, u: F, v: F, [rho, rho_dev]: [F; 2], p_rho2: F, tensile: F, c: F, tau: [F; 3], shift: [F; 2]) -> Self {
        let k = F::of;
        let (alpha_w, alpha_f, inv_h) = p.kernel.scales();
        Centre {
            u,
            v,
            rho,
            rho_dev,
            p_rho2,
            tensile,
            c,
            txx: tau[0],
            txy: tau[1],
            tyy: tau[2],
            su: shift[0],
            sv: shift[1],
            alpha_w: k(alpha_w),
            alpha_f: k(alpha_f),
            inv_h: k(inv_h),
            support2: k(p.support2),
            eta2: k(p.eta2),
            h: k(p.h),
            inv_w_dx: k(p.inv_w_dx),
            alpha_av: k(p.artificial_alpha),
            eps: k(p.xsph_epsilon),
            lam: k(4.0 * p.nu0),
            diff: k(p.diffusion),
            hyd: k(p.diffusion_hyd),
            xsph: p.xsph_epsilon > 0.0,
            shift: p.shift_ah > 0.0,
            shift_rho: p.shift_rho(),
            corrected: p.corrected_pressure,
            pressure: p_rho2 * rho * rho,
        }
    }
}

/// Per-lane partial sums of the pair loop.
#[derive(Clone, Copy)]
pub(crate) struct Acc<F: Lane, const L: usize> {
    ax: [F; L],
    ay: [F; L],
    drho: [F; L],
    g: [[F; L]; 4],
    div_r: [F; L],
    mu_max: [F; L],
    xs_u: [F; L],
    xs_v: [F; L],
    /// ∇C for particle shifting.
    gc: [[F; L]; 2],
    /// M and G of the corrected pressure gradient (pressure/corrected_gradient.rs).
    m: [[F; L]; 3],
    gp: [[F; L]; 2],
    /// The symmetric pressure term beside it, for the particles of the free-surface band.
    ps: [[F; L]; 2],
}

impl<F: Lane, const L: usize> Acc<F, L> {
    pub fn new() -> Self {
        let z = [F::ZERO; L];
        Acc { ax: z, ay: z, drho: z, g: [z; 4], div_r: z, mu_max: z, xs_u: z, xs_v: z, gc: [z; 2], m: [z; 3], gp: [z; 2], ps: [z; 2] }
    }

    /// The lanes summed (in f64) into the rates of particle a at (y_a, u_a, v_a), density ρ_a.
    #[inline(always)]
    pub fn finish(&self, p: &PairParams, ya: Real, ua: Real, va: Real, rho_a: Real) -> Rates {
        // Index loops rather than iterator adaptors: those may stay out of line, and then run
        // outside the `#[target_feature]` function of a vector loop. The sum starts at −0.0,
        // as `Iterator::sum` of floats does, so an all-zero sum keeps its sign.
        let sum = |v: &[F; L]| {
            let mut s: Real = -0.0;
            for x in v {
                s += x.lanes_sum();
            }
            s
        };
        let mut mu_max: Real = 0.0;
        for x in &self.mu_max {
            mu_max = mu_max.max(x.lanes_max());
        }
        let mut out = Rates {
            ax: sum(&self.ax) + p.gravity[0] + p.body_force[0],
            ay: sum(&self.ay) + p.gravity[1] + p.body_force[1],
            drho: sum(&self.drho),
            vx: ua + sum(&self.xs_u),
            vy: va + sum(&self.xs_v),
            grad: [sum(&self.g[0]), sum(&self.g[1]), sum(&self.g[2]), sum(&self.g[3])],
            div_r: sum(&self.div_r),
            mu_max,
            shift: [0.0; 2],
        };
        if let Some(s) = p.split {
            out.ay += s.acceleration(ya, rho_a);
        }
        if let Some(d) = p.drag {
            if ya <= d.layer_top {
                out.ax += bed::drag::acceleration(ya, ua, d.diameter, d.roughness_height, d.cd, d.length, d.unit_width);
            }
        }
        if p.corrected_pressure {
            // the free-surface band keeps the symmetric form (corrected_gradient.rs)
            let a = if out.div_r >= p.shift_surface {
                corrected_gradient::acceleration([sum(&self.m[0]), sum(&self.m[1]), sum(&self.m[2])], [sum(&self.gp[0]), sum(&self.gp[1])], rho_a)
            } else {
                [sum(&self.ps[0]), sum(&self.ps[1])]
            };
            out.ax += a[0];
            out.ay += a[1];
        }
        if p.shift_ah > 0.0 {
            shifting::apply(p.shift_ah, p.shift_surface, !p.shift_continuity, p.shift_speed, ua, va, [sum(&self.gc[0]), sum(&self.gc[1])], &mut out);
        }
        out
    }
}

/// The kernel and reciprocals of pair (a, lane k of a block): r², W, F, 1/(r²+η²) and
/// 1/(ρ_a+ρ_b).
#[inline(always)]
pub(crate) fn lane_geometry<F: Lane, K: Shape>(a: &Centre<F>, dx: F, dy: F, rho_b: F) -> [F; 5] {
    let c = F::of;
    let r2 = dx.mul_add(dx, dy * dy);
    let r = r2.sqrt();
    let q = r * a.inv_h;
    // One division gives all three reciprocals the pair needs:
    // 1/q, 1/(r²+η²) and 1/(ρ_a+ρ_b) (the divider is the loop's bottleneck).
    let qs = if K::NEEDS_INV_Q { q.max(c(1.0e-6)) } else { c(1.0) };
    let r2eta = r2 + a.eta2;
    let rho_sum = a.rho + rho_b;
    let inv_all = c(1.0) / (qs * r2eta * rho_sum);
    let inv_q = r2eta * rho_sum * inv_all;
    let (ws, fs) = K::w_f(q, inv_q);
    // Both shapes are exactly zero at and beyond q = 2.
    [r2, a.alpha_w * ws, a.alpha_f * fs, qs * rho_sum * inv_all, qs * r2eta * inv_all]
}

/// The pair terms of lane k added to the lane sums: the sums of the head of forces/mod.rs
/// (the summation order differs from a plain loop, so results agree with one to rounding,
/// and are still independent of the thread count).
#[inline(always)]
pub(crate) fn lane_terms<F: Lane, const L: usize, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool, const EXTRAS: bool>(
    a: &Centre<F>,
    blk: &Block<F, L>,
    k: usize,
    [r2, w, f, inv_r2eta, inv_rho_sum]: [F; 5],
    acc: &mut Acc<F, L>,
) {
    let (dx, dy) = (blk.dx[k], blk.dy[k]);
    let mass = blk.mass[k];
    let du = a.u - blk.u[k];
    let dv = a.v - blk.v[k];
    let v_dot_r = du.mul_add(dx, dv * dy);
    let fdx = f * dx;
    let fdy = f * dy;

    acc.drho[k] = mass.mul_add(du.mul_add(fdx, dv * fdy), acc.drho[k]);
    if EXTRAS && a.shift_rho {
        acc.drho[k] = mass.mul_add((a.su - blk.su[k]).mul_add(fdx, (a.sv - blk.sv[k]) * fdy), acc.drho[k]);
    }
    if DIFFUSION {
        acc.drho[k] = molteni_colagrossi_2009::add_pair(acc.drho[k], a.diff, a.hyd, blk.vol[k], blk.fluid[k], a.rho_dev - blk.rho_dev[k], dy, r2, f, inv_r2eta);
    }

    // the corrected gradient replaces the symmetric pressure term (the f64 loop picks EXTRAS
    // with it on; the mixed loops always have it)
    let symmetric = a.p_rho2 + blk.p_rho2[k];
    let mut pterm = if EXTRAS && a.corrected {
        let pb = blk.p_rho2[k] * blk.rho[k] * blk.rho[k];
        corrected_gradient::add_pair(&mut acc.m, &mut acc.gp, k, blk.vol[k], pb - a.pressure, dx, dy, fdx, fdy);
        // the symmetric term kept aside, for the particles of the free-surface band
        let sym = -(mass * symmetric);
        acc.ps[0][k] = sym.mul_add(fdx, acc.ps[0][k]);
        acc.ps[1][k] = sym.mul_add(fdy, acc.ps[1][k]);
        F::ZERO
    } else {
        symmetric
    };
    if TENSILE {
        pterm += (a.tensile + tensile::coefficient(blk.p_rho2[k])) * tensile::factor(w, a.inv_w_dx);
    }
    if ARTIFICIAL {
        pterm += monaghan_1992::pi_ab(a.alpha_av, a.h, v_dot_r, inv_r2eta, a.c + blk.c[k], inv_rho_sum);
    }
    let mut cx = -pterm;
    let mut cy = -pterm;
    let (mut ex, mut ey) = (F::ZERO, F::ZERO);
    if LAMINAR {
        let lv = lo_shao_2002::pair_factor(a.lam, r2, f, inv_r2eta, inv_rho_sum);
        ex += lv * du;
        ey += lv * dv;
    }
    if SPS {
        let sxy = a.txy + blk.txy[k];
        cx += a.txx + blk.txx[k];
        cy += a.tyy + blk.tyy[k];
        ex += sxy * fdy;
        ey += sxy * fdx;
    }
    acc.ax[k] = mass.mul_add(cx.mul_add(fdx, ex), acc.ax[k]);
    acc.ay[k] = mass.mul_add(cy.mul_add(fdy, ey), acc.ay[k]);

    let vdu = blk.vol[k] * du;
    let vdv = blk.vol[k] * dv;
    acc.g[0][k] = (-vdu).mul_add(fdx, acc.g[0][k]);
    acc.g[1][k] = (-vdu).mul_add(fdy, acc.g[1][k]);
    acc.g[2][k] = (-vdv).mul_add(fdx, acc.g[2][k]);
    acc.g[3][k] = (-vdv).mul_add(fdy, acc.g[3][k]);
    acc.div_r[k] -= blk.vol[k] * r2 * f;
    if EXTRAS && a.shift {
        acc.gc[0][k] = blk.vol[k].mul_add(fdx, acc.gc[0][k]);
        acc.gc[1][k] = blk.vol[k].mul_add(fdy, acc.gc[1][k]);
    }
    let mu = (a.h * v_dot_r * inv_r2eta).abs();
    acc.mu_max[k] = acc.mu_max[k].max(r2.select_lt(a.support2, mu, F::ZERO));
    if EXTRAS && a.xsph {
        let wx = xsph::pair_weight(a.eps, mass * blk.fluid[k], a.rho, blk.rho[k], w);
        acc.xs_u[k] -= wx * du;
        acc.xs_v[k] -= wx * dv;
    }
}

/// The kernel geometry of one block: the part behind the block's long sqrt → divide
/// latency chain, computed in a pass of its own so that several blocks' chains are in
/// flight at once (the mixed loop; see `mixed::fluid_particle`).
#[derive(Clone, Copy)]
pub(crate) struct Geometry<F: Lane, const L: usize> {
    g: [[F; L]; 5],
}

#[inline(always)]
pub(crate) fn geometry<F: Lane, K: Shape, const L: usize>(a: &Centre<F>, blk: &Block<F, L>) -> Geometry<F, L> {
    let mut g = [[F::ZERO; L]; 5];
    for k in 0..L {
        let lane = lane_geometry::<F, K>(a, blk.dx[k], blk.dy[k], blk.rho[k]);
        for (row, v) in g.iter_mut().zip(lane) {
            row[k] = v;
        }
    }
    Geometry { g }
}

/// The pair terms of one block whose geometry is known.
#[inline(always)]
pub(crate) fn terms<F: Lane, const L: usize, const TENSILE: bool, const ARTIFICIAL: bool, const LAMINAR: bool, const SPS: bool, const DIFFUSION: bool>(
    a: &Centre<F>,
    blk: &Block<F, L>,
    geo: &Geometry<F, L>,
    acc: &mut Acc<F, L>,
) {
    for k in 0..L {
        let lane = std::array::from_fn(|m| geo.g[m][k]);
        lane_terms::<F, L, TENSILE, ARTIFICIAL, LAMINAR, SPS, DIFFUSION, true>(a, blk, k, lane, acc);
    }
}
