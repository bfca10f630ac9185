//! (a) A hanging chain: 32 particles 0.1 m apart, pinned at the top end,
//! released from a straight line at 45° below the horizontal.
//!
//! Stack: [`ChainWorld<f32>`] is 4 920 bytes.

use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::Result;
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;

/// Particles in the chain.
pub const LINKS: usize = 32;

/// The chain's world type.
pub type ChainWorld<R> = World<R, LINKS, { LINKS - 1 }, 1, 1>;

/// Builds the chain scene (returned by value: 4.9 KB for `f32`).
pub fn build<R: Real>() -> Result<ChainWorld<R>> {
    let mut w = ChainWorld::<R>::new(config());
    populate(&mut w)?;
    Ok(w)
}

/// The scene's world configuration.
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Fills the empty world `w` (made with [`config`]) with the scene.
pub fn populate<R: Real>(w: &mut ChainWorld<R>) -> Result<()> {
    let top = Vec3::new(R::ZERO, R::from_int(4), R::ZERO);
    // 0.1 m per link along (1, -1, 0)/√2.
    let step = Vec3::new(R::ONE, -R::ONE, R::ZERO).normalize() * R::from_ratio(1, 10);
    let mut prev = w.add_particle(ParticleDesc::new(top).fixed())?;
    for i in 1..LINKS {
        let x = top + step * R::from_int(i as i32);
        let p = w.add_particle(ParticleDesc::new(x).with_mass(R::from_ratio(1, 10)))?;
        w.add_distance(prev, p, DistanceKind::Equal, Stiffness::RIGID)?;
        prev = p;
    }
    Ok(())
}
