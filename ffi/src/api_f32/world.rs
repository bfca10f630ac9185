//! A world's scalar-typed life cycle: make one of a class of this scalar,
//! reset it, its configuration and damping groups.

use crate::api_f32::values::Config;
use crate::class::{world_mut_f32, world_ref_f32, SmolpbdWorld};
use crate::ptr::{out, read};
use crate::scalar::f32 as sc;
use crate::status::Status;
use smolpbd::WorldConfig;

/// Writes the default configuration (README "The step") into `*out`.
///
/// # Safety
/// `out` is NULL or points to a writable `smolpbd_config`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_config_default(out_config: *mut Config) -> Status {
    Status::of((|| {
        out(out_config)?.put(WorldConfig::<sc::R>::default().into());
        Ok(())
    })())
}

/// Makes an empty world of `class` with configuration `*config` in the
/// caller's storage `mem` (`len` bytes, at least the class's
/// `world_bytes`, aligned to `SMOLPBD_WORLD_ALIGN`) and stores its handle
/// (the address `mem`) in `*out_world`. The world is built in place: it
/// never passes through the stack, so `mem` can be a `static` buffer in
/// `.bss`. `config` may be NULL for the defaults.
///
/// Errors (nothing written): `NULL_POINTER`, `MISALIGNED`,
/// `UNKNOWN_CLASS`, `WRONG_SCALAR` (a class of another scalar: use that
/// scalar's `smolpbd_world_init*`), `BUFFER_TOO_SMALL`, `INVALID_CONFIG` / `NON_FINITE` /
/// `INVALID_ARGUMENT` for a bad configuration.
///
/// A world holds no pointers and owns no resources: it may be copied with
/// `memcpy` to other storage of the same alignment, and forgotten without a
/// call (`smolpbd_world_end` only marks the storage as no longer a world).
///
/// # Safety
/// `mem` is NULL or points to `len` writable bytes that nothing else uses
/// while the world lives; `config` is NULL or points to a readable
/// `smolpbd_config`; `out_world` is NULL or points to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_init(
    mem: *mut core::ffi::c_void,
    len: usize,
    class: u32,
    config: *const Config,
    out_world: *mut *mut SmolpbdWorld,
) -> Status {
    Status::of((|| {
        let o = out(out_world)?;
        if mem.is_null() {
            return Err(Status::NullPointer);
        }
        let (size, align, _, _) = crate::class::layout(class)?;
        if crate::class::scalar_of(class) != sc::KIND {
            return Err(Status::WrongScalar);
        }
        if !(mem as usize).is_multiple_of(align.max(crate::class::SMOLPBD_WORLD_ALIGN)) {
            return Err(Status::Misaligned);
        }
        if len < size {
            return Err(Status::BufferTooSmall);
        }
        let cfg = if config.is_null() {
            WorldConfig::<sc::R>::default()
        } else {
            // SAFETY: non-null here; readable by the contract.
            unsafe { read(config) }?.to_core()?
        };
        cfg.validate()?;
        // SAFETY: `mem` is non-null, aligned for the class's Slot and at
        // least its size (checked above), writable and ours by the
        // contract. All-zero bytes are a valid Slot: the header words are
        // integers and the world's zero bytes are `World::zeroed()` (a
        // guarantee of the core, tested in its tests/storage.rs), so after
        // `write_bytes` the storage holds an initialised value and may be
        // referenced.
        unsafe {
            core::ptr::write_bytes(mem as *mut u8, 0, size);
        }
        crate::class::init_f32(mem, class, cfg);
        o.put(mem as *mut SmolpbdWorld);
        Ok(())
    })())
}

/// Empties the world and sets its configuration (`NULL`: the defaults), in
/// place; `World::reset`. On a bad configuration nothing changes.
///
/// # Safety
/// See `smolpbd_world_end`; `config` is NULL or readable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_reset(world: *mut SmolpbdWorld, config: *const Config) -> Status {
    world_mut_f32!(world, |w| {
        let cfg = if config.is_null() {
            WorldConfig::default()
        } else {
            // SAFETY: non-null; readable by the contract.
            unsafe { read(config) }?.to_core()?
        };
        w.reset(cfg)?;
        Ok(())
    })
}

/// Replaces the configuration (validated; `World::set_config`).
///
/// # Safety
/// See `smolpbd_world_end`; `config` is NULL or readable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_set_config(world: *mut SmolpbdWorld, config: *const Config) -> Status {
    world_mut_f32!(world, |w| {
        // SAFETY: NULL or readable by the contract.
        let cfg = unsafe { read(config) }?.to_core()?;
        w.set_config(cfg)?;
        Ok(())
    })
}

/// Stores the configuration.
///
/// # Safety
/// See `smolpbd_world_end`; `out_config` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_config(world: *const SmolpbdWorld, out_config: *mut Config) -> Status {
    world_ref_f32!(world, |w| {
        out(out_config)?.put((*w.config()).into());
        Ok(())
    })
}

/// Sets the rigid-mode damping of particle group `group` (`1..=16`) to `k`
/// (`[0, 1]`, the fraction of non-rigid motion removed per step).
///
/// # Safety
/// See `smolpbd_world_end`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_set_group_damping(world: *mut SmolpbdWorld, group: u8, k: f32) -> Status {
    world_mut_f32!(world, |w| {
        w.set_group_damping(group, sc::r(k))?;
        Ok(())
    })
}
