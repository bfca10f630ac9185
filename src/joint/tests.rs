//! Joint tests on bare body storage with a miniature PBD loop (the same
//! stages as the world step: integrate, project, velocities, velocity pass).

use super::hinge::Motor;
use super::*;
use crate::body::{BodyDesc, BodyStore, MassProperties};
use crate::constraint::DistanceKind;

type Bs<'a> = Bodies<'a, f32, crate::store::Grow>;
type Store = BodyStore<f32, 32>;
const G: Vec3<f32> = Vec3 { x: 0.0, y: -9.81, z: 0.0 };

fn run(bodies: &mut Bs<'_>, joints: &mut [Joint<f32>], frames: usize, substeps: usize) -> u32 {
    run_g(bodies, joints, frames, substeps, G)
}

fn run_g(bodies: &mut Bs<'_>, joints: &mut [Joint<f32>], frames: usize, substeps: usize, g: Vec3<f32>) -> u32 {
    let h = 1.0 / 60.0 / substeps as f32;
    let mut bad = 0;
    let config = crate::config::WorldConfig { gravity: g, ..crate::config::WorldConfig::default() };
    let mut stats = crate::stats::StepStats::default();
    for _ in 0..frames * substeps {
        bodies.unique().refresh_active(config.bounds);
        bodies.unique().integrate(h, &config, 1, &mut stats);
        bodies.unique().begin_solve();
        for j in joints.iter_mut() {
            j.reset_lambda();
            bad += j.project(&mut bodies.unique(), &mut [], &[], 1.0 / (h * h));
        }
        bodies.unique().update_velocities(h, 1.0 / h, &config, &mut stats);
        for j in joints.iter_mut() {
            j.velocity(&mut bodies.unique(), h);
        }
    }
    bad
}

fn rod(bodies: &mut Bs<'_>, center: Vec3<f32>, mass_scale: f32) -> u32 {
    // A 0.5 m rod along x (box 0.25 × 0.02 × 0.02 half extents).
    let props = MassProperties::cuboid(Vec3::new(0.25, 0.02, 0.02), 500.0 * mass_scale).unwrap();
    bodies.insert(&BodyDesc::dynamic(center, props)).unwrap().0
}

#[test]
fn ball_joint_chain_keeps_its_links_attached() {
    // 10 rods hanging from the world at 45°; joint error < 1% of the link
    // length (0.5 m → 5 mm) after 3 s of swinging.
    let mut store = Store::new();
    let mut b = store.grow();
    let mut joints = heapless::Vec::<Joint<f32>, 16>::new();
    let dir = Vec3::new(1.0, -1.0, 0.0).normalize();
    let q = Quat::from_axis_angle(Vec3::Z, -core::f32::consts::FRAC_PI_4);
    let mut prev = WORLD;
    for i in 0..10 {
        let c = dir * (0.25 + 0.5 * i as f32);
        let idx = rod(&mut b, c, 1.0);
        b.q[idx as usize] = q;
        let f2 = Frame::at(Vec3::new(-0.25, 0.0, 0.0));
        let f1 = if prev == WORLD { Frame::at(Vec3::ZERO) } else { Frame::at(Vec3::new(0.25, 0.0, 0.0)) };
        let j = Ball::new(prev, idx, f1, f2, Stiffness::RIGID, 8).unwrap();
        joints.push(Joint::Ball(j)).unwrap();
        prev = idx;
    }
    let bad = run(&mut b, &mut joints, 180, 16);
    assert_eq!(bad, 0);
    for j in &joints {
        let (a, c) = j.base().unwrap().poses(&b);
        assert!((a.p - c.p).length() < 0.005, "joint error {}", (a.p - c.p).length());
    }
    assert!(b.x.iter().all(|x| x.is_finite()));
}

#[test]
fn hinge_keeps_its_axis_and_respects_its_limits() {
    // A rod on a hinge about z at the world origin, with limits ±0.5 rad,
    // released horizontally: it falls and must stop at −0.5 rad (tolerance
    // 0.02 rad), with the axis misaligned by < 1e-3 rad.
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::new(0.25, 0.0, 0.0), 1.0);
    let f1 = Frame::with_axis(Vec3::ZERO, Vec3::Z);
    let f2 = Frame::with_axis(Vec3::new(-0.25, 0.0, 0.0), Vec3::Z);
    let mut h = Hinge::new(WORLD, idx, f1, f2, Stiffness::RIGID, 8).unwrap();
    h.set_limits(Some((-0.5, 0.5))).unwrap();
    let mut joints = [Joint::Hinge(h)];
    let mut worst_angle = 0.0f32;
    let mut worst_axis = 0.0f32;
    for _ in 0..120 {
        run(&mut b, &mut joints, 1, 8);
        let Joint::Hinge(h) = &joints[0] else { unreachable!() };
        worst_angle = worst_angle.min(h.angle(&b));
        let (a, c) = h.base.poses(&b);
        worst_axis = worst_axis.max(a.axis(0).cross(c.axis(0)).length());
    }
    assert!(worst_angle > -0.52, "limit exceeded: {worst_angle}");
    let Joint::Hinge(h) = &joints[0] else { unreachable!() };
    assert!((h.angle(&b) + 0.5).abs() < 0.02, "rests at {}", h.angle(&b));
    assert!(worst_axis < 1e-3, "axis misaligned by {worst_axis}");
}

#[test]
fn hinge_angle_motor_reaches_and_holds_its_target() {
    // A soft drive (k = 0.2) about a vertical axis without gravity, with
    // joint damping: within 0.01 rad of the 1.0 rad target after 2.5 s.
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::new(0.25, 0.0, 0.0), 1.0);
    let f1 = Frame::with_axis(Vec3::ZERO, Vec3::Y);
    let f2 = Frame::with_axis(Vec3::new(-0.25, 0.0, 0.0), Vec3::Y);
    let mut h = Hinge::new(WORLD, idx, f1, f2, Stiffness::RIGID, 8).unwrap();
    h.set_motor(Motor::Angle { target: 1.0, stiffness: Stiffness::Pbd(0.2) }, 8).unwrap();
    // A soft position drive is a spring; the joint's angular damping settles it.
    h.base.damping = (0.0, 5.0);
    let mut joints = [Joint::Hinge(h)];
    run_g(&mut b, &mut joints, 150, 8, Vec3::ZERO);
    let Joint::Hinge(h) = &joints[0] else { unreachable!() };
    assert!((h.angle(&b) - 1.0).abs() < 0.01, "angle {}", h.angle(&b));
}

#[test]
fn rigid_hinge_motor_holds_a_horizontal_arm_against_gravity() {
    // A horizontal hinge (axis z) driven to 0.5 rad by a rigid drive holds
    // the arm there under gravity within 0.01 rad.
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::new(0.25, 0.0, 0.0), 1.0);
    let f1 = Frame::with_axis(Vec3::ZERO, Vec3::Z);
    let f2 = Frame::with_axis(Vec3::new(-0.25, 0.0, 0.0), Vec3::Z);
    let mut h = Hinge::new(WORLD, idx, f1, f2, Stiffness::RIGID, 16).unwrap();
    h.set_motor(Motor::Angle { target: 0.5, stiffness: Stiffness::RIGID }, 16).unwrap();
    let mut joints = [Joint::Hinge(h)];
    run(&mut b, &mut joints, 120, 16);
    let Joint::Hinge(h) = &joints[0] else { unreachable!() };
    assert!((h.angle(&b) - 0.5).abs() < 0.01, "angle {}", h.angle(&b));
}

#[test]
fn hinge_velocity_motor_reaches_its_speed() {
    // Vertical axis, target 2 rad/s, ample torque: within 1% after 1 s.
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::new(0.25, 0.0, 0.0), 1.0);
    let f1 = Frame::with_axis(Vec3::ZERO, Vec3::Y);
    let f2 = Frame::with_axis(Vec3::new(-0.25, 0.0, 0.0), Vec3::Y);
    let mut h = Hinge::new(WORLD, idx, f1, f2, Stiffness::RIGID, 8).unwrap();
    h.set_motor(Motor::Velocity { speed: 2.0, max_torque: 100.0 }, 8).unwrap();
    let mut joints = [Joint::Hinge(h)];
    run(&mut b, &mut joints, 60, 8);
    let wy = b.omega[idx as usize].y;
    // Body 2 relative to world, about +y: rel = ω₂·n.
    assert!((wy - 2.0).abs() < 0.02, "ω = {wy}");
}

#[test]
fn fixed_joint_holds_a_cantilever() {
    // A rod welded to the world at its end: the tip sags < 2 mm.
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::new(0.25, 0.0, 0.0), 1.0);
    let j = Fixed::new(WORLD, idx, Frame::at(Vec3::ZERO), Frame::at(Vec3::new(-0.25, 0.0, 0.0)), Stiffness::RIGID, 8)
        .unwrap();
    let mut joints = [Joint::Fixed(j)];
    run(&mut b, &mut joints, 120, 8);
    let tip = b.x[0] + b.q[0].mul_vec3(Vec3::new(0.25, 0.0, 0.0));
    assert!((tip - Vec3::new(0.5, 0.0, 0.0)).length() < 0.002, "tip at {tip:?}");
}

#[test]
fn prismatic_slides_along_its_axis_within_limits() {
    // A block on a vertical slider (axis −y from the world anchor) falls
    // until the limit s ∈ [0, 0.3] m stops it; the perpendicular offset stays
    // below 1 mm and the orientation is locked.
    let mut store = Store::new();
    let mut b = store.grow();
    let props = MassProperties::cuboid(Vec3::splat(0.05), 1000.0).unwrap();
    let idx =
        b.insert(&BodyDesc::dynamic(Vec3::ZERO, props).with_angular_velocity(Vec3::new(0.0, 0.0, 3.0))).unwrap().0;
    let f1 = Frame::with_axis(Vec3::ZERO, -Vec3::Y);
    let f2 = Frame::with_axis(Vec3::ZERO, -Vec3::Y);
    let mut p = Prismatic::new(WORLD, idx, f1, f2, Stiffness::RIGID, 8).unwrap();
    p.set_limits(Some((0.0, 0.3))).unwrap();
    let mut joints = [Joint::Prismatic(p)];
    run(&mut b, &mut joints, 90, 8);
    let Joint::Prismatic(p) = &joints[0] else { unreachable!() };
    let s = p.position(&b);
    assert!((s - 0.3).abs() < 0.002, "slider at {s}");
    let x = b.x[idx as usize];
    assert!(x.x.abs() < 1e-3 && x.z.abs() < 1e-3, "drifted sideways: {x:?}");
    assert!(b.q[idx as usize].dot(Quat::IDENTITY).abs() > 1.0 - 1e-5, "rotated");
}

#[test]
fn rope_distance_joint_allows_slack_but_not_stretch() {
    let mut store = Store::new();
    let mut b = store.grow();
    let props = MassProperties::sphere(0.05, 1000.0).unwrap();
    let idx = b.insert(&BodyDesc::dynamic(Vec3::new(0.3, 0.0, 0.0), props)).unwrap().0;
    let j = BodyDistance::new(
        WORLD,
        idx,
        Frame::at(Vec3::ZERO),
        Frame::at(Vec3::ZERO),
        1.0,
        DistanceKind::MaxLength,
        Stiffness::RIGID,
        8,
    )
    .unwrap();
    let mut joints = [Joint::Distance(j)];
    let mut longest = 0.0f32;
    for _ in 0..120 {
        run(&mut b, &mut joints, 1, 8);
        longest = longest.max(b.x[idx as usize].length());
    }
    assert!(longest < 1.0 + 1e-3, "rope stretched to {longest}");
    assert!(longest > 0.99, "the body should have fallen to the rope's length");
}

#[test]
fn ball_joint_swing_cone_is_respected() {
    // A rod hanging from a ball joint with a 0.3 rad swing cone about −y,
    // started horizontal: its axis stays within the cone + 0.02 rad.
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::new(0.25, 0.0, 0.0), 1.0);
    // Frame x axes: world frame points along x (the cone axis), the body frame along body x.
    let f1 = Frame::with_axis(Vec3::ZERO, Vec3::X);
    let f2 = Frame::with_axis(Vec3::new(-0.25, 0.0, 0.0), Vec3::X);
    let mut j = Ball::new(WORLD, idx, f1, f2, Stiffness::RIGID, 8).unwrap();
    j.set_limits(Some(0.3), None).unwrap();
    let mut joints = [Joint::Ball(j)];
    let mut worst = 0.0f32;
    for _ in 0..120 {
        run(&mut b, &mut joints, 1, 8);
        let axis = b.q[idx as usize].mul_vec3(Vec3::X);
        worst = worst.max(libm::acosf(axis.dot(Vec3::X).clamp(-1.0, 1.0)));
    }
    assert!(worst < 0.32, "swing reached {worst} rad");
    assert!(worst > 0.25, "it should have swung down to the cone");
}

/// Total mechanical energy (kinetic + potential, gravity along −y).
fn energy(b: &Bs<'_>) -> f32 {
    let mut e = 0.0;
    for i in 0..b.len() {
        if b.inv_mass[i] == 0.0 {
            continue;
        }
        let m = 1.0 / b.inv_mass[i];
        let wb = b.q[i].conjugate().mul_vec3(b.omega[i]);
        let ib = Vec3::new(1.0 / b.inv_inertia[i].x, 1.0 / b.inv_inertia[i].y, 1.0 / b.inv_inertia[i].z);
        e += 0.5 * m * b.v[i].length_squared() + 0.5 * wb.mul_elem(wb).dot(ib) + m * 9.81 * b.x[i].y;
    }
    e
}

#[test]
fn chain_with_1000_to_1_mass_ratio_stays_stable_with_substeps() {
    // Alternating light and heavy links (1000:1) released horizontally. With
    // 64 substeps the simulation must stay stable: total energy never rises
    // above its initial value by more than 10% of the largest potential
    // energy released so far (measured: it swings by up to +6.6% and −8% of
    // it while the heavy links whip the light ones, without a growing trend),
    // joints stay within 5% of the link length, and nothing becomes
    // non-finite. This is a known weakness of Gauss-Seidel PBD at extreme
    // mass ratios (README, "Limits"). (16 substeps are not enough at this ratio:
    // see the README's note on mass ratios.)
    let mut store = Store::new();
    let mut b = store.grow();
    let mut joints = heapless::Vec::<Joint<f32>, 16>::new();
    let mut prev = WORLD;
    for i in 0..8 {
        let scale = if i % 2 == 0 { 1.0 } else { 1000.0 };
        let idx = rod(&mut b, Vec3::new(0.25 + 0.5 * i as f32, 0.0, 0.0), scale);
        let f1 = if prev == WORLD { Frame::at(Vec3::ZERO) } else { Frame::at(Vec3::new(0.25, 0.0, 0.0)) };
        let j = Ball::new(prev, idx, f1, Frame::at(Vec3::new(-0.25, 0.0, 0.0)), Stiffness::RIGID, 64).unwrap();
        joints.push(Joint::Ball(j)).unwrap();
        prev = idx;
    }
    let e0 = energy(&b);
    let mut most_released = 0.0f32;
    for _ in 0..180 {
        run(&mut b, &mut joints, 1, 64);
        let e = energy(&b);
        let released: f32 = e0 - b.x.iter().zip(b.inv_mass.iter()).map(|(x, w)| 9.81 * x.y / w).sum::<f32>();
        most_released = most_released.max(released.abs());
        assert!(e <= e0 + 0.10 * most_released.max(1.0), "energy grew: {e} > {e0} (released {released})");
        assert!(b.x.iter().all(|x| x.is_finite()) && b.q.iter().all(|q| q.is_finite()));
    }
    for j in &joints {
        let (a, c) = j.base().unwrap().poses(&b);
        assert!((a.p - c.p).length() < 0.025, "joint error {}", (a.p - c.p).length());
    }
}

#[test]
fn coincident_anchors_and_degenerate_frames_produce_no_nan() {
    let mut store = Store::new();
    let mut b = store.grow();
    let idx = rod(&mut b, Vec3::ZERO, 1.0);
    let idx2 = rod(&mut b, Vec3::ZERO, 1.0);
    let j = Fixed::new(idx, idx2, Frame::at(Vec3::ZERO), Frame::at(Vec3::ZERO), Stiffness::RIGID, 8).unwrap();
    let h = Hinge::new(idx, idx2, Frame::with_axis(Vec3::ZERO, Vec3::ZERO), Frame::at(Vec3::ZERO), Stiffness::RIGID, 8)
        .unwrap();
    let mut joints = [Joint::Fixed(j), Joint::Hinge(h)];
    run(&mut b, &mut joints, 60, 4);
    assert!(b.x.iter().all(|x| x.is_finite()) && b.q.iter().all(|q| q.is_finite()));
    assert_eq!(
        Fixed::<f32>::new(idx, idx, Frame::at(Vec3::ZERO), Frame::at(Vec3::ZERO), Stiffness::RIGID, 8),
        Err(Error::DuplicateParticle)
    );
}
