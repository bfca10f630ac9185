//! Descriptions of colliders, bodies and joints: tagged unions in C.
//!
//! A tag (`uint32_t`) says which member of the union is meant; an unknown
//! tag is [`Status::InvalidArgument`]. Every member is a struct of floats,
//! so reading any member of any bytes is defined.

use crate::api_f32::values::{stiffness, MaterialDesc, Quat, Vec3};
use crate::scalar::f32 as sc;
use crate::status::Status;
use crate::types::*;
use smolpbd as core_;
use smolpbd::{BodyShape, Collider, Frame, JointKind, Motor, Shape, SliderMotor};

// ----- colliders ---------------------------------------------------------

/// A plane: `normal·x ≥ offset` is free (normal normalised on insertion).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneShape {
    /// Outward normal (non-zero).
    pub normal: Vec3,
    /// Offset along the normal, m.
    pub offset: f32,
}

/// A sphere collider.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereShape {
    /// Centre, m.
    pub center: Vec3,
    /// Radius, m, `> 0`.
    pub radius: f32,
}

/// An oriented box collider.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxShape {
    /// Centre, m.
    pub center: Vec3,
    /// Orientation (normalised on insertion; non-zero).
    pub rotation: Quat,
    /// Half extents, m, each `> 0`.
    pub half_extents: Vec3,
}

/// A capsule collider.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapsuleShape {
    /// One end of the axis, m.
    pub a: Vec3,
    /// The other end, m.
    pub b: Vec3,
    /// Radius, m, `> 0`.
    pub radius: f32,
}

/// The member of `smolpbd_collider_desc.data` that its `shape` names.
#[repr(C)]
#[derive(Clone, Copy)]
pub union ColliderShapeData {
    /// `SMOLPBD_SHAPE_PLANE`.
    pub plane: PlaneShape,
    /// `SMOLPBD_SHAPE_SPHERE`.
    pub sphere: SphereShape,
    /// `SMOLPBD_SHAPE_BOX`.
    pub box_: BoxShape,
    /// `SMOLPBD_SHAPE_CAPSULE`.
    pub capsule: CapsuleShape,
}

/// A static collider: a shape and an optional material.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct ColliderDesc {
    /// `SMOLPBD_SHAPE_*`.
    pub shape: u32,
    /// The shape's parameters.
    pub data: ColliderShapeData,
    /// Contact coefficients (mask 0: the world defaults).
    pub material: MaterialDesc,
}

impl ColliderDesc {
    pub(crate) fn to_core(self) -> Result<Collider<sc::R>, Status> {
        // SAFETY: every member of the union is a struct of `f32`s, for which
        // every bit pattern is valid, and the union is as large as its
        // largest member, so reading any member of any initialised value is
        // defined; the tag only says which one the caller meant.
        let shape = unsafe {
            match self.shape {
                SMOLPBD_SHAPE_PLANE => {
                    let p = self.data.plane;
                    Shape::Plane { normal: p.normal.into(), offset: sc::r(p.offset) }
                }
                SMOLPBD_SHAPE_SPHERE => {
                    let s = self.data.sphere;
                    Shape::Sphere { center: s.center.into(), radius: sc::r(s.radius) }
                }
                SMOLPBD_SHAPE_BOX => {
                    let b = self.data.box_;
                    Shape::Box {
                        center: b.center.into(),
                        rotation: b.rotation.into(),
                        half_extents: b.half_extents.into(),
                    }
                }
                SMOLPBD_SHAPE_CAPSULE => {
                    let c = self.data.capsule;
                    Shape::Capsule { a: c.a.into(), b: c.b.into(), radius: sc::r(c.radius) }
                }
                _ => return Err(Status::InvalidArgument),
            }
        };
        let m = self.material.to_core()?;
        Ok(Collider {
            shape,
            static_friction: m.static_friction,
            dynamic_friction: m.dynamic_friction,
            restitution: m.restitution,
        })
    }
}

// ----- bodies ------------------------------------------------------------

/// A body's collision shape, in body coordinates (centred on the centre of
/// mass). Which fields count depends on `kind`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyShapeDesc {
    /// `SMOLPBD_BODY_SHAPE_*`.
    pub kind: u32,
    /// Sphere and capsule radius, m, `> 0`.
    pub radius: f32,
    /// Capsule half length of the axis segment, m, `≥ 0`.
    pub half_height: f32,
    /// Box half extents, m, each `> 0`.
    pub half_extents: Vec3,
}

/// A new rigid body. Fill it with `smolpbd_body_desc_fixed`,
/// `_dynamic`, `_sphere`, `_cuboid` or `_capsule` (which compute the mass
/// properties exactly as the Rust API does), then change fields.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyDesc {
    /// Centre of mass, m.
    pub position: Vec3,
    /// Orientation, body → world; unit within 1e-3 (normalised on insertion).
    pub orientation: Quat,
    /// Linear velocity, m/s.
    pub velocity: Vec3,
    /// Angular velocity, world axes, rad/s.
    pub angular_velocity: Vec3,
    /// Inverse mass, 1/kg (0: static or kinematic).
    pub inv_mass: f32,
    /// Inverse principal moments, 1/(kg m²).
    pub inv_inertia: Vec3,
    /// Collision shape.
    pub shape: BodyShapeDesc,
    /// Contact coefficients (mask 0: the world defaults).
    pub material: MaterialDesc,
}

impl From<core_::BodyDesc<sc::R>> for BodyDesc {
    fn from(d: core_::BodyDesc<sc::R>) -> Self {
        let shape = match d.shape {
            None => BodyShapeDesc::default(),
            Some(BodyShape::Sphere { radius }) => {
                BodyShapeDesc { kind: SMOLPBD_BODY_SHAPE_SPHERE, radius: sc::c(radius), ..Default::default() }
            }
            Some(BodyShape::Cuboid { half_extents }) => BodyShapeDesc {
                kind: SMOLPBD_BODY_SHAPE_CUBOID,
                half_extents: half_extents.into(),
                ..Default::default()
            },
            Some(BodyShape::Capsule { radius, half_height }) => BodyShapeDesc {
                kind: SMOLPBD_BODY_SHAPE_CAPSULE,
                radius: sc::c(radius),
                half_height: sc::c(half_height),
                ..Default::default()
            },
        };
        let m = d.material;
        let mut material = MaterialDesc::default();
        if let Some(v) = m.static_friction {
            material.mask |= SMOLPBD_MATERIAL_STATIC_FRICTION;
            material.static_friction = sc::c(v);
        }
        if let Some(v) = m.dynamic_friction {
            material.mask |= SMOLPBD_MATERIAL_DYNAMIC_FRICTION;
            material.dynamic_friction = sc::c(v);
        }
        if let Some(v) = m.restitution {
            material.mask |= SMOLPBD_MATERIAL_RESTITUTION;
            material.restitution = sc::c(v);
        }
        BodyDesc {
            position: d.position.into(),
            orientation: d.orientation.into(),
            velocity: d.velocity.into(),
            angular_velocity: d.angular_velocity.into(),
            inv_mass: sc::c(d.inv_mass),
            inv_inertia: d.inv_inertia.into(),
            shape,
            material,
        }
    }
}

impl BodyDesc {
    pub(crate) fn to_core(self) -> Result<core_::BodyDesc<sc::R>, Status> {
        let s = self.shape;
        let shape = match s.kind {
            SMOLPBD_BODY_SHAPE_NONE => None,
            SMOLPBD_BODY_SHAPE_SPHERE => Some(BodyShape::Sphere { radius: sc::r(s.radius) }),
            SMOLPBD_BODY_SHAPE_CUBOID => Some(BodyShape::Cuboid { half_extents: s.half_extents.into() }),
            SMOLPBD_BODY_SHAPE_CAPSULE => {
                Some(BodyShape::Capsule { radius: sc::r(s.radius), half_height: sc::r(s.half_height) })
            }
            _ => return Err(Status::InvalidArgument),
        };
        Ok(core_::BodyDesc {
            position: self.position.into(),
            orientation: self.orientation.into(),
            velocity: self.velocity.into(),
            angular_velocity: self.angular_velocity.into(),
            inv_mass: sc::r(self.inv_mass),
            inv_inertia: self.inv_inertia.into(),
            shape,
            material: self.material.to_core()?,
        })
    }
}

// ----- joints ------------------------------------------------------------

/// A hinge or slider drive.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorDesc {
    /// `SMOLPBD_MOTOR_*`.
    pub kind: u32,
    /// Position motor: target angle, rad (hinge) or position, m (slider).
    pub target: f32,
    /// Position motor: PBD stiffness, `[0, 1]`.
    pub stiffness: f32,
    /// Velocity motor: target speed, rad/s or m/s.
    pub speed: f32,
    /// Velocity motor: largest torque, N m (hinge), or force, N (slider), `≥ 0`.
    pub max_effort: f32,
}

impl MotorDesc {
    pub(crate) fn hinge(self) -> Result<Motor<sc::R>, Status> {
        Ok(match self.kind {
            SMOLPBD_MOTOR_OFF => Motor::Off,
            SMOLPBD_MOTOR_POSITION => Motor::Angle { target: sc::r(self.target), stiffness: stiffness(self.stiffness) },
            SMOLPBD_MOTOR_VELOCITY => Motor::Velocity { speed: sc::r(self.speed), max_torque: sc::r(self.max_effort) },
            _ => return Err(Status::InvalidArgument),
        })
    }
    pub(crate) fn slider(self) -> Result<SliderMotor<sc::R>, Status> {
        Ok(match self.kind {
            SMOLPBD_MOTOR_OFF => SliderMotor::Off,
            SMOLPBD_MOTOR_POSITION => {
                SliderMotor::Position { target: sc::r(self.target), stiffness: stiffness(self.stiffness) }
            }
            SMOLPBD_MOTOR_VELOCITY => {
                SliderMotor::Velocity { speed: sc::r(self.speed), max_force: sc::r(self.max_effort) }
            }
            _ => return Err(Status::InvalidArgument),
        })
    }
}

/// A joint frame in body coordinates (for the world side: world
/// coordinates). Its x axis is the joint axis.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameDesc {
    /// Anchor, m, relative to the centre of mass in body axes.
    pub anchor: Vec3,
    /// Orientation of the frame in body axes (unit within 2e-3);
    /// `smolpbd_frame_with_axis` builds one from an axis.
    pub rotation: Quat,
}

impl From<FrameDesc> for Frame<sc::R> {
    fn from(f: FrameDesc) -> Self {
        Frame { anchor: f.anchor.into(), rotation: f.rotation.into() }
    }
}
impl From<Frame<sc::R>> for FrameDesc {
    fn from(f: Frame<sc::R>) -> Self {
        FrameDesc { anchor: f.anchor.into(), rotation: f.rotation.into() }
    }
}

/// A joint between body 1 and body 2 (`has_body1 = 0`: the static world).
///
/// Kind settings: ball uses `has_swing`, `swing`, `has_limits` (twist
/// range `lo..hi`); hinge uses `has_limits` (angle range), `motor`;
/// prismatic `has_limits` (position range), `motor`; distance `rest` and
/// `distance_kind`; fixed none.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointDesc {
    /// `SMOLPBD_JOINT_*`.
    pub kind: u32,
    /// 1: `body1` is a body; 0: the static world.
    pub has_body1: u8,
    /// 1: `body2` is a body; 0: the static world.
    pub has_body2: u8,
    /// First body.
    pub body1: BodyHandle,
    /// Second body.
    pub body2: BodyHandle,
    /// Frame on body 1.
    pub frame1: FrameDesc,
    /// Frame on body 2.
    pub frame2: FrameDesc,
    /// PBD stiffness of the attachment and orientation parts, `[0, 1]` (1: rigid).
    pub stiffness: f32,
    /// Linear damping of the relative motion, 1/s, `≥ 0`.
    pub linear_damping: f32,
    /// Angular damping of the relative motion, 1/s, `≥ 0`.
    pub angular_damping: f32,
    /// Ball: 1 if the swing cone `swing` (rad, `(0, π]`) applies.
    pub has_swing: u8,
    /// Ball swing cone, rad.
    pub swing: f32,
    /// 1 if `lo..hi` applies: ball twist (rad), hinge angle (rad), slider position (m).
    pub has_limits: u8,
    /// Lower limit.
    pub lo: f32,
    /// Upper limit.
    pub hi: f32,
    /// Hinge or slider drive.
    pub motor: MotorDesc,
    /// Distance joint rest length, m, `≥ 0`.
    pub rest: f32,
    /// Distance joint: `SMOLPBD_DISTANCE_*`.
    pub distance_kind: u32,
}

impl JointDesc {
    pub(crate) fn to_core(self) -> Result<core_::JointDesc<sc::R>, Status> {
        let limits = if flag(self.has_limits)? { Some((sc::r(self.lo), sc::r(self.hi))) } else { None };
        let kind = match self.kind {
            SMOLPBD_JOINT_BALL => JointKind::Ball {
                swing: if flag(self.has_swing)? { Some(sc::r(self.swing)) } else { None },
                twist: limits,
            },
            SMOLPBD_JOINT_HINGE => JointKind::Hinge { limits, motor: self.motor.hinge()? },
            SMOLPBD_JOINT_FIXED => JointKind::Fixed,
            SMOLPBD_JOINT_PRISMATIC => JointKind::Prismatic { limits, motor: self.motor.slider()? },
            SMOLPBD_JOINT_DISTANCE => {
                JointKind::Distance { rest: sc::r(self.rest), kind: distance_kind(self.distance_kind)? }
            }
            _ => return Err(Status::InvalidArgument),
        };
        let side = |has: u8, h: BodyHandle| -> Result<Option<core_::BodyHandle>, Status> {
            Ok(if flag(has)? { Some(h.into()) } else { None })
        };
        Ok(core_::JointDesc {
            kind,
            body1: side(self.has_body1, self.body1)?,
            body2: side(self.has_body2, self.body2)?,
            frame1: self.frame1.into(),
            frame2: self.frame2.into(),
            stiffness: stiffness(self.stiffness),
            damping: (sc::r(self.linear_damping), sc::r(self.angular_damping)),
        })
    }
}

impl MotorDesc {
    fn off() -> Self {
        let zero = sc::c(smolpbd::Real::from_int(0));
        MotorDesc { kind: SMOLPBD_MOTOR_OFF, target: zero, stiffness: zero, speed: zero, max_effort: zero }
    }
}

/// The PBD stiffness `k` of a stiffness read back (0 for an XPBD compliance).
pub(crate) fn pbd(k: smolpbd::Stiffness<sc::R>) -> f32 {
    match k {
        smolpbd::Stiffness::Pbd(k) => sc::c(k),
        #[allow(unreachable_patterns)]
        _ => sc::c(smolpbd::Real::from_int(0)),
    }
}

impl From<Motor<sc::R>> for MotorDesc {
    fn from(m: Motor<sc::R>) -> Self {
        match m {
            Motor::Off => MotorDesc::off(),
            Motor::Angle { target, stiffness } => MotorDesc {
                kind: SMOLPBD_MOTOR_POSITION,
                target: sc::c(target),
                stiffness: pbd(stiffness),
                ..MotorDesc::off()
            },
            Motor::Velocity { speed, max_torque } => MotorDesc {
                kind: SMOLPBD_MOTOR_VELOCITY,
                speed: sc::c(speed),
                max_effort: sc::c(max_torque),
                ..MotorDesc::off()
            },
        }
    }
}

impl From<SliderMotor<sc::R>> for MotorDesc {
    fn from(m: SliderMotor<sc::R>) -> Self {
        match m {
            SliderMotor::Off => MotorDesc::off(),
            SliderMotor::Position { target, stiffness } => MotorDesc {
                kind: SMOLPBD_MOTOR_POSITION,
                target: sc::c(target),
                stiffness: pbd(stiffness),
                ..MotorDesc::off()
            },
            SliderMotor::Velocity { speed, max_force } => MotorDesc {
                kind: SMOLPBD_MOTOR_VELOCITY,
                speed: sc::c(speed),
                max_effort: sc::c(max_force),
                ..MotorDesc::off()
            },
        }
    }
}

impl From<core_::JointDesc<sc::R>> for JointDesc {
    fn from(d: core_::JointDesc<sc::R>) -> Self {
        let mut j = crate::api_f32::body::default_joint_desc(SMOLPBD_JOINT_FIXED);
        let limits = |l: Option<(sc::R, sc::R)>, j: &mut JointDesc| {
            if let Some((lo, hi)) = l {
                j.has_limits = 1;
                j.lo = sc::c(lo);
                j.hi = sc::c(hi);
            }
        };
        match d.kind {
            JointKind::Ball { swing, twist } => {
                j.kind = SMOLPBD_JOINT_BALL;
                if let Some(s) = swing {
                    j.has_swing = 1;
                    j.swing = sc::c(s);
                }
                limits(twist, &mut j);
            }
            JointKind::Hinge { limits: l, motor } => {
                j.kind = SMOLPBD_JOINT_HINGE;
                limits(l, &mut j);
                j.motor = motor.into();
            }
            JointKind::Fixed => j.kind = SMOLPBD_JOINT_FIXED,
            JointKind::Prismatic { limits: l, motor } => {
                j.kind = SMOLPBD_JOINT_PRISMATIC;
                limits(l, &mut j);
                j.motor = motor.into();
            }
            JointKind::Distance { rest, kind } => {
                j.kind = SMOLPBD_JOINT_DISTANCE;
                j.rest = sc::c(rest);
                j.distance_kind = match kind {
                    smolpbd::DistanceKind::Equal => SMOLPBD_DISTANCE_EQUAL,
                    smolpbd::DistanceKind::MaxLength => SMOLPBD_DISTANCE_MAX,
                    smolpbd::DistanceKind::MinLength => SMOLPBD_DISTANCE_MIN,
                };
            }
        }
        if let Some(b) = d.body1 {
            j.has_body1 = 1;
            j.body1 = b.into();
        }
        if let Some(b) = d.body2 {
            j.has_body2 = 1;
            j.body2 = b.into();
        }
        j.frame1 = d.frame1.into();
        j.frame2 = d.frame2.into();
        j.stiffness = pbd(d.stiffness);
        j.linear_damping = sc::c(d.damping.0);
        j.angular_damping = sc::c(d.damping.1);
        j
    }
}
