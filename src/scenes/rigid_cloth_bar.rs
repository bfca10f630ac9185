//! (e) `cloth_bar`: a 10 × 10 cloth (0.1 m spacing, 10 g per particle,
//! structural and shear distance constraints) pinned along its top row by
//! particle–body attachments to a 1 m bar (2 kg). The bar hangs 0.5 m
//! below a horizontal hinge along world x, like a swing, and is released
//! 1 rad from the vertical: bar and cloth swing together.

use crate::body::BodyDesc;
use crate::config::WorldConfig;
use crate::constraint::{DistanceKind, Stiffness};
use crate::error::Result;
use crate::handle::BodyHandle;
use crate::handle::{JointHandle, ParticleHandle};
use crate::joint::{Frame, Motor};
use crate::math::{Quat, Vec3};
use crate::particle::ParticleDesc;
use crate::real::Real;
use crate::world::World;
use crate::{JointDesc, JointKind};

/// Cloth particles per side.
pub const N: usize = 10;
/// Frames (5 s at 60 Hz).
pub const FRAMES: u32 = 300;

/// The scene's world: `N²` particles, `2N(N−1) + 2(N−1)²` constraints,
/// one bar, its hinge and `N` attachments.
pub type ClothBarWorld<R> = World<R, { N * N }, { 2 * N * (N - 1) + 2 * (N - 1) * (N - 1) }, 1, 1, 1, { N + 1 }, 0>;

/// Default gravity, 8 substeps, no self-collision.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// Handles of the bar, its hinge and the cloth's top-left particle.
#[derive(Clone, Copy, Debug)]
pub struct ClothBar {
    /// The bar.
    pub bar: BodyHandle,
    /// The hinge (body 1: the world; body 2: the bar).
    pub hinge: JointHandle,
    /// The particle attachments of the top row, left to right.
    pub pins: [JointHandle; N],
    /// The cloth's first particle (row 0, column 0).
    pub corner: ParticleHandle,
}

/// Builds the scene.
pub fn populate<R: Real>(w: &mut ClothBarWorld<R>) -> Result<ClothBar> {
    let pivot = Vec3::new(R::ZERO, R::from_int(4), R::ZERO);
    let arm = R::HALF;
    let spacing = R::from_ratio(1, 10);
    // The swing's plane is y–z; "down the swing" is (0, −cos θ, sin θ).
    let q = Quat::from_axis_angle(Vec3::X, R::ONE);
    let down = q.mul_vec3(-Vec3::Y);
    let bar_at = pivot + down * arm;
    let half = Vec3::new(R::HALF, R::from_ratio(3, 100), R::from_ratio(3, 100));
    // 2 kg: density 2 / (1 × 0.06 × 0.06) m³.
    let bar = w.add_body(BodyDesc::cuboid(bar_at, half, R::from_ratio(5000, 9))?.with_orientation(q))?;
    let f1 = Frame::with_axis(pivot, Vec3::X);
    let f2 = Frame::with_axis(Vec3::new(R::ZERO, arm, R::ZERO), Vec3::X);
    let kind = JointKind::Hinge { limits: None, motor: Motor::Off };
    let hinge = w.add_joint(JointDesc::new(kind, None, f1, Some(bar), f2))?;
    // The cloth hangs on from the bar along `down`, centred in x.
    let x0 = -spacing * R::from_ratio(9, 2);
    let mut grid: heapless::Vec<ParticleHandle, { N * N }> = heapless::Vec::new();
    for r in 0..N {
        for c in 0..N {
            let x = bar_at
                + Vec3::new(x0 + spacing * R::from_int(c as i32), R::ZERO, R::ZERO)
                + down * (spacing * R::from_int(r as i32));
            let p = w.add_particle(ParticleDesc::new(x).with_mass(R::from_ratio(1, 100)))?;
            grid.push(p).map_err(|_| crate::error::Error::CapacityFull)?;
        }
    }
    let k = Stiffness::RIGID;
    let shear = Stiffness::Pbd(R::from_ratio(1, 2));
    for r in 0..N {
        for c in 0..N {
            let i = r * N + c;
            if c + 1 < N {
                w.add_distance(grid[i], grid[i + 1], DistanceKind::Equal, k)?;
            }
            if r + 1 < N {
                w.add_distance(grid[i], grid[i + N], DistanceKind::Equal, k)?;
            }
            if r + 1 < N && c + 1 < N {
                w.add_distance(grid[i], grid[i + N + 1], DistanceKind::Equal, shear)?;
                w.add_distance(grid[i + 1], grid[i + N], DistanceKind::Equal, shear)?;
            }
        }
    }
    let pin = |w: &mut ClothBarWorld<R>, c: usize| {
        let anchor = Vec3::new(x0 + spacing * R::from_int(c as i32), R::ZERO, R::ZERO);
        w.add_particle_attachment(grid[c], bar, anchor, Stiffness::RIGID)
    };
    let mut pins = [pin(w, 0)?; N];
    for (c, slot) in pins.iter_mut().enumerate().skip(1) {
        *slot = pin(w, c)?;
    }
    Ok(ClothBar { bar, hinge, pins, corner: grid[0] })
}
