//! Narrow phase: contact manifolds between two body shapes (PHYSICS.md §6).
//!
//! [`collide`] takes two shapes at their world poses and returns the normal
//! (unit, from A toward B) and up to four contact points, each a point on
//! A's surface and one on B's, with the signed separation
//! `n · (on_b − on_a)` (negative: overlap). Only points whose separation is
//! below `margin` are returned (speculative contacts within the margin).
//!
//! Deterministic: only `+ − × ÷ √` of [`Real`], no FMA, a fixed evaluation
//! order, ties broken by the lower index, so the same points come out in
//! the same order on every target and with every scalar. Degenerate input
//! (coincident centres, parallel axes) yields a documented fallback normal,
//! never NaN.
//!
//! Every pair works on differences of positions and in the local frame of
//! one of the shapes (never on squares of absolute coordinates), so Q16.16,
//! whose squares saturate near 181 m, stays exact far from the origin.

use super::shape::BodyShape;
use crate::constants::degenerate_length;
use crate::math::{Quat, Vec3};
use crate::real::Real;

/// Most points in one manifold.
pub(crate) const MAX_POINTS: usize = 4;

/// One contact point of a manifold, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ContactPoint<R> {
    /// The point on A's surface.
    pub(crate) on_a: Vec3<R>,
    /// The point on B's surface.
    pub(crate) on_b: Vec3<R>,
    /// `n · (on_b − on_a)`: negative when the shapes overlap there.
    pub(crate) separation: R,
}

/// A contact manifold: one normal, `len` points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Manifold<R> {
    /// Unit normal from A toward B.
    pub(crate) normal: Vec3<R>,
    /// The points; only `..len` are meaningful (the rest are zero).
    pub(crate) points: [ContactPoint<R>; MAX_POINTS],
    /// Number of points, `1..=MAX_POINTS`.
    pub(crate) len: usize,
}

impl<R: Real> ContactPoint<R> {
    const ZERO: Self = Self { on_a: Vec3::ZERO, on_b: Vec3::ZERO, separation: R::ZERO };
}

impl<R: Real> Manifold<R> {
    /// An empty manifold along `normal` (filled by [`Manifold::push`]).
    fn empty(normal: Vec3<R>) -> Self {
        Self { normal, points: [ContactPoint::ZERO; MAX_POINTS], len: 0 }
    }
    /// Appends a point if its separation is below `margin` and there is
    /// room (callers never offer more than [`MAX_POINTS`]).
    fn push(&mut self, on_a: Vec3<R>, on_b: Vec3<R>, separation: R, margin: R) {
        if separation >= margin {
            return;
        }
        if let Some(p) = self.points.get_mut(self.len) {
            *p = ContactPoint { on_a, on_b, separation };
            self.len += 1;
        }
    }
    /// `Some(self)` if it holds a point.
    fn some(self) -> Option<Self> {
        if self.len > 0 {
            Some(self)
        } else {
            None
        }
    }
    /// The single point pair `(on_a, on_b)` along `normal` with the given
    /// separation, or `None` if it is not below `margin`.
    fn single(normal: Vec3<R>, on_a: Vec3<R>, on_b: Vec3<R>, separation: R, margin: R) -> Option<Self> {
        let mut m = Self::empty(normal);
        m.push(on_a, on_b, separation, margin);
        m.some()
    }
    /// The same contact seen from the other side: B becomes A (normal
    /// negated, points swapped, separations unchanged).
    fn flipped(mut self) -> Self {
        self.normal = -self.normal;
        for p in self.points.iter_mut() {
            core::mem::swap(&mut p.on_a, &mut p.on_b);
        }
        self
    }
    /// A manifold computed in a local frame, moved to the world by the pose
    /// `(x, q)` of that frame (separations are invariant).
    fn to_world(mut self, x: Vec3<R>, q: Quat<R>) -> Self {
        self.normal = q.mul_vec3(self.normal);
        for p in self.points.iter_mut().take(self.len) {
            p.on_a = x + q.mul_vec3(p.on_a);
            p.on_b = x + q.mul_vec3(p.on_b);
        }
        self
    }
    /// The meaningful points.
    pub(crate) fn points(&self) -> &[ContactPoint<R>] {
        self.points.get(..self.len).unwrap_or(&[])
    }
}

/// The contact manifold of shape `a` at pose `(xa, qa)` and shape `b` at
/// `(xb, qb)`, or `None` if they are at least `margin` apart.
///
/// Shapes are not validated here: a sphere of radius 0 is a point (see
/// [`collide_point`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn collide<R: Real>(
    a: &BodyShape<R>,
    xa: Vec3<R>,
    qa: Quat<R>,
    b: &BodyShape<R>,
    xb: Vec3<R>,
    qb: Quat<R>,
    margin: R,
) -> Option<Manifold<R>> {
    use BodyShape::{Capsule, Cuboid, Sphere};
    match (*a, *b) {
        (Sphere { radius: ra }, Sphere { radius: rb }) => sphere_sphere(xa, ra, xb, rb, margin),
        (Sphere { radius }, Cuboid { half_extents }) => sphere_box(xa, radius, xb, qb, half_extents, margin),
        (Cuboid { half_extents }, Sphere { radius }) => {
            sphere_box(xb, radius, xa, qa, half_extents, margin).map(Manifold::flipped)
        }
        (Sphere { radius: ra }, Capsule { radius: rb, half_height }) => {
            sphere_capsule(xa, ra, xb, qb, rb, half_height, margin)
        }
        (Capsule { radius: ra, half_height }, Sphere { radius: rb }) => {
            sphere_capsule(xb, rb, xa, qa, ra, half_height, margin).map(Manifold::flipped)
        }
        (Capsule { radius: ra, half_height: ha }, Capsule { radius: rb, half_height: hb }) => {
            capsule_capsule(xa, qa, ra, ha, xb, qb, rb, hb, margin)
        }
        // Being written (issue 4): box–box, capsule–box.
        _ => None,
    }
}

/// A point (radius 0) or small sphere of radius `r` at `p` against `shape`
/// at `(x, q)`: A is the point, so `on_a` is on the sphere and the normal
/// points from the point toward the shape. For particles.
pub(crate) fn collide_point<R: Real>(
    p: Vec3<R>,
    r: R,
    shape: &BodyShape<R>,
    x: Vec3<R>,
    q: Quat<R>,
    margin: R,
) -> Option<Manifold<R>> {
    collide(&BodyShape::Sphere { radius: r }, p, Quat::IDENTITY, shape, x, q, margin)
}

// ---------------------------------------------------------------------------
// Tolerances (functions of the scalar: constants go through `Real`).

/// Shortest vector a direction is taken from: 1 µm, or one LSB of fixed
/// point ([`degenerate_length`]). Shorter: the pair's fallback normal.
#[inline]
fn len_eps<R: Real>() -> R {
    degenerate_length()
}

/// `1 − (û_a·û_b)² = sin²θ` below which two segments count as parallel
/// for their closest points (θ < 0.57°): the unconstrained solve
/// `(c − b f)/(1 − b²)` would divide by ~0, so the middle of the
/// overlap of their projections is taken instead (Ericson, *Real-Time
/// Collision Detection*, §5.1.9, which takes an end).
#[inline]
fn segment_parallel_sin2<R: Real>() -> R {
    R::from_ratio(1, 10_000)
}

/// `sin²θ` below which a capsule counts as lying along another capsule or
/// along a box face (θ < 5.7°), so the manifold gets two points (the ends
/// of the overlap) instead of one; a point of a tilted capsule that rises
/// above the margin is dropped by the margin test anyway.
#[inline]
fn lying_sin2<R: Real>() -> R {
    R::from_ratio(1, 100)
}

// ---------------------------------------------------------------------------
// Small vector helpers (components by index without panicking paths).

#[inline]
fn comp<R: Real>(v: Vec3<R>, k: usize) -> R {
    match k {
        0 => v.x,
        1 => v.y,
        _ => v.z,
    }
}

#[inline]
fn with_comp<R: Real>(mut v: Vec3<R>, k: usize, value: R) -> Vec3<R> {
    match k {
        0 => v.x = value,
        1 => v.y = value,
        _ => v.z = value,
    }
    v
}

#[inline]
fn unit_axis<R: Real>(k: usize) -> Vec3<R> {
    match k {
        0 => Vec3::X,
        1 => Vec3::Y,
        _ => Vec3::Z,
    }
}

/// `+1` for `x ≥ 0`, `−1` otherwise (so an exact 0 picks `+`).
#[inline]
fn sign<R: Real>(x: R) -> R {
    if x < R::ZERO {
        -R::ONE
    } else {
        R::ONE
    }
}

/// `v` clamped into the box `[−e, e]`.
#[inline]
fn clamp_box<R: Real>(v: Vec3<R>, e: Vec3<R>) -> Vec3<R> {
    Vec3::new(v.x.clamp(-e.x, e.x), v.y.clamp(-e.y, e.y), v.z.clamp(-e.z, e.z))
}

/// The parameters `(s, t)` of the closest points of the segments
/// `{s û_a : |s| ≤ h_a}` and `{d + t û_b : |t| ≤ h_b}` (unit directions).
///
/// Minimising `|s û_a − d − t û_b|²` gives `s (1 − b²) = c − b f` with
/// `b = û_a·û_b`, `c = û_a·d`, `f = û_b·d`; `s` is clamped, `t = b s − f`
/// clamped, and `s = b t + c` clamped again (Ericson §5.1.9: exact for
/// two segments, since the problem is a convex quadratic on a rectangle).
/// Parallel segments (`1 − b² <` [`segment_parallel_sin2`]) take the
/// middle of the overlap of B's projection onto A's line instead, so a
/// lying capsule gets a centred point and nothing divides by ~0.
fn segment_params<R: Real>(ua: Vec3<R>, ha: R, d: Vec3<R>, ub: Vec3<R>, hb: R) -> (R, R) {
    let b = ua.dot(ub);
    let c = ua.dot(d);
    let f = ub.dot(d);
    let denom = R::ONE - b * b;
    let s0 = if denom > segment_parallel_sin2() {
        (c - b * f) / denom
    } else {
        let half = hb * b.abs();
        let lo = (c - half).max(-ha);
        let hi = (c + half).min(ha);
        (lo + hi) * R::HALF
    };
    let s0 = s0.clamp(-ha, ha);
    let t = (b * s0 - f).clamp(-hb, hb);
    let s = (b * t + c).clamp(-ha, ha);
    (s, t)
}

// ---------------------------------------------------------------------------
// Round shapes: sphere–sphere, sphere–capsule, capsule–capsule.

/// Two spheres: the normal along the centre line; coincident centres
/// (closer than [`len_eps`]) fall back to world `+y`.
fn sphere_sphere<R: Real>(xa: Vec3<R>, ra: R, xb: Vec3<R>, rb: R, margin: R) -> Option<Manifold<R>> {
    let d = xb - xa;
    let dist = d.length();
    let n = if dist > len_eps() { d / dist } else { Vec3::Y };
    let sep = n.dot(d) - ra - rb;
    Manifold::single(n, xa + n * ra, xb - n * rb, sep, margin)
}

/// Sphere (A, centre `c`, radius `r`) against a box (B at `(x, q)`, half
/// extents `e`), in the box's frame. Outside: the normal from the sphere
/// centre toward the closest point of the box. Centre inside the box (or
/// within [`len_eps`] of its surface): the face of least depth
/// `e_k − |c_k|` (ties: lower axis; sign of `c_k`, `+` at 0), so the sphere
/// is pushed out through the nearest face; a centre exactly at the box's
/// centre is pushed out through the box's `+x` face.
fn sphere_box<R: Real>(c: Vec3<R>, r: R, x: Vec3<R>, q: Quat<R>, e: Vec3<R>, margin: R) -> Option<Manifold<R>> {
    let cl = q.conjugate().mul_vec3(c - x);
    let on_box = clamp_box(cl, e);
    let w = on_box - cl; // sphere centre → box, box frame
    let dist = w.length();
    // The manifold is built with A = box (normal box → sphere) and flipped.
    let m = if dist > len_eps() {
        let n = -(w / dist);
        Manifold::single(n, on_box, cl - n * r, dist - r, margin)
    } else {
        let mut k = 0;
        let mut best = e.x - cl.x.abs();
        for j in 1..3 {
            let depth = comp(e, j) - comp(cl, j).abs();
            if depth < best {
                best = depth;
                k = j;
            }
        }
        let s = sign(comp(cl, k));
        let n = unit_axis::<R>(k) * s;
        let on_face = with_comp(on_box, k, s * comp(e, k));
        Manifold::single(n, on_face, cl - n * r, -best - r, margin)
    };
    m.map(|m| m.to_world(x, q).flipped())
}

/// Sphere (A, centre `c`, radius `ra`) against a capsule (B at `(x, q)`):
/// the sphere against the closest point of the capsule's axis segment. A
/// centre on the segment (within [`len_eps`]) falls back to the normal
/// along the capsule's body `+x` (the sphere is pushed out along `−x`).
fn sphere_capsule<R: Real>(c: Vec3<R>, ra: R, x: Vec3<R>, q: Quat<R>, rb: R, h: R, margin: R) -> Option<Manifold<R>> {
    let u = q.mul_vec3(Vec3::Y);
    let d = c - x; // sphere centre from the capsule centre
    let t = u.dot(d).clamp(-h, h);
    let w = u * t - d; // sphere centre → closest axis point
    let dist = w.length();
    let n = if dist > len_eps() { w / dist } else { q.mul_vec3(Vec3::X) };
    let sep = n.dot(w) - ra - rb;
    let axis_point = x + u * t;
    Manifold::single(n, c + n * ra, axis_point - n * rb, sep, margin)
}

/// Two capsules: the closest points of their axis segments
/// ([`segment_params`]), the normal between them. Segments that cross
/// (within [`len_eps`]) fall back to `±(û_a × û_b)` (signed toward B's
/// centre, `+` if level), and coincident parallel axes to A's body `+x`.
///
/// Near-parallel segments (`sin²θ <` [`lying_sin2`]) whose projections onto
/// A's axis overlap give two points, at the two ends of that overlap (each
/// paired with the closest point of B's axis), with the one normal; else
/// one point.
#[allow(clippy::too_many_arguments)]
fn capsule_capsule<R: Real>(
    xa: Vec3<R>,
    qa: Quat<R>,
    ra: R,
    ha: R,
    xb: Vec3<R>,
    qb: Quat<R>,
    rb: R,
    hb: R,
    margin: R,
) -> Option<Manifold<R>> {
    let ua = qa.mul_vec3(Vec3::Y);
    let ub = qb.mul_vec3(Vec3::Y);
    let d = xb - xa; // everything relative to A's centre
    let (s, t) = segment_params(ua, ha, d, ub, hb);
    let w = d + ub * t - ua * s;
    let dist = w.length();
    let cross = ua.cross(ub);
    let cross_len = cross.length();
    let n = if dist > len_eps() {
        w / dist
    } else if cross_len > R::from_ratio(1, 1000) {
        let n = cross / cross_len;
        if n.dot(d) < R::ZERO {
            -n
        } else {
            n
        }
    } else {
        qa.mul_vec3(Vec3::X)
    };
    let b = ua.dot(ub);
    let f = ub.dot(d);
    let mut m = Manifold::empty(n);
    let point = |s: R, t: R, m: &mut Manifold<R>| {
        let pa = ua * s;
        let pb = d + ub * t;
        let sep = n.dot(pb - pa) - ra - rb;
        m.push(xa + pa + n * ra, xa + pb - n * rb, sep, margin);
    };
    if R::ONE - b * b < lying_sin2() {
        let c = ua.dot(d);
        let half = hb * b.abs();
        let lo = (c - half).max(-ha);
        let hi = (c + half).min(ha);
        if hi - lo > len_eps() {
            for s_end in [lo, hi] {
                point(s_end, (b * s_end - f).clamp(-hb, hb), &mut m);
            }
            return m.some();
        }
    }
    point(s, t, &mut m);
    m.some()
}

#[cfg(test)]
mod tests;
