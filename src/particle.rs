//! Particles: the description users pass in, and the solver's storage.
//!
//! Storage is structure-of-arrays: the hot arrays the solver sweeps
//! (predicted position `p`, velocity `v`, inverse mass `w`) are compact and
//! separate from the cold ones (generation, group, kinematic target).

use crate::constants::DAMPING_GROUPS;
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};
use crate::store::{Access, Grow, Unique};

/// Flag: the slot holds a live particle.
pub(crate) const ALIVE: u8 = crate::handle::ALIVE;
/// Flag: a kinematic target was set for the coming step.
pub(crate) const HAS_TARGET: u8 = 2;

/// What a new particle looks like. Build with [`ParticleDesc::new`] and the
/// `with_*` methods; [`crate::World::add_particle`] validates it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleDesc<R> {
    /// Initial position, m.
    pub position: Vec3<R>,
    /// Initial velocity, m/s.
    pub velocity: Vec3<R>,
    /// Inverse mass, 1/kg; `0` = infinite mass (static, or kinematic when
    /// moved by [`crate::World::set_kinematic_target`]). Default `1`.
    pub inv_mass: R,
    /// Collision radius, m, `≥ 0`. Default `0` (a point).
    pub radius: R,
    /// Rigid-mode damping group, `0..=16`; `0` = none. Default `0`.
    pub group: u8,
}

impl<R: Real> ParticleDesc<R> {
    /// A particle of mass 1 kg and radius 0 at rest at `position`.
    #[must_use]
    pub fn new(position: Vec3<R>) -> Self {
        Self { position, velocity: Vec3::ZERO, inv_mass: R::ONE, radius: R::ZERO, group: 0 }
    }
    /// Sets the mass, kg. It must be positive and finite; anything else is
    /// rejected by `add_particle` with [`Error::InvalidMass`] (a zero mass is
    /// not "static": use [`ParticleDesc::fixed`] for that).
    #[must_use]
    pub fn with_mass(mut self, mass: R) -> Self {
        self.inv_mass = if mass > R::ZERO && mass.is_finite() { mass.recip() } else { -R::ONE };
        self
    }
    /// Sets the inverse mass, 1/kg (`0` = infinite mass).
    #[must_use]
    pub fn with_inv_mass(mut self, inv_mass: R) -> Self {
        self.inv_mass = inv_mass;
        self
    }
    /// Infinite mass: not moved by the solver, only by the user.
    #[must_use]
    pub fn fixed(mut self) -> Self {
        self.inv_mass = R::ZERO;
        self
    }
    /// Sets the initial velocity, m/s.
    #[must_use]
    pub fn with_velocity(mut self, velocity: Vec3<R>) -> Self {
        self.velocity = velocity;
        self
    }
    /// Sets the collision radius, m.
    #[must_use]
    pub fn with_radius(mut self, radius: R) -> Self {
        self.radius = radius;
        self
    }
    /// Puts the particle in rigid-mode damping group `group` (`1..=16`).
    #[must_use]
    pub fn with_group(mut self, group: u8) -> Self {
        self.group = group;
        self
    }
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        if !(self.position.is_finite()
            && self.velocity.is_finite()
            && self.inv_mass.is_finite()
            && self.radius.is_finite())
        {
            return Err(Error::NonFinite);
        }
        if self.inv_mass < R::ZERO {
            return Err(Error::InvalidMass);
        }
        if self.radius < R::ZERO {
            return Err(Error::InvalidSize);
        }
        if self.group as usize > DAMPING_GROUPS {
            return Err(Error::InvalidConfig);
        }
        Ok(())
    }
}

crate::store::soa! {
    /// Structure-of-arrays particle storage; slots `0..len()` (live or dead).
    struct Particles / ParticleStore<R> {
        /// Position at the start of the substep (after the step: the state).
        x: Vec3<R>,
        /// Predicted position during a substep (scratch between substeps).
        p: Vec3<R>,
        /// Velocity.
        v: Vec3<R>,
        /// Inverse mass (0 for static, kinematic and dead slots).
        w: R,
        /// Collision radius.
        radius: R,
        /// External force accumulated for the coming step (cleared by `step`).
        force: Vec3<R>,
        /// Kinematic target for the coming step (valid when `HAS_TARGET`).
        target: Vec3<R>,
        /// Generation of the slot.
        generation: u32,
        /// `ALIVE | HAS_TARGET` bits.
        flags: u8,
        /// Rigid-mode damping group (0 = none).
        group: u8,
    }
    extra {
        /// Number of live particles.
        live: u32 => u32 = 0,
    }
}

impl<R: Real, A: Access> Particles<'_, R, A> {
    /// Number of slots in use (live and dead): the loop bound of the solver.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        self.x.len()
    }
    #[inline]
    pub(crate) fn is_alive(&self, i: usize) -> bool {
        self.flags[i] & ALIVE != 0
    }
    /// Checks a handle's (index, generation).
    pub(crate) fn check(&self, index: u32, generation: u32) -> Result<usize> {
        crate::handle::check_soa(&self.generation, &self.flags, index, generation)
    }
    /// Writes the state of every slot, in slot order.
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        s.put_u32(self.len() as u32);
        // Zipped rather than indexed: all arrays have `len()` elements, but
        // the optimiser cannot prove it, and indexing would leave a panic
        // path in `snapshot` (see `panic-never/`). Same bytes.
        let cold = self.generation.iter().zip(self.flags.iter()).zip(self.group.iter());
        let hot = self
            .x
            .iter()
            .zip(self.v.iter())
            .zip(self.w.iter())
            .zip(self.radius.iter())
            .zip(self.force.iter())
            .zip(self.target.iter());
        for (((&generation, &flags), &group), (((((&x, &v), &w), &radius), &force), &target)) in cold.zip(hot) {
            s.put_u32(generation);
            s.put_u8(flags);
            s.put_u8(group);
            s.put_vec3(x);
            s.put_vec3(v);
            s.put_real(w);
            s.put_real(radius);
            s.put_vec3(force);
            s.put_vec3(target);
        }
    }
}

impl<R: Real> Particles<'_, R, Unique> {
    /// Kills slot `i`: zeroes its state so dead slots hash canonically.
    /// (`get_mut` per array: `i` was checked against the generations, and
    /// every array has the same length, but the optimiser cannot see that;
    /// a missing slot changes nothing. No panic path: `scripts/panic-never.sh`.)
    pub(crate) fn kill(&mut self, i: usize) {
        crate::slice::set_at!(self, i, {
            x = Vec3::ZERO,
            p = Vec3::ZERO,
            v = Vec3::ZERO,
            w = R::ZERO,
            radius = R::ZERO,
            force = Vec3::ZERO,
            target = Vec3::ZERO,
            flags = 0,
            group = 0,
        });
        if let Some(g) = self.generation.get_mut(i) {
            *g = g.wrapping_add(1);
            *self.live -= 1;
        }
    }
    /// Bytes [`Particles::write_state`] writes per slot (keep in sync with it).
    pub(crate) const SLOT_BYTES: usize = 6 + 14 * R::BYTES;
    /// Offset of the flags byte inside a slot record.
    const FLAGS_OFFSET: usize = 4;
    /// Bytes of the whole section at capacity `cap`.
    pub(crate) const fn max_state_bytes(cap: usize) -> usize {
        4 + cap * Self::SLOT_BYTES
    }

    /// Whether slot `i` of a particle section that starts at `section` in
    /// `stream` (already validated by [`Particles::read_state`], `n` slots)
    /// is alive. Random access into the fixed-size records, so restoring
    /// needs no per-particle scratch memory.
    pub(crate) fn alive_in_stream(stream: &[u8], section: usize, n: u32, i: u32) -> bool {
        if i >= n {
            return false;
        }
        let at = section + 4 + i as usize * Self::SLOT_BYTES + Self::FLAGS_OFFSET;
        stream.get(at).is_some_and(|f| f & ALIVE != 0)
    }
}

impl<R: Real> Particles<'_, R, Grow> {
    /// The slot (index) for a new particle: the lowest dead slot, else a new one.
    pub(crate) fn next_free(&self) -> Option<usize> {
        if let Some(i) = self.flags.iter().position(|f| f & ALIVE == 0) {
            Some(i)
        } else if self.len() < self.x.capacity() {
            Some(self.len())
        } else {
            None
        }
    }
    /// Inserts a validated description; returns (index, generation).
    pub(crate) fn insert(&mut self, d: &ParticleDesc<R>) -> Result<(u32, u32)> {
        let i = self.next_free().ok_or(Error::CapacityFull)?;
        if i == self.len() {
            // All arrays have the same length and capacity, so if the first
            // push succeeds they all do; `map_err` keeps this panic-free anyway.
            self.x.push(d.position).map_err(|_| Error::CapacityFull)?;
            self.p.push(d.position).map_err(|_| Error::CapacityFull)?;
            self.v.push(d.velocity).map_err(|_| Error::CapacityFull)?;
            self.w.push(d.inv_mass).map_err(|_| Error::CapacityFull)?;
            self.radius.push(d.radius).map_err(|_| Error::CapacityFull)?;
            self.force.push(Vec3::ZERO).map_err(|_| Error::CapacityFull)?;
            self.target.push(Vec3::ZERO).map_err(|_| Error::CapacityFull)?;
            self.generation.push(0).map_err(|_| Error::CapacityFull)?;
            self.flags.push(ALIVE).map_err(|_| Error::CapacityFull)?;
            self.group.push(d.group).map_err(|_| Error::CapacityFull)?;
        } else {
            // A dead slot `i < len()`: every array has it (`get_mut` keeps
            // this panic-free, and nothing is written unless all of them do).
            let (Some(x), Some(p), Some(v), Some(w), Some(radius), Some(force), Some(target), Some(flags), Some(group)) = (
                self.x.get_mut(i),
                self.p.get_mut(i),
                self.v.get_mut(i),
                self.w.get_mut(i),
                self.radius.get_mut(i),
                self.force.get_mut(i),
                self.target.get_mut(i),
                self.flags.get_mut(i),
                self.group.get_mut(i),
            ) else {
                return Err(Error::CapacityFull);
            };
            (*x, *p, *v, *w, *radius) = (d.position, d.position, d.velocity, d.inv_mass, d.radius);
            (*force, *target, *flags, *group) = (Vec3::ZERO, Vec3::ZERO, ALIVE, d.group);
        }
        let generation = self.generation.get(i).copied().ok_or(Error::CapacityFull)?;
        *self.live += 1;
        Ok((i as u32, generation))
    }
    /// Reads what [`Particles::write_state`] wrote, validating every slot:
    /// at most `cap` slots; flags only `ALIVE | HAS_TARGET`; a live slot has
    /// finite values, inverse mass and radius `≥ 0` and a group in `0..=16`;
    /// a dead slot is all zero, as [`Particles::kill`] leaves it (only its
    /// generation survives). With `out`, the validated slots replace its
    /// contents (the predicted positions `p`, scratch between substeps, are
    /// set to `x`, which is what they equal between steps).
    ///
    /// Returns the number of slots.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        cap: usize,
        mut out: Option<&mut Self>,
    ) -> core::result::Result<u32, RestoreError> {
        let n = r.get_u32()?;
        if n as usize > cap {
            return Err(RestoreError::CapacityExceeded);
        }
        if let Some(ps) = out.as_deref_mut() {
            // Cleared in place, not `*ps = Self::new()`: no world-sized temporary.
            ps.x.clear();
            ps.p.clear();
            ps.v.clear();
            ps.w.clear();
            ps.radius.clear();
            ps.force.clear();
            ps.target.clear();
            ps.generation.clear();
            ps.flags.clear();
            ps.group.clear();
            *ps.live = 0;
        }
        for _ in 0..n {
            let generation = r.get_u32()?;
            let flags = r.get_u8()?;
            let group = r.get_u8()?;
            let (x, v) = (r.get_vec3::<R>()?, r.get_vec3::<R>()?);
            let (w, radius) = (r.get_real::<R>()?, r.get_real::<R>()?);
            let (force, target) = (r.get_vec3::<R>()?, r.get_vec3::<R>()?);
            if flags & !(ALIVE | HAS_TARGET) != 0 {
                return Err(RestoreError::InvalidTag);
            }
            let alive = flags & ALIVE != 0;
            if alive {
                if w < R::ZERO {
                    return Err(RestoreError::Invalid(Error::InvalidMass));
                }
                if radius < R::ZERO {
                    return Err(RestoreError::Invalid(Error::InvalidSize));
                }
                if group as usize > DAMPING_GROUPS {
                    return Err(RestoreError::Invalid(Error::InvalidConfig));
                }
            } else {
                let z = Vec3::ZERO;
                if flags != 0 || group != 0 || w != R::ZERO || radius != R::ZERO || [x, v, force, target] != [z; 4] {
                    return Err(RestoreError::DeadSlotNotEmpty);
                }
            }
            if let Some(ps) = out.as_deref_mut() {
                // Cannot fail: n <= cap (the store's capacity) was checked above.
                let full = ps.x.push(x).is_err()
                    | ps.p.push(x).is_err()
                    | ps.v.push(v).is_err()
                    | ps.w.push(w).is_err()
                    | ps.radius.push(radius).is_err()
                    | ps.force.push(force).is_err()
                    | ps.target.push(target).is_err()
                    | ps.generation.push(generation).is_err()
                    | ps.flags.push(flags).is_err()
                    | ps.group.push(group).is_err();
                if full {
                    return Err(RestoreError::CapacityExceeded);
                }
                *ps.live += alive as u32;
            }
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_mass_rejects_zero_negative_and_nan_mass() {
        let p = ParticleDesc::new(Vec3::<f32>::ZERO);
        for m in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert_eq!(p.with_mass(m).validate(), Err(Error::InvalidMass), "mass {m}");
        }
        assert_eq!(p.with_mass(2.0).inv_mass, 0.5);
        assert_eq!(p.fixed().validate(), Ok(()));
        assert_eq!(p.with_radius(-1.0).validate(), Err(Error::InvalidSize));
        assert_eq!(p.with_velocity(Vec3::new(f32::NAN, 0.0, 0.0)).validate(), Err(Error::NonFinite));
    }
}
