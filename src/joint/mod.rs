//! Rigid-body joints [RIGID §3.3–3.4], one file per kind, solved in the same
//! Gauss-Seidel passes as the particle constraints.
//!
//! Every joint connects body 1 and body 2 (either may be the static world)
//! through a [`Frame`] on each: an anchor point and an orientation in body
//! coordinates. The frame's x axis is the joint axis (hinge axis, twist axis,
//! slide axis) and its y axis the reference for measuring angles. Joints are
//! built from the two corrections of [`crate::body::correction`].
//!
//! Sign conventions: a positional correction closes `p₁ − p₂`; an angular
//! correction reduces the rotation of frame 1 relative to frame 2.

pub mod ball;
pub mod distance;
pub mod fixed;
pub mod hinge;
pub mod particle;
pub mod prismatic;
mod state;

pub use ball::Ball;
pub use distance::BodyDistance;
pub use fixed::Fixed;
pub use hinge::{Hinge, Motor};
pub use particle::ParticleAttach;
pub use prismatic::{Prismatic, SliderMotor};

use crate::body::correction::{self, Side};
use crate::body::Bodies;
use crate::constraint::{Solve, Stiffness};
use crate::error::{Error, Result};
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::store::Access;

/// Body slot value meaning "the static world".
pub(crate) const WORLD: u32 = u32::MAX;

/// A joint frame in body coordinates (for the static world: world coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<R> {
    /// Anchor point, m, relative to the centre of mass in body axes.
    pub anchor: Vec3<R>,
    /// Orientation of the frame in body axes; its x axis is the joint axis.
    pub rotation: Quat<R>,
}

impl<R: Real> Frame<R> {
    /// A frame at `anchor` aligned with the body axes (joint axis = body x).
    #[must_use]
    pub fn at(anchor: Vec3<R>) -> Self {
        Self { anchor, rotation: Quat::IDENTITY }
    }
    /// A frame at `anchor` whose x axis is `axis` (body coordinates; any
    /// non-zero vector, normalised). The y reference axis is chosen
    /// deterministically perpendicular to it.
    #[must_use]
    pub fn with_axis(anchor: Vec3<R>, axis: Vec3<R>) -> Self {
        Self { anchor, rotation: rotation_from_x(axis.normalize_or_zero()) }
    }
    pub(crate) fn validated(self) -> Result<Self> {
        if !self.anchor.is_finite() || !self.rotation.is_finite() {
            return Err(Error::NonFinite);
        }
        let n2 = self.rotation.length_squared();
        if (n2 - R::ONE).abs() > R::from_ratio(1, 500) {
            return Err(Error::InvalidSize);
        }
        Ok(Self { rotation: self.rotation.normalize(), ..self })
    }
}

/// The shortest rotation taking the x axis to the unit vector `a`
/// (identity for a zero vector; a half turn about z for `−x`).
fn rotation_from_x<R: Real>(a: Vec3<R>) -> Quat<R> {
    if a == Vec3::ZERO {
        return Quat::IDENTITY;
    }
    // q = (x × a, 1 + x·a) normalised.
    let w = R::ONE + a.x;
    if w <= R::from_ratio(1, 1_000_000) {
        return Quat::from_xyzw(R::ZERO, R::ZERO, R::ONE, R::ZERO);
    }
    Quat::from_xyzw(R::ZERO, -a.z, a.y, w).normalize()
}

/// What every joint kind shares: the two bodies, their frames, stiffness
/// state for the attachment and the orientation parts, and damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointBase<R> {
    pub(crate) b1: u32,
    pub(crate) b2: u32,
    pub(crate) f1: Frame<R>,
    pub(crate) f2: Frame<R>,
    pub(crate) pos: Solve<R>,
    pub(crate) ang: Solve<R>,
    /// Linear and angular damping of the relative motion, 1/s (velocity pass).
    pub(crate) damping: (R, R),
}

/// The world-space pose of one side of a joint.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pose<R> {
    pub(crate) side: Side,
    /// Anchor offset from the centre of mass, world axes.
    pub(crate) r: Vec3<R>,
    /// Anchor point, world.
    pub(crate) p: Vec3<R>,
    /// Frame orientation, world.
    pub(crate) q: Quat<R>,
}

impl<R: Real> Pose<R> {
    /// Frame axis `k` (0 = x, 1 = y, 2 = z) in world coordinates.
    pub(crate) fn axis(&self, k: usize) -> Vec3<R> {
        self.q.mul_vec3([Vec3::X, Vec3::Y, Vec3::Z][k])
    }
}

impl<R: Real> JointBase<R> {
    pub(crate) fn new(
        b1: u32,
        b2: u32,
        f1: Frame<R>,
        f2: Frame<R>,
        stiffness: Stiffness<R>,
        passes: u32,
    ) -> Result<Self> {
        if b1 == b2 {
            return Err(Error::DuplicateParticle);
        }
        Ok(Self {
            b1,
            b2,
            f1: f1.validated()?,
            f2: f2.validated()?,
            pos: Solve::new(stiffness, passes)?,
            ang: Solve::new(stiffness, passes)?,
            damping: (R::ZERO, R::ZERO),
        })
    }
    fn side(b: u32) -> Side {
        if b == WORLD {
            None
        } else {
            Some(b as usize)
        }
    }
    pub(crate) fn pose<A: Access>(&self, bodies: &Bodies<'_, R, A>, first: bool) -> Pose<R> {
        let (b, f) = if first { (self.b1, &self.f1) } else { (self.b2, &self.f2) };
        // Joint bodies are validated at insertion; a slot that does not
        // exist reads as the static world (`get`: no panic path).
        match Self::side(b).and_then(|i| Some((i, *bodies.x.get(i)?, *bodies.q.get(i)?))) {
            None => Pose { side: None, r: Vec3::ZERO, p: f.anchor, q: f.rotation },
            Some((i, x, q)) => {
                let r = q.mul_vec3(f.anchor);
                Pose { side: Some(i), r, p: x + r, q: q * f.rotation }
            }
        }
    }
    pub(crate) fn poses<A: Access>(&self, bodies: &Bodies<'_, R, A>) -> (Pose<R>, Pose<R>) {
        (self.pose(bodies, true), self.pose(bodies, false))
    }
    pub(crate) fn refresh(&mut self, passes: u32) {
        self.pos.refresh(passes);
        self.ang.refresh(passes);
    }
    pub(crate) fn reset_lambda(&mut self) {
        self.pos.reset_lambda();
        self.ang.reset_lambda();
    }

    /// Velocity-pass damping of the relative motion [RIGID §3.6]:
    /// `Δv = (v₂ − v₁) min(μ_lin h, 1)` at the anchors and
    /// `Δω = (ω₂ − ω₁) min(μ_ang h, 1)`, applied as impulses with the
    /// generalised inverse masses so momentum is conserved.
    pub(crate) fn damp(&self, bodies: &mut Bodies<'_, R>, h: R) {
        let (lin, ang) = self.damping;
        if lin == R::ZERO && ang == R::ZERO {
            return;
        }
        let (a, b) = self.poses(bodies);
        let vel = |bodies: &Bodies<'_, R>, p: &Pose<R>| match p
            .side
            .and_then(|i| Some((*bodies.v.get(i)?, *bodies.omega.get(i)?)))
        {
            None => (Vec3::ZERO, Vec3::ZERO),
            Some((v, omega)) => (v + omega.cross(p.r), omega),
        };
        if lin > R::ZERO {
            let (v1, _) = vel(bodies, &a);
            let (v2, _) = vel(bodies, &b);
            let dv = (v2 - v1) * (lin * h).min(R::ONE);
            let len = dv.length();
            if len > R::TINY {
                let n = dv * len.recip();
                let w = correction::positional_weight(bodies, a.side, a.r, n)
                    + correction::positional_weight(bodies, b.side, b.r, n);
                if w > R::TINY {
                    correction::velocity_impulse(bodies, a.side, b.side, a.r, b.r, n * (len / w));
                }
            }
        }
        if ang > R::ZERO {
            let (_, w1) = vel(bodies, &a);
            let (_, w2) = vel(bodies, &b);
            let dw = (w2 - w1) * (ang * h).min(R::ONE);
            let len = dw.length();
            if len > R::TINY {
                let n = dw * len.recip();
                let w = correction::angular_weight(bodies, a.side, n) + correction::angular_weight(bodies, b.side, n);
                if w > R::TINY {
                    correction::angular_velocity_impulse(bodies, a.side, b.side, n * (len / w));
                }
            }
        }
    }
}

/// Closes the gap between the two anchors (a spherical attachment).
/// Returns `false` if the correction was degenerate.
pub(crate) fn solve_point<R: Real>(
    bodies: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    inv_h2: R,
    a: &Pose<R>,
    b: &Pose<R>,
) -> bool {
    let d = a.p - b.p;
    let c = d.length();
    if c <= R::TINY {
        return true; // coincident anchors: already satisfied, no direction needed
    }
    correction::point(bodies, solve, inv_h2, a.side, b.side, a.r, b.r, R::ZERO, d).is_some()
}

/// Locks the relative orientation of the two frames: with
/// `Δq = q₁ q₂⁻¹` (shortest way), rotates by the angle `2 atan2(|Δq_xyz|, Δq_w)`
/// about `Δq_xyz`.
pub(crate) fn solve_orientation<R: Real>(
    bodies: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    inv_h2: R,
    a: &Pose<R>,
    b: &Pose<R>,
) -> bool {
    let mut dq = a.q * b.q.conjugate();
    if dq.w < R::ZERO {
        dq = dq.scale(-R::ONE);
    }
    let v = dq.xyz();
    let s = v.length();
    if s <= R::TINY {
        return true;
    }
    let angle = R::TWO * R::atan2(s, dq.w);
    correction::angular(bodies, solve, inv_h2, a.side, b.side, v * s.recip(), angle).is_some()
}

/// Aligns the x axes of the two frames (a hinge's axis constraint):
/// the rotation of frame 1 relative to frame 2 is about `a₂ × a₁` by
/// `atan2(|a₂ × a₁|, a₂·a₁)`.
pub(crate) fn solve_axis<R: Real>(
    bodies: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    inv_h2: R,
    a: &Pose<R>,
    b: &Pose<R>,
) -> bool {
    let (a1, a2) = (a.axis(0), b.axis(0));
    let c = a2.cross(a1);
    let s = c.length();
    if s <= R::TINY {
        return true;
    }
    let angle = R::atan2(s, a2.dot(a1));
    correction::angular(bodies, solve, inv_h2, a.side, b.side, c * s.recip(), angle).is_some()
}

/// The signed angle about the unit axis `n` from `u1` to `u2` (both roughly
/// perpendicular to `n`), in `(−π, π]`.
pub(crate) fn signed_angle<R: Real>(n: Vec3<R>, u1: Vec3<R>, u2: Vec3<R>) -> R {
    R::atan2(u1.cross(u2).dot(n), u1.dot(u2))
}

/// Keeps the angle `φ` about `n` from `u1` (frame 1) to `u2` (frame 2) in
/// `[lo, hi]` [RIGID §3.4.2 `limitAngle`]: if `φ` is outside, rotates by the
/// excess. `φ` grows when frame 1 turns about `−n` relative to frame 2, so
/// reducing `φ` by `e` is an angular correction of `−e` about `n`.
pub(crate) fn limit_angle<R: Real>(
    bodies: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    inv_h2: R,
    a: &Pose<R>,
    b: &Pose<R>,
    n: Vec3<R>,
    u1: Vec3<R>,
    u2: Vec3<R>,
    lo: R,
    hi: R,
) -> bool {
    let phi = signed_angle(n, u1, u2);
    let excess = phi - phi.clamp(lo, hi);
    if excess == R::ZERO {
        return true;
    }
    correction::angular(bodies, solve, inv_h2, a.side, b.side, n, -excess).is_some()
}

/// A joint stored in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Joint<R> {
    /// See [`Ball`].
    Ball(Ball<R>),
    /// See [`Hinge`].
    Hinge(Hinge<R>),
    /// See [`Fixed`].
    Fixed(Fixed<R>),
    /// See [`Prismatic`].
    Prismatic(Prismatic<R>),
    /// See [`BodyDistance`].
    Distance(BodyDistance<R>),
    /// See [`ParticleAttach`].
    Particle(ParticleAttach<R>),
}

impl<R: Real> Joint<R> {
    /// The shared part of a body–body joint (`None` for a particle attachment).
    #[must_use]
    pub fn base(&self) -> Option<&JointBase<R>> {
        match self {
            Joint::Ball(j) => Some(&j.base),
            Joint::Hinge(j) => Some(&j.base),
            Joint::Fixed(j) => Some(&j.base),
            Joint::Prismatic(j) => Some(&j.base),
            Joint::Distance(j) => Some(&j.base),
            Joint::Particle(_) => None,
        }
    }
    pub(crate) fn base_mut(&mut self) -> Option<&mut JointBase<R>> {
        match self {
            Joint::Ball(j) => Some(&mut j.base),
            Joint::Hinge(j) => Some(&mut j.base),
            Joint::Fixed(j) => Some(&mut j.base),
            Joint::Prismatic(j) => Some(&mut j.base),
            Joint::Distance(j) => Some(&mut j.base),
            Joint::Particle(_) => None,
        }
    }
    /// The body slots the joint uses (`WORLD` for the static world).
    pub(crate) fn bodies(&self) -> (u32, u32) {
        match self {
            Joint::Particle(j) => (j.body, WORLD),
            _ => self.base().map_or((WORLD, WORLD), |b| (b.b1, b.b2)),
        }
    }
    /// The particle slot a particle attachment uses.
    pub(crate) fn particle(&self) -> Option<u32> {
        match self {
            Joint::Particle(j) => Some(j.particle),
            _ => None,
        }
    }
    /// One projection of the joint on the bodies' (and particles')
    /// predicted poses. Returns the number of degenerate (skipped) corrections.
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, p: &mut [Vec3<R>], w: &[R], inv_h2: R) -> u32 {
        match self {
            Joint::Ball(j) => j.project(bodies, inv_h2),
            Joint::Hinge(j) => j.project(bodies, inv_h2),
            Joint::Fixed(j) => j.project(bodies, inv_h2),
            Joint::Prismatic(j) => j.project(bodies, inv_h2),
            Joint::Distance(j) => j.project(bodies, inv_h2),
            Joint::Particle(j) => j.project(bodies, p, w, inv_h2),
        }
    }
    /// Velocity pass: motors and damping.
    pub(crate) fn velocity(&mut self, bodies: &mut Bodies<'_, R>, h: R) {
        match self {
            Joint::Hinge(j) => j.velocity(bodies, h),
            Joint::Prismatic(j) => j.velocity(bodies, h),
            _ => {}
        }
        if let Some(b) = self.base() {
            b.damp(bodies, h);
        }
    }
    pub(crate) fn refresh(&mut self, passes: u32) {
        if let Some(b) = self.base_mut() {
            b.refresh(passes);
        }
        match self {
            Joint::Hinge(j) => j.refresh(passes),
            Joint::Prismatic(j) => j.refresh(passes),
            Joint::Ball(j) => j.refresh(passes),
            Joint::Particle(j) => j.solve.refresh(passes),
            _ => {}
        }
    }
    pub(crate) fn reset_lambda(&mut self) {
        if let Some(b) = self.base_mut() {
            b.reset_lambda();
        }
        match self {
            Joint::Hinge(j) => j.reset_lambda(),
            Joint::Prismatic(j) => j.reset_lambda(),
            Joint::Ball(j) => j.reset_lambda(),
            Joint::Particle(j) => j.solve.reset_lambda(),
            _ => {}
        }
    }
}

fn count(ok: bool) -> u32 {
    u32::from(!ok)
}

#[cfg(test)]
mod tests;
