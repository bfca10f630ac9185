//! (m) `bin`: 200 bodies — spheres, boxes and capsules in turn — poured
//! into an open bin (the ground plane and four static box walls, 1.6 m
//! square inside, 1.2 m high) from a lattice above it, settling for 5 s.
//!
//! The bodies start on a 6 × 6 lattice per layer (0.25 m pitch, layers
//! 0.3 m apart from 0.35 m up) with small offsets (±2 cm in x and z) and
//! tilts (up to ±0.6 rad about x or z) from integer formulas of the body's
//! index, so the pile does not settle in columns and no RNG is needed.
//! 8 substeps × 1 iteration.

use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::error::Result;
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::world::World;

/// Bodies poured.
pub const BODIES: usize = 200;
/// Frames (5 s at 60 Hz).
pub const FRAMES: u32 = 300;
/// Body contacts per substep: a settled body touches ~6 others (3 pairs
/// per body, up to 4 points for box faces) plus the walls and the floor;
/// 20 per body leaves margin (the harness reports any dropped).
pub const CONTACTS: usize = 20 * BODIES;
/// Lattice points per side of a layer.
const SIDE: usize = 6;

/// The bin's world: 200 bodies, the floor and four walls, 4000 body contacts.
pub type BinWorld<R> = World<R, 1, 1, 1, 5, BODIES, 0, CONTACTS>;

/// Default gravity, 8 substeps, 1 iteration.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// `(i · mul) mod m − m/2`: a deterministic spread of integers in
/// `[−m/2, m/2]` over the body index `i` (`mul` prime, coprime to `m`).
fn spread(i: usize, mul: usize, m: usize) -> i32 {
    ((i * mul) % m) as i32 - (m / 2) as i32
}

/// Builds the scene.
pub fn populate<R: Real>(w: &mut BinWorld<R>) -> Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }))?;
    let (inner, t, hh) = (R::from_ratio(4, 5), R::from_ratio(1, 20), R::from_ratio(3, 5));
    let outer = inner + t + t;
    for (x, z, ex, ez) in [(inner + t, R::ZERO, t, outer), (-(inner + t), R::ZERO, t, outer)]
        .into_iter()
        .chain([(R::ZERO, inner + t, outer, t), (R::ZERO, -(inner + t), outer, t)])
    {
        w.add_collider(Collider::new(Shape::Box {
            center: Vec3::new(x, hh, z),
            rotation: Quat::IDENTITY,
            half_extents: Vec3::new(ex, hh, ez),
        }))?;
    }
    let pitch = R::from_ratio(1, 4);
    let first = -pitch * R::from_ratio(SIDE as i32 - 1, 2);
    let density = R::from_int(500);
    for i in 0..BODIES {
        let (layer, cell) = (i / (SIDE * SIDE), i % (SIDE * SIDE));
        let (cx, cz) = (cell % SIDE, cell / SIDE);
        let at = Vec3::new(
            first + pitch * R::from_int(cx as i32) + R::from_ratio(spread(i, 7, 21), 500),
            R::from_ratio(7, 20) + R::from_ratio(3, 10) * R::from_int(layer as i32),
            first + pitch * R::from_int(cz as i32) + R::from_ratio(spread(i, 13, 21), 500),
        );
        let axis = if (i / 3) % 2 == 0 { Vec3::X } else { Vec3::Z };
        let tilt = Quat::from_axis_angle(axis, R::from_ratio(spread(i, 31, 13), 10));
        // Shapes in turn along the lattice, shifted by one every layer (a
        // layer holds 36 ≡ 0 mod 3 bodies), so no column is all one shape.
        let desc = match (cell + layer) % 3 {
            0 => BodyDesc::sphere(at, R::from_ratio(1, 10), density)?,
            1 => BodyDesc::cuboid(
                at,
                Vec3::new(R::from_ratio(1, 10), R::from_ratio(7, 100), R::from_ratio(7, 100)),
                density,
            )?,
            _ => BodyDesc::capsule(at, R::from_ratio(6, 100), R::from_ratio(8, 100), density)?,
        };
        w.add_body(desc.with_orientation(tilt))?;
    }
    Ok(())
}
