//! Particle shifting (Lind et al. 2012, J. Comput. Phys. 231, 1499-1523; the form of Skillen
//! et al. 2013, Comput. Methods Appl. Mech. Eng. 265, 163-173, as DualSPHysics has it):
//! each step a fluid particle also moves by δr_a = −A h |v_a| Δt ∇C_a, with
//! ∇C_a = Σ_b V_b ∇_a W_ab (over fluid and wall neighbours), towards where particles are
//! sparser. It keeps the particle distribution near-uniform as a shear flow strains it.
//! Here the shift is a velocity added to dr/dt, u_s = −A h |v_a| ∇C_a (Δt cancels), and the
//! particle's velocity follows the field it moves through, dv_a/dt += (u_s·∇) v_a (first
//! order Taylor correction with the pair loop's own ∇v), so that shifting does not carry
//! momentum across the shear on its own. Near the free surface ∇C points into the fluid
//! and the shift would push particles out: particles with ∇·r below `surface` (2 inside
//! the fluid in 2D, ≈ 1 at the surface) are not shifted (DualSPHysics' ShiftTFS). Default
//! 1.9, not DualSPHysics' 1.5: 1.5 lets the rows just below the surface push into it (the
//! surface of a 30 s flume run, condition 1 at 3 mm, rises by 6.5 mm); 1.9 leaves the band
//! whose kernel the surface truncates unshifted, and the surface holds (docs/numerics.md).
//! A = 0 (the default and the paper's) turns shifting off.
//!
//! With `numerics.shifting_speed = "sound"` the shift scales with c₀ instead of |v_a|:
//! u_s = −A h c₀ ∇C_a. This is the transport velocity of Adami, Hu & Adams (2013, J. Comput.
//! Phys. 241, 292-307): particles advected by ũ = v − Δt (p_b/ρ) Σ_b 2V_b ∇_a W_ab (their
//! Eq. 13 with equal volumes), a background pressure p_b pushing them apart wherever they
//! crowd, whatever the flow; with their p_b = ρ₀c₀² and a step Δt = CFL h/c₀ that is
//! u_s = −2 CFL h c₀ ∇C, so A = 2 CFL (0.3 at CFL 0.15) is theirs. The momentum equation's
//! pressure then needs no background pressure: the shift, not p_b in the EOS, keeps the
//! particles ordered where the flow strains them, and at stagnation points, where |v| → 0
//! and the Skillen shift stops, it goes on. The particle's velocity follows the field it
//! moves through by the same (u_s·∇)v, the non-conservative form of their momentum flux
//! ∇·(ρ v ⊗ (ũ − v))/ρ (Eq. 9), or carries its momentum with `shifting_continuity`.
//!
//! With `numerics.shifting_continuity` the continuity equation sees the shift: the particle
//! moves at v + u_s, so its density follows the volume it is given,
//! dρ_a/dt += Σ_b m_b (u_s,a − u_s,b)·∇_a W_ab (the SPH form of −ρ ∇·u_s, with each
//! particle's u_s of the previous force evaluation, `Particles::shift_u`/`shift_v`), and the
//! wall particles' continuity sees the fluid's v + u_s likewise. The particle then carries its
//! mass along u_s, and with it its momentum: there is no velocity correction, which would add
//! Σ m (u_s·∇)v, a net force wherever the shift has a mean direction across the shear, which
//! runs the flume flow away (docs/numerics.md, "The shift in the continuity equation").
//! This is the continuity equation of the transport-velocity formulation (Adami, Hu & Adams
//! 2013, J. Comput. Phys. 241, 292-307), without its conservative momentum flux
//! ∇·(ρ v ⊗ u_s)/ρ.
//! Without the option the shift moves particles without changing their density, so the
//! spacing drifts away from m/ρ (the slow expansion of docs/research.md).
use crate::rates::Rates;
use crate::Real;

/// Adds the shift of one fluid particle (velocity (u, v), ∇C = `grad_c`) to its rates, and
/// records it in `rates.shift`. `a_h` is A·h (m); `correct`: add the velocity correction
/// (u_s·∇)v (off when the shift is in the continuity equation); `speed`: the speed the shift
/// scales with, None for the particle's own |v| (Skillen et al.), Some(c₀) for the
/// transport-velocity form.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn apply(a_h: Real, surface: Real, correct: bool, speed: Option<Real>, u: Real, v: Real, grad_c: [Real; 2], rates: &mut Rates) {
    if rates.div_r < surface {
        return;
    }
    let s = -a_h * speed.unwrap_or_else(|| (u * u + v * v).sqrt());
    let (sx, sy) = (s * grad_c[0], s * grad_c[1]);
    rates.vx += sx;
    rates.vy += sy;
    rates.shift = [sx, sy];
    if correct {
        rates.ax += sx * rates.grad[0] + sy * rates.grad[1];
        rates.ay += sx * rates.grad[2] + sy * rates.grad[3];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_moves_down_the_concentration_gradient_and_corrects_the_velocity() {
        // A particle at 0.3 m/s, ∇C = (0, 40) m⁻¹ (crowded above), A h = 2 · 1.5 mm:
        // u_s = −0.003 · 0.3 · (0, 40) = (0, −0.036) m/s; in a shear du/dy = 10 s⁻¹ its
        // velocity follows: du/dt += u_s,y ∂u/∂y = −0.36 m/s².
        let mut r = Rates { vx: 0.3, div_r: 2.0, grad: [0.0, 10.0, 0.0, 0.0], ..Rates::default() };
        apply(0.003, 1.5, true, None, 0.3, 0.0, [0.0, 40.0], &mut r);
        assert!((r.vy + 0.036).abs() < 1e-15 && r.vx == 0.3);
        assert!((r.ax + 0.36).abs() < 1e-12 && r.ay == 0.0);
        // at the free surface: nothing
        let mut s = Rates { vx: 0.3, div_r: 1.2, grad: [0.0, 10.0, 0.0, 0.0], ..Rates::default() };
        apply(0.003, 1.5, true, None, 0.3, 0.0, [0.0, 40.0], &mut s);
        assert_eq!((s.vx, s.vy, s.ax), (0.3, 0.0, 0.0));
        assert_eq!(s.shift, [0.0, 0.0]);
        // in the continuity equation: the same shift, recorded, and no correction
        let mut c = Rates { vx: 0.3, div_r: 2.0, grad: [0.0, 10.0, 0.0, 0.0], ..Rates::default() };
        apply(0.003, 1.5, false, None, 0.3, 0.0, [0.0, 40.0], &mut c);
        assert!((c.vy + 0.036).abs() < 1e-15 && (c.shift[1] + 0.036).abs() < 1e-15 && c.shift[0] == 0.0);
        assert_eq!((c.ax, c.ay), (0.0, 0.0));
        // the transport-velocity form: the same at rest, scaled by c₀ = 10 m/s, not |v|
        let mut t = Rates { div_r: 2.0, ..Rates::default() };
        apply(0.003, 1.5, true, Some(10.0), 0.0, 0.0, [0.0, 40.0], &mut t);
        assert!((t.vy + 1.2).abs() < 1e-12 && t.shift == [0.0, t.vy]);
    }
}
