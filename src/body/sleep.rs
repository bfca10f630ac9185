//! Sleeping: bodies at rest stop costing anything until something wakes them.
//!
//! **Islands.** At the end of every step (when `WorldConfig::sleep_frames`
//! is not 0) the awake dynamic bodies are grouped into islands by a
//! union-find in slot order over the step's body–body contacts and the
//! body–body joints (each island's root is its lowest slot; static and
//! kinematic bodies join no island, as in Box2D and rapier). A body's
//! `sleep_timer` counts the frames in a row it has been under both
//! thresholds (`|v| ≤ sleep_linear_speed`, `|ω| ≤ sleep_angular_speed`);
//! a body that may not sleep (`NO_SLEEP`, a kinematic target, a particle
//! contact or attachment, a contact or joint with a moving kinematic body)
//! holds it at 0. An island falls asleep when every member's timer has
//! reached `sleep_frames`: each member gets `SLEEPING`, zero velocities and
//! the island's root as its `island`.
//!
//! **Sleeping bodies** are skipped by integration, the velocity update and
//! the speed clamp, take part in no contact with a static collider or
//! another sleeping body, and their joints are not solved: per substep a
//! sleeping body costs one flag test per stage.
//!
//! **Waking.** A sleeping body wakes with its whole island (every body with
//! the same `island`): through the API (any call that changes the body, its
//! joints, the colliders or the config), or at contact detection when an
//! awake dynamic or moving kinematic body, or a particle, comes within a
//! contact's margin of it, or a joint joins it to one. Contact detection
//! then runs again, so the woken island's resting contacts are in the
//! frame's list (repeated until nothing more wakes).
//!
//! Everything here runs in slot order with integer arithmetic and the
//! comparisons above, so sleep state is deterministic; it is part of the
//! state hash and the snapshot.

use super::contact::{BodyContacts, Other};
use super::{Bodies, ALIVE, HAS_TARGET, NOT_READY, NO_SLEEP, SLEEPING};
use crate::config::WorldConfig;
use crate::handle::Slots;
use crate::joint::Joint;
use crate::math::Vec3;
use crate::real::Real;
use crate::store::{Access, Unique};

impl<R: Real, A: Access> Bodies<'_, R, A> {
    /// Whether slot `i` is a live sleeping body.
    #[inline]
    pub(crate) fn is_sleeping(&self, i: usize) -> bool {
        self.flags.get(i).is_some_and(|f| f & (ALIVE | SLEEPING) == ALIVE | SLEEPING)
    }
    /// Whether slot `i` is live with finite mass or inertia (sleeping or not).
    #[inline]
    pub(crate) fn has_mass(&self, i: usize) -> bool {
        self.is_alive(i)
            && (self.inv_mass_of(i) != R::ZERO || self.inv_inertia.get(i).is_some_and(|v| *v != Vec3::ZERO))
    }
    /// Whether slot `i` is an awake body that moves under contacts.
    #[inline]
    pub(crate) fn is_awake_dynamic(&self, i: usize) -> bool {
        self.has_mass(i) && !self.is_sleeping(i)
    }
    /// Whether slot `i` is a live kinematic or static body that moves this
    /// step (a velocity or a target).
    #[inline]
    fn is_moving_kinematic(&self, i: usize) -> bool {
        if !self.is_alive(i) || self.has_mass(i) {
            return false;
        }
        let target = self.flags.get(i).is_some_and(|f| f & HAS_TARGET != 0);
        let moving = |v: Option<&Vec3<R>>| v.is_some_and(|v| *v != Vec3::ZERO);
        target || moving(self.v.get(i)) || moving(self.omega.get(i))
    }
    /// Whether slot `i` wakes a sleeping body it touches or is jointed to.
    #[inline]
    fn wakes_others(&self, i: usize) -> bool {
        self.is_awake_dynamic(i) || self.is_moving_kinematic(i)
    }
}

impl<R: Real> Bodies<'_, R, Unique> {
    /// Sets `active`: whether any body moves this step, or has anything
    /// for the step to do (a force or torque to clear, a position outside
    /// the bounds to clamp).
    pub(crate) fn refresh_active(&mut self, bounds: R) {
        let outside = |x: &Vec3<R>| {
            let a = x.abs();
            a.x > bounds || a.y > bounds || a.z > bounds
        };
        // (A sleeping body has no force, torque or target and is inside the
        // bounds: the API wakes a body it gives one, and a snapshot with
        // one is rejected. So only the awake slots are looked at.)
        let busy = |i: usize| {
            self.wakes_others(i)
                || self.force.get(i).is_some_and(|f| *f != Vec3::ZERO)
                || self.torque.get(i).is_some_and(|t| *t != Vec3::ZERO)
                || self.x.get(i).is_some_and(outside)
        };
        let any = self.flags.iter().enumerate().any(|(i, &f)| f & (ALIVE | SLEEPING) == ALIVE && busy(i));
        *self.active = any;
    }
    /// Whether any body moves this step.
    #[inline]
    pub(crate) fn active(&self) -> bool {
        *self.active
    }
    /// Wakes slot `i` and, if it sleeps, every body of its island. Returns
    /// whether anything woke.
    pub(crate) fn wake(&mut self, i: usize) -> bool {
        let Some(&island) = self.island.get(i) else { return false };
        if self.is_sleeping(i) {
            self.wake_where(|flags, k| flags & SLEEPING != 0 && k == island);
            true
        } else {
            if let Some(t) = self.sleep_timer.get_mut(i) {
                *t = 0;
            }
            false
        }
    }
    /// Wakes every body (a change of the colliders or the config) and
    /// zeroes every sleep timer.
    pub(crate) fn wake_all(&mut self) {
        self.wake_where(|_, _| true);
    }
    fn wake_where(&mut self, pick: impl Fn(u8, u32) -> bool) {
        let slots = self.flags.iter_mut().zip(self.island.iter_mut()).zip(self.sleep_timer.iter_mut());
        let pose = self.x.iter().zip(self.q.iter()).zip(self.x_prev.iter_mut().zip(self.q_prev.iter_mut()));
        for (((flags, island), timer), ((&x, &q), (x_prev, q_prev))) in slots.zip(pose) {
            if pick(*flags, *island) {
                if *flags & SLEEPING != 0 {
                    // Woken during a step's detection, it starts the
                    // substep where it sleeps.
                    (*x_prev, *q_prev) = (x, q);
                }
                *flags &= !SLEEPING;
                *island = 0;
                *timer = 0;
            }
        }
    }

    /// After contact detection: wakes the island of every sleeping body
    /// that a contact or a joint joins to a body that wakes others (or to a
    /// particle). Returns whether anything woke (detection must run again).
    pub(crate) fn wake_touched(&mut self, contacts: &BodyContacts<R>, joints: &Slots<Joint<R>>) -> bool {
        let mut woke = false;
        let at = contacts.statics.min(contacts.list.len());
        for c in contacts.list.get(at..).unwrap_or(&[]) {
            let a = c.body as usize;
            match c.other {
                Other::Body(j) => {
                    let j = j as usize;
                    if self.is_sleeping(a) && self.wakes_others(j) {
                        woke |= self.wake(a);
                    } else if self.is_sleeping(j) && self.wakes_others(a) {
                        woke |= self.wake(j);
                    }
                }
                Other::Particle(_) => {
                    if self.is_sleeping(a) {
                        woke |= self.wake(a);
                    }
                }
                Other::Static => {}
            }
        }
        for (_, _, jt) in joints.iter() {
            let (a, b) = jt.bodies();
            let (a, b) = (a as usize, b as usize);
            if jt.particle().is_some() {
                if self.is_sleeping(a) {
                    woke |= self.wake(a);
                }
            } else if self.is_sleeping(a) && self.wakes_others(b) {
                woke |= self.wake(a);
            } else if self.is_sleeping(b) && self.wakes_others(a) {
                woke |= self.wake(b);
            }
        }
        woke
    }

    /// The root of slot `i` in the union-find held in `island` (path
    /// halving; every parent is a lower slot, so it ends).
    fn find(&mut self, mut i: usize) -> usize {
        loop {
            let Some(&p) = self.island.get(i) else { return i };
            let p = p as usize;
            if p == i {
                return i;
            }
            let Some(&gp) = self.island.get(p) else { return p };
            if let Some(slot) = self.island.get_mut(i) {
                *slot = gp;
            }
            i = p;
        }
    }
    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        if let Some(p) = self.island.get_mut(hi) {
            *p = lo as u32;
        }
    }
    fn hold_awake(&mut self, i: usize) {
        if let Some(t) = self.sleep_timer.get_mut(i) {
            *t = 0;
        }
    }

    /// The sleep pass at the end of a step (see the module docs).
    pub(crate) fn sleep_pass(&mut self, contacts: &BodyContacts<R>, joints: &Slots<Joint<R>>, config: &WorldConfig<R>) {
        if config.sleep_frames == 0 || !*self.active {
            return;
        }
        let lin2 = config.sleep_linear_speed * config.sleep_linear_speed;
        let ang2 = config.sleep_angular_speed * config.sleep_angular_speed;
        // Timers, and every awake dynamic body its own island.
        for i in 0..self.len() {
            if !self.is_awake_dynamic(i) {
                continue;
            }
            let (Some(&flags), Some(&v), Some(&omega)) = (self.flags.get(i), self.v.get(i), self.omega.get(i)) else {
                continue;
            };
            let calm =
                flags & (NO_SLEEP | HAS_TARGET) == 0 && v.length_squared() <= lin2 && omega.length_squared() <= ang2;
            if let (Some(t), Some(k)) = (self.sleep_timer.get_mut(i), self.island.get_mut(i)) {
                *t = if calm { t.saturating_add(1) } else { 0 };
                *k = i as u32;
            }
        }
        // Edges: contacts and joints between awake dynamic bodies; what may
        // not sleep holds its body's timer at 0.
        let at = contacts.statics.min(contacts.list.len());
        for c in contacts.list.get(at..).unwrap_or(&[]) {
            let a = c.body as usize;
            match c.other {
                Other::Body(j) => self.edge(a, j as usize),
                Other::Particle(_) => self.hold_awake(a),
                Other::Static => {}
            }
        }
        for (_, _, jt) in joints.iter() {
            let (a, b) = jt.bodies();
            if jt.particle().is_some() {
                self.hold_awake(a as usize);
            } else {
                self.edge(a as usize, b as usize);
            }
        }
        // An island sleeps when every member is ready.
        let frames = config.sleep_frames;
        for i in 0..self.len() {
            if !self.is_awake_dynamic(i) {
                continue;
            }
            let r = self.find(i);
            if self.sleep_timer.get(i).is_some_and(|&t| t < frames) {
                if let Some(f) = self.flags.get_mut(r) {
                    *f |= NOT_READY;
                }
            }
        }
        for i in 0..self.len() {
            if !self.is_awake_dynamic(i) {
                continue;
            }
            let r = self.find(i);
            if self.flags.get(r).is_some_and(|f| f & NOT_READY == 0) {
                if let (Some(f), Some(k), Some(v), Some(w)) =
                    (self.flags.get_mut(i), self.island.get_mut(i), self.v.get_mut(i), self.omega.get_mut(i))
                {
                    *f |= SLEEPING;
                    *k = r as u32;
                    *v = Vec3::ZERO;
                    *w = Vec3::ZERO;
                }
            }
        }
        for (f, k) in self.flags.iter_mut().zip(self.island.iter_mut()) {
            *f &= !NOT_READY;
            if *f & SLEEPING == 0 {
                *k = 0;
            }
        }
    }
    /// A contact or joint between slots `a` and `b` in the sleep pass.
    fn edge(&mut self, a: usize, b: usize) {
        match (self.is_awake_dynamic(a), self.is_awake_dynamic(b)) {
            (true, true) => self.union(a, b),
            (true, false) if self.is_moving_kinematic(b) => self.hold_awake(a),
            (false, true) if self.is_moving_kinematic(a) => self.hold_awake(b),
            _ => {}
        }
    }
}
