//! SPH smoothing kernels, both with support 2h in 2D.
//!
//! Each kernel gives W(r) and F(r) = (1/r) dW/dr, so that ∇_a W_ab = F(r_ab) r_ab
//! with r_ab = r_a − r_b. F is finite at r → 0 for both kernels.
pub mod cubic_spline;
pub mod wendland_c2;

use crate::config::KernelKind;
use crate::lane::Lane;
use crate::Real;

/// A kernel specialised to one smoothing length.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    pub kind: KernelKind,
    pub h: Real,
    inv_h: Real,
    /// α_D, 1/m².
    alpha: Real,
}

impl Kernel {
    pub fn new(kind: KernelKind, h: Real) -> Self {
        let alpha = match kind {
            KernelKind::CubicSpline => cubic_spline::alpha_d(h),
            KernelKind::WendlandC2 => wendland_c2::alpha_d(h),
        };
        Kernel {
            kind,
            h,
            inv_h: 1.0 / h,
            alpha,
        }
    }

    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// W(r), 1/m².
    #[inline(always)]
    pub fn w(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        match self.kind {
            KernelKind::CubicSpline => self.alpha * cubic_spline::shape(q),
            KernelKind::WendlandC2 => self.alpha * wendland_c2::shape(q),
        }
    }

    /// F(r) = (1/r) dW/dr, 1/m⁴.
    #[inline(always)]
    pub fn f(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        let scale = self.alpha * self.inv_h * self.inv_h;
        match self.kind {
            KernelKind::CubicSpline => scale * cubic_spline::shape_f(q),
            KernelKind::WendlandC2 => scale * wendland_c2::shape_f(q),
        }
    }

    /// W and F together (one q, one branch).
    #[inline(always)]
    pub fn w_f(&self, r: Real) -> (Real, Real) {
        let q = r * self.inv_h;
        let scale = self.alpha * self.inv_h * self.inv_h;
        match self.kind {
            KernelKind::CubicSpline => {
                let (w, f) = cubic_spline::shape_w_f(q);
                (self.alpha * w, scale * f)
            }
            KernelKind::WendlandC2 => {
                let (w, f) = wendland_c2::shape_w_f(q);
                (self.alpha * w, scale * f)
            }
        }
    }
}

/// A kernel's shape for the hot pair loop, as a zero-sized type so the loop is
/// compiled once per kernel with no branch on the kind. `w_f(q, inv_q)` returns
/// W/α_D and (h²/α_D)F; branch-free inside the support (both pieces computed, one kept).
pub trait Shape: Copy + Send + Sync {
    fn w_f<F: Lane>(q: F, inv_q: F) -> (F, F);
    /// Whether `w_f` needs 1/q (saves a division when it does not).
    const NEEDS_INV_Q: bool;
}

#[derive(Debug, Clone, Copy)]
pub struct CubicSplineShape;
#[derive(Debug, Clone, Copy)]
pub struct WendlandC2Shape;

impl Shape for CubicSplineShape {
    const NEEDS_INV_Q: bool = true;
    #[inline(always)]
    fn w_f<F: Lane>(q: F, inv_q: F) -> (F, F) {
        let c = F::of;
        let t = (c(2.0) - q).max(F::ZERO);
        let q2 = q * q;
        let w_in = q2.mul_add(c(0.75).mul_add(q, c(-1.5)), c(1.0));
        let f_in = c(2.25).mul_add(q, c(-3.0));
        let w_out = c(0.25) * t * t * t;
        let f_out = c(-0.75) * t * t * inv_q;
        (q.select_lt(c(1.0), w_in, w_out), q.select_lt(c(1.0), f_in, f_out))
    }
}

impl Shape for WendlandC2Shape {
    const NEEDS_INV_Q: bool = false;
    #[inline(always)]
    fn w_f<F: Lane>(q: F, _inv_q: F) -> (F, F) {
        let c = F::of;
        let t = (c(1.0) - c(0.5) * q).max(F::ZERO);
        let t3 = t * t * t;
        (t3 * t * c(2.0).mul_add(q, c(1.0)), c(-5.0) * t3)
    }
}

impl Kernel {
    /// α_D and the scale of F, α_D/h², for use with a `Shape`.
    #[inline(always)]
    pub fn scales(&self) -> (Real, Real, Real) {
        (self.alpha, self.alpha * self.inv_h * self.inv_h, self.inv_h)
    }
}

#[cfg(test)]
mod tests;
