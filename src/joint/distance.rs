//! Distance between two body points, with min/max (a rope or a strut).

use super::{Frame, JointBase};
use crate::body::correction;
use crate::body::Bodies;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::{Error, Result};
use crate::real::Real;

/// Keeps two anchor points at (or within / beyond) a distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyDistance<R> {
    pub(crate) base: JointBase<R>,
    pub(crate) rest: R,
    pub(crate) kind: DistanceKind,
}

impl<R: Real> BodyDistance<R> {
    pub(crate) fn new(
        b1: u32,
        b2: u32,
        f1: Frame<R>,
        f2: Frame<R>,
        rest: R,
        kind: DistanceKind,
        k: Stiffness<R>,
        passes: u32,
    ) -> Result<Self> {
        if !rest.is_finite() {
            return Err(Error::NonFinite);
        }
        if rest < R::ZERO {
            return Err(Error::InvalidSize);
        }
        Ok(Self { base: JointBase::new(b1, b2, f1, f2, k, passes)?, rest, kind })
    }
    /// `C = |p₁ − p₂| − d`, active on the sides `kind` enforces.
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, inv_h2: R) -> u32 {
        let (a, b) = self.base.poses(bodies);
        let d = a.p - b.p;
        let len = d.length();
        let c = len - self.rest;
        let active = match self.kind {
            DistanceKind::Equal => true,
            DistanceKind::MaxLength => c > R::ZERO,
            DistanceKind::MinLength => c < R::ZERO,
        };
        if !active || c == R::ZERO {
            return 0;
        }
        if len <= crate::constants::degenerate_length::<R>() {
            return 1;
        }
        let n = d * len.recip();
        u32::from(correction::positional(bodies, &mut self.base.pos, inv_h2, a.side, b.side, a.r, b.r, n, c).is_none())
    }
}
