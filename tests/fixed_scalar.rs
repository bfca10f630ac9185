//! The fixed-point scalars against an f64 reference: tables of
//! (input, expected, tolerance), the edges (zero, minimum positive, maximum,
//! negative sqrt, division by zero) and saturation. Every case is checked in
//! debug and in release (`cargo test --test suite fixed_scalar:: [--release]`): an
//! overflow that is not saturated would panic in debug and wrap in release.

use smolpbd::{Real, ScalarKind, Vec3, Q16, Q32};

/// One least significant bit of each scalar.
const LSB16: f64 = 1.0 / 65536.0;
const LSB32: f64 = 1.0 / 4294967296.0;
const MAX16: f64 = 32768.0 - LSB16;
const MAX32: f64 = 2147483648.0 - LSB32;

fn check<R: Real>(what: &str, got: R, want: f64, tol: f64) {
    let g = got.to_f64();
    assert!((g - want).abs() <= tol, "{what}: got {g}, want {want} ± {tol} ({:?})", R::KIND);
}

#[test]
fn constants_and_layout_match_the_documented_formats() {
    // (value, expected, exact)
    let q16: [(Q16, f64); 6] = [
        (Q16::ZERO, 0.0),
        (Q16::ONE, 1.0),
        (Q16::TWO, 2.0),
        (Q16::HALF, 0.5),
        (Q16::MAX, MAX16),
        (Q16::EPSILON, LSB16),
    ];
    for (v, want) in q16 {
        check("Q16 constant", v, want, 0.0);
    }
    let q32: [(Q32, f64); 6] = [
        (Q32::ZERO, 0.0),
        (Q32::ONE, 1.0),
        (Q32::TWO, 2.0),
        (Q32::HALF, 0.5),
        (Q32::MAX, MAX32),
        (Q32::EPSILON, LSB32),
    ];
    for (v, want) in q32 {
        check("Q32 constant", v, want, 0.0);
    }
    assert_eq!(Q16::TINY, Q16::EPSILON);
    assert_eq!(Q32::TINY, Q32::EPSILON);
    assert_eq!((Q16::KIND, Q16::BYTES), (ScalarKind::Q16_16, 4));
    assert_eq!((Q32::KIND, Q32::BYTES), (ScalarKind::Q32_32, 8));
    assert_eq!(core::mem::size_of::<Q16>(), 4);
    assert_eq!(core::mem::size_of::<Q32>(), 8);
    assert!(Q16::MAX.is_finite() && Q16::MIN.is_finite() && Q32::MIN.is_finite());
}

#[test]
fn arithmetic_matches_f64_within_half_an_lsb() {
    // (a, b): a+b, a-b, a*b, a/b are each rounded to nearest, so within ½ lsb
    // of the exact f64 result of the (exactly representable) inputs.
    let table: [(f64, f64); 9] = [
        (1.5, 2.25),
        (-3.75, 0.5),
        (0.1, 0.1),
        (100.0, -0.003),
        (-7.0, -3.0),
        (1.0 / 3.0, 3.0),
        (181.0, 181.0),
        (LSB16, 0.5),
        (12345.678, 0.001),
    ];
    for (a, b) in table {
        let (x, y) = (Q16::from_f64(a), Q16::from_f64(b));
        let (a16, b16) = (x.to_f64(), y.to_f64());
        check("Q16 +", x + y, a16 + b16, 0.0);
        check("Q16 -", x - y, a16 - b16, 0.0);
        check("Q16 *", x * y, (a16 * b16).clamp(-32768.0, MAX16), LSB16 / 2.0);
        check("Q16 /", x / y, (a16 / b16).clamp(-32768.0, MAX16), LSB16 / 2.0);
        let (x, y) = (Q32::from_f64(a), Q32::from_f64(b));
        let (a32, b32) = (x.to_f64(), y.to_f64());
        check("Q32 +", x + y, a32 + b32, 0.0);
        check("Q32 -", x - y, a32 - b32, 0.0);
        // f64 has 53 bits: products of two Q32 values need up to 126, so the
        // reference itself is only good to ~|a·b|·2⁻⁵³.
        let ref_tol = |v: f64| LSB32 / 2.0 + v.abs() * 2e-16;
        check("Q32 *", x * y, a32 * b32, ref_tol(a32 * b32));
        check("Q32 /", x / y, a32 / b32, ref_tol(a32 / b32));
    }
}

#[test]
fn multiplication_is_unbiased_for_either_sign() {
    // Rounding to nearest (not toward −∞) keeps (−a)·b = −(a·b) except at
    // exact ties: the floor-rounding product made a 5 s chain gain ~17 J.
    let table: [(i32, i32); 4] = [(3, 5), (12_345, 777), (65_535, 3), (100_003, 99_991)];
    for (a, b) in table {
        let (x, y) = (Q16::from_raw(a), Q16::from_raw(b));
        let (p, n) = ((x * y).to_raw(), ((-x) * y).to_raw());
        let tie = ((a as i64 * b as i64) & 0xffff) == 0x8000;
        assert!(p == -n || (tie && p == -n + 1), "{a}·{b}: {p} vs {n}");
    }
}

#[test]
fn edges_zero_min_positive_max_and_saturation() {
    let e = Q16::EPSILON;
    // (what, got, expected, tolerance)
    let table: [(&str, Q16, f64, f64); 16] = [
        ("0 + 0", Q16::ZERO + Q16::ZERO, 0.0, 0.0),
        ("lsb + lsb", e + e, 2.0 * LSB16, 0.0),
        ("lsb * lsb underflows to 0", e * e, 0.0, 0.0),
        ("lsb / 2 rounds away from zero", e / Q16::TWO, LSB16, 0.0),
        ("MAX + lsb saturates", Q16::MAX + e, MAX16, 0.0),
        ("MAX + MAX saturates", Q16::MAX + Q16::MAX, MAX16, 0.0),
        ("-MAX - MAX saturates at MIN", -Q16::MAX - Q16::MAX, -32768.0, 0.0),
        ("MAX * 2 saturates", Q16::MAX * Q16::TWO, MAX16, 0.0),
        ("MAX * -2 saturates", Q16::MAX * -Q16::TWO, -32768.0, 0.0),
        ("MAX / lsb saturates", Q16::MAX / e, MAX16, 0.0),
        ("-MIN saturates to MAX", -Q16::MIN, MAX16, 0.0),
        ("|MIN| saturates to MAX", Q16::MIN.abs(), MAX16, 0.0),
        ("1 / 0 = MAX", Q16::ONE / Q16::ZERO, MAX16, 0.0),
        ("-1 / 0 = -MAX", -Q16::ONE / Q16::ZERO, -MAX16, 0.0),
        ("0 / 0 = 0", Q16::ZERO / Q16::ZERO, 0.0, 0.0),
        ("recip(0) = MAX", Q16::ZERO.recip(), MAX16, 0.0),
    ];
    for (what, got, want, tol) in table {
        check(what, got, want, tol);
    }
    let e = Q32::EPSILON;
    let table: [(&str, Q32, f64, f64); 12] = [
        ("lsb * lsb underflows to 0", e * e, 0.0, 0.0),
        ("MAX + lsb saturates", Q32::MAX + e, MAX32, 0.0),
        ("-MAX - MAX saturates at MIN", -Q32::MAX - Q32::MAX, -2147483648.0, 0.0),
        ("MAX * MAX saturates", Q32::MAX * Q32::MAX, MAX32, 0.0),
        ("MAX * -MAX saturates", Q32::MAX * -Q32::MAX, -2147483648.0, 0.0),
        ("MAX / lsb saturates", Q32::MAX / e, MAX32, 0.0),
        ("-MIN saturates to MAX", -Q32::MIN, MAX32, 0.0),
        ("1 / 0 = MAX", Q32::ONE / Q32::ZERO, MAX32, 0.0),
        ("-1 / 0 = -MAX", -Q32::ONE / Q32::ZERO, -MAX32, 0.0),
        ("0 / 0 = 0", Q32::ZERO / Q32::ZERO, 0.0, 0.0),
        ("recip(0) = MAX", Q32::ZERO.recip(), MAX32, 0.0),
        ("recip(lsb) saturates", e.recip(), MAX32, 0.0),
    ];
    for (what, got, want, tol) in table {
        check(what, got, want, tol);
    }
    // Assign operators take the same saturating paths.
    let mut x = Q16::MAX;
    x += Q16::ONE;
    x *= Q16::TWO;
    assert_eq!(x, Q16::MAX);
    x /= Q16::ZERO;
    assert_eq!(x, Q16::MAX);
    x -= Q16::MAX;
    x -= Q16::MAX;
    assert_eq!(x, -Q16::MAX);
}

#[test]
fn sqrt_is_rounded_to_nearest_and_zero_for_negatives() {
    // (input, expected √, tolerance): ½ lsb of rounding.
    let table: [f64; 11] = [0.0, LSB16, 2.0 * LSB16, 0.01, 0.5, 1.0, 2.0, 3.0, 100.0, 12345.6789, MAX16];
    for x in table {
        let q = Q16::from_f64(x);
        check("Q16 sqrt", q.sqrt(), q.to_f64().sqrt(), LSB16 / 2.0);
        let q = Q32::from_f64(x);
        check("Q32 sqrt", q.sqrt(), q.to_f64().sqrt(), LSB32 / 2.0 + q.to_f64().sqrt() * 2e-16);
    }
    let q32max = Q32::MAX.sqrt().to_f64();
    assert!((q32max - MAX32.sqrt()).abs() <= LSB32, "√MAX = {q32max}");
    // Exact squares are exact.
    let exact: [(f64, f64); 4] = [(4.0, 2.0), (2.25, 1.5), (0.0625, 0.25), (10000.0, 100.0)];
    for (x, want) in exact {
        check("Q16 exact sqrt", Q16::from_f64(x).sqrt(), want, 0.0);
        check("Q32 exact sqrt", Q32::from_f64(x).sqrt(), want, 0.0);
    }
    for x in [-LSB16, -1.0, -32768.0] {
        assert_eq!(Q16::from_f64(x).sqrt(), Q16::ZERO, "sqrt({x})");
        assert_eq!(Q32::from_f64(x).sqrt(), Q32::ZERO, "sqrt({x})");
    }
    assert_eq!(Q16::MIN.sqrt(), Q16::ZERO);
}

#[test]
fn length3_does_not_saturate_far_beyond_the_square_limit() {
    // (x, y, z) in m; |v| within 1 lsb although |v|² > MAX for most rows.
    let table: [(f64, f64, f64); 7] = [
        (3.0, 4.0, 12.0),
        (0.0, 0.0, 0.0),
        (1000.0, 0.0, 0.0),
        (600.0, -800.0, 0.0),
        (577.35, 577.35, -577.35),
        (20000.0, 20000.0, 0.0),
        (LSB16, LSB16, LSB16),
    ];
    for (x, y, z) in table {
        let v = Vec3::new(Q16::from_f64(x), Q16::from_f64(y), Q16::from_f64(z));
        let want = (v.x.to_f64().powi(2) + v.y.to_f64().powi(2) + v.z.to_f64().powi(2)).sqrt();
        check("Q16 length", v.length(), want, LSB16);
        let v = Vec3::new(Q32::from_f64(x), Q32::from_f64(y), Q32::from_f64(z));
        let want = (v.x.to_f64().powi(2) + v.y.to_f64().powi(2) + v.z.to_f64().powi(2)).sqrt();
        check("Q32 length", v.length(), want, LSB32 + want * 2e-16);
    }
    // The naive square does saturate (which is why length3 is wide), and a
    // result beyond MAX saturates instead of wrapping.
    let big = Vec3::new(Q16::from_int(1000), Q16::ZERO, Q16::ZERO);
    assert_eq!(big.length_squared(), Q16::MAX);
    let huge = Vec3::splat(Q16::MAX);
    assert_eq!(huge.length(), Q16::MAX);
    let huge = Vec3::splat(Q32::MAX);
    assert_eq!(huge.length(), Q32::MAX);
    // Normalising a long vector gives a unit vector.
    let n = Vec3::new(Q16::from_int(3000), Q16::from_int(-4000), Q16::ZERO).normalize();
    check("Q16 |normalize|", n.length(), 1.0, 4.0 * LSB16);
}

#[test]
fn from_ratio_rounds_to_nearest_and_from_int_saturates() {
    // (num, den, expected); tolerance ½ lsb.
    let table: [(i32, i32, f64); 9] = [
        (1, 3, 1.0 / 3.0),
        (-1, 3, -1.0 / 3.0),
        (2, -3, -2.0 / 3.0),
        (-981, 100, -9.81),
        (1, 60, 1.0 / 60.0),
        (1, 1_000_000, 1e-6),
        (1, 131_072, LSB16 / 2.0),
        (i32::MAX, 1, i32::MAX as f64),
        (i32::MIN, -1, -(i32::MIN as f64)),
    ];
    for (n, d, want) in table {
        check("Q16 from_ratio", Q16::from_ratio(n, d), want.clamp(-32768.0, MAX16), LSB16 / 2.0);
        check("Q32 from_ratio", Q32::from_ratio(n, d), want.clamp(-2147483648.0, MAX32), LSB32 / 2.0);
    }
    // Ties go away from zero; den = 0 gives zero.
    assert_eq!(Q16::from_ratio(1, 131_072).to_raw(), 1);
    assert_eq!(Q16::from_ratio(-1, 131_072).to_raw(), -1);
    assert_eq!(Q16::from_ratio(5, 0), Q16::ZERO);
    assert_eq!(Q32::from_ratio(5, 0), Q32::ZERO);
    // (i, expected)
    let ints: [(i32, f64); 5] = [(0, 0.0), (-7, -7.0), (32767, 32767.0), (32768, MAX16), (i32::MIN, -32768.0)];
    for (i, want) in ints {
        check("Q16 from_int", Q16::from_int(i), want, 0.0);
    }
    check("Q32 from_int", Q32::from_int(i32::MIN), i32::MIN as f64, 0.0);
    check("Q32 from_int", Q32::from_int(i32::MAX), i32::MAX as f64, 0.0);
}

#[test]
fn f64_conversions_round_saturate_and_reject_non_finite() {
    // (input, expected)
    let table: [(f64, f64); 6] = [
        (0.1, 6554.0 * LSB16),
        (-0.1, -6554.0 * LSB16),
        (1e9, MAX16),
        (-1e9, -32768.0),
        (f64::NAN, 0.0),
        (f64::INFINITY, 0.0),
    ];
    for (x, want) in table {
        check("Q16 from_f64", Q16::from_f64(x), want, 0.0);
    }
    check("Q32 from_f64", Q32::from_f64(1e300), MAX32, 0.0);
    check("Q32 from_f64", Q32::from_f64(f64::NEG_INFINITY), 0.0, 0.0);
    check("Q32 from_f64", Q32::from_f64(-2.5), -2.5, 0.0);
}

/// `from_f64` rounds to nearest with ties to even (in lsb), saturates at
/// both ends, and flushes what is below half an lsb (subnormals included) to
/// zero; `to_f64` is exact for Q16 and rounds Q32's 64-bit raw value to
/// nearest, ties to even.
#[test]
fn f64_conversions_round_ties_to_even_in_lsb() {
    // (input in lsb, expected raw)
    let ties: [(f64, i64); 8] =
        [(0.5, 0), (1.5, 2), (2.5, 2), (-0.5, 0), (-1.5, -2), (-2.5, -2), (0.5000001, 1), (-0.4999999, 0)];
    for (x, raw) in ties {
        assert_eq!(Q16::from_f64(x * LSB16).to_raw() as i64, raw, "Q16 {x} lsb");
        assert_eq!(Q32::from_f64(x * LSB32).to_raw(), raw, "Q32 {x} lsb");
    }
    assert_eq!(Q16::from_f64(5e-324).to_raw(), 0);
    assert_eq!(Q32::from_f64(-5e-324).to_raw(), 0);
    assert_eq!(Q16::from_f64(32768.0), Q16::MAX);
    assert_eq!(Q16::from_f64(-32768.0).to_raw(), i32::MIN);
    assert_eq!(Q16::from_f64(-40000.0).to_raw(), i32::MIN);
    assert_eq!(Q32::from_f64(f64::MAX), Q32::MAX);
    assert_eq!(Q32::from_f64(f64::MIN).to_raw(), i64::MIN);
    // Q16: every raw value is exact in f64.
    for raw in [i32::MIN, -65537, -1, 0, 1, 65535, i32::MAX] {
        assert_eq!(Q16::from_raw(raw).to_f64(), raw as f64 / 65536.0);
        assert_eq!(Q16::from_f64(Q16::from_raw(raw).to_f64()).to_raw(), raw);
    }
    // Q32: at 2⁵⁴ lsb f64's ulp is 4 lsb, so 2⁵⁴ + 1 lsb rounds down and
    // 2⁵⁴ + 3 lsb up to the next f64.
    let base = 1i64 << 54;
    assert_eq!(Q32::from_raw(base + 1).to_f64(), base as f64 / 4294967296.0);
    assert_eq!(Q32::from_raw(base + 3).to_f64(), (base + 4) as f64 / 4294967296.0);
}

/// The exact rational value of a printed decimal, read back to the nearest
/// raw value of a scalar with `frac` fraction bits (integer arithmetic only).
fn read_back(text: &str, frac: u32) -> i128 {
    let (neg, body) = match text.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, text),
    };
    let (int, dec) = body.split_once('.').unwrap_or((body, ""));
    let int: i128 = int.parse().expect("integer part");
    let digits: i128 = if dec.is_empty() { 0 } else { dec.parse().expect("decimals") };
    let den = 10i128.pow(dec.len() as u32);
    // round((int + digits/den) · 2^frac), halves up (no decimal is a tie: den is 2^d·5^d)
    let num = (int * den + digits) << frac;
    let raw = (2 * num + den) / (2 * den);
    if neg {
        -raw
    } else {
        raw
    }
}

/// `{}` prints the fewest decimals that read back (to nearest) as the same
/// value; `{:.N}` the value rounded to N decimals, ties to even, as Rust
/// prints the (exact) f64 of a Q16 value; width and fill apply to the whole
/// number, sign included.
#[test]
fn display_is_the_shortest_decimal_that_reads_back_and_precision_rounds() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for i in 0..20_000u32 {
        let r = next();
        let q16 = Q16::from_raw((r as i32) >> (i % 32));
        let q32 = Q32::from_raw((r as i64) >> (i % 64));
        let values: [(&dyn std::fmt::Display, u32, i128); 2] =
            [(&q16, 16, q16.to_raw() as i128), (&q32, 32, q32.to_raw() as i128)];
        for (value, frac, raw) in values {
            let text = value.to_string();
            assert_eq!(read_back(&text, frac), raw, "{text} does not read back");
            // one decimal fewer (rounded to nearest) no longer does
            if let Some((_, dec)) = text.split_once('.') {
                let shorter = format!("{:.*}", dec.len() - 1, value);
                assert_ne!(read_back(&shorter, frac), raw, "{text}: {shorter} reads back too");
            }
        }
        let p = (i % 12) as usize;
        assert_eq!(format!("{q16:.p$}"), format!("{:.p$}", q16.to_f64()), "Q16 raw {}", q16.to_raw());
    }
    assert_eq!(Q16::ONE.to_string(), "1");
    assert_eq!(Q16::from_raw(-98304).to_string(), "-1.5");
    assert_eq!(Q16::EPSILON.to_string(), "0.00002");
    assert_eq!(Q16::MAX.to_string(), "32767.99998");
    assert_eq!(Q16::MIN.to_string(), "-32768");
    assert_eq!(Q32::MIN.to_string(), "-2147483648");
    assert_eq!(Q32::MAX.to_string(), "2147483647.9999999998");
    assert_eq!(format!("{:.2}", Q16::from_raw(-65535)), "-1.00");
    assert_eq!(format!("{:.0}", Q16::HALF), "0");
    assert_eq!(format!("{:.0}", Q16::from_raw(3 << 15)), "2");
    assert_eq!(format!("{:>7}|{:<6}|{:+}", Q16::from_raw(-98304), Q16::HALF, Q16::ONE), "   -1.5|0.5   |+1");
    assert_eq!(format!("{:08.3}", Q16::from_raw(-98304)), "-001.500");
    assert_eq!(format!("{:?}", Q32::ONE), "Q32(1)");
    // more decimals than the buffer holds print 64
    assert_eq!(format!("{:.70}", Q16::HALF), format!("0.5{}", "0".repeat(63)));
}

#[test]
fn bits_round_trip_and_q16_rejects_patterns_wider_than_32_bits() {
    for raw in [0, 1, -1, i32::MAX, i32::MIN, 65536] {
        let q = Q16::from_raw(raw);
        assert_eq!(q.to_bits(), raw as u32 as u64, "zero-extended");
        assert_eq!(Q16::from_bits(q.to_bits()), Some(q));
    }
    assert_eq!(Q16::from_bits(1 << 32), None);
    assert_eq!(Q16::from_bits(u64::MAX), None);
    for raw in [0, 1, -1, i64::MAX, i64::MIN] {
        let q = Q32::from_raw(raw);
        assert_eq!(q.to_bits(), raw as u64);
        assert_eq!(Q32::from_bits(q.to_bits()), Some(q));
    }
}

#[test]
fn sin_cos_accuracy_table() {
    // (angle rad): the reference is f64 sin/cos of the angle *as quantised*,
    // so the only error is the scalar's: ≤ 1 lsb (round-to-nearest of a
    // result whose series error is < 10⁻¹³).
    let angles: [f64; 16] = [
        0.0,
        LSB16,
        0.5,
        core::f64::consts::FRAC_PI_4,
        1.0,
        core::f64::consts::FRAC_PI_2,
        2.0,
        core::f64::consts::PI,
        -core::f64::consts::PI,
        -1.0,
        4.0,
        -5.5,
        100.0,
        1000.0,
        -12345.678,
        32767.0,
    ];
    let mut worst16: f64 = 0.0;
    let mut worst32: f64 = 0.0;
    println!("angle        Q16 sin err (lsb)  cos err   Q32 sin err (lsb)  cos err");
    for a in angles {
        let q = Q16::from_f64(a);
        let (s, c) = q.sin_cos();
        let x = q.to_f64();
        let (es, ec) = ((s.to_f64() - x.sin()).abs() / LSB16, (c.to_f64() - x.cos()).abs() / LSB16);
        let q = Q32::from_f64(a);
        let (s, c) = q.sin_cos();
        let x = q.to_f64();
        // f64's own sin of a large argument is good to ~1e-16 relative.
        let (fs, fc) = ((s.to_f64() - x.sin()).abs() / LSB32, (c.to_f64() - x.cos()).abs() / LSB32);
        println!("{a:12.4} {es:10.3} {ec:14.3} {fs:14.3} {fc:14.3}");
        assert!(es <= 1.0 && ec <= 1.0, "Q16 sin_cos({a}): {es} {ec} lsb");
        assert!(fs <= 1.0 && fc <= 1.0, "Q32 sin_cos({a}): {fs} {fc} lsb");
        worst16 = worst16.max(es).max(ec);
        worst32 = worst32.max(fs).max(fc);
    }
    // A dense sweep over [−2π, 2π] (1 mrad steps... 12 566 angles).
    for i in -6283..=6283 {
        let a = i as f64 * 1e-3;
        let q = Q16::from_f64(a);
        let (s, c) = q.sin_cos();
        let x = q.to_f64();
        worst16 = worst16.max((s.to_f64() - x.sin()).abs() / LSB16).max((c.to_f64() - x.cos()).abs() / LSB16);
        let q = Q32::from_f64(a);
        let (s, c) = q.sin_cos();
        let x = q.to_f64();
        worst32 = worst32.max((s.to_f64() - x.sin()).abs() / LSB32).max((c.to_f64() - x.cos()).abs() / LSB32);
    }
    println!("worst over table and sweep: Q16 {worst16:.3} lsb, Q32 {worst32:.3} lsb");
    assert!(worst16 <= 1.0 && worst32 <= 1.0);
    // sin² + cos² stays 1 within 2 lsb (each factor within 1 lsb).
    let (s, c) = Q16::from_f64(0.7).sin_cos();
    check("Q16 sin²+cos²", s * s + c * c, 1.0, 3.0 * LSB16);
}
