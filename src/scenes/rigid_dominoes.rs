//! (n) `dominoes`: a row of 30 dominoes (0.5 m tall, 0.25 m wide, 8 cm
//! thick, 0.3 m apart along x) on the ground plane, toppled by a 0.1 m
//! sphere (2000 kg/m³, 8.4 kg against 5 kg per domino) launched at 3 m/s
//! along the row into the first one's upper half; each falls on the next.
//! 8 substeps × 1 iteration.

use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::error::Result;
use crate::math::Vec3;
use crate::real::Real;
use crate::world::World;

/// Dominoes in the row.
pub const DOMINOES: usize = 30;
/// Frames (5 s at 60 Hz; the last domino falls at about 3.8 s).
pub const FRAMES: u32 = 300;
/// Body contacts per substep: 4 per domino with the ground, 4 per
/// neighbouring pair (29, speculative while they stand), the sphere's:
/// about 240; 512 leaves margin.
pub const CONTACTS: usize = 512;

/// The dominoes' world: 30 dominoes and the sphere, the ground, 512 body
/// contacts.
pub type DominoesWorld<R> = World<R, 1, 1, 1, 1, { DOMINOES + 1 }, 0, CONTACTS>;

/// Default gravity, 8 substeps, 1 iteration.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Builds the scene: the dominoes first (slots 0..30, along +x from x = 0),
/// then the sphere.
pub fn populate<R: Real>(w: &mut DominoesWorld<R>) -> Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }))?;
    let half = Vec3::new(R::from_ratio(4, 100), R::from_ratio(1, 4), R::from_ratio(1, 8));
    for k in 0..DOMINOES as i32 {
        let at = Vec3::new(R::from_ratio(3, 10) * R::from_int(k), half.y, R::ZERO);
        w.add_body(BodyDesc::cuboid(at, half, R::from_int(500))?)?;
    }
    let at = Vec3::new(-R::HALF, R::from_ratio(42, 100), R::ZERO);
    let v = Vec3::new(R::from_int(3), R::ZERO, R::ZERO);
    w.add_body(BodyDesc::sphere(at, R::from_ratio(1, 10), R::from_int(2000))?.with_velocity(v))?;
    Ok(())
}
