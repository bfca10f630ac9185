//! The plain C structs that carry scalar values, and their conversion to
//! the core's types.
//!
//! Every struct is `repr(C)` of scalar, `uint32_t` and `uint8_t` fields
//! (and unions of such structs), so any bytes a C caller passes are a valid
//! value: enum-like fields are `uint32_t` checked where they are read
//! ([`Status::InvalidArgument`]), never Rust enums.

use crate::scalar::f32 as sc;
use crate::status::Status;
use smolpbd as core_;
use smolpbd::{Material, Stiffness, WorldConfig};

/// A 3-vector, m (or m/s, N, ... as the call says).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3 {
    /// x.
    pub x: f32,
    /// y (up in the canonical scenes).
    pub y: f32,
    /// z.
    pub z: f32,
}

/// A quaternion `x i + y j + z k + w` (unit length where it is a rotation).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat {
    /// i component.
    pub x: f32,
    /// j component.
    pub y: f32,
    /// k component.
    pub z: f32,
    /// Real part.
    pub w: f32,
}

impl From<Vec3> for core_::Vec3<sc::R> {
    fn from(v: Vec3) -> Self {
        core_::Vec3::new(sc::r(v.x), sc::r(v.y), sc::r(v.z))
    }
}
impl From<core_::Vec3<sc::R>> for Vec3 {
    fn from(v: core_::Vec3<sc::R>) -> Self {
        Vec3 { x: sc::c(v.x), y: sc::c(v.y), z: sc::c(v.z) }
    }
}
impl From<Quat> for core_::Quat<sc::R> {
    fn from(q: Quat) -> Self {
        core_::Quat { x: sc::r(q.x), y: sc::r(q.y), z: sc::r(q.z), w: sc::r(q.w) }
    }
}
impl From<core_::Quat<sc::R>> for Quat {
    fn from(q: core_::Quat<sc::R>) -> Self {
        Quat { x: sc::c(q.x), y: sc::c(q.y), z: sc::c(q.z), w: sc::c(q.w) }
    }
}

/// How a world steps: `smolpbd_config_default` fills the documented
/// defaults (README "The step"; every field's unit and range as in
/// `smolpbd::WorldConfig`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Gravity, m/s². Default `(0, -9.81, 0)`.
    pub gravity: Vec3,
    /// Time of one step, s, `> 0`. Default `1/60`.
    pub dt: f32,
    /// Substeps per step, `1..=64`. Default 4.
    pub substeps: u32,
    /// Gauss-Seidel passes per substep, `1..=64`. Default 2.
    pub iterations: u32,
    /// Fraction of velocity removed per step, `[0, 1]`. Default 0.
    pub damping: f32,
    /// Default static friction, `≥ 0`. Default 0.5.
    pub static_friction: f32,
    /// Default dynamic friction, `≥ 0`. Default 0.4.
    pub dynamic_friction: f32,
    /// Default restitution, `[0, 1]`. Default 0.
    pub restitution: f32,
    /// Particles collide with each other: 1 (default) or 0 (anything else
    /// is `SMOLPBD_STATUS_INVALID_ARGUMENT`).
    pub particle_collisions: u8,
    /// Speed clamp, m/s, `≥ 1e-30`. Default 1000.
    pub max_speed: f32,
    /// Positions are clamped to `[-bounds, bounds]³`, m, `> 0`. Default 10000.
    pub bounds: f32,
    /// Fastest depenetration of an overlapping pair, m/s, `> 0`. Default 3.
    pub contact_push_speed: f32,
    /// Frames under both sleep speeds before a body island sleeps; 0 (default) = never.
    pub sleep_frames: u32,
    /// Sleep threshold of `|v|`, m/s, `≥ 0`. Default 0.05.
    pub sleep_linear_speed: f32,
    /// Sleep threshold of `|ω|`, rad/s, `≥ 0`. Default 0.05.
    pub sleep_angular_speed: f32,
}

impl Config {
    pub(crate) fn to_core(self) -> Result<WorldConfig<sc::R>, Status> {
        let c = self;
        let particle_collisions = match c.particle_collisions {
            0 => false,
            1 => true,
            _ => return Err(Status::InvalidArgument),
        };
        Ok(WorldConfig {
            gravity: c.gravity.into(),
            dt: sc::r(c.dt),
            substeps: c.substeps,
            iterations: c.iterations,
            damping: sc::r(c.damping),
            static_friction: sc::r(c.static_friction),
            dynamic_friction: sc::r(c.dynamic_friction),
            restitution: sc::r(c.restitution),
            particle_collisions,
            max_speed: sc::r(c.max_speed),
            bounds: sc::r(c.bounds),
            contact_push_speed: sc::r(c.contact_push_speed),
            sleep_frames: c.sleep_frames,
            sleep_linear_speed: sc::r(c.sleep_linear_speed),
            sleep_angular_speed: sc::r(c.sleep_angular_speed),
        })
    }
}
impl From<WorldConfig<sc::R>> for Config {
    fn from(c: WorldConfig<sc::R>) -> Self {
        Config {
            gravity: c.gravity.into(),
            dt: sc::c(c.dt),
            substeps: c.substeps,
            iterations: c.iterations,
            damping: sc::c(c.damping),
            static_friction: sc::c(c.static_friction),
            dynamic_friction: sc::c(c.dynamic_friction),
            restitution: sc::c(c.restitution),
            particle_collisions: c.particle_collisions as u8,
            max_speed: sc::c(c.max_speed),
            bounds: sc::c(c.bounds),
            contact_push_speed: sc::c(c.contact_push_speed),
            sleep_frames: c.sleep_frames,
            sleep_linear_speed: sc::c(c.sleep_linear_speed),
            sleep_angular_speed: sc::c(c.sleep_angular_speed),
        }
    }
}

/// A new particle. `smolpbd_particle_desc_default` fills mass 1 kg,
/// radius 0, at rest, no damping group.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleDesc {
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Inverse mass, 1/kg, `≥ 0`; 0 = infinite mass (static, or kinematic).
    /// A mass `m` is `1.0f / m` (what `ParticleDesc::with_mass` stores).
    pub inv_mass: f32,
    /// Collision radius, m, `≥ 0`.
    pub radius: f32,
    /// Rigid-mode damping group `0..=16`; 0 = none.
    pub group: u8,
}

impl From<core_::ParticleDesc<sc::R>> for ParticleDesc {
    fn from(d: core_::ParticleDesc<sc::R>) -> Self {
        ParticleDesc {
            position: d.position.into(),
            velocity: d.velocity.into(),
            inv_mass: sc::c(d.inv_mass),
            radius: sc::c(d.radius),
            group: d.group,
        }
    }
}

impl From<ParticleDesc> for core_::ParticleDesc<sc::R> {
    fn from(d: ParticleDesc) -> Self {
        core_::ParticleDesc {
            position: d.position.into(),
            velocity: d.velocity.into(),
            inv_mass: sc::r(d.inv_mass),
            radius: sc::r(d.radius),
            group: d.group,
        }
    }
}

/// PBD stiffness `k` (the fraction of the error removed per step, `[0, 1]`).
pub(crate) fn stiffness(k: f32) -> Stiffness<sc::R> {
    Stiffness::Pbd(sc::r(k))
}

/// Optional contact coefficients: bit `crate::types::SMOLPBD_MATERIAL_*` of `mask` set
/// means that coefficient is given, clear means "the world default" (the
/// combine rule of the README's "Rigid contacts").
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaterialDesc {
    /// `crate::types::SMOLPBD_MATERIAL_STATIC_FRICTION | ..._DYNAMIC_FRICTION | ..._RESTITUTION`.
    pub mask: u32,
    /// μ_s, `≥ 0`.
    pub static_friction: f32,
    /// μ_d, `≥ 0`.
    pub dynamic_friction: f32,
    /// e, `[0, 1]`.
    pub restitution: f32,
}

impl MaterialDesc {
    pub(crate) fn to_core(self) -> Result<Material<sc::R>, Status> {
        if self.mask & !7 != 0 {
            return Err(Status::InvalidArgument);
        }
        let pick = |bit: u32, v: f32| if self.mask & bit != 0 { Some(sc::r(v)) } else { None };
        Ok(Material {
            static_friction: pick(crate::types::SMOLPBD_MATERIAL_STATIC_FRICTION, self.static_friction),
            dynamic_friction: pick(crate::types::SMOLPBD_MATERIAL_DYNAMIC_FRICTION, self.dynamic_friction),
            restitution: pick(crate::types::SMOLPBD_MATERIAL_RESTITUTION, self.restitution),
        })
    }
}
