//! Bench worlds built only through the public API, shared by `scenes.rs` and
//! `kernels.rs`. The chain copies the canonical chain scene (32 links, pinned
//! at the top, 8 substeps × 1 iteration); the cloth is a 32×32 sheet pinned
//! at two corners with no colliders, until the scenes module exposes its own
//! builders.
#![allow(dead_code)]

use smolpbd::{DistanceKind, ParticleDesc, Stiffness, Vec3, World, WorldConfig};

/// Links of the chain (as in the canonical scene).
pub const LINKS: usize = 32;
/// The cloth is `N × N` particles.
pub const N: usize = 32;
/// Capacity for structural + shear + bending constraints of the cloth:
/// `2·32·31 + 2·31·31 + 2·31·30 = 5766`.
pub const CLOTH_CONSTRAINTS: usize = 5766;

/// The chain world: `World<f32, 32, 31, 1, 1>` like `scenes::ChainWorld`.
pub type Chain = World<f32, LINKS, { LINKS - 1 }, 1, 1>;
/// The cloth world.
pub type Cloth = World<f32, { N * N }, CLOTH_CONSTRAINTS, 1, 1>;

/// The canonical chain, optionally with another solver config
/// (`substeps`, `iterations`).
pub fn chain(substeps: u32, iterations: u32) -> Box<Chain> {
    let config = WorldConfig { substeps, iterations, particle_collisions: false, ..WorldConfig::default() };
    let mut w = Box::new(Chain::try_new(config).unwrap());
    let top = Vec3::new(0.0, 4.0, 0.0);
    let step = Vec3::new(1.0, -1.0, 0.0).normalize() * 0.1;
    let mut prev = w.add_particle(ParticleDesc::new(top).fixed()).unwrap();
    for i in 1..LINKS {
        let p = w.add_particle(ParticleDesc::new(top + step * i as f32).with_mass(0.1)).unwrap();
        w.add_distance(prev, p, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        prev = p;
    }
    w
}

/// In which order the cloth's constraints are added (= solved).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Row by row: the four edges at (i, j), then those at (i, j + 1), ...
    /// Consecutive constraints share a particle, so each projection waits
    /// for the previous one (a chain of dependent sqrt and divisions).
    Natural,
    /// Greedy graph colouring: every constraint gets the lowest colour that
    /// none of its particles has yet, then they are added colour by colour
    /// (stable). Consecutive constraints touch disjoint particles, so the
    /// CPU can overlap them. Still Gauss-Seidel, in another fixed order.
    Coloured,
}

/// Stable reorder of `items` (particle index lists) by greedy colour.
pub fn colour_order<const K: usize>(items: Vec<[usize; K]>, particles: usize) -> Vec<[usize; K]> {
    // used[p] = bit set of the colours particle p already has.
    let mut used = vec![0u64; particles];
    let mut coloured: Vec<(u32, [usize; K])> = items
        .into_iter()
        .map(|idx| {
            let taken = idx.iter().fold(0u64, |m, &p| m | used[p]);
            let colour = (!taken).trailing_zeros();
            assert!(colour < 64, "more than 64 colours");
            for &p in &idx {
                used[p] |= 1 << colour;
            }
            (colour, idx)
        })
        .collect();
    coloured.sort_by_key(|&(c, _)| c);
    coloured.into_iter().map(|(_, idx)| idx).collect()
}

/// A 1 m × 1 m cloth of `N × N` particles (10 g each) lying in the plane
/// y = 2, pinned at the two corners of its first row. Structural and shear
/// distance constraints (rigid), and, with `bending`, isometric bending
/// across every interior structural edge (k = 0.1), added in `order`.
pub fn cloth(bending: bool, substeps: u32, iterations: u32, order: Order) -> Box<Cloth> {
    let config = WorldConfig { substeps, iterations, particle_collisions: false, ..WorldConfig::default() };
    let mut w = Box::new(Cloth::try_new(config).unwrap());
    let spacing = 1.0 / (N - 1) as f32;
    let mut h = Vec::with_capacity(N * N);
    for i in 0..N {
        for j in 0..N {
            let x = Vec3::new(j as f32 * spacing, 2.0, i as f32 * spacing);
            let d = ParticleDesc::new(x).with_mass(0.01);
            let d = if i == 0 && (j == 0 || j == N - 1) { d.fixed() } else { d };
            h.push(w.add_particle(d).unwrap());
        }
    }
    let at = |i: usize, j: usize| i * N + j;
    let mut edges = Vec::new();
    for i in 0..N {
        for j in 0..N {
            if j + 1 < N {
                edges.push([at(i, j), at(i, j + 1)]);
            }
            if i + 1 < N {
                edges.push([at(i, j), at(i + 1, j)]);
            }
            if i + 1 < N && j + 1 < N {
                edges.push([at(i, j), at(i + 1, j + 1)]);
                edges.push([at(i, j + 1), at(i + 1, j)]);
            }
        }
    }
    let mut bends = Vec::new();
    if bending {
        for i in 0..N {
            for j in 0..N {
                // Edge (i,j)-(i,j+1) between the triangles towards rows i+1 and i-1.
                if j + 1 < N && i >= 1 && i + 1 < N {
                    bends.push([at(i, j), at(i, j + 1), at(i + 1, j), at(i - 1, j)]);
                }
                // Edge (i,j)-(i+1,j) between the triangles towards columns j+1 and j-1.
                if i + 1 < N && j >= 1 && j + 1 < N {
                    bends.push([at(i, j), at(i + 1, j), at(i, j + 1), at(i, j - 1)]);
                }
            }
        }
    }
    if order == Order::Coloured {
        edges = colour_order(edges, N * N);
        bends = colour_order(bends, N * N);
    }
    for [a, b] in edges {
        w.add_distance(h[a], h[b], DistanceKind::Equal, Stiffness::RIGID).unwrap();
    }
    for [e0, e1, o0, o1] in bends {
        w.add_bending(h[e0], h[e1], h[o0], h[o1], Stiffness::Pbd(0.1)).unwrap();
    }
    w
}

/// Projections per frame: constraints × substeps × iterations.
pub fn constraint_iterations<const P: usize, const C: usize, const K: usize, const S: usize>(
    w: &World<f32, P, C, K, S>,
) -> u64 {
    let c = w.config();
    w.constraint_count() as u64 * u64::from(c.substeps) * u64::from(c.iterations)
}
