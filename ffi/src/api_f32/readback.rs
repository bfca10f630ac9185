//! Reading the world back: the contacts of the last step, a constraint's
//! and a joint's settings and readings.

use crate::api_f32::desc::{pbd, JointDesc};
use crate::api_f32::values::Vec3;
use crate::class::{world_ref_f32, SmolpbdWorld};
use crate::ptr::out;
use crate::scalar::f32 as sc;
use crate::status::Status;
use crate::types::*;
use smolpbd::{BodyContactTarget, Constraint, ContactTarget, DistanceKind};

/// One particle contact of the last substep (`smolpbd_world_contacts`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// The particle's slot (the `index` of its handle).
    pub particle: u32,
    /// `SMOLPBD_CONTACT_COLLIDER` or `SMOLPBD_CONTACT_PARTICLE`.
    pub other_kind: u32,
    /// The collider's or the other particle's slot (a higher slot than `particle`).
    pub other: u32,
    /// Unit normal, from the other side toward the particle.
    pub normal: Vec3,
    /// Accumulated normal correction of the substep, m (0: speculative, did not act).
    pub normal_correction: f32,
}

/// One body contact of the last detection (`smolpbd_world_body_contacts`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyContact {
    /// The body's slot (the `index` of its handle).
    pub body: u32,
    /// `SMOLPBD_CONTACT_COLLIDER` (`other` = `SMOLPBD_NO_INDEX`),
    /// `SMOLPBD_CONTACT_BODY` or `SMOLPBD_CONTACT_PARTICLE`.
    pub other_kind: u32,
    /// The other body's or particle's slot.
    pub other: u32,
    /// Unit normal, from the other side toward the body.
    pub normal: Vec3,
    /// Accumulated normal multiplier of the last substep, m (0: did not act).
    pub normal_correction: f32,
}

/// Copies `items` (of known count `n`) into the caller's array `buf` of
/// `cap` entries and stores `n` in `*out_len`; `BUFFER_TOO_SMALL` (nothing
/// copied, `*out_len` = `n`) when `cap < n`.
///
/// # Safety
/// `buf` is NULL or points to `cap` writable `T`s outside the world.
unsafe fn copy_out<T>(
    n: usize,
    items: impl Iterator<Item = T>,
    buf: *mut T,
    cap: usize,
    out_len: *mut usize,
) -> Result<(), Status> {
    let o = out(out_len)?;
    if n > cap {
        o.put(n);
        return Err(Status::BufferTooSmall);
    }
    if n > 0 {
        if buf.is_null() {
            return Err(Status::NullPointer);
        }
        if !buf.is_aligned() {
            return Err(Status::Misaligned);
        }
        for (i, item) in items.take(n).enumerate() {
            // SAFETY: `i < n ≤ cap`, and `buf` holds `cap` writable `T`s by
            // the contract (non-null and aligned: checked); `T` is a plain C
            // struct, nothing to drop.
            unsafe { core::ptr::write(buf.add(i), item) };
        }
    }
    o.put(n);
    Ok(())
}

/// Copies the particle contacts of the last substep, in canonical order
/// (collider contacts by (particle, collider) slot, then particle pairs by
/// (lower, higher) slot), into `buf` (`cap` entries) and stores their
/// number in `*out_len`. `BUFFER_TOO_SMALL`: `*out_len` is the number
/// needed and nothing is copied; `buf` may be NULL when `cap` is 0 (to ask
/// for the number). At most the class's `contacts`.
///
/// # Safety
/// See `smolpbd_world_end`; `buf` is NULL or `cap` writable
/// `smolpbd_contact`s outside the world; `out_len` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_contacts(
    world: *const SmolpbdWorld,
    buf: *mut Contact,
    cap: usize,
    out_len: *mut usize,
) -> Status {
    world_ref_f32!(world, |w| {
        let items = w.contacts().map(|c| {
            let (other_kind, other) = match c.other {
                ContactTarget::Collider(i) => (SMOLPBD_CONTACT_COLLIDER, i),
                ContactTarget::Particle(i) => (SMOLPBD_CONTACT_PARTICLE, i),
            };
            Contact {
                particle: c.particle,
                other_kind,
                other,
                normal: c.normal.into(),
                normal_correction: sc::c(c.normal_correction),
            }
        });
        // SAFETY: the caller's contract on `buf`, `cap` and `out_len`.
        unsafe { copy_out(w.contacts().count(), items, buf, cap, out_len) }
    })
}

/// Copies the body contacts of the last step (static contacts by (body,
/// sample, collider), then body–body and particle–body pairs) into `buf`
/// (`cap` entries) and stores their number in `*out_len`; as
/// `smolpbd_world_contacts`. At most the class's `body_contacts`.
///
/// # Safety
/// As `smolpbd_world_contacts`, with `smolpbd_body_contact`s.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_body_contacts(
    world: *const SmolpbdWorld,
    buf: *mut BodyContact,
    cap: usize,
    out_len: *mut usize,
) -> Status {
    world_ref_f32!(world, |w| {
        let items = w.body_contacts().map(|c| {
            let (other_kind, other) = match c.other {
                BodyContactTarget::Static => (SMOLPBD_CONTACT_COLLIDER, SMOLPBD_NO_INDEX),
                BodyContactTarget::Body(i) => (SMOLPBD_CONTACT_BODY, i),
                BodyContactTarget::Particle(i) => (SMOLPBD_CONTACT_PARTICLE, i),
            };
            BodyContact {
                body: c.body,
                other_kind,
                other,
                normal: c.normal.into(),
                normal_correction: sc::c(c.normal_correction),
            }
        });
        // SAFETY: the caller's contract on `buf`, `cap` and `out_len`.
        unsafe { copy_out(w.body_contacts().count(), items, buf, cap, out_len) }
    })
}

/// A constraint's settings (`smolpbd_constraint_get`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConstraintInfo {
    /// `SMOLPBD_CONSTRAINT_*`.
    pub kind: u32,
    /// How many of `particles` count: 2 (distance), 1 (attachment), 4
    /// (bending: `e0, e1, o0, o1`; volume: `a, b, c, d`).
    pub count: u32,
    /// The particles, in the order they were given.
    pub particles: [ParticleHandle; 4],
    /// Distance: `SMOLPBD_DISTANCE_*` (0 for the other kinds).
    pub distance_kind: u32,
    /// Distance: the rest length, m; volume: the signed rest volume, m³; 0
    /// for the other kinds.
    pub rest: f32,
    /// Attachment: the target point, m (0 for the other kinds).
    pub target: Vec3,
    /// PBD stiffness `[0, 1]`.
    pub stiffness: f32,
}

/// Stores a constraint's kind, particles, rest value, target and stiffness.
///
/// # Safety
/// See `smolpbd_world_end`; `out_info` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_constraint_get(
    world: *const SmolpbdWorld,
    constraint: ConstraintHandle,
    out_info: *mut ConstraintInfo,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_info)?;
        let c = w.constraint(constraint.into())?;
        let zero = sc::c(smolpbd::Real::from_int(0));
        let (idx, n) = c.particle_indices();
        let handle = |i: u32| w.particle_handle(i).map_or(ParticleHandle { index: i, generation: 0 }, Into::into);
        let mut info = ConstraintInfo {
            kind: 0,
            count: n as u32,
            particles: [ParticleHandle::default(); 4],
            distance_kind: 0,
            rest: zero,
            target: Vec3 { x: zero, y: zero, z: zero },
            stiffness: pbd(c.stiffness()),
        };
        for (slot, &i) in info.particles.iter_mut().zip(idx.iter()).take(n) {
            *slot = handle(i);
        }
        match c {
            Constraint::Distance(d) => {
                info.kind = SMOLPBD_CONSTRAINT_DISTANCE;
                info.distance_kind = match d.kind() {
                    DistanceKind::Equal => SMOLPBD_DISTANCE_EQUAL,
                    DistanceKind::MaxLength => SMOLPBD_DISTANCE_MAX,
                    DistanceKind::MinLength => SMOLPBD_DISTANCE_MIN,
                };
                info.rest = sc::c(d.rest_length());
            }
            Constraint::Attachment(a) => {
                info.kind = SMOLPBD_CONSTRAINT_ATTACHMENT;
                info.target = a.target().into();
            }
            Constraint::Bending(_) => info.kind = SMOLPBD_CONSTRAINT_BENDING,
            Constraint::Volume(v) => {
                info.kind = SMOLPBD_CONSTRAINT_VOLUME;
                info.rest = sc::c(v.rest_volume());
            }
        }
        o.put(info);
        Ok(())
    })
}

/// A joint's settings and readings (`smolpbd_joint_get`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointInfo {
    /// `SMOLPBD_JOINT_*` (`desc.kind`), or `SMOLPBD_JOINT_PARTICLE`.
    pub kind: u32,
    /// A body joint: the description it was added with, as stored (frame
    /// rotations normalised). A particle attachment: `smolpbd_joint_desc_default`'s
    /// fixed joint with `body2` = the body and `frame2.anchor` = the anchor.
    pub desc: JointDesc,
    /// A particle attachment: the particle (else zero).
    pub particle: ParticleHandle,
    /// The world positions of the two anchors, m (`smolpbd_joint_anchors`).
    pub anchor1: Vec3,
    /// See `anchor1`.
    pub anchor2: Vec3,
    /// The joint's reading: a hinge's angle, rad; a slider's position, m; 0
    /// for the other kinds.
    pub reading: f32,
}

/// Stores a joint's kind, description (bodies, frames, limits, motor,
/// stiffness, damping), anchors and reading.
///
/// # Safety
/// See `smolpbd_world_end`; `out_info` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_joint_get(
    world: *const SmolpbdWorld,
    joint: JointHandle,
    out_info: *mut JointInfo,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_info)?;
        let h: smolpbd::JointHandle = joint.into();
        let (a1, a2) = w.joint_anchors(h)?;
        let zero = sc::c(smolpbd::Real::from_int(0));
        let (kind, desc, particle) = match w.joint_desc(h) {
            Ok(d) => (JointDesc::from(d).kind, JointDesc::from(d), ParticleHandle::default()),
            Err(_) => {
                let (p, b, anchor, k) = w.particle_attachment(h)?;
                let mut d = crate::api_f32::body::default_joint_desc(SMOLPBD_JOINT_FIXED);
                d.has_body2 = 1;
                d.body2 = b.into();
                d.frame2.anchor = anchor.into();
                d.stiffness = pbd(k);
                (SMOLPBD_JOINT_PARTICLE, d, p.into())
            }
        };
        let reading = match kind {
            SMOLPBD_JOINT_HINGE => sc::c(w.hinge_angle(h)?),
            SMOLPBD_JOINT_PRISMATIC => sc::c(w.slider_position(h)?),
            _ => zero,
        };
        o.put(JointInfo { kind, desc, particle, anchor1: a1.into(), anchor2: a2.into(), reading });
        Ok(())
    })
}
