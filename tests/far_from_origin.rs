//! f32 bodies far from the origin (issue 14's correctness bug).
//!
//! A body's per-substep motion can be below half an ulp of its position:
//! at 1000 m an f32 position has a resolution of 6.1e-5 m, and at 16
//! substeps of 1/60 s gravity's first substep moves a body by
//! `g h² = 1.1e-5 m`. If the velocity is taken as `(x − x_prev)/h`, that
//! motion is lost with the position's rounding and the body never falls.
//! The velocity must keep the motion the position could not take (as
//! particles and fixed-point bodies do). Every case here runs at 0, 100
//! and 1000 m from the origin, well inside the default 10 km bounds, at
//! 4, 16 and 64 substeps.

use smolpbd::{BodyDesc, Frame, JointDesc, JointKind, MassProperties, Motor, Quat, Vec3, World, WorldConfig};

/// One body, one joint, no contacts.
type OneBody = World<f32, 0, 0, 0, 1, 1, 1, 0>;

const DISTANCES: [f32; 3] = [0.0, 100.0, 1000.0];
const SUBSTEPS: [u32; 3] = [4, 16, 64];
const G: f64 = 9.81;

fn config(substeps: u32) -> WorldConfig<f32> {
    WorldConfig { substeps, iterations: 1, ..WorldConfig::default() }
}

/// A point at distance `d` from the origin, off every axis (so every
/// coordinate is coarse): `d · (0.6, 0.8, 0)`.
fn far(d: f32) -> Vec3<f32> {
    Vec3::new(0.6 * d, 0.8 * d, 0.0)
}

#[test]
fn free_fall_far_from_the_origin_accelerates_at_g_within_one_percent() {
    // A 1 kg body without a shape falls for 1 s (60 frames). The measured
    // acceleration 2·Δy/t² (and Δv/t) must be within 1 % of g. Symplectic
    // Euler over n substeps falls `g t² (1 + 1/n)/2`: 0.4 % long at 4
    // substeps × 60 frames, inside the tolerance (and corrected for here).
    let mut failures = Vec::new();
    for d in DISTANCES {
        for n in SUBSTEPS {
            let mut w = OneBody::new(config(n));
            let start = far(d);
            let props = MassProperties::sphere(0.1, 1000.0 / (4.0 / 3.0 * core::f32::consts::PI * 1e-3)).unwrap();
            let b = w.add_body(BodyDesc::dynamic(start, props)).unwrap();
            let frames = 60;
            for _ in 0..frames {
                w.step().unwrap();
            }
            let t = f64::from(frames) / 60.0;
            let total = f64::from(frames * n);
            let fall = f64::from(start.y) - f64::from(w.body_position(b).unwrap().y);
            let g_x = 2.0 * fall / (t * t) / (1.0 + 1.0 / total);
            let g_v = -f64::from(w.body_velocity(b).unwrap().y) / t;
            let drift_x = f64::from(w.body_position(b).unwrap().x - start.x).abs();
            println!("{d:>6} m x{n:<2}: g from fall {g_x:.4}, from velocity {g_v:.4}, sideways {drift_x:.1e} m");
            let bad = |g: f64| (g - G).abs() > 0.01 * G;
            if bad(g_x) || bad(g_v) || drift_x > 1e-3 {
                failures.push(format!("{d} m at {n} substeps: g {g_x:.4} / {g_v:.4}, sideways {drift_x:.1e} m"));
            }
        }
    }
    assert!(failures.is_empty(), "free fall off by more than 1 % of g: {failures:#?}");
}

/// A 1 m × 10 cm × 10 cm bar (10 kg) hanging from a hinge about z at its
/// top end, at `pivot`, released `theta0` rad from the vertical. Returns
/// the measured period (s) over `frames` frames: the mean spacing of the
/// downward zero crossings of the swing angle (linear interpolation between
/// frames), or `None` if it crossed fewer than three times.
fn pendulum_period(pivot: Vec3<f32>, substeps: u32, theta0: f32, frames: u32) -> Option<f64> {
    let mut w = OneBody::new(config(substeps));
    let half = Vec3::new(0.05, 0.5, 0.05);
    let q = Quat::from_axis_angle(Vec3::Z, theta0);
    let at = pivot + q.mul_vec3(Vec3::new(0.0, -0.5, 0.0));
    let bar = w.add_body(BodyDesc::cuboid(at, half, 1000.0).unwrap().with_orientation(q)).unwrap();
    let kind = JointKind::Hinge { limits: None, motor: Motor::Off };
    let f1 = Frame::with_axis(pivot, Vec3::Z);
    let f2 = Frame::with_axis(Vec3::new(0.0, 0.5, 0.0), Vec3::Z);
    w.add_joint(JointDesc::new(kind, None, f1, Some(bar), f2)).unwrap();
    let angle = |w: &OneBody| {
        let x = w.body_position(bar).unwrap();
        let (dx, dy) = (f64::from(x.x) - f64::from(pivot.x), f64::from(x.y) - f64::from(pivot.y));
        dx.atan2(-dy)
    };
    let mut crossings = Vec::new();
    let mut prev = angle(&w);
    for k in 1..=frames {
        w.step().unwrap();
        let a = angle(&w);
        if prev > 0.0 && a <= 0.0 {
            crossings.push((f64::from(k) - 1.0 + prev / (prev - a)) / 60.0);
        }
        prev = a;
    }
    let (first, last) = (crossings.first()?, crossings.last()?);
    (crossings.len() >= 3).then(|| (last - first) / (crossings.len() - 1) as f64)
}

#[test]
fn hinge_pendulum_far_from_the_origin_keeps_its_period_within_one_percent() {
    // The compound pendulum's period `2π √(I_p / (m g l))`, with
    // `I_p = m (a² + b²)/12 + m l²` (a = 0.1 m, b = 1 m, l = 0.5 m), times
    // the finite-amplitude factor `1 + θ₀²/16 + 11θ₀⁴/3072` (θ₀ = 0.2 rad):
    // 1.6441 s. Over 8 s (about 4.9 periods) the measured period must be
    // within 1 % of it.
    let (a, b, l) = (0.1f64, 1.0f64, 0.5f64);
    let theta0 = 0.2f64;
    let ip = (a * a + b * b) / 12.0 + l * l;
    let expected = 2.0
        * std::f64::consts::PI
        * (ip / (G * l)).sqrt()
        * (1.0 + theta0.powi(2) / 16.0 + 11.0 * theta0.powi(4) / 3072.0);
    let mut failures = Vec::new();
    for d in DISTANCES {
        for n in SUBSTEPS {
            let period = pendulum_period(far(d), n, theta0 as f32, 480);
            println!("{d:>6} m x{n:<2}: period {period:?} s (expected {expected:.4})");
            match period {
                Some(p) if (p - expected).abs() <= 0.01 * expected => {}
                _ => failures.push(format!("{d} m at {n} substeps: {period:?} s")),
            }
        }
    }
    assert!(failures.is_empty(), "pendulum period off by more than 1 % of {expected:.4} s: {failures:#?}");
}

#[test]
fn torque_free_spin_far_from_the_origin_keeps_its_angular_momentum() {
    // A box (1 × 0.5 × 0.25 m) spun at 5 rad/s about its major axis, no
    // gravity, 10 s: |L| within 0.5 % of its start (the tolerance of the
    // spin tests in tests/rigid.rs). Angular motion does not depend on the
    // position, but the angular velocity must not be re-derived from the
    // rounded orientation every substep (the rounding is relatively larger
    // the smaller the rotation per substep: more substeps).
    let mut failures = Vec::new();
    for d in DISTANCES {
        for n in SUBSTEPS {
            let cfg = WorldConfig { gravity: Vec3::ZERO, ..config(n) };
            let mut w = OneBody::new(cfg);
            let desc = BodyDesc::cuboid(far(d), Vec3::new(0.5, 0.25, 0.125), 1000.0)
                .unwrap()
                .with_angular_velocity(Vec3::new(0.0, 0.0, 5.0));
            let b = w.add_body(desc).unwrap();
            let l0 = w.body_angular_momentum(b).unwrap().length();
            let mut worst = 0.0f32;
            for _ in 0..600 {
                w.step().unwrap();
                worst = worst.max((w.body_angular_momentum(b).unwrap().length() - l0).abs() / l0);
            }
            println!("{d:>6} m x{n:<2}: |ΔL|/|L| {worst:.2e}");
            if worst > 5e-3 {
                failures.push(format!("{d} m at {n} substeps: |ΔL|/|L| {worst:.2e}"));
            }
        }
    }
    assert!(failures.is_empty(), "angular momentum drifted by more than 0.5 %: {failures:#?}");
}
