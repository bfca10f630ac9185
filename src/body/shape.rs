//! Collision shapes of rigid bodies, in body coordinates (centred on the
//! centre of mass; the capsule's axis is body y).

use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;

/// The geometry a body collides with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyShape<R> {
    /// A sphere of `radius` m.
    Sphere {
        /// Radius, m, `> 0`.
        radius: R,
    },
    /// A box with `half_extents` along the body axes, m.
    Cuboid {
        /// Half extents, m, each `> 0`.
        half_extents: Vec3<R>,
    },
    /// A capsule: points within `radius` of the segment from
    /// `(0, −half_height, 0)` to `(0, half_height, 0)`.
    Capsule {
        /// Radius, m, `> 0`.
        radius: R,
        /// Half length of the axis segment, m, `≥ 0`.
        half_height: R,
    },
}

/// Most contact sample points a shape has (the box's corners).
pub(crate) const MAX_SAMPLES: usize = 8;

impl<R: Real> BodyShape<R> {
    pub(crate) fn validated(self) -> Result<Self> {
        let vals: [R; 3] = match self {
            BodyShape::Sphere { radius } => [radius, R::ONE, R::ONE],
            BodyShape::Cuboid { half_extents: e } => [e.x, e.y, e.z],
            BodyShape::Capsule { radius, half_height } => [radius, half_height + R::ONE, R::ONE],
        };
        for v in vals {
            if !v.is_finite() {
                return Err(Error::NonFinite);
            }
            if v <= R::ZERO {
                return Err(Error::InvalidSize);
            }
        }
        if let BodyShape::Capsule { half_height, .. } = self {
            if half_height < R::ZERO {
                return Err(Error::InvalidSize);
            }
        }
        Ok(self)
    }
    /// The points (body frame) and radius a contact against a static
    /// collider is sampled at: the sphere's centre; the capsule's two axis
    /// ends and its middle; the box's eight corners (radius 0), in a fixed
    /// order (x fastest, then y, then z; −before +).
    pub(crate) fn samples(&self) -> ([Vec3<R>; MAX_SAMPLES], usize, R) {
        let mut pts = [Vec3::ZERO; MAX_SAMPLES];
        match *self {
            BodyShape::Sphere { radius } => (pts, 1, radius),
            BodyShape::Capsule { radius, half_height } => {
                pts[0] = Vec3::new(R::ZERO, -half_height, R::ZERO);
                pts[1] = Vec3::new(R::ZERO, half_height, R::ZERO);
                (pts, if half_height > R::ZERO { 3 } else { 1 }, radius)
            }
            BodyShape::Cuboid { half_extents: e } => {
                for (k, p) in pts.iter_mut().enumerate() {
                    let sx = if k & 1 == 0 { -e.x } else { e.x };
                    let sy = if k & 2 == 0 { -e.y } else { e.y };
                    let sz = if k & 4 == 0 { -e.z } else { e.z };
                    *p = Vec3::new(sx, sy, sz);
                }
                (pts, MAX_SAMPLES, R::ZERO)
            }
        }
    }
    /// The radius of [`BodyShape::samples`] alone.
    #[inline]
    pub(crate) fn sample_radius(&self) -> R {
        match *self {
            BodyShape::Sphere { radius } | BodyShape::Capsule { radius, .. } => radius,
            BodyShape::Cuboid { .. } => R::ZERO,
        }
    }
    /// A radius that bounds the shape (for the contact margin).
    pub(crate) fn bounding_radius(&self) -> R {
        match *self {
            BodyShape::Sphere { radius } => radius,
            BodyShape::Capsule { radius, half_height } => radius + half_height,
            BodyShape::Cuboid { half_extents } => half_extents.length(),
        }
    }
}
