//! Rollback netcode on top of snapshots and inputs (the session of
//! `tests/common/peer.rs`, after GGRS's `P2PSession` and `SyncTestSession`)
//! on a scene with particles, constraints, bodies and joints: both peers must
//! end bit-identical to a run that had every input at once.

use crate::common::peer::{game, run_peers, sync_test, FrameInput, RING};
use crate::common::snap::snap;
use smolpbd::{
    Applied, BodyDesc, BodyHandle, ConstraintHandle, DistanceKind, Frame, Input, JointDesc, JointHandle, JointKind,
    Motor, ParticleDesc, ParticleHandle, Quat, Stiffness, Vec3, World, WorldConfig,
};

type W = World<f32, 24, 24, 8, 1, 4, 4, 4>;
const FRAMES: usize = 600;
const LINKS: usize = 16;

/// The scene: a 16-particle chain whose top is kinematic (driven by peer 1)
/// and whose end is attached to a target point (driven by peer 0); and a
/// kinematic paddle body (driven by peer 1) with a box hanging from it on a
/// hinge (motor, impulses, poses, extra joints and bodies from peer 0).
struct Scene {
    world: W,
    top: ParticleHandle,
    middle: ParticleHandle,
    attachment: ConstraintHandle,
    paddle: BodyHandle,
    boxb: BodyHandle,
    hinge: JointHandle,
}

thread_local! {
    /// Peer 1 moves the kinematic paddle on every `PADDLE_PERIOD`-th frame
    /// and the chain's top on the others. 2 keeps the paddle's kept
    /// velocity bounded (each target undoes one frame of drift); see the
    /// ignored test at the end for 3.
    static PADDLE_PERIOD: std::cell::Cell<usize> = const { std::cell::Cell::new(2) };
}

/// Where the box hangs when at rest.
const BOX_AT: Vec3<f32> = Vec3::new(0.0, 0.5, -2.0);

fn scene() -> Scene {
    let config = WorldConfig { substeps: 4, iterations: 1, particle_collisions: false, ..WorldConfig::default() };
    let mut world = W::try_new(config).unwrap();
    let top = world.add_particle(ParticleDesc::new(Vec3::new(0.0, 3.0, 0.0)).fixed()).unwrap();
    let mut prev = top;
    let mut middle = top;
    for i in 1..LINKS {
        let p = world
            .add_particle(ParticleDesc::new(Vec3::new(0.1 * i as f32, 3.0, 0.0)).with_mass(0.1).with_radius(0.02))
            .unwrap();
        world.add_distance(prev, p, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        if i == LINKS / 2 {
            middle = p;
        }
        prev = p;
    }
    let attachment = world.add_attachment(prev, Vec3::new(1.5, 3.0, 0.0), Stiffness::Pbd(0.2)).unwrap();
    let paddle = world.add_body(BodyDesc::fixed(Vec3::new(0.0, 1.0, -2.0))).unwrap();
    let boxb = world.add_body(BodyDesc::cuboid(BOX_AT, Vec3::splat(0.2), 500.0).unwrap()).unwrap();
    let kind = JointKind::Hinge { limits: None, motor: Motor::Off };
    let desc =
        JointDesc::new(kind, Some(paddle), Frame::at(Vec3::new(0.0, -0.3, 0.0)), Some(boxb), Frame::at(Vec3::Y * 0.2));
    let hinge = world.add_joint(desc).unwrap();
    Scene { world, top, middle, attachment, paddle, boxb, hinge }
}

/// A deterministic "player": mostly held inputs (so predicting "same as
/// last" is often right), with changes, impulses, spawns and removals that
/// make it wrong.
fn player_input(peer: usize, f: usize, s: &Scene) -> FrameInput {
    let r = (f as u32).wrapping_mul(2_654_435_761).rotate_left(peer as u32 * 7 + 3);
    let level = (f / 9 + (r as usize >> 29)) % 5; // changes every ~9 frames
    match peer {
        0 => {
            // Rigid-body inputs; a spawned joint (slot 1) and body (slot 2)
            // are removed by the handle the game sees, like the ball below.
            if f % 97 == 20 {
                let tether = JointKind::Distance { rest: 0.6, kind: DistanceKind::MaxLength };
                let d = JointDesc::new(
                    tether,
                    Some(s.boxb),
                    Frame::at(Vec3::ZERO),
                    None,
                    Frame::at(Vec3::new(0.3, 0.4, -2.0)),
                );
                return Some(Input::AddJoint(d));
            }
            if f % 97 == 60 {
                return s.world.joints().map(|(h, _)| h).find(|h| h.index() == 1).map(Input::RemoveJoint);
            }
            if f % 97 == 30 {
                let ball = BodyDesc::sphere(Vec3::new(1.0, 2.0, -2.0), 0.1, 800.0).unwrap();
                return Some(Input::AddBody(ball.with_velocity(Vec3::new(0.0, 1.0, 0.0))));
            }
            if f % 97 == 70 {
                return s.world.bodies().map(|(h, ..)| h).find(|h| h.index() == 2).map(Input::RemoveBody);
            }
            if f % 151 == 100 {
                return Some(Input::BodyPose { body: s.boxb, position: BOX_AT, orientation: Quat::IDENTITY });
            }
            if f % 53 == 26 {
                let spin = Vec3::new(0.1 * level as f32, 0.0, 0.0);
                return Some(Input::BodyVelocity { body: s.boxb, velocity: Vec3::ZERO, angular_velocity: spin });
            }
            if f % 29 == 17 {
                let motor = Motor::Velocity { speed: 0.5 * level as f32 - 1.0, max_torque: 2.0 };
                return Some(Input::HingeMotor { joint: s.hinge, motor });
            }
            if f % 11 == 7 && f % 97 != 40 {
                let point = BOX_AT + Vec3::new(0.0, 0.0, 0.2);
                return Some(Input::BodyImpulse { body: s.boxb, impulse: Vec3::new(0.5, 0.0, 0.0), point });
            }
            if f % 97 == 40 {
                // Spawn a ball (it lands in slot 16, with a new generation each time).
                let d = ParticleDesc::new(Vec3::new(0.5, 4.0, 0.0)).with_radius(0.05).with_mass(0.2);
                Some(Input::AddParticle(d))
            } else if f % 97 == 80 {
                // Remove the ball, named as a game would: by the handle it
                // sees in its world (spawns are this peer's own inputs, so the
                // ball is there in every peer's world, predicted or not).
                let ball = s.world.particles().map(|(h, _, _)| h).find(|h| h.index() as usize == LINKS);
                ball.map(Input::RemoveParticle)
            } else if f % 13 == 5 {
                Some(Input::Impulse { particle: s.middle, impulse: Vec3::new(0.0, 0.05, 0.02) })
            } else if f % 4 == 3 {
                None
            } else {
                let t = Vec3::new(1.5, 3.0 - 0.2 * level as f32, 0.1 * level as f32);
                Some(Input::AttachmentTarget { constraint: s.attachment, target: t })
            }
        }
        _ if f % PADDLE_PERIOD.with(|p| p.get()) == 1 => {
            let position = Vec3::new(0.1 * level as f32, 1.0, -2.0);
            Some(Input::BodyKinematicTarget { body: s.paddle, position, orientation: Quat::IDENTITY })
        }
        _ => Some(Input::KinematicTarget { particle: s.top, target: Vec3::new(0.05 * level as f32, 3.0, 0.0) }),
    }
}

/// Applies both peers' inputs (peer 0 first: the order is part of the
/// protocol) and steps. An input the world rejects (say, removing a particle
/// that a mispredicted frame never spawned) is an error that leaves the
/// world unchanged, identically on every peer, so it is simply skipped.
fn advance(w: &mut W, inputs: [&FrameInput; 2]) -> [Option<Applied>; 2] {
    let out = inputs.map(|i| i.as_ref().and_then(|i| w.apply(i).ok()));
    w.step().unwrap();
    out
}

/// The no-latency run: every input known at once. Returns the hash after
/// every frame and the final snapshot.
fn reference(frames: usize) -> (Vec<u64>, Vec<u8>) {
    let mut s = scene();
    let mut hashes = Vec::new();
    let (mut spawned, mut removed, mut bodies, mut gone, mut joints) = (0, 0, 0, 0, 0);
    for f in 0..frames {
        let (a, b) = (player_input(0, f, &s), player_input(1, f, &s));
        let joints_before = s.world.joint_count();
        for r in advance(&mut s.world, [&a, &b]).into_iter().flatten() {
            match r {
                Applied::Added(_) => spawned += 1,
                Applied::Removed { .. } => removed += 1,
                Applied::AddedBody(_) => bodies += 1,
                Applied::RemovedBody { .. } => gone += 1,
                Applied::AddedJoint(_) => joints += 1,
                _ => {}
            }
        }
        if matches!(a, Some(Input::RemoveJoint(_))) {
            assert_eq!(s.world.joint_count() + 1, joints_before, "frame {f}: the tether was removed");
        }
        hashes.push(s.world.state_hash());
    }
    // The paddle driven every second frame stays near its targets (within
    // 1 m of x ∈ [0, 0.4]), and the box near the paddle (hinge 0.5 m).
    for (h, x, _, _) in s.world.bodies() {
        assert!(x.is_finite() && x.x.abs() < 2.0, "body {h:?} at {x:?} after {frames} frames");
    }
    // The scripted spawns and removals really happen (600 / 97 of each).
    let times = |at: usize| frames / 97 + (frames % 97 > at) as usize;
    assert_eq!((spawned, removed), (times(40), times(80)), "particle spawns and removals");
    assert_eq!((bodies, gone, joints), (times(30), times(70), times(20)), "body and joint spawns and removals");
    (hashes, snap(&s.world))
}

/// The game of this file for the session of `tests/common/peer.rs`.
struct Rigid;
game!(Rigid);

#[test]
fn two_peers_with_input_delay_and_rollback_end_identical_to_the_no_latency_run() {
    let (hashes, bytes) = reference(FRAMES);
    for delay in [1, 2, 4, RING - 1] {
        let peers = run_peers::<Rigid>(delay, FRAMES);
        for p in &peers {
            assert_eq!(p.frame, FRAMES);
            assert_eq!(p.remote.len(), FRAMES, "every remote input arrived");
            assert_eq!(p.s.world.state_hash(), hashes[FRAMES - 1], "peer {} with delay {delay}: final hash", p.id);
            assert_eq!(snap(&p.s.world), bytes, "peer {} with delay {delay}: final snapshot", p.id);
            // The test exercised rollback: predictions were wrong, many times.
            assert!(p.rollbacks >= 20, "peer {} delay {delay}: only {} rollbacks", p.id, p.rollbacks);
            assert!(p.resimulated >= p.rollbacks);
        }
    }
}

#[test]
fn without_rollback_a_misprediction_desyncs_the_peers() {
    // The control experiment: the same link with predictions never corrected
    // ends away from the reference, so the test above is not vacuous.
    let (hashes, _) = reference(FRAMES);
    let mut s = scene();
    let mut last_remote: FrameInput = None;
    for f in 0..FRAMES {
        let mine = player_input(0, f, &s);
        if f >= 2 {
            last_remote = player_input(1, f - 2, &s); // two frames late, never fixed
        }
        advance(&mut s.world, [&mine, &last_remote]);
    }
    assert_ne!(s.world.state_hash(), hashes[FRAMES - 1]);
}

#[test]
fn rolling_back_k_frames_on_every_frame_matches_the_straight_run_for_k_1_to_8() {
    let (hashes, bytes) = reference(FRAMES);
    for k in 1..=8 {
        sync_test::<Rigid>(k, &hashes, &bytes);
    }
}

/// Open finding (the body step, src/body/): a kinematic body that gets a
/// target only every third frame keeps its last velocity in between (as
/// documented for kinematic bodies and particles), so each target must undo
/// twice the previous drift and the velocity doubles every cycle (×−2).
/// Here the world's own snapshot is rejected as `NonFinite` at frame 379
/// (∞ entered the state); with targets on frames 0, 3, 6, ... the paddle is
/// at 3·10²⁰ m by frame 210, the box hinged to it has the zero quaternion
/// and restore rejects it as `Invalid(InvalidSize)`. Either way the step
/// produced a state that restore refused: bodies were not clamped to
/// `bounds` or `max_speed` as particles are. Fixed: they are now (the
/// paddle's velocity still grows until the speed clamp holds it).
#[test]
fn a_kinematic_body_targeted_every_third_frame_stays_restorable() {
    PADDLE_PERIOD.with(|p| p.set(3));
    let mut s = scene();
    for f in 0..FRAMES {
        let (a, b) = (player_input(0, f, &s), player_input(1, f, &s));
        advance(&mut s.world, [&a, &b]);
        assert_eq!(W::check_snapshot(&snap(&s.world)), Ok(()), "frame {f}: the world's own snapshot is rejected");
    }
}
