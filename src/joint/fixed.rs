//! Fixed (weld) joint: the two frames coincide in position and orientation.

use super::{count, solve_orientation, solve_point, Frame, JointBase};
use crate::body::Bodies;
use crate::constraint::Stiffness;
use crate::error::Result;
use crate::real::Real;

/// Welds two bodies together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fixed<R> {
    pub(crate) base: JointBase<R>,
}

impl<R: Real> Fixed<R> {
    pub(crate) fn new(b1: u32, b2: u32, f1: Frame<R>, f2: Frame<R>, k: Stiffness<R>, passes: u32) -> Result<Self> {
        Ok(Self { base: JointBase::new(b1, b2, f1, f2, k, passes)? })
    }
    /// Orientation first, then the anchor (the anchor offsets depend on the
    /// orientation, so this order leaves the smaller residual).
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, inv_h2: R) -> u32 {
        let (a, b) = self.base.poses(bodies);
        let mut bad = count(solve_orientation(bodies, &mut self.base.ang, inv_h2, &a, &b));
        let (a, b) = self.base.poses(bodies);
        bad += count(solve_point(bodies, &mut self.base.pos, inv_h2, &a, &b));
        bad
    }
}
