//! Mass properties of the body shapes, and principal axes of a full
//! inertia tensor.
//!
//! A body's origin is its centre of mass and its axes are its principal
//! axes, so the body-frame inertia is diagonal [PHYSICS.md §1]. Shapes below
//! are centred on the origin; the box, capsule and cylinder have their
//! long/height axis along body y.

use crate::error::{Error, Result};
use crate::math::{Mat3, Quat, Vec3};
use crate::real::Real;

/// Mass and diagonal body-frame inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties<R> {
    /// Mass, kg (`> 0`).
    pub mass: R,
    /// Principal moments of inertia about the body axes, kg·m² (each `> 0`).
    pub inertia: Vec3<R>,
}

fn check_positive<R: Real>(vals: &[R]) -> Result<()> {
    for &v in vals {
        if !v.is_finite() {
            return Err(Error::NonFinite);
        }
        if v <= R::ZERO {
            return Err(Error::InvalidSize);
        }
    }
    Ok(())
}

fn from_density<R: Real>(volume: R, density: R) -> Result<R> {
    let m = volume * density;
    if !m.is_finite() {
        return Err(Error::NonFinite);
    }
    if m <= R::ZERO {
        return Err(Error::InvalidMass);
    }
    Ok(m)
}

impl<R: Real> MassProperties<R> {
    /// From an explicit mass and principal moments (validated).
    pub fn new(mass: R, inertia: Vec3<R>) -> Result<Self> {
        if !mass.is_finite() || !inertia.is_finite() {
            return Err(Error::NonFinite);
        }
        if mass <= R::ZERO || inertia.x <= R::ZERO || inertia.y <= R::ZERO || inertia.z <= R::ZERO {
            return Err(Error::InvalidMass);
        }
        Ok(Self { mass, inertia })
    }
    /// A solid sphere of radius `r`: `I = 2/5 m r²`.
    pub fn sphere(radius: R, density: R) -> Result<Self> {
        check_positive(&[radius, density])?;
        let pi = pi::<R>();
        let v = R::from_ratio(4, 3) * pi * radius * radius * radius;
        let m = from_density(v, density)?;
        let i = R::from_ratio(2, 5) * m * radius * radius;
        Self::new(m, Vec3::splat(i))
    }
    /// A solid box with half extents `h`: `I_x = m (h_y² + h_z²)/3`, etc.
    pub fn cuboid(half_extents: Vec3<R>, density: R) -> Result<Self> {
        let h = half_extents;
        check_positive(&[h.x, h.y, h.z, density])?;
        let v = R::from_int(8) * h.x * h.y * h.z;
        let m = from_density(v, density)?;
        let third = R::from_ratio(1, 3);
        let (xx, yy, zz) = (h.x * h.x, h.y * h.y, h.z * h.z);
        Self::new(m, Vec3::new(m * (yy + zz) * third, m * (xx + zz) * third, m * (xx + yy) * third))
    }
    /// A solid cylinder of radius `r` and half height `hh` along y:
    /// `I_y = m r²/2`, `I_x = I_z = m (3r² + 4hh²)/12`.
    pub fn cylinder(radius: R, half_height: R, density: R) -> Result<Self> {
        check_positive(&[radius, half_height, density])?;
        let pi = pi::<R>();
        let v = pi * radius * radius * R::TWO * half_height;
        let m = from_density(v, density)?;
        let r2 = radius * radius;
        let iy = m * r2 * R::HALF;
        let ix = m * (R::from_int(3) * r2 + R::from_int(4) * half_height * half_height) / R::from_int(12);
        Self::new(m, Vec3::new(ix, iy, ix))
    }
    /// A solid capsule: a cylinder of radius `r`, half height `hh` along y,
    /// capped by two hemispheres. The hemispheres' moments about the centre
    /// use the parallel-axis theorem with their centroid at `3r/8` from the
    /// flat face.
    pub fn capsule(radius: R, half_height: R, density: R) -> Result<Self> {
        check_positive(&[radius, half_height, density])?;
        let pi = pi::<R>();
        let r = radius;
        let r2 = r * r;
        let hh = half_height;
        let mc = from_density(pi * r2 * R::TWO * hh, density)?; // cylinder
        let ms = from_density(R::from_ratio(4, 3) * pi * r2 * r, density)?; // both caps
                                                                            // Cylinder part.
        let cyl_y = mc * r2 * R::HALF;
        let cyl_x = mc * (R::from_int(3) * r2 + R::from_int(4) * hh * hh) / R::from_int(12);
        // Two hemispheres (total mass ms): about y, 2/5 ms r²; about x, each
        // hemisphere has 83/320 m r² about its own centroid, shifted to the
        // capsule centre by d = hh + 3r/8.
        let caps_y = R::from_ratio(2, 5) * ms * r2;
        let d = hh + R::from_ratio(3, 8) * r;
        let caps_x = ms * (R::from_ratio(83, 320) * r2 + d * d);
        Self::new(mc + ms, Vec3::new(cyl_x + caps_x, cyl_y + caps_y, cyl_x + caps_x))
    }
}

/// π through the scalar.
#[inline]
pub(crate) fn pi<R: Real>() -> R {
    // 355/113 is good to 8e-8 relative; refine with the next continued fraction term.
    R::from_ratio(103_993, 33_102)
}

/// Principal axes of a symmetric inertia tensor `i` (given in the body's
/// modelling frame): returns the principal moments and the rotation from the
/// principal frame to the modelling frame (`i = R diag(m) Rᵀ`).
///
/// Cyclic Jacobi with a fixed number of sweeps (6 sweeps of the three
/// off-diagonal pivots) and only `+ − × ÷ sqrt`, so it is deterministic on
/// every target. The moments come in the order Jacobi leaves them (not
/// sorted), and the rotation is made proper (`det = +1`). Rejects a non-symmetric tensor (relative asymmetry above
/// 1e-4), non-finite entries, and non-positive moments with
/// [`Error::InvalidMass`].
pub fn principal_axes<R: Real>(i: Mat3<R>) -> Result<(Vec3<R>, Quat<R>)> {
    let mut a = [[R::ZERO; 3]; 3];
    for c in 0..3 {
        let col = [i.x_axis, i.y_axis, i.z_axis][c];
        a[0][c] = col.x;
        a[1][c] = col.y;
        a[2][c] = col.z;
    }
    let mut scale = R::ZERO;
    for row in &a {
        for &v in row {
            if !v.is_finite() {
                return Err(Error::NonFinite);
            }
            scale = scale.max(v.abs());
        }
    }
    let tol = scale * R::from_ratio(1, 10_000);
    for (p, q) in [(0, 1), (0, 2), (1, 2)] {
        if (a[p][q] - a[q][p]).abs() > tol {
            return Err(Error::InvalidMass);
        }
        let m = (a[p][q] + a[q][p]) * R::HALF;
        a[p][q] = m;
        a[q][p] = m;
    }
    let mut v = [[R::ZERO; 3]; 3];
    for (k, row) in v.iter_mut().enumerate() {
        row[k] = R::ONE;
    }
    for _sweep in 0..6 {
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            let apq = a[p][q];
            if apq.abs() <= R::TINY {
                continue;
            }
            // Jacobi rotation zeroing a[p][q] (Golub & Van Loan §8.5):
            // θ = (a_qq − a_pp)/(2 a_pq), t = sign(θ)/(|θ| + √(θ² + 1)).
            let theta = (a[q][q] - a[p][p]) / (R::TWO * apq);
            let t = {
                let mag = (theta.abs() + (theta * theta + R::ONE).sqrt()).recip();
                if theta < R::ZERO {
                    -mag
                } else {
                    mag
                }
            };
            let c = (t * t + R::ONE).sqrt().recip();
            let s = t * c;
            // A ← Jᵀ A J, V ← V J with J the rotation in the (p, q) plane.
            for row in a.iter_mut() {
                let akp = row[p];
                let akq = row[q];
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in v.iter_mut() {
                let vkp = row[p];
                let vkq = row[q];
                row[p] = c * vkp - s * vkq;
                row[q] = s * vkp + c * vkq;
            }
        }
    }
    let moments = Vec3::new(a[0][0], a[1][1], a[2][2]);
    if moments.x <= R::ZERO || moments.y <= R::ZERO || moments.z <= R::ZERO {
        return Err(Error::InvalidMass);
    }
    let mut m = Mat3::from_cols(
        Vec3::new(v[0][0], v[1][0], v[2][0]),
        Vec3::new(v[0][1], v[1][1], v[2][1]),
        Vec3::new(v[0][2], v[1][2], v[2][2]),
    );
    if m.determinant() < R::ZERO {
        m.z_axis = -m.z_axis;
    }
    Ok((moments, Quat::from_mat3(&m)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32, rel: f32) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-12)
    }

    #[test]
    fn shape_mass_properties_match_textbook_formulas() {
        // (props, mass, Ix, Iy, Iz) computed by hand, 1e-5 relative.
        let pi = core::f32::consts::PI;
        let s = MassProperties::sphere(0.5f32, 2.0).unwrap();
        let ms = 2.0 * 4.0 / 3.0 * pi * 0.125;
        assert!(close(s.mass, ms, 1e-5));
        assert!(close(s.inertia.x, 0.4 * ms * 0.25, 1e-5));
        let b = MassProperties::cuboid(Vec3::new(1.0f32, 0.5, 0.25), 1.0).unwrap();
        assert!(close(b.mass, 1.0, 1e-6));
        assert!(close(b.inertia.x, (0.25 + 0.0625) / 3.0, 1e-5));
        assert!(close(b.inertia.y, (1.0 + 0.0625) / 3.0, 1e-5));
        assert!(close(b.inertia.z, (1.0 + 0.25) / 3.0, 1e-5));
        let c = MassProperties::cylinder(0.5f32, 1.0, 1.0).unwrap();
        let mc = pi * 0.25 * 2.0;
        assert!(close(c.inertia.y, mc * 0.25 / 2.0, 1e-5));
        assert!(close(c.inertia.x, mc * (3.0 * 0.25 + 4.0) / 12.0, 1e-5));
    }

    #[test]
    fn capsule_tends_to_sphere_and_cylinder_limits() {
        // A capsule with a tiny cylinder is (nearly) a sphere.
        let cap = MassProperties::capsule(0.5f32, 1e-4, 1.0).unwrap();
        let sph = MassProperties::sphere(0.5f32, 1.0).unwrap();
        assert!(close(cap.mass, sph.mass, 1e-3));
        assert!(close(cap.inertia.x, sph.inertia.x, 1e-3), "{} vs {}", cap.inertia.x, sph.inertia.x);
        assert!(close(cap.inertia.y, sph.inertia.y, 1e-3));
    }

    #[test]
    fn bad_shapes_are_rejected() {
        assert_eq!(MassProperties::sphere(0.0f32, 1.0), Err(Error::InvalidSize));
        assert_eq!(MassProperties::sphere(1.0f32, -1.0), Err(Error::InvalidSize));
        assert_eq!(MassProperties::cuboid(Vec3::new(1.0f32, f32::NAN, 1.0), 1.0), Err(Error::NonFinite));
        assert_eq!(MassProperties::new(1.0f32, Vec3::new(1.0, 0.0, 1.0)), Err(Error::InvalidMass));
    }

    #[test]
    fn principal_axes_diagonalise_a_rotated_tensor() {
        let d = Vec3::new(3.0f32, 2.0, 1.0);
        let q = Quat::from_axis_angle(Vec3::new(0.3, 1.0, -0.5), 0.9);
        let r = q.to_mat3();
        let i = r.mul_mat3(&Mat3::from_diagonal(d)).mul_mat3(&r.transpose());
        let (m, qp) = principal_axes(i).unwrap();
        // Reconstruct: Rp diag(m) Rpᵀ = I within 1e-5.
        let rp = qp.to_mat3();
        let back = rp.mul_mat3(&Mat3::from_diagonal(m)).mul_mat3(&rp.transpose());
        for (a, b) in [(back.x_axis, i.x_axis), (back.y_axis, i.y_axis), (back.z_axis, i.z_axis)] {
            assert!((a - b).length() < 1e-5, "{a:?} vs {b:?}");
        }
        let mut got = [m.x, m.y, m.z];
        got.sort_by(|a, b| b.partial_cmp(a).unwrap());
        for (g, w) in got.iter().zip([3.0, 2.0, 1.0]) {
            assert!((g - w).abs() < 1e-5);
        }
    }

    #[test]
    fn principal_axes_rejects_asymmetric_and_non_positive_tensors() {
        let asym = Mat3::from_cols(Vec3::new(1.0f32, 0.5, 0.0), Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(principal_axes(asym), Err(Error::InvalidMass));
        let neg = Mat3::from_diagonal(Vec3::new(1.0f32, -1.0, 1.0));
        assert_eq!(principal_axes(neg), Err(Error::InvalidMass));
    }
}
