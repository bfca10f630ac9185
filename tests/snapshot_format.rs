//! The snapshot format as documented (README "Snapshots, inputs, replay",
//! `src/snapshot.rs`): sizes from the documented per-record byte counts for
//! every scene and scalar, the size bound of a body world, and for a small
//! contact world (boxes resting on a plane and on each other, a material, a
//! joint, a removed body): every single-bit flip and every truncation is
//! rejected with the world unchanged, and crafted body, joint and
//! configuration records with a valid checksum are rejected with the named
//! error.

use crate::common::snap::{
    assert_every_bit_flip_rejected, assert_every_truncation_rejected, get_f32, get_u32, put_f32, put_u32, reseal, snap,
};
use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::snapshot::HEADER_BYTES;
use smolpbd::{
    BodyDesc, Collider, Constraint, Error, Frame, JointDesc, JointKind, Material, ParticleDesc, Quat, Real,
    RestoreError, ScalarKind, Shape, Stiffness, Vec3, World, WorldConfig, Q16, Q32,
};

/// The documented bytes of each record, `(f32 and Q16.16, Q32.32)`: the
/// README's snapshot record table. Every size below is computed from these.
mod record {
    /// Header 52, CRC 4, frame u64, configuration (13 reals + 13 bytes), the
    /// five section counts (u32), 16 damping-group reals: an empty world.
    pub const FIXED: (usize, usize) = (213, 329);
    /// Generation u32, flags u8, group u8, 14 reals.
    pub const PARTICLE: (usize, usize) = (62, 118);
    /// Generation u32, flags u8, 33 reals, shape tag u8 + 3 reals, material
    /// mask u8 + 3 reals, sleep timer u32, island u32.
    pub const BODY: (usize, usize) = (159, 303);
    /// Constraint slots (generation u32, kind tag u8, the kind's fields, the
    /// stiffness tag u8 + real).
    pub const DISTANCE: (usize, usize) = (23, 31);
    pub const ATTACHMENT: (usize, usize) = (26, 42);
    pub const BENDING: (usize, usize) = (42, 62);
    pub const VOLUME: (usize, usize) = (30, 38);
    /// Collider slots without materials (generation u32, shape tag u8, the
    /// shape's reals, three material presence bytes); each material set adds one real.
    pub const PLANE_OR_SPHERE: (usize, usize) = (24, 40);
    pub const BOX: (usize, usize) = (48, 88);
    pub const CAPSULE: (usize, usize) = (36, 64);
    /// A ball joint without swing or twist limits: generation u32, kind tag
    /// u8, the two body indices (u32), two frames (7 reals each), the
    /// stiffness tag u8 + real, two damping reals, two absent-limit bytes.
    pub const BALL_JOINT: (usize, usize) = (84, 152);
}

fn bytes<R: Real>(rec: (usize, usize)) -> usize {
    match R::KIND {
        ScalarKind::Q32_32 => rec.1,
        _ => rec.0,
    }
}

/// The size the documented records predict for a freshly built world (no
/// removed slots, so slot counts are live counts) whose joints, if any, are
/// all unlimited ball joints (`ball_joints`); `None` for other joints (their
/// records vary by kind and limits; not in the table).
fn predicted<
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
    ball_joints: bool,
) -> Option<usize> {
    if w.joint_count() > 0 && !ball_joints {
        return None;
    }
    let b = bytes::<R>;
    let constraints: usize = w
        .constraints()
        .map(|(_, c)| match c {
            Constraint::Distance(_) => b(record::DISTANCE),
            Constraint::Attachment(_) => b(record::ATTACHMENT),
            Constraint::Bending(_) => b(record::BENDING),
            Constraint::Volume(_) => b(record::VOLUME),
        })
        .sum();
    let colliders: usize = w
        .colliders()
        .map(|(_, c)| {
            let shape = match c.shape {
                Shape::Plane { .. } | Shape::Sphere { .. } => b(record::PLANE_OR_SPHERE),
                Shape::Box { .. } => b(record::BOX),
                Shape::Capsule { .. } => b(record::CAPSULE),
            };
            let materials = [c.static_friction, c.dynamic_friction, c.restitution].iter().flatten().count();
            shape + materials * R::BYTES
        })
        .sum();
    Some(
        b(record::FIXED)
            + w.particle_count() * b(record::PARTICLE)
            + w.body_count() * b(record::BODY)
            + constraints
            + colliders
            + w.joint_count() * b(record::BALL_JOINT),
    )
}

struct Sizes<'a>(Scene, &'a mut Vec<String>);

impl<R: Real> SceneVisitor<R> for Sizes<'_> {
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
        let what = format!("{} ({:?})", self.0.name(), R::KIND);
        // capsule_chain's links are unlimited ball joints.
        if let Some(want) = predicted(w, self.0 == Scene::CapsuleChain) {
            assert_eq!(snap(w).len(), want, "{what}: snapshot size vs the documented records");
            // The size is a function of the slots, not of the motion.
            w.step().unwrap();
            assert_eq!(snap(w).len(), want, "{what}: after a step");
            self.1.push(self.0.name().to_string());
        }
    }
}

#[test]
fn snapshot_sizes_are_the_documented_fixed_part_plus_records_for_every_scene_and_scalar() {
    // Exact, no tolerance: the format has no variable-length encoding.
    let run = || {
        let mut covered = Vec::new();
        for &scene in Scene::ALL {
            scenes::visit::<f32, _>(scene, Sizes(scene, &mut covered)).unwrap();
            scenes::visit::<Q16, _>(scene, Sizes(scene, &mut covered)).unwrap();
            scenes::visit::<Q32, _>(scene, Sizes(scene, &mut covered)).unwrap();
        }
        covered
    };
    let covered = std::thread::Builder::new().stack_size(64 << 20).spawn(run).unwrap().join().unwrap();
    let scenes =
        ["chain", "cloth", "pour", "soft_block", "capsule_chain", "stack", "pyramid", "bin", "dominoes", "cloth_box"];
    for name in scenes {
        assert_eq!(covered.iter().filter(|n| *n == name).count(), 3, "{name} checked in all three scalars");
    }
}

#[test]
fn the_size_bound_of_a_body_world_is_reached_when_every_slot_holds_its_largest_record() {
    // Bodies have fixed-size records; the particle, bending and box-collider
    // slots are the largest of their sections. No joints (J = 0).
    type W = World<f32, 4, 1, 1, 1, 3, 0, 4>;
    let mut w = W::new(WorldConfig::default());
    let ps = [(0.0, 0.0), (1.0, 0.0), (0.5, 1.0), (0.5, -1.0)]
        .map(|(x, y)| w.add_particle(ParticleDesc::new(Vec3::new(x, y + 5.0, 0.0))).unwrap());
    w.add_bending(ps[0], ps[1], ps[2], ps[3], Stiffness::Pbd(0.5)).unwrap();
    let shape = Shape::Box { center: Vec3::new(0.0, -1.0, 0.0), rotation: Quat::IDENTITY, half_extents: Vec3::ONE };
    let c = Collider {
        static_friction: Some(0.5),
        dynamic_friction: Some(0.4),
        restitution: Some(0.1),
        ..Collider::new(shape)
    };
    w.add_collider(c).unwrap();
    for k in 0..3 {
        let d = BodyDesc::cuboid(Vec3::new(3.0 * k as f32, 1.0, 0.0), Vec3::splat(0.2), 500.0).unwrap();
        w.add_body(d.with_material(Material::new(0.6, 0.5, 0.2))).unwrap();
    }
    assert_eq!(snap(&w).len(), W::SNAPSHOT_MAX_BYTES);
    assert_eq!(Some(W::SNAPSHOT_MAX_BYTES), predicted(&w, false));
}

// ----- a small contact world, damaged and crafted -----------------------------

type Small = World<f32, 1, 1, 1, 1, 4, 1, 16>;

/// A plane; box 0 (material μ_s 0.6, μ_d 0.5, e 0.125) on it, box 1 on box
/// 0, a sphere hanging from the world on a ball joint beside them, and body
/// slot 3 removed. Stepped 20 frames: resting contacts, swinging sphere.
fn small_world() -> Small {
    let config = WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() };
    let mut w = Small::try_new(config).unwrap();
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.0 })).unwrap();
    let h = 0.2;
    let a = BodyDesc::cuboid(Vec3::new(0.0, h, 0.0), Vec3::splat(h), 500.0).unwrap();
    w.add_body(a.with_material(Material::new(0.6, 0.5, 0.125))).unwrap();
    w.add_body(BodyDesc::cuboid(Vec3::new(0.05, 3.0 * h, 0.0), Vec3::splat(h), 500.0).unwrap()).unwrap();
    let ball = w.add_body(BodyDesc::sphere(Vec3::new(1.0, 0.5, 0.0), 0.1, 800.0).unwrap()).unwrap();
    let kind = JointKind::Ball { swing: None, twist: None };
    let pivot = Frame::at(Vec3::new(0.6, 0.9, 0.0));
    w.add_joint(JointDesc::new(kind, Some(ball), Frame::at(Vec3::ZERO), None, pivot)).unwrap();
    let doomed = w.add_body(BodyDesc::sphere(Vec3::new(-2.0, 1.0, 0.0), 0.1, 800.0).unwrap()).unwrap();
    w.remove_body(doomed).unwrap();
    for _ in 0..20 {
        w.step().unwrap();
    }
    assert!(w.last_stats().contacts_found >= 8, "the boxes rest in contact: {:?}", w.last_stats());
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
fn every_single_bit_flip_of_a_contact_world_snapshot_is_rejected_and_leaves_the_world_unchanged() {
    assert_every_bit_flip_rejected(&snap(&small_world()), &mut target(), small_world().state_hash());
}

#[test]
fn every_truncation_of_a_contact_world_snapshot_is_rejected_and_leaves_the_world_unchanged() {
    assert_every_truncation_rejected(&snap(&small_world()), &mut target());
}

#[test]
fn crafted_body_joint_and_config_records_with_a_valid_checksum_are_rejected() {
    let bytes = snap(&small_world());
    // Offsets from the documented layout (f32): the configuration starts
    // after the header and the frame counter; its last real is
    // contact_push_speed (3 + 1 reals, 2 u32, 4 reals, 1 byte, 2 reals
    // before it), then sleep_frames (u32) and the two sleep speeds.
    let config = HEADER_BYTES + 8;
    let push = config + 12 + 4 + 8 + 16 + 1 + 8;
    // Sections: particles (count 0), constraints (count 0), colliders (one
    // plane slot, 24 B), 16 damping reals, then the body count.
    let body_count = config + 65 + 4 + 4 + 4 + 24 + 16 * 4;
    assert_eq!(get_u32(&bytes, body_count), 4, "body count where the layout puts it");
    let body = move |i: usize| body_count + 4 + i * 159;
    // Inside a body record: flags 4, x 5, q 17, v 33, ω 45, 1/m 57,
    // inverse inertia 61, force 73, torque 85, shape tag 97, shape reals
    // 98, target x 110, target q 122, material mask 138, material 139,
    // sleep timer 151, island 155.
    assert_eq!(bytes[body(0) + 97], 2, "body 0 is a cuboid");
    assert_eq!(get_f32(&bytes, body(0) + 98), 0.2, "half extent");
    assert_eq!(bytes[body(0) + 138], 7, "body 0 sets all three materials");
    assert_eq!(get_f32(&bytes, body(0) + 147), 0.125, "restitution");
    assert_eq!((bytes[body(1) + 138], bytes[body(3) + 4]), (0, 0), "body 1 has no material, slot 3 is dead");
    let joints = body(4);
    assert_eq!(get_u32(&bytes, joints), 1, "joint count");
    let joint_b1 = joints + 4 + 4 + 1; // count, generation, kind tag
    assert_eq!(get_u32(&bytes, joint_b1), 2, "the joint's first body is the ball");

    type Edit = Box<dyn Fn(&mut Vec<u8>)>;
    let table: Vec<(&str, Edit, RestoreError)> = vec![
        (
            "zero contact_push_speed",
            Box::new(move |b| put_f32(b, push, 0.0)),
            RestoreError::Invalid(Error::InvalidConfig),
        ),
        (
            "negative sleep speed",
            Box::new(move |b| put_f32(b, push + 8, -0.1)),
            RestoreError::Invalid(Error::InvalidConfig),
        ),
        ("body count beyond capacity", Box::new(move |b| put_u32(b, body_count, 5)), RestoreError::CapacityExceeded),
        ("unknown body flag", Box::new(move |b| b[body(1) + 4] |= 0x80), RestoreError::InvalidTag),
        ("the sleep pass's transient flag", Box::new(move |b| b[body(1) + 4] |= 16), RestoreError::InvalidTag),
        ("an awake body with an island", Box::new(move |b| put_u32(b, body(1) + 155, 1)), RestoreError::InvalidTag),
        (
            "a sleeping body's island beyond the slots",
            Box::new(move |b| {
                b[body(1) + 4] |= 4;
                put_u32(b, body(1) + 155, 4);
            }),
            RestoreError::InvalidTag,
        ),
        (
            "a dead slot with a sleep timer",
            Box::new(move |b| put_u32(b, body(3) + 151, 1)),
            RestoreError::DeadSlotNotEmpty,
        ),
        ("NaN body position", Box::new(move |b| put_f32(b, body(1) + 5, f32::NAN)), RestoreError::NonFinite),
        (
            "orientation not unit",
            Box::new(move |b| put_f32(b, body(1) + 17 + 12, 2.0)),
            RestoreError::Invalid(Error::InvalidSize),
        ),
        (
            "target not unit",
            Box::new(move |b| put_f32(b, body(1) + 122 + 12, 0.5)),
            RestoreError::Invalid(Error::InvalidSize),
        ),
        (
            "negative inverse mass",
            Box::new(move |b| put_f32(b, body(1) + 57, -1.0)),
            RestoreError::Invalid(Error::InvalidMass),
        ),
        (
            "negative inverse inertia",
            Box::new(move |b| put_f32(b, body(1) + 65, -1.0)),
            RestoreError::Invalid(Error::InvalidMass),
        ),
        ("shape tag 9", Box::new(move |b| b[body(1) + 97] = 9), RestoreError::InvalidTag),
        ("sphere tag with three extents", Box::new(move |b| b[body(1) + 97] = 1), RestoreError::InvalidTag),
        ("material mask bit 3", Box::new(move |b| b[body(0) + 138] |= 8), RestoreError::InvalidTag),
        (
            "material value without its mask bit",
            Box::new(move |b| put_f32(b, body(1) + 139, 0.5)),
            RestoreError::InvalidTag,
        ),
        (
            "restitution 1.5",
            Box::new(move |b| put_f32(b, body(0) + 147, 1.5)),
            RestoreError::Invalid(Error::InvalidConfig),
        ),
        (
            "negative friction",
            Box::new(move |b| put_f32(b, body(0) + 139, -0.1)),
            RestoreError::Invalid(Error::InvalidConfig),
        ),
        ("infinite friction", Box::new(move |b| put_f32(b, body(0) + 143, f32::INFINITY)), RestoreError::NonFinite),
        (
            "dead body slot with a position",
            Box::new(move |b| put_f32(b, body(3) + 5, 1.0)),
            RestoreError::DeadSlotNotEmpty,
        ),
        ("joint on the removed body", Box::new(move |b| put_u32(b, joint_b1, 3)), RestoreError::DeadBody),
        (
            "joint on a body slot beyond the stored ones",
            Box::new(move |b| put_u32(b, joint_b1, 4)),
            RestoreError::DeadBody,
        ),
    ];
    let mut w = target();
    let before = w.state_hash();
    for (what, edit, want) in table {
        let mut b = bytes.clone();
        edit(&mut b);
        reseal(&mut b);
        assert_eq!(w.restore(&b), Err(want), "{what}");
        assert_eq!(w.state_hash(), before, "{what}: world changed");
    }
    let mut b = bytes.clone();
    reseal(&mut b);
    assert_eq!(b, bytes, "resealing alone changes nothing");
    w.restore(&b).unwrap();
}
