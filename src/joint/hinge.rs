//! Hinge (revolute) joint with angle limits, a target-angle motor and a
//! target-velocity motor [RIGID §3.4.1].
//!
//! The hinge axis is the frames' x axis; the hinge angle `φ` is the signed
//! angle about it from frame 1's y axis to frame 2's.

use super::{count, limit_angle, signed_angle, solve_axis, solve_point, Frame, JointBase};
use crate::body::correction;
use crate::body::Bodies;
use crate::constraint::{Solve, Stiffness};
use crate::error::{Error, Result};
use crate::real::Real;
use crate::store::Access;

/// How a hinge is driven.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motor<R> {
    /// Not driven.
    Off,
    /// Drives the hinge angle to `target` rad with PBD stiffness `k`
    /// (position level, in the Gauss-Seidel passes).
    Angle {
        /// Target angle, rad.
        target: R,
        /// Stiffness in `[0, 1]` (or compliance with `xpbd`).
        stiffness: Stiffness<R>,
    },
    /// Drives the relative angular velocity about the axis to `speed`
    /// rad/s, with at most `max_torque` N·m (velocity pass).
    Velocity {
        /// Target speed, rad/s.
        speed: R,
        /// Largest torque the motor may apply, N·m (`≥ 0`).
        max_torque: R,
    },
}

/// A revolute joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hinge<R> {
    pub(crate) base: JointBase<R>,
    /// Angle range `[lo, hi]`, rad; `None` = free.
    pub(crate) limits: Option<(R, R)>,
    pub(crate) motor: Motor<R>,
    pub(crate) limit: Solve<R>,
    pub(crate) drive: Solve<R>,
}

impl<R: Real> Hinge<R> {
    pub(crate) fn new(b1: u32, b2: u32, f1: Frame<R>, f2: Frame<R>, k: Stiffness<R>, passes: u32) -> Result<Self> {
        Ok(Self {
            base: JointBase::new(b1, b2, f1, f2, k, passes)?,
            limits: None,
            motor: Motor::Off,
            limit: Solve::new(Stiffness::RIGID, passes)?,
            drive: Solve::new(Stiffness::RIGID, passes)?,
        })
    }
    pub(crate) fn set_limits(&mut self, limits: Option<(R, R)>) -> Result<()> {
        if let Some((lo, hi)) = limits {
            let pi = crate::body::mass::pi::<R>();
            if !lo.is_finite() || !hi.is_finite() {
                return Err(Error::NonFinite);
            }
            if lo > hi || lo < -pi || hi > pi {
                return Err(Error::InvalidSize);
            }
        }
        self.limits = limits;
        Ok(())
    }
    pub(crate) fn set_motor(&mut self, motor: Motor<R>, passes: u32) -> Result<()> {
        match motor {
            Motor::Off => {}
            Motor::Angle { target, stiffness } => {
                if !target.is_finite() {
                    return Err(Error::NonFinite);
                }
                self.drive = Solve::new(stiffness, passes)?;
            }
            Motor::Velocity { speed, max_torque } => {
                if !speed.is_finite() || !max_torque.is_finite() {
                    return Err(Error::NonFinite);
                }
                if max_torque < R::ZERO {
                    return Err(Error::InvalidSize);
                }
            }
        }
        self.motor = motor;
        Ok(())
    }
    /// The current hinge angle, rad.
    pub(crate) fn angle<A: Access>(&self, bodies: &Bodies<'_, R, A>) -> R {
        let (a, b) = self.base.poses(bodies);
        signed_angle(a.axis(0), a.axis(1), b.axis(1))
    }
    pub(crate) fn refresh(&mut self, passes: u32) {
        self.limit.refresh(passes);
        self.drive.refresh(passes);
    }
    pub(crate) fn reset_lambda(&mut self) {
        self.limit.reset_lambda();
        self.drive.reset_lambda();
    }
    /// Axis alignment, then the motor's target angle, then the limits, then
    /// the anchor.
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, inv_h2: R) -> u32 {
        let (a, b) = self.base.poses(bodies);
        let mut bad = count(solve_axis(bodies, &mut self.base.ang, inv_h2, &a, &b));
        if let Motor::Angle { target, .. } = self.motor {
            let (a, b) = self.base.poses(bodies);
            let n = a.axis(0);
            bad += count(limit_angle(bodies, &mut self.drive, inv_h2, &a, &b, n, a.axis(1), b.axis(1), target, target));
        }
        if let Some((lo, hi)) = self.limits {
            let (a, b) = self.base.poses(bodies);
            let n = a.axis(0);
            bad += count(limit_angle(bodies, &mut self.limit, inv_h2, &a, &b, n, a.axis(1), b.axis(1), lo, hi));
        }
        let (a, b) = self.base.poses(bodies);
        bad += count(solve_point(bodies, &mut self.base.pos, inv_h2, &a, &b));
        bad
    }
    /// Target-velocity motor: changes the relative angular velocity about the
    /// axis, `(ω₂ − ω₁)·n`, toward `speed` with an angular impulse of at most
    /// `max_torque · h`.
    pub(crate) fn velocity(&mut self, bodies: &mut Bodies<'_, R>, h: R) {
        let Motor::Velocity { speed, max_torque } = self.motor else {
            return;
        };
        let (a, b) = self.base.poses(bodies);
        let n = a.axis(0);
        let w = correction::angular_weight(bodies, a.side, n) + correction::angular_weight(bodies, b.side, n);
        if w <= R::TINY {
            return;
        }
        let om =
            |s: Option<usize>| s.map_or(crate::math::Vec3::ZERO, |i| bodies.omega.get(i).copied().unwrap_or_default());
        let rel = (om(b.side) - om(a.side)).dot(n);
        let limit = max_torque * h;
        // Impulse l on body 1 (+), body 2 (−): Δrel = −w l.
        let l = ((rel - speed) / w).clamp(-limit, limit);
        correction::angular_velocity_impulse(bodies, a.side, b.side, n * l);
    }
}
