//! World configuration: every field with its unit and default.

use crate::constants::{MAX_ITERATIONS, MAX_SUBSTEPS};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::real::Real;
use crate::snapshot::RestoreError;

/// How a world steps. `Default` gives the documented defaults; the fields are
/// public so a `const` config can be written out for a `static` world.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct WorldConfig<R> {
    /// Gravity acceleration, m/s². Default `(0, -9.81, 0)` (y is up).
    pub gravity: Vec3<R>,
    /// Time step of one call to [`crate::World::step`], s. Default `1/60`.
    /// Must be positive and finite.
    pub dt: R,
    /// Substeps per step, `1..=64` [SMALL]. Default `4`. The substep is
    /// `h = dt / substeps`.
    pub substeps: u32,
    /// Gauss-Seidel passes over all constraints per substep, `1..=64`.
    /// Default `2`.
    pub iterations: u32,
    /// Global linear damping: the fraction of velocity removed per step,
    /// `[0, 1]`. Default `0`. Applied per substep as `1 − (1 − d)^(1/substeps)`
    /// so that it does not depend on the substep count.
    pub damping: R,
    /// Default static friction coefficient μ_s for contacts, `≥ 0`. Default `0.5`.
    pub static_friction: R,
    /// Default dynamic (kinetic) friction coefficient μ_d, `≥ 0`. Default `0.4`.
    pub dynamic_friction: R,
    /// Default restitution e, `[0, 1]`. Default `0`.
    pub restitution: R,
    /// Whether particles collide with each other (self-collision). Default `true`.
    pub particle_collisions: bool,
    /// Speeds are clamped to this after every substep, m/s, at least
    /// [`Real::TINY`] (`1e-30` in f32: below it the clamp would compute in
    /// subnormal numbers, whose few bits cannot hold a speed to its limit;
    /// one lsb in fixed point); smaller is [`Error::InvalidConfig`]. Default
    /// `1000`. (Bodies too; their angular speed to `1000 ×` this in rad/s.) Keeps a bad input from running away and, for fixed point, keeps
    /// `h·v` well inside the representable range.
    pub max_speed: R,
    /// Positions are clamped to the cube `[-b, b]³`, m, `> 0`. Default `10000`
    /// (well inside Q16.16's ±32768).
    pub bounds: R,
    /// The fastest a contact pushes apart a pair that already overlapped at
    /// the start of a substep, m/s, `> 0`. Default `3` (Box2D v3's
    /// `contactPushMaxVelocity`). A body placed deep inside another (or
    /// pushed there by a joint or a kinematic body) comes out at this speed
    /// over several substeps instead of in one substep at `depth / h`, which
    /// would fling it away. New contacts are not limited.
    pub contact_push_speed: R,
    /// Frames a rigid body's island must stay under both sleep speeds
    /// before it falls asleep (see [`crate::World::is_body_sleeping`]); `0`
    /// turns sleeping off. Default `0` (off: every body is stepped, as
    /// before sleeping existed); `30` (half a second at 60 Hz) is a common
    /// choice. Particles never sleep.
    pub sleep_frames: u32,
    /// A body is calm while `|v|` is at most this, m/s, `≥ 0`. Default `0.05`.
    pub sleep_linear_speed: R,
    /// ... and `|ω|` at most this, rad/s, `≥ 0`. Default `0.05`. In
    /// Q16.16 a resting body's `ω` hovers within a few orientation steps
    /// (one step of `q` is `2 lsb / h`: 0.029 rad/s at 16 substeps of
    /// 1/60 s), so Q16.16 worlds want about `0.1`.
    pub sleep_angular_speed: R,
}

impl<R: Real> Default for WorldConfig<R> {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(R::ZERO, R::from_ratio(-981, 100), R::ZERO),
            dt: R::from_ratio(1, 60),
            substeps: 4,
            iterations: 2,
            damping: R::ZERO,
            static_friction: R::from_ratio(1, 2),
            dynamic_friction: R::from_ratio(2, 5),
            restitution: R::ZERO,
            particle_collisions: true,
            max_speed: R::from_int(1000),
            bounds: R::from_int(10_000),
            contact_push_speed: R::from_int(3),
            sleep_frames: 0,
            sleep_linear_speed: R::from_ratio(1, 20),
            sleep_angular_speed: R::from_ratio(1, 20),
        }
    }
}

impl<R: Real> WorldConfig<R> {
    /// Every field zero (`dt = 0`, `substeps = 0`, ...): not a valid
    /// configuration, the configuration of [`crate::World::zeroed`] until
    /// one is set.
    pub const UNSET: Self = Self {
        gravity: Vec3::ZERO,
        dt: R::ZERO,
        substeps: 0,
        iterations: 0,
        damping: R::ZERO,
        static_friction: R::ZERO,
        dynamic_friction: R::ZERO,
        restitution: R::ZERO,
        particle_collisions: false,
        max_speed: R::ZERO,
        bounds: R::ZERO,
        contact_push_speed: R::ZERO,
        sleep_frames: 0,
        sleep_linear_speed: R::ZERO,
        sleep_angular_speed: R::ZERO,
    };
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        // Every real of the configuration, as its state traversal lists them.
        let mut finite = crate::state::AllFinite(true);
        self.write_state(&mut finite);
        if !finite.0 {
            return Err(Error::NonFinite);
        }
        let ok = self.dt > R::ZERO
            && (1..=MAX_SUBSTEPS).contains(&self.substeps)
            && (1..=MAX_ITERATIONS).contains(&self.iterations)
            && self.damping >= R::ZERO
            && self.damping <= R::ONE
            && self.static_friction >= R::ZERO
            && self.dynamic_friction >= R::ZERO
            && self.restitution >= R::ZERO
            && self.restitution <= R::ONE
            && self.max_speed >= R::TINY
            && self.bounds > R::ZERO
            && self.contact_push_speed > R::ZERO
            && self.sleep_linear_speed >= R::ZERO
            && self.sleep_angular_speed >= R::ZERO;
        if ok {
            Ok(())
        } else {
            Err(Error::InvalidConfig)
        }
    }
    pub(crate) fn write_state<S: crate::state::StateSink>(&self, s: &mut S) {
        s.put_vec3(self.gravity);
        s.put_real(self.dt);
        s.put_u32(self.substeps);
        s.put_u32(self.iterations);
        s.put_real(self.damping);
        s.put_real(self.static_friction);
        s.put_real(self.dynamic_friction);
        s.put_real(self.restitution);
        s.put_u8(self.particle_collisions as u8);
        s.put_real(self.max_speed);
        s.put_real(self.bounds);
        s.put_real(self.contact_push_speed);
        s.put_u32(self.sleep_frames);
        s.put_real(self.sleep_linear_speed);
        s.put_real(self.sleep_angular_speed);
    }
    /// Bytes [`WorldConfig::write_state`] writes (keep in sync with it).
    pub(crate) const STATE_BYTES: usize = 13 * R::BYTES + 13;
    /// Reads what [`WorldConfig::write_state`] wrote; the config must pass
    /// [`WorldConfig::validate`].
    pub(crate) fn read_state(r: &mut crate::state::StateReader<'_>) -> core::result::Result<Self, RestoreError> {
        let c = Self {
            gravity: r.get_vec3()?,
            dt: r.get_real()?,
            substeps: r.get_u32()?,
            iterations: r.get_u32()?,
            damping: r.get_real()?,
            static_friction: r.get_real()?,
            dynamic_friction: r.get_real()?,
            restitution: r.get_real()?,
            particle_collisions: r.get_bool()?,
            max_speed: r.get_real()?,
            bounds: r.get_real()?,
            contact_push_speed: r.get_real()?,
            sleep_frames: r.get_u32()?,
            sleep_linear_speed: r.get_real()?,
            sleep_angular_speed: r.get_real()?,
        };
        c.validate().map_err(RestoreError::Invalid)?;
        Ok(c)
    }
    /// The substep `h = dt / substeps`.
    #[must_use]
    pub fn substep(&self) -> R {
        self.dt / R::from_int(self.substeps as i32)
    }
    /// Projection passes per step: `substeps × iterations`, the `n` of the
    /// per-pass stiffness `k' = 1 − (1 − k)^(1/n)`.
    ///
    /// Both factors are clamped to their valid ranges first: a world made by
    /// the `const` [`crate::World::new`] may hold an out-of-range config
    /// (which `step` rejects), and adding constraints to it must neither
    /// overflow nor spend billions of multiplications computing `k'`.
    #[must_use]
    pub fn passes(&self) -> u32 {
        self.substeps.clamp(1, MAX_SUBSTEPS) * self.iterations.clamp(1, MAX_ITERATIONS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_config_is_valid_and_bad_fields_are_rejected() {
        let c = WorldConfig::<f32>::default();
        assert_eq!(c.validate(), Ok(()));
        let bad = [
            WorldConfig { dt: 0.0, ..c },
            WorldConfig { substeps: 0, ..c },
            WorldConfig { iterations: 65, ..c },
            WorldConfig { damping: 1.5, ..c },
            WorldConfig { restitution: -0.1, ..c },
            WorldConfig { max_speed: 0.0, ..c },
            WorldConfig { max_speed: 1e-40, ..c }, // subnormal: below Real::TINY
            WorldConfig { contact_push_speed: 0.0, ..c },
        ];
        for b in bad {
            assert_eq!(b.validate(), Err(Error::InvalidConfig), "{b:?}");
        }
        assert_eq!(WorldConfig { max_speed: f32::TINY, ..c }.validate(), Ok(()));
        assert_eq!(WorldConfig { dt: f32::NAN, ..c }.validate(), Err(Error::NonFinite));
    }
}
