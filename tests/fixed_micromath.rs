//! Accuracy of the `micromath` feature's f32 square root (micromath's
//! estimate + three Newton steps) against f64, as a table of (input, expected,
//! tolerance) and a log-spaced sweep. Speed: `cargo bench --bench scalar
//! --features micromath`.
#![cfg(feature = "micromath")]

use smolpbd::real::sqrt_micromath;
use smolpbd::Real;

/// A Newton step from an estimate with relative error e leaves e²/2; from
/// the estimate's ~6 %: 2·10⁻³, 2·10⁻⁶, then f32 rounding (2⁻²⁴ ≈ 6·10⁻⁸
/// per operation): measured worst 8.9·10⁻⁸ (below), bound 2·10⁻⁷, ~3 ulp.
/// (With one step, as first built, the error was 2·10⁻³ and 20 of the core's
/// unit tests and many integration tests failed: quaternions normalised with
/// it missed the 10⁻³ unit-length check.)
const REL_TOL: f64 = 2e-7;

#[test]
fn micromath_sqrt_is_within_its_stated_relative_error() {
    // (input; expected = f64 √ of the f32 input, tolerance REL_TOL relative).
    // 1e-40 and 1e-45 are subnormal, created on purpose.
    let table: [f32; 12] =
        [1.0, 2.0, 3.0, 0.01, 0.5, 100.0, 12345.678, 1e-40, 1e-45, f32::MIN_POSITIVE, 1e30, f32::MAX];
    for x in table {
        let want = (x as f64).sqrt();
        let got = Real::sqrt(x) as f64;
        assert!(((got - want) / want).abs() <= REL_TOL, "sqrt({x}) = {got}, want {want}");
    }
    assert_eq!(Real::sqrt(0.0f32), 0.0);
    assert_eq!(Real::sqrt(-1.0f32), 0.0);
    assert!(Real::sqrt(f32::MAX).is_finite());
}

#[test]
fn micromath_sqrt_accuracy_sweep() {
    // 2000 inputs log-spaced over [1e-44, 1e38] (subnormals included), plus
    // [1, 4) densely: the estimate's error repeats with every factor 4.
    let mut worst: f64 = 0.0;
    let mut sum = 0.0;
    let mut n = 0;
    for i in 0..2000 {
        let x = 10f64.powf(-44.0 + 82.0 * i as f64 / 1999.0) as f32;
        let e = ((sqrt_micromath(x) as f64 - (x as f64).sqrt()) / (x as f64).sqrt()).abs();
        worst = worst.max(e);
        sum += e;
        n += 1;
    }
    for i in 0..30000 {
        let x = 1.0 + 3.0 * i as f32 / 30000.0;
        let e = ((sqrt_micromath(x) as f64 - (x as f64).sqrt()) / (x as f64).sqrt()).abs();
        worst = worst.max(e);
        sum += e;
        n += 1;
    }
    println!(
        "micromath + 3 Newton steps: worst relative error {worst:.3e}, mean {:.3e} over {n} inputs",
        sum / n as f64
    );
    assert!(worst <= REL_TOL, "worst {worst}");
}
