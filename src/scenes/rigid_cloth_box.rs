//! (o) `cloth_box`: a 20 × 20 cloth (6 cm spacing, 5 g per particle of
//! 2 cm radius, structural and shear distance constraints) dropped from
//! 0.3 m onto a 0.6 m box (200 kg/m³, 43 kg) resting on the ground; it
//! drapes over the box, which is then pushed along +x by 300 N at its
//! centre of mass for 0.75 s (frames [`PUSH_START`]..[`PUSH_END`], above the
//! 0.5 · 45 kg · g static friction of the ground) and slides to rest; the
//! cloth rides along on the particle–body friction.
//!
//! The push is the scene's per-frame input ([`before_step`], as the pour
//! spawns its balls), so [`super::visit`] sees the world before any push.
//! 8 substeps × 1 iteration.

use crate::body::BodyDesc;
use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::{Error, Result};
use crate::handle::ParticleHandle;
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;

/// Cloth particles per side.
pub const N: usize = 20;
/// Frames (6 s at 60 Hz).
pub const FRAMES: u32 = 360;
/// First frame of the push (2 s: the cloth has settled on the box).
pub const PUSH_START: u32 = 120;
/// The push stops before this frame (0.75 s of push).
pub const PUSH_END: u32 = 165;
/// Structural and shear distance constraints.
pub const CONSTRAINTS: usize = 2 * N * (N - 1) + 2 * (N - 1) * (N - 1);
/// Body contacts per substep: every particle may touch the box, plus the
/// box's 4 with the ground.
pub const CONTACTS: usize = N * N + 16;

/// The scene's world: `N²` particles, their constraints, `N²` particle
/// contacts (with the ground), one collider, the box, `N² + 16` body contacts.
pub type ClothBoxWorld<R> = World<R, { N * N }, CONSTRAINTS, { N * N }, 1, 1, 0, CONTACTS>;

/// Default gravity, 8 substeps, no self-collision.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// The push, N along +x.
pub fn push<R: Real>() -> Vec3<R> {
    Vec3::new(R::from_int(300), R::ZERO, R::ZERO)
}

/// Builds the scene: the box (body 0), then the cloth row by row.
pub fn populate<R: Real>(w: &mut ClothBoxWorld<R>) -> Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }))?;
    let half = R::from_ratio(3, 10);
    w.add_body(BodyDesc::cuboid(Vec3::new(R::ZERO, half, R::ZERO), Vec3::splat(half), R::from_int(200))?)?;
    let spacing = R::from_ratio(6, 100);
    let first = -spacing * R::from_ratio(N as i32 - 1, 2);
    let mut grid: heapless::Vec<ParticleHandle, { N * N }> = heapless::Vec::new();
    for r in 0..N {
        for c in 0..N {
            let x = Vec3::new(
                first + spacing * R::from_int(c as i32),
                R::from_ratio(9, 10),
                first + spacing * R::from_int(r as i32),
            );
            let p = w.add_particle(
                ParticleDesc::new(x).with_mass(R::from_ratio(5, 1000)).with_radius(R::from_ratio(1, 50)),
            )?;
            super::push(&mut grid, p)?;
        }
    }
    let (k, shear) = (Stiffness::RIGID, Stiffness::Pbd(R::HALF));
    for r in 0..N {
        for c in 0..N {
            let i = r * N + c;
            if c + 1 < N {
                w.add_distance(grid[i], grid[i + 1], DistanceKind::Equal, k)?;
            }
            if r + 1 < N {
                w.add_distance(grid[i], grid[i + N], DistanceKind::Equal, k)?;
            }
            if r + 1 < N && c + 1 < N {
                w.add_distance(grid[i], grid[i + N + 1], DistanceKind::Equal, shear)?;
                w.add_distance(grid[i + 1], grid[i + N], DistanceKind::Equal, shear)?;
            }
        }
    }
    Ok(())
}

/// The per-frame input: the push on the box during frames
/// `PUSH_START..PUSH_END` (forces last one step).
pub fn before_step<R: Real>(w: &mut ClothBoxWorld<R>, frame: u32) -> Result<()> {
    if (PUSH_START..PUSH_END).contains(&frame) {
        let b = w.bodies().next().map(|b| b.0).ok_or(Error::InvalidHandle)?;
        w.apply_body_force(b, push())?;
    }
    Ok(())
}
