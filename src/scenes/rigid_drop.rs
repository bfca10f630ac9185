//! (d) `drop`: a 0.4 m box (tilted 0.3 rad about z and 0.2 rad about x, so
//! it lands on a corner) and a 0.2 m sphere dropped from 1.5 m and 1 m onto
//! the ground plane (restitution 0.3), bouncing and coming to rest.

use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::error::Result;
use crate::handle::BodyHandle;
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::world::World;

/// Frames (5 s at 60 Hz).
pub const FRAMES: u32 = 300;

/// The drop's world: two bodies, the ground, 9 body contacts (8 box
/// corners and the sphere) per substep.
pub type DropWorld<R> = World<R, 1, 1, 1, 1, 2, 0, 16>;

/// Default gravity, 8 substeps.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Handles of the two bodies.
#[derive(Clone, Copy, Debug)]
pub struct Drop {
    /// The box.
    pub cuboid: BodyHandle,
    /// The sphere.
    pub sphere: BodyHandle,
}

/// Builds the scene.
pub fn populate<R: Real>(w: &mut DropWorld<R>) -> Result<Drop> {
    let ground = Shape::Plane { normal: Vec3::Y, offset: R::ZERO };
    w.add_collider(Collider::new(ground).with_restitution(R::from_ratio(3, 10)))?;
    let tilt =
        Quat::from_axis_angle(Vec3::Z, R::from_ratio(3, 10)) * Quat::from_axis_angle(Vec3::X, R::from_ratio(1, 5));
    let at = Vec3::new(-R::HALF, R::from_ratio(3, 2), R::ZERO);
    let cuboid =
        w.add_body(BodyDesc::cuboid(at, Vec3::splat(R::from_ratio(1, 5)), R::from_int(500))?.with_orientation(tilt))?;
    let at = Vec3::new(R::HALF, R::ONE, R::ZERO);
    let sphere = w.add_body(BodyDesc::sphere(at, R::from_ratio(1, 5), R::from_int(500))?)?;
    Ok(Drop { cuboid, sphere })
}
