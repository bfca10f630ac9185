//! Ball (spherical) joint with an optional swing cone and twist limit
//! [RIGID §3.4.2].
//!
//! The swing is the angle between the two frames' x axes; the twist is the
//! rotation about their mean x axis, measured between the y axes projected
//! onto the plane perpendicular to it.

use super::{count, limit_angle, solve_point, Frame, JointBase};
use crate::body::Bodies;
use crate::constraint::{Solve, Stiffness};
use crate::error::{Error, Result};
use crate::real::Real;

/// A spherical joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball<R> {
    pub(crate) base: JointBase<R>,
    /// Maximum swing angle, rad, in `(0, π]`; `None` = free.
    pub(crate) swing: Option<R>,
    /// Twist range `[lo, hi]`, rad, within `[−π, π]`; `None` = free.
    pub(crate) twist: Option<(R, R)>,
    pub(crate) limit: Solve<R>,
}

impl<R: Real> Ball<R> {
    pub(crate) fn new(b1: u32, b2: u32, f1: Frame<R>, f2: Frame<R>, k: Stiffness<R>, passes: u32) -> Result<Self> {
        Ok(Self {
            base: JointBase::new(b1, b2, f1, f2, k, passes)?,
            swing: None,
            twist: None,
            limit: Solve::new(Stiffness::RIGID, passes)?,
        })
    }
    /// Sets the swing cone (validated).
    pub(crate) fn set_limits(&mut self, swing: Option<R>, twist: Option<(R, R)>) -> Result<()> {
        let pi = crate::body::mass::pi::<R>();
        if let Some(s) = swing {
            if !s.is_finite() {
                return Err(Error::NonFinite);
            }
            if s <= R::ZERO || s > pi {
                return Err(Error::InvalidSize);
            }
        }
        if let Some((lo, hi)) = twist {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(Error::NonFinite);
            }
            if lo > hi || lo < -pi || hi > pi {
                return Err(Error::InvalidSize);
            }
        }
        self.swing = swing;
        self.twist = twist;
        Ok(())
    }
    pub(crate) fn refresh(&mut self, passes: u32) {
        self.limit.refresh(passes);
    }
    pub(crate) fn reset_lambda(&mut self) {
        self.limit.reset_lambda();
    }
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, inv_h2: R) -> u32 {
        let mut bad = 0;
        if let Some(cone) = self.swing {
            let (a, b) = self.base.poses(bodies);
            let (a1, a2) = (a.axis(0), b.axis(0));
            let n = a1.cross(a2);
            let s = n.length();
            if s > R::TINY {
                let n = n * s.recip();
                bad += count(limit_angle(bodies, &mut self.limit, inv_h2, &a, &b, n, a1, a2, R::ZERO, cone));
            }
        }
        if let Some((lo, hi)) = self.twist {
            let (a, b) = self.base.poses(bodies);
            let n = (a.axis(0) + b.axis(0)).normalize_or_zero();
            if n != crate::math::Vec3::ZERO {
                let u1 = (a.axis(1) - n * n.dot(a.axis(1))).normalize_or_zero();
                let u2 = (b.axis(1) - n * n.dot(b.axis(1))).normalize_or_zero();
                bad += count(limit_angle(bodies, &mut self.limit, inv_h2, &a, &b, n, u1, u2, lo, hi));
            }
        }
        let (a, b) = self.base.poses(bodies);
        bad += count(solve_point(bodies, &mut self.base.pos, inv_h2, &a, &b));
        bad
    }
}
