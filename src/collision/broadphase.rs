//! The particle broadphase: a uniform grid stored as a hashed cell list,
//! built by counting sort into fixed-capacity scratch (no allocation).
//!
//! Cell size `s = 2 r_max (1 + m)` with `m = 1/8` the margin of
//! [`pair_reach`], so two particles that can touch
//! (`|p_i − p_j| < (r_i + r_j)(1 + m) ≤ s`) are in the same or adjacent
//! cells (integer cell coordinates differ by at most 1 per axis; the cell is
//! enlarged by 1/16 so that rounding of `p / s` cannot break that). Cells
//! are hashed into a power-of-two table of at most `P` buckets [Teschner et
//! al. 2003, *Optimized Spatial Hashing for Collision Detection of
//! Deformable Objects*]; a bucket shared by several cells costs a few extra
//! cell-key comparisons, never a wrong or duplicate pair. Building is
//! `O(n)`; a query visits the 27 neighbouring cells, so with bounded density
//! the whole pass is `O(n)` (see `benches/broadphase.rs`).
//! The cell size follows the *largest* radius: a few very large particles
//! among many small ones put many small ones in each cell and the cost
//! grows toward `O(n²)` (correct, just slower); a multi-level grid would fix
//! that and is not implemented.
//!
//! Order: particles are visited in slot order `i`; the candidates `j > i`
//! of each are sorted ascending, so pairs come out sorted by `(i, j)` with
//! `i < j`: one canonical order, independent of the grid and the hash.

use crate::math::Vec3;
use crate::particle::ALIVE;
use crate::real::Real;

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

crate::store::soa! {
    /// Scratch of the broadphase, capacity `P` (20 bytes per particle slot).
    struct Broadphase / BroadphaseStore<> {
        /// Packed cell coordinates of each slot (`u64::MAX`: not in the grid).
        cell: u64,
        /// First entry of each bucket (after the counting sort).
        start: u32,
        /// Slot indices grouped by bucket, ascending within a bucket.
        entries: u32,
        /// Candidates of the particle being queried.
        cand: u32,
    }
    extra {}
}

impl Broadphase<'_, crate::store::Grow> {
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
        // `P`: the capacity (every array has it).
        let cap = self.cell.capacity();
        let n = p.len().min(cap);
        self.cell.clear();
        self.start.clear();
        self.entries.clear();
        // Grid origin, extent and cell size from the eligible particles.
        let mut lo = Vec3::splat(R::MAX);
        let mut hi = Vec3::splat(-R::MAX);
        let mut r_max = R::ZERO;
        let mut any = false;
        // Zipped slices and `get` throughout: the slot indices are in range
        // by construction, and this keeps the optimiser from having to prove
        // it (no bounds-check panic path, panic-never/README.md).
        let eligible = |f: u8, r: R| f & ALIVE != 0 && r > R::ZERO;
        for ((&pi, &ri), &fi) in p.iter().zip(radius).zip(flags).take(n) {
            if eligible(fi, ri) {
                lo = lo.min(pi);
                hi = hi.max(pi);
                r_max = r_max.max(ri);
                any = true;
            }
        }
        if !any || cap == 0 {
            return;
        }
        // s = 2 r_max (1 + m) · 17/16 (slack against rounding of p/s).
        let size = pair_reach(r_max, r_max) * R::from_ratio(17, 16);
        if size <= R::TINY {
            return;
        }
        let inv = size.recip();
        // Bits the cell coordinates need: the smallest k with 2^k > extent/s + 2
        // (at most GRID_BITS); `coord` then runs k steps instead of 15.
        let ext = (hi - lo) * inv;
        let u_max = ext.x.max(ext.y).max(ext.z) + R::TWO;
        let mut bits = 1;
        while bits < GRID_BITS && u_max >= R::from_int(1 << bits) {
            bits += 1;
        }
        // Table size: the largest power of two ≤ P (load factor 1–2), so the
        // bucket is a mask, not a division.
        let table = 1usize << (usize::BITS - 1 - cap.leading_zeros());
        let mask = table - 1;
        // Count per bucket (`start` holds counts first; capacity P ≥ table,
        // so the pushes cannot fail).
        for _ in 0..table {
            let _ = self.start.push(0);
        }
        for ((&pi, &ri), &fi) in p.iter().zip(radius).zip(flags).take(n) {
            let key = if eligible(fi, ri) {
                // Coordinates start at 1, so every neighbour is ≥ 0.
                let d = (pi - lo) * inv + Vec3::ONE;
                let c = [coord(d.x, bits), coord(d.y, bits), coord(d.z, bits)];
                if let Some(s) = self.start.get_mut(bucket(c, mask)) {
                    *s += 1;
                }
                pack(c)
            } else {
                u64::MAX
            };
            let _ = self.cell.push(key);
        }
        // Inclusive prefix sums: start[b] = end of bucket b.
        let mut total = 0u32;
        for s in self.start.iter_mut() {
            total += *s;
            *s = total;
        }
        for _ in 0..total {
            let _ = self.entries.push(0);
        }
        // Fill in reverse slot order, so that after the decrements start[b]
        // is the bucket's first entry and each bucket is ascending.
        for (i, &key) in self.cell.iter().enumerate().rev() {
            if key != u64::MAX {
                if let Some(s) = self.start.get_mut(bucket(unpack(key), mask)) {
                    *s -= 1;
                    if let Some(e) = self.entries.get_mut(*s as usize) {
                        *e = i as u32;
                    }
                }
            }
        }
        // Queries in slot order over the 27 neighbouring cells. A bucket
        // shared by two cells (hash collision) may be scanned twice; the
        // cell-key test keeps every candidate to its own cell, so it is
        // found once.
        let (cells, start, entries) = (&self.cell[..], &self.start[..], &self.entries[..]);
        for (i, (((&key, &pi), &ri), &wi)) in cells.iter().zip(p).zip(radius).zip(w).enumerate() {
            if key == u64::MAX {
                continue;
            }
            let c = unpack(key);
            self.cand.clear();
            let axis = |v: i32, k: u32| [hash_axis(v - 1, k), hash_axis(v, k), hash_axis(v + 1, k)];
            let (hx, hy, hz) = (axis(c[0], 0), axis(c[1], 1), axis(c[2], 2));
            // Key of the neighbour (−1, −1, −1); the others are offsets.
            let corner = key - (1 | (1 << FIELD) | (1 << (2 * FIELD)));
            for (zi, &z) in hz.iter().enumerate() {
                for (yi, &y) in hy.iter().enumerate() {
                    let row = corner + ((yi as u64) << FIELD) + ((zi as u64) << (2 * FIELD));
                    for (xi, &x) in hx.iter().enumerate() {
                        let qkey = row + xi as u64;
                        let b = ((x ^ y ^ z) as usize) & mask;
                        let first = start.get(b).copied().unwrap_or(total);
                        let end = if b < mask { start.get(b + 1).copied().unwrap_or(total) } else { total };
                        let bucket = entries.get(first as usize..end as usize).unwrap_or(&[]);
                        for &j in bucket {
                            let j = j as usize;
                            let (Some(&cj), Some(&wj), Some(&rj), Some(&pj)) =
                                (cells.get(j), w.get(j), radius.get(j), p.get(j))
                            else {
                                continue;
                            };
                            if j <= i || cj != qkey || (wi == R::ZERO && wj == R::ZERO) {
                                continue;
                            }
                            let reach = pair_reach(ri, rj);
                            if (pi - pj).length_squared() < reach * reach {
                                // Each slot is in one cell, so at most P candidates.
                                let _ = self.cand.push(j as u32);
                            }
                        }
                    }
                }
            }
            insertion_sort(&mut self.cand);
            for &j in self.cand.iter() {
                emit(i, j as usize);
            }
        }
    }
}

/// Ascending sort of the candidates of one particle. `sort_unstable` keeps
/// a panic path (its order-violation check) that the optimiser cannot
/// remove; insertion sort has none, is deterministic, and the candidate
/// lists are short (the neighbours of one particle).
#[inline]
fn insertion_sort(v: &mut [u32]) {
    for k in 1..v.len() {
        // Sink v[k] into the sorted prefix v[..k] by swapping the last pair
        // of v[..j] (slice patterns: no index, so no bounds check).
        let mut j = k + 1;
        while let Some([a, b]) = v.get_mut(..j).and_then(|s| s.last_chunk_mut::<2>()) {
            if *a <= *b {
                break;
            }
            core::mem::swap(a, b);
            j -= 1;
        }
    }
}

/// `⌊u⌋` for `u ≥ 1`, clamped to `[1, min(2^bits, 2¹⁵) − 2]`, by binary decomposition with only
/// comparisons and exact subtractions (`u − 2^k` is exact when
/// `2^k ≤ u < 2^(k+1)`, Sterbenz), so it needs no float-to-int conversion
/// and works for fixed point.
#[inline]
fn coord<R: Real>(mut u: R, bits: u32) -> i32 {
    let mut c = 0;
    let mut k = bits;
    while k > 0 {
        k -= 1;
        let pk = R::from_int(1 << k);
        if u >= pk {
            u -= pk;
            c |= 1 << k;
        }
    }
    c.clamp(1, GRID_MAX - 1)
}

/// Bits per field of a packed cell key (wider than GRID_BITS, so adding a
/// neighbour offset never carries into the next field).
const FIELD: u32 = 20;

#[inline]
fn pack(c: [i32; 3]) -> u64 {
    (c[0] as u64) | ((c[1] as u64) << FIELD) | ((c[2] as u64) << (2 * FIELD))
}

#[inline]
fn unpack(k: u64) -> [i32; 3] {
    let m = (1u64 << FIELD) - 1;
    [(k & m) as i32, ((k >> FIELD) & m) as i32, ((k >> (2 * FIELD)) & m) as i32]
}

/// One axis' term of the spatial hash (Teschner et al. 2003's primes).
#[inline]
fn hash_axis(v: i32, axis: u32) -> u32 {
    const PRIMES: [u32; 3] = [73_856_093, 19_349_663, 83_492_791];
    (v as u32).wrapping_mul(PRIMES[axis as usize])
}

/// Bucket of a cell: the spatial hash of Teschner et al. 2003, masked to
/// the power-of-two table.
#[inline]
fn bucket(c: [i32; 3], mask: usize) -> usize {
    ((hash_axis(c[0], 0) ^ hash_axis(c[1], 1) ^ hash_axis(c[2], 2)) as usize) & mask
}

#[cfg(test)]
mod tests {
    use super::insertion_sort;

    #[test]
    fn insertion_sort_orders_candidates_ascending() {
        // (input, sorted): empty, one, sorted, reversed, duplicates, extremes.
        let table: [(&[u32], &[u32]); 6] = [
            (&[], &[]),
            (&[7], &[7]),
            (&[1, 2, 3], &[1, 2, 3]),
            (&[5, 4, 3, 2, 1, 0], &[0, 1, 2, 3, 4, 5]),
            (&[3, 1, 3, 0, 1], &[0, 1, 1, 3, 3]),
            (&[u32::MAX, 0, 17, u32::MAX - 1], &[0, 17, u32::MAX - 1, u32::MAX]),
        ];
        for (input, want) in table {
            let mut v = input.to_vec();
            insertion_sort(&mut v);
            assert_eq!(v, want, "insertion_sort({input:?})");
        }
    }
}
