//! Snapshot and restore: byte-exact round trips, identical continuation,
//! and rejection of every damaged or hostile snapshot with the world left
//! unchanged.

use crate::common::snap::{
    assert_every_bit_flip_rejected, assert_every_truncation_rejected, put_f32, put_u32, reseal, snap,
};
use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::snapshot::{FORMAT_VERSION, HEADER_BYTES, TRAILER_BYTES};
use smolpbd::{
    Collider, DistanceKind, Error, ParticleDesc, Quat, Real, RestoreError, Shape, SnapshotError, Stiffness, Vec3,
    World, WorldConfig, Q16, Q32,
};

/// Steps compared after a restore: the 600 in release; 60 in debug,
/// where the large scenes (1024-particle cloth, 512-particle pour) in three
/// scalars would take many minutes. CI runs the release length through the
/// harness (`cargo run --release -- roundtrip`, the same check).
const STEPS: usize = if cfg!(debug_assertions) { 60 } else { 600 };
/// pyramid_large (465 boxes, the contact benchmark) runs fewer: 600 steps
/// of it, plus the 900 the two restored copies re-run, are 1500 frames at
/// ~42 ms (f32, release; more in fixed point), minutes per scalar. It holds
/// no state the 55-box pyramid (600 steps above) lacks, only more boxes.
const LARGE_STEPS: usize = if cfg!(debug_assertions) { 6 } else { 60 };

/// Restores a snapshot into a fresh empty world and checks that the
/// restored world re-serialises to the same bytes and hashes the same.
fn restored_copy<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    original: &World<R, P, C, K, S, B, J, BK>,
    what: &str,
) -> World<R, P, C, K, S, B, J, BK> {
    let bytes = snap(original);
    assert!(bytes.len() <= World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES, "{what}: size bound");
    let mut copy = World::<R, P, C, K, S, B, J, BK>::new(WorldConfig::default());
    copy.restore(&bytes).unwrap_or_else(|e| panic!("{what}: restore failed: {e}"));
    assert_eq!(snap(&copy), bytes, "{what}: restored world re-serialises to different bytes");
    assert_eq!(copy.state_hash(), original.state_hash(), "{what}: hash after restore");
    copy
}

/// Steps `original` for `STEPS` steps, recording its hash after each; then
/// a copy restored from its snapshot at step 0 must reproduce every hash,
/// and the same copy restored from the snapshot taken at step `STEPS / 2`
/// (mid-motion: velocities, contacts) must reproduce the second half.
fn check_round_trip_and_continuation<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    original: &mut World<R, P, C, K, S, B, J, BK>,
    what: &str,
) {
    check_round_trip_for(original, what, STEPS);
}

fn check_round_trip_for<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    original: &mut World<R, P, C, K, S, B, J, BK>,
    what: &str,
    steps: usize,
) {
    let mut copy = restored_copy(original, &format!("{what} @0"));
    let at_start = snap(original);
    let mut hashes = Vec::with_capacity(steps);
    let mut mid = Vec::new();
    for step in 1..=steps {
        if step == steps / 2 + 1 {
            mid = snap(original);
        }
        original.step().unwrap();
        hashes.push(original.state_hash());
    }
    let last = snap(original);
    for (from, bytes) in [(0, &at_start), (steps / 2, &mid)] {
        copy.restore(bytes).unwrap();
        assert_eq!(snap(&copy), *bytes, "{what} @{from}: restored world re-serialises to different bytes");
        for (step, &want) in hashes.iter().enumerate().skip(from) {
            copy.step().unwrap();
            assert_eq!(copy.state_hash(), want, "{what}: copy restored at step {from} diverged at step {}", step + 1);
        }
        assert_eq!(snap(&copy), last, "{what} @{from}: final snapshots differ");
    }
}

struct RoundTrip(Scene);

impl<R: Real> SceneVisitor<R> for RoundTrip {
    type Output = ();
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
    ) {
        let name = format!("{} ({:?})", self.0.name(), R::KIND);
        let steps = if self.0 == Scene::PyramidLarge { LARGE_STEPS } else { STEPS };
        check_round_trip_for(w, &name, steps);
    }
}

/// Every scene in one scalar (a test per scalar, so that they run in parallel).
fn every_scene_round_trips<R: Real>() {
    // Three worlds of a scene live on the stack at once (the scene's and two
    // restored copies); the largest scene worlds are hundreds of KiB, more
    // than a test thread's default 2 MiB allows in debug.
    let run = || {
        for &scene in Scene::ALL {
            scenes::visit::<R, _>(scene, RoundTrip(scene)).unwrap();
        }
    };
    std::thread::Builder::new().stack_size(64 << 20).spawn(run).unwrap().join().unwrap();
}

#[test]
fn every_scene_round_trips_byte_exact_and_continues_with_identical_hashes_f32() {
    every_scene_round_trips::<f32>();
}

#[test]
fn every_scene_round_trips_byte_exact_and_continues_with_identical_hashes_q16() {
    every_scene_round_trips::<Q16>();
}

#[test]
fn every_scene_round_trips_byte_exact_and_continues_with_identical_hashes_q32() {
    every_scene_round_trips::<Q32>();
}

#[test]
fn a_snapshot_of_one_scalar_is_rejected_by_a_world_of_another() {
    // Same capacities, so only the scalar fields of the fingerprint differ.
    let f = snap(&World::<f32, 4, 4, 4, 2>::new(WorldConfig::default()));
    let q = snap(&World::<Q16, 4, 4, 4, 2>::new(WorldConfig::default()));
    let mut wf = World::<f32, 4, 4, 4, 2>::new(WorldConfig::default());
    let mut wq = World::<Q16, 4, 4, 4, 2>::new(WorldConfig::default());
    let mut w32 = World::<Q32, 4, 4, 4, 2>::new(WorldConfig::default());
    assert_eq!(wf.restore(&q), Err(RestoreError::LayoutMismatch));
    assert_eq!(wq.restore(&f), Err(RestoreError::LayoutMismatch));
    assert_eq!(w32.restore(&q), Err(RestoreError::LayoutMismatch));
    assert_eq!((wf.restore(&f), wq.restore(&q)), (Ok(()), Ok(())));
}

type Kitchen = World<f32, 12, 12, 32, 6>;

/// A world with every kind of state: each constraint kind and distance
/// kind, all four collider shapes with and without materials, damping
/// groups, a dead particle slot, an empty constraint slot and an empty
/// collider slot, a pending force and a pending kinematic target, and
/// (with collisions on) contacts with the plane, the sphere and each other.
fn kitchen_sink() -> Kitchen {
    let config = WorldConfig { substeps: 3, iterations: 2, damping: 0.01, restitution: 0.2, ..WorldConfig::default() };
    let mut w = Kitchen::try_new(config).unwrap();
    let d = |x: f32, y: f32, z: f32| ParticleDesc::new(Vec3::new(x, y, z)).with_radius(0.05);
    let pin = w.add_particle(d(0.0, 3.0, 0.0).fixed()).unwrap();
    let a = w.add_particle(d(1.0, 3.0, 0.0).with_mass(0.5).with_group(1)).unwrap();
    let b = w.add_particle(d(0.5, 4.0, 0.0).with_group(1)).unwrap();
    let c = w.add_particle(d(0.5, 2.0, 0.1).with_group(1).with_velocity(Vec3::new(0.3, 0.0, -0.2))).unwrap();
    let doomed = w.add_particle(d(3.0, 3.0, 0.0)).unwrap();
    let t = w.add_particle(d(-1.0, 1.0, 0.0)).unwrap();
    let t1 = w.add_particle(d(-0.5, 1.0, 0.0)).unwrap();
    let t2 = w.add_particle(d(-1.0, 1.5, 0.0)).unwrap();
    let t3 = w.add_particle(d(-1.0, 1.0, 0.5)).unwrap();
    let kin = w.add_particle(d(2.0, 0.5, 0.0).fixed()).unwrap();
    w.add_distance(pin, a, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.add_distance(a, b, DistanceKind::MaxLength, Stiffness::Pbd(0.8)).unwrap();
    let gone = w.add_distance(a, c, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.add_distance_with_rest(b, c, 1.5, DistanceKind::MinLength, Stiffness::Pbd(0.5)).unwrap();
    w.add_distance(a, doomed, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.add_bending(a, b, pin, c, Stiffness::Pbd(0.3)).unwrap();
    w.add_volume(t, t1, t2, t3, Stiffness::Pbd(0.9)).unwrap();
    w.add_attachment(t, Vec3::new(-1.0, 2.0, 0.0), Stiffness::Pbd(0.1)).unwrap();
    #[cfg(feature = "xpbd")]
    w.add_distance(t1, t2, DistanceKind::Equal, Stiffness::Compliance(1e-4)).unwrap();
    w.remove_constraint(gone).unwrap();
    w.remove_particle(doomed).unwrap();
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::new(0.0, 1.0, 0.1), offset: 0.0 })).unwrap();
    let sphere = Collider {
        static_friction: Some(0.7),
        dynamic_friction: Some(0.6),
        restitution: Some(0.3),
        ..Collider::new(Shape::Sphere { center: Vec3::new(0.5, 1.0, 0.0), radius: 0.4 })
    };
    let gone = w.add_collider(Collider::new(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 })).unwrap();
    w.add_collider(sphere).unwrap();
    w.remove_collider(gone).unwrap();
    let rotation = Quat::from_axis_angle(Vec3::new(0.0, 1.0, 1.0).normalize(), 0.3);
    let half_extents = Vec3::new(0.2, 0.1, 0.3);
    w.add_collider(Collider::new(Shape::Box { center: Vec3::new(-1.0, 0.2, 0.0), rotation, half_extents })).unwrap();
    let capsule = Shape::Capsule { a: Vec3::new(1.0, 0.3, -1.0), b: Vec3::new(1.0, 0.3, 1.0), radius: 0.1 };
    w.add_collider(Collider { restitution: Some(0.5), ..Collider::new(capsule) }).unwrap();
    w.set_group_damping(1, 0.25).unwrap();
    w.set_group_damping(16, 1.0).unwrap();
    for _ in 0..5 {
        w.step().unwrap();
    }
    w.apply_force(a, Vec3::new(0.0, 5.0, 1.0)).unwrap();
    w.set_kinematic_target(kin, Vec3::new(2.0, 0.7, 0.1)).unwrap();
    w
}

#[test]
fn every_kind_of_state_round_trips_byte_exact_and_continues_with_identical_hashes() {
    let mut w = kitchen_sink();
    check_round_trip_and_continuation(&mut w, "kitchen sink");
}

#[test]
fn restore_replaces_a_world_that_has_more_slots_in_use() {
    // The target has more particles, constraints and colliders than the
    // snapshot: afterwards it must equal the snapshot, not a mixture.
    let small = {
        let mut w = Kitchen::new(WorldConfig::default());
        w.add_particle(ParticleDesc::new(Vec3::new(0.0, 1.0, 0.0))).unwrap();
        w
    };
    let bytes = snap(&small);
    let mut big = kitchen_sink();
    big.restore(&bytes).unwrap();
    assert_eq!(big.state_hash(), small.state_hash());
    assert_eq!(big.particle_count(), 1);
    assert_eq!(big.constraint_count(), 0);
    assert_eq!(big.colliders().count(), 0);
    assert_eq!(snap(&big), bytes);
}

#[test]
fn snapshot_size_bound_is_reached_by_a_world_full_of_the_largest_items() {
    // Every slot used by the largest kind (bending; a collider with all three
    // materials, the largest shape). If a writer grows without its size constant, this fails.
    type W = World<f32, 4, 6, 4, 3>;
    let mut w = W::new(WorldConfig::default());
    let ps = [(0.0, 0.0), (1.0, 0.0), (0.5, 1.0), (0.5, -1.0)]
        .map(|(x, y)| w.add_particle(ParticleDesc::new(Vec3::new(x, y, 0.0))).unwrap());
    for _ in 0..6 {
        w.add_bending(ps[0], ps[1], ps[2], ps[3], Stiffness::Pbd(0.5)).unwrap();
    }
    for i in 0..3 {
        // The box is the largest shape (centre, rotation, half extents).
        let shape =
            Shape::Box { center: Vec3::new(i as f32, 5.0, 0.0), rotation: Quat::IDENTITY, half_extents: Vec3::ONE };
        let c = Collider {
            static_friction: Some(0.5),
            dynamic_friction: Some(0.4),
            restitution: Some(0.1),
            ..Collider::new(shape)
        };
        w.add_collider(c).unwrap();
    }
    assert_eq!(snap(&w).len(), W::SNAPSHOT_MAX_BYTES);
}

#[test]
fn snapshot_into_a_short_buffer_reports_the_needed_size_and_changes_nothing() {
    let w = kitchen_sink();
    let full = snap(&w);
    let before = w.state_hash();
    for len in [0, 10, HEADER_BYTES, full.len() - 1] {
        let mut buf = vec![0u8; len];
        assert_eq!(w.snapshot(&mut buf), Err(SnapshotError::BufferTooSmall { needed: full.len() }), "len {len}");
    }
    assert_eq!(w.state_hash(), before);
}

// ----- damaged and hostile snapshots -------------------------------------------

type Small = World<f32, 4, 4, 4, 2>;

/// A small world with unique values to find in the bytes: position x
/// 1.25 (slot 0), rest length 0.123, stiffness 0.77, dt 1/61, restitution 0.111, plane
/// offset 0.321, group damping 0.456; particle slot 3 is dead.
fn small_world() -> Small {
    let config = WorldConfig { dt: 1.0 / 61.0, restitution: 0.111, ..WorldConfig::default() };
    let mut w = Small::try_new(config).unwrap();
    // Slot 0 is fixed, so its x = 1.25 survives the step.
    let pin = w.add_particle(ParticleDesc::new(Vec3::new(1.25, 2.0, 0.0)).fixed()).unwrap();
    let p = [pin]
        .into_iter()
        .chain([2.5f32, 3.5, 4.5].map(|x| w.add_particle(ParticleDesc::new(Vec3::new(x, 2.0, 0.0))).unwrap()))
        .collect::<Vec<_>>();
    w.add_distance_with_rest(p[0], p[1], 0.123, DistanceKind::Equal, Stiffness::Pbd(0.77)).unwrap();
    w.add_distance(p[1], p[2], DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.add_distance(p[2], p[3], DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.remove_particle(p[3]).unwrap();
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.321 })).unwrap();
    w.set_group_damping(2, 0.456).unwrap();
    w.step().unwrap();
    w
}

/// A world of the same type in another state, to restore into.
fn target() -> Small {
    let mut w = small_world();
    for _ in 0..10 {
        w.step().unwrap();
    }
    w
}

#[test]
fn every_single_bit_flip_is_rejected_and_leaves_the_world_unchanged() {
    assert_every_bit_flip_rejected(&snap(&small_world()), &mut target(), small_world().state_hash());
}

#[test]
fn every_truncation_is_rejected_and_leaves_the_world_unchanged() {
    assert_every_truncation_rejected(&snap(&small_world()), &mut target());
}

/// The offset of the only occurrence of `needle`.
fn find(hay: &[u8], needle: &[u8]) -> usize {
    let hits: Vec<usize> = (0..=hay.len() - needle.len()).filter(|&i| hay[i..i + needle.len()] == *needle).collect();
    assert_eq!(hits.len(), 1, "pattern {needle:?} must occur once");
    hits[0]
}

#[test]
fn header_damage_is_reported_as_magic_version_or_layout_error() {
    let bytes = snap(&small_world());
    let mut w = target();
    let before = w.state_hash();
    type Edit = fn(&mut Vec<u8>);
    let table: [(&str, Edit, RestoreError); 7] = [
        ("magic", |b| b[0] = b'X', RestoreError::BadMagic),
        ("next format version", |b| put_u32(b, 4, FORMAT_VERSION + 1), RestoreError::UnsupportedVersion),
        ("previous format version", |b| put_u32(b, 4, FORMAT_VERSION - 1), RestoreError::UnsupportedVersion),
        ("scalar kind", |b| b[8] = 2, RestoreError::LayoutMismatch),
        ("feature bits", |b| b[10] ^= 1, RestoreError::LayoutMismatch),
        ("crate version", |b| b[12] ^= 1, RestoreError::LayoutMismatch),
        ("capacity", |b| put_u32(b, 20, 5), RestoreError::LayoutMismatch),
    ];
    for (what, edit, want) in table {
        let mut b = bytes.clone();
        edit(&mut b);
        reseal(&mut b);
        assert_eq!(w.restore(&b), Err(want), "{what}");
        assert_eq!(w.state_hash(), before, "{what}");
    }
    // A snapshot of another world type, whole and valid, is still rejected.
    let other = snap(&World::<f32, 4, 4, 8, 2>::new(WorldConfig::default()));
    assert_eq!(w.restore(&other), Err(RestoreError::LayoutMismatch));
    let other = snap(&World::<f32, 5, 4, 4, 2>::new(WorldConfig::default()));
    assert_eq!(w.restore(&other), Err(RestoreError::LayoutMismatch));
    assert_eq!(w.state_hash(), before);
}

#[test]
fn crafted_snapshots_with_a_valid_checksum_but_invalid_state_are_rejected() {
    let bytes = snap(&small_world());
    let f = |v: f32| v.to_bits().to_le_bytes();
    // Particle records: u32 generation, u8 flags, u8 group, then x, v (3
    // reals), w, radius, force, target (3 reals): 62 bytes for f32.
    const SLOT: usize = 62;
    let x0 = find(&bytes, &f(1.25));
    let slot0 = x0 - 6;
    let count = slot0 - 4;
    let slot = move |i: usize| slot0 + i * SLOT;
    // Distance record: a, b (u32), rest, kind (u8), stiffness tag (u8), k.
    let rest = find(&bytes, &f(0.123));
    let k = find(&bytes, &f(0.77));
    assert_eq!(k, rest + 6);
    let dt = find(&bytes, &f(1.0 / 61.0));
    let restitution = find(&bytes, &f(0.111));
    let offset = find(&bytes, &f(0.321));
    let damping = find(&bytes, &f(0.456));

    type Edit = Box<dyn Fn(&mut Vec<u8>)>;
    let table: Vec<(&str, Edit, RestoreError)> = vec![
        ("NaN position", Box::new(move |b| put_f32(b, x0, f32::NAN)), RestoreError::NonFinite),
        ("infinite dt", Box::new(move |b| put_f32(b, dt, f32::INFINITY)), RestoreError::NonFinite),
        (
            "constraint index = particle count",
            Box::new(move |b| put_u32(b, rest - 4, 4)),
            RestoreError::IndexOutOfRange,
        ),
        ("constraint index u32::MAX", Box::new(move |b| put_u32(b, rest - 8, u32::MAX)), RestoreError::IndexOutOfRange),
        ("constraint on a dead particle", Box::new(move |b| put_u32(b, rest - 4, 3)), RestoreError::DeadParticle),
        (
            "same particle twice",
            Box::new(move |b| put_u32(b, rest - 4, 0)),
            RestoreError::Invalid(Error::DuplicateParticle),
        ),
        ("negative rest length", Box::new(move |b| put_f32(b, rest, -1.0)), RestoreError::Invalid(Error::InvalidSize)),
        ("distance kind tag 7", Box::new(move |b| b[rest + 4] = 7), RestoreError::InvalidTag),
        ("stiffness tag 9", Box::new(move |b| b[rest + 5] = 9), RestoreError::InvalidTag),
        ("stiffness 1.5", Box::new(move |b| put_f32(b, k, 1.5)), RestoreError::Invalid(Error::InvalidStiffness)),
        ("constraint kind tag 9", Box::new(move |b| b[rest - 9] = 9), RestoreError::InvalidTag),
        ("zero substeps", Box::new(move |b| put_u32(b, dt + 4, 0)), RestoreError::Invalid(Error::InvalidConfig)),
        ("negative dt", Box::new(move |b| put_f32(b, dt, -0.01)), RestoreError::Invalid(Error::InvalidConfig)),
        ("collision flag 2", Box::new(move |b| b[restitution + 4] = 2), RestoreError::InvalidTag),
        ("particle count beyond capacity", Box::new(move |b| put_u32(b, count, 5)), RestoreError::CapacityExceeded),
        (
            "negative inverse mass",
            Box::new(move |b| put_f32(b, slot(1) + 30, -1.0)),
            RestoreError::Invalid(Error::InvalidMass),
        ),
        (
            "negative radius",
            Box::new(move |b| put_f32(b, slot(1) + 34, -1.0)),
            RestoreError::Invalid(Error::InvalidSize),
        ),
        ("damping group 17", Box::new(move |b| b[slot(1) + 5] = 17), RestoreError::Invalid(Error::InvalidConfig)),
        ("unknown particle flag", Box::new(move |b| b[slot(1) + 4] |= 0x80), RestoreError::InvalidTag),
        ("dead slot with a position", Box::new(move |b| put_f32(b, slot(3) + 6, 1.0)), RestoreError::DeadSlotNotEmpty),
        ("collider shape tag 9", Box::new(move |b| b[offset - 13] = 9), RestoreError::InvalidTag),
        (
            "zero plane normal",
            Box::new(move |b| b[offset - 12..offset].fill(0)),
            RestoreError::Invalid(Error::InvalidSize),
        ),
        (
            "group damping 2",
            Box::new(move |b| put_f32(b, damping, 2.0)),
            RestoreError::Invalid(Error::InvalidStiffness),
        ),
        ("a byte after the state", Box::new(|b| b.insert(b.len() - TRAILER_BYTES, 0)), RestoreError::TrailingBytes),
        (
            "state cut short",
            Box::new(|b| {
                b.remove(b.len() - TRAILER_BYTES - 1);
            }),
            RestoreError::Truncated,
        ),
    ];
    let mut w = target();
    let before = w.state_hash();
    for (what, edit, want) in table {
        let mut b = bytes.clone();
        edit(&mut b);
        reseal(&mut b);
        assert_eq!(w.restore(&b), Err(want), "{what}");
        assert_eq!(Small::check_snapshot(&b), Err(want), "{what} (check_snapshot)");
        assert_eq!(w.state_hash(), before, "{what}: world changed");
    }
    // Resealing alone changes nothing: the unmodified bytes are accepted.
    let mut b = bytes.clone();
    reseal(&mut b);
    assert_eq!(b, bytes);
    w.restore(&b).unwrap();
}
