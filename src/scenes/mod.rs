//! The canonical scenes, built only through the public API.
//!
//! They are `no_std` like the rest of the crate, so the host harness, the
//! tests, the WASM module and the firmware run exactly the same scenes. Each
//! has a fixed frame count and a golden final hash per scalar.
//!
//! Every scene value is built through [`Real::from_int`] /
//! [`Real::from_ratio`], so the fixed-point scalars run the same scenes.
//!
//! [`run`] builds the scene's world **on the stack** of the calling thread,
//! in place (each scene module has a `config` and a `populate` that fills an
//! empty world, so no `Result<World>` is moved around). Each scene's module
//! says how large its world is; the cloth is the largest (~490 KiB for
//! `f32`: under 576 KiB of stack in release, under 2 MiB in debug).

mod chain;
mod cloth;
mod cradle;
mod pour;
pub mod rigid_capsule_chain;
pub mod rigid_cloth_bar;
pub mod rigid_door;
pub mod rigid_drop;
pub mod rigid_spin;
mod soft_block;

use crate::collision::Collider;
use crate::config::WorldConfig;
use crate::constraint::Constraint;
use crate::error::Result;
use crate::math::Vec3;
use crate::real::{Real, ScalarKind};
use crate::stats::StepStats;
use crate::world::World;

pub use chain::{build as build_chain, ChainWorld, LINKS as CHAIN_LINKS};
pub use cloth::ClothWorld;
pub use cradle::CradleWorld;
pub use pour::PourWorld;
pub use soft_block::SoftBlockWorld;

/// A canonical scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scene {
    /// (a) A hanging chain of 32 particles pinned at one end, released at 45°.
    Chain,
    /// (b) A 32×32 cloth pinned at two corners, draping over a sphere onto a
    /// plane, with structural, shear and isometric bending constraints.
    Cloth,
    /// (c) 512 particles poured into a box of five planes, with
    /// self-collision and friction.
    Pour,
    /// (d) A soft 4×4×4-cell tetrahedral block (volume and edge constraints)
    /// dropped on a plane.
    SoftBlock,
    /// (e) Newton's cradle: five pendulums, restitution 1, the first ball
    /// released from a height.
    Cradle,
}

impl Scene {
    /// Every scene, in harness order.
    pub const ALL: &'static [Scene] = &[Scene::Chain, Scene::Cloth, Scene::Pour, Scene::SoftBlock, Scene::Cradle];

    /// Short name used by the harness and the firmware output.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scene::Chain => "chain",
            Scene::Cloth => "cloth",
            Scene::Pour => "pour",
            Scene::SoftBlock => "soft_block",
            Scene::Cradle => "cradle",
        }
    }
    /// The scene with this name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|s| s.name() == name)
    }
    /// The canonical frame count (at 60 Hz).
    #[must_use]
    pub fn frames(self) -> u32 {
        match self {
            Scene::Chain => 300,
            Scene::Cloth => cloth::FRAMES,
            Scene::Pour => pour::FRAMES,
            Scene::SoftBlock => soft_block::FRAMES,
            Scene::Cradle => cradle::FRAMES,
        }
    }
}

/// The golden final hash of `scene` after `scene.frames()` frames with
/// `scalar`, if one is recorded.
///
/// Regenerate with `cargo run --release -- goldens` (it prints this table)
/// after an *intended* behaviour change, and say why in the commit message.
#[must_use]
pub fn golden(scene: Scene, scalar: ScalarKind) -> Option<u64> {
    // Recorded with `cargo run --release -- goldens --scalar f32` on main
    // e60d496 (collisions, Q16/Q32 and these scenes landed); checked equal
    // in a debug build. Fixed point has no goldens yet.
    match (scene, scalar) {
        (Scene::Chain, ScalarKind::F32) => Some(0x7c65_afc1_68a2_49e7),
        (Scene::Cloth, ScalarKind::F32) => Some(0x7335_88d6_708f_68a7),
        (Scene::Pour, ScalarKind::F32) => Some(0x4183_9a12_c97e_6766),
        (Scene::SoftBlock, ScalarKind::F32) => Some(0xa1d6_0d74_d093_54e7),
        (Scene::Cradle, ScalarKind::F32) => Some(0x543d_d68e_3de6_9d0e),
        _ => None,
    }
}

/// A read-only view of a scene's world between frames, for drawing and
/// reports (the world types differ in their capacities, so the harness sees
/// them through this object-safe trait).
pub trait SceneView<R: Real> {
    /// [`World::state_hash`].
    fn state_hash(&self) -> u64;
    /// [`World::last_stats`].
    fn last_stats(&self) -> StepStats;
    /// [`World::particle_count`].
    fn particle_count(&self) -> usize;
    /// [`World::constraint_count`].
    fn constraint_count(&self) -> usize;
    /// Calls `f(position, radius, inverse mass)` for every live particle in
    /// slot order.
    fn for_each_particle(&self, f: &mut dyn FnMut(Vec3<R>, R, R));
    /// Calls `f` for every constraint in solve order (its particles'
    /// positions through [`SceneView::position_at`]).
    fn for_each_constraint(&self, f: &mut dyn FnMut(&Constraint<R>));
    /// [`World::position_at`].
    fn position_at(&self, index: u32) -> Option<Vec3<R>>;
    /// Calls `f` for every static collider in slot order.
    fn for_each_collider(&self, f: &mut dyn FnMut(&Collider<R>));
    /// Calls `f(position, velocity, inverse mass)` for every live particle
    /// in slot order (the harness's soak computes energy from it).
    fn for_each_particle_state(&self, f: &mut dyn FnMut(Vec3<R>, Vec3<R>, R));
    /// [`World::config`].
    fn config(&self) -> WorldConfig<R>;
}

impl<R: Real, const P: usize, const C: usize, const K: usize, const S: usize> SceneView<R> for World<R, P, C, K, S> {
    fn state_hash(&self) -> u64 {
        World::state_hash(self)
    }
    fn last_stats(&self) -> StepStats {
        World::last_stats(self)
    }
    fn particle_count(&self) -> usize {
        World::particle_count(self)
    }
    fn constraint_count(&self) -> usize {
        World::constraint_count(self)
    }
    fn for_each_particle(&self, f: &mut dyn FnMut(Vec3<R>, R, R)) {
        for (h, x, r) in self.particles() {
            f(x, r, self.inv_mass(h).unwrap_or(R::ZERO));
        }
    }
    fn for_each_constraint(&self, f: &mut dyn FnMut(&Constraint<R>)) {
        for (_, c) in self.constraints() {
            f(c);
        }
    }
    fn position_at(&self, index: u32) -> Option<Vec3<R>> {
        World::position_at(self, index)
    }
    fn for_each_collider(&self, f: &mut dyn FnMut(&Collider<R>)) {
        for (_, c) in self.colliders() {
            f(c);
        }
    }
    fn for_each_particle_state(&self, f: &mut dyn FnMut(Vec3<R>, Vec3<R>, R)) {
        for (h, x, _) in self.particles() {
            f(x, self.velocity(h).unwrap_or(Vec3::ZERO), self.inv_mass(h).unwrap_or(R::ZERO));
        }
    }
    fn config(&self) -> WorldConfig<R> {
        *World::config(self)
    }
}

/// Receives a freshly built scene world, whatever its capacities (see
/// [`visit`]): lets tests and benches work on every scene's world without
/// naming its type.
pub trait SceneVisitor<R: Real> {
    /// What the visit returns.
    type Output;
    /// Called once with the scene's world, as built (frame 0).
    fn visit<const P: usize, const C: usize, const K: usize, const S: usize>(
        self,
        world: &mut World<R, P, C, K, S>,
    ) -> Self::Output;
}

/// Builds `scene` (on the stack) and hands it to `visitor`. The pour's
/// world is empty at this point (its balls are spawned frame by frame).
pub fn visit<R: Real, V: SceneVisitor<R>>(scene: Scene, visitor: V) -> Result<V::Output> {
    match scene {
        Scene::Chain => visit_chain(visitor),
        Scene::Cloth => visit_cloth(visitor),
        Scene::Pour => visit_pour(visitor),
        Scene::SoftBlock => visit_soft_block(visitor),
        Scene::Cradle => visit_cradle(visitor),
    }
}

#[inline(never)]
fn visit_chain<R: Real, V: SceneVisitor<R>>(visitor: V) -> Result<V::Output> {
    let mut w = ChainWorld::<R>::new(chain::config());
    chain::populate(&mut w)?;
    Ok(visitor.visit(&mut w))
}

#[inline(never)]
fn visit_cloth<R: Real, V: SceneVisitor<R>>(visitor: V) -> Result<V::Output> {
    let mut w = ClothWorld::<R>::new(cloth::config());
    cloth::populate(&mut w)?;
    Ok(visitor.visit(&mut w))
}

#[inline(never)]
fn visit_pour<R: Real, V: SceneVisitor<R>>(visitor: V) -> Result<V::Output> {
    let mut w = PourWorld::<R>::new(pour::config());
    pour::populate(&mut w)?;
    Ok(visitor.visit(&mut w))
}

#[inline(never)]
fn visit_soft_block<R: Real, V: SceneVisitor<R>>(visitor: V) -> Result<V::Output> {
    let mut w = SoftBlockWorld::<R>::new(soft_block::config());
    soft_block::populate(&mut w)?;
    Ok(visitor.visit(&mut w))
}

#[inline(never)]
fn visit_cradle<R: Real, V: SceneVisitor<R>>(visitor: V) -> Result<V::Output> {
    let mut w = CradleWorld::<R>::new(cradle::config());
    cradle::populate(&mut w)?;
    Ok(visitor.visit(&mut w))
}

/// Builds `scene` (on the stack), steps it `frames` times, calls
/// `on_frame(frame, state_hash)` after every frame (1-based), and returns
/// the final hash.
pub fn run<R: Real>(scene: Scene, frames: u32, on_frame: &mut dyn FnMut(u32, u64)) -> Result<u64> {
    run_view::<R>(scene, frames, &mut |f, w| {
        if f > 0 {
            on_frame(f, w.state_hash());
        }
    })
}

/// Like [`run`], but calls `on_frame(frame, world)` with a view of the world:
/// once before the first step (frame 0, the initial state), then after every
/// frame `1..=frames`. Returns the final hash.
pub fn run_view<R: Real>(scene: Scene, frames: u32, on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>)) -> Result<u64> {
    match scene {
        Scene::Chain => run_chain::<R>(frames, on_frame),
        Scene::Cloth => run_cloth::<R>(frames, on_frame),
        Scene::Pour => run_pour::<R>(frames, on_frame),
        Scene::SoftBlock => run_soft_block::<R>(frames, on_frame),
        Scene::Cradle => run_cradle::<R>(frames, on_frame),
    }
}

// One function per scene, not inlined, so that only the running scene's
// world occupies the stack.

#[inline(never)]
fn run_chain<R: Real>(frames: u32, on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>)) -> Result<u64> {
    let mut w = ChainWorld::<R>::new(chain::config());
    chain::populate(&mut w)?;
    drive(&mut w, frames, on_frame, |_, _| Ok(()))
}

#[inline(never)]
fn run_cloth<R: Real>(frames: u32, on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>)) -> Result<u64> {
    let mut w = ClothWorld::<R>::new(cloth::config());
    cloth::populate(&mut w)?;
    drive(&mut w, frames, on_frame, |_, _| Ok(()))
}

#[inline(never)]
fn run_pour<R: Real>(frames: u32, on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>)) -> Result<u64> {
    let mut w = PourWorld::<R>::new(pour::config());
    pour::populate(&mut w)?;
    drive(&mut w, frames, on_frame, pour::before_step)
}

#[inline(never)]
fn run_soft_block<R: Real>(frames: u32, on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>)) -> Result<u64> {
    let mut w = SoftBlockWorld::<R>::new(soft_block::config());
    soft_block::populate(&mut w)?;
    drive(&mut w, frames, on_frame, |_, _| Ok(()))
}

#[inline(never)]
fn run_cradle<R: Real>(frames: u32, on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>)) -> Result<u64> {
    let mut w = CradleWorld::<R>::new(cradle::config());
    cradle::populate(&mut w)?;
    drive(&mut w, frames, on_frame, |_, _| Ok(()))
}

/// Appends to a scene's local list (the lists are sized for the scene, so
/// this never fails in practice; it reports `CapacityFull` rather than panic).
fn push<T, const N: usize>(v: &mut heapless::Vec<T, N>, item: T) -> Result<()> {
    v.push(item).map_err(|_| crate::error::Error::CapacityFull)
}

/// Steps `w` `frames` times; `before_step(w, frame)` runs before the step of
/// frame `frame` (1-based), for scenes that add particles over time.
fn drive<R: Real, const P: usize, const C: usize, const K: usize, const S: usize>(
    w: &mut World<R, P, C, K, S>,
    frames: u32,
    on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>),
    mut before_step: impl FnMut(&mut World<R, P, C, K, S>, u32) -> Result<()>,
) -> Result<u64> {
    on_frame(0, w);
    for f in 1..=frames {
        before_step(w, f)?;
        w.step()?;
        on_frame(f, w);
    }
    Ok(w.state_hash())
}
