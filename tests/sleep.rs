//! Sleeping rigid bodies and islands (issue 14, item 3), in every scalar.
//!
//! Each check states its property and tolerance. The worlds use the
//! canonical stack's settings (16 substeps × 1) with `sleep_frames = 30`.

use smolpbd::{
    BodyDesc, BodyHandle, Collider, Frame, JointDesc, JointKind, Real, RestoreError, Shape, Vec3, World, WorldConfig,
};

/// 2 particle slots, 4 colliders, 32 bodies, 8 joints, 512 body contacts.
type W<R> = World<R, 2, 1, 1, 4, 32, 8, 512>;

use crate::common::per_scalar;

per_scalar!(
    a_resting_stack_falls_asleep_and_then_does_not_change,
    a_sphere_dropped_on_a_sleeping_stack_wakes_it,
    separate_islands_sleep_and_wake_apart,
    api_calls_wake_a_body_with_its_island,
    removing_the_ground_wakes_everything,
    a_jointed_chain_sleeps_and_wakes_as_one_island,
    a_snapshot_of_sleeping_bodies_restores_and_continues_identically,
);

fn r<R: Real>(x: f64) -> R {
    R::from_f64(x)
}

/// Q16.16 raises the angular sleep speed to 0.1 rad/s: a resting box's ω
/// hovers within a few orientation steps there (one step of `q` is
/// `2 lsb / h` = 0.029 rad/s at 16 substeps; measured up to 0.042 rad/s in
/// a resting 5-box stack), so the default 0.05 almost never holds for 30
/// frames in a row on all five (see `WorldConfig::sleep_angular_speed`).
fn config<R: Real>(sleep_frames: u32) -> WorldConfig<R> {
    let d = WorldConfig::default();
    let ang = if matches!(R::KIND, smolpbd::ScalarKind::Q16_16) { r(0.1) } else { d.sleep_angular_speed };
    WorldConfig { substeps: 16, iterations: 1, sleep_frames, sleep_angular_speed: ang, ..d }
}

/// A world with a ground plane and a stack of `n` 0.5 m cubes at `x`.
fn stack<R: Real>(w: &mut W<R>, x: f64, n: usize) -> Vec<BodyHandle> {
    (0..n)
        .map(|k| {
            let at = Vec3::new(r(x), r(0.25 + 0.5 * k as f64), R::ZERO);
            w.add_body(BodyDesc::cuboid(at, Vec3::splat(r(0.25)), r(1000.0)).unwrap()).unwrap()
        })
        .collect()
}

fn world<R: Real>(sleep_frames: u32) -> (Box<W<R>>, smolpbd::ColliderHandle) {
    let mut w = Box::new(W::<R>::new(config(sleep_frames)));
    let g = w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO })).unwrap();
    (w, g)
}

fn asleep<R: Real>(w: &W<R>, hs: &[BodyHandle]) -> usize {
    hs.iter().filter(|&&h| w.is_body_sleeping(h).unwrap()).count()
}

/// Frames until every body of `hs` sleeps (at most `limit`).
fn until_asleep<R: Real>(w: &mut W<R>, hs: &[BodyHandle], limit: u32) -> Option<u32> {
    for f in 1..=limit {
        w.step().unwrap();
        if asleep(w, hs) == hs.len() {
            return Some(f);
        }
    }
    None
}

fn poses<R: Real>(w: &W<R>, hs: &[BodyHandle]) -> Vec<(Vec3<R>, smolpbd::Quat<R>)> {
    hs.iter().map(|&h| (w.body_position(h).unwrap(), w.body_orientation(h).unwrap())).collect()
}

fn a_resting_stack_falls_asleep_and_then_does_not_change<R: Real>() {
    // Five boxes at rest: with sleep_frames = 30 all sleep within 2 s (they
    // settle in a few frames, then need 30 calm frames), together (one
    // island: the same frame for all). Asleep, 120 more frames change no
    // bit of any pose and the velocities read zero. Off (0, the default),
    // nothing sleeps in the same 2 s.
    let (mut off, _) = world::<R>(0);
    let hs_off = stack(&mut off, 0.0, 5);
    assert_eq!(until_asleep(&mut off, &hs_off, 120), None, "sleeping is off by default");
    let (mut w, _) = world::<R>(30);
    let hs = stack(&mut w, 0.0, 5);
    let f = until_asleep(&mut w, &hs, 120).expect("the stack sleeps within 2 s");
    assert!(f >= 30, "asleep after {f} frames, before 30 calm frames");
    let before = poses(&w, &hs);
    for _ in 0..120 {
        w.step().unwrap();
    }
    assert_eq!(poses(&w, &hs), before, "a sleeping body moved");
    for &h in &hs {
        assert_eq!(w.body_velocity(h).unwrap(), Vec3::ZERO);
        assert_eq!(w.body_angular_velocity(h).unwrap(), Vec3::ZERO);
    }
}

fn a_sphere_dropped_on_a_sleeping_stack_wakes_it<R: Real>() {
    // A 0.2 m cube added 1 m above the sleeping stack wakes the whole
    // stack in the frame its contact is found (before it lands: the margin
    // is speculative), the stack carries it (the top box sinks by less than
    // 1 cm, 2 cm in Q16.16) and everything falls asleep again within 4 s.
    let (mut w, _) = world::<R>(30);
    let hs = stack(&mut w, 0.0, 5);
    until_asleep(&mut w, &hs, 120).expect("asleep");
    let top_y = w.body_position(hs[4]).unwrap().y.to_f64();
    let cube = BodyDesc::cuboid(Vec3::new(R::ZERO, r(2.5 + 1.0 + 0.1), R::ZERO), Vec3::splat(r(0.1)), r(1000.0));
    let b = w.add_body(cube.unwrap()).unwrap();
    let mut woke = None;
    for f in 1..=60 {
        w.step().unwrap();
        if asleep(&w, &hs) == 0 {
            woke = Some(f);
            break;
        }
        assert_eq!(asleep(&w, &hs), hs.len(), "frame {f}: the island woke in part");
    }
    let woke = woke.expect("the falling cube wakes the stack");
    let fall = (2.0 * 1.0 / 9.81f64).sqrt() * 60.0;
    assert!(f64::from(woke) <= fall + 1.0, "woke at frame {woke}, the cube lands near frame {fall:.0}");
    let mut all = hs.clone();
    all.push(b);
    until_asleep(&mut w, &all, 240).expect("asleep again within 4 s");
    let sink = top_y - w.body_position(hs[4]).unwrap().y.to_f64();
    let bound = if matches!(R::KIND, smolpbd::ScalarKind::Q16_16) { 0.02 } else { 0.01 };
    assert!(sink.abs() < bound, "top box moved {sink} m");
    assert!(w.body_position(b).unwrap().y.to_f64() > 2.55, "the cube rests on the stack");
}

fn separate_islands_sleep_and_wake_apart<R: Real>() {
    // Two stacks 3 m apart are two islands: waking one through the API
    // leaves the other asleep; an impulse on one lets the other sleep on.
    let (mut w, _) = world::<R>(30);
    let a = stack(&mut w, -1.5, 3);
    let b = stack(&mut w, 1.5, 3);
    let mut all = a.clone();
    all.extend(&b);
    until_asleep(&mut w, &all, 120).expect("asleep");
    w.wake_body(a[1]).unwrap();
    assert_eq!(asleep(&w, &a), 0, "waking one box wakes its island");
    assert_eq!(asleep(&w, &b), b.len(), "the other island sleeps on");
    w.step().unwrap();
    assert_eq!(asleep(&w, &b), b.len());
}

fn api_calls_wake_a_body_with_its_island<R: Real>() {
    // Each call that changes a body wakes its island; a body that may not
    // sleep keeps its island awake; a dynamic body's force wakes it.
    type Call<R> = fn(&mut W<R>, BodyHandle);
    let calls: [(&str, Call<R>); 6] = [
        ("wake_body", |w, h| w.wake_body(h).unwrap()),
        ("apply_body_force", |w, h| w.apply_body_force(h, Vec3::new(R::ONE, R::ZERO, R::ZERO)).unwrap()),
        ("apply_body_impulse", |w, h| {
            let at = w.body_position(h).unwrap();
            w.apply_body_impulse(h, Vec3::new(R::ONE, R::ZERO, R::ZERO), at).unwrap()
        }),
        ("set_body_velocity", |w, h| w.set_body_velocity(h, Vec3::ZERO, Vec3::ZERO).unwrap()),
        ("set_body_pose", |w, h| {
            let (x, q) = (w.body_position(h).unwrap(), w.body_orientation(h).unwrap());
            w.set_body_pose(h, x, q).unwrap()
        }),
        ("set_body_can_sleep(false)", |w, h| w.set_body_can_sleep(h, false).unwrap()),
    ];
    for (name, call) in calls {
        let (mut w, _) = world::<R>(30);
        let hs = stack(&mut w, 0.0, 3);
        until_asleep(&mut w, &hs, 120).expect("asleep");
        call(&mut w, hs[2]);
        assert_eq!(asleep(&w, &hs), 0, "{name} left part of the island asleep");
    }
    let (mut w, _) = world::<R>(30);
    let hs = stack(&mut w, 0.0, 3);
    w.set_body_can_sleep(hs[0], false).unwrap();
    assert!(!w.body_can_sleep(hs[0]).unwrap());
    assert_eq!(until_asleep(&mut w, &hs, 120), None, "a body that may not sleep keeps its island awake");
    w.set_body_can_sleep(hs[0], true).unwrap();
    until_asleep(&mut w, &hs, 120).expect("asleep once allowed");
}

fn removing_the_ground_wakes_everything<R: Real>() {
    // With its ground gone, a sleeping stack wakes and falls: after 0.5 s
    // the bottom box has fallen ½ g t² ≈ 1.23 m (within 5 %).
    let (mut w, g) = world::<R>(30);
    let hs = stack(&mut w, 0.0, 3);
    until_asleep(&mut w, &hs, 120).expect("asleep");
    let y0 = w.body_position(hs[0]).unwrap().y.to_f64();
    w.remove_collider(g).unwrap();
    assert_eq!(asleep(&w, &hs), 0);
    for _ in 0..30 {
        w.step().unwrap();
    }
    let fell = y0 - w.body_position(hs[0]).unwrap().y.to_f64();
    let expected = 0.5 * 9.81 * 0.25;
    assert!((fell - expected).abs() < 0.05 * expected, "fell {fell} m, expected {expected}");
}

fn a_jointed_chain_sleeps_and_wakes_as_one_island<R: Real>() {
    // Four boxes hanging in a ball-joint chain from the world, at rest: the
    // chain sleeps as one island; an impulse on the lowest link wakes every
    // link (joints join islands), and the chain swings (the top link moves).
    let (mut w, _) = world::<R>(30);
    let mut hs = Vec::new();
    let mut prev = None;
    for k in 0..4 {
        let at = Vec3::new(R::ZERO, r(5.0 - 0.5 * k as f64), R::ZERO);
        let h = w.add_body(BodyDesc::cuboid(at, Vec3::new(r(0.05), r(0.2), r(0.05)), r(1000.0)).unwrap()).unwrap();
        let f1 = match prev {
            None => Frame::at(Vec3::new(R::ZERO, r(5.25), R::ZERO)),
            Some(_) => Frame::at(Vec3::new(R::ZERO, r(-0.25), R::ZERO)),
        };
        let kind = JointKind::Ball { swing: None, twist: None };
        w.add_joint(JointDesc::new(kind, prev, f1, Some(h), Frame::at(Vec3::new(R::ZERO, r(0.25), R::ZERO)))).unwrap();
        prev = Some(h);
        hs.push(h);
    }
    until_asleep(&mut w, &hs, 240).expect("the hanging chain sleeps");
    let top = w.body_position(hs[0]).unwrap();
    let low = hs[3];
    let at = w.body_position(low).unwrap();
    w.apply_body_impulse(low, Vec3::new(r(5.0), R::ZERO, R::ZERO), at).unwrap();
    assert_eq!(asleep(&w, &hs), 0, "an impulse on one link wakes the chain");
    for _ in 0..30 {
        w.step().unwrap();
    }
    assert!(w.body_position(hs[0]).unwrap() != top, "the top link swings");
}

fn a_snapshot_of_sleeping_bodies_restores_and_continues_identically<R: Real>() {
    // A snapshot taken while the stack sleeps restores byte-exact (the
    // sleep state is in the state hash), and both worlds give the same hash
    // for 120 frames in which a sphere wakes the stack. A snapshot in
    // which a static body claims to sleep is rejected, the world unchanged.
    let (mut w, _) = world::<R>(30);
    let hs = stack(&mut w, 0.0, 4);
    until_asleep(&mut w, &hs, 120).expect("asleep");
    let mut buf = vec![0u8; 1 << 16];
    let n = w.snapshot(&mut buf).unwrap();
    let (mut v, _) = world::<R>(30);
    v.restore(&buf[..n]).unwrap();
    assert_eq!(v.state_hash(), w.state_hash());
    let awake_hash = {
        let (mut u, _) = world::<R>(30);
        u.restore(&buf[..n]).unwrap();
        u.wake_body(hs[0]).unwrap();
        u.state_hash()
    };
    assert_ne!(awake_hash, w.state_hash(), "sleep state is part of the hash");
    let ball = BodyDesc::sphere(Vec3::new(R::ZERO, r(2.5), R::ZERO), r(0.2), r(1000.0)).unwrap();
    w.add_body(ball).unwrap();
    v.add_body(ball).unwrap();
    for f in 0..120 {
        w.step().unwrap();
        v.step().unwrap();
        assert_eq!(v.state_hash(), w.state_hash(), "frame {f}");
    }
    // A static body flagged asleep: flip bit 2 of the flags byte of a body
    // slot that holds a static body (none here: add one and re-snapshot).
    let (mut s, _) = world::<R>(30);
    let fixed = s.add_body(BodyDesc::fixed(Vec3::ZERO)).unwrap();
    let _ = fixed;
    let n = s.snapshot(&mut buf).unwrap();
    let good = buf[..n].to_vec();
    // The flags byte is the 5th byte of the first body record; find the
    // record by trying each offset whose byte is exactly ALIVE (1) and
    // checking that setting the sleep bit makes the restore fail while the
    // CRC is fixed up: the restore must reject it as an invalid tag.
    let mut rejected = false;
    for at in 52..n - 4 {
        if good[at] != 1 {
            continue;
        }
        let mut bad = good.clone();
        bad[at] |= 4;
        let crc = crc32(&bad[..n - 4]);
        bad[n - 4..n].copy_from_slice(&crc.to_le_bytes());
        let before = s.state_hash();
        if let Err(RestoreError::InvalidTag) = s.restore(&bad) {
            assert_eq!(s.state_hash(), before, "a failed restore changed the world");
            rejected = true;
        }
    }
    assert!(rejected, "a sleeping static body was accepted");
}

/// CRC-32 (IEEE, reflected), as the snapshot trailer.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 { (c >> 1) ^ 0xEDB8_8320 } else { c >> 1 };
        }
    }
    !c
}
