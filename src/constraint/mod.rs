//! Constraint kinds, one file each, and the dispatch over them.
//!
//! Every kind has the same shape (after Box2D's joints): a plain data struct,
//! a constructor `new(...)` that validates, and `project(...)`, which moves
//! predicted positions once. [`Constraint`] is the enum the world stores; one
//! `match` dispatches, no trait objects.
//!
//! Solve order: the world projects constraints in slot order (see
//! [`crate::handle`]), then contacts in the order they were generated.

pub mod attachment;
pub mod bending;
pub mod distance;
pub mod volume;

pub use attachment::Attachment;
pub use bending::Bending;
pub use distance::{Distance, DistanceKind};
pub use volume::Volume;

use crate::constants::min_denominator;
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::{per_pass_stiffness, Real};
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};
use core::cmp::Ordering;

/// How stiff a constraint is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stiffness<R> {
    /// PBD stiffness `k ∈ [0, 1]`: the fraction of the error removed per
    /// *step*. The solver applies `k' = 1 − (1 − k)^(1/n)` per pass, with
    /// `n = substeps × iterations`, so the result does not depend on `n`
    /// [PBD07 §3.3]. `1` is rigid.
    Pbd(R),
    /// XPBD compliance `α ≥ 0` (inverse stiffness, in units of the
    /// constraint per newton: m/N for distances) [XPBD]; `0` is rigid.
    /// Only with the `xpbd` feature.
    #[cfg(feature = "xpbd")]
    Compliance(R),
}

impl<R: Real> Stiffness<R> {
    /// Rigid PBD (`k = 1`).
    pub const RIGID: Self = Stiffness::Pbd(R::ONE);

    pub(crate) fn validate(&self) -> Result<()> {
        match *self {
            Stiffness::Pbd(k) => {
                if !k.is_finite() {
                    Err(Error::NonFinite)
                } else if k < R::ZERO || k > R::ONE {
                    Err(Error::InvalidStiffness)
                } else {
                    Ok(())
                }
            }
            #[cfg(feature = "xpbd")]
            Stiffness::Compliance(a) => {
                if !a.is_finite() {
                    Err(Error::NonFinite)
                } else if a < R::ZERO {
                    Err(Error::InvalidStiffness)
                } else {
                    Ok(())
                }
            }
        }
    }
}

/// The solver-side stiffness state shared by every constraint kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Solve<R> {
    /// What the user asked for.
    pub(crate) model: Stiffness<R>,
    /// Per-pass PBD stiffness `k'` for the world's current pass count.
    pub(crate) k_pass: R,
    /// XPBD Lagrange multiplier, reset to 0 at every substep.
    #[cfg(feature = "xpbd")]
    pub(crate) lambda: R,
}

impl<R: Real> Solve<R> {
    pub(crate) fn new(model: Stiffness<R>, passes: u32) -> Result<Self> {
        model.validate()?;
        let mut s = Self {
            model,
            k_pass: R::ONE,
            #[cfg(feature = "xpbd")]
            lambda: R::ZERO,
        };
        s.refresh(passes);
        Ok(s)
    }
    /// Rigid PBD (`k = k' = 1`), for contacts.
    pub(crate) const fn rigid() -> Self {
        Self {
            model: Stiffness::Pbd(R::ONE),
            k_pass: R::ONE,
            #[cfg(feature = "xpbd")]
            lambda: R::ZERO,
        }
    }
    /// Recomputes `k'` for `passes` projection passes per step.
    pub(crate) fn refresh(&mut self, passes: u32) {
        self.k_pass = match self.model {
            Stiffness::Pbd(k) => per_pass_stiffness(k, passes),
            #[cfg(feature = "xpbd")]
            Stiffness::Compliance(_) => R::ONE,
        };
    }
    /// The scalar `s` of one projection, `Δxᵢ = −s wᵢ ∇ᵢC`, for a constraint
    /// value `c` and `denom = Σ wⱼ |∇ⱼC|²`; `None` when `denom` is ~0.
    ///
    /// PBD: `s = k' c / denom`. XPBD: `Δλ = (−c − α̃λ)/(denom + α̃)`,
    /// `λ += Δλ`, `s = −Δλ` with `α̃ = α / h²`.
    #[inline]
    pub(crate) fn multiplier(&mut self, c: R, denom: R, inv_h2: R) -> Option<R> {
        let (num, den) = self.multiplier_parts(c, denom, inv_h2)?;
        let s = num / den;
        s.is_finite().then_some(s)
    }
    /// [`Solve::multiplier`] as the quotient `s = num / den`, unevaluated, so
    /// that a rigid body's correction `s · I⁻¹(r × n)` can be formed as
    /// `(I⁻¹(r × n) / den) · num`: with a large generalised inverse mass
    /// (`den` = 209 for the thin bar of `cloth_bar`) `s` itself is far below
    /// Q16.16's resolution (a 50 µm gap gives `s` = 0.015 lsb, rounded to 0)
    /// while the rotation it stands for is 6 lsb of a quaternion. XPBD:
    /// `num = c + α̃λ`, `den = denom + α̃`, and `λ += Δλ = −num/den`.
    #[inline]
    pub(crate) fn multiplier_parts(&mut self, c: R, denom: R, _inv_h2: R) -> Option<(R, R)> {
        match self.model {
            Stiffness::Pbd(_) => {
                // Not `denom <= min`: a NaN denominator (∞ · 0 in a weight)
                // compares as neither, and must be rejected too.
                if denom.partial_cmp(&min_denominator::<R>()) != Some(Ordering::Greater) {
                    return None;
                }
                let num = self.k_pass * c;
                num.is_finite().then_some((num, denom))
            }
            #[cfg(feature = "xpbd")]
            Stiffness::Compliance(alpha) => {
                let at = alpha * _inv_h2;
                let d = denom + at;
                if d.partial_cmp(&min_denominator::<R>()) != Some(Ordering::Greater) {
                    return None;
                }
                let num = c + at * self.lambda;
                let dl = -num / d;
                if !dl.is_finite() || !num.is_finite() {
                    return None;
                }
                self.lambda += dl;
                Some((num, d))
            }
        }
    }
    #[cfg_attr(not(feature = "xpbd"), allow(dead_code))]
    pub(crate) fn reset_lambda(&mut self) {
        #[cfg(feature = "xpbd")]
        {
            self.lambda = R::ZERO;
        }
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        match self.model {
            Stiffness::Pbd(k) => {
                s.put_u8(0);
                s.put_real(k);
            }
            #[cfg(feature = "xpbd")]
            Stiffness::Compliance(a) => {
                s.put_u8(1);
                s.put_real(a);
            }
        }
    }
}

/// Restore-time context for constraints: the pass count, and the last
/// stiffness model with its per-pass `k'`. `k'` is derived (recomputed on
/// restore, not stored), and its bisection costs ~500 instructions; whole
/// meshes share one stiffness, so remembering the last one makes restoring
/// a cloth several times faster. `per_pass_stiffness` is a pure function,
/// so the cached value is the same bits as a fresh one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ReadCtx<R> {
    passes: u32,
    last: Option<(Stiffness<R>, R)>,
}

impl<R: Real> ReadCtx<R> {
    pub(crate) fn new(passes: u32) -> Self {
        Self { passes, last: None }
    }
}

impl<R: Real> Solve<R> {
    /// Bytes [`Solve::write_state`] writes (keep in sync with it).
    pub(crate) const STATE_BYTES: usize = 1 + R::BYTES;
    /// Reads what [`Solve::write_state`] wrote; the model is validated and
    /// `k'` recomputed for the pass count (derived data is not stored).
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        ctx: &mut ReadCtx<R>,
    ) -> core::result::Result<Self, RestoreError> {
        let model = match r.get_u8()? {
            0 => Stiffness::Pbd(r.get_real()?),
            #[cfg(feature = "xpbd")]
            1 => Stiffness::Compliance(r.get_real()?),
            _ => return Err(RestoreError::InvalidTag),
        };
        if let Some((m, k_pass)) = ctx.last {
            if m == model {
                return Ok(Self {
                    model,
                    k_pass,
                    #[cfg(feature = "xpbd")]
                    lambda: R::ZERO,
                });
            }
        }
        let s = Self::new(model, ctx.passes).map_err(RestoreError::Invalid)?;
        // Rigid and zero stiffness are cheap (no bisection): keep the
        // cached soft value when a mesh interleaves rigid and soft constraints.
        if s.k_pass != R::ONE && s.k_pass != R::ZERO {
            ctx.last = Some((model, s.k_pass));
        }
        Ok(s)
    }
}

/// What a projection reports back to the step statistics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Applied (or nothing to do).
    Done,
    /// Skipped: the gradient was degenerate (coincident or collapsed particles).
    Degenerate,
}

/// Per-substep values every projection needs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SolveCtx<R> {
    /// `1 / h²` (XPBD's `α̃ = α / h²`).
    pub(crate) inv_h2: R,
}

/// A constraint stored in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Constraint<R> {
    /// See [`Distance`].
    Distance(Distance<R>),
    /// See [`Attachment`].
    Attachment(Attachment<R>),
    /// See [`Bending`].
    Bending(Bending<R>),
    /// See [`Volume`].
    Volume(Volume<R>),
}

impl<R: Real> Constraint<R> {
    /// One projection on the predicted positions `p` with inverse masses `w`.
    #[inline]
    pub(crate) fn project(&mut self, p: &mut [Vec3<R>], w: &[R], ctx: &SolveCtx<R>) -> Outcome {
        match self {
            Constraint::Distance(c) => c.project(p, w, ctx),
            Constraint::Attachment(c) => c.project(p, w, ctx),
            Constraint::Bending(c) => c.project(p, w, ctx),
            Constraint::Volume(c) => c.project(p, w, ctx),
        }
    }
    /// The particle slot indices the constraint reads, and how many.
    #[must_use]
    pub fn particle_indices(&self) -> ([u32; 4], usize) {
        match self {
            Constraint::Distance(c) => ([c.a, c.b, 0, 0], 2),
            Constraint::Attachment(c) => ([c.a, 0, 0, 0], 1),
            Constraint::Bending(c) => (c.idx, 4),
            Constraint::Volume(c) => (c.idx, 4),
        }
    }
    /// The stiffness the constraint was added with.
    #[must_use]
    pub fn stiffness(&self) -> Stiffness<R> {
        match self {
            Constraint::Distance(c) => c.solve.model,
            Constraint::Attachment(c) => c.solve.model,
            Constraint::Bending(c) => c.solve.model,
            Constraint::Volume(c) => c.solve.model,
        }
    }
    pub(crate) fn solve_mut(&mut self) -> &mut Solve<R> {
        match self {
            Constraint::Distance(c) => &mut c.solve,
            Constraint::Attachment(c) => &mut c.solve,
            Constraint::Bending(c) => &mut c.solve,
            Constraint::Volume(c) => &mut c.solve,
        }
    }
    /// The most bytes [`Constraint::write_state`] writes for any kind (keep
    /// in sync with it).
    pub(crate) const MAX_STATE_BYTES: usize = 1 + max(
        max(Distance::<R>::STATE_BYTES, Attachment::<R>::STATE_BYTES),
        max(Bending::<R>::STATE_BYTES, Volume::<R>::STATE_BYTES),
    );
    /// Reads what [`Constraint::write_state`] wrote (tag, then the kind's
    /// fields), validated like the kind's constructor. Particle indices are
    /// checked against the particles by the caller.
    pub(crate) fn read_state(
        r: &mut StateReader<'_>,
        ctx: &mut ReadCtx<R>,
    ) -> core::result::Result<Self, RestoreError> {
        Ok(match r.get_u8()? {
            1 => Constraint::Distance(Distance::read_state(r, ctx)?),
            2 => Constraint::Attachment(Attachment::read_state(r, ctx)?),
            3 => Constraint::Bending(Bending::read_state(r, ctx)?),
            4 => Constraint::Volume(Volume::read_state(r, ctx)?),
            _ => return Err(RestoreError::InvalidTag),
        })
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        match self {
            Constraint::Distance(c) => {
                s.put_u8(1);
                c.write_state(s);
            }
            Constraint::Attachment(c) => {
                s.put_u8(2);
                c.write_state(s);
            }
            Constraint::Bending(c) => {
                s.put_u8(3);
                c.write_state(s);
            }
            Constraint::Volume(c) => {
                s.put_u8(4);
                c.write_state(s);
            }
        }
    }
}

const fn max(a: usize, b: usize) -> usize {
    if a > b {
        a
    } else {
        b
    }
}

/// Snapshot validation: the four particles of a bending or volume constraint are distinct.
fn no_duplicates(idx: &[u32; 4]) -> core::result::Result<(), RestoreError> {
    for i in 0..4 {
        for j in i + 1..4 {
            if idx[i] == idx[j] {
                return Err(RestoreError::Invalid(Error::DuplicateParticle));
            }
        }
    }
    Ok(())
}
