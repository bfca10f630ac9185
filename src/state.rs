//! The canonical traversal of the world's state.
//!
//! Everything that influences the future is written, in one fixed order, to
//! a [`StateSink`]. [`crate::World::state_hash`] feeds it to FNV-1a; the
//! snapshot writer feeds it to a byte buffer. Because both use the same
//! traversal, the hash covers exactly what a snapshot saves.
//!
//! [`StateReader`] is the other direction: every `write_state` has a
//! `read_state` next to it that reads the same fields in the same order and
//! validates them (the round-trip tests in `tests/snapshot.rs` keep each pair
//! in sync).

use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::snapshot::RestoreError;

/// A consumer of the canonical state stream (little-endian, fixed width).
pub(crate) trait StateSink {
    /// Whether reals are written as their exact bits ([`Real::exact_bits`],
    /// rollback save states) rather than canonical ones (`−0` as `+0`).
    const EXACT: bool = false;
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
        let bits = if Self::EXACT { r.exact_bits() } else { r.to_bits() };
        let b = bits.to_le_bytes();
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

/// A cursor over a canonical state stream: the reader-side counterpart of
/// [`StateSink`]. Running out of bytes is [`RestoreError::Truncated`]; a
/// real whose bit pattern is not a finite value is [`RestoreError::NonFinite`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct StateReader<'a> {
    buf: &'a [u8],
    pos: usize,
    /// Keep the sign of a zero (rollback save states, which store exact
    /// bits) instead of reading `−0` as `+0`.
    exact: bool,
}

impl<'a> StateReader<'a> {
    pub(crate) const fn new(buf: &'a [u8]) -> Self {
        Self { buf, pos: 0, exact: false }
    }
    /// A reader of exact bit patterns ([`Real::exact_bits`]): `−0` stays `−0`.
    pub(crate) const fn new_exact(buf: &'a [u8]) -> Self {
        Self { buf, pos: 0, exact: true }
    }
    /// Bytes consumed so far.
    pub(crate) fn pos(&self) -> usize {
        self.pos
    }
    /// Bytes not yet consumed.
    pub(crate) fn remaining(&self) -> usize {
        self.buf.len().saturating_sub(self.pos)
    }
    /// The whole stream (for random access to fixed-size records).
    pub(crate) fn stream(&self) -> &'a [u8] {
        self.buf
    }
    // Written with `get` and `try_into` only (no indexing), so restoring
    // untrusted bytes has no panic path (checked by `panic-never/`).
    pub(crate) fn get_bytes(&mut self, n: usize) -> Result<&'a [u8], RestoreError> {
        let b = self.buf.get(self.pos..).and_then(|rest| rest.get(..n)).ok_or(RestoreError::Truncated)?;
        self.pos += b.len();
        Ok(b)
    }
    fn get_array<const N: usize>(&mut self) -> Result<[u8; N], RestoreError> {
        self.get_bytes(N)?.try_into().map_err(|_| RestoreError::Truncated)
    }
    /// The next byte, not consumed.
    pub(crate) fn peek_u8(&self) -> Result<u8, RestoreError> {
        self.buf.get(self.pos).copied().ok_or(RestoreError::Truncated)
    }
    pub(crate) fn get_u8(&mut self) -> Result<u8, RestoreError> {
        let [b] = self.get_array::<1>()?;
        Ok(b)
    }
    pub(crate) fn get_u32(&mut self) -> Result<u32, RestoreError> {
        Ok(u32::from_le_bytes(self.get_array()?))
    }
    pub(crate) fn get_u64(&mut self) -> Result<u64, RestoreError> {
        Ok(u64::from_le_bytes(self.get_array()?))
    }
    /// A `0`/`1` byte; anything else is [`RestoreError::InvalidTag`].
    pub(crate) fn get_bool(&mut self) -> Result<bool, RestoreError> {
        match self.get_u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(RestoreError::InvalidTag),
        }
    }
    /// `R::BYTES` bytes little-endian; must be a finite value. `−0` is read
    /// as `+0` (the writer never emits `−0`, so this only matters for
    /// hand-made streams, which then still re-serialise canonically).
    pub(crate) fn get_real<R: Real>(&mut self) -> Result<R, RestoreError> {
        let mut bits = 0u64;
        for (i, &b) in self.get_bytes(R::BYTES)?.iter().take(8).enumerate() {
            bits |= u64::from(b) << (8 * i);
        }
        let x = R::from_bits(bits).ok_or(RestoreError::NonFinite)?;
        Ok(if self.exact { x } else { x + R::ZERO })
    }
    pub(crate) fn get_vec3<R: Real>(&mut self) -> Result<Vec3<R>, RestoreError> {
        Ok(Vec3::new(self.get_real()?, self.get_real()?, self.get_real()?))
    }
    #[allow(dead_code)] // rigid bodies
    pub(crate) fn get_quat<R: Real>(&mut self) -> Result<Quat<R>, RestoreError> {
        Ok(Quat { x: self.get_real()?, y: self.get_real()?, z: self.get_real()?, w: self.get_real()? })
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
    // Out of line: the state traversal calls it for every field, and one
    // shared loop is ~2 KB less flash than a copy at every call site.
    #[inline(never)]
    fn put_bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }
    // The default methods' bytes, out of line for the same reason: one copy
    // (per scalar) instead of a real's canonicalisation and byte split, or an
    // integer's byte split, inlined at each field of the traversal.
    #[inline(never)]
    fn put_real<R: Real>(&mut self, r: R) {
        self.put_bytes(&r.to_bits().to_le_bytes()[..R::BYTES]);
    }
    #[inline(never)]
    fn put_u8(&mut self, v: u8) {
        self.put_bytes(&[v]);
    }
    #[inline(never)]
    fn put_u32(&mut self, v: u32) {
        self.put_bytes(&v.to_le_bytes());
    }
    #[inline(never)]
    fn put_vec3<R: Real>(&mut self, v: Vec3<R>) {
        self.put_real(v.x);
        self.put_real(v.y);
        self.put_real(v.z);
    }
}

/// A [`StateSink`] that checks that every real written is finite: validates
/// a value through its state traversal (the list of its reals that the hash
/// and the snapshot use).
pub(crate) struct AllFinite(pub(crate) bool);

impl StateSink for AllFinite {
    fn put_bytes(&mut self, _: &[u8]) {}
    #[inline(never)]
    fn put_real<R: Real>(&mut self, r: R) {
        self.0 &= r.is_finite();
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
