//! (b) A 32×32 cloth, 5 cm between neighbours, pinned at the two corners of
//! one edge, falls onto a sphere, drapes over it and onto the floor plane.
//!
//! Constraints, in solve order: structural distances (the grid edges), shear
//! distances (both diagonals of every cell), then isometric bending
//! [Bergou 2006] across every interior edge of the triangulation (each cell
//! split along its `(i, j)–(i+1, j+1)` diagonal). Particles have a 1 cm
//! radius so they rest on the sphere and the plane; self-collision is off.
//!
//! Stack: [`ClothWorld<f32>`] is the largest scene world, 501 784 bytes
//! (`core::mem::size_of::<ClothWorld<f32>>()`, printed by the harness's
//! `sizes` command). [`super::run`] builds it in place: measured, running
//! the cloth needs under 576 KiB of stack in a release build and under
//! 2 MiB in a debug build (where `World::new` moves its parts).

use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::{Error, Result};
use crate::handle::ParticleHandle;
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;
use heapless::Vec;

use super::push;

/// Particles along each side.
pub const N: usize = 32;
/// Frames of the canonical run (4 s at 60 Hz).
pub const FRAMES: u32 = 240;
/// Structural (grid-edge) distance constraints.
const STRUCTURAL: usize = 2 * N * (N - 1);
/// Shear distance constraints: both diagonals of every cell.
const SHEAR: usize = 2 * (N - 1) * (N - 1);
/// Bending constraints: one per interior edge of the triangulated grid
/// (the cell diagonals, and the grid edges not on the border).
const BENDING: usize = (N - 1) * (N - 1) + 2 * (N - 1) * (N - 2);
/// Every constraint of the cloth.
pub const CONSTRAINTS: usize = STRUCTURAL + SHEAR + BENDING;
/// Contacts per substep: each particle touches at most the sphere and the
/// floor.
pub const CONTACTS: usize = 2 * N * N;

/// One family of constraints over the grid, added colour by colour: for
/// each colour `(ci, cj)` (`cj` outer, each in `0..step`), every `(i, j)`
/// with `i = start.0 + ci, start.0 + ci + step.0, … < end.0` (`j` likewise,
/// the outer loop) gets a constraint on the particles `(i + di, j + dj)` of
/// `at` (the first two for a distance, all four for a bending).
struct Family {
    bending: bool,
    start: (u8, u8),
    end: (u8, u8),
    step: (u8, u8),
    at: [(i8, i8); 4],
}

/// The cloth's constraints in solve order. Each family is coloured by
/// `(i mod step.0, j mod step.1)`, with the step its stencil's extent, so
/// that the constraints of one colour share no particle.
const FAMILIES: [Family; 7] = {
    const fn distance(end: (u8, u8), step: (u8, u8), a: (i8, i8), b: (i8, i8)) -> Family {
        Family { bending: false, start: (0, 0), end, step, at: [a, b, (0, 0), (0, 0)] }
    }
    const fn bending(start: (u8, u8), step: (u8, u8), at: [(i8, i8); 4]) -> Family {
        Family { bending: true, start, end: (M, M), step, at }
    }
    // The grid's last index, and its side.
    const M: u8 = N as u8 - 1;
    const S: u8 = N as u8;
    [
        // Structural along x, by the parity of i; then along z, by the parity of j.
        distance((M, S), (2, 1), (0, 0), (1, 0)),
        distance((S, M), (1, 2), (0, 0), (0, 1)),
        // Shear: both diagonals of every cell, each family by the parity of i.
        distance((M, M), (2, 1), (0, 0), (1, 1)),
        distance((M, M), (2, 1), (1, 0), (0, 1)),
        // Bending across every interior edge. Cell (i, j) is split into the
        // triangles (i,j)(i+1,j)(i+1,j+1) and (i,j)(i+1,j+1)(i,j+1); a bending
        // constraint names the edge, then the opposite corner of each triangle.
        // The cell's diagonal, between its two triangles.
        bending((0, 0), (2, 2), [(0, 0), (1, 1), (1, 0), (0, 1)]),
        // Grid edge along x between the cells (i, j−1) and (i, j).
        bending((0, 1), (2, 3), [(0, 0), (1, 0), (1, 1), (0, -1)]),
        // Grid edge along z between the cells (i−1, j) and (i, j).
        bending((1, 0), (3, 2), [(0, 0), (0, 1), (1, 1), (-1, 0)]),
    ]
};

/// The cloth's world type: 1024 particles, 6727 constraints, 2048 contacts,
/// 2 colliders.
pub type ClothWorld<R> = World<R, { N * N }, CONSTRAINTS, CONTACTS, 2>;

/// The scene's world configuration.
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Fills the empty world `w` (made with [`config`]) with the scene.
pub fn populate<R: Real>(w: &mut ClothWorld<R>) -> Result<()> {
    // Floor at y = 0; a 30 cm sphere just behind the cloth's centre.
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::new(R::ZERO, R::ONE, R::ZERO), offset: R::ZERO }))?;
    w.add_collider(Collider::new(Shape::Sphere {
        center: Vec3::new(R::ZERO, R::from_ratio(3, 10), R::from_ratio(3, 20)),
        radius: R::from_ratio(3, 10),
    }))?;

    // The cloth lies flat at y = 0.8 m, centred on the y axis; particle
    // (i, j) sits at x = (i − 15.5)·5 cm, z = (j − 15.5)·5 cm. The corners
    // of the j = 0 edge are pinned.
    let spacing = R::from_ratio(1, 20);
    let half = R::from_ratio((N as i32 - 1) * 5, 200);
    let y = R::from_ratio(4, 5);
    let mut h: Vec<ParticleHandle, { N * N }> = Vec::new();
    for j in 0..N {
        for i in 0..N {
            let x = Vec3::new(spacing * R::from_int(i as i32) - half, y, spacing * R::from_int(j as i32) - half);
            let mut d = ParticleDesc::new(x).with_mass(R::from_ratio(1, 100)).with_radius(R::from_ratio(1, 100));
            if j == 0 && (i == 0 || i == N - 1) {
                d = d.fixed();
            }
            push(&mut h, w.add_particle(d)?)?;
        }
    }
    // Constraint order: Gauss-Seidel projects in insertion order, and when
    // consecutive constraints share a particle each one waits for the
    // previous one's result (sqrt, division): ~12 ns per projection. Added
    // colour by colour — edges of one family whose rows (or columns) have the
    // same parity never share a particle — consecutive projections are
    // independent and overlap: 4.6 ns (docs/BENCHMARKS.md). Still one fixed,
    // documented order, so determinism is unaffected.
    let bend = Stiffness::Pbd(R::from_ratio(1, 20));
    for f in &FAMILIES {
        let (start, end, step) = (f.start, f.end, f.step);
        for cj in 0..step.1 {
            for ci in 0..step.0 {
                let mut j = (start.1 + cj) as usize;
                while j < end.1 as usize {
                    let mut i = (start.0 + ci) as usize;
                    while i < end.0 as usize {
                        // (`start` keeps every `i + di` and `j + dj` in the grid.)
                        let at = |(di, dj): (i8, i8)| {
                            let k = j.wrapping_add_signed(dj as isize) * N + i.wrapping_add_signed(di as isize);
                            h.get(k).copied().ok_or(Error::InvalidHandle)
                        };
                        let (a, b) = (at(f.at[0])?, at(f.at[1])?);
                        if f.bending {
                            w.add_bending(a, b, at(f.at[2])?, at(f.at[3])?, bend)?;
                        } else {
                            w.add_distance(a, b, DistanceKind::Equal, Stiffness::RIGID)?;
                        }
                        i += step.0 as usize;
                    }
                    j += step.1 as usize;
                }
            }
        }
    }
    Ok(())
}
