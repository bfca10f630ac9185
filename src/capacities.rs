//! World capacities by name.
//!
//! A [`crate::World`]'s storage is fixed at compile time by seven
//! capacities. Name only the ones you use with [`Capacities`] and the
//! [`world!`](crate::world!) macro; every other capacity is zero, and a
//! zero capacity costs nothing (no storage, and with no body or joint
//! capacity no body code is linked):
//!
//! ```
//! use smolpbd::{world, Capacities, BodyDesc, Collider, Shape, Vec3, WorldConfig};
//!
//! // 55 boxes on a ground plane: bodies, their contacts and one collider.
//! const PYRAMID: Capacities = Capacities { bodies: 55, body_contacts: 1024, colliders: 1, ..Capacities::NONE };
//! type Pyramid = world!(f32, PYRAMID);
//!
//! let mut w = Pyramid::new(WorldConfig::default());
//! w.add_collider(Collider::new(Shape::Plane { normal: Vec3::new(0.0, 1.0, 0.0), offset: 0.0 })).unwrap();
//! let b = w.add_body(BodyDesc::cuboid(Vec3::new(0.0, 0.5, 0.0), Vec3::splat(0.5), 1000.0).unwrap()).unwrap();
//! for _ in 0..60 {
//!     w.step().unwrap();
//! }
//! assert!((w.body_position(b).unwrap().y - 0.5).abs() < 0.01, "the box rests on the plane");
//! assert_eq!(Pyramid::CAPACITIES, PYRAMID);
//! ```
//!
//! The capacities can also be written in place:
//! `world!(f32 { particles: 8, constraints: 8, contacts: 16 })`. For the
//! common shapes there are the aliases [`crate::ParticleWorld`] and
//! [`crate::RigidWorld`].

/// The seven capacities of a world (see [`world!`](crate::world!)). Each is
/// the number of slots of one kind the world can hold; adding one more
/// returns [`crate::Error::CapacityFull`], and contacts beyond their
/// capacity are dropped and counted in [`crate::StepStats::contacts_dropped`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Capacities {
    /// Particles.
    pub particles: usize,
    /// Particle constraints (distance, attachment, bending, volume).
    pub constraints: usize,
    /// Particle contacts per substep (with colliders and between particles).
    pub contacts: usize,
    /// Static colliders (planes, spheres, boxes, capsules).
    pub colliders: usize,
    /// Rigid bodies.
    pub bodies: usize,
    /// Joints (body–body, body–world, particle–body attachments).
    pub joints: usize,
    /// Body contact points per substep (body–collider, body–body,
    /// particle–body).
    pub body_contacts: usize,
}

impl Capacities {
    /// Every capacity zero: the base to name capacities from,
    /// `Capacities { bodies: 4, ..Capacities::NONE }`.
    pub const NONE: Self =
        Self { particles: 0, constraints: 0, contacts: 0, colliders: 0, bodies: 0, joints: 0, body_contacts: 0 };
}

/// The world type of a scalar and named [`Capacities`]:
/// `world!(f32, CAPS)` for a `const CAPS: Capacities`, or
/// `world!(f32 { bodies: 4, body_contacts: 64, colliders: 1 })` with the
/// capacities in place (the others zero). See [`crate::capacities`].
#[macro_export]
macro_rules! world {
    ($r:ty { $($name:ident : $val:expr),* $(,)? }) => {
        $crate::world!($r, {
            #[allow(clippy::needless_update)] // (when all seven are named)
            let caps = $crate::Capacities { $($name: $val,)* ..$crate::Capacities::NONE };
            caps
        })
    };
    ($r:ty, $caps:expr $(,)?) => {
        $crate::World<
            $r,
            { ($caps).particles },
            { ($caps).constraints },
            { ($caps).contacts },
            { ($caps).colliders },
            { ($caps).bodies },
            { ($caps).joints },
            { ($caps).body_contacts },
        >
    };
}
