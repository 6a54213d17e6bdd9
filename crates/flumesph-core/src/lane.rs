//! The arithmetic type of the pair loop: f64 (the paper's precision) or f32 (the
//! `mixed` precision: pair arithmetic in f32, separations from hi/lo f32 pairs of the positions, state,
//! integration and per-particle sums' results in f64). The pair arithmetic of both loops
//! (`forces::lane_geometry`, `forces::lane_terms`) and the kernel shapes are generic over
//! it: a scalar, or a vector register whose lanes are neighbours (`x4`, `x8`, `x16`).
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

pub trait Lane:
    Copy
    + Default
    + Send
    + Sync
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    const ZERO: Self;
    fn of(x: f64) -> Self;
    fn mul_add(self, a: Self, b: Self) -> Self;
    fn sqrt(self) -> Self;
    fn max(self, other: Self) -> Self;
    fn abs(self) -> Self;
    /// `if self < rhs { then } else { other }`, lane by lane (a blend for vector types).
    fn select_lt(self, rhs: Self, then: Self, other: Self) -> Self;
    /// The sum of the lanes, in f64 (the value itself for a scalar).
    fn lanes_sum(self) -> f64;
    /// The largest lane, in f64 (the value itself for a scalar).
    fn lanes_max(self) -> f64;
}

macro_rules! lane {
    ($t:ty) => {
        impl Lane for $t {
            const ZERO: Self = 0.0;
            #[inline(always)]
            fn of(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                <$t>::mul_add(self, a, b)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                <$t>::max(self, other)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline(always)]
            fn select_lt(self, rhs: Self, then: Self, other: Self) -> Self {
                if self < rhs {
                    then
                } else {
                    other
                }
            }
            #[inline(always)]
            fn lanes_sum(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn lanes_max(self) -> f64 {
                self as f64
            }
        }
    };
}

lane!(f64);
lane!(f32);

/// The register type of a vector `Lane` (`x16`, `x8`) and its plain arithmetic: the
/// struct, `Default`, `splat`, + − × ÷ and the compound assignments, each one intrinsic.
/// The `Lane` methods, which differ between the widths, are written out per type.
#[cfg(target_arch = "x86_64")]
macro_rules! vector_ops {
    ($name:ident, $reg:ty, $scalar:ty, $set1:ident, $add:ident, $sub:ident, $mul:ident, $div:ident) => {
        #[derive(Clone, Copy, Debug)]
        #[repr(transparent)]
        pub struct $name(pub $reg);

        impl Default for $name {
            #[inline(always)]
            fn default() -> Self {
                <Self as super::Lane>::ZERO
            }
        }

        impl $name {
            #[inline(always)]
            pub fn splat(x: $scalar) -> Self {
                // SAFETY: only run inside the pair loops compiled for the register's
                // instruction set (see the module's SAFETY note); it only writes a register.
                $name(unsafe { $set1(x) })
            }
        }

        vector_ops!(@binop $name, Add, add, $add);
        vector_ops!(@binop $name, Sub, sub, $sub);
        vector_ops!(@binop $name, Mul, mul, $mul);
        vector_ops!(@binop $name, Div, div, $div);

        impl std::ops::AddAssign for $name {
            #[inline(always)]
            fn add_assign(&mut self, rhs: Self) {
                *self = *self + rhs;
            }
        }
        impl std::ops::SubAssign for $name {
            #[inline(always)]
            fn sub_assign(&mut self, rhs: Self) {
                *self = *self - rhs;
            }
        }
    };
    (@binop $name:ident, $tr:ident, $f:ident, $intr:ident) => {
        impl std::ops::$tr for $name {
            type Output = Self;
            #[inline(always)]
            fn $f(self, rhs: Self) -> Self {
                // SAFETY: as in `splat`; the intrinsic only reads and writes registers.
                $name(unsafe { $intr(self.0, rhs.0) })
            }
        }
    };
}

/// Sixteen f32 lanes in one AVX-512 register: the mixed loop's `Lane` where the processor
/// has AVX-512 (`forces::mixed`), so that one "lane" of the generic pair arithmetic is a
/// whole block of 16 neighbours, written as vector instructions rather than left to the
/// compiler's vectoriser.
///
/// SAFETY of the vector modules: the build targets the x86-64 baseline, so these types'
/// methods (all `#[inline(always)]`) may only run inlined into a function compiled with
/// `#[target_feature(enable = …)]` for their instruction set, which is only called where
/// `cpu::Isa::supported` says the CPU has it (forces::f64_loop, forces::mixed). They are
/// private to the crate for that reason.
#[cfg(target_arch = "x86_64")]
pub(crate) mod x16 {
    use super::Lane;
    use std::arch::x86_64::*;
    use std::ops::Neg;

    vector_ops!(F32x16, __m512, f32, _mm512_set1_ps, _mm512_add_ps, _mm512_sub_ps, _mm512_mul_ps, _mm512_div_ps);

    // SAFETY (every `unsafe` below): run only where the CPU has AVX-512F (the module's
    // SAFETY note), and these intrinsics only read and write registers.
    impl Neg for F32x16 {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            F32x16(unsafe { _mm512_sub_ps(_mm512_setzero_ps(), self.0) })
        }
    }

    impl Lane for F32x16 {
        // SAFETY: all-zero bits are 16 lanes of +0.0.
        const ZERO: Self = F32x16(unsafe { std::mem::transmute::<[f32; 16], __m512>([0.0; 16]) });
        #[inline(always)]
        fn of(x: f64) -> Self {
            Self::splat(x as f32)
        }
        #[inline(always)]
        fn mul_add(self, a: Self, b: Self) -> Self {
            F32x16(unsafe { _mm512_fmadd_ps(self.0, a.0, b.0) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            F32x16(unsafe { _mm512_sqrt_ps(self.0) })
        }
        #[inline(always)]
        fn max(self, other: Self) -> Self {
            F32x16(unsafe { _mm512_max_ps(self.0, other.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            F32x16(unsafe { _mm512_abs_ps(self.0) })
        }
        #[inline(always)]
        fn select_lt(self, rhs: Self, then: Self, other: Self) -> Self {
            unsafe {
                let m = _mm512_cmp_ps_mask::<_CMP_LT_OQ>(self.0, rhs.0);
                F32x16(_mm512_mask_blend_ps(m, other.0, then.0))
            }
        }
        #[inline(always)]
        fn lanes_sum(self) -> f64 {
            // Both halves widened to f64, added, then a tree sum in f64.
            unsafe {
                let lo = _mm512_cvtps_pd(_mm512_castps512_ps256(self.0));
                let hi = _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd::<1>(_mm512_castps_pd(self.0))));
                _mm512_reduce_add_pd(_mm512_add_pd(lo, hi))
            }
        }
        #[inline(always)]
        fn lanes_max(self) -> f64 {
            unsafe { _mm512_reduce_max_ps(self.0) as f64 }
        }
    }
}

/// Eight f32 lanes in one AVX2 register: the mixed loop's `Lane` on processors with AVX2
/// and FMA but without AVX-512, as `x16` is with it.
#[cfg(target_arch = "x86_64")]
pub(crate) mod x8 {
    use super::Lane;
    use std::arch::x86_64::*;
    use std::ops::Neg;

    vector_ops!(F32x8, __m256, f32, _mm256_set1_ps, _mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps, _mm256_div_ps);

    // SAFETY (every `unsafe` below): run only where the CPU has AVX2 and FMA (`x16`'s
    // SAFETY note), and these intrinsics only read and write registers.
    impl F32x8 {
        #[inline(always)]
        pub fn from_array(a: [f32; 8]) -> Self {
            F32x8(unsafe { _mm256_loadu_ps(a.as_ptr()) })
        }
    }
    impl Neg for F32x8 {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            F32x8(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
        }
    }
    impl Lane for F32x8 {
        // SAFETY: all-zero bits are 8 lanes of +0.0.
        const ZERO: Self = F32x8(unsafe { std::mem::transmute::<[f32; 8], __m256>([0.0; 8]) });
        #[inline(always)]
        fn of(x: f64) -> Self {
            Self::splat(x as f32)
        }
        #[inline(always)]
        fn mul_add(self, a: Self, b: Self) -> Self {
            F32x8(unsafe { _mm256_fmadd_ps(self.0, a.0, b.0) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            F32x8(unsafe { _mm256_sqrt_ps(self.0) })
        }
        #[inline(always)]
        fn max(self, other: Self) -> Self {
            F32x8(unsafe { _mm256_max_ps(self.0, other.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            F32x8(unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0) })
        }
        #[inline(always)]
        fn select_lt(self, rhs: Self, then: Self, other: Self) -> Self {
            unsafe {
                let m = _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, rhs.0);
                F32x8(_mm256_blendv_ps(other.0, then.0, m))
            }
        }
        #[inline(always)]
        fn lanes_sum(self) -> f64 {
            unsafe {
                let lo = _mm256_cvtps_pd(_mm256_castps256_ps128(self.0));
                let hi = _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(self.0));
                let s = _mm256_add_pd(lo, hi);
                let t = _mm_add_pd(_mm256_castpd256_pd128(s), _mm256_extractf128_pd::<1>(s));
                _mm_cvtsd_f64(_mm_add_sd(t, _mm_unpackhi_pd(t, t)))
            }
        }
        #[inline(always)]
        fn lanes_max(self) -> f64 {
            // SAFETY: __m256 and [f32; 8] have the same size, and any bits are valid f32.
            let a: [f32; 8] = unsafe { std::mem::transmute::<__m256, [f32; 8]>(self.0) };
            let mut m = f32::NEG_INFINITY;
            for x in a {
                m = m.max(x);
            }
            m as f64
        }
    }
}

/// Four f64 lanes in one AVX2 register: the f64 loop's `Lane` with AVX2 and FMA
/// (`forces::f64_loop`), one block of 4 neighbours per "lane" of the generic pair
/// arithmetic. Lane by lane the same IEEE operations as the scalar f64 (fused multiply-add,
/// correctly rounded sqrt and division), so the same bits as the portable 4-lane loop.
#[cfg(target_arch = "x86_64")]
pub(crate) mod x4 {
    use super::Lane;
    use std::arch::x86_64::*;
    use std::ops::Neg;

    vector_ops!(F64x4, __m256d, f64, _mm256_set1_pd, _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_div_pd);

    // SAFETY (every `unsafe` below): run only where the CPU has AVX2 and FMA (`x16`'s
    // SAFETY note), and these intrinsics only read and write registers.
    impl F64x4 {
        #[inline(always)]
        pub fn from_array(a: [f64; 4]) -> Self {
            F64x4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        pub fn to_array(self) -> [f64; 4] {
            // SAFETY: __m256d and [f64; 4] have the same size, and any bits are valid f64.
            unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
        }
    }
    impl Neg for F64x4 {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }
    impl Lane for F64x4 {
        // SAFETY: all-zero bits are 4 lanes of +0.0.
        const ZERO: Self = F64x4(unsafe { std::mem::transmute::<[f64; 4], __m256d>([0.0; 4]) });
        #[inline(always)]
        fn of(x: f64) -> Self {
            Self::splat(x)
        }
        #[inline(always)]
        fn mul_add(self, a: Self, b: Self) -> Self {
            F64x4(unsafe { _mm256_fmadd_pd(self.0, a.0, b.0) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            F64x4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn max(self, other: Self) -> Self {
            F64x4(unsafe { _mm256_max_pd(self.0, other.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn select_lt(self, rhs: Self, then: Self, other: Self) -> Self {
            unsafe {
                let m = _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, rhs.0);
                F64x4(_mm256_blendv_pd(other.0, then.0, m))
            }
        }
        #[inline(always)]
        fn lanes_sum(self) -> f64 {
            // In lane order, as the portable loop sums its four lanes.
            let a = self.to_array();
            ((a[0] + a[1]) + a[2]) + a[3]
        }
        #[inline(always)]
        fn lanes_max(self) -> f64 {
            let a = self.to_array();
            let mut m: f64 = 0.0;
            for x in a {
                m = m.max(x);
            }
            m
        }
    }
}
