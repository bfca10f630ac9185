//! Damping: global linear damping, and the rigid-mode-preserving damping of
//! [PBD07 §3.5] for groups of particles.

use crate::constants::DAMPING_GROUPS;
use crate::math::{Mat3, Vec3};
use crate::particle::{Particles, ALIVE};
use crate::real::Real;

/// `v ← v (1 − k)` for every particle with finite mass.
pub(crate) fn global<R: Real>(ps: &mut Particles<'_, R>, k: R) {
    if k == R::ZERO {
        return;
    }
    let s = R::ONE - k;
    for (v, &w) in ps.v.iter_mut().zip(ps.w.iter()) {
        if w != R::ZERO {
            *v *= s;
        }
    }
}

/// For every group `g` with `k_g > 0`: removes the fraction `k_g` of each
/// particle's velocity relative to the group's rigid motion
/// `v_cm + ω × rᵢ`, where `ω = I⁻¹ L` from the group's angular momentum
/// `L = Σ rᵢ × mᵢ vᵢ` and inertia `I = Σ mᵢ [rᵢ]× [rᵢ]×ᵀ`. Rigid motion
/// (translation and rotation) is untouched; only deformation is damped.
/// Infinite-mass particles neither contribute nor are changed.
pub(crate) fn rigid_modes<R: Real>(ps: &mut Particles<'_, R>, k: &[R; DAMPING_GROUPS]) {
    for (gi, &kg) in k.iter().enumerate() {
        if kg == R::ZERO {
            continue;
        }
        let g = gi as u8 + 1;
        // Members as zipped SoA slices (slot order, no bounds-check panic
        // path): (inverse mass, position, velocity) of each member.
        let member = |(&f, &gr): (&u8, &u8), w: R| f & ALIVE != 0 && gr == g && w != R::ZERO;
        // Centre of mass and its velocity.
        let mut m_sum = R::ZERO;
        let mut x_cm = Vec3::ZERO;
        let mut v_cm = Vec3::ZERO;
        for (w, x, v) in members(ps, g) {
            let m = w.recip();
            m_sum += m;
            x_cm += x * m;
            v_cm += v * m;
        }
        if m_sum <= R::ZERO {
            continue;
        }
        let inv_m = m_sum.recip();
        x_cm *= inv_m;
        v_cm *= inv_m;
        // Σ mᵢvᵢ overflows for absurd but API-valid inputs (10¹² kg at
        // 10²⁷ m/s); ∞ − ∞ would then put NaN into every member. Such a
        // group is left undamped this substep (the speed clamp handles it).
        if !(x_cm.is_finite() && v_cm.is_finite()) {
            continue;
        }
        // Angular momentum and inertia about the centre of mass.
        let mut l = Vec3::ZERO;
        let mut inertia = Mat3::ZERO;
        for (w, x, v) in members(ps, g) {
            let m = w.recip();
            let r = x - x_cm;
            l += r.cross(v * m);
            let rt = Mat3::skew(r);
            inertia = inertia + rt.mul_mat3(&rt.transpose()).mul_scalar(m);
        }
        // A collinear (or single-particle) group has a singular inertia:
        // then only the translation is preserved.
        let omega = match inertia.inverse_checked(R::TINY) {
            Some(inv) => inv.mul_vec3(l),
            None => Vec3::ZERO,
        };
        if !omega.is_finite() {
            continue;
        }
        let tags = ps.flags.iter().zip(ps.group.iter());
        for (t, (&w, (&x, vi))) in tags.zip(ps.w.iter().zip(ps.x.iter().zip(ps.v.iter_mut()))) {
            if member(t, w) {
                let r = x - x_cm;
                let dv = v_cm + omega.cross(r) - *vi;
                let v = *vi + dv * kg;
                if v.is_finite() {
                    *vi = v;
                }
            }
        }
    }
}

/// (inverse mass, position, velocity) of the live, finite-mass particles of
/// group `g`, in slot order.
fn members<'a, R: Real>(ps: &'a Particles<'_, R>, g: u8) -> impl Iterator<Item = (R, Vec3<R>, Vec3<R>)> + 'a {
    let tags = ps.flags.iter().zip(ps.group.iter());
    tags.zip(ps.w.iter().zip(ps.x.iter().zip(ps.v.iter())))
        .filter(move |&((&f, &gr), (&w, _))| f & ALIVE != 0 && gr == g && w != R::ZERO)
        .map(|(_, (&w, (&x, &v)))| (w, x, v))
}
