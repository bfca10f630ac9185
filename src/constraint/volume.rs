//! Tetrahedral volume constraint `C = V − V₀` for soft bodies [PBD07 §4,
//! Bender's library], with `V = (x1 − x0) × (x2 − x0) · (x3 − x0) / 6`.
//!
//! Gradients: `∇₁ = (x2 − x0) × (x3 − x0)/6`, `∇₂ = (x3 − x0) × (x1 − x0)/6`,
//! `∇₃ = (x1 − x0) × (x2 − x0)/6`, `∇₀ = −(∇₁ + ∇₂ + ∇₃)`. The signed volume
//! keeps an inverted tetrahedron's gradient pointing back to the rest sign.

use super::{Outcome, ReadCtx, Solve, SolveCtx, Stiffness};
use crate::constants::min_denominator;
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// Keeps the signed volume of a tetrahedron at its rest value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume<R> {
    pub(crate) idx: [u32; 4],
    pub(crate) rest: R,
    pub(crate) solve: Solve<R>,
}

/// Six times the signed volume.
#[inline]
fn six_volume<R: Real>(x: [Vec3<R>; 4]) -> R {
    (x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0])
}

impl<R: Real> Volume<R> {
    pub(crate) fn new(idx: [u32; 4], rest: [Vec3<R>; 4], stiffness: Stiffness<R>, passes: u32) -> Result<Self> {
        for i in 0..4 {
            for j in i + 1..4 {
                if idx[i] == idx[j] {
                    return Err(Error::DuplicateParticle);
                }
            }
        }
        let v = six_volume(rest) / R::from_int(6);
        if v.abs() <= min_denominator::<R>() {
            return Err(Error::DegenerateRestShape);
        }
        Ok(Self { idx, rest: v, solve: Solve::new(stiffness, passes)? })
    }
    /// The rest volume, m³ (signed: positive when `x3` is on the side of
    /// `(x1 − x0) × (x2 − x0)`).
    #[must_use]
    pub fn rest_volume(&self) -> R {
        self.rest
    }

    #[inline]
    pub(crate) fn project(&mut self, p: &mut [Vec3<R>], w: &[R], ctx: &SolveCtx<R>) -> Outcome {
        // Indices validated at insertion; re-checked against one common
        // length so that the indexing below has no panic path.
        let n = p.len().min(w.len());
        let (p, w) = (&mut p[..n], &w[..n]);
        let i = self.idx.map(|j| j as usize);
        if i.iter().any(|&j| j >= n) {
            return Outcome::Degenerate;
        }
        let x = [p[i[0]], p[i[1]], p[i[2]], p[i[3]]];
        let sixth = R::from_ratio(1, 6);
        let c = six_volume(x) * sixth - self.rest;
        let g1 = (x[2] - x[0]).cross(x[3] - x[0]) * sixth;
        let g2 = (x[3] - x[0]).cross(x[1] - x[0]) * sixth;
        let g3 = (x[1] - x[0]).cross(x[2] - x[0]) * sixth;
        let g0 = -(g1 + g2 + g3);
        let g = [g0, g1, g2, g3];
        let mut denom = R::ZERO;
        let mut w_sum = R::ZERO;
        for k in 0..4 {
            denom += w[i[k]] * g[k].length_squared();
            w_sum += w[i[k]];
        }
        if w_sum == R::ZERO {
            return Outcome::Done; // all four immovable: nothing the solver may do
        }
        // A tetrahedron collapsed to a point or a line has ∇V = 0 at every
        // corner (denom ~ 0): there is no direction to restore the volume
        // along, so `multiplier` refuses and the correction is counted as
        // degenerate (it was silently skipped before).
        let Some(s) = self.solve.multiplier(c, denom, ctx.inv_h2) else {
            return Outcome::Degenerate;
        };
        for k in 0..4 {
            p[i[k]] -= g[k] * (s * w[i[k]]);
        }
        Outcome::Done
    }

    /// Bytes [`Volume::write_state`] writes (keep in sync with it).
    pub(crate) const STATE_BYTES: usize = 16 + R::BYTES + Solve::<R>::STATE_BYTES;
    /// Reads what [`Volume::write_state`] wrote: four distinct particles and
    /// a rest volume that [`Volume::new`] would have accepted.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        ctx: &mut ReadCtx<R>,
    ) -> core::result::Result<Self, RestoreError> {
        let idx = [r.get_u32()?, r.get_u32()?, r.get_u32()?, r.get_u32()?];
        let rest: R = r.get_real()?;
        let solve = Solve::read_state(r, ctx)?;
        super::no_duplicates(&idx)?;
        if rest.abs() <= min_denominator::<R>() {
            return Err(RestoreError::Invalid(Error::DegenerateRestShape));
        }
        Ok(Self { idx, rest, solve })
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        for k in 0..4 {
            s.put_u32(self.idx[k]);
        }
        s.put_real(self.rest);
        self.solve.write_state(s);
    }
}
