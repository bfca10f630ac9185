//! Attachment: a particle pulled to a world-space target point,
//! `C = |p − t|`. The user moves the target every frame with
//! [`crate::World::set_attachment_target`] (a mouse drag, a hand, a hook).

use super::{Outcome, ReadCtx, Solve, SolveCtx, Stiffness};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// Pins a particle to a moving world point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment<R> {
    pub(crate) a: u32,
    pub(crate) target: Vec3<R>,
    pub(crate) solve: Solve<R>,
}

impl<R: Real> Attachment<R> {
    pub(crate) fn new(a: u32, target: Vec3<R>, stiffness: Stiffness<R>, passes: u32) -> Result<Self> {
        if !target.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(Self { a, target, solve: Solve::new(stiffness, passes)? })
    }
    /// The target point, m.
    #[must_use]
    pub fn target(&self) -> Vec3<R> {
        self.target
    }

    /// The gradient of `|p − t|` is the unit vector along `p − t`, so the
    /// correction is along `p − t` itself and needs no normalisation:
    /// `Δp = −s w (p − t)/|p − t|` with `s = k' |p − t| / w` gives
    /// `Δp = −k' (p − t)`. A static particle (`w = 0`) is not moved.
    #[inline]
    pub(crate) fn project(&mut self, p: &mut [Vec3<R>], w: &[R], ctx: &SolveCtx<R>) -> Outcome {
        let _ = ctx; // only XPBD needs h
                     // `get`: a stale index is a skipped constraint, not a panic path.
        let (Some(&wa), Some(pa)) = (w.get(self.a as usize), p.get_mut(self.a as usize)) else {
            return Outcome::Degenerate;
        };
        if wa == R::ZERO {
            return Outcome::Done;
        }
        let d = *pa - self.target;
        match self.solve.model {
            Stiffness::Pbd(_) => {
                // A target far from the particle (both near `R::MAX`) can
                // overflow; skip rather than write ±∞ (or NaN) into `p`.
                let q = *pa - d * self.solve.k_pass;
                if !q.is_finite() {
                    return Outcome::Degenerate;
                }
                *pa = q;
                Outcome::Done
            }
            #[cfg(feature = "xpbd")]
            Stiffness::Compliance(_) => {
                let len = d.length();
                if len <= crate::constants::degenerate_length::<R>() {
                    return Outcome::Done;
                }
                let Some(s) = self.solve.multiplier(len, wa, ctx.inv_h2) else {
                    return Outcome::Degenerate;
                };
                *pa -= d * (s * wa / len);
                Outcome::Done
            }
        }
    }

    /// Bytes [`Attachment::write_state`] writes (keep in sync with it).
    pub(crate) const STATE_BYTES: usize = 4 + 3 * R::BYTES + Solve::<R>::STATE_BYTES;
    /// Reads what [`Attachment::write_state`] wrote.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        ctx: &mut ReadCtx<R>,
    ) -> core::result::Result<Self, RestoreError> {
        let (a, target) = (r.get_u32()?, r.get_vec3()?);
        let solve = Solve::read_state(r, ctx)?;
        Ok(Self { a, target, solve })
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        s.put_u32(self.a);
        s.put_vec3(self.target);
        self.solve.write_state(s);
    }
}
