//! Rigid bodies and joints.

use crate::api_f32::desc::{BodyDesc, FrameDesc, JointDesc, MotorDesc};
use crate::api_f32::values::{stiffness, Quat, Vec3};
use crate::class::{world_mut_f32, world_ref_f32, SmolpbdWorld};
use crate::ptr::{out, read};
use crate::scalar::f32 as sc;
use crate::status::Status;
use crate::types::{BodyHandle, JointHandle, ParticleHandle, SMOLPBD_DISTANCE_EQUAL, SMOLPBD_MOTOR_OFF};
use smolpbd as core_;
use smolpbd::Real;
use smolpbd::{Frame, MassProperties};

// ----- body descriptions -------------------------------------------------

fn put_desc(out_desc: *mut BodyDesc, d: Result<core_::BodyDesc<sc::R>, smolpbd::Error>) -> Status {
    Status::of((|| {
        let o = out(out_desc)?;
        o.put(d?.into());
        Ok(())
    })())
}

/// Fills `*out_desc` with a static body at `position` (identity
/// orientation, no shape, world material).
///
/// # Safety
/// `out_desc` is NULL or writable (the same for every `smolpbd_body_desc_*`).
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_desc_fixed(position: Vec3, out_desc: *mut BodyDesc) -> Status {
    put_desc(out_desc, Ok(core_::BodyDesc::fixed(position.into())))
}

/// Fills `*out_desc` with a dynamic body of `mass` (kg) and principal
/// moments `inertia` (kg m²), no shape.
///
/// # Safety
/// See `smolpbd_body_desc_fixed`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_desc_dynamic(
    position: Vec3,
    mass: f32,
    inertia: Vec3,
    out_desc: *mut BodyDesc,
) -> Status {
    put_desc(
        out_desc,
        MassProperties::new(sc::r(mass), inertia.into()).map(|p| core_::BodyDesc::dynamic(position.into(), p)),
    )
}

/// Fills `*out_desc` with a dynamic solid sphere of `radius` (m) and
/// `density` (kg/m³) with its shape (`BodyDesc::sphere`).
///
/// # Safety
/// See `smolpbd_body_desc_fixed`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_desc_sphere(
    position: Vec3,
    radius: f32,
    density: f32,
    out_desc: *mut BodyDesc,
) -> Status {
    put_desc(out_desc, core_::BodyDesc::sphere(position.into(), sc::r(radius), sc::r(density)))
}

/// Fills `*out_desc` with a dynamic solid box of `half_extents` (m) and
/// `density` (kg/m³) with its shape (`BodyDesc::cuboid`).
///
/// # Safety
/// See `smolpbd_body_desc_fixed`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_desc_cuboid(
    position: Vec3,
    half_extents: Vec3,
    density: f32,
    out_desc: *mut BodyDesc,
) -> Status {
    put_desc(out_desc, core_::BodyDesc::cuboid(position.into(), half_extents.into(), sc::r(density)))
}

/// Fills `*out_desc` with a dynamic capsule (axis along body y) with its
/// shape (`BodyDesc::capsule`).
///
/// # Safety
/// See `smolpbd_body_desc_fixed`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_desc_capsule(
    position: Vec3,
    radius: f32,
    half_height: f32,
    density: f32,
    out_desc: *mut BodyDesc,
) -> Status {
    put_desc(out_desc, core_::BodyDesc::capsule(position.into(), sc::r(radius), sc::r(half_height), sc::r(density)))
}

// ----- bodies ------------------------------------------------------------

/// Adds a rigid body (validated: finite, `inv_mass ≥ 0`, inverse inertia
/// `≥ 0`, unit orientation within 1e-3, a valid shape and material).
/// `CAPACITY_FULL` in a class without bodies.
///
/// # Safety
/// `world`: see `smolpbd_world_end`; `desc` NULL or readable; outputs NULL
/// or writable (the same for every function below).
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_add(
    world: *mut SmolpbdWorld,
    desc: *const BodyDesc,
    out_handle: *mut BodyHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        // SAFETY: NULL or readable by the contract.
        let d = unsafe { read(desc) }?.to_core()?;
        o.put(w.add_body(d)?.into());
        Ok(())
    })
}

/// Stores a body's position (centre of mass), m.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_position(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.body_position(body.into())?.into());
        Ok(())
    })
}
/// Stores a body's orientation (body → world).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_orientation(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut Quat,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.body_orientation(body.into())?.into());
        Ok(())
    })
}
/// Stores a body's linear velocity, m/s.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_velocity(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.body_velocity(body.into())?.into());
        Ok(())
    })
}
/// Stores a body's angular velocity (world axes), rad/s.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_angular_velocity(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.body_angular_velocity(body.into())?.into());
        Ok(())
    })
}
/// Stores a body's inverse mass, 1/kg.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_inv_mass(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut f32,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(sc::c(w.body_inv_mass(body.into())?));
        Ok(())
    })
}

/// Stores a body's inverse principal moments of inertia (body axes), 1/(kg m²).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_inv_inertia(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.body_inv_inertia(body.into())?.into());
        Ok(())
    })
}

/// Stores a body's world angular momentum about its centre of mass, N m s
/// (always finite: saturated where it would overflow).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_angular_momentum(
    world: *const SmolpbdWorld,
    body: BodyHandle,
    out_value: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_value)?;
        o.put(w.body_angular_momentum(body.into())?.into());
        Ok(())
    })
}

/// Teleports a body to `position` and `orientation` (unit within 1e-3);
/// wakes it.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_set_pose(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    position: Vec3,
    orientation: Quat,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_body_pose(body.into(), position.into(), orientation.into())?;
        Ok(())
    })
}
/// Sets a body's linear (m/s) and angular (rad/s, world axes) velocity.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_set_velocity(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    velocity: Vec3,
    angular_velocity: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_body_velocity(body.into(), velocity.into(), angular_velocity.into())?;
        Ok(())
    })
}
/// Adds a force at the centre of mass, N, for the next step.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_apply_force(world: *mut SmolpbdWorld, body: BodyHandle, force: Vec3) -> Status {
    world_mut_f32!(world, |w| {
        w.apply_body_force(body.into(), force.into())?;
        Ok(())
    })
}
/// Adds a torque, N m (world axes), for the next step.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_apply_torque(world: *mut SmolpbdWorld, body: BodyHandle, torque: Vec3) -> Status {
    world_mut_f32!(world, |w| {
        w.apply_body_torque(body.into(), torque.into())?;
        Ok(())
    })
}
/// Adds a force, N, at the world point `point`, m, for the next step.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_apply_force_at(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    force: Vec3,
    point: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.apply_body_force_at(body.into(), force.into(), point.into())?;
        Ok(())
    })
}
/// Applies an impulse, N s, at the world point `point` now.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_apply_impulse(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    impulse: Vec3,
    point: Vec3,
) -> Status {
    world_mut_f32!(world, |w| {
        w.apply_body_impulse(body.into(), impulse.into(), point.into())?;
        Ok(())
    })
}
/// Moves a kinematic (infinite-mass) body to the pose over the next
/// step; `WRONG_KIND` for a body with mass.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_body_set_kinematic_target(
    world: *mut SmolpbdWorld,
    body: BodyHandle,
    position: Vec3,
    orientation: Quat,
) -> Status {
    world_mut_f32!(world, |w| {
        w.set_body_kinematic_target(body.into(), position.into(), orientation.into())?;
        Ok(())
    })
}

// ----- joints ------------------------------------------------------------

/// Fills `*out_frame` with a frame at `anchor` whose x axis (the joint
/// axis) is `axis` (any non-zero vector; `Frame::with_axis`).
///
/// # Safety
/// `out_frame` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_frame_with_axis(anchor: Vec3, axis: Vec3, out_frame: *mut FrameDesc) -> Status {
    Status::of((|| {
        out(out_frame)?.put(Frame::with_axis(anchor.into(), axis.into()).into());
        Ok(())
    })())
}

/// Fills `*out_desc` with a rigid, undamped joint of `kind`
/// (`SMOLPBD_JOINT_*`) between the world and the world, frames at the
/// origin, no limits, motor off, distance rest 0 (`SMOLPBD_DISTANCE_EQUAL`):
/// set the bodies and frames, then what the kind needs.
///
/// # Safety
/// `out_desc` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_joint_desc_default(kind: u32, out_desc: *mut JointDesc) -> Status {
    Status::of((|| {
        let o = out(out_desc)?;
        if kind > crate::types::SMOLPBD_JOINT_DISTANCE {
            return Err(Status::InvalidArgument);
        }
        o.put(default_joint_desc(kind));
        Ok(())
    })())
}

/// Adds a joint (validated: live bodies, not a body with itself, unit
/// frame rotations, limits and motors in range, finite values).
/// `CAPACITY_FULL` in a class without joints.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_joint_add(
    world: *mut SmolpbdWorld,
    desc: *const JointDesc,
    out_handle: *mut JointHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        // SAFETY: NULL or readable by the contract.
        let d = unsafe { read(desc) }?.to_core()?;
        o.put(w.add_joint(d)?.into());
        Ok(())
    })
}

/// Pins `particle` to the point `anchor` of `body` (body coordinates): a
/// joint (counted against the class's joints).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_particle_attachment_add(
    world: *mut SmolpbdWorld,
    particle: ParticleHandle,
    body: BodyHandle,
    anchor: Vec3,
    k: f32,
    out_handle: *mut JointHandle,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = out(out_handle)?;
        o.put(w.add_particle_attachment(particle.into(), body.into(), anchor.into(), stiffness(k))?.into());
        Ok(())
    })
}

/// Replaces a hinge's motor (`SMOLPBD_MOTOR_POSITION`: target angle, rad);
/// `WRONG_KIND` for another joint.
///
/// # Safety
/// See `smolpbd_body_add`; `motor` NULL or readable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_hinge_set_motor(
    world: *mut SmolpbdWorld,
    joint: JointHandle,
    motor: *const MotorDesc,
) -> Status {
    world_mut_f32!(world, |w| {
        // SAFETY: NULL or readable by the contract.
        let m = unsafe { read(motor) }?.hinge()?;
        w.set_hinge_motor(joint.into(), m)?;
        Ok(())
    })
}

/// Replaces a slider's motor (`SMOLPBD_MOTOR_POSITION`: target position,
/// m); `WRONG_KIND` for another joint.
///
/// # Safety
/// See `smolpbd_hinge_set_motor`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_slider_set_motor(
    world: *mut SmolpbdWorld,
    joint: JointHandle,
    motor: *const MotorDesc,
) -> Status {
    world_mut_f32!(world, |w| {
        // SAFETY: NULL or readable by the contract.
        let m = unsafe { read(motor) }?.slider()?;
        w.set_slider_motor(joint.into(), m)?;
        Ok(())
    })
}

/// Stores a hinge's current angle, rad.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_hinge_angle(
    world: *const SmolpbdWorld,
    joint: JointHandle,
    out_angle: *mut f32,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_angle)?;
        o.put(sc::c(w.hinge_angle(joint.into())?));
        Ok(())
    })
}

/// Stores a slider's current position, m.
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_slider_position(
    world: *const SmolpbdWorld,
    joint: JointHandle,
    out_position: *mut f32,
) -> Status {
    world_ref_f32!(world, |w| {
        let o = out(out_position)?;
        o.put(sc::c(w.slider_position(joint.into())?));
        Ok(())
    })
}

/// Stores the world positions of a joint's two anchors (a particle
/// attachment: the particle and the body point).
///
/// # Safety
/// See `smolpbd_body_add`.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_joint_anchors(
    world: *const SmolpbdWorld,
    joint: JointHandle,
    out_anchor1: *mut Vec3,
    out_anchor2: *mut Vec3,
) -> Status {
    world_ref_f32!(world, |w| {
        let (o1, o2) = (out(out_anchor1)?, out(out_anchor2)?);
        let (a, b) = w.joint_anchors(joint.into())?;
        o1.put(a.into());
        o2.put(b.into());
        Ok(())
    })
}

/// What `smolpbd_joint_desc_default` writes (`kind` unchecked).
pub(crate) fn default_joint_desc(kind: u32) -> JointDesc {
    let frame: FrameDesc = Frame::at(core_::Vec3::ZERO).into();
    let zero = sc::c(sc::R::ZERO);
    JointDesc {
        kind,
        has_body1: 0,
        has_body2: 0,
        body1: BodyHandle::default(),
        body2: BodyHandle::default(),
        frame1: frame,
        frame2: frame,
        stiffness: sc::c(sc::R::ONE),
        linear_damping: zero,
        angular_damping: zero,
        has_swing: 0,
        swing: zero,
        has_limits: 0,
        lo: zero,
        hi: zero,
        motor: MotorDesc { kind: SMOLPBD_MOTOR_OFF, target: zero, stiffness: zero, speed: zero, max_effort: zero },
        rest: zero,
        distance_kind: SMOLPBD_DISTANCE_EQUAL,
    }
}
