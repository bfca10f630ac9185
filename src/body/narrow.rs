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

use super::shape::BodyShape;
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
    /// A manifold of the single point pair `(on_a, on_b)` along `normal`.
    fn single(normal: Vec3<R>, on_a: Vec3<R>, on_b: Vec3<R>) -> Self {
        let mut points = [ContactPoint::ZERO; MAX_POINTS];
        points[0] = ContactPoint { on_a, on_b, separation: normal.dot(on_b - on_a) };
        Self { normal, points, len: 1 }
    }
    /// The meaningful points.
    pub(crate) fn points(&self) -> &[ContactPoint<R>] {
        self.points.get(..self.len).unwrap_or(&[])
    }
}

/// The contact manifold of shape `a` at pose `(xa, qa)` and shape `b` at
/// `(xb, qb)`, or `None` if they are at least `margin` apart.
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
    let _ = (qa, qb);
    match (*a, *b) {
        (BodyShape::Sphere { radius: ra }, BodyShape::Sphere { radius: rb }) => sphere_sphere(xa, ra, xb, rb, margin),
        // Other pairs: being written (issue 4).
        _ => None,
    }
}

/// Two spheres: the normal along the centre line (`+y` for coincident
/// centres).
fn sphere_sphere<R: Real>(xa: Vec3<R>, ra: R, xb: Vec3<R>, rb: R, margin: R) -> Option<Manifold<R>> {
    let d = xb - xa;
    let dist = d.length();
    if dist - ra - rb >= margin {
        return None;
    }
    let n = if dist > R::TINY { d * dist.recip() } else { Vec3::Y };
    Some(Manifold::single(n, xa + n * ra, xb - n * rb))
}
