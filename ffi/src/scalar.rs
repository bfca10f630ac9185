//! How the values of each scalar cross the ABI (ffi/README.md "Scalars").
//!
//! - f32 worlds: C `float`, the value itself.
//! - Q16.16 worlds: `smolpbd_q16` (`int32_t`), the raw two's-complement
//!   bits (`value = raw / 2^16`), every bit pattern a valid value.
//! - Q32.32 worlds: `smolpbd_q32` (`int64_t`), the raw bits
//!   (`value = raw / 2^32`).
//!
//! Raw bits make every value exact in both directions (a C program can
//! hand the world precisely the numbers the Rust API would, and reads back
//! precisely what the world holds), need no range or rounding rules at the
//! boundary, and are integers a JavaScript wrapper holds exactly (a
//! `number` for Q16, a `BigInt` for Q32). `smolpbd_q16_from_double`,
//! `_to_double` and the arithmetic helpers of `crate::fixed` convert and
//! compute exactly as the core does.
//!
//! `api_f32` is written once against the module `sc` (one of these);
//! `scripts/ffi-gen.py` derives `api_q16` and `api_q32` from it.

use smolpbd::ScalarKind;

/// The raw bits of a Q16.16 value: `value = raw / 65536` (C `smolpbd_q16`).
pub type Q16Bits = i32;
/// The raw bits of a Q32.32 value: `value = raw / 2^32` (C `smolpbd_q32`).
pub type Q32Bits = i64;

/// The f32 boundary: the value itself.
pub(crate) mod f32 {
    /// The world's scalar.
    pub(crate) type R = f32;
    /// Which scalar (the class's).
    pub(crate) const KIND: super::ScalarKind = super::ScalarKind::F32;
    /// C value → world scalar.
    #[inline]
    pub(crate) fn r(x: f32) -> R {
        x
    }
    /// World scalar → C value.
    #[inline]
    pub(crate) fn c(x: R) -> f32 {
        x
    }
}

/// The Q16.16 boundary: raw bits.
#[cfg(feature = "q16")]
pub(crate) mod q16 {
    use super::Q16Bits;
    /// The world's scalar.
    pub(crate) type R = smolpbd::Q16;
    /// Which scalar (the class's).
    pub(crate) const KIND: super::ScalarKind = super::ScalarKind::Q16_16;
    /// C value → world scalar.
    #[inline]
    pub(crate) fn r(x: Q16Bits) -> R {
        R::from_raw(x)
    }
    /// World scalar → C value.
    #[inline]
    pub(crate) fn c(x: R) -> Q16Bits {
        x.to_raw()
    }
}

/// The Q32.32 boundary: raw bits.
#[cfg(feature = "q32")]
pub(crate) mod q32 {
    use super::Q32Bits;
    /// The world's scalar.
    pub(crate) type R = smolpbd::Q32;
    /// Which scalar (the class's).
    pub(crate) const KIND: super::ScalarKind = super::ScalarKind::Q32_32;
    /// C value → world scalar.
    #[inline]
    pub(crate) fn r(x: Q32Bits) -> R {
        R::from_raw(x)
    }
    /// World scalar → C value.
    #[inline]
    pub(crate) fn c(x: R) -> Q32Bits {
        x.to_raw()
    }
}
