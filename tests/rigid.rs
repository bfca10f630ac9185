//! Rigid bodies and joints through the public World API (issue 3).
//!
//! Each test states the physical or contractual property it checks and its
//! tolerance. Figures quoted as "measured" come from running the test with
//! `--nocapture` on f32 (debug and release agree bit for bit).

use smolpbd::{
    BodyDesc, BodyHandle, Collider, DistanceKind, Frame, JointDesc, JointHandle, JointKind, MassProperties, Motor,
    Quat, Shape, SliderMotor, Vec3, World, WorldConfig,
};

/// Bodies only: 1 particle slot, 8 colliders, 16 bodies, 32 joints, 128 body contacts.
type BodyWorld = World<f32, 1, 1, 1, 8, 16, 32, 128>;

fn zero_g() -> WorldConfig<f32> {
    WorldConfig { gravity: Vec3::ZERO, ..WorldConfig::default() }
}

/// Kinetic energy `½ m v² + ½ ω·L` of one body.
fn kinetic(w: &BodyWorld, h: BodyHandle) -> f32 {
    let m = 1.0 / w.body_inv_mass(h).unwrap();
    let v = w.body_velocity(h).unwrap();
    let om = w.body_angular_velocity(h).unwrap();
    let l = w.body_angular_momentum(h).unwrap();
    0.5 * m * v.length_squared() + 0.5 * om.dot(l)
}

#[test]
fn torque_free_spin_about_a_principal_axis_conserves_angular_momentum_and_energy() {
    // A symmetric box (I_x = I_z ≠ I_y) spun at 6 rad/s about each principal
    // axis, no gravity, 10 s at 60 Hz (4 substeps): world L within 0.5 % of
    // its start at every frame (issue 3), kinetic energy never above its
    // start by more than 1e-3 relative (measured 0 and 0: an f32 body's ω
    // is carried from substep to substep, not re-derived from the rounded
    // orientation, and the gyroscopic step keeps |L| exactly).
    let cases: [(&str, Vec3<f32>); 3] =
        [("x", Vec3::new(6.0, 0.0, 0.0)), ("y", Vec3::new(0.0, 6.0, 0.0)), ("z", Vec3::new(0.0, 0.0, 6.0))];
    for (name, om) in cases {
        let (dl, de) = spin_drift(om, 600);
        eprintln!("{name}: |ΔL|/|L| {dl:.2e}, ΔE/E {de:.2e}");
        assert!(dl < 5e-3, "{name}: L drifted by {dl} (tolerance 0.5 %)");
        assert!(de < 1e-3, "{name}: kinetic energy grew by {de} (tolerance 1e-3)");
    }
}

#[test]
fn torque_free_precession_keeps_kinetic_energy_and_angular_momentum() {
    // The same box spun about a tilted axis (1, 6, 0.5) rad/s precesses at
    // 4.3 rad/s, so the gyroscopic term acts every substep. 10 s: kinetic
    // energy never above its start by more than 1e-3 relative (measured
    // 2.7e-5; the notes' explicit gyroscopic update gained 13 %), world L
    // within 2 % (measured 1.0 %: the first-order orientation update lags
    // the precession; the explicit update drifted 17 %).
    let (dl, de) = spin_drift(Vec3::new(1.0, 6.0, 0.5), 600);
    eprintln!("tilted: |ΔL|/|L| {dl:.2e}, ΔE/E {de:.2e}");
    assert!(dl < 2e-2, "L drifted by {dl} (tolerance 2 %)");
    assert!(de < 1e-3, "kinetic energy grew by {de} (tolerance 1e-3)");
}

/// Largest relative change of world L and largest relative kinetic energy
/// gain over `frames` frames of a free symmetric box spun at `om`.
fn spin_drift(om: Vec3<f32>, frames: u32) -> (f32, f32) {
    let mut w = BodyWorld::try_new(zero_g()).unwrap();
    let d = BodyDesc::cuboid(Vec3::ZERO, Vec3::new(0.2, 0.5, 0.2), 500.0).unwrap().with_angular_velocity(om);
    let b = w.add_body(d).unwrap();
    let l0 = w.body_angular_momentum(b).unwrap();
    let e0 = kinetic(&w, b);
    let (mut worst_l, mut worst_e) = (0.0f32, f32::MIN);
    for _ in 0..frames {
        w.step().unwrap();
        let l = w.body_angular_momentum(b).unwrap();
        worst_l = worst_l.max((l - l0).length() / l0.length());
        worst_e = worst_e.max((kinetic(&w, b) - e0) / e0);
    }
    (worst_l, worst_e)
}

#[test]
fn asymmetric_brick_spun_about_its_intermediate_axis_flips_over() {
    // Scene (a): the intermediate axis (body y) starts along world y. The
    // Dzhanibekov effect makes it turn over: within the 10 s scene its world
    // direction must reach y·(q y) < −0.9 (flipped) and come back above
    // +0.9 (measured: flipped at frame 96, back at 229), while world L stays
    // within 2 % (measured 1.25 %; see the precession test).
    use smolpbd::scenes::rigid_spin;
    let mut w = rigid_spin::SpinWorld::<f32>::try_new(rigid_spin::config()).unwrap();
    let b = rigid_spin::populate(&mut w).unwrap();
    let l0 = w.body_angular_momentum(b).unwrap();
    let (mut flipped_at, mut back_at, mut worst_l) = (None, None, 0.0f32);
    for f in 1..=rigid_spin::FRAMES {
        w.step().unwrap();
        let up = w.body_orientation(b).unwrap().mul_vec3(Vec3::Y).y;
        if flipped_at.is_none() && up < -0.9 {
            flipped_at = Some(f);
        }
        if flipped_at.is_some() && back_at.is_none() && up > 0.9 {
            back_at = Some(f);
        }
        let l = w.body_angular_momentum(b).unwrap();
        worst_l = worst_l.max((l - l0).length() / l0.length());
    }
    eprintln!("flipped at frame {flipped_at:?}, back at {back_at:?}, |ΔL|/|L| {worst_l:.2e}");
    assert!(flipped_at.is_some(), "the intermediate axis never flipped");
    assert!(back_at.is_some(), "the intermediate axis flipped but never came back");
    assert!(worst_l < 2e-2, "L drifted by {worst_l} (tolerance 2 %)");
}

#[test]
fn orientation_stays_a_unit_quaternion_over_100_000_steps() {
    // A tumbling brick (every ω component non-zero) and a body on a hinge:
    // |q| within 1e-6 of 1 after every one of 10⁵ steps (issue 3).
    let mut w = BodyWorld::try_new(WorldConfig { substeps: 1, iterations: 1, ..WorldConfig::default() }).unwrap();
    let free = BodyDesc::cuboid(Vec3::new(0.0, 1e4 * 0.0, 0.0), Vec3::new(0.4, 0.2, 0.1), 1000.0)
        .unwrap()
        .with_angular_velocity(Vec3::new(3.0, 7.0, -2.0));
    let free = w.add_body(BodyDesc { inv_mass: 0.0, ..free }).unwrap();
    let arm =
        w.add_body(BodyDesc::cuboid(Vec3::new(0.5, 2.0, 0.0), Vec3::new(0.5, 0.05, 0.05), 500.0).unwrap()).unwrap();
    let hinge = JointKind::Hinge { limits: None, motor: Motor::Off };
    w.add_joint(JointDesc::new(
        hinge,
        None,
        Frame::with_axis(Vec3::new(0.0, 2.0, 0.0), Vec3::Z),
        Some(arm),
        Frame::with_axis(Vec3::new(-0.5, 0.0, 0.0), Vec3::Z),
    ))
    .unwrap();
    let mut worst = 0.0f32;
    for _ in 0..100_000 {
        w.step().unwrap();
        for h in [free, arm] {
            worst = worst.max((w.body_orientation(h).unwrap().length() - 1.0).abs());
        }
    }
    eprintln!("worst | |q| − 1 | = {worst:.2e}");
    assert!(worst <= 1e-6, "|q| strayed from 1 by {worst} (tolerance 1e-6)");
}

#[test]
fn capsule_chain_keeps_every_joint_within_one_percent_of_the_link_length() {
    // Scene (b). Hanging at rest (straight down, settled for 2 s): every ball joint's
    // anchors within 1 % of the 0.3 m link length (3 mm, issue 3) over the
    // third second (the top joint carries 19 links; measured 2.9 mm). Released
    // from the horizontal (the scene, 5 s) the chain whips and its joints
    // open further: within 10 % (measured 2.2 cm at 16 substeps, 4.1 cm at 8,
    // 0.9 cm at 32: Gauss-Seidel with one iteration per substep).
    use smolpbd::scenes::rigid_capsule_chain as scene;
    let mut w = scene::CapsuleChainWorld::<f32>::try_new(scene::config()).unwrap();
    let c = scene::populate(&mut w).unwrap();
    let tol = 0.01 * 2.0 * scene::half_link::<f32>();
    let worst_gap = |w: &scene::CapsuleChainWorld<f32>| {
        c.joints
            .iter()
            .map(|&j| {
                let (a, b) = w.joint_anchors(j).unwrap();
                (a - b).length()
            })
            .fold(0.0f32, f32::max)
    };
    let mut worst = 0.0f32;
    for _ in 0..scene::FRAMES {
        w.step().unwrap();
        worst = worst.max(worst_gap(&w));
    }
    eprintln!("swinging: worst joint gap {worst:.2e} m");
    assert!(worst < 10.0 * tol, "swinging chain: joint gap {worst} m (tolerance {} m)", 10.0 * tol);
    // At rest: hang it straight down and let it settle.
    for (i, &l) in c.links.iter().enumerate() {
        let y = 7.0 - scene::half_link::<f32>() * (2 * i + 1) as f32;
        // Body y (anchor 2 → anchor 1) pointing down: half a turn about z.
        w.set_body_pose(l, Vec3::new(0.0, y, 0.0), Quat::from_axis_angle(Vec3::Z, core::f32::consts::PI)).unwrap();
        w.set_body_velocity(l, Vec3::ZERO, Vec3::ZERO).unwrap();
    }
    for _ in 0..120 {
        w.step().unwrap();
    }
    let mut worst = 0.0f32;
    for _ in 0..60 {
        w.step().unwrap();
        worst = worst.max(worst_gap(&w));
    }
    eprintln!("at rest: worst joint gap {worst:.2e} m");
    assert!(worst < tol, "chain at rest: joint gap {worst} m (tolerance {tol} m)");
}

/// Angle between two directions, rad.
fn angle_between(a: Vec3<f32>, b: Vec3<f32>) -> f32 {
    a.cross(b).length().atan2(a.dot(b))
}

#[test]
fn door_hinge_keeps_its_axis_reaches_motor_speed_and_never_passes_its_limit() {
    // Scene (c). At every frame: the door's hinge axis (body y) is within
    // 1e-3 rad of the world's vertical hinge axis (issue 3); the hinge angle
    // never exceeds the 1.2 rad limit by more than 0.01 rad. Before it
    // reaches the stop, the velocity motor brings the door to within 6 % of
    // its 1.5 rad/s; at the end it rests on the stop (within 0.01 rad).
    // Known weakness: under gravity the torque-limited motor levels off at
    // 1.422 rad/s (8 substeps; 1.481 at 32): the hinge's point and axis
    // corrections of the gravity sag drain ω about the axis by O(h). Without
    // gravity, or with unlimited torque, it reaches 1.5 rad/s (1.4999999).
    use smolpbd::scenes::rigid_door as scene;
    let mut w = scene::DoorWorld::<f32>::try_new(scene::config()).unwrap();
    let d = scene::populate(&mut w).unwrap();
    let (lo, hi) = scene::limits::<f32>();
    let (mut worst_axis, mut worst_over, mut top_speed) = (0.0f32, 0.0f32, 0.0f32);
    for _ in 0..scene::FRAMES {
        w.step().unwrap();
        let axis = w.body_orientation(d.door).unwrap().mul_vec3(Vec3::Y);
        worst_axis = worst_axis.max(angle_between(axis, Vec3::Y));
        let a = w.hinge_angle(d.hinge).unwrap();
        worst_over = worst_over.max(a - hi).max(lo - a);
        if a < hi - 0.05 {
            top_speed = top_speed.max(w.body_angular_velocity(d.door).unwrap().y);
        }
    }
    let end = w.hinge_angle(d.hinge).unwrap();
    eprintln!("axis {worst_axis:.2e} rad, over limit {worst_over:.2e} rad, top speed {top_speed} rad/s, end {end}");
    assert!(worst_axis < 1e-3, "hinge axis off by {worst_axis} rad (tolerance 1e-3)");
    assert!(worst_over < 1e-2, "limit exceeded by {worst_over} rad (tolerance 0.01)");
    assert!((top_speed - 1.5).abs() < 0.09, "motor speed {top_speed} rad/s (1.5 ± 6 %)");
    assert!((end - hi).abs() < 1e-2, "door ended at {end} rad, not on its stop {hi}");
}

/// A 1 m arm (5 kg) on a hinge about world z at the origin + (0, 2, 0),
/// horizontal along +x, so gravity pulls the hinge angle negative.
fn arm_on_hinge(w: &mut BodyWorld, kind: JointKind<f32>) -> (BodyHandle, JointHandle) {
    let arm =
        w.add_body(BodyDesc::cuboid(Vec3::new(0.5, 2.0, 0.0), Vec3::new(0.5, 0.05, 0.05), 500.0).unwrap()).unwrap();
    let j = w
        .add_joint(JointDesc::new(
            kind,
            None,
            Frame::with_axis(Vec3::new(0.0, 2.0, 0.0), Vec3::Z),
            Some(arm),
            Frame::with_axis(Vec3::new(-0.5, 0.0, 0.0), Vec3::Z),
        ))
        .unwrap();
    (arm, j)
}

#[test]
fn hinge_angle_motor_reaches_its_target_and_holds_it_against_gravity() {
    // A rigid angle motor lifts a horizontal arm to +0.5 rad against gravity
    // and holds it: within 0.01 rad after 1 s and at every frame of the next
    // 2 s. Then the target moves to −0.3 rad (set_hinge_motor): within 0.01
    // rad after another second.
    let mut w = BodyWorld::try_new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() }).unwrap();
    let motor = Motor::Angle { target: 0.5, stiffness: smolpbd::Stiffness::RIGID };
    let (_, j) = arm_on_hinge(&mut w, JointKind::Hinge { limits: None, motor });
    for _ in 0..60 {
        w.step().unwrap();
    }
    let mut worst = 0.0f32;
    for _ in 0..120 {
        w.step().unwrap();
        worst = worst.max((w.hinge_angle(j).unwrap() - 0.5).abs());
    }
    eprintln!("holding +0.5: worst error {worst:.2e} rad");
    assert!(worst < 1e-2, "angle motor error {worst} rad while holding (tolerance 0.01)");
    w.set_hinge_motor(j, Motor::Angle { target: -0.3, stiffness: smolpbd::Stiffness::RIGID }).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let a = w.hinge_angle(j).unwrap();
    assert!((a + 0.3).abs() < 1e-2, "after retargeting: {a} rad, want −0.3 ± 0.01");
}

#[test]
fn ball_swing_cone_and_slider_limits_are_never_exceeded() {
    // A capsule pendulum (0.6 m long, hung from its top end) on a ball
    // joint with a 0.5 rad swing cone, kicked sideways at 5 m/s; and a box on
    // a vertical slider with limits [−0.5, 0] m falling under gravity onto
    // its lower stop. At every frame of 3 s the swing stays within
    // 0.5 + 0.05 rad (measured 0.530: the kick overshoots by 6 % within a
    // substep at 8 substeps × 1 iteration) and the slider within
    // [−0.5 − 0.005, 0.005] m.
    // (Known weakness, not tested: a small sphere 1 m below its joint, whose
    // anchor lever is 16 × its radius of gyration, is ill-conditioned: the
    // cone's pure rotation and the point correction undo each other and the
    // joint opened by 0.58 m.)
    let mut w = BodyWorld::try_new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() }).unwrap();
    let bob = w.add_body(BodyDesc::capsule(Vec3::new(0.0, 1.7, 0.0), 0.05, 0.25, 1000.0).unwrap()).unwrap();
    w.set_body_velocity(bob, Vec3::new(5.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 5.0 / 0.3)).unwrap();
    // Frame x axes point down from the pivot: swing = angle between them.
    let down = Vec3::new(0.0, -1.0, 0.0);
    w.add_joint(JointDesc::new(
        JointKind::Ball { swing: Some(0.5), twist: None },
        None,
        Frame::with_axis(Vec3::new(0.0, 2.0, 0.0), down),
        Some(bob),
        Frame::with_axis(Vec3::new(0.0, 0.3, 0.0), down),
    ))
    .unwrap();
    let slider = w.add_body(BodyDesc::cuboid(Vec3::new(3.0, 2.0, 0.0), Vec3::splat(0.1), 1000.0).unwrap()).unwrap();
    let sj = w
        .add_joint(JointDesc::new(
            JointKind::Prismatic { limits: Some((-0.5, 0.0)), motor: SliderMotor::Off },
            None,
            Frame::with_axis(Vec3::new(3.0, 2.0, 0.0), Vec3::Y),
            Some(slider),
            Frame::with_axis(Vec3::ZERO, Vec3::Y),
        ))
        .unwrap();
    let (mut worst_swing, mut lo, mut hi) = (0.0f32, 0.0f32, 0.0f32);
    for _ in 0..180 {
        w.step().unwrap();
        let q = w.body_orientation(bob).unwrap();
        worst_swing = worst_swing.max(angle_between(q.mul_vec3(down), down));
        let s = w.slider_position(sj).unwrap();
        lo = lo.min(s);
        hi = hi.max(s);
    }
    eprintln!("swing max {worst_swing} rad, slider in [{lo}, {hi}] m");
    assert!(worst_swing < 0.55, "swing {worst_swing} rad beyond the 0.5 rad cone (tolerance 0.05)");
    assert!(worst_swing > 0.4, "the kick should have swung the pendulum to its cone ({worst_swing} rad)");
    assert!(lo > -0.505 && hi < 0.005, "slider left [−0.5, 0] by more than 5 mm: [{lo}, {hi}]");
    assert!(lo < -0.49, "the slider should have fallen onto its lower stop ({lo} m)");
}

/// A world with the ground plane (μ_s, μ_d) and default gravity.
fn ground(normal: Vec3<f32>, mu_s: f32, mu_d: f32) -> BodyWorld {
    let mut w = BodyWorld::try_new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() }).unwrap();
    w.add_collider(Collider::new(Shape::Plane { normal, offset: 0.0 }).with_friction(mu_s, mu_d)).unwrap();
    w
}

#[test]
fn box_resting_on_the_plane_neither_drifts_nor_jitters() {
    // A 0.4 m box (32 kg) placed resting on the ground: over 10 s it moves
    // less than 1 mm (issue 3), and after the first second its speed stays
    // below 1 mm/s and its angular speed below 0.01 rad/s at every frame.
    let mut w = ground(Vec3::Y, 0.5, 0.4);
    let b = w.add_body(BodyDesc::cuboid(Vec3::new(0.0, 0.2, 0.0), Vec3::splat(0.2), 500.0).unwrap()).unwrap();
    let x0 = w.body_position(b).unwrap();
    let (mut drift, mut speed, mut spin) = (0.0f32, 0.0f32, 0.0f32);
    for f in 0..600 {
        w.step().unwrap();
        drift = drift.max((w.body_position(b).unwrap() - x0).length());
        if f >= 60 {
            speed = speed.max(w.body_velocity(b).unwrap().length());
            spin = spin.max(w.body_angular_velocity(b).unwrap().length());
        }
    }
    eprintln!("resting box: drift {drift:.2e} m, speed {speed:.2e} m/s, spin {spin:.2e} rad/s");
    assert!(drift < 1e-3, "box drifted {drift} m (tolerance 1 mm)");
    assert!(speed < 1e-3, "box jitters at {speed} m/s (tolerance 1 mm/s)");
    assert!(spin < 1e-2, "box jitters at {spin} rad/s (tolerance 0.01 rad/s)");
}

/// A 0.2 m box resting on a plane tilted 30° about z; returns its
/// displacement along the downhill direction after each of `frames` frames.
fn box_on_slope(mu_s: f32, mu_d: f32, frames: usize) -> Vec<f32> {
    let theta = 30f32.to_radians();
    let tilt = Quat::from_axis_angle(Vec3::Z, theta);
    let n = tilt.mul_vec3(Vec3::Y);
    let downhill = tilt.mul_vec3(-Vec3::X);
    let mut w = ground(n, mu_s, mu_d);
    let d = BodyDesc::cuboid(n * 0.1, Vec3::splat(0.1), 500.0).unwrap().with_orientation(tilt);
    let b = w.add_body(d).unwrap();
    let x0 = w.body_position(b).unwrap();
    (0..frames)
        .map(|_| {
            w.step().unwrap();
            (w.body_position(b).unwrap() - x0).dot(downhill)
        })
        .collect()
}

#[test]
fn box_on_a_30_degree_slope_sticks_with_high_friction_and_slides_at_the_coulomb_rate_with_low() {
    // μ_s = 0.7 > tan 30° = 0.577: over 3 s the box moves less than 1 mm
    // (measured 1.4e-8 m at 8 substeps × 1 iteration).
    //
    // History: failed before static friction was solved per manifold (the
    // body's contacts with one collider together, at their λ-weighted mean
    // point with their summed λ_n): each corner holds only its share of λ_n
    // but sees the whole body's slip, so no corner could hold the box alone
    // (crept 6.8 cm in 3 s); and before the velocity pass settled every
    // normal velocity before measuring the normal impulse for dynamic
    // friction (the corners' Gauss-Seidel overshoot counted as impulse:
    // 2.89 m/s² instead of 3.21).
    let s = box_on_slope(0.7, 0.5, 180);
    let stuck = s.iter().fold(0.0f32, |m, &d| m.max(d.abs()));
    // μ = 0.2: it slides with a = g (sin θ − μ cos θ) = 3.206 m/s², measured
    // from the displacement between 0.5 s and 1.5 s as a least-squares fit of
    // s = s₀ + v₀ t + a t²/2 (here a = 2 × the quadratic coefficient
    // through three points), within 5 % (issue 3). Measured 3.198 m/s².
    let s = box_on_slope(0.2, 0.2, 90);
    let t = |f: usize| (f + 1) as f32 / 60.0;
    let (f0, f1, f2) = (29, 59, 89);
    let (t0, t1, t2) = (t(f0), t(f1), t(f2));
    let (s0, s1, s2) = (s[f0], s[f1], s[f2]);
    // Second divided difference of three equally spaced samples: a = (s₂ − 2s₁ + s₀)/Δt².
    let dt = t1 - t0;
    assert!((t2 - t1 - dt).abs() < 1e-6);
    let a = (s2 - 2.0 * s1 + s0) / (dt * dt);
    let want = 9.81 * (30f32.to_radians().sin() - 0.2 * 30f32.to_radians().cos());
    eprintln!("slope: stuck moved {stuck:.2e} m; sliding a = {a} m/s² (want {want})");
    assert!(stuck < 1e-3, "μ_s = 0.7: the box moved {stuck} m (tolerance 1 mm)");
    assert!((a - want).abs() < 0.05 * want, "μ = 0.2: a = {a} m/s², want {want} ± 5 %");
}

#[test]
fn box_on_a_30_degree_slope_keeps_sliding_when_static_friction_is_below_tan_theta() {
    // μ_s = 0.55 < tan 30° = 0.577, μ_d = 0.4: the box must slide with
    // a = g (sin θ − μ_d cos θ) = 1.507 m/s² (between 0.5 s and 1.5 s, as
    // in the test above, within 5 %). Measured 1.505. (With the
    // static-friction rule at the manifold's mean point, `|Δp_t|/w_t <
    // μ_s Σλ_n`, it crept 4.8 cm and stuck; μ_s = 0.6 now holds, 4e-9 m
    // in 3 s.)
    let s = box_on_slope(0.55, 0.4, 90);
    let dt = 0.5f32;
    let a = (s[89] - 2.0 * s[59] + s[29]) / (dt * dt);
    let want = 9.81 * (30f32.to_radians().sin() - 0.4 * 30f32.to_radians().cos());
    eprintln!("slope μ_s = 0.55: a = {a} m/s² (want {want}), moved {} m in 1.5 s", s[89]);
    assert!((a - want).abs() < 0.05 * want, "a = {a} m/s², want {want} ± 5 %");
}

#[test]
fn chain_with_1000_to_1_mass_ratio_between_neighbours_stays_stable_with_substeps() {
    // Eight 0.5 m rods on ball joints, alternately 1 kg·scale and 1000×
    // heavier, released horizontally from a world anchor. With 64 substeps
    // over 3 s: no non-finite value; every joint within 25 % of the link
    // length at every frame (measured 9.0 cm = 18 % while the heavy links
    // whip the light ones) and within 5 % at the end; total energy never above its start by more than 10 % of the
    // potential energy released so far (the bare-storage unit test measured
    // swings of +6.6 % / −8 %, without a growing trend).
    let mut w = BodyWorld::try_new(WorldConfig { substeps: 64, iterations: 1, ..WorldConfig::default() }).unwrap();
    let mut prev = None;
    let mut bodies = Vec::new();
    let mut joints = Vec::new();
    for i in 0..8 {
        let density = if i % 2 == 0 { 500.0 } else { 500_000.0 };
        let d = BodyDesc::cuboid(Vec3::new(0.25 + 0.5 * i as f32, 0.0, 0.0), Vec3::new(0.25, 0.02, 0.02), density);
        let b = w.add_body(d.unwrap()).unwrap();
        let f1 = if prev.is_none() { Frame::at(Vec3::ZERO) } else { Frame::at(Vec3::new(0.25, 0.0, 0.0)) };
        let kind = JointKind::Ball { swing: None, twist: None };
        joints
            .push(w.add_joint(JointDesc::new(kind, prev, f1, Some(b), Frame::at(Vec3::new(-0.25, 0.0, 0.0)))).unwrap());
        bodies.push(b);
        prev = Some(b);
    }
    let energy = |w: &BodyWorld| -> (f32, f32) {
        let (mut e, mut pe) = (0.0, 0.0);
        for &b in &bodies {
            let m = 1.0 / w.body_inv_mass(b).unwrap();
            let y = w.body_position(b).unwrap().y;
            e += kinetic(w, b) + m * 9.81 * y;
            pe += m * 9.81 * y;
        }
        (e, pe)
    };
    let (e0, pe0) = energy(&w);
    let (mut most_released, mut worst_rise, mut worst_gap) = (0.0f32, f32::MIN, 0.0f32);
    for _ in 0..180 {
        w.step().unwrap();
        let (e, pe) = energy(&w);
        most_released = most_released.max(pe0 - pe);
        worst_rise = worst_rise.max((e - e0) / most_released.max(1.0));
        for &j in &joints {
            let (a, b) = w.joint_anchors(j).unwrap();
            assert!(a.is_finite() && b.is_finite());
            worst_gap = worst_gap.max((a - b).length());
        }
    }
    eprintln!("1000:1 chain: energy rise {worst_rise:.3} of released, joint gap {worst_gap:.2e} m");
    assert!(worst_rise < 0.10, "energy rose by {worst_rise} of the released potential energy (tolerance 10 %)");
    assert!(worst_gap < 0.125, "joint gap {worst_gap} m (tolerance 25 % of 0.5 m)");
    for &j in &joints {
        let (a, b) = w.joint_anchors(j).unwrap();
        assert!((a - b).length() < 0.025, "final joint gap {} m (tolerance 5 % of 0.5 m)", (a - b).length());
    }
}

#[test]
fn bad_body_and_joint_input_is_rejected_and_leaves_the_world_unchanged() {
    use smolpbd::Error;
    let mut w = BodyWorld::try_new(WorldConfig::default()).unwrap();
    let a = w.add_body(BodyDesc::cuboid(Vec3::ZERO, Vec3::splat(0.1), 1000.0).unwrap()).unwrap();
    let b = w.add_body(BodyDesc::sphere(Vec3::X, 0.1, 1000.0).unwrap()).unwrap();
    let ball = JointKind::Ball { swing: None, twist: None };
    let j = w.add_joint(JointDesc::new(ball, Some(a), Frame::at(Vec3::X), Some(b), Frame::at(Vec3::ZERO))).unwrap();
    w.step().unwrap();
    let gone = w.add_body(BodyDesc::sphere(Vec3::Y, 0.1, 1000.0).unwrap()).unwrap();
    w.remove_body(gone).unwrap();
    let good = BodyDesc::cuboid(Vec3::ZERO, Vec3::splat(0.1), 1000.0).unwrap();
    let nan = f32::NAN;
    // Mass properties that never reach the world.
    let props: [(smolpbd::Result<MassProperties<f32>>, Error); 6] = [
        (MassProperties::new(0.0, Vec3::ONE), Error::InvalidMass),
        (MassProperties::new(-1.0, Vec3::ONE), Error::InvalidMass),
        (MassProperties::new(1.0, Vec3::new(1.0, 0.0, 1.0)), Error::InvalidMass),
        (MassProperties::new(nan, Vec3::ONE), Error::NonFinite),
        (MassProperties::new(1.0, Vec3::splat(f32::INFINITY)), Error::NonFinite),
        (MassProperties::sphere(0.1, -5.0), Error::InvalidSize),
    ];
    for (i, (got, want)) in props.into_iter().enumerate() {
        assert_eq!(got, Err(want), "mass properties case {i}");
    }
    // (description of the call, its result, the expected error)
    let before = w.state_hash();
    let unit_ish = Quat::from_xyzw(0.0, 0.0, 0.0, 1.01); // |q| off by 1 %: rejected
    let cases: Vec<(&str, smolpbd::Result<()>, Error)> = vec![
        ("negative inverse mass", w.add_body(BodyDesc { inv_mass: -1.0, ..good }).map(drop), Error::InvalidMass),
        ("NaN inverse mass", w.add_body(BodyDesc { inv_mass: nan, ..good }).map(drop), Error::NonFinite),
        ("infinite inverse mass", w.add_body(BodyDesc { inv_mass: f32::INFINITY, ..good }).map(drop), Error::NonFinite),
        (
            "negative inverse inertia",
            w.add_body(BodyDesc { inv_inertia: Vec3::new(1.0, -1.0, 1.0), ..good }).map(drop),
            Error::InvalidMass,
        ),
        (
            "NaN inverse inertia",
            w.add_body(BodyDesc { inv_inertia: Vec3::splat(nan), ..good }).map(drop),
            Error::NonFinite,
        ),
        ("non-unit quaternion", w.add_body(good.with_orientation(unit_ish)).map(drop), Error::InvalidSize),
        (
            "zero quaternion",
            w.add_body(good.with_orientation(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0))).map(drop),
            Error::InvalidSize,
        ),
        (
            "NaN quaternion",
            w.add_body(good.with_orientation(Quat::from_xyzw(nan, 0.0, 0.0, 1.0))).map(drop),
            Error::NonFinite,
        ),
        ("NaN position", w.add_body(BodyDesc { position: Vec3::splat(nan), ..good }).map(drop), Error::NonFinite),
        ("pose with a non-unit quaternion", w.set_body_pose(a, Vec3::ZERO, unit_ish), Error::InvalidSize),
        ("NaN velocity", w.set_body_velocity(a, Vec3::splat(nan), Vec3::ZERO), Error::NonFinite),
        ("infinite force", w.apply_body_force(a, Vec3::splat(f32::INFINITY)), Error::NonFinite),
        ("NaN impulse point", w.apply_body_impulse(a, Vec3::X, Vec3::splat(nan)), Error::NonFinite),
        (
            "kinematic target on a dynamic body",
            w.set_body_kinematic_target(a, Vec3::ZERO, Quat::IDENTITY),
            Error::WrongKind,
        ),
        (
            "joint between a body and itself",
            w.add_joint(JointDesc::new(ball, Some(a), Frame::at(Vec3::ZERO), Some(a), Frame::at(Vec3::X))).map(drop),
            Error::DuplicateParticle,
        ),
        (
            "joint to a removed body",
            w.add_joint(JointDesc::new(ball, Some(a), Frame::at(Vec3::ZERO), Some(gone), Frame::at(Vec3::X))).map(drop),
            Error::StaleHandle,
        ),
        ("stale handle: position", w.body_position(gone).map(drop), Error::StaleHandle),
        ("stale handle: velocity", w.set_body_velocity(gone, Vec3::ZERO, Vec3::ZERO), Error::StaleHandle),
        ("stale handle: remove", w.remove_body(gone).map(drop), Error::StaleHandle),
        (
            "joint frame with a non-unit rotation",
            w.add_joint(JointDesc::new(
                ball,
                Some(a),
                Frame { anchor: Vec3::ZERO, rotation: unit_ish },
                Some(b),
                Frame::at(Vec3::X),
            ))
            .map(drop),
            Error::InvalidSize,
        ),
        (
            "negative joint damping",
            w.add_joint(
                JointDesc::new(ball, Some(a), Frame::at(Vec3::ZERO), Some(b), Frame::at(Vec3::X))
                    .with_damping(-1.0, 0.0),
            )
            .map(drop),
            Error::InvalidStiffness,
        ),
        (
            "hinge limits reversed",
            w.add_joint(JointDesc::new(
                JointKind::Hinge { limits: Some((1.0, -1.0)), motor: Motor::Off },
                Some(a),
                Frame::at(Vec3::ZERO),
                Some(b),
                Frame::at(Vec3::X),
            ))
            .map(drop),
            Error::InvalidSize,
        ),
        (
            "swing cone of zero",
            w.add_joint(JointDesc::new(
                JointKind::Ball { swing: Some(0.0), twist: None },
                Some(a),
                Frame::at(Vec3::ZERO),
                Some(b),
                Frame::at(Vec3::X),
            ))
            .map(drop),
            Error::InvalidSize,
        ),
        (
            "NaN distance rest",
            w.add_joint(JointDesc::new(
                JointKind::Distance { rest: nan, kind: DistanceKind::Equal },
                Some(a),
                Frame::at(Vec3::ZERO),
                Some(b),
                Frame::at(Vec3::X),
            ))
            .map(drop),
            Error::NonFinite,
        ),
        ("hinge motor on a ball joint", w.set_hinge_motor(j, Motor::Off), Error::WrongKind),
        ("hinge angle of a ball joint", w.hinge_angle(j).map(drop), Error::WrongKind),
    ];
    for (what, got, want) in cases {
        assert_eq!(got, Err(want), "{what}");
        assert_eq!(w.state_hash(), before, "{what}: the world changed");
    }
    // A quaternion off by 0.05 % is normalised (within 1e-6), not rejected.
    let q = Quat::from_xyzw(0.0, 0.0, 0.0, 1.0005);
    let h = w.add_body(good.with_orientation(q)).unwrap();
    assert!((w.body_orientation(h).unwrap().length() - 1.0).abs() < 1e-6);
    // Capacity: bodies and joints.
    let mut full = World::<f32, 1, 1, 1, 1, 2, 1, 0>::try_new(WorldConfig::default()).unwrap();
    let p = full.add_body(good).unwrap();
    let q2 = full.add_body(good).unwrap();
    full.add_joint(JointDesc::new(ball, Some(p), Frame::at(Vec3::ZERO), Some(q2), Frame::at(Vec3::X))).unwrap();
    let before = full.state_hash();
    assert_eq!(full.add_body(good).map(drop), Err(Error::CapacityFull));
    assert_eq!(
        full.add_joint(JointDesc::new(ball, Some(p), Frame::at(Vec3::ZERO), Some(q2), Frame::at(Vec3::X))).map(drop),
        Err(Error::CapacityFull)
    );
    assert_eq!(full.state_hash(), before, "capacity full: the world changed");
}

/// Every body value the API reports is finite.
fn all_finite(w: &BodyWorld) -> bool {
    w.bodies().all(|(h, x, q, _)| {
        x.is_finite()
            && q.is_finite()
            && w.body_velocity(h).unwrap().is_finite()
            && w.body_angular_velocity(h).unwrap().is_finite()
    })
}

/// Two bodies at one point with every joint kind between them, anchors
/// coinciding, plus a body on the ground: a world with bodies and every
/// joint kind (and a particle attachment needs particles: see cloth_bar).
fn every_joint_world() -> BodyWorld {
    let mut w = ground(Vec3::Y, 0.5, 0.4);
    let a = w.add_body(BodyDesc::cuboid(Vec3::new(0.0, 2.0, 0.0), Vec3::splat(0.1), 1000.0).unwrap()).unwrap();
    let b = w.add_body(BodyDesc::capsule(Vec3::new(0.0, 2.0, 0.0), 0.05, 0.1, 1000.0).unwrap()).unwrap();
    let c = w
        .add_body(BodyDesc::sphere(Vec3::new(1.0, 0.3, 0.0), 0.1, 1000.0).unwrap().with_angular_velocity(Vec3::Z))
        .unwrap();
    let at = Frame::at(Vec3::ZERO);
    let kinds = [
        JointKind::Ball { swing: Some(0.3), twist: Some((-0.2, 0.2)) },
        JointKind::Hinge { limits: Some((-0.5, 0.5)), motor: Motor::Velocity { speed: 1.0, max_torque: 5.0 } },
        JointKind::Fixed,
        JointKind::Prismatic { limits: Some((-0.1, 0.1)), motor: SliderMotor::Velocity { speed: 0.5, max_force: 5.0 } },
        JointKind::Distance { rest: 0.0, kind: DistanceKind::Equal },
    ];
    for kind in kinds {
        w.add_joint(JointDesc::new(kind, Some(a), at, Some(b), at).with_damping(0.5, 0.5)).unwrap();
    }
    // A world-anchored hinge with a zero axis (identity frame) and a rope.
    w.add_joint(JointDesc::new(
        JointKind::Hinge { limits: None, motor: Motor::Off },
        None,
        Frame::with_axis(Vec3::new(0.0, 2.0, 0.0), Vec3::ZERO),
        Some(a),
        at,
    ))
    .unwrap();
    w.add_joint(JointDesc::new(
        JointKind::Distance { rest: 1.0, kind: DistanceKind::MaxLength },
        Some(a),
        at,
        Some(c),
        at,
    ))
    .unwrap();
    w
}

#[test]
fn joints_with_coincident_anchors_never_produce_nan() {
    // Every joint kind between two bodies whose anchors and centres
    // coincide (zero-length directions everywhere), stepped for 5 s: every
    // body value stays finite at every frame (tolerance: none).
    let mut w = every_joint_world();
    for f in 0..300 {
        w.step().unwrap();
        assert!(all_finite(&w), "non-finite body state at frame {f}");
    }
}

#[test]
fn snapshot_of_bodies_and_every_joint_kind_restores_byte_exact_and_continues_identically() {
    // After 30 frames: snapshot → restore into a fresh world → snapshot gives
    // the same bytes, and 120 more frames of both give the same hash at
    // every frame (tolerance: bit-exact).
    let mut w = every_joint_world();
    for _ in 0..30 {
        w.step().unwrap();
    }
    let mut buf = vec![0u8; BodyWorld::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).unwrap();
    let mut copy = BodyWorld::new(WorldConfig::default());
    copy.restore(&buf[..n]).unwrap();
    let mut buf2 = vec![0u8; BodyWorld::SNAPSHOT_MAX_BYTES];
    let n2 = copy.snapshot(&mut buf2).unwrap();
    assert_eq!(&buf[..n], &buf2[..n2], "the restored world snapshots differently");
    assert_eq!(copy.state_hash(), w.state_hash());
    for f in 0..120 {
        w.step().unwrap();
        copy.step().unwrap();
        assert_eq!(copy.state_hash(), w.state_hash(), "diverged at frame {f} after the restore");
    }
}

/// Runs every rigid scene for its frame count with scalar `R`, twice,
/// returning the final hashes of both runs and whether every frame was Ok.
fn run_rigid_scenes<R: smolpbd::Real>() -> Vec<(&'static str, u64, u64)> {
    use smolpbd::scenes::{
        rigid_capsule_chain as cc, rigid_cloth_bar as cb, rigid_door as dr, rigid_drop as dp, rigid_spin as sp,
    };
    macro_rules! run {
        ($m:ident, $t:ident) => {{
            let once = || {
                let mut w = Box::new($m::$t::<R>::new($m::config()));
                $m::populate(&mut w).unwrap();
                for _ in 0..$m::FRAMES {
                    w.step().unwrap();
                }
                w.state_hash()
            };
            (stringify!($m), once(), once())
        }};
    }
    vec![
        run!(sp, SpinWorld),
        run!(cc, CapsuleChainWorld),
        run!(dr, DoorWorld),
        run!(dp, DropWorld),
        run!(cb, ClothBarWorld),
    ]
}

#[test]
fn rigid_scenes_run_in_f32_q16_and_q32_and_rerun_identically() {
    // Every rigid scene steps all its frames without error in each scalar,
    // and a second run in the same process gives the same final hash.
    for (name, a, b) in run_rigid_scenes::<f32>()
        .into_iter()
        .chain(run_rigid_scenes::<smolpbd::Q16>())
        .chain(run_rigid_scenes::<smolpbd::Q32>())
    {
        eprintln!("{name}: {a:#018x}");
        assert_eq!(a, b, "{name}: rerun differs");
    }
}

#[test]
fn dropped_box_and_sphere_come_to_rest_on_the_ground() {
    // Scene (d): after 5 s both bodies rest on the plane: speed below
    // 1 cm/s, the sphere's centre within 5 mm of its radius above the
    // ground, the box's lowest corner within 5 mm of it, all finite.
    use smolpbd::scenes::rigid_drop as scene;
    let mut w = scene::DropWorld::<f32>::try_new(scene::config()).unwrap();
    let d = scene::populate(&mut w).unwrap();
    for _ in 0..scene::FRAMES {
        w.step().unwrap();
    }
    for h in [d.cuboid, d.sphere] {
        let v = w.body_velocity(h).unwrap().length();
        eprintln!("drop: speed {v:.2e}, at {:?}", w.body_position(h).unwrap());
        assert!(v < 1e-2, "body still moving at {v} m/s");
    }
    let ys = w.body_position(d.sphere).unwrap().y;
    assert!((ys - 0.2).abs() < 5e-3, "sphere centre at {ys} m, want 0.2 ± 0.005");
    let (x, q) = (w.body_position(d.cuboid).unwrap(), w.body_orientation(d.cuboid).unwrap());
    let lowest = (0..8)
        .map(|k| {
            let c = Vec3::new(
                if k & 1 == 0 { -0.2 } else { 0.2 },
                if k & 2 == 0 { -0.2 } else { 0.2 },
                if k & 4 == 0 { -0.2 } else { 0.2 },
            );
            (x + q.mul_vec3(c)).y
        })
        .fold(f32::MAX, f32::min);
    assert!(lowest.abs() < 5e-3, "box's lowest corner at {lowest} m, want 0 ± 0.005");
}

#[test]
fn cloth_pinned_to_a_swinging_bar_stays_attached_and_the_hinge_keeps_its_axis() {
    // Scene (e), 5 s: every pin within 1 cm of its bar point, the bar's
    // long axis within 1e-3 rad of the world hinge axis (x) at every frame,
    // and the bar swings through the vertical (angle changes sign).
    use smolpbd::scenes::rigid_cloth_bar as scene;
    let mut w = Box::new(scene::ClothBarWorld::<f32>::new(scene::config()));
    let c = scene::populate(&mut w).unwrap();
    let (mut worst_pin, mut worst_axis) = (0.0f32, 0.0f32);
    let a0 = w.hinge_angle(c.hinge).unwrap();
    let mut crossed = false;
    for _ in 0..scene::FRAMES {
        w.step().unwrap();
        let axis = w.body_orientation(c.bar).unwrap().mul_vec3(Vec3::X);
        worst_axis = worst_axis.max(angle_between(axis, Vec3::X));
        for &h in &c.pins {
            let (p, b) = w.joint_anchors(h).unwrap();
            worst_pin = worst_pin.max((p - b).length());
        }
        crossed |= w.hinge_angle(c.hinge).unwrap().signum() != a0.signum();
    }
    eprintln!("cloth_bar: pin gap {worst_pin:.2e} m, axis {worst_axis:.2e} rad");
    assert!(worst_pin < 1e-2, "a pin opened by {worst_pin} m (tolerance 1 cm)");
    assert!(worst_axis < 1e-3, "bar axis off by {worst_axis} rad (tolerance 1e-3)");
    assert!(crossed, "the bar never swung through the vertical");
}

#[test]
fn box_sliding_on_level_ground_stops_within_the_coulomb_distance() {
    // A 0.4 m box on level ground (μ_d = 0.4) launched at 3 m/s along x
    // decelerates at μ_d g = 3.92 m/s² (static μ_s = 0.5 holds it once it
    // stops): it stops after v²/(2 μ_d g) = 1.147 m, within 5 %, and does not
    // move afterwards (less than 1 mm over the last second). Measured 1.149 m.
    let mut w = ground(Vec3::Y, 0.5, 0.4);
    let b = w
        .add_body(
            BodyDesc::cuboid(Vec3::new(0.0, 0.2, 0.0), Vec3::splat(0.2), 500.0)
                .unwrap()
                .with_velocity(Vec3::new(3.0, 0.0, 0.0)),
        )
        .unwrap();
    let mut xs = Vec::new();
    for _ in 0..180 {
        w.step().unwrap();
        xs.push(w.body_position(b).unwrap().x);
    }
    let want = 9.0 / (2.0 * 0.4 * 9.81);
    let end = xs[179];
    let late = (xs[179] - xs[119]).abs();
    eprintln!("sliding box: stopped at {end} m (want {want}), moved {late:.2e} m in the last second");
    assert!((end - want).abs() < 0.05 * want, "stopping distance {end} m, want {want} ± 5 %");
    assert!(late < 1e-3, "box still moving after it stopped: {late} m in 1 s (tolerance 1 mm)");
}

#[test]
fn box_spinning_on_level_ground_is_stopped_by_friction() {
    // A 0.4 m box resting on level ground (μ_d = 0.4) spun at 5 rad/s about
    // the vertical. Friction at its four bottom corners (a quarter of m g
    // each, at a√2 from the axis) gives the torque μ_d m g a√2 and, with
    // I = (2/3) m a², the deceleration 1.5√2 μ_d g / a = 41.6 rad/s²: it
    // stops after 0.12 s. Checked: after 0.5 s its spin is below 0.01 rad/s,
    // and the spin after 0.05 s is 5 − 41.6·0.05 = 2.92 rad/s within 5 %
    // (measured 2.912).
    let mut w = ground(Vec3::Y, 0.5, 0.4);
    let b = w
        .add_body(
            BodyDesc::cuboid(Vec3::new(0.0, 0.2, 0.0), Vec3::splat(0.2), 500.0)
                .unwrap()
                .with_angular_velocity(Vec3::new(0.0, 5.0, 0.0)),
        )
        .unwrap();
    let mut spins = Vec::new();
    for _ in 0..30 {
        w.step().unwrap();
        spins.push(w.body_angular_velocity(b).unwrap().y);
    }
    let early = spins[2];
    let want = 5.0 - 1.5 * 2f32.sqrt() * 0.4 * 9.81 / 0.2 * 0.05;
    let end = w.body_angular_velocity(b).unwrap().length();
    eprintln!("spinning box: {early} rad/s after 0.05 s (want {want}), {end:.2e} rad/s after 0.5 s");
    assert!((early - want).abs() < 0.05 * want, "spin after 0.05 s {early} rad/s, want {want} ± 5 %");
    assert!(end < 1e-2, "box still spinning at {end} rad/s after 0.5 s");
}

/// The bar of `cloth_bar` alone on its hinge (1 m × 6 cm × 6 cm, 2 kg,
/// hanging 0.5 m below a world-x hinge, released 1 rad from the vertical) for
/// `frames` frames. Returns the largest `|ω_x − ω_swing|` (rad/s, `ω_swing`
/// = the centre of mass's speed / 0.5 m: the one rotation a hinge allows),
/// the largest anchor gap (m) and the largest energy gain (J).
fn bar_on_hinge<R: smolpbd::Real>(substeps: u32, frames: u32) -> (f64, f64, f64) {
    let config = WorldConfig { substeps, iterations: 1, ..WorldConfig::default() };
    let mut w: World<R, 0, 0, 0, 1, 1, 1, 0> = World::new(config);
    let pivot = Vec3::new(R::ZERO, R::from_int(4), R::ZERO);
    let q = Quat::from_axis_angle(Vec3::X, R::ONE);
    let half = Vec3::new(R::HALF, R::from_ratio(3, 100), R::from_ratio(3, 100));
    let at = pivot + q.mul_vec3(-Vec3::Y) * R::HALF;
    let bar = w.add_body(BodyDesc::cuboid(at, half, R::from_ratio(5000, 9)).unwrap().with_orientation(q)).unwrap();
    let f1 = Frame::with_axis(pivot, Vec3::X);
    let f2 = Frame::with_axis(Vec3::new(R::ZERO, R::HALF, R::ZERO), Vec3::X);
    let kind = JointKind::Hinge { limits: None, motor: Motor::Off };
    let hinge = w.add_joint(JointDesc::new(kind, None, f1, Some(bar), f2)).unwrap();
    let f = |v: Vec3<R>| [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let energy = |w: &World<R, 0, 0, 0, 1, 1, 1, 0>| {
        let m = 1.0 / w.body_inv_mass(bar).unwrap().to_f64();
        let (x, v) = (f(w.body_position(bar).unwrap()), f(w.body_velocity(bar).unwrap()));
        let (om, l) = (f(w.body_angular_velocity(bar).unwrap()), f(w.body_angular_momentum(bar).unwrap()));
        0.5 * m * dot(v, v) + m * 9.81 * x[1] + 0.5 * dot(om, l)
    };
    let e0 = energy(&w);
    let (mut spin, mut gap, mut gain) = (0.0f64, 0.0f64, f64::MIN);
    for _ in 0..frames {
        w.step().unwrap();
        let v = f(w.body_velocity(bar).unwrap());
        let om = f(w.body_angular_velocity(bar).unwrap());
        spin = spin.max((om[0].abs() - dot(v, v).sqrt() / 0.5).abs());
        let (a1, a2) = w.joint_anchors(hinge).unwrap();
        let d = f(a1 - a2);
        gap = gap.max(dot(d, d).sqrt());
        gain = gain.max(energy(&w) - e0);
    }
    (spin, gap, gain)
}

#[test]
fn thin_bar_on_an_off_centre_hinge_swings_without_spinning_about_its_own_axis() {
    // The hinge sits 0.5 m off the bar's centre of mass and I_x = 1.2e-3
    // kg m², so the anchor's mobility is 400× larger tangentially than
    // radially. Solved along the gap direction alone, each correction pushed
    // the anchor sideways by up to 10× the gap: the joint opened by 1-5 cm and
    // the bar rattled about its own axis at 31 (f32) / 44 (Q16) rad/s, and in
    // Q16 the tiny multiplier c/w rounded to 0 (the bar turned in 6e-3 rad
    // jumps) and fed in up to +0.78 J by frame 10. Measured now (8
    // substeps, 60 frames): f32 spin error 1e-4 rad/s, gap 3e-7 m; Q16
    // 0.05 rad/s, 4 lsb. Tolerances (table): spin error 0.2 rad/s (5 % of
    // the 4.1 rad/s peak swing), gap 1e-5 m (f32, Q32) / 8 lsb = 1.2e-4 m
    // (Q16), energy gain 1e-2 J (f32, Q32: 0.2 % of the 4.5 J swing, the
    // solver's residual-error term; measured +3.4e-3 J at 16 substeps, the
    // spinning bar gained 0.78 J), also for Q16: since fixed-point bodies
    // keep their sub-lattice velocity (Bodies::update_velocities) gravity no
    // longer rounds to whole position steps (it gained +0.115 J in 60 frames
    // at 8 substeps before; measured now −4.8e-3 / −2.9e-3 / −6.0e-4 J at
    // 4 / 8 / 16 substeps).
    // (scalar, substeps, measured (spin, gap, gain), spin tol, gap tol, gain tol)
    type Row = (&'static str, u32, (f64, f64, f64), f64, f64, Option<f64>);
    let table: [Row; 7] = [
        ("f32", 8, bar_on_hinge::<f32>(8, 60), 0.2, 1e-5, Some(1e-2)),
        ("f32", 16, bar_on_hinge::<f32>(16, 60), 0.2, 1e-5, Some(1e-2)),
        ("q32", 8, bar_on_hinge::<smolpbd::Q32>(8, 60), 0.2, 1e-5, Some(1e-2)),
        ("q16", 4, bar_on_hinge::<smolpbd::Q16>(4, 60), 0.2, 1.2e-4, Some(1e-2)),
        ("q16", 8, bar_on_hinge::<smolpbd::Q16>(8, 60), 0.2, 1.2e-4, Some(1e-2)),
        ("q16", 16, bar_on_hinge::<smolpbd::Q16>(16, 60), 0.2, 1.2e-4, Some(1e-2)),
        ("f32", 4, bar_on_hinge::<f32>(4, 60), 0.2, 1e-5, Some(1e-2)),
    ];
    for (scalar, substeps, (spin, gap, gain), spin_tol, gap_tol, gain_tol) in table {
        println!("{scalar} x{substeps}: spin error {spin:.3e} rad/s, gap {gap:.2e} m, gain {gain:+.3e} J");
        assert!(spin < spin_tol, "{scalar} x{substeps}: spins {spin} rad/s about its own axis (tolerance {spin_tol})");
        assert!(gap < gap_tol, "{scalar} x{substeps}: hinge opened {gap} m (tolerance {gap_tol})");
        if let Some(tol) = gain_tol {
            assert!(gain < tol, "{scalar} x{substeps}: gained {gain} J (tolerance {tol})");
        }
    }
}

/// A 2 kg bar (the `cloth_bar` bar) with ten 10 g particles attached along
/// its axis, in zero gravity; the particles start at `v` ⊥ the bar, the bar
/// at rest. Returns (the bar's velocity along `v`, the total momentum along
/// `v`) after `frames` frames, m/s and kg m/s.
fn bar_dragged_by_particles<R: smolpbd::Real>(frames: u32) -> (f64, f64) {
    let config = WorldConfig { substeps: 8, iterations: 1, gravity: Vec3::ZERO, ..WorldConfig::default() };
    let mut w: World<R, 10, 0, 0, 0, 1, 10, 0> = World::new(config);
    let half = Vec3::new(R::HALF, R::from_ratio(3, 100), R::from_ratio(3, 100));
    let bar = w.add_body(BodyDesc::cuboid(Vec3::ZERO, half, R::from_ratio(5000, 9)).unwrap()).unwrap();
    let v = Vec3::new(R::ZERO, R::ZERO, R::ONE);
    let mut particles = [None; 10];
    for (k, slot) in particles.iter_mut().enumerate() {
        let at = Vec3::new(R::from_ratio(2 * k as i32 - 9, 20), R::ZERO, R::ZERO);
        let desc = smolpbd::ParticleDesc::new(at).with_mass(R::from_ratio(1, 100)).with_velocity(v);
        let p = w.add_particle(desc).unwrap();
        w.add_particle_attachment(p, bar, at, smolpbd::Stiffness::RIGID).unwrap();
        *slot = Some(p);
    }
    for _ in 0..frames {
        w.step().unwrap();
    }
    let vz = |v: Vec3<R>| v.z.to_f64();
    let bar_v = vz(w.body_velocity(bar).unwrap());
    let mut momentum = bar_v / w.body_inv_mass(bar).unwrap().to_f64();
    for p in particles.into_iter().flatten() {
        momentum += vz(w.velocity(p).unwrap()) / w.inv_mass(p).unwrap().to_f64();
    }
    (bar_v, momentum)
}

#[test]
fn heavy_bar_dragged_by_light_attached_particles_takes_their_momentum_in_every_scalar() {
    // Momentum conservation across a 1:200 mass ratio: the ten particles
    // carry 0.1 kg m/s and nothing external acts, so after 1 s bar and
    // particles move together at 0.1 / 2.1 = 0.04762 m/s. Every correction
    // moves the bar by 0.5/100.5 of the particle's gap, 0.014 lsb per
    // substep in Q16.16: it rounded to nothing, and the bar's velocity,
    // whole position steps per substep, moved in steps of 7.3 mm/s: it
    // ended at 0.0730 m/s with 0.153 kg m/s in total, momentum made from
    // rounding (+53 %), the same loss that made `cloth_bar` gain 7 J in 40
    // frames. Fixed-point bodies now keep the velocity of such corrections
    // (Bodies::update_velocities; measured f32 and Q32 0.04762 / 0.10000,
    // Q16 0.04774 / 0.10004). Tolerance 2 % of each (Q16: the mass 1/100 kg
    // is 655 lsb, 0.05 % off, the correction's share 0.5/100.5 is 326 lsb,
    // 0.15 %).
    let want_v = 0.1 / 2.1;
    let rows = [
        ("f32", bar_dragged_by_particles::<f32>(60)),
        ("q16", bar_dragged_by_particles::<smolpbd::Q16>(60)),
        ("q32", bar_dragged_by_particles::<smolpbd::Q32>(60)),
    ];
    for (scalar, (bar_v, momentum)) in rows {
        println!("{scalar}: bar {bar_v:.5} m/s (want {want_v:.5}), momentum {momentum:.5} kg m/s (want 0.1)");
        assert!((bar_v - want_v).abs() < 0.02 * want_v, "{scalar}: bar at {bar_v} m/s, want {want_v} ± 2 %");
        assert!((momentum - 0.1).abs() < 0.02 * 0.1, "{scalar}: total momentum {momentum}, want 0.1 ± 2 %");
    }
}

#[test]
fn angular_momentum_is_finite_for_an_inverse_inertia_whose_reciprocal_overflows() {
    // I⁻¹ = 10⁻⁴⁰ (subnormal, accepted by the API): 1/I⁻¹ is ∞ in f32.
    // At rest L is exactly zero; spinning about that axis it saturates at
    // ±f32::MAX (I ω is beyond f32's range), about another axis it is the
    // ordinary I ω. Rotated bodies too (the rotation of a near-MAX vector
    // must not overflow to ∞ − ∞).
    let inv_inertia = Vec3::new(1e-40, 1.0, 1.0);
    let q = Quat::from_axis_angle(Vec3::new(1.0, 1.0, 0.0), 0.7);
    let cases: [(Quat<f32>, Vec3<f32>); 4] = [
        (Quat::IDENTITY, Vec3::ZERO),
        (Quat::IDENTITY, Vec3::new(2.0, 0.0, 0.0)),
        (Quat::IDENTITY, Vec3::new(0.0, -3.0, 0.0)),
        (q, q.mul_vec3(Vec3::new(-5.0, 1.0, 0.0))),
    ];
    for (i, (q, om)) in cases.into_iter().enumerate() {
        let mut w = BodyWorld::new(zero_g());
        let d = BodyDesc {
            orientation: q,
            angular_velocity: om,
            inv_mass: 1.0,
            inv_inertia,
            ..BodyDesc::fixed(Vec3::ZERO)
        };
        let h = w.add_body(d).unwrap();
        let l = w.body_angular_momentum(h).unwrap();
        assert!(l.is_finite(), "case {i}: L = {l:?}");
        // (Scaled down first: rotating a vector near f32::MAX back would overflow.)
        let lb = q.conjugate().mul_vec3(l * 1e-30);
        match i {
            0 => assert_eq!(l, Vec3::ZERO, "at rest"),
            1 => assert_eq!(l, Vec3::new(f32::MAX, 0.0, 0.0), "saturated"),
            2 => assert_eq!(l, Vec3::new(0.0, -3.0, 0.0)),
            _ => {
                let lx = -f32::MAX * 1e-30;
                let off = lb.y.abs().max(lb.z.abs());
                assert!((lb.x - lx).abs() < 1e-5 * -lx && off < 1e-5 * -lx, "saturated, rotated: {lb:?}");
            }
        }
    }
}

#[test]
fn spin_survives_an_inverse_inertia_whose_reciprocal_overflows() {
    // I⁻¹ = (10⁻⁴⁰, 1, 1): the x axis has (nearly) infinite inertia and
    // 1/I⁻¹ is ∞ in f32. Torque-free, Euler's equations keep ω = (0, 2, 0)
    // and ω = (2, 0, 0) constant (ω̇_z = (I_x − I_y) ω_x ω_y / I_z with
    // ω_x or ω_y = 0). The gyroscopic step computed ∞ · 0 = NaN, the
    // orientation fell back and the speed clamp zeroed ω: the body stopped
    // dead in its first step, silently. Now it keeps spinning (the
    // gyroscopic update is skipped when it is not finite, and counted).
    for om in [Vec3::new(0.0, 2.0, 0.0), Vec3::new(2.0, 0.0, 0.0)] {
        let mut w = BodyWorld::new(zero_g());
        let d = BodyDesc {
            angular_velocity: om,
            inv_mass: 1.0,
            inv_inertia: Vec3::new(1e-40, 1.0, 1.0),
            ..BodyDesc::fixed(Vec3::ZERO)
        };
        let h = w.add_body(d).unwrap();
        for _ in 0..60 {
            w.step().unwrap();
        }
        let got = w.body_angular_velocity(h).unwrap();
        assert!((got - om).length() < 1e-4, "ω0 {om:?}: ω after 1 s {got:?}");
        // One second at 2 rad/s: a rotation by 2 rad about ω's axis.
        let q = w.body_orientation(h).unwrap();
        let want = Quat::from_axis_angle(om * 0.5, 2.0);
        assert!(q.dot(want).abs() > 1.0 - 1e-4, "ω0 {om:?}: q {q:?}, want {want:?}");
    }
}

/// A joint whose anchor on a rotated body lies near `f32::MAX` (the API
/// accepts any finite anchor): the world-space anchors `joint_anchors` reads
/// back are finite — the rotation of such a vector overflows in its
/// intermediate terms, which gave ±∞ — and equal the exact rotation within
/// 1e-6 relative (found by the load_state corpus under the fuzz targets'
/// read-back property).
#[test]
fn joint_anchors_read_back_finite_for_an_anchor_near_f32_max() {
    let mut w: BodyWorld = World::new(WorldConfig::default());
    let quarter = Quat::from_axis_angle(Vec3::X, core::f32::consts::FRAC_PI_2);
    let b =
        w.add_body(BodyDesc::sphere(Vec3::new(0.0, 1.0, 0.0), 0.5, 1000.0).unwrap().with_orientation(quarter)).unwrap();
    let far = Vec3::new(0.0, 3.0e38, 0.0);
    let j = w
        .add_joint(JointDesc::new(
            JointKind::Ball { swing: None, twist: None },
            None,
            Frame::at(Vec3::new(0.0, 1.0, 1.0)),
            Some(b),
            Frame::at(far),
        ))
        .unwrap();
    let (a1, a2) = w.joint_anchors(j).unwrap();
    assert_eq!(a1, Vec3::new(0.0, 1.0, 1.0));
    assert!(a2.is_finite(), "{a2:?}");
    // A quarter turn about x takes +y to +z: (0, 1, 3e38).
    assert!((a2.z / 3.0e38 - 1.0).abs() < 1e-6, "{a2:?}");
    assert!(a2.x.abs() < 1e32 && (a2.y - 1.0).abs() < 1e32, "{a2:?}");
}

/// A slider whose anchor sits near f32::MAX on both components off its axis
/// and far along it: `p₂ − p₁` overflows in the plain formula. The reading
/// stays finite and is the saturated anchors' separation along the axis
/// (the world x axis here), to a relative 1e-6.
#[test]
fn slider_position_reads_back_finite_for_an_anchor_near_f32_max() {
    // The reading of a slider from a world anchor `x1` to `x2` on a body at (0, 1, 0).
    let reading = |x1: f32, x2: Vec3<f32>| {
        let mut w: BodyWorld = World::new(WorldConfig::default());
        let b = w.add_body(BodyDesc::sphere(Vec3::new(0.0, 1.0, 0.0), 0.5, 1000.0).unwrap()).unwrap();
        let j = w
            .add_joint(JointDesc::new(
                JointKind::Prismatic { limits: None, motor: SliderMotor::Off },
                None,
                Frame::at(Vec3::new(x1, 0.0, 0.0)),
                Some(b),
                Frame::at(x2),
            ))
            .unwrap();
        w.slider_position(j).unwrap()
    };
    // 3e38 − (−3e38) = 6e38 > f32::MAX: the reading saturates at +MAX.
    assert_eq!(reading(-3.0e38, Vec3::new(3.0e38, f32::MAX, f32::MAX)), f32::MAX);
    let s = reading(1.0e38, Vec3::new(2.0e38, f32::MAX, f32::MAX));
    assert!((s / 1.0e38 - 1.0).abs() < 1e-6, "{s}");
}
