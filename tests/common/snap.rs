//! Snapshot helpers shared by the snapshot, snapshot-format and rollback
//! tests: take a snapshot into a `Vec`, edit its fields in place, reseal it,
//! and the exhaustive bit-flip and truncation checks.

use smolpbd::snapshot::{crc32, HEADER_BYTES, TRAILER_BYTES};
use smolpbd::{Real, World};

/// `w`'s snapshot, exactly as long as `snapshot` says.
pub fn snap<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
) -> Vec<u8> {
    let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).expect("SNAPSHOT_MAX_BYTES always suffices");
    buf.truncate(n);
    buf
}

/// Every single-bit flip of `bytes` is rejected by `restore` into `w` and
/// leaves `w` unchanged; then the undamaged `bytes` restore (so the
/// rejections were about the flips) and give `w` the hash `original_hash`.
pub fn assert_every_bit_flip_rejected<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    bytes: &[u8],
    w: &mut World<R, P, C, K, S, B, J, BK>,
    original_hash: u64,
) {
    let before = w.state_hash();
    let mut damaged = bytes.to_vec();
    for bit in 0..bytes.len() * 8 {
        damaged[bit / 8] ^= 1 << (bit % 8);
        let r = w.restore(&damaged);
        assert!(r.is_err(), "flip of bit {bit} (byte {}) accepted", bit / 8);
        assert_eq!(w.state_hash(), before, "flip of bit {bit} changed the world ({r:?})");
        damaged[bit / 8] ^= 1 << (bit % 8);
    }
    w.restore(bytes).unwrap();
    assert_eq!(w.state_hash(), original_hash);
}

/// Every truncation of `bytes` is rejected by `restore` into `w` and leaves
/// `w` unchanged.
pub fn assert_every_truncation_rejected<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    bytes: &[u8],
    w: &mut World<R, P, C, K, S, B, J, BK>,
) {
    let before = w.state_hash();
    for len in 0..bytes.len() {
        let r = w.restore(&bytes[..len]);
        assert!(r.is_err(), "truncation to {len} of {} bytes accepted", bytes.len());
        assert_eq!(w.state_hash(), before, "truncation to {len} changed the world");
    }
}

/// Rewrites the body length and the CRC so that only the deliberate change
/// can be the reason for a rejection.
pub fn reseal(b: &mut [u8]) {
    let n = b.len();
    let body = (n - HEADER_BYTES - TRAILER_BYTES) as u32;
    b[HEADER_BYTES - 4..HEADER_BYTES].copy_from_slice(&body.to_le_bytes());
    let crc = crc32(&b[..n - TRAILER_BYTES]);
    b[n - TRAILER_BYTES..].copy_from_slice(&crc.to_le_bytes());
}

pub fn put_f32(b: &mut [u8], at: usize, v: f32) {
    b[at..at + 4].copy_from_slice(&v.to_bits().to_le_bytes());
}

pub fn put_u32(b: &mut [u8], at: usize, v: u32) {
    b[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

pub fn get_u32(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

pub fn get_f32(b: &[u8], at: usize) -> f32 {
    f32::from_bits(get_u32(b, at))
}
