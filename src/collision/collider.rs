//! Static colliders: infinite plane, sphere, oriented box, capsule.

use crate::error::{Error, Result};
use crate::math::{Quat, Vec3};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

/// The geometry of a static collider.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape<R> {
    /// The half-space `n·x ≥ d` is free; `n` is normalised on insertion.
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
}

/// A static collider: a shape and its material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collider<R> {
    /// Geometry.
    pub shape: Shape<R>,
    /// Static friction μ_s (`None`: the world default).
    pub static_friction: Option<R>,
    /// Dynamic friction μ_d (`None`: the world default).
    pub dynamic_friction: Option<R>,
    /// Restitution e (`None`: the world default).
    pub restitution: Option<R>,
}

impl<R: Real> Collider<R> {
    /// A collider with the world's default material.
    #[must_use]
    pub fn new(shape: Shape<R>) -> Self {
        Self { shape, static_friction: None, dynamic_friction: None, restitution: None }
    }
    pub(crate) fn validated(self) -> Result<Self> {
        let _ = Quat::<R>::IDENTITY;
        match self.shape {
            Shape::Plane { normal, offset } => {
                if !normal.is_finite() || !offset.is_finite() {
                    return Err(Error::NonFinite);
                }
                let n = normal.normalize_or_zero();
                if n == Vec3::ZERO {
                    return Err(Error::InvalidSize);
                }
                Ok(Self { shape: Shape::Plane { normal: n, offset }, ..self })
            }
            Shape::Sphere { center, radius } => {
                if !center.is_finite() || !radius.is_finite() {
                    return Err(Error::NonFinite);
                }
                if radius <= R::ZERO {
                    return Err(Error::InvalidSize);
                }
                Ok(self)
            }
        }
    }
    /// The most bytes [`Collider::write_state`] writes for any shape (keep in
    /// sync with it): tag, the largest shape, three optional materials.
    pub(crate) const MAX_STATE_BYTES: usize = 1 + 4 * R::BYTES + 3 * (1 + R::BYTES);
    /// Reads what [`Collider::write_state`] wrote. It must pass the same
    /// checks as [`crate::World::add_collider`]; the stored values are kept
    /// bit for bit (a plane's normal is not re-normalised, which could round
    /// differently and break the byte-exact round trip).
    pub(crate) fn read_state(r: &mut StateReader<'_>) -> core::result::Result<Self, RestoreError> {
        let shape = match r.get_u8()? {
            1 => Shape::Plane { normal: r.get_vec3()?, offset: r.get_real()? },
            2 => Shape::Sphere { center: r.get_vec3()?, radius: r.get_real()? },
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
