//! x86-64 lane types over `core::arch` vectors: SSE2 (2 lanes, every x86-64 CPU), AVX2
//! (4 lanes) and AVX-512F (8 lanes). Only correctly rounded IEEE operations are used (add, sub,
//! mul, div, sqrt, compares, blends, bit masks), so each lane equals the `f64` computation.
//!
//! The methods are `#[inline(always)]` wrappers with no target features of their own: they are
//! meant to be inlined into a function compiled with `#[target_feature(enable = ...)]` that the
//! caller only reaches after checking the CPU (see `CarRacing::rollout`); using an AVX type in
//! code without that feature is undefined behaviour.

use super::Lane;
use core::arch::x86_64::*;
use core::ops::{Add, Div, Mul, Neg, Sub};

macro_rules! x86_lane {
    ($name:ident, $doc:literal, $reg:ty, $mask:ty, $w:literal,
     add $add:ident, sub $sub:ident, mul $mul:ident, div $div:ident, set1 $set1:ident, sqrt $sqrt:ident,
     lt |$la:ident, $lb:ident| $lt:expr, eq |$ea:ident, $eb:ident| $eq:expr,
     and |$aa:ident, $ab:ident| $and:expr, or |$oa:ident, $ob:ident| $or:expr, all |$alm:ident| $all:expr,
     select |$sm:ident, $sa:ident, $sb:ident| $select:expr, abs |$abs_a:ident| $abs:expr,
     neg |$neg_a:ident| $neg:expr) => {
        #[doc = $doc]
        #[derive(Clone, Copy, Debug)]
        pub struct $name(pub $reg);

        impl Add for $name {
            type Output = $name;
            #[inline(always)]
            fn add(self, o: $name) -> $name {
                unsafe { $name($add(self.0, o.0)) }
            }
        }
        impl Sub for $name {
            type Output = $name;
            #[inline(always)]
            fn sub(self, o: $name) -> $name {
                unsafe { $name($sub(self.0, o.0)) }
            }
        }
        impl Mul for $name {
            type Output = $name;
            #[inline(always)]
            fn mul(self, o: $name) -> $name {
                unsafe { $name($mul(self.0, o.0)) }
            }
        }
        impl Div for $name {
            type Output = $name;
            #[inline(always)]
            fn div(self, o: $name) -> $name {
                unsafe { $name($div(self.0, o.0)) }
            }
        }
        impl Neg for $name {
            type Output = $name;
            #[inline(always)]
            fn neg(self) -> $name {
                // Flips the sign bit, exactly as f64 negation.
                let $neg_a = self.0;
                unsafe { $name($neg) }
            }
        }
        impl Lane for $name {
            type Mask = $mask;
            const WIDTH: usize = $w;
            #[inline(always)]
            fn splat(v: f64) -> $name {
                unsafe { $name($set1(v)) }
            }
            #[inline(always)]
            fn get(self, i: usize) -> f64 {
                let a: [f64; $w] = unsafe { core::mem::transmute(self.0) };
                a[i]
            }
            #[inline(always)]
            fn set(&mut self, i: usize, v: f64) {
                let mut a: [f64; $w] = unsafe { core::mem::transmute(self.0) };
                a[i] = v;
                self.0 = unsafe { core::mem::transmute::<[f64; $w], $reg>(a) };
            }
            #[inline(always)]
            fn from_slice(values: &[f64]) -> $name {
                let a: [f64; $w] = values[..$w].try_into().expect("enough values");
                $name(unsafe { core::mem::transmute::<[f64; $w], $reg>(a) })
            }
            #[inline(always)]
            fn write_to(self, out: &mut [f64]) {
                let a: [f64; $w] = unsafe { core::mem::transmute(self.0) };
                out[..$w].copy_from_slice(&a);
            }
            #[inline(always)]
            fn lt(self, o: $name) -> $mask {
                let ($la, $lb) = (self.0, o.0);
                unsafe { $lt }
            }
            #[inline(always)]
            fn eq(self, o: $name) -> $mask {
                let ($ea, $eb) = (self.0, o.0);
                unsafe { $eq }
            }
            #[inline(always)]
            #[allow(unused_unsafe)]
            fn and($aa: $mask, $ab: $mask) -> $mask {
                unsafe { $and }
            }
            #[inline(always)]
            #[allow(unused_unsafe)]
            fn or($oa: $mask, $ob: $mask) -> $mask {
                unsafe { $or }
            }
            #[inline(always)]
            #[allow(unused_unsafe)]
            fn all($alm: $mask) -> bool {
                unsafe { $all }
            }
            #[inline(always)]
            fn select($sm: $mask, a: $name, b: $name) -> $name {
                let ($sa, $sb) = (a.0, b.0);
                unsafe { $name($select) }
            }
            #[inline(always)]
            fn abs(self) -> $name {
                let $abs_a = self.0;
                unsafe { $name($abs) }
            }
            #[inline(always)]
            fn sqrt(self) -> $name {
                unsafe { $name($sqrt(self.0)) }
            }
        }
    };
}

x86_lane!(F64x2, "Two lanes in an SSE2 register (baseline x86-64).", __m128d, __m128d, 2,
    add _mm_add_pd, sub _mm_sub_pd, mul _mm_mul_pd, div _mm_div_pd, set1 _mm_set1_pd, sqrt _mm_sqrt_pd,
    lt |a, b| _mm_cmplt_pd(a, b), eq |a, b| _mm_cmpeq_pd(a, b),
    and |a, b| _mm_and_pd(a, b), or |a, b| _mm_or_pd(a, b), all |m| _mm_movemask_pd(m) == 0b11,
    select |m, a, b| _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)),
    abs |a| _mm_andnot_pd(_mm_set1_pd(-0.0), a), neg |a| _mm_xor_pd(_mm_set1_pd(-0.0), a));

x86_lane!(F64x4, "Four lanes in an AVX register (needs AVX2 checked at run time).", __m256d, __m256d, 4,
    add _mm256_add_pd, sub _mm256_sub_pd, mul _mm256_mul_pd, div _mm256_div_pd, set1 _mm256_set1_pd, sqrt _mm256_sqrt_pd,
    lt |a, b| _mm256_cmp_pd::<_CMP_LT_OQ>(a, b), eq |a, b| _mm256_cmp_pd::<_CMP_EQ_OQ>(a, b),
    and |a, b| _mm256_and_pd(a, b), or |a, b| _mm256_or_pd(a, b), all |m| _mm256_movemask_pd(m) == 0b1111,
    select |m, a, b| _mm256_blendv_pd(b, a, m),
    abs |a| _mm256_andnot_pd(_mm256_set1_pd(-0.0), a), neg |a| _mm256_xor_pd(_mm256_set1_pd(-0.0), a));

x86_lane!(F64x8, "Eight lanes in an AVX-512 register (needs AVX-512F checked at run time).", __m512d, __mmask8, 8,
    add _mm512_add_pd, sub _mm512_sub_pd, mul _mm512_mul_pd, div _mm512_div_pd, set1 _mm512_set1_pd, sqrt _mm512_sqrt_pd,
    lt |a, b| _mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, b), eq |a, b| _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(a, b),
    and |a, b| a & b, or |a, b| a | b, all |m| m == 0xff,
    select |m, a, b| _mm512_mask_blend_pd(m, b, a),
    abs |a| _mm512_castsi512_pd(_mm512_and_si512(_mm512_castpd_si512(a), _mm512_set1_epi64(i64::MAX))),
    neg |a| _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), _mm512_set1_epi64(i64::MIN))));
