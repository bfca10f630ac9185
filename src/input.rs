//! Per-frame inputs: what a game sends over the network or records for a
//! replay, as plain data with a fixed-width little-endian encoding.
//!
//! A lockstep or rollback game exchanges [`Input`]s instead of state; every
//! peer applies the same inputs in the same order with [`World::apply`]
//! before the same [`World::step`], and gets the same bits. Handles are
//! index plus generation, so an input naming a particle that a peer has
//! since removed is rejected the same way everywhere
//! ([`crate::Error::StaleHandle`]).
//!
//! Encoding: a tag byte, then the fields in declaration order; a handle is
//! `u32` index then `u32` generation; reals are canonical bit patterns,
//! `R::BYTES` each; a description is position, velocity, inverse mass,
//! radius, group (`u8`).

use crate::body::api::{JointDesc, JointKind};
use crate::body::{BodyDesc, BodyShape};
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::Result;
use crate::handle::{BodyHandle, ConstraintHandle, JointHandle, ParticleHandle};
use crate::joint::{Frame, Motor, SliderMotor};
use crate::math::{Quat, Vec3};
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::snapshot::{RestoreError, SnapshotError};
use crate::state::{StateReader, StateSink};
use crate::world::World;

/// One command to a world, applied with [`World::apply`]. Non-exhaustive:
/// a new kind comes with a new tag. A prefab is a description
/// ([`ParticleDesc`], [`BodyDesc`], [`JointDesc`]) the game keeps and sends
/// whole, so the receiving peer needs no table of prefabs.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Input<R> {
    /// [`World::apply_impulse`]: `v += w j` now, N·s.
    Impulse {
        /// The particle.
        particle: ParticleHandle,
        /// Impulse, N·s.
        impulse: Vec3<R>,
    },
    /// [`World::apply_force`]: a force, N, for the next step.
    Force {
        /// The particle.
        particle: ParticleHandle,
        /// Force, N.
        force: Vec3<R>,
    },
    /// [`World::set_attachment_target`]: moves an attachment's target (a
    /// hand, a mouse drag, a hook).
    AttachmentTarget {
        /// The attachment constraint.
        constraint: ConstraintHandle,
        /// Target point, m.
        target: Vec3<R>,
    },
    /// [`World::set_kinematic_target`]: where a kinematic particle is at the
    /// end of the next step.
    KinematicTarget {
        /// The (infinite-mass) particle.
        particle: ParticleHandle,
        /// Target point, m.
        target: Vec3<R>,
    },
    /// [`World::add_particle`]: spawns a particle (a prefab instance).
    AddParticle(ParticleDesc<R>),
    /// [`World::remove_particle`]: removes a particle and its constraints.
    RemoveParticle(ParticleHandle),
    /// [`World::apply_body_impulse`]: an impulse, N·s, at a world point.
    BodyImpulse {
        /// The body.
        body: BodyHandle,
        /// Impulse, N·s.
        impulse: Vec3<R>,
        /// Where it acts (world space), m.
        point: Vec3<R>,
    },
    /// [`World::set_body_kinematic_target`]: the pose a kinematic body
    /// reaches at the end of the next step.
    BodyKinematicTarget {
        /// The (infinite-mass) body.
        body: BodyHandle,
        /// Target position, m.
        position: Vec3<R>,
        /// Target orientation.
        orientation: Quat<R>,
    },
    /// [`World::set_hinge_motor`]: a hinge's motor (angle or speed target).
    HingeMotor {
        /// The hinge joint.
        joint: JointHandle,
        /// The new motor.
        motor: Motor<R>,
    },
    /// [`World::set_slider_motor`]: a prismatic joint's motor.
    SliderMotor {
        /// The prismatic joint.
        joint: JointHandle,
        /// The new motor.
        motor: SliderMotor<R>,
    },
    /// [`World::add_body`]: spawns a rigid body (a prefab instance).
    AddBody(BodyDesc<R>),
    /// [`World::remove_body`]: removes a body and the joints that use it.
    RemoveBody(BodyHandle),
    /// [`World::set_body_pose`]: teleports a body (velocities unchanged).
    BodyPose {
        /// The body.
        body: BodyHandle,
        /// New position of the centre of mass, m.
        position: Vec3<R>,
        /// New orientation (unit within 10⁻³).
        orientation: Quat<R>,
    },
    /// [`World::set_body_velocity`]: sets a body's linear and angular velocity.
    BodyVelocity {
        /// The body.
        body: BodyHandle,
        /// Linear velocity, m/s.
        velocity: Vec3<R>,
        /// Angular velocity, rad/s, world axes.
        angular_velocity: Vec3<R>,
    },
    /// [`World::add_joint`]: joins two bodies (or a body and the world).
    AddJoint(JointDesc<R>),
    /// [`World::remove_joint`]: removes a joint.
    RemoveJoint(JointHandle),
}

/// What [`World::apply`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Applied {
    /// The input took effect.
    Done,
    /// A particle was added, with this handle (the same on every peer that
    /// applied the same inputs).
    Added(ParticleHandle),
    /// A particle was removed, with this many constraints.
    Removed {
        /// Constraints removed with it.
        constraints: u32,
    },
    /// A body was added, with this handle.
    AddedBody(BodyHandle),
    /// A body was removed, with this many joints.
    RemovedBody {
        /// Joints removed with it.
        joints: u32,
    },
    /// A joint was added, with this handle.
    AddedJoint(JointHandle),
}

const TAG_IMPULSE: u8 = 1;
const TAG_FORCE: u8 = 2;
const TAG_ATTACHMENT_TARGET: u8 = 3;
const TAG_KINEMATIC_TARGET: u8 = 4;
const TAG_ADD_PARTICLE: u8 = 5;
const TAG_REMOVE_PARTICLE: u8 = 6;
const TAG_BODY_IMPULSE: u8 = 7;
const TAG_BODY_KINEMATIC_TARGET: u8 = 8;
const TAG_HINGE_MOTOR: u8 = 9;
const TAG_SLIDER_MOTOR: u8 = 10;
const TAG_ADD_BODY: u8 = 11;
const TAG_REMOVE_BODY: u8 = 12;
const TAG_BODY_POSE: u8 = 13;
const TAG_BODY_VELOCITY: u8 = 14;
const TAG_ADD_JOINT: u8 = 15;
const TAG_REMOVE_JOINT: u8 = 16;

/// A byte sink that writes into a slice and counts past its end.
struct Sink<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl StateSink for Sink<'_> {
    fn put_bytes(&mut self, b: &[u8]) {
        let end = self.len + b.len();
        if let Some(dst) = self.buf.get_mut(self.len..end) {
            dst.copy_from_slice(b);
        }
        self.len = end;
    }
}

fn put_handle<S: StateSink>(s: &mut S, index: u32, generation: u32) {
    s.put_u32(index);
    s.put_u32(generation);
}

fn get_handle(r: &mut StateReader<'_>) -> core::result::Result<(u32, u32), RestoreError> {
    Ok((r.get_u32()?, r.get_u32()?))
}

/// A stiffness: tag (`0` PBD, `1` XPBD compliance) and its value.
fn put_stiffness<R: Real, S: StateSink>(s: &mut S, k: Stiffness<R>) {
    match k {
        Stiffness::Pbd(k) => {
            s.put_u8(0);
            s.put_real(k);
        }
        #[cfg(feature = "xpbd")]
        Stiffness::Compliance(a) => {
            s.put_u8(1);
            s.put_real(a);
        }
    }
}

fn get_stiffness<R: Real>(r: &mut StateReader<'_>) -> core::result::Result<Stiffness<R>, RestoreError> {
    match r.get_u8()? {
        0 => Ok(Stiffness::Pbd(r.get_real()?)),
        #[cfg(feature = "xpbd")]
        1 => Ok(Stiffness::Compliance(r.get_real()?)),
        _ => Err(RestoreError::InvalidTag),
    }
}

/// A motor: tag (`0` off, `1` position target, `2` velocity), then its
/// values (target and stiffness, or speed and limit). Hinge and slider
/// motors have the same shape.
fn put_motor<R: Real, S: StateSink>(s: &mut S, m: Option<(R, Stiffness<R>)>, v: Option<(R, R)>) {
    match (m, v) {
        (Some((target, k)), _) => {
            s.put_u8(1);
            s.put_real(target);
            put_stiffness(s, k);
        }
        (None, Some((speed, limit))) => {
            s.put_u8(2);
            s.put_real(speed);
            s.put_real(limit);
        }
        (None, None) => s.put_u8(0),
    }
}

type MotorParts<R> = (Option<(R, Stiffness<R>)>, Option<(R, R)>);

fn get_motor<R: Real>(r: &mut StateReader<'_>) -> core::result::Result<MotorParts<R>, RestoreError> {
    match r.get_u8()? {
        0 => Ok((None, None)),
        1 => Ok((Some((r.get_real()?, get_stiffness(r)?)), None)),
        2 => Ok((None, Some((r.get_real()?, r.get_real()?)))),
        _ => Err(RestoreError::InvalidTag),
    }
}

/// An optional real or pair: flag byte (`0` none, `1` some), then the values.
fn put_opt<R: Real, S: StateSink, const N: usize>(s: &mut S, v: Option<[R; N]>) {
    match v {
        None => s.put_u8(0),
        Some(v) => {
            s.put_u8(1);
            for x in v {
                s.put_real(x);
            }
        }
    }
}

fn get_opt<R: Real, const N: usize>(r: &mut StateReader<'_>) -> core::result::Result<Option<[R; N]>, RestoreError> {
    if !r.get_bool()? {
        return Ok(None);
    }
    let mut v = [R::ZERO; N];
    for x in v.iter_mut() {
        *x = r.get_real()?;
    }
    Ok(Some(v))
}

/// A joint side: `0` the static world, or `1` and a body handle.
fn put_side<S: StateSink>(s: &mut S, b: Option<BodyHandle>) {
    match b {
        None => s.put_u8(0),
        Some(h) => {
            s.put_u8(1);
            put_handle(s, h.index, h.generation);
        }
    }
}

fn get_side(r: &mut StateReader<'_>) -> core::result::Result<Option<BodyHandle>, RestoreError> {
    if !r.get_bool()? {
        return Ok(None);
    }
    let (index, generation) = get_handle(r)?;
    Ok(Some(BodyHandle { index, generation }))
}

fn put_hinge_motor<R: Real, S: StateSink>(s: &mut S, motor: Motor<R>) {
    match motor {
        Motor::Off => put_motor::<R, S>(s, None, None),
        Motor::Angle { target, stiffness } => put_motor(s, Some((target, stiffness)), None),
        Motor::Velocity { speed, max_torque } => put_motor(s, None, Some((speed, max_torque))),
    }
}

fn get_hinge_motor<R: Real>(r: &mut StateReader<'_>) -> core::result::Result<Motor<R>, RestoreError> {
    Ok(match get_motor(r)? {
        (Some((target, stiffness)), _) => Motor::Angle { target, stiffness },
        (None, Some((speed, max_torque))) => Motor::Velocity { speed, max_torque },
        (None, None) => Motor::Off,
    })
}

fn put_slider_motor<R: Real, S: StateSink>(s: &mut S, motor: SliderMotor<R>) {
    match motor {
        SliderMotor::Off => put_motor::<R, S>(s, None, None),
        SliderMotor::Position { target, stiffness } => put_motor(s, Some((target, stiffness)), None),
        SliderMotor::Velocity { speed, max_force } => put_motor(s, None, Some((speed, max_force))),
    }
}

fn get_slider_motor<R: Real>(r: &mut StateReader<'_>) -> core::result::Result<SliderMotor<R>, RestoreError> {
    Ok(match get_motor(r)? {
        (Some((target, stiffness)), _) => SliderMotor::Position { target, stiffness },
        (None, Some((speed, max_force))) => SliderMotor::Velocity { speed, max_force },
        (None, None) => SliderMotor::Off,
    })
}

/// A joint description: kind tag (`0` ball, `1` hinge, `2` fixed, `3`
/// prismatic, `4` distance) and the kind's settings (optional limits as
/// flag + values, motors as above, a distance kind as `0` equal, `1` max,
/// `2` min), both sides, both frames (anchor, rotation), stiffness and the
/// two damping rates.
fn put_joint<R: Real, S: StateSink>(s: &mut S, d: &JointDesc<R>) {
    let pair = |p: Option<(R, R)>| p.map(|(a, b)| [a, b]);
    match d.kind {
        JointKind::Ball { swing, twist } => {
            s.put_u8(0);
            put_opt(s, swing.map(|x| [x]));
            put_opt(s, pair(twist));
        }
        JointKind::Hinge { limits, motor } => {
            s.put_u8(1);
            put_opt(s, pair(limits));
            put_hinge_motor(s, motor);
        }
        JointKind::Fixed => s.put_u8(2),
        JointKind::Prismatic { limits, motor } => {
            s.put_u8(3);
            put_opt(s, pair(limits));
            put_slider_motor(s, motor);
        }
        JointKind::Distance { rest, kind } => {
            s.put_u8(4);
            s.put_real(rest);
            s.put_u8(match kind {
                DistanceKind::Equal => 0,
                DistanceKind::MaxLength => 1,
                DistanceKind::MinLength => 2,
            });
        }
    }
    put_side(s, d.body1);
    put_side(s, d.body2);
    for f in [d.frame1, d.frame2] {
        s.put_vec3(f.anchor);
        s.put_quat(f.rotation);
    }
    put_stiffness(s, d.stiffness);
    s.put_real(d.damping.0);
    s.put_real(d.damping.1);
}

fn get_joint<R: Real>(r: &mut StateReader<'_>) -> core::result::Result<JointDesc<R>, RestoreError> {
    let pair = |p: Option<[R; 2]>| p.map(|[a, b]| (a, b));
    let kind = match r.get_u8()? {
        0 => JointKind::Ball { swing: get_opt::<R, 1>(r)?.map(|[x]| x), twist: pair(get_opt(r)?) },
        1 => JointKind::Hinge { limits: pair(get_opt(r)?), motor: get_hinge_motor(r)? },
        2 => JointKind::Fixed,
        3 => JointKind::Prismatic { limits: pair(get_opt(r)?), motor: get_slider_motor(r)? },
        4 => JointKind::Distance {
            rest: r.get_real()?,
            kind: match r.get_u8()? {
                0 => DistanceKind::Equal,
                1 => DistanceKind::MaxLength,
                2 => DistanceKind::MinLength,
                _ => return Err(RestoreError::InvalidTag),
            },
        },
        _ => return Err(RestoreError::InvalidTag),
    };
    let (body1, body2) = (get_side(r)?, get_side(r)?);
    let frame1 = Frame { anchor: r.get_vec3()?, rotation: r.get_quat()? };
    let frame2 = Frame { anchor: r.get_vec3()?, rotation: r.get_quat()? };
    let stiffness = get_stiffness(r)?;
    let damping = (r.get_real()?, r.get_real()?);
    Ok(JointDesc { kind, body1, body2, frame1, frame2, stiffness, damping })
}

impl<R: Real> Input<R> {
    /// The most bytes [`Input::encode`] writes: an `AddJoint` of a hinge
    /// with limits and an angle motor between two bodies (tag, kind tag,
    /// limits flag, motor and stiffness tags, two side flags, two handles of
    /// 8 bytes: 24 bytes; 2 limits, 2 motor reals, 14 of frames, 1 of
    /// stiffness, 2 of damping: 21 reals). An `AddBody` (with a material)
    /// takes at most `3 + 23` reals' worth, less for every scalar.
    pub const MAX_ENCODED_BYTES: usize = 24 + 21 * R::BYTES;

    fn write<S: StateSink>(&self, s: &mut S) {
        match *self {
            Input::Impulse { particle: h, impulse: v } | Input::Force { particle: h, force: v } => {
                s.put_u8(if matches!(self, Input::Impulse { .. }) { TAG_IMPULSE } else { TAG_FORCE });
                put_handle(s, h.index, h.generation);
                s.put_vec3(v);
            }
            Input::AttachmentTarget { constraint: h, target } => {
                s.put_u8(TAG_ATTACHMENT_TARGET);
                put_handle(s, h.index, h.generation);
                s.put_vec3(target);
            }
            Input::KinematicTarget { particle: h, target } => {
                s.put_u8(TAG_KINEMATIC_TARGET);
                put_handle(s, h.index, h.generation);
                s.put_vec3(target);
            }
            Input::AddParticle(d) => {
                s.put_u8(TAG_ADD_PARTICLE);
                s.put_vec3(d.position);
                s.put_vec3(d.velocity);
                s.put_real(d.inv_mass);
                s.put_real(d.radius);
                s.put_u8(d.group);
            }
            Input::RemoveParticle(h) => {
                s.put_u8(TAG_REMOVE_PARTICLE);
                put_handle(s, h.index, h.generation);
            }
            Input::BodyImpulse { body: h, impulse, point } => {
                s.put_u8(TAG_BODY_IMPULSE);
                put_handle(s, h.index, h.generation);
                s.put_vec3(impulse);
                s.put_vec3(point);
            }
            Input::BodyKinematicTarget { body: h, position, orientation } => {
                s.put_u8(TAG_BODY_KINEMATIC_TARGET);
                put_handle(s, h.index, h.generation);
                s.put_vec3(position);
                s.put_quat(orientation);
            }
            Input::HingeMotor { joint: h, motor } => {
                s.put_u8(TAG_HINGE_MOTOR);
                put_handle(s, h.index, h.generation);
                put_hinge_motor(s, motor);
            }
            Input::SliderMotor { joint: h, motor } => {
                s.put_u8(TAG_SLIDER_MOTOR);
                put_handle(s, h.index, h.generation);
                put_slider_motor(s, motor);
            }
            Input::AddBody(d) => {
                s.put_u8(TAG_ADD_BODY);
                s.put_vec3(d.position);
                s.put_quat(d.orientation);
                s.put_vec3(d.velocity);
                s.put_vec3(d.angular_velocity);
                s.put_real(d.inv_mass);
                s.put_vec3(d.inv_inertia);
                match d.shape {
                    None => s.put_u8(0),
                    Some(BodyShape::Sphere { radius }) => {
                        s.put_u8(1);
                        s.put_real(radius);
                    }
                    Some(BodyShape::Cuboid { half_extents }) => {
                        s.put_u8(2);
                        s.put_vec3(half_extents);
                    }
                    Some(BodyShape::Capsule { radius, half_height }) => {
                        s.put_u8(3);
                        s.put_real(radius);
                        s.put_real(half_height);
                    }
                }
                // Material: presence mask, then the coefficients present.
                let m = [d.material.static_friction, d.material.dynamic_friction, d.material.restitution];
                s.put_u8(m.iter().enumerate().fold(0u8, |a, (k, v)| a | (u8::from(v.is_some()) << k)));
                for v in m.into_iter().flatten() {
                    s.put_real(v);
                }
            }
            Input::RemoveBody(h) => {
                s.put_u8(TAG_REMOVE_BODY);
                put_handle(s, h.index, h.generation);
            }
            Input::BodyPose { body: h, position, orientation } => {
                s.put_u8(TAG_BODY_POSE);
                put_handle(s, h.index, h.generation);
                s.put_vec3(position);
                s.put_quat(orientation);
            }
            Input::BodyVelocity { body: h, velocity, angular_velocity } => {
                s.put_u8(TAG_BODY_VELOCITY);
                put_handle(s, h.index, h.generation);
                s.put_vec3(velocity);
                s.put_vec3(angular_velocity);
            }
            Input::AddJoint(ref d) => {
                s.put_u8(TAG_ADD_JOINT);
                put_joint(s, d);
            }
            Input::RemoveJoint(h) => {
                s.put_u8(TAG_REMOVE_JOINT);
                put_handle(s, h.index, h.generation);
            }
        }
    }

    /// Writes the input into `buf` and returns the bytes written (at most
    /// [`Input::MAX_ENCODED_BYTES`]). Non-finite reals are written as they
    /// are; [`Input::decode`] rejects them.
    pub fn encode(&self, buf: &mut [u8]) -> core::result::Result<usize, SnapshotError> {
        let mut s = Sink { buf, len: 0 };
        self.write(&mut s);
        if s.len > s.buf.len() {
            return Err(SnapshotError::BufferTooSmall { needed: s.len });
        }
        Ok(s.len)
    }

    /// Reads one input from the start of `buf`; returns it and the bytes it
    /// took, so a frame's inputs can be decoded back to back. Rejects
    /// unknown tags, short buffers and non-finite reals; whether the input
    /// makes sense for a world is checked by [`World::apply`].
    pub fn decode(buf: &[u8]) -> core::result::Result<(Self, usize), RestoreError> {
        let mut r = StateReader::new(buf);
        let tag = r.get_u8()?;
        let input = match tag {
            TAG_IMPULSE | TAG_FORCE | TAG_KINEMATIC_TARGET => {
                let particle = ParticleHandle { index: r.get_u32()?, generation: r.get_u32()? };
                let v = r.get_vec3()?;
                match tag {
                    TAG_IMPULSE => Input::Impulse { particle, impulse: v },
                    TAG_FORCE => Input::Force { particle, force: v },
                    _ => Input::KinematicTarget { particle, target: v },
                }
            }
            TAG_ATTACHMENT_TARGET => {
                let constraint = ConstraintHandle { index: r.get_u32()?, generation: r.get_u32()? };
                Input::AttachmentTarget { constraint, target: r.get_vec3()? }
            }
            TAG_ADD_PARTICLE => Input::AddParticle(ParticleDesc {
                position: r.get_vec3()?,
                velocity: r.get_vec3()?,
                inv_mass: r.get_real()?,
                radius: r.get_real()?,
                group: r.get_u8()?,
            }),
            TAG_REMOVE_PARTICLE => {
                Input::RemoveParticle(ParticleHandle { index: r.get_u32()?, generation: r.get_u32()? })
            }
            TAG_BODY_IMPULSE => {
                let (index, generation) = get_handle(&mut r)?;
                Input::BodyImpulse {
                    body: BodyHandle { index, generation },
                    impulse: r.get_vec3()?,
                    point: r.get_vec3()?,
                }
            }
            TAG_BODY_KINEMATIC_TARGET => {
                let (index, generation) = get_handle(&mut r)?;
                let body = BodyHandle { index, generation };
                Input::BodyKinematicTarget { body, position: r.get_vec3()?, orientation: r.get_quat()? }
            }
            TAG_HINGE_MOTOR => {
                let (index, generation) = get_handle(&mut r)?;
                Input::HingeMotor { joint: JointHandle { index, generation }, motor: get_hinge_motor(&mut r)? }
            }
            TAG_SLIDER_MOTOR => {
                let (index, generation) = get_handle(&mut r)?;
                Input::SliderMotor { joint: JointHandle { index, generation }, motor: get_slider_motor(&mut r)? }
            }
            TAG_ADD_BODY => {
                let position = r.get_vec3()?;
                let orientation = r.get_quat()?;
                let velocity = r.get_vec3()?;
                let angular_velocity = r.get_vec3()?;
                let inv_mass = r.get_real()?;
                let inv_inertia = r.get_vec3()?;
                let shape = match r.get_u8()? {
                    0 => None,
                    1 => Some(BodyShape::Sphere { radius: r.get_real()? }),
                    2 => Some(BodyShape::Cuboid { half_extents: r.get_vec3()? }),
                    3 => Some(BodyShape::Capsule { radius: r.get_real()?, half_height: r.get_real()? }),
                    _ => return Err(RestoreError::InvalidTag),
                };
                Input::AddBody(BodyDesc {
                    position,
                    orientation,
                    velocity,
                    angular_velocity,
                    inv_mass,
                    inv_inertia,
                    shape,
                    material: {
                        let mask = r.get_u8()?;
                        if mask & !7 != 0 {
                            return Err(RestoreError::InvalidTag);
                        }
                        let mut m = [None; 3];
                        for (k, v) in m.iter_mut().enumerate() {
                            if mask & (1 << k) != 0 {
                                *v = Some(r.get_real()?);
                            }
                        }
                        crate::body::Material { static_friction: m[0], dynamic_friction: m[1], restitution: m[2] }
                    },
                })
            }
            TAG_REMOVE_BODY => {
                let (index, generation) = get_handle(&mut r)?;
                Input::RemoveBody(BodyHandle { index, generation })
            }
            TAG_BODY_POSE => {
                let (index, generation) = get_handle(&mut r)?;
                let body = BodyHandle { index, generation };
                Input::BodyPose { body, position: r.get_vec3()?, orientation: r.get_quat()? }
            }
            TAG_BODY_VELOCITY => {
                let (index, generation) = get_handle(&mut r)?;
                let body = BodyHandle { index, generation };
                Input::BodyVelocity { body, velocity: r.get_vec3()?, angular_velocity: r.get_vec3()? }
            }
            TAG_ADD_JOINT => Input::AddJoint(get_joint(&mut r)?),
            TAG_REMOVE_JOINT => {
                let (index, generation) = get_handle(&mut r)?;
                Input::RemoveJoint(JointHandle { index, generation })
            }
            _ => return Err(RestoreError::InvalidTag),
        };
        Ok((input, r.pos()))
    }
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
    /// Applies one input through the matching API call (validated there; on
    /// `Err` the world is unchanged).
    pub fn apply(&mut self, input: &Input<R>) -> Result<Applied> {
        match *input {
            Input::Impulse { particle, impulse } => self.apply_impulse(particle, impulse).map(|()| Applied::Done),
            Input::Force { particle, force } => self.apply_force(particle, force).map(|()| Applied::Done),
            Input::AttachmentTarget { constraint, target } => {
                self.set_attachment_target(constraint, target).map(|()| Applied::Done)
            }
            Input::KinematicTarget { particle, target } => {
                self.set_kinematic_target(particle, target).map(|()| Applied::Done)
            }
            Input::AddParticle(desc) => self.add_particle(desc).map(Applied::Added),
            Input::RemoveParticle(h) => self.remove_particle(h).map(|constraints| Applied::Removed { constraints }),
            Input::BodyImpulse { body, impulse, point } => {
                self.apply_body_impulse(body, impulse, point).map(|()| Applied::Done)
            }
            Input::BodyKinematicTarget { body, position, orientation } => {
                self.set_body_kinematic_target(body, position, orientation).map(|()| Applied::Done)
            }
            Input::HingeMotor { joint, motor } => self.set_hinge_motor(joint, motor).map(|()| Applied::Done),
            Input::SliderMotor { joint, motor } => self.set_slider_motor(joint, motor).map(|()| Applied::Done),
            Input::AddBody(desc) => self.add_body(desc).map(Applied::AddedBody),
            Input::RemoveBody(h) => self.remove_body(h).map(|joints| Applied::RemovedBody { joints }),
            Input::BodyPose { body, position, orientation } => {
                self.set_body_pose(body, position, orientation).map(|()| Applied::Done)
            }
            Input::BodyVelocity { body, velocity, angular_velocity } => {
                self.set_body_velocity(body, velocity, angular_velocity).map(|()| Applied::Done)
            }
            Input::AddJoint(desc) => self.add_joint(desc).map(Applied::AddedJoint),
            Input::RemoveJoint(h) => self.remove_joint(h).map(|()| Applied::Done),
        }
    }
    /// Decodes one input from the start of `buf` ([`Input::decode`]) and
    /// applies it ([`World::apply`]): the bytes it took and what it did.
    /// Malformed bytes are the decode's error; an input the world rejects is
    /// [`RestoreError::Invalid`] with the API's error. Either way the world
    /// is unchanged.
    pub fn apply_encoded(&mut self, buf: &[u8]) -> core::result::Result<(usize, Applied), RestoreError> {
        let (input, n) = Input::<R>::decode(buf)?;
        let applied = self.apply(&input).map_err(RestoreError::Invalid)?;
        Ok((n, applied))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::WorldConfig;
    use crate::constraint::Stiffness;
    use crate::error::Error;

    fn samples() -> [Input<f32>; 20] {
        let p = ParticleHandle { index: 3, generation: 0x0102_0304 };
        let c = ConstraintHandle { index: 7, generation: 9 };
        let b = BodyHandle { index: 2, generation: 5 };
        let j = JointHandle { index: 1, generation: 0 };
        let v = Vec3::new(1.5, -2.25, 1e-40); // a subnormal survives the round trip
        let q = Quat { x: 0.0, y: 0.6, z: 0.0, w: 0.8 };
        let body = BodyDesc {
            position: v,
            orientation: q,
            velocity: -v,
            angular_velocity: Vec3::new(0.0, 3.0, 0.0),
            inv_mass: 0.5,
            inv_inertia: Vec3::new(1.0, 2.0, 3.0),
            shape: Some(BodyShape::Cuboid { half_extents: Vec3::new(0.1, 0.2, 0.3) }),
            material: crate::body::Material {
                static_friction: Some(0.7),
                dynamic_friction: None,
                restitution: Some(0.25),
            },
        };
        [
            Input::Impulse { particle: p, impulse: v },
            Input::Force { particle: p, force: v },
            Input::AttachmentTarget { constraint: c, target: v },
            Input::KinematicTarget { particle: p, target: v },
            Input::AddParticle(ParticleDesc::new(v).with_velocity(-v).with_radius(0.5).with_group(16)),
            Input::RemoveParticle(p),
            Input::BodyImpulse { body: b, impulse: v, point: -v },
            Input::BodyKinematicTarget { body: b, position: v, orientation: q },
            Input::HingeMotor { joint: j, motor: Motor::Angle { target: 0.5, stiffness: Stiffness::Pbd(0.25) } },
            Input::HingeMotor { joint: j, motor: Motor::Off },
            Input::SliderMotor { joint: j, motor: SliderMotor::Velocity { speed: -1.0, max_force: 20.0 } },
            Input::AddBody(body),
            Input::AddBody(BodyDesc { shape: Some(BodyShape::Capsule { radius: 0.1, half_height: 0.4 }), ..body }),
            Input::RemoveBody(b),
            Input::BodyPose { body: b, position: v, orientation: q },
            Input::BodyVelocity { body: b, velocity: v, angular_velocity: -v },
            Input::AddJoint(
                JointDesc::new(
                    JointKind::Hinge {
                        limits: Some((-0.5, 1.25)),
                        motor: Motor::Angle { target: 0.5, stiffness: Stiffness::Pbd(0.25) },
                    },
                    Some(b),
                    Frame { anchor: v, rotation: q },
                    Some(BodyHandle { index: 0, generation: 1 }),
                    Frame::at(-v),
                )
                .with_damping(0.5, 1e-40),
            ),
            Input::AddJoint(JointDesc::new(JointKind::Fixed, None, Frame::at(v), Some(b), Frame::at(Vec3::ZERO))),
            Input::AddJoint(
                JointDesc::new(
                    JointKind::Ball { swing: Some(1.0), twist: Some((-0.25, 0.25)) },
                    Some(b),
                    Frame::at(v),
                    None,
                    Frame::at(v),
                )
                .with_stiffness(Stiffness::Pbd(0.5)),
            ),
            Input::RemoveJoint(j),
        ]
    }

    #[test]
    fn every_input_kind_decodes_to_itself_and_takes_its_encoded_length() {
        // (input, encoded size for f32): tag + handle 8 + vector 12, or tag +
        // 8 reals + group, or tag + handle; bodies: tag + handle + 6 or 7
        // reals; motors: tag + handle + motor tag + 2 reals (+ stiffness tag);
        // a body: tag + 17 reals + shape tag + 3 (cuboid) or 2 (capsule) reals
        // + material mask + the 2 coefficients it sets.
        // Pose: tag + handle + 7 reals; velocity: tag + handle + 6 reals;
        // joints: tag + kind + settings + sides (1 or 9) + 14 frame reals +
        // stiffness 5 + damping 8 (hinge with limits and an angle motor
        // between two bodies: the largest input, MAX_ENCODED_BYTES).
        let sizes = [21, 21, 21, 21, 34, 9, 33, 37, 19, 10, 18, 91, 87, 9, 37, 33, 108, 81, 95, 9];
        assert_eq!(Input::<f32>::MAX_ENCODED_BYTES, 108);
        for (input, want) in samples().into_iter().zip(sizes) {
            let mut buf = [0u8; Input::<f32>::MAX_ENCODED_BYTES + 3];
            let n = input.encode(&mut buf).unwrap();
            assert_eq!(n, want, "{input:?}");
            assert!(n <= Input::<f32>::MAX_ENCODED_BYTES);
            assert_eq!(Input::<f32>::decode(&buf[..n]), Ok((input, n)), "{input:?}");
            // Decoding stops at the end of the input: trailing bytes are the next input.
            assert_eq!(Input::<f32>::decode(&buf), Ok((input, n)));
        }
    }

    #[test]
    fn truncated_unknown_or_non_finite_inputs_are_rejected() {
        for input in samples() {
            let mut buf = [0u8; Input::<f32>::MAX_ENCODED_BYTES];
            let n = input.encode(&mut buf).unwrap();
            for len in 0..n {
                assert_eq!(Input::<f32>::decode(&buf[..len]), Err(RestoreError::Truncated), "{input:?} cut to {len}");
            }
            assert_eq!(input.encode(&mut buf[..n - 1]), Err(SnapshotError::BufferTooSmall { needed: n }));
        }
        for tag in [0u8, 17, 255] {
            assert_eq!(Input::<f32>::decode(&[tag; 40]), Err(RestoreError::InvalidTag), "tag {tag}");
        }
        let p = ParticleHandle { index: 0, generation: 0 };
        let bad = Input::Impulse { particle: p, impulse: Vec3::new(0.0, f32::NAN, 0.0) };
        let mut buf = [0u8; 32];
        let n = bad.encode(&mut buf).unwrap();
        assert_eq!(Input::<f32>::decode(&buf[..n]), Err(RestoreError::NonFinite));
    }

    #[test]
    fn apply_performs_the_api_call_and_leaves_the_world_unchanged_on_error() {
        let mut w: World<f32, 4, 4, 4> = World::new(WorldConfig::default());
        let Ok(Applied::Added(a)) = w.apply(&Input::AddParticle(ParticleDesc::new(Vec3::ZERO))) else {
            panic!("add failed");
        };
        let Ok(Applied::Added(pin)) = w.apply(&Input::AddParticle(ParticleDesc::new(Vec3::X).fixed())) else {
            panic!("add failed");
        };
        let c = w.add_attachment(a, Vec3::Y, Stiffness::RIGID).unwrap();
        let ok = [
            Input::Impulse { particle: a, impulse: Vec3::X },
            Input::Force { particle: a, force: Vec3::Y },
            Input::AttachmentTarget { constraint: c, target: Vec3::Z },
            Input::KinematicTarget { particle: pin, target: Vec3::Z },
        ];
        for i in ok {
            assert_eq!(w.apply(&i), Ok(Applied::Done), "{i:?}");
        }
        assert_eq!(w.velocity(a), Ok(Vec3::X), "impulse of 1 N·s on 1 kg");
        // Rejected inputs: the world's hash does not move.
        let before = w.state_hash();
        let stale = ParticleHandle { index: a.index, generation: a.generation + 1 };
        let bad: [(Input<f32>, Error); 4] = [
            (Input::Impulse { particle: stale, impulse: Vec3::X }, Error::StaleHandle),
            (Input::KinematicTarget { particle: a, target: Vec3::Z }, Error::WrongKind),
            (Input::AddParticle(ParticleDesc::new(Vec3::ZERO).with_inv_mass(-1.0)), Error::InvalidMass),
            (Input::RemoveParticle(ParticleHandle { index: 9, generation: 0 }), Error::InvalidHandle),
        ];
        for (i, e) in bad {
            assert_eq!(w.apply(&i), Err(e), "{i:?}");
            assert_eq!(w.state_hash(), before, "{i:?}");
        }
        assert_eq!(w.apply(&Input::RemoveParticle(a)), Ok(Applied::Removed { constraints: 1 }));
    }

    #[test]
    fn body_and_motor_inputs_reach_the_body_api() {
        use crate::body::api::{JointDesc, JointKind};
        use crate::body::MassProperties;
        use crate::joint::Frame;
        let mut w: World<f32, 1, 1, 1, 1, 4, 2, 4> = World::new(WorldConfig::default());
        let ball = BodyDesc::dynamic(Vec3::ZERO, MassProperties::sphere(0.5, 1000.0).unwrap());
        let Ok(Applied::AddedBody(dynamic)) = w.apply(&Input::AddBody(ball)) else { panic!("add body") };
        let Ok(Applied::AddedBody(kinematic)) = w.apply(&Input::AddBody(BodyDesc::fixed(Vec3::Y))) else {
            panic!("add body")
        };
        let hinge = JointKind::Hinge { limits: None, motor: Motor::Off };
        let joint = JointDesc::new(hinge, Some(dynamic), Frame::at(Vec3::ZERO), None, Frame::at(Vec3::ZERO));
        let joint = w.add_joint(joint).unwrap();
        let motor = Motor::Velocity { speed: 1.0, max_torque: 5.0 };
        let ok = [
            Input::BodyImpulse { body: dynamic, impulse: Vec3::X, point: Vec3::ZERO },
            Input::BodyKinematicTarget { body: kinematic, position: Vec3::Z, orientation: Quat::IDENTITY },
            Input::HingeMotor { joint, motor },
        ];
        for i in ok {
            assert_eq!(w.apply(&i), Ok(Applied::Done), "{i:?}");
        }
        let before = w.state_hash();
        let bad: [(Input<f32>, Error); 2] = [
            (Input::SliderMotor { joint, motor: SliderMotor::Off }, Error::WrongKind),
            (
                Input::BodyKinematicTarget { body: dynamic, position: Vec3::Z, orientation: Quat::IDENTITY },
                Error::WrongKind,
            ),
        ];
        for (i, e) in bad {
            assert_eq!(w.apply(&i), Err(e), "{i:?}");
            assert_eq!(w.state_hash(), before, "{i:?}");
        }
        assert_eq!(w.apply(&Input::RemoveBody(dynamic)), Ok(Applied::RemovedBody { joints: 1 }));
    }

    #[test]
    fn pose_velocity_and_joint_inputs_reach_the_body_api_and_errors_change_nothing() {
        use crate::body::MassProperties;
        let mut w: World<f32, 1, 1, 1, 1, 4, 2, 4> = World::new(WorldConfig::default());
        let ball = BodyDesc::dynamic(Vec3::ZERO, MassProperties::sphere(0.5, 1000.0).unwrap());
        let Ok(Applied::AddedBody(a)) = w.apply(&Input::AddBody(ball)) else { panic!("add body") };
        let q = Quat { x: 0.0, y: 0.6, z: 0.0, w: 0.8 };
        assert_eq!(w.apply(&Input::BodyPose { body: a, position: Vec3::Y, orientation: q }), Ok(Applied::Done));
        assert_eq!((w.body_position(a), w.body_orientation(a)), (Ok(Vec3::Y), Ok(q)), "teleported exactly");
        let spin = Input::BodyVelocity { body: a, velocity: Vec3::X, angular_velocity: Vec3::Z };
        assert_eq!(w.apply(&spin), Ok(Applied::Done));
        assert_eq!((w.body_velocity(a), w.body_angular_velocity(a)), (Ok(Vec3::X), Ok(Vec3::Z)));
        let hinge = JointKind::Hinge { limits: None, motor: Motor::Off };
        let desc = JointDesc::new(hinge, Some(a), Frame::at(Vec3::ZERO), None, Frame::at(Vec3::Y));
        let Ok(Applied::AddedJoint(j)) = w.apply(&Input::AddJoint(desc)) else { panic!("add joint") };
        assert_eq!(w.joint_count(), 1);
        // Rejected: a non-unit pose, a non-finite velocity, a joint naming a
        // stale body, a joint of a body with itself, a stale joint handle.
        let before = w.state_hash();
        let stale = BodyHandle { index: a.index, generation: a.generation + 1 };
        let bad: [Input<f32>; 5] = [
            Input::BodyPose { body: a, position: Vec3::Y, orientation: Quat { x: 0.0, y: 0.0, z: 0.0, w: 2.0 } },
            Input::BodyVelocity { body: a, velocity: Vec3::new(f32::INFINITY, 0.0, 0.0), angular_velocity: Vec3::Z },
            Input::AddJoint(JointDesc { body1: Some(stale), ..desc }),
            Input::AddJoint(JointDesc { body2: Some(a), ..desc }),
            Input::RemoveJoint(JointHandle { index: j.index, generation: j.generation + 1 }),
        ];
        for i in bad {
            assert!(w.apply(&i).is_err(), "{i:?} was accepted");
            assert_eq!(w.state_hash(), before, "{i:?} changed the world");
        }
        assert_eq!(w.apply(&Input::RemoveJoint(j)), Ok(Applied::Done));
        assert_eq!(w.joint_count(), 0);
    }
}
