//! Rollback save states: the dynamic state of a world, saved into a caller's
//! buffer and loaded back into the same world at memory speed (GGRS saves
//! every frame and loads on every rollback).
//!
//! A [snapshot](crate::snapshot) is the whole world, validated field by field
//! on restore, for bytes from anywhere. A save state is for the world that
//! wrote it: it holds only what a step or a per-frame input can change, and
//! none of the topology (constraints, colliders, joint frames, shapes,
//! masses of bodies, radii), which is most of a snapshot's bytes.
//!
//! # What is saved
//! The frame counter, the last step's statistics, the configuration, the
//! damping groups; per particle slot its position, velocity, inverse mass,
//! pending force, kinematic target and flags; per body slot its pose, the
//! pose at the start of the last substep, velocities, pending force and
//! torque, kinematic target pose, flags (sleeping, may sleep, has a target),
//! sleep timer and island; every attachment's target point; every hinge's
//! and slider's motor. Reals are their exact bits (`−0` stays `−0`), so a
//! load gives back the very bits that were saved.
//!
//! Not saved, because it is rebuilt before it is read: the particles'
//! predicted positions (set to the positions, as [`World::restore`] does),
//! contacts (found again at the next step: no contact persists from one
//! frame to the next), XPBD multipliers (reset at every substep), the
//! per-pass stiffnesses `k'` (recomputed from the configuration), the
//! broadphase.
//!
//! # The topology fingerprint
//! Every structural call (adding an item, with its contents; removing one;
//! [`World::restore`]; [`World::reset`]) folds into a 64-bit fingerprint
//! kept in the world (FNV-1a chained over the calls; not part of
//! [`World::state_hash`] or of snapshots). A save state records it, with the
//! slot counts, and [`World::load_state`] accepts only a save state with the
//! world's own fingerprint: so what is not saved is the same as when it was
//! saved. A save state of another world with the same topology built by the
//! same calls (a clone, or a peer's world) loads, which is correct;
//! otherwise it is [`RestoreError::TopologyChanged`].
//!
//! # Format (version 1)
//! | offset | size | field |
//! |-------:|-----:|-------|
//! | 0  | 4 | magic `b"SPBR"` ([`SAVE_MAGIC`]) |
//! | 4  | 4 | version ([`SAVE_VERSION`]) |
//! | 8  | 40 | layout: scalar, bytes per real, features, 0, crate version, capacities (as a snapshot's bytes 8..48) |
//! | 48 | 8 | particle slots, body slots (`u32` each) |
//! | 56 | 8 | topology fingerprint (`u64`) |
//! | 64 | 4 | total length in bytes (`u32`) |
//! | 68 | 4 | reserved, 0 |
//! | 72 | … | frame `u64`, statistics 5 × `u32`, configuration, damping groups |
//! |    |   | particles, one array per field: `x`, `v` (3 reals), `w` (1), force, target (3), flags (`u8`) |
//! |    |   | bodies, one array per field: `x`, `q`, `x_prev`, `q_prev`, `v`, `ω`, force, torque, target position and orientation, flags (`u8`), sleep timer, island (`u32`) |
//! |    |   | attachment targets (3 reals) in slot order; hinge and slider motors (tag, stiffness tag, 2 reals) in slot order |
//!
//! One array per field keeps each section a straight copy that the compiler
//! turns into wide loads and stores.

use crate::body::{self, Bodies};
use crate::config::WorldConfig;
use crate::constants::DAMPING_GROUPS;
use crate::constraint::{Constraint, Stiffness};
use crate::engine::Core;
use crate::error::Error;
use crate::joint::{Joint, Motor, SliderMotor};
use crate::math::{Quat, Vec3};
use crate::particle::{self, Particles};
use crate::real::Real;
use crate::snapshot::{RestoreError, SnapshotError};
use crate::state::{Fnv1a, StateReader, StateSink};
use crate::stats::StepStats;
use crate::store::{Access, Shared, Unique};
use crate::world::World;

/// The four magic bytes a save state starts with.
pub const SAVE_MAGIC: [u8; 4] = *b"SPBR";
/// The save-state format version this crate writes and reads.
pub const SAVE_VERSION: u32 = 1;
/// Bytes before the payload.
pub const SAVE_HEADER_BYTES: usize = 72;

/// The structural calls folded into the topology fingerprint.
#[derive(Clone, Copy, Debug)]
#[repr(u8)]
pub(crate) enum Topo {
    Reset = 1,
    AddParticle,
    RemoveParticle,
    AddConstraint,
    RemoveConstraint,
    AddCollider,
    RemoveCollider,
    AddBody,
    RemoveBody,
    AddJoint,
    RemoveJoint,
    Restore,
}

type Res<T> = core::result::Result<T, RestoreError>;

/// Bytes of the fixed part of the payload.
const fn fixed_bytes<R: Real>() -> usize {
    8 + 5 * 4 + WorldConfig::<R>::STATE_BYTES + DAMPING_GROUPS * R::BYTES
}
/// Bytes per particle slot.
const fn particle_bytes<R: Real>() -> usize {
    13 * R::BYTES + 1
}
/// Bytes per body slot.
const fn body_bytes<R: Real>() -> usize {
    33 * R::BYTES + 9
}
/// Bytes per attachment.
const fn attachment_bytes<R: Real>() -> usize {
    3 * R::BYTES
}
/// Bytes per motor (hinge or slider).
const fn motor_bytes<R: Real>() -> usize {
    2 + 2 * R::BYTES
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
    /// An upper bound of [`World::state_size`] for this world type (every
    /// slot used, every constraint an attachment, every joint a motor):
    /// a buffer of this size always suffices.
    pub const SAVE_STATE_MAX_BYTES: usize = SAVE_HEADER_BYTES
        + fixed_bytes::<R>()
        + P * particle_bytes::<R>()
        + B * body_bytes::<R>()
        + C * attachment_bytes::<R>()
        + J * motor_bytes::<R>();

    /// Folds a structural change into the topology fingerprint.
    pub(crate) fn fold_topology(&mut self, op: Topo, index: u32, generation: u32, item: impl FnOnce(&mut Fnv1a)) {
        let mut h = Fnv1a(self.topology ^ Fnv1a::OFFSET);
        h.put_u8(op as u8);
        h.put_u32(index);
        h.put_u32(generation);
        item(&mut h);
        self.topology = h.0;
    }

    /// The bytes [`World::save_state`] writes for this world now (they
    /// change only with its topology: slots, attachments and motors).
    #[must_use]
    pub fn state_size(&self) -> usize {
        crate::with_core!(&self, c => Layout::of::<RIGID, _, _>(&c).total)
    }

    /// Saves the dynamic state (see [`crate::savestate`]) into `buf` and
    /// returns the bytes written ([`World::state_size`]). The world is not
    /// changed; on [`SnapshotError::BufferTooSmall`] nothing is written.
    ///
    /// For rollback into this same world with [`World::load_state`]: it is
    /// not a snapshot (use [`World::snapshot`] for bytes that go anywhere
    /// else).
    pub fn save_state(&self, buf: &mut [u8]) -> Result<usize, SnapshotError> {
        let header = self.save_header();
        crate::with_core!(&self, c => write_state::<R, RIGID>(&c, header, buf))
    }

    /// Loads a save state written by [`World::save_state`] of this world
    /// (or of a world with the same topology, such as a clone): afterwards
    /// the world equals the one that saved it, bit for bit, and steps on
    /// identically.
    ///
    /// # Trust model
    /// Meant for the process's own rollback buffers, so it does not carry a
    /// checksum; but any bytes are safe to pass. Everything is checked
    /// before the world is touched, and on `Err` the world is unchanged:
    /// the length, magic, version, layout (scalar, features, crate version,
    /// capacities), slot counts and topology fingerprint
    /// ([`RestoreError::TopologyChanged`] if items were added or removed
    /// since the save, or the world was restored or reset); then every value,
    /// as the API checks it: finite reals, flags with a meaning and the
    /// liveness of every slot unchanged, inverse masses `≥ 0`, unit
    /// quaternions, a valid configuration, damping and motors in range,
    /// removed slots empty and sleeping bodies at rest. So a loaded world is
    /// always one the API could have built, whatever the bytes, and this
    /// never panics. What is not detected is a well-formed save state that
    /// was altered (a flipped bit in a position loads as another position):
    /// bytes from a peer or a file belong in [`World::restore`], which
    /// checks a CRC-32 and the whole topology.
    pub fn load_state(&mut self, buf: &[u8]) -> Result<(), RestoreError> {
        let header = self.save_header();
        crate::with_core!(self, c => load_state::<R, RIGID>(&mut c, &header, buf))
    }

    /// The header a save state of this world has (its length field 0).
    fn save_header(&self) -> [u8; SAVE_HEADER_BYTES] {
        let mut h = [0u8; SAVE_HEADER_BYTES];
        let layout = crate::snapshot::layout_bytes::<R>(&Self::CAPS);
        put_at(&mut h, 0, &SAVE_MAGIC);
        put_at(&mut h, 4, &SAVE_VERSION.to_le_bytes());
        put_at(&mut h, 8, &layout);
        put_at(&mut h, 48, &(self.particles.x.len() as u32).to_le_bytes());
        put_at(&mut h, 52, &(self.bodies.x.len() as u32).to_le_bytes());
        put_at(&mut h, 56, &self.topology.to_le_bytes());
        h
    }
}

/// Copies `src` into `h` from byte `at` on (zipped: no panic path).
fn put_at(h: &mut [u8], at: usize, src: &[u8]) {
    for (d, &b) in h.iter_mut().skip(at).zip(src) {
        *d = b;
    }
}

/// The section sizes of a world's save state.
struct Layout {
    particles: usize,
    bodies: usize,
    attachments: usize,
    motors: usize,
    total: usize,
}

impl Layout {
    fn of<const RIGID: bool, R: Real, A: Access>(c: &Core<'_, R, A>) -> Self {
        let particles = c.particles.len();
        let attachments = attachments(c.constraints.slots()).count();
        let (bodies, motors) = if RIGID { (c.bodies.len(), motors(c.joints.slots()).count()) } else { (0, 0) };
        let total = SAVE_HEADER_BYTES
            + fixed_bytes::<R>()
            + particles * particle_bytes::<R>()
            + bodies * body_bytes::<R>()
            + attachments * attachment_bytes::<R>()
            + motors * motor_bytes::<R>();
        Self { particles, bodies, attachments, motors, total }
    }
}

fn attachments<R: Real>(slots: &[crate::handle::Slot<Constraint<R>>]) -> impl Iterator<Item = &Vec3<R>> {
    slots.iter().filter_map(|s| match &s.item {
        Some(Constraint::Attachment(a)) => Some(&a.target),
        _ => None,
    })
}

fn motors<R: Real>(slots: &[crate::handle::Slot<Joint<R>>]) -> impl Iterator<Item = &Joint<R>> {
    slots.iter().filter_map(|s| match &s.item {
        Some(j @ (Joint::Hinge(_) | Joint::Prismatic(_))) => Some(j),
        _ => None,
    })
}

// ----- byte cursors ----------------------------------------------------------

/// The unwritten rest of an output buffer.
struct Out<'a>(&'a mut [u8]);

impl<'a> Out<'a> {
    /// The next `n` bytes (fewer only if the buffer ends: never, the size is
    /// checked first).
    #[inline]
    fn take(&mut self, n: usize) -> &'a mut [u8] {
        let buf = core::mem::take(&mut self.0);
        let n = n.min(buf.len());
        let (a, b) = buf.split_at_mut(n);
        self.0 = b;
        a
    }
}

/// The unread rest of an input buffer.
struct In<'a>(&'a [u8]);

impl<'a> In<'a> {
    /// The next `n` bytes.
    #[inline]
    fn take(&mut self, n: usize) -> Res<&'a [u8]> {
        let (a, b) = self.0.split_at_checked(n).ok_or(RestoreError::Truncated)?;
        self.0 = b;
        Ok(a)
    }
}

/// A sink writing exact bits into a slice (for the small fixed part).
struct ExactSink<'a> {
    buf: &'a mut [u8],
    len: usize,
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

/// Writes `x`'s exact bits into the `R::BYTES` bytes of `d`.
#[inline(always)]
fn put<R: Real>(d: &mut [u8], x: R) {
    for (b, s) in d.iter_mut().zip(x.exact_bits().to_le_bytes()) {
        *b = s;
    }
}

/// The real in the `R::BYTES` bytes of `s`, if finite.
#[inline(always)]
fn get<R: Real>(s: &[u8]) -> Option<R> {
    let mut a = [0u8; 8];
    for (d, &b) in a.iter_mut().zip(s) {
        *d = b;
    }
    R::from_bits(u64::from_le_bytes(a))
}

/// One array section: `N` reals per item.
fn put_items<R: Real, T, const N: usize>(o: &mut Out<'_>, src: &[T], f: impl Fn(&T) -> [R; N]) {
    let d = o.take(src.len() * N * R::BYTES);
    for (c, t) in d.chunks_exact_mut(N * R::BYTES).zip(src) {
        for (cc, x) in c.chunks_exact_mut(R::BYTES).zip(f(t)) {
            put(cc, x);
        }
    }
}

/// The `N` reals of one item (non-finite ones as 0) and whether all are finite.
#[inline(always)]
fn read<R: Real, const N: usize>(c: &[u8]) -> ([R; N], bool) {
    let mut v = [R::ZERO; N];
    let mut ok = true;
    for (x, cc) in v.iter_mut().zip(c.chunks_exact(R::BYTES)) {
        match get::<R>(cc) {
            Some(r) => *x = r,
            None => ok = false,
        }
    }
    (v, ok)
}

/// Whether every real of an array section is finite (always, for fixed point).
fn all_finite<R: Real>(s: &[u8]) -> bool {
    if !matches!(R::KIND, crate::real::ScalarKind::F32) {
        return true;
    }
    let mut ok = true;
    for c in s.chunks_exact(R::BYTES) {
        ok &= get::<R>(c).is_some();
    }
    ok
}

/// Fills `dst` from an array section of `N` reals per item (validated).
fn get_items<R: Real, T, const N: usize>(s: &[u8], dst: &mut [T], f: impl Fn([R; N]) -> T) {
    for (c, t) in s.chunks_exact(N * R::BYTES).zip(dst) {
        *t = f(read::<R, N>(c).0);
    }
}

fn v3<R: Real>(v: &Vec3<R>) -> [R; 3] {
    [v.x, v.y, v.z]
}
fn q4<R: Real>(q: &Quat<R>) -> [R; 4] {
    [q.x, q.y, q.z, q.w]
}
fn to_v3<R: Real>([x, y, z]: [R; 3]) -> Vec3<R> {
    Vec3::new(x, y, z)
}
fn to_q4<R: Real>([x, y, z, w]: [R; 4]) -> Quat<R> {
    Quat { x, y, z, w }
}

// ----- save ------------------------------------------------------------------

/// [`World::save_state`] (one copy per scalar).
fn write_state<R: Real, const RIGID: bool>(
    c: &Core<'_, R, Shared>,
    mut header: [u8; SAVE_HEADER_BYTES],
    buf: &mut [u8],
) -> Result<usize, SnapshotError> {
    let layout = Layout::of::<RIGID, _, _>(c);
    let total = layout.total;
    let too_small = SnapshotError::BufferTooSmall { needed: total };
    let len = u32::try_from(total).map_err(|_| too_small)?;
    let buf = buf.get_mut(..total).ok_or(too_small)?;
    put_at(&mut header, 64, &len.to_le_bytes());
    let mut o = Out(buf);
    for (d, &s) in o.take(SAVE_HEADER_BYTES).iter_mut().zip(&header) {
        *d = s;
    }
    let mut s = ExactSink { buf: o.take(fixed_bytes::<R>()), len: 0 };
    s.put_u64(*c.frame);
    let st = *c.last_stats;
    for v in [st.contacts_found, st.contacts_dropped, st.degenerate_skipped, st.speed_clamped, st.bounds_clamped] {
        s.put_u32(v);
    }
    c.config.write_state(&mut s);
    for &k in c.group_damping.iter() {
        s.put_real(k);
    }
    let ps = &c.particles;
    put_items(&mut o, &ps.x, v3);
    put_items(&mut o, &ps.v, v3);
    put_items(&mut o, &ps.w, |&w| [w]);
    put_items(&mut o, &ps.force, v3);
    put_items(&mut o, &ps.target, v3);
    for (d, &f) in o.take(ps.flags.len()).iter_mut().zip(ps.flags.iter()) {
        *d = f;
    }
    if RIGID {
        let bs = &c.bodies;
        put_items(&mut o, &bs.x, v3);
        put_items(&mut o, &bs.q, q4);
        put_items(&mut o, &bs.x_prev, v3);
        put_items(&mut o, &bs.q_prev, q4);
        put_items(&mut o, &bs.v, v3);
        put_items(&mut o, &bs.omega, v3);
        put_items(&mut o, &bs.force, v3);
        put_items(&mut o, &bs.torque, v3);
        put_items(&mut o, &bs.target_x, v3);
        put_items(&mut o, &bs.target_q, q4);
        for (d, &f) in o.take(bs.flags.len()).iter_mut().zip(bs.flags.iter()) {
            *d = f;
        }
        for arr in [&bs.sleep_timer, &bs.island] {
            for (d, &v) in o.take(4 * arr.len()).chunks_exact_mut(4).zip(arr.iter()) {
                for (b, s) in d.iter_mut().zip(v.to_le_bytes()) {
                    *b = s;
                }
            }
        }
    }
    for (d, t) in o.take(layout.attachments * attachment_bytes::<R>()).chunks_exact_mut(3 * R::BYTES).zip(attachments(c.constraints.slots())) {
        for (cc, x) in d.chunks_exact_mut(R::BYTES).zip(v3(t)) {
            put(cc, x);
        }
    }
    if RIGID {
        for (d, j) in o.take(layout.motors * motor_bytes::<R>()).chunks_exact_mut(motor_bytes::<R>()).zip(motors(c.joints.slots())) {
            put_motor(d, j);
        }
    }
    Ok(total)
}

/// A stiffness model as (tag, value).
fn stiffness_record<R: Real>(k: Stiffness<R>) -> (u8, R) {
    match k {
        Stiffness::Pbd(k) => (0, k),
        #[cfg(feature = "xpbd")]
        Stiffness::Compliance(a) => (1, a),
    }
}

/// A motor record: kind tag (0 off, 1 position drive, 2 velocity drive),
/// stiffness tag, two reals (target and stiffness, or speed and limit).
fn put_motor<R: Real>(d: &mut [u8], j: &Joint<R>) {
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
fn get_motor<R: Real>(d: &[u8]) -> Res<(u8, Stiffness<R>, R, R)> {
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
fn set_motor<R: Real>(j: &mut Joint<R>, d: &[u8], passes: u32) -> Res<()> {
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

// ----- load ------------------------------------------------------------------

/// The payload cut into its sections (lengths checked).
struct Sections<'a> {
    fixed: &'a [u8],
    px: &'a [u8],
    pv: &'a [u8],
    pw: &'a [u8],
    pforce: &'a [u8],
    ptarget: &'a [u8],
    pflags: &'a [u8],
    /// `x, q, x_prev, q_prev, v, omega, force, torque, target_x, target_q`.
    b: [&'a [u8]; 10],
    bflags: &'a [u8],
    btimer: &'a [u8],
    bisland: &'a [u8],
    attach: &'a [u8],
    motors: &'a [u8],
}

/// Checks the header against the world's and cuts the payload.
fn sections<'a, R: Real>(header: &[u8; SAVE_HEADER_BYTES], layout: &Layout, buf: &'a [u8]) -> Res<Sections<'a>> {
    let mut i = In(buf);
    let Ok(h) = i.take(SAVE_HEADER_BYTES) else {
        let n = buf.len().min(4);
        let short = buf.get(..n) == SAVE_MAGIC.get(..n);
        return Err(if short { RestoreError::Truncated } else { RestoreError::BadMagic });
    };
    let h: &[u8; SAVE_HEADER_BYTES] = h.try_into().map_err(|_| RestoreError::Truncated)?;
    if h[0..4] != SAVE_MAGIC {
        return Err(RestoreError::BadMagic);
    }
    if h[4..8] != header[4..8] {
        return Err(RestoreError::UnsupportedVersion);
    }
    if h[8..48] != header[8..48] {
        return Err(RestoreError::LayoutMismatch);
    }
    if h[48..64] != header[48..64] {
        return Err(RestoreError::TopologyChanged);
    }
    if h[68..72] != [0; 4] {
        return Err(RestoreError::InvalidTag);
    }
    let len = u32::from_le_bytes([h[64], h[65], h[66], h[67]]) as usize;
    if len != buf.len() {
        return Err(if len > buf.len() { RestoreError::Truncated } else { RestoreError::TrailingBytes });
    }
    if len != layout.total {
        // The same fingerprint but another attachment or motor count: only
        // a made-up header gets here.
        return Err(RestoreError::TopologyChanged);
    }
    let rb = R::BYTES;
    let (n, nb) = (layout.particles, layout.bodies);
    let fixed = i.take(fixed_bytes::<R>())?;
    let (px, pv, pw) = (i.take(3 * rb * n)?, i.take(3 * rb * n)?, i.take(rb * n)?);
    let (pforce, ptarget, pflags) = (i.take(3 * rb * n)?, i.take(3 * rb * n)?, i.take(n)?);
    let mut b: [&[u8]; 10] = [&[]; 10];
    for (k, s) in b.iter_mut().enumerate() {
        // q, q_prev and target_q are quaternions.
        let reals = if matches!(k, 1 | 3 | 9) { 4 } else { 3 };
        *s = i.take(reals * rb * nb)?;
    }
    let (bflags, btimer, bisland) = (i.take(nb)?, i.take(4 * nb)?, i.take(4 * nb)?);
    let attach = i.take(layout.attachments * attachment_bytes::<R>())?;
    let motors = i.take(layout.motors * motor_bytes::<R>())?;
    if !i.0.is_empty() {
        return Err(RestoreError::TrailingBytes);
    }
    Ok(Sections { fixed, px, pv, pw, pforce, ptarget, pflags, b, bflags, btimer, bisland, attach, motors })
}

/// The fixed part, read and validated.
struct Fixed<R: Real> {
    frame: u64,
    stats: StepStats,
    config: WorldConfig<R>,
    damping: [R; DAMPING_GROUPS],
}

fn read_fixed<R: Real>(s: &[u8]) -> Res<Fixed<R>> {
    let mut r = StateReader::new_exact(s);
    let frame = r.get_u64()?;
    let mut st = [0u32; 5];
    for v in st.iter_mut() {
        *v = r.get_u32()?;
    }
    let [contacts_found, contacts_dropped, degenerate_skipped, speed_clamped, bounds_clamped] = st;
    let stats = StepStats { contacts_found, contacts_dropped, degenerate_skipped, speed_clamped, bounds_clamped };
    let config = WorldConfig::read_state(&mut r)?;
    let mut damping = [R::ZERO; DAMPING_GROUPS];
    for k in damping.iter_mut() {
        *k = r.get_real::<R>()?;
        if *k < R::ZERO || *k > R::ONE {
            return Err(RestoreError::Invalid(Error::InvalidStiffness));
        }
    }
    Ok(Fixed { frame, stats, config, damping })
}

/// Validates the particle sections against the world's particles: the
/// checks of [`Particles::read_state`] on the saved fields, with the
/// liveness of every slot fixed by the world. Branch-free accumulation, so
/// the loop runs at memory speed.
fn check_particles<R: Real, A: Access>(ps: &Particles<'_, R, A>, s: &Sections<'_>) -> Res<()> {
    let finite = all_finite::<R>(s.px)
        & all_finite::<R>(s.pv)
        & all_finite::<R>(s.pw)
        & all_finite::<R>(s.pforce)
        & all_finite::<R>(s.ptarget);
    if !finite {
        return Err(RestoreError::NonFinite);
    }
    let (mut tag, mut mass, mut dirty) = (false, false, false);
    let v = 3 * R::BYTES;
    let slots = ps.flags.iter().zip(s.pflags).zip(s.pw.chunks_exact(R::BYTES));
    let vecs = s.px.chunks_exact(v).zip(s.pv.chunks_exact(v)).zip(s.pforce.chunks_exact(v).zip(s.ptarget.chunks_exact(v)));
    for (((&cur, &f), w), ((x, vel), (force, target))) in slots.zip(vecs) {
        tag |= f & !(particle::ALIVE | particle::HAS_TARGET) != 0 || (f ^ cur) & particle::ALIVE != 0;
        let w = get::<R>(w).unwrap_or(R::ZERO);
        if cur & particle::ALIVE != 0 {
            mass |= w < R::ZERO;
        } else {
            // A removed slot is all zero ([`Particles::kill`]).
            let zero = |c: &[u8]| read::<R, 3>(c).0 == [R::ZERO; 3];
            dirty |= f != 0 || w != R::ZERO || !(zero(x) && zero(vel) && zero(force) && zero(target));
        }
    }
    if tag {
        Err(RestoreError::InvalidTag)
    } else if mass {
        Err(RestoreError::Invalid(Error::InvalidMass))
    } else if dirty {
        Err(RestoreError::DeadSlotNotEmpty)
    } else {
        Ok(())
    }
}

/// Validates the body sections against the world's bodies: the checks of
/// [`Bodies::read_state`] on the saved fields (unit quaternions, meaningful
/// flags, liveness unchanged, sleeping bodies dynamic, at rest, inside the
/// bounds and in an island of this world, removed slots empty).
fn check_bodies<R: Real, A: Access>(bs: &Bodies<'_, R, A>, s: &Sections<'_>, bounds: R) -> Res<()> {
    use body::{ALIVE, HAS_TARGET, NO_SLEEP, SLEEPING};
    if !s.b.iter().all(|a| all_finite::<R>(a)) {
        return Err(RestoreError::NonFinite);
    }
    let n = bs.len();
    let tol = R::from_ratio(1, 100_000).max(R::EPSILON * R::from_int(16));
    let unit = |q: Quat<R>| (q.length_squared() - R::ONE).abs() <= tol;
    let [x, q, xp, qp, v, om, f, t, tx, tq] = s.b;
    let (v3s, q4s) = (3 * R::BYTES, 4 * R::BYTES);
    let poses = x.chunks_exact(v3s).zip(q.chunks_exact(q4s)).zip(xp.chunks_exact(v3s).zip(qp.chunks_exact(q4s)));
    let motion = v.chunks_exact(v3s).zip(om.chunks_exact(v3s)).zip(f.chunks_exact(v3s).zip(t.chunks_exact(v3s)));
    let target = tx.chunks_exact(v3s).zip(tq.chunks_exact(q4s));
    let words = s.btimer.chunks_exact(4).zip(s.bisland.chunks_exact(4));
    let word = |c: &[u8]| {
        let mut a = [0u8; 4];
        for (d, &b) in a.iter_mut().zip(c) {
            *d = b;
        }
        u32::from_le_bytes(a)
    };
    let all = poses.zip(motion).zip(target.zip(words)).zip(s.bflags.iter().zip(bs.flags.iter()));
    for (i, (((((x, q), (xp, qp)), ((v, om), (f, t))), ((tx, tq), (timer, island))), (&fl, &cur))) in all.enumerate() {
        let (x, q, xp, qp) = (to_v3(read(x).0), to_q4(read(q).0), to_v3(read(xp).0), to_q4(read(qp).0));
        let (v, om, f, t) = (to_v3(read(v).0), to_v3(read(om).0), to_v3(read(f).0), to_v3(read(t).0));
        let (tx, tq) = (to_v3(read(tx).0), to_q4(read(tq).0));
        let (timer, island) = (word(timer), word(island));
        if fl & !(ALIVE | HAS_TARGET | SLEEPING | NO_SLEEP) != 0 || (fl ^ cur) & ALIVE != 0 {
            return Err(RestoreError::InvalidTag);
        }
        let sleeping = fl & SLEEPING != 0;
        if fl & ALIVE != 0 {
            if !unit(q) || !unit(qp) || !unit(tq) {
                return Err(RestoreError::Invalid(Error::InvalidSize));
            }
            let dynamic = bs.has_mass(i);
            let inside = x.abs().clamp(Vec3::ZERO, Vec3::splat(bounds)) == x.abs();
            let at_rest = [v, om, f, t] == [Vec3::ZERO; 4] && inside;
            if sleeping && (fl & HAS_TARGET != 0 || !dynamic || island as usize >= n || !at_rest) {
                return Err(RestoreError::InvalidTag);
            }
            if !sleeping && island != 0 {
                return Err(RestoreError::InvalidTag);
            }
        } else {
            let (z, id) = (Vec3::ZERO, Quat::IDENTITY);
            let empty = fl == 0 && timer == 0 && island == 0 && [x, xp, v, om, f, t, tx] == [z; 7] && [q, qp, tq] == [id; 3];
            if !empty {
                return Err(RestoreError::DeadSlotNotEmpty);
            }
        }
    }
    Ok(())
}

/// [`World::load_state`] (one copy per scalar): validate everything, then
/// apply.
fn load_state<R: Real, const RIGID: bool>(
    c: &mut Core<'_, R, Unique>,
    header: &[u8; SAVE_HEADER_BYTES],
    buf: &[u8],
) -> Res<()> {
    let layout = Layout::of::<RIGID, _, _>(c);
    let s = sections::<R>(header, &layout, buf)?;
    // 1. Validate (nothing is written).
    let fixed = read_fixed::<R>(s.fixed)?;
    let passes = fixed.config.passes();
    check_particles(&c.particles, &s)?;
    if RIGID {
        check_bodies(&c.bodies, &s, fixed.config.bounds)?;
    }
    if !all_finite::<R>(s.attach) {
        return Err(RestoreError::NonFinite);
    }
    if RIGID {
        for (j, d) in motors(c.joints.slots()).zip(s.motors.chunks_exact(motor_bytes::<R>())) {
            set_motor(&mut j.clone(), d, passes)?;
        }
    }
    // 2. Apply: cannot fail (the same checks passed on the same bytes).
    *c.frame = fixed.frame;
    *c.last_stats = fixed.stats;
    *c.config = fixed.config;
    *c.group_damping = fixed.damping;
    let ps = &mut c.particles;
    get_items(s.px, &mut ps.x[..], to_v3);
    for (p, &x) in ps.p.iter_mut().zip(ps.x.iter()) {
        *p = x;
    }
    get_items(s.pv, &mut ps.v[..], to_v3);
    get_items(s.pw, &mut ps.w[..], |[w]| w);
    get_items(s.pforce, &mut ps.force[..], to_v3);
    get_items(s.ptarget, &mut ps.target[..], to_v3);
    for (d, &f) in ps.flags.iter_mut().zip(s.pflags) {
        *d = f;
    }
    if RIGID {
        let bs = &mut c.bodies;
        let [x, q, xp, qp, v, om, f, t, tx, tq] = s.b;
        get_items(x, &mut bs.x[..], to_v3);
        get_items(q, &mut bs.q[..], to_q4);
        get_items(xp, &mut bs.x_prev[..], to_v3);
        get_items(qp, &mut bs.q_prev[..], to_q4);
        get_items(v, &mut bs.v[..], to_v3);
        get_items(om, &mut bs.omega[..], to_v3);
        get_items(f, &mut bs.force[..], to_v3);
        get_items(t, &mut bs.torque[..], to_v3);
        get_items(tx, &mut bs.target_x[..], to_v3);
        get_items(tq, &mut bs.target_q[..], to_q4);
        for (d, &fl) in bs.flags.iter_mut().zip(s.bflags) {
            *d = fl;
        }
        for (arr, src) in [(&mut bs.sleep_timer[..], s.btimer), (&mut bs.island[..], s.bisland)] {
            for (d, c) in arr.iter_mut().zip(src.chunks_exact(4)) {
                let mut a = [0u8; 4];
                for (x, &b) in a.iter_mut().zip(c) {
                    *x = b;
                }
                *d = u32::from_le_bytes(a);
            }
        }
    }
    let targets = c.constraints.slots_mut().iter_mut().filter_map(|s| match &mut s.item {
        Some(Constraint::Attachment(a)) => Some(&mut a.target),
        _ => None,
    });
    for (t, d) in targets.zip(s.attach.chunks_exact(attachment_bytes::<R>())) {
        *t = to_v3(read(d).0);
    }
    if RIGID {
        let joints = c.joints.slots_mut().iter_mut().filter_map(|s| match &mut s.item {
            Some(j @ (Joint::Hinge(_) | Joint::Prismatic(_))) => Some(j),
            _ => None,
        });
        for (j, d) in joints.zip(s.motors.chunks_exact(motor_bytes::<R>())) {
            let _ = set_motor(j, d, passes);
        }
    }
    // The constraints' and joints' `k'` follow the loaded pass count.
    c.refresh_stiffness::<RIGID>();
    Ok(())
}
