//! A seeded stream of random API operations: the determinism contract on a
//! workload the canonical scenes do not cover.
//!
//! [`run`] builds a small mixed world (particles, distance constraints,
//! bodies of every shape, joints of every kind, static colliders) and, before
//! each of its frames, applies up to three operations drawn from a
//! xorshift generator seeded with [`SEED`]: add or remove particles,
//! constraints, bodies, joints and colliders; forces, impulses, torques,
//! velocities and kinematic targets; configuration changes (gravity,
//! substeps, iterations, damping, friction, particle collisions, sleeping);
//! and a snapshot restored into the same world, which must leave its state
//! hash unchanged. Every value is built with [`Real::from_ratio`], so the
//! three scalars run the same program (each to its own bits). Operations the
//! API rejects (a full capacity, a stale handle, two joints on one pair) are
//! part of the program: a rejected call must leave the world unchanged,
//! the same way on every target.
//!
//! The cross-target matrix runs it on every column (`ops` in its tables)
//! and compares the hash every 60 frames with x86_64.

use crate::body::api::{JointDesc, JointKind};
use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::Error;
use crate::fixed::Q32;
use crate::joint::{Frame, Motor};
use crate::math::{Quat, Vec3};
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;

/// The world the program runs in: 32 particles, 32 constraints, 32 particle
/// contacts, 4 colliders, 8 bodies, 4 joints, 32 body contacts.
pub type OpsWorld<R> = World<R, 32, 32, 32, 4, 8, 4, 32>;
/// Frames of the canonical program.
pub const FRAMES: u32 = 300;
/// Seed of the canonical program.
pub const SEED: u64 = 0x5eed_0fa1_10b5;
/// Bytes of the snapshot buffer [`run`] keeps on its stack (the largest
/// snapshot of [`OpsWorld`], the Q32.32 one).
pub const SNAPSHOT_BYTES: usize = OpsWorld::<Q32>::SNAPSHOT_MAX_BYTES;

/// Why [`run`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OpsFailure {
    /// Building the world or a step failed.
    Core(Error),
    /// The snapshot taken before this frame did not restore to the same
    /// state hash (or was rejected).
    SnapshotRoundTrip {
        /// The frame (1-based) whose operations took the snapshot.
        frame: u32,
    },
}

/// xorshift64* (Vigna): a small generator with the same sequence everywhere.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in `0..n` (`n ≥ 1`; the tiny modulo bias does not matter here).
    fn below(&mut self, n: u32) -> u32 {
        ((self.next() >> 32) % u64::from(n.max(1))) as u32
    }
    /// `(lo + k) / den` for a uniform `k` in `0..=hi - lo`.
    fn ratio<R: Real>(&mut self, lo: i32, hi: i32, den: i32) -> R {
        let span = (hi - lo).max(0) as u32 + 1;
        R::from_ratio(lo + self.below(span) as i32, den)
    }
    fn vec<R: Real>(&mut self, lo: i32, hi: i32, den: i32) -> Vec3<R> {
        Vec3::new(self.ratio(lo, hi, den), self.ratio(lo, hi, den), self.ratio(lo, hi, den))
    }
    /// A point above the ground, within ±2 m of the axis.
    fn spot<R: Real>(&mut self) -> Vec3<R> {
        Vec3::new(self.ratio(-20, 20, 10), self.ratio(3, 40, 10), self.ratio(-20, 20, 10))
    }
    /// A unit quaternion (normalised from a random one; never zero).
    fn rotation<R: Real>(&mut self) -> Quat<R> {
        let q = Quat::from_xyzw(
            self.ratio(-10, 10, 10),
            self.ratio(-10, 10, 10),
            self.ratio(-10, 10, 10),
            self.ratio(1, 10, 10),
        );
        q.normalize()
    }
}

/// The `k`-th live item of an iterator of handles, `k` uniform.
fn pick<H>(rng: &mut Rng, count: usize, mut items: impl Iterator<Item = H>) -> Option<H> {
    if count == 0 {
        return None;
    }
    items.nth(rng.below(count as u32) as usize)
}

/// The starting world: a ground plane, four particles on a rope, two bodies.
fn populate<R: Real>(w: &mut OpsWorld<R>) -> crate::error::Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }))?;
    let mut last = None;
    for i in 0..4 {
        let x = Vec3::new(R::from_ratio(i, 4), R::from_int(2), R::ZERO);
        let d = ParticleDesc::new(x).with_mass(R::from_ratio(1, 10)).with_radius(R::from_ratio(1, 20));
        let p = w.add_particle(if i == 0 { d.fixed() } else { d })?;
        if let Some(q) = last {
            w.add_distance(q, p, DistanceKind::Equal, Stiffness::RIGID)?;
        }
        last = Some(p);
    }
    w.add_body(BodyDesc::cuboid(
        Vec3::new(R::ZERO, R::HALF, R::ZERO),
        Vec3::splat(R::from_ratio(1, 4)),
        R::from_int(500),
    )?)?;
    w.add_body(BodyDesc::sphere(Vec3::new(R::ONE, R::from_int(2), R::ZERO), R::from_ratio(1, 5), R::from_int(300))?)?;
    Ok(())
}

/// One random operation; the API's answer is ignored (a rejection must leave
/// the world unchanged), but a snapshot that does not restore to the same
/// hash is a failure.
fn op<R: Real>(w: &mut OpsWorld<R>, rng: &mut Rng, buf: &mut [u8], frame: u32) -> Result<Outcome, OpsFailure> {
    let mut ok = false;
    match rng.below(18) {
        0 | 1 => {
            let d = ParticleDesc::new(rng.spot())
                .with_mass(rng.ratio(1, 20, 10))
                .with_radius(rng.ratio(2, 10, 100))
                .with_velocity(rng.vec(-10, 10, 10));
            ok = w.add_particle(if rng.below(8) == 0 { d.fixed() } else { d }).is_ok();
        }
        2 => {
            if let Some(h) = pick(rng, w.particle_count(), w.particles().map(|p| p.0)) {
                ok = w.remove_particle(h).is_ok();
            }
        }
        3 | 4 => {
            let n = w.particle_count();
            let a = pick(rng, n, w.particles().map(|p| p.0));
            let b = pick(rng, n, w.particles().map(|p| p.0));
            if let (Some(a), Some(b)) = (a, b) {
                let kind =
                    [DistanceKind::Equal, DistanceKind::MaxLength, DistanceKind::MinLength][rng.below(3) as usize];
                let k = if rng.below(2) == 0 { Stiffness::RIGID } else { Stiffness::Pbd(rng.ratio(1, 10, 10)) };
                ok = w.add_distance(a, b, kind, k).is_ok();
            }
        }
        5 => {
            if let Some(h) = pick(rng, w.constraint_count(), w.constraints().map(|c| c.0)) {
                ok = w.remove_constraint(h).is_ok();
            }
        }
        6 | 7 => {
            let at = rng.spot();
            let density = rng.ratio(100, 1000, 1);
            let desc = match rng.below(4) {
                0 => BodyDesc::sphere(at, rng.ratio(5, 30, 100), density),
                1 => BodyDesc::cuboid(at, rng.vec(5, 30, 100), density),
                2 => BodyDesc::capsule(at, rng.ratio(5, 20, 100), rng.ratio(5, 30, 100), density),
                _ => Ok(BodyDesc::fixed(at)),
            };
            if let Ok(d) = desc {
                ok = w.add_body(d.with_orientation(rng.rotation()).with_angular_velocity(rng.vec(-20, 20, 10))).is_ok();
            }
        }
        8 => {
            if let Some(h) = pick(rng, w.body_count(), w.bodies().map(|b| b.0)) {
                ok = w.remove_body(h).is_ok();
            }
        }
        9 | 10 => {
            let n = w.body_count();
            let a = pick(rng, n, w.bodies().map(|b| b.0));
            // The second end is another body or (one time in three) the world.
            let b = if rng.below(3) == 0 { None } else { pick(rng, n, w.bodies().map(|b| b.0)) };
            let kind = match rng.below(5) {
                0 => JointKind::Ball { swing: Some(rng.ratio(2, 15, 10)), twist: None },
                1 => {
                    JointKind::Hinge { limits: Some((rng.ratio(-15, 0, 10), rng.ratio(0, 15, 10))), motor: Motor::Off }
                }
                2 => JointKind::Fixed,
                3 => JointKind::Distance { rest: rng.ratio(2, 10, 10), kind: DistanceKind::MaxLength },
                _ => JointKind::Ball { swing: None, twist: None },
            };
            let f1 = Frame { anchor: rng.vec(-3, 3, 10), rotation: rng.rotation() };
            let f2 = Frame { anchor: rng.vec(-3, 3, 10), rotation: rng.rotation() };
            let f2 = if b.is_none() { Frame { anchor: rng.spot(), ..f2 } } else { f2 };
            ok = w.add_joint(JointDesc::new(kind, a, f1, b, f2)).is_ok();
        }
        11 => {
            if let Some(h) = pick(rng, w.joint_count(), w.joints().map(|j| j.0)) {
                ok = w.remove_joint(h).is_ok();
            }
        }
        12 => {
            if let Some(h) = pick(rng, w.particle_count(), w.particles().map(|p| p.0)) {
                ok = match rng.below(3) {
                    0 => w.apply_impulse(h, rng.vec(-10, 10, 100)),
                    1 => w.apply_force(h, rng.vec(-50, 50, 10)),
                    _ => w.set_velocity(h, rng.vec(-20, 20, 10)),
                }
                .is_ok();
            }
        }
        13 => {
            if let Some(h) = pick(rng, w.body_count(), w.bodies().map(|b| b.0)) {
                ok = match rng.below(5) {
                    0 => w.apply_body_impulse(h, rng.vec(-20, 20, 10), rng.spot()),
                    1 => w.apply_body_torque(h, rng.vec(-50, 50, 1)),
                    2 => w.apply_body_force_at(h, rng.vec(-500, 500, 1), rng.spot()),
                    3 => w.set_body_velocity(h, rng.vec(-20, 20, 10), rng.vec(-20, 20, 10)),
                    _ => w.set_body_kinematic_target(h, rng.spot(), rng.rotation()),
                }
                .is_ok();
            }
        }
        14 => {
            let mut c = *w.config();
            match rng.below(7) {
                0 => c.gravity = Vec3::new(rng.ratio(-2, 2, 1), rng.ratio(-12, -5, 1), rng.ratio(-2, 2, 1)),
                1 => c.substeps = 1 + rng.below(8),
                2 => c.iterations = 1 + rng.below(3),
                3 => c.damping = rng.ratio(0, 10, 100),
                4 => {
                    c.static_friction = rng.ratio(0, 10, 10);
                    c.dynamic_friction = rng.ratio(0, 8, 10);
                }
                5 => c.particle_collisions = !c.particle_collisions,
                _ => c.sleep_frames = [0, 10, 60][rng.below(3) as usize],
            }
            ok = w.set_config(c).is_ok();
        }
        15 => {
            let shape = match rng.below(3) {
                0 => Shape::Sphere { center: rng.spot(), radius: rng.ratio(2, 10, 10) },
                1 => Shape::Box { center: rng.spot(), rotation: rng.rotation(), half_extents: rng.vec(1, 5, 10) },
                _ => Shape::Capsule { a: rng.spot(), b: rng.spot(), radius: rng.ratio(1, 5, 10) },
            };
            ok = w.add_collider(Collider::new(shape)).is_ok();
        }
        16 => {
            let n = w.colliders().count();
            if let Some(h) = pick(rng, n, w.colliders().map(|c| c.0)) {
                ok = w.remove_collider(h).is_ok();
            }
        }
        _ => {
            let before = w.state_hash();
            let fail = OpsFailure::SnapshotRoundTrip { frame };
            let n = w.snapshot(buf).map_err(|_| fail)?;
            w.restore(&buf[..n]).map_err(|_| fail)?;
            if w.state_hash() != before {
                return Err(fail);
            }
            return Ok(Outcome::SnapshotRoundTrip);
        }
    }
    Ok(if ok { Outcome::Accepted } else { Outcome::Rejected })
}

/// What one operation did.
enum Outcome {
    Accepted,
    Rejected,
    SnapshotRoundTrip,
}

/// What a [`run`] did, for the tests that check the program exercises the API.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// The last state hash.
    pub hash: u64,
    /// Operations the API accepted.
    pub accepted: u32,
    /// Operations the API rejected (the world unchanged).
    pub rejected: u32,
    /// Snapshots restored into the world, each to the same state hash.
    pub snapshots: u32,
}

/// Runs the program of `seed` for `frames` frames in a world on this
/// function's stack (with its [`SNAPSHOT_BYTES`] snapshot buffer), calling
/// `on_frame(frame, state_hash)` after every step; returns the last hash and
/// the operations' counts.
#[inline(never)]
pub fn run<R: Real>(seed: u64, frames: u32, on_frame: &mut dyn FnMut(u32, u64)) -> Result<Summary, OpsFailure> {
    let mut sum = Summary::default();
    let mut buf = [0u8; SNAPSHOT_BYTES];
    let mut w = OpsWorld::<R>::new(WorldConfig::default());
    populate(&mut w).map_err(OpsFailure::Core)?;
    // A zero seed would stay zero.
    let mut rng = Rng(seed | 1);
    for frame in 1..=frames {
        for _ in 0..rng.below(4) {
            match op(&mut w, &mut rng, &mut buf, frame)? {
                Outcome::Accepted => sum.accepted += 1,
                Outcome::Rejected => sum.rejected += 1,
                Outcome::SnapshotRoundTrip => sum.snapshots += 1,
            }
        }
        w.step().map_err(OpsFailure::Core)?;
        on_frame(frame, w.state_hash());
    }
    sum.hash = w.state_hash();
    Ok(sum)
}
