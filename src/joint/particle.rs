//! Particle–body attachment: a particle pinned to a point on a rigid body,
//! so cloth hangs from a moving bar or a rope from a swinging crate.
//!
//! `C = |p − (x_b + R_b r)|` with the particle's inverse mass `w_p` and the
//! body's generalised inverse mass `1/m + (r×n)ᵀI⁻¹(r×n)` at the anchor
//! [RIGID §3.3]; the particle moves by `w_p Δλ n` and the body receives the
//! opposite impulse, so momentum is conserved.

use crate::body::correction;
use crate::body::Bodies;
use crate::constraint::{Solve, Stiffness};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;

/// Pins a particle to a body point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleAttach<R> {
    pub(crate) particle: u32,
    pub(crate) body: u32,
    /// Anchor in body coordinates, m.
    pub(crate) anchor: Vec3<R>,
    pub(crate) solve: Solve<R>,
}

impl<R: Real> ParticleAttach<R> {
    pub(crate) fn new(particle: u32, body: u32, anchor: Vec3<R>, k: Stiffness<R>, passes: u32) -> Result<Self> {
        if !anchor.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(Self { particle, body, anchor, solve: Solve::new(k, passes)? })
    }
    pub(crate) fn project(&mut self, bodies: &mut Bodies<'_, R>, p: &mut [Vec3<R>], w: &[R], inv_h2: R) -> u32 {
        let (i, b) = (self.particle as usize, self.body as usize);
        let (Some(&wp), Some(&xp)) = (w.get(i), p.get(i)) else { return 1 };
        let Some((xb, qb, _, _)) = bodies.pose(b) else { return 1 };
        let r = qb.mul_vec3(self.anchor);
        let d = xp - (xb + r);
        let c = d.length();
        if c <= R::TINY {
            return 0;
        }
        // The particle is side 1 with the isotropic mobility `w_p`: the
        // block direction of [`correction::point`] (the bar's anchor
        // mobility is anisotropic), then the particle takes `w_p` times the
        // impulse the body receives, with the opposite sign.
        let Some((u, num, den)) =
            correction::point(bodies, &mut self.solve, inv_h2, None, Some(b), Vec3::ZERO, r, wp, d)
        else {
            return 1;
        };
        if let Some(pi) = p.get_mut(i) {
            *pi += u * (wp / den) * num;
        }
        0
    }
}
