//! Lanes of f64: one piece of numerical code that runs on a single value or on W values at once,
//! to the same bits.
//!
//! [`Lane`] is implemented for `f64` (one lane), for [`Lanes<W>`] (W lanes in a plain array,
//! portable, for tests and targets without vectors), for SSE2/AVX2/AVX-512 registers
//! ([`x86`], chosen at run time) and for wasm simd128 registers (`wasm`). Every operation is
//! lane-wise IEEE 754 arithmetic (+ − × ÷ √, comparisons, selects; no fused multiply-add, no
//! approximate instructions), so lane i of a W-lane computation equals the same computation on
//! one f64, on every target and at every width. [`sincos`] is the one sine/cosine the car uses,
//! written in these operations so that it vectorises and stays bit-identical too.

// The constants below keep the digits they are published with; each rounds to the same f64.
#![allow(clippy::excessive_precision)]

use core::ops::{Add, Div, Mul, Neg, Sub};

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub mod wasm;
#[cfg(target_arch = "x86_64")]
pub mod x86;

/// A value of one or more f64 lanes with lane-wise IEEE arithmetic.
pub trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// Per-lane booleans.
    type Mask: Copy;
    /// Number of lanes.
    const WIDTH: usize;
    /// Every lane = `v`.
    fn splat(v: f64) -> Self;
    /// Lane `i`.
    fn get(self, i: usize) -> f64;
    /// Sets lane `i`.
    fn set(&mut self, i: usize, v: f64);
    /// Lanes from the first WIDTH values of `values`.
    #[inline(always)]
    fn from_slice(values: &[f64]) -> Self {
        let mut v = Self::splat(0.0);
        for (i, &x) in values[..Self::WIDTH].iter().enumerate() {
            v.set(i, x);
        }
        v
    }
    /// Writes the lanes into the first WIDTH places of `out`.
    #[inline(always)]
    fn write_to(self, out: &mut [f64]) {
        for (i, o) in out[..Self::WIDTH].iter_mut().enumerate() {
            *o = self.get(i);
        }
    }
    /// self < other, lane-wise (false where either is NaN).
    fn lt(self, other: Self) -> Self::Mask;
    /// self == other, lane-wise.
    fn eq(self, other: Self) -> Self::Mask;
    /// Lane-wise a && b.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Lane-wise a || b.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Whether every lane of `m` is true.
    fn all(m: Self::Mask) -> bool;
    /// Lane-wise `if m { a } else { b }`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// |self| (clears the sign bit).
    fn abs(self) -> Self;
    /// Correctly rounded square root.
    fn sqrt(self) -> Self;

    /// self > other, lane-wise.
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        other.lt(self)
    }
    /// `if self < other { self } else { other }`.
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self::select(self.lt(other), self, other)
    }
    /// `if self > other { self } else { other }`.
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self::select(self.gt(other), self, other)
    }
    /// Clamps to [lo, hi]; NaN stays NaN.
    #[inline(always)]
    fn clamp_to(self, lo: f64, hi: f64) -> Self {
        let (l, h) = (Self::splat(lo), Self::splat(hi));
        Self::select(self.lt(l), l, Self::select(self.gt(h), h, self))
    }
    /// Sign with sign(0) = 0 (and NaN → 0), like Julia's `sign` on non-NaN input.
    #[inline(always)]
    fn signum0(self) -> Self {
        let zero = Self::splat(0.0);
        Self::select(self.gt(zero), Self::splat(1.0), Self::select(self.lt(zero), Self::splat(-1.0), zero))
    }
}

impl Lane for f64 {
    type Mask = bool;
    const WIDTH: usize = 1;
    #[inline(always)]
    fn splat(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn get(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set(&mut self, _: usize, v: f64) {
        *self = v;
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn eq(self, other: f64) -> bool {
        self == other
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a || b
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::from_bits(self.to_bits() & !(1 << 63))
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
}

/// W f64 lanes in a plain array (structure-of-arrays batches of samples use one per quantity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const W: usize>(pub [f64; W]);

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        #[allow(clippy::assign_op_pattern)]
        impl<const W: usize> $trait for Lanes<W> {
            type Output = Lanes<W>;
            #[inline(always)]
            fn $method(self, o: Lanes<W>) -> Lanes<W> {
                let mut r = self.0;
                for (a, b) in r.iter_mut().zip(o.0) {
                    *a = *a $op b;
                }
                Lanes(r)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const W: usize> Neg for Lanes<W> {
    type Output = Lanes<W>;
    #[inline(always)]
    fn neg(self) -> Lanes<W> {
        Lanes(self.0.map(|a| -a))
    }
}

impl<const W: usize> Lane for Lanes<W> {
    type Mask = [bool; W];
    const WIDTH: usize = W;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Lanes([v; W])
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, v: f64) {
        self.0[i] = v;
    }
    #[inline(always)]
    fn from_slice(values: &[f64]) -> Self {
        Lanes(values[..W].try_into().expect("W values"))
    }
    #[inline(always)]
    fn write_to(self, out: &mut [f64]) {
        out[..W].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn lt(self, o: Self) -> [bool; W] {
        core::array::from_fn(|i| self.0[i] < o.0[i])
    }
    #[inline(always)]
    fn eq(self, o: Self) -> [bool; W] {
        core::array::from_fn(|i| self.0[i] == o.0[i])
    }
    #[inline(always)]
    fn and(a: [bool; W], b: [bool; W]) -> [bool; W] {
        core::array::from_fn(|i| a[i] & b[i])
    }
    #[inline(always)]
    fn or(a: [bool; W], b: [bool; W]) -> [bool; W] {
        core::array::from_fn(|i| a[i] | b[i])
    }
    #[inline(always)]
    fn all(m: [bool; W]) -> bool {
        m.iter().fold(true, |acc, &b| acc & b)
    }
    #[inline(always)]
    fn select(m: [bool; W], a: Self, b: Self) -> Self {
        Lanes(core::array::from_fn(|i| if m[i] { a.0[i] } else { b.0[i] }))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Lanes(self.0.map(|a| f64::from_bits(a.to_bits() & !(1 << 63))))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lanes(self.0.map(f64::sqrt))
    }
}

/// Largest |x| for which [`sincos`] uses its own reduction (k·π/2 with |k| < 2^19 stays exact);
/// beyond it, and for NaN or ±∞, each lane falls back to `libm`.
pub const SINCOS_LIMIT: f64 = 1.0e5;

// π/2 split for Cody–Waite reduction: P1 and P2 have 33 significant bits, so k·P1 and k·P2 are
// exact for |k| < 2^20; P2T carries the rest (fdlibm's pio2_1, pio2_2, pio2_2t).
const P1: f64 = 1.570_796_326_734_125_614_17;
const P2: f64 = 6.077_100_506_303_965_976_60e-11;
const P2T: f64 = 2.022_266_248_795_950_631_54e-21;
/// 1.5·2^52: adding and subtracting it rounds |y| < 2^51 to the nearest integer.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

// Minimax polynomials for sin and cos on [−π/4, π/4] (the coefficients of fdlibm's kernels).
const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// (sin x, cos x) lane by lane, within 2 ulp of `libm` for |x| ≤ [`SINCOS_LIMIT`] (tested on a
/// dense grid), from lane-wise IEEE operations only: bit-identical at every width and target.
#[inline(always)]
pub fn sincos<L: Lane>(x: L) -> (L, L) {
    let splat = L::splat;
    // k = round(x·2/π); r = x − k·π/2 in three parts.
    let k = (x * splat(core::f64::consts::FRAC_2_PI) + splat(ROUNDER)) - splat(ROUNDER);
    let r = ((x - k * splat(P1)) - k * splat(P2)) - k * splat(P2T);
    let (sin_r, cos_r) = kernel(r);
    // Quadrant q = k mod 4 from f = k/4 − round(k/4) ∈ {0, ¼, ±½, −¼} (all exact).
    let quarter = k * splat(0.25);
    let f = quarter - ((quarter + splat(ROUNDER)) - splat(ROUNDER));
    let odd = f.abs().eq(splat(0.25)); // q = 1 or 3: sin and cos swap
    let half = f.abs().eq(splat(0.5)); // q = 2
    let (a, b) = (L::select(odd, cos_r, sin_r), L::select(odd, sin_r, cos_r));
    let sin_neg = L::or(half, f.eq(splat(-0.25))); // q = 2, 3
    let cos_neg = L::or(half, f.eq(splat(0.25))); // q = 1, 2
    let mut s = L::select(sin_neg, -a, a);
    let mut c = L::select(cos_neg, -b, b);
    let in_range = x.abs().lt(splat(SINCOS_LIMIT));
    if !L::all(in_range) {
        for i in 0..L::WIDTH {
            let xi = x.get(i);
            if xi.is_nan() || xi.abs() >= SINCOS_LIMIT {
                let (si, ci) = libm::sincos(xi);
                s.set(i, si);
                c.set(i, ci);
            }
        }
    }
    (s, c)
}

/// The minimax polynomials for (sin r, cos r) on |r| ≤ π/4 (within 1 ulp there).
#[inline(always)]
fn kernel<L: Lane>(r: L) -> (L, L) {
    let splat = L::splat;
    let z = r * r;
    let sin_r = r
        + (z * r) * (splat(S1) + z * (splat(S2) + z * (splat(S3) + z * (splat(S4) + z * (splat(S5) + z * splat(S6))))));
    let w = z * z;
    let poly =
        z * (splat(C1) + z * (splat(C2) + z * splat(C3))) + w * w * (splat(C4) + z * (splat(C5) + z * splat(C6)));
    let hz = splat(0.5) * z;
    let one_minus_hz = splat(1.0) - hz;
    let cos_r = one_minus_hz + (((splat(1.0) - one_minus_hz) - hz) + z * poly);
    (sin_r, cos_r)
}

/// (sin x, cos x) for angles that are usually small (per-substep increments): the polynomials
/// alone when every lane has |x| ≤ π/4, else [`sincos`]. Within 2 ulp of libm like [`sincos`].
#[inline(always)]
pub fn sincos_small<L: Lane>(x: L) -> (L, L) {
    if L::all(x.abs().lt(L::splat(core::f64::consts::FRAC_PI_4))) {
        kernel(x)
    } else {
        sincos(x)
    }
}

/// Two lane vectors used as one of twice the width: more independent work per instruction
/// stream (to hide division and sin/cos latency) with the same lane-wise bits.
#[derive(Clone, Copy, Debug)]
pub struct Pair<L>(pub L, pub L);

macro_rules! pair_op {
    ($trait:ident, $method:ident) => {
        impl<L: Lane> $trait for Pair<L> {
            type Output = Pair<L>;
            #[inline(always)]
            fn $method(self, o: Pair<L>) -> Pair<L> {
                Pair(self.0.$method(o.0), self.1.$method(o.1))
            }
        }
    };
}
pair_op!(Add, add);
pair_op!(Sub, sub);
pair_op!(Mul, mul);
pair_op!(Div, div);

impl<L: Lane> Neg for Pair<L> {
    type Output = Pair<L>;
    #[inline(always)]
    fn neg(self) -> Pair<L> {
        Pair(-self.0, -self.1)
    }
}

impl<L: Lane> Lane for Pair<L> {
    type Mask = (L::Mask, L::Mask);
    const WIDTH: usize = 2 * L::WIDTH;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Pair(L::splat(v), L::splat(v))
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        if i < L::WIDTH {
            self.0.get(i)
        } else {
            self.1.get(i - L::WIDTH)
        }
    }
    #[inline(always)]
    fn set(&mut self, i: usize, v: f64) {
        if i < L::WIDTH {
            self.0.set(i, v)
        } else {
            self.1.set(i - L::WIDTH, v)
        }
    }
    #[inline(always)]
    fn from_slice(values: &[f64]) -> Self {
        Pair(L::from_slice(values), L::from_slice(&values[L::WIDTH..]))
    }
    #[inline(always)]
    fn write_to(self, out: &mut [f64]) {
        self.0.write_to(out);
        self.1.write_to(&mut out[L::WIDTH..]);
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        (self.0.lt(o.0), self.1.lt(o.1))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::Mask {
        (self.0.eq(o.0), self.1.eq(o.1))
    }
    #[inline(always)]
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        (L::and(a.0, b.0), L::and(a.1, b.1))
    }
    #[inline(always)]
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        (L::or(a.0, b.0), L::or(a.1, b.1))
    }
    #[inline(always)]
    fn all(m: Self::Mask) -> bool {
        L::all(m.0) & L::all(m.1)
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Pair(L::select(m.0, a.0, b.0), L::select(m.1, a.1, b.1))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Pair(self.0.abs(), self.1.abs())
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Pair(self.0.sqrt(), self.1.sqrt())
    }
}
