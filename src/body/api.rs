//! The world's rigid-body and joint API.
//!
//! Like the particle API, every call validates all of its input first: on
//! `Err` the world is unchanged.

use super::{BodyDesc, BodyShape, ALIVE, HAS_TARGET, NO_SLEEP};
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::{Error, Result};
use crate::handle::{BodyHandle, JointHandle, ParticleHandle};
use crate::joint::{
    Ball, BodyDistance, Fixed, Frame, Hinge, Joint, Motor, ParticleAttach, Prismatic, SliderMotor, WORLD,
};
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::savestate::Topo;
use crate::state::StateSink;
use crate::world::World;

/// World angular momentum about the centre of mass of a body with orientation
/// `q`, angular velocity `omega` (world axes) and inverse principal moments
/// `inv_inertia`: `L = R I_b Rᵀ ω` (zero for an axis with infinite inertia).
///
/// Always finite. An inverse moment near zero (in f32 below 2.9·10⁻³⁹,
/// e.g. the subnormal 10⁻⁴⁰ the API accepts) has a reciprocal beyond the
/// scalar's range: an axis at rest then has no angular momentum (not
/// `0 · ∞ = NaN`), and a spinning one saturates at `±R::MAX`, as fixed
/// point saturates. The rotation of such a vector would overflow in its
/// intermediate terms (`|v| + 4|v|`), so it then rotates a 16th of it (a
/// power of two: exact) and scales back, saturating. Every finite case
/// computes what it always did, bit for bit.
pub(crate) fn angular_momentum<R: Real>(q: Quat<R>, omega: Vec3<R>, inv_inertia: Vec3<R>) -> Vec3<R> {
    let wb = q.conjugate().mul_vec3(omega);
    let ii = inv_inertia;
    let inv = |x: R| if x == R::ZERO { R::ZERO } else { x.recip() };
    let axis = |w: R, ii: R| saturate(w * inv(ii), w);
    let lb = Vec3::new(axis(wb.x, ii.x), axis(wb.y, ii.y), axis(wb.z, ii.z));
    let l = q.mul_vec3(lb);
    if l.is_finite() {
        return l;
    }
    let sixteenth = q.mul_vec3(lb * R::from_ratio(1, 16));
    let up = |x: R| saturate(x * R::from_int(16), x);
    Vec3::new(up(sixteenth.x), up(sixteenth.y), up(sixteenth.z))
}

/// `l` if finite, else `±R::MAX` by the sign of `sign` (zero for a zero `sign`).
fn saturate<R: Real>(l: R, sign: R) -> R {
    if l.is_finite() {
        l
    } else if sign == R::ZERO {
        R::ZERO
    } else if sign > R::ZERO {
        R::MAX
    } else {
        -R::MAX
    }
}

/// `x + q·a`, the world position of a body-local anchor, for a read-back:
/// always finite. An anchor near the scalar's range (the API accepts any
/// finite one) overflows in the rotation's intermediate terms (`|a| + 4|a|`);
/// then a 16th of it is rotated (a power of two: exact) and scaled back,
/// saturating at `±R::MAX`. Every finite case computes what it always did.
pub(crate) fn anchor_point<R: Real>(x: Vec3<R>, q: Quat<R>, a: Vec3<R>) -> Vec3<R> {
    let p = x + q.mul_vec3(a);
    if p.is_finite() {
        return p;
    }
    let r = q.mul_vec3(a * R::from_ratio(1, 16));
    // (x is finite, so an overflow of the sum has the sign of r)
    let up = |x: R, r: R| saturate(x + r * R::from_int(16), r);
    Vec3::new(up(x.x, r.x), up(x.y, r.y), up(x.z, r.z))
}

/// What kind of joint to add, with its kind-specific settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind<R> {
    /// Spherical joint; optional swing cone (rad) and twist range (rad).
    Ball {
        /// Largest angle between the frames' x axes, `(0, π]`.
        swing: Option<R>,
        /// Twist range about the x axes, within `[−π, π]`.
        twist: Option<(R, R)>,
    },
    /// Revolute joint about the frames' x axis.
    Hinge {
        /// Angle range, rad, within `[−π, π]`.
        limits: Option<(R, R)>,
        /// Drive.
        motor: Motor<R>,
    },
    /// Weld.
    Fixed,
    /// Slider along frame 1's x axis.
    Prismatic {
        /// Position range, m.
        limits: Option<(R, R)>,
        /// Drive.
        motor: SliderMotor<R>,
    },
    /// Distance between the two anchors.
    Distance {
        /// Rest length, m (`≥ 0`).
        rest: R,
        /// Which side is enforced.
        kind: DistanceKind,
    },
}

/// A joint between body 1 and body 2 (`None` = the static world, whose
/// frame is then given in world coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointDesc<R> {
    /// The kind and its settings.
    pub kind: JointKind<R>,
    /// First body (`None`: the world).
    pub body1: Option<BodyHandle>,
    /// Second body (`None`: the world).
    pub body2: Option<BodyHandle>,
    /// Frame on body 1.
    pub frame1: Frame<R>,
    /// Frame on body 2.
    pub frame2: Frame<R>,
    /// Stiffness of the attachment and orientation parts (rigid by default).
    pub stiffness: Stiffness<R>,
    /// Linear and angular damping of the relative motion, 1/s (`≥ 0`).
    pub damping: (R, R),
}

impl<R: Real> JointDesc<R> {
    /// A rigid, undamped joint of `kind` between the two bodies' frames.
    #[must_use]
    pub fn new(
        kind: JointKind<R>,
        body1: Option<BodyHandle>,
        frame1: Frame<R>,
        body2: Option<BodyHandle>,
        frame2: Frame<R>,
    ) -> Self {
        Self { kind, body1, body2, frame1, frame2, stiffness: Stiffness::RIGID, damping: (R::ZERO, R::ZERO) }
    }
    /// Sets the stiffness.
    #[must_use]
    pub fn with_stiffness(mut self, k: Stiffness<R>) -> Self {
        self.stiffness = k;
        self
    }
    /// Sets the linear and angular damping, 1/s.
    #[must_use]
    pub fn with_damping(mut self, linear: R, angular: R) -> Self {
        self.damping = (linear, angular);
        self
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
    fn bidx(&self, h: BodyHandle) -> Result<usize> {
        crate::handle::check_soa(&self.bodies.generation, &self.bodies.flags, h.index, h.generation)
    }
    /// Wakes body slot `i` with its island (`WORLD`: nothing).
    fn wake_slot(&mut self, i: u32) {
        if i != WORLD {
            self.bodies.view_mut().wake(i as usize);
        }
    }
    /// Wakes both bodies of joint slot `slot`.
    fn wake_joint(&mut self, index: u32, generation: u32) {
        if let Ok(j) = self.joints.get(index, generation) {
            let (a, b) = j.bodies();
            self.wake_slot(a);
            self.wake_slot(b);
        }
    }

    /// Whether a body sleeps (see [`crate::WorldConfig::sleep_frames`]): a
    /// sleeping body is not integrated, solved or collided, so it costs
    /// (almost) nothing per step, until it is woken with its island (the
    /// bodies it rests on or is jointed to, transitively) by a contact with
    /// an awake body or a particle, a joint to one, or any call that changes
    /// it, its joints, the colliders or the config.
    pub fn is_body_sleeping(&self, h: BodyHandle) -> Result<bool> {
        let i = self.bidx(h)?;
        Ok(self.bodies.view().is_sleeping(i))
    }
    /// Wakes a body and its island (and restarts its sleep count).
    pub fn wake_body(&mut self, h: BodyHandle) -> Result<()> {
        let i = self.bidx(h)?;
        self.wake_slot(i as u32);
        Ok(())
    }
    /// Whether a body may sleep (default `true`). `false` wakes it and its
    /// island and keeps them awake while it touches or is jointed to them.
    pub fn set_body_can_sleep(&mut self, h: BodyHandle, can_sleep: bool) -> Result<()> {
        let i = self.bidx(h)?;
        if can_sleep {
            self.bodies.flags[i] &= !NO_SLEEP;
        } else {
            self.bodies.flags[i] |= NO_SLEEP;
            self.wake_slot(i as u32);
        }
        Ok(())
    }
    /// Whether a body may sleep ([`World::set_body_can_sleep`]).
    pub fn body_can_sleep(&self, h: BodyHandle) -> Result<bool> {
        let i = self.bidx(h)?;
        self.bodies.flags.get(i).map(|f| f & NO_SLEEP == 0).ok_or(Error::InvalidHandle)
    }

    /// Adds a rigid body (validated: finite values, non-negative inverse
    /// mass and inertia, a unit orientation within 1e-3, a valid shape).
    pub fn add_body(&mut self, desc: BodyDesc<R>) -> Result<BodyHandle> {
        let d = desc.validated()?;
        let (index, generation) = self.bodies.grow().insert(&d)?;
        self.fold_topology(Topo::AddBody, index, generation, |h| {
            h.put_vec3(d.position);
            h.put_quat(d.orientation);
            h.put_vec3(d.velocity);
            h.put_vec3(d.angular_velocity);
            h.put_real(d.inv_mass);
            h.put_vec3(d.inv_inertia);
            let (tag, a, b, c) = match d.shape {
                None => (0, R::ZERO, R::ZERO, R::ZERO),
                Some(BodyShape::Sphere { radius }) => (1, radius, R::ZERO, R::ZERO),
                Some(BodyShape::Cuboid { half_extents: e }) => (2, e.x, e.y, e.z),
                Some(BodyShape::Capsule { radius, half_height }) => (3, radius, half_height, R::ZERO),
            };
            h.put_u8(tag);
            for v in [a, b, c] {
                h.put_real(v);
            }
            let m = d.material;
            for v in [m.static_friction, m.dynamic_friction, m.restitution] {
                h.put_u8(v.is_some() as u8);
                h.put_real(v.unwrap_or(R::ZERO));
            }
        });
        Ok(BodyHandle { index, generation })
    }
    /// Removes a body and every joint that uses it; returns how many joints
    /// went with it.
    pub fn remove_body(&mut self, h: BodyHandle) -> Result<u32> {
        let i = self.bidx(h)? as u32;
        // What rests on it or hangs from it wakes.
        self.wake_slot(i);
        let mut removed = 0;
        for slot in 0..self.joints.slots().len() {
            let uses = self.joints.slots().get(slot).and_then(|s| s.item.as_ref()).is_some_and(|j| {
                let (a, b) = j.bodies();
                a == i || b == i
            });
            if uses {
                if let Some(j) = self.joints.remove_at(slot) {
                    let (a, b) = j.bodies();
                    self.wake_slot(a);
                    self.wake_slot(b);
                    removed += 1;
                }
            }
        }
        self.bodies.view_mut().kill(i as usize);
        self.fold_topology(Topo::RemoveBody, h.index, h.generation, |_| ());
        Ok(removed)
    }
    /// Live bodies.
    #[must_use]
    pub fn body_count(&self) -> usize {
        self.bodies.live as usize
    }
    /// Live bodies in slot order: handle, position, orientation, shape.
    pub fn bodies(&self) -> impl Iterator<Item = (BodyHandle, Vec3<R>, Quat<R>, Option<BodyShape<R>>)> + '_ {
        let b = &self.bodies;
        (0..b.x.len())
            .filter(move |&i| b.flags[i] & ALIVE != 0)
            .map(move |i| (BodyHandle { index: i as u32, generation: b.generation[i] }, b.x[i], b.q[i], b.shape[i]))
    }
    /// Position of the centre of mass, m.
    pub fn body_position(&self, h: BodyHandle) -> Result<Vec3<R>> {
        self.bodies.x.get(self.bidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Orientation (body → world).
    pub fn body_orientation(&self, h: BodyHandle) -> Result<Quat<R>> {
        self.bodies.q.get(self.bidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Linear velocity, m/s.
    pub fn body_velocity(&self, h: BodyHandle) -> Result<Vec3<R>> {
        self.bodies.v.get(self.bidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Angular velocity (world axes), rad/s.
    pub fn body_angular_velocity(&self, h: BodyHandle) -> Result<Vec3<R>> {
        self.bodies.omega.get(self.bidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Inverse mass, 1/kg.
    pub fn body_inv_mass(&self, h: BodyHandle) -> Result<R> {
        self.bodies.inv_mass.get(self.bidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// Inverse principal moments of inertia (body axes).
    pub fn body_inv_inertia(&self, h: BodyHandle) -> Result<Vec3<R>> {
        self.bodies.inv_inertia.get(self.bidx(h)?).copied().ok_or(Error::InvalidHandle)
    }
    /// World angular momentum about the centre of mass, `L = R I_b Rᵀ ω`
    /// (zero for an axis with infinite inertia). Always finite: where `I ω`
    /// is beyond the scalar's range (an inverse inertia near zero, such as
    /// a subnormal one in f32) it saturates at `±R::MAX`.
    pub fn body_angular_momentum(&self, h: BodyHandle) -> Result<Vec3<R>> {
        let i = self.bidx(h)?;
        let b = &self.bodies;
        let (Some(&q), Some(&omega), Some(&inv_inertia)) = (b.q.get(i), b.omega.get(i), b.inv_inertia.get(i)) else {
            return Err(Error::InvalidHandle);
        };
        Ok(angular_momentum(q, omega, inv_inertia))
    }
    /// Teleports a body (velocities unchanged). The orientation must be a
    /// unit quaternion within 1e-3 (it is normalised).
    pub fn set_body_pose(&mut self, h: BodyHandle, x: Vec3<R>, q: Quat<R>) -> Result<()> {
        let i = self.bidx(h)?;
        let d = BodyDesc { position: x, orientation: q, ..BodyDesc::fixed(x) }.validated()?;
        let b = &mut self.bodies;
        crate::slice::set_at!(b, i, {
            x = d.position,
            q = d.orientation,
            x_prev = d.position,
            q_prev = d.orientation,
        });
        self.wake_slot(i as u32);
        Ok(())
    }
    /// Sets the linear (m/s) and angular (rad/s, world axes) velocity.
    pub fn set_body_velocity(&mut self, h: BodyHandle, v: Vec3<R>, omega: Vec3<R>) -> Result<()> {
        let i = self.bidx(h)?;
        if !v.is_finite() || !omega.is_finite() {
            return Err(Error::NonFinite);
        }
        let b = &mut self.bodies;
        crate::slice::set_at!(b, i, { v = v, omega = omega });
        self.wake_slot(i as u32);
        Ok(())
    }
    /// Adds a force (N) at the centre of mass for the next step.
    pub fn apply_body_force(&mut self, h: BodyHandle, f: Vec3<R>) -> Result<()> {
        self.apply_body_force_torque(h, f, Vec3::ZERO)
    }
    /// Adds a torque (N·m, world axes) for the next step.
    pub fn apply_body_torque(&mut self, h: BodyHandle, t: Vec3<R>) -> Result<()> {
        self.apply_body_force_torque(h, Vec3::ZERO, t)
    }
    /// Adds a force (N) acting at a world point for the next step: the force
    /// at the centre of mass plus the torque `(p − x) × f`.
    pub fn apply_body_force_at(&mut self, h: BodyHandle, f: Vec3<R>, point: Vec3<R>) -> Result<()> {
        let i = self.bidx(h)?;
        if !f.is_finite() || !point.is_finite() {
            return Err(Error::NonFinite);
        }
        let Some(&x) = self.bodies.x.get(i) else { return Err(Error::InvalidHandle) };
        let t = (point - x).cross(f);
        self.apply_body_force_torque(h, f, t)
    }
    fn apply_body_force_torque(&mut self, h: BodyHandle, f: Vec3<R>, t: Vec3<R>) -> Result<()> {
        let i = self.bidx(h)?;
        let b = &mut self.bodies;
        let (Some(force), Some(torque)) = (b.force.get_mut(i), b.torque.get_mut(i)) else {
            return Err(Error::InvalidHandle);
        };
        let (nf, nt) = (*force + f, *torque + t);
        if !nf.is_finite() || !nt.is_finite() {
            return Err(Error::NonFinite);
        }
        *force = nf;
        *torque = nt;
        self.wake_slot(i as u32);
        Ok(())
    }
    /// Applies an impulse (N·s) at a world point now:
    /// `v += j/m`, `ω += I⁻¹ ((p − x) × j)`.
    pub fn apply_body_impulse(&mut self, h: BodyHandle, j: Vec3<R>, point: Vec3<R>) -> Result<()> {
        let i = self.bidx(h)?;
        if !j.is_finite() || !point.is_finite() {
            return Err(Error::NonFinite);
        }
        let b = &self.bodies;
        let (Some(&inv_mass), Some(&x), Some(&v0), Some(&omega0)) =
            (b.inv_mass.get(i), b.x.get(i), b.v.get(i), b.omega.get(i))
        else {
            return Err(Error::InvalidHandle);
        };
        let dv = j * inv_mass;
        let dw = b.view().inv_inertia_mul(i, (point - x).cross(j));
        let (v, w) = (v0 + dv, omega0 + dw);
        if !v.is_finite() || !w.is_finite() {
            return Err(Error::NonFinite);
        }
        let b = &mut self.bodies;
        crate::slice::set_at!(b, i, { v = v, omega = w });
        self.wake_slot(i as u32);
        Ok(())
    }
    /// Moves a kinematic body (inverse mass and inertia zero) to the pose
    /// `(x, q)` over the next step; it pushes what it touches and drags what
    /// is jointed to it. A dynamic body is rejected with [`Error::WrongKind`].
    pub fn set_body_kinematic_target(&mut self, h: BodyHandle, x: Vec3<R>, q: Quat<R>) -> Result<()> {
        let i = self.bidx(h)?;
        let b = &self.bodies;
        let (Some(&inv_mass), Some(&inv_inertia), Some(&flags)) =
            (b.inv_mass.get(i), b.inv_inertia.get(i), b.flags.get(i))
        else {
            return Err(Error::InvalidHandle);
        };
        if inv_mass != R::ZERO || inv_inertia != Vec3::ZERO {
            return Err(Error::WrongKind);
        }
        let d = BodyDesc { position: x, orientation: q, ..BodyDesc::fixed(x) }.validated()?;
        let b = &mut self.bodies;
        crate::slice::set_at!(b, i, { target_x = d.position, target_q = d.orientation, flags = flags | HAS_TARGET });
        Ok(())
    }

    // ----- joints ----------------------------------------------------------

    fn side(&self, b: Option<BodyHandle>) -> Result<u32> {
        match b {
            None => Ok(WORLD),
            Some(h) => Ok(self.bidx(h)? as u32),
        }
    }
    /// Adds a joint (validated: live bodies, not a body with itself, unit
    /// frame rotations, limits in range, finite values).
    pub fn add_joint(&mut self, desc: JointDesc<R>) -> Result<JointHandle> {
        let (b1, b2) = (self.side(desc.body1)?, self.side(desc.body2)?);
        let (lin, ang) = desc.damping;
        if !lin.is_finite() || !ang.is_finite() {
            return Err(Error::NonFinite);
        }
        if lin < R::ZERO || ang < R::ZERO {
            return Err(Error::InvalidStiffness);
        }
        let passes = self.config.passes();
        let (f1, f2, k) = (desc.frame1, desc.frame2, desc.stiffness);
        let mut joint = match desc.kind {
            JointKind::Ball { swing, twist } => {
                let mut j = Ball::new(b1, b2, f1, f2, k, passes)?;
                j.set_limits(swing, twist)?;
                Joint::Ball(j)
            }
            JointKind::Hinge { limits, motor } => {
                let mut j = Hinge::new(b1, b2, f1, f2, k, passes)?;
                j.set_limits(limits)?;
                j.set_motor(motor, passes)?;
                Joint::Hinge(j)
            }
            JointKind::Fixed => Joint::Fixed(Fixed::new(b1, b2, f1, f2, k, passes)?),
            JointKind::Prismatic { limits, motor } => {
                let mut j = Prismatic::new(b1, b2, f1, f2, k, passes)?;
                j.set_limits(limits)?;
                j.set_motor(motor, passes)?;
                Joint::Prismatic(j)
            }
            JointKind::Distance { rest, kind } => {
                Joint::Distance(BodyDistance::new(b1, b2, f1, f2, rest, kind, k, passes)?)
            }
        };
        if let Some(base) = joint.base_mut() {
            base.damping = desc.damping;
        }
        let (index, generation) = self.joints.insert(joint)?;
        self.fold_topology(Topo::AddJoint, index, generation, |h| joint.write_state(h));
        self.wake_slot(b1);
        self.wake_slot(b2);
        Ok(JointHandle { index, generation })
    }
    /// Pins a particle to the body point `anchor` (body coordinates).
    pub fn add_particle_attachment(
        &mut self,
        particle: ParticleHandle,
        body: BodyHandle,
        anchor: Vec3<R>,
        stiffness: Stiffness<R>,
    ) -> Result<JointHandle> {
        let p = self.pidx(particle)? as u32;
        let b = self.bidx(body)? as u32;
        let j = ParticleAttach::new(p, b, anchor, stiffness, self.config.passes())?;
        let (index, generation) = self.joints.insert(Joint::Particle(j))?;
        self.fold_topology(Topo::AddJoint, index, generation, |h| Joint::Particle(j).write_state(h));
        self.wake_joint(index, generation);
        Ok(JointHandle { index, generation })
    }
    /// Removes a joint.
    pub fn remove_joint(&mut self, h: JointHandle) -> Result<()> {
        self.wake_joint(h.index, h.generation);
        self.joints.remove(h.index, h.generation)?;
        self.fold_topology(Topo::RemoveJoint, h.index, h.generation, |_| ());
        Ok(())
    }
    /// A joint, read-only.
    pub fn joint(&self, h: JointHandle) -> Result<&Joint<R>> {
        self.joints.get(h.index, h.generation)
    }
    /// Joints stored.
    #[must_use]
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }
    /// Live joints in slot (solve) order.
    pub fn joints(&self) -> impl Iterator<Item = (JointHandle, &Joint<R>)> + '_ {
        self.joints.iter().map(|(index, generation, j)| (JointHandle { index, generation }, j))
    }
    /// The description a body–body (or body–world) joint was added with,
    /// as stored: its kind and settings (limits, motor, rest length), the
    /// bodies, the frames (rotations normalised on insertion), stiffness
    /// and damping. [`Error::WrongKind`] for a particle attachment (see
    /// [`World::particle_attachment`]).
    pub fn joint_desc(&self, h: JointHandle) -> Result<JointDesc<R>> {
        let j = self.joints.get(h.index, h.generation)?;
        let kind = match j {
            Joint::Ball(b) => JointKind::Ball { swing: b.swing, twist: b.twist },
            Joint::Hinge(b) => JointKind::Hinge { limits: b.limits, motor: b.motor },
            Joint::Fixed(_) => JointKind::Fixed,
            Joint::Prismatic(b) => JointKind::Prismatic { limits: b.limits, motor: b.motor },
            Joint::Distance(b) => JointKind::Distance { rest: b.rest, kind: b.kind },
            Joint::Particle(_) => return Err(Error::WrongKind),
        };
        let base = j.base().ok_or(Error::WrongKind)?;
        let side = |b: u32| if b == WORLD { None } else { self.body_handle(b) };
        Ok(JointDesc {
            kind,
            body1: side(base.b1),
            body2: side(base.b2),
            frame1: base.f1,
            frame2: base.f2,
            stiffness: base.pos.model,
            damping: base.damping,
        })
    }
    /// A particle attachment's particle, body, anchor (body coordinates)
    /// and stiffness; [`Error::WrongKind`] for another joint.
    pub fn particle_attachment(&self, h: JointHandle) -> Result<(ParticleHandle, BodyHandle, Vec3<R>, Stiffness<R>)> {
        match self.joints.get(h.index, h.generation)? {
            Joint::Particle(a) => {
                let p = self.particle_handle(a.particle).ok_or(Error::InvalidHandle)?;
                let b = self.body_handle(a.body).ok_or(Error::InvalidHandle)?;
                Ok((p, b, a.anchor, a.solve.model))
            }
            _ => Err(Error::WrongKind),
        }
    }
    /// The handle of the live body in slot `index` (`None` for a free or
    /// missing slot).
    #[must_use]
    pub fn body_handle(&self, index: u32) -> Option<BodyHandle> {
        let generation = crate::handle::live_generation(&self.bodies.generation, &self.bodies.flags, index)?;
        Some(BodyHandle { index, generation })
    }
    /// The body contacts of the last step, in the order they were generated
    /// (the static contacts by (body slot, sample, collider slot), then the
    /// body–body and particle–body pairs). Not part of the state: rebuilt
    /// at every detection.
    pub fn body_contacts(&self) -> impl Iterator<Item = super::BodyContactInfo<R>> + '_ {
        self.body_contacts.list.iter().map(|c| c.info())
    }
    /// Replaces a hinge's motor.
    pub fn set_hinge_motor(&mut self, h: JointHandle, motor: Motor<R>) -> Result<()> {
        let passes = self.config.passes();
        match self.joints.get_mut(h.index, h.generation)? {
            Joint::Hinge(j) => {
                let mut copy = *j;
                copy.set_motor(motor, passes)?;
                *j = copy;
                self.wake_joint(h.index, h.generation);
                Ok(())
            }
            _ => Err(Error::WrongKind),
        }
    }
    /// Replaces a slider's motor.
    pub fn set_slider_motor(&mut self, h: JointHandle, motor: SliderMotor<R>) -> Result<()> {
        let passes = self.config.passes();
        match self.joints.get_mut(h.index, h.generation)? {
            Joint::Prismatic(j) => {
                let mut copy = *j;
                copy.set_motor(motor, passes)?;
                *j = copy;
                self.wake_joint(h.index, h.generation);
                Ok(())
            }
            _ => Err(Error::WrongKind),
        }
    }
    /// The current angle of a hinge, rad.
    pub fn hinge_angle(&self, h: JointHandle) -> Result<R> {
        match self.joints.get(h.index, h.generation)? {
            Joint::Hinge(j) => Ok(j.angle(&self.bodies.view())),
            _ => Err(Error::WrongKind),
        }
    }
    /// The current position of a slider, m: the second anchor's offset from
    /// the first along the first frame's x axis. Always finite: anchors near
    /// the scalar's range give a reading saturated at `±R::MAX`.
    pub fn slider_position(&self, h: JointHandle) -> Result<R> {
        match self.joints.get(h.index, h.generation)? {
            Joint::Prismatic(j) => {
                let s = j.position(&self.bodies.view());
                if s.is_finite() {
                    return Ok(s);
                }
                // Anchors near the scalar's range overflow the difference or
                // the dot product: measure between the saturated anchors at a
                // quarter scale (exact: a power of two) and saturate back.
                let (p1, p2) = self.joint_anchors(h)?;
                let (a, _) = j.base.poses(&self.bodies.view());
                let quarter = R::from_ratio(1, 4);
                let s = (p2 * quarter - p1 * quarter).dot(a.axis(0));
                Ok(saturate(s * R::from_int(4), s))
            }
            _ => Err(Error::WrongKind),
        }
    }
    /// The world positions of a joint's two anchors (for drawing and for
    /// measuring its error); a particle attachment gives the particle and
    /// the body point.
    pub fn joint_anchors(&self, h: JointHandle) -> Result<(Vec3<R>, Vec3<R>)> {
        let j = self.joints.get(h.index, h.generation)?;
        // (a joint's slots are live: checked at insertion and by a restore; `get`, so that a
        // missing one, which cannot happen, reads as the static world instead of a panic path)
        let at = |b: usize, anchor: Vec3<R>| match (self.bodies.x.get(b), self.bodies.q.get(b)) {
            (Some(&x), Some(&q)) => anchor_point(x, q, anchor),
            _ => anchor,
        };
        Ok(match j {
            Joint::Particle(a) => (
                self.particles.x.get(a.particle as usize).copied().unwrap_or(Vec3::ZERO),
                at(a.body as usize, a.anchor),
            ),
            _ => match j.base() {
                Some(base) => {
                    let end = |b: u32, f: &Frame<R>, p: Vec3<R>| {
                        if p.is_finite() || b as usize >= self.bodies.x.len() {
                            p
                        } else {
                            at(b as usize, f.anchor)
                        }
                    };
                    let (p1, p2) = base.poses(&self.bodies.view());
                    (end(base.b1, &base.f1, p1.p), end(base.b2, &base.f2, p2.p))
                }
                None => (Vec3::ZERO, Vec3::ZERO),
            },
        })
    }
}
