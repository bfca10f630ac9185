//! Sine and cosine in pure integer arithmetic, for both fixed-point scalars.
//!
//! Set-up only (axis-angle rotations, joint limits), but it must still give
//! the same bits everywhere, so no floats: the angle (raw Q32.32 radians) is
//! reduced to a fraction of a turn by one wide multiplication with `2⁶⁴/2π`,
//! split into a quadrant and a remainder `θ ∈ [−π/4, π/4)`, and `sin θ`,
//! `cos θ` come from their Taylor series evaluated in Q2.62 by Horner's rule.
//! On `|θ| ≤ π/4` the first omitted terms are `θ¹⁵/15! < 2·10⁻¹⁴` and
//! `θ¹⁶/16! < 10⁻¹⁵`, far below one Q32.32 step (2.3·10⁻¹⁰), so the result
//! is within one least significant bit of the correctly rounded value (see
//! the accuracy table in `tests/fixed_scalar.rs`).

/// 1 in Q2.62.
const ONE_Q62: i64 = 1 << 62;
/// `round(2⁶⁴ / 2π)`: radians (Q32.32) to turns (Q64, after a 32-bit shift).
const INV_TWO_PI_Q64: i128 = 0x28be_60db_9391_054a;
/// `round(2π · 2⁶⁰)`.
const TWO_PI_Q60: i128 = 0x6487_ed51_10b4_611a;

/// `a · b` in Q2.62 (both `|a|, |b| ≤ 2`), rounded toward −∞.
#[inline]
fn mul_q62(a: i64, b: i64) -> i64 {
    ((a as i128 * b as i128) >> 62) as i64
}

/// `1 − t (1 − t/dₙ (…)) …` for the Horner divisors `ds`, innermost first:
/// with `t = θ²` this is the bracketed factor of the Taylor series.
#[inline]
fn horner(t: i64, ds: &[i64]) -> i64 {
    let mut acc = ONE_Q62;
    for &d in ds {
        acc = ONE_Q62 - mul_q62(t, acc) / d;
    }
    acc
}

/// `(sin x, cos x)` in Q2.62 for an angle `x` given as raw Q32.32 radians
/// (any value of `i64`: the reduction is exact modulo one turn up to an
/// error of `|x|·2⁻⁹⁷` turns).
pub(crate) fn sin_cos_q62(x_q32: i64) -> (i64, i64) {
    // Turns in Q96; its low 64 integer-and-fraction bits after >> 32 are the
    // fraction of a turn in Q64, i.e. the angle modulo 2π.
    let turns = x_q32 as i128 * INV_TWO_PI_Q64;
    let phase = (turns >> 32) as u64;
    // Nearest quarter turn q, and the remainder r ∈ [−1/8, 1/8) turn (Q64).
    let q = (phase.wrapping_add(1 << 61) >> 62) & 3;
    let r = phase.wrapping_sub(q << 62) as i64;
    // θ = r · 2π / 2⁶⁴ rad, in Q62: r · 2π · 2⁶⁰ / 2⁶².
    let theta = ((r as i128 * TWO_PI_Q60) >> 62) as i64;
    let t = mul_q62(theta, theta);
    // sin θ = θ (1 − θ²/(2·3) (1 − θ²/(4·5) (… (1 − θ²/(12·13))))).
    let s = mul_q62(theta, horner(t, &[156, 110, 72, 42, 20, 6]));
    // cos θ = 1 − θ²/(1·2) (1 − θ²/(3·4) (… (1 − θ²/(13·14)))).
    let c = horner(t, &[182, 132, 90, 56, 30, 12, 2]);
    match q {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// A Q2.62 value rounded to nearest with `62 − frac` fraction bits dropped
/// (`frac` = 16 or 32). `|v| ≤ 1`, so the result always fits.
#[inline]
pub(crate) fn round_q62(v: i64, frac: u32) -> i64 {
    let shift = 62 - frac;
    (v + (1 << (shift - 1))) >> shift
}
