//! A 3×3 matrix generic over the scalar, column-major, with glam's names.

use super::Vec3;
use crate::real::Real;
use core::ops::{Add, Mul};

/// A 3×3 matrix stored as three columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<R> {
    /// First column.
    pub x_axis: Vec3<R>,
    /// Second column.
    pub y_axis: Vec3<R>,
    /// Third column.
    pub z_axis: Vec3<R>,
}

impl<R: Real> Default for Mat3<R> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<R: Real> Mat3<R> {
    /// All zeros.
    pub const ZERO: Self = Self { x_axis: Vec3::ZERO, y_axis: Vec3::ZERO, z_axis: Vec3::ZERO };
    /// The identity.
    pub const IDENTITY: Self = Self { x_axis: Vec3::X, y_axis: Vec3::Y, z_axis: Vec3::Z };

    /// A matrix from its three columns.
    #[inline]
    #[must_use]
    pub const fn from_cols(x_axis: Vec3<R>, y_axis: Vec3<R>, z_axis: Vec3<R>) -> Self {
        Self { x_axis, y_axis, z_axis }
    }
    /// The diagonal matrix `diag(d)`.
    #[inline]
    #[must_use]
    pub fn from_diagonal(d: Vec3<R>) -> Self {
        Self::from_cols(
            Vec3::new(d.x, R::ZERO, R::ZERO),
            Vec3::new(R::ZERO, d.y, R::ZERO),
            Vec3::new(R::ZERO, R::ZERO, d.z),
        )
    }
    /// The cross-product matrix `[v]×`, with `[v]× u = v × u`.
    #[must_use]
    pub fn skew(v: Vec3<R>) -> Self {
        let z = R::ZERO;
        Self::from_cols(Vec3::new(z, v.z, -v.y), Vec3::new(-v.z, z, v.x), Vec3::new(v.y, -v.x, z))
    }
    /// Row `i` (0..3) as a vector.
    #[inline]
    #[must_use]
    pub fn row(&self, i: usize) -> Vec3<R> {
        match i {
            0 => Vec3::new(self.x_axis.x, self.y_axis.x, self.z_axis.x),
            1 => Vec3::new(self.x_axis.y, self.y_axis.y, self.z_axis.y),
            _ => Vec3::new(self.x_axis.z, self.y_axis.z, self.z_axis.z),
        }
    }
    /// The transpose.
    #[must_use]
    pub fn transpose(&self) -> Self {
        Self::from_cols(self.row(0), self.row(1), self.row(2))
    }
    /// `M v`.
    #[inline]
    #[must_use]
    pub fn mul_vec3(&self, v: Vec3<R>) -> Vec3<R> {
        self.x_axis * v.x + self.y_axis * v.y + self.z_axis * v.z
    }
    /// `M N`.
    #[must_use]
    pub fn mul_mat3(&self, o: &Self) -> Self {
        Self::from_cols(self.mul_vec3(o.x_axis), self.mul_vec3(o.y_axis), self.mul_vec3(o.z_axis))
    }
    /// Every entry scaled by `s`.
    #[must_use]
    pub fn mul_scalar(&self, s: R) -> Self {
        Self::from_cols(self.x_axis * s, self.y_axis * s, self.z_axis * s)
    }
    /// The determinant.
    #[inline]
    #[must_use]
    pub fn determinant(&self) -> R {
        self.x_axis.dot(self.y_axis.cross(self.z_axis))
    }
    /// The inverse, or `None` if `|det|` is not above `min_det` (so callers
    /// choose their own degeneracy threshold and never divide by ~0).
    #[must_use]
    pub fn inverse_checked(&self, min_det: R) -> Option<Self> {
        let det = self.determinant();
        if det.abs() <= min_det {
            return None;
        }
        let inv = det.recip();
        // Rows of the inverse are the cross products of pairs of columns.
        let r0 = self.y_axis.cross(self.z_axis) * inv;
        let r1 = self.z_axis.cross(self.x_axis) * inv;
        let r2 = self.x_axis.cross(self.y_axis) * inv;
        Some(Self::from_cols(r0, r1, r2).transpose())
    }
}

impl<R: Real> Add for Mat3<R> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::from_cols(self.x_axis + o.x_axis, self.y_axis + o.y_axis, self.z_axis + o.z_axis)
    }
}

impl<R: Real> Mul<Vec3<R>> for Mat3<R> {
    type Output = Vec3<R>;
    #[inline]
    fn mul(self, v: Vec3<R>) -> Vec3<R> {
        self.mul_vec3(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    type M = Mat3<f32>;
    type V = Vec3<f32>;

    #[test]
    fn products_transpose_and_determinant_match_hand_computed_values() {
        let m = M::from_cols(V::new(1.0, 4.0, 7.0), V::new(2.0, 5.0, 8.0), V::new(3.0, 6.0, 10.0));
        // rows are (1 2 3), (4 5 6), (7 8 10)
        assert_eq!(m.mul_vec3(V::new(1.0, 1.0, 1.0)), V::new(6.0, 15.0, 25.0));
        assert_eq!(m.transpose().mul_vec3(V::X), V::new(1.0, 2.0, 3.0));
        assert_eq!(m.determinant(), -3.0);
        let inv = m.inverse_checked(1e-6).unwrap();
        let id = m.mul_mat3(&inv);
        for (i, e) in [V::X, V::Y, V::Z].into_iter().enumerate() {
            assert!((id.mul_vec3(e) - e).length() < 1e-5, "column {i}");
        }
        assert_eq!(M::ZERO.inverse_checked(0.0), None);
    }

    #[test]
    fn skew_is_the_cross_product() {
        let a = V::new(0.5, -2.0, 3.0);
        let b = V::new(1.5, 0.25, -1.0);
        assert_eq!(M::skew(a).mul_vec3(b), a.cross(b));
        assert_eq!(M::from_diagonal(V::new(2.0, 3.0, 4.0)).mul_vec3(V::ONE), V::new(2.0, 3.0, 4.0));
    }
}
