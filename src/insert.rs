//! The capacity-free half of [`crate::World`]'s `add_particle` and
//! constraint `add_*` methods: they validate and insert through borrowed
//! slices and slot views, so one copy per scalar serves every world shape
//! (each `World` method only borrows its arrays and calls in here).

use crate::config::WorldConfig;
use crate::constraint::{Attachment, Bending, Constraint, Distance, DistanceKind, Stiffness, Volume};
use crate::error::{Error, Result};
use crate::handle::{check_soa, ConstraintHandle, ParticleHandle, Slots};
use crate::math::Vec3;
use crate::particle::{ParticleDesc, Particles};
use crate::real::Real;
use crate::savestate::{fold_topology, Topo};
use crate::state::StateSink;
use crate::store::Grow;

/// Validates `desc` and inserts it into `particles`, folding it into the
/// topology fingerprint ([`crate::World::add_particle`]).
pub(crate) fn add_particle<R: Real>(
    particles: &mut Particles<'_, R, Grow>,
    topology: &mut u64,
    desc: &ParticleDesc<R>,
) -> Result<ParticleHandle> {
    desc.validate()?;
    let (index, generation) = particles.insert(desc)?;
    fold_topology(topology, Topo::AddParticle, index, generation, |h| {
        h.put_vec3(desc.position);
        h.put_vec3(desc.velocity);
        h.put_real(desc.inv_mass);
        h.put_real(desc.radius);
        h.put_u8(desc.group);
    });
    Ok(ParticleHandle { index, generation })
}

/// What a constraint's `add_*` method reads and writes: the particles'
/// positions and handle data, the configuration (for the pass count), the
/// constraint slots and the topology fingerprint.
pub(crate) struct Links<'a, R: Real> {
    /// Particle positions, one per slot.
    pub(crate) x: &'a [Vec3<R>],
    /// Particle generations, one per slot.
    pub(crate) generation: &'a [u32],
    /// Particle flags, one per slot.
    pub(crate) flags: &'a [u8],
    pub(crate) config: &'a WorldConfig<R>,
    pub(crate) constraints: &'a mut Slots<Constraint<R>>,
    pub(crate) topology: &'a mut u64,
}

impl<R: Real> Links<'_, R> {
    /// The slot of a live particle, and its position.
    pub(crate) fn at(&self, h: ParticleHandle) -> Result<(u32, Vec3<R>)> {
        let i = check_soa(self.generation, self.flags, h.index, h.generation)?;
        // (Every array has one entry per slot: the `get` cannot fail.)
        let x = self.x.get(i).copied().ok_or(Error::InvalidHandle)?;
        Ok((i as u32, x))
    }
    pub(crate) fn insert(&mut self, c: Constraint<R>) -> Result<ConstraintHandle> {
        let (index, generation) = self.constraints.insert(c)?;
        fold_topology(self.topology, Topo::AddConstraint, index, generation, |h| c.write_state(h));
        Ok(ConstraintHandle { index, generation })
    }
    /// [`crate::World::add_distance_with_rest`], and with `rest` `None`
    /// [`crate::World::add_distance`] (the rest length is the particles'
    /// current distance).
    pub(crate) fn distance(
        &mut self,
        a: ParticleHandle,
        b: ParticleHandle,
        rest: Option<R>,
        kind: DistanceKind,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let ((ia, xa), (ib, xb)) = (self.at(a)?, self.at(b)?);
        let rest = rest.unwrap_or_else(|| (xa - xb).length());
        let c = Distance::new(ia, ib, rest, kind, stiffness, self.config.passes())?;
        self.insert(Constraint::Distance(c))
    }
    /// [`crate::World::add_attachment`].
    pub(crate) fn attachment(
        &mut self,
        a: ParticleHandle,
        target: Vec3<R>,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let (ia, _) = self.at(a)?;
        let c = Attachment::new(ia, target, stiffness, self.config.passes())?;
        self.insert(Constraint::Attachment(c))
    }
    /// The slots and positions of four particles.
    fn four(&self, h: [ParticleHandle; 4]) -> Result<([u32; 4], [Vec3<R>; 4])> {
        let [a, b, c, d] = h.map(|h| self.at(h));
        let ((ia, xa), (ib, xb), (ic, xc), (id, xd)) = (a?, b?, c?, d?);
        Ok(([ia, ib, ic, id], [xa, xb, xc, xd]))
    }
    /// [`crate::World::add_bending`].
    pub(crate) fn bending(&mut self, h: [ParticleHandle; 4], stiffness: Stiffness<R>) -> Result<ConstraintHandle> {
        let (idx, rest) = self.four(h)?;
        let c = Bending::new(idx, rest, stiffness, self.config.passes()).map(Constraint::Bending)?;
        self.insert(c)
    }
    /// [`crate::World::add_volume`].
    pub(crate) fn volume(&mut self, h: [ParticleHandle; 4], stiffness: Stiffness<R>) -> Result<ConstraintHandle> {
        let (idx, rest) = self.four(h)?;
        let v = Volume::new(idx, rest, stiffness, self.config.passes())?;
        self.insert(Constraint::Volume(v))
    }
}
