//! The two corrections every rigid joint and contact is built from
//! [RIGID §3.3] (PHYSICS.md §6).
//!
//! A positional correction moves attachment points `r₁`, `r₂` (world-frame
//! offsets from the centres of mass) along `n` by a constraint value `c`; an
//! angular correction rotates the bodies about `n` by `c` radians. Body `None`
//! stands for the static world (infinite mass).
//!
//! Body slots are validated when a joint or contact is made; here a slot
//! that does not exist reads as infinite mass and is not moved (`get`, no
//! bounds-check panic path: panic-never/README.md).

use super::Bodies;
use crate::constraint::Solve;
use crate::math::{Quat, Vec3};
use crate::real::Real;

/// One side of a correction: a body slot, or the static world.
pub(crate) type Side = Option<usize>;

/// Generalised inverse mass of a point correction along `n` at offset `r`:
/// `w = 1/m + (r × n)ᵀ I⁻¹ (r × n)`.
#[inline]
pub(crate) fn positional_weight<R: Real, const B: usize>(b: &Bodies<R, B>, side: Side, r: Vec3<R>, n: Vec3<R>) -> R {
    match side {
        None => R::ZERO,
        Some(i) => b.inv_mass_of(i) + b.inv_inertia_quadratic(i, r.cross(n)),
    }
}

/// Generalised inverse mass of a rotation about `n`: `w = nᵀ I⁻¹ n`.
#[inline]
pub(crate) fn angular_weight<R: Real, const B: usize>(b: &Bodies<R, B>, side: Side, n: Vec3<R>) -> R {
    match side {
        None => R::ZERO,
        Some(i) => b.inv_inertia_quadratic(i, n),
    }
}

/// `x / 2`, rounded symmetrically about zero: `−half(x) = half(−x)`.
///
/// A fixed-point `× ½` rounds its ties toward +∞ (src/fixed/mod.rs), and
/// every odd raw value is a tie, so `½ · (−1 lsb)` is 0 while `½ · (+1 lsb)`
/// is +1 lsb. A resting box's corrections are a few lsb of rotation per
/// substep (Q16 at 60 Hz × 16), and that bias alone spun a 10-box stack
/// about the vertical by 85° in 10 s (measured, tests/contacts.rs). Halving
/// the magnitude and restoring the sign rounds ties away from zero in both
/// directions, so no direction of turning is preferred. In f32 `× ½` is
/// exact and this is the plain product, bit for bit.
#[inline]
fn half<R: Real>(x: R) -> R {
    if x < R::ZERO {
        -((-x) * R::HALF)
    } else {
        x * R::HALF
    }
}

/// `q += ½ [a, 0] ⊗ q`, normalised: the first-order rotation by the vector `a`.
#[inline]
fn rotate_by<R: Real>(q: Quat<R>, a: Vec3<R>) -> Quat<R> {
    let dq = Quat::from_xyzw(a.x, a.y, a.z, R::ZERO) * q;
    (q + Quat::from_xyzw(half(dq.x), half(dq.y), half(dq.z), half(dq.w))).normalize()
}

/// Applies the impulse `p` at offsets `r₁` (body 1, `+p`) and `r₂` (body 2,
/// `−p`): `x₁ += p/m₁`, `q₁ += ½[I₁⁻¹(r₁ × p), 0] q₁`, and the opposite on 2.
#[inline]
pub(crate) fn apply_positional_impulse<R: Real, const B: usize>(
    b: &mut Bodies<R, B>,
    s1: Side,
    s2: Side,
    r1: Vec3<R>,
    r2: Vec3<R>,
    p: Vec3<R>,
) {
    if let Some(i) = s1 {
        let a = b.inv_inertia_mul(i, r1.cross(p));
        let w = b.inv_mass_of(i);
        if let (Some(x), Some(q)) = (b.x.get_mut(i), b.q.get_mut(i)) {
            *x += p * w;
            *q = rotate_by(*q, a);
        }
    }
    if let Some(j) = s2 {
        let a = b.inv_inertia_mul(j, r2.cross(p));
        let w = b.inv_mass_of(j);
        if let (Some(x), Some(q)) = (b.x.get_mut(j), b.q.get_mut(j)) {
            *x -= p * w;
            *q = rotate_by(*q, -a);
        }
    }
}

/// Reduces the constraint value `c ≥ 0` along the unit direction `n`,
/// where `n c` is the vector from attachment point 2 to attachment point 1
/// (`c = |p₁ − p₂|` for a point joint). Returns the applied multiplier
/// `Δλ` (so contacts can accumulate the normal force), or `None` if both
/// sides are static or the weights are degenerate.
///
/// `Δλ = −k'c / (w₁ + w₂)` (PBD) or `(−c − α̃λ)/(w₁ + w₂ + α̃)` (XPBD);
/// impulse `p = Δλ n`, applied `+p` to body 1 and `−p` to body 2.
pub(crate) fn positional<R: Real, const B: usize>(
    b: &mut Bodies<R, B>,
    solve: &mut Solve<R>,
    inv_h2: R,
    s1: Side,
    s2: Side,
    r1: Vec3<R>,
    r2: Vec3<R>,
    n: Vec3<R>,
    c: R,
) -> Option<R> {
    let w = positional_weight(b, s1, r1, n) + positional_weight(b, s2, r2, n);
    let s = solve.multiplier(c, w, inv_h2)?;
    let dl = -s;
    apply_positional_impulse(b, s1, s2, r1, r2, n * dl);
    Some(dl)
}

/// Reduces by `c` radians the rotation of body 1 relative to body 2 about the
/// unit axis `n` (body 1 turns about `−n`, body 2 about `+n`, weighted):
/// `w = nᵀI₁⁻¹n + nᵀI₂⁻¹n`, `p = Δλ n`, `q₁ += ½[I₁⁻¹p, 0]q₁`,
/// `q₂ −= ½[I₂⁻¹p, 0]q₂`.
pub(crate) fn angular<R: Real, const B: usize>(
    b: &mut Bodies<R, B>,
    solve: &mut Solve<R>,
    inv_h2: R,
    s1: Side,
    s2: Side,
    n: Vec3<R>,
    c: R,
) -> Option<R> {
    let w = angular_weight(b, s1, n) + angular_weight(b, s2, n);
    let s = solve.multiplier(c, w, inv_h2)?;
    let p = n * -s;
    if let Some(i) = s1 {
        let a = b.inv_inertia_mul(i, p);
        if let Some(q) = b.q.get_mut(i) {
            *q = rotate_by(*q, a);
        }
    }
    if let Some(j) = s2 {
        let a = b.inv_inertia_mul(j, p);
        if let Some(q) = b.q.get_mut(j) {
            *q = rotate_by(*q, -a);
        }
    }
    Some(-s)
}

/// Applies the velocity impulse `p` at offsets `r₁` (`+p`) and `r₂` (`−p`):
/// `v₁ += p/m₁`, `ω₁ += I₁⁻¹(r₁ × p)`, and the opposite on body 2.
pub(crate) fn velocity_impulse<R: Real, const B: usize>(
    b: &mut Bodies<R, B>,
    s1: Side,
    s2: Side,
    r1: Vec3<R>,
    r2: Vec3<R>,
    p: Vec3<R>,
) {
    if let Some(i) = s1 {
        let dw = b.inv_inertia_mul(i, r1.cross(p));
        let w = b.inv_mass_of(i);
        if let (Some(v), Some(omega)) = (b.v.get_mut(i), b.omega.get_mut(i)) {
            *v += p * w;
            *omega += dw;
        }
    }
    if let Some(j) = s2 {
        let dw = b.inv_inertia_mul(j, r2.cross(p));
        let w = b.inv_mass_of(j);
        if let (Some(v), Some(omega)) = (b.v.get_mut(j), b.omega.get_mut(j)) {
            *v -= p * w;
            *omega -= dw;
        }
    }
}

/// Applies the angular velocity impulse `l`: `ω₁ += I₁⁻¹ l`, `ω₂ −= I₂⁻¹ l`.
pub(crate) fn angular_velocity_impulse<R: Real, const B: usize>(b: &mut Bodies<R, B>, s1: Side, s2: Side, l: Vec3<R>) {
    if let Some(i) = s1 {
        let dw = b.inv_inertia_mul(i, l);
        if let Some(omega) = b.omega.get_mut(i) {
            *omega += dw;
        }
    }
    if let Some(j) = s2 {
        let dw = b.inv_inertia_mul(j, l);
        if let Some(omega) = b.omega.get_mut(j) {
            *omega -= dw;
        }
    }
}
