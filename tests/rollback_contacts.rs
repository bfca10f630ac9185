//! Rollback on a contact scene (after GGRS's `P2PSession` and
//! `SyncTestSession`, like `tests/rollback.rs`, whose rigid scene has
//! joints but no contacts): four boxes stacked on a plane, pushed by one
//! peer's impulses and hit by spheres the other peer throws and removes.
//! Two peers with input delay, "repeat last" prediction and rollback end
//! bit-identical to the no-latency run; rolling back k = 1..8 frames on
//! every frame re-simulates every frame to the same hash.

use crate::common::peer::{game, run_peers, sync_test, FrameInput, RING};
use crate::common::snap::snap;
use smolpbd::{BodyDesc, BodyHandle, Collider, Input, Shape, Vec3, World, WorldConfig};

/// Four boxes, two thrown spheres at most, one spare slot.
type W = World<f32, 1, 1, 1, 1, 8, 0, 96>;
const BOXES: usize = 4;
/// Frames: 600 in release as in `tests/rollback.rs`; fewer in debug, where a
/// contact step with 16-point manifolds is ~30× slower.
const FRAMES: usize = if cfg!(debug_assertions) { 150 } else { 600 };
const SYNC_FRAMES: usize = if cfg!(debug_assertions) { 60 } else { 300 };

struct Scene {
    world: W,
    boxes: [BodyHandle; BOXES],
}

fn scene() -> Scene {
    let config = WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() };
    let mut world = W::try_new(config).unwrap();
    world.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.0 })).unwrap();
    let h = 0.2;
    let boxes = core::array::from_fn(|k| {
        let at = Vec3::new(0.01 * k as f32, h + 2.0 * h * k as f32, 0.0);
        world.add_body(BodyDesc::cuboid(at, Vec3::splat(h), 500.0).unwrap()).unwrap()
    });
    Scene { world, boxes }
}

/// Each input is a function of the frame number and the handles the peer
/// sees (never of its predicted state: that would differ between peers).
/// Mostly nothing, so "repeat last" is often right and wrong right after
/// each input.
fn player_input(peer: usize, f: usize, s: &Scene) -> FrameInput {
    match peer {
        0 if f % 11 == 4 => {
            let k = (f / 11) % BOXES;
            let side = if (f / 11).is_multiple_of(2) { 1.0 } else { -1.0 };
            let point = Vec3::new(0.0, 0.2 + 0.4 * k as f32, 0.1);
            Some(Input::BodyImpulse { body: s.boxes[k], impulse: Vec3::new(6.0 * side, 1.0, 2.0), point })
        }
        1 if f % 90 == 20 => {
            // A 0.1 m sphere thrown at the stack at 5 m/s (it lands in slot 4).
            let d = BodyDesc::sphere(Vec3::new(-1.5, 0.5, 0.05), 0.1, 2000.0).unwrap();
            Some(Input::AddBody(d.with_velocity(Vec3::new(5.0, 1.0, 0.0))))
        }
        1 if f % 90 == 70 => {
            s.world.bodies().map(|(h, ..)| h).find(|h| h.index() == BOXES as u32).map(Input::RemoveBody)
        }
        _ => None,
    }
}

/// Peer 0's input first, then peer 1's (the order is part of the protocol);
/// a rejected input leaves the world unchanged on every peer alike.
fn advance(w: &mut W, inputs: [&FrameInput; 2]) {
    for i in inputs.into_iter().flatten() {
        let _ = w.apply(i);
    }
    w.step().unwrap();
}

/// The no-latency run: hashes after every frame, the final snapshot.
fn reference(frames: usize) -> (Vec<u64>, Vec<u8>) {
    let mut s = scene();
    let (mut hashes, mut contacts, mut thrown) = (Vec::new(), 0u64, 0);
    for f in 0..frames {
        let (a, b) = (player_input(0, f, &s), player_input(1, f, &s));
        thrown += usize::from(matches!(b, Some(Input::AddBody(_))));
        advance(&mut s.world, [&a, &b]);
        let found = s.world.last_stats().contacts_found;
        // Four stacked boxes touch the plane and each other: a face of at
        // least four points per touching pair (4 pairs), found once a frame.
        assert!(found >= 16, "frame {f}: only {found} contacts: not a contact scene");
        contacts += u64::from(found);
        hashes.push(s.world.state_hash());
    }
    assert_eq!(thrown, frames / 90 + usize::from(frames % 90 > 20), "spheres thrown");
    assert!(contacts > 0);
    (hashes, snap(&s.world))
}

/// The game of this file for the session of `tests/common/peer.rs`.
struct Stack;
game!(Stack);

#[test]
fn two_peers_with_input_delay_and_rollback_in_a_contact_scene_end_identical_to_the_no_latency_run() {
    let (hashes, bytes) = reference(FRAMES);
    for delay in [1, 3, RING - 1] {
        let peers = run_peers::<Stack>(delay, FRAMES);
        for p in &peers {
            assert_eq!(p.s.world.state_hash(), hashes[FRAMES - 1], "peer {} with delay {delay}: final hash", p.id);
            assert_eq!(snap(&p.s.world), bytes, "peer {} with delay {delay}: final snapshot", p.id);
            // Every input and the frame after it are mispredicted: peer 0's
            // impulses every 11 frames, peer 1's throws and removals.
            let want = if p.id == 0 { FRAMES / 90 * 2 } else { FRAMES / 11 };
            assert!(p.rollbacks >= want, "peer {} delay {delay}: {} rollbacks, want >= {want}", p.id, p.rollbacks);
        }
    }
}

#[test]
fn rolling_back_k_frames_on_every_frame_of_a_contact_scene_matches_the_straight_run_for_k_1_to_8() {
    let (hashes, bytes) = reference(SYNC_FRAMES);
    for k in 1..=8 {
        sync_test::<Stack>(k, &hashes, &bytes);
    }
}
