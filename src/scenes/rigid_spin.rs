//! (a) `spin`: the intermediate-axis theorem (Dzhanibekov effect). A
//! torque-free brick (half extents 0.4 × 0.2 × 0.1 m, so its body y axis is
//! the intermediate principal axis) spins at 10 rad/s about body y with a
//! 0.01 rad/s nudge about x, no gravity. Rotation about the intermediate
//! axis is unstable: the nudge grows at `λ = ω √((I_y − I_x)(I_z − I_y)/(I_x I_z))
//! = 6 /s`, and the brick flips over every couple of seconds while its
//! angular momentum stays fixed in space.

use crate::body::BodyDesc;
use crate::config::WorldConfig;
use crate::error::Result;
use crate::handle::BodyHandle;
use crate::math::Vec3;
use crate::real::Real;
use crate::world::World;

/// Frames (10 s at 60 Hz: several flips).
pub const FRAMES: u32 = 600;

/// The spin scene's world: one body, no particles, joints or colliders.
pub type SpinWorld<R> = World<R, 1, 1, 1, 1, 1, 0, 0>;

/// No gravity; the default 4 substeps.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { gravity: Vec3::ZERO, particle_collisions: false, ..WorldConfig::default() }
}

/// Adds the spinning brick; returns its handle.
pub fn populate<R: Real>(w: &mut SpinWorld<R>) -> Result<BodyHandle> {
    let half = Vec3::new(R::from_ratio(2, 5), R::from_ratio(1, 5), R::from_ratio(1, 10));
    let spin = Vec3::new(R::from_ratio(1, 100), R::from_int(10), R::ZERO);
    let d = BodyDesc::cuboid(Vec3::new(R::ZERO, R::ONE, R::ZERO), half, R::from_int(1000))?.with_angular_velocity(spin);
    w.add_body(d)
}
