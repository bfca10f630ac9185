//! Contact generation, projection and the velocity pass (placeholder: only
//! the interface; the full implementation lands with the collisions work).

use super::Collider;
use crate::config::WorldConfig;
use crate::handle::Slots;
use crate::math::Vec3;
use crate::particle::Particles;
use crate::real::Real;
use crate::stats::StepStats;
use heapless::Vec;

/// One contact constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Contact<R> {
    pub(crate) a: u32,
    pub(crate) normal: Vec3<R>,
}

/// The contacts of the current substep.
#[derive(Clone, Debug)]
pub(crate) struct Contacts<R, const K: usize> {
    pub(crate) list: Vec<Contact<R>, K>,
}

impl<R: Real, const K: usize> Contacts<R, K> {
    pub(crate) const fn new() -> Self {
        Self { list: Vec::new() }
    }
}

/// Fills `contacts` for the motion `x → p`.
pub(crate) fn generate<R: Real, const P: usize, const S: usize, const K: usize>(
    _particles: &Particles<R, P>,
    _colliders: &Slots<Collider<R>, S>,
    _config: &WorldConfig<R>,
    contacts: &mut Contacts<R, K>,
    _stats: &mut StepStats,
) {
    contacts.list.clear();
}

/// One pass over the contacts.
pub(crate) fn project<R: Real, const P: usize, const K: usize>(
    _contacts: &mut Contacts<R, K>,
    _particles: &mut Particles<R, P>,
    _stats: &mut StepStats,
) {
}

/// Dynamic friction and restitution after the velocity update.
pub(crate) fn velocity_pass<R: Real, const P: usize, const K: usize>(
    _contacts: &Contacts<R, K>,
    _particles: &mut Particles<R, P>,
    _config: &WorldConfig<R>,
    _h: R,
) {
}
