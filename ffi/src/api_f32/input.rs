//! Inputs for lockstep and rollback games (`smolpbd::Input`): what a game
//! sends to its peers instead of state. Encode a local input, send the
//! bytes, and every peer applies the same bytes in the same order with
//! `smolpbd_world_apply_input` before the same `smolpbd_world_step`.

use crate::api_f32::desc::{BodyDesc, JointDesc, MotorDesc};
use crate::api_f32::values::{ParticleDesc, Quat, Vec3};
use crate::class::{world_mut_f32, SmolpbdWorld};
use crate::ptr::{bytes, bytes_mut, out, read};
use crate::scalar::f32 as sc;
use crate::status::Status;
use crate::types::*;
use smolpbd::Input as In;

/// One input: `kind` (`SMOLPBD_INPUT_*`) says which fields count (each
/// constant's documentation names them); the others are ignored on encode
/// and apply, and zero after a decode.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input {
    /// `SMOLPBD_INPUT_*`.
    pub kind: u32,
    /// The particle.
    pub particle: ParticleHandle,
    /// The constraint (an attachment).
    pub constraint: ConstraintHandle,
    /// The body.
    pub body: BodyHandle,
    /// The joint.
    pub joint: JointHandle,
    /// Impulse, N s; force, N; target or position, m; velocity, m/s.
    pub vector: Vec3,
    /// A body impulse's point, m; a body's angular velocity, rad/s.
    pub vector2: Vec3,
    /// A body's orientation.
    pub orientation: Quat,
    /// A hinge or slider motor.
    pub motor: MotorDesc,
    /// A particle to add.
    pub particle_desc: ParticleDesc,
    /// A body to add.
    pub body_desc: BodyDesc,
    /// A joint to add.
    pub joint_desc: JointDesc,
}

impl Input {
    fn to_core(self) -> Result<In<sc::R>, Status> {
        let i = self;
        Ok(match i.kind {
            SMOLPBD_INPUT_IMPULSE => In::Impulse { particle: i.particle.into(), impulse: i.vector.into() },
            SMOLPBD_INPUT_FORCE => In::Force { particle: i.particle.into(), force: i.vector.into() },
            SMOLPBD_INPUT_ATTACHMENT_TARGET => {
                In::AttachmentTarget { constraint: i.constraint.into(), target: i.vector.into() }
            }
            SMOLPBD_INPUT_KINEMATIC_TARGET => {
                In::KinematicTarget { particle: i.particle.into(), target: i.vector.into() }
            }
            SMOLPBD_INPUT_ADD_PARTICLE => In::AddParticle(i.particle_desc.into()),
            SMOLPBD_INPUT_REMOVE_PARTICLE => In::RemoveParticle(i.particle.into()),
            SMOLPBD_INPUT_BODY_IMPULSE => {
                In::BodyImpulse { body: i.body.into(), impulse: i.vector.into(), point: i.vector2.into() }
            }
            SMOLPBD_INPUT_BODY_KINEMATIC_TARGET => In::BodyKinematicTarget {
                body: i.body.into(),
                position: i.vector.into(),
                orientation: i.orientation.into(),
            },
            SMOLPBD_INPUT_HINGE_MOTOR => In::HingeMotor { joint: i.joint.into(), motor: i.motor.hinge()? },
            SMOLPBD_INPUT_SLIDER_MOTOR => In::SliderMotor { joint: i.joint.into(), motor: i.motor.slider()? },
            SMOLPBD_INPUT_ADD_BODY => In::AddBody(i.body_desc.to_core()?),
            SMOLPBD_INPUT_REMOVE_BODY => In::RemoveBody(i.body.into()),
            SMOLPBD_INPUT_BODY_POSE => {
                In::BodyPose { body: i.body.into(), position: i.vector.into(), orientation: i.orientation.into() }
            }
            SMOLPBD_INPUT_BODY_VELOCITY => {
                In::BodyVelocity { body: i.body.into(), velocity: i.vector.into(), angular_velocity: i.vector2.into() }
            }
            SMOLPBD_INPUT_ADD_JOINT => In::AddJoint(i.joint_desc.to_core()?),
            SMOLPBD_INPUT_REMOVE_JOINT => In::RemoveJoint(i.joint.into()),
            _ => return Err(Status::InvalidArgument),
        })
    }

    /// An input of `kind` with every other field zero.
    fn empty(kind: u32) -> Self {
        let v: Vec3 = smolpbd::Vec3::<sc::R>::ZERO.into();
        let zero = v.x;
        Input {
            kind,
            particle: ParticleHandle::default(),
            constraint: ConstraintHandle::default(),
            body: BodyHandle::default(),
            joint: JointHandle::default(),
            vector: v,
            vector2: v,
            orientation: Quat { x: zero, y: zero, z: zero, w: zero },
            motor: MotorDesc { kind: 0, target: zero, stiffness: zero, speed: zero, max_effort: zero },
            particle_desc: ParticleDesc { position: v, velocity: v, inv_mass: zero, radius: zero, group: 0 },
            body_desc: BodyDesc {
                position: v,
                orientation: Quat { x: zero, y: zero, z: zero, w: zero },
                velocity: v,
                angular_velocity: v,
                inv_mass: zero,
                inv_inertia: v,
                shape: crate::api_f32::desc::BodyShapeDesc {
                    kind: 0,
                    radius: zero,
                    half_height: zero,
                    half_extents: v,
                },
                material: crate::api_f32::values::MaterialDesc {
                    mask: 0,
                    static_friction: zero,
                    dynamic_friction: zero,
                    restitution: zero,
                },
            },
            joint_desc: {
                let mut j = crate::api_f32::body::default_joint_desc(0);
                let q = Quat { x: zero, y: zero, z: zero, w: zero };
                j.frame1.rotation = q;
                j.frame2.rotation = q;
                j.stiffness = zero;
                j
            },
        }
    }

    fn from_core(i: In<sc::R>) -> Result<Self, Status> {
        let e = Input::empty;
        Ok(match i {
            In::Impulse { particle, impulse } => {
                Input { particle: particle.into(), vector: impulse.into(), ..e(SMOLPBD_INPUT_IMPULSE) }
            }
            In::Force { particle, force } => {
                Input { particle: particle.into(), vector: force.into(), ..e(SMOLPBD_INPUT_FORCE) }
            }
            In::AttachmentTarget { constraint, target } => {
                Input { constraint: constraint.into(), vector: target.into(), ..e(SMOLPBD_INPUT_ATTACHMENT_TARGET) }
            }
            In::KinematicTarget { particle, target } => {
                Input { particle: particle.into(), vector: target.into(), ..e(SMOLPBD_INPUT_KINEMATIC_TARGET) }
            }
            In::AddParticle(d) => Input { particle_desc: d.into(), ..e(SMOLPBD_INPUT_ADD_PARTICLE) },
            In::RemoveParticle(p) => Input { particle: p.into(), ..e(SMOLPBD_INPUT_REMOVE_PARTICLE) },
            In::BodyImpulse { body, impulse, point } => Input {
                body: body.into(),
                vector: impulse.into(),
                vector2: point.into(),
                ..e(SMOLPBD_INPUT_BODY_IMPULSE)
            },
            In::BodyKinematicTarget { body, position, orientation } => Input {
                body: body.into(),
                vector: position.into(),
                orientation: orientation.into(),
                ..e(SMOLPBD_INPUT_BODY_KINEMATIC_TARGET)
            },
            In::HingeMotor { joint, motor } => {
                Input { joint: joint.into(), motor: motor.into(), ..e(SMOLPBD_INPUT_HINGE_MOTOR) }
            }
            In::SliderMotor { joint, motor } => {
                Input { joint: joint.into(), motor: motor.into(), ..e(SMOLPBD_INPUT_SLIDER_MOTOR) }
            }
            In::AddBody(d) => Input { body_desc: d.into(), ..e(SMOLPBD_INPUT_ADD_BODY) },
            In::RemoveBody(b) => Input { body: b.into(), ..e(SMOLPBD_INPUT_REMOVE_BODY) },
            In::BodyPose { body, position, orientation } => Input {
                body: body.into(),
                vector: position.into(),
                orientation: orientation.into(),
                ..e(SMOLPBD_INPUT_BODY_POSE)
            },
            In::BodyVelocity { body, velocity, angular_velocity } => Input {
                body: body.into(),
                vector: velocity.into(),
                vector2: angular_velocity.into(),
                ..e(SMOLPBD_INPUT_BODY_VELOCITY)
            },
            In::AddJoint(d) => Input { joint_desc: d.into(), ..e(SMOLPBD_INPUT_ADD_JOINT) },
            In::RemoveJoint(j) => Input { joint: j.into(), ..e(SMOLPBD_INPUT_REMOVE_JOINT) },
            _ => return Err(Status::Unknown),
        })
    }
}

/// Encodes `*input` (the fixed-width little-endian bytes of
/// `smolpbd::Input::encode`, at most `SMOLPBD_INPUT_MAX_BYTES`) into `buf`
/// (`cap` bytes) and stores the length in `*out_len`.
/// `BUFFER_TOO_SMALL`: `*out_len` is the length needed, `buf` unspecified.
/// `INVALID_ARGUMENT` for an unknown kind, motor or shape. Values are not
/// checked here (the receiving world's apply checks them; a non-finite
/// value makes the bytes fail to decode).
///
/// # Safety
/// `input` is NULL or readable; `buf` NULL or `cap` writable bytes;
/// `out_len` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_input_encode(
    input: *const Input,
    buf: *mut u8,
    cap: usize,
    out_len: *mut usize,
) -> Status {
    Status::of((|| {
        let o = out(out_len)?;
        // SAFETY: NULL or readable by the contract.
        let i = unsafe { read(input) }?.to_core()?;
        // SAFETY: NULL or `cap` writable bytes by the contract.
        let b = unsafe { bytes_mut(buf, cap) }?;
        match i.encode(b) {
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
    })())
}

/// Decodes one input from the start of `buf` (`len` bytes, e.g. a peer's
/// message holding several back to back) into `*out_input` and stores the
/// bytes it took in `*out_used`. `TRUNCATED`, `INVALID_TAG`, `NON_FINITE`
/// for bytes that are not an input of this scalar (nothing written).
///
/// # Safety
/// `buf` NULL or `len` readable bytes; the outputs NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_input_decode(
    buf: *const u8,
    len: usize,
    out_input: *mut Input,
    out_used: *mut usize,
) -> Status {
    Status::of((|| {
        let (oi, ou) = (out(out_input)?, out(out_used)?);
        // SAFETY: NULL or `len` readable bytes by the contract.
        let b = unsafe { bytes(buf, len) }?;
        if b.is_empty() && buf.is_null() {
            return Err(Status::NullPointer);
        }
        let (i, n) = In::<sc::R>::decode(b)?;
        oi.put(Input::from_core(i)?);
        ou.put(n);
        Ok(())
    })())
}

/// Applies `*input` to the world (`World::apply`: the API call the kind
/// names, validated there; on error the world is unchanged) and stores what
/// it did in `*out_applied` (may be NULL).
///
/// # Safety
/// See `smolpbd_world_end`; `input` NULL or readable; `out_applied` NULL or
/// writable.
#[no_mangle]
pub unsafe extern "C" fn smolpbd_world_apply(
    world: *mut SmolpbdWorld,
    input: *const Input,
    out_applied: *mut Applied,
) -> Status {
    world_mut_f32!(world, |w| {
        let o = crate::ptr::out_opt(out_applied)?;
        // SAFETY: NULL or readable by the contract.
        let i = unsafe { read(input) }?.to_core()?;
        let a = Applied::of(w.apply(&i)?);
        if let Some(o) = o {
            o.put(a);
        }
        Ok(())
    })
}
