//! A cloth hanging from two corners, with long-range attachments
//! ([`crate::World::add_tethers`]): the cloth scene's cloth (5 cm between
//! neighbours, 10 g a particle; structural and shear distances, bending at
//! k = 0.05) at `n × n`, lying flat at y = 10 m with no floor, pinned at the two
//! corners of its `j = 0` edge, dropped, and left to hang.
//!
//! Not one of the canonical [`super::Scene`]s (no goldens, not in the target
//! matrix): at 64 × 64 with tethers its f32 world is 2.1 MB, more than the
//! firmware targets' RAM. The tests (`tests/tethers.rs`) and the benchmark
//! (`benches/tethers.rs`) build it. Particle `(i, j)` is slot `j·n + i`;
//! the structural distances come first, in the order of [`structural_edges`].

use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness, TetherLength};
use crate::error::{Error, Result};
use crate::handle::ParticleHandle;
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;

/// Particles along each side of the benchmark's cloth.
pub const N: usize = 64;

/// The constraints of an `n × n` cloth with tethers to its two pinned
/// corners: structural, shear and bending, and one tether per moving
/// particle to each corner.
#[must_use]
pub const fn constraints(n: usize) -> usize {
    2 * n * (n - 1) + 2 * (n - 1) * (n - 1) + (n - 1) * (n - 1) + 2 * (n - 1) * (n - 2) + 2 * (n * n - 2)
}

/// The world of the `N × N` cloth: no contacts, no collider.
pub type HangingWorld<R> = World<R, { N * N }, { constraints(N) }, 1, 1>;

/// The settings the figures of `README.md` use: 8 substeps × 1 iteration
/// and 1 % velocity damping per frame (so that the cloth settles within
/// 10 s), no particle collisions.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig {
        substeps: 8,
        iterations: 1,
        damping: R::from_ratio(1, 100),
        particle_collisions: false,
        ..WorldConfig::default()
    }
}

/// The structural edges of an `n × n` cloth as particle-slot pairs, in the
/// order [`populate`] adds them (row by row; along `i`, then along `j`).
pub fn structural_edges(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n * n).flat_map(move |k| {
        let (i, j) = (k % n, k / n);
        let along_i = (i + 1 < n).then_some((k, k + 1));
        let along_j = (j + 1 < n).then_some((k, k + n));
        along_i.into_iter().chain(along_j)
    })
}

/// Fills the empty world `w` with an `n × n` cloth (`n ≥ 2`, `n² ≤ P`) and,
/// with `tethers`, its tethers to the two pinned corners; returns the number
/// of tethers. [`Error::InvalidSize`] for a bad `n` or a world that is not
/// empty, [`Error::CapacityFull`] when the constraints do not fit.
pub fn populate<R: Real, const P: usize, const C: usize, const K: usize, const S: usize>(
    w: &mut World<R, P, C, K, S>,
    n: usize,
    tethers: Option<TetherLength>,
) -> Result<usize> {
    if n < 2 || n * n > P || w.particle_count() != 0 {
        return Err(Error::InvalidSize);
    }
    let s = R::from_ratio(1, 20);
    let mut h: heapless::Vec<ParticleHandle, P> = heapless::Vec::new();
    for k in 0..n * n {
        let (i, j) = (k % n, k / n);
        let x = Vec3::new(s * R::from_int(i as i32), R::from_int(10), s * R::from_int(j as i32));
        let mut d = ParticleDesc::new(x).with_mass(R::from_ratio(1, 100));
        if j == 0 && (i == 0 || i == n - 1) {
            d = d.fixed();
        }
        h.push(w.add_particle(d)?).map_err(|_| Error::CapacityFull)?;
    }
    let at = |i: usize, j: usize| h.get(j * n + i).copied().ok_or(Error::InvalidHandle);
    let stick = DistanceKind::Equal;
    for (a, b) in structural_edges(n) {
        w.add_distance(at(a % n, a / n)?, at(b % n, b / n)?, stick, Stiffness::RIGID)?;
    }
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            w.add_distance(at(i, j)?, at(i + 1, j + 1)?, stick, Stiffness::RIGID)?;
            w.add_distance(at(i + 1, j)?, at(i, j + 1)?, stick, Stiffness::RIGID)?;
        }
    }
    let bend = Stiffness::Pbd(R::from_ratio(1, 20));
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            // Cell (i, j) split along (i, j)–(i+1, j+1): bending across its
            // diagonal, and across the grid edges it shares with the cells
            // before it.
            w.add_bending(at(i, j)?, at(i + 1, j + 1)?, at(i + 1, j)?, at(i, j + 1)?, bend)?;
            if j > 0 {
                w.add_bending(at(i, j)?, at(i + 1, j)?, at(i + 1, j + 1)?, at(i, j - 1)?, bend)?;
            }
            if i > 0 {
                w.add_bending(at(i, j)?, at(i, j + 1)?, at(i + 1, j + 1)?, at(i - 1, j)?, bend)?;
            }
        }
    }
    match tethers {
        Some(length) => w.add_tethers(&[at(0, 0)?, at(n - 1, 0)?], length, Stiffness::RIGID),
        None => Ok(0),
    }
}
