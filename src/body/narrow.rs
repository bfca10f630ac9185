//! Narrow phase: contact manifolds between two body shapes (PHYSICS.md §6).
//!
//! [`collide`] takes two shapes at their world poses and returns the normal
//! (unit, from A toward B) and up to four contact points, each a point on
//! A's surface and one on B's, with the signed separation
//! `n · (on_b − on_a)` (negative: overlap). Only points whose separation is
//! below `margin` are returned (speculative contacts within the margin);
//! `None` if there are none. [`collide_point`] is the same for a point or
//! small sphere (a particle) against a shape; radius 0 works.
//!
//! | pair            | method                                                        | points                         | degenerate input → fallback normal |
//! |-----------------|---------------------------------------------------------------|--------------------------------|------------------------------------|
//! | sphere–sphere   | centre line                                                   | 1                              | coincident centres → world `+y` |
//! | sphere–box      | closest point of the box (box frame)                          | 1                              | centre inside → out through the nearest face (`+x` at a cube's centre) |
//! | sphere–capsule  | closest point of the axis segment                             | 1                              | centre on the axis → capsule's body `+x` |
//! | capsule–capsule | closest points of the two segments                            | 2 if lying along each other (sin²θ < 1/100) with overlapping projections, else 1 | crossing axes → `±û_a×û_b`; coincident axes → A's body `+x` |
//! | capsule–box     | exact segment–box closest points; 6-axis SAT if the axis touches the box | 2 if lying on a face or along an edge (clipped to it), else 1 | centred → out through the box's `+x` face |
//! | box–box         | 15-axis SAT; face: clip the incident face; edge: closest edge points | face: ≤ 4 (reduced), edge: 1 | identical poses → A's `+` axis of least extent |
//!
//! The mirrored pairs (box–sphere, capsule–sphere, box–capsule) run the
//! pair above and flip the result (normal negated, points swapped), so
//! they are its exact mirror image. Signs of a zero coordinate are `+`,
//! ties go to the lower axis or index.
//!
//! **Reduction** (box–box face contact with more than 4 clipped points,
//! [`reduce`]): the deepest point, the point farthest from it in the face
//! plane, then the points with the largest signed area on either side of
//! the line through those two (together the quadrilateral of largest area
//! on that diagonal). With at most 4 points they stay in clip order.
//!
//! **Axis choice** (both SATs, [`beats`]): A's faces, then B's faces, then
//! edges; a later kind wins only if it separates by more than
//! `5 % · |s| + 0.5 mm` more, so a resting box keeps its face manifold.
//! Edge axes whose cross product is shorter than 1e-3 are skipped.
//!
//! Deterministic: only `+ − × ÷ √` of [`Real`], no FMA, a fixed evaluation
//! order (no iteration to convergence: the segment–box closest point is
//! exact, [`segment_box_param`]), ties broken by the lower index, so the
//! same points come out in the same order on every target and with every
//! scalar. Every division is guarded (directions only from vectors longer
//! than 1 µm / one LSB, [`len_eps`]), so degenerate input yields the
//! fallback normals above, never NaN.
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
        (Cuboid { half_extents: ea }, Cuboid { half_extents: eb }) => box_box(xa, qa, ea, xb, qb, eb, margin),
        (Capsule { radius, half_height }, Cuboid { half_extents }) => {
            capsule_box(xa, qa, radius, half_height, xb, qb, half_extents, margin)
        }
        (Cuboid { half_extents }, Capsule { radius, half_height }) => {
            capsule_box(xb, qb, radius, half_height, xa, qa, half_extents, margin).map(Manifold::flipped)
        }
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

/// `sin²θ` below which a capsule counts as lying along another capsule, a
/// box face or a box edge (θ < 5.7°), so the manifold gets two points (the
/// ends of the overlap) instead of one; a point of a tilted capsule that
/// rises above the margin is dropped by the margin test anyway.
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
    if dist - ra - rb >= margin {
        return None;
    }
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
    if dist - ra - rb >= margin {
        return None;
    }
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
    if dist - ra - rb >= margin {
        // Farther apart than the margin everywhere (this also keeps an
        // overflowing f32 distance from making a zero normal).
        return None;
    }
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

// ---------------------------------------------------------------------------
// Box–box: separating axes, then a clipped face or an edge–edge point.

/// Relative tolerance of the axis choice: a later axis (B's faces after
/// A's, edges after faces) must separate by more than 5 % of the current
/// best's `|s|` plus [`axis_abs_tol`] to win, so that a resting box keeps
/// its face manifold when rounding makes an edge axis or the other face
/// look equally good (ODE's `fudge_factor` 1.05, Box2D's `0.1 · slop`).
#[inline]
fn axis_rel_tol<R: Real>() -> R {
    R::from_ratio(1, 20)
}

/// Absolute part of the axis preference: 0.5 mm (Box2D's
/// `0.1 · b2_linearSlop`).
#[inline]
fn axis_abs_tol<R: Real>() -> R {
    R::from_ratio(1, 2000)
}

/// Edge cross products shorter than this (edges within 0.06° of parallel)
/// are skipped: their axis is (up to rounding) a face axis already tested.
#[inline]
fn edge_eps<R: Real>() -> R {
    R::from_ratio(1, 1000)
}

/// Whether separation `new` beats `old` by the axis tolerance.
#[inline]
fn beats<R: Real>(new: R, old: R) -> bool {
    new > old + old.abs() * axis_rel_tol() + axis_abs_tol()
}

/// Element `k` of a 3-array (`k ≥ 2` is the last), without a panic path.
#[inline]
fn at3<T: Copy>(a: &[T; 3], k: usize) -> T {
    match k {
        0 => a[0],
        1 => a[1],
        _ => a[2],
    }
}

/// The pose of one box in another's frame: its centre and its axes.
#[derive(Clone, Copy, Debug)]
struct Rel<R> {
    t: Vec3<R>,
    axes: [Vec3<R>; 3],
}

impl<R: Real> Rel<R> {
    /// B's pose in A's frame (from a difference of centres, so nothing
    /// squares an absolute coordinate).
    fn new(xa: Vec3<R>, qa: Quat<R>, xb: Vec3<R>, qb: Quat<R>) -> Self {
        let qc = qa.conjugate();
        let qr = qc * qb;
        Self { t: qc.mul_vec3(xb - xa), axes: [qr.mul_vec3(Vec3::X), qr.mul_vec3(Vec3::Y), qr.mul_vec3(Vec3::Z)] }
    }
    /// A's pose in B's frame: the transpose.
    fn inverse(&self) -> Self {
        let [a0, a1, a2] = self.axes;
        let t = self.t;
        Self {
            t: Vec3::new(-t.dot(a0), -t.dot(a1), -t.dot(a2)),
            axes: [Vec3::new(a0.x, a1.x, a2.x), Vec3::new(a0.y, a1.y, a2.y), Vec3::new(a0.z, a1.z, a2.z)],
        }
    }
}

/// Which axis separates two boxes least.
#[derive(Clone, Copy, Debug, PartialEq)]
enum BoxAxis {
    /// Face `k` of A.
    FaceA(usize),
    /// Face `k` of B.
    FaceB(usize),
    /// A's edge direction `i` × B's edge direction `j`.
    Edge(usize, usize),
}

/// Two boxes by the separating axis test over A's 3 face normals, B's 3
/// and the 9 edge cross products (Gottschalk et al. 1996, *OBBTree*;
/// Ericson §4.4.1), in B-relative-to-A coordinates. Any axis separating by
/// at least `margin` → `None`. The axis of largest separation wins, with
/// the preference of [`beats`] (A's faces, then B's, then edges; ties to
/// the lower index).
///
/// A face axis: the reference face is that face of its box (signed toward
/// the other box, `+` if level), the incident face is the other box's face
/// most anti-parallel to it; the incident face's 4 corners are clipped to
/// the reference face's 4 side planes (Sutherland–Hodgman), points below
/// the reference face + margin are kept, each paired with its projection on
/// the reference face, and more than 4 are reduced by [`reduce`]. An edge
/// axis: one point, the closest points of the two supporting edges, the
/// normal the axis itself. A face axis whose clip leaves nothing (the
/// incident face hangs beside the reference face) falls back to the best
/// edge axis.
///
/// Identical boxes at the same pose: every face axis separates by
/// `−(e_a + e_b)`, so A's smallest extent (lowest axis on a tie) wins with
/// the normal along A's `+` axis.
fn box_box<R: Real>(
    xa: Vec3<R>,
    qa: Quat<R>,
    ea: Vec3<R>,
    xb: Vec3<R>,
    qb: Quat<R>,
    eb: Vec3<R>,
    margin: R,
) -> Option<Manifold<R>> {
    let rel = Rel::new(xa, qa, xb, qb);
    let t = rel.t;
    let ax = rel.axes;
    // A's faces: B's radius along A's axis k is Σ_j eb_j |C_kj|.
    let mut best_a = (R::ZERO, 0);
    for k in 0..3 {
        let rb = eb.x * comp(ax[0], k).abs() + eb.y * comp(ax[1], k).abs() + eb.z * comp(ax[2], k).abs();
        let s = comp(t, k).abs() - comp(ea, k) - rb;
        if s >= margin {
            return None;
        }
        if k == 0 || s > best_a.0 {
            best_a = (s, k);
        }
    }
    let mut best_b = (R::ZERO, 0);
    for (j, &aj) in ax.iter().enumerate() {
        let s = t.dot(aj).abs() - comp(eb, j) - ea.dot(aj.abs());
        if s >= margin {
            return None;
        }
        if j == 0 || s > best_b.0 {
            best_b = (s, j);
        }
    }
    let mut best_edge: Option<(R, usize, usize)> = None;
    for i in 0..3 {
        for (j, &bj) in ax.iter().enumerate() {
            let l = unit_axis::<R>(i).cross(bj);
            let len = l.length();
            if len < edge_eps() {
                continue;
            }
            let n = l / len;
            let rb = eb.x * n.dot(ax[0]).abs() + eb.y * n.dot(ax[1]).abs() + eb.z * n.dot(ax[2]).abs();
            let s = t.dot(n).abs() - ea.dot(n.abs()) - rb;
            if s >= margin {
                return None;
            }
            if best_edge.is_none_or(|(b, _, _)| s > b) {
                best_edge = Some((s, i, j));
            }
        }
    }
    let (mut axis, mut best) = (BoxAxis::FaceA(best_a.1), best_a.0);
    if beats(best_b.0, best) {
        (axis, best) = (BoxAxis::FaceB(best_b.1), best_b.0);
    }
    if let Some((s, i, j)) = best_edge {
        if beats(s, best) {
            axis = BoxAxis::Edge(i, j);
        }
    }
    let face = match axis {
        BoxAxis::FaceA(k) => box_face(ea, eb, &rel, k, margin).map(|m| m.to_world(xa, qa)),
        BoxAxis::FaceB(k) => box_face(eb, ea, &rel.inverse(), k, margin).map(|m| m.to_world(xb, qb).flipped()),
        BoxAxis::Edge(..) => None,
    };
    if face.is_some() {
        return face;
    }
    let (_, i, j) = best_edge?;
    box_edge(ea, eb, &rel, i, j, margin).map(|m| m.to_world(xa, qa))
}

/// The face manifold on face `k` of the reference box (half extents `er`,
/// at the origin) with the incident box (`ei`, pose `rel` in the reference
/// frame), in the reference frame; A is the reference box.
fn box_face<R: Real>(er: Vec3<R>, ei: Vec3<R>, rel: &Rel<R>, k: usize, margin: R) -> Option<Manifold<R>> {
    let t = rel.t;
    let ax = &rel.axes;
    let s = sign(comp(t, k));
    let n = unit_axis::<R>(k) * s;
    // Incident face: the axis j most (anti-)parallel to n, on the side
    // facing the reference box.
    let mut j = 0;
    let mut best = comp(ax[0], k).abs();
    for (jj, &a) in ax.iter().enumerate().skip(1) {
        let c = comp(a, k).abs();
        if c > best {
            best = c;
            j = jj;
        }
    }
    let aj = at3(ax, j);
    let sj = if s * comp(aj, k) > R::ZERO { -R::ONE } else { R::ONE };
    let centre = t + aj * (sj * comp(ei, j));
    let (u, w) = ((j + 1) % 3, (j + 2) % 3);
    let du = at3(ax, u) * comp(ei, u);
    let dw = at3(ax, w) * comp(ei, w);
    let mut poly = [Vec3::ZERO; CLIP_MAX];
    poly[0] = centre - du - dw;
    poly[1] = centre + du - dw;
    poly[2] = centre + du + dw;
    poly[3] = centre - du + dw;
    let mut len = 4;
    let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
    for (axis, lim) in [(k1, comp(er, k1)), (k2, comp(er, k2))] {
        for side in [R::ONE, -R::ONE] {
            (poly, len) = clip(&poly, len, axis, side, lim);
        }
    }
    let mut cand = [(Vec3::ZERO, R::ZERO); CLIP_MAX];
    let mut count = 0;
    let top = comp(er, k);
    for &p in poly.iter().take(len) {
        let sep = s * comp(p, k) - top;
        if sep < margin {
            if let Some(c) = cand.get_mut(count) {
                *c = (p, sep);
                count += 1;
            }
        }
    }
    let cand = cand.get(..count).unwrap_or(&[]);
    let (picked, np) = reduce(cand, k1, k2);
    let mut m = Manifold::empty(n);
    for &idx in picked.iter().take(np) {
        if let Some(&(p, sep)) = cand.get(idx) {
            m.push(with_comp(p, k, s * top), p, sep, margin);
        }
    }
    m.some()
}

/// Room for a quadrilateral clipped by four planes (each adds at most one
/// vertex).
const CLIP_MAX: usize = 8;

/// One Sutherland–Hodgman pass: the part of the convex polygon
/// `poly[..len]` where `side · p_k ≤ lim`. An edge crossing the plane
/// contributes its intersection, snapped onto the plane; the divisor
/// `d_p − d_q` is non-zero because the two ends lie on opposite sides.
fn clip<R: Real>(poly: &[Vec3<R>; CLIP_MAX], len: usize, k: usize, side: R, lim: R) -> ([Vec3<R>; CLIP_MAX], usize) {
    let mut out = [Vec3::ZERO; CLIP_MAX];
    let mut n = 0;
    let pts = poly.get(..len).unwrap_or(&[]);
    let mut emit = |p: Vec3<R>, n: &mut usize| {
        if let Some(o) = out.get_mut(*n) {
            *o = p;
            *n += 1;
        }
    };
    for (i, &p) in pts.iter().enumerate() {
        let Some(&q) = pts.get(i + 1).or(pts.first()) else {
            break;
        };
        let dp = side * comp(p, k) - lim;
        let dq = side * comp(q, k) - lim;
        let (p_in, q_in) = (dp <= R::ZERO, dq <= R::ZERO);
        if p_in {
            emit(p, &mut n);
        }
        if p_in != q_in {
            let f = dp / (dp - dq);
            emit(with_comp(p + (q - p) * f, k, side * lim), &mut n);
        }
    }
    (out, n)
}

/// The at most 4 of the candidate points `(p, separation)` a manifold
/// keeps, as indices: all of them if there are at most 4 (in clip order);
/// else the deepest (lowest separation, ties: lower index), the point
/// farthest from it in the face plane (coordinates `k1`, `k2`), and the
/// points farthest on either side of the line through those two (largest
/// positive and most negative signed triangle area), which maximises the
/// quadrilateral with that diagonal (Jolt's `PruneContactPoints`,
/// Gregorius' GDC 2015 contact reduction). A side with no point off the
/// line contributes nothing.
fn reduce<R: Real>(cand: &[(Vec3<R>, R)], k1: usize, k2: usize) -> ([usize; MAX_POINTS], usize) {
    if cand.len() <= MAX_POINTS {
        return ([0, 1, 2, 3], cand.len());
    }
    let plane = |p: Vec3<R>| (comp(p, k1), comp(p, k2));
    let mut i1 = 0;
    let mut deepest = R::MAX;
    for (i, &(_, sep)) in cand.iter().enumerate() {
        if sep < deepest {
            deepest = sep;
            i1 = i;
        }
    }
    let (x1, y1) = cand.get(i1).map_or((R::ZERO, R::ZERO), |&(p, _)| plane(p));
    let mut i2 = i1;
    let mut far = R::ZERO;
    for (i, &(p, _)) in cand.iter().enumerate() {
        let (x, y) = plane(p);
        let d2 = (x - x1) * (x - x1) + (y - y1) * (y - y1);
        if d2 > far {
            far = d2;
            i2 = i;
        }
    }
    if i2 == i1 {
        return ([i1, 0, 0, 0], 1);
    }
    let (x2, y2) = cand.get(i2).map_or((R::ZERO, R::ZERO), |&(p, _)| plane(p));
    let (ex, ey) = (x2 - x1, y2 - y1);
    let (mut i3, mut a3, mut i4, mut a4) = (None, R::ZERO, None, R::ZERO);
    for (i, &(p, _)) in cand.iter().enumerate() {
        let (x, y) = plane(p);
        let area = ex * (y - y1) - ey * (x - x1);
        if area > a3 {
            a3 = area;
            i3 = Some(i);
        }
        if area < a4 {
            a4 = area;
            i4 = Some(i);
        }
    }
    let mut out = [i1, i2, 0, 0];
    let mut n = 2;
    for i in [i3, i4].into_iter().flatten() {
        if let Some(o) = out.get_mut(n) {
            *o = i;
            n += 1;
        }
    }
    (out, n)
}

/// The edge–edge point for the axis `eA_i × eB_j` (A's frame, A at the
/// origin): the axis oriented toward B is the normal; A's edge along `i`
/// through A's corner farthest along `n` (ties `+`), B's edge along `j`
/// through B's corner farthest along `−n` (ties `−`); the closest points of
/// the two edges ([`segment_params`]) are the pair.
fn box_edge<R: Real>(ea: Vec3<R>, eb: Vec3<R>, rel: &Rel<R>, i: usize, j: usize, margin: R) -> Option<Manifold<R>> {
    let t = rel.t;
    let bj = at3(&rel.axes, j);
    let ai = unit_axis::<R>(i);
    let l = ai.cross(bj);
    let len = l.length();
    if len < edge_eps() {
        return None;
    }
    let n = l / len;
    let n = if n.dot(t) < R::ZERO { -n } else { n };
    let mut pa = Vec3::ZERO;
    let mut pb = t;
    for k in 0..3 {
        if k != i {
            pa = with_comp(pa, k, sign(comp(n, k)) * comp(ea, k));
        }
        if k != j {
            let bk = at3(&rel.axes, k);
            pb -= bk * (sign(n.dot(bk)) * comp(eb, k));
        }
    }
    let (s, u) = segment_params(ai, comp(ea, i), pb - pa, bj, comp(eb, j));
    let on_a = pa + ai * s;
    let on_b = pb + bj * u;
    Manifold::single(n, on_a, on_b, n.dot(on_b - on_a), margin)
}

// ---------------------------------------------------------------------------
// Capsule–box.

/// `|n_k|` of a closest-point normal at or above which it counts as the
/// normal of box face `k` (within 2.6°), so a lying capsule may get the
/// two-point face manifold.
#[inline]
fn face_cos<R: Real>() -> R {
    R::from_ratio(999, 1000)
}

/// Which axis separates a capsule's segment and a box least.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SegBoxAxis {
    /// Box face `k`.
    Face(usize),
    /// The segment direction × box edge direction `k`.
    Edge(usize),
}

/// Capsule (A at `(xa, qa)`, radius `r`, half height `h`) against a box (B,
/// half extents `e`), in the box's frame.
///
/// Core outside the box (the exact closest points of the axis segment and
/// the solid box, [`segment_box_param`], farther apart than [`len_eps`]):
/// the normal between them; if it is a face normal (`|n_k| ≥`
/// [`face_cos`]) and the segment lies along that face (`u_k² <`
/// [`lying_sin2`]), the segment is clipped to the face's four side planes
/// and its two ends are the points ([`capsule_on_face`]); if it lies along
/// the box edge it is closest to, the part beside the edge gives two points
/// ([`capsule_along_edge`]); else the closest points are the one point.
///
/// Core touching or inside the box: the separating axis test over the 3
/// face normals and the 3 products `û × e_k` (edge axes within 0.06° of
/// parallel skipped; faces preferred as in [`beats`]). A face axis (signed
/// like the segment centre's coordinate, `+` at 0): the two clipped ends
/// if the capsule lies along it, else the segment end deepest along it
/// (the `−h` end on a tie), paired with its projection on the face
/// (clamped to the face). An edge axis: the closest points of the segment
/// and the box edge supporting that axis. So a capsule centred in a box
/// along its y axis is pushed out through the box's `+x` face (two
/// points; `+` because the centre's x is 0).
#[allow(clippy::too_many_arguments)]
fn capsule_box<R: Real>(
    xa: Vec3<R>,
    qa: Quat<R>,
    r: R,
    h: R,
    xb: Vec3<R>,
    qb: Quat<R>,
    e: Vec3<R>,
    margin: R,
) -> Option<Manifold<R>> {
    let qc = qb.conjugate();
    let c = qc.mul_vec3(xa - xb);
    let u = (qc * qa).mul_vec3(Vec3::Y);
    box_capsule_local(e, c, u, r, h, margin).map(|m| m.to_world(xb, qb).flipped())
}

/// [`capsule_box`] in the box frame with A = the box (normal box → capsule).
fn box_capsule_local<R: Real>(e: Vec3<R>, c: Vec3<R>, u: Vec3<R>, r: R, h: R, margin: R) -> Option<Manifold<R>> {
    let s = segment_box_param(c, u, h, e);
    let p = c + u * s;
    let q = clamp_box(p, e);
    let w = p - q;
    let dist = w.length();
    if dist - r >= margin {
        return None;
    }
    if dist > len_eps() {
        let n = w / dist;
        let mut k = 0;
        let mut nk = n.x.abs();
        for j in 1..3 {
            if comp(n, j).abs() > nk {
                nk = comp(n, j).abs();
                k = j;
            }
        }
        if nk >= face_cos() {
            if let Some(m) = capsule_on_face(e, c, u, r, h, k, sign(comp(n, k)), margin) {
                return Some(m);
            }
        } else if let Some(m) = capsule_along_edge(e, c, u, r, h, n, margin) {
            return Some(m);
        }
        return Manifold::single(n, q, p - n * r, dist - r, margin);
    }
    // The axis segment touches the box: least-separating axis.
    let mut face = (R::ZERO, 0);
    for k in 0..3 {
        let s = comp(c, k).abs() - h * comp(u, k).abs() - comp(e, k);
        if s >= margin + r {
            return None;
        }
        if k == 0 || s > face.0 {
            face = (s, k);
        }
    }
    let mut axis = SegBoxAxis::Face(face.1);
    let mut best_edge: Option<(R, usize)> = None;
    for k in 0..3 {
        let l = u.cross(unit_axis(k));
        let len = l.length();
        if len < edge_eps() {
            continue;
        }
        let nl = l / len;
        let s = c.dot(nl).abs() - e.dot(nl.abs());
        if best_edge.is_none_or(|(b, _)| s > b) {
            best_edge = Some((s, k));
        }
    }
    if let Some((s, k)) = best_edge {
        if beats(s, face.0) {
            axis = SegBoxAxis::Edge(k);
        }
    }
    match axis {
        SegBoxAxis::Face(k) => {
            let sk = sign(comp(c, k));
            if let Some(m) = capsule_on_face(e, c, u, r, h, k, sk, margin) {
                return Some(m);
            }
            let uk = sk * comp(u, k);
            let s_end = if uk < R::ZERO { h } else { -h };
            let pt = c + u * s_end;
            let nf = unit_axis::<R>(k) * sk;
            let on_box = with_comp(clamp_box(pt, e), k, sk * comp(e, k));
            Manifold::single(nf, on_box, pt - nf * r, sk * comp(pt, k) - comp(e, k) - r, margin)
        }
        SegBoxAxis::Edge(k) => {
            let ak = unit_axis::<R>(k);
            let l = u.cross(ak);
            let n = l / l.length();
            let n = if c.dot(n) < R::ZERO { -n } else { n };
            let mut pe = Vec3::ZERO;
            for m in 0..3 {
                if m != k {
                    pe = with_comp(pe, m, sign(comp(n, m)) * comp(e, m));
                }
            }
            let (se, sc) = segment_params(ak, comp(e, k), c - pe, u, h);
            let on_box = pe + ak * se;
            let pc = c + u * sc;
            Manifold::single(n, on_box, pc - n * r, n.dot(pc - on_box) - r, margin)
        }
    }
}

/// A capsule lying along box face `k` (side `sk`): if `u_k² <`
/// [`lying_sin2`], the part of the segment over the face (clipped to the
/// slabs `|c_m + s u_m| ≤ e_m` of the two other axes) gives a point at
/// each end, with the face normal; `None` if the capsule does not lie
/// along the face, the clipped part is shorter than [`len_eps`], or both
/// ends are above the margin.
#[allow(clippy::too_many_arguments)]
fn capsule_on_face<R: Real>(
    e: Vec3<R>,
    c: Vec3<R>,
    u: Vec3<R>,
    r: R,
    h: R,
    k: usize,
    sk: R,
    margin: R,
) -> Option<Manifold<R>> {
    let uk = comp(u, k);
    if h <= R::ZERO || uk * uk >= lying_sin2() {
        return None;
    }
    let (mut lo, mut hi) = (-h, h);
    for m in [(k + 1) % 3, (k + 2) % 3] {
        let (um, cm, em) = (comp(u, m), comp(c, m), comp(e, m));
        if um.abs() > R::TINY {
            let (s0, s1) = ((-em - cm) / um, (em - cm) / um);
            lo = lo.max(s0.min(s1));
            hi = hi.min(s0.max(s1));
        } else if cm.abs() > em {
            return None;
        }
    }
    if hi - lo <= len_eps() {
        return None;
    }
    let nf = unit_axis::<R>(k) * sk;
    let top = comp(e, k);
    let mut m = Manifold::empty(nf);
    for s in [lo, hi] {
        let pt = c + u * s;
        let on_box = with_comp(clamp_box(pt, e), k, sk * top);
        m.push(on_box, pt - nf * r, sk * comp(pt, k) - top - r, margin);
    }
    m.some()
}

/// A capsule outside the box lying along a box edge: the closest-point
/// normal `n` is perpendicular to box axis `k` (`|n_k| ≤ 1 −` [`face_cos`],
/// the lowest such axis) and the segment is within 5.7° of it (`1 − u_k² <`
/// [`lying_sin2`]): the part of the segment beside the edge (`|c_k + s u_k|
/// ≤ e_k`) gives a point at each end, each paired with its closest box
/// point, all along `n`. `None` otherwise, so the caller keeps its single
/// closest point.
fn capsule_along_edge<R: Real>(
    e: Vec3<R>,
    c: Vec3<R>,
    u: Vec3<R>,
    r: R,
    h: R,
    n: Vec3<R>,
    margin: R,
) -> Option<Manifold<R>> {
    if h <= R::ZERO {
        return None;
    }
    let mut k = 0;
    let mut nk = n.x.abs();
    for j in 1..3 {
        if comp(n, j).abs() < nk {
            nk = comp(n, j).abs();
            k = j;
        }
    }
    let uk = comp(u, k);
    if nk > R::ONE - face_cos() || R::ONE - uk * uk >= lying_sin2() {
        return None;
    }
    let (ck, ek) = (comp(c, k), comp(e, k));
    let (s0, s1) = ((-ek - ck) / uk, (ek - ck) / uk);
    let lo = s0.min(s1).max(-h);
    let hi = s0.max(s1).min(h);
    if hi - lo <= len_eps() {
        return None;
    }
    let mut m = Manifold::empty(n);
    for s in [lo, hi] {
        let pt = c + u * s;
        let on_box = clamp_box(pt, e);
        m.push(on_box, pt - n * r, n.dot(pt - on_box) - r, margin);
    }
    m.some()
}

/// The parameter `s ∈ [−h, h]` of the point of the segment `c + s û`
/// closest to the solid box `[−e, e]` (exact, no iteration).
///
/// The distance `|p − clamp(p)|` is convex along the segment, and its
/// square is a quadratic `Σ_k (c_k − b_k + s u_k)²` between the parameters
/// where the segment crosses a slab plane `x_k = ±e_k` (up to 6, sorted;
/// `b_k = ±e_k` for the axes outside the slab, found at the piece's
/// middle). Each piece's minimiser `−Σ (c_k − b_k) u_k / Σ u_k²`, clamped to
/// the piece, is a candidate; the closest candidate wins (compared by the
/// distance, not its square, so Q16.16 neither saturates nor rounds small
/// distances to 0), the earlier piece on a tie. A piece on which the
/// segment is inside the box (or moves parallel to the box) takes its
/// start.
fn segment_box_param<R: Real>(c: Vec3<R>, u: Vec3<R>, h: R, e: Vec3<R>) -> R {
    if h <= R::ZERO {
        return R::ZERO;
    }
    let mut br = [R::ZERO; 8];
    br[0] = -h;
    let mut n = 1;
    for k in 0..3 {
        let uk = comp(u, k);
        if uk.abs() <= R::TINY {
            continue;
        }
        let (ck, ek) = (comp(c, k), comp(e, k));
        for bound in [-ek, ek] {
            let s = (bound - ck) / uk;
            if s > -h && s < h {
                if let Some(slot) = br.get_mut(n) {
                    *slot = s;
                    n += 1;
                }
            }
        }
    }
    if let Some(slot) = br.get_mut(n) {
        *slot = h;
        n += 1;
    }
    let pieces = br.get_mut(..n).unwrap_or(&mut []);
    // Insertion sort (at most 8 values; a fixed, data-independent method).
    for i in 1..pieces.len() {
        let mut j = i;
        while j > 0 {
            let (Some(&x0), Some(&x1)) = (pieces.get(j - 1), pieces.get(j)) else {
                break;
            };
            if x0 <= x1 {
                break;
            }
            if let Some([a, b]) = pieces.get_mut(j - 1..=j) {
                core::mem::swap(a, b);
            }
            j -= 1;
        }
    }
    let gap = |s: R| {
        let p = c + u * s;
        (p - clamp_box(p, e)).length()
    };
    let mut best_s = -h;
    let mut best = gap(-h);
    for win in pieces.windows(2) {
        let &[s0, s1] = win else {
            continue;
        };
        if s1 <= s0 {
            continue;
        }
        let mid = c + u * ((s0 + s1) * R::HALF);
        let (mut num, mut den) = (R::ZERO, R::ZERO);
        for k in 0..3 {
            let (v, ek) = (comp(mid, k), comp(e, k));
            let b = if v > ek {
                ek
            } else if v < -ek {
                -ek
            } else {
                continue;
            };
            let uk = comp(u, k);
            num += (comp(c, k) - b) * uk;
            den += uk * uk;
        }
        let s = if den > R::TINY { (-num / den).clamp(s0, s1) } else { s0 };
        let g = gap(s);
        if g < best {
            best = g;
            best_s = s;
        }
    }
    best_s
}

#[cfg(test)]
mod tests;
