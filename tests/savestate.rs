//! Rollback save states (`World::save_state` / `World::load_state`): a load
//! gives back the saved world bit for bit and it steps on exactly as the
//! uninterrupted world, whatever inputs came between; a save of another
//! topology, world or layout, and damaged bytes, are rejected with the world
//! unchanged.

use crate::common::per_scalar;
use crate::common::snap::snap;
use smolpbd::joint::{Joint, Motor};
use smolpbd::savestate::{SAVE_HEADER_BYTES, SAVE_MAGIC};
use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::{
    BodyDesc, Constraint, DistanceKind, Error, Frame, JointDesc, JointKind, ParticleDesc, Real, RestoreError,
    SnapshotError, Stiffness, Vec3, World, WorldConfig, Q16,
};

/// Frames before the save (sleeping on, so the rigid scenes have bodies
/// asleep by then) and frames compared after it.
const BEFORE: usize = 60;
const AFTER: usize = 30;

fn save<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
) -> Vec<u8> {
    let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SAVE_STATE_MAX_BYTES];
    let n = w.save_state(&mut buf).expect("SAVE_STATE_MAX_BYTES always suffices");
    assert_eq!(n, w.state_size());
    buf.truncate(n);
    buf
}

/// Every kind of input the save must undo: configuration, damping groups,
/// particle velocity, force, mass, kinematic target, attachment targets,
/// body velocity, force, target, sleep flags, hinge motors.
fn perturb<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
) {
    let one = R::ONE;
    let mut config = *w.config();
    config.gravity *= one + one;
    config.iterations += 1;
    w.set_config(config).unwrap();
    w.set_group_damping(1, R::HALF).unwrap();
    let handles: Vec<_> = w.particles().map(|(h, ..)| h).take(3).collect();
    for h in handles {
        w.set_velocity(h, Vec3::new(one, one, one)).unwrap();
        w.apply_force(h, Vec3::new(one, R::ZERO, one)).unwrap();
        w.set_inv_mass(h, R::ZERO).unwrap();
        w.set_kinematic_target(h, Vec3::new(R::ZERO, one, R::ZERO)).unwrap();
    }
    let attachments: Vec<_> =
        w.constraints().filter(|(_, c)| matches!(c, Constraint::Attachment(_))).map(|(h, _)| h).collect();
    for h in attachments {
        w.set_attachment_target(h, Vec3::new(one, one, R::ZERO)).unwrap();
    }
    let bodies: Vec<_> = w.bodies().map(|(h, ..)| h).take(3).collect();
    for h in bodies {
        w.wake_body(h).unwrap();
        w.set_body_velocity(h, Vec3::new(one, R::ZERO, R::ZERO), Vec3::new(R::ZERO, one, R::ZERO)).unwrap();
        w.apply_body_force(h, Vec3::new(R::ZERO, one, R::ZERO)).unwrap();
        w.set_body_can_sleep(h, false).unwrap();
    }
    let hinges: Vec<_> = w.joints().filter(|(_, j)| matches!(j, Joint::Hinge(_))).map(|(h, _)| h).collect();
    for h in hinges {
        w.set_hinge_motor(h, Motor::Velocity { speed: one, max_torque: one }).unwrap();
    }
}

/// Saves at frame `BEFORE`, records `AFTER` hashes, perturbs the world with
/// inputs, loads, and checks the saved state came back (hash and snapshot
/// bytes) and the same hashes follow.
fn check_scene<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
    what: &str,
) -> usize {
    let config = WorldConfig { sleep_frames: 10, ..*w.config() };
    w.set_config(config).unwrap();
    for _ in 0..BEFORE {
        w.step().unwrap();
    }
    let sleeping = w.bodies().filter(|(h, ..)| w.is_body_sleeping(*h).unwrap()).count();
    let saved = save(w);
    let (hash, bytes) = (w.state_hash(), snap(w));
    let want: Vec<u64> = (0..AFTER).map(|_| w.step().map(|_| w.state_hash()).unwrap()).collect();
    perturb(w);
    w.step().unwrap();
    w.load_state(&saved).unwrap();
    assert_eq!(w.state_hash(), hash, "{what}: the load did not give back the saved hash");
    assert_eq!(snap(w), bytes, "{what}: the load did not give back the saved snapshot bytes");
    for (k, &h) in want.iter().enumerate() {
        w.step().unwrap();
        assert_eq!(w.state_hash(), h, "{what}: diverged {} steps after the load", k + 1);
    }
    sleeping
}

struct Check(Scene);

impl<R: Real> SceneVisitor<R> for Check {
    type Output = usize;
    fn visit<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    >(
        self,
        w: &mut World<R, P, C, K, S, B, J, BK>,
    ) -> usize {
        check_scene(w, &format!("{} ({:?})", self.0.name(), R::KIND))
    }
}

fn every_scene_loads_bit_exact_and_steps_on_identically<R: Real>() {
    let run = || {
        let mut asleep = 0;
        for &scene in Scene::ALL.iter().filter(|&&s| s != Scene::PyramidLarge) {
            asleep += scenes::visit::<R, _>(scene, Check(scene)).unwrap();
        }
        assert!(asleep > 0, "no body slept at the save: the sleep state was not exercised");
    };
    std::thread::Builder::new().stack_size(64 << 20).spawn(run).unwrap().join().unwrap();
}

per_scalar!(every_scene_loads_bit_exact_and_steps_on_identically);

type Small<R> = World<R, 8, 8, 8, 2, 4, 4, 16>;

/// A small world with every kind of saved item: particles (one removed),
/// an attachment, bodies (one removed), a hinge with a motor, a collider.
fn small<R: Real>() -> Small<R> {
    let mut w = Small::<R>::try_new(WorldConfig::default()).unwrap();
    let one = R::ONE;
    let a = w.add_particle(ParticleDesc::new(Vec3::new(R::ZERO, one, R::ZERO))).unwrap();
    let b = w.add_particle(ParticleDesc::new(Vec3::new(one, one, R::ZERO))).unwrap();
    let gone = w.add_particle(ParticleDesc::new(Vec3::new(one, one, one))).unwrap();
    w.add_distance(a, b, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.add_attachment(a, Vec3::new(R::ZERO, one + one, R::ZERO), Stiffness::RIGID).unwrap();
    w.remove_particle(gone).unwrap();
    let post = w.add_body(BodyDesc::fixed(Vec3::new(R::ZERO, one + one, one))).unwrap();
    let door = w.add_body(BodyDesc::cuboid(Vec3::new(one, one, one), Vec3::splat(R::HALF), one).unwrap()).unwrap();
    let gone = w.add_body(BodyDesc::sphere(Vec3::new(-one, one, one), R::HALF, one).unwrap()).unwrap();
    w.remove_body(gone).unwrap();
    let motor = Motor::Velocity { speed: one, max_torque: one };
    let kind = JointKind::Hinge { limits: None, motor };
    let f = Frame::with_axis(Vec3::new(one, R::ZERO, R::ZERO), Vec3::new(R::ZERO, one, R::ZERO));
    w.add_joint(JointDesc::new(kind, Some(post), f, Some(door), Frame::at(Vec3::ZERO))).unwrap();
    for _ in 0..5 {
        w.step().unwrap();
    }
    w
}

fn every_kind_of_saved_item_comes_back<R: Real>() {
    let mut w = small::<R>();
    let saved = save(&w);
    let (hash, bytes) = (w.state_hash(), snap(&w));
    let want: Vec<u64> = (0..20).map(|_| w.step().map(|_| w.state_hash()).unwrap()).collect();
    perturb(&mut w);
    w.load_state(&saved).unwrap();
    assert_eq!((w.state_hash(), snap(&w)), (hash, bytes));
    for &h in &want {
        w.step().unwrap();
        assert_eq!(w.state_hash(), h);
    }
}

per_scalar!(every_kind_of_saved_item_comes_back);

/// `load_state` fails with `err` and leaves `w` exactly as it was.
fn assert_rejected<R: Real>(w: &mut Small<R>, bytes: &[u8], err: RestoreError, what: &str) {
    let before = snap(w);
    let saved_before = save(w);
    assert_eq!(w.load_state(bytes), Err(err), "{what}");
    assert_eq!(snap(w), before, "{what}: the world changed");
    assert_eq!(save(w), saved_before, "{what}: the world's dynamic state changed");
}

fn a_save_of_another_topology_is_rejected_and_changes_nothing<R: Real>() {
    let one = R::ONE;
    let fresh = || {
        let mut w = small::<R>();
        let saved = save(&w);
        w.step().unwrap();
        (w, saved)
    };
    let topology = RestoreError::TopologyChanged;
    // Every structural call between the save and the load.
    let (mut w, saved) = fresh();
    w.add_particle(ParticleDesc::new(Vec3::ZERO)).unwrap();
    assert_rejected(&mut w, &saved, topology, "a particle added");
    let (mut w, saved) = fresh();
    let h = w.particles().next().unwrap().0;
    w.remove_particle(h).unwrap();
    assert_rejected(&mut w, &saved, topology, "a particle removed");
    let (mut w, saved) = fresh();
    let (a, b) = {
        let mut p = w.particles().map(|(h, ..)| h);
        (p.next().unwrap(), p.next().unwrap())
    };
    let c = w.add_distance(a, b, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    assert_rejected(&mut w, &saved, topology, "a constraint added");
    w.remove_constraint(c).unwrap();
    assert_rejected(&mut w, &saved, topology, "a constraint added and removed again");
    let (mut w, saved) = fresh();
    let shape = smolpbd::Shape::Plane { normal: Vec3::new(R::ZERO, one, R::ZERO), offset: R::ZERO };
    w.add_collider(smolpbd::Collider::new(shape)).unwrap();
    assert_rejected(&mut w, &saved, topology, "a collider added");
    let (mut w, saved) = fresh();
    w.add_body(BodyDesc::fixed(Vec3::ZERO)).unwrap();
    assert_rejected(&mut w, &saved, topology, "a body added");
    let (mut w, saved) = fresh();
    let h = w.bodies().nth(1).unwrap().0;
    w.remove_body(h).unwrap();
    assert_rejected(&mut w, &saved, topology, "a body (and its hinge) removed");
    let (mut w, saved) = fresh();
    let h = w.joints().next().unwrap().0;
    w.remove_joint(h).unwrap();
    assert_rejected(&mut w, &saved, topology, "a joint removed");
    let (mut w, saved) = fresh();
    let s = snap(&w);
    w.restore(&s).unwrap();
    assert_rejected(&mut w, &saved, topology, "a restore (even of the same world)");
    let (mut w, saved) = fresh();
    w.reset(WorldConfig::default()).unwrap();
    assert_rejected(&mut w, &saved, topology, "a reset");
    // The same calls give the same fingerprint: a save of one world loads
    // into a clone, or into another world built by the same calls.
    let (w, saved) = fresh();
    let mut clone = w.clone();
    clone.load_state(&saved).unwrap();
    let mut twin = small::<R>();
    twin.step().unwrap();
    twin.load_state(&saved).unwrap();
    assert_eq!(twin.state_hash(), clone.state_hash());
    // A world of the same type and slot counts but other contents.
    let mut other = small::<R>();
    let h = other.particles().next().unwrap().0;
    other.remove_particle(h).unwrap();
    other.add_particle(ParticleDesc::new(Vec3::new(one, R::ZERO, R::ZERO))).unwrap();
    assert_rejected(&mut other, &saved, topology, "another world with the same slot counts");
}

per_scalar!(a_save_of_another_topology_is_rejected_and_changes_nothing);

#[test]
fn a_save_of_another_scalar_or_capacity_is_a_layout_mismatch() {
    let w = small::<f32>();
    let saved = save(&w);
    let mut q = small::<Q16>();
    assert_eq!(q.load_state(&saved), Err(RestoreError::LayoutMismatch));
    let mut bigger = World::<f32, 9, 8, 8, 2, 4, 4, 16>::try_new(WorldConfig::default()).unwrap();
    assert_eq!(bigger.load_state(&saved), Err(RestoreError::LayoutMismatch));
    let mut magic = saved.clone();
    magic[0] ^= 1;
    assert_eq!(small::<f32>().load_state(&magic), Err(RestoreError::BadMagic));
    let mut version = saved.clone();
    version[4] ^= 1;
    assert_eq!(small::<f32>().load_state(&version), Err(RestoreError::UnsupportedVersion));
    assert_eq!(small::<f32>().load_state(&saved[..3]), Err(RestoreError::Truncated), "a prefix of the magic");
    assert_eq!(small::<f32>().load_state(b"nope"), Err(RestoreError::BadMagic));
    assert_eq!(&saved[..4], &SAVE_MAGIC);
}

#[test]
fn every_truncation_and_trailing_byte_is_rejected_and_changes_nothing() {
    let mut w = small::<f32>();
    let saved = save(&w);
    w.step().unwrap();
    for n in 0..saved.len() {
        let e = w.load_state(&saved[..n]).unwrap_err();
        assert!(matches!(e, RestoreError::Truncated | RestoreError::BadMagic), "{n}: {e:?}");
    }
    let mut long = saved.clone();
    long.push(0);
    assert_rejected(&mut w, &long, RestoreError::TrailingBytes, "a trailing byte");
    w.load_state(&saved).unwrap();
}

/// The offset of the first particle's field `k` (0 x, 1 v, 2 w, 3 force,
/// 4 target, 5 flags) in a save of `Small<f32>` with `n` particle slots.
fn particle_field(n: usize, k: usize) -> usize {
    let fixed = 8 + 20 + (13 * 4 + 13) + 16 * 4;
    let sizes = [12, 12, 4, 12, 12, 1];
    SAVE_HEADER_BYTES + fixed + sizes[..k].iter().sum::<usize>() * n
}

#[test]
fn crafted_values_out_of_contract_are_rejected_and_change_nothing() {
    let mut w = small::<f32>();
    let saved = save(&w);
    w.step().unwrap();
    let n = 3; // particle slots (one removed)
    let edit = |at: usize, bytes: &[u8]| {
        let mut b = saved.clone();
        b[at..at + bytes.len()].copy_from_slice(bytes);
        b
    };
    let nan = f32::NAN.to_le_bytes();
    let cases = [
        (edit(particle_field(n, 0), &nan), RestoreError::NonFinite, "a NaN position"),
        (edit(particle_field(n, 3) + 4, &f32::INFINITY.to_le_bytes()), RestoreError::NonFinite, "an infinite force"),
        (edit(particle_field(n, 2), &(-1.0f32).to_le_bytes()), RestoreError::Invalid(Error::InvalidMass), "w < 0"),
        (edit(particle_field(n, 5), &[0]), RestoreError::InvalidTag, "a live particle saved as removed"),
        (edit(particle_field(n, 5) + 2, &[1]), RestoreError::InvalidTag, "a removed particle saved as live"),
        (edit(particle_field(n, 5), &[0x81]), RestoreError::InvalidTag, "an unknown flag"),
        (
            edit(particle_field(n, 0) + 24, &1.0f32.to_le_bytes()),
            RestoreError::DeadSlotNotEmpty,
            "a removed slot moved",
        ),
        (edit(SAVE_HEADER_BYTES + 28 + 12, &0u32.to_le_bytes()), RestoreError::Invalid(Error::InvalidConfig), "dt 0"),
        (
            edit(SAVE_HEADER_BYTES + 28 + 65, &2.0f32.to_le_bytes()),
            RestoreError::Invalid(Error::InvalidStiffness),
            "damping 2",
        ),
        (edit(56, &[0xAA]), RestoreError::TopologyChanged, "the fingerprint"),
        (edit(48, &[4]), RestoreError::TopologyChanged, "the particle slot count"),
        (edit(68, &[1]), RestoreError::InvalidTag, "the reserved word"),
    ];
    for (bytes, err, what) in cases {
        assert_rejected(&mut w, &bytes, err, what);
    }
    // The first body's orientation (after the particle sections) made non-unit.
    let bodies = particle_field(n, 5) + n;
    let q = bodies + 3 * 12;
    assert_rejected(&mut w, &edit(q, &0.5f32.to_le_bytes()), RestoreError::Invalid(Error::InvalidSize), "|q| != 1");
    w.load_state(&saved).unwrap();
}

#[test]
fn save_into_a_short_buffer_reports_the_needed_size_and_writes_nothing() {
    let w = small::<f32>();
    let n = w.state_size();
    assert!(n <= Small::<f32>::SAVE_STATE_MAX_BYTES);
    let mut buf = vec![7u8; n - 1];
    assert_eq!(w.save_state(&mut buf), Err(SnapshotError::BufferTooSmall { needed: n }));
    assert!(buf.iter().all(|&b| b == 7));
    let mut buf = vec![0u8; n + 10];
    assert_eq!(w.save_state(&mut buf), Ok(n));
}

#[test]
fn negative_zero_comes_back_as_negative_zero() {
    let mut w = small::<f32>();
    let h = w.particles().next().unwrap().0;
    w.set_velocity(h, Vec3::new(-0.0, 0.0, -0.0)).unwrap();
    let saved = save(&w);
    w.set_velocity(h, Vec3::new(1.0, 1.0, 1.0)).unwrap();
    w.load_state(&saved).unwrap();
    let v = w.velocity(h).unwrap();
    assert_eq!([v.x.to_bits(), v.y.to_bits(), v.z.to_bits()], [(-0.0f32).to_bits(), 0, (-0.0f32).to_bits()]);
}
