//! Isometric bending [Bergou, Wardetzky, Harmon, Zorin, Grinspun 2006,
//! "A Quadratic Bending Model for Inextensible Surfaces"].
//!
//! Two triangles `(x0, x1, x2)` and `(x1, x0, x3)` share the edge `x0–x1`.
//! For a nearly inextensible surface the discrete mean-curvature vector
//! across the edge is linear in the positions, `u = Σᵢ Kᵢ xᵢ`, with
//! cotangent weights fixed at rest:
//! `K = (c₀₃ + c₀₄, c₀₁ + c₀₂, −c₀₁ − c₀₃, −c₀₂ − c₀₄)`, where `c_jk` is the
//! cotangent of the angle between edges `e_j`, `e_k` of the rest shape
//! (`e₀ = x1 − x0`, `e₁ = x2 − x0`, `e₂ = x3 − x0`, `e₃ = x2 − x1`,
//! `e₄ = x3 − x1`; `c₀₃`, `c₀₄` are measured from `−e₀`, i.e. the interior
//! angles at `x1`). `ΣKᵢ = 0`, and `u = 0` exactly when the two triangles are
//! coplanar. Bergou's energy is `E ∝ |u|²`; we project the constraint
//! `C = |u| = 0`, whose gradient `∇ᵢC = Kᵢ u/|u|` makes the PBD correction
//! linear: `Δxᵢ = −k' wᵢ Kᵢ u / Σⱼ wⱼ Kⱼ²`.
//!
//! Why this model and not the dihedral angle of [PBD07, appendix]: it needs
//! no `acos` or square root in the projection (cheap, and exact in fixed
//! point), and it conserves momentum exactly (`ΣKᵢ = 0`). Its rest shape is
//! **flat**: a flat cloth stays flat and a bent one returns to flat. Surfaces
//! with a curved rest shape want a dihedral model (not provided).

use super::{Outcome, ReadCtx, Solve, SolveCtx, Stiffness};
use crate::constants::degenerate_length;
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// Resists bending across the edge shared by two triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bending<R> {
    /// Particle slots: the shared edge `x0, x1`, then the opposite vertices `x2, x3`.
    pub(crate) idx: [u32; 4],
    /// Cotangent weights `Kᵢ` of the rest shape.
    pub(crate) k: [R; 4],
    pub(crate) solve: Solve<R>,
}

/// Cotangent of the angle between `a` and `b`, or `None` if they are
/// (nearly) parallel (a zero-area triangle).
fn cot<R: Real>(a: Vec3<R>, b: Vec3<R>) -> Option<R> {
    let s = a.cross(b).length();
    let scale = a.length() * b.length();
    if s <= degenerate_length::<R>() * scale || scale <= R::ZERO {
        return None;
    }
    Some(a.dot(b) / s)
}

impl<R: Real> Bending<R> {
    /// From the slots and rest positions of the edge `(x0, x1)` and the two
    /// opposite vertices `x2`, `x3`.
    pub(crate) fn new(idx: [u32; 4], rest: [Vec3<R>; 4], stiffness: Stiffness<R>, passes: u32) -> Result<Self> {
        for i in 0..4 {
            for j in i + 1..4 {
                if idx[i] == idx[j] {
                    return Err(Error::DuplicateParticle);
                }
            }
        }
        let [x0, x1, x2, x3] = rest;
        let e0 = x1 - x0;
        if e0.length() <= degenerate_length::<R>() {
            return Err(Error::DegenerateRestShape);
        }
        let (e1, e2, e3, e4) = (x2 - x0, x3 - x0, x2 - x1, x3 - x1);
        let c01 = cot(e0, e1).ok_or(Error::DegenerateRestShape)?;
        let c02 = cot(e0, e2).ok_or(Error::DegenerateRestShape)?;
        let c03 = cot(-e0, e3).ok_or(Error::DegenerateRestShape)?;
        let c04 = cot(-e0, e4).ok_or(Error::DegenerateRestShape)?;
        let k = [c03 + c04, c01 + c02, -c01 - c03, -c02 - c04];
        if !k.iter().all(|v| v.is_finite()) {
            return Err(Error::DegenerateRestShape);
        }
        Ok(Self { idx, k, solve: Solve::new(stiffness, passes)? })
    }

    /// The curvature vector `u = Σ Kᵢ xᵢ` (zero when flat), m.
    /// A stale index (not a slot of `p`) counts as no contribution; the
    /// projection checks the indices itself.
    #[inline]
    pub(crate) fn curvature(&self, p: &[Vec3<R>]) -> Vec3<R> {
        let mut u = Vec3::ZERO;
        for (&j, &k) in self.idx.iter().zip(&self.k) {
            if let Some(&pj) = p.get(j as usize) {
                u += pj * k;
            }
        }
        u
    }

    #[inline]
    pub(crate) fn project(&mut self, p: &mut [Vec3<R>], w: &[R], ctx: &SolveCtx<R>) -> Outcome {
        // Indices validated at insertion; re-checked here with `get` (a
        // stale index is a skipped constraint) so that nothing below indexes
        // `p` or `w` with a run-time index (no panic path at any opt-level).
        let idx = self.idx.map(|j| j as usize);
        let (Some(&w0), Some(&w1), Some(&w2), Some(&w3)) = (w.get(idx[0]), w.get(idx[1]), w.get(idx[2]), w.get(idx[3]))
        else {
            return Outcome::Degenerate;
        };
        if idx.iter().any(|&j| j >= p.len()) {
            return Outcome::Degenerate;
        }
        let ws = [w0, w1, w2, w3];
        let u = self.curvature(p);
        // The cloth's hot loop: the plain length (f32; see `length3_fast`).
        let len = u.length_fast();
        if len <= degenerate_length::<R>() {
            return Outcome::Done; // flat: nothing to correct
        }
        let mut denom = R::ZERO;
        for (&wj, &k) in ws.iter().zip(&self.k) {
            denom += wj * k * k;
        }
        if denom == R::ZERO {
            return Outcome::Done;
        }
        let Some(s) = self.solve.multiplier(len, denom, ctx.inv_h2) else {
            return Outcome::Degenerate;
        };
        let n = u * len.recip();
        for ((&j, &k), &wj) in idx.iter().zip(&self.k).zip(&ws) {
            if let Some(pj) = p.get_mut(j) {
                *pj -= n * (s * wj * k);
            }
        }
        Outcome::Done
    }

    /// Bytes [`Bending::write_state`] writes (keep in sync with it).
    pub(crate) const STATE_BYTES: usize = 16 + 4 * R::BYTES + Solve::<R>::STATE_BYTES;
    /// Reads what [`Bending::write_state`] wrote. The rest shape is not
    /// stored, only its weights `Kᵢ`, so the check is: four distinct
    /// particles and finite weights.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        ctx: &mut ReadCtx<R>,
    ) -> core::result::Result<Self, RestoreError> {
        let idx = [r.get_u32()?, r.get_u32()?, r.get_u32()?, r.get_u32()?];
        let k = [r.get_real()?, r.get_real()?, r.get_real()?, r.get_real()?];
        let solve = Solve::read_state(r, ctx)?;
        super::no_duplicates(&idx)?;
        Ok(Self { idx, k, solve })
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        for i in 0..4 {
            s.put_u32(self.idx[i]);
        }
        for i in 0..4 {
            s.put_real(self.k[i]);
        }
        self.solve.write_state(s);
    }
}
