//! Cubic spline kernel (Monaghan & Lattanzio 1985, Astron. Astrophys. 149, 135-143),
//! as in SPHysics 2D: with q = r/h,
//! W = α_D (1 − 1.5q² + 0.75q³) for 0 ≤ q < 1; α_D · 0.25(2 − q)³ for 1 ≤ q < 2; 0 beyond;
//! α_D = 10/(7π h²).
use crate::Real;

pub fn alpha_d(h: Real) -> Real {
    10.0 / (7.0 * std::f64::consts::PI * h * h)
}

/// W/α_D as a function of q.
#[inline(always)]
pub fn shape(q: Real) -> Real {
    if q < 1.0 {
        1.0 - 1.5 * q * q + 0.75 * q * q * q
    } else if q < 2.0 {
        let t = 2.0 - q;
        0.25 * t * t * t
    } else {
        0.0
    }
}

/// (h²/α_D)(1/r) dW/dr as a function of q: dW/dq / q.
#[inline(always)]
pub fn shape_f(q: Real) -> Real {
    if q < 1.0 {
        -3.0 + 2.25 * q
    } else if q < 2.0 {
        let t = 2.0 - q;
        -0.75 * t * t / q
    } else {
        0.0
    }
}

#[inline(always)]
pub fn shape_w_f(q: Real) -> (Real, Real) {
    if q < 1.0 {
        (1.0 - 1.5 * q * q + 0.75 * q * q * q, -3.0 + 2.25 * q)
    } else if q < 2.0 {
        let t = 2.0 - q;
        (0.25 * t * t * t, -0.75 * t * t / q)
    } else {
        (0.0, 0.0)
    }
}
