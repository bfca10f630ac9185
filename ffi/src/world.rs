//! World life cycle, configuration, step, hash, snapshots and save states.

use crate::class::{layout, world_mut, world_ref, SmolpbdWorld};
use crate::ptr::{bytes, bytes_mut, out, out_opt};
use crate::status::Status;
use crate::types::StepStats;

/// Facts of a capacity class (`smolpbd_class_get_info`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClassInfo {
    /// Exact storage bytes of a world of this class in this build (at most
    /// the class's `SMOLPBD_<CLASS>_WORLD_BYTES`).
    pub world_bytes: usize,
    /// Alignment the storage needs (at most `SMOLPBD_WORLD_ALIGN`).
    pub world_align: usize,
    /// Largest `smolpbd_world_snapshot` of this class, bytes.
    pub snapshot_max_bytes: usize,
    /// Largest `smolpbd_world_save_state` of this class, bytes.
    pub save_state_max_bytes: usize,
    /// Particle capacity.
    pub particles: u32,
    /// Constraint capacity.
    pub constraints: u32,
    /// Particle contacts per substep.
    pub contacts: u32,
    /// Static colliders.
    pub colliders: u32,
    /// Rigid bodies.
    pub bodies: u32,
    /// Joints.
    pub joints: u32,
    /// Body contacts per detection.
    pub body_contacts: u32,
}

/// Number of live items of each kind (`smolpbd_world_counts`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Live particles.
    pub particles: u32,
    /// Constraints.
    pub constraints: u32,
    /// Colliders.
    pub colliders: u32,
    /// Bodies.
    pub bodies: u32,
    /// Joints.
    pub joints: u32,
}

/// The length a snapshot or save state wrote, or on `BufferTooSmall` the
/// length it needs, into `o`; the two buffer-writing calls share it.
fn written(r: Result<usize, smolpbd::SnapshotError>, o: crate::ptr::Out<usize>) -> Result<(), Status> {
    match r {
        Ok(n) => {
            o.put(n);
            Ok(())
        }
        Err(smolpbd::SnapshotError::BufferTooSmall { needed }) => {
            o.put(needed);
            Err(Status::BufferTooSmall)
        }
        Err(e) => Err(e.into()),
    }
}

fn caps(class: u32) -> Option<smolpbd::Capacities> {
    use crate::class::*;
    // (the shape is the low nibble: the same capacities in every scalar)
    match class & 15 {
        SMOLPBD_CLASS_SMALL => Some(SMALL),
        SMOLPBD_CLASS_MEDIUM => Some(MEDIUM),
        SMOLPBD_CLASS_RIGID => Some(RIGID),
        SMOLPBD_CLASS_MIXED => Some(MIXED),
        _ => None,
    }
}

/// Writes the facts of `class` (`SMOLPBD_CLASS_*`): storage size and
/// alignment, largest snapshot and save state, capacities.
///
/// # Safety
/// `out` is NULL or points to a writable `smolpbd_class_info`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_class_get_info(class: u32, out_info: *mut ClassInfo) -> Status {
    Status::of((|| {
        let o = out(out_info)?;
        let (world_bytes, world_align, snapshot_max_bytes, save_state_max_bytes) = layout(class)?;
        let c = caps(class).ok_or(Status::UnknownClass)?;
        o.put(ClassInfo {
            world_bytes,
            world_align,
            snapshot_max_bytes,
            save_state_max_bytes,
            particles: c.particles as u32,
            constraints: c.constraints as u32,
            contacts: c.contacts as u32,
            colliders: c.colliders as u32,
            bodies: c.bodies as u32,
            joints: c.joints as u32,
            body_contacts: c.body_contacts as u32,
        });
        Ok(())
    })())
}

/// Marks the world's storage as no longer a world: later calls with this
/// pointer return `SMOLPBD_STATUS_NOT_A_WORLD`. The storage may then be
/// reused for anything.
///
/// # Safety
/// `world` is NULL or a pointer from `smolpbd_world_init`, used by one
/// call at a time (ffi/README.md "Storage and safety"; the same for every
/// `world` argument below).
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_end(world: *mut SmolpbdWorld) -> Status {
    world_mut!(world, |_w| { Ok(()) }).then(|| {
        // SAFETY: a valid world (just checked): its first word is the magic.
        unsafe { core::ptr::write(world as *mut u32, 0) };
    })
}

impl Status {
    /// Runs `f` if `self` is `Ok`; returns `self`.
    fn then(self, f: impl FnOnce()) -> Status {
        if self == Status::Ok {
            f();
        }
        self
    }
}

/// Stores the world's class (`SMOLPBD_CLASS_*`).
///
/// # Safety
/// See `smolpbd_world_end`; `out_class` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_class(world: *const SmolpbdWorld, out_class: *mut u32) -> Status {
    world_ref!(world, |_w| {
        // SAFETY: a valid world (resolved): its second word is the class.
        let class = unsafe { core::ptr::read((world as *const u32).add(1)) };
        out(out_class)?.put(class);
        Ok(())
    })
}

/// Advances the world by one step (`dt`, in `substeps` substeps) and stores
/// its statistics in `*out_stats` (may be NULL). `INVALID_CONFIG` (nothing
/// done) if the configuration is out of range.
///
/// # Safety
/// See `smolpbd_world_end`; `out_stats` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_step(world: *mut SmolpbdWorld, out_stats: *mut StepStats) -> Status {
    world_mut!(world, |w| {
        let o = out_opt(out_stats)?;
        let stats = w.step()?;
        if let Some(o) = o {
            o.put(stats.into());
        }
        Ok(())
    })
}

/// Stores the statistics of the last step.
///
/// # Safety
/// See `smolpbd_world_end`; `out_stats` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_last_stats(world: *const SmolpbdWorld, out_stats: *mut StepStats) -> Status {
    world_ref!(world, |w| {
        out(out_stats)?.put(w.last_stats().into());
        Ok(())
    })
}

/// Stores the number of steps taken since the world was made or reset.
///
/// # Safety
/// See `smolpbd_world_end`; `out_frame` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_frame(world: *const SmolpbdWorld, out_frame: *mut u64) -> Status {
    world_ref!(world, |w| {
        out(out_frame)?.put(w.frame());
        Ok(())
    })
}

/// Stores the state hash: 64-bit FNV-1a over all state that influences the
/// future, the same on every target for the same calls (the determinism
/// contract). Equal to the Rust `World::state_hash` of the same calls.
///
/// # Safety
/// See `smolpbd_world_end`; `out_hash` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_state_hash(world: *const SmolpbdWorld, out_hash: *mut u64) -> Status {
    world_ref!(world, |w| {
        out(out_hash)?.put(w.state_hash());
        Ok(())
    })
}

/// Stores the number of live items of each kind.
///
/// # Safety
/// See `smolpbd_world_end`; `out_counts` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_counts(world: *const SmolpbdWorld, out_counts: *mut Counts) -> Status {
    world_ref!(world, |w| {
        out(out_counts)?.put(Counts {
            particles: w.particle_count() as u32,
            constraints: w.constraint_count() as u32,
            colliders: w.colliders().count() as u32,
            bodies: w.body_count() as u32,
            joints: w.joint_count() as u32,
        });
        Ok(())
    })
}

/// Writes a snapshot (the whole world, validated and CRC-checked on
/// restore; the README's "Snapshots") into `buf` (`cap` bytes) and stores
/// its length in `*out_len`. `BUFFER_TOO_SMALL`: `*out_len` is the length
/// needed, the world unchanged, `buf` unspecified. `buf` may be NULL when
/// `cap` is 0 (to ask for the length).
///
/// # Safety
/// See `smolpbd_world_end`; `buf` is NULL or `cap` writable bytes outside
/// the world; `out_len` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_snapshot(
    world: *const SmolpbdWorld,
    buf: *mut u8,
    cap: usize,
    out_len: *mut usize,
) -> Status {
    world_ref!(world, |w| {
        let o = out(out_len)?;
        // SAFETY: NULL or `cap` writable bytes by the contract.
        let b = unsafe { bytes_mut(buf, cap) }?;
        written(w.snapshot(b), o)
    })
}

/// Replaces the world with the snapshot `buf` (`len` bytes, exactly what
/// `smolpbd_world_snapshot` wrote, from a world of the same class and
/// library version). Everything is checked first; on any error the world
/// is unchanged.
///
/// # Safety
/// See `smolpbd_world_end`; `buf` is NULL or `len` readable bytes.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_restore(world: *mut SmolpbdWorld, buf: *const u8, len: usize) -> Status {
    world_mut!(world, |w| {
        // SAFETY: NULL or `len` readable bytes by the contract.
        let b = unsafe { bytes(buf, len) }?;
        if b.is_empty() && buf.is_null() {
            return Err(Status::NullPointer);
        }
        w.restore(b)?;
        Ok(())
    })
}

/// Checks whether the `len` bytes at `buf` are a snapshot that
/// `smolpbd_world_restore` would accept into a world of `class` (every
/// check of a restore, no world needed, nothing changed): `OK` or the code
/// the restore would return.
///
/// # Safety
/// `buf` is NULL or `len` readable bytes.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_snapshot_check(class: u32, buf: *const u8, len: usize) -> Status {
    Status::of((|| {
        // SAFETY: NULL or `len` readable bytes by the contract.
        let b = unsafe { bytes(buf, len) }?;
        if b.is_empty() && buf.is_null() {
            return Err(Status::NullPointer);
        }
        use crate::class::*;
        match class {
            #[cfg(feature = "class-small")]
            SMOLPBD_CLASS_SMALL => SmallWorld::check_snapshot(b)?,
            #[cfg(feature = "class-medium")]
            SMOLPBD_CLASS_MEDIUM => MediumWorld::check_snapshot(b)?,
            #[cfg(feature = "class-rigid")]
            SMOLPBD_CLASS_RIGID => RigidWorld::check_snapshot(b)?,
            #[cfg(feature = "class-mixed")]
            SMOLPBD_CLASS_MIXED => MixedWorld::check_snapshot(b)?,
            #[cfg(all(feature = "q16", feature = "class-small"))]
            SMOLPBD_CLASS_SMALL_Q16 => SmallQ16World::check_snapshot(b)?,
            #[cfg(all(feature = "q16", feature = "class-medium"))]
            SMOLPBD_CLASS_MEDIUM_Q16 => MediumQ16World::check_snapshot(b)?,
            #[cfg(all(feature = "q16", feature = "class-rigid"))]
            SMOLPBD_CLASS_RIGID_Q16 => RigidQ16World::check_snapshot(b)?,
            #[cfg(all(feature = "q16", feature = "class-mixed"))]
            SMOLPBD_CLASS_MIXED_Q16 => MixedQ16World::check_snapshot(b)?,
            #[cfg(all(feature = "q32", feature = "class-small"))]
            SMOLPBD_CLASS_SMALL_Q32 => SmallQ32World::check_snapshot(b)?,
            #[cfg(all(feature = "q32", feature = "class-medium"))]
            SMOLPBD_CLASS_MEDIUM_Q32 => MediumQ32World::check_snapshot(b)?,
            #[cfg(all(feature = "q32", feature = "class-rigid"))]
            SMOLPBD_CLASS_RIGID_Q32 => RigidQ32World::check_snapshot(b)?,
            #[cfg(all(feature = "q32", feature = "class-mixed"))]
            SMOLPBD_CLASS_MIXED_Q32 => MixedQ32World::check_snapshot(b)?,
            _ => return Err(Status::UnknownClass),
        }
        Ok(())
    })())
}

/// Stores the exact length of a save state of the world now (it changes
/// only when items are added or removed).
///
/// # Safety
/// See `smolpbd_world_end`; `out_len` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_state_size(world: *const SmolpbdWorld, out_len: *mut usize) -> Status {
    world_ref!(world, |w| {
        out(out_len)?.put(w.state_size());
        Ok(())
    })
}

/// Writes a rollback save state (the dynamic state only, for
/// `smolpbd_world_load_state` into this same world; the README's "Rollback
/// save states") into `buf` and stores its length in `*out_len`.
/// `BUFFER_TOO_SMALL`: `*out_len` is the length needed, nothing written.
///
/// # Safety
/// See `smolpbd_world_snapshot`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_save_state(
    world: *const SmolpbdWorld,
    buf: *mut u8,
    cap: usize,
    out_len: *mut usize,
) -> Status {
    world_ref!(world, |w| {
        let o = out(out_len)?;
        // SAFETY: NULL or `cap` writable bytes by the contract.
        let b = unsafe { bytes_mut(buf, cap) }?;
        written(w.save_state(b), o)
    })
}

/// Loads a save state written by `smolpbd_world_save_state` of this world
/// (or of one built by the same calls). `TOPOLOGY_CHANGED` if items were
/// added or removed since; every value is checked first, and on any error
/// the world is unchanged.
///
/// # Safety
/// See `smolpbd_world_restore`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_load_state(world: *mut SmolpbdWorld, buf: *const u8, len: usize) -> Status {
    world_mut!(world, |w| {
        // SAFETY: NULL or `len` readable bytes by the contract.
        let b = unsafe { bytes(buf, len) }?;
        if b.is_empty() && buf.is_null() {
            return Err(Status::NullPointer);
        }
        w.load_state(b)?;
        Ok(())
    })
}
