//! The solver's view of a world: every array borrowed as a capacity-free
//! view, so the solver, the state hash, snapshots and restore are compiled
//! once per scalar, not once per world shape (see [`crate::store`]).

use crate::body::contact::BodyContacts;
use crate::body::Bodies;
use crate::collision::{Broadphase, Collider, Contacts};
use crate::config::WorldConfig;
use crate::constants::DAMPING_GROUPS;
use crate::constraint::{Constraint, ReadCtx};
use crate::error::{Error, Result};
use crate::handle::{ParticleHandle, Slots};
use crate::joint::Joint;
use crate::particle::Particles;
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};
use crate::stats::StepStats;
use crate::store::{Access, Grow, Unique};

/// A world's capacities as run-time values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Caps {
    pub(crate) particles: usize,
    pub(crate) constraints: usize,
    pub(crate) contacts: usize,
    pub(crate) colliders: usize,
    pub(crate) bodies: usize,
    pub(crate) joints: usize,
    pub(crate) body_contacts: usize,
}

impl Caps {
    /// Bytes [`Core::write_state`] writes at most (keep in sync with it).
    pub(crate) const fn state_max_bytes<R: Real>(&self) -> usize {
        8 + WorldConfig::<R>::STATE_BYTES
            + Particles::<R>::max_state_bytes(self.particles)
            + 4
            + self.constraints * (4 + Constraint::<R>::MAX_STATE_BYTES)
            + 4
            + self.colliders * (4 + Collider::<R>::MAX_STATE_BYTES)
            + DAMPING_GROUPS * R::BYTES
            + Bodies::<R>::max_state_bytes(self.bodies)
            + 4
            + self.joints * (4 + Joint::<R>::MAX_STATE_BYTES)
    }
}

/// Every part of a world's state, borrowed ([`crate::store::Shared`] or
/// [`Unique`]).
pub(crate) struct Core<'a, R: Real, A: Access = Unique> {
    pub(crate) config: A::Ref<'a, WorldConfig<R>>,
    pub(crate) particles: Particles<'a, R, A>,
    pub(crate) constraints: A::Ref<'a, Slots<Constraint<R>>>,
    pub(crate) colliders: A::Ref<'a, Slots<Collider<R>>>,
    pub(crate) contacts: A::Ref<'a, Contacts<R>>,
    pub(crate) bodies: Bodies<'a, R, A>,
    pub(crate) joints: A::Ref<'a, Slots<Joint<R>>>,
    pub(crate) body_contacts: A::Ref<'a, BodyContacts<R>>,
    /// Rigid-mode damping coefficient of groups `1..=16` (index `g − 1`).
    pub(crate) group_damping: A::Ref<'a, [R; DAMPING_GROUPS]>,
    pub(crate) frame: A::Ref<'a, u64>,
    /// The pass count (`substeps × iterations`) the constraints' `k'` were
    /// computed for.
    pub(crate) passes: A::Ref<'a, u32>,
    pub(crate) last_stats: A::Ref<'a, StepStats>,
}

/// The step's scratch (not state: rebuilt every substep).
pub(crate) struct Scratch<'a> {
    /// Particle broadphase.
    pub(crate) broadphase: Broadphase<'a, Grow>,
    /// Body broadphase.
    pub(crate) body_grid: Broadphase<'a, Grow>,
}

/// `with_core!(&self, c => expr)` / `with_core!(self, c => expr)` /
/// `with_core!(self, c, scratch => expr)` / `with_core!(grow self, c =>
/// expr)`: evaluates `expr` with `c` the world's [`Core`] (shared;
/// exclusive, with the step's scratch; or exclusive with lengths that may
/// change) and a
/// `const RIGID: bool` in scope, true when the world has body or joint
/// capacity. Each world shape instantiates one of the two branches, so a
/// scalar links at most two copies of the solver (particle-only and rigid).
macro_rules! with_core {
    (@rigid $e:expr) => {
        if Self::RIGID {
            #[allow(dead_code)]
            const RIGID: bool = true;
            $e
        } else {
            #[allow(dead_code)]
            const RIGID: bool = false;
            $e
        }
    };
    (&$w:ident, $c:ident => $e:expr) => {{
        let $c = $w.core();
        $crate::with_core!(@rigid $e)
    }};
    ($w:ident, $c:ident, $s:ident => $e:expr) => {{
        #[allow(unused_mut, unused_variables)]
        let (mut $c, mut $s) = $w.core_mut();
        $crate::with_core!(@rigid $e)
    }};
    ($w:ident, $c:ident => $e:expr) => {
        $crate::with_core!($w, $c, _scratch => $e)
    };
    (grow $w:ident, $c:ident => $e:expr) => {{
        #[allow(unused_mut)]
        let mut $c = $w.core_grow();
        $crate::with_core!(@rigid $e)
    }};
}
pub(crate) use with_core;

impl<R: Real, A: Access> Core<'_, R, A> {
    /// Writes everything that influences the future, in canonical order.
    pub(crate) fn write_state<const RIGID: bool, W: StateSink>(&self, s: &mut W) {
        s.put_u64(*self.frame);
        self.config.write_state(s);
        self.particles.write_state(s);
        s.put_u32(self.constraints.slots().len() as u32);
        for slot in self.constraints.slots() {
            s.put_u32(slot.generation);
            match &slot.item {
                None => s.put_u8(0),
                Some(c) => c.write_state(s),
            }
        }
        s.put_u32(self.colliders.slots().len() as u32);
        for slot in self.colliders.slots() {
            s.put_u32(slot.generation);
            match &slot.item {
                None => s.put_u8(0),
                Some(c) => c.write_state(s),
            }
        }
        for &k in self.group_damping.iter() {
            s.put_real(k);
        }
        // With no body or joint capacity the sections are just their counts,
        // 0 (the same bytes either way); the compile-time guards (`RIGID`: the
        // world has body or joint capacity) keep the record code out of a particle-only firmware (issue 7's flash budget).
        if RIGID {
            self.bodies.write_state(s);
        } else {
            s.put_u32(0);
        }
        s.put_u32(self.joints.slots().len() as u32);
        if RIGID {
            for slot in self.joints.slots() {
                s.put_u32(slot.generation);
                match &slot.item {
                    None => s.put_u8(0),
                    Some(j) => j.write_state(s),
                }
            }
        }
    }
}

impl Scratch<'_> {
    /// Empties the scratch arrays.
    pub(crate) fn clear(&mut self) {
        self.broadphase.clear_arrays();
        self.body_grid.clear_arrays();
    }
}

impl<R: Real> Core<'_, R, Unique> {
    /// Recomputes every constraint's `k'` if the pass count changed.
    pub(crate) fn refresh_stiffness<const RIGID: bool>(&mut self) {
        let passes = self.config.passes();
        if passes != *self.passes {
            *self.passes = passes;
            for c in self.constraints.iter_mut() {
                c.solve_mut().refresh(passes);
            }
            if RIGID {
                for j in self.joints.iter_mut() {
                    j.refresh(passes);
                }
            }
        }
    }
    /// [`crate::World::remove_particle`].
    pub(crate) fn remove_particle(&mut self, h: ParticleHandle) -> Result<u32> {
        let i = self.particles.check(h.index, h.generation)?;
        let mut removed = 0;
        for slot in 0..self.constraints.slots().len() {
            let uses = match self.constraints.slots().get(slot).and_then(|s| s.item.as_ref()) {
                Some(c) => {
                    let (idx, n) = c.particle_indices();
                    idx.get(..n).is_some_and(|idx| idx.contains(&(i as u32)))
                }
                None => false,
            };
            if uses && self.constraints.remove_at(slot).is_some() {
                removed += 1;
            }
        }
        for slot in 0..self.joints.slots().len() {
            let uses = self
                .joints
                .slots()
                .get(slot)
                .and_then(|s| s.item.as_ref())
                .is_some_and(|j| j.particle() == Some(i as u32));
            if uses && self.joints.remove_at(slot).is_some() {
                removed += 1;
            }
        }
        self.particles.kill(i);
        Ok(removed)
    }
}

impl<R: Real> Core<'_, R, Grow> {
    /// Empties everything and sets `config` (valid): the state of
    /// `World::new(config)`.
    pub(crate) fn clear(&mut self, config: WorldConfig<R>) {
        *self.passes = config.passes();
        *self.config = config;
        self.particles.clear_arrays();
        *self.particles.live = 0;
        self.constraints.clear();
        self.colliders.clear();
        self.contacts.list.clear();
        self.bodies.clear_arrays();
        *self.bodies.live = 0;
        self.bodies.lane_a.fill(R::ZERO);
        self.bodies.lane_b.fill(R::ZERO);
        self.bodies.lane_c.fill(R::ZERO);
        *self.bodies.inv_h = R::ZERO;
        self.joints.clear();
        self.body_contacts.list.clear();
        self.body_contacts.statics = 0;
        *self.group_damping = [R::ZERO; DAMPING_GROUPS];
        *self.frame = 0;
        *self.last_stats = StepStats::default();
    }
    /// Reads what [`Core::write_state`] wrote, in the same order, and
    /// validates all of it; with `out`, also stores it there.
    ///
    /// Restore runs this twice over the same bytes: first with `None`
    /// (validate only: nothing is touched, so an error leaves the world
    /// unchanged), then with `Some(world)`, which cannot fail because every
    /// check is a pure function of the bytes already accepted. No temporary
    /// world is built, so restoring needs no stack beyond a few scalars.
    /// Liveness of the particles a constraint names is read straight from
    /// the particle records in the stream (they have a fixed size).
    ///
    /// Derived data is recomputed, not read: each constraint's per-pass
    /// stiffness `k'` and the pass count. Scratch (predicted positions,
    /// contacts of the last substep, last step's statistics) is reset.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        caps: &Caps,
        mut out: Option<&mut Self>,
    ) -> core::result::Result<(), RestoreError> {
        let frame = r.get_u64()?;
        let config = WorldConfig::read_state(r)?;
        let passes = config.passes();
        if let Some(w) = out.as_deref_mut() {
            *w.frame = frame;
            *w.config = config;
            *w.passes = passes;
            w.contacts.list.clear();
            *w.last_stats = StepStats::default();
        }
        let section = r.pos();
        let n = Particles::read_state(r, caps.particles, out.as_deref_mut().map(|w| &mut w.particles))?;
        let stream = r.stream();
        let slots = r.get_u32()?;
        if slots as usize > caps.constraints {
            return Err(RestoreError::CapacityExceeded);
        }
        if let Some(w) = out.as_deref_mut() {
            w.constraints.clear();
        }
        let mut ctx = ReadCtx::new(passes);
        for _ in 0..slots {
            let generation = r.get_u32()?;
            let item = if r.peek_u8()? == 0 {
                r.get_u8()?;
                None
            } else {
                let c = Constraint::read_state(r, &mut ctx)?;
                let (idx, k) = c.particle_indices();
                for &i in idx.get(..k).unwrap_or(&[]) {
                    if i >= n {
                        return Err(RestoreError::IndexOutOfRange);
                    }
                    if !Particles::<R>::alive_in_stream(stream, section, n, i) {
                        return Err(RestoreError::DeadParticle);
                    }
                }
                Some(c)
            };
            if let Some(w) = out.as_deref_mut() {
                w.constraints.push_slot(generation, item).map_err(|_| RestoreError::CapacityExceeded)?;
            }
        }
        let slots = r.get_u32()?;
        if slots as usize > caps.colliders {
            return Err(RestoreError::CapacityExceeded);
        }
        if let Some(w) = out.as_deref_mut() {
            w.colliders.clear();
        }
        for _ in 0..slots {
            let generation = r.get_u32()?;
            let item = if r.peek_u8()? == 0 {
                r.get_u8()?;
                None
            } else {
                Some(Collider::read_state(r)?)
            };
            if let Some(w) = out.as_deref_mut() {
                w.colliders.push_slot(generation, item).map_err(|_| RestoreError::CapacityExceeded)?;
            }
        }
        for g in 0..DAMPING_GROUPS {
            let k = r.get_real::<R>()?;
            if k < R::ZERO || k > R::ONE {
                return Err(RestoreError::Invalid(Error::InvalidStiffness));
            }
            if let Some(w) = out.as_deref_mut() {
                w.group_damping[g] = k;
            }
        }
        let body_section = r.pos();
        let nb = Bodies::read_state(r, caps.bodies, config.bounds, out.as_deref_mut().map(|w| &mut w.bodies))?;
        let slots = r.get_u32()?;
        if slots as usize > caps.joints {
            return Err(RestoreError::CapacityExceeded);
        }
        if let Some(w) = out.as_deref_mut() {
            w.joints.clear();
            w.body_contacts.list.clear();
        }
        let body_ok = |b: u32| b == crate::joint::WORLD || Bodies::<R>::alive_in_stream(stream, body_section, nb, b);
        for _ in 0..slots {
            let generation = r.get_u32()?;
            let item = if r.peek_u8()? == 0 {
                r.get_u8()?;
                None
            } else {
                let j = Joint::read_state(r, passes)?;
                let (b1, b2) = j.bodies();
                if !body_ok(b1) || !body_ok(b2) {
                    return Err(RestoreError::DeadBody);
                }
                if let Some(i) = j.particle() {
                    if i >= n {
                        return Err(RestoreError::IndexOutOfRange);
                    }
                    if !Particles::<R>::alive_in_stream(stream, section, n, i) {
                        return Err(RestoreError::DeadParticle);
                    }
                }
                Some(j)
            };
            if let Some(w) = out.as_deref_mut() {
                w.joints.push_slot(generation, item).map_err(|_| RestoreError::CapacityExceeded)?;
            }
        }
        Ok(())
    }
}
