//! Contacts between two bodies and between a particle and a body
//! (PHYSICS.md §6; issue 4).
//!
//! **Generation** (once per frame, after the first substep's integration
//! and the contacts with static colliders; every substep in Q16.16, see
//! [`super::contact::every_substep`]): body pairs come from the
//! hashed-grid broadphase of the particles ([`crate::collision::Broadphase`])
//! over the bodies' bounding spheres, grown by the motion bound of each
//! body over the frame (its first substep's motion times the substeps, plus
//! `|g| dt²`), in canonical `(i, j)` order, `i < j`; each pair's manifold
//! ([`super::narrow::collide`]) is computed at the *start-of-frame* poses
//! with a speculative margin equal to the pair's motion bound plus
//! [`SLOP_FRACTION`] of the smaller bounding radius, so a contact that the
//! frame's motion creates is already in the list (a sphere at 20 m/s
//! against a 0.1 m plate at 60 Hz moves 33 cm per frame, less than what
//! the start-of-frame normal can still see). Every substep re-evaluates
//! each contact from the current poses ([`refresh`]): its points, held in
//! the bodies' frames, give the separation `n·(p₁ − p₂)` with the frame's
//! normal. Bodies joined
//! by a joint do not collide with each other (Box2D's default
//! `collideConnected = false`), nor a particle with a body it is attached to.
//! Then particle–body pairs, body slot order then particle slot order, with
//! a bounding-sphere test before the narrow phase (cost `O(P·B)`: meant
//! for a few bodies among many particles, e.g. cloth on a box).
//!
//! Each contact stores its two points in their bodies' frames (a particle's
//! as an offset from its centre) and the normal, which points toward the
//! contact's first body (as for the static contacts, [`super::contact`]).
//! The contacts share the body-contact array (capacity `BODY_CONTACTS`)
//! after the static ones; when it is full the rest (the last in this order)
//! are dropped and counted in `contacts_dropped`.
//!
//! **Projection**: `C = n·(p₁ − p₂) − floor ≥ 0` by a positional correction
//! with both generalised inverse masses. `floor` is `0`, except for a pair
//! that already overlapped by more than `contact_push_speed · h` at the
//! start of the substep: its floor is `s₀ + contact_push_speed · h`
//! (`s₀ < 0` the start separation), so deep overlap is resolved at no more
//! than `contact_push_speed` (Box2D v3's `contactPushMaxVelocity`, default
//! 3 m/s) instead of in one substep at `|s₀|/h`.
//!
//! **Static friction**, after every normal correction of the pass, per
//! manifold: a manifold with one pushing point uses the point rule of
//! [RIGID §3.5] (the relative tangential motion of the two contact points
//! over the substep is undone if `|Δp_t| / w_t < μ_s λ_n`), which is exact
//! for a rolling sphere (`w_t = 3.5/m` gives the no-slip threshold
//! `μ_s ≥ (2/7) tan θ`); a manifold with several pushing points (a face or
//! a lying capsule) undoes the relative tangential translation of the two
//! centres of mass if `|Δx_t| / (w₁ + w₂) < μ_s Σλ_n`, as a pure translation
//! (the normal contacts of a face resist the tilt a point impulse would
//! give: see `stick` in [`super::contact`] for why the point rule lets a box
//! creep). Twisting friction about the normal is not modelled.
//!
//! **Velocity pass**: at every contact that pushed, the relative normal
//! velocity is set to `max(−e v̄_n, 0)` (`e = 0` when `|v̄_n| ≤ 2|g|h`),
//! then dynamic friction removes up to `μ_d λ_n / h` of tangential impulse
//! (PHYSICS.md §6, [RIGID §3.6]).
//!
//! **Materials**: a pair's coefficients combine the two bodies' (or the
//! body's and the world default for a particle) by
//! [`super::Material::combine`]: friction by the geometric mean
//! `√(μ₁ μ₂)`, restitution by the maximum (Box2D's rule).

use super::contact::{BodyContact, BodyContacts, Other};
use super::correction::{self, positional_weight, Side};
use super::narrow::{self, Manifold};
use super::Bodies;
use crate::collision::Broadphase;
use crate::config::WorldConfig;
use crate::constants::degenerate_length;
use crate::constraint::Solve;
use crate::handle::Slots;
use crate::joint::Joint;
use crate::math::{Quat, Vec3};
use crate::particle::{Particles, ALIVE};
use crate::real::Real;
use crate::stats::StepStats;
use crate::store::Grow;

/// Speculative slop of a pair's margin, as a fraction of the smaller
/// bounding radius (added to the motion bound).
pub(crate) const SLOP_FRACTION: (i32, i32) = (1, 8);

/// Whether body slot `i` moves under contacts (finite mass or inertia).
/// A sleeping body does not (it is static until woken: `super::sleep`).
fn is_dynamic<R: Real>(bodies: &Bodies<'_, R>, i: usize) -> bool {
    bodies.is_awake_dynamic(i)
}

/// The side a correction acts on: the slot if it is dynamic, else the
/// static world (so static and kinematic bodies are never rotated by a
/// no-op renormalisation).
fn side_of<R: Real>(bodies: &Bodies<'_, R>, i: usize) -> Side {
    if is_dynamic(bodies, i) {
        Some(i)
    } else {
        None
    }
}

/// Whether a joint connects bodies `i` and `j`.
fn jointed<R: Real>(joints: &Slots<Joint<R>>, i: u32, j: u32) -> bool {
    joints.iter().any(|(_, _, jt)| {
        let (a, b) = jt.bodies();
        jt.particle().is_none() && ((a == i && b == j) || (a == j && b == i))
    })
}

/// Whether particle `k` is attached to body `i` by a joint.
fn attached<R: Real>(joints: &Slots<Joint<R>>, k: u32, i: u32) -> bool {
    joints.iter().any(|(_, _, jt)| jt.particle() == Some(k) && jt.bodies().0 == i)
}

/// The floor of a contact whose separation at the start of the substep was
/// `s0`: `min(0, s0 + push h)`.
fn floor_of<R: Real>(s0: R, push_h: R) -> R {
    (s0 + push_h).min(R::ZERO)
}

/// Appends the body–body and particle–body contacts of this substep to
/// `contacts` (after the static ones).
#[allow(clippy::too_many_arguments)]
pub(crate) fn generate<R: Real>(
    bodies: &Bodies<'_, R>,
    particles: &Particles<'_, R>,
    joints: &Slots<Joint<R>>,
    config: &WorldConfig<R>,
    contacts: &mut BodyContacts<R>,
    grid: &mut Broadphase<'_, Grow>,
    lanes: [&mut [R]; 3],
    stats: &mut StepStats,
) {
    let n = bodies.len();
    if n == 0 {
        return;
    }
    // The frame's motion bound of a body: its first substep's, times the
    // substeps, plus `frame_slack` (gravity's extra over the frame).
    let steps = R::from_int(super::contact::steps_served(config) as i32);
    let slack = super::contact::frame_slack(config);
    // Per slot: reach (bounding radius plus motion bound), motion bound,
    // and 1 / 0 for dynamic / not (the bodies' scratch lanes).
    let [reach_of, motion_of, dynamic_of] = lanes;
    for i in 0..n {
        let shape = bodies.shape.get(i).copied().flatten();
        let (motion, reach) = match (shape, bodies.pose(i)) {
            (Some(s), Some((x, q, x_prev, q_prev))) if bodies.is_alive(i) => {
                // |Δx| plus the bounding radius times the rotation angle
                // bound 2|Δq_xyz| (chord of a rotation by θ ≤ θ·r).
                let dq = q * q_prev.conjugate();
                let rb = s.bounding_radius();
                let m = ((x - x_prev).length() + rb * R::TWO * dq.xyz().length()) * steps + slack;
                (m, rb + m)
            }
            _ => (R::ZERO, R::ZERO),
        };
        if let (Some(r), Some(m), Some(d)) = (reach_of.get_mut(i), motion_of.get_mut(i), dynamic_of.get_mut(i)) {
            *m = motion;
            *r = reach;
            *d = if is_dynamic(bodies, i) { R::ONE } else { R::ZERO };
        }
    }
    // (`n` ≤ the lanes' length, the capacity.)
    let (reach, motion, dynamic) = (&reach_of[..], &motion_of[..], &dynamic_of[..]);
    let (reach, motion, dynamic) =
        (reach.get(..n).unwrap_or(&[]), motion.get(..n).unwrap_or(&[]), dynamic.get(..n).unwrap_or(&[]));
    let mut dropped = 0u32;
    let before = contacts.list.len();
    {
        grid.pairs(&bodies.x_prev[..], reach, dynamic, &bodies.flags[..], |i, j| {
            if jointed(joints, i as u32, j as u32) {
                return;
            }
            let (Some(&Some(sa)), Some(&Some(sb)), Some((_, _, xa, qa)), Some((_, _, xb, qb))) =
                (bodies.shape.get(i), bodies.shape.get(j), bodies.pose(i), bodies.pose(j))
            else {
                return;
            };
            let (ma, mb) = (motion.get(i).copied().unwrap_or(R::ZERO), motion.get(j).copied().unwrap_or(R::ZERO));
            let slop = sa.bounding_radius().min(sb.bounding_radius()) * R::from_ratio(SLOP_FRACTION.0, SLOP_FRACTION.1);
            let Some(m) = narrow::collide(&sa, xa, qa, &sb, xb, qb, ma + mb + slop) else { return };
            let mat = bodies.material_of(i).combine(&bodies.material_of(j), config);
            push_manifold(contacts, &m, i, Other::Body(j as u32), (xa, qa), (xb, qb), mat, &mut dropped);
        });
    }
    // Particle–body pairs.
    let pr = particles.x.iter().zip(particles.p.iter()).zip(particles.radius.iter().zip(particles.flags.iter()));
    for i in 0..n {
        let Some(&Some(shape)) = bodies.shape.get(i) else { continue };
        let Some((_, _, xb, qb)) = bodies.pose(i) else { continue };
        if !bodies.is_alive(i) {
            continue;
        }
        let body_dynamic = is_dynamic(bodies, i);
        let rb = shape.bounding_radius();
        let mb = motion.get(i).copied().unwrap_or(R::ZERO);
        let mat = bodies.material_of(i).combine(&super::Material::default(), config);
        for (k, ((&x, &p), (&r, &flags))) in pr.clone().enumerate() {
            let wk = particles.w.get(k).copied().unwrap_or(R::ZERO);
            if flags & ALIVE == 0 || (wk == R::ZERO && !body_dynamic) {
                continue;
            }
            let mk = (p - x).length() * steps + slack;
            // The particle's radius as slop, and its predicted motion twice
            // (constraints may move it as far again during the solve).
            let margin = mb + mk + mk + r;
            let reach = rb + r + margin;
            // Per axis first, so the square below cannot overflow in Q16.16.
            let d = x - xb;
            let a = d.abs();
            if a.x >= reach || a.y >= reach || a.z >= reach || d.length_squared() >= reach * reach {
                continue;
            }
            if attached(joints, k as u32, i as u32) {
                continue;
            }
            let Some(m) = narrow::collide_point(x, r, &shape, xb, qb, margin) else {
                continue;
            };
            // Manifold from the particle (A) to the body (B); the contact's
            // first side is the body, so the normal (toward it) is `m.normal`.
            for pt in m.points() {
                let c = BodyContact {
                    body: i as u32,
                    local: qb.conjugate().mul_vec3(pt.on_b - xb),
                    normal: m.normal,
                    d: R::ZERO,
                    vn_bar: R::ZERO,
                    lambda_n: R::ZERO,
                    dn_com: R::ZERO,
                    jn: R::ZERO,
                    static_friction: mat.0,
                    dynamic_friction: mat.1,
                    restitution: mat.2,
                    other: Other::Particle(k as u32),
                    local_other: pt.on_a - x,
                    floor: R::ZERO,
                };
                if contacts.list.push(c).is_err() {
                    dropped += 1;
                }
            }
        }
    }
    stats.contacts_found += (contacts.list.len() - before) as u32;
    stats.contacts_dropped += dropped;
}

/// Pushes a body–body manifold between body `i` (shape A) and `other`
/// (shape B), with the normal turned to point toward body `i`.
#[allow(clippy::too_many_arguments)]
fn push_manifold<R: Real>(
    contacts: &mut BodyContacts<R>,
    m: &Manifold<R>,
    i: usize,
    other: Other,
    (xa, qa): (Vec3<R>, Quat<R>),
    (xb, qb): (Vec3<R>, Quat<R>),
    mat: (R, R, R),
    dropped: &mut u32,
) {
    let n = -m.normal;
    for pt in m.points() {
        let c = BodyContact {
            body: i as u32,
            local: qa.conjugate().mul_vec3(pt.on_a - xa),
            normal: n,
            d: R::ZERO,
            vn_bar: R::ZERO,
            lambda_n: R::ZERO,
            dn_com: R::ZERO,
            jn: R::ZERO,
            static_friction: mat.0,
            dynamic_friction: mat.1,
            restitution: mat.2,
            other,
            local_other: qb.conjugate().mul_vec3(pt.on_b - xb),
            floor: R::ZERO,
        };
        if contacts.list.push(c).is_err() {
            *dropped += 1;
        }
    }
}

/// [`super::contact::refresh`] for the pair contacts: the normal velocity
/// of the two points over the substep before the solve (zero below
/// `threshold`), the floor from their separation `n·(p₁ − p₂)` at the start
/// of the substep, and a zero multiplier.
pub(crate) fn refresh<R: Real>(
    list: &mut [BodyContact<R>],
    bodies: &Bodies<'_, R>,
    x_particle: &[Vec3<R>],
    p: &[Vec3<R>],
    push_h: R,
    threshold: R,
    inv_h: R,
) {
    for c in list.iter_mut() {
        let (p1, p2) = points(bodies.x, bodies.q, p, c);
        let (s1, s2) = points(bodies.x_prev, bodies.q_prev, x_particle, c);
        let n = c.normal;
        let vn = n.dot((p1 - s1) - (p2 - s2)) * inv_h;
        c.vn_bar = if vn.abs() <= threshold { R::ZERO } else { vn };
        c.floor = floor_of(n.dot(s1 - s2), push_h);
        c.lambda_n = R::ZERO;
    }
}

/// A contact's current points and their offsets, `(p₁, p₂, r₁, r₂)`: the
/// values of [`points`] and [`offsets`] from one rotation per
/// point (`p = x + r` with the same `r = q·local`, so the same bits as
/// calling both).
#[inline]
fn points_and_offsets<R: Real>(
    bodies: &Bodies<'_, R>,
    p: &[Vec3<R>],
    c: &BodyContact<R>,
) -> (Vec3<R>, Vec3<R>, Vec3<R>, Vec3<R>) {
    let at = |i: usize, local: Vec3<R>| match (bodies.x.get(i), bodies.q.get(i)) {
        (Some(&x), Some(&q)) => {
            let r = q.mul_vec3(local);
            (x + r, r)
        }
        (None, Some(&q)) => (Vec3::ZERO, q.mul_vec3(local)),
        _ => (Vec3::ZERO, Vec3::ZERO),
    };
    let (p1, r1) = at(c.body as usize, c.local);
    let (p2, r2) = match c.other {
        Other::Body(j) => at(j as usize, c.local_other),
        Other::Particle(k) => (p.get(k as usize).copied().unwrap_or(Vec3::ZERO) + c.local_other, c.local_other),
        Other::Static => (Vec3::ZERO, c.local_other),
    };
    (p1, p2, r1, r2)
}

/// A contact's two points for body poses `(x, q)` and particle positions
/// `p` (the current ones, or the start of the substep's).
fn points<R: Real>(x: &[Vec3<R>], q: &[Quat<R>], p: &[Vec3<R>], c: &BodyContact<R>) -> (Vec3<R>, Vec3<R>) {
    let at = |i: usize, local: Vec3<R>| match (x.get(i), q.get(i)) {
        (Some(&x), Some(&q)) => x + q.mul_vec3(local),
        _ => Vec3::ZERO,
    };
    let p1 = at(c.body as usize, c.local);
    let p2 = match c.other {
        Other::Body(j) => at(j as usize, c.local_other),
        Other::Particle(k) => p.get(k as usize).copied().unwrap_or(Vec3::ZERO) + c.local_other,
        Other::Static => Vec3::ZERO,
    };
    (p1, p2)
}

/// World offsets of a contact's points from their centres (the particle's
/// is its fixed offset).
fn offsets<R: Real>(bodies: &Bodies<'_, R>, c: &BodyContact<R>) -> (Vec3<R>, Vec3<R>) {
    let r1 = bodies.q.get(c.body as usize).map_or(Vec3::ZERO, |q| q.mul_vec3(c.local));
    let r2 = match c.other {
        Other::Body(j) => bodies.q.get(j as usize).map_or(Vec3::ZERO, |q| q.mul_vec3(c.local_other)),
        _ => c.local_other,
    };
    (r1, r2)
}

/// A particle's side of a correction: its slot and inverse mass.
fn particle_of<R: Real>(w: &[R], c: &BodyContact<R>) -> Option<(usize, R)> {
    match c.other {
        Other::Particle(k) => Some((k as usize, w.get(k as usize).copied().unwrap_or(R::ZERO))),
        _ => None,
    }
}

/// Reduces `n·(p₁ − p₂)` by `c` (the vector from point 2 to point 1 along
/// the unit `n`): the body–body correction of [`correction::positional`],
/// or for a particle the same with the particle's `w` as the second weight.
/// Returns the multiplier, or `None` if degenerate.
#[allow(clippy::too_many_arguments)]
fn correct<R: Real>(
    bodies: &mut Bodies<'_, R>,
    p: &mut [Vec3<R>],
    w: &[R],
    solve: &mut Solve<R>,
    ct: &BodyContact<R>,
    r1: Vec3<R>,
    r2: Vec3<R>,
    dir: Vec3<R>,
    c: R,
    translate_only: bool,
) -> Option<R> {
    let i = ct.body as usize;
    let s1 = side_of(bodies, i);
    let (r1, r2) = if translate_only { (Vec3::ZERO, Vec3::ZERO) } else { (r1, r2) };
    match particle_of(w, ct) {
        None => {
            let s2 = match ct.other {
                Other::Body(j) => side_of(bodies, j as usize),
                _ => None,
            };
            if translate_only {
                // Pure translation: the inverse masses alone.
                let w1 = s1.map_or(R::ZERO, |i| bodies.inv_mass_of(i));
                let w2 = s2.map_or(R::ZERO, |j| bodies.inv_mass_of(j));
                let s = solve.multiplier(c, w1 + w2, R::ZERO)?;
                let d = dir * s;
                if let Some(i) = s1 {
                    correction::displace(bodies, i, -(d * w1));
                }
                if let Some(j) = s2 {
                    correction::displace(bodies, j, d * w2);
                }
                return Some(-s);
            }
            correction::positional(bodies, solve, R::ZERO, s1, s2, r1, r2, dir, c)
        }
        Some((k, wk)) => {
            // Both shares formed as `(w/den)·num`, not `w·(num/den)`: with a
            // 10 g particle on a 2 kg body `num/den = c/100.5` is below Q16's
            // resolution for any gap under 50 lsb, and the particle moved in
            // steps of 100 lsb; the body's share also feeds the fixed-point
            // velocity carry (`correction::apply_scaled_impulse`).
            let w1 = positional_weight(bodies, s1, r1, dir);
            let (num, den) = solve.multiplier_parts(c, w1 + wk, R::ZERO)?;
            correction::apply_scaled_impulse(bodies, s1, None, r1, Vec3::ZERO, -dir, num, den);
            if let Some(pk) = p.get_mut(k) {
                *pk += dir * (wk / den) * num;
            }
            Some(-(num / den))
        }
    }
}

/// One Gauss-Seidel pass over the pair contacts: every normal correction,
/// then the static friction of every manifold.
pub(crate) fn project<R: Real>(
    list: &mut [BodyContact<R>],
    bodies: &mut Bodies<'_, R>,
    p: &mut [Vec3<R>],
    w: &[R],
    x_particle: &[Vec3<R>],
    stats: &mut StepStats,
) {
    let mut solve = Solve::rigid();
    for ct in list.iter_mut() {
        let (p1, p2, r1, r2) = points_and_offsets(bodies, p, ct);
        let depth = ct.normal.dot(p1 - p2) - ct.floor;
        if depth >= R::ZERO {
            continue;
        }
        match correct(bodies, p, w, &mut solve, ct, r1, r2, ct.normal, depth, false) {
            Some(dl) => ct.lambda_n += dl,
            None => stats.degenerate_skipped += 1,
        }
    }
    let mut k = 0;
    while k < list.len() {
        // A manifold: the contiguous contacts of one pair and normal.
        let Some(first) = list.get(k).copied() else { break };
        let same = |o: &BodyContact<R>| o.body == first.body && o.other == first.other && o.normal == first.normal;
        let len = list.get(k..).map_or(1, |rest| rest.iter().take_while(|o| same(o)).count()).max(1);
        let members = list.get(k..k + len).unwrap_or(&[]);
        let pushing = members.iter().filter(|o| o.lambda_n > R::ZERO).count();
        let sum = members.iter().fold(R::ZERO, |s, o| s + o.lambda_n.max(R::ZERO));
        if pushing == 1 {
            if let Some(ct) = members.iter().find(|o| o.lambda_n > R::ZERO).copied() {
                if !stick_point(bodies, p, w, x_particle, &mut solve, &ct) {
                    stats.degenerate_skipped += 1;
                }
            }
        } else if pushing > 1 {
            if !stick_translation(bodies, p, w, x_particle, &mut solve, &first, sum) {
                stats.degenerate_skipped += 1;
            }
            let spread = patch_radius(bodies, members);
            if !stick_twist(bodies, &mut solve, &first, sum, spread) {
                stats.degenerate_skipped += 1;
            }
        }
        k += len;
    }
}

/// Generalised inverse mass of a point correction along `d` at the
/// contact's offsets: both bodies' `1/m + (r × d)ᵀI⁻¹(r × d)`, or the
/// particle's `w` as the second side.
fn pair_weight<R: Real>(
    bodies: &Bodies<'_, R>,
    w: &[R],
    c: &BodyContact<R>,
    r1: Vec3<R>,
    r2: Vec3<R>,
    d: Vec3<R>,
) -> R {
    let w1 = positional_weight(bodies, side_of(bodies, c.body as usize), r1, d);
    let w2 = match c.other {
        Other::Body(j) => positional_weight(bodies, side_of(bodies, j as usize), r2, d),
        _ => particle_of(w, c).map_or(R::ZERO, |(_, wk)| wk),
    };
    w1 + w2
}

/// The point rule of static friction at one contact (see the module docs).
fn stick_point<R: Real>(
    bodies: &mut Bodies<'_, R>,
    p: &mut [Vec3<R>],
    w: &[R],
    x_particle: &[Vec3<R>],
    solve: &mut Solve<R>,
    ct: &BodyContact<R>,
) -> bool {
    let (p1, p2, r1, r2) = points_and_offsets(bodies, p, ct);
    let (s1, s2) = points(bodies.x_prev, bodies.q_prev, x_particle, ct);
    let n = ct.normal;
    let dp = (p1 - s1) - (p2 - s2);
    let dt = dp - n * n.dot(dp);
    let slip = dt.length();
    if slip <= R::TINY {
        return true;
    }
    let t = dt * slip.recip();
    if slip >= ct.static_friction * ct.lambda_n * pair_weight(bodies, w, ct, r1, r2, t) {
        return true;
    }
    correct(bodies, p, w, solve, ct, r1, r2, t, slip, false).is_some()
}

/// The translation rule of static friction for a manifold of several
/// pushing points carrying `sum = Σλ_n` (see the module docs).
fn stick_translation<R: Real>(
    bodies: &mut Bodies<'_, R>,
    p: &mut [Vec3<R>],
    w: &[R],
    x_particle: &[Vec3<R>],
    solve: &mut Solve<R>,
    ct: &BodyContact<R>,
    sum: R,
) -> bool {
    let i = ct.body as usize;
    let moved = |b: &Bodies<'_, R>, i: usize| match (b.x.get(i), b.x_prev.get(i)) {
        (Some(&x), Some(&x0)) => x - x0,
        _ => Vec3::ZERO,
    };
    let d2 = match ct.other {
        Other::Body(j) => moved(bodies, j as usize),
        Other::Particle(k) => {
            p.get(k as usize).copied().unwrap_or(Vec3::ZERO) - x_particle.get(k as usize).copied().unwrap_or(Vec3::ZERO)
        }
        Other::Static => Vec3::ZERO,
    };
    let n = ct.normal;
    let dp = moved(bodies, i) - d2;
    let dt = dp - n * n.dot(dp);
    let slip = dt.length();
    if slip <= R::TINY {
        return true;
    }
    let t = dt * slip.recip();
    let w1 = side_of(bodies, i).map_or(R::ZERO, |i| bodies.inv_mass_of(i));
    let w2 = match ct.other {
        Other::Body(j) => side_of(bodies, j as usize).map_or(R::ZERO, |j| bodies.inv_mass_of(j)),
        _ => particle_of(w, ct).map_or(R::ZERO, |(_, wk)| wk),
    };
    if slip >= ct.static_friction * sum * (w1 + w2) {
        return true;
    }
    if particle_of(w, ct).is_some() {
        // (Particles make single-point manifolds; kept for completeness.)
        let (r1, r2) = offsets(bodies, ct);
        return correct(bodies, p, w, solve, ct, r1, r2, t, slip, false).is_some();
    }
    correct(bodies, p, w, solve, ct, Vec3::ZERO, Vec3::ZERO, t, slip, true).is_some()
}

/// Mean distance of a manifold's pushing points from their centroid (the
/// lever arm of torsional friction), on the first body.
fn patch_radius<R: Real>(bodies: &Bodies<'_, R>, members: &[BodyContact<R>]) -> R {
    let i = members.first().map_or(0, |c| c.body as usize);
    let Some(&q) = bodies.q.get(i) else { return R::ZERO };
    let pushing = || members.iter().filter(|o| o.lambda_n > R::ZERO);
    let n = R::from_int(pushing().count() as i32);
    if n <= R::ZERO {
        return R::ZERO;
    }
    let inv_n = n.recip();
    // A pair's manifold has at most `MAX_POINTS` points: their world
    // offsets are rotated once (a longer run, which generation does not
    // make, rotates them again in the second sum).
    let mut arm = [Vec3::ZERO; narrow::MAX_POINTS];
    let mut centre = Vec3::ZERO;
    for (k, o) in pushing().enumerate() {
        let r = q.mul_vec3(o.local);
        if let Some(a) = arm.get_mut(k) {
            *a = r;
        }
        centre += r * inv_n;
    }
    pushing().enumerate().fold(R::ZERO, |m, (k, o)| {
        m + (arm.get(k).copied().unwrap_or_else(|| q.mul_vec3(o.local)) - centre).length() * inv_n
    })
}

/// Rotation vector of body slot `i` over the substep (`2 Δq_xyz`, sign of
/// `Δq_w`), zero for a slot that does not exist.
pub(crate) fn turned<R: Real>(bodies: &Bodies<'_, R>, i: usize) -> Vec3<R> {
    match (bodies.q.get(i), bodies.q_prev.get(i)) {
        (Some(&q), Some(&q0)) => {
            let dq = q * q0.conjugate();
            let v = dq.xyz() * R::TWO;
            if dq.w < R::ZERO {
                -v
            } else {
                v
            }
        }
        _ => Vec3::ZERO,
    }
}

/// Torsional static friction of a manifold of several pushing points: the
/// relative rotation of the two bodies about the normal over the substep
/// is undone if its angular multiplier `|Δθ_n| / (n·I₁⁻¹n + n·I₂⁻¹n)` is
/// below `μ_s Σλ_n ρ`, `ρ` the patch radius (the Coulomb bound of a disc of
/// contacts: every point's tangential friction `μ_s λ_k` at lever `ρ`).
/// Without it nothing resists a stack's slow twist: the translation rule
/// leaves the rotation free, and the Gauss-Seidel corner pushes of a
/// slightly tilted box carry a small torque about the normal (measured: the
/// top of a 10-box stack turned 1.3° in 10 s).
fn stick_twist<R: Real>(
    bodies: &mut Bodies<'_, R>,
    solve: &mut Solve<R>,
    ct: &BodyContact<R>,
    sum: R,
    spread: R,
) -> bool {
    let Other::Body(j) = ct.other else { return true };
    let (i, j) = (ct.body as usize, j as usize);
    let n = ct.normal;
    let theta = n.dot(turned(bodies, i) - turned(bodies, j));
    if theta.abs() <= R::TINY {
        return true;
    }
    let (s1, s2) = (side_of(bodies, i), side_of(bodies, j));
    let wa = correction::angular_weight(bodies, s1, n) + correction::angular_weight(bodies, s2, n);
    if wa <= R::TINY || theta.abs() >= ct.static_friction * sum * spread * wa {
        return true;
    }
    correction::angular(bodies, solve, R::ZERO, s1, s2, n, theta).is_some()
}

/// Restitution, then dynamic friction, of the pair contacts, after the
/// velocity update (particles' velocities included).
pub(crate) fn velocity_pass<R: Real>(
    list: &[BodyContact<R>],
    bodies: &mut Bodies<'_, R>,
    v: &mut [Vec3<R>],
    w: &[R],
    h: R,
) {
    let rel = |bodies: &Bodies<'_, R>, v: &[Vec3<R>], c: &BodyContact<R>, r1: Vec3<R>, r2: Vec3<R>| {
        let at = |i: usize, r: Vec3<R>| match (bodies.v.get(i), bodies.omega.get(i)) {
            (Some(&v), Some(&o)) => v + o.cross(r),
            _ => Vec3::ZERO,
        };
        let v2 = match c.other {
            Other::Body(j) => at(j as usize, r2),
            Other::Particle(k) => v.get(k as usize).copied().unwrap_or(Vec3::ZERO),
            Other::Static => Vec3::ZERO,
        };
        at(c.body as usize, r1) - v2
    };
    let weight = |bodies: &Bodies<'_, R>, c: &BodyContact<R>, r1: Vec3<R>, r2: Vec3<R>, d: Vec3<R>| {
        pair_weight(bodies, w, c, r1, r2, d)
    };
    let apply =
        |bodies: &mut Bodies<'_, R>, v: &mut [Vec3<R>], c: &BodyContact<R>, r1: Vec3<R>, r2: Vec3<R>, imp: Vec3<R>| {
            let s1 = side_of(bodies, c.body as usize);
            match c.other {
                Other::Body(j) => {
                    let s2 = side_of(bodies, j as usize);
                    correction::velocity_impulse(bodies, s1, s2, r1, r2, imp);
                }
                Other::Particle(k) => {
                    correction::velocity_impulse(bodies, s1, None, r1, Vec3::ZERO, imp);
                    let wk = w.get(k as usize).copied().unwrap_or(R::ZERO);
                    if let Some(vk) = v.get_mut(k as usize) {
                        *vk -= imp * wk;
                    }
                }
                Other::Static => {}
            }
        };
    for c in list.iter() {
        if c.lambda_n <= R::ZERO {
            continue;
        }
        let (r1, r2) = offsets(bodies, c);
        let n = c.normal;
        let vn = n.dot(rel(bodies, v, c, r1, r2));
        let target = (-c.restitution * c.vn_bar).max(R::ZERO);
        let dvn = target - vn;
        let wn = weight(bodies, c, r1, r2, n);
        if dvn.abs() <= R::TINY || wn <= R::TINY {
            continue;
        }
        apply(bodies, v, c, r1, r2, n * (dvn / wn));
    }
    let inv_h = h.recip();
    for c in list.iter() {
        if c.lambda_n <= R::ZERO || c.dynamic_friction <= R::ZERO {
            continue;
        }
        let (r1, r2) = offsets(bodies, c);
        let n = c.normal;
        let vr = rel(bodies, v, c, r1, r2);
        let vt = vr - n * n.dot(vr);
        let vt_len = vt.length();
        if vt_len <= degenerate_length::<R>() {
            continue;
        }
        let t = vt * vt_len.recip();
        let wt = weight(bodies, c, r1, r2, t);
        if wt <= R::TINY {
            continue;
        }
        // Impulse up to μ_d λ_n / h, and no more than stops the slip.
        let j = (c.dynamic_friction * c.lambda_n * inv_h).min(vt_len / wt);
        apply(bodies, v, c, r1, r2, t * -j);
    }
}
