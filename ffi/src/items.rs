//! Calls that take no scalar value and apply to worlds of every class:
//! removing items, body sleep.

use crate::class::{world_mut, world_ref, SmolpbdWorld};
use crate::ptr::{out, out_opt};
use crate::status::Status;
use crate::types::{Applied, BodyHandle, ColliderHandle, ConstraintHandle, JointHandle, ParticleHandle};

/// Removes a particle and every constraint and attachment that uses it;
/// stores how many went with it in `*out_removed` (may be NULL).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_remove(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    out_removed: *mut u32,
) -> Status {
    world_mut!(world, |w| {
        let o = out_opt(out_removed)?;
        let n = w.remove_particle(particle.into())?;
        if let Some(o) = o {
            o.put(n);
        }
        Ok(())
    })
}

/// Removes a constraint.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_constraint_remove(world: *mut SmolpbdWorld, constraint: ConstraintHandle) -> Status {
    world_mut!(world, |w| {
        w.remove_constraint(constraint.into())?;
        Ok(())
    })
}

/// Removes a static collider (and wakes every sleeping body).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_collider_remove(world: *mut SmolpbdWorld, collider: ColliderHandle) -> Status {
    world_mut!(world, |w| {
        w.remove_collider(collider.into())?;
        Ok(())
    })
}

/// Removes a body and every joint that uses it; stores how many joints
/// went with it in `*out_removed` (may be NULL).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_remove(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    out_removed: *mut u32,
) -> Status {
    world_mut!(world, |w| {
        let o = out_opt(out_removed)?;
        let n = w.remove_body(body.into())?;
        if let Some(o) = o {
            o.put(n);
        }
        Ok(())
    })
}

/// Stores 1 if the body sleeps, else 0.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_is_sleeping(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_sleeping: *mut u8,
) -> Status {
    world_ref!(world, |w| {
        let o = out(out_sleeping)?;
        o.put(w.is_body_sleeping(body.into())? as u8);
        Ok(())
    })
}

/// Wakes a body and its island.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_wake(world: *mut SmolpbdWorld, body: BodyHandle) -> Status {
    world_mut!(world, |w| {
        w.wake_body(body.into())?;
        Ok(())
    })
}

/// Stores 1 if the body may sleep (the default), 0 if it never does.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_can_sleep(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_can_sleep: *mut u8,
) -> Status {
    world_ref!(world, |w| {
        let o = out(out_can_sleep)?;
        o.put(w.body_can_sleep(body.into())? as u8);
        Ok(())
    })
}

/// Whether a body may sleep (`1`, the default) or never (`0`; wakes it).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_set_can_sleep(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    can_sleep: u8,
) -> Status {
    world_mut!(world, |w| {
        let can = match can_sleep {
            0 => false,
            1 => true,
            _ => return Err(Status::InvalidArgument),
        };
        w.set_body_can_sleep(body.into(), can)?;
        Ok(())
    })
}

/// Removes a joint.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_joint_remove(world: *mut SmolpbdWorld, joint: JointHandle) -> Status {
    world_mut!(world, |w| {
        w.remove_joint(joint.into())?;
        Ok(())
    })
}

/// Decodes one input from the start of `buf` (`len` bytes: what a peer's
/// `smolpbd_input_encode*` wrote, in the world's scalar) and applies it
/// (`World::apply`); stores the bytes it took in `*out_used` (so a message
/// of several inputs is applied by repeated calls) and what it did in
/// `*out_applied` (either may be NULL). Malformed bytes (`TRUNCATED`,
/// `INVALID_TAG`, `NON_FINITE`) or an input the world rejects (a stale
/// handle, a bad value) change nothing. Works on worlds of every class.
///
/// # Safety
/// See `smolpbd_world_end`; `buf` NULL or `len` readable bytes; the outputs
/// NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_apply_input(
    world: *mut SmolpbdWorld,
    buf: *const u8,
    len: usize,
    out_used: *mut usize,
    out_applied: *mut Applied,
) -> Status {
    world_mut!(world, |w| {
        let (ou, oa) = (out_opt(out_used)?, out_opt(out_applied)?);
        // SAFETY: NULL or `len` readable bytes by the contract.
        let b = unsafe { crate::ptr::bytes(buf, len) }?;
        if b.is_empty() && buf.is_null() {
            return Err(Status::NullPointer);
        }
        let (n, a) = w.apply_encoded(b)?;
        if let Some(o) = ou {
            o.put(n);
        }
        if let Some(o) = oa {
            o.put(Applied::of(a));
        }
        Ok(())
    })
}
