//! A 3-vector generic over the scalar, with glam's names.

use crate::real::Real;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A 3-vector of `R` (12 bytes for `f32` and Q16.16, 24 for Q32.32).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Vec3<R> {
    /// x component.
    pub x: R,
    /// y component (up in the canonical scenes).
    pub y: R,
    /// z component.
    pub z: R,
}

impl<R: Real> Vec3<R> {
    /// (0, 0, 0).
    pub const ZERO: Self = Self { x: R::ZERO, y: R::ZERO, z: R::ZERO };
    /// (1, 1, 1).
    pub const ONE: Self = Self { x: R::ONE, y: R::ONE, z: R::ONE };
    /// (1, 0, 0).
    pub const X: Self = Self { x: R::ONE, y: R::ZERO, z: R::ZERO };
    /// (0, 1, 0).
    pub const Y: Self = Self { x: R::ZERO, y: R::ONE, z: R::ZERO };
    /// (0, 0, 1).
    pub const Z: Self = Self { x: R::ZERO, y: R::ZERO, z: R::ONE };

    /// A vector from its components.
    #[inline]
    #[must_use]
    pub const fn new(x: R, y: R, z: R) -> Self {
        Self { x, y, z }
    }
    /// All components equal to `v`.
    #[inline]
    #[must_use]
    pub const fn splat(v: R) -> Self {
        Self { x: v, y: v, z: v }
    }
    /// Dot product, summed in x, y, z order.
    #[inline]
    #[must_use]
    pub fn dot(self, o: Self) -> R {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline]
    #[must_use]
    pub fn cross(self, o: Self) -> Self {
        Self { x: self.y * o.z - self.z * o.y, y: self.z * o.x - self.x * o.z, z: self.x * o.y - self.y * o.x }
    }
    /// |v|².
    #[inline]
    #[must_use]
    pub fn length_squared(self) -> R {
        self.dot(self)
    }
    /// |v| (through [`Real::length3`], which fixed point computes without
    /// saturating the squares).
    #[inline]
    #[must_use]
    pub fn length(self) -> R {
        R::length3(self.x, self.y, self.z)
    }
    /// |v| through [`Real::length3_fast`] (the hot loops; see there).
    #[inline]
    #[must_use]
    pub(crate) fn length_fast(self) -> R {
        R::length3_fast(self.x, self.y, self.z)
    }
    /// The unit vector along `self`, or zero if `self` is (nearly) zero or
    /// its length is not finite (f32: a component beyond ~1.8·10¹⁹ or
    /// infinite; callers handle zero, e.g. with a fallback direction).
    // Out of line on bare metal (flash: one copy instead of one per call
    // site, as `step::clamp_speed`), inline elsewhere; no bit changes.
    #[cfg_attr(not(target_os = "none"), inline)]
    #[cfg_attr(target_os = "none", inline(never))]
    #[must_use]
    pub fn normalize_or_zero(self) -> Self {
        // The plain length. Where it underflows (0), is NaN or overflows (∞)
        // the result is the zero vector, never NaN: `x / ∞` is NaN for an
        // infinite component, such as the difference of two positions near
        // `f32::MAX` (found by the `world_ops` fuzz target: a particle-pair
        // contact normal of (0, NaN, 0)). Fixed point's length saturates.
        let l = self.length_fast();
        if l > R::EPSILON && l.is_finite() {
            // Divide, not multiply by `1/l`: in Q16.16 `1/l` of a 5000 m
            // vector is 13 lsb (±4 %), while `x / l` is rounded once.
            self / l
        } else {
            Self::ZERO
        }
    }
    /// The unit vector along `self`; zero for a (nearly) zero vector, so it
    /// never produces NaN. Same as [`Vec3::normalize_or_zero`].
    #[inline]
    #[must_use]
    pub fn normalize(self) -> Self {
        self.normalize_or_zero()
    }
    /// Component-wise product.
    #[inline]
    #[must_use]
    pub fn mul_elem(self, o: Self) -> Self {
        Self::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
    /// Component-wise minimum.
    #[inline]
    #[must_use]
    pub fn min(self, o: Self) -> Self {
        Self::new(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }
    /// Component-wise maximum.
    #[inline]
    #[must_use]
    pub fn max(self, o: Self) -> Self {
        Self::new(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }
    /// Component-wise clamp.
    #[inline]
    #[must_use]
    pub fn clamp(self, lo: Self, hi: Self) -> Self {
        self.min(hi).max(lo)
    }
    /// Component-wise absolute value.
    #[inline]
    #[must_use]
    pub fn abs(self) -> Self {
        Self::new(self.x.abs(), self.y.abs(), self.z.abs())
    }
    /// Whether every component is finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// `self` with its length limited to `max` (direction kept).
    #[inline]
    #[must_use]
    pub fn clamp_length_max(self, max: R) -> Self {
        // `length()` (wide in fixed point), not `length_squared() > max²`,
        // which saturates in Q16.16 above ~181.
        if self.length() > max {
            self.normalize_or_zero() * max
        } else {
            self
        }
    }
    /// Components as an array `[x, y, z]`.
    #[inline]
    #[must_use]
    pub fn to_array(self) -> [R; 3] {
        [self.x, self.y, self.z]
    }
}

impl<R: Real> Add for Vec3<R> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl<R: Real> Sub for Vec3<R> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl<R: Real> Mul<R> for Vec3<R> {
    type Output = Self;
    #[inline]
    fn mul(self, s: R) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}
impl<R: Real> Div<R> for Vec3<R> {
    type Output = Self;
    #[inline]
    fn div(self, s: R) -> Self {
        Self::new(self.x / s, self.y / s, self.z / s)
    }
}
impl<R: Real> Neg for Vec3<R> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}
impl<R: Real> AddAssign for Vec3<R> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<R: Real> SubAssign for Vec3<R> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<R: Real> MulAssign<R> for Vec3<R> {
    #[inline]
    fn mul_assign(&mut self, s: R) {
        *self = *self * s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    type V = Vec3<f32>;

    #[test]
    fn dot_cross_length_match_hand_computed_values() {
        // (a, b, a·b, a×b)
        let table = [
            (V::new(1.0, 0.0, 0.0), V::new(0.0, 1.0, 0.0), 0.0, V::new(0.0, 0.0, 1.0)),
            (V::new(1.0, 2.0, 3.0), V::new(4.0, 5.0, 6.0), 32.0, V::new(-3.0, 6.0, -3.0)),
            (V::new(-2.0, 0.5, 1.0), V::new(2.0, -0.5, -1.0), -5.25, V::new(0.0, 0.0, 0.0)),
        ];
        for (a, b, d, c) in table {
            assert_eq!(a.dot(b), d);
            assert_eq!(a.cross(b), c);
        }
        assert_eq!(V::new(3.0, 4.0, 12.0).length(), 13.0);
        assert_eq!(V::new(3.0, 4.0, 12.0).length_squared(), 169.0);
    }

    #[test]
    fn normalize_of_zero_is_zero_not_nan() {
        assert_eq!(V::ZERO.normalize(), V::ZERO);
        let n = V::new(0.0, 3.0, 4.0).normalize();
        assert!((n.length() - 1.0).abs() < 1e-6);
        assert_eq!(n, V::new(0.0, 0.6, 0.8));
    }

    #[test]
    fn normalize_of_an_overflowed_length_is_zero_not_nan() {
        // |v| overflows f32 for each (the last two have an infinite
        // component: the difference of two positions near f32::MAX).
        for v in [
            V::new(0.0, 1e20, 0.0),
            V::new(f32::MAX, -f32::MAX, 1.0),
            V::new(0.0, f32::INFINITY, 0.0),
            V::new(-f32::INFINITY, 5.0, f32::INFINITY),
            V::new(f32::NAN, 1.0, 0.0),
        ] {
            assert_eq!(v.normalize(), V::ZERO, "{v:?}");
        }
        // The largest vectors whose length is finite keep their direction.
        let n = V::new(3e18, 4e18, 0.0).normalize();
        assert!((n - V::new(0.6, 0.8, 0.0)).length() < 1e-6, "{n:?}");
    }

    #[test]
    fn clamp_length_max_keeps_direction() {
        let v = V::new(0.0, 30.0, 40.0).clamp_length_max(5.0);
        assert!((v.length() - 5.0).abs() < 1e-5);
        assert!((v.y / v.z - 0.75).abs() < 1e-6);
        assert_eq!(V::new(1.0, 0.0, 0.0).clamp_length_max(5.0), V::X);
    }
}
