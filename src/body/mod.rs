//! Rigid bodies: state, integration, and the positional / angular
//! corrections that joints and contacts apply [RIGID] (PHYSICS.md §1, §2, §6).
//!
//! A body's origin is its centre of mass and its axes are its principal axes,
//! so its body-frame inertia is diagonal and stored as the inverse moments.
//! Orientation is a unit quaternion `q` (body → world).

pub(crate) mod api;
pub(crate) mod contact;
pub mod correction;
pub mod mass;
pub(crate) mod narrow;
pub(crate) mod pair;
pub mod shape;
pub(crate) mod sleep;

pub use contact::{BodyContactInfo, BodyContactTarget};
pub use mass::{principal_axes, MassProperties};
pub use shape::BodyShape;

use crate::error::{Error, Result};
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};
use crate::stats::StepStats;
use crate::store::{Access, Grow, Unique};

/// Flag: the slot holds a live body.
pub(crate) const ALIVE: u8 = crate::handle::ALIVE;
/// Flag: a kinematic target pose was set for the coming step.
pub(crate) const HAS_TARGET: u8 = 2;
/// Flag: the body sleeps with its island ([`Bodies::island`]): it is not
/// integrated, solved or collided until something wakes it.
pub(crate) const SLEEPING: u8 = 4;
/// Flag: the body never sleeps (`World::set_body_can_sleep(h, false)`).
pub(crate) const NO_SLEEP: u8 = 8;
/// Flag, only inside the sleep pass (never in the state): the island
/// rooted here has a member that is not ready to sleep.
const NOT_READY: u8 = 16;

/// Contact coefficients of a body. A coefficient left `None` takes no part:
/// see [`Material::combine`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Material<R> {
    /// Static friction μ_s, `≥ 0`.
    pub static_friction: Option<R>,
    /// Dynamic friction μ_d, `≥ 0`.
    pub dynamic_friction: Option<R>,
    /// Restitution e, `[0, 1]`.
    pub restitution: Option<R>,
}

impl<R: Real> Material<R> {
    /// A material with all three coefficients set.
    #[must_use]
    pub fn new(static_friction: R, dynamic_friction: R, restitution: R) -> Self {
        Self {
            static_friction: Some(static_friction),
            dynamic_friction: Some(dynamic_friction),
            restitution: Some(restitution),
        }
    }
    /// Checks the ranges (friction `≥ 0`, restitution in `[0, 1]`, finite).
    pub fn validate(&self) -> Result<()> {
        let vals = [self.static_friction, self.dynamic_friction, self.restitution];
        if vals.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite);
        }
        let ok = vals.iter().flatten().all(|&v| v >= R::ZERO) && self.restitution.is_none_or(|e| e <= R::ONE);
        if ok {
            Ok(())
        } else {
            Err(Error::InvalidConfig)
        }
    }
    /// The coefficients `(μ_s, μ_d, e)` of a contact between `self` and
    /// `other`: per coefficient, the world default of `config` if neither
    /// sets it, the one that is set if only one does, and if both do,
    /// friction by the geometric mean `√(μ₁ μ₂)` and restitution by the
    /// maximum (Box2D's `b2MixFriction` / `b2MixRestitution`: a rubber
    /// ball bounces off anything, ice is slippery against anything).
    #[must_use]
    pub fn combine(&self, other: &Self, config: &crate::config::WorldConfig<R>) -> (R, R, R) {
        let mix = |a: Option<R>, b: Option<R>, default: R, f: fn(R, R) -> R| match (a, b) {
            (None, None) => default,
            (Some(a), None) | (None, Some(a)) => a,
            (Some(a), Some(b)) => f(a, b),
        };
        let gm = |a: R, b: R| (a * b).sqrt();
        (
            mix(self.static_friction, other.static_friction, config.static_friction, gm),
            mix(self.dynamic_friction, other.dynamic_friction, config.dynamic_friction, gm),
            mix(self.restitution, other.restitution, config.restitution, R::max),
        )
    }
}

/// What a new body looks like; validated on insertion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyDesc<R> {
    /// Position of the centre of mass, m.
    pub position: Vec3<R>,
    /// Orientation (body → world). Must be finite and non-zero; it is
    /// normalised on insertion (a quaternion whose norm is off by more than
    /// 1e-3 relative is rejected as [`Error::InvalidSize`], so a typo is not
    /// silently turned into some rotation).
    pub orientation: Quat<R>,
    /// Linear velocity, m/s.
    pub velocity: Vec3<R>,
    /// Angular velocity in world axes, rad/s.
    pub angular_velocity: Vec3<R>,
    /// Inverse mass, 1/kg (`0`: static or kinematic).
    pub inv_mass: R,
    /// Inverse principal moments of inertia, 1/(kg·m²) (`0` on all three
    /// axes for a body that must not rotate under forces).
    pub inv_inertia: Vec3<R>,
    /// Collision shape (`None`: the body does not collide).
    pub shape: Option<BodyShape<R>>,
    /// Contact coefficients (default: all `None`, the world's).
    pub material: Material<R>,
}

impl<R: Real> BodyDesc<R> {
    /// A static body at `position` with the identity orientation.
    #[must_use]
    pub fn fixed(position: Vec3<R>) -> Self {
        Self {
            position,
            orientation: Quat::IDENTITY,
            velocity: Vec3::ZERO,
            angular_velocity: Vec3::ZERO,
            inv_mass: R::ZERO,
            inv_inertia: Vec3::ZERO,
            shape: None,
            material: Material { static_friction: None, dynamic_friction: None, restitution: None },
        }
    }
    /// A dynamic body with the given mass properties.
    #[must_use]
    pub fn dynamic(position: Vec3<R>, props: MassProperties<R>) -> Self {
        Self {
            inv_mass: props.mass.recip(),
            inv_inertia: Vec3::new(props.inertia.x.recip(), props.inertia.y.recip(), props.inertia.z.recip()),
            ..Self::fixed(position)
        }
    }
    /// Sets the collision shape.
    #[must_use]
    pub fn with_shape(mut self, shape: BodyShape<R>) -> Self {
        self.shape = Some(shape);
        self
    }
    /// A dynamic sphere of `radius` and `density` (kg/m³) with its shape.
    pub fn sphere(position: Vec3<R>, radius: R, density: R) -> crate::error::Result<Self> {
        let props = MassProperties::sphere(radius, density)?;
        Ok(Self::dynamic(position, props).with_shape(BodyShape::Sphere { radius }))
    }
    /// A dynamic box of `half_extents` and `density` (kg/m³) with its shape.
    pub fn cuboid(position: Vec3<R>, half_extents: Vec3<R>, density: R) -> crate::error::Result<Self> {
        let props = MassProperties::cuboid(half_extents, density)?;
        Ok(Self::dynamic(position, props).with_shape(BodyShape::Cuboid { half_extents }))
    }
    /// A dynamic capsule (axis along body y) with its shape.
    pub fn capsule(position: Vec3<R>, radius: R, half_height: R, density: R) -> crate::error::Result<Self> {
        let props = MassProperties::capsule(radius, half_height, density)?;
        Ok(Self::dynamic(position, props).with_shape(BodyShape::Capsule { radius, half_height }))
    }
    /// Sets the contact coefficients.
    #[must_use]
    pub fn with_material(mut self, material: Material<R>) -> Self {
        self.material = material;
        self
    }
    /// Sets the orientation.
    #[must_use]
    pub fn with_orientation(mut self, q: Quat<R>) -> Self {
        self.orientation = q;
        self
    }
    /// Sets the linear velocity, m/s.
    #[must_use]
    pub fn with_velocity(mut self, v: Vec3<R>) -> Self {
        self.velocity = v;
        self
    }
    /// Sets the angular velocity (world axes), rad/s.
    #[must_use]
    pub fn with_angular_velocity(mut self, w: Vec3<R>) -> Self {
        self.angular_velocity = w;
        self
    }
    /// Validates and returns the description with a normalised orientation.
    pub fn validated(mut self) -> Result<Self> {
        let finite = self.position.is_finite()
            && self.orientation.is_finite()
            && self.velocity.is_finite()
            && self.angular_velocity.is_finite()
            && self.inv_mass.is_finite()
            && self.inv_inertia.is_finite();
        if !finite {
            return Err(Error::NonFinite);
        }
        if self.inv_mass < R::ZERO
            || self.inv_inertia.x < R::ZERO
            || self.inv_inertia.y < R::ZERO
            || self.inv_inertia.z < R::ZERO
        {
            return Err(Error::InvalidMass);
        }
        let n2 = self.orientation.length_squared();
        let tol = R::from_ratio(1, 500); // |q|² within ±2e-3 ⇔ |q| within ±1e-3
        if (n2 - R::ONE).abs() > tol {
            return Err(Error::InvalidSize);
        }
        self.orientation = self.orientation.normalize();
        if let Some(shape) = self.shape {
            self.shape = Some(shape.validated()?);
        }
        self.material.validate()?;
        Ok(self)
    }
}

crate::store::soa! {
    /// Structure-of-arrays body storage; slots `0..len()` (live or dead).
    struct Bodies / BodyStore<R> {
        x: Vec3<R>,
        q: Quat<R>,
        v: Vec3<R>,
        omega: Vec3<R>,
        /// Position and orientation at the start of the substep.
        x_prev: Vec3<R>,
        q_prev: Quat<R>,
        inv_mass: R,
        /// Inverse principal moments (body frame).
        inv_inertia: Vec3<R>,
        force: Vec3<R>,
        torque: Vec3<R>,
        shape: Option<BodyShape<R>>,
        /// Which material coefficients are set: bit 0 μ_s, 1 μ_d, 2 e (the
        /// snapshot's encoding; 13 bytes instead of the 24 of three `Option`s).
        mat_mask: u8,
        /// The material coefficients `(μ_s, μ_d, e)`, zero when absent.
        mat: [R; 3],
        /// Kinematic target pose for the coming step (valid with `HAS_TARGET`).
        target_x: Vec3<R>,
        target_q: Quat<R>,
        generation: u32,
        flags: u8,
        /// Frames in a row this body has been under the sleep thresholds.
        sleep_timer: u32,
        /// A sleeping body's island: the lowest slot of the island it fell
        /// asleep with (0 while awake). Waking one member wakes them all.
        island: u32,
    }
    extra {
        live: u32 => u32 = 0,
        /// Substep scratch (not state), three reals per slot, used by two
        /// stages whose lifetimes do not overlap, so they share it:
        /// - contact generation (`pair::generate`): each slot's reach
        ///   (bounding radius plus motion bound), motion bound, and 1 / 0 for
        ///   dynamic / not;
        /// - then, fixed point only, from the first correction of the solve
        ///   to the velocity update: `carry_v`, the linear velocity of the
        ///   position corrections that the position lattice could not take
        ///   (each correction's `Δx/h` formed at velocity resolution, minus the
        ///   `Δx/h` of its rounded displacement), as its x, y, z components.
        ///   See [`Bodies::update_velocities`] and [`Bodies::begin_solve`].
        lane_a: [R; N] => [R] = [R::ZERO; N],
        /// See `lane_a`.
        lane_b: [R; N] => [R] = [R::ZERO; N],
        /// See `lane_a`.
        lane_c: [R; N] => [R] = [R::ZERO; N],
        /// `1/h` of the current substep (set by [`Bodies::integrate`]).
        inv_h: R => R = R::ZERO,
        /// Whether any body moves this step: an awake body with mass, or a
        /// kinematic one with a velocity or target ([`Bodies::refresh_active`]).
        /// When none does (all asleep or static), the per-substep body stages
        /// are skipped.
        active: bool => bool = false,
    }
}

/// Whether `R` is fixed point: its bodies keep the velocity of the
/// corrections below the position lattice ([`Bodies::update_velocities`]).
#[inline]
pub(crate) const fn sub_lattice<R: Real>() -> bool {
    !matches!(R::KIND, crate::real::ScalarKind::F32)
}

impl<R: Real, A: Access> Bodies<'_, R, A> {
    #[inline]
    pub(crate) fn len(&self) -> usize {
        self.x.len()
    }
    /// Whether slot `i` exists and holds a live body.
    pub(crate) fn is_alive(&self, i: usize) -> bool {
        self.flags.get(i).is_some_and(|f| f & ALIVE != 0)
    }

    /// World-frame `I⁻¹ a` for body `i`: `R (I_b⁻¹ ⊙ (Rᵀ a))`.
    #[inline]
    /// A slot that does not exist has no inertia (zero).
    pub(crate) fn inv_inertia_mul(&self, i: usize, a: Vec3<R>) -> Vec3<R> {
        let (Some(&q), Some(&inv_i)) = (self.q.get(i), self.inv_inertia.get(i)) else {
            return Vec3::ZERO;
        };
        let local = q.conjugate().mul_vec3(a);
        q.mul_vec3(local.mul_elem(inv_i))
    }
    /// `aᵀ I⁻¹ a` (world frame) for body `i` (zero for a slot that does not exist).
    #[inline]
    pub(crate) fn inv_inertia_quadratic(&self, i: usize, a: Vec3<R>) -> R {
        let (Some(&q), Some(&inv_i)) = (self.q.get(i), self.inv_inertia.get(i)) else {
            return R::ZERO;
        };
        let local = q.conjugate().mul_vec3(a);
        local.mul_elem(local).dot(inv_i)
    }
    /// `(x, q, x_prev, q_prev)` of slot `i`, if it exists.
    #[inline]
    #[allow(clippy::type_complexity)] // a plain 4-tuple, destructured at every call
    pub(crate) fn pose(&self, i: usize) -> Option<(Vec3<R>, Quat<R>, Vec3<R>, Quat<R>)> {
        Some((*self.x.get(i)?, *self.q.get(i)?, *self.x_prev.get(i)?, *self.q_prev.get(i)?))
    }
    /// The material of slot `i` (the default for a slot that does not exist).
    #[inline]
    pub(crate) fn material_of(&self, i: usize) -> Material<R> {
        let (Some(&mask), Some(&[s, d, e])) = (self.mat_mask.get(i), self.mat.get(i)) else {
            return Material::default();
        };
        let get = |k: u8, v: R| (mask & (1 << k) != 0).then_some(v);
        Material { static_friction: get(0, s), dynamic_friction: get(1, d), restitution: get(2, e) }
    }

    /// The inverse mass of slot `i` (zero for a slot that does not exist).
    #[inline]
    pub(crate) fn inv_mass_of(&self, i: usize) -> R {
        self.inv_mass.get(i).copied().unwrap_or(R::ZERO)
    }

    /// Writes the state of every slot, in slot order.
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        s.put_u32(self.len() as u32);
        for i in 0..self.len() {
            let (Some(&generation), Some(&flags), Some(&x), Some(&q), Some(&v), Some(&omega), Some(&inv_mass)) = (
                self.generation.get(i),
                self.flags.get(i),
                self.x.get(i),
                self.q.get(i),
                self.v.get(i),
                self.omega.get(i),
                self.inv_mass.get(i),
            ) else {
                continue;
            };
            let (Some(&inv_inertia), Some(&force), Some(&torque), Some(&shape), Some(&target_x), Some(&target_q)) = (
                self.inv_inertia.get(i),
                self.force.get(i),
                self.torque.get(i),
                self.shape.get(i),
                self.target_x.get(i),
                self.target_q.get(i),
            ) else {
                continue;
            };
            s.put_u32(generation);
            s.put_u8(flags);
            s.put_vec3(x);
            s.put_quat(q);
            s.put_vec3(v);
            s.put_vec3(omega);
            s.put_real(inv_mass);
            s.put_vec3(inv_inertia);
            s.put_vec3(force);
            s.put_vec3(torque);
            // Fixed-size record: the shape is a tag and three reals (unused
            // ones zero), so a body's liveness can be read at a known offset.
            let (tag, a, b, c) = match shape {
                None => (0, R::ZERO, R::ZERO, R::ZERO),
                Some(BodyShape::Sphere { radius }) => (1, radius, R::ZERO, R::ZERO),
                Some(BodyShape::Cuboid { half_extents: e }) => (2, e.x, e.y, e.z),
                Some(BodyShape::Capsule { radius, half_height }) => (3, radius, half_height, R::ZERO),
            };
            s.put_u8(tag);
            s.put_real(a);
            s.put_real(b);
            s.put_real(c);
            s.put_vec3(target_x);
            s.put_quat(target_q);
            // Material: a presence mask (bit 0 μ_s, 1 μ_d, 2 e) and three
            // reals (zero when absent).
            // (Stored in this encoding, so written as it is.)
            let (mask, vals) = match (self.mat_mask.get(i), self.mat.get(i)) {
                (Some(&mask), Some(&vals)) => (mask, vals),
                _ => (0, [R::ZERO; 3]),
            };
            s.put_u8(mask);
            for v in vals {
                s.put_real(v);
            }
            let (timer, island) = match (self.sleep_timer.get(i), self.island.get(i)) {
                (Some(&t), Some(&k)) => (t, k),
                _ => (0, 0),
            };
            s.put_u32(timer);
            s.put_u32(island);
        }
    }
}

impl<R: Real> Bodies<'_, R, Unique> {
    /// Kills slot `i`: zeroes its state so dead slots hash canonically.
    /// (`get_mut` per array, as `Particles::kill`.)
    pub(crate) fn kill(&mut self, i: usize) {
        crate::slice::set_at!(self, i, {
            x = Vec3::ZERO,
            q = Quat::IDENTITY,
            v = Vec3::ZERO,
            omega = Vec3::ZERO,
            x_prev = Vec3::ZERO,
            q_prev = Quat::IDENTITY,
            inv_mass = R::ZERO,
            inv_inertia = Vec3::ZERO,
            force = Vec3::ZERO,
            torque = Vec3::ZERO,
            shape = None,
            mat_mask = 0,
            mat = [R::ZERO; 3],
            target_x = Vec3::ZERO,
            target_q = Quat::IDENTITY,
            flags = 0,
            sleep_timer = 0,
            island = 0,
        });
        if let Some(g) = self.generation.get_mut(i) {
            *g = g.wrapping_add(1);
            *self.live -= 1;
        }
    }
    /// Calls `f` with the rest of the bodies shared and the three scratch
    /// lanes (`lane_a`, `lane_b`, `lane_c`) exclusive: contact generation
    /// reads the one and writes the other.
    pub(crate) fn with_lanes<T>(&mut self, f: impl FnOnce(&Self, [&mut [R]; 3]) -> T) -> T {
        let a = core::mem::take(&mut self.lane_a);
        let b = core::mem::take(&mut self.lane_b);
        let c = core::mem::take(&mut self.lane_c);
        let out = f(self, [&mut *a, &mut *b, &mut *c]);
        (self.lane_a, self.lane_b, self.lane_c) = (a, b, c);
        out
    }
    /// Starts the solve of a substep: in fixed point the velocity carry
    /// (the scratch lanes, which contact generation used before) is zero.
    pub(crate) fn begin_solve(&mut self) {
        self.lane_a.fill(R::ZERO);
        self.lane_b.fill(R::ZERO);
        self.lane_c.fill(R::ZERO);
    }
    /// Pending forces, torques and kinematic targets apply to one step only.
    pub(crate) fn clear_inputs(&mut self) {
        // Zipped / `get` access here and in the stages below: every array
        // has `len()` entries, but the optimiser cannot see that across
        // calls, and an index would leave a panic path (panic-never/README.md).
        self.force.fill(Vec3::ZERO);
        self.torque.fill(Vec3::ZERO);
        let targets = self.target_x.iter_mut().zip(self.target_q.iter_mut());
        for (f, (tx, tq)) in self.flags.iter_mut().zip(targets) {
            if *f & HAS_TARGET != 0 {
                *f &= !HAS_TARGET;
                *tx = Vec3::ZERO;
                *tq = Quat::IDENTITY;
            }
        }
    }

    /// Symplectic Euler over one substep `h` (PHYSICS.md §2):
    /// `v += h (g + f/m)`, `x += h v`,
    /// `ω += h I⁻¹(τ − ω × (I ω))` with the world inertia `I = R I_b Rᵀ`
    /// (evaluated in body axes: `ω_b = Rᵀω`, `ω̇_b = I_b⁻¹(τ_b − ω_b × I_b ω_b)`;
    /// the torque explicitly, the gyroscopic term by the implicit midpoint
    /// rule of [`gyroscopic_step`], which keeps `|L|` and the kinetic energy),
    /// `q += h/2 [ω, 0] ⊗ q`, normalise. Stores `x_prev`, `q_prev`.
    ///
    /// A kinematic body with a target pose instead covers `1/remaining` of
    /// the way to it (position linearly, orientation by normalised linear
    /// interpolation along the shorter arc), landing on it exactly at the
    /// last substep; its velocities follow from the motion.
    ///
    /// Like particles, bodies are kept inside the world: the velocity update
    /// saturates each component at `max_speed` (so `w f` cannot overflow)
    /// and the new position is clamped to the bounds cube (counted in
    /// `bounds_clamped`), so a body placed near the scalar's range cannot
    /// overflow to ∞ − ∞ = NaN.
    pub(crate) fn integrate(
        &mut self,
        h: R,
        config: &crate::config::WorldConfig<R>,
        remaining: u32,
        stats: &mut StepStats,
    ) {
        let gravity = config.gravity;
        let vmax = Vec3::splat(config.max_speed);
        let (lo, hi) = (Vec3::splat(-config.bounds), Vec3::splat(config.bounds));
        let half_h = h * R::HALF;
        *self.inv_h = h.recip();
        if !*self.active {
            // Nothing moves (and nothing is outside the bounds or has a
            // force: `refresh_active`); a body that wakes during this
            // step's detection gets its start-of-substep pose from `wake`.
            return;
        }
        for i in 0..self.len() {
            let (Some(x_i), Some(q_i), Some(x_prev_i), Some(q_prev_i), Some(&flags)) = (
                self.x.get_mut(i),
                self.q.get_mut(i),
                self.x_prev.get_mut(i),
                self.q_prev.get_mut(i),
                self.flags.get(i),
            ) else {
                continue;
            };
            *x_prev_i = *x_i;
            *q_prev_i = *q_i;
            if flags & (ALIVE | SLEEPING) != ALIVE {
                continue;
            }
            if flags & HAS_TARGET != 0 {
                let (Some(&target_x), Some(&target_q)) = (self.target_x.get(i), self.target_q.get(i)) else {
                    continue;
                };
                if remaining <= 1 {
                    *x_i = target_x;
                    *q_i = target_q;
                } else {
                    let f = R::from_int(remaining as i32).recip();
                    let mut tq = target_q;
                    if tq.dot(*q_i) < R::ZERO {
                        tq = tq.scale(-R::ONE);
                    }
                    let q = *q_i;
                    let x = *x_i;
                    *x_i = x + (target_x - x) * f;
                    *q_i = (q + (tq + q.scale(-R::ONE)).scale(f)).normalize();
                }
                continue;
            }
            let (Some(&w), Some(v_i), Some(&force), Some(&inv_i), Some(omega_i), Some(&torque)) = (
                self.inv_mass.get(i),
                self.v.get_mut(i),
                self.force.get(i),
                self.inv_inertia.get(i),
                self.omega.get_mut(i),
                self.torque.get(i),
            ) else {
                continue;
            };
            if w != R::ZERO {
                *v_i = (*v_i + (gravity + force * w) * h).clamp(-vmax, vmax);
            }
            let x = (*x_i + *v_i * h).clamp(lo, hi);
            if x != *x_i + *v_i * h {
                stats.bounds_clamped += 1;
            }
            *x_i = x;
            if inv_i != Vec3::ZERO {
                let q = *q_i;
                let qc = q.conjugate();
                let wb = qc.mul_vec3(*omega_i);
                let tb = qc.mul_vec3(torque);
                let inertia = Vec3::new(safe_recip(inv_i.x), safe_recip(inv_i.y), safe_recip(inv_i.z));
                let l = wb.mul_elem(inertia);
                let dl = gyroscopic_step(l, inv_i, h) - l + tb * h;
                let next = *omega_i + q.mul_vec3(dl.mul_elem(inv_i));
                if next.is_finite() {
                    *omega_i = next;
                } else {
                    // An inverse moment whose reciprocal is beyond the
                    // scalar's range (f32 below 2.9·10⁻³⁹, e.g. a subnormal
                    // the API accepts) makes `L = I ω` ∞ or ∞ · 0 = NaN; the
                    // orientation then fell back and the speed clamp zeroed
                    // ω, so such a body stopped dead, silently. Its torque-free
                    // ω is kept instead (exact for a spin about a principal
                    // axis) and the skipped update counted.
                    stats.degenerate_skipped += 1;
                }
            }
            let o = *omega_i;
            let dq = Quat::from_xyzw(o.x, o.y, o.z, R::ZERO) * *q_i;
            *q_i = (*q_i + dq.scale(half_h)).normalize();
        }
    }

    /// After the position solve: the velocities of the substep's motion,
    /// keeping what the rounded pose could not take.
    ///
    /// **f32**: `v = ṽ + ((x − x̃) + carry)/h` with `ṽ` and the prediction
    /// `x̃` of [`Bodies::integrate`] recomputed bit for bit, `carry` the
    /// displacement the corrections lost to the position's rounding
    /// (`correction::displace`), and `ω = ω̃ + ω(q q̃⁻¹)` with the predicted
    /// orientation `q̃`. Equal to `(x − x_prev)/h` and `ω(q q_prev⁻¹)` in
    /// exact arithmetic; but at 1000 m an f32 position's resolution is
    /// 6.1e-5 m, more than gravity's first substep moves a body at 16
    /// substeps (`g h² = 1.1e-5 m`): with the difference quotient a body
    /// there did not fall at all, one at 100 m fell 28 % slow, and a free
    /// spin's `|L|` drifted 0.6 % in 10 s at 64 substeps (ω re-derived from
    /// the rounded orientation). Now free fall and a hinge pendulum keep g
    /// and the period within 1 % at 0, 100 and 1000 m and 4, 16 and 64
    /// substeps (tests/far_from_origin.rs).
    ///
    /// **Fixed point keeps the velocity below the lattice.** One position
    /// step per substep is `lsb/h` of velocity (7 mm/s in Q16.16 at 8
    /// substeps of 1/60 s), and a correction that moves a body by less than
    /// half an lsb is lost from `(x − x_prev)/h` altogether. A heavy body
    /// pulled by light particles gets exactly such corrections: a 10 g cloth
    /// particle on the 2 kg `cloth_bar` bar moves the bar by `0.5/100.5` of
    /// each gap, 0.014 lsb per substep, so the bar never felt the cloth it
    /// dragged along while the cloth took the full correction, and the
    /// scene gained 7 J in 40 frames (a 1:200 mass ratio; 1:20 did not). In
    /// fixed point a dynamic body's velocity is therefore updated like a
    /// particle's (`step.rs`): `v = ṽ + (x − x̃)/h + carry_v`, with `ṽ` and
    /// the prediction `x̃` of [`Bodies::integrate`] recomputed bit for bit,
    /// so the part of `h v` the position could not represent stays in `v`;
    /// `carry_v` adds each correction's own `Δx/h`, formed at velocity
    /// resolution, minus what its rounded `Δx` contributed. In exact
    /// arithmetic both are `(x − x_prev)/h`, so Q32.32 still follows f32.
    /// Kinematic bodies (a target) keep the difference. In fixed point the
    /// angular velocity keeps the quaternion difference: `ω̃ + Σ Δθ/h` (the
    /// requested rotations) fixed `cloth_bar` as well, but a resting box's
    /// ω then no longer returned to 0 with its orientation, and the Q16.16
    /// pyramid crept 6 cm in 10 s (tests/contacts.rs, 1 cm bound); the bar's
    /// sub-lattice rotation is not what lost the energy.
    ///
    /// The notes' `ω = 2 Δq_xyz / h` (negated if `Δq_w < 0`) is first-order:
    /// the integrator's normalised update `q ← (q + h/2 [ω,0] q)/|…|` gives
    /// `Δq = (hω/2, 1)/√(1 + h²|ω|²/4)`, so that formula returns `ω` shrunk by
    /// `1/√(1 + h²|ω|²/4)` every substep — a spinning body would lose ~40% of
    /// its angular momentum in 10 s at 10 rad/s. We use the exact inverse of
    /// the integrator, `ω = 2 Δq_xyz / (h Δq_w)`, which is also sign-free
    /// (`Δq` and `−Δq` give the same `ω`). For rotations of more than 120°
    /// in one substep (`|Δq_w| < 1/2`) we fall back to the notes' formula,
    /// which stays bounded.
    ///
    /// The integrator advances by `h/2` (`half_h`), so `ω` divides by that
    /// same `h/2`, not by `h/2` rebuilt from `1/h`: in Q16.16 `h = 1/240 s`
    /// is 273 lsb and `h/2` rounds to 137 lsb (0.37 % more than 273/2), and
    /// `2/h` made a free spin gain 0.37 % of ω every substep (the spin scene
    /// reached 70× its angular momentum in 10 s). In f32 `1/(h/2) = 2·(1/h)`
    /// exactly, so nothing changes there.
    ///
    /// The position is clamped to the bounds and must be finite (else the
    /// body stays at `x_prev`), and the speeds are limited by
    /// [`Bodies::clamp_speeds`] (counted in `bounds_clamped`,
    /// `degenerate_skipped`, `speed_clamped`).
    pub(crate) fn update_velocities(
        &mut self,
        h: R,
        inv_h: R,
        config: &crate::config::WorldConfig<R>,
        stats: &mut StepStats,
    ) {
        if !*self.active {
            return;
        }
        let (lo, hi) = (Vec3::splat(-config.bounds), Vec3::splat(config.bounds));
        let pose = self.x.iter_mut().zip(self.x_prev.iter()).zip(self.q.iter_mut().zip(self.q_prev.iter()));
        let vel = self.v.iter_mut().zip(self.omega.iter_mut());
        let carry = self.lane_a.iter().zip(self.lane_b.iter()).zip(self.lane_c.iter());
        let slots = self.flags.iter().zip(pose).zip(vel).zip(carry);
        for (((&flags, ((x_i, &x_prev), (q_i, &q_prev))), (v_i, omega_i)), ((&cx, &cy), &cz)) in slots {
            let carry_v = Vec3::new(cx, cy, cz);
            if flags & (ALIVE | SLEEPING) != ALIVE {
                continue;
            }
            let mut x = x_i.clamp(lo, hi);
            if x != *x_i {
                stats.bounds_clamped += 1;
            }
            if !x.is_finite() || !q_i.is_finite() {
                // Last line of defence, as for particles: the pose of the
                // substep's start, inside the bounds (a restored or
                // teleported body may start outside).
                x = x_prev.clamp(lo, hi);
                *q_i = q_prev;
                stats.degenerate_skipped += 1;
            }
            *x_i = x;
            let q = *q_i;
            let two_inv_h = (h * R::HALF).recip();
            let omega_of = |dq: Quat<R>| {
                if dq.w.abs() >= R::HALF {
                    dq.xyz() * (two_inv_h / dq.w)
                } else if dq.w < R::ZERO {
                    -(dq.xyz() * two_inv_h)
                } else {
                    dq.xyz() * two_inv_h
                }
            };
            if flags & HAS_TARGET == 0 {
                // The prediction of `integrate`, recomputed bit for bit.
                let predicted = (x_prev + *v_i * h).clamp(lo, hi);
                let v = if sub_lattice::<R>() {
                    *v_i + (x - predicted) * inv_h + carry_v
                } else {
                    // (`x − x̃` is exact: the two are close.) `carry_v`
                    // holds the displacement the rounding lost.
                    *v_i + ((x - predicted) + carry_v) * inv_h
                };
                let v = if v.is_finite() { v } else { Vec3::ZERO };
                *v_i = match crate::step::clamp_speed(v, config.max_speed) {
                    Some(c) => {
                        stats.speed_clamped += 1;
                        c
                    }
                    None => v,
                };
                if !sub_lattice::<R>() {
                    // f32: `ω̃` plus the rotation from the predicted
                    // orientation (recomputed bit for bit) to the solved
                    // one, so a rotation below the orientation's rounding
                    // is not lost either.
                    let o = *omega_i;
                    let spin = Quat::from_xyzw(o.x, o.y, o.z, R::ZERO) * q_prev;
                    let q_pred = (q_prev + spin.scale(h * R::HALF)).normalize();
                    *omega_i = o + omega_of(q * q_pred.conjugate());
                    continue;
                }
            } else {
                let dx = x - x_prev;
                // (x − x_prev)/h; `h·max_speed` first so the quotient of a
                // jump across the whole bounds cube cannot overflow.
                *v_i = match crate::step::clamp_speed(dx, config.max_speed * h) {
                    Some(c) => {
                        stats.speed_clamped += 1;
                        c * inv_h
                    }
                    None => dx * inv_h,
                };
            }
            *omega_i = omega_of(q * q_prev.conjugate());
        }
    }

    /// Limits every live body's speed to `max_speed` m/s and its angular
    /// speed to `1000 × max_speed` rad/s (a point 1 mm from the axis at
    /// `max_speed`; saturating in fixed point), direction kept, non-finite
    /// → 0, after the velocity update and again after the velocity pass.
    /// (A limit of `max_speed` rad/s was too low: the light links of a
    /// 1000:1 chain spin faster than 1000 rad/s for a few substeps.)
    pub(crate) fn clamp_speeds(&mut self, max_speed: R, stats: &mut StepStats) {
        if !*self.active {
            return;
        }
        for (&flags, (v, omega)) in self.flags.iter().zip(self.v.iter_mut().zip(self.omega.iter_mut())) {
            if flags & (ALIVE | SLEEPING) != ALIVE {
                continue;
            }
            for (u, limit) in [(v, max_speed), (omega, max_speed * R::from_int(1000))] {
                if !u.is_finite() {
                    *u = Vec3::ZERO;
                    stats.speed_clamped += 1;
                } else if let Some(c) = crate::step::clamp_speed(*u, limit) {
                    *u = c;
                    stats.speed_clamped += 1;
                }
            }
        }
    }
}

impl<R: Real> Bodies<'_, R, Unique> {
    /// Bytes [`Bodies::write_state`] writes per slot (keep in sync with it).
    pub(crate) const SLOT_BYTES: usize = 4 + 1 + 1 + 33 * R::BYTES + 1 + 3 * R::BYTES + 8;
    const FLAGS_OFFSET: usize = 4;
    /// Bytes of the whole section at capacity `cap`.
    pub(crate) const fn max_state_bytes(cap: usize) -> usize {
        4 + cap * Self::SLOT_BYTES
    }

    /// Whether slot `i` of a body section starting at `section` in `stream`
    /// (already validated, `n` slots) is alive.
    pub(crate) fn alive_in_stream(stream: &[u8], section: usize, n: u32, i: u32) -> bool {
        if i >= n {
            return false;
        }
        let at = section + 4 + i as usize * Self::SLOT_BYTES + Self::FLAGS_OFFSET;
        stream.get(at).is_some_and(|f| f & ALIVE != 0)
    }
}

impl<R: Real> Bodies<'_, R, Grow> {
    /// Inserts a validated description into the lowest free slot.
    pub(crate) fn insert(&mut self, d: &BodyDesc<R>) -> Result<(u32, u32)> {
        let free = self.flags.iter().position(|f| f & ALIVE == 0);
        let i = match free {
            Some(i) => i,
            None if self.len() < self.x.capacity() => self.len(),
            None => return Err(Error::CapacityFull),
        };
        if i == self.len() {
            self.x.push(d.position).map_err(|_| Error::CapacityFull)?;
            self.q.push(d.orientation).map_err(|_| Error::CapacityFull)?;
            self.v.push(d.velocity).map_err(|_| Error::CapacityFull)?;
            self.omega.push(d.angular_velocity).map_err(|_| Error::CapacityFull)?;
            self.x_prev.push(d.position).map_err(|_| Error::CapacityFull)?;
            self.q_prev.push(d.orientation).map_err(|_| Error::CapacityFull)?;
            self.inv_mass.push(d.inv_mass).map_err(|_| Error::CapacityFull)?;
            self.inv_inertia.push(d.inv_inertia).map_err(|_| Error::CapacityFull)?;
            self.force.push(Vec3::ZERO).map_err(|_| Error::CapacityFull)?;
            self.torque.push(Vec3::ZERO).map_err(|_| Error::CapacityFull)?;
            self.shape.push(d.shape).map_err(|_| Error::CapacityFull)?;
            self.mat_mask.push(material_mask(&d.material)).map_err(|_| Error::CapacityFull)?;
            self.mat.push(material_values(&d.material)).map_err(|_| Error::CapacityFull)?;
            self.target_x.push(d.position).map_err(|_| Error::CapacityFull)?;
            self.target_q.push(d.orientation).map_err(|_| Error::CapacityFull)?;
            self.generation.push(0).map_err(|_| Error::CapacityFull)?;
            self.flags.push(ALIVE).map_err(|_| Error::CapacityFull)?;
            self.sleep_timer.push(0).map_err(|_| Error::CapacityFull)?;
            self.island.push(0).map_err(|_| Error::CapacityFull)?;
        } else {
            crate::slice::set_at!(self, i, {
                x = d.position,
                q = d.orientation,
                v = d.velocity,
                omega = d.angular_velocity,
                x_prev = d.position,
                q_prev = d.orientation,
                inv_mass = d.inv_mass,
                inv_inertia = d.inv_inertia,
                force = Vec3::ZERO,
                torque = Vec3::ZERO,
                shape = d.shape,
                mat_mask = material_mask(&d.material),
                mat = material_values(&d.material),
                target_x = d.position,
                target_q = d.orientation,
                flags = ALIVE,
                sleep_timer = 0,
                island = 0,
            });
        }
        // (`i` is a slot of every array now: the lowest free one, or the one just pushed)
        let generation = self.generation.get(i).copied().ok_or(Error::CapacityFull)?;
        *self.live += 1;
        Ok((i as u32, generation))
    }

    /// Reads what [`Bodies::write_state`] wrote, validating every slot the
    /// way [`crate::World::add_body`] validates a description (a live
    /// body's orientation and target must be unit quaternions within 1e-5,
    /// kept bit for bit); a dead slot must be as [`Bodies::kill`] leaves it.
    /// At most `cap` slots. With `out`, the slots replace its contents.
    /// Returns the slot count.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        cap: usize,
        bounds: R,
        mut out: Option<&mut Self>,
    ) -> core::result::Result<u32, RestoreError> {
        let n = r.get_u32()?;
        if n as usize > cap {
            return Err(RestoreError::CapacityExceeded);
        }
        if let Some(b) = out.as_deref_mut() {
            b.x.clear();
            b.q.clear();
            b.v.clear();
            b.omega.clear();
            b.x_prev.clear();
            b.q_prev.clear();
            b.inv_mass.clear();
            b.inv_inertia.clear();
            b.force.clear();
            b.torque.clear();
            b.shape.clear();
            b.mat_mask.clear();
            b.mat.clear();
            b.target_x.clear();
            b.target_q.clear();
            b.generation.clear();
            b.flags.clear();
            b.sleep_timer.clear();
            b.island.clear();
            *b.live = 0;
        }
        // 1e-5, or 16 LSB for fixed point (whose normalisation is coarser).
        let tol = R::from_ratio(1, 100_000).max(R::EPSILON * R::from_int(16));
        let unit = |q: Quat<R>| (q.length_squared() - R::ONE).abs() <= tol;
        for _ in 0..n {
            let generation = r.get_u32()?;
            let flags = r.get_u8()?;
            let x = r.get_vec3::<R>()?;
            let q = r.get_quat::<R>()?;
            let v = r.get_vec3::<R>()?;
            let omega = r.get_vec3::<R>()?;
            let inv_mass = r.get_real::<R>()?;
            let inv_inertia = r.get_vec3::<R>()?;
            let force = r.get_vec3::<R>()?;
            let torque = r.get_vec3::<R>()?;
            let tag = r.get_u8()?;
            let (a, b, c) = (r.get_real::<R>()?, r.get_real::<R>()?, r.get_real::<R>()?);
            let target_x = r.get_vec3::<R>()?;
            let target_q = r.get_quat::<R>()?;
            let mask = r.get_u8()?;
            let mut vals = [None; 3];
            let raw = [r.get_real::<R>()?, r.get_real::<R>()?, r.get_real::<R>()?];
            let (timer, island) = (r.get_u32()?, r.get_u32()?);
            for (k, (v, &x)) in vals.iter_mut().zip(raw.iter()).enumerate() {
                if mask & (1 << k) != 0 {
                    *v = Some(x);
                } else if x != R::ZERO {
                    return Err(RestoreError::InvalidTag);
                }
            }
            if mask & !7 != 0 {
                return Err(RestoreError::InvalidTag);
            }
            let material = Material { static_friction: vals[0], dynamic_friction: vals[1], restitution: vals[2] };
            material.validate().map_err(RestoreError::Invalid)?;
            if flags & !(ALIVE | HAS_TARGET | SLEEPING | NO_SLEEP) != 0 {
                return Err(RestoreError::InvalidTag);
            }
            // A sleeping body is a live dynamic body without a target, at
            // rest (no velocity, force or torque) inside the bounds, in an
            // island named by a slot of this section; an awake one has
            // island 0.
            let sleeping = flags & SLEEPING != 0;
            let dynamic = inv_mass != R::ZERO || inv_inertia != Vec3::ZERO;
            let inside = x.abs().clamp(Vec3::ZERO, Vec3::splat(bounds)) == x.abs();
            let at_rest = [v, omega, force, torque] == [Vec3::ZERO; 4] && inside;
            if sleeping && (flags & (ALIVE | HAS_TARGET) != ALIVE || !dynamic || island >= n || !at_rest) {
                return Err(RestoreError::InvalidTag);
            }
            if !sleeping && island != 0 {
                return Err(RestoreError::InvalidTag);
            }
            let z = R::ZERO;
            let shape = match tag {
                0 if (a, b, c) == (z, z, z) => None,
                1 if (b, c) == (z, z) => Some(BodyShape::Sphere { radius: a }),
                2 => Some(BodyShape::Cuboid { half_extents: Vec3::new(a, b, c) }),
                3 if c == z => Some(BodyShape::Capsule { radius: a, half_height: b }),
                _ => return Err(RestoreError::InvalidTag),
            };
            if flags & ALIVE != 0 {
                if inv_mass < z || inv_inertia.x < z || inv_inertia.y < z || inv_inertia.z < z {
                    return Err(RestoreError::Invalid(Error::InvalidMass));
                }
                if !unit(q) || !unit(target_q) {
                    return Err(RestoreError::Invalid(Error::InvalidSize));
                }
                if let Some(sh) = shape {
                    sh.validated().map_err(RestoreError::Invalid)?;
                }
            } else {
                let zero = Vec3::ZERO;
                let id = Quat::IDENTITY;
                let empty = flags == 0
                    && timer == 0
                    && shape.is_none()
                    && mask == 0
                    && inv_mass == z
                    && [x, v, omega, inv_inertia, force, torque, target_x] == [zero; 7]
                    && q == id
                    && target_q == id;
                if !empty {
                    return Err(RestoreError::DeadSlotNotEmpty);
                }
            }
            if let Some(bs) = out.as_deref_mut() {
                let full = bs.x.push(x).is_err()
                    | bs.q.push(q).is_err()
                    | bs.v.push(v).is_err()
                    | bs.omega.push(omega).is_err()
                    | bs.x_prev.push(x).is_err()
                    | bs.q_prev.push(q).is_err()
                    | bs.inv_mass.push(inv_mass).is_err()
                    | bs.inv_inertia.push(inv_inertia).is_err()
                    | bs.force.push(force).is_err()
                    | bs.torque.push(torque).is_err()
                    | bs.shape.push(shape).is_err()
                    | bs.mat_mask.push(mask).is_err()
                    | bs.mat.push(material_values(&material)).is_err()
                    | bs.target_x.push(target_x).is_err()
                    | bs.target_q.push(target_q).is_err()
                    | bs.generation.push(generation).is_err()
                    | bs.flags.push(flags).is_err()
                    | bs.sleep_timer.push(timer).is_err()
                    | bs.island.push(island).is_err();
                if full {
                    return Err(RestoreError::CapacityExceeded);
                }
                *bs.live += u32::from(flags & ALIVE != 0);
            }
        }
        Ok(n)
    }
}

/// The presence mask of a material's coefficients (bit 0 μ_s, 1 μ_d, 2 e).
fn material_mask<R: Real>(m: &Material<R>) -> u8 {
    u8::from(m.static_friction.is_some())
        | u8::from(m.dynamic_friction.is_some()) << 1
        | u8::from(m.restitution.is_some()) << 2
}

/// A material's coefficients, zero when absent.
fn material_values<R: Real>(m: &Material<R>) -> [R; 3] {
    [m.static_friction, m.dynamic_friction, m.restitution].map(|v| v.unwrap_or(R::ZERO))
}

/// The body-frame angular momentum after one torque-free substep of
/// Euler's equation `dL_b/dt = −ω_b × L_b` (`ω_b = I_b⁻¹ L_b`).
///
/// The notes' explicit step `L' = L − h ω × L` is a first-order rotation of
/// `L` and lengthens it by `√(1 + h²|ω × L|²/|L|²)` every substep: a box
/// precessing at 4 rad/s (h = 1/240 s) gained 17 % angular momentum and 13 %
/// kinetic energy in 10 s (`tests/rigid.rs`, tilted spin). Instead we take
/// the implicit midpoint rule, `L' = L − h ω_m × L_m` with
/// `L_m = (L + L')/2`, which conserves both quadratic invariants `|L|²` and
/// `2E = L·I⁻¹L` of the free rigid body exactly (Hairer, Lubich & Wanner,
/// *Geometric Numerical Integration*, §IV.2 and §VII.5), solved by three
/// fixed-point iterations (contraction `h|ω|`, so the residual is
/// `O((h|ω|)⁴)`), and then restore `|L'| = |L|` exactly. A fixed iteration
/// count and only `+ − × ÷ √` keep it deterministic. An axis of infinite
/// inertia (`I⁻¹ = 0`, `L = 0` on it) takes no part.
#[inline]
fn gyroscopic_step<R: Real>(l: Vec3<R>, inv_i: Vec3<R>, h: R) -> Vec3<R> {
    let mut next = l;
    for _ in 0..3 {
        let mid = (l + next) * R::HALF;
        next = l - mid.mul_elem(inv_i).cross(mid) * h;
    }
    let (n0, n1) = (l.length(), next.length());
    if n1 > R::TINY && n0 > R::TINY {
        next *= n0 / n1;
    }
    next
}

/// `1/x`, or 0 for `x = 0` (an axis with infinite inertia has no gyroscopic
/// contribution worth computing: its `I⁻¹` row is zero anyway).
#[inline]
fn safe_recip<R: Real>(x: R) -> R {
    if x == R::ZERO {
        R::ZERO
    } else {
        x.recip()
    }
}

#[cfg(test)]
mod tests;
