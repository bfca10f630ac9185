//! The canonical scenes, built only through the public API.
//!
//! They are `no_std` like the rest of the crate, so the host harness, the
//! tests, the WASM module and the firmware run exactly the same scenes. Each
//! has a fixed frame count and a golden final hash per scalar.

mod chain;
pub mod rigid_capsule_chain;
pub mod rigid_cloth_bar;
pub mod rigid_door;
pub mod rigid_drop;
pub mod rigid_spin;

use crate::error::Result;
use crate::real::{Real, ScalarKind};
use crate::world::World;

pub use chain::{build as build_chain, ChainWorld, LINKS as CHAIN_LINKS};

/// A canonical scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scene {
    /// (a) A hanging chain of 32 particles pinned at one end, released at 45°.
    Chain,
}

impl Scene {
    /// Every scene, in harness order.
    pub const ALL: &'static [Scene] = &[Scene::Chain];

    /// Short name used by the harness and the firmware output.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scene::Chain => "chain",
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
        }
    }
}

/// The golden final hash of `scene` after `scene.frames()` frames with
/// `scalar`, if one is recorded.
///
/// Regenerate with `cargo run --release -- hashes` after an *intended*
/// behaviour change, and say why in the commit message.
#[must_use]
pub fn golden(scene: Scene, scalar: ScalarKind) -> Option<u64> {
    let _ = (scene, scalar);
    None
}

/// Builds `scene` (on the stack), steps it `frames` times, calls
/// `on_frame(frame, state_hash)` after every frame (1-based), and returns
/// the final hash.
pub fn run<R: Real>(scene: Scene, frames: u32, on_frame: &mut dyn FnMut(u32, u64)) -> Result<u64> {
    match scene {
        Scene::Chain => {
            let mut w = chain::build::<R>()?;
            drive(frames, on_frame, || {
                w.step()?;
                Ok(w.state_hash())
            })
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
    fn visit<const P: usize, const C: usize, const K: usize, const S: usize>(
        self,
        world: &mut World<R, P, C, K, S>,
    ) -> Self::Output;
}

/// Builds `scene` (on the stack) and hands it to `visitor`.
pub fn visit<R: Real, V: SceneVisitor<R>>(scene: Scene, visitor: V) -> Result<V::Output> {
    match scene {
        Scene::Chain => Ok(visitor.visit(&mut chain::build::<R>()?)),
    }
}

fn drive(frames: u32, on_frame: &mut dyn FnMut(u32, u64), mut step: impl FnMut() -> Result<u64>) -> Result<u64> {
    let mut h = 0;
    for f in 1..=frames {
        h = step()?;
        on_frame(f, h);
    }
    Ok(h)
}
