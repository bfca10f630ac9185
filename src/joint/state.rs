//! The canonical state stream of joints (see `src/state.rs`): writers and
//! validating readers, kept side by side so they stay in sync.
//!
//! Records are variable-length (tag first); stiffness is stored as the
//! user's model, and derived values (`k'`) are recomputed on reading.
//! Readers rebuild each joint through its validating constructor, so a
//! restored joint passes exactly the checks `add_joint` applies.

use super::hinge::Motor;
use super::prismatic::SliderMotor;
use super::{Ball, BodyDistance, Fixed, Frame, Hinge, Joint, JointBase, ParticleAttach, Prismatic};
use crate::constraint::{DistanceKind, ReadCtx, Solve};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::{StateReader, StateSink};

type Res<T> = core::result::Result<T, RestoreError>;

fn put_opt_pair<R: Real, S: StateSink>(s: &mut S, v: Option<(R, R)>) {
    match v {
        None => s.put_u8(0),
        Some((a, b)) => {
            s.put_u8(1);
            s.put_real(a);
            s.put_real(b);
        }
    }
}
fn get_opt_pair<R: Real>(r: &mut StateReader<'_>) -> Res<Option<(R, R)>> {
    Ok(if r.get_bool()? { Some((r.get_real()?, r.get_real()?)) } else { None })
}
fn put_frame<R: Real, S: StateSink>(s: &mut S, f: &Frame<R>) {
    s.put_vec3(f.anchor);
    s.put_quat(f.rotation);
}
fn get_frame<R: Real>(r: &mut StateReader<'_>) -> Res<Frame<R>> {
    Ok(Frame { anchor: r.get_vec3()?, rotation: r.get_quat()? })
}

impl<R: Real> JointBase<R> {
    fn write_state<S: StateSink>(&self, s: &mut S) {
        s.put_u32(self.b1);
        s.put_u32(self.b2);
        put_frame(s, &self.f1);
        put_frame(s, &self.f2);
        self.pos.write_state(s);
        s.put_real(self.damping.0);
        s.put_real(self.damping.1);
    }
    const STATE_BYTES: usize = 8 + 14 * R::BYTES + Solve::<R>::STATE_BYTES + 2 * R::BYTES;
    fn read_state(r: &mut StateReader<'_>, passes: u32) -> Res<Self> {
        let (b1, b2) = (r.get_u32()?, r.get_u32()?);
        let (f1, f2) = (get_frame(r)?, get_frame(r)?);
        let pos = Solve::read_state(r, &mut ReadCtx::new(passes))?;
        let damping = (r.get_real::<R>()?, r.get_real::<R>()?);
        let mut base = JointBase::new(b1, b2, f1, f2, pos.model, passes).map_err(RestoreError::Invalid)?;
        // Frames are kept bit for bit (the constructor normalised them; a
        // stored frame was normalised when it was added).
        base.f1 = f1;
        base.f2 = f2;
        if damping.0 < R::ZERO || damping.1 < R::ZERO {
            return Err(RestoreError::Invalid(crate::error::Error::InvalidStiffness));
        }
        base.damping = damping;
        Ok(base)
    }
}

impl<R: Real> Joint<R> {
    /// The most bytes [`Joint::write_state`] writes (keep in sync).
    pub(crate) const MAX_STATE_BYTES: usize =
        1 + JointBase::<R>::STATE_BYTES + 2 * (1 + 2 * R::BYTES) + (1 + R::BYTES + Solve::<R>::STATE_BYTES);

    pub(crate) fn write_state<S: StateSink>(&self, s: &mut S) {
        match self {
            Joint::Ball(j) => {
                s.put_u8(1);
                j.base.write_state(s);
                put_opt_pair(s, j.swing.map(|a| (a, R::ZERO)));
                put_opt_pair(s, j.twist);
            }
            Joint::Hinge(j) => {
                s.put_u8(2);
                j.base.write_state(s);
                put_opt_pair(s, j.limits);
                match j.motor {
                    Motor::Off => s.put_u8(0),
                    Motor::Angle { target, stiffness } => {
                        s.put_u8(1);
                        s.put_real(target);
                        Solve { model: stiffness, ..j.drive }.write_state(s);
                    }
                    Motor::Velocity { speed, max_torque } => {
                        s.put_u8(2);
                        s.put_real(speed);
                        s.put_real(max_torque);
                    }
                }
            }
            Joint::Fixed(j) => {
                s.put_u8(3);
                j.base.write_state(s);
            }
            Joint::Prismatic(j) => {
                s.put_u8(4);
                j.base.write_state(s);
                put_opt_pair(s, j.limits);
                match j.motor {
                    SliderMotor::Off => s.put_u8(0),
                    SliderMotor::Position { target, stiffness } => {
                        s.put_u8(1);
                        s.put_real(target);
                        Solve { model: stiffness, ..j.drive }.write_state(s);
                    }
                    SliderMotor::Velocity { speed, max_force } => {
                        s.put_u8(2);
                        s.put_real(speed);
                        s.put_real(max_force);
                    }
                }
            }
            Joint::Distance(j) => {
                s.put_u8(5);
                j.base.write_state(s);
                s.put_real(j.rest);
                s.put_u8(j.kind as u8);
            }
            Joint::Particle(j) => {
                s.put_u8(6);
                s.put_u32(j.particle);
                s.put_u32(j.body);
                s.put_vec3(j.anchor);
                j.solve.write_state(s);
            }
        }
    }

    pub(crate) fn read_state(r: &mut StateReader<'_>, passes: u32) -> Res<Self> {
        let inv = RestoreError::Invalid;
        Ok(match r.get_u8()? {
            1 => {
                let base = JointBase::read_state(r, passes)?;
                let swing = get_opt_pair::<R>(r)?;
                let twist = get_opt_pair(r)?;
                if swing.is_some_and(|(_, z)| z != R::ZERO) {
                    return Err(RestoreError::InvalidTag);
                }
                let mut j = Ball::new(base.b1, base.b2, base.f1, base.f2, base.pos.model, passes).map_err(inv)?;
                j.base = base;
                j.set_limits(swing.map(|(a, _)| a), twist).map_err(inv)?;
                Joint::Ball(j)
            }
            2 => {
                let base = JointBase::read_state(r, passes)?;
                let limits = get_opt_pair(r)?;
                let motor = match r.get_u8()? {
                    0 => Motor::Off,
                    1 => {
                        let target = r.get_real()?;
                        Motor::Angle { target, stiffness: Solve::<R>::read_state(r, &mut ReadCtx::new(passes))?.model }
                    }
                    2 => Motor::Velocity { speed: r.get_real()?, max_torque: r.get_real()? },
                    _ => return Err(RestoreError::InvalidTag),
                };
                let mut j = Hinge::new(base.b1, base.b2, base.f1, base.f2, base.pos.model, passes).map_err(inv)?;
                j.base = base;
                j.set_limits(limits).map_err(inv)?;
                j.set_motor(motor, passes).map_err(inv)?;
                Joint::Hinge(j)
            }
            3 => {
                let base = JointBase::read_state(r, passes)?;
                let mut j = Fixed::new(base.b1, base.b2, base.f1, base.f2, base.pos.model, passes).map_err(inv)?;
                j.base = base;
                Joint::Fixed(j)
            }
            4 => {
                let base = JointBase::read_state(r, passes)?;
                let limits = get_opt_pair(r)?;
                let motor = match r.get_u8()? {
                    0 => SliderMotor::Off,
                    1 => {
                        let target = r.get_real()?;
                        SliderMotor::Position {
                            target,
                            stiffness: Solve::<R>::read_state(r, &mut ReadCtx::new(passes))?.model,
                        }
                    }
                    2 => SliderMotor::Velocity { speed: r.get_real()?, max_force: r.get_real()? },
                    _ => return Err(RestoreError::InvalidTag),
                };
                let mut j = Prismatic::new(base.b1, base.b2, base.f1, base.f2, base.pos.model, passes).map_err(inv)?;
                j.base = base;
                j.set_limits(limits).map_err(inv)?;
                j.set_motor(motor, passes).map_err(inv)?;
                Joint::Prismatic(j)
            }
            5 => {
                let base = JointBase::read_state(r, passes)?;
                let rest = r.get_real()?;
                let kind = match r.get_u8()? {
                    0 => DistanceKind::Equal,
                    1 => DistanceKind::MaxLength,
                    2 => DistanceKind::MinLength,
                    _ => return Err(RestoreError::InvalidTag),
                };
                let mut j = BodyDistance::new(base.b1, base.b2, base.f1, base.f2, rest, kind, base.pos.model, passes)
                    .map_err(inv)?;
                j.base = base;
                Joint::Distance(j)
            }
            6 => {
                let (particle, body) = (r.get_u32()?, r.get_u32()?);
                let anchor = r.get_vec3()?;
                let solve = Solve::<R>::read_state(r, &mut ReadCtx::new(passes))?;
                Joint::Particle(ParticleAttach::new(particle, body, anchor, solve.model, passes).map_err(inv)?)
            }
            _ => return Err(RestoreError::InvalidTag),
        })
    }
}
