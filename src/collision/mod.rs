//! Collisions: static colliders, the particle broadphase, and contacts.
//!
//! Stages (called by the step, in this order, every substep):
//! 1. `generate`: contact constraints for `x → p` against the static
//!    colliders and between particles, in one canonical order, into a
//!    fixed-capacity array (overflow is dropped deterministically and counted);
//! 2. `project`: one Gauss-Seidel pass over the contacts (non-penetration
//!    and static friction), once per solver iteration after the constraints;
//! 3. `velocity_pass`: dynamic friction and restitution after `v = (p − x)/h`.
//!
//! The physics, with references, is documented where it is implemented:
//! [`collider`] (closest features, tangent half-spaces, the material combine
//! rule), [`broadphase`] (the hashed grid and the canonical pair order) and
//! [`contact`] (non-penetration, static friction [Macklin et al. 2014 §6.1],
//! dynamic friction and restitution [RIGID §3.5]).

pub mod broadphase;
pub mod collider;
pub mod contact;

pub use broadphase::pair_reach;
pub(crate) use broadphase::Broadphase;
pub use collider::{Collider, Shape};
pub(crate) use contact::{generate, project, velocity_pass, Contacts};
pub use contact::{ContactInfo, ContactTarget};
