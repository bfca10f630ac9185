//! Tests of the C ABI, called as C calls it: raw pointers into storage the
//! test owns, status codes, outputs that must stay unchanged on error.

use crate::api_f32::body::*;
use crate::api_f32::desc::*;
use crate::api_f32::particle::*;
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
