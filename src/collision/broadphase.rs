//! The particle broadphase: a uniform grid stored as a hashed cell list,
//! built by counting sort into fixed-capacity scratch (no allocation).
//!
//! Cell size `s = 2 r_max (1 + m)` with `m = 1/8` the margin of [`pair_reach`], so two
//! particles that can touch (`|p_i − p_j| < (r_i + r_j)(1 + m) ≤ s`) are in
//! the same or adjacent cells (integer cell coordinates differ by at most 1
//! per axis; the grid is slightly enlarged by 1/16 so that rounding of
//! `p / s` cannot break that). Cells are hashed into `P` buckets
//! [Teschner et al. 2003, *Optimized Spatial Hashing for Collision Detection
//! of Deformable Objects*]; a bucket collision only adds candidates that the
//! exact distance test rejects. Building is `O(n)`; a query visits the 27
//! neighbouring cells (deduplicated buckets), so with bounded density the
//! whole pass is `O(n)` (see `benches/broadphase.rs`).
//!
//! Order: particles are visited in slot order `i`; the candidates `j > i`
//! of each are sorted ascending, so pairs come out sorted by `(i, j)` with
//! `i < j`: one canonical order, independent of the grid and the hash.

use crate::math::Vec3;
use crate::particle::ALIVE;
use crate::real::Real;
use heapless::Vec;

/// The distance below which two particles of radii `ra`, `rb` get a
/// contact: `(ra + rb)(1 + m)` with the speculative margin `m = 1/8`, so a
/// pair pushed together by other corrections during the substep's
/// iterations is already in the contact list. (Only the contact *list* is
/// speculative: the projection corrects only actual overlap `< ra + rb`.)
#[inline]
#[must_use]
pub fn pair_reach<R: Real>(ra: R, rb: R) -> R {
    (ra + rb) * (R::ONE + R::from_ratio(1, 8))
}

/// Bits per cell coordinate: 2¹⁵ cells per axis (exact in Q16.16 too).
/// Coordinates are clamped to the range, which is monotone and 1-Lipschitz,
/// so far-away particles merely share cells: slower, never wrong.
const GRID_BITS: u32 = 15;
const GRID_MAX: i32 = (1 << GRID_BITS) - 1;

/// Scratch of the broadphase, capacity `P` (20 bytes per particle slot).
#[derive(Clone, Debug)]
pub(crate) struct Broadphase<const P: usize> {
    /// Packed cell coordinates of each slot (`u64::MAX`: not in the grid).
    cell: Vec<u64, P>,
    /// First entry of each bucket (after the counting sort).
    start: Vec<u32, P>,
    /// Slot indices grouped by bucket, ascending within a bucket.
    entries: Vec<u32, P>,
    /// Candidates of the particle being queried.
    cand: Vec<u32, P>,
}

impl<const P: usize> Broadphase<P> {
    pub(crate) const fn new() -> Self {
        Self { cell: Vec::new(), start: Vec::new(), entries: Vec::new(), cand: Vec::new() }
    }

    /// Calls `emit(i, j)` for every pair `i < j` of live particles with
    /// positive radii, not both of infinite mass, closer than
    /// `(r_i + r_j)(1 + m)`, in `(i, j)` order.
    pub(crate) fn pairs<R: Real>(
        &mut self,
        p: &[Vec3<R>],
        radius: &[R],
        w: &[R],
        flags: &[u8],
        mut emit: impl FnMut(usize, usize),
    ) {
        let n = p.len().min(P);
        self.cell.clear();
        self.start.clear();
        self.entries.clear();
        // Grid origin and cell size from the eligible particles.
        let mut lo = Vec3::splat(R::MAX);
        let mut r_max = R::ZERO;
        let mut any = false;
        for i in 0..n {
            if flags[i] & ALIVE != 0 && radius[i] > R::ZERO {
                lo = lo.min(p[i]);
                r_max = r_max.max(radius[i]);
                any = true;
            }
        }
        if !any || P == 0 {
            return;
        }
        // s = 2 r_max (1 + m) · 17/16 (slack against rounding of p/s).
        let size = pair_reach(r_max, r_max) * R::from_ratio(17, 16);
        if size <= R::TINY {
            return;
        }
        let inv = size.recip();
        // Count per bucket.
        for _ in 0..P {
            // `start` holds counts first; capacity P, so the push cannot fail.
            let _ = self.start.push(0);
        }
        for i in 0..n {
            let key = if flags[i] & ALIVE != 0 && radius[i] > R::ZERO {
                let d = (p[i] - lo) * inv;
                let c = [coord(d.x), coord(d.y), coord(d.z)];
                let b = bucket::<P>(c);
                self.start[b] += 1;
                pack(c)
            } else {
                u64::MAX
            };
            let _ = self.cell.push(key);
        }
        // Inclusive prefix sums: start[b] = end of bucket b.
        let mut acc = 0u32;
        for s in self.start.iter_mut() {
            acc += *s;
            *s = acc;
        }
        for _ in 0..acc {
            let _ = self.entries.push(0);
        }
        // Fill in reverse slot order, so that after the decrements start[b]
        // is the bucket's first entry and each bucket is ascending.
        for i in (0..n).rev() {
            let key = self.cell[i];
            if key != u64::MAX {
                let b = bucket::<P>(unpack(key));
                self.start[b] -= 1;
                self.entries[self.start[b] as usize] = i as u32;
            }
        }
        let total = acc;
        // Queries in slot order.
        for i in 0..n {
            let key = self.cell[i];
            if key == u64::MAX {
                continue;
            }
            let c = unpack(key);
            let mut buckets = [u32::MAX; 27];
            let mut nb = 0;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let q = [c[0] + dx, c[1] + dy, c[2] + dz];
                        if q.iter().all(|&v| (0..=GRID_MAX).contains(&v)) {
                            buckets[nb] = bucket::<P>(q) as u32;
                            nb += 1;
                        }
                    }
                }
            }
            let buckets = &mut buckets[..nb];
            buckets.sort_unstable();
            self.cand.clear();
            let (pi, ri, wi) = (p[i], radius[i], w[i]);
            let mut prev = u32::MAX;
            for &b in buckets.iter() {
                if b == prev {
                    continue;
                }
                prev = b;
                let b = b as usize;
                let end = if b + 1 < P { self.start[b + 1] } else { total };
                for e in self.start[b]..end {
                    let j = self.entries[e as usize] as usize;
                    if j <= i || (wi == R::ZERO && w[j] == R::ZERO) {
                        continue;
                    }
                    let reach = pair_reach(ri, radius[j]);
                    if (pi - p[j]).length_squared() < reach * reach {
                        // At most one entry per slot, so at most P candidates.
                        let _ = self.cand.push(j as u32);
                    }
                }
            }
            self.cand.sort_unstable();
            for &j in self.cand.iter() {
                emit(i, j as usize);
            }
        }
    }
}

/// `⌊u⌋` clamped to `[0, 2¹⁵ − 1]`, by binary decomposition with only
/// comparisons and exact subtractions (`u − 2^k` is exact when
/// `2^k ≤ u < 2^(k+1)`, Sterbenz), so it needs no float-to-int conversion
/// and works for fixed point.
#[inline]
fn coord<R: Real>(mut u: R) -> i32 {
    let mut c = 0;
    let mut k = GRID_BITS;
    while k > 0 {
        k -= 1;
        let pk = R::from_int(1 << k);
        if u >= pk {
            u -= pk;
            c |= 1 << k;
        }
    }
    c
}

#[inline]
fn pack(c: [i32; 3]) -> u64 {
    (c[0] as u64) | ((c[1] as u64) << 20) | ((c[2] as u64) << 40)
}

#[inline]
fn unpack(k: u64) -> [i32; 3] {
    let m = (1u64 << 20) - 1;
    [(k & m) as i32, ((k >> 20) & m) as i32, ((k >> 40) & m) as i32]
}

/// Bucket of a cell: the spatial hash of Teschner et al. 2003 modulo `P`.
#[inline]
fn bucket<const P: usize>(c: [i32; 3]) -> usize {
    let h = (c[0] as u32).wrapping_mul(73_856_093)
        ^ (c[1] as u32).wrapping_mul(19_349_663)
        ^ (c[2] as u32).wrapping_mul(83_492_791);
    (h as usize) % P
}
