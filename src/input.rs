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

use crate::error::Result;
use crate::handle::{ConstraintHandle, ParticleHandle};
use crate::math::Vec3;
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::snapshot::{RestoreError, SnapshotError};
use crate::state::{StateReader, StateSink};
use crate::world::World;

/// One command to a world, applied with [`World::apply`].
#[derive(Clone, Copy, Debug, PartialEq)]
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
}

/// What [`World::apply`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
}

const TAG_IMPULSE: u8 = 1;
const TAG_FORCE: u8 = 2;
const TAG_ATTACHMENT_TARGET: u8 = 3;
const TAG_KINEMATIC_TARGET: u8 = 4;
const TAG_ADD_PARTICLE: u8 = 5;
const TAG_REMOVE_PARTICLE: u8 = 6;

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

impl<R: Real> Input<R> {
    /// The most bytes [`Input::encode`] writes (an `AddParticle`).
    pub const MAX_ENCODED_BYTES: usize = 2 + 8 * R::BYTES;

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
            _ => return Err(RestoreError::InvalidTag),
        };
        Ok((input, r.pos()))
    }
}

impl<R: Real, const P: usize, const C: usize, const K: usize, const S: usize> World<R, P, C, K, S> {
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
        }
    }
}
