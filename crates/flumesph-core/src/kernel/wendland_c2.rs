//! Wendland C2 quintic kernel (Wendland 1995, Adv. Comput. Math. 4, 389-396) in 2D:
//! W = α_D (1 − q/2)⁴ (2q + 1) for 0 ≤ q < 2, α_D = 7/(4π h²).
//! dW/dq = −5q α_D (1 − q/2)³, so F = (1/r) dW/dr = −5 α_D (1 − q/2)³ / h².
use crate::Real;

pub fn alpha_d(h: Real) -> Real {
    7.0 / (4.0 * std::f64::consts::PI * h * h)
}

#[inline(always)]
pub fn shape(q: Real) -> Real {
    if q < 2.0 {
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        t2 * t2 * (2.0 * q + 1.0)
    } else {
        0.0
    }
}

#[inline(always)]
pub fn shape_f(q: Real) -> Real {
    if q < 2.0 {
        let t = 1.0 - 0.5 * q;
        -5.0 * t * t * t
    } else {
        0.0
    }
}

#[inline(always)]
pub fn shape_w_f(q: Real) -> (Real, Real) {
    if q < 2.0 {
        let t = 1.0 - 0.5 * q;
        let t3 = t * t * t;
        (t3 * t * (2.0 * q + 1.0), -5.0 * t3)
    } else {
        (0.0, 0.0)
    }
}
