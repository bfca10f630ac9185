//! The canonical traversal of the world's state.
//!
//! Everything that influences the future is written, in one fixed order, to
//! a [`StateSink`]. [`crate::World::state_hash`] feeds it to FNV-1a; the
//! snapshot writer feeds it to a byte buffer. Because both use the same
//! traversal, the hash covers exactly what a snapshot saves.

use crate::math::{Quat, Vec3};
use crate::real::Real;

/// A consumer of the canonical state stream (little-endian, fixed width).
pub(crate) trait StateSink {
    /// Raw bytes.
    fn put_bytes(&mut self, b: &[u8]);
    #[inline]
    fn put_u8(&mut self, v: u8) {
        self.put_bytes(&[v]);
    }
    #[inline]
    fn put_u32(&mut self, v: u32) {
        self.put_bytes(&v.to_le_bytes());
    }
    #[inline]
    fn put_u64(&mut self, v: u64) {
        self.put_bytes(&v.to_le_bytes());
    }
    /// The canonical bit pattern (−0 → +0), `R::BYTES` bytes little-endian.
    #[inline]
    fn put_real<R: Real>(&mut self, r: R) {
        let b = r.to_bits().to_le_bytes();
        self.put_bytes(&b[..R::BYTES]);
    }
    #[inline]
    fn put_vec3<R: Real>(&mut self, v: Vec3<R>) {
        self.put_real(v.x);
        self.put_real(v.y);
        self.put_real(v.z);
    }
    #[inline]
    #[allow(dead_code)] // rigid bodies
    fn put_quat<R: Real>(&mut self, q: Quat<R>) {
        self.put_real(q.x);
        self.put_real(q.y);
        self.put_real(q.z);
        self.put_real(q.w);
    }
}

/// 64-bit FNV-1a: a few lines, no dependency, and a well-known constant set.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fnv1a(pub(crate) u64);

impl Fnv1a {
    pub(crate) const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    pub(crate) const fn new() -> Self {
        Self(Self::OFFSET)
    }
}

impl StateSink for Fnv1a {
    #[inline]
    fn put_bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_published_test_vectors() {
        // From the FNV reference test suite.
        let table: [(&[u8], u64); 3] =
            [(b"", 0xcbf29ce484222325), (b"a", 0xaf63dc4c8601ec8c), (b"foobar", 0x85944171f73967e8)];
        for (input, want) in table {
            let mut h = Fnv1a::new();
            h.put_bytes(input);
            assert_eq!(h.0, want);
        }
    }
}
