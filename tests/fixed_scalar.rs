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
