//! The scalar the whole solver is generic over.
//!
//! Every number the solver touches is an `R: Real`. The solver never writes
//! `as f32`, never calls a platform math function and never compares with a
//! partial order that could see a NaN: constants are built through the trait
//! ([`Real::from_int`], [`Real::from_ratio`]), and `sqrt`, `recip`, `abs`,
//! `min`, `max`, `clamp` go through it too. That is what lets the fixed-point
//! scalar drop in with the same solver code.
//!
//! The `f32` implementation uses the pinned `libm` crate for everything that is
//! not a correctly rounded IEEE-754 operation, so every target gets the same bits.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Which scalar a world runs on: part of the snapshot layout fingerprint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum ScalarKind {
    /// IEEE-754 binary32 with `libm` for sqrt and transcendentals.
    F32 = 1,
    /// Signed Q16.16 fixed point on `i32`, saturating.
    Q16_16 = 2,
    /// Signed Q32.32 fixed point on `i64`, saturating.
    Q32_32 = 3,
}

/// A deterministic real-number type: `f32` through `libm`, or fixed point.
///
/// Implementations must give the same bits for the same inputs on every
/// target, never panic, and never produce NaN from the operations below when
/// their documented preconditions hold (`sqrt` of a negative number returns
/// zero; `recip` of zero returns [`Real::MAX`]).
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Send
    + Sync
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// The largest finite value.
    const MAX: Self;
    /// The smallest positive value that is not lost when added to 1
    /// (machine epsilon for floats, one least significant bit for fixed point).
    const EPSILON: Self;
    /// The smallest magnitude a divisor may have: dividing a value of
    /// ordinary size by anything larger stays finite (`1e-30` for `f32`, one
    /// least significant bit for fixed point).
    const TINY: Self;
    /// Which scalar this is (snapshot fingerprint).
    const KIND: ScalarKind;
    /// Size of the bit pattern in bytes (4 or 8), for hashing and snapshots.
    const BYTES: usize;
    /// A compile-time check that this scalar is bit-exact on the target being
    /// built: [`World::new`](crate::World::new) (which every world goes
    /// through) evaluates it, so a world of a scalar that is not exact there
    /// does not compile. `()` for every scalar on every target except `f32` on
    /// 32-bit x86 without SSE2 (x87), where it is a compile error naming the
    /// fixed-point scalars (see "Targets" in the crate docs and the README).
    const TARGET_CHECK: () = ();

    /// The integer `i`, saturated to the representable range.
    fn from_int(i: i32) -> Self;
    /// `num / den`, correctly rounded for floats, nearest for fixed point.
    /// `den == 0` gives zero.
    fn from_ratio(num: i32, den: i32) -> Self;
    /// Conversion for presentation and tests only (rendering, reports).
    /// The solver never converts through floats.
    fn to_f64(self) -> f64;
    /// Conversion from `f64` for set-up code on the host and tests; rounds to
    /// nearest and saturates. Non-finite input gives zero.
    fn from_f64(x: f64) -> Self;

    /// Square root; a negative (or NaN) argument gives zero.
    fn sqrt(self) -> Self;
    /// `1 / self`; zero gives [`Real::MAX`].
    fn recip(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Sine and cosine (set-up only: axis-angle, initial rotations).
    fn sin_cos(self) -> (Self, Self);
    /// Whether the value is finite (always true for fixed point).
    fn is_finite(self) -> bool;

    /// The canonical bit pattern, zero-extended to 64 bits: `-0.0` is
    /// mapped to `+0.0` so that equal states hash equally.
    fn to_bits(self) -> u64;
    /// The value with this bit pattern (the low [`Real::BYTES`] bytes), or
    /// `None` if it is not a finite value of this scalar.
    fn from_bits(bits: u64) -> Option<Self>;
    /// The exact bit pattern, zero-extended to 64 bits, with the sign of a
    /// zero kept (what a rollback save state stores, so that a load gives
    /// back the very bits that were saved). The default is
    /// [`Real::to_bits`], right for every scalar without a negative zero.
    #[inline]
    fn exact_bits(self) -> u64 {
        self.to_bits()
    }

    /// The smaller of two values (total: the first if equal).
    #[inline]
    #[must_use]
    fn min(self, other: Self) -> Self {
        if other < self {
            other
        } else {
            self
        }
    }
    /// The larger of two values (total: the first if equal).
    #[inline]
    #[must_use]
    fn max(self, other: Self) -> Self {
        if other > self {
            other
        } else {
            self
        }
    }
    /// `self` limited to `[lo, hi]` (`lo` wins if `lo > hi`).
    #[inline]
    #[must_use]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.min(hi).max(lo)
    }
    /// `sqrt(x² + y² + z²)`. Fixed-point scalars override this with wide
    /// intermediates so that the squares cannot saturate.
    #[inline]
    #[must_use]
    fn length3(x: Self, y: Self, z: Self) -> Self {
        (x * x + y * y + z * z).sqrt()
    }
    /// [`Real::length3`] for the solver's hot loops (the distance constraint):
    /// in f32 the plain `sqrt(x² + y² + z²)`, which overflows to ∞ for
    /// components beyond ~1.8·10¹⁹ (the step's non-finite guards handle
    /// that) and loses precision below ~10⁻¹⁹; fixed point: `length3`.
    #[inline]
    #[must_use]
    fn length3_fast(x: Self, y: Self, z: Self) -> Self {
        Self::length3(x, y, z)
    }
    /// `atan2(y, x)` in `(−π, π]`, `0` for `(0, 0)`. Used by joint limits.
    /// The default is a range-reduced odd polynomial (max error about
    /// 1e-5 rad) built from `+ − × ÷` only, so fixed-point scalars get it for
    /// free; `f32` overrides it with `libm::atan2f`.
    #[must_use]
    fn atan2(y: Self, x: Self) -> Self {
        let pi = Self::from_ratio(103_993, 33_102);
        let half_pi = pi * Self::HALF;
        let (ax, ay) = (x.abs(), y.abs());
        if ax == Self::ZERO && ay == Self::ZERO {
            return Self::ZERO;
        }
        // atan(t) for t = min/max ∈ [0, 1]: t (c1 + t² (c3 + t² (c5 + ...))),
        // coefficients of a minimax fit (Abramowitz & Stegun 4.4.49 style).
        let swap = ay > ax;
        let t = if swap { ax / ay } else { ay / ax };
        let t2 = t * t;
        let c = [
            Self::from_ratio(9_998_660, 10_000_000),
            Self::from_ratio(-3_302_995, 10_000_000),
            Self::from_ratio(1_801_410, 10_000_000),
            Self::from_ratio(-851_330, 10_000_000),
            Self::from_ratio(208_351, 10_000_000),
        ];
        let mut p = c[4];
        for k in (0..4).rev() {
            p = p * t2 + c[k];
        }
        let mut a = p * t;
        if swap {
            a = half_pi - a;
        }
        if x < Self::ZERO {
            a = pi - a;
        }
        if y < Self::ZERO {
            -a
        } else {
            a
        }
    }
    /// `x^n` for a small non-negative integer `n` by repeated multiplication.
    #[inline]
    #[must_use]
    fn powi(self, n: u32) -> Self {
        let mut acc = Self::ONE;
        let mut i = 0;
        while i < n {
            acc *= self;
            i += 1;
        }
        acc
    }
}

/// `1 − (1 − k)^(1/n)` for `k ∈ [0, 1]`: the per-pass stiffness that gives an
/// overall stiffness `k` after `n` Gauss-Seidel passes [PBD07 §3.3].
///
/// Computed by bisection with only `*` and comparisons, so it is the same
/// code (and, per scalar, the same bits) on every target. Set-up cost only.
#[must_use]
pub fn per_pass_stiffness<R: Real>(k: R, n: u32) -> R {
    if n <= 1 || k >= R::ONE || k <= R::ZERO {
        return k.clamp(R::ZERO, R::ONE);
    }
    let target = R::ONE - k; // find y in [0,1] with y^n = target
    let mut lo = R::ZERO;
    let mut hi = R::ONE;
    // 40 halvings reach below the resolution of every supported scalar.
    for _ in 0..40 {
        let mid = (lo + hi) * R::HALF;
        if mid.powi(n) > target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (R::ONE - (lo + hi) * R::HALF).clamp(R::ZERO, R::ONE)
}

/// `√x` for `x > 0` (feature `micromath`): micromath's bit-trick estimate
/// (exponent halved in the bit pattern, ~6 % error) refined by three Newton
/// steps `y' = (y + x/y)/2`, each of which squares the relative error
/// (2·10⁻³, 2·10⁻⁶, then f32 rounding: ≤ 2·10⁻⁷ measured, ~3 ulp). Only IEEE `+ × ÷` and integer bit operations, so it is
/// deterministic; but it is not libm's correctly rounded result, so it
/// changes every f32 golden hash. The estimate is a positive normal number
/// for every positive `x`, so `x / y` is finite. The bit trick reads a
/// subnormal's pattern as if it were normal (4× off at 1e-40), so subnormals
/// are scaled by 2²⁴ first and the root by 2⁻¹² after (both exact).
#[cfg(feature = "micromath")]
#[inline]
#[must_use]
pub fn sqrt_micromath(x: f32) -> f32 {
    if x == f32::INFINITY {
        // √∞ = ∞ (a Newton step would form ∞/∞ = NaN; the Jacobi rotation
        // of `principal_axes` takes √(θ² + 1) of an overflowed θ²).
        return x;
    }
    if x < f32::MIN_POSITIVE {
        return sqrt_micromath_normal(x * 16_777_216.0) * (1.0 / 4096.0);
    }
    sqrt_micromath_normal(x)
}

#[cfg(feature = "micromath")]
#[inline]
fn sqrt_micromath_normal(x: f32) -> f32 {
    let y = micromath::F32(x).sqrt().0;
    // Three Newton steps: 6 % → 2·10⁻³ → 2·10⁻⁶ → ~3 ulp. One step (the
    // original) left lengths 0.2 % off, and a quaternion normalised with it
    // missed the 10⁻³ unit test that every restore applies.
    let y = 0.5 * (y + x / y);
    let y = 0.5 * (y + x / y);
    0.5 * (y + x / y)
}

/// 2⁻¹⁰⁰ and 2¹⁰⁰, exact.
const F32_TWO_M100: f32 = f32::from_bits((127 - 100) << 23);
const F32_TWO_100: f32 = f32::from_bits((127 + 100) << 23);

/// `length3` of f32 outside the ordinary range (`s = x² + y² + z²` overflowed,
/// is below 2⁻¹⁰⁰ or is NaN), out of line: NaN gives 0 and `(0, 0, 0)` gives
/// 0 (as `sqrt` does); otherwise the components are scaled by an exact power
/// of two (2⁻¹⁰⁰ for a sum that overflowed, 2¹⁰⁰ for a tiny one), and the
/// length scaled back, limited to `f32::MAX`.
#[inline(never)]
fn f32_length3_outside(x: f32, y: f32, z: f32, s: f32) -> f32 {
    if s.is_nan() || (x == 0.0 && y == 0.0 && z == 0.0) {
        return Real::sqrt(s);
    }
    let (k, back) = if s > 1.0 { (F32_TWO_M100, F32_TWO_100) } else { (F32_TWO_100, F32_TWO_M100) };
    let (x, y, z) = (x * k, y * k, z * k);
    let l = Real::sqrt(x * x + y * y + z * z) * back;
    if l.is_finite() {
        l
    } else {
        f32::MAX
    }
}

/// 32-bit x86 without SSE2: `f32` arithmetic goes through the x87 FPU (extended
/// precision, double rounding), which gives other bits than IEEE single
/// precision everywhere else.
const X87: bool = cfg!(all(target_arch = "x86", not(target_feature = "sse2")));

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const TWO: Self = 2.0;
    const HALF: Self = 0.5;
    const MAX: Self = f32::MAX;
    const EPSILON: Self = f32::EPSILON;
    const TINY: Self = 1e-30;
    const KIND: ScalarKind = ScalarKind::F32;
    const BYTES: usize = 4;
    const TARGET_CHECK: () = assert!(
        !X87,
        "smolpbd: f32 is not bit-exact on x86 without SSE2: the x87 FPU computes in extended precision \
         and rounds twice, so f32 results differ from every other target. Use the fixed-point scalars \
         (smolpbd::Q16 or smolpbd::Q32, integer arithmetic, exact on x87), or build for a target with \
         SSE2 (i686-unknown-linux-gnu, or -C target-feature=+sse2)."
    );

    #[inline]
    fn from_int(i: i32) -> Self {
        i as f32
    }
    #[inline]
    fn from_ratio(num: i32, den: i32) -> Self {
        if den == 0 {
            return 0.0;
        }
        // f64 division of two i32 is exact enough that the final rounding to
        // f32 is correctly rounded in all but astronomically rare double-rounding
        // cases, and it is the same IEEE operation on every target.
        (num as f64 / den as f64) as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline]
    fn from_f64(x: f64) -> Self {
        if x.is_finite() {
            let y = x as f32;
            if y.is_finite() {
                y
            } else if x > 0.0 {
                f32::MAX
            } else {
                f32::MIN
            }
        } else {
            0.0
        }
    }
    #[inline]
    fn sqrt(self) -> Self {
        if self > 0.0 {
            // wasm32 with simd128 (the web/ build): the `f32x4.sqrt` instruction on one lane.
            // It is IEEE-754 correctly rounded, as libm's sqrtf is, so the bits are the same
            // (the goldens check it); libm itself uses wasm's scalar `f32.sqrt` only behind
            // its unstable-intrinsics feature (`core::arch::wasm32::f32_sqrt` is unstable too)
            // and otherwise computes the root in software, which made the cloth (a square root
            // per distance constraint) 3x slower per frame in the browser than natively.
            #[cfg(all(not(feature = "micromath"), target_arch = "wasm32", target_feature = "simd128"))]
            {
                use core::arch::wasm32::{f32x4_extract_lane, f32x4_splat, f32x4_sqrt};
                f32x4_extract_lane::<0>(f32x4_sqrt(f32x4_splat(self)))
            }
            #[cfg(all(not(feature = "micromath"), not(all(target_arch = "wasm32", target_feature = "simd128"))))]
            {
                libm::sqrtf(self)
            }
            #[cfg(feature = "micromath")]
            {
                sqrt_micromath(self)
            }
        } else {
            0.0
        }
    }
    /// `sqrt(x² + y² + z²)` without overflow or underflow of the squares:
    /// where the plain sum of squares is finite and at least 2⁻¹⁰⁰ (every
    /// ordinary vector) it is the plain formula, bit for bit; otherwise the
    /// components are scaled by an exact power of two (2⁻¹⁰⁰ for a sum that
    /// overflowed, 2¹⁰⁰ for a tiny one), and the length scaled back, limited
    /// to `f32::MAX`. Only `+ × √` and comparisons: the same bits everywhere.
    #[inline]
    fn length3_fast(x: Self, y: Self, z: Self) -> Self {
        Real::sqrt(x * x + y * y + z * z)
    }
    #[inline]
    fn length3(x: Self, y: Self, z: Self) -> Self {
        let s = x * x + y * y + z * z;
        // Inline: the ordinary range only (NaN fails both comparisons).
        if (F32_TWO_M100..=f32::MAX).contains(&s) {
            return Real::sqrt(s);
        }
        f32_length3_outside(x, y, z, s)
    }
    #[inline]
    fn recip(self) -> Self {
        if self == 0.0 {
            f32::MAX
        } else {
            1.0 / self
        }
    }
    #[inline]
    fn abs(self) -> Self {
        libm::fabsf(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincosf(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    #[inline]
    fn atan2(y: Self, x: Self) -> Self {
        libm::atan2f(y, x)
    }
    #[inline]
    fn to_bits(self) -> u64 {
        // `+ 0.0` maps -0.0 to +0.0 and leaves every other value unchanged.
        (self + 0.0).to_bits() as u64
    }
    #[inline]
    fn exact_bits(self) -> u64 {
        f32::to_bits(self) as u64
    }
    #[inline]
    fn from_bits(bits: u64) -> Option<Self> {
        let x = f32::from_bits(bits as u32);
        if x.is_finite() {
            Some(x)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f32 `length3` is the plain formula, bit for bit, wherever that does
    /// not overflow or underflow (a pseudo-random sweep over 2^±40), and
    /// within 2 ulp of the f64 length where it would (components near
    /// 1e-23, 1e19 and f32::MAX, whose squares underflow or overflow).
    #[test]
    fn f32_length3_is_plain_in_range_and_scaled_outside() {
        let mut seed = 0x1234_5678u32;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed
        };
        for _ in 0..100_000 {
            let e = (next() % 80) as i32 - 40;
            let c = |u: u32| (u as f32 / u32::MAX as f32 - 0.5) * libm::exp2f(e as f32);
            let (x, y, z) = (c(next()), c(next()), c(next()));
            let plain = Real::sqrt(x * x + y * y + z * z);
            assert_eq!(f32::length3(x, y, z).to_bits(), plain.to_bits(), "({x}, {y}, {z})");
        }
        let f64len = |x: f32, y: f32, z: f32| {
            let (x, y, z) = (x as f64, y as f64, z as f64);
            (x * x + y * y + z * z).sqrt()
        };
        for (x, y, z) in [
            (3e-23f32, 4e-23, 0.0),
            (1e-30, -1e-30, 1e-30),
            (1e-45, 0.0, 0.0),
            (3e19, 4e19, 0.0),
            (-1e19, 1e19, 1e19),
            (0.0, 0.0, -3.402_823_3e38),
            (1.0e38, 1.0e38, 1.0e38),
        ] {
            let (l, want) = (f32::length3(x, y, z) as f64, f64len(x, y, z));
            assert!(
                l.is_finite() && (l - want).abs() <= 2.0 * want * f32::EPSILON as f64 + 1e-45,
                "({x}, {y}, {z}): {l} vs {want}"
            );
        }
        // Longer than f32::MAX: saturates, never ∞.
        assert_eq!(f32::length3(f32::MAX, f32::MAX, f32::MAX), f32::MAX);
        assert_eq!(f32::length3(0.0, 0.0, 0.0).to_bits(), 0.0f32.to_bits());
        assert_eq!(f32::length3(f32::NAN, 0.0, 0.0), 0.0);
    }

    #[test]
    fn sqrt_of_negative_is_zero_and_exact_squares_are_exact() {
        let table: [(f32, f32); 4] = [(4.0, 2.0), (0.0, 0.0), (-1.0, 0.0), (2.25, 1.5)];
        for (x, want) in table {
            assert_eq!(Real::sqrt(x), want, "sqrt({x})");
        }
        // A subnormal input (created on purpose: subnormals must not be flushed).
        let tiny = 1e-40f32;
        assert!(tiny > 0.0 && tiny < f32::MIN_POSITIVE);
        let want = (tiny as f64).sqrt();
        assert!(((Real::sqrt(tiny) as f64) - want).abs() <= want * 1e-7);
    }

    #[test]
    fn signed_zero_is_canonical_in_bits() {
        assert_eq!(Real::to_bits(-0.0f32), Real::to_bits(0.0f32));
        assert_ne!(Real::to_bits(1.0f32), Real::to_bits(-1.0f32));
    }

    #[test]
    fn from_bits_rejects_non_finite() {
        assert_eq!(<f32 as Real>::from_bits(f32::NAN.to_bits() as u64), None);
        assert_eq!(<f32 as Real>::from_bits(f32::INFINITY.to_bits() as u64), None);
        assert_eq!(<f32 as Real>::from_bits(1.5f32.to_bits() as u64), Some(1.5));
    }

    #[test]
    fn per_pass_stiffness_compounds_to_the_requested_stiffness() {
        // (k, n): after n passes the remaining error is (1-k')^n = 1-k.
        let table: [(f32, u32); 5] = [(0.5, 4), (0.1, 10), (0.9, 3), (0.01, 20), (0.999, 8)];
        for (k, n) in table {
            let kp = per_pass_stiffness(k, n);
            let remaining = (1.0 - kp).powi(n as i32);
            assert!((remaining - (1.0 - k)).abs() < 1e-5, "k={k} n={n} k'={kp}");
        }
        assert_eq!(per_pass_stiffness(1.0f32, 7), 1.0);
        assert_eq!(per_pass_stiffness(0.0f32, 7), 0.0);
        assert_eq!(per_pass_stiffness(0.3f32, 1), 0.3);
    }

    /// The generic polynomial `atan2` (what fixed point uses), checked in
    /// f64 so the reference is exact: every octant, axes, and the origin.
    #[test]
    fn generic_atan2_is_within_2e5_rad_everywhere() {
        #[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
        struct D(f64);
        // Exercise the trait's default method through a thin f64 wrapper.
        macro_rules! op {
            ($t:ident, $f:ident, $o:tt) => {
                impl core::ops::$t for D { type Output = D; fn $f(self, b: D) -> D { D(self.0 $o b.0) } }
            };
        }
        op!(Add, add, +);
        op!(Sub, sub, -);
        op!(Mul, mul, *);
        op!(Div, div, /);
        impl core::ops::Neg for D {
            type Output = D;
            fn neg(self) -> D {
                D(-self.0)
            }
        }
        impl core::ops::AddAssign for D {
            fn add_assign(&mut self, b: D) {
                self.0 += b.0
            }
        }
        impl core::ops::SubAssign for D {
            fn sub_assign(&mut self, b: D) {
                self.0 -= b.0
            }
        }
        impl core::ops::MulAssign for D {
            fn mul_assign(&mut self, b: D) {
                self.0 *= b.0
            }
        }
        impl core::ops::DivAssign for D {
            fn div_assign(&mut self, b: D) {
                self.0 /= b.0
            }
        }
        impl Real for D {
            const ZERO: Self = D(0.0);
            const ONE: Self = D(1.0);
            const TWO: Self = D(2.0);
            const HALF: Self = D(0.5);
            const MAX: Self = D(f64::MAX);
            const EPSILON: Self = D(f64::EPSILON);
            const TINY: Self = D(1e-300);
            const KIND: ScalarKind = ScalarKind::F32;
            const BYTES: usize = 8;
            fn from_int(i: i32) -> Self {
                D(i as f64)
            }
            fn from_ratio(n: i32, d: i32) -> Self {
                D(n as f64 / d as f64)
            }
            fn to_f64(self) -> f64 {
                self.0
            }
            fn from_f64(x: f64) -> Self {
                D(x)
            }
            fn sqrt(self) -> Self {
                D(libm::sqrt(self.0.max(0.0)))
            }
            fn recip(self) -> Self {
                D(1.0 / self.0)
            }
            fn abs(self) -> Self {
                D(self.0.abs())
            }
            fn sin_cos(self) -> (Self, Self) {
                (D(libm::sin(self.0)), D(libm::cos(self.0)))
            }
            fn is_finite(self) -> bool {
                self.0.is_finite()
            }
            fn to_bits(self) -> u64 {
                self.0.to_bits()
            }
            fn from_bits(b: u64) -> Option<Self> {
                Some(D(f64::from_bits(b)))
            }
        }
        assert_eq!(D::atan2(D(0.0), D(0.0)), D(0.0));
        for k in 0..720 {
            let a = -core::f64::consts::PI + (k as f64 + 0.5) * core::f64::consts::PI / 360.0;
            for r in [1e-3, 1.0, 1e3] {
                let (y, x) = (r * libm::sin(a), r * libm::cos(a));
                let got = D::atan2(D(y), D(x)).0;
                assert!((got - libm::atan2(y, x)).abs() < 2e-5, "atan2({y}, {x}) = {got}");
            }
        }
        assert!((D::atan2(D(1.0), D(0.0)).0 - core::f64::consts::FRAC_PI_2).abs() < 2e-5);
        assert!((D::atan2(D(0.0), D(-1.0)).0 - core::f64::consts::PI).abs() < 2e-5);
    }

    #[test]
    fn from_ratio_and_division_by_zero() {
        assert_eq!(<f32 as Real>::from_ratio(1, 4), 0.25);
        assert_eq!(<f32 as Real>::from_ratio(-3, 2), -1.5);
        assert_eq!(<f32 as Real>::from_ratio(1, 0), 0.0);
        assert_eq!(Real::recip(0.0f32), f32::MAX);
    }
}
