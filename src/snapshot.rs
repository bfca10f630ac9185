//! Byte-exact snapshots: save a world into a caller's buffer, restore it,
//! and step on with the same bits (Box2D v3's `b2World_Snapshot`, Jolt's
//! `StateRecorder` with validation).
//!
//! Snapshots are for bytes from anywhere (a peer, a file). To roll a world
//! back to one of its own earlier states at memory speed, use the save
//! states of [`crate::savestate`] ([`World::save_state`],
//! [`World::load_state`]), which skip the topology.
//!
//! # Format (version 2)
//! All integers are fixed-width little-endian; reals are their canonical bit
//! patterns (`−0` written as `+0`), `R::BYTES` bytes each; counts and indices
//! are `u32`, never `usize`.
//!
//! | offset | size | field |
//! |-------:|-----:|-------|
//! | 0  | 4 | magic `b"SPBD"` |
//! | 4  | 4 | format version ([`FORMAT_VERSION`]) |
//! | 8  | 1 | scalar ([`crate::ScalarKind`] as `u8`) |
//! | 9  | 1 | bytes per real |
//! | 10 | 1 | feature bits (bit 0: `xpbd`) |
//! | 11 | 1 | reserved, 0 |
//! | 12 | 6 | crate version major, minor, patch (`u16` each) |
//! | 18 | 2 | reserved, 0 |
//! | 20 | 28 | capacities `PARTICLES`, `CONSTRAINTS`, `CONTACTS`, `COLLIDERS`, `BODIES`, `JOINTS`, `BODY_CONTACTS` |
//! | 48 | 4 | body length `n` |
//! | 52 | n | body: the canonical state stream of `World::write_state` |
//! | 52 + n | 4 | CRC-32 (IEEE) of bytes `0 .. 52 + n` |
//!
//! The body is exactly what [`crate::World::state_hash`] hashes (one
//! traversal, in `src/state.rs`), so a snapshot saves precisely the state that
//! influences the future. Bytes 8..48 are the layout fingerprint: a snapshot
//! restores only into a world of the same scalar, features, capacities and
//! crate version (the determinism contract is per crate version). Rigid
//! bodies and other future state get a new format version.
//!
//! # Why our own CRC-32
//! Eight lines and a table built by a `const fn` (1 KiB of flash), tested
//! against the standard check value; a dependency would add a crate to the
//! determinism-relevant lock file for no gain. It is the common IEEE CRC-32
//! (reflected, polynomial `0xEDB88320`, as in zlib and PNG), so any tool can
//! verify a snapshot file. It detects every single-bit and every burst error
//! up to 32 bits; it is not a defence against deliberate tampering.

use crate::engine::{Caps, Core};
use crate::error::Error;
use crate::real::Real;
use crate::state::{StateReader, StateSink};
use crate::store::{Grow, Shared};
use crate::world::World;
use core::fmt;

/// The snapshot format version this crate writes and reads.
/// Version 1 (never released) fingerprinted four capacities; version 2 added
/// `BODIES`, `JOINTS`, `BODY_CONTACTS` and the bodies and joints in the body;
/// version 3 added each body's material (a mask byte and three coefficients)
/// and the config's `contact_push_speed`; version 4 added each body's sleep
/// timer and island and the config's three sleep settings: an older
/// snapshot is rejected as [`RestoreError::UnsupportedVersion`] instead of
/// being misread.
pub const FORMAT_VERSION: u32 = 4;
/// The four magic bytes a snapshot starts with.
pub const MAGIC: [u8; 4] = *b"SPBD";
/// Bytes before the body.
pub const HEADER_BYTES: usize = 52;
/// Bytes after the body (the CRC-32).
pub const TRAILER_BYTES: usize = 4;

const FEATURES: u8 = if cfg!(feature = "xpbd") { 1 } else { 0 };

/// Why [`World::snapshot`] (or [`crate::Input::encode`]) failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum SnapshotError {
    /// The buffer is shorter than the `needed` bytes. Its contents are
    /// unspecified afterwards; the world is untouched.
    BufferTooSmall {
        /// Bytes the snapshot takes.
        needed: usize,
    },
}

impl fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SnapshotError::BufferTooSmall { needed } => write!(f, "buffer too small: {needed} bytes needed"),
        }
    }
}

impl core::error::Error for SnapshotError {}

/// Why [`World::restore`] (or [`crate::Input::decode`]) rejected its bytes.
/// On any of these the world is unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum RestoreError {
    /// The bytes end before the data they announce.
    Truncated,
    /// There are bytes after the end of the data.
    TrailingBytes,
    /// The bytes do not start with [`MAGIC`].
    BadMagic,
    /// A format version this crate does not read.
    UnsupportedVersion,
    /// Written by a world of another scalar, feature set, capacity or crate
    /// version.
    LayoutMismatch,
    /// The CRC-32 does not match: the bytes were damaged.
    ChecksumMismatch,
    /// A real's bit pattern is NaN or infinite.
    NonFinite,
    /// An enum tag, flag set or boolean byte has no meaning.
    InvalidTag,
    /// More slots than the world's capacity.
    CapacityExceeded,
    /// A constraint names a particle slot beyond the stored particles.
    IndexOutOfRange,
    /// A constraint names a removed (dead) particle.
    DeadParticle,
    /// A joint names a removed (dead) body, or a body slot beyond the
    /// stored bodies.
    DeadBody,
    /// A dead particle slot carries state (removal zeroes it).
    DeadSlotNotEmpty,
    /// A value fails the check the API applies to it (mass, size,
    /// stiffness, configuration, repeated particles, degenerate rest shape).
    Invalid(Error),
    /// A rollback save state ([`World::load_state`]) of another topology:
    /// items were added or removed (or the world restored or reset) since
    /// it was saved, or it was saved by another world.
    TopologyChanged,
}

impl fmt::Display for RestoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            RestoreError::Truncated => "data is truncated",
            RestoreError::TrailingBytes => "bytes after the end of the data",
            RestoreError::BadMagic => "not a smolpbd snapshot (bad magic)",
            RestoreError::UnsupportedVersion => "unsupported snapshot format version",
            RestoreError::LayoutMismatch => "snapshot of a world with another scalar, capacity or crate version",
            RestoreError::ChecksumMismatch => "checksum mismatch: the snapshot is damaged",
            RestoreError::NonFinite => "a value is NaN or infinite",
            RestoreError::InvalidTag => "invalid tag or flag byte",
            RestoreError::CapacityExceeded => "more slots than the world's capacity",
            RestoreError::IndexOutOfRange => "a constraint names a particle slot out of range",
            RestoreError::DeadParticle => "a constraint names a removed particle",
            RestoreError::DeadBody => "a joint names a removed or missing body",
            RestoreError::DeadSlotNotEmpty => "a removed particle slot carries state",
            RestoreError::TopologyChanged => "save state of another topology (items added or removed since)",
            RestoreError::Invalid(e) => return write!(f, "invalid value: {e}"),
        };
        f.write_str(s)
    }
}

impl core::error::Error for RestoreError {}

// ----- CRC-32 ------------------------------------------------------------

const fn crc_table() -> [u32; 256] {
    let mut t = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            k += 1;
        }
        t[i] = c;
        i += 1;
    }
    t
}

static CRC_TABLE: [u32; 256] = crc_table();

/// CRC-32 (IEEE 802.3 / zlib: reflected, polynomial `0xEDB88320`, initial
/// value and final XOR `0xFFFFFFFF`) of `data`. `crc32(b"123456789")` is
/// `0xCBF43926`.
#[must_use]
pub fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in data {
        c = CRC_TABLE[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    !c
}

// ----- header --------------------------------------------------------------

const fn parse_u16(s: &str) -> u16 {
    let b = s.as_bytes();
    let mut v: u16 = 0;
    let mut i = 0;
    while i < b.len() {
        v = v.saturating_mul(10).saturating_add(b[i].wrapping_sub(b'0') as u16);
        i += 1;
    }
    v
}

/// The crate version written into the fingerprint.
const VERSION: [u16; 3] = [
    parse_u16(env!("CARGO_PKG_VERSION_MAJOR")),
    parse_u16(env!("CARGO_PKG_VERSION_MINOR")),
    parse_u16(env!("CARGO_PKG_VERSION_PATCH")),
];

/// A byte sink over a caller's slice that keeps counting past its end, so a
/// too-small buffer reports the size it needed.
struct SliceSink<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl StateSink for SliceSink<'_> {
    #[inline]
    fn put_bytes(&mut self, b: &[u8]) {
        let end = self.len + b.len();
        if let Some(dst) = self.buf.get_mut(self.len..end) {
            // Zipped (`dst.len() == b.len()`), not `copy_from_slice`: its
            // length check is out-of-line, so a panic path, at opt-level "z".
            for (d, &x) in dst.iter_mut().zip(b) {
                *d = x;
            }
        }
        self.len = end;
    }
}

impl<
        R: Real,
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    > World<R, P, C, K, S, B, J, BK>
{
    /// An upper bound of [`World::snapshot`]'s size for this world type, in
    /// bytes: reached when every slot is used by the largest kind. A
    /// `static` buffer of this size always suffices:
    ///
    /// ```
    /// use smolpbd::World;
    /// type W = World<f32, 64, 64, 64>;
    /// static mut _BUF: [u8; W::SNAPSHOT_MAX_BYTES] = [0; W::SNAPSHOT_MAX_BYTES];
    /// ```
    pub const SNAPSHOT_MAX_BYTES: usize = HEADER_BYTES + Self::STATE_MAX_BYTES + TRAILER_BYTES;

    /// Writes the world into `buf` and returns the bytes written (at most
    /// [`World::SNAPSHOT_MAX_BYTES`]). The format is described in
    /// [`crate::snapshot`]. The world is not changed; on
    /// [`SnapshotError::BufferTooSmall`] the buffer's contents are unspecified.
    pub fn snapshot(&self, buf: &mut [u8]) -> Result<usize, SnapshotError> {
        crate::with_core!(&self, c => write_snapshot::<R, RIGID>(&c, &Self::CAPS, buf))
    }

    /// Whether `buf` is a snapshot that [`World::restore`] would accept into
    /// a world of this type (every check, nothing changed).
    pub fn check_snapshot(buf: &[u8]) -> Result<(), RestoreError> {
        checked_body::<R>(&Self::CAPS, buf).map(|_| ())
    }

    /// Replaces the whole world state with the snapshot in `buf` (exactly
    /// the bytes [`World::snapshot`] returned; trailing bytes are rejected).
    ///
    /// Everything is validated before the world is touched: length, magic,
    /// format version, layout fingerprint, CRC-32, then every value of the
    /// body (finite reals, enum tags, slot counts within capacity,
    /// constraints naming existing live particles, masses, sizes,
    /// stiffnesses and the configuration in their API ranges). On `Err` the
    /// world is unchanged. The restored world re-serialises to the same
    /// bytes and steps on with the same bits as the world that was saved.
    ///
    /// Memory: validation and application are two passes over `buf`, so no
    /// second world is built on the stack; cost is about twice a snapshot's.
    pub fn restore(&mut self, buf: &[u8]) -> Result<(), RestoreError> {
        let body = checked_body::<R>(&Self::CAPS, buf)?;
        // Cannot fail: the same bytes passed the same checks just above.
        crate::with_core!(grow self, c => Core::read_state(&mut StateReader::new(body), &Self::CAPS, Some(&mut c)))?;
        // The topology is now the snapshot's, whatever it was before: name
        // it after the snapshot (its CRC), not after this world's history.
        let crc = buf.get(buf.len().saturating_sub(TRAILER_BYTES)..).unwrap_or_default();
        self.topology = 0;
        self.fold_topology(crate::savestate::Topo::Restore, 0, 0, |h| h.put_bytes(crc));
        Ok(())
    }
}

/// Copies `src` into `h` from byte `at` on. A zipped copy, not a range
/// index and `copy_from_slice` (their checks are out-of-line, and so a
/// panic path, at opt-level "z"); every `at` below is a constant in range.
fn put_at(h: &mut [u8], at: usize, src: &[u8]) {
    for (d, &b) in h.iter_mut().skip(at).zip(src) {
        *d = b;
    }
}

/// The header of a snapshot of a world of scalar `R` and capacities `caps`.
fn header<R: Real>(caps: &Caps, body_len: u32) -> [u8; HEADER_BYTES] {
    let mut h = [0u8; HEADER_BYTES];
    put_at(&mut h, 0, &MAGIC);
    put_at(&mut h, 4, &FORMAT_VERSION.to_le_bytes());
    h[8] = R::KIND as u8;
    h[9] = R::BYTES as u8;
    h[10] = FEATURES;
    for (i, v) in VERSION.iter().enumerate() {
        put_at(&mut h, 12 + 2 * i, &v.to_le_bytes());
    }
    let caps =
        [caps.particles, caps.constraints, caps.contacts, caps.colliders, caps.bodies, caps.joints, caps.body_contacts];
    for (i, cap) in caps.iter().enumerate() {
        // Capacities beyond u32 cannot be restored on a 32-bit target
        // anyway; saturate rather than wrap.
        let c = u32::try_from(*cap).unwrap_or(u32::MAX);
        put_at(&mut h, 20 + 4 * i, &c.to_le_bytes());
    }
    put_at(&mut h, 48, &body_len.to_le_bytes());
    h
}

/// Bytes 8..48 of a snapshot's header, the layout fingerprint (scalar,
/// features, crate version, capacities): shared with save states.
pub(crate) fn layout_bytes<R: Real>(caps: &Caps) -> [u8; 40] {
    let h = header::<R>(caps, 0);
    let mut l = [0u8; 40];
    for (d, &b) in l.iter_mut().zip(h.iter().skip(8)) {
        *d = b;
    }
    l
}

/// [`World::snapshot`] (one copy per scalar).
fn write_snapshot<R: Real, const RIGID: bool>(
    core: &Core<'_, R, Shared>,
    caps: &Caps,
    buf: &mut [u8],
) -> Result<usize, SnapshotError> {
    let mut sink = SliceSink { buf: buf.get_mut(HEADER_BYTES..).unwrap_or_default(), len: 0 };
    core.write_state::<RIGID, _>(&mut sink);
    let body = sink.len;
    let total = HEADER_BYTES + body + TRAILER_BYTES;
    let too_small = SnapshotError::BufferTooSmall { needed: total };
    let body_len = u32::try_from(body).map_err(|_| too_small)?;
    let (sealed, trailer) = buf.split_at_mut_checked(HEADER_BYTES + body).ok_or(too_small)?;
    let trailer = trailer.get_mut(..TRAILER_BYTES).ok_or(too_small)?;
    let header_bytes = sealed.get_mut(..HEADER_BYTES).ok_or(too_small)?;
    header_bytes.copy_from_slice(&header::<R>(caps, body_len));
    trailer.copy_from_slice(&crc32(sealed).to_le_bytes());
    Ok(total)
}

/// Checks a snapshot completely (header, fingerprint, checksum, and every
/// value of the body) without touching any world, and returns its body.
///
/// Written with `get`, `split_at_checked` and fixed-size arrays (no
/// indexing that could fail), so untrusted bytes have no panic path.
fn checked_body<'b, R: Real>(caps: &Caps, buf: &'b [u8]) -> Result<&'b [u8], RestoreError> {
    let Some((header_bytes, rest)) = buf.split_at_checked(HEADER_BYTES) else {
        // A prefix of the magic is still a (short) snapshot; anything else is not.
        let n = buf.len().min(4);
        let short = buf.get(..n) == MAGIC.get(..n);
        return Err(if short { RestoreError::Truncated } else { RestoreError::BadMagic });
    };
    let h: &[u8; HEADER_BYTES] = header_bytes.try_into().map_err(|_| RestoreError::Truncated)?;
    if h[0..4] != MAGIC {
        return Err(RestoreError::BadMagic);
    }
    if h[4..8] != FORMAT_VERSION.to_le_bytes() {
        return Err(RestoreError::UnsupportedVersion);
    }
    let expect = header::<R>(caps, 0);
    if h[8..48] != expect[8..48] {
        return Err(RestoreError::LayoutMismatch);
    }
    let body_len = u32::from_le_bytes([h[48], h[49], h[50], h[51]]) as usize;
    let (body, crc) = rest.split_at_checked(body_len).ok_or(RestoreError::Truncated)?;
    let crc: [u8; TRAILER_BYTES] = match crc.len() {
        TRAILER_BYTES => crc.try_into().map_err(|_| RestoreError::Truncated)?,
        n if n < TRAILER_BYTES => return Err(RestoreError::Truncated),
        _ => return Err(RestoreError::TrailingBytes),
    };
    let sealed = buf.get(..HEADER_BYTES + body_len).ok_or(RestoreError::Truncated)?;
    if crc32(sealed) != u32::from_le_bytes(crc) {
        return Err(RestoreError::ChecksumMismatch);
    }
    let mut r = StateReader::new(body);
    Core::<R, Grow>::read_state(&mut r, caps, None)?;
    if r.remaining() != 0 {
        return Err(RestoreError::TrailingBytes);
    }
    Ok(body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_matches_the_standard_check_values() {
        // The catalogue check value of CRC-32/ISO-HDLC, and two zlib values.
        let table: [(&[u8], u32); 3] =
            [(b"123456789", 0xCBF4_3926), (b"", 0), (b"The quick brown fox jumps over the lazy dog", 0x414F_A339)];
        for (input, want) in table {
            assert_eq!(crc32(input), want, "{input:?}");
        }
    }

    #[test]
    fn crate_version_is_parsed_into_the_fingerprint() {
        let want = [
            env!("CARGO_PKG_VERSION_MAJOR").parse::<u16>().unwrap(),
            env!("CARGO_PKG_VERSION_MINOR").parse::<u16>().unwrap(),
            env!("CARGO_PKG_VERSION_PATCH").parse::<u16>().unwrap(),
        ];
        assert_eq!(VERSION, want);
    }
}
