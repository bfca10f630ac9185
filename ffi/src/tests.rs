//! Tests of the C ABI, called as C calls it: raw pointers into storage the
//! test owns, status codes, outputs that must stay unchanged on error.

use crate::api_f32::body::*;
use crate::api_f32::desc::*;
use crate::api_f32::particle::*;
use crate::api_f32::readback::*;
use crate::api_f32::values::*;
use crate::api_f32::world::*;
use crate::class::*;
use crate::items::*;
use crate::status::Status;
use crate::types::*;
use crate::world::*;
use crate::{SMOLPBD_CHAIN_FRAMES, SMOLPBD_CHAIN_GOLDEN_F32, SMOLPBD_DOOR_FRAMES, SMOLPBD_DOOR_GOLDEN_F32};
use core::ptr::{null, null_mut};
use smolpbd::scenes::{golden, Scene};
use smolpbd::ScalarKind;

/// World storage on the heap, aligned to 8 (a `Vec<u64>`).
struct Storage(Vec<u64>);

impl Storage {
    fn new(bytes: usize) -> Self {
        Storage(vec![0xAAAA_AAAA_AAAA_AAAA; bytes.div_ceil(8)])
    }
    fn ptr(&mut self) -> *mut core::ffi::c_void {
        self.0.as_mut_ptr() as *mut core::ffi::c_void
    }
    fn len(&self) -> usize {
        self.0.len() * 8
    }
}

fn info(class: u32) -> ClassInfo {
    let mut i = ClassInfo::default();
    // SAFETY: a valid output pointer.
    assert_eq!(unsafe { smolpbd_class_get_info(class, &mut i) }, Status::Ok);
    i
}

/// A world of `class` with `config` (NULL: defaults) in fresh storage.
fn make(class: u32, config: Option<&Config>) -> (Storage, *mut SmolpbdWorld) {
    let mut s = Storage::new(info(class).world_bytes);
    let mut w = null_mut();
    let cfg = config.map_or(null(), |c| c as *const Config);
    // SAFETY: storage of the class's size, aligned to 8; valid pointers.
    assert_eq!(unsafe { smolpbd_world_init(s.ptr(), s.len(), class, cfg, &mut w) }, Status::Ok);
    (s, w)
}

fn hash(w: *const SmolpbdWorld) -> u64 {
    let mut h = 0;
    // SAFETY: a world from `make`, a valid output.
    assert_eq!(unsafe { smolpbd_world_state_hash(w, &mut h) }, Status::Ok);
    h
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3 { x, y, z }
}

fn particle(w: *mut SmolpbdWorld, x: Vec3, inv_mass: f32) -> ParticleHandle {
    let d = ParticleDesc { position: x, velocity: Vec3::default(), inv_mass, radius: 0.0, group: 0 };
    let mut h = ParticleHandle::default();
    // SAFETY: valid pointers.
    assert_eq!(unsafe { smolpbd_particle_add(w, &d, &mut h) }, Status::Ok);
    h
}

/// The chain scene through the ABI, as `smolpbd::scenes::chain::populate`
/// builds it (and as ffi/examples/chain.c does).
fn chain(class: u32) -> (Storage, *mut SmolpbdWorld) {
    let mut cfg = Config::from(smolpbd::WorldConfig::<f32>::default());
    cfg.substeps = 8;
    cfg.iterations = 1;
    cfg.particle_collisions = 0;
    let (s, w) = make(class, Some(&cfg));
    let top = v(0.0, 4.0, 0.0);
    let n = smolpbd_vec3_normalize(v(1.0, -1.0, 0.0));
    let step = v(n.x * 0.1, n.y * 0.1, n.z * 0.1);
    let mut prev = particle(w, top, 0.0);
    for i in 1..32 {
        let f = i as f32;
        let p = particle(w, v(top.x + step.x * f, top.y + step.y * f, top.z + step.z * f), 1.0 / 0.1);
        let mut c = ConstraintHandle::default();
        // SAFETY: valid pointers.
        assert_eq!(unsafe { smolpbd_distance_add(w, prev, p, SMOLPBD_DISTANCE_EQUAL, 1.0, &mut c) }, Status::Ok);
        prev = p;
    }
    (s, w)
}

fn step(w: *mut SmolpbdWorld, n: u32) {
    for _ in 0..n {
        // SAFETY: a world from `make`; NULL stats are allowed.
        assert_eq!(unsafe { smolpbd_world_step(w, null_mut()) }, Status::Ok);
    }
}

#[test]
fn chain_through_the_abi_equals_the_golden_in_every_particle_class() {
    assert_eq!(Some(SMOLPBD_CHAIN_GOLDEN_F32), golden(Scene::Chain, ScalarKind::F32), "header golden = core golden");
    assert_eq!(SMOLPBD_CHAIN_FRAMES, Scene::Chain.frames());
    // The capacities are not part of the state: every class that holds the chain gives its hash.
    for class in [SMOLPBD_CLASS_SMALL, SMOLPBD_CLASS_MEDIUM, SMOLPBD_CLASS_MIXED] {
        let (_s, w) = chain(class);
        step(w, SMOLPBD_CHAIN_FRAMES);
        assert_eq!(hash(w), SMOLPBD_CHAIN_GOLDEN_F32, "class {class}");
    }
}

#[test]
fn door_through_the_abi_equals_the_golden_in_both_body_classes() {
    assert_eq!(Some(SMOLPBD_DOOR_GOLDEN_F32), golden(Scene::Door, ScalarKind::F32));
    assert_eq!(SMOLPBD_DOOR_FRAMES, Scene::Door.frames());
    for class in [SMOLPBD_CLASS_RIGID, SMOLPBD_CLASS_MIXED] {
        // smolpbd::scenes::rigid_door: config, populate, as ffi/examples/door.c.
        let mut cfg = Config::from(smolpbd::WorldConfig::<f32>::default());
        cfg.substeps = 8;
        cfg.iterations = 1;
        cfg.particle_collisions = 0;
        let (_s, w) = make(class, Some(&cfg));
        let mut d = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
        let mut door = BodyHandle::default();
        let mut j = core::mem::MaybeUninit::<JointDesc>::uninit();
        let mut hinge = JointHandle::default();
        // SAFETY: a world and valid pointers.
        unsafe {
            assert_eq!(smolpbd_body_desc_cuboid(v(0.5, 1.0, 0.0), v(0.5, 1.0, 0.025), 250.0, &mut d), Status::Ok);
            assert_eq!(smolpbd_body_add(w, &d, &mut door), Status::Ok);
            assert_eq!(smolpbd_joint_desc_default(SMOLPBD_JOINT_HINGE, j.as_mut_ptr()), Status::Ok);
            let mut jd = j.assume_init();
            assert_eq!(smolpbd_frame_with_axis(v(0.0, 1.0, 0.0), v(0.0, 1.0, 0.0), &mut jd.frame1), Status::Ok);
            assert_eq!(smolpbd_frame_with_axis(v(-0.5, 0.0, 0.0), v(0.0, 1.0, 0.0), &mut jd.frame2), Status::Ok);
            jd.has_body2 = 1;
            jd.body2 = door;
            jd.has_limits = 1;
            jd.lo = -0.1;
            jd.hi = 1.2;
            jd.motor = MotorDesc { kind: SMOLPBD_MOTOR_VELOCITY, speed: 1.5, max_effort: 40.0, ..MotorDesc::default() };
            assert_eq!(smolpbd_joint_add(w, &jd, &mut hinge), Status::Ok);
        }
        step(w, SMOLPBD_DOOR_FRAMES);
        assert_eq!(hash(w), SMOLPBD_DOOR_GOLDEN_F32, "class {class}");
    }
}

#[test]
fn status_codes_are_the_documented_numbers() {
    let table = [
        (Status::Ok, 0),
        (Status::NonFinite, 1),
        (Status::WrongKind, 11),
        (Status::Truncated, 32),
        (Status::TopologyChanged, 44),
        (Status::NullPointer, 64),
        (Status::BufferTooSmall, 65),
        (Status::Misaligned, 66),
        (Status::NotAWorld, 67),
        (Status::UnknownClass, 68),
        (Status::InvalidArgument, 69),
        (Status::Unknown, 127),
    ];
    for (s, code) in table {
        assert_eq!(s as i32, code, "{s:?}");
    }
    use smolpbd::Error as E;
    let errors = [
        (E::NonFinite, Status::NonFinite),
        (E::InvalidMass, Status::InvalidMass),
        (E::InvalidSize, Status::InvalidSize),
        (E::InvalidStiffness, Status::InvalidStiffness),
        (E::StaleHandle, Status::StaleHandle),
        (E::InvalidHandle, Status::InvalidHandle),
        (E::CapacityFull, Status::CapacityFull),
        (E::DegenerateRestShape, Status::DegenerateRestShape),
        (E::DuplicateParticle, Status::DuplicateParticle),
        (E::InvalidConfig, Status::InvalidConfig),
        (E::WrongKind, Status::WrongKind),
    ];
    for (e, s) in errors {
        assert_eq!(Status::from(e), s);
        assert_eq!(Status::from(smolpbd::RestoreError::Invalid(e)), s, "restore of an invalid value");
    }
}

#[test]
fn class_constants_bound_the_storage_and_are_exact_on_64_bit() {
    let table = [
        (
            SMOLPBD_CLASS_SMALL,
            SMOLPBD_SMALL_WORLD_BYTES,
            SMOLPBD_SMALL_SNAPSHOT_MAX_BYTES,
            SMOLPBD_SMALL_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_MEDIUM,
            SMOLPBD_MEDIUM_WORLD_BYTES,
            SMOLPBD_MEDIUM_SNAPSHOT_MAX_BYTES,
            SMOLPBD_MEDIUM_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_RIGID,
            SMOLPBD_RIGID_WORLD_BYTES,
            SMOLPBD_RIGID_SNAPSHOT_MAX_BYTES,
            SMOLPBD_RIGID_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_MIXED,
            SMOLPBD_MIXED_WORLD_BYTES,
            SMOLPBD_MIXED_SNAPSHOT_MAX_BYTES,
            SMOLPBD_MIXED_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_SMALL_Q16,
            SMOLPBD_SMALL_Q16_WORLD_BYTES,
            SMOLPBD_SMALL_Q16_SNAPSHOT_MAX_BYTES,
            SMOLPBD_SMALL_Q16_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_MEDIUM_Q16,
            SMOLPBD_MEDIUM_Q16_WORLD_BYTES,
            SMOLPBD_MEDIUM_Q16_SNAPSHOT_MAX_BYTES,
            SMOLPBD_MEDIUM_Q16_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_RIGID_Q16,
            SMOLPBD_RIGID_Q16_WORLD_BYTES,
            SMOLPBD_RIGID_Q16_SNAPSHOT_MAX_BYTES,
            SMOLPBD_RIGID_Q16_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_MIXED_Q16,
            SMOLPBD_MIXED_Q16_WORLD_BYTES,
            SMOLPBD_MIXED_Q16_SNAPSHOT_MAX_BYTES,
            SMOLPBD_MIXED_Q16_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_SMALL_Q32,
            SMOLPBD_SMALL_Q32_WORLD_BYTES,
            SMOLPBD_SMALL_Q32_SNAPSHOT_MAX_BYTES,
            SMOLPBD_SMALL_Q32_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_MEDIUM_Q32,
            SMOLPBD_MEDIUM_Q32_WORLD_BYTES,
            SMOLPBD_MEDIUM_Q32_SNAPSHOT_MAX_BYTES,
            SMOLPBD_MEDIUM_Q32_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_RIGID_Q32,
            SMOLPBD_RIGID_Q32_WORLD_BYTES,
            SMOLPBD_RIGID_Q32_SNAPSHOT_MAX_BYTES,
            SMOLPBD_RIGID_Q32_SAVE_STATE_MAX_BYTES,
        ),
        (
            SMOLPBD_CLASS_MIXED_Q32,
            SMOLPBD_MIXED_Q32_WORLD_BYTES,
            SMOLPBD_MIXED_Q32_SNAPSHOT_MAX_BYTES,
            SMOLPBD_MIXED_Q32_SAVE_STATE_MAX_BYTES,
        ),
    ];
    for (class, bytes, snap, save) in table {
        let i = info(class);
        assert!(i.world_align <= SMOLPBD_WORLD_ALIGN);
        if cfg!(target_pointer_width = "64") {
            // Exact, so the header's constants are not stale (update them from this failure).
            assert_eq!(
                (i.world_bytes, i.snapshot_max_bytes, i.save_state_max_bytes),
                (bytes, snap, save),
                "class {class}"
            );
        }
    }
    assert_eq!((info(SMOLPBD_CLASS_SMALL).particles, info(SMOLPBD_CLASS_RIGID).bodies), (64, 64));
    let mut i = ClassInfo::default();
    // SAFETY: valid output.
    assert_eq!(unsafe { smolpbd_class_get_info(0, &mut i) }, Status::UnknownClass);
    assert_eq!(i, ClassInfo::default(), "output unchanged on error");
}

#[test]
fn init_rejects_bad_storage_and_config_without_writing() {
    let bytes = info(SMOLPBD_CLASS_SMALL).world_bytes;
    let mut s = Storage::new(bytes + 8);
    let mut w = null_mut();
    let sentinel = 0x1234 as *mut SmolpbdWorld;
    let mut bad = Config::from(smolpbd::WorldConfig::<f32>::default());
    bad.dt = f32::NAN;
    let mut flag = Config::from(smolpbd::WorldConfig::<f32>::default());
    flag.particle_collisions = 2;
    let mut zero = Config::from(smolpbd::WorldConfig::<f32>::default());
    zero.substeps = 0;
    let base = s.ptr();
    // SAFETY: `base` has `bytes + 8` writable bytes (4 + bytes for the misaligned case).
    let misaligned = unsafe { (base as *mut u8).add(4) }.cast();
    let cases: [(Status, *mut core::ffi::c_void, usize, u32, *const Config, bool); 8] = [
        (Status::NullPointer, null_mut(), bytes, SMOLPBD_CLASS_SMALL, null(), true),
        (Status::NullPointer, base, bytes, SMOLPBD_CLASS_SMALL, null(), false),
        (Status::BufferTooSmall, base, bytes - 1, SMOLPBD_CLASS_SMALL, null(), true),
        (Status::Misaligned, misaligned, bytes, SMOLPBD_CLASS_SMALL, null(), true),
        (Status::UnknownClass, base, bytes, 0, null(), true),
        (Status::NonFinite, base, bytes, SMOLPBD_CLASS_SMALL, &bad, true),
        (Status::InvalidArgument, base, bytes, SMOLPBD_CLASS_SMALL, &flag, true),
        (Status::InvalidConfig, base, bytes, SMOLPBD_CLASS_SMALL, &zero, true),
    ];
    for (want, mem, len, class, cfg, with_out) in cases {
        w = sentinel;
        let o = if with_out { &mut w as *mut _ } else { null_mut() };
        // SAFETY: `mem` is NULL or has at least `len` writable bytes; `cfg` NULL or a config; `o` NULL or `&mut w`.
        assert_eq!(unsafe { smolpbd_world_init(mem, len, class, cfg, o) }, want);
        assert_eq!(w, sentinel, "{want:?}: output written");
        assert!(s.0.iter().all(|&x| x == 0xAAAA_AAAA_AAAA_AAAA), "{want:?}: storage written");
    }
    // SAFETY: as above.
    assert_eq!(unsafe { smolpbd_world_init(base, bytes, SMOLPBD_CLASS_SMALL, null(), &mut w) }, Status::Ok);
    assert_eq!(w as *mut core::ffi::c_void, base);
}

#[test]
fn calls_on_null_foreign_or_ended_worlds_are_rejected() {
    let mut junk = [0u64; 8];
    let junk_ptr = junk.as_mut_ptr() as *mut SmolpbdWorld;
    let mut h = 0u64;
    // SAFETY: NULL, or 64 readable bytes that are not a world.
    unsafe {
        assert_eq!(smolpbd_world_step(null_mut(), null_mut()), Status::NullPointer);
        assert_eq!(smolpbd_world_state_hash(null(), &mut h), Status::NullPointer);
        assert_eq!(smolpbd_world_step(junk_ptr, null_mut()), Status::NotAWorld);
        assert_eq!(smolpbd_world_step((junk_ptr as *mut u8).add(4).cast(), null_mut()), Status::Misaligned);
    }
    // SAFETY: as above (a magic word but no class 77), written through the same pointer.
    unsafe {
        *(junk_ptr as *mut u64) = u32::from_le_bytes(*b"SPBW") as u64 | (77u64 << 32);
        assert_eq!(smolpbd_world_step(junk_ptr, null_mut()), Status::NotAWorld);
    }
    let (_s, w) = make(SMOLPBD_CLASS_SMALL, None);
    let mut class = 0;
    // SAFETY: a world, then the same storage after it ended.
    unsafe {
        assert_eq!(smolpbd_world_class(w, &mut class), Status::Ok);
        assert_eq!(class, SMOLPBD_CLASS_SMALL);
        assert_eq!(smolpbd_world_end(w), Status::Ok);
        assert_eq!(smolpbd_world_step(w, null_mut()), Status::NotAWorld);
        assert_eq!(smolpbd_world_end(w), Status::NotAWorld);
    }
}

#[test]
fn stale_and_invalid_handles_are_errors_and_change_nothing() {
    let (_s, w) = make(SMOLPBD_CLASS_SMALL, None);
    let a = particle(w, v(0.0, 1.0, 0.0), 1.0);
    let mut removed = 99;
    // SAFETY: a world and valid outputs (the same for the whole test).
    unsafe {
        assert_eq!(smolpbd_particle_remove(w, a, &mut removed), Status::Ok);
        assert_eq!(removed, 0);
        let b = particle(w, v(0.0, 2.0, 0.0), 1.0);
        assert_eq!(b.index, a.index, "the lowest free slot is reused");
        let before = hash(w);
        let mut out = v(7.0, 7.0, 7.0);
        assert_eq!(smolpbd_particle_position(w, a, &mut out), Status::StaleHandle);
        assert_eq!(smolpbd_particle_set_velocity(w, a, v(1.0, 0.0, 0.0)), Status::StaleHandle);
        assert_eq!(
            smolpbd_particle_position(w, ParticleHandle { index: 63, generation: 0 }, &mut out),
            Status::InvalidHandle
        );
        assert_eq!(
            smolpbd_particle_position(w, ParticleHandle { index: 1 << 30, generation: 0 }, &mut out),
            Status::InvalidHandle
        );
        assert_eq!(out, v(7.0, 7.0, 7.0), "output unchanged");
        assert_eq!(hash(w), before, "world unchanged");
        assert_eq!(smolpbd_particle_position(w, b, &mut out), Status::Ok);
        assert_eq!(out, v(0.0, 2.0, 0.0));
    }
}

#[test]
fn wrong_values_leave_the_world_and_the_outputs_unchanged() {
    let (_s, w) = make(SMOLPBD_CLASS_MIXED, None);
    let a = particle(w, v(0.0, 1.0, 0.0), 1.0);
    let b = particle(w, v(1.0, 1.0, 0.0), 1.0);
    step(w, 3);
    let before = hash(w);
    let mut c = ConstraintHandle { index: 42, generation: 42 };
    let mut j = JointHandle { index: 42, generation: 42 };
    let mut bh = BodyHandle { index: 42, generation: 42 };
    let mut col = ColliderHandle { index: 42, generation: 42 };
    let plane = ColliderDesc {
        shape: SMOLPBD_SHAPE_PLANE,
        data: ColliderShapeData { plane: PlaneShape { normal: v(0.0, 1.0, 0.0), offset: 0.0 } },
        material: MaterialDesc::default(),
    };
    let mut body = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
    let mut joint = core::mem::MaybeUninit::<JointDesc>::uninit();
    // SAFETY: a world and valid pointers (the same for the whole test).
    unsafe {
        assert_eq!(smolpbd_joint_desc_default(SMOLPBD_JOINT_HINGE, joint.as_mut_ptr()), Status::Ok);
        let joint = joint.assume_init();
        let table: [(Status, Status, &str); 22] = [
            (smolpbd_particle_set_position(w, a, v(f32::INFINITY, 0.0, 0.0)), Status::NonFinite, "inf position"),
            (smolpbd_particle_apply_force(w, a, v(f32::NAN, 0.0, 0.0)), Status::NonFinite, "NaN force"),
            (smolpbd_particle_set_inv_mass(w, a, -1.0), Status::InvalidMass, "negative inverse mass"),
            (
                smolpbd_particle_set_kinematic_target(w, a, v(0.0, 0.0, 0.0)),
                Status::WrongKind,
                "target of a particle with mass",
            ),
            (
                smolpbd_distance_add(w, a, b, SMOLPBD_DISTANCE_EQUAL, 2.0, &mut c),
                Status::InvalidStiffness,
                "stiffness 2",
            ),
            (
                smolpbd_distance_add(w, a, a, SMOLPBD_DISTANCE_EQUAL, 1.0, &mut c),
                Status::DuplicateParticle,
                "a with itself",
            ),
            (smolpbd_distance_add(w, a, b, 3, 1.0, &mut c), Status::InvalidArgument, "distance kind 3"),
            (smolpbd_distance_add(w, a, b, SMOLPBD_DISTANCE_EQUAL, 1.0, null_mut()), Status::NullPointer, "no output"),
            (
                smolpbd_distance_add_with_rest(w, a, b, -1.0, SMOLPBD_DISTANCE_EQUAL, 1.0, &mut c),
                Status::InvalidSize,
                "rest -1",
            ),
            (smolpbd_volume_add(w, a, b, a, b, 1.0, &mut c), Status::DuplicateParticle, "degenerate tetrahedron"),
            (
                smolpbd_collider_add(w, &ColliderDesc { shape: 9, ..plane }, &mut col),
                Status::InvalidArgument,
                "collider shape 9",
            ),
            (
                smolpbd_collider_add(
                    w,
                    &ColliderDesc { material: MaterialDesc { mask: 8, ..Default::default() }, ..plane },
                    &mut col,
                ),
                Status::InvalidArgument,
                "material bit 8",
            ),
            (smolpbd_collider_add(w, null(), &mut col), Status::NullPointer, "NULL collider"),
            (
                smolpbd_collider_add(
                    w,
                    &ColliderDesc {
                        data: ColliderShapeData { plane: PlaneShape { normal: v(0.0, 0.0, 0.0), offset: 0.0 } },
                        ..plane
                    },
                    &mut col,
                ),
                Status::InvalidSize,
                "zero normal",
            ),
            (
                smolpbd_body_add(w, &BodyDesc { inv_mass: -1.0, ..body }, &mut bh),
                Status::InvalidMass,
                "body inverse mass -1",
            ),
            (
                smolpbd_body_add(w, &BodyDesc { shape: BodyShapeDesc { kind: 9, ..body.shape }, ..body }, &mut bh),
                Status::InvalidArgument,
                "body shape 9",
            ),
            (smolpbd_joint_add(w, &JointDesc { kind: 9, ..joint }, &mut j), Status::InvalidArgument, "joint kind 9"),
            (smolpbd_joint_add(w, &JointDesc { has_body1: 2, ..joint }, &mut j), Status::InvalidArgument, "flag 2"),
            (
                smolpbd_joint_add(w, &JointDesc { motor: MotorDesc { kind: 9, ..joint.motor }, ..joint }, &mut j),
                Status::InvalidArgument,
                "motor kind 9",
            ),
            (
                smolpbd_joint_add(
                    w,
                    &JointDesc { has_body1: 1, body1: BodyHandle { index: 3, generation: 0 }, ..joint },
                    &mut j,
                ),
                Status::InvalidHandle,
                "joint to a missing body",
            ),
            (smolpbd_world_set_group_damping(w, 17, 0.5), Status::InvalidConfig, "damping group 17"),
            (smolpbd_world_set_config(w, null()), Status::NullPointer, "NULL config"),
        ];
        for (got, want, what) in table {
            assert_eq!(got, want, "{what}");
        }
        assert_eq!(hash(w), before, "world unchanged by every error");
        assert_eq!((c.index, j.index, bh.index, col.index), (42, 42, 42, 42), "outputs unchanged");
        body.orientation = Quat { x: 0.0, y: 0.0, z: 0.0, w: 2.0 };
        assert_eq!(smolpbd_body_add(w, &body, &mut bh), Status::InvalidSize, "non-unit orientation");
        assert_eq!(smolpbd_body_desc_sphere(v(0.0, 0.0, 0.0), 0.0, 1.0, &mut body), Status::InvalidSize);
        assert_eq!(hash(w), before);
    }
}

#[test]
fn particle_only_classes_have_no_room_for_bodies_or_joints() {
    let (_s, w) = make(SMOLPBD_CLASS_SMALL, None);
    let mut d = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
    let mut bh = BodyHandle::default();
    let mut j = core::mem::MaybeUninit::<JointDesc>::uninit();
    let mut jh = JointHandle::default();
    // SAFETY: valid pointers.
    unsafe {
        assert_eq!(smolpbd_body_desc_cuboid(v(0.0, 1.0, 0.0), v(0.5, 0.5, 0.5), 100.0, &mut d), Status::Ok);
        assert_eq!(smolpbd_body_add(w, &d, &mut bh), Status::CapacityFull);
        // (No body can exist, so a joint names none: the world with itself is refused.)
        assert_eq!(smolpbd_joint_desc_default(SMOLPBD_JOINT_FIXED, j.as_mut_ptr()), Status::Ok);
        assert_eq!(smolpbd_joint_add(w, j.as_ptr(), &mut jh), Status::DuplicateParticle);
        let p = particle(w, v(0.0, 0.0, 0.0), 1.0);
        assert_eq!(smolpbd_particle_attachment_add(w, p, bh, v(0.0, 0.0, 0.0), 1.0, &mut jh), Status::InvalidHandle);
    }
}

#[test]
fn snapshot_round_trip_and_rejected_snapshots() {
    let (_s, w) = chain(SMOLPBD_CLASS_SMALL);
    step(w, 30);
    let mut buf = vec![0u8; SMOLPBD_SMALL_SNAPSHOT_MAX_BYTES];
    let mut n = 0usize;
    // SAFETY: a world, buffers of the lengths passed, valid outputs (the whole test).
    unsafe {
        assert_eq!(smolpbd_world_snapshot(w, null_mut(), 0, &mut n), Status::BufferTooSmall);
        let needed = n;
        assert_eq!(smolpbd_world_snapshot(w, buf.as_mut_ptr(), needed - 1, &mut n), Status::BufferTooSmall);
        assert_eq!(n, needed, "the length needed is reported");
        assert_eq!(smolpbd_world_snapshot(w, buf.as_mut_ptr(), buf.len(), null_mut()), Status::NullPointer);
        assert_eq!(smolpbd_world_snapshot(w, buf.as_mut_ptr(), buf.len(), &mut n), Status::Ok);
        assert_eq!(n, needed);
        let at30 = hash(w);
        step(w, 30);
        let at60 = hash(w);
        // Damaged bytes and a snapshot of another class are rejected, and the world stays at frame 60.
        buf[100] ^= 1;
        assert_eq!(smolpbd_world_restore(w, buf.as_ptr(), n), Status::ChecksumMismatch);
        buf[100] ^= 1;
        assert_eq!(smolpbd_world_restore(w, buf.as_ptr(), n - 1), Status::Truncated);
        assert_eq!(smolpbd_world_restore(w, null(), n), Status::NullPointer);
        assert_eq!(smolpbd_world_restore(w, null(), 0), Status::NullPointer);
        let (_m, medium) = make(SMOLPBD_CLASS_MEDIUM, None);
        assert_eq!(smolpbd_world_restore(medium, buf.as_ptr(), n), Status::LayoutMismatch);
        assert_eq!(smolpbd_snapshot_check(SMOLPBD_CLASS_SMALL, buf.as_ptr(), n), Status::Ok);
        assert_eq!(smolpbd_snapshot_check(SMOLPBD_CLASS_RIGID, buf.as_ptr(), n), Status::LayoutMismatch);
        assert_eq!(smolpbd_snapshot_check(9, buf.as_ptr(), n), Status::UnknownClass);
        assert_eq!(hash(w), at60);
        // Restored into a fresh world of the class, it continues as the original did.
        let (_t, other) = make(SMOLPBD_CLASS_SMALL, None);
        assert_eq!(smolpbd_world_restore(other, buf.as_ptr(), n), Status::Ok);
        assert_eq!(hash(other), at30);
        step(other, 30);
        assert_eq!(hash(other), at60);
    }
}

#[test]
fn save_state_round_trip_and_topology_check() {
    let (_s, w) = chain(SMOLPBD_CLASS_SMALL);
    step(w, 10);
    let mut size = 0usize;
    let mut buf = vec![0u8; SMOLPBD_SMALL_SAVE_STATE_MAX_BYTES];
    let mut n = 0usize;
    // SAFETY: as in the snapshot test.
    unsafe {
        assert_eq!(smolpbd_world_state_size(w, &mut size), Status::Ok);
        assert_eq!(smolpbd_world_save_state(w, buf.as_mut_ptr(), size - 1, &mut n), Status::BufferTooSmall);
        assert_eq!(n, size);
        assert_eq!(smolpbd_world_save_state(w, buf.as_mut_ptr(), buf.len(), &mut n), Status::Ok);
        let saved = hash(w);
        step(w, 5);
        let after5 = hash(w);
        assert_eq!(smolpbd_world_load_state(w, buf.as_ptr(), n), Status::Ok);
        assert_eq!(hash(w), saved);
        step(w, 5);
        assert_eq!(hash(w), after5, "the rolled-back world replays the same frames");
        particle(w, v(0.0, 0.0, 0.0), 1.0);
        let changed = hash(w);
        assert_eq!(smolpbd_world_load_state(w, buf.as_ptr(), n), Status::TopologyChanged);
        assert_eq!(hash(w), changed);
    }
}

#[test]
fn rigid_class_runs_a_motorised_hinge_and_reads_it_back() {
    let (_s, w) = make(SMOLPBD_CLASS_RIGID, None);
    let mut d = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
    let mut door = BodyHandle::default();
    let mut j = core::mem::MaybeUninit::<JointDesc>::uninit();
    let mut hinge = JointHandle::default();
    let mut angle = 0.0f32;
    // SAFETY: a world and valid pointers.
    unsafe {
        assert_eq!(smolpbd_body_desc_cuboid(v(0.5, 1.0, 0.0), v(0.5, 1.0, 0.02), 200.0, &mut d), Status::Ok);
        assert_eq!(smolpbd_body_add(w, &d, &mut door), Status::Ok);
        assert_eq!(smolpbd_joint_desc_default(SMOLPBD_JOINT_HINGE, j.as_mut_ptr()), Status::Ok);
        let mut jd = j.assume_init();
        assert_eq!(smolpbd_frame_with_axis(v(0.0, 1.0, 0.0), v(0.0, 1.0, 0.0), &mut jd.frame1), Status::Ok);
        assert_eq!(smolpbd_frame_with_axis(v(-0.5, 0.0, 0.0), v(0.0, 1.0, 0.0), &mut jd.frame2), Status::Ok);
        jd.has_body2 = 1;
        jd.body2 = door;
        jd.has_limits = 1;
        jd.lo = -1.5;
        jd.hi = 1.5;
        jd.motor = MotorDesc { kind: SMOLPBD_MOTOR_VELOCITY, speed: 1.0, max_effort: 100.0, ..MotorDesc::default() };
        assert_eq!(smolpbd_joint_add(w, &jd, &mut hinge), Status::Ok);
        step(w, 60);
        assert_eq!(smolpbd_hinge_angle(w, hinge, &mut angle), Status::Ok);
        assert!(angle > 0.5 && angle < 1.5, "the motor turned the door: {angle}");
        let mut pos = 0.0;
        assert_eq!(smolpbd_slider_position(w, hinge, &mut pos), Status::WrongKind);
        let off = MotorDesc::default();
        assert_eq!(smolpbd_slider_set_motor(w, hinge, &off), Status::WrongKind);
        assert_eq!(smolpbd_hinge_set_motor(w, hinge, &off), Status::Ok);
        let mut q = Quat { x: 0.0, y: 0.0, z: 0.0, w: 0.0 };
        assert_eq!(smolpbd_body_orientation(w, door, &mut q), Status::Ok);
        assert!((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0).abs() < 1e-4);
        let (mut ii, mut l) = (Vec3::default(), Vec3::default());
        assert_eq!(smolpbd_body_inv_inertia(w, door, &mut ii), Status::Ok);
        assert!(ii.x > 0.0 && ii.y > 0.0 && ii.z > 0.0);
        assert_eq!(smolpbd_body_angular_momentum(w, door, &mut l), Status::Ok);
        assert!(l.y > 0.0, "turning about +y: {l:?}");
        let mut can = 9u8;
        assert_eq!(smolpbd_body_can_sleep(w, door, &mut can), Status::Ok);
        assert_eq!(can, 1);
        assert_eq!(smolpbd_body_set_can_sleep(w, door, 2), Status::InvalidArgument);
        assert_eq!(smolpbd_body_set_can_sleep(w, door, 0), Status::Ok);
        assert_eq!(smolpbd_body_can_sleep(w, door, &mut can), Status::Ok);
        assert_eq!(can, 0);
        let mut removed = 0;
        assert_eq!(smolpbd_body_remove(w, door, &mut removed), Status::Ok);
        assert_eq!(removed, 1, "the hinge went with the door");
        assert_eq!(smolpbd_hinge_angle(w, hinge, &mut angle), Status::StaleHandle);
    }
}

#[test]
fn mixed_class_hangs_a_particle_from_a_body_and_counts_items() {
    let (_s, w) = make(SMOLPBD_CLASS_MIXED, None);
    let mut d = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
    let mut bar = BodyHandle::default();
    let mut att = JointHandle::default();
    let mut counts = Counts::default();
    let mut stats = StepStats { contacts_found: 9, ..StepStats::default() };
    // SAFETY: a world and valid pointers.
    unsafe {
        assert_eq!(smolpbd_body_desc_fixed(v(0.0, 2.0, 0.0), &mut d), Status::Ok);
        assert_eq!(smolpbd_body_add(w, &d, &mut bar), Status::Ok);
        let p = particle(w, v(0.0, 1.5, 0.0), 1.0);
        assert_eq!(smolpbd_particle_attachment_add(w, p, bar, v(0.0, -0.5, 0.0), 1.0, &mut att), Status::Ok);
        let plane = ColliderDesc {
            shape: SMOLPBD_SHAPE_PLANE,
            data: ColliderShapeData { plane: PlaneShape { normal: v(0.0, 1.0, 0.0), offset: 0.0 } },
            material: MaterialDesc { mask: SMOLPBD_MATERIAL_RESTITUTION, restitution: 0.5, ..Default::default() },
        };
        let mut col = ColliderHandle::default();
        assert_eq!(smolpbd_collider_add(w, &plane, &mut col), Status::Ok);
        assert_eq!(smolpbd_world_step(w, &mut stats), Status::Ok);
        assert_eq!(stats.contacts_dropped, 0);
        step(w, 59);
        let mut x = Vec3::default();
        assert_eq!(smolpbd_particle_position(w, p, &mut x), Status::Ok);
        assert!((x.y - 1.5).abs() < 1e-3, "the particle hangs from the bar: {x:?}");
        let (mut a1, mut a2) = (Vec3::default(), Vec3::default());
        assert_eq!(smolpbd_joint_anchors(w, att, &mut a1, &mut a2), Status::Ok);
        assert_eq!(smolpbd_world_counts(w, &mut counts), Status::Ok);
        assert_eq!(counts, Counts { particles: 1, constraints: 0, colliders: 1, bodies: 1, joints: 1 });
        let mut frame = 0;
        assert_eq!(smolpbd_world_frame(w, &mut frame), Status::Ok);
        assert_eq!(frame, 60);
        assert_eq!(smolpbd_world_reset(w, null()), Status::Ok);
        assert_eq!(smolpbd_world_counts(w, &mut counts), Status::Ok);
        assert_eq!(counts, Counts::default());
    }
}

#[test]
fn contacts_of_a_particle_on_a_plane_and_of_a_pair_are_read_back() {
    let (_s, w) = make(SMOLPBD_CLASS_SMALL, None);
    let plane = ColliderDesc {
        shape: SMOLPBD_SHAPE_PLANE,
        data: ColliderShapeData { plane: PlaneShape { normal: v(0.0, 1.0, 0.0), offset: 0.0 } },
        material: MaterialDesc::default(),
    };
    let mut col = ColliderHandle::default();
    let d = |x: f32, y: f32| ParticleDesc {
        position: v(x, y, 0.0),
        velocity: Vec3::default(),
        inv_mass: 1.0,
        radius: 0.1,
        group: 0,
    };
    let (mut a, mut b) = (ParticleHandle::default(), ParticleHandle::default());
    // SAFETY: a world and valid pointers (the whole test).
    unsafe {
        assert_eq!(smolpbd_collider_add(w, &plane, &mut col), Status::Ok);
        // a rests on the plane, b on a
        assert_eq!(smolpbd_particle_add(w, &d(0.0, 0.1), &mut a), Status::Ok);
        assert_eq!(smolpbd_particle_add(w, &d(0.0, 0.3), &mut b), Status::Ok);
        step(w, 30);
        let mut st = StepStats::default();
        assert_eq!(smolpbd_world_step(w, &mut st), Status::Ok);
        let (mut xa, mut xb) = (Vec3::default(), Vec3::default());
        assert_eq!(smolpbd_particle_position(w, a, &mut xa), Status::Ok);
        assert_eq!(smolpbd_particle_position(w, b, &mut xb), Status::Ok);
        assert!((xa.y - 0.1).abs() < 0.01 && (xb.y - 0.3).abs() < 0.01, "at rest: {xa:?} {xb:?}");
        let mut n = 99usize;
        assert_eq!(smolpbd_world_contacts(w, null_mut(), 0, &mut n), Status::BufferTooSmall);
        assert!(n >= 2, "a–plane and a–b: {n}");
        assert_eq!(n, st.contacts_found as usize / 4, "the last of the 4 substeps' contacts");
        let mut buf = vec![Contact::default(); n + 2];
        let mut short = vec![Contact { particle: 77, ..Contact::default() }; n - 1];
        let mut m = 0usize;
        assert_eq!(smolpbd_world_contacts(w, short.as_mut_ptr(), short.len(), &mut m), Status::BufferTooSmall);
        assert_eq!(m, n, "the number needed");
        assert!(short.iter().all(|c| c.particle == 77), "nothing copied on error");
        assert_eq!(smolpbd_world_contacts(w, buf.as_mut_ptr(), buf.len(), null_mut()), Status::NullPointer);
        assert_eq!(smolpbd_world_contacts(w, null_mut(), 5, &mut m), Status::NullPointer);
        assert_eq!(smolpbd_world_contacts(w, buf.as_mut_ptr(), buf.len(), &mut m), Status::Ok);
        assert_eq!(m, n);
        // Canonical order: the collider contacts first, then the pair.
        let c0 = buf[0];
        assert_eq!((c0.particle, c0.other_kind, c0.other), (a.index, SMOLPBD_CONTACT_COLLIDER, col.index));
        assert!((c0.normal.y - 1.0).abs() < 1e-6 && c0.normal.x.abs() < 1e-6, "plane normal {:?}", c0.normal);
        let pair = buf[..n].iter().find(|c| c.other_kind == SMOLPBD_CONTACT_PARTICLE).expect("the pair");
        assert_eq!((pair.particle, pair.other), (a.index, b.index), "(lower, higher) slot");
        // from b toward a: down
        assert!((pair.normal.y + 1.0).abs() < 1e-3, "pair normal {:?}", pair.normal);
        assert!(buf[..n].iter().all(|c| c.normal_correction >= 0.0 && c.normal_correction.is_finite()));
        // A Q16 call on this f32 world is the wrong scalar.
        let mut q = crate::api_q16::readback::ContactQ16::default();
        assert_eq!(crate::api_q16::readback::smolpbd_world_contacts_q16(w, &mut q, 1, &mut m), Status::WrongScalar);
    }
}

#[test]
fn body_contacts_of_a_box_on_the_ground_push_it_up() {
    let (_s, w) = make(SMOLPBD_CLASS_RIGID, None);
    let plane = ColliderDesc {
        shape: SMOLPBD_SHAPE_PLANE,
        data: ColliderShapeData { plane: PlaneShape { normal: v(0.0, 1.0, 0.0), offset: 0.0 } },
        material: MaterialDesc::default(),
    };
    let mut col = ColliderHandle::default();
    let mut d = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
    let mut bh = BodyHandle::default();
    // SAFETY: a world and valid pointers.
    unsafe {
        assert_eq!(smolpbd_collider_add(w, &plane, &mut col), Status::Ok);
        assert_eq!(smolpbd_body_desc_cuboid(v(0.0, 0.5, 0.0), v(0.5, 0.5, 0.5), 100.0, &mut d), Status::Ok);
        assert_eq!(smolpbd_body_add(w, &d, &mut bh), Status::Ok);
        step(w, 30);
        let mut n = 0usize;
        assert_eq!(smolpbd_world_body_contacts(w, null_mut(), 0, &mut n), Status::BufferTooSmall);
        assert!(n >= 4, "a resting box touches with its bottom corners: {n}");
        let mut buf = vec![BodyContact::default(); n];
        assert_eq!(smolpbd_world_body_contacts(w, buf.as_mut_ptr(), n, &mut n), Status::Ok);
        for c in &buf {
            assert_eq!((c.body, c.other_kind, c.other), (bh.index, SMOLPBD_CONTACT_COLLIDER, SMOLPBD_NO_INDEX));
            assert!((c.normal.y - 1.0).abs() < 1e-6, "{c:?}");
        }
        assert!(buf.iter().any(|c| c.normal_correction > 0.0), "gravity presses the box on the ground");
        // A particle-only class has none.
        let (_t, small) = make(SMOLPBD_CLASS_SMALL, None);
        assert_eq!(smolpbd_world_body_contacts(small, null_mut(), 0, &mut n), Status::Ok);
        assert_eq!(n, 0);
    }
}

#[test]
fn constraints_read_back_their_kind_particles_and_rest_values() {
    let (_s, w) = make(SMOLPBD_CLASS_SMALL, None);
    let p: Vec<ParticleHandle> = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)]
        .iter()
        .map(|&x| particle(w, x, 1.0))
        .collect();
    let (mut dist, mut att, mut vol, mut bend) = Default::default();
    let mut info = ConstraintInfo::default();
    // SAFETY: a world and valid pointers.
    unsafe {
        assert_eq!(
            smolpbd_distance_add_with_rest(w, p[0], p[1], 0.75, SMOLPBD_DISTANCE_MAX, 0.5, &mut dist),
            Status::Ok
        );
        assert_eq!(smolpbd_attachment_add(w, p[2], v(0.0, 2.0, 0.0), 1.0, &mut att), Status::Ok);
        assert_eq!(smolpbd_volume_add(w, p[0], p[1], p[2], p[3], 1.0, &mut vol), Status::Ok);
        assert_eq!(smolpbd_bending_add(w, p[0], p[3], p[1], p[2], 0.25, &mut bend), Status::Ok);
        assert_eq!(smolpbd_constraint_get(w, dist, &mut info), Status::Ok);
        assert_eq!((info.kind, info.count, info.distance_kind), (SMOLPBD_CONSTRAINT_DISTANCE, 2, SMOLPBD_DISTANCE_MAX));
        assert_eq!((info.particles[0], info.particles[1], info.rest, info.stiffness), (p[0], p[1], 0.75, 0.5));
        assert_eq!(smolpbd_constraint_get(w, att, &mut info), Status::Ok);
        assert_eq!(
            (info.kind, info.count, info.particles[0], info.target),
            (SMOLPBD_CONSTRAINT_ATTACHMENT, 1, p[2], v(0.0, 2.0, 0.0))
        );
        assert_eq!(smolpbd_constraint_get(w, vol, &mut info), Status::Ok);
        assert_eq!((info.kind, info.count), (SMOLPBD_CONSTRAINT_VOLUME, 4));
        assert_eq!(info.particles, [p[0], p[1], p[2], p[3]]);
        // The corner tetrahedron of unit edges holds 1/6 m³ (within f32 rounding).
        assert!((info.rest - 1.0 / 6.0).abs() < 1e-6, "rest volume {}", info.rest);
        assert_eq!(smolpbd_constraint_get(w, bend, &mut info), Status::Ok);
        assert_eq!((info.kind, info.count, info.stiffness), (SMOLPBD_CONSTRAINT_BENDING, 4, 0.25));
        assert_eq!(info.particles, [p[0], p[3], p[1], p[2]]);
        // A removed constraint is a stale handle, the output unchanged.
        assert_eq!(smolpbd_constraint_remove(w, dist), Status::Ok);
        let before = info;
        assert_eq!(smolpbd_constraint_get(w, dist, &mut info), Status::StaleHandle);
        assert_eq!(smolpbd_constraint_get(w, dist, null_mut()), Status::NullPointer);
        assert_eq!(info, before);
    }
}

#[test]
fn joints_read_back_their_description_anchors_and_reading() {
    let (_s, w) = make(SMOLPBD_CLASS_MIXED, None);
    let mut d = BodyDesc::from(smolpbd::BodyDesc::fixed(smolpbd::Vec3::ZERO));
    let (mut door, mut hinge, mut att) = Default::default();
    let mut j = core::mem::MaybeUninit::<JointDesc>::uninit();
    let mut info = core::mem::MaybeUninit::<JointInfo>::uninit();
    // SAFETY: a world and valid pointers.
    unsafe {
        assert_eq!(smolpbd_body_desc_cuboid(v(0.5, 1.0, 0.0), v(0.5, 1.0, 0.025), 250.0, &mut d), Status::Ok);
        assert_eq!(smolpbd_body_add(w, &d, &mut door), Status::Ok);
        assert_eq!(smolpbd_joint_desc_default(SMOLPBD_JOINT_HINGE, j.as_mut_ptr()), Status::Ok);
        let mut jd = j.assume_init();
        assert_eq!(smolpbd_frame_with_axis(v(0.0, 1.0, 0.0), v(0.0, 1.0, 0.0), &mut jd.frame1), Status::Ok);
        assert_eq!(smolpbd_frame_with_axis(v(-0.5, 0.0, 0.0), v(0.0, 1.0, 0.0), &mut jd.frame2), Status::Ok);
        jd.has_body2 = 1;
        jd.body2 = door;
        jd.has_limits = 1;
        jd.lo = -0.1;
        jd.hi = 1.2;
        jd.angular_damping = 0.5;
        jd.motor = MotorDesc { kind: SMOLPBD_MOTOR_VELOCITY, speed: 1.5, max_effort: 40.0, ..MotorDesc::default() };
        assert_eq!(smolpbd_joint_add(w, &jd, &mut hinge), Status::Ok);
        step(w, 30);
        assert_eq!(smolpbd_joint_get(w, hinge, info.as_mut_ptr()), Status::Ok);
        let i = info.assume_init();
        assert_eq!(i.kind, SMOLPBD_JOINT_HINGE);
        // The description as given, but for the frame rotations, normalised on insertion (1 ulp here).
        let mut desc = i.desc;
        for (got, want) in
            [(&mut desc.frame1.rotation, jd.frame1.rotation), (&mut desc.frame2.rotation, jd.frame2.rotation)]
        {
            let d = [got.x - want.x, got.y - want.y, got.z - want.z, got.w - want.w];
            assert!(d.iter().all(|e| e.abs() < 1e-6), "{got:?} vs {want:?}");
            *got = want;
        }
        assert_eq!(desc, jd);
        let mut angle = 0.0;
        assert_eq!(smolpbd_hinge_angle(w, hinge, &mut angle), Status::Ok);
        assert_eq!(i.reading, angle);
        assert!(angle > 0.2, "the motor opened the door: {angle}");
        let (mut a1, mut a2) = (Vec3::default(), Vec3::default());
        assert_eq!(smolpbd_joint_anchors(w, hinge, &mut a1, &mut a2), Status::Ok);
        assert_eq!((i.anchor1, i.anchor2), (a1, a2));
        // A particle attachment.
        let p = particle(w, v(1.0, 0.0, 0.0), 1.0);
        assert_eq!(smolpbd_particle_attachment_add(w, p, door, v(0.5, -1.0, 0.0), 0.5, &mut att), Status::Ok);
        assert_eq!(smolpbd_joint_get(w, att, info.as_mut_ptr()), Status::Ok);
        let i = info.assume_init();
        assert_eq!(
            (i.kind, i.particle, i.desc.body2, i.desc.frame2.anchor),
            (SMOLPBD_JOINT_PARTICLE, p, door, v(0.5, -1.0, 0.0))
        );
        assert_eq!((i.desc.has_body2, i.desc.stiffness, i.reading), (1, 0.5, 0.0));
        // Stale: removed with its body; the output unchanged.
        assert_eq!(smolpbd_body_remove(w, door, null_mut()), Status::Ok);
        assert_eq!(smolpbd_joint_get(w, hinge, info.as_mut_ptr()), Status::StaleHandle);
        assert_eq!(info.assume_init().kind, SMOLPBD_JOINT_PARTICLE);
    }
}

/// `Input` of `kind` with the other fields from `smolpbd_input_decode` of
/// nothing useful: zero.
fn input(kind: u32) -> crate::api_f32::input::Input {
    // SAFETY: every field of the struct is a plain number: all-zero bytes are a value.
    let mut i: crate::api_f32::input::Input = unsafe { core::mem::zeroed() };
    i.kind = kind;
    i
}

#[test]
fn inputs_encode_decode_and_apply_as_the_api_calls_do() {
    use crate::api_f32::input::*;
    let (_s, w) = chain(SMOLPBD_CLASS_SMALL);
    let (_t, peer) = chain(SMOLPBD_CLASS_SMALL);
    let (_u, direct) = chain(SMOLPBD_CLASS_SMALL);
    let end = ParticleHandle { index: 31, generation: 0 };
    let mut kick = input(SMOLPBD_INPUT_IMPULSE);
    kick.particle = end;
    kick.vector = v(0.5, 0.25, -0.125);
    let mut add = input(SMOLPBD_INPUT_ADD_PARTICLE);
    add.particle_desc =
        ParticleDesc { position: v(2.0, 1.0, 0.0), velocity: v(0.0, 3.0, 0.0), inv_mass: 2.0, radius: 0.05, group: 0 };
    let mut buf = [0u8; SMOLPBD_INPUT_MAX_BYTES];
    let mut n = 0usize;
    // SAFETY: worlds and valid pointers (the whole test).
    unsafe {
        for (f, i) in [(10, kick), (20, add)] {
            step(w, f);
            step(peer, f);
            step(direct, f);
            // local: apply the C struct; peer: decode + apply the bytes; direct: the API call
            let mut a = Applied { kind: 99, ..Applied::default() };
            assert_eq!(smolpbd_world_apply(w, &i, &mut a), Status::Ok);
            assert_eq!(smolpbd_input_encode(&i, buf.as_mut_ptr(), buf.len(), &mut n), Status::Ok);
            let mut used = 0usize;
            let mut b = Applied::default();
            assert_eq!(smolpbd_world_apply_input(peer, buf.as_ptr(), n, &mut used, &mut b), Status::Ok);
            assert_eq!((used, a), (n, b), "the same effect from the bytes");
            match i.kind {
                SMOLPBD_INPUT_IMPULSE => {
                    assert_eq!(a.kind, SMOLPBD_APPLIED_DONE);
                    assert_eq!(smolpbd_particle_apply_impulse(direct, end, i.vector), Status::Ok);
                }
                _ => {
                    let mut h = ParticleHandle::default();
                    assert_eq!(smolpbd_particle_add(direct, &i.particle_desc, &mut h), Status::Ok);
                    assert_eq!(
                        (a.kind, a.index, a.generation),
                        (SMOLPBD_APPLIED_ADDED_PARTICLE, h.index, h.generation)
                    );
                }
            }
            // decode gives the input back
            let mut back = input(0);
            assert_eq!(smolpbd_input_decode(buf.as_ptr(), n, &mut back, &mut used), Status::Ok);
            assert_eq!((back, used), (i, n));
            assert_eq!(hash(w), hash(peer));
            assert_eq!(hash(w), hash(direct), "apply = the API call");
        }
        step(w, 30);
        step(peer, 30);
        assert_eq!(hash(w), hash(peer), "lockstep peers stay identical");
        // Malformed or rejected bytes change nothing.
        let before = hash(peer);
        assert_eq!(smolpbd_input_encode(&kick, buf.as_mut_ptr(), buf.len(), &mut n), Status::Ok);
        let mut used = 7usize;
        assert_eq!(smolpbd_world_apply_input(peer, buf.as_ptr(), n - 1, &mut used, null_mut()), Status::Truncated);
        let bad_tag = [200u8; 32];
        assert_eq!(smolpbd_world_apply_input(peer, bad_tag.as_ptr(), 32, &mut used, null_mut()), Status::InvalidTag);
        assert_eq!(smolpbd_world_apply_input(peer, null(), 0, &mut used, null_mut()), Status::NullPointer);
        let mut nan = kick;
        nan.vector.y = f32::NAN;
        assert_eq!(smolpbd_input_encode(&nan, buf.as_mut_ptr(), buf.len(), &mut n), Status::Ok);
        assert_eq!(smolpbd_world_apply_input(peer, buf.as_ptr(), n, &mut used, null_mut()), Status::NonFinite);
        let mut stale = kick;
        stale.particle.generation = 5;
        assert_eq!(smolpbd_input_encode(&stale, buf.as_mut_ptr(), buf.len(), &mut n), Status::Ok);
        assert_eq!(smolpbd_world_apply_input(peer, buf.as_ptr(), n, &mut used, null_mut()), Status::StaleHandle);
        assert_eq!(smolpbd_world_apply(peer, &stale, null_mut()), Status::StaleHandle);
        assert_eq!(smolpbd_world_apply(peer, &input(99), null_mut()), Status::InvalidArgument);
        assert_eq!(smolpbd_input_encode(&input(0), buf.as_mut_ptr(), buf.len(), &mut n), Status::InvalidArgument);
        assert_eq!(smolpbd_input_encode(&kick, buf.as_mut_ptr(), 3, &mut n), Status::BufferTooSmall);
        assert_eq!(n, 21, "the length needed: tag, handle, vector");
        assert_eq!(used, 7, "no output on error");
        assert_eq!(hash(peer), before, "the world unchanged by every error");
    }
}
