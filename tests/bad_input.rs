//! Bad input: every API method returns its documented error and leaves the
//! world unchanged (`state_hash()` equal before and after); `step()` never
//! produces NaN or infinity for worlds built through the API, and counts the
//! degenerate corrections it skips.

// Index loops over small fixed tables read more clearly here.
#![allow(clippy::needless_range_loop)]

use smolpbd::{
    Collider, ConstraintHandle, DistanceKind, Error, ParticleDesc, ParticleHandle, Shape, StepStats, Stiffness, Vec3,
    World, WorldConfig,
};

type V = Vec3<f32>;
type W = World<f32, 12, 8, 4, 2>;

fn v(x: f32, y: f32, z: f32) -> V {
    Vec3::new(x, y, z)
}

const NAN: f32 = f32::NAN;
const INF: f32 = f32::INFINITY;

/// Handles into the reference world.
#[derive(Clone, Copy)]
struct H {
    // A tetrahedron a, b, c, d; f fixed; e reuses the slot of a removed particle.
    a: ParticleHandle,
    b: ParticleHandle,
    c: ParticleHandle,
    d: ParticleHandle,
    f: ParticleHandle,
    e: ParticleHandle,
    /// At the same position as `a` (zero-length edges).
    z: ParticleHandle,
    /// On the segment a–b (zero-area triangles).
    m: ParticleHandle,
    /// In the plane of a, b, c (zero-volume tetrahedra).
    q: ParticleHandle,
    /// Removed; its slot was reused by `e`.
    dead: ParticleHandle,
    /// A handle whose index is beyond this world's storage.
    foreign: ParticleHandle,
    dist: ConstraintHandle,
    att: ConstraintHandle,
    /// Removed; its slot was reused by `vol`.
    dead_c: ConstraintHandle,
    vol: ConstraintHandle,
    foreign_c: ConstraintHandle,
    plane: smolpbd::ColliderHandle,
    dead_col: smolpbd::ColliderHandle,
}

fn cfg() -> WorldConfig<f32> {
    WorldConfig { particle_collisions: false, ..WorldConfig::default() }
}

/// The reference world has no gravity, so that its deliberately degenerate
/// shapes (z on a, m on a–b, q in the plane of a, b, c) stay degenerate.
fn ref_cfg() -> WorldConfig<f32> {
    WorldConfig { gravity: Vec3::ZERO, ..cfg() }
}

/// A world with some of everything, stepped a few frames so that velocities
/// and forces are not all zero.
fn reference() -> (W, H) {
    // Foreign handles come from a bigger world that has more slots.
    let mut big: World<f32, 16, 16, 1> = World::new(cfg());
    let mut foreign = None;
    for i in 0..16 {
        foreign = Some(big.add_particle(ParticleDesc::new(v(i as f32, 0.0, 0.0))).unwrap());
    }
    let foreign = foreign.unwrap();
    let mut foreign_c = None;
    let (f0, f1) = (big.particles().next().unwrap().0, foreign);
    for _ in 0..16 {
        foreign_c = Some(big.add_distance(f0, f1, DistanceKind::Equal, Stiffness::RIGID).unwrap());
    }

    let mut w = W::try_new(ref_cfg()).unwrap();
    let p = |w: &mut W, x: V| w.add_particle(ParticleDesc::new(x).with_mass(0.5).with_radius(0.05)).unwrap();
    let a = p(&mut w, v(0.0, 0.0, 0.0));
    let b = p(&mut w, v(1.0, 0.0, 0.0));
    let c = p(&mut w, v(0.0, 1.0, 0.0));
    let d = p(&mut w, v(0.0, 0.0, 1.0));
    let f = w.add_particle(ParticleDesc::new(v(0.0, 2.0, 0.0)).fixed()).unwrap();
    let dead = p(&mut w, v(3.0, 3.0, 3.0));
    w.remove_particle(dead).unwrap();
    let e = p(&mut w, v(2.0, 0.0, 0.0));
    w.set_velocity(e, v(0.5, -1.0, 0.25)).unwrap();
    assert_eq!(e.index(), dead.index());
    let z = p(&mut w, v(0.0, 0.0, 0.0));
    let m = p(&mut w, v(0.5, 0.0, 0.0));
    let q = p(&mut w, v(0.3, 0.3, 0.0));
    let dist = w.add_distance(f, a, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    let att = w.add_attachment(b, v(1.0, 0.0, 0.0), Stiffness::Pbd(0.5)).unwrap();
    let dead_c = w.add_distance(a, b, DistanceKind::MaxLength, Stiffness::RIGID).unwrap();
    w.remove_constraint(dead_c).unwrap();
    let vol = w.add_volume(a, b, c, d, Stiffness::Pbd(0.9)).unwrap();
    assert_eq!(vol.index(), dead_c.index());
    let plane = w.add_collider(Collider::new(Shape::Plane { normal: v(0.0, 1.0, 0.0), offset: -5.0 })).unwrap();
    let dead_col = w.add_collider(Collider::new(Shape::Sphere { center: V::ZERO, radius: 1.0 })).unwrap();
    w.remove_collider(dead_col).unwrap();
    w.set_group_damping(3, 0.25).unwrap();
    for _ in 0..3 {
        w.step().unwrap();
    }
    w.apply_force(c, v(0.0, 1.0, 0.0)).unwrap();
    let h = H {
        a,
        b,
        c,
        d,
        f,
        e,
        z,
        m,
        q,
        dead,
        foreign,
        dist,
        att,
        dead_c,
        vol,
        foreign_c: foreign_c.unwrap(),
        plane,
        dead_col,
    };
    (w, h)
}

/// The reference world with every storage filled to capacity.
fn full() -> (W, H) {
    let (mut w, h) = reference();
    while w.add_particle(ParticleDesc::new(v(5.0, 5.0, 5.0))).is_ok() {}
    while w.add_distance(h.a, h.c, DistanceKind::MinLength, Stiffness::RIGID).is_ok() {}
    while w.add_collider(Collider::new(Shape::Plane { normal: v(1.0, 0.0, 0.0), offset: -9.0 })).is_ok() {}
    (w, h)
}

type Call = fn(&mut W, &H) -> Result<(), Error>;
type Prep = fn(&mut W, &H);

fn nop(_: &mut W, _: &H) {}

fn ok<T>(r: Result<T, Error>) -> Result<(), Error> {
    r.map(|_| ())
}

fn p(x: V) -> ParticleDesc<f32> {
    ParticleDesc::new(x)
}

/// (name, preparation (not part of the check), the call, the expected error).
#[rustfmt::skip]
const CASES: &[(&str, Prep, Call, Error)] = &[
    // ----- configuration
    ("set_config substeps 0", nop, |w, _| w.set_config(WorldConfig { substeps: 0, ..cfg() }), Error::InvalidConfig),
    ("set_config iterations 65", nop, |w, _| w.set_config(WorldConfig { iterations: 65, ..cfg() }), Error::InvalidConfig),
    ("set_config dt < 0", nop, |w, _| w.set_config(WorldConfig { dt: -0.1, ..cfg() }), Error::InvalidConfig),
    ("set_config damping 2", nop, |w, _| w.set_config(WorldConfig { damping: 2.0, ..cfg() }), Error::InvalidConfig),
    ("set_config restitution NaN", nop, |w, _| w.set_config(WorldConfig { restitution: NAN, ..cfg() }), Error::NonFinite),
    ("set_config gravity inf", nop, |w, _| w.set_config(WorldConfig { gravity: v(0.0, -INF, 0.0), ..cfg() }), Error::NonFinite),
    ("set_config friction < 0", nop, |w, _| w.set_config(WorldConfig { dynamic_friction: -1.0, ..cfg() }), Error::InvalidConfig),
    ("set_config bounds 0", nop, |w, _| w.set_config(WorldConfig { bounds: 0.0, ..cfg() }), Error::InvalidConfig),
    ("set_group_damping group 0", nop, |w, _| w.set_group_damping(0, 0.5), Error::InvalidConfig),
    ("set_group_damping group 17", nop, |w, _| w.set_group_damping(17, 0.5), Error::InvalidConfig),
    ("set_group_damping k 1.5", nop, |w, _| w.set_group_damping(1, 1.5), Error::InvalidStiffness),
    ("set_group_damping k < 0", nop, |w, _| w.set_group_damping(1, -0.1), Error::InvalidStiffness),
    ("set_group_damping k NaN", nop, |w, _| w.set_group_damping(1, NAN), Error::NonFinite),
    // ----- particles
    ("add_particle NaN position", nop, |w, _| ok(w.add_particle(p(v(NAN, 0.0, 0.0)))), Error::NonFinite),
    ("add_particle inf velocity", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_velocity(v(0.0, INF, 0.0)))), Error::NonFinite),
    ("add_particle mass 0", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_mass(0.0))), Error::InvalidMass),
    ("add_particle mass < 0", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_mass(-2.0))), Error::InvalidMass),
    ("add_particle mass NaN", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_mass(NAN))), Error::InvalidMass),
    ("add_particle inv_mass < 0", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_inv_mass(-1.0))), Error::InvalidMass),
    ("add_particle inv_mass inf", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_inv_mass(INF))), Error::NonFinite),
    ("add_particle radius < 0", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_radius(-0.1))), Error::InvalidSize),
    ("add_particle radius NaN", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_radius(NAN))), Error::NonFinite),
    ("add_particle group 17", nop, |w, _| ok(w.add_particle(p(V::ZERO).with_group(17))), Error::InvalidConfig),
    ("remove_particle stale", nop, |w, h| ok(w.remove_particle(h.dead)), Error::StaleHandle),
    ("remove_particle foreign", nop, |w, h| ok(w.remove_particle(h.foreign)), Error::InvalidHandle),
    ("position stale", nop, |w, h| ok(w.position(h.dead)), Error::StaleHandle),
    ("velocity foreign", nop, |w, h| ok(w.velocity(h.foreign)), Error::InvalidHandle),
    ("inv_mass stale", nop, |w, h| ok(w.inv_mass(h.dead)), Error::StaleHandle),
    ("radius foreign", nop, |w, h| ok(w.radius(h.foreign)), Error::InvalidHandle),
    ("set_position NaN", nop, |w, h| w.set_position(h.a, v(0.0, NAN, 0.0)), Error::NonFinite),
    ("set_position stale", nop, |w, h| w.set_position(h.dead, V::ZERO), Error::StaleHandle),
    ("set_position foreign", nop, |w, h| w.set_position(h.foreign, V::ZERO), Error::InvalidHandle),
    ("set_velocity inf", nop, |w, h| w.set_velocity(h.a, v(-INF, 0.0, 0.0)), Error::NonFinite),
    ("set_velocity stale", nop, |w, h| w.set_velocity(h.dead, V::ZERO), Error::StaleHandle),
    ("set_inv_mass < 0", nop, |w, h| w.set_inv_mass(h.a, -1.0), Error::InvalidMass),
    ("set_inv_mass NaN", nop, |w, h| w.set_inv_mass(h.a, NAN), Error::NonFinite),
    ("set_inv_mass stale", nop, |w, h| w.set_inv_mass(h.dead, 1.0), Error::StaleHandle),
    ("apply_force NaN", nop, |w, h| w.apply_force(h.a, v(NAN, 0.0, 0.0)), Error::NonFinite),
    ("apply_force overflowing sum", |w, h| w.apply_force(h.a, v(3e38, 0.0, 0.0)).unwrap(),
        |w, h| w.apply_force(h.a, v(3e38, 0.0, 0.0)), Error::NonFinite),
    ("apply_force foreign", nop, |w, h| w.apply_force(h.foreign, V::ZERO), Error::InvalidHandle),
    ("apply_impulse inf", nop, |w, h| w.apply_impulse(h.a, v(0.0, 0.0, INF)), Error::NonFinite),
    ("apply_impulse overflowing velocity", |w, h| w.set_velocity(h.a, v(3e38, 0.0, 0.0)).unwrap(),
        |w, h| w.apply_impulse(h.a, v(3e38, 0.0, 0.0)), Error::NonFinite),
    ("apply_impulse stale", nop, |w, h| w.apply_impulse(h.dead, V::ZERO), Error::StaleHandle),
    ("set_kinematic_target dynamic", nop, |w, h| w.set_kinematic_target(h.a, V::ZERO), Error::WrongKind),
    ("set_kinematic_target NaN", nop, |w, h| w.set_kinematic_target(h.f, v(NAN, 0.0, 0.0)), Error::NonFinite),
    ("set_kinematic_target stale", nop, |w, h| w.set_kinematic_target(h.dead, V::ZERO), Error::StaleHandle),
    // ----- distance
    ("add_distance duplicate", nop, |w, h| ok(w.add_distance(h.a, h.a, DistanceKind::Equal, Stiffness::RIGID)), Error::DuplicateParticle),
    ("add_distance stale a", nop, |w, h| ok(w.add_distance(h.dead, h.a, DistanceKind::Equal, Stiffness::RIGID)), Error::StaleHandle),
    ("add_distance stale b", nop, |w, h| ok(w.add_distance(h.a, h.dead, DistanceKind::Equal, Stiffness::RIGID)), Error::StaleHandle),
    ("add_distance foreign", nop, |w, h| ok(w.add_distance(h.a, h.foreign, DistanceKind::Equal, Stiffness::RIGID)), Error::InvalidHandle),
    ("add_distance k 1.5", nop, |w, h| ok(w.add_distance(h.a, h.b, DistanceKind::Equal, Stiffness::Pbd(1.5))), Error::InvalidStiffness),
    ("add_distance k < 0", nop, |w, h| ok(w.add_distance(h.a, h.b, DistanceKind::MaxLength, Stiffness::Pbd(-0.5))), Error::InvalidStiffness),
    ("add_distance k NaN", nop, |w, h| ok(w.add_distance(h.a, h.b, DistanceKind::MinLength, Stiffness::Pbd(NAN))), Error::NonFinite),
    ("add_distance_with_rest < 0", nop, |w, h| ok(w.add_distance_with_rest(h.a, h.b, -1.0, DistanceKind::Equal, Stiffness::RIGID)), Error::InvalidSize),
    ("add_distance_with_rest inf", nop, |w, h| ok(w.add_distance_with_rest(h.a, h.b, INF, DistanceKind::Equal, Stiffness::RIGID)), Error::NonFinite),
    ("add_distance_with_rest stale", nop, |w, h| ok(w.add_distance_with_rest(h.dead, h.b, 1.0, DistanceKind::Equal, Stiffness::RIGID)), Error::StaleHandle),
    // ----- attachment
    ("add_attachment NaN target", nop, |w, h| ok(w.add_attachment(h.a, v(NAN, 0.0, 0.0), Stiffness::RIGID)), Error::NonFinite),
    ("add_attachment k 2", nop, |w, h| ok(w.add_attachment(h.a, V::ZERO, Stiffness::Pbd(2.0))), Error::InvalidStiffness),
    ("add_attachment stale", nop, |w, h| ok(w.add_attachment(h.dead, V::ZERO, Stiffness::RIGID)), Error::StaleHandle),
    ("add_attachment foreign", nop, |w, h| ok(w.add_attachment(h.foreign, V::ZERO, Stiffness::RIGID)), Error::InvalidHandle),
    ("set_attachment_target NaN", nop, |w, h| w.set_attachment_target(h.att, v(0.0, NAN, 0.0)), Error::NonFinite),
    ("set_attachment_target on distance", nop, |w, h| w.set_attachment_target(h.dist, V::ZERO), Error::WrongKind),
    ("set_attachment_target on volume", nop, |w, h| w.set_attachment_target(h.vol, V::ZERO), Error::WrongKind),
    ("set_attachment_target stale", nop, |w, h| w.set_attachment_target(h.dead_c, V::ZERO), Error::StaleHandle),
    ("set_attachment_target stale + NaN", nop, |w, h| w.set_attachment_target(h.dead_c, v(NAN, 0.0, 0.0)), Error::StaleHandle),
    ("set_attachment_target foreign", nop, |w, h| w.set_attachment_target(h.foreign_c, V::ZERO), Error::InvalidHandle),
    // ----- bending
    ("add_bending zero-length edge", nop, |w, h| ok(w.add_bending(h.a, h.z, h.c, h.d, Stiffness::RIGID)), Error::DegenerateRestShape),
    ("add_bending zero-area triangle", nop, |w, h| ok(w.add_bending(h.a, h.b, h.m, h.c, Stiffness::RIGID)), Error::DegenerateRestShape),
    ("add_bending zero-area other triangle", nop, |w, h| ok(w.add_bending(h.a, h.b, h.c, h.m, Stiffness::RIGID)), Error::DegenerateRestShape),
    ("add_bending duplicate", nop, |w, h| ok(w.add_bending(h.a, h.b, h.c, h.a, Stiffness::RIGID)), Error::DuplicateParticle),
    ("add_bending k NaN", nop, |w, h| ok(w.add_bending(h.a, h.b, h.c, h.d, Stiffness::Pbd(NAN))), Error::NonFinite),
    ("add_bending k < 0", nop, |w, h| ok(w.add_bending(h.a, h.b, h.c, h.d, Stiffness::Pbd(-1.0))), Error::InvalidStiffness),
    ("add_bending stale", nop, |w, h| ok(w.add_bending(h.a, h.b, h.c, h.dead, Stiffness::RIGID)), Error::StaleHandle),
    ("add_bending foreign", nop, |w, h| ok(w.add_bending(h.foreign, h.b, h.c, h.d, Stiffness::RIGID)), Error::InvalidHandle),
    // ----- volume
    ("add_volume zero volume", nop, |w, h| ok(w.add_volume(h.a, h.b, h.c, h.q, Stiffness::RIGID)), Error::DegenerateRestShape),
    ("add_volume coincident corner", nop, |w, h| ok(w.add_volume(h.a, h.z, h.c, h.d, Stiffness::RIGID)), Error::DegenerateRestShape),
    ("add_volume duplicate", nop, |w, h| ok(w.add_volume(h.a, h.b, h.b, h.d, Stiffness::RIGID)), Error::DuplicateParticle),
    ("add_volume k 1.01", nop, |w, h| ok(w.add_volume(h.a, h.b, h.c, h.d, Stiffness::Pbd(1.01))), Error::InvalidStiffness),
    ("add_volume stale", nop, |w, h| ok(w.add_volume(h.a, h.dead, h.c, h.d, Stiffness::RIGID)), Error::StaleHandle),
    ("add_volume foreign", nop, |w, h| ok(w.add_volume(h.a, h.b, h.foreign, h.d, Stiffness::RIGID)), Error::InvalidHandle),
    // ----- constraint handles
    ("remove_constraint stale", nop, |w, h| w.remove_constraint(h.dead_c), Error::StaleHandle),
    ("remove_constraint foreign", nop, |w, h| w.remove_constraint(h.foreign_c), Error::InvalidHandle),
    ("constraint stale", nop, |w, h| ok(w.constraint(h.dead_c)), Error::StaleHandle),
    // ----- colliders
    ("add_collider NaN plane", nop, |w, _| ok(w.add_collider(Collider::new(Shape::Plane { normal: v(NAN, 1.0, 0.0), offset: 0.0 }))), Error::NonFinite),
    ("add_collider zero normal", nop, |w, _| ok(w.add_collider(Collider::new(Shape::Plane { normal: V::ZERO, offset: 0.0 }))), Error::InvalidSize),
    ("add_collider sphere radius 0", nop, |w, _| ok(w.add_collider(Collider::new(Shape::Sphere { center: V::ZERO, radius: 0.0 }))), Error::InvalidSize),
    ("add_collider sphere inf centre", nop, |w, _| ok(w.add_collider(Collider::new(Shape::Sphere { center: v(INF, 0.0, 0.0), radius: 1.0 }))), Error::NonFinite),
    ("set_position on the reused slot, NaN", nop, |w, h| w.set_position(h.e, v(NAN, 0.0, 0.0)), Error::NonFinite),
    ("remove_collider twice", |w, h| w.remove_collider(h.plane).unwrap(),
        |w, h| w.remove_collider(h.plane), Error::StaleHandle),
    ("remove_collider stale", nop, |w, h| w.remove_collider(h.dead_col), Error::StaleHandle),
    ("collider stale", nop, |w, h| ok(w.collider(h.dead_col)), Error::StaleHandle),
];

/// Capacity: the same calls on a world whose storage is full.
#[rustfmt::skip]
const FULL_CASES: &[(&str, Call, Error)] = &[
    ("add_particle", |w, _| ok(w.add_particle(p(V::ZERO))), Error::CapacityFull),
    ("add_distance", |w, h| ok(w.add_distance(h.a, h.b, DistanceKind::Equal, Stiffness::RIGID)), Error::CapacityFull),
    ("add_distance_with_rest", |w, h| ok(w.add_distance_with_rest(h.a, h.b, 1.0, DistanceKind::Equal, Stiffness::RIGID)), Error::CapacityFull),
    ("add_attachment", |w, h| ok(w.add_attachment(h.a, V::ZERO, Stiffness::RIGID)), Error::CapacityFull),
    ("add_bending", |w, h| ok(w.add_bending(h.a, h.b, h.c, h.d, Stiffness::RIGID)), Error::CapacityFull),
    ("add_volume", |w, h| ok(w.add_volume(h.a, h.b, h.c, h.d, Stiffness::RIGID)), Error::CapacityFull),
    ("add_collider", |w, _| ok(w.add_collider(Collider::new(Shape::Plane { normal: v(0.0, 1.0, 0.0), offset: 0.0 }))), Error::CapacityFull),
];

/// Each case returns exactly its error and the world's hash (and the hash
/// after a further step, which would expose a hidden change to scratch
/// state) is bit-identical to an untouched copy's.
#[test]
fn every_bad_call_returns_its_error_and_leaves_the_world_unchanged() {
    for &(name, prep, call, want) in CASES {
        let (mut w, h) = reference();
        prep(&mut w, &h);
        let mut control = w.clone();
        let before = w.state_hash();
        assert_eq!(call(&mut w, &h), Err(want), "{name}");
        assert_eq!(w.state_hash(), before, "{name}: the world changed on error");
        w.step().unwrap();
        control.step().unwrap();
        assert_eq!(w.state_hash(), control.state_hash(), "{name}: the next step differs");
    }
    for &(name, call, want) in FULL_CASES {
        let (mut w, h) = full();
        let before = w.state_hash();
        assert_eq!(call(&mut w, &h), Err(want), "full world: {name}");
        assert_eq!(w.state_hash(), before, "full world: {name}: the world changed on error");
    }
}

/// The table covers every error class users can trigger.
#[test]
fn bad_input_table_covers_every_error_class() {
    let classes = [
        Error::NonFinite,
        Error::InvalidMass,
        Error::InvalidSize,
        Error::InvalidStiffness,
        Error::StaleHandle,
        Error::InvalidHandle,
        Error::CapacityFull,
        Error::DegenerateRestShape,
        Error::DuplicateParticle,
        Error::InvalidConfig,
        Error::WrongKind,
    ];
    for c in classes {
        let n = CASES.iter().filter(|x| x.3 == c).count() + FULL_CASES.iter().filter(|x| x.2 == c).count();
        assert!(n > 0, "no case for {c:?}");
    }
}

/// A world created with `new` (which is `const` and cannot validate) and an
/// out-of-range config: `step` returns the error and changes nothing, and
/// `try_new` rejects the same config.
#[test]
fn step_with_invalid_config_returns_error_and_changes_nothing() {
    let table: [(WorldConfig<f32>, Error); 4] = [
        (WorldConfig { substeps: 0, ..cfg() }, Error::InvalidConfig),
        (WorldConfig { substeps: u32::MAX, ..cfg() }, Error::InvalidConfig),
        (WorldConfig { dt: 0.0, ..cfg() }, Error::InvalidConfig),
        (WorldConfig { dt: NAN, ..cfg() }, Error::NonFinite),
    ];
    for (bad, want) in table {
        assert_eq!(W::try_new(bad).err(), Some(want));
        let mut w = W::new(bad);
        let a = w.add_particle(p(V::ZERO).with_velocity(v(1.0, 0.0, 0.0))).unwrap();
        let b = w.add_particle(p(v(1.0, 0.0, 0.0))).unwrap();
        // Adding constraints works (and must not hang or overflow on the
        // out-of-range pass count); only stepping is refused.
        w.add_distance(a, b, DistanceKind::Equal, Stiffness::Pbd(0.5)).unwrap();
        let before = w.state_hash();
        assert_eq!(w.step(), Err(want), "{bad:?}");
        assert_eq!(w.state_hash(), before);
        assert_eq!(w.frame(), 0);
    }
}

// ----- step() robustness ----------------------------------------------------------

type R = World<f32, 16, 40, 4>;

fn finite(w: &R) -> bool {
    w.particles().all(|(h, x, _)| x.is_finite() && w.velocity(h).unwrap().is_finite())
}

/// A hostile but API-valid world; the bool says whether degenerate
/// corrections must be counted.
type Build = fn() -> (R, bool);

fn tet(w: &mut R, o: V, m: [f32; 4]) -> [ParticleHandle; 4] {
    let xs = [o, o + v(1.0, 0.0, 0.0), o + v(0.0, 1.0, 0.0), o + v(0.0, 0.0, 1.0)];
    let mut hs = [None; 4];
    for i in 0..4 {
        hs[i] = Some(w.add_particle(p(xs[i]).with_mass(m[i])).unwrap());
    }
    hs.map(Option::unwrap)
}

fn connect_all(w: &mut R, hs: &[ParticleHandle]) {
    for i in 0..hs.len() {
        for j in i + 1..hs.len() {
            w.add_distance(hs[i], hs[j], DistanceKind::Equal, Stiffness::RIGID).unwrap();
        }
    }
}

#[rustfmt::skip]
const HOSTILE: &[(&str, Build)] = &[
    ("coincident particles with a distance constraint", || {
        let mut w = R::new(cfg());
        let a = w.add_particle(p(v(1.0, 1.0, 1.0))).unwrap();
        let b = w.add_particle(p(v(1.0, 1.0, 1.0))).unwrap();
        w.add_distance_with_rest(a, b, 0.5, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        w.add_distance_with_rest(a, b, 0.5, DistanceKind::MinLength, Stiffness::Pbd(0.5)).unwrap();
        w.set_config(WorldConfig { gravity: V::ZERO, ..cfg() }).unwrap();
        (w, true)
    }),
    ("zero-length constraints", || {
        let mut w = R::new(cfg());
        let a = w.add_particle(p(v(0.0, 1.0, 0.0))).unwrap();
        let b = w.add_particle(p(v(0.5, 1.0, 0.0))).unwrap();
        let c = w.add_particle(p(v(0.0, 1.0, 0.0)).fixed()).unwrap();
        w.add_distance_with_rest(a, b, 0.0, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        w.add_distance_with_rest(a, c, 0.0, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        w.add_distance_with_rest(b, c, 0.0, DistanceKind::MaxLength, Stiffness::Pbd(0.3)).unwrap();
        (w, false)
    }),
    ("10^6 m/s velocities", || {
        let mut w = R::new(cfg());
        let hs = tet(&mut w, V::ZERO, [1.0, 2.0, 3.0, 4.0]);
        connect_all(&mut w, &hs);
        w.add_volume(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        for (i, h) in hs.iter().enumerate() {
            w.set_velocity(*h, v(1e6, -1e6, 1e6 * i as f32)).unwrap();
        }
        (w, false)
    }),
    ("10^6 m/s with the speed clamp raised to 10^7 m/s", || {
        let mut w = R::new(WorldConfig { max_speed: 1e7, bounds: 1e7, ..cfg() });
        let hs = tet(&mut w, V::ZERO, [1.0, 2.0, 3.0, 4.0]);
        connect_all(&mut w, &hs);
        w.add_bending(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        for (i, h) in hs.iter().enumerate() {
            w.set_velocity(*h, v(-1e6 * i as f32, 1e6, 0.0)).unwrap();
        }
        (w, false)
    }),
    ("10^6:1 mass ratios in a pinned chain", || {
        let mut w = R::new(cfg());
        let mut prev = w.add_particle(p(v(0.0, 5.0, 0.0)).fixed()).unwrap();
        for i in 1..12 {
            let m = if i % 2 == 0 { 1e3 } else { 1e-3 };
            let h = w.add_particle(p(v(i as f32 * 0.1, 5.0, 0.0)).with_mass(m)).unwrap();
            w.add_distance(prev, h, DistanceKind::Equal, Stiffness::RIGID).unwrap();
            prev = h;
        }
        (w, false)
    }),
    ("10^6:1 mass ratios in a tetrahedron with volume and bending", || {
        let mut w = R::new(cfg());
        let hs = tet(&mut w, V::ZERO, [1e-3, 1e3, 1e-3, 1e3]);
        connect_all(&mut w, &hs);
        w.add_volume(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        w.add_bending(hs[0], hs[1], hs[2], hs[3], Stiffness::Pbd(0.5)).unwrap();
        w.set_position(hs[3], v(0.2, 0.2, -0.5)).unwrap();
        (w, false)
    }),
    ("collapsed tetrahedron (all corners at one point)", || {
        let mut w = R::new(WorldConfig { gravity: V::ZERO, ..cfg() });
        let hs = tet(&mut w, V::ZERO, [1.0; 4]);
        w.add_volume(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        for h in hs {
            w.set_position(h, v(0.5, 0.5, 0.5)).unwrap();
        }
        (w, true)
    }),
    ("flattened tetrahedron (corners coplanar)", || {
        let mut w = R::new(cfg());
        let hs = tet(&mut w, V::ZERO, [1.0; 4]);
        w.add_volume(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        w.set_position(hs[3], v(0.2, 0.2, 0.0)).unwrap();
        (w, false)
    }),
    ("everything at one point", || {
        let mut w = R::new(WorldConfig { gravity: V::ZERO, ..cfg() });
        let a = tet(&mut w, V::ZERO, [1.0, 0.5, 2.0, 1.0]);
        let b = tet(&mut w, v(2.0, 0.0, 0.0), [1.0; 4]);
        connect_all(&mut w, &a);
        w.add_volume(a[0], a[1], a[2], a[3], Stiffness::RIGID).unwrap();
        w.add_bending(b[0], b[1], b[2], b[3], Stiffness::RIGID).unwrap();
        w.add_volume(b[0], b[1], b[2], b[3], Stiffness::Pbd(0.5)).unwrap();
        w.add_attachment(b[0], v(3.0, 0.0, 0.0), Stiffness::Pbd(0.5)).unwrap();
        for h in a.iter().chain(&b) {
            w.set_position(*h, v(-1.0, 2.0, 0.5)).unwrap();
        }
        (w, true)
    }),
    ("huge speed clamp and bounds with huge velocities", || {
        let mut w = R::new(WorldConfig { max_speed: 3e38, bounds: 3e38, ..cfg() });
        let hs = tet(&mut w, V::ZERO, [1.0, 1e-30, 1e30, 1.0]);
        connect_all(&mut w, &hs);
        w.add_volume(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        for (i, h) in hs.iter().enumerate() {
            w.set_velocity(*h, v(3e38, -3e38, 1e38 * i as f32)).unwrap();
        }
        w.set_position(hs[0], v(3e38, 0.0, -3e38)).unwrap();
        (w, false)
    }),
    ("rigid-mode damping whose momentum sums overflow", || {
        let mut w = R::new(cfg());
        for i in 0..4 {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            let d = p(v(i as f32, (i * i) as f32, 0.5 * i as f32)).with_mass(1e30).with_group(1);
            w.add_particle(d.with_velocity(v(sign * 3e9, 0.0, -sign * 3e9))).unwrap();
        }
        // An exactly collinear group too: its inertia is exactly singular, so
        // ω falls back to 0 and only the (overflowed, ∞ − ∞ = NaN) v_cm is used.
        // Regression: this put NaN into every position before the fix.
        for i in 0..3 {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            let d = p(v(i as f32, 0.0, 0.0)).with_mass(1e12).with_group(2);
            w.add_particle(d.with_velocity(v(sign * 1e27, 0.0, 0.0))).unwrap();
        }
        w.set_group_damping(1, 0.5).unwrap();
        w.set_group_damping(2, 0.5).unwrap();
        (w, false)
    }),
    ("zero-length constraint across huge bounds", || {
        let mut w = R::new(WorldConfig { max_speed: 3e38, bounds: 1e19, ..cfg() });
        let a = w.add_particle(p(v(-5e18, 0.0, 0.0))).unwrap();
        let b = w.add_particle(p(v(5e18, 1e18, 0.0))).unwrap();
        let c = w.add_particle(p(v(0.0, -9e18, 9e18)).with_mass(1e-20)).unwrap();
        w.add_distance_with_rest(a, b, 0.0, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        w.add_distance_with_rest(b, c, 0.0, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        (w, false)
    }),
    ("tiny time step with a badly violated constraint", || {
        // v = Δx / h with h = 2.5e-31 s overflows f32.
        let mut w = R::new(WorldConfig { dt: 1e-30, max_speed: 3e38, bounds: 3e38, ..cfg() });
        let a = w.add_particle(p(v(-1e9, 0.0, 0.0))).unwrap();
        let b = w.add_particle(p(v(1e9, 0.0, 0.0))).unwrap();
        w.add_distance_with_rest(a, b, 0.0, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        (w, false)
    }),
    ("extreme inverse masses", || {
        let mut w = R::new(cfg());
        let hs = tet(&mut w, V::ZERO, [1e-30, 1e30, 1e-20, 1e20]);
        connect_all(&mut w, &hs);
        w.add_volume(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        w.add_bending(hs[0], hs[1], hs[2], hs[3], Stiffness::RIGID).unwrap();
        w.add_attachment(hs[1], v(5.0, 5.0, 5.0), Stiffness::Pbd(0.5)).unwrap();
        w.set_position(hs[2], v(0.0, 0.0, 0.0)).unwrap();
        (w, true)
    }),
];

/// `step()` never panics and never creates NaN or infinity for worlds built
/// through the API (200 frames each; every position and velocity checked
/// after every frame); where a correction has no direction (coincident
/// particles, a tetrahedron collapsed to a point) it is skipped and counted
/// in `StepStats::degenerate_skipped`.
#[test]
fn step_never_produces_non_finite_state_and_counts_degenerate_corrections() {
    for &(name, build) in HOSTILE {
        let (mut w, expect_degenerate) = build();
        let mut total = StepStats::default();
        for f in 0..200 {
            let s = w.step().unwrap_or_else(|e| panic!("{name}: step failed with {e:?}"));
            total.degenerate_skipped += s.degenerate_skipped;
            total.speed_clamped += s.speed_clamped;
            total.bounds_clamped += s.bounds_clamped;
            assert!(finite(&w), "{name}: non-finite state after frame {f}");
        }
        if expect_degenerate {
            assert!(total.degenerate_skipped > 0, "{name}: degenerate corrections were not counted");
        }
    }
}

/// A zero-length constraint whose particles have met is satisfied, not
/// degenerate: after the first step it reports no skipped corrections, while
/// coincident particles that should be 0.5 m apart are counted every pass.
#[test]
fn satisfied_zero_length_constraint_is_not_counted_as_degenerate() {
    let mut w = R::new(WorldConfig { gravity: V::ZERO, ..cfg() });
    let a = w.add_particle(p(v(0.0, 0.0, 0.0))).unwrap();
    let b = w.add_particle(p(v(0.5, 0.0, 0.0))).unwrap();
    w.add_distance_with_rest(a, b, 0.0, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    w.step().unwrap();
    assert!((w.position(a).unwrap() - w.position(b).unwrap()).length() <= 1e-6);
    assert_eq!(w.step().unwrap().degenerate_skipped, 0);

    let c = w.add_particle(p(v(3.0, 0.0, 0.0))).unwrap();
    let d = w.add_particle(p(v(3.0, 0.0, 0.0))).unwrap();
    w.add_distance_with_rest(c, d, 0.5, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    let passes = w.config().passes();
    assert_eq!(w.step().unwrap().degenerate_skipped, passes, "one skipped correction per pass");
}

/// A tetrahedron whose corners are near ±f32::MAX (inside bounds of
/// f32::MAX): its edges overflow to ∞ and the cross product to ∞ − ∞ = NaN.
/// `add_volume` must reject it as too large (it once stored a NaN rest
/// volume, so the world's own snapshot was rejected by `restore`), leave the
/// world unchanged, and the world must still round-trip through a snapshot.
#[test]
fn a_volume_with_corners_near_f32_max_is_rejected_as_too_large() {
    let config = WorldConfig { bounds: f32::MAX, ..WorldConfig::default() };
    let mut w = W::try_new(config).unwrap();
    let m = 3.0e38f32;
    let a = w.add_particle(p(v(-m, -m, -m))).unwrap();
    let b = w.add_particle(p(v(m, -m, -m))).unwrap();
    let c = w.add_particle(p(v(-m, m, -m))).unwrap();
    let d = w.add_particle(p(v(-m, -m, m))).unwrap();
    let before = w.state_hash();
    assert_eq!(w.add_volume(a, b, c, d, Stiffness::RIGID).map(|_| ()), Err(Error::InvalidSize));
    assert_eq!(w.state_hash(), before, "the world changed on error");
    let mut buf = vec![0u8; W::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).unwrap();
    let mut copy = W::try_new(WorldConfig::default()).unwrap();
    assert_eq!(copy.restore(&buf[..n]), Ok(()));
    assert_eq!(copy.state_hash(), before);
}
