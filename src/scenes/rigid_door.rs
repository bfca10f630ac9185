//! (c) `door`: a 1 × 2 m door (25 kg) on a vertical hinge along its left
//! edge, driven open by a target-velocity motor (1.5 rad/s, at most
//! 40 N·m) until it hits its 1.2 rad limit, where the motor keeps pressing
//! it against the stop.

use crate::body::BodyDesc;
use crate::config::WorldConfig;
use crate::error::Result;
use crate::handle::BodyHandle;
use crate::handle::JointHandle;
use crate::joint::{Frame, Motor};
use crate::math::Vec3;
use crate::real::Real;
use crate::world::World;
use crate::{JointDesc, JointKind};

/// Frames (3 s at 60 Hz: about 0.8 s of opening, then pressed on the stop).
pub const FRAMES: u32 = 180;

/// The door's world: one body and its hinge.
pub type DoorWorld<R> = World<R, 1, 1, 1, 1, 1, 1, 0>;

/// Default gravity, 8 substeps.
#[must_use]
pub fn config<R: Real>() -> WorldConfig<R> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, ..WorldConfig::default() }
}

/// The hinge's limits, rad.
pub fn limits<R: Real>() -> (R, R) {
    (-R::from_ratio(1, 10), R::from_ratio(6, 5))
}

/// The motor: 1.5 rad/s with at most 40 N·m.
pub fn motor<R: Real>() -> Motor<R> {
    Motor::Velocity { speed: R::from_ratio(3, 2), max_torque: R::from_int(40) }
}

/// Handles of the door and its hinge.
#[derive(Clone, Copy, Debug)]
pub struct Door {
    /// The door panel.
    pub door: BodyHandle,
    /// The hinge (body 1: the world; body 2: the door).
    pub hinge: JointHandle,
}

/// Builds the door.
pub fn populate<R: Real>(w: &mut DoorWorld<R>) -> Result<Door> {
    let half = Vec3::new(R::HALF, R::ONE, R::from_ratio(1, 40));
    // Density so the panel weighs 25 kg: 25 / (1 × 2 × 0.05) m³.
    let centre = Vec3::new(R::HALF, R::from_int(1), R::ZERO);
    let door = w.add_body(BodyDesc::cuboid(centre, half, R::from_int(250))?)?;
    let f1 = Frame::with_axis(Vec3::new(R::ZERO, R::ONE, R::ZERO), Vec3::Y);
    let f2 = Frame::with_axis(Vec3::new(-R::HALF, R::ZERO, R::ZERO), Vec3::Y);
    let kind = JointKind::Hinge { limits: Some(limits()), motor: motor() };
    let hinge = w.add_joint(JointDesc::new(kind, None, f1, Some(door), f2))?;
    Ok(Door { door, hinge })
}
