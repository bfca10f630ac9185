//! The world: fixed-capacity storage and the user-facing API.
//!
//! Every method that takes user data validates all of it before changing
//! anything, so on `Err` the world (and its [`World::state_hash`]) is
//! unchanged.

use crate::body::contact::BodyContactStore;
use crate::body::BodyStore;
use crate::capacities::Capacities;
use crate::collision::broadphase::BroadphaseStore;
use crate::collision::contact::ContactStore;
use crate::collision::{Collider, ContactInfo};
use crate::config::WorldConfig;
use crate::constants::{DAMPING_GROUPS, MAX_ITERATIONS, MAX_SUBSTEPS};
use crate::constraint::{Constraint, DistanceKind, Stiffness, TetherLength};
use crate::engine::{Caps, Core, Scratch};
use crate::error::{Error, Result};
use crate::handle::{live_generation, ColliderHandle, ConstraintHandle, ParticleHandle, SlotStore};
use crate::insert::Links;
use crate::joint::Joint;
use crate::math::Vec3;
use crate::particle::{ParticleDesc, ParticleStore, ALIVE, HAS_TARGET};
use crate::real::Real;
use crate::savestate::Topo;
use crate::state::Fnv1a;
use crate::stats::StepStats;
use crate::store::{Grow, Shared, Unique};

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

/// A simulation world with fixed capacities: `PARTICLES` particles,
/// `CONSTRAINTS` constraints, `CONTACTS` particle contacts per substep,
/// `COLLIDERS` static colliders (default 8), and for rigid bodies `BODIES`
/// bodies, `JOINTS` joints and `BODY_CONTACTS` body contacts per substep (all
/// default 0, so a particle-only world pays nothing for them).
///
/// Name the capacities instead of listing them with [`world!`](crate::world!)
/// and [`crate::Capacities`] (`world!(f32 { bodies: 55, body_contacts: 1024,
/// colliders: 1 })`), or use [`ParticleWorld`] / [`RigidWorld`].
///
/// Every world shape of one scalar shares one copy of the solver: the
/// capacities only size the storage.
///
/// Where the world lives is up to you, and nothing is copied through the
/// stack to put it there:
/// - in a `static` (wrapped in whatever cell your platform uses):
///   [`World::zeroed`] is a `const fn` whose value is all zero bytes, so the
///   world lands in `.bss` (no flash image of it); configure it at run time
///   with [`World::set_config`] (or [`World::reset`]);
/// - in a field of your own struct, re-initialised in place by
///   [`World::reset`];
/// - on the heap: the all-zero bytes of a `World` are [`World::zeroed`]
///   (guaranteed, and checked by the tests), so zeroed memory from
///   `Box::new_zeroed` is a valid world; see `tests/storage.rs`;
/// - on the stack, `World::new(config)` (a `const fn` too).
///
/// Its size for `f32` is `568 + 94 × PARTICLES + 48 × CONSTRAINTS + 40 ×
/// CONTACTS + 72 × COLLIDERS + 222 × BODIES + 136 × JOINTS + 84 ×
/// BODY_CONTACTS` bytes, up to alignment padding (`tests/sizes.rs`; of a
/// particle's 94 bytes 32 and of a body's 214 bytes 60 are the step's
/// scratch, docs/BENCHMARKS.md).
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
    pub(crate) particles: ParticleStore<R, PARTICLES>,
    pub(crate) constraints: SlotStore<Constraint<R>, CONSTRAINTS>,
    pub(crate) colliders: SlotStore<Collider<R>, COLLIDERS>,
    pub(crate) contacts: ContactStore<R, CONTACTS>,
    pub(crate) bodies: BodyStore<R, BODIES>,
    pub(crate) joints: SlotStore<Joint<R>, JOINTS>,
    pub(crate) body_contacts: BodyContactStore<R, BODY_CONTACTS>,
    /// Broadphase scratch (not state: rebuilt every substep).
    pub(crate) broadphase: BroadphaseStore<PARTICLES>,
    /// Body broadphase scratch (not state).
    pub(crate) body_grid: BroadphaseStore<BODIES>,
    /// Rigid-mode damping coefficient of groups `1..=16` (index `g − 1`).
    pub(crate) group_damping: [R; DAMPING_GROUPS],
    pub(crate) frame: u64,
    /// The pass count (`substeps × iterations`) the constraints' `k'` were
    /// computed for.
    pub(crate) passes: u32,
    pub(crate) last_stats: StepStats,
    /// Fingerprint of the topology: a hash chain over every structural
    /// change (items added, with their contents, or removed; restore,
    /// reset), checked by [`World::load_state`]. Not state: not hashed or
    /// snapshotted (see [`crate::savestate`]).
    pub(crate) topology: u64,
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
        // A compile error for a scalar that is not bit-exact on this target (f32 on x87).
        #[allow(clippy::let_unit_value)]
        let () = R::TARGET_CHECK;
        Self {
            // Must equal `config.passes()` (not callable in a const fn).
            passes: clamp_const(config.substeps, MAX_SUBSTEPS) * clamp_const(config.iterations, MAX_ITERATIONS),
            config,
            particles: ParticleStore::new(),
            constraints: SlotStore::new(),
            colliders: SlotStore::new(),
            contacts: ContactStore::new(),
            bodies: BodyStore::new(),
            joints: SlotStore::new(),
            body_contacts: BodyContactStore::new(),
            broadphase: BroadphaseStore::new(),
            body_grid: BroadphaseStore::new(),
            group_damping: [R::ZERO; DAMPING_GROUPS],
            frame: 0,
            topology: 0,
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
    /// An empty world with an unset (all-zero) configuration, every byte of
    /// which is zero: a `static` initialised with it is placed in `.bss`
    /// (zero-initialised at boot, no copy in flash), and zeroed heap memory
    /// is this value. [`World::step`] returns [`Error::InvalidConfig`] until
    /// a configuration is set with [`World::set_config`] or [`World::reset`].
    ///
    /// ```
    /// use core::cell::RefCell;
    /// use smolpbd::{world, WorldConfig, ParticleDesc, Vec3, Error};
    ///
    /// type Rope = world!(f32 { particles: 64, constraints: 63 });
    /// // (On a single-core MCU use your platform's mutex instead of a
    /// // thread-local cell.)
    /// std::thread_local! {
    ///     static WORLD: RefCell<Rope> = const { RefCell::new(Rope::zeroed()) };
    /// }
    /// WORLD.with_borrow_mut(|w| {
    ///     assert_eq!(w.step(), Err(Error::InvalidConfig));
    ///     w.set_config(WorldConfig::default()).unwrap();
    ///     w.add_particle(ParticleDesc::new(Vec3::ZERO)).unwrap();
    ///     w.step().unwrap();
    /// });
    /// ```
    #[must_use]
    pub const fn zeroed() -> Self {
        let mut w = Self::new(WorldConfig::UNSET);
        w.passes = 0;
        w
    }
    /// Empties the world in place and sets `config` (validated first; on
    /// `Err` nothing changes): afterwards it is equal to
    /// `World::new(config)` (the same [`World::state_hash`], the same
    /// future), without a world-sized temporary.
    pub fn reset(&mut self, config: WorldConfig<R>) -> Result<()> {
        config.validate()?;
        self.core_grow().clear(config);
        let (_, mut s) = self.core_mut();
        s.clear();
        self.fold_topology(Topo::Reset, 0, 0, |_| ());
        Ok(())
    }
    /// This world type's capacities.
    pub const CAPACITIES: Capacities =
        Capacities { particles: P, constraints: C, contacts: K, colliders: S, bodies: B, joints: J, body_contacts: BK };

    // ----- configuration -------------------------------------------------

    /// The current configuration.
    #[must_use]
    pub fn config(&self) -> &WorldConfig<R> {
        &self.config
    }
    /// Replaces the configuration (validated first). The per-pass stiffness
    /// of every constraint is recomputed for the new pass count. A changed
    /// configuration wakes every sleeping body.
    pub fn set_config(&mut self, config: WorldConfig<R>) -> Result<()> {
        config.validate()?;
        if config != self.config {
            self.bodies.view_mut().wake_all();
        }
        self.config = config;
        self.refresh_stiffness();
        Ok(())
    }
    /// Recomputes every constraint's `k'` if the pass count changed.
    pub(crate) fn refresh_stiffness(&mut self) {
        crate::with_core!(self, c => c.refresh_stiffness::<RIGID>());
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
        crate::insert::add_particle(&mut self.particles.grow(), &mut self.topology, &desc)
    }
    /// Removes a particle and every constraint (and particle attachment)
    /// that uses it (so nothing ever points at a removed particle). Returns
    /// how many constraints and attachments were removed with it. The slot is reused by a later
    /// `add_particle` with a new generation.
    pub fn remove_particle(&mut self, h: ParticleHandle) -> Result<u32> {
        let removed = crate::with_core!(self, c => c.remove_particle(h))?;
        self.fold_topology(Topo::RemoveParticle, h.index, h.generation, |_| ());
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
    pub(crate) fn pidx(&self, h: ParticleHandle) -> Result<usize> {
        crate::handle::check_soa(&self.particles.generation, &self.particles.flags, h.index, h.generation)
    }
    /// Position, m.
    pub fn position(&self, h: ParticleHandle) -> Result<Vec3<R>> {
        self.particles.x.get(self.pidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Velocity, m/s.
    pub fn velocity(&self, h: ParticleHandle) -> Result<Vec3<R>> {
        self.particles.v.get(self.pidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Inverse mass, 1/kg.
    pub fn inv_mass(&self, h: ParticleHandle) -> Result<R> {
        self.particles.w.get(self.pidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Collision radius, m.
    pub fn radius(&self, h: ParticleHandle) -> Result<R> {
        self.particles.radius.get(self.pidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Teleports a particle (no velocity change).
    pub fn set_position(&mut self, h: ParticleHandle, x: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !x.is_finite() {
            return Err(Error::NonFinite);
        }
        let ps = &mut self.particles;
        crate::slice::set_at!(ps, i, { x = x, p = x });
        Ok(())
    }
    /// Sets a particle's velocity, m/s.
    pub fn set_velocity(&mut self, h: ParticleHandle, v: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !v.is_finite() {
            return Err(Error::NonFinite);
        }
        let ps = &mut self.particles;
        crate::slice::set_at!(ps, i, { v = v });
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
        let ps = &mut self.particles;
        crate::slice::set_at!(ps, i, { w = w });
        Ok(())
    }
    /// Adds a force, N, applied during the next step (then cleared).
    pub fn apply_force(&mut self, h: ParticleHandle, f: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !f.is_finite() {
            return Err(Error::NonFinite);
        }
        let Some(force) = self.particles.force.get_mut(i) else { return Err(Error::InvalidHandle) };
        let sum = *force + f;
        if !sum.is_finite() {
            return Err(Error::NonFinite);
        }
        *force = sum;
        Ok(())
    }
    /// Applies an impulse, N·s, now: `v += w j`. No effect on an
    /// infinite-mass particle.
    pub fn apply_impulse(&mut self, h: ParticleHandle, j: Vec3<R>) -> Result<()> {
        let i = self.pidx(h)?;
        if !j.is_finite() {
            return Err(Error::NonFinite);
        }
        let ps = &mut self.particles;
        let (Some(v0), Some(&w)) = (ps.v.get_mut(i), ps.w.get(i)) else { return Err(Error::InvalidHandle) };
        let v = *v0 + j * w;
        if !v.is_finite() {
            return Err(Error::NonFinite);
        }
        *v0 = v;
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
        let ps = &mut self.particles;
        let (Some(&w), Some(&flags)) = (ps.w.get(i), ps.flags.get(i)) else { return Err(Error::InvalidHandle) };
        if w != R::ZERO {
            return Err(Error::WrongKind);
        }
        crate::slice::set_at!(ps, i, { target = x, flags = flags | HAS_TARGET });
        Ok(())
    }
    /// Live particles in slot order: handle, position, radius.
    pub fn particles(&self) -> impl Iterator<Item = (ParticleHandle, Vec3<R>, R)> + '_ {
        let ps = &self.particles;
        (0..ps.x.len())
            .filter(move |&i| ps.flags[i] & ALIVE != 0)
            .map(move |i| (ParticleHandle { index: i as u32, generation: ps.generation[i] }, ps.x[i], ps.radius[i]))
    }
    /// The handle of the live particle in slot `index` (`None` for a free
    /// or missing slot), e.g. of a slot that [`Constraint::particle_indices`]
    /// or a contact names.
    #[must_use]
    pub fn particle_handle(&self, index: u32) -> Option<ParticleHandle> {
        let generation = live_generation(&self.particles.generation, &self.particles.flags, index)?;
        Some(ParticleHandle { index, generation })
    }
    /// The position of the live particle in slot `index` (for drawing
    /// constraints from [`Constraint::particle_indices`]).
    #[must_use]
    pub fn position_at(&self, index: u32) -> Option<Vec3<R>> {
        let i = index as usize;
        if i < self.particles.x.len() && self.particles.view().is_alive(i) {
            Some(self.particles.x[i])
        } else {
            None
        }
    }

    // ----- constraints ---------------------------------------------------

    /// The particles, configuration and constraint slots, borrowed for
    /// the capacity-free `add_*` code ([`crate::insert`]).
    fn links(&mut self) -> Links<'_, R> {
        self.links_and_scratch().0
    }
    /// [`World::links`], and beside it the particle broadphase's scratch and
    /// the particles' inverse masses (what [`World::add_tethers`] needs).
    fn links_and_scratch(&mut self) -> (Links<'_, R>, &mut BroadphaseStore<P>, &[R]) {
        let links = Links {
            x: &self.particles.x,
            generation: &self.particles.generation,
            flags: &self.particles.flags,
            config: &self.config,
            constraints: &mut self.constraints,
            topology: &mut self.topology,
        };
        (links, &mut self.broadphase, &self.particles.w)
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
        self.links().distance(a, b, None, kind, stiffness)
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
        self.links().distance(a, b, Some(rest), kind, stiffness)
    }
    /// Adds long-range attachments ("tethers", [`crate::constraint::tether`]):
    /// for each anchor, in the order given, a [`DistanceKind::MaxLength`]
    /// constraint from every particle it reaches, in slot order, to the
    /// anchor, whose length is the shortest path between them over the
    /// distance constraints' rest lengths (sticks and ropes;
    /// [`TetherLength::Geodesic`]) or their straight distance now
    /// ([`TetherLength::Straight`], for a cloth that is flat now). Particles
    /// of inverse mass 0 get none. Anchor the cloth's or rope's pinned
    /// particles; a hanging cloth then stretches only as far as its own
    /// constraints let it locally, at any pass count. Returns the number of
    /// tethers added (anchors × reached moving particles: mind the
    /// constraint capacity).
    ///
    /// Errors, with the world unchanged: [`Error::InvalidHandle`] /
    /// [`Error::StaleHandle`] for an anchor, [`Error::DuplicateParticle`]
    /// for an anchor given twice, an invalid `stiffness`,
    /// [`Error::CapacityFull`] when the tethers do not all fit, and
    /// [`Error::NonFinite`] when a path's length overflows.
    pub fn add_tethers(
        &mut self,
        anchors: &[ParticleHandle],
        length: TetherLength,
        stiffness: Stiffness<R>,
    ) -> Result<usize> {
        // The search's scratch: the particle broadphase's arrays (rebuilt by
        // every substep, not state), one entry per particle slot.
        let n = self.particles.x.len();
        let (mut links, bp, w) = self.links_and_scratch();
        let mut bp = bp.grow();
        bp.cell.clear();
        bp.cand.clear();
        for _ in 0..n {
            let _ = bp.cell.push(0);
            let _ = bp.cand.push(0);
        }
        let bp = bp.unique();
        links.tethers(anchors, length, stiffness, w, bp.cell, bp.cand)
    }
    /// Attaches particle `a` to the world point `target`.
    pub fn add_attachment(
        &mut self,
        a: ParticleHandle,
        target: Vec3<R>,
        stiffness: Stiffness<R>,
    ) -> Result<ConstraintHandle> {
        self.links().attachment(a, target, stiffness)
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
        self.links().bending([e0, e1, o0, o1], stiffness)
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
        self.links().volume([a, b, c, d], stiffness)
    }
    /// Removes a constraint.
    pub fn remove_constraint(&mut self, h: ConstraintHandle) -> Result<()> {
        self.constraints.remove(h.index, h.generation)?;
        self.fold_topology(Topo::RemoveConstraint, h.index, h.generation, |_| ());
        Ok(())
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
        self.fold_topology(Topo::AddCollider, index, generation, |h| c.write_state(h));
        // (Sleeping bodies have no contacts: a new collider wakes them.)
        self.bodies.view_mut().wake_all();
        Ok(ColliderHandle { index, generation })
    }
    /// Removes a static collider (and wakes every sleeping body).
    pub fn remove_collider(&mut self, h: ColliderHandle) -> Result<()> {
        self.colliders.remove(h.index, h.generation).map(|_| ())?;
        self.fold_topology(Topo::RemoveCollider, h.index, h.generation, |_| ());
        self.bodies.view_mut().wake_all();
        Ok(())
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

    /// The capacities as run-time values.
    pub(crate) const CAPS: Caps =
        Caps { particles: P, constraints: C, contacts: K, colliders: S, bodies: B, joints: J, body_contacts: BK };
    /// Whether the world has room for bodies or joints: if not, none of
    /// their code is instantiated for it (a particle-only firmware links no
    /// body code).
    pub(crate) const RIGID: bool = B > 0 || J > 0;
    /// Bytes [`Core::write_state`] writes at most.
    pub(crate) const STATE_MAX_BYTES: usize = Self::CAPS.state_max_bytes::<R>();

    /// A shared view of the whole world (see [`crate::store`]).
    #[inline]
    pub(crate) fn core(&self) -> Core<'_, R, Shared> {
        Core {
            config: &self.config,
            particles: self.particles.view(),
            constraints: &self.constraints,
            colliders: &self.colliders,
            contacts: &self.contacts,
            bodies: self.bodies.view(),
            joints: &self.joints,
            body_contacts: &self.body_contacts,
            group_damping: &self.group_damping,
            frame: &self.frame,
            passes: &self.passes,
            last_stats: &self.last_stats,
        }
    }
    /// An exclusive view of the whole world whose lengths may change
    /// (restore, reset).
    #[inline]
    pub(crate) fn core_grow(&mut self) -> Core<'_, R, Grow> {
        Core {
            config: &mut self.config,
            particles: self.particles.grow(),
            constraints: &mut *self.constraints,
            colliders: &mut *self.colliders,
            contacts: &mut *self.contacts,
            bodies: self.bodies.grow(),
            joints: &mut *self.joints,
            body_contacts: &mut *self.body_contacts,
            group_damping: &mut self.group_damping,
            frame: &mut self.frame,
            passes: &mut self.passes,
            last_stats: &mut self.last_stats,
        }
    }
    /// An exclusive view of the whole world, and the step's scratch.
    #[inline]
    pub(crate) fn core_mut(&mut self) -> (Core<'_, R, Unique>, Scratch<'_>) {
        let core = Core {
            config: &mut self.config,
            particles: self.particles.view_mut(),
            constraints: &mut *self.constraints,
            colliders: &mut *self.colliders,
            contacts: &mut *self.contacts,
            bodies: self.bodies.view_mut(),
            joints: &mut *self.joints,
            body_contacts: &mut *self.body_contacts,
            group_damping: &mut self.group_damping,
            frame: &mut self.frame,
            passes: &mut self.passes,
            last_stats: &mut self.last_stats,
        };
        let scratch = Scratch { broadphase: self.broadphase.grow(), body_grid: self.body_grid.grow() };
        (core, scratch)
    }

    /// A 64-bit FNV-1a hash of every value that influences the future
    /// (the configuration, positions, velocities, masses, radii, pending
    /// forces and kinematic targets, constraints, colliders, damping groups,
    /// the frame counter), in slot order, with −0 canonicalised. Equal on
    /// every target for the same sequence of calls.
    #[must_use]
    pub fn state_hash(&self) -> u64 {
        let mut h = Fnv1a::new();
        crate::with_core!(&self, c => c.write_state::<RIGID, _>(&mut h));
        h.0
    }
}

/// A world of particles only (no body or joint capacity, so no body code is
/// linked): `P` particles, `C` constraints, `K` contacts per substep and `S`
/// colliders (default 8).
pub type ParticleWorld<R, const P: usize, const C: usize, const K: usize, const S: usize = 8> =
    World<R, P, C, K, S, 0, 0, 0>;

/// A world of rigid bodies only: `B` bodies, `BK` body contacts per substep,
/// `J` joints (default 0) and `S` colliders (default 8); no particle
/// capacity.
pub type RigidWorld<R, const B: usize, const BK: usize, const J: usize = 0, const S: usize = 8> =
    World<R, 0, 0, 0, S, B, J, BK>;
