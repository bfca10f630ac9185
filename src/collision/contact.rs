//! Contact generation, projection and the velocity pass.
//!
//! ## Generation (once per substep, for the motion `x → p`)
//! - Particle `i` (finite mass) against every collider, in (particle slot,
//!   collider slot) order: the closest feature at `x` gives the tangent
//!   half-space `n·p ≥ d` with `d = n·x − φ(x) + r` (see
//!   [`super::collider`]); a contact is kept when `n·p − d < r/8` (a small
//!   speculative margin).
//! - Then, if [`crate::WorldConfig::particle_collisions`], particle pairs
//!   `i < j` from the [`super::broadphase`] in `(i, j)` order.
//!
//! That is the canonical order. The array holds `K` contacts; when it is
//! full the rest (the last in canonical order) are dropped and counted in
//! [`crate::StepStats::contacts_dropped`].
//!
//! ## Projection (each solver iteration, after the constraints)
//! Non-penetration is an inequality `C ≥ 0` [PBD07 §3.4]:
//! - collider: `C = n·p − d`; the collider has infinite mass, so the whole
//!   correction `Δp = −C n` goes to the particle;
//! - pair: `C = |p_i − p_j| − (r_i + r_j)`, `n = (p_i − p_j)/|p_i − p_j|`,
//!   `Δp_i = −w_i/(w_i + w_j) C n`, `Δp_j = +w_j/(w_i + w_j) C n` (momentum
//!   conserving, like the distance constraint).
//!
//! The accumulated normal correction `λ_n = Σ −C` (m, reset every substep) is
//! kept per contact. Static friction [Macklin et al. 2014, *Unified Particle
//! Physics for Real-Time Applications*, §6.1, Eq. 24]: with the relative
//! tangential displacement over the substep
//! `Δx_t = [(p_i − x_i) − (p_j − x_j)]_⊥n`, if `|Δx_t| < μ_s λ_n` it is
//! removed entirely (mass-weighted for pairs), i.e. the contact sticks.
//!
//! ## Velocity pass (after `v = (p − x)/h`) [RIGID §3.5, PHYSICS.md §6]
//! For every contact that acted (`λ_n > 0`), on the relative velocity
//! `v = v_i − v_j` (`v_j = 0` for a collider), `v_n = n·v`, `v_t = v − n v_n`:
//! - dynamic friction `Δv = −v_t/|v_t| · min(h μ_d |f_n|, |v_t|)` with
//!   `f_n = λ_n / h²`, computed as `μ_d λ_n / h` (no `h²`, which would
//!   underflow fixed point);
//! - restitution `Δv = n (−v_n + max(−e v̄_n, 0))`, `v̄_n` the normal velocity
//!   before the solve (at generation), and `e = 0` when `|v̄_n| ≤ 2|g|h` so
//!   resting contacts do not jitter. (The paper writes `min(−e v̄_n, 0)` with
//!   `n` pointing from the particle into the other body; our `n` points out
//!   of the other body, which flips both signs.)
//!
//! For pairs `Δv` is split as `+w_i/(w_i+w_j)` and `−w_j/(w_i+w_j)`, so the
//! pair's momentum is unchanged.

use super::broadphase::Broadphase;
use super::Collider;
use crate::config::WorldConfig;
use crate::constants::{degenerate_length, min_denominator};
use crate::handle::Slots;
use crate::math::Vec3;
use crate::particle::{Particles, ALIVE};
use crate::real::Real;
use crate::slice::pair_mut;
use crate::stats::StepStats;
use heapless::{Vec, VecView};

/// Bit of [`Contact::b`] marking a collider (the low bits are its slot).
const STATIC: u32 = 1 << 31;

/// One contact constraint: 40 bytes for `f32` and Q16.16, 72 for Q32.32
/// (checked by `size_of` tests here and in `tests/sizes.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Contact<R> {
    /// Particle slot.
    pub(crate) a: u32,
    /// Other particle slot, or `STATIC | collider slot`.
    pub(crate) b: u32,
    /// Unit normal, pointing from the other body toward `a`.
    pub(crate) normal: Vec3<R>,
    /// Collider: the half-space offset `d` (`n·p_a ≥ d`). Pair: `r_a + r_b`.
    pub(crate) dist: R,
    /// Accumulated normal correction λ_n over the substep, m.
    pub(crate) lambda: R,
    /// Normal velocity wanted after restitution, `max(−e v̄_n, 0)` (with the
    /// threshold applied), m/s: `v̄_n` is consumed at generation.
    pub(crate) bounce: R,
    /// Static friction μ_s.
    pub(crate) mu_s: R,
    /// Dynamic friction μ_d.
    pub(crate) mu_d: R,
}

/// What a contact touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactTarget {
    /// A static collider (slot index).
    Collider(u32),
    /// Another particle (slot index, always greater than the first).
    Particle(u32),
}

/// A read-only view of one contact of the last substep (for debugging,
/// drawing and tests), see [`crate::World::contacts`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInfo<R> {
    /// Particle slot index.
    pub particle: u32,
    /// What it touches.
    pub other: ContactTarget,
    /// Unit normal, pointing from the other body toward the particle.
    pub normal: Vec3<R>,
    /// Accumulated normal correction λ_n of the substep, m (`0`: the
    /// contact was speculative and never acted).
    pub normal_correction: R,
}

/// The contacts of the current substep (`Contacts<R>`: the view the
/// solver works on; a world owns a [`ContactStore<R, K>`]).
#[derive(Clone, Debug)]
pub(crate) struct Contacts<R, V: ?Sized = VecView<Contact<R>>> {
    pub(crate) _scalar: core::marker::PhantomData<R>,
    pub(crate) list: V,
}

/// [`Contacts`] with room for `K`.
pub(crate) type ContactStore<R, const K: usize> = Contacts<R, Vec<Contact<R>, K>>;

impl<R: Real, const K: usize> ContactStore<R, K> {
    pub(crate) const fn new() -> Self {
        Self { _scalar: core::marker::PhantomData, list: Vec::new() }
    }
}

impl<R: Real, const K: usize> core::ops::Deref for ContactStore<R, K> {
    type Target = Contacts<R>;
    #[inline]
    fn deref(&self) -> &Contacts<R> {
        self
    }
}

impl<R: Real, const K: usize> core::ops::DerefMut for ContactStore<R, K> {
    #[inline]
    fn deref_mut(&mut self) -> &mut Contacts<R> {
        self
    }
}

impl<R: Real> Contacts<R> {
    /// Views in canonical order.
    pub(crate) fn infos(&self) -> impl Iterator<Item = ContactInfo<R>> + '_ {
        self.list.iter().map(|c| ContactInfo {
            particle: c.a,
            other: if c.b & STATIC != 0 {
                ContactTarget::Collider(c.b & !STATIC)
            } else {
                ContactTarget::Particle(c.b)
            },
            normal: c.normal,
            normal_correction: c.lambda,
        })
    }
}

/// `max(−e v̄_n, 0)`, with `e = 0` when `|v̄_n| ≤ 2|g|h` [RIGID §3.5].
#[inline]
fn bounce<R: Real>(e: R, vn_bar: R, threshold: R) -> R {
    if vn_bar.abs() > threshold {
        (-(e * vn_bar)).max(R::ZERO)
    } else {
        R::ZERO
    }
}

/// Fills `contacts` for the motion `x → p` (see the module doc for the order).
pub(crate) fn generate<R: Real>(
    particles: &Particles<'_, R>,
    colliders: &Slots<Collider<R>>,
    config: &WorldConfig<R>,
    contacts: &mut Contacts<R>,
    broadphase: &mut Broadphase<'_, crate::store::Grow>,
    h: R,
    stats: &mut StepStats,
) {
    contacts.list.clear();
    let ps = particles;
    let inv_h = h.recip();
    let g = config.gravity.length();
    let up = if g > degenerate_length::<R>() { -config.gravity * g.recip() } else { Vec3::Y };
    let threshold = R::TWO * g * h;
    let eighth = R::from_ratio(1, 8);
    let mut dropped = 0u32;
    // Without colliders the particle loop finds nothing (a rope or a cloth
    // in free space); skipping it saves a pass over every particle per substep.
    let particle_count = if colliders.len() == 0 { 0 } else { ps.len() };
    // Zipped SoA slices: slot order, and no bounds-check panic path.
    let slots = ps.flags.iter().zip(ps.w.iter()).zip(ps.x.iter().zip(ps.p.iter())).zip(ps.radius.iter());
    for (i, (((&flags, &w), (&x, &p)), &r)) in slots.enumerate().take(particle_count) {
        if flags & ALIVE == 0 || w == R::ZERO {
            continue;
        }
        for (slot, s) in colliders.slots().iter().enumerate() {
            let Some(col) = s.item.as_ref() else { continue };
            let f = col.closest(x, up);
            let n = f.normal;
            let dist = n.dot(x) - f.distance + r;
            if n.dot(p) - dist < r * eighth {
                let vn_bar = n.dot(p - x) * inv_h;
                let e = col.restitution.unwrap_or(config.restitution);
                let c = Contact {
                    a: i as u32,
                    b: STATIC | slot as u32,
                    normal: n,
                    dist,
                    lambda: R::ZERO,
                    bounce: bounce(e, vn_bar, threshold),
                    mu_s: col.static_friction.unwrap_or(config.static_friction),
                    mu_d: col.dynamic_friction.unwrap_or(config.dynamic_friction),
                };
                if contacts.list.push(c).is_err() {
                    dropped += 1;
                }
            }
        }
    }
    if config.particle_collisions {
        let (mu_s, mu_d, e) = (config.static_friction, config.dynamic_friction, config.restitution);
        let list = &mut contacts.list;
        broadphase.pairs(ps.p, ps.radius, ps.w, ps.flags, |i, j| {
            // The broadphase only emits slots of these arrays; `get` keeps
            // that invariant from being a panic path.
            let (Some(&pi), Some(&pj), Some(&xi), Some(&xj), Some(&ri), Some(&rj)) =
                (ps.p.get(i), ps.p.get(j), ps.x.get(i), ps.x.get(j), ps.radius.get(i), ps.radius.get(j))
            else {
                return;
            };
            // Normal from b to a at p; coincident at p: at x; coincident at
            // both: `up` (any unit vector keeps the projection finite).
            let mut n = (pi - pj).normalize_or_zero();
            if n == Vec3::ZERO {
                n = (xi - xj).normalize_or_zero();
            }
            if n == Vec3::ZERO {
                n = up;
            }
            let dv = (pi - xi) - (pj - xj);
            let vn_bar = n.dot(dv) * inv_h;
            let c = Contact {
                a: i as u32,
                b: j as u32,
                normal: n,
                dist: ri + rj,
                lambda: R::ZERO,
                bounce: bounce(e, vn_bar, threshold),
                mu_s,
                mu_d,
            };
            if list.push(c).is_err() {
                dropped += 1;
            }
        });
    }
    stats.contacts_found += contacts.list.len() as u32;
    stats.contacts_dropped += dropped;
}

/// One Gauss-Seidel pass over the contacts in canonical order:
/// non-penetration, then static friction (see the module doc).
pub(crate) fn project<R: Real>(contacts: &mut Contacts<R>, particles: &mut Particles<'_, R>, stats: &mut StepStats) {
    let ps = particles;
    let (p, x, w) = (&mut ps.p[..], &ps.x[..], &ps.w[..]);
    let tiny = degenerate_length::<R>();
    for c in contacts.list.iter_mut() {
        let a = c.a as usize;
        // Contact indices are slots of these arrays (made by `generate` this
        // substep); `get`/`pair_mut` keep that from being a panic path.
        if c.b & STATIC != 0 {
            let (Some(pa), Some(&xa)) = (p.get_mut(a), x.get(a)) else {
                stats.degenerate_skipped += 1;
                continue;
            };
            let n = c.normal;
            let cv = n.dot(*pa) - c.dist;
            if cv < R::ZERO {
                *pa -= n * cv;
                // A collider whose surface lies near the scalar's range (a
                // plane offset or sphere radius near `f32::MAX`, accepted as
                // finite) pushes by ~10³⁸ m, and the sum over the passes
                // overflowed to ∞ (found by the read-back property of the
                // `world_ops` fuzz target: `contacts()` reported it, and
                // `μ_d · ∞` with μ_d = 0 would be NaN). It saturates at
                // `R::MAX`; every finite sum is unchanged.
                c.lambda = (c.lambda - cv).min(R::MAX);
            }
            if c.lambda > R::ZERO {
                let dx = *pa - xa;
                let dxt = dx - n * n.dot(dx);
                let lim = c.mu_s * c.lambda;
                if dxt.length_squared() < lim * lim {
                    *pa -= dxt;
                }
            }
        } else {
            let b = c.b as usize;
            let (Some(&wa), Some(&wb), Some(&xa), Some(&xb)) = (w.get(a), w.get(b), x.get(a), x.get(b)) else {
                stats.degenerate_skipped += 1;
                continue;
            };
            let wsum = wa + wb;
            if wsum <= min_denominator::<R>() {
                stats.degenerate_skipped += 1;
                continue;
            }
            let Some((pa, pb)) = pair_mut(p, a, b) else {
                stats.degenerate_skipped += 1;
                continue;
            };
            let inv_w = wsum.recip();
            let d = *pa - *pb;
            let len2 = d.length_squared();
            if len2 < c.dist * c.dist {
                let len = len2.sqrt();
                // Coincident: keep the generation normal (never NaN).
                if len > tiny {
                    c.normal = d * len.recip();
                }
                let n = c.normal;
                let cv = len - c.dist;
                let s = cv * inv_w;
                let (da, db) = (n * (s * wa), n * (s * wb));
                // A radius near the scalar's range (2·10³⁴ m, accepted as
                // finite) over a tiny total inverse mass overflows `s` to ∞,
                // and a zero normal component times ∞ is NaN (found by the
                // `restore_bytes` fuzz target): skip the correction.
                if !(da.is_finite() && db.is_finite()) {
                    stats.degenerate_skipped += 1;
                    continue;
                }
                *pa -= da;
                *pb += db;
                // Saturated at `R::MAX` as the collider contact's sum is: two
                // radii near the scalar's range overflowed it to ∞ over the
                // passes (found by `world_ops` and `restore_bytes`). Every
                // finite sum is unchanged.
                c.lambda = (c.lambda - cv).min(R::MAX);
            }
            if c.lambda > R::ZERO {
                let n = c.normal;
                let dx = (*pa - xa) - (*pb - xb);
                let dxt = dx - n * n.dot(dx);
                let lim = c.mu_s * c.lambda;
                if dxt.length_squared() < lim * lim {
                    *pa -= dxt * (wa * inv_w);
                    *pb += dxt * (wb * inv_w);
                }
            }
        }
    }
}

/// The velocity change of dynamic friction plus restitution for the
/// relative velocity `v` (see the module doc).
#[inline]
fn response<R: Real>(v: Vec3<R>, n: Vec3<R>, friction: R, bounce: R) -> Vec3<R> {
    let vn = n.dot(v);
    let vt = v - n * vn;
    let lt = vt.length();
    let mut dv = n * (bounce - vn);
    if lt > R::TINY {
        dv -= vt * (friction.min(lt) / lt);
    }
    dv
}

/// Dynamic friction and restitution after the velocity update, over the
/// contacts that acted, in canonical order.
pub(crate) fn velocity_pass<R: Real>(
    contacts: &Contacts<R>,
    particles: &mut Particles<'_, R>,
    _config: &WorldConfig<R>,
    h: R,
) {
    let inv_h = h.recip();
    let ps = particles;
    for c in contacts.list.iter() {
        if c.lambda <= R::ZERO {
            continue;
        }
        let a = c.a as usize;
        // h μ_d |f_n| with f_n = λ_n / h².
        let friction = c.mu_d * c.lambda * inv_h;
        if c.b & STATIC != 0 {
            let Some(va) = ps.v.get_mut(a) else { continue };
            let dv = response(*va, c.normal, friction, c.bounce);
            *va += dv;
        } else {
            let b = c.b as usize;
            let (Some(&wa), Some(&wb)) = (ps.w.get(a), ps.w.get(b)) else { continue };
            let wsum = wa + wb;
            if wsum <= min_denominator::<R>() {
                continue;
            }
            let Some((va, vb)) = pair_mut(ps.v, a, b) else { continue };
            let inv_w = wsum.recip();
            let dv = response(*va - *vb, c.normal, friction, c.bounce);
            *va += dv * (wa * inv_w);
            *vb -= dv * (wb * inv_w);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_is_forty_bytes_for_f32() {
        // Compactness matters: the contact array is swept `iterations` times
        // per substep. 2 × u32 + 8 scalars (Vec3 = 3).
        assert_eq!(core::mem::size_of::<Contact<f32>>(), 40);
    }

    #[test]
    fn bounce_applies_the_restitution_threshold() {
        // (e, v̄_n, threshold, expected)
        let table = [(0.5f32, -2.0, 0.1, 1.0), (0.5, -0.05, 0.1, 0.0), (1.0, 3.0, 0.1, 0.0), (0.0, -2.0, 0.0, 0.0)];
        for (e, vn, thr, want) in table {
            assert_eq!(bounce(e, vn, thr), want, "e={e} vn={vn}");
        }
    }
}
