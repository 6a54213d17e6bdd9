//! Modified dynamic boundary condition, mDBC (English, Domínguez, Vacondio, Crespo, Stansby,
//! Lind, Chiapponi & Gómez-Gesteira 2022, Comp. Part. Mech. 9, 1-15,
//! doi:10.1007/s40571-021-00403-3).
//!
//! Wall particles stay where DBC puts them, but their density does not follow a continuity
//! equation of their own. Before every force evaluation, each wall particle b takes the
//! density of the fluid at its ghost node g (its mirror image across the wall line, see
//! `WallPlanes::ghost`), carried back to b along the hydrostatic gradient:
//!
//!   ρ_b = ρ_g + (ρ₀ g_y / c₀²)(y_b − y_g),
//!
//! with ρ_g the weighted least-squares linear fit to the fluid densities around g:
//! A c = Σ_f m_f W_gf (1, x_fg, y_fg)ᵀ, A = Σ_f V_f W_gf [1 x y]ᵀ[1 x y] (x_fg = x_f − x_g),
//! the moment matrix of the MLS filter (filter/mls_dilts_1999.rs; coordinates scaled by 1/h),
//! ρ_g = c₀ (exact for a linear density field). English et al. extrapolate with the fitted
//! gradient (c₁, c₂) instead; here that gradient's noise, carried 2-5 Δx down to the deepest
//! wall layers, swings those walls' pressures by kilopascals and lets fluid through the bed
//! of a flume within 2-6 s (docs/numerics.md), so only its hydrostatic part is used. The wall
//! sums count in the `forces` stage time.
//! Where A is near-singular the Shepard value Σ m W / Σ V W is used; with no fluid near g the
//! wall gets ρ₀.
//! The result is not clamped (English et al. do not): a clamp at ρ₀ lets the fluid through
//! the bed whenever an acoustic expansion passes over it. The integrators leave mDBC walls'
//! densities alone between evaluations (they have no continuity equation of their own).
//!
//! Why: under DBC a wall particle's density is its own kernel sum of the fluid plus a
//! constant fixed by its history, and the clamp ratchets that constant upward whenever the
//! fluid above thins: over a flume bed the wall densities spread to +0.9 kg/m³ (3 kPa)
//! within a second, the fluid lifts off the bed, and the bumpy wall pressure takes the
//! bed friction measured in docs/research.md. mDBC walls carry the fluid's own pressure.
use rayon::prelude::*;

use crate::config::WallPlanes;
use crate::eos::Eos;
use crate::filter::mls_dilts_1999::{self, Sums};
use crate::kernel::Kernel;
use crate::neighbours::{FluidSearch, Periodic};
use crate::state::{ParticleKind, Particles};
use crate::Real;

/// Candidate lists kept between calls: for each wall particle, the fluid particles within
/// 2h(1 + skin) of its ghost node, rebuilt whenever the neighbour list is (the particles are
/// reordered then, and the solver's skin rule guarantees no fluid particle has moved by more
/// than h·skin since: the lists hold every fluid particle inside 2h of a ghost).
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    built: Option<u64>,
    walls: Vec<usize>,
    ghosts: Vec<(Real, Real)>,
    offsets: Vec<u32>,
    entries: Vec<u32>,
    /// m/ρ per particle, refreshed every call.
    vol: Vec<Real>,
}

impl Scratch {
    fn rebuild(&mut self, p: &Particles, planes: &WallPlanes, periodic: Periodic, radius: Real) {
        let search = FluidSearch::new(p, radius, periodic);
        self.walls.clear();
        self.walls.extend((0..p.len()).filter(|&i| p.kind[i] == ParticleKind::Wall));
        self.ghosts.clear();
        self.offsets.clear();
        self.entries.clear();
        self.offsets.push(0);
        for &b in &self.walls {
            let (gx, gy) = planes.ghost(p.x[b], p.y[b]);
            let gx = periodic.wrap(gx);
            self.ghosts.push((gx, gy));
            let start = self.entries.len();
            search.for_each_candidate(gx, gy, |f| {
                let dx = periodic.dx(p.x[f], gx);
                let dy = p.y[f] - gy;
                if dx * dx + dy * dy < radius * radius {
                    self.entries.push(f as u32);
                }
            });
            // Ascending particle order: the sums' order, hence the bits, depend on nothing else.
            self.entries[start..].sort_unstable();
            self.offsets.push(self.entries.len() as u32);
        }
    }
}

/// A wall particle's density from the MLS sums at its ghost node (ρ_g: the MLS filter's value
/// there, the centre of the linear least-squares fit) plus `down` = (ρ₀ g_y/c₀²)(y_b − y_g);
/// the Shepard value Σ m W / Σ V W where A is near-singular (then the flag is true).
#[inline]
pub fn from_sums(s: &Sums, vw_sum: Real, down: Real) -> (Real, bool) {
    match mls_dilts_1999::density(s) {
        Some(rho) => (rho + down, false),
        None => (s.m_w / vw_sum + down, true),
    }
}

/// Sets the density and pressure of every wall particle from the fluid at its ghost node
/// (`g_y`: gravity normal to the bed, m/s²). The candidate lists are rebuilt when `builds`
/// (the neighbour list's build count) has changed since the last call.
pub fn apply(
    p: &mut Particles,
    kernel: &Kernel,
    eos: &Eos,
    g_y: Real,
    periodic: Periodic,
    planes: &WallPlanes,
    builds: u64,
    skin: Real,
    scratch: &mut Scratch,
) {
    let s = scratch;
    let support = kernel.support();
    let h = kernel.h;
    if s.built != Some(builds) {
        s.rebuild(p, planes, periodic, support * (1.0 + skin));
        s.built = Some(builds);
    }
    let inv_h = 1.0 / h;
    let hydrostatic_gradient = eos.rho0 * g_y / (eos.c0 * eos.c0);
    let pp = &*p;
    // m/ρ of every particle once (each fluid particle is a candidate of ~35 ghosts).
    s.vol.resize(pp.len(), 0.0);
    s.vol.par_iter_mut().zip(&pp.mass).zip(&pp.rho).for_each(|((v, &m), &rho)| *v = m / rho);
    let vols = &s.vol;
    let (offsets, entries) = (&s.offsets, &s.entries);
    let densities: Vec<Real> = (0..s.walls.len())
        .into_par_iter()
        .with_min_len(crate::neighbours::CHUNK)
        .map(|k| {
            let b = s.walls[k];
            let (gx, gy) = s.ghosts[k];
            let mut sums = Sums::default();
            let mut vw_sum = 0.0;
            for &f in &entries[offsets[k] as usize..offsets[k + 1] as usize] {
                let f = f as usize;
                let dx = periodic.dx(pp.x[f], gx);
                let dy = pp.y[f] - gy;
                let r2 = dx * dx + dy * dy;
                if r2 >= support * support {
                    continue;
                }
                let w = kernel.w(r2.sqrt());
                let vol = vols[f];
                sums.add(pp.mass[f], vol, dx, dy, w, inv_h);
                vw_sum += vol * w;
            }
            if vw_sum <= 0.0 {
                return eos.rho0;
            }
            from_sums(&sums, vw_sum, hydrostatic_gradient * (pp.y[b] - gy)).0
        })
        .collect();
    for (&b, &rho) in s.walls.iter().zip(&densities) {
        p.rho[b] = rho;
        p.p[b] = eos.pressure(rho);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::KernelKind;

    #[test]
    fn a_hydrostatic_column_gives_its_own_density_below_the_bed() {
        // Fluid on a lattice above the bed line y = 0 with the linear hydrostatic density
        // ρ = ρ₀ + G (y − H) (G = ρ₀ g_y/c₀² < 0) plus a streamwise gradient; a wall particle
        // at (x_b, −Δx) has its ghost at (x_b, +Δx). The fit there (exact for a linear field,
        // the streamwise part included) carried down by G (y_b − y_g) gives ρ(x_b, y_b).
        let (dx, h) = (1.0e-3, 1.5e-3);
        let k = Kernel::new(KernelKind::CubicSpline, h);
        let g = 1000.0 * -9.81 / (60.0f64 * 60.0);
        let rho_at = |x: Real, y: Real| 1000.0 + g * (y - 0.03) + 0.5 * x;
        let (xb, yb) = (0.3e-3, -1.0e-3);
        let (gx, gy) = WallPlanes { y_lo: Some(0.0), ..Default::default() }.ghost(xb, yb);
        assert_eq!((gx, gy), (xb, 1.0e-3));
        let (mut s, mut vw) = (Sums::default(), 0.0);
        for i in -6..=6 {
            for j in 0..6 {
                let (x, y) = ((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                let (ddx, ddy) = (x - gx, y - gy);
                let r = (ddx * ddx + ddy * ddy).sqrt();
                if r >= 2.0 * h {
                    continue;
                }
                let vol = dx * dx;
                s.add(rho_at(x, y) * vol, vol, ddx, ddy, k.w(r), 1.0 / h);
                vw += vol * k.w(r);
            }
        }
        let (got, fell_back) = from_sums(&s, vw, g * (yb - gy));
        assert!(!fell_back);
        assert!((got - rho_at(xb, yb)).abs() < 1e-9, "{got} vs {}", rho_at(xb, yb));
    }

    #[test]
    fn ghosts_mirror_across_every_line_they_pass() {
        let planes = WallPlanes { x_lo: Some(0.0), x_hi: Some(1.0), y_lo: Some(0.0), y_hi: None };
        assert_eq!(planes.ghost(0.5, -0.01), (0.5, 0.01));
        assert_eq!(planes.ghost(-0.01, 0.3), (0.01, 0.3));
        assert_eq!(planes.ghost(1.02, 0.3), (0.98, 0.3));
        assert_eq!(planes.ghost(-0.01, -0.02), (0.01, 0.02)); // corner: through the corner
        assert_eq!(planes.ghost(0.5, 0.0), (0.5, 0.0)); // on the line: itself
    }
}
