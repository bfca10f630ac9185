//! Distance constraint `C = |p_a − p_b| − d` [PBD07 §3.3], with unilateral
//! variants: a rope (`C ≤ 0` allowed: only stretching is corrected) and a
//! strut (only compression is corrected).

use super::{Outcome, ReadCtx, Solve, SolveCtx, Stiffness};
use crate::constants::degenerate_length;
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// Which side of the rest length is enforced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum DistanceKind {
    /// `|p_a − p_b| = d` (a stick).
    Equal = 0,
    /// `|p_a − p_b| ≤ d` (a rope: slack allowed).
    MaxLength = 1,
    /// `|p_a − p_b| ≥ d` (a strut: may stretch, not shrink).
    MinLength = 2,
}

/// Keeps two particles at a distance (or within / beyond it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distance<R> {
    pub(crate) a: u32,
    pub(crate) b: u32,
    pub(crate) rest: R,
    pub(crate) kind: DistanceKind,
    pub(crate) solve: Solve<R>,
}

impl<R: Real> Distance<R> {
    /// A distance constraint between particle slots `a` and `b` with rest
    /// length `rest ≥ 0`, for a world doing `passes` projection passes per step.
    pub(crate) fn new(
        a: u32,
        b: u32,
        rest: R,
        kind: DistanceKind,
        stiffness: Stiffness<R>,
        passes: u32,
    ) -> Result<Self> {
        if a == b {
            return Err(Error::DuplicateParticle);
        }
        if !rest.is_finite() {
            return Err(Error::NonFinite);
        }
        if rest < R::ZERO {
            return Err(Error::InvalidSize);
        }
        Ok(Self { a, b, rest, kind, solve: Solve::new(stiffness, passes)? })
    }

    /// The rest length, m.
    #[must_use]
    pub fn rest_length(&self) -> R {
        self.rest
    }
    /// Which side is enforced.
    #[must_use]
    pub fn kind(&self) -> DistanceKind {
        self.kind
    }

    /// `∇_a C = n = (p_a − p_b)/|p_a − p_b|`, `∇_b C = −n`, so
    /// `Δp_a = −s w_a n`, `Δp_b = +s w_b n` with `s = k' C / (w_a + w_b)`.
    ///
    /// PBD evaluates this as `Δp_a = −n (C g_a)` with the shares
    /// `g_a = k' (w_a / (w_a + w_b))`, `g_b = k' (w_b / (w_a + w_b))`: they
    /// depend only on the masses, not on the positions the previous
    /// constraint just wrote, so the CPU computes them while it waits for
    /// the square root. The dependent chain is then
    /// `sqrt → C → C g → n (C g) → p`, one division shorter than
    /// `s = k' C / Σw`. Each share is at most `k'` (since `w_a ≤ w_a + w_b`),
    /// so it is finite for any masses and needs no guard.
    ///
    /// `inline(always)`: this is the body of the solver's hottest loop, and
    /// a call per constraint costs about a tenth of the projection.
    #[inline(always)]
    pub(crate) fn project(&mut self, p: &mut [Vec3<R>], w: &[R], ctx: &SolveCtx<R>) -> Outcome {
        let (a, b) = (self.a as usize, self.b as usize);
        // Indices were validated at insertion, but that invariant is not
        // visible here: this check makes a stale index a skipped
        // (degenerate) constraint instead of a panic path, at the cost of the
        // two compares a bounds check costs; the out-of-line cold return
        // keeps the loop's layout as it was. The caller passes `p` and `w`
        // cut to one length, so the indexing below is provably in range
        // (panic-never proof) and `p.len() == w.len()` folds away.
        let n = w.len();
        if a >= n || b >= n || p.len() != n {
            return stale_index();
        }
        let (wa, wb) = (w[a], w[b]);
        let wsum = wa + wb;
        if wsum == R::ZERO {
            return Outcome::Done;
        }
        let d = p[a] - p[b];
        // The cloth's and the chain's hot loop: the plain length (f32).
        let len = d.length_fast();
        let c = len - self.rest;
        let active = match self.kind {
            DistanceKind::Equal => true,
            DistanceKind::MaxLength => c > R::ZERO,
            DistanceKind::MinLength => c < R::ZERO,
        };
        if !active {
            return Outcome::Done;
        }
        if len <= degenerate_length::<R>() {
            // Coincident particles: no direction to push along. A zero-length
            // constraint that is (within the tolerance) satisfied has nothing
            // to correct, so it is not counted as degenerate.
            return if c.abs() <= degenerate_length::<R>() { Outcome::Done } else { Outcome::Degenerate };
        }
        let n = d * len.recip();
        let (ca, cb) = match self.solve.model {
            Stiffness::Pbd(_) => {
                let k = self.solve.k_pass;
                let ga = k * (wa / wsum);
                (c * ga, c * (k - ga))
            }
            #[cfg(feature = "xpbd")]
            Stiffness::Compliance(_) => {
                let Some(s) = self.solve.multiplier(c, wsum, ctx.inv_h2) else {
                    return Outcome::Degenerate;
                };
                (s * wa, s * wb)
            }
        };
        let _ = ctx; // only XPBD needs h
        p[a] -= n * ca;
        p[b] += n * cb;
        Outcome::Done
    }

    /// Bytes [`Distance::write_state`] writes (keep in sync with it).
    pub(crate) const STATE_BYTES: usize = 9 + R::BYTES + Solve::<R>::STATE_BYTES;
    /// Reads what [`Distance::write_state`] wrote, with the checks of
    /// [`Distance::new`] (two particles, a finite rest length `≥ 0`).
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        ctx: &mut ReadCtx<R>,
    ) -> core::result::Result<Self, RestoreError> {
        let (a, b, rest) = (r.get_u32()?, r.get_u32()?, r.get_real()?);
        let kind = match r.get_u8()? {
            0 => DistanceKind::Equal,
            1 => DistanceKind::MaxLength,
            2 => DistanceKind::MinLength,
            _ => return Err(RestoreError::InvalidTag),
        };
        let solve = Solve::read_state(r, ctx)?;
        if a == b {
            return Err(RestoreError::Invalid(Error::DuplicateParticle));
        }
        if rest < R::ZERO {
            return Err(RestoreError::Invalid(Error::InvalidSize));
        }
        Ok(Self { a, b, rest, kind, solve })
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        s.put_u32(self.a);
        s.put_u32(self.b);
        s.put_real(self.rest);
        s.put_u8(self.kind as u8);
        self.solve.write_state(s);
    }
}

/// The outcome of a projection whose particle index is not a slot of the
/// arrays (unreachable through the API; see `Distance::project`).
#[cold]
#[inline(never)]
fn stale_index() -> Outcome {
    Outcome::Degenerate
}
