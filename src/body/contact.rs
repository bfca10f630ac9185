//! Contacts of rigid bodies with the static colliders [RIGID §3.5]
//! (PHYSICS.md §6).
//!
//! Generation (once per frame, after the first substep's integration;
//! every substep in Q16.16, see [`every_substep`]): every body sample
//! point (see [`super::shape::BodyShape::samples`]) against every collider,
//! in (body slot, sample, collider slot) order; the collider's closest
//! feature at the point's start-of-frame position gives the half-space
//! `n·p ≥ d` (`d` includes the sample radius). A contact is kept when the
//! point, predicted over the first substep and extrapolated over the
//! frame, comes within a small margin of it (a speculative contact: it
//! acts only in the substeps where it is violated). The array holds `K`
//! contacts; the rest (the last in that order) are dropped and counted.
//! A contact that the frame's motion creates beyond that margin (a body
//! knocked much faster mid-frame) is found at the next frame.
//!
//! Every substep then re-evaluates the contacts from the current poses
//! ([`refresh`]): the contact point, the normal velocity before the solve,
//! the floor of a deep overlap and the multipliers.
//!
//! Projection: `C = n·p − d ≥ 0` by a positional correction at the contact
//! point with the generalised inverse mass `1/m + (r×n)ᵀI⁻¹(r×n)`; the
//! multipliers are accumulated into `λ_n`. Static friction, after all the
//! normal pushes, per manifold (a body's pushing contacts with one
//! collider): if the body's tangential translation over the substep is
//! within `μ_s` times the normal push its contacts gave it, it is undone
//! (the body sticks; see [`stick`] for why not [RIGID §3.5]'s per-point rule).
//!
//! Velocity pass: first every contact that pushed gets its normal velocity
//! `Δv_n = −v_n + max(−e v̄_n, 0)` (`e = 0` when `|v̄_n| ≤ 2|g|h`) as an
//! impulse along `n`; then at each contact point `v_p = v + ω × r`, dynamic
//! friction `Δv_t = −v_t/|v_t| min(μ_d J_n w_t, |v_t|)` (PHYSICS.md's
//! `h μ_d f_n` as a velocity, with the normal impulse `J_n` measured on the
//! body, see [`velocity_pass`]) as an impulse `Δv_t / w_t` along `v_t`.

use super::correction::{self, positional_weight};
use super::Bodies;
use crate::collision::Collider;
use crate::config::WorldConfig;
use crate::constants::degenerate_length;
use crate::constraint::Solve;
use crate::handle::Slots;
use crate::math::Vec3;
use crate::real::Real;
use crate::stats::StepStats;
use heapless::{Vec, VecView};

/// What a body contact's second side is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Other {
    /// A static collider (the contact's half-space is `n·p ≥ d`).
    Static,
    /// Another body slot ([`super::pair`]).
    Body(u32),
    /// A particle slot ([`super::pair`]).
    Particle(u32),
}

/// One body contact: with a static collider, another body or a particle
/// (88 bytes for `f32`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BodyContact<R> {
    pub(crate) body: u32,
    /// Contact point in body coordinates (the sample point moved by its
    /// radius toward the collider). A pair contact that pushed holds its
    /// world offset instead after the first sweep of its velocity pass
    /// (and `local_other` likewise: [`super::pair::velocity_pass`]).
    pub(crate) local: Vec3<R>,
    /// Outward normal of the collider.
    pub(crate) normal: Vec3<R>,
    /// Half-space offset: the point must satisfy `n·p ≥ d`.
    pub(crate) d: R,
    /// Normal velocity of the point before the solve.
    pub(crate) vn_bar: R,
    /// Accumulated normal multiplier of this substep.
    pub(crate) lambda_n: R,
    /// Normal displacement of the body's centre of mass over the substep
    /// after integration, before the solve, `n·(x̃ − x_prev)` (for the normal
    /// push of static friction and the normal impulse of the friction bound).
    pub(crate) dn_com: R,
    /// This contact's share of the body's normal impulse over the substep,
    /// N·s (computed at the start of the velocity pass).
    pub(crate) jn: R,
    pub(crate) static_friction: R,
    pub(crate) dynamic_friction: R,
    pub(crate) restitution: R,
    /// The second side.
    pub(crate) other: Other,
    /// The contact point on the second side: in its body frame for a body,
    /// as an offset from the centre for a particle (unused for static).
    pub(crate) local_other: Vec3<R>,
    /// The least separation the projection enforces this substep: `0`, or
    /// for a deep initial overlap `s₀ + contact_push_speed · h` (< 0).
    pub(crate) floor: R,
}

/// What a body contact's second side is, read back ([`BodyContactInfo`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyContactTarget {
    /// A static collider.
    Static,
    /// Another body (slot index).
    Body(u32),
    /// A particle (slot index).
    Particle(u32),
}

/// A read-only view of one body contact of the last detection (for
/// debugging, drawing and tests), see [`crate::World::body_contacts`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyContactInfo<R> {
    /// Body slot index.
    pub body: u32,
    /// What it touches.
    pub other: BodyContactTarget,
    /// Unit normal, pointing from the other side toward the body.
    pub normal: Vec3<R>,
    /// Accumulated normal multiplier `λ_n` of the last substep, m (`0`: the
    /// contact was speculative and did not act).
    pub normal_correction: R,
}

impl<R: Real> BodyContact<R> {
    pub(crate) fn info(&self) -> BodyContactInfo<R> {
        BodyContactInfo {
            body: self.body,
            other: match self.other {
                Other::Static => BodyContactTarget::Static,
                Other::Body(b) => BodyContactTarget::Body(b),
                Other::Particle(p) => BodyContactTarget::Particle(p),
            },
            normal: self.normal,
            normal_correction: self.lambda_n,
        }
    }
}

/// The body contacts of the current substep (`BodyContacts<R>`: the view
/// the solver works on; a world owns a [`BodyContactStore<R, K>`]).
#[derive(Clone, Debug)]
pub(crate) struct BodyContacts<R, V: ?Sized = VecView<BodyContact<R>>> {
    /// How many of `list` are static contacts.
    pub(crate) statics: usize,
    pub(crate) _scalar: core::marker::PhantomData<R>,
    /// The contacts with static colliders (`..statics`), then the body–body
    /// and particle–body contacts ([`super::pair`]).
    pub(crate) list: V,
}

/// [`BodyContacts`] with room for `K`.
pub(crate) type BodyContactStore<R, const K: usize> = BodyContacts<R, Vec<BodyContact<R>, K>>;

impl<R: Real, const K: usize> BodyContactStore<R, K> {
    pub(crate) const fn new() -> Self {
        Self { statics: 0, _scalar: core::marker::PhantomData, list: Vec::new() }
    }
}

impl<R: Real, const K: usize> core::ops::Deref for BodyContactStore<R, K> {
    type Target = BodyContacts<R>;
    #[inline]
    fn deref(&self) -> &BodyContacts<R> {
        self
    }
}

impl<R: Real, const K: usize> core::ops::DerefMut for BodyContactStore<R, K> {
    #[inline]
    fn deref_mut(&mut self) -> &mut BodyContacts<R> {
        self
    }
}

/// Whether body contacts are detected at every substep instead of once per
/// frame: Q16.16 only. A contact's points are held in body coordinates
/// between detections, and at Q16.16's resolution (1.5e-5 m) their
/// rounding, held for a whole frame instead of redrawn every substep, made
/// the 55-box pyramid creep 2.0 cm in 10 s (1.3 cm re-detected every second
/// substep, 0.9 cm every substep; tests/contacts.rs bounds it at 1 cm).
/// f32 and Q32.32 hold it to 0.21 mm either way.
#[inline]
pub(crate) const fn every_substep<R: Real>() -> bool {
    matches!(R::KIND, crate::real::ScalarKind::Q16_16)
}

/// The substeps a detection's contacts serve: the frame's, or 1.
#[inline]
pub(crate) fn steps_served<R: Real>(config: &WorldConfig<R>) -> u32 {
    if every_substep::<R>() {
        1
    } else {
        config.substeps
    }
}

/// How far a body can move beyond the linear extrapolation of its first
/// substep until the next detection: over a frame of `dt`, `|g| dt²` (twice
/// the free-fall term `½ |g| dt²`), added to every speculative margin of
/// the frame's contacts; nothing when contacts are detected every substep.
#[inline]
pub(crate) fn frame_slack<R: Real>(config: &WorldConfig<R>) -> R {
    if every_substep::<R>() {
        R::ZERO
    } else {
        config.gravity.length() * config.dt * config.dt
    }
}

/// Fills `contacts` with the static contacts of the frame, once per step
/// after the first substep's integration (motion `x_prev → x` of that
/// substep): every sample point whose separation from a collider, now or
/// extrapolated over the frame's `substeps` substeps (plus
/// [`frame_slack`]), is within the margin. Each contact keeps its sample
/// point (body frame) in `local_other`; [`refresh`] derives the substep's
/// values from it.
pub(crate) fn generate<R: Real>(
    bodies: &Bodies<'_, R>,
    colliders: &Slots<Collider<R>>,
    config: &WorldConfig<R>,
    contacts: &mut BodyContacts<R>,
    stats: &mut StepStats,
) {
    contacts.list.clear();
    contacts.statics = 0;
    let g = config.gravity.length();
    let up = if g > degenerate_length::<R>() { -config.gravity * g.recip() } else { Vec3::Y };
    let rest = R::from_int(steps_served(config) as i32 - 1);
    let slack = frame_slack(config);
    let mut dropped = 0u32;
    for i in 0..bodies.len() {
        // `get` and `pose` throughout: body slots are in range by
        // construction, and this keeps the optimiser from having to prove it
        // (no bounds-check panic path, panic-never/README.md).
        let Some(&Some(shape)) = bodies.shape.get(i) else { continue };
        if !bodies.is_awake_dynamic(i) {
            continue;
        }
        let Some((x, q, x_prev, q_prev)) = bodies.pose(i) else { continue };
        let (pts, n_pts, radius) = shape.samples();
        let body_mat = bodies.material_of(i);
        let margin = shape.bounding_radius() * R::from_ratio(1, 8) + radius;
        for &local in pts.iter().take(n_pts) {
            let start = x_prev + q_prev.mul_vec3(local);
            let now = x + q.mul_vec3(local);
            for s in colliders.slots() {
                let Some(col) = s.item.as_ref() else { continue };
                let f = col.closest(start, up);
                let n = f.normal;
                // Half-space through the surface point, pushed out by the radius.
                let d = n.dot(start) - f.distance + radius;
                // The gap now, less what the rest of the frame can close if
                // the substep's approach goes on (and gravity's extra).
                let ahead = n.dot(now) - d + n.dot(now - start).min(R::ZERO) * rest - slack;
                if ahead >= margin {
                    continue;
                }
                let col_mat = super::Material {
                    static_friction: col.static_friction,
                    dynamic_friction: col.dynamic_friction,
                    restitution: col.restitution,
                };
                let mat = body_mat.combine(&col_mat, config);
                let c = BodyContact {
                    body: i as u32,
                    local,
                    normal: n,
                    d: d - radius,
                    vn_bar: R::ZERO,
                    lambda_n: R::ZERO,
                    dn_com: R::ZERO,
                    jn: R::ZERO,
                    static_friction: mat.0,
                    dynamic_friction: mat.1,
                    restitution: mat.2,
                    other: Other::Static,
                    local_other: local,
                    floor: R::ZERO,
                };
                if contacts.list.push(c).is_err() {
                    dropped += 1;
                }
            }
        }
    }
    contacts.statics = contacts.list.len();
    stats.contacts_found += contacts.list.len() as u32;
    stats.contacts_dropped += dropped;
}

/// Prepares the frame's body contacts for this substep's motion
/// `x_prev → x` (after its integration): each contact's normal velocity
/// before the solve (`v̄_n`, zero when `|v̄_n| ≤ 2|g|h` so it does not
/// bounce), its floor from the separation at the start of the substep, and
/// zero multipliers; a static contact also its point (the sample moved by
/// its radius toward the collider, in body coordinates) and the normal
/// displacement of its body's centre of mass. Particle positions: `x` at
/// the start of the substep, `p` predicted.
pub(crate) fn refresh<R: Real>(
    contacts: &mut BodyContacts<R>,
    bodies: &Bodies<'_, R>,
    (x_particle, p): (&[Vec3<R>], &[Vec3<R>]),
    config: &WorldConfig<R>,
    h: R,
) {
    let push_h = config.contact_push_speed * h;
    let threshold = R::TWO * config.gravity.length() * h;
    let inv_h = h.recip();
    let at = contacts.statics.min(contacts.list.len());
    let (statics, pairs) = contacts.list.split_at_mut(at);
    for c in statics.iter_mut() {
        let i = c.body as usize;
        let (Some((x, q, x_prev, q_prev)), Some(&Some(shape))) = (bodies.pose(i), bodies.shape.get(i)) else {
            continue;
        };
        let radius = shape.sample_radius();
        let n = c.normal;
        let sample = c.local_other;
        let start = x_prev + q_prev.mul_vec3(sample);
        let now = x + q.mul_vec3(sample);
        let vn = n.dot(now - start) * inv_h;
        c.local = sample - q.conjugate().mul_vec3(n) * radius;
        c.vn_bar = if vn.abs() <= threshold { R::ZERO } else { vn };
        c.dn_com = n.dot(x - x_prev);
        // Separation of the sample at the start of the substep.
        let s0 = n.dot(start) - c.d - radius;
        c.floor = (s0 + push_h).min(R::ZERO);
        c.lambda_n = R::ZERO;
        c.jn = R::ZERO;
    }
    super::pair::refresh(pairs, bodies, x_particle, p, push_h, threshold, inv_h);
}

/// One Gauss-Seidel pass over the body contacts (rigid: `k = 1`): first the
/// normal corrections of every contact, then the static friction of every
/// manifold (see [`stick`]).
///
/// Why two sweeps: a box resting on four corners gets its normal pushes one
/// corner at a time, and each push tilts it a little; undoing a corner's
/// tangential slip right after its own push (one sweep) then locks in the
/// tilt of the corners not yet visited, and with one iteration per substep
/// that residual has the same sign every substep — the box walks (measured:
/// 3 mm/s). Friction after all the pushes sees the settled pose.
pub(crate) fn project<R: Real>(
    contacts: &mut BodyContacts<R>,
    bodies: &mut Bodies<'_, R>,
    particles: (&mut [Vec3<R>], &[R], &[Vec3<R>]),
    stats: &mut StepStats,
) {
    let at = contacts.statics.min(contacts.list.len());
    let (statics, pairs) = contacts.list.split_at_mut(at);
    project_static(statics, bodies, stats);
    super::pair::project(pairs, bodies, particles.0, particles.1, particles.2, stats);
}

/// [`project`] for the static contacts.
fn project_static<R: Real>(list: &mut [BodyContact<R>], bodies: &mut Bodies<'_, R>, stats: &mut StepStats) {
    let mut solve = Solve::rigid();
    for c in list.iter_mut() {
        let i = c.body as usize;
        let Some((x, q, _, _)) = bodies.pose(i) else {
            stats.degenerate_skipped += 1;
            continue;
        };
        let r = q.mul_vec3(c.local);
        let p = x + r;
        let n = c.normal;
        let depth = n.dot(p) - c.d - c.floor;
        if depth >= R::ZERO {
            continue;
        }
        // Reduce `p − (point on the surface)` along n by `depth` (< 0):
        // pushes the point out along +n.
        match correction::positional(bodies, &mut solve, R::ZERO, Some(i), None, r, Vec3::ZERO, n, depth) {
            Some(dl) => c.lambda_n += dl,
            None => stats.degenerate_skipped += 1,
        }
    }
    let list = &list[..];
    for k in 0..list.len() {
        if let (Some(m), Some(c)) = (manifold(list, k), list.get(k)) {
            if !stick(bodies, &mut solve, &m, c.static_friction) {
                stats.degenerate_skipped += 1;
            }
        }
    }
}

/// A body's pushing contacts against one collider (the same normal), as one
/// contact at their `λ`-weighted mean point carrying their summed `λ_n`.
struct Manifold<R> {
    body: usize,
    normal: Vec3<R>,
    /// Mean contact point, body coordinates.
    local: Vec3<R>,
    lambda_n: R,
    /// Normal displacement of the body's centre of mass over the substep
    /// before the solve (`n·(x̃ − x_prev)`).
    dn_com: R,
    /// How many contacts pushed.
    count: usize,
    /// Mean distance of the pushing points from `local` (the lever arm of
    /// torsional friction).
    spread: R,
}

/// The manifold whose first pushing contact is `k` (`None` if `k` did not
/// push, or an earlier contact of the same body and normal did). A body's
/// contacts are contiguous in the list (generation is in body order).
fn manifold<R: Real>(list: &[BodyContact<R>], k: usize) -> Option<Manifold<R>> {
    let (before, from_k) = list.split_at_checked(k)?;
    let c = from_k.first()?;
    if c.lambda_n <= R::ZERO {
        return None;
    }
    let same = |o: &BodyContact<R>| o.body == c.body && o.normal == c.normal && o.lambda_n > R::ZERO;
    if before.iter().rev().take_while(|o| o.body == c.body).any(same) {
        return None;
    }
    let members = || from_k.iter().take_while(|o| o.body == c.body).filter(|o| same(o));
    let sum = members().fold(R::ZERO, |s, o| s + o.lambda_n);
    let count = members().count();
    // Weights λ_k/Σλ ≤ 1 rather than `Σ λ_k p_k / Σλ`: in Q16.16 the
    // reciprocal of a tiny Σλ saturates.
    let local = members().fold(Vec3::ZERO, |m, o| m + o.local * (o.lambda_n / sum));
    let inv_count = R::from_int(count as i32).recip();
    let spread = members().fold(R::ZERO, |s, o| s + (o.local - local).length() * inv_count);
    Some(Manifold { body: c.body as usize, normal: c.normal, local, lambda_n: sum, dn_com: c.dn_com, count, spread })
}

/// Static friction of one manifold: the body's tangential translation over
/// the substep is undone if it is within `μ_s` times the normal push its
/// contacts gave it in this pass — `|Δx_t| < μ_s (n·(x − x_prev) − n·(x̃ − x_prev))`,
/// `x̃` the predicted position — i.e. the Coulomb cone `|f_t| ≤ μ_s f_n` for
/// the net contact force on the centre of mass, both as distances (`f h²/m`).
///
/// Why not the per-contact rule of [RIGID §3.5] (`|Δp_t|/w_t < μ_s λ_n` at
/// each contact point): each corner of a box on a slope carries a quarter of
/// the normal multiplier but sees the whole body's slip, so no corner could
/// hold it (crept 6.8 cm in 3 s at μ_s = 0.7 on 30°). Taken at the
/// manifold's mean point with the summed `λ_n`, it held too well: `w_t` at
/// the centre of a cube's face is 2.5/m (an impulse there also tilts the
/// box) and `Σλ_n` overstates the push while the corners rock, so a box
/// with μ_s = 0.55 < tan 30° stuck. Measuring both sides on the centre of
/// mass puts the threshold at tan θ (μ_s = 0.55 slides at the μ_d rate,
/// 0.6 holds to 4e-9 m in 3 s). The correction is a pure translation; the
/// tilt it would otherwise leave is the normal contacts' to fix.
///
/// A manifold of one pushing contact (a sphere, a capsule on its end, a box
/// on a corner) has no second contact to resist the tilt, so it takes the
/// point rule at that contact: exact for a rolling sphere, whose
/// `w_t = 1/m + r²/I = 3.5/m` puts the no-slip threshold at
/// `μ_s ≥ (2/7) tan θ` (the translation rule would stop it rolling). A body
/// with infinite mass but finite inertia also takes the point rule. Returns `false` if the correction was degenerate
/// (and skipped).
fn stick<R: Real>(bodies: &mut Bodies<'_, R>, solve: &mut Solve<R>, m: &Manifold<R>, mu_s: R) -> bool {
    let i = m.body;
    let n = m.normal;
    let Some((x, q, x_prev, q_prev)) = bodies.pose(i) else { return false };
    if bodies.inv_mass_of(i) > R::ZERO && m.count > 1 {
        let dx = x - x_prev;
        let pushed = n.dot(dx) - m.dn_com;
        let dxt = dx - n * n.dot(dx);
        let slip = dxt.length();
        let ok = slip <= R::TINY || slip >= mu_s * pushed.max(R::ZERO) || {
            let t = dxt * slip.recip();
            correction::positional(bodies, solve, R::ZERO, Some(i), None, Vec3::ZERO, Vec3::ZERO, t, slip).is_some()
        };
        return ok && twist(bodies, solve, m, mu_s, pushed);
    }
    let r = q.mul_vec3(m.local);
    let p = x + r;
    let p_prev = x_prev + q_prev.mul_vec3(m.local);
    let dp = p - p_prev;
    let dt = dp - n * n.dot(dp);
    let slip = dt.length();
    if slip <= R::TINY {
        return true;
    }
    let t = dt * slip.recip();
    if slip >= mu_s * m.lambda_n * positional_weight(bodies, Some(i), r, t) {
        return true;
    }
    correction::positional(bodies, solve, R::ZERO, Some(i), None, r, Vec3::ZERO, t, slip).is_some()
}

/// Torsional static friction of a manifold of several contacts: the body's
/// rotation about the normal over the substep, `θ = n·2Δq_xyz`, is undone
/// if `|θ| / (nᵀI⁻¹n) < μ_s J ρ`, with `J = pushed / w` the normal push on
/// the centre of mass as a multiplier (as in [`stick`]) and `ρ` the patch
/// radius, the Coulomb bound of friction spread over the patch. Without it
/// a box (or a stack) resting on the ground can turn freely about the
/// normal, and the second-order coupling of the corners' tilt corrections
/// turns it slowly (measured: 0.4° in 10 s at the bottom of a 10-box stack).
fn twist<R: Real>(bodies: &mut Bodies<'_, R>, solve: &mut Solve<R>, m: &Manifold<R>, mu_s: R, pushed: R) -> bool {
    let i = m.body;
    let n = m.normal;
    let theta = n.dot(super::pair::turned(bodies, i));
    let wa = correction::angular_weight(bodies, Some(i), n);
    let w = bodies.inv_mass_of(i);
    if theta.abs() <= R::TINY || wa <= R::TINY || w <= R::ZERO {
        return true;
    }
    if theta.abs() >= mu_s * (pushed.max(R::ZERO) / w) * m.spread * wa {
        return true;
    }
    correction::angular(bodies, solve, R::ZERO, Some(i), None, n, theta).is_some()
}

/// Contact `k`'s share `λ_k / Σλ` of its body's normal impulse, over the
/// body's contacts with the same normal (`None` if it did not push, or the
/// body has infinite mass).
fn share_of<R: Real>(list: &[BodyContact<R>], k: usize, bodies: &Bodies<'_, R>) -> Option<R> {
    let c = list.get(k)?;
    if c.lambda_n <= R::ZERO || bodies.inv_mass_of(c.body as usize) == R::ZERO {
        return None;
    }
    // A body's contacts are contiguous in the list (generation is in body
    // order), so the sum runs over that run alone, in list order: the same
    // additions as a scan of the whole list, without its O(n²) over all
    // the static contacts of a substep.
    let start = k - list.get(..k)?.iter().rev().take_while(|o| o.body == c.body).count();
    let mut group = R::ZERO;
    for o in list.get(start..)?.iter().take_while(|o| o.body == c.body) {
        if o.normal == c.normal && o.lambda_n > R::ZERO {
            group += o.lambda_n;
        }
    }
    if group > R::ZERO {
        Some(c.lambda_n / group)
    } else {
        None
    }
}

/// Restitution, then dynamic friction, after the velocity update.
///
/// The Coulomb bound needs the normal impulse each contact carried. The
/// accumulated multipliers `λ_n` overstate it for a body on several contacts:
/// with one Gauss-Seidel pass the corners of a box push against each other's
/// tilt, and their `λ` sum to several times the impulse that actually stopped
/// the body (measured: a box sliding down a 30° slope with μ = 0.2 accelerated
/// at 0.44 m/s² instead of 3.2). So the body's normal impulse is taken from
/// what happened to its centre of mass — `J = m (n·v − n·v̄)`, the normal
/// velocity after the solve *and the normal velocity sweep* minus the one
/// before the solve — and shared among the body's contacts with the same
/// normal in proportion to their `λ_n`. Measuring before the normal sweep
/// counted the positional overshoot (separating velocity that the sweep then
/// removes) as impulse: 2.89 m/s² instead of 3.21; now 3.198. Each contact's
/// tangential velocity change is then bounded by `μ_d J_i w_t` (`w_t` the
/// generalised inverse mass along the slip); friction is a separate impulse
/// along `v_t`, so the coupling of `w` between `n` and `t` does not scale it.
pub(crate) fn velocity_pass<R: Real>(
    contacts: &mut BodyContacts<R>,
    bodies: &mut Bodies<'_, R>,
    particles: (&mut [Vec3<R>], &[R]),
    h: R,
) {
    let at = contacts.statics.min(contacts.list.len());
    let (statics, pairs) = contacts.list.split_at_mut(at);
    velocity_static(statics, bodies, h);
    super::pair::velocity_pass(pairs, bodies, particles.0, particles.1, h);
}

/// [`velocity_pass`] for the static contacts.
fn velocity_static<R: Real>(list: &mut [BodyContact<R>], bodies: &mut Bodies<'_, R>, h: R) {
    // Normal velocities (restitution, or stop) first, at every contact that pushed.
    for c in list.iter() {
        if c.lambda_n <= R::ZERO {
            continue;
        }
        let i = c.body as usize;
        let (Some(&q), Some(&v), Some(&omega)) = (bodies.q.get(i), bodies.v.get(i), bodies.omega.get(i)) else {
            continue;
        };
        let r = q.mul_vec3(c.local);
        let n = c.normal;
        let vn = n.dot(v + omega.cross(r));
        let target = (-c.restitution * c.vn_bar).max(R::ZERO);
        let dvn = target - vn;
        let w = positional_weight(bodies, Some(i), r, n);
        if dvn.abs() <= R::TINY || w <= R::TINY {
            continue;
        }
        correction::velocity_impulse(bodies, Some(i), None, r, Vec3::ZERO, n * (dvn / w));
    }
    // The normal impulse each contact carried, now that the normal velocity is final.
    for k in 0..list.len() {
        let Some(&c) = list.get(k) else { continue };
        let i = c.body as usize;
        let jn = match (share_of(list, k, bodies), bodies.v.get(i)) {
            (Some(share), Some(&v)) => (c.normal.dot(v) - c.dn_com / h).max(R::ZERO) / bodies.inv_mass_of(i) * share,
            _ => R::ZERO,
        };
        if let Some(ck) = list.get_mut(k) {
            ck.jn = jn;
        }
    }
    for c in list.iter() {
        if c.jn <= R::ZERO {
            continue;
        }
        let i = c.body as usize;
        let (Some(&q), Some(&v), Some(&omega)) = (bodies.q.get(i), bodies.v.get(i), bodies.omega.get(i)) else {
            continue;
        };
        let r = q.mul_vec3(c.local);
        let n = c.normal;
        let v = v + omega.cross(r);
        let vt = v - n * n.dot(v);
        let vt_len = vt.length();
        if vt_len <= R::TINY {
            continue;
        }
        let t = vt * vt_len.recip();
        let wt = positional_weight(bodies, Some(i), r, t);
        if wt <= R::TINY {
            continue;
        }
        let dv = (c.dynamic_friction * c.jn * wt).min(vt_len);
        correction::velocity_impulse(bodies, Some(i), None, r, Vec3::ZERO, t * -(dv / wt));
    }
}
