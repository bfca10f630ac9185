//! (p) `pyramid_large`: the pyramid of [`super::rigid_pyramid`] with a base
//! of 30 (465 boxes), the benchmark scene (`benches/contacts.rs`). 120
//! frames (2 s) keep its goldens and the debug-build tests cheap.
//!
//! Stack: the world is large (465 bodies and 8192 body contacts: about
//! 0.8 MiB for `f32`, 1.5 MiB for `Q32`, `size_of`), built in place by
//! [`super::run`]: it fits a default 2 MiB thread stack (the core tests
//! run it there); the harness runs the scenes on a 64 MiB thread.
//!
//! Cost: ~60 ms per frame in a release build and ~150 ms (f32) / ~220 ms
//! (Q32) in a debug build (opt-level 1) on the shared 2-core machine at load
//! ~8, so a debug golden check of this scene takes ~20–30 s per scalar (the
//! debug `harness/tests/scenes.rs` ran in 133 s for all scenes). Rule: keep
//! [`FRAMES`] at 120 or less; a longer run belongs in the benches.

use crate::config::WorldConfig;
use crate::error::Result;
use crate::real::Real;
use crate::world::World;

/// Boxes along the base.
pub const BASE: usize = 30;
/// Boxes in all: `BASE (BASE + 1) / 2`.
pub const BOXES: usize = BASE * (BASE + 1) / 2;
/// Frames (2 s at 60 Hz).
pub const FRAMES: u32 = 120;
/// Body contacts per substep: by the count of [`super::rigid_pyramid::CONTACTS`],
/// 4 · 30 with the ground, 4 · 2 · 435 resting pairs and 4 · 435 side
/// pairs: 5340 at most; 8192 leaves margin.
pub const CONTACTS: usize = 8192;

/// The large pyramid's world: 465 bodies, the ground, 8192 body contacts.
pub type PyramidLargeWorld<R> = World<R, 1, 1, 1, 1, BOXES, 0, CONTACTS>;

/// Default gravity, 16 substeps, 1 iteration (as the small pyramid).
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    super::rigid_pyramid::config()
}

/// Builds the scene.
pub fn populate<R: Real>(w: &mut PyramidLargeWorld<R>) -> Result<()> {
    super::rigid_pyramid::build(w, BASE)
}
