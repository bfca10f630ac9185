//! The world: fixed-capacity storage and the user-facing API.
//!
//! Every method that takes user data validates all of it before changing
//! anything, so on `Err` the world (and its [`World::state_hash`]) is
//! unchanged.

use crate::body::contact::BodyContacts;
use crate::body::pair::PairScratch;
use crate::body::Bodies;
use crate::collision::{Broadphase, Collider, ContactInfo, Contacts};
use crate::config::WorldConfig;
use crate::constants::{DAMPING_GROUPS, MAX_ITERATIONS, MAX_SUBSTEPS};
use crate::constraint::{Attachment, Bending, Constraint, Distance, DistanceKind, ReadCtx, Stiffness, Volume};
use crate::error::{Error, Result};
use crate::handle::{ColliderHandle, ConstraintHandle, ParticleHandle, Slots};
use crate::joint::Joint;
use crate::math::Vec3;
use crate::particle::{ParticleDesc, Particles, ALIVE, HAS_TARGET};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{Fnv1a, StateReader, StateSink};
use crate::stats::StepStats;

/// `x` clamped to `1..=max` in a `const` context.
const fn clamp_const(x: u32, max: u32) -> u32 {
    if x < 1 {
        1
    } else if x > max {
        max
    } else {
        x
    }
}

/// A simulation world with fixed capacities:
/// `PARTICLES` particles, `CONSTRAINTS` constraints, `CONTACTS` particle
/// contacts per substep, `COLLIDERS` static colliders (default 8), and for
/// rigid bodies `BODIES` bodies, `JOINTS` joints and `BODY_CONTACTS` body
/// contacts per substep (all default 0, so a particle-only world pays nothing
/// for them).
///
/// `World::new` is a `const fn`, so a world can live in a `static` (wrapped
/// in whatever cell your platform uses) with no allocation. Its size for
/// `f32` is `536 + 94 × PARTICLES + 48 × CONSTRAINTS + 40 × CONTACTS +
/// 72 × COLLIDERS + 225 × BODIES + 136 × JOINTS + 84 × BODY_CONTACTS` bytes,
/// up to alignment padding (`tests/sizes.rs`, `docs/BENCHMARKS.md`).
#[derive(Clone, Debug)]
pub struct World<
    R: Real,
    const PARTICLES: usize,
    const CONSTRAINTS: usize,
    const CONTACTS: usize,
    const COLLIDERS: usize = 8,
    const BODIES: usize = 0,
    const JOINTS: usize = 0,
    const BODY_CONTACTS: usize = 0,
> {
    pub(crate) config: WorldConfig<R>,
    pub(crate) particles: Particles<R, PARTICLES>,
    pub(crate) constraints: Slots<Constraint<R>, CONSTRAINTS>,
    pub(crate) colliders: Slots<Collider<R>, COLLIDERS>,
    pub(crate) contacts: Contacts<R, CONTACTS>,
    pub(crate) bodies: Bodies<R, BODIES>,
    pub(crate) joints: Slots<Joint<R>, JOINTS>,
    pub(crate) body_contacts: BodyContacts<R, BODY_CONTACTS>,
    /// Broadphase scratch (not state: rebuilt every substep).
    pub(crate) broadphase: Broadphase<PARTICLES>,
    /// Body broadphase scratch (not state).
    pub(crate) body_pairs: PairScratch<R, BODIES>,
    /// Rigid-mode damping coefficient of groups `1..=16` (index `g − 1`).
    pub(crate) group_damping: [R; DAMPING_GROUPS],
    pub(crate) frame: u64,
    /// The pass count (`substeps × iterations`) the constraints' `k'` were
    /// computed for.
    pub(crate) passes: u32,
    pub(crate) last_stats: StepStats,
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
    /// An empty world. `const`, so it can initialise a `static`. The config
    /// is checked by [`World::step`] (which returns [`Error::InvalidConfig`]
    /// and does nothing if it is out of range); [`World::try_new`] checks it
    /// up front.
    #[must_use]
    pub const fn new(config: WorldConfig<R>) -> Self {
        Self {
            // Must equal `config.passes()` (not callable in a const fn).
            passes: clamp_const(config.substeps, MAX_SUBSTEPS) * clamp_const(config.iterations, MAX_ITERATIONS),
            config,
            particles: Particles::new(),
            constraints: Slots::new(),
            colliders: Slots::new(),
            contacts: Contacts::new(),
            bodies: Bodies::new(),
            joints: Slots::new(),
            body_contacts: BodyContacts::new(),
            broadphase: Broadphase::new(),
            body_pairs: PairScratch::new(),
            group_damping: [R::ZERO; DAMPING_GROUPS],
            frame: 0,
            last_stats: StepStats {
                contacts_found: 0,
                contacts_dropped: 0,
                degenerate_skipped: 0,
                speed_clamped: 0,
                bounds_clamped: 0,
            },
        }
    }
    /// An empty world, with the config validated.
    pub fn try_new(config: WorldConfig<R>) -> Result<Self> {
        config.validate()?;
        Ok(Self::new(config))
    }

    // ----- configuration -------------------------------------------------

    /// The current configuration.
    #[must_use]
    pub fn config(&self) -> &WorldConfig<R> {
        &self.config
    }
    /// Replaces the configuration (validated first). The per-pass stiffness
    /// of every constraint is recomputed for the new pass count.
    pub fn set_config(&mut self, config: WorldConfig<R>) -> Result<()> {
        config.validate()?;
        self.config = config;
        self.refresh_stiffness();
        Ok(())
    }
    /// Recomputes every constraint's `k'` if the pass count changed.
    pub(crate) fn refresh_stiffness(&mut self) {
        let passes = self.config.passes();
        if passes != self.passes {
            self.passes = passes;
            for c in self.constraints.iter_mut() {
                c.solve_mut().refresh(passes);
            }
            if J > 0 {
                for j in self.joints.iter_mut() {
                    j.refresh(passes);
                }
            }
        }
    }
    /// Sets the rigid-mode damping of group `group ∈ 1..=16` to `k ∈ [0, 1]`
    /// (fraction of the non-rigid velocity removed per step) [PBD07 §3.5].
    pub fn set_group_damping(&mut self, group: u8, k: R) -> Result<()> {
        if !k.is_finite() {
            return Err(Error::NonFinite);
        }
        if group == 0 || group as usize > DAMPING_GROUPS {
            return Err(Error::InvalidConfig);
        }
        if k < R::ZERO || k > R::ONE {
            return Err(Error::InvalidStiffness);
        }
        self.group_damping[group as usize - 1] = k;
        Ok(())
    }
    /// Steps taken so far.
    #[must_use]
    pub fn frame(&self) -> u64 {
        self.frame
    }
    /// Statistics of the last step.
    #[must_use]
    pub fn last_stats(&self) -> StepStats {
        self.last_stats
    }

    // ----- particles -----------------------------------------------------

    /// Adds a particle (validated: finite, non-negative inverse mass and
    /// radius, group in range).
    pub fn add_particle(&mut self, desc: ParticleDesc<R>) -> Result<ParticleHandle> {
        desc.validate()?;
        let (index, generation) = self.particles.insert(&desc)?;
        Ok(ParticleHandle { index, generation })
    }
    /// Removes a particle and every constraint (and particle attachment)
    /// that uses it (so nothing ever points at a removed particle). Returns
    /// how many constraints and attachments were removed with it. The slot is reused by a later
    /// `add_particle` with a new generation.
    pub fn remove_particle(&mut self, h: ParticleHandle) -> Result<u32> {
        let i = self.particles.check(h.index, h.generation)?;
        let mut removed = 0;
        for slot in 0..self.constraints.slots().len() {
            let uses = match &self.constraints.slots()[slot].item {
                Some(c) => {
                    let (idx, n) = c.particle_indices();
                    idx[..n].contains(&(i as u32))
                }
                None => false,
            };
            if uses && self.constraints.remove_at(slot).is_some() {
                removed += 1;
            }
        }
        for slot in 0..self.joints.slots().len() {
            let uses = self.joints.slots()[slot].item.as_ref().is_some_and(|j| j.particle() == Some(i as u32));
            if uses && self.joints.remove_at(slot).is_some() {
                removed += 1;
            }
        }
        self.particles.kill(i);
        Ok(removed)
    }
    /// Live particles.
    #[must_use]
    pub fn particle_count(&self) -> usize {
        self.particles.live as usize
    }
    /// Constraints stored.
    #[must_use]
    pub fn constraint_count(&self) -> usize {
        self.constraints.len()
    }
    fn pidx(&self, h: ParticleHandle) -> Result<usize> {
        self.particles.check(h.index, h.generation)
    }
    /// Position, m.
    pub fn position(&self, h: ParticleHandle) -> Result<Vec3<R>> {
        Ok(self.particles.x[self.pidx(h)?])
    }
    /// Velocity, m/s.
    pub fn velocity(&self, h: ParticleHandle) -> Result<Vec3<R>> {
        Ok(self.particles.v[self.pidx(h)?])
    }
    /// Inverse mass, 1/kg.
    pub fn inv_mass(&self, h: ParticleHandle) -> Result<R> {
        Ok(self.particles.w[self.pidx(h)?])
    }
    /// Collision radius, m.
    pub fn radius(&self, h: ParticleHandle) -> Result<R> {
        Ok(self.particles.radius[self.pidx(h)?])
    }
    /// Teleports a particle (no velocity change).
    pub fn set_position(&mut self, h: ParticleHandle, x: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !x.is_finite() {
            return Err(Error::NonFinite);
        }
        self.particles.x[i] = x;
        self.particles.p[i] = x;
        Ok(())
    }
    /// Sets a particle's velocity, m/s.
    pub fn set_velocity(&mut self, h: ParticleHandle, v: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !v.is_finite() {
            return Err(Error::NonFinite);
        }
        self.particles.v[i] = v;
        Ok(())
    }
    /// Sets a particle's inverse mass, 1/kg (`0` makes it static/kinematic).
    pub fn set_inv_mass(&mut self, h: ParticleHandle, w: R) -> Result<()> {
        let i = self.pidx(h)?;
        if !w.is_finite() {
            return Err(Error::NonFinite);
        }
        if w < R::ZERO {
            return Err(Error::InvalidMass);
        }
        self.particles.w[i] = w;
        Ok(())
    }
    /// Adds a force, N, applied during the next step (then cleared).
    pub fn apply_force(&mut self, h: ParticleHandle, f: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !f.is_finite() {
            return Err(Error::NonFinite);
        }
        let sum = self.particles.force[i] + f;
        if !sum.is_finite() {
            return Err(Error::NonFinite);
        }
        self.particles.force[i] = sum;
        Ok(())
    }
    /// Applies an impulse, N·s, now: `v += w j`. No effect on an
    /// infinite-mass particle.
    pub fn apply_impulse(&mut self, h: ParticleHandle, j: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !j.is_finite() {
            return Err(Error::NonFinite);
        }
        let v = self.particles.v[i] + j * self.particles.w[i];
        if !v.is_finite() {
            return Err(Error::NonFinite);
        }
        self.particles.v[i] = v;
        Ok(())
    }
    /// Moves a kinematic (infinite-mass) particle to `x` over the next step:
    /// it reaches `x` exactly at the end of the step, moving linearly through
    /// the substeps, and pushes what it touches. Afterwards it keeps the
    /// velocity it had (`(x − x_old)/dt`) until the next target. A particle
    /// with finite mass is rejected with [`Error::WrongKind`].
    pub fn set_kinematic_target(&mut self, h: ParticleHandle, x: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !x.is_finite() {
            return Err(Error::NonFinite);
        }
        if self.particles.w[i] != R::ZERO {
            return Err(Error::WrongKind);
        }
        self.particles.target[i] = x;
        self.particles.flags[i] |= HAS_TARGET;
        Ok(())
    }
    /// Live particles in slot order: handle, position, radius.
    pub fn particles(&self) -> impl Iterator<Item = (ParticleHandle, Vec3<R>, R)> + '_ {
        let ps = &self.particles;
        (0..ps.len())
            .filter(move |&i| ps.flags[i] & ALIVE != 0)
            .map(move |i| (ParticleHandle { index: i as u32, generation: ps.generation[i] }, ps.x[i], ps.radius[i]))
    }
    /// The position of the live particle in slot `index` (for drawing
    /// constraints from [`Constraint::particle_indices`]).
    #[must_use]
    pub fn position_at(&self, index: u32) -> Option<Vec3<R>> {
        let i = index as usize;
        if i < self.particles.len() && self.particles.is_alive(i) {
            Some(self.particles.x[i])
        } else {
            None
        }
    }

    // ----- constraints ---------------------------------------------------

    fn insert_constraint(&mut self, c: Constraint<R>) -> Result<ConstraintHandle> {
        let (index, generation) = self.constraints.insert(c)?;
        Ok(ConstraintHandle { index, generation })
    }
    /// A distance constraint whose rest length is the particles' current
    /// distance.
    pub fn add_distance(
        &mut self,
        a: ParticleHandle,
        b: ParticleHandle,
        kind: DistanceKind,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let (ia, ib) = (self.pidx(a)?, self.pidx(b)?);
        let rest = (self.particles.x[ia] - self.particles.x[ib]).length();
        self.add_distance_with_rest(a, b, rest, kind, stiffness)
    }
    /// A distance constraint with an explicit rest length `rest ≥ 0`, m.
    pub fn add_distance_with_rest(
        &mut self,
        a: ParticleHandle,
        b: ParticleHandle,
        rest: R,
        kind: DistanceKind,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let (ia, ib) = (self.pidx(a)?, self.pidx(b)?);
        let c = Distance::new(ia as u32, ib as u32, rest, kind, stiffness, self.config.passes())?;
        self.insert_constraint(Constraint::Distance(c))
    }
    /// Attaches particle `a` to the world point `target`.
    pub fn add_attachment(
        &mut self,
        a: ParticleHandle,
        target: Vec3<R>,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let ia = self.pidx(a)?;
        let c = Attachment::new(ia as u32, target, stiffness, self.config.passes())?;
        self.insert_constraint(Constraint::Attachment(c))
    }
    /// Moves an attachment's target point.
    pub fn set_attachment_target(&mut self, h: ConstraintHandle, target: Vec3<R>) -> Result<()> {
        if !target.is_finite() {
            self.constraints.check(h.index, h.generation)?;
            return Err(Error::NonFinite);
        }
        match self.constraints.get_mut(h.index, h.generation)? {
            Constraint::Attachment(a) => {
                a.target = target;
                Ok(())
            }
            _ => Err(Error::WrongKind),
        }
    }
    /// Isometric bending across the edge `e0–e1` shared by the triangles
    /// `(e0, e1, o0)` and `(e1, e0, o1)`; the current positions must be a
    /// non-degenerate configuration. The rest shape is flat (see
    /// [`crate::constraint::bending`]).
    pub fn add_bending(
        &mut self,
        e0: ParticleHandle,
        e1: ParticleHandle,
        o0: ParticleHandle,
        o1: ParticleHandle,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let idx = [self.pidx(e0)?, self.pidx(e1)?, self.pidx(o0)?, self.pidx(o1)?];
        let rest = idx.map(|i| self.particles.x[i]);
        let c = Bending::new(idx.map(|i| i as u32), rest, stiffness, self.config.passes())?;
        self.insert_constraint(Constraint::Bending(c))
    }
    /// A tetrahedral volume constraint; the rest volume is the current one
    /// (it must not be ~0).
    pub fn add_volume(
        &mut self,
        a: ParticleHandle,
        b: ParticleHandle,
        c: ParticleHandle,
        d: ParticleHandle,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        let idx = [self.pidx(a)?, self.pidx(b)?, self.pidx(c)?, self.pidx(d)?];
        let rest = idx.map(|i| self.particles.x[i]);
        let v = Volume::new(idx.map(|i| i as u32), rest, stiffness, self.config.passes())?;
        self.insert_constraint(Constraint::Volume(v))
    }
    /// Removes a constraint.
    pub fn remove_constraint(&mut self, h: ConstraintHandle) -> Result<()> {
        self.constraints.remove(h.index, h.generation).map(|_| ())
    }
    /// A constraint, read-only.
    pub fn constraint(&self, h: ConstraintHandle) -> Result<&Constraint<R>> {
        self.constraints.get(h.index, h.generation)
    }
    /// Live constraints in solve order.
    pub fn constraints(&self) -> impl Iterator<Item = (ConstraintHandle, &Constraint<R>)> + '_ {
        self.constraints.iter().map(|(index, generation, c)| (ConstraintHandle { index, generation }, c))
    }

    // ----- colliders -----------------------------------------------------

    /// Adds a static collider. Validated: [`Error::NonFinite`] for NaN/inf,
    /// [`Error::InvalidSize`] for a zero normal or quaternion or a size
    /// `≤ 0`, [`Error::InvalidConfig`] for a negative friction or a
    /// restitution outside `[0, 1]`. A plane's normal and a box's rotation
    /// are normalised (see [`crate::Shape`]).
    pub fn add_collider(&mut self, collider: Collider<R>) -> Result<ColliderHandle> {
        let c = collider.validated()?;
        let (index, generation) = self.colliders.insert(c)?;
        Ok(ColliderHandle { index, generation })
    }
    /// Removes a static collider.
    pub fn remove_collider(&mut self, h: ColliderHandle) -> Result<()> {
        self.colliders.remove(h.index, h.generation).map(|_| ())
    }
    /// A collider, read-only.
    pub fn collider(&self, h: ColliderHandle) -> Result<&Collider<R>> {
        self.colliders.get(h.index, h.generation)
    }
    /// Live colliders in slot order.
    pub fn colliders(&self) -> impl Iterator<Item = (ColliderHandle, &Collider<R>)> + '_ {
        self.colliders.iter().map(|(index, generation, c)| (ColliderHandle { index, generation }, c))
    }

    /// The contacts of the last substep, in canonical order (collider
    /// contacts by (particle, collider) slot, then particle pairs by
    /// (lower, higher) slot). Not part of the state: rebuilt every substep.
    pub fn contacts(&self) -> impl Iterator<Item = ContactInfo<R>> + '_ {
        self.contacts.infos()
    }

    // ----- determinism ---------------------------------------------------

    /// Writes everything that influences the future, in canonical order.
    pub(crate) fn write_state<W: StateSink>(&self, s: &mut W) {
        s.put_u64(self.frame);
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
        for k in self.group_damping {
            s.put_real(k);
        }
        // With no body or joint capacity the sections are just their counts,
        // 0 (the same bytes either way); the compile-time guards keep the
        // record code out of a particle-only firmware (issue 7's flash budget).
        if B > 0 {
            self.bodies.write_state(s);
        } else {
            s.put_u32(0);
        }
        s.put_u32(self.joints.slots().len() as u32);
        if J > 0 {
            for slot in self.joints.slots() {
                s.put_u32(slot.generation);
                match &slot.item {
                    None => s.put_u8(0),
                    Some(j) => j.write_state(s),
                }
            }
        }
    }
    /// Bytes [`World::write_state`] writes at most (keep in sync with it).
    pub(crate) const STATE_MAX_BYTES: usize = 8
        + WorldConfig::<R>::STATE_BYTES
        + Particles::<R, P>::MAX_STATE_BYTES
        + 4
        + C * (4 + Constraint::<R>::MAX_STATE_BYTES)
        + 4
        + S * (4 + Collider::<R>::MAX_STATE_BYTES)
        + DAMPING_GROUPS * R::BYTES
        + Bodies::<R, B>::MAX_STATE_BYTES
        + 4
        + J * (4 + Joint::<R>::MAX_STATE_BYTES);

    /// Reads what [`World::write_state`] wrote, in the same order, and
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
        mut out: Option<&mut Self>,
    ) -> core::result::Result<(), RestoreError> {
        let frame = r.get_u64()?;
        let config = WorldConfig::read_state(r)?;
        let passes = config.passes();
        if let Some(w) = out.as_deref_mut() {
            w.frame = frame;
            w.config = config;
            w.passes = passes;
            w.contacts.list.clear();
            w.last_stats = StepStats::default();
        }
        let section = r.pos();
        let n = Particles::read_state(r, out.as_deref_mut().map(|w| &mut w.particles))?;
        let stream = r.stream();
        let slots = r.get_u32()?;
        if slots as usize > C {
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
                for &i in &idx[..k] {
                    if i >= n {
                        return Err(RestoreError::IndexOutOfRange);
                    }
                    if !Particles::<R, P>::alive_in_stream(stream, section, n, i) {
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
        if slots as usize > S {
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
        let nb = Bodies::read_state(r, out.as_deref_mut().map(|w| &mut w.bodies))?;
        let slots = r.get_u32()?;
        if slots as usize > J {
            return Err(RestoreError::CapacityExceeded);
        }
        if let Some(w) = out.as_deref_mut() {
            w.joints.clear();
            w.body_contacts.list.clear();
        }
        let body_ok = |b: u32| b == crate::joint::WORLD || Bodies::<R, B>::alive_in_stream(stream, body_section, nb, b);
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
                    if !Particles::<R, P>::alive_in_stream(stream, section, n, i) {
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
    /// A 64-bit FNV-1a hash of every value that influences the future
    /// (the configuration, positions, velocities, masses, radii, pending
    /// forces and kinematic targets, constraints, colliders, damping groups,
    /// the frame counter), in slot order, with −0 canonicalised. Equal on
    /// every target for the same sequence of calls.
    #[must_use]
    pub fn state_hash(&self) -> u64 {
        let mut h = Fnv1a::new();
        self.write_state(&mut h);
        h.0
    }
}
