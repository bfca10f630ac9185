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

pub mod chain;
pub mod cloth;
pub mod cloth_hanging;
pub mod cradle;
pub mod ops;
pub mod pour;
pub mod rigid_bin;
pub mod rigid_capsule_chain;
pub mod rigid_cloth_bar;
pub mod rigid_cloth_box;
pub mod rigid_dominoes;
pub mod rigid_door;
pub mod rigid_drop;
pub mod rigid_pyramid;
pub mod rigid_pyramid_large;
pub mod rigid_spin;
pub mod rigid_stack;
pub mod soft_block;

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
    /// (f) A torque-free asymmetric box spun about its intermediate axis: it flips (Dzhanibekov).
    Spin,
    /// (g) 20 capsules on ball joints hanging from a static body.
    CapsuleChain,
    /// (h) A hinged door driven by a target-velocity motor, hitting its limit.
    Door,
    /// (i) A box and a sphere dropped on the ground plane, coming to rest.
    Drop,
    /// (j) A cloth pinned to a rigid bar that swings on a hinge.
    ClothBar,
    /// (k) Ten boxes stacked on the ground, standing.
    Stack,
    /// (l) A pyramid of 55 boxes (a base of 10), standing.
    Pyramid,
    /// (m) 200 spheres, boxes and capsules poured into a bin.
    Bin,
    /// (n) A row of 30 dominoes toppled by a sphere.
    Dominoes,
    /// (o) A cloth dropped on a box, which is then pushed.
    ClothBox,
    /// (p) A pyramid of 465 boxes (a base of 30), for benchmarking.
    PyramidLarge,
}

impl Scene {
    /// Every scene, in harness order.
    pub const ALL: &'static [Scene] = &[
        Scene::Chain,
        Scene::Cloth,
        Scene::Pour,
        Scene::SoftBlock,
        Scene::Cradle,
        Scene::Spin,
        Scene::CapsuleChain,
        Scene::Door,
        Scene::Drop,
        Scene::ClothBar,
        Scene::Stack,
        Scene::Pyramid,
        Scene::Bin,
        Scene::Dominoes,
        Scene::ClothBox,
        Scene::PyramidLarge,
    ];

    /// Short name used by the harness and the firmware output.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scene::Chain => "chain",
            Scene::Cloth => "cloth",
            Scene::Pour => "pour",
            Scene::SoftBlock => "soft_block",
            Scene::Cradle => "cradle",
            Scene::Spin => "spin",
            Scene::CapsuleChain => "capsule_chain",
            Scene::Door => "door",
            Scene::Drop => "drop",
            Scene::ClothBar => "cloth_bar",
            Scene::Stack => "stack",
            Scene::Pyramid => "pyramid",
            Scene::Bin => "bin",
            Scene::Dominoes => "dominoes",
            Scene::ClothBox => "cloth_box",
            Scene::PyramidLarge => "pyramid_large",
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
            Scene::Spin => rigid_spin::FRAMES,
            Scene::CapsuleChain => rigid_capsule_chain::FRAMES,
            Scene::Door => rigid_door::FRAMES,
            Scene::Drop => rigid_drop::FRAMES,
            Scene::ClothBar => rigid_cloth_bar::FRAMES,
            Scene::Stack => rigid_stack::FRAMES,
            Scene::Pyramid => rigid_pyramid::FRAMES,
            Scene::Bin => rigid_bin::FRAMES,
            Scene::Dominoes => rigid_dominoes::FRAMES,
            Scene::ClothBox => rigid_cloth_box::FRAMES,
            Scene::PyramidLarge => rigid_pyramid_large::FRAMES,
        }
    }
}

/// The golden final hash of `scene` after `scene.frames()` frames with
/// `scalar` (every scene has one for every scalar; `Option` so that a new
/// scene or scalar can land before its goldens are recorded).
///
/// Regenerate with `cargo run --release -- goldens` (it prints this table)
/// after an *intended* behaviour change, and say why in the commit message.
#[must_use]
pub fn golden(scene: Scene, scalar: ScalarKind) -> Option<u64> {
    // Recorded with `cargo run --release -- goldens --scalar f32|q16|q32`
    // (each checked equal in a debug build). f32: chain, pour, soft_block and
    // cradle as first recorded on main e60d496; cloth re-recorded because its
    // constraints are now inserted in colour order (a different Gauss-Seidel
    // order, 2× faster); the rigid scenes, Q16 and Q32 recorded for the first
    // time when the rigid scenes joined `Scene`, and re-recorded after the
    // body-contact static friction became a per-manifold criterion
    // (f24d333, 89d38a6). The contact scenes (stack … pyramid_large) were
    // recorded when they joined `Scene` (issue 4).
    match (scene, scalar) {
        (Scene::Chain, ScalarKind::F32) => Some(0xf863f4be73bccd43),
        (Scene::Cloth, ScalarKind::F32) => Some(0x3fe7d16cedaccd8f),
        (Scene::Pour, ScalarKind::F32) => Some(0x44be1eab32457f3a),
        (Scene::SoftBlock, ScalarKind::F32) => Some(0x239dd16586f99dd3),
        (Scene::Cradle, ScalarKind::F32) => Some(0x82341e70565d83fa),
        (Scene::Spin, ScalarKind::F32) => Some(0x29b42a59449aa606),
        (Scene::CapsuleChain, ScalarKind::F32) => Some(0xce7eb43bde943f00),
        (Scene::Door, ScalarKind::F32) => Some(0x428cc8532af0770f),
        (Scene::Drop, ScalarKind::F32) => Some(0xf1fa92d6bef09ef6),
        (Scene::ClothBar, ScalarKind::F32) => Some(0xfd2416655b131240),
        (Scene::Chain, ScalarKind::Q16_16) => Some(0xa23deba31f4d2981),
        (Scene::Cloth, ScalarKind::Q16_16) => Some(0x8b6722bcf18000ba),
        (Scene::Pour, ScalarKind::Q16_16) => Some(0x38d85d1cd5783ff2),
        (Scene::SoftBlock, ScalarKind::Q16_16) => Some(0xa972242138cd72ee),
        (Scene::Cradle, ScalarKind::Q16_16) => Some(0x19eb3843ca71bb9a),
        (Scene::Spin, ScalarKind::Q16_16) => Some(0x7f3bce8d0bead412),
        (Scene::CapsuleChain, ScalarKind::Q16_16) => Some(0xd9eace7dcc77cd46),
        (Scene::Door, ScalarKind::Q16_16) => Some(0x6002de2bbbf6a69c),
        (Scene::Drop, ScalarKind::Q16_16) => Some(0x216732355698d122),
        (Scene::ClothBar, ScalarKind::Q16_16) => Some(0xb5ec022c9692f718),
        (Scene::Chain, ScalarKind::Q32_32) => Some(0x087a6a49273e5ac6),
        (Scene::Cloth, ScalarKind::Q32_32) => Some(0xb0520d63e28d1a6e),
        (Scene::Pour, ScalarKind::Q32_32) => Some(0x86d1ed92284991f1),
        (Scene::SoftBlock, ScalarKind::Q32_32) => Some(0xca483517f758b807),
        (Scene::Cradle, ScalarKind::Q32_32) => Some(0xae2217828f644232),
        (Scene::Spin, ScalarKind::Q32_32) => Some(0xb2c142e65a6f0362),
        (Scene::CapsuleChain, ScalarKind::Q32_32) => Some(0xf727c718c9509b24),
        (Scene::Door, ScalarKind::Q32_32) => Some(0xa4a7f477bc8e58de),
        (Scene::Drop, ScalarKind::Q32_32) => Some(0x45705da579375b4e),
        (Scene::ClothBar, ScalarKind::Q32_32) => Some(0x62579d137d4ebe81),
        (Scene::Stack, ScalarKind::F32) => Some(0x94a768b57453ccb7),
        (Scene::Pyramid, ScalarKind::F32) => Some(0x5bcaaac56c99e424),
        (Scene::Bin, ScalarKind::F32) => Some(0xb9f114d66bb5c84c),
        (Scene::Dominoes, ScalarKind::F32) => Some(0xa13ce150802ce91a),
        (Scene::ClothBox, ScalarKind::F32) => Some(0xe11ca501375dd518),
        (Scene::PyramidLarge, ScalarKind::F32) => Some(0xd2dedc3120d9b918),
        (Scene::Stack, ScalarKind::Q16_16) => Some(0xd8039a148672b084),
        (Scene::Pyramid, ScalarKind::Q16_16) => Some(0x79370eaa39bfae26),
        (Scene::Bin, ScalarKind::Q16_16) => Some(0x952254c86a7a6516),
        (Scene::Dominoes, ScalarKind::Q16_16) => Some(0xc74a4df90faae14d),
        (Scene::ClothBox, ScalarKind::Q16_16) => Some(0x44574a3ab6b86a50),
        (Scene::PyramidLarge, ScalarKind::Q16_16) => Some(0xde45d8fdad9d76c6),
        (Scene::Stack, ScalarKind::Q32_32) => Some(0x3d90bb44503804cd),
        (Scene::Pyramid, ScalarKind::Q32_32) => Some(0x7c35a2109320ffc6),
        (Scene::Bin, ScalarKind::Q32_32) => Some(0x07a19802dfb425c3),
        (Scene::Dominoes, ScalarKind::Q32_32) => Some(0xea49de00923d591d),
        (Scene::ClothBox, ScalarKind::Q32_32) => Some(0x6964ff7af42b4965),
        (Scene::PyramidLarge, ScalarKind::Q32_32) => Some(0x6e0c41f0e54ba485),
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
    /// Live rigid bodies.
    fn body_count(&self) -> usize;
    /// Joints stored.
    fn joint_count(&self) -> usize;
    /// Every live body: position, orientation, collision shape.
    fn for_each_body(&self, f: &mut dyn FnMut(Vec3<R>, crate::math::Quat<R>, Option<crate::body::BodyShape<R>>));
    /// Calls `f` with the state of every live body in slot order (the
    /// harness's soak computes the bodies' energy from it).
    fn for_each_body_state(&self, f: &mut dyn FnMut(&BodyState<R>));
}

/// A body's motion as [`SceneView::for_each_body_state`] reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState<R> {
    /// Centre of mass, m.
    pub position: Vec3<R>,
    /// Linear velocity, m/s.
    pub velocity: Vec3<R>,
    /// Angular velocity, rad/s, world axes.
    pub angular_velocity: Vec3<R>,
    /// Angular momentum about the centre of mass, kg·m²/s, world axes.
    pub angular_momentum: Vec3<R>,
    /// Inverse mass, 1/kg (0: static or kinematic).
    pub inv_mass: R,
}

impl<
        R: Real,
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    > SceneView<R> for World<R, P, C, K, S, B, J, BK>
{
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
        if P > 0 {
            let ps = &self.particles;
            each_particle(&ps.x, &ps.radius, &ps.w, &ps.flags, f);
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
        if P > 0 {
            let ps = &self.particles;
            each_particle(&ps.x, &ps.v, &ps.w, &ps.flags, f);
        }
    }
    fn config(&self) -> WorldConfig<R> {
        *World::config(self)
    }
    fn body_count(&self) -> usize {
        World::body_count(self)
    }
    fn joint_count(&self) -> usize {
        World::joint_count(self)
    }
    fn for_each_body(&self, f: &mut dyn FnMut(Vec3<R>, crate::math::Quat<R>, Option<crate::body::BodyShape<R>>)) {
        if B > 0 {
            let b = &self.bodies;
            each_body(&b.x, &b.q, &b.shape, &b.flags, f);
        }
    }
    fn for_each_body_state(&self, f: &mut dyn FnMut(&BodyState<R>)) {
        if B > 0 {
            let b = &self.bodies;
            each_body_state(&b.x, &b.v, &b.omega, &b.q, &b.inv_inertia, &b.inv_mass, &b.flags, f);
        }
    }
}

// The per-world methods of `SceneView` above only borrow the arrays (and
// return at once for a world without particles or bodies); the loops are
// these functions, compiled once per scalar instead of once per world type
// (a world type's vtable holds every method, used or not).

/// `f(x[i], a[i], w[i])` for every live particle `i`, in slot order.
#[inline(never)]
fn each_particle<R: Real, T: Copy>(x: &[Vec3<R>], a: &[T], w: &[R], flags: &[u8], f: &mut dyn FnMut(Vec3<R>, T, R)) {
    for (((&x, &a), &w), &flags) in x.iter().zip(a).zip(w).zip(flags) {
        if flags & crate::particle::ALIVE != 0 {
            f(x, a, w);
        }
    }
}

/// `f(x[i], q[i], shape[i])` for every live body `i`, in slot order.
#[inline(never)]
fn each_body<R: Real>(
    x: &[Vec3<R>],
    q: &[crate::math::Quat<R>],
    shape: &[Option<crate::body::BodyShape<R>>],
    flags: &[u8],
    f: &mut dyn FnMut(Vec3<R>, crate::math::Quat<R>, Option<crate::body::BodyShape<R>>),
) {
    for (((&x, &q), &shape), &flags) in x.iter().zip(q).zip(shape).zip(flags) {
        if flags & crate::body::ALIVE != 0 {
            f(x, q, shape);
        }
    }
}

/// The [`BodyState`] of every live body, in slot order.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn each_body_state<R: Real>(
    x: &[Vec3<R>],
    v: &[Vec3<R>],
    omega: &[Vec3<R>],
    q: &[crate::math::Quat<R>],
    inv_inertia: &[Vec3<R>],
    inv_mass: &[R],
    flags: &[u8],
    f: &mut dyn FnMut(&BodyState<R>),
) {
    let rows = x.iter().zip(v).zip(omega).zip(q).zip(inv_inertia).zip(inv_mass).zip(flags);
    for ((((((&position, &velocity), &omega), &q), &inv_inertia), &inv_mass), &flags) in rows {
        if flags & crate::body::ALIVE != 0 {
            f(&BodyState {
                position,
                velocity,
                angular_velocity: omega,
                angular_momentum: crate::body::api::angular_momentum(q, omega, inv_inertia),
                inv_mass,
            });
        }
    }
}

/// Receives a freshly built scene world, whatever its capacities (see
/// [`visit`]): lets tests and benches work on every scene's world without
/// naming its type.
pub trait SceneVisitor<R: Real> {
    /// What the visit returns.
    type Output;
    /// Called once with the scene's world, as built (frame 0).
    fn visit<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    >(
        self,
        world: &mut World<R, P, C, K, S, B, J, BK>,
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
        Scene::Spin => visit_rigid(visitor, rigid_spin::config(), |w: &mut rigid_spin::SpinWorld<R>| {
            rigid_spin::populate(w).map(|_| ())
        }),
        Scene::CapsuleChain => {
            visit_rigid(visitor, rigid_capsule_chain::config(), |w: &mut rigid_capsule_chain::CapsuleChainWorld<R>| {
                rigid_capsule_chain::populate(w).map(|_| ())
            })
        }
        Scene::Door => visit_rigid(visitor, rigid_door::config(), |w: &mut rigid_door::DoorWorld<R>| {
            rigid_door::populate(w).map(|_| ())
        }),
        Scene::Drop => visit_rigid(visitor, rigid_drop::config(), |w: &mut rigid_drop::DropWorld<R>| {
            rigid_drop::populate(w).map(|_| ())
        }),
        Scene::ClothBar => {
            visit_rigid(visitor, rigid_cloth_bar::config(), |w: &mut rigid_cloth_bar::ClothBarWorld<R>| {
                rigid_cloth_bar::populate(w).map(|_| ())
            })
        }
        Scene::Stack => {
            visit_rigid(visitor, rigid_stack::config(), |w: &mut rigid_stack::StackWorld<R>| rigid_stack::populate(w))
        }
        Scene::Pyramid => visit_rigid(visitor, rigid_pyramid::config(), |w: &mut rigid_pyramid::PyramidWorld<R>| {
            rigid_pyramid::populate(w)
        }),
        Scene::Bin => {
            visit_rigid(visitor, rigid_bin::config(), |w: &mut rigid_bin::BinWorld<R>| rigid_bin::populate(w))
        }
        Scene::Dominoes => {
            visit_rigid(visitor, rigid_dominoes::config(), |w: &mut rigid_dominoes::DominoesWorld<R>| {
                rigid_dominoes::populate(w)
            })
        }
        Scene::ClothBox => {
            visit_rigid(visitor, rigid_cloth_box::config(), |w: &mut rigid_cloth_box::ClothBoxWorld<R>| {
                rigid_cloth_box::populate(w)
            })
        }
        Scene::PyramidLarge => {
            visit_rigid(visitor, rigid_pyramid_large::config(), |w: &mut rigid_pyramid_large::PyramidLargeWorld<R>| {
                rigid_pyramid_large::populate(w)
            })
        }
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
        Scene::Spin => run_rigid(frames, on_frame, rigid_spin::config(), |w: &mut rigid_spin::SpinWorld<R>| {
            rigid_spin::populate(w).map(|_| ())
        }),
        Scene::CapsuleChain => run_rigid(
            frames,
            on_frame,
            rigid_capsule_chain::config(),
            |w: &mut rigid_capsule_chain::CapsuleChainWorld<R>| rigid_capsule_chain::populate(w).map(|_| ()),
        ),
        Scene::Door => run_rigid(frames, on_frame, rigid_door::config(), |w: &mut rigid_door::DoorWorld<R>| {
            rigid_door::populate(w).map(|_| ())
        }),
        Scene::Drop => run_rigid(frames, on_frame, rigid_drop::config(), |w: &mut rigid_drop::DropWorld<R>| {
            rigid_drop::populate(w).map(|_| ())
        }),
        Scene::ClothBar => {
            run_rigid(frames, on_frame, rigid_cloth_bar::config(), |w: &mut rigid_cloth_bar::ClothBarWorld<R>| {
                rigid_cloth_bar::populate(w).map(|_| ())
            })
        }
        Scene::Stack => run_rigid(frames, on_frame, rigid_stack::config(), |w: &mut rigid_stack::StackWorld<R>| {
            rigid_stack::populate(w)
        }),
        Scene::Pyramid => {
            run_rigid(frames, on_frame, rigid_pyramid::config(), |w: &mut rigid_pyramid::PyramidWorld<R>| {
                rigid_pyramid::populate(w)
            })
        }
        Scene::Bin => {
            run_rigid(frames, on_frame, rigid_bin::config(), |w: &mut rigid_bin::BinWorld<R>| rigid_bin::populate(w))
        }
        Scene::Dominoes => {
            run_rigid(frames, on_frame, rigid_dominoes::config(), |w: &mut rigid_dominoes::DominoesWorld<R>| {
                rigid_dominoes::populate(w)
            })
        }
        Scene::ClothBox => run_rigid_with(
            frames,
            on_frame,
            rigid_cloth_box::config(),
            rigid_cloth_box::populate,
            rigid_cloth_box::before_step,
        ),
        Scene::PyramidLarge => run_rigid(
            frames,
            on_frame,
            rigid_pyramid_large::config(),
            |w: &mut rigid_pyramid_large::PyramidLargeWorld<R>| rigid_pyramid_large::populate(w),
        ),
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
/// Builds a rigid scene's world in place and visits it.
#[inline(never)]
fn visit_rigid<
    R: Real,
    V: SceneVisitor<R>,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    visitor: V,
    config: crate::config::WorldConfig<R>,
    populate: impl FnOnce(&mut World<R, P, C, K, S, B, J, BK>) -> Result<()>,
) -> Result<V::Output> {
    let mut w = World::<R, P, C, K, S, B, J, BK>::new(config);
    populate(&mut w)?;
    Ok(visitor.visit(&mut w))
}

/// Builds a rigid scene's world in place and drives it.
#[inline(never)]
fn run_rigid<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    frames: u32,
    on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>),
    config: crate::config::WorldConfig<R>,
    populate: impl FnOnce(&mut World<R, P, C, K, S, B, J, BK>) -> Result<()>,
) -> Result<u64> {
    let mut w = World::<R, P, C, K, S, B, J, BK>::new(config);
    populate(&mut w)?;
    drive(&mut w, frames, on_frame, |_, _| Ok(()))
}

/// Builds a rigid scene's world in place and drives it with a per-frame
/// input `before_step(world, frame)` (see [`drive`]).
#[inline(never)]
fn run_rigid_with<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    frames: u32,
    on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>),
    config: crate::config::WorldConfig<R>,
    populate: impl FnOnce(&mut World<R, P, C, K, S, B, J, BK>) -> Result<()>,
    before_step: impl FnMut(&mut World<R, P, C, K, S, B, J, BK>, u32) -> Result<()>,
) -> Result<u64> {
    let mut w = World::<R, P, C, K, S, B, J, BK>::new(config);
    populate(&mut w)?;
    drive(&mut w, frames, on_frame, before_step)
}

fn push<T, const N: usize>(v: &mut heapless::Vec<T, N>, item: T) -> Result<()> {
    v.push(item).map_err(|_| crate::error::Error::CapacityFull)
}

/// Steps `w` `frames` times; `before_step(w, frame)` runs before the step of
/// frame `frame` (1-based), for scenes that add particles over time.
fn drive<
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
    frames: u32,
    on_frame: &mut dyn FnMut(u32, &dyn SceneView<R>),
    mut before_step: impl FnMut(&mut World<R, P, C, K, S, B, J, BK>, u32) -> Result<()>,
) -> Result<u64> {
    on_frame(0, w);
    for f in 1..=frames {
        before_step(w, f)?;
        w.step()?;
        on_frame(f, w);
    }
    Ok(w.state_hash())
}
