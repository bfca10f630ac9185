//! The step: Algorithm 1 of [PBD07] with substeps [SMALL].

use crate::body::contact as body_contact;
use crate::body::pair as body_pair;
use crate::collision;
use crate::constraint::{Constraint, Outcome, SolveCtx};
use crate::damping;
use crate::engine::{Core, Scratch};
use crate::error::Result;
use crate::math::Vec3;
use crate::particle::{ALIVE, HAS_TARGET};
use crate::real::{per_pass_stiffness, Real};
use crate::stats::StepStats;
use crate::world::World;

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
    /// Advances the world by `config.dt`.
    ///
    /// With `h = dt / substeps`, every substep runs these stages in order:
    /// 1. external forces and gravity into velocity: `v += h (g + w f)`;
    /// 2. damping: global, then rigid-mode per group [PBD07 §3.5];
    /// 3. prediction `p = x + h v` (kinematic particles move toward their
    ///    target); bodies integrate `v`, `x`, `ω` (with the gyroscopic term)
    ///    and `q` (PHYSICS.md §2);
    /// 4. collision constraint generation for `x → p` (particles against
    ///    the static colliders and particle pairs); bodies against the
    ///    static colliders, body pairs and particle–body pairs
    ///    ([`crate::body`]'s `pair` module) once per frame, at the first
    ///    substep, with speculative margins for the frame's motion (Q16.16:
    ///    every substep), and re-evaluated from the current poses at every
    ///    substep;
    /// 5. `iterations` Gauss-Seidel passes: every constraint in slot order,
    ///    every joint in slot order, then every particle contact and every
    ///    body contact in generation order;
    /// 6. `v = (p − x)/h`, speed clamp; `x = p`, bounds clamp; bodies
    ///    `v = (x − x_prev)/h` and `ω` from `q q_prev⁻¹`;
    /// 7. velocity pass: dynamic friction and restitution of the contacts
    ///    found, then joint motors and damping in slot order; particle speed
    ///    clamp again.
    ///
    /// Afterwards pending forces, torques and kinematic targets are cleared.
    ///
    /// Never panics and never produces NaN or infinity for a world built
    /// through the API. Returns [`crate::Error::InvalidConfig`] (or
    /// `NonFinite`) and changes nothing if the configuration is out of range.
    ///
    /// One copy of the solver serves every world shape of a scalar (two:
    /// one for worlds with body or joint capacity, one for particle-only
    /// worlds, which link no body code).
    pub fn step(&mut self) -> Result<StepStats> {
        crate::with_core!(self, c, scratch => c.step::<RIGID>(&mut scratch))
    }
}

impl<R: Real> Core<'_, R> {
    /// The step of [`World::step`] (see there).
    pub(crate) fn step<const RIGID: bool>(&mut self, scratch: &mut Scratch<'_>) -> Result<StepStats> {
        self.config.validate()?;
        self.refresh_stiffness::<RIGID>();
        let mut stats = StepStats::default();
        let n = self.config.substeps;
        let h = self.config.substep();
        let ctx = SolveCtx { inv_h2: (h * h).recip() };
        let inv_h = h.recip();
        let damp = per_pass_stiffness(self.config.damping, n);
        let mut group_damp = *self.group_damping;
        for g in group_damp.iter_mut() {
            *g = per_pass_stiffness(*g, n);
        }
        if RIGID {
            self.bodies.refresh_active(self.config.bounds);
        }
        // A rigid world where nothing moves (every body asleep or static, no
        // live particle) has nothing to step: every stage would leave the
        // state as it is (`body::sleep`).
        let idle = RIGID && !self.bodies.active() && *self.particles.live == 0;
        for sub in 0..if idle { 0 } else { n } {
            // 1. External forces and gravity.
            self.apply_forces(h);
            // 2. Damping.
            damping::global(&mut self.particles, damp);
            damping::rigid_modes(&mut self.particles, &group_damp);
            // 3. Prediction (particles), integration (bodies, PHYSICS.md §2).
            self.predict(h, n - sub, &mut stats);
            // (Every body and joint stage is behind `RIGID`: a particle-only
            // world compiles none of their code, which is what keeps a
            // Cortex-M firmware of particle scenes small.)
            if RIGID {
                self.bodies.integrate(h, self.config, n - sub, &mut stats);
            }
            // 4. Collision constraints for x → p.
            collision::generate(
                &self.particles,
                self.colliders,
                self.config,
                self.contacts,
                &mut scratch.broadphase,
                h,
                &mut stats,
            );
            if RIGID {
                if sub == 0 || body_contact::every_substep::<R>() {
                    // Body contacts once per frame (Q16.16: every substep),
                    // with margins for the motion until the next detection;
                    // every substep re-evaluates them. What they wake
                    // (`body::sleep`) is detected again with its island.
                    let (found, dropped) = (stats.contacts_found, stats.contacts_dropped);
                    loop {
                        (stats.contacts_found, stats.contacts_dropped) = (found, dropped);
                        self.detect_body_contacts(scratch, &mut stats);
                        if !self.bodies.wake_touched(self.body_contacts, self.joints) {
                            break;
                        }
                        self.bodies.refresh_active(self.config.bounds);
                    }
                }
                if self.bodies.active() {
                    let ps = (&self.particles.x[..], &self.particles.p[..]);
                    body_contact::refresh(self.body_contacts, &self.bodies, ps, self.config, h);
                    // (Generation's scratch becomes the velocity carry.)
                    self.bodies.begin_solve();
                }
            }
            // 5. Gauss-Seidel passes.
            self.reset_multipliers::<RIGID>();
            for _ in 0..self.config.iterations {
                self.project_constraints(&ctx, &mut stats);
                if RIGID {
                    self.project_joints(&ctx, &mut stats);
                }
                collision::project(self.contacts, &mut self.particles, &mut stats);
                if RIGID {
                    let ps = &mut self.particles;
                    let particles = (&mut ps.p[..], &ps.w[..], &ps.x[..]);
                    body_contact::project(self.body_contacts, &mut self.bodies, particles, &mut stats);
                }
            }
            // 6. Velocity and position update.
            self.update_velocities(h, inv_h, &mut stats);
            if RIGID {
                self.bodies.update_velocities(h, inv_h, self.config, &mut stats);
            }
            // 7. Friction and restitution; joint motors and damping.
            collision::velocity_pass(self.contacts, &mut self.particles, self.config, h);
            if RIGID {
                let ps = &mut self.particles;
                body_contact::velocity_pass(self.body_contacts, &mut self.bodies, (&mut ps.v[..], &ps.w[..]), h);
            }
            if RIGID {
                for j in self.joints.iter_mut() {
                    if joint_awake(&self.bodies, j) {
                        j.velocity(&mut self.bodies, h);
                    }
                }
            }
            // Restitution and contact exchanges can raise a speed above the
            // stage-6 clamp; the config promises `|v| ≤ max_speed` after every
            // substep (found by the `world_ops` fuzz target).
            self.clamp_speeds(&mut stats);
            if RIGID {
                self.bodies.clamp_speeds(self.config.max_speed, &mut stats);
            }
        }
        if RIGID {
            self.bodies.sleep_pass(self.body_contacts, self.joints, self.config);
        }
        self.clear_inputs();
        if RIGID && self.bodies.active() {
            // (Inactive: no force, torque or target to clear.)
            self.bodies.clear_inputs();
        }
        *self.frame = self.frame.wrapping_add(1);
        *self.last_stats = stats;
        Ok(stats)
    }

    /// `v += h (g + w f)` for particles with finite mass.
    fn apply_forces(&mut self, h: R) {
        let g = self.config.gravity;
        // `w f` overflows to ±∞ for a huge force on a light particle (and
        // damping would then make ∞·0 = NaN); saturating each component at
        // `max_speed` keeps it finite, and the speed clamp of stage 6 would
        // cut it to `max_speed` anyway.
        let vmax = Vec3::splat(self.config.max_speed);
        let ps = &mut self.particles;
        // Zipped iterators over the SoA arrays (here and in the stages
        // below): the same slot order as indexing, without a bounds check
        // per array per particle.
        for ((v, &w), &f) in ps.v.iter_mut().zip(ps.w.iter()).zip(ps.force.iter()) {
            if w != R::ZERO {
                *v = (*v + (g + f * w) * h).clamp(-vmax, vmax);
            }
        }
    }

    /// `p = x + h v`; a kinematic particle with a target covers `1/remaining`
    /// of the way there, so it lands on the target exactly at the last substep.
    ///
    /// The prediction is clamped to the world bounds: a particle the user put
    /// near `R::MAX` would otherwise predict to ±∞, and a constraint on it
    /// would compute ∞ − ∞ = NaN (found by the `world_ops` fuzz target). The
    /// bounds clamp of stage 6 would move it there anyway; it is counted in
    /// `bounds_clamped` here.
    fn predict(&mut self, h: R, remaining: u32, stats: &mut StepStats) {
        let b = self.config.bounds;
        let (lo, hi) = (Vec3::splat(-b), Vec3::splat(b));
        let ps = &mut self.particles;
        let frac = R::from_int(remaining as i32).recip();
        let moving = ps.x.iter().zip(ps.v.iter()).zip(ps.flags.iter().zip(ps.target.iter()));
        for (pi, ((&x, &v), (&flags, &t))) in ps.p.iter_mut().zip(moving) {
            let p = if flags & HAS_TARGET == 0 {
                x + v * h
            } else if remaining == 1 {
                t
            } else {
                x + (t - x) * frac
            };
            let clamped = p.clamp(lo, hi);
            if clamped != p && flags & ALIVE != 0 {
                stats.bounds_clamped += 1;
            }
            *pi = clamped;
        }
    }

    fn reset_multipliers<const RIGID: bool>(&mut self) {
        #[cfg(feature = "xpbd")]
        for c in self.constraints.iter_mut() {
            c.solve_mut().reset_lambda();
        }
        // (A no-op without `xpbd`, like the constraints' multipliers.)
        if RIGID {
            for j in self.joints.iter_mut() {
                j.reset_lambda();
            }
        }
    }

    /// One Gauss-Seidel pass over all joints in slot order.
    fn project_joints(&mut self, ctx: &SolveCtx<R>, stats: &mut StepStats) {
        let p = &mut self.particles.p[..];
        let w = &self.particles.w[..];
        for j in self.joints.iter_mut() {
            if joint_awake(&self.bodies, j) {
                stats.degenerate_skipped += j.project(&mut self.bodies, p, w, ctx.inv_h2);
            }
        }
    }

    /// Body contacts of the frame: static, then pairs.
    fn detect_body_contacts(&mut self, scratch: &mut Scratch<'_>, stats: &mut StepStats) {
        if !self.bodies.active() && *self.particles.live == 0 {
            // Nothing moves that could touch a body.
            self.body_contacts.list.clear();
            self.body_contacts.statics = 0;
            return;
        }
        body_contact::generate(&self.bodies, self.colliders, self.config, self.body_contacts, stats);
        let (particles, joints, config) = (&self.particles, &*self.joints, &*self.config);
        let (contacts, grid) = (&mut *self.body_contacts, &mut scratch.body_grid);
        self.bodies.with_lanes(|bodies, lanes| {
            body_pair::generate(bodies, particles, joints, config, contacts, grid, lanes, stats);
        });
    }

    /// One Gauss-Seidel pass over all constraints in slot order.
    fn project_constraints(&mut self, ctx: &SolveCtx<R>, stats: &mut StepStats) {
        // Both arrays hold one entry per particle slot; cutting them to one
        // length lets the compiler prove `i < w.len()` from `i < p.len()`,
        // so each index is bounds-checked once, not once per array. `get`:
        // `n` is in range of both, and the cut has no panic path at any
        // opt-level (the `else` is unreachable).
        let n = self.particles.p.len().min(self.particles.w.len());
        let (Some(p), Some(w)) = (self.particles.p.get_mut(..n), self.particles.w.get(..n)) else {
            return;
        };
        for slot in self.constraints.slots_mut() {
            // Distance constraints are most of the work (ropes, cloth), so
            // their projection is inlined into this loop; the other kinds go
            // through the out-of-line dispatch (inlining all four would give
            // the loop the register pressure of the largest one).
            let outcome = match slot.item.as_mut() {
                Some(Constraint::Distance(c)) => c.project(p, w, ctx),
                Some(c) => c.project(p, w, ctx),
                None => continue,
            };
            if outcome == Outcome::Degenerate {
                stats.degenerate_skipped += 1;
            }
        }
    }

    /// `v = (p − x)/h` with the speed clamp, then `x = p` with the bounds clamp.
    ///
    /// Computed as `v + (p − p̃)/h` with the prediction `p̃ = x + h v`
    /// recomputed bit-identically to stage 3: equal in exact arithmetic, but
    /// the velocity keeps the part of `h·v` that the position could not
    /// represent. In Q16.16 at 8 substeps of 1/60 s, one position step per
    /// substep is `lsb/h ≈ 7 mm/s`, and `(p − x)/h` rounded gravity's
    /// `g h² ≈ 2.77 lsb` to 3 every substep: free fall 8 % too fast.
    /// Kinematic particles with a target keep `(p − x)/h`.
    fn update_velocities(&mut self, h: R, inv_h: R, stats: &mut StepStats) {
        let max_speed = self.config.max_speed;
        let b = self.config.bounds;
        let (lo, hi) = (Vec3::splat(-b), Vec3::splat(b));
        let ps = &mut self.particles;
        let slots = ps.p.iter_mut().zip(ps.x.iter_mut()).zip(ps.v.iter_mut().zip(ps.flags.iter()));
        for ((pi, xi), (vi, &flags)) in slots {
            if flags & ALIVE == 0 {
                continue;
            }
            let mut p = *pi;
            let clamped = p.clamp(lo, hi);
            if clamped != p {
                p = clamped;
                stats.bounds_clamped += 1;
            }
            if !p.is_finite() {
                // Last line of defence (no known path reaches it: every
                // projection guards its own division): a NaN must never enter
                // the state, so the particle stays where it was, inside the
                // bounds (a restored or teleported particle may start outside).
                p = xi.clamp(lo, hi);
                stats.degenerate_skipped += 1;
            }
            let mut v = if flags & HAS_TARGET != 0 {
                (p - *xi) * inv_h
            } else {
                let predicted = *xi + *vi * h;
                *vi + (p - predicted) * inv_h
            };
            if !v.is_finite() {
                // |p − x| / h overflows only with bounds near the scalar's
                // range (e.g. f32 bounds of 1e38) or a particle set near
                // `R::MAX`; stop the particle.
                v = Vec3::ZERO;
                stats.speed_clamped += 1;
            } else if let Some(c) = clamp_speed(v, max_speed) {
                v = c;
                stats.speed_clamped += 1;
            }
            *vi = v;
            *xi = p;
            *pi = p;
        }
    }

    /// The speed clamp of [`clamp_speed`] over every live particle.
    fn clamp_speeds(&mut self, stats: &mut StepStats) {
        let max_speed = self.config.max_speed;
        let ps = &mut self.particles;
        for (v, &flags) in ps.v.iter_mut().zip(ps.flags.iter()) {
            if flags & ALIVE != 0 {
                if let Some(c) = clamp_speed(*v, max_speed) {
                    *v = c;
                    stats.speed_clamped += 1;
                }
            }
        }
    }

    /// Pending forces and targets apply to one step only.
    fn clear_inputs(&mut self) {
        let ps = &mut self.particles;
        ps.force.fill(Vec3::ZERO);
        ps.target.fill(Vec3::ZERO);
        for f in ps.flags.iter_mut() {
            *f &= !HAS_TARGET;
        }
    }
}

/// `v` limited to length `max_speed` (direction kept), or `None` if it is
/// within. The length is compared in units of `max_speed`, with components
/// saturated to [−1, 1], so that the square cannot overflow: with
/// `max_speed = 1e30`, |v|² = ∞ and ∞ > ∞ is false, which let √3·10³⁰ m/s
/// through (found by the `world_ops` fuzz target). `v` must be finite.
///
/// It runs for every particle twice per substep. On bare metal it is out of
/// line: one copy for its callers is ~350 bytes less flash than the two
/// inlined ones (the M4F's chain: 0.4 % fewer instructions). Elsewhere it is
/// inlined: out of line it cost x86_64 19 % of the chain's instructions per
/// frame and 5 % of the cloth's (f32; callgrind). Inlining changes no bit.
#[cfg_attr(target_os = "none", inline(never))]
#[cfg_attr(not(target_os = "none"), inline)]
pub(crate) fn clamp_speed<R: Real>(v: Vec3<R>, max_speed: R) -> Option<Vec3<R>> {
    // Fast path for the common case, with the same answer as below: if every
    // component is within `max_speed / 4`, then `|uᵢ|` is 1/4 plus rounding
    // and `|u|² ≈ 3/16 < 1`, so nothing is clamped. The wide margin covers
    // fixed-point rounding of `max_speed / 4` and of `v / max_speed` even
    // for a `max_speed` of a few LSB. It saves three divisions per particle
    // per substep (this runs twice per substep for every particle).
    // `−q ≤ c ≤ q` is exactly `c.clamp(−q, q) == c` (a NaN is outside both).
    let q = max_speed * R::from_ratio(1, 4);
    let within = |c: R| c >= -q && c <= q;
    if within(v.x) && within(v.y) && within(v.z) {
        return None;
    }
    let vmax = Vec3::splat(max_speed);
    let vc = v.clamp(-vmax, vmax);
    let u = vc / max_speed;
    if vc != v || u.length_squared() > R::ONE {
        Some(u.normalize_or_zero() * max_speed)
    } else {
        None
    }
}

/// Whether a joint has a side to solve: a particle, or an awake body with
/// finite mass or inertia (a joint between sleeping bodies, or a sleeping
/// body and the world or a static body, is skipped).
#[inline]
fn joint_awake<R: Real>(bodies: &crate::body::Bodies<'_, R>, j: &crate::joint::Joint<R>) -> bool {
    let rests = |i: u32| bodies.is_sleeping(i as usize) || !bodies.has_mass(i as usize);
    let (a, b) = j.bodies();
    j.particle().is_some() || !(rests(a) && rests(b))
}
