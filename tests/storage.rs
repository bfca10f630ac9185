//! Where a world can live (issue: storage that lives anywhere) and how its
//! capacities are named: `World::zeroed` is all zero bytes (so a `static`
//! lands in `.bss` and zeroed heap memory is a valid world), `World::reset`
//! re-initialises in place, a large world can be boxed without touching a
//! thread's stack, and `world!` / `Capacities` / the aliases name the same
//! types as the positional parameters.

use crate::common::boxed_zeroed;
use smolpbd::scenes::{self, Scene};
use smolpbd::{
    world, BodyDesc, Capacities, Collider, DistanceKind, Error, ParticleDesc, ParticleWorld, RigidWorld, Shape,
    Stiffness, Vec3, World, WorldConfig, Q16, Q32,
};

/// The cloth scene's world at 64 × 64: room for the structural, shear and
/// bending constraints and four contacts per particle (2.4 MB in f32).
type Cloth64 = world!(f32 {
    particles: 64 * 64,
    constraints: 2 * 64 * 63 + 2 * 63 * 63 + 63 * 63 + 2 * 63 * 62,
    contacts: 4 * 64 * 64,
    colliders: 1,
});

/// Hangs a 64 × 64 cloth (1 cm spacing) from two corners.
fn populate_cloth(w: &mut Cloth64) -> Result<(), Error> {
    const N: usize = 64;
    let mut handles = [None; N * N];
    for i in 0..N {
        for j in 0..N {
            let x = Vec3::new(i as f32 * 0.01, 1.0, j as f32 * 0.01);
            let d = ParticleDesc::new(x).with_mass(0.001);
            let d = if j == 0 && (i == 0 || i == N - 1) { d.fixed() } else { d };
            handles[i * N + j] = Some(w.add_particle(d)?);
        }
    }
    let h = |i: usize, j: usize| handles[i * N + j].ok_or(Error::InvalidHandle);
    for i in 0..N {
        for j in 0..N {
            if i + 1 < N {
                w.add_distance(h(i, j)?, h(i + 1, j)?, DistanceKind::Equal, Stiffness::RIGID)?;
            }
            if j + 1 < N {
                w.add_distance(h(i, j)?, h(i, j + 1)?, DistanceKind::Equal, Stiffness::RIGID)?;
            }
            if i + 1 < N && j + 1 < N {
                w.add_distance(h(i, j)?, h(i + 1, j + 1)?, DistanceKind::Equal, Stiffness::RIGID)?;
                w.add_distance(h(i + 1, j)?, h(i, j + 1)?, DistanceKind::Equal, Stiffness::RIGID)?;
            }
        }
    }
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.0 }))?;
    Ok(())
}

#[test]
fn zeroed_heap_memory_is_the_zeroed_world() {
    // The same value: the same state hash and the same snapshot bytes as the
    // const `World::zeroed()`, and both refuse to step until configured.
    type W = world!(f32 {
        particles: 16,
        constraints: 16,
        contacts: 16,
        colliders: 2,
        bodies: 4,
        joints: 2,
        body_contacts: 16
    });
    let heap = boxed_zeroed::<W>();
    let stack = W::zeroed();
    assert_eq!(heap.state_hash(), stack.state_hash());
    let (mut a, mut b) = ([0u8; W::SNAPSHOT_MAX_BYTES], [0u8; W::SNAPSHOT_MAX_BYTES]);
    let (na, nb) = (heap.snapshot(&mut a).unwrap(), stack.snapshot(&mut b).unwrap());
    assert_eq!(a[..na], b[..nb]);
    let mut heap = heap;
    assert_eq!(heap.step(), Err(Error::InvalidConfig));
    // Configured, it is `World::new(config)`.
    heap.set_config(WorldConfig::default()).unwrap();
    assert_eq!(heap.state_hash(), W::new(WorldConfig::default()).state_hash());
    heap.add_particle(ParticleDesc::new(Vec3::new(0.0, 1.0, 0.0))).unwrap();
    heap.step().unwrap();
}

#[test]
fn a_64x64_cloth_is_boxed_and_stepped_on_a_default_thread_stack() {
    // 2.4 MB of world, larger than a spawned thread's default 2 MiB stack:
    // built in zeroed heap memory and stepped on such a thread (the repo sets
    // no RUST_MIN_STACK), it neither overflows nor falls through the plane.
    assert!(core::mem::size_of::<Cloth64>() > 2 << 20, "the world is larger than the default stack");
    let lowest = std::thread::spawn(|| {
        let mut w = boxed_zeroed::<Cloth64>();
        w.set_config(WorldConfig::default()).unwrap();
        populate_cloth(&mut w).unwrap();
        for _ in 0..3 {
            w.step().unwrap();
        }
        w.particles().map(|(_, x, _)| x.y).fold(f32::INFINITY, f32::min)
    })
    .join()
    .expect("the thread must not overflow its stack");
    // Three frames of free fall from 1 m: the cloth is lower, and above 0.9 m.
    assert!(lowest < 1.0 && lowest > 0.9, "lowest particle at {lowest} m");
}

#[test]
fn reset_in_place_equals_a_new_world() {
    // A scene world, populated and stepped, then reset: the state of a new
    // world, and after the same population the same future, hash for hash.
    scenes::visit::<f32, _>(Scene::Stack, ResetCheck).unwrap();
}

struct ResetCheck;

impl smolpbd::scenes::SceneVisitor<f32> for ResetCheck {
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
        w: &mut World<f32, P, C, K, S, B, J, BK>,
    ) {
        let config = *w.config();
        for _ in 0..30 {
            w.step().unwrap();
        }
        let fresh = World::<f32, P, C, K, S, B, J, BK>::new(config);
        assert_ne!(w.state_hash(), fresh.state_hash());
        // A bad config is rejected and changes nothing.
        let before = w.state_hash();
        assert_eq!(w.reset(WorldConfig { substeps: 0, ..config }), Err(Error::InvalidConfig));
        assert_eq!(w.state_hash(), before);
        w.reset(config).unwrap();
        assert_eq!(w.state_hash(), fresh.state_hash());
        assert_eq!((w.body_count(), w.particle_count(), w.frame()), (0, 0, 0));
        // The same population steps the same way in the reset world and in a
        // new one.
        let mut fresh = fresh;
        for world in [&mut *w, &mut fresh] {
            world.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.0 })).unwrap();
            world.add_body(BodyDesc::cuboid(Vec3::new(0.0, 0.6, 0.0), Vec3::splat(0.5), 500.0).unwrap()).unwrap();
            world.add_body(BodyDesc::cuboid(Vec3::new(0.1, 1.7, 0.0), Vec3::splat(0.5), 500.0).unwrap()).unwrap();
        }
        for _ in 0..60 {
            w.step().unwrap();
            fresh.step().unwrap();
            assert_eq!(w.state_hash(), fresh.state_hash());
        }
    }
}

#[test]
fn named_capacities_name_the_positional_world_types() {
    const CAPS: Capacities = Capacities { bodies: 55, body_contacts: 1024, colliders: 1, ..Capacities::NONE };
    // The same types: assignable to each other without conversion.
    let a: world!(f32, CAPS) = World::<f32, 0, 0, 0, 1, 55, 0, 1024>::new(WorldConfig::default());
    let b: RigidWorld<f32, 55, 1024, 0, 1> = a;
    let c: world!(f32 { bodies: 55, body_contacts: 1024, colliders: 1 }) = b;
    assert_eq!(<world!(f32, CAPS)>::CAPACITIES, CAPS);
    let _ = c;
    let p: ParticleWorld<Q16, 8, 8, 16> = World::<Q16, 8, 8, 16, 8, 0, 0, 0>::new(WorldConfig::default());
    assert_eq!(
        <ParticleWorld<Q16, 8, 8, 16>>::CAPACITIES,
        Capacities { particles: 8, constraints: 8, contacts: 16, colliders: 8, ..Capacities::NONE }
    );
    let _ = p;
}

#[test]
fn a_rigid_only_world_has_no_particle_storage_and_works() {
    // No dummy capacities: zero particles, constraints and contacts. A box
    // dropped on the plane comes to rest on it, in every scalar.
    fn drop_box<R: smolpbd::Real>() -> R {
        let mut w = <world!(R { bodies: 1, body_contacts: 8, colliders: 1 })>::new(WorldConfig::default());
        w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO })).unwrap();
        let half = Vec3::splat(R::HALF);
        let b =
            w.add_body(BodyDesc::cuboid(Vec3::new(R::ZERO, R::ONE, R::ZERO), half, R::from_int(500)).unwrap()).unwrap();
        assert_eq!(w.add_particle(ParticleDesc::new(Vec3::ZERO)), Err(Error::CapacityFull));
        for _ in 0..120 {
            w.step().unwrap();
        }
        w.body_position(b).unwrap().y
    }
    for (name, y) in [
        ("f32", drop_box::<f32>() as f64),
        ("q16", smolpbd::Real::to_f64(drop_box::<Q16>())),
        ("q32", smolpbd::Real::to_f64(drop_box::<Q32>())),
    ] {
        assert!((y - 0.5).abs() < 0.01, "{name}: the box rests at y = {y}, expected 0.5 ± 0.01");
    }
}
