//! A quaternion generic over the scalar, with glam's names.
//!
//! Convention: `(x, y, z, w)` with `w` the scalar part; a unit quaternion `q`
//! rotates `v` as `q v q*`. Products compose right to left like matrices:
//! `(a * b).mul_vec3(v) == a.mul_vec3(b.mul_vec3(v))`.

use super::{Mat3, Vec3};
use crate::real::Real;
use core::ops::Mul;

/// A quaternion `x i + y j + z k + w`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Quat<R> {
    /// i component.
    pub x: R,
    /// j component.
    pub y: R,
    /// k component.
    pub z: R,
    /// Scalar component.
    pub w: R,
}

impl<R: Real> Default for Quat<R> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<R: Real> Quat<R> {
    /// The identity rotation.
    pub const IDENTITY: Self = Self { x: R::ZERO, y: R::ZERO, z: R::ZERO, w: R::ONE };

    /// A quaternion from its components (not normalised).
    #[inline]
    #[must_use]
    pub const fn from_xyzw(x: R, y: R, z: R, w: R) -> Self {
        Self { x, y, z, w }
    }
    /// The rotation by `angle` radians about the unit vector `axis`.
    /// A zero axis gives the identity.
    #[must_use]
    pub fn from_axis_angle(axis: Vec3<R>, angle: R) -> Self {
        let a = axis.normalize_or_zero();
        if a == Vec3::ZERO {
            return Self::IDENTITY;
        }
        let (s, c) = (angle * R::HALF).sin_cos();
        Self::from_xyzw(a.x * s, a.y * s, a.z * s, c)
    }
    /// The unit quaternion of a rotation matrix (Shepperd's method: the
    /// largest of `w, x, y, z` is computed from the trace, the others from
    /// off-diagonal sums, so it stays accurate for every rotation).
    #[must_use]
    pub fn from_mat3(m: &Mat3<R>) -> Self {
        let (m00, m11, m22) = (m.x_axis.x, m.y_axis.y, m.z_axis.z);
        // m_rc: row r, column c.
        let (m01, m02) = (m.y_axis.x, m.z_axis.x);
        let (m10, m12) = (m.x_axis.y, m.z_axis.y);
        let (m20, m21) = (m.x_axis.z, m.y_axis.z);
        let one = R::ONE;
        let quarter = R::from_ratio(1, 4);
        let tr = m00 + m11 + m22;
        let q = if tr > R::ZERO {
            let s = (tr + one).sqrt() * R::TWO; // 4w
            let inv = s.recip();
            Self::from_xyzw((m21 - m12) * inv, (m02 - m20) * inv, (m10 - m01) * inv, quarter * s)
        } else if m00 > m11 && m00 > m22 {
            let s = (one + m00 - m11 - m22).sqrt() * R::TWO; // 4x
            let inv = s.recip();
            Self::from_xyzw(quarter * s, (m01 + m10) * inv, (m02 + m20) * inv, (m21 - m12) * inv)
        } else if m11 > m22 {
            let s = (one + m11 - m00 - m22).sqrt() * R::TWO; // 4y
            let inv = s.recip();
            Self::from_xyzw((m01 + m10) * inv, quarter * s, (m12 + m21) * inv, (m02 - m20) * inv)
        } else {
            let s = (one + m22 - m00 - m11).sqrt() * R::TWO; // 4z
            let inv = s.recip();
            Self::from_xyzw((m02 + m20) * inv, (m12 + m21) * inv, quarter * s, (m10 - m01) * inv)
        };
        q.normalize()
    }
    /// The vector part `(x, y, z)`.
    #[inline]
    #[must_use]
    pub fn xyz(self) -> Vec3<R> {
        Vec3::new(self.x, self.y, self.z)
    }
    /// The conjugate `(-x, -y, -z, w)`: the inverse of a unit quaternion.
    #[inline]
    #[must_use]
    pub fn conjugate(self) -> Self {
        Self::from_xyzw(-self.x, -self.y, -self.z, self.w)
    }
    /// Four-component dot product.
    #[inline]
    #[must_use]
    pub fn dot(self, o: Self) -> R {
        self.x * o.x + self.y * o.y + self.z * o.z + self.w * o.w
    }
    /// |q|².
    #[inline]
    #[must_use]
    pub fn length_squared(self) -> R {
        self.dot(self)
    }
    /// |q|.
    #[inline]
    #[must_use]
    pub fn length(self) -> R {
        self.length_squared().sqrt()
    }
    /// The unit quaternion along `self`, or the identity if `self` is
    /// (nearly) zero, so it never produces NaN.
    ///
    /// A quaternion with a component above 2 in magnitude is first divided
    /// by its largest component, so that `|q|²` cannot overflow (f32: ∞, so
    /// `1/|q| = 0`; fixed point: saturation) and the result is unit (found by
    /// the `body_ops` fuzz target: a huge angular correction gave
    /// `|q|² ≈ 1600`). Near-unit quaternions never take that branch, so
    /// their bits are those of the plain formula.
    #[must_use]
    pub fn normalize(self) -> Self {
        let big = self.x.abs().max(self.y.abs()).max(self.z.abs()).max(self.w.abs());
        // Divide (a fixed-point 1/big underflows to 0 for a big component).
        let q =
            if big > R::TWO { Self::from_xyzw(self.x / big, self.y / big, self.z / big, self.w / big) } else { self };
        let l = q.length();
        if l > R::EPSILON {
            let s = l.recip();
            Self::from_xyzw(q.x * s, q.y * s, q.z * s, q.w * s)
        } else {
            Self::IDENTITY
        }
    }
    /// Every component scaled by `s`.
    #[inline]
    #[must_use]
    pub fn scale(self, s: R) -> Self {
        Self::from_xyzw(self.x * s, self.y * s, self.z * s, self.w * s)
    }
    /// Rotates `v` by this (unit) quaternion: `v + 2w (u×v) + 2 u×(u×v)`.
    #[inline]
    #[must_use]
    pub fn mul_vec3(self, v: Vec3<R>) -> Vec3<R> {
        let u = self.xyz();
        let t = u.cross(v) * R::TWO;
        v + t * self.w + u.cross(t)
    }
    /// The rotation matrix of this (unit) quaternion.
    #[must_use]
    pub fn to_mat3(self) -> Mat3<R> {
        let (x, y, z, w) = (self.x, self.y, self.z, self.w);
        let two = R::TWO;
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        Mat3::from_cols(
            Vec3::new(R::ONE - two * (yy + zz), two * (xy + wz), two * (xz - wy)),
            Vec3::new(two * (xy - wz), R::ONE - two * (xx + zz), two * (yz + wx)),
            Vec3::new(two * (xz + wy), two * (yz - wx), R::ONE - two * (xx + yy)),
        )
    }
    /// Whether every component is finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite() && self.w.is_finite()
    }
}

impl<R: Real> core::ops::Add for Quat<R> {
    type Output = Self;
    /// Component-wise sum (used by the integrator `q += h/2 [ω,0] q`).
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::from_xyzw(self.x + o.x, self.y + o.y, self.z + o.z, self.w + o.w)
    }
}

impl<R: Real> Mul for Quat<R> {
    type Output = Self;
    /// Hamilton product.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::from_xyzw(
            self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
            self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    type Q = Quat<f32>;
    type V = Vec3<f32>;

    fn close(a: V, b: V, tol: f32) -> bool {
        (a - b).length() <= tol
    }

    #[test]
    fn axis_angle_rotations_match_hand_computed_table() {
        let h = core::f32::consts::FRAC_PI_2;
        // (axis, angle, v, R v)
        let table = [
            (V::Z, h, V::X, V::Y),
            (V::X, h, V::Y, V::Z),
            (V::Y, h, V::Z, V::X),
            (V::Z, 2.0 * h, V::X, -V::X),
            (V::new(1.0, 1.0, 1.0), 2.0 * core::f32::consts::FRAC_PI_3, V::X, V::Y),
        ];
        for (axis, angle, v, want) in table {
            let q = Q::from_axis_angle(axis, angle);
            assert!(close(q.mul_vec3(v), want, 1e-6), "{axis:?} {angle}");
            assert!(close(q.to_mat3().mul_vec3(v), want, 1e-6));
        }
    }

    #[test]
    fn product_composes_like_matrices_and_conjugate_inverts() {
        let a = Q::from_axis_angle(V::new(0.3, -1.0, 0.2), 0.7);
        let b = Q::from_axis_angle(V::new(1.0, 0.5, 0.0), -1.3);
        let v = V::new(0.2, -0.4, 1.1);
        assert!(close((a * b).mul_vec3(v), a.mul_vec3(b.mul_vec3(v)), 1e-6));
        assert!(close((a * a.conjugate()).xyz(), V::ZERO, 1e-6));
        assert!(((a * a.conjugate()).w - 1.0).abs() < 1e-6);
    }

    #[test]
    fn from_mat3_inverts_to_mat3_for_every_branch() {
        // Angles near 0, π/2 and π about each axis exercise all four branches.
        let axes = [V::X, V::Y, V::Z, V::new(1.0, -2.0, 0.5)];
        for axis in axes {
            for angle in [0.1f32, 1.5, 3.1, -2.9] {
                let q = Q::from_axis_angle(axis, angle);
                let back = Q::from_mat3(&q.to_mat3());
                // q and −q are the same rotation.
                let d = (back.dot(q)).abs();
                assert!((d - 1.0).abs() < 1e-5, "{axis:?} {angle}: {back:?} vs {q:?}");
            }
        }
    }

    #[test]
    fn normalize_of_zero_is_identity() {
        assert_eq!(Q::from_xyzw(0.0, 0.0, 0.0, 0.0).normalize(), Q::IDENTITY);
        let q = Q::from_xyzw(1.0, 2.0, 2.0, 4.0).normalize();
        assert!((q.length() - 1.0).abs() < 1e-6);
        assert_eq!(Q::from_axis_angle(V::ZERO, 1.0), Q::IDENTITY);
    }
}
