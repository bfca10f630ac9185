//! Static colliders: infinite plane, sphere, oriented box, capsule.
//!
//! A collider is a convex solid with infinite mass that never moves. For a
//! particle at `x` it reports the *closest feature* (`Collider::closest`):
//! the outward unit normal `n` at the surface point nearest to `x` and the
//! signed distance `φ(x)` to the surface (negative inside). The contact built
//! from it is the tangent half-space `n·p ≥ n·x − φ(x) + r`, which, because
//! every shape is convex, contains the (radius-inflated) solid's complement:
//! whatever `p` penetrates the solid also violates the half-space, so a fast
//! particle cannot tunnel through during the substep [PBD07 §3.4, "continuous"
//! collision constraints evaluated along `x → p`].
//!
//! ## Material and the combine rule
//! Particles carry no material, so nothing is combined: a contact with a
//! collider uses the collider's `static_friction` μ_s, `dynamic_friction`
//! μ_d and `restitution` e where they are `Some`, and the world defaults
//! ([`crate::WorldConfig::static_friction`] etc.) where they are `None`.
//! Particle–particle contacts always use the world defaults.

use crate::error::{Error, Result};
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// The geometry of a static collider. Validated (and normalised) by
/// [`crate::World::add_collider`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape<R> {
    /// The half-space `n·x ≥ d` is free; `n` is normalised on insertion
    /// (a zero normal is [`Error::InvalidSize`]).
    Plane {
        /// Outward normal.
        normal: Vec3<R>,
        /// Offset along the normal, m.
        offset: R,
    },
    /// A solid sphere.
    Sphere {
        /// Centre, m.
        center: Vec3<R>,
        /// Radius, m, `> 0`.
        radius: R,
    },
    /// A solid oriented box.
    Box {
        /// Centre, m.
        center: Vec3<R>,
        /// Orientation (body → world). Normalised on insertion, so a
        /// non-unit quaternion is accepted and means the rotation of
        /// `q/|q|`; a (near) zero quaternion is [`Error::InvalidSize`].
        rotation: Quat<R>,
        /// Half extents along the box's own axes, m, each `> 0`.
        half_extents: Vec3<R>,
    },
    /// A solid capsule: every point within `radius` of the segment `a–b`
    /// (`a == b` is a sphere).
    Capsule {
        /// First end of the axis, m.
        a: Vec3<R>,
        /// Second end of the axis, m.
        b: Vec3<R>,
        /// Radius, m, `> 0`.
        radius: R,
    },
}

/// A static collider: a shape and its material (see the module doc for the
/// combine rule).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collider<R> {
    /// Geometry.
    pub shape: Shape<R>,
    /// Static friction μ_s, `≥ 0` (`None`: the world default).
    pub static_friction: Option<R>,
    /// Dynamic friction μ_d, `≥ 0` (`None`: the world default).
    pub dynamic_friction: Option<R>,
    /// Restitution e, `[0, 1]` (`None`: the world default).
    pub restitution: Option<R>,
}

/// The closest feature of a collider to a point: outward unit normal and
/// signed distance (negative inside).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Feature<R> {
    pub(crate) normal: Vec3<R>,
    pub(crate) distance: R,
}

impl<R: Real> Collider<R> {
    /// A collider with the world's default material.
    #[must_use]
    pub fn new(shape: Shape<R>) -> Self {
        Self { shape, static_friction: None, dynamic_friction: None, restitution: None }
    }
    /// Sets the static and dynamic friction coefficients (validated on insertion).
    #[must_use]
    pub fn with_friction(mut self, static_friction: R, dynamic_friction: R) -> Self {
        self.static_friction = Some(static_friction);
        self.dynamic_friction = Some(dynamic_friction);
        self
    }
    /// Sets the restitution (validated on insertion).
    #[must_use]
    pub fn with_restitution(mut self, restitution: R) -> Self {
        self.restitution = Some(restitution);
        self
    }

    /// Checks every field and returns the collider in canonical form (unit
    /// plane normal, unit box rotation).
    ///
    /// Errors: [`Error::NonFinite`] for any NaN/inf, [`Error::InvalidSize`]
    /// for a zero normal, a zero quaternion or a radius / half extent `≤ 0`,
    /// [`Error::InvalidConfig`] for a friction `< 0` or a restitution outside
    /// `[0, 1]`.
    pub(crate) fn validated(self) -> Result<Self> {
        // Every real of the collider, as its state traversal lists them.
        let mut finite = crate::state::AllFinite(true);
        self.write_state(&mut finite);
        if !finite.0 {
            return Err(Error::NonFinite);
        }
        let shape = match self.shape {
            Shape::Plane { normal, offset } => {
                let n = normal.normalize_or_zero();
                if n == Vec3::ZERO {
                    return Err(Error::InvalidSize);
                }
                Shape::Plane { normal: n, offset }
            }
            Shape::Sphere { radius, .. } | Shape::Capsule { radius, .. } => {
                if radius <= R::ZERO {
                    return Err(Error::InvalidSize);
                }
                self.shape
            }
            Shape::Box { center, rotation, half_extents: e } => {
                if e.x <= R::ZERO || e.y <= R::ZERO || e.z <= R::ZERO || rotation.length() <= R::EPSILON {
                    return Err(Error::InvalidSize);
                }
                Shape::Box { center, rotation: rotation.normalize(), half_extents: e }
            }
        };
        let bad_friction = |m: Option<R>| m.is_some_and(|m| m < R::ZERO);
        if bad_friction(self.static_friction)
            || bad_friction(self.dynamic_friction)
            || self.restitution.is_some_and(|e| e < R::ZERO || e > R::ONE)
        {
            return Err(Error::InvalidConfig);
        }
        Ok(Self { shape, ..self })
    }

    /// The closest feature to `x`. Never NaN: where the nearest surface point
    /// is not unique (a particle exactly at a sphere's centre, on a capsule's
    /// axis, or on a box's medial planes) a deterministic normal is chosen:
    /// `up` (the caller passes `−g/|g|`, or `+y` without gravity) for the
    /// sphere, `up` made perpendicular to the axis for the capsule (else `x`,
    /// else `z`), and for the box the face of least penetration, ties broken
    /// in `x, y, z` order and toward `+`.
    pub(crate) fn closest(&self, x: Vec3<R>, up: Vec3<R>) -> Feature<R> {
        let tiny = crate::constants::degenerate_length::<R>();
        match self.shape {
            Shape::Plane { normal, offset } => Feature { normal, distance: normal.dot(x) - offset },
            Shape::Sphere { center, radius } => round(x - center, radius, up, tiny),
            Shape::Capsule { a, b, radius } => {
                let ab = b - a;
                let len2 = ab.length_squared();
                // Closest point on the segment: a + t (b − a), t ∈ [0, 1].
                let t = if len2 > R::TINY { ((x - a).dot(ab) / len2).clamp(R::ZERO, R::ONE) } else { R::ZERO };
                let d = x - (a + ab * t);
                let axis = ab.normalize_or_zero();
                // On the axis: any direction perpendicular to it is a valid
                // normal; take `up` with its axial part removed.
                let mut fallback = up;
                for cand in [up, Vec3::X, Vec3::Z] {
                    let perp = (cand - axis * axis.dot(cand)).normalize_or_zero();
                    if perp != Vec3::ZERO {
                        fallback = perp;
                        break;
                    }
                }
                round(d, radius, fallback, tiny)
            }
            Shape::Box { center, rotation, half_extents: e } => {
                // Body frame: q = Rᵀ (x − c).
                let q = rotation.conjugate().mul_vec3(x - center);
                let outside = q.x.abs() > e.x || q.y.abs() > e.y || q.z.abs() > e.z;
                let (n_local, distance) = if outside {
                    let diff = q - q.clamp(-e, e);
                    let len = diff.length();
                    if len > tiny {
                        (diff * len.recip(), len)
                    } else {
                        box_face(q, e)
                    }
                } else {
                    box_face(q, e)
                };
                Feature { normal: rotation.mul_vec3(n_local), distance }
            }
        }
    }
    /// The most bytes [`Collider::write_state`] writes for any shape (keep in
    /// sync with it): tag, the largest shape (a box: 10 scalars), three optional materials.
    pub(crate) const MAX_STATE_BYTES: usize = 1 + 10 * R::BYTES + 3 * (1 + R::BYTES);
    /// Reads what [`Collider::write_state`] wrote. It must pass the same
    /// checks as [`crate::World::add_collider`]; the stored values are kept
    /// bit for bit (a plane's normal or a box's rotation is not
    /// re-normalised, which could round differently and break the byte-exact
    /// round trip).
    pub(crate) fn read_state(r: &mut StateReader<'_>) -> core::result::Result<Self, RestoreError> {
        let shape = match r.get_u8()? {
            1 => Shape::Plane { normal: r.get_vec3()?, offset: r.get_real()? },
            2 => Shape::Sphere { center: r.get_vec3()?, radius: r.get_real()? },
            3 => Shape::Box { center: r.get_vec3()?, rotation: r.get_quat()?, half_extents: r.get_vec3()? },
            4 => Shape::Capsule { a: r.get_vec3()?, b: r.get_vec3()?, radius: r.get_real()? },
            _ => return Err(RestoreError::InvalidTag),
        };
        let mut m = [None; 3];
        for slot in m.iter_mut() {
            if r.get_bool()? {
                *slot = Some(r.get_real()?);
            }
        }
        let c = Self { shape, static_friction: m[0], dynamic_friction: m[1], restitution: m[2] };
        c.validated().map_err(RestoreError::Invalid)?;
        Ok(c)
    }
    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        match self.shape {
            Shape::Plane { normal, offset } => {
                s.put_u8(1);
                s.put_vec3(normal);
                s.put_real(offset);
            }
            Shape::Sphere { center, radius } => {
                s.put_u8(2);
                s.put_vec3(center);
                s.put_real(radius);
            }
            Shape::Box { center, rotation, half_extents } => {
                s.put_u8(3);
                s.put_vec3(center);
                s.put_quat(rotation);
                s.put_vec3(half_extents);
            }
            Shape::Capsule { a, b, radius } => {
                s.put_u8(4);
                s.put_vec3(a);
                s.put_vec3(b);
                s.put_real(radius);
            }
        }
        for m in [self.static_friction, self.dynamic_friction, self.restitution] {
            match m {
                None => s.put_u8(0),
                Some(v) => {
                    s.put_u8(1);
                    s.put_real(v);
                }
            }
        }
    }
}

/// Sphere-like feature: `d` from the closest core point, core radius `r`.
#[inline]
fn round<R: Real>(d: Vec3<R>, radius: R, fallback: Vec3<R>, tiny: R) -> Feature<R> {
    let len = d.length();
    if len > tiny {
        Feature { normal: d * len.recip(), distance: len - radius }
    } else {
        Feature { normal: fallback, distance: -radius }
    }
}

/// The face of a box nearest to a body-frame point `q` on or inside it:
/// the axis with the least `e_k − |q_k|`, signed like `q_k` (`+` at 0).
#[inline]
fn box_face<R: Real>(q: Vec3<R>, e: Vec3<R>) -> (Vec3<R>, R) {
    let depth = [e.x - q.x.abs(), e.y - q.y.abs(), e.z - q.z.abs()];
    let comp = [q.x, q.y, q.z];
    let mut k = 0;
    for j in 1..3 {
        if depth[j] < depth[k] {
            k = j;
        }
    }
    let s = if comp[k] < R::ZERO { -R::ONE } else { R::ONE };
    let axis = [Vec3::X, Vec3::Y, Vec3::Z][k];
    (axis * s, -depth[k])
}
