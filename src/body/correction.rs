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
pub(crate) fn positional_weight<R: Real>(b: &Bodies<'_, R>, side: Side, r: Vec3<R>, n: Vec3<R>) -> R {
    match side {
        None => R::ZERO,
        Some(i) => b.inv_mass_of(i) + b.inv_inertia_quadratic(i, r.cross(n)),
    }
}

/// Generalised inverse mass of a rotation about `n`: `w = nᵀ I⁻¹ n`.
#[inline]
pub(crate) fn angular_weight<R: Real>(b: &Bodies<'_, R>, side: Side, n: Vec3<R>) -> R {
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

/// Adds to body `i`'s carry (the scratch lanes, see
/// `Bodies::update_velocities`) what a correction's displacement could not
/// give its position: in fixed point the velocity `dv` below the position
/// lattice, in f32 the displacement lost to the position's rounding.
#[inline]
fn carry<R: Real>(b: &mut Bodies<'_, R>, i: usize, dv: Vec3<R>) {
    // (`carry += dv`, component by component: the same bits.)
    if let (Some(x), Some(y), Some(z)) = (b.lane_a.get_mut(i), b.lane_b.get_mut(i), b.lane_c.get_mut(i)) {
        *x += dv.x;
        *y += dv.y;
        *z += dv.z;
    }
}

/// `x += dx` for body `i`; in f32 the part of `dx` that the rounding of
/// the sum lost, `dx − ((x + dx) − x)`, goes to the body's carry (exact
/// when `|dx| ≤ |x|`, Dekker's Fast2Sum). At 1000 m an f32 position's
/// resolution is 6.1e-5 m, more than most corrections of a substep; the
/// velocity keeps what the position could not take.
#[inline]
pub(crate) fn displace<R: Real>(b: &mut Bodies<'_, R>, i: usize, dx: Vec3<R>) {
    let Some(x) = b.x.get_mut(i) else { return };
    let before = *x;
    *x += dx;
    if !super::sub_lattice::<R>() {
        let lost = dx - (*x - before);
        carry(b, i, lost);
    }
}

/// Applies the impulse `u · num/den` at offsets `r₁` (body 1, `+`) and `r₂`
/// (body 2, `−`): `x₁ += (u/m₁)·num/den`, `q₁ += ½[I₁⁻¹(r₁ × u)·num/den, 0] q₁`,
/// the opposite on 2, dividing each body's response by `den` before multiplying by `num`
/// ([`Solve::multiplier_parts`]): the quotient itself may be below the
/// fixed-point resolution when `den` is large, the responses are not.
#[inline]
pub(crate) fn apply_scaled_impulse<R: Real>(
    b: &mut Bodies<'_, R>,
    s1: Side,
    s2: Side,
    r1: Vec3<R>,
    r2: Vec3<R>,
    u: Vec3<R>,
    num: R,
    den: R,
) {
    // In fixed point the velocity `Δx/h` is also formed from `num/h`, at
    // velocity resolution, so a displacement of 0.01 lsb still counts: its
    // difference from the rounded `Δx/h` goes to the body's `carry_v`.
    let num_v = if super::sub_lattice::<R>() { num * *b.inv_h } else { R::ZERO };
    if let Some(i) = s1 {
        let ai = b.inv_inertia_mul(i, r1.cross(u)) / den;
        let wi = u * (b.inv_mass_of(i) / den);
        let (a, dx) = (ai * num, wi * num);
        if let Some(q) = b.q.get_mut(i) {
            *q = rotate_by(*q, a);
        }
        displace(b, i, dx);
        if super::sub_lattice::<R>() {
            let inv_h = *b.inv_h;
            carry(b, i, wi * num_v - dx * inv_h);
        }
    }
    if let Some(j) = s2 {
        let aj = b.inv_inertia_mul(j, r2.cross(u)) / den;
        let wj = u * (b.inv_mass_of(j) / den);
        let (a, dx) = (aj * num, wj * num);
        if let Some(q) = b.q.get_mut(j) {
            *q = rotate_by(*q, -a);
        }
        displace(b, j, -dx);
        if super::sub_lattice::<R>() {
            let inv_h = *b.inv_h;
            carry(b, j, -(wj * num_v - dx * inv_h));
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
#[inline]
pub(crate) fn positional<R: Real>(
    b: &mut Bodies<'_, R>,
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
    let (num, den) = solve.multiplier_parts(c, w, inv_h2)?;
    apply_scaled_impulse(b, s1, s2, r1, r2, -n, num, den);
    Some(-(num / den))
}

/// How far an anchor at offset `r` on `side` moves per unit impulse `a`:
/// `a/m + (I⁻¹(r × a)) × r`, one column of the point's mobility matrix
/// `K = (1/m) 1 + [r]ₓᵀ I⁻¹ [r]ₓ` (zero for the static world).
#[inline]
fn anchor_response<R: Real>(b: &Bodies<'_, R>, side: Side, r: Vec3<R>, a: Vec3<R>) -> Vec3<R> {
    match side {
        None => Vec3::ZERO,
        Some(i) => a * b.inv_mass_of(i) + b.inv_inertia_mul(i, r.cross(a)).cross(r),
    }
}

/// Solves `K y = v` for the symmetric positive definite 3×3 `K` given by its
/// columns, by `LDLᵀ` (no square root, no pivoting: stable for SPD
/// matrices, and every pivot `D_k` is a Schur complement, at least `K`'s
/// smallest eigenvalue, so fixed point keeps its absolute resolution; an
/// adjugate would form products of two entries, which overflow Q16.16 at
/// entries of a few hundred). `None` if a pivot is not positive (a
/// singular `K`: the caller falls back to the scalar correction).
fn solve_spd<R: Real>(k: [Vec3<R>; 3], v: Vec3<R>) -> Option<Vec3<R>> {
    // Symmetrise: the columns are computed independently and may differ in
    // the last bit.
    let (a, d, f) = (k[0].x, k[1].y, k[2].z);
    let b = (k[0].y + k[1].x) * R::HALF;
    let c = (k[0].z + k[2].x) * R::HALF;
    let e = (k[1].z + k[2].y) * R::HALF;
    let tiny = crate::constants::min_denominator::<R>();
    if a <= tiny {
        return None;
    }
    let (l10, l20) = (b / a, c / a);
    let d1 = d - l10 * b;
    if d1 <= tiny {
        return None;
    }
    let l21 = (e - l20 * b) / d1;
    let d2 = f - l20 * c - l21 * (e - l20 * b);
    if d2 <= tiny {
        return None;
    }
    let z0 = v.x;
    let z1 = v.y - l10 * z0;
    let z2 = v.z - l20 * z0 - l21 * z1;
    let y2 = z2 / d2;
    let y1 = z1 / d1 - l21 * y2;
    let y0 = z0 / a - l10 * y1 - l20 * y2;
    let y = Vec3::new(y0, y1, y2);
    y.is_finite().then_some(y)
}

/// Closes the gap `d = p₁ − p₂` between two anchors (a point joint, a
/// particle pin) with one impulse whose *direction* is chosen so that the
/// anchors move along `d`: `p ∝ −K⁻¹ d̂`, `K = w_extra 1 + K₁ + K₂` the
/// anchors' summed mobility (`w_extra` an isotropic share, e.g. a
/// particle's inverse mass). Returns the impulse `u · num/den` applied `+`
/// to side 1 and `−` to side 2 as its unit direction `u` and the parts of
/// [`Solve::multiplier_parts`] (the caller moves a particle by
/// `u · (w_extra/den) · num`), or `None` if degenerate.
///
/// Why not the scalar correction along `d̂` (impulse `∝ d̂`, `w = d̂ᵀK d̂`,
/// PHYSICS.md §6): that closes the gap along `d̂` but moves the anchor by
/// `K d̂`, which is not parallel to `d̂` when `K` is anisotropic. An anchor
/// far from the centre of mass of a body with a small inertia about some
/// axis (`cloth_bar`: 0.5 m off a thin bar, `I_x = 1.2·10⁻³ kg m²`, `K`'s
/// eigenvalues 0.5, 2 and 209) is pushed sideways by up to
/// `(λ_max − λ_min)/(2√(λ_max λ_min))` ≈ 10 times the gap, so the joint
/// opened to centimetres and the bar rattled about its own axis at tens of
/// rad/s (and gained energy in Q16.16). With `p ∝ K⁻¹ d̂` the linearised
/// gap closes exactly, the mass-weighted projection of [RIGID §3.3] for a
/// point constraint (its three scalar rows solved as one block, as impulse
/// solvers do for a ball joint). The multiplier keeps the scalar form
/// `Δλ = −k'c / w` with `w = d̂ᵀ K u` (`u` the unit impulse direction), so
/// stiffness and compliance mean what they did.
pub(crate) fn point<R: Real>(
    b: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    inv_h2: R,
    s1: Side,
    s2: Side,
    r1: Vec3<R>,
    r2: Vec3<R>,
    w_extra: R,
    d: Vec3<R>,
) -> Option<(Vec3<R>, R, R)> {
    let c = d.length();
    let n = d * c.recip();
    let response =
        |b: &Bodies<'_, R>, a: Vec3<R>| a * w_extra + anchor_response(b, s1, r1, a) + anchor_response(b, s2, r2, a);
    let k = [response(b, Vec3::X), response(b, Vec3::Y), response(b, Vec3::Z)];
    let dir = solve_spd(k, n).and_then(|y| {
        let len = y.length();
        (len > R::TINY).then(|| y * len.recip())
    });
    let (u, w) = match dir {
        Some(u) => (u, n.dot(response(b, u))),
        None => (n, w_extra + positional_weight(b, s1, r1, n) + positional_weight(b, s2, r2, n)),
    };
    let (num, den) = solve.multiplier_parts(c, w, inv_h2)?;
    apply_scaled_impulse(b, s1, s2, r1, r2, -u, num, den);
    Some((-u, num, den))
}

/// Reduces by `c` radians the rotation of body 1 relative to body 2 about the
/// unit axis `n` (body 1 turns about `−n`, body 2 about `+n`, weighted):
/// `w = nᵀI₁⁻¹n + nᵀI₂⁻¹n`, `p = Δλ n`, `q₁ += ½[I₁⁻¹p, 0]q₁`,
/// `q₂ −= ½[I₂⁻¹p, 0]q₂`.
pub(crate) fn angular<R: Real>(
    b: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    inv_h2: R,
    s1: Side,
    s2: Side,
    n: Vec3<R>,
    c: R,
) -> Option<R> {
    let w = angular_weight(b, s1, n) + angular_weight(b, s2, n);
    // `(I⁻¹n / den) · num` rather than `I⁻¹(n s)`: see `multiplier_parts`.
    let (num, den) = solve.multiplier_parts(c, w, inv_h2)?;
    if let Some(i) = s1 {
        let a = b.inv_inertia_mul(i, -n) / den * num;
        if let Some(q) = b.q.get_mut(i) {
            *q = rotate_by(*q, a);
        }
    }
    if let Some(j) = s2 {
        let a = b.inv_inertia_mul(j, -n) / den * num;
        if let Some(q) = b.q.get_mut(j) {
            *q = rotate_by(*q, -a);
        }
    }
    Some(-(num / den))
}

/// Applies the velocity impulse `p` at offsets `r₁` (`+p`) and `r₂` (`−p`):
/// `v₁ += p/m₁`, `ω₁ += I₁⁻¹(r₁ × p)`, and the opposite on body 2.
pub(crate) fn velocity_impulse<R: Real>(
    b: &mut Bodies<'_, R>,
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
pub(crate) fn angular_velocity_impulse<R: Real>(b: &mut Bodies<'_, R>, s1: Side, s2: Side, l: Vec3<R>) {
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
