//! Fixed-point scalars: [`Q16`] (Q16.16 on `i32`) and [`Q32`] (Q32.32 on
//! `i64`), for FPU-less microcontrollers and lockstep games.
//!
//! Both are a two's-complement integer (`i32` / `i64`) scaled by `2^−16` /
//! `2^−32`, the layout of the `fixed` crate's `I16F16` / `I32F32` (convert
//! with `Q16::from_raw(x.to_bits())` and `I16F16::from_bits(q.to_raw())`),
//! and implement [`Real`], so every world, constraint and scene runs on them
//! unchanged: `World<Q16, …>`, `smolpbd::scenes::run::<Q16>(…)`.
//!
//! ## Range and resolution
//! | scalar | storage | range | resolution (1 lsb) | `√MAX` (squares saturate above) |
//! |--------|---------|-------|--------------------|---------------------------------|
//! | [`Q16`] | `i32` | `[−32768, 32768 − 2⁻¹⁶]` | `2⁻¹⁶ ≈ 1.5·10⁻⁵` | `≈ 181` |
//! | [`Q32`] | `i64` | `[−2³¹, 2³¹ − 2⁻³²]` | `2⁻³² ≈ 2.3·10⁻¹⁰` | `≈ 46341` |
//!
//! ## Every operation is total and saturating
//! Integer overflow panics in debug builds and wraps in release, which would
//! split the two profiles (and a wrap is a teleport). So nothing here uses the
//! plain integer operators on values:
//! - `+ −` are the integers' `saturating_add` / `saturating_sub`;
//! - `× ÷` are computed exactly on the raw bits in the double-width integer
//!   (`i64` / `i128`), rounded to nearest and saturated to `[MIN, MAX]`:
//!   `×` adds ½ lsb before the arithmetic shift, so its ties go toward +∞;
//!   `÷` rounds ties away from zero. Not a truncating product (the `fixed`
//!   crate's `saturating_mul` / `saturating_div` round toward −∞ / toward
//!   zero): the −½ lsb bias of every product made the 5 s Q16 chain
//!   *gain* 17 J (measured; it loses 0.9 J now, like f32). Ties are rare in
//!   a general product (1 in 2¹⁶) but every product by a power of two below
//!   1 has them, so solver code does not multiply accumulated quantities by
//!   `½ⁿ` (see `src/constraint/volume.rs`);
//! - `x / 0` is `MAX` for `x > 0`, `−MAX` for `x < 0` and `0` for `0 / 0`;
//!   `recip(0)` is `MAX`;
//! - unary `−` and `abs` saturate (`−MIN = MAX`);
//! - `sqrt` of a negative number is `0`; it is an integer square root of the
//!   raw bits, rounded to nearest;
//! - [`Real::length3`] squares the raw components into `u64` (Q16) / `u128`
//!   (Q32) before the integer square root, so `|v|` of a 1000 m Q16 vector is
//!   exact to 1 lsb even though `v.length_squared()` saturates above ~181 m;
//! - [`Real::from_ratio`] rounds to nearest (half away from zero) in integer
//!   arithmetic, and `den = 0` gives 0; [`Real::from_int`] saturates;
//! - [`Real::sin_cos`] is integer-only (range reduction by a wide multiply
//!   with `1/2π`, Taylor series in Q2.62), within 1 lsb;
//! - [`Real::from_f64`] (nearest, ties to even, saturating; NaN/inf give 0)
//!   / [`Real::to_f64`] (nearest, ties to even: exact for Q16) exist for host
//!   set-up and rendering only; the solver never converts through floats;
//! - `{}` prints the shortest decimal that reads back as the same value
//!   (nearest), `{:.N}` the value rounded to N decimals (ties to even).
//!
//! ## Which scenes are safe
//! The solver computes lengths through [`Real::length3`], so positions may
//! span the whole range (the default [`crate::WorldConfig::bounds`] is
//! 10 000 m). What limits Q16 is resolution, not range:
//! - particle spacing and rest lengths should be ≥ ~0.05 m (≥ 3000 lsb), so a
//!   1 lsb rounding is < 0.03 % of a link; the canonical scenes (0.1 m links,
//!   0.1 kg particles, 60 Hz × 8 substeps) keep their links within ~10⁻³ m;
//! - the substep `h = dt/substeps` is only 137 lsb at 60 Hz × 8 (1/480 s is
//!   136.5 lsb), 0.35 % long, so Q16 time runs 0.35 % ahead of f32's (the
//!   chain's free end is 8 cm from f32's after 5 s, tests/fixed_trajectory.rs);
//!   `h/2` rounds again, so code that integrates with `h/2` must also
//!   differentiate with it (src/body/mod.rs); and `1/h²` (XPBD compliance)
//!   does not fit: use PBD stiffness with Q16, or Q32;
//! - volumes and squared gradients are cubes and fourth powers of lengths
//!   (a 10 cm tetrahedron's `|∇V|²` is 0.2 lsb): the volume constraint works
//!   in power-of-two scaled units and stores its rest volume in `(⅛ m)³`,
//!   which holds tetrahedra of ~6 mm to 7 m edges in Q16 (resolution 10⁻⁴ of
//!   a 10 cm one, 1.4 % of a 2 cm one; a larger rest volume is refused);
//! - masses and inverse masses within `[1/300, 300]` keep `w` accurate to ~1 %;
//! - `v.length_squared()` saturates above ~181 m/s; the step compares
//!   speeds through `length()` so the speed clamp still works.
//!
//! Q32's resolution (2.3·10⁻¹⁰ m everywhere) is finer than f32's beyond
//! ~2 mm from the origin (f32's step at 1 m is 1.2·10⁻⁷ m), with a range of
//! ±2·10⁹ m and none of the above limits in realistic scenes; it costs 64-bit
//! multiplies with 128-bit intermediates.

mod trig;

use crate::real::{Real, ScalarKind};
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// `round(√n)` (nearest; `isqrt` floors, and `n − s² > s` means
/// `n > (s + ½)² − ¼`, i.e. the root is nearer `s + 1`).
macro_rules! isqrt_round {
    ($n:expr) => {{
        let n = $n;
        let s = n.isqrt();
        if n - s * s > s {
            s + 1
        } else {
            s
        }
    }};
}

/// Bytes enough for `Display`: 20 integer digits, a point and
/// [`MAX_DECIMALS`] decimals.
const DECIMAL_BUF: usize = 24 + MAX_DECIMALS;
/// Most decimals `{:.N}` prints (more print this many; every value is exact
/// within 32).
const MAX_DECIMALS: usize = 64;

/// `(n + ½) >> s`-style division by `2^s`, ties to even.
fn shr_round_even(n: u128, s: u32) -> u128 {
    if s == 0 {
        return n;
    }
    let (q, rem, half) = (n >> s, n & ((1u128 << s) - 1), 1u128 << (s - 1));
    if rem > half || (rem == half && q & 1 == 1) {
        q + 1
    } else {
        q
    }
}

/// `fr / 2^frac` (`fr < 2^frac`, `frac ≤ 32`) to `d ≤ frac` decimals, ties to
/// even: `round(fr · 5^d / 2^(frac − d))`; `10^d` means it rounded up to 1.
fn decimals_of(fr: u64, frac: u32, d: u32) -> u128 {
    shr_round_even(fr as u128 * 5u128.pow(d), frac - d)
}

/// Writes `v` in decimal, at least `width` digits, at `buf[at..]`; the new end.
fn put_digits(buf: &mut [u8], mut at: usize, mut v: u128, width: usize) -> usize {
    let mut tmp = [b'0'; 40];
    let mut n = 0;
    while (v > 0 || n < width) && n < tmp.len() {
        tmp[n] = b'0' + (v % 10) as u8;
        v /= 10;
        n += 1;
    }
    for &c in tmp[..n].iter().rev() {
        if let Some(b) = buf.get_mut(at) {
            *b = c;
            at += 1;
        }
    }
    at
}

/// The decimal text of `|raw| / 2^frac` into `buf`, its length: to
/// `precision` decimals (ties to even) or, without one, the fewest decimals
/// that read back (to nearest) as the same raw value.
fn decimal(raw: i64, frac: u32, precision: Option<usize>, buf: &mut [u8; DECIMAL_BUF]) -> usize {
    let mag = raw.unsigned_abs();
    let (mut int, fr) = (mag >> frac, mag & ((1u64 << frac) - 1));
    let (digits, shown, zeros) = match precision {
        Some(p) => {
            let p = p.min(MAX_DECIMALS);
            let q = (p as u32).min(frac);
            let mut c = decimals_of(fr, frac, q);
            // To no decimals a tie goes to the even integer, not to 0.
            if q == 0 && fr == 1 << (frac - 1) && int & 1 == 1 {
                c = 1;
            }
            if c == 10u128.pow(q) {
                int += 1;
                c = 0;
            }
            (c, q as usize, p - q as usize)
        }
        None => {
            let mut found = (0, 0);
            if fr != 0 {
                for d in 1..=frac {
                    let c = decimals_of(fr, frac, d);
                    // read back: round(c · 2^frac / 10^d) = round(c · 2^(frac−d) / 5^d)
                    let (num, den) = (c << (frac - d), 5u128.pow(d));
                    let back = (2 * num + den) / (2 * den);
                    if c < 10u128.pow(d) && back == fr as u128 {
                        found = (c, d as usize);
                        break;
                    }
                }
            }
            (found.0, found.1, 0)
        }
    };
    let mut at = put_digits(buf, 0, int as u128, 1);
    if shown + zeros > 0 {
        buf[at] = b'.';
        at = put_digits(buf, at + 1, digits, shown);
        for _ in 0..zeros {
            buf[at] = b'0';
            at += 1;
        }
    }
    at
}

macro_rules! fixed_real {
    (
        $(#[$doc:meta])*
        $name:ident, $raw:ty, $uraw:ty, $wide:ty, $uwide:ty,
        frac: $frac:expr, kind: $kind:expr, bytes: $bytes:expr,
        wide_ops: $(#[$wide_inline:meta])+
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
        #[repr(transparent)]
        pub struct $name($raw);

        impl $name {
            /// The value with this raw two's-complement representation
            /// (`value = raw / 2^frac`).
            #[inline]
            #[must_use]
            pub const fn from_raw(raw: $raw) -> Self {
                Self(raw)
            }
            /// The raw two's-complement representation.
            #[inline]
            #[must_use]
            pub const fn to_raw(self) -> $raw {
                self.0
            }
            /// The most negative value (`−MAX − 1 lsb`); only saturation
            /// reaches it.
            pub const MIN: Self = Self(<$raw>::MIN);
            /// Fraction bits.
            pub const FRAC_BITS: u32 = $frac;
        }

        /// `Q16(1.5)`: the value as the nearest `f64` (exact for Q16.16,
        /// and for Q32.32 within ±2²¹), formatted on the host.
        #[cfg(feature = "defmt")]
        impl defmt::Format for $name {
            fn format(&self, f: defmt::Formatter<'_>) {
                // (a literal format string per type: an interned `{=str}`
                // argument would print quoted inside a derived struct)
                if $frac == 16 {
                    defmt::write!(f, "Q16({=f64})", self.to_f64())
                } else {
                    defmt::write!(f, "Q32({=f64})", self.to_f64())
                }
            }
        }

        impl core::fmt::Debug for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "{}({})", stringify!($name), self)
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                let mut buf = [0u8; DECIMAL_BUF];
                let n = decimal(self.0 as i64, $frac, f.precision(), &mut buf);
                // Only ASCII digits and '.' are written. `pad_integral` adds
                // the sign, width and fill (`pad` would cut at the precision).
                f.pad_integral(self.0 >= 0, "", core::str::from_utf8(&buf[..n]).unwrap_or("?"))
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline]
            fn add(self, o: Self) -> Self {
                Self(self.0.saturating_add(o.0))
            }
        }
        impl Sub for $name {
            type Output = Self;
            #[inline]
            fn sub(self, o: Self) -> Self {
                Self(self.0.saturating_sub(o.0))
            }
        }
        impl Mul for $name {
            type Output = Self;
            $(#[$wide_inline])+
            fn mul(self, o: Self) -> Self {
                // The exact product of the raw values fits the wide type;
                // adding half an lsb before the arithmetic shift rounds to
                // nearest (ties toward +∞).
                let p = (self.to_raw() as $wide) * (o.to_raw() as $wide);
                let r = (p + (1 << ($frac - 1))) >> $frac;
                Self::from_raw(r.clamp(<$raw>::MIN as $wide, <$raw>::MAX as $wide) as $raw)
            }
        }
        impl Div for $name {
            type Output = Self;
            /// Saturating; `x / 0` is `±MAX` by the sign of `x`, `0 / 0 = 0`.
            $(#[$wide_inline])+
            fn div(self, o: Self) -> Self {
                if o.0 == 0 {
                    if self.0 > 0 {
                        Self(<$raw>::MAX)
                    } else if self.0 < 0 {
                        Self(-<$raw>::MAX)
                    } else {
                        Self(0)
                    }
                } else {
                    // `(a · 2^f) / b` in the wide type (|a · 2^f| < 2^(2·bits−1)),
                    // rounded to nearest, half away from zero, then saturated.
                    let n = (self.to_raw() as $wide) << $frac;
                    let d = o.to_raw() as $wide;
                    let half = d.abs() / 2;
                    let q = (n + if n < 0 { -half } else { half }) / d;
                    Self::from_raw(q.clamp(<$raw>::MIN as $wide, <$raw>::MAX as $wide) as $raw)
                }
            }
        }
        impl Neg for $name {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self(self.0.saturating_neg())
            }
        }
        impl AddAssign for $name {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl SubAssign for $name {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
        impl MulAssign for $name {
            #[inline]
            fn mul_assign(&mut self, o: Self) {
                *self = *self * o;
            }
        }
        impl DivAssign for $name {
            #[inline]
            fn div_assign(&mut self, o: Self) {
                *self = *self / o;
            }
        }

        impl Real for $name {
            const ZERO: Self = Self(0);
            const ONE: Self = Self(1 << $frac);
            const TWO: Self = Self(2 << $frac);
            const HALF: Self = Self(1 << ($frac - 1));
            const MAX: Self = Self(<$raw>::MAX);
            const EPSILON: Self = Self(1);
            const TINY: Self = Self(1);
            const KIND: ScalarKind = $kind;
            const BYTES: usize = $bytes;

            #[inline]
            fn from_int(i: i32) -> Self {
                let r = (i as i128) << $frac;
                Self::from_raw(r.clamp(<$raw>::MIN as i128, <$raw>::MAX as i128) as $raw)
            }
            #[inline]
            fn from_ratio(num: i32, den: i32) -> Self {
                if den == 0 {
                    return Self::ZERO;
                }
                // Both widened to i128 so that `num << frac` and `den / 2`
                // cannot overflow; rounding is half away from zero.
                let (mut n, mut d) = ((num as i128) << $frac, den as i128);
                if d < 0 {
                    n = -n;
                    d = -d;
                }
                let q = if n >= 0 { (n + d / 2) / d } else { -((-n + d / 2) / d) };
                Self::from_raw(q.clamp(<$raw>::MIN as i128, <$raw>::MAX as i128) as $raw)
            }
            #[inline]
            fn to_f64(self) -> f64 {
                // `as` rounds to nearest, ties to even (exact for i32); the
                // power-of-two scale is exact.
                self.0 as f64 * (1.0 / (1u64 << $frac) as f64)
            }
            #[inline]
            fn from_f64(x: f64) -> Self {
                if x.is_finite() {
                    // The scale is exact (a power of two; a product beyond
                    // f64's range is ±∞ and saturates below). `rint` rounds to
                    // nearest, ties to even; `as` saturates at MIN / MAX.
                    Self(libm::rint(x * (1u64 << $frac) as f64) as $raw)
                } else {
                    Self::ZERO
                }
            }
            /// Integer square root of `raw << frac`, rounded to nearest;
            /// `≤ 0` gives 0.
            $(#[$wide_inline])+
            fn sqrt(self) -> Self {
                let r = self.to_raw();
                if r <= 0 {
                    return Self::ZERO;
                }
                // √(r/2^f) · 2^f = √(r · 2^f); at most √(2^(2f+f−1)) < MAX.
                let s = isqrt_round!((r as $uwide) << $frac);
                Self::from_raw(s as $raw)
            }
            #[inline]
            fn recip(self) -> Self {
                Self::ONE / self
            }
            #[inline]
            fn abs(self) -> Self {
                Self(self.0.saturating_abs())
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                let x_q32 = (self.to_raw() as i64) << (32 - $frac);
                let (s, c) = trig::sin_cos_q62(x_q32);
                (
                    Self::from_raw(trig::round_q62(s, $frac) as $raw),
                    Self::from_raw(trig::round_q62(c, $frac) as $raw),
                )
            }
            #[inline]
            fn is_finite(self) -> bool {
                true
            }
            #[inline]
            fn to_bits(self) -> u64 {
                self.to_raw() as $uraw as u64
            }
            #[inline]
            fn from_bits(bits: u64) -> Option<Self> {
                if bits > <$uraw>::MAX as u64 {
                    None
                } else {
                    Some(Self::from_raw(bits as $uraw as $raw))
                }
            }
            /// `√(x² + y² + z²)` with the squares of the raw values summed in
            /// a type twice as wide (each square `< 2^(2·bits−2)`, the sum of
            /// three `< 2^(2·bits)`), so nothing saturates before the root;
            /// only a result above `MAX` does. `√(Σ raw²)` is already the raw
            /// result: `√(Σ (raw/2^f)²) · 2^f = √(Σ raw²)`.
            $(#[$wide_inline])+
            fn length3(x: Self, y: Self, z: Self) -> Self {
                let sq = |v: Self| {
                    let a = v.to_raw().unsigned_abs() as $uwide;
                    a * a
                };
                let s = isqrt_round!(sq(x) + sq(y) + sq(z));
                Self::from_raw(s.min(<$raw>::MAX as $uwide) as $raw)
            }
        }
    };
}

fixed_real! {
    /// Signed Q16.16 fixed point on `i32` (the layout of `fixed::types::I16F16`):
    /// range ±32768, resolution 2⁻¹⁶ ≈ 1.5·10⁻⁵, every operation saturating
    /// (see the [module docs](self)).
    Q16, i32, u32, i64, u64,
    frac: 16, kind: ScalarKind::Q16_16, bytes: 4,
    wide_ops: #[inline]
}

fixed_real! {
    /// Signed Q32.32 fixed point on `i64` (the layout of `fixed::types::I32F32`):
    /// range ±2³¹, resolution 2⁻³² ≈ 2.3·10⁻¹⁰, every operation saturating
    /// (see the [module docs](self)).
    Q32, i64, u64, i128, u128,
    frac: 32, kind: ScalarKind::Q32_32, bytes: 8,
    // The 128-bit products and quotients are ~40 instructions each on the
    // 32-bit targets; inlined at every use they made Q32.32 most of a
    // firmware or wasm32 image's code, so there they are out of line. On
    // 64-bit targets they are a few instructions and stay inline (out of
    // line they cost the x86_64 chain 29 % more instructions per frame).
    // The same bits either way.
    wide_ops: #[cfg_attr(target_pointer_width = "64", inline)]
              #[cfg_attr(not(target_pointer_width = "64"), inline(never))]
}
