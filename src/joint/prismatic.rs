//! Prismatic (slider) joint with limits and a position or velocity motor.
//!
//! The frames keep their relative orientation; the anchors may move apart
//! only along frame 1's x axis. The slider position is
//! `s = (p₂ − p₁)·a₁`.

use super::{count, solve_orientation, Frame, JointBase};
use crate::body::correction;
use crate::body::Bodies;
use crate::constraint::{Solve, Stiffness};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::store::Access;

/// How a slider is driven.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SliderMotor<R> {
    /// Not driven.
    Off,
    /// Drives the slider position to `target` m with stiffness `stiffness`.
    Position {
        /// Target position, m.
        target: R,
        /// Stiffness in `[0, 1]` (or compliance with `xpbd`).
        stiffness: Stiffness<R>,
    },
    /// Drives the relative speed along the axis to `speed` m/s with at most
    /// `max_force` N.
    Velocity {
        /// Target speed, m/s.
        speed: R,
        /// Largest force, N (`≥ 0`).
        max_force: R,
    },
}

/// A slider joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prismatic<R> {
    pub(crate) base: JointBase<R>,
    pub(crate) limits: Option<(R, R)>,
    pub(crate) motor: SliderMotor<R>,
    pub(crate) limit: Solve<R>,
    pub(crate) drive: Solve<R>,
}

impl<R: Real> Prismatic<R> {
    pub(crate) fn new(b1: u32, b2: u32, f1: Frame<R>, f2: Frame<R>, k: Stiffness<R>, passes: u32) -> Result<Self> {
        Ok(Self {
            base: JointBase::new(b1, b2, f1, f2, k, passes)?,
            limits: None,
            motor: SliderMotor::Off,
            limit: Solve::new(Stiffness::RIGID, passes)?,
            drive: Solve::new(Stiffness::RIGID, passes)?,
        })
    }
    pub(crate) fn set_limits(&mut self, limits: Option<(R, R)>) -> Result<()> {
        if let Some((lo, hi)) = limits {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(Error::NonFinite);
            }
            if lo > hi {
                return Err(Error::InvalidSize);
            }
        }
        self.limits = limits;
        Ok(())
    }
    pub(crate) fn set_motor(&mut self, motor: SliderMotor<R>, passes: u32) -> Result<()> {
        match motor {
            SliderMotor::Off => {}
            SliderMotor::Position { target, stiffness } => {
                if !target.is_finite() {
                    return Err(Error::NonFinite);
                }
                self.drive = Solve::new(stiffness, passes)?;
            }
            SliderMotor::Velocity { speed, max_force } => {
                if !speed.is_finite() || !max_force.is_finite() {
                    return Err(Error::NonFinite);
                }
                if max_force < R::ZERO {
                    return Err(Error::InvalidSize);
                }
            }
        }
        self.motor = motor;
        Ok(())
    }
    /// The current slider position, m.
    pub(crate) fn position<A: Access>(&self, bodies: &Bodies<'_, R, A>) -> R {
        let (a, b) = self.base.poses(bodies);
        (b.p - a.p).dot(a.axis(0))
    }
    pub(crate) fn refresh(&mut self, passes: u32) {
        self.limit.refresh(passes);
        self.drive.refresh(passes);
    }
    pub(crate) fn reset_lambda(&mut self) {
        self.limit.reset_lambda();
        self.drive.reset_lambda();
    }
    /// Moves the slider position `s` to `goal`: `p₁ − p₂` has `−s` along the
    /// axis and should have `−goal`, so the positional correction closes
    /// `n c = (goal − s) a`.
    fn drive_to(bodies: &mut Bodies<'_, R>, solve: &mut Solve<R>, inv_h2: R, base: &JointBase<R>, goal: R) -> bool {
        let (a, b) = base.poses(bodies);
        let axis = a.axis(0);
        let s = (b.p - a.p).dot(axis);
        let err = goal - s;
        if err == R::ZERO {
            return true;
        }
        let (n, c) = if err > R::ZERO { (axis, err) } else { (-axis, -err) };
        correction::positional(bodies, solve, inv_h2, a.side, b.side, a.r, b.r, n, c).is_some()
    }
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, inv_h2: R) -> u32 {
        let (a, b) = self.base.poses(bodies);
        let mut bad = count(solve_orientation(bodies, &mut self.base.ang, inv_h2, &a, &b));
        // Perpendicular offset: p₁ − p₂ minus its component along the axis.
        let (a, b) = self.base.poses(bodies);
        let axis = a.axis(0);
        let d = a.p - b.p;
        let perp = d - axis * d.dot(axis);
        let c = perp.length();
        if c > R::TINY {
            let n = perp * c.recip();
            bad += u32::from(
                correction::positional(bodies, &mut self.base.pos, inv_h2, a.side, b.side, a.r, b.r, n, c).is_none(),
            );
        }
        if let SliderMotor::Position { target, .. } = self.motor {
            bad += count(Self::drive_to(bodies, &mut self.drive, inv_h2, &self.base, target));
        }
        if let Some((lo, hi)) = self.limits {
            let s = self.position(bodies);
            let goal = s.clamp(lo, hi);
            if goal != s {
                bad += count(Self::drive_to(bodies, &mut self.limit, inv_h2, &self.base, goal));
            }
        }
        bad
    }
    /// Velocity motor: relative speed along the axis toward `speed`, with an
    /// impulse of at most `max_force · h`.
    pub(crate) fn velocity(&mut self, bodies: &mut Bodies<'_, R>, h: R) {
        let SliderMotor::Velocity { speed, max_force } = self.motor else {
            return;
        };
        let (a, b) = self.base.poses(bodies);
        let n = a.axis(0);
        let w = correction::positional_weight(bodies, a.side, a.r, n)
            + correction::positional_weight(bodies, b.side, b.r, n);
        if w <= R::TINY {
            return;
        }
        let vel = |p: &super::Pose<R>| match p.side.and_then(|i| Some((*bodies.v.get(i)?, *bodies.omega.get(i)?))) {
            Some((v, omega)) => v + omega.cross(p.r),
            None => Vec3::ZERO,
        };
        let rel = (vel(&b) - vel(&a)).dot(n);
        let limit = max_force * h;
        let l = ((rel - speed) / w).clamp(-limit, limit);
        correction::velocity_impulse(bodies, a.side, b.side, a.r, b.r, n * l);
    }
}
