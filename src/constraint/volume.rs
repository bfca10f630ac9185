//! Tetrahedral volume constraint `C = V − V₀` for soft bodies [PBD07 §4,
//! Bender's library], with `V = (x1 − x0) × (x2 − x0) · (x3 − x0) / 6`.
//!
//! Gradients: `∇₁ = (x2 − x0) × (x3 − x0)/6`, `∇₂ = (x3 − x0) × (x1 − x0)/6`,
//! `∇₃ = (x1 − x0) × (x2 − x0)/6`, `∇₀ = −(∇₁ + ∇₂ + ∇₃)`. The signed volume
//! keeps an inverted tetrahedron's gradient pointing back to the rest sign.
//!
//! ## Scaled arithmetic (why, and why f32 does not notice)
//! Volumes and gradients are cubes and squares of the edge: a 10 cm
//! tetrahedron has `|∇V|² ≈ 3·10⁻⁶ m⁴`, which is 0.2 lsb in Q16.16, and
//! `V ≈ 1.7·10⁻⁴ m³` is 11 lsb. Computed directly, `Σ wᵢ|∇ᵢV|²` rounded to
//! 0–3 lsb and the correction `c / Σ wᵢ|∇ᵢV|²` came out several times too
//! large, so the Q16 soft block gained energy and blew up at frame 22.
//! The projection is invariant under scaling lengths by `σ` and inverse
//! masses by `μ`: with `d' = σ d`, `C' = σ³ C`, `∇' = σ² ∇`, `w' = μ w`,
//! `s' = k C'/Σ w'|∇'|² = s/(σ μ)` and `∇'(s' w') = σ ∇(s w)`. So the edges
//! `xₖ − x₀` are multiplied by a power of two `σ` that brings their largest
//! component into `[1, 2)`, the inverse masses by a power of two `μ` that
//! brings the largest into `[1, 2)`, and the correction is multiplied by
//! `1/σ` at the end. In fixed point every intermediate is then `O(1)`:
//! full resolution and no saturation for any tetrahedron size the scalar
//! can hold. In binary floating point a multiplication by a power of two
//! is exact (no intermediate here is near the subnormal or overflow range),
//! so f32 computes the very same bits as the unscaled formula, only with
//! shifted exponents. `σ, μ ∈ [2⁻¹⁴, 2¹⁴]` (representable in Q16.16). The
//! XPBD model keeps `σ = μ = 1` (its accumulated `λ` and `α/h²` are in
//! unscaled units). The rest volume is computed the same way.
//!
//! ## The stored rest volume
//! A fixed-point rest volume in m³ would be as coarse as the positions are
//! fine: 11 lsb for a 10 cm corner tetrahedron in Q16.16, so every one of the
//! soft block's tetrahedra came out 0.7 % larger than its edges allow, the
//! volume and edge constraints fought every substep and the block gained
//! internal energy in free fall (measured). So fixed point stores it in
//! units of `(⅛ m)³` (`V · 2⁹`; 5592 lsb for that tetrahedron, ±10⁻⁴), and
//! floats in m³ (`2⁰`, the bits f32 always stored). In Q16.16 that allows
//! `|V| ∈ [2⁻²⁵, 64) m³` (edges of about 6 mm to 7 m) with a resolution of
//! 2⁻²⁵ m³: 10⁻⁴ of a 10 cm tetrahedron, 1.4 % of a 2 cm one (measured in
//! `tests/fixed_constraints.rs`); [`Volume::new`] refuses a rest shape
//! outside it ([`Error::DegenerateRestShape`] below, [`Error::InvalidSize`]
//! above: it would saturate). [`Volume::rest_volume`] converts to m³.

use super::{Outcome, ReadCtx, Solve, SolveCtx, Stiffness};
use crate::constants::min_denominator;
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::{Real, ScalarKind};
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// Keeps the signed volume of a tetrahedron at its rest value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume<R> {
    pub(crate) idx: [u32; 4],
    pub(crate) rest: R,
    pub(crate) solve: Solve<R>,
}

/// A power of two `σ ∈ [2⁻¹⁴, 2¹⁴]` and `1/σ` with `m σ ∈ [1, 2)` when that
/// range allows (`m ≥ 0`; `m = 0` gives `σ = 2¹⁴`). Exact in every scalar.
#[inline]
fn pow2_scale<R: Real>(m: R) -> (R, R) {
    let (mut v, mut p, mut ip) = (m, R::ONE, R::ONE);
    for _ in 0..14 {
        if v >= R::ONE {
            break;
        }
        v *= R::TWO;
        p *= R::TWO;
        ip *= R::HALF;
    }
    for _ in 0..14 {
        if v < R::TWO {
            break;
        }
        v *= R::HALF;
        p *= R::HALF;
        ip *= R::TWO;
    }
    (p, ip)
}

/// `(2^E, 2^−E)` with `E` the rest-volume unit's length exponent: the
/// stored rest volume is `V · 2^(3E)` (module docs): `E = 3` for fixed
/// point, `0` for floats.
#[inline]
fn rest_unit<R: Real>() -> (R, R) {
    match R::KIND {
        ScalarKind::Q16_16 | ScalarKind::Q32_32 => (R::from_int(8), R::from_ratio(1, 8)),
        ScalarKind::F32 => (R::ONE, R::ONE),
    }
}

/// The three edges `xₖ − x₀` scaled by `σ` (see the module docs), `σ` and
/// `1/σ`.
#[inline]
fn scaled_edges<R: Real>(x: &[Vec3<R>; 4]) -> ([Vec3<R>; 3], R, R) {
    let e = [x[1] - x[0], x[2] - x[0], x[3] - x[0]];
    let mut m = R::ZERO;
    for d in &e {
        m = m.max(d.x.abs()).max(d.y.abs()).max(d.z.abs());
    }
    let (p, ip) = pow2_scale(m);
    ([e[0] * p, e[1] * p, e[2] * p], p, ip)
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
        // `six / 6` in scaled units, then times `(2^E/σ)³` one factor at a
        // time: exact in f32 (`E = 0`: the bits of `six / 6` in m³); exact in
        // fixed point too unless the tetrahedron is over 1/4 m, and then each
        // rounding is below 1 lsb of the stored unit.
        let (d, _, ip) = scaled_edges(&rest);
        let t = ip * rest_unit::<R>().0;
        let v = d[0].cross(d[1]).dot(d[2]) / R::from_int(6) * t * t * t;
        // NaN-proof: edges beyond what the scalar represents (corners near
        // ±f32::MAX: `x₁ − x₀` overflows, the cross product is ∞ − ∞) give a
        // non-finite volume, which is too large, not degenerate (so `v` is
        // finite, not NaN, in the degenerate check below).
        if !v.is_finite() || v.abs() >= R::MAX {
            return Err(Error::InvalidSize);
        }
        if v.abs() <= min_denominator::<R>() {
            return Err(Error::DegenerateRestShape);
        }
        Ok(Self { idx, rest: v, solve: Solve::new(stiffness, passes)? })
    }
    /// The rest volume, m³ (signed: positive when `x3` is on the side of
    /// `(x1 − x0) × (x2 − x0)`).
    #[must_use]
    pub fn rest_volume(&self) -> R {
        // `rest / 2^(3E)` (exact in f32; in fixed point rounded to 1 lsb of
        // m³, coarser than what the solver uses).
        let u = rest_unit::<R>().1;
        self.rest * u * u * u
    }

    #[inline]
    pub(crate) fn project(&mut self, p: &mut [Vec3<R>], w: &[R], ctx: &SolveCtx<R>) -> Outcome {
        // Indices validated at insertion; re-checked here with `get` (a
        // stale index is a skipped constraint) so that nothing below indexes
        // `p` or `w` with a run-time index (no panic path at any opt-level).
        let i = self.idx.map(|j| j as usize);
        let (Some(&x0), Some(&x1), Some(&x2), Some(&x3)) = (p.get(i[0]), p.get(i[1]), p.get(i[2]), p.get(i[3])) else {
            return Outcome::Degenerate;
        };
        let (Some(&w0), Some(&w1), Some(&w2), Some(&w3)) = (w.get(i[0]), w.get(i[1]), w.get(i[2]), w.get(i[3])) else {
            return Outcome::Degenerate;
        };
        let x = [x0, x1, x2, x3];
        let wi = [w0, w1, w2, w3];
        let mut w_sum = R::ZERO;
        let mut w_max = R::ZERO;
        for &wk in &wi {
            w_sum += wk;
            w_max = w_max.max(wk);
        }
        if w_sum == R::ZERO {
            return Outcome::Done; // all four immovable: nothing the solver may do
        }
        // Edges scaled by σ and inverse masses by μ (module docs); XPBD keeps
        // σ = μ = 1 because its λ and α/h² are in unscaled units.
        let ((d, sigma, ip), mu) = if matches!(self.solve.model, Stiffness::Pbd(_)) {
            (scaled_edges(&x), pow2_scale(w_max).0)
        } else {
            (([x[1] - x[0], x[2] - x[0], x[3] - x[0]], R::ONE, R::ONE), R::ONE)
        };
        let sixth = R::from_ratio(1, 6);
        // The rest volume in scaled units: `rest · (σ/2^E)³`, one factor at
        // a time (exact, or saturating only for a tetrahedron collapsed far
        // below its rest size, where a smaller push is the safe side).
        let u = sigma * rest_unit::<R>().1;
        let c = d[0].cross(d[1]).dot(d[2]) * sixth - self.rest * u * u * u;
        let g1 = d[1].cross(d[2]) * sixth;
        let g2 = d[2].cross(d[0]) * sixth;
        let g3 = d[0].cross(d[1]) * sixth;
        let g0 = -(g1 + g2 + g3);
        let g = [g0, g1, g2, g3];
        let ws = [w0 * mu, w1 * mu, w2 * mu, w3 * mu];
        let mut denom = R::ZERO;
        for (&wk, gk) in ws.iter().zip(&g) {
            denom += wk * gk.length_squared();
        }
        // A tetrahedron collapsed to a point or a line has ∇V = 0 at every
        // corner (denom ~ 0): there is no direction to restore the volume
        // along, so `multiplier` refuses and the correction is counted as
        // degenerate (it was silently skipped before).
        let Some(s) = self.solve.multiplier(c, denom, ctx.inv_h2) else {
            return Outcome::Degenerate;
        };
        // `1/σ` goes on the gradient, not on the product: in fixed point a
        // shift by e bits rounds a tie (1 case in 2^e) toward +∞, and ~20
        // corrections per particle and substep made that a −0.6 lsb drift
        // of every particle per substep (the block fell 11 % faster than g,
        // measured). A tie in `g·(1/σ)` only scales one gradient by
        // 1 ± 2⁻¹⁷; the product with `s·w` then rounds without bias.
        for ((&j, &gk), &wk) in i.iter().zip(&g).zip(&ws) {
            if let Some(pj) = p.get_mut(j) {
                *pj -= (gk * ip) * (s * wk);
            }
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
