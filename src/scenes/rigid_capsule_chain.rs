//! (b) `capsule_chain`: 20 capsules (radius 0.04 m, 0.3 m from joint to
//! joint) on ball joints, hanging from a static body at 7 m, released
//! from the horizontal. The links' body y axes (the capsule axes) start
//! along world x.

use crate::body::BodyDesc;
use crate::config::WorldConfig;
use crate::error::Result;
use crate::handle::BodyHandle;
use crate::handle::JointHandle;
use crate::joint::Frame;
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::world::World;
use crate::{JointDesc, JointKind};

/// Links in the chain.
pub const LINKS: usize = 20;
/// Frames (5 s at 60 Hz).
pub const FRAMES: u32 = 300;

/// The chain's world: the static anchor body and the links, one joint per
/// link, no colliders; links that are not joined collide with each other
/// (room for `4 × LINKS` contacts per substep: the chain folds onto itself).
pub type CapsuleChainWorld<R> = World<R, 1, 1, 1, 1, { LINKS + 1 }, LINKS, { 4 * LINKS }>;

/// 16 substeps, 1 iteration [SMALL] (a 20-link chain whips hard when
/// released from the horizontal: at 8 substeps its joints open by 4 cm).
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 16, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Half the distance between a link's two joints, m.
pub fn half_link<R: Real>() -> R {
    R::from_ratio(3, 20)
}

/// Handles of the scene's bodies and joints.
#[derive(Clone, Copy, Debug)]
pub struct CapsuleChain {
    /// The static body the chain hangs from.
    pub anchor: BodyHandle,
    /// The links, from the top.
    pub links: [BodyHandle; LINKS],
    /// The joints, from the top (joint `i` holds link `i`).
    pub joints: [JointHandle; LINKS],
}

/// Builds the chain.
pub fn populate<R: Real>(w: &mut CapsuleChainWorld<R>) -> Result<CapsuleChain> {
    let top = Vec3::new(R::ZERO, R::from_int(7), R::ZERO);
    let anchor = w.add_body(BodyDesc::fixed(top))?;
    let (r, hl) = (R::from_ratio(1, 25), half_link::<R>());
    // Body y (the capsule axis) along world x: a quarter turn about −z.
    let q = Quat::from_axis_angle(Vec3::Z, -R::from_ratio(157_080, 100_000));
    let kind = JointKind::Ball { swing: None, twist: None };
    let add_link = |w: &mut CapsuleChainWorld<R>, i: usize, prev: BodyHandle| -> Result<(BodyHandle, JointHandle)> {
        let x = top + Vec3::new(hl * R::from_int(2 * i as i32 + 1), R::ZERO, R::ZERO);
        let link = w.add_body(BodyDesc::capsule(x, r, hl - r, R::from_int(1000))?.with_orientation(q))?;
        let f1 = if i == 0 { Frame::at(Vec3::ZERO) } else { Frame::at(Vec3::new(R::ZERO, hl, R::ZERO)) };
        let f2 = Frame::at(Vec3::new(R::ZERO, -hl, R::ZERO));
        Ok((link, w.add_joint(JointDesc::new(kind, Some(prev), f1, Some(link), f2))?))
    };
    let (first, j0) = add_link(w, 0, anchor)?;
    let (mut links, mut joints) = ([first; LINKS], [j0; LINKS]);
    for i in 1..LINKS {
        (links[i], joints[i]) = add_link(w, i, links[i - 1])?;
    }
    Ok(CapsuleChain { anchor, links, joints })
}
