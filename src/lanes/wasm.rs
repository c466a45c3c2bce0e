//! wasm32 lane type over simd128 (`-C target-feature=+simd128`, which every current browser and
//! node runs): two f64 lanes, lane-wise IEEE operations only, so each lane equals `f64` code.

use super::Lane;
use core::arch::wasm32::*;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// Two lanes in a wasm simd128 register.
#[derive(Clone, Copy, Debug)]
pub struct F64x2(pub v128);

macro_rules! wasm_op {
    ($trait:ident, $method:ident, $op:ident) => {
        impl $trait for F64x2 {
            type Output = F64x2;
            #[inline(always)]
            fn $method(self, o: F64x2) -> F64x2 {
                F64x2($op(self.0, o.0))
            }
        }
    };
}
wasm_op!(Add, add, f64x2_add);
wasm_op!(Sub, sub, f64x2_sub);
wasm_op!(Mul, mul, f64x2_mul);
wasm_op!(Div, div, f64x2_div);

impl Neg for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn neg(self) -> F64x2 {
        F64x2(f64x2_neg(self.0))
    }
}

impl Lane for F64x2 {
    type Mask = v128;
    const WIDTH: usize = 2;
    #[inline(always)]
    fn splat(v: f64) -> F64x2 {
        F64x2(f64x2_splat(v))
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        if i == 0 {
            f64x2_extract_lane::<0>(self.0)
        } else {
            f64x2_extract_lane::<1>(self.0)
        }
    }
    #[inline(always)]
    fn set(&mut self, i: usize, v: f64) {
        self.0 = if i == 0 { f64x2_replace_lane::<0>(self.0, v) } else { f64x2_replace_lane::<1>(self.0, v) };
    }
    #[inline(always)]
    fn lt(self, o: F64x2) -> v128 {
        f64x2_lt(self.0, o.0)
    }
    #[inline(always)]
    fn eq(self, o: F64x2) -> v128 {
        f64x2_eq(self.0, o.0)
    }
    #[inline(always)]
    fn and(a: v128, b: v128) -> v128 {
        v128_and(a, b)
    }
    #[inline(always)]
    fn or(a: v128, b: v128) -> v128 {
        v128_or(a, b)
    }
    #[inline(always)]
    fn all(m: v128) -> bool {
        i64x2_all_true(m)
    }
    #[inline(always)]
    fn select(m: v128, a: F64x2, b: F64x2) -> F64x2 {
        F64x2(v128_bitselect(a.0, b.0, m))
    }
    #[inline(always)]
    fn abs(self) -> F64x2 {
        F64x2(f64x2_abs(self.0))
    }
    #[inline(always)]
    fn sqrt(self) -> F64x2 {
        F64x2(f64x2_sqrt(self.0))
    }
}
