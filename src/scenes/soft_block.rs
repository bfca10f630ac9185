//! (d) A soft block of 4×4×4 cubic cells (10 cm each, 5×5×5 = 125
//! particles) dropped on a plane, tilted so that a corner lands first.
//!
//! Every cube is split into five tetrahedra: a central one on four
//! alternate corners and one at each of the other four corners. The
//! decomposition alternates with the parity of the cell so that the face
//! diagonals of neighbouring cells coincide (every diagonal joins two
//! lattice points with even `i + j + k`), giving a conforming mesh of 320
//! tetrahedra and 540 edges. Each edge is a soft distance constraint
//! (k = 1/2), each tetrahedron a rigid volume constraint [PBD07 §4.4], so
//! the block squashes on impact but keeps its volume and springs back.
//!
//! Stack: [`SoftBlockWorld<f32>`] is 58 584 bytes
//! (`core::mem::size_of::<SoftBlockWorld<f32>>()`, printed by the harness's
//! `sizes` command).

use crate::collision::{Collider, Shape};
use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::Result;
use crate::handle::ParticleHandle;
use crate::math::{Quat, Vec3};
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;
use heapless::Vec;

use super::push;

/// Cells along each side.
pub const CELLS: usize = 4;
/// Particles along each side.
const SIDE: usize = CELLS + 1;
/// Particles in the block.
pub const PARTICLES: usize = SIDE * SIDE * SIDE;
/// Tetrahedra: five per cell.
pub const TETS: usize = 5 * CELLS * CELLS * CELLS;
/// Distinct tetrahedron edges: the 300 lattice edges and one diagonal on
/// each of the 240 cell faces.
pub const EDGES: usize = 3 * SIDE * SIDE * CELLS + 3 * CELLS * CELLS * SIDE;
/// Frames of the canonical run (4 s at 60 Hz).
pub const FRAMES: u32 = 240;

/// The soft block's world type: 125 particles, 860 constraints, 128 contacts,
/// 1 collider.
pub type SoftBlockWorld<R> = World<R, PARTICLES, { EDGES + TETS }, 128, 1>;

/// Corners of a cell, numbered `dx + 2 dy + 4 dz`. For a cell with even
/// `i + j + k`: the central tetrahedron on the even corners 0, 3, 5, 6, and
/// one at each odd corner with its three neighbours.
const TETS_EVEN: [[usize; 4]; 5] = [[0, 3, 5, 6], [1, 0, 3, 5], [2, 3, 0, 6], [4, 5, 6, 0], [7, 6, 5, 3]];
/// The same for a cell with odd `i + j + k`, with the roles of even and odd
/// corners swapped.
const TETS_ODD: [[usize; 4]; 5] = [[1, 2, 4, 7], [0, 1, 2, 4], [3, 2, 1, 7], [5, 4, 7, 1], [6, 7, 4, 2]];

/// The scene's world configuration.
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Fills the empty world `w` (made with [`config`]) with the scene.
pub fn populate<R: Real>(w: &mut SoftBlockWorld<R>) -> Result<()> {
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::new(R::ZERO, R::ONE, R::ZERO), offset: R::ZERO }))?;

    // The block's centre is 0.7 m up (its lowest corner 0.45 m); it is
    // turned 0.2 rad about z, then 0.1 rad about x, so that a corner lands
    // first and the block rocks onto its face.
    let cell = R::from_ratio(1, 10);
    let half = cell * R::from_int(CELLS as i32) * R::HALF;
    let centre = Vec3::new(R::ZERO, R::from_ratio(7, 10), R::ZERO);
    let turn = Quat::from_axis_angle(Vec3::new(R::ONE, R::ZERO, R::ZERO), R::from_ratio(1, 10)).normalize();
    let tilt = Quat::from_axis_angle(Vec3::new(R::ZERO, R::ZERO, R::ONE), R::from_ratio(1, 5)).normalize();
    let mut h: Vec<ParticleHandle, PARTICLES> = Vec::new();
    for k in 0..SIDE {
        for j in 0..SIDE {
            for i in 0..SIDE {
                let local = Vec3::new(
                    cell * R::from_int(i as i32) - half,
                    cell * R::from_int(j as i32) - half,
                    cell * R::from_int(k as i32) - half,
                );
                let x = centre + turn.mul_vec3(tilt.mul_vec3(local));
                let d = ParticleDesc::new(x).with_mass(R::from_ratio(1, 50)).with_radius(R::from_ratio(1, 50));
                push(&mut h, w.add_particle(d)?)?;
            }
        }
    }

    // The tetrahedra as lattice indices, cell by cell.
    let mut tets: Vec<[usize; 4], TETS> = Vec::new();
    for k in 0..CELLS {
        for j in 0..CELLS {
            for i in 0..CELLS {
                let corner = |c: usize| (i + (c & 1)) + SIDE * ((j + ((c >> 1) & 1)) + SIDE * (k + ((c >> 2) & 1)));
                let table = if (i + j + k) % 2 == 0 { &TETS_EVEN } else { &TETS_ODD };
                for t in table {
                    push(&mut tets, t.map(corner))?;
                }
            }
        }
    }
    // Edges: the six of each tetrahedron, first occurrence only (in
    // tetrahedron order), as (low, high) lattice indices.
    let mut edges: Vec<(usize, usize), EDGES> = Vec::new();
    for t in &tets {
        for (a, b) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
            let e = (t[a].min(t[b]), t[a].max(t[b]));
            if !edges.contains(&e) {
                push(&mut edges, e)?;
            }
        }
    }
    let soft = Stiffness::Pbd(R::HALF);
    for &(a, b) in &edges {
        w.add_distance(h[a], h[b], DistanceKind::Equal, soft)?;
    }
    for t in &tets {
        w.add_volume(h[t[0]], h[t[1]], h[t[2]], h[t[3]], Stiffness::RIGID)?;
    }
    Ok(())
}
