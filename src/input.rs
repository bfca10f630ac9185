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

/// One command to a world, applied with [`World::apply`]. Non-exhaustive:
/// rigid-body inputs (motor targets, body prefabs) come with a new tag.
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
}

/// What [`World::apply`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::WorldConfig;
    use crate::constraint::Stiffness;
    use crate::error::Error;

    fn samples() -> [Input<f32>; 6] {
        let p = ParticleHandle { index: 3, generation: 0x0102_0304 };
        let c = ConstraintHandle { index: 7, generation: 9 };
        let v = Vec3::new(1.5, -2.25, 1e-40); // a subnormal survives the round trip
        [
            Input::Impulse { particle: p, impulse: v },
            Input::Force { particle: p, force: v },
            Input::AttachmentTarget { constraint: c, target: v },
            Input::KinematicTarget { particle: p, target: v },
            Input::AddParticle(ParticleDesc::new(v).with_velocity(-v).with_radius(0.5).with_group(16)),
            Input::RemoveParticle(p),
        ]
    }

    #[test]
    fn every_input_kind_decodes_to_itself_and_takes_its_encoded_length() {
        // (input, encoded size for f32): tag + handle 8 + vector 12, or tag +
        // 8 reals + group, or tag + handle.
        let sizes = [21, 21, 21, 21, 34, 9];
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
        for tag in [0u8, 7, 255] {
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
}
