//! (k) `stack`: ten 0.5 m cubes (500 kg/m³) stacked face to face on the
//! ground plane, standing for 5 s.
//!
//! 16 substeps × 1 iteration: at 8 substeps the top of this stack drifts
//! 1 cm in 10 s, at 16 about 1.5 mm (`tests/contacts.rs`, measured): small
//! substeps [SMALL] are what holds a tall stack. The boxes start exactly
//! touching (no drop), so the scene checks that resting contact is quiet.

use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::error::Result;
use crate::math::Vec3;
use crate::real::Real;
use crate::world::World;

/// Boxes in the stack.
pub const BOXES: usize = 10;
/// Frames (5 s at 60 Hz).
pub const FRAMES: u32 = 300;
/// Body contacts per substep: 4 with the ground, at most 4 per touching
/// pair (9 pairs), 40 in all; 64 leaves room for the speculative ones.
pub const CONTACTS: usize = 64;

/// The stack's world: 10 bodies, the ground, 64 body contacts.
pub type StackWorld<R> = World<R, 1, 1, 1, 1, BOXES, 0, CONTACTS>;

/// Default gravity, 16 substeps, 1 iteration.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 16, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Builds the scene.
pub fn populate<R: Real>(w: &mut StackWorld<R>) -> Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }))?;
    let half = R::from_ratio(1, 4);
    for k in 0..BOXES as i32 {
        let at = Vec3::new(R::ZERO, half + R::HALF * R::from_int(k), R::ZERO);
        w.add_body(BodyDesc::cuboid(at, Vec3::splat(half), R::from_int(500))?)?;
    }
    Ok(())
}
