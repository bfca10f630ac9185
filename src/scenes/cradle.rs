//! (e) Newton's cradle: five balls of 5 cm radius, each hanging 0.5 m below
//! a fixed particle on a rigid distance constraint, 1 mm apart at rest.
//! Restitution is 1 and friction 0; the first ball is released from 45°
//! (14.6 cm above the others), so the momentum should travel along the row
//! and lift the last ball.
//!
//! Stack: [`CradleWorld<f32>`] is 2 216 bytes.

use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::Result;
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;

/// Pendulums.
pub const BALLS: usize = 5;
/// Frames of the canonical run (5 s at 60 Hz).
pub const FRAMES: u32 = 300;

/// The cradle's world type: 10 particles (5 anchors, 5 balls), 5
/// constraints, 16 contacts, 1 collider slot (unused).
pub type CradleWorld<R> = World<R, { 2 * BALLS }, BALLS, 16, 1>;

/// The scene's world configuration.
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig {
        substeps: 16,
        iterations: 1,
        particle_collisions: true,
        restitution: R::ONE,
        static_friction: R::ZERO,
        dynamic_friction: R::ZERO,
        ..WorldConfig::default()
    }
}

/// Fills the empty world `w` (made with [`config`]) with the scene.
pub fn populate<R: Real>(w: &mut CradleWorld<R>) -> Result<()> {
    let radius = R::from_ratio(1, 20);
    let pitch = R::from_ratio(101, 1000); // 2 r + 1 mm
    let length = R::HALF;
    let top = R::ONE;
    // 45°: (−sin, −cos) = −(1, 1)/√2.
    let s = R::HALF.sqrt();
    for i in 0..BALLS {
        let x = pitch * R::from_int(i as i32 - (BALLS as i32 - 1) / 2);
        let anchor = Vec3::new(x, top, R::ZERO);
        let bob = if i == 0 {
            anchor + Vec3::new(-s, -s, R::ZERO) * length
        } else {
            anchor - Vec3::new(R::ZERO, length, R::ZERO)
        };
        let a = w.add_particle(ParticleDesc::new(anchor).fixed())?;
        let b = w.add_particle(ParticleDesc::new(bob).with_mass(R::from_ratio(1, 10)).with_radius(radius))?;
        w.add_distance_with_rest(a, b, length, DistanceKind::Equal, Stiffness::RIGID)?;
    }
    Ok(())
}
