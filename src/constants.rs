//! Tolerances and limits, each with a note on its size and why.
//!
//! They are functions of the scalar rather than `const`s because constants
//! are built through [`Real`] (so the fixed-point scalar rounds them itself).

use crate::real::Real;

/// Squared length below which a gradient counts as degenerate (1e-12 m² for
/// f32; one LSB for fixed point). A constraint whose gradient is shorter is
/// skipped and counted in [`crate::StepStats::degenerate_skipped`] instead of
/// dividing by ~0. `1 µm` is far below any sensible particle spacing.
#[inline]
pub fn degenerate_length<R: Real>() -> R {
    // 1e-6 m, or the smallest representable step, whichever is larger.
    R::from_ratio(1, 1_000_000).max(R::EPSILON)
}

/// Denominators (Σ wᵢ|∇ᵢC|²) at or below this skip the correction (and
/// count as degenerate). It is [`Real::TINY`], not epsilon: a 10⁶ kg particle
/// has `w = 10⁻⁶` and a 1 cm tetrahedron has `|∇V|² ≈ 10⁻¹⁰`, both legitimate.
/// Corrections that still come out non-finite are skipped as well.
#[inline]
pub fn min_denominator<R: Real>() -> R {
    R::TINY
}

/// Largest number of substeps per step accepted by the config (the cost is
/// linear in it; 64 already reaches sub-millisecond substeps at 60 Hz).
pub const MAX_SUBSTEPS: u32 = 64;
/// Largest number of solver iterations per substep accepted by the config.
pub const MAX_ITERATIONS: u32 = 64;
/// Number of rigid-mode damping groups (particles carry a group id `0..=16`,
/// `0` meaning no group).
pub const DAMPING_GROUPS: usize = 16;
