//! Fixed-point arithmetic for C set-up code: the core's Q16.16 and Q32.32
//! operations on raw bits (`smolpbd_q16`, `smolpbd_q32`), so a C program
//! computes the values of a scene exactly as the Rust API would (the same
//! rounding and saturation: `smolpbd::Q16`'s documentation), and
//! conversions from and to `double` for set-up and display.
//!
//! Every function is total: saturating, `x / 0` is `±MAX` (`0 / 0` is 0),
//! the square root of a negative number is 0, NaN and ±∞ convert to 0.

#[cfg(feature = "q16")]
use crate::scalar::Q16Bits;
#[cfg(feature = "q32")]
use crate::scalar::Q32Bits;
#[cfg(any(feature = "q16", feature = "q32"))]
use smolpbd::Real;
#[cfg(feature = "q16")]
use smolpbd::Q16;
#[cfg(feature = "q32")]
use smolpbd::Q32;

/// Q16.16 `num / den`, rounded to nearest (half away from zero); 0 for `den = 0`.
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_from_ratio(num: i32, den: i32) -> Q16Bits {
    Q16::from_ratio(num, den).to_raw()
}
/// Q16.16 of the integer `i` (saturating).
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_from_int(i: i32) -> Q16Bits {
    Q16::from_int(i).to_raw()
}
/// The Q16.16 value nearest to `x` (ties to even, saturating; NaN and ±∞ give 0).
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_from_double(x: f64) -> Q16Bits {
    Q16::from_f64(x).to_raw()
}
/// The value of the Q16.16 bits `q` as a `double` (exact: `q / 65536`).
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_to_double(q: Q16Bits) -> f64 {
    Q16::from_raw(q).to_f64()
}
/// `a + b`, saturating.
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_add(a: Q16Bits, b: Q16Bits) -> Q16Bits {
    (Q16::from_raw(a) + Q16::from_raw(b)).to_raw()
}
/// `a − b`, saturating.
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_sub(a: Q16Bits, b: Q16Bits) -> Q16Bits {
    (Q16::from_raw(a) - Q16::from_raw(b)).to_raw()
}
/// `a × b`, rounded to nearest (ties toward +∞), saturating.
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_mul(a: Q16Bits, b: Q16Bits) -> Q16Bits {
    (Q16::from_raw(a) * Q16::from_raw(b)).to_raw()
}
/// `a / b`, rounded to nearest (ties away from zero), saturating.
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_div(a: Q16Bits, b: Q16Bits) -> Q16Bits {
    (Q16::from_raw(a) / Q16::from_raw(b)).to_raw()
}
/// `√a`, rounded to nearest; 0 for `a ≤ 0`.
#[cfg(feature = "q16")]
#[no_mangle]
pub extern "C" fn smolpbd_q16_sqrt(a: Q16Bits) -> Q16Bits {
    Q16::from_raw(a).sqrt().to_raw()
}

/// Q32.32 `num / den`, rounded to nearest (half away from zero); 0 for `den = 0`.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_from_ratio(num: i32, den: i32) -> Q32Bits {
    Q32::from_ratio(num, den).to_raw()
}
/// Q32.32 of the integer `i`.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_from_int(i: i32) -> Q32Bits {
    Q32::from_int(i).to_raw()
}
/// The Q32.32 value nearest to `x` (ties to even, saturating; NaN and ±∞ give 0).
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_from_double(x: f64) -> Q32Bits {
    Q32::from_f64(x).to_raw()
}
/// The Q32.32 bits `q` as the nearest `double` (ties to even; exact for
/// `|q / 2^32| < 2^21`).
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_to_double(q: Q32Bits) -> f64 {
    Q32::from_raw(q).to_f64()
}
/// `a + b`, saturating.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_add(a: Q32Bits, b: Q32Bits) -> Q32Bits {
    (Q32::from_raw(a) + Q32::from_raw(b)).to_raw()
}
/// `a − b`, saturating.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_sub(a: Q32Bits, b: Q32Bits) -> Q32Bits {
    (Q32::from_raw(a) - Q32::from_raw(b)).to_raw()
}
/// `a × b`, rounded to nearest (ties toward +∞), saturating.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_mul(a: Q32Bits, b: Q32Bits) -> Q32Bits {
    (Q32::from_raw(a) * Q32::from_raw(b)).to_raw()
}
/// `a / b`, rounded to nearest (ties away from zero), saturating.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_div(a: Q32Bits, b: Q32Bits) -> Q32Bits {
    (Q32::from_raw(a) / Q32::from_raw(b)).to_raw()
}
/// `√a`, rounded to nearest; 0 for `a ≤ 0`.
#[cfg(feature = "q32")]
#[no_mangle]
pub extern "C" fn smolpbd_q32_sqrt(a: Q32Bits) -> Q32Bits {
    Q32::from_raw(a).sqrt().to_raw()
}
