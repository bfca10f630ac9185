//! Particles, particle constraints and static colliders.

use crate::api_f32::desc::ColliderDesc;
use crate::api_f32::values::{stiffness, ParticleDesc, Vec3};
use crate::class::{world_mut_f32, world_ref_f32, SmolpbdWorld};
use crate::ptr::{out, read};
use crate::scalar::f32 as sc;
use crate::status::Status;
use crate::types::{distance_kind, ColliderHandle, ConstraintHandle, ParticleHandle};

/// Fills `*out_desc` with a particle of mass 1 kg and radius 0 at rest at
/// `position`, in no damping group (`ParticleDesc::new`).
///
/// # Safety
/// `out_desc` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_desc_default(position: Vec3, out_desc: *mut ParticleDesc) -> Status {
    Status::of((|| {
        out(out_desc)?.put(smolpbd::ParticleDesc::<sc::R>::new(position.into()).into());
        Ok(())
    })())
}

/// The unit vector along `v` (zero for a vector too short to normalise),
/// computed as the Rust API's `Vec3::normalize` does: the same bits on
/// every target, so C set-up code can build a scene exactly as Rust does.
#[no_mangle]
pub extern "C" fn smolpbd_vec3_normalize(v: Vec3) -> Vec3 {
    smolpbd::Vec3::<sc::R>::from(v).normalize().into()
}

/// Adds a particle (validated: finite, `inv_mass ≥ 0`, `radius ≥ 0`,
/// `group ≤ 16`) and stores its handle. A new item takes the lowest free
/// slot.
///
/// # Safety
/// `world`: see `smolpbd_world_end`; `desc` NULL or readable; `out_handle`
/// NULL or writable (the same for every function of this file).
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_add(
    world: *mut SmolpbdWorld,
    desc: *const ParticleDesc,
    out_handle: *mut ParticleHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        // SAFETY: NULL or readable by the contract.
        let d = unsafe { read(desc) }?;
        o.put(w.add_particle(d.into())?.into());
        Ok(())
    })
}

/// Stores a particle's position, m.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_position(
    world: *const SmolpbdWorld,
    particle: ParticleHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.position(particle.into())?.into());
        Ok(())
    })
}
/// Stores a particle's velocity, m/s.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_velocity(
    world: *const SmolpbdWorld,
    particle: ParticleHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.velocity(particle.into())?.into());
        Ok(())
    })
}
/// Stores a particle's inverse mass, 1/kg.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_inv_mass(
    world: *const SmolpbdWorld,
    particle: ParticleHandle,
    out_value: *mut f32,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(sc::c(w.inv_mass(particle.into())?));
        Ok(())
    })
}
/// Stores a particle's collision radius, m.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_radius(
    world: *const SmolpbdWorld,
    particle: ParticleHandle,
    out_value: *mut f32,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(sc::c(w.radius(particle.into())?));
        Ok(())
    })
}
/// Teleports a particle (its velocity is kept).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_set_position(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    value: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_position(particle.into(), value.into())?;
        Ok(())
    })
}
/// Sets a particle's velocity, m/s.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_set_velocity(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    value: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_velocity(particle.into(), value.into())?;
        Ok(())
    })
}
/// Sets a particle's inverse mass, 1/kg (`≥ 0`; 0 makes it static or kinematic).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_set_inv_mass(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    value: f32,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_inv_mass(particle.into(), sc::r(value))?;
        Ok(())
    })
}
/// Adds a force, N, applied during the next step (then cleared).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_apply_force(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    value: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.apply_force(particle.into(), value.into())?;
        Ok(())
    })
}
/// Applies an impulse, N s, now (`v += w j`).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_apply_impulse(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    value: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.apply_impulse(particle.into(), value.into())?;
        Ok(())
    })
}
/// Moves a kinematic (infinite-mass) particle to `value` over the next
/// step; `WRONG_KIND` for a particle with mass.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_set_kinematic_target(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    value: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_kinematic_target(particle.into(), value.into())?;
        Ok(())
    })
}

// ----- constraints -------------------------------------------------------

/// Adds a distance constraint between `a` and `b` whose rest length is
/// their current distance. `kind`: `SMOLPBD_DISTANCE_*`; `stiffness`: PBD
/// `[0, 1]` (1: rigid).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_distance_add(
    world: *mut SmolpbdWorld,
    a: ParticleHandle,
    b: ParticleHandle,
    kind: u32,
    k: f32,
    out_handle: *mut ConstraintHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        let kind = distance_kind(kind)?;
        o.put(w.add_distance(a.into(), b.into(), kind, stiffness(k))?.into());
        Ok(())
    })
}

/// Adds a distance constraint with the rest length `rest` (m, `≥ 0`).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_distance_add_with_rest(
    world: *mut SmolpbdWorld,
    a: ParticleHandle,
    b: ParticleHandle,
    rest: f32,
    kind: u32,
    k: f32,
    out_handle: *mut ConstraintHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        let kind = distance_kind(kind)?;
        o.put(w.add_distance_with_rest(a.into(), b.into(), sc::r(rest), kind, stiffness(k))?.into());
        Ok(())
    })
}

/// Attaches particle `a` to the world point `target` (move it with
/// `smolpbd_attachment_set_target`).
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_attachment_add(
    world: *mut SmolpbdWorld,
    a: ParticleHandle,
    target: Vec3,
    k: f32,
    out_handle: *mut ConstraintHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        o.put(w.add_attachment(a.into(), target.into(), stiffness(k))?.into());
        Ok(())
    })
}

/// Moves an attachment's target point; `WRONG_KIND` for another constraint.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_attachment_set_target(
    world: *mut SmolpbdWorld,
    attachment: ConstraintHandle,
    target: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_attachment_target(attachment.into(), target.into())?;
        Ok(())
    })
}

/// Adds isometric bending across the edge `e0–e1` shared by the triangles
/// `(e0, e1, o0)` and `(e1, e0, o1)`; the rest shape is flat.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_bending_add(
    world: *mut SmolpbdWorld,
    e0: ParticleHandle,
    e1: ParticleHandle,
    o0: ParticleHandle,
    o1: ParticleHandle,
    k: f32,
    out_handle: *mut ConstraintHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        o.put(w.add_bending(e0.into(), e1.into(), o0.into(), o1.into(), stiffness(k))?.into());
        Ok(())
    })
}

/// Adds a tetrahedral volume constraint; the rest volume is the current one.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_volume_add(
    world: *mut SmolpbdWorld,
    a: ParticleHandle,
    b: ParticleHandle,
    c: ParticleHandle,
    d: ParticleHandle,
    k: f32,
    out_handle: *mut ConstraintHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        o.put(w.add_volume(a.into(), b.into(), c.into(), d.into(), stiffness(k))?.into());
        Ok(())
    })
}

// ----- colliders ---------------------------------------------------------

/// Adds a static collider (validated and normalised: see
/// `smolpbd_collider_desc`); wakes every sleeping body.
///
/// # Safety
/// See `smolpbd_particle_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_collider_add(
    world: *mut SmolpbdWorld,
    desc: *const ColliderDesc,
    out_handle: *mut ColliderHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        // SAFETY: NULL or readable by the contract.
        let d = unsafe { read(desc) }?.to_core()?;
        o.put(w.add_collider(d)?.into());
        Ok(())
    })
}
