//! Byte cursors and the per-field array codecs of save states: exact bits,
//! little-endian, written and read in loops the compiler turns into wide
//! copies; and the motor records.

use super::Res;
use crate::constraint::Stiffness;
use crate::joint::{Joint, Motor, SliderMotor};
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// The unwritten rest of an output buffer.
pub(super) struct Out<'a>(pub(super) &'a mut [u8]);

impl<'a> Out<'a> {
    /// The next `n` bytes (fewer only if the buffer ends: never, the size is
    /// checked first).
    #[inline]
    pub(super) fn take(&mut self, n: usize) -> &'a mut [u8] {
        let buf = core::mem::take(&mut self.0);
        let n = n.min(buf.len());
        let (a, b) = buf.split_at_mut(n);
        self.0 = b;
        a
    }
}

/// The unread rest of an input buffer.
pub(super) struct In<'a>(pub(super) &'a [u8]);

impl<'a> In<'a> {
    /// The next `n` bytes.
    #[inline]
    pub(super) fn take(&mut self, n: usize) -> Res<&'a [u8]> {
        let (a, b) = self.0.split_at_checked(n).ok_or(RestoreError::Truncated)?;
        self.0 = b;
        Ok(a)
    }
}

/// A sink writing exact bits into a slice (for the small fixed part).
pub(super) struct ExactSink<'a> {
    pub(super) buf: &'a mut [u8],
    pub(super) len: usize,
}

impl StateSink for ExactSink<'_> {
    const EXACT: bool = true;
    #[inline]
    fn put_bytes(&mut self, b: &[u8]) {
        for (d, &x) in self.buf.iter_mut().skip(self.len).zip(b) {
            *d = x;
        }
        self.len += b.len();
    }
}

/// `s` cut into pieces of `n > 0` bytes (a shorter tail is not yielded).
///
/// Not `chunks_exact`: zipping two trusted-random-access iterators (as a
/// `ChunksExact` and a slice iterator are) computes their lengths in an
/// out-of-line `size()`, and at opt-level "z" `ChunksExact`'s division by
/// the chunk size keeps a division-by-zero panic path (`panic-never/`).
pub(super) fn pieces(s: &[u8], n: usize) -> Pieces<'_> {
    Pieces { rest: s, n }
}

/// [`pieces`] of a mutable slice.
pub(super) fn pieces_mut(s: &mut [u8], n: usize) -> PiecesMut<'_> {
    PiecesMut { rest: s, n }
}

/// See [`pieces`].
pub(super) struct Pieces<'a> {
    rest: &'a [u8],
    n: usize,
}

impl<'a> Iterator for Pieces<'a> {
    type Item = &'a [u8];
    #[inline]
    fn next(&mut self) -> Option<&'a [u8]> {
        let (a, b) = self.rest.split_at_checked(self.n)?;
        self.rest = b;
        Some(a)
    }
}

/// See [`pieces_mut`].
pub(super) struct PiecesMut<'a> {
    rest: &'a mut [u8],
    n: usize,
}

impl<'a> Iterator for PiecesMut<'a> {
    type Item = &'a mut [u8];
    #[inline]
    fn next(&mut self) -> Option<&'a mut [u8]> {
        let rest = core::mem::take(&mut self.rest);
        let (a, b) = rest.split_at_mut_checked(self.n)?;
        self.rest = b;
        Some(a)
    }
}

/// Writes `x`'s exact bits into the `R::BYTES` bytes of `d`.
#[inline(always)]
pub(super) fn put<R: Real>(d: &mut [u8], x: R) {
    for (b, s) in d.iter_mut().zip(x.exact_bits().to_le_bytes()) {
        *b = s;
    }
}

/// The real in the `R::BYTES` bytes of `s`, if finite.
#[inline(always)]
pub(super) fn get<R: Real>(s: &[u8]) -> Option<R> {
    let mut a = [0u8; 8];
    for (d, &b) in a.iter_mut().zip(s) {
        *d = b;
    }
    R::from_bits(u64::from_le_bytes(a))
}

/// One array section: `N` reals per item.
pub(super) fn put_items<R: Real, T, const N: usize>(o: &mut Out<'_>, src: &[T], f: impl Fn(&T) -> [R; N]) {
    let d = o.take(src.len() * N * R::BYTES);
    if R::BYTES == 4 {
        put_items_w::<R, T, N, 4>(d, src, f);
    } else {
        put_items_w::<R, T, N, 8>(d, src, f);
    }
}

/// [`put_items`] for reals of `W` bytes. Arrays of arrays (`as_chunks`),
/// not `chunks_exact`: the zip of two slice iterators has no run-time
/// division (see [`pieces`]) and compiles to wide stores.
#[inline(always)]
fn put_items_w<R: Real, T, const N: usize, const W: usize>(d: &mut [u8], src: &[T], f: impl Fn(&T) -> [R; N]) {
    let (words, _) = d.as_chunks_mut::<W>();
    let (items, _) = words.as_chunks_mut::<N>();
    for (c, t) in items.iter_mut().zip(src) {
        for (w, x) in c.iter_mut().zip(f(t)) {
            for (b, s) in w.iter_mut().zip(x.exact_bits().to_le_bytes()) {
                *b = s;
            }
        }
    }
}

/// The `N` reals of one item (non-finite ones as 0) and whether all are finite.
#[inline(always)]
pub(super) fn read<R: Real, const N: usize>(c: &[u8]) -> ([R; N], bool) {
    let mut v = [R::ZERO; N];
    let mut ok = true;
    for (x, cc) in v.iter_mut().zip(pieces(c, R::BYTES)) {
        match get::<R>(cc) {
            Some(r) => *x = r,
            None => ok = false,
        }
    }
    (v, ok)
}

/// The real of the exact bits in `w` (`W` = `R::BYTES`), if finite.
#[inline(always)]
fn word<R: Real, const W: usize>(w: &[u8; W]) -> Option<R> {
    let mut a = [0u8; 8];
    for (d, &b) in a.iter_mut().zip(w) {
        *d = b;
    }
    R::from_bits(u64::from_le_bytes(a))
}

/// Whether every real of an array section is finite (always, for fixed point).
pub(super) fn all_finite<R: Real>(s: &[u8]) -> bool {
    if !matches!(R::KIND, crate::real::ScalarKind::F32) {
        return true;
    }
    if R::BYTES == 4 {
        all_finite_w::<R, 4>(s)
    } else {
        all_finite_w::<R, 8>(s)
    }
}

#[inline(always)]
fn all_finite_w<R: Real, const W: usize>(s: &[u8]) -> bool {
    let mut ok = true;
    if W == 4 {
        // An f32 is finite unless its exponent bits are all ones: the same
        // test as `f32::is_finite`, on the bits, so the loop vectorises.
        for w in s.as_chunks::<4>().0 {
            ok &= u32::from_le_bytes(*w) & 0x7F80_0000 != 0x7F80_0000;
        }
    } else {
        for w in s.as_chunks::<W>().0 {
            ok &= word::<R, W>(w).is_some();
        }
    }
    ok
}

/// Fills `dst` from an array section of `N` reals per item (validated).
pub(super) fn get_items<R: Real, T, const N: usize>(s: &[u8], dst: &mut [T], f: impl Fn([R; N]) -> T) {
    if R::BYTES == 4 {
        get_items_w::<R, T, N, 4>(s, dst, f);
    } else {
        get_items_w::<R, T, N, 8>(s, dst, f);
    }
}

#[inline(always)]
fn get_items_w<R: Real, T, const N: usize, const W: usize>(s: &[u8], dst: &mut [T], f: impl Fn([R; N]) -> T) {
    let (items, _) = s.as_chunks::<W>().0.as_chunks::<N>();
    for (c, t) in items.iter().zip(dst) {
        let mut v = [R::ZERO; N];
        for (x, w) in v.iter_mut().zip(c) {
            *x = word::<R, W>(w).unwrap_or(R::ZERO);
        }
        *t = f(v);
    }
}

pub(super) fn v3<R: Real>(v: &Vec3<R>) -> [R; 3] {
    [v.x, v.y, v.z]
}
pub(super) fn q4<R: Real>(q: &Quat<R>) -> [R; 4] {
    [q.x, q.y, q.z, q.w]
}
pub(super) fn to_v3<R: Real>([x, y, z]: [R; 3]) -> Vec3<R> {
    Vec3::new(x, y, z)
}
pub(super) fn to_q4<R: Real>([x, y, z, w]: [R; 4]) -> Quat<R> {
    Quat { x, y, z, w }
}

/// A stiffness model as (tag, value).
pub(super) fn stiffness_record<R: Real>(k: Stiffness<R>) -> (u8, R) {
    match k {
        Stiffness::Pbd(k) => (0, k),
        #[cfg(feature = "xpbd")]
        Stiffness::Compliance(a) => (1, a),
    }
}

/// A motor record: kind tag (0 off, 1 position drive, 2 velocity drive),
/// stiffness tag, two reals (target and stiffness, or speed and limit).
pub(super) fn put_motor<R: Real>(d: &mut [u8], j: &Joint<R>) {
    let (tag, ktag, a, b) = match j {
        Joint::Hinge(h) => match h.motor {
            Motor::Off => (0, 0, R::ZERO, R::ZERO),
            Motor::Angle { target, stiffness } => {
                let (t, k) = stiffness_record(stiffness);
                (1, t, target, k)
            }
            Motor::Velocity { speed, max_torque } => (2, 0, speed, max_torque),
        },
        Joint::Prismatic(p) => match p.motor {
            SliderMotor::Off => (0, 0, R::ZERO, R::ZERO),
            SliderMotor::Position { target, stiffness } => {
                let (t, k) = stiffness_record(stiffness);
                (1, t, target, k)
            }
            SliderMotor::Velocity { speed, max_force } => (2, 0, speed, max_force),
        },
        _ => (0, 0, R::ZERO, R::ZERO),
    };
    let mut s = ExactSink { buf: d, len: 0 };
    s.put_u8(tag);
    s.put_u8(ktag);
    s.put_real(a);
    s.put_real(b);
}

/// A motor record read back: `(kind tag, stiffness, a, b)`.
pub(super) fn get_motor<R: Real>(d: &[u8]) -> Res<(u8, Stiffness<R>, R, R)> {
    let mut r = StateReader::new_exact(d);
    let (tag, ktag) = (r.get_u8()?, r.get_u8()?);
    let (a, b) = (r.get_real::<R>()?, r.get_real::<R>()?);
    let k = match (tag, ktag) {
        (1, 0) => Stiffness::Pbd(b),
        #[cfg(feature = "xpbd")]
        (1, 1) => Stiffness::Compliance(b),
        (0 | 2, 0) => Stiffness::RIGID,
        _ => return Err(RestoreError::InvalidTag),
    };
    if tag == 0 && (a, b) != (R::ZERO, R::ZERO) {
        return Err(RestoreError::InvalidTag);
    }
    Ok((tag, k, a, b))
}

/// Sets joint `j`'s motor from a record (validated by the joint's own
/// `set_motor`, as [`World::set_hinge_motor`] does).
pub(super) fn set_motor<R: Real>(j: &mut Joint<R>, d: &[u8], passes: u32) -> Res<()> {
    let (tag, k, a, b) = get_motor::<R>(d)?;
    let inv = RestoreError::Invalid;
    match j {
        Joint::Hinge(h) => {
            let m = match tag {
                0 => Motor::Off,
                1 => Motor::Angle { target: a, stiffness: k },
                _ => Motor::Velocity { speed: a, max_torque: b },
            };
            h.set_motor(m, passes).map_err(inv)
        }
        Joint::Prismatic(p) => {
            let m = match tag {
                0 => SliderMotor::Off,
                1 => SliderMotor::Position { target: a, stiffness: k },
                _ => SliderMotor::Velocity { speed: a, max_force: b },
            };
            p.set_motor(m, passes).map_err(inv)
        }
        _ => Err(RestoreError::TopologyChanged),
    }
}
