//! (c) 512 balls of 5 cm radius poured into an open box 1 m wide (a floor
//! and four walls, all planes), with self-collision and friction.
//!
//! The balls are streamed in through the API: every third frame, starting
//! with frame 1, a 4×4 layer of 16 balls appears 1.2 m up, 20 cm left of
//! the centre, moving down at 2.5 m/s (fast enough that a layer has left
//! the spawn volume before the next one appears). The lattice is jittered by
//! up to ±1 cm from a fixed integer sequence so the pile does not stack in
//! perfect columns. 32 layers are poured over 96 frames, then the pile
//! settles.
//!
//! Stack: [`PourWorld<f32>`] is 212 640 bytes
//! (`core::mem::size_of::<PourWorld<f32>>()`, printed by the harness's
//! `sizes` command).

use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::error::Result;
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;

/// Balls poured.
pub const BALLS: usize = 512;
/// Balls per spawned layer (4 × 4).
const LAYER_SIDE: usize = 4;
/// A layer is spawned every this many frames.
const PERIOD: u32 = 3;
/// Frames of the canonical run (6 s at 60 Hz).
pub const FRAMES: u32 = 360;
/// Contacts per substep: a settled ball touches up to ~12 others (6 pairs
/// per ball) plus a wall or the floor; 8 per ball leaves margin.
pub const CONTACTS: usize = 8 * BALLS;

/// The pour's world type: 512 particles, no constraints, 4096 contacts,
/// 5 colliders.
pub type PourWorld<R> = World<R, BALLS, 0, CONTACTS, 5>;

/// The scene's world configuration.
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: true, ..WorldConfig::default() }
}

/// Fills the empty world `w` (made with [`config`]) with the scene.
pub fn populate<R: Real>(w: &mut PourWorld<R>) -> Result<()> {
    let (o, l) = (R::ZERO, R::ONE);
    let half = R::from_ratio(1, 2);
    // The free side of a plane is n·x ≥ offset: the floor, then walls at
    // x = ±0.5 m and z = ±0.5 m facing inwards.
    let planes = [
        (Vec3::new(o, l, o), o),
        (Vec3::new(l, o, o), -half),
        (Vec3::new(-l, o, o), -half),
        (Vec3::new(o, o, l), -half),
        (Vec3::new(o, o, -l), -half),
    ];
    for (normal, offset) in planes {
        w.add_collider(Collider::new(Shape::Plane { normal, offset }))?;
    }
    Ok(())
}

/// Spawns the layer of frame `frame` (1-based), if it has one.
pub fn before_step<R: Real>(w: &mut PourWorld<R>, frame: u32) -> Result<()> {
    let k = frame.wrapping_sub(1);
    if !k.is_multiple_of(PERIOD) || (k / PERIOD) as usize * LAYER_SIDE * LAYER_SIDE >= BALLS {
        return Ok(());
    }
    let spacing = R::from_ratio(11, 100);
    let centre = Vec3::new(R::from_ratio(-1, 5), R::from_ratio(6, 5), R::ZERO);
    let offset = R::from_ratio(3 * 11, 200); // 1.5 spacings: the layer is centred
    let v = Vec3::new(R::ZERO, R::from_ratio(-5, 2), R::ZERO);
    for b in 0..LAYER_SIDE * LAYER_SIDE {
        let n = w.particle_count() as i32;
        let (i, j) = ((b % LAYER_SIDE) as i32, (b / LAYER_SIDE) as i32);
        let x = centre
            + Vec3::new(spacing * R::from_int(i) - offset, R::ZERO, spacing * R::from_int(j) - offset)
            + jitter(n);
        let d = ParticleDesc::new(x).with_velocity(v).with_mass(R::from_ratio(1, 20)).with_radius(R::from_ratio(1, 20));
        w.add_particle(d)?;
    }
    Ok(())
}

/// A fixed pseudo-random offset of up to ±1 cm per axis for ball `n`
/// (integer arithmetic only, so every scalar gets the same lattice).
fn jitter<R: Real>(n: i32) -> Vec3<R> {
    let mm = |salt: u32| -> R {
        // A 32-bit integer mix (multiply–xorshift) of the ball and the axis.
        let mut x = (n as u32).wrapping_mul(0x9E37_79B1) ^ salt.wrapping_mul(0x85EB_CA77);
        x ^= x >> 15;
        x = x.wrapping_mul(0x2C1B_3C6D);
        x ^= x >> 12;
        R::from_ratio((x % 21) as i32 - 10, 1000)
    };
    Vec3::new(mm(1), mm(2), mm(3))
}
