//! (l) `pyramid`: a pyramid of 0.5 m cubes with a base of 10 (55 boxes),
//! 5 mm apart within a row, each row resting face to face on the one below,
//! standing for 5 s. [`build`] also makes the large pyramid
//! ([`super::rigid_pyramid_large`]).
//!
//! 16 substeps × 1 iteration, as for the stack (`tests/contacts.rs`: the
//! same pyramid's top moves under 1 cm in 10 s at 16 substeps).

use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::error::Result;
use crate::math::Vec3;
use crate::real::Real;
use crate::world::World;

/// Boxes along the base.
pub const BASE: usize = 10;
/// Boxes in all: `BASE (BASE + 1) / 2`.
pub const BOXES: usize = BASE * (BASE + 1) / 2;
/// Frames (5 s at 60 Hz).
pub const FRAMES: u32 = 300;
/// Body contacts per substep: 4 per box with the ground (10), 4 per box
/// pair a box rests on (2 per box above the base: 90 pairs), and the side
/// neighbours in a row (45 pairs, 5 mm apart: within the speculative
/// margin, so they are listed too): 580 at most; 1024 leaves margin.
pub const CONTACTS: usize = 1024;

/// The pyramid's world: 55 bodies, the ground, 1024 body contacts.
pub type PyramidWorld<R> = World<R, 1, 1, 1, 1, BOXES, 0, CONTACTS>;

/// Default gravity, 16 substeps, 1 iteration.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 16, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Adds the ground and a pyramid with `base` cubes of 0.5 m along its base
/// (rows of `base`, `base − 1`, …, 1, centred on x = 0, 5 mm gaps), bottom
/// row first, each row left to right.
pub fn build<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
    base: usize,
) -> Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }))?;
    let half = R::from_ratio(1, 4);
    let pitch = R::from_ratio(505, 1000);
    for row in 0..base {
        let n = base - row;
        for k in 0..n {
            // x = (k − (n − 1)/2) · pitch, in halves so it stays an integer ratio.
            let x = pitch * R::from_ratio(2 * k as i32 - (n as i32 - 1), 2);
            let at = Vec3::new(x, half + R::HALF * R::from_int(row as i32), R::ZERO);
            w.add_body(BodyDesc::cuboid(at, Vec3::splat(half), R::from_int(500))?)?;
        }
    }
    Ok(())
}

/// Builds the scene.
pub fn populate<R: Real>(w: &mut PyramidWorld<R>) -> Result<()> {
    build(w, BASE)
}
