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

mod codec;
mod load;
mod save;

use crate::config::WorldConfig;
use crate::constants::DAMPING_GROUPS;
use crate::constraint::Constraint;
use crate::engine::Core;
use crate::joint::Joint;
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::{RestoreError, SnapshotError};
use crate::state::{Fnv1a, StateSink};
use crate::store::Access;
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

/// Folds a structural change into the topology fingerprint `topology`
/// ([`World::fold_topology`], for the capacity-free `add_*` code).
pub(crate) fn fold_topology(topology: &mut u64, op: Topo, index: u32, generation: u32, item: impl FnOnce(&mut Fnv1a)) {
    let mut h = Fnv1a(*topology ^ Fnv1a::OFFSET);
    h.put_u8(op as u8);
    h.put_u32(index);
    h.put_u32(generation);
    item(&mut h);
    *topology = h.0;
}

pub(super) type Res<T> = core::result::Result<T, RestoreError>;

/// Bytes of the fixed part of the payload.
pub(super) const fn fixed_bytes<R: Real>() -> usize {
    8 + 5 * 4 + WorldConfig::<R>::STATE_BYTES + DAMPING_GROUPS * R::BYTES
}
/// Bytes per particle slot.
pub(super) const fn particle_bytes<R: Real>() -> usize {
    13 * R::BYTES + 1
}
/// Bytes per body slot.
pub(super) const fn body_bytes<R: Real>() -> usize {
    33 * R::BYTES + 9
}
/// Bytes per attachment.
pub(super) const fn attachment_bytes<R: Real>() -> usize {
    3 * R::BYTES
}
/// Bytes per motor (hinge or slider).
pub(super) const fn motor_bytes<R: Real>() -> usize {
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
        fold_topology(&mut self.topology, op, index, generation, item);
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
        crate::with_core!(&self, c => save::write_state::<R, RIGID>(&c, header, buf))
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
        crate::with_core!(self, c => load::load_state::<R, RIGID>(&mut c, &header, buf))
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
pub(super) fn put_at(h: &mut [u8], at: usize, src: &[u8]) {
    for (d, &b) in h.iter_mut().skip(at).zip(src) {
        *d = b;
    }
}

/// The section sizes of a world's save state.
pub(super) struct Layout {
    pub(super) particles: usize,
    pub(super) bodies: usize,
    pub(super) attachments: usize,
    pub(super) motors: usize,
    pub(super) total: usize,
}

impl Layout {
    pub(super) fn of<const RIGID: bool, R: Real, A: Access>(c: &Core<'_, R, A>) -> Self {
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

pub(super) fn attachments<R: Real>(slots: &[crate::handle::Slot<Constraint<R>>]) -> impl Iterator<Item = &Vec3<R>> {
    slots.iter().filter_map(|s| match &s.item {
        Some(Constraint::Attachment(a)) => Some(&a.target),
        _ => None,
    })
}

pub(super) fn motors<R: Real>(slots: &[crate::handle::Slot<Joint<R>>]) -> impl Iterator<Item = &Joint<R>> {
    slots.iter().filter_map(|s| match &s.item {
        Some(j @ (Joint::Hinge(_) | Joint::Prismatic(_))) => Some(j),
        _ => None,
    })
}
