//! # smolpbd
//!
//! Allocation-free, deterministic Position-Based Dynamics [PBD07] for
//! `no_std` targets: particles, distance / attachment / bending / volume
//! constraints, static colliders and particle self-collision, rigid bodies
//! with joints and contacts, with fixed-capacity storage (sized by named
//! [`Capacities`], see [`capacities`]) and the same bits on every target.
//!
//! ```
//! use smolpbd::{world, WorldConfig, ParticleDesc, Stiffness, DistanceKind, Vec3};
//!
//! // 8 particles, 8 constraints, 16 contacts per substep (every other capacity 0).
//! let mut world = <world!(f32 { particles: 8, constraints: 8, contacts: 16 })>::new(WorldConfig::default());
//! let pin = world.add_particle(ParticleDesc::new(Vec3::new(0.0, 2.0, 0.0)).fixed()).unwrap();
//! let bob = world.add_particle(ParticleDesc::new(Vec3::new(1.0, 2.0, 0.0)).with_mass(0.5)).unwrap();
//! world.add_distance(pin, bob, DistanceKind::Equal, Stiffness::RIGID).unwrap();
//! for _ in 0..60 {
//!     world.step().unwrap();
//! }
//! // The pendulum swung down and kept its length.
//! let p = world.position(bob).unwrap();
//! assert!(p.y < 2.0);
//! assert!(((p - Vec3::new(0.0, 2.0, 0.0)).length() - 1.0).abs() < 1e-3);
//! // The state hash is the same on every target for the same calls.
//! let _h: u64 = world.state_hash();
//! ```
//!
//! ## The determinism contract
//! The same crate version, given the same sequence of API calls with the same
//! arguments, produces bit-identical state (and [`World::state_hash`]) on
//! every supported target, in debug and release: all loops run in slot
//! order, the broadphase emits pairs in one canonical order, no fused
//! multiply-add, no FPU mode changes, sqrt and trigonometry come from the
//! pinned `libm`, −0 is canonicalised before hashing, and NaN never enters
//! the state (non-finite input is rejected; degenerate corrections are
//! skipped and counted in [`StepStats`]).
//!
//! ## Targets
//! The contract is checked on x86_64, i686 (32-bit), aarch64, riscv64gc,
//! powerpc64le, s390x (big-endian; a snapshot written there restores on a
//! little-endian target to the same bytes and the same future), wasm32,
//! Cortex-M4F, Cortex-M0 and RISC-V 32 (see the README's "Same bits
//! everywhere"). **x87**: on 32-bit x86 without SSE2 (`i586`, or
//! `-C target-feature=-sse2`) `f32` arithmetic goes through the x87 FPU with
//! extended precision and double rounding, which gives other bits than
//! every other target; a world with `f32` there is a compile error
//! ([`Real::TARGET_CHECK`]) that names the alternative: [`Q16`] and [`Q32`]
//! are integer arithmetic and bit-exact on x87 too.
//!
//! ## References
//! [PBD07] Müller et al., *Position Based Dynamics*, 2007.
//! [SMALL] Macklin et al., *Small Steps in Physics Simulation*, 2019.
//! [XPBD] Macklin et al., *XPBD*, 2016.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![allow(clippy::too_many_arguments)]

pub mod body;
pub mod capacities;
pub mod collision;
pub mod config;
pub mod constants;
pub mod constraint;
mod damping;
mod engine;
pub(crate) use engine::with_core;
pub mod error;
pub mod fixed;
pub mod handle;
pub mod input;
mod insert;
pub mod joint;
pub mod math;
pub mod particle;
pub mod real;
pub mod savestate;
pub mod scenes;
mod slice;
pub mod snapshot;
pub(crate) mod state;
pub mod stats;
mod step;
mod store;
pub mod world;

pub use body::api::{JointDesc, JointKind};
pub use body::{BodyContactInfo, BodyContactTarget, BodyDesc, BodyShape, MassProperties, Material};
pub use capacities::Capacities;
pub use collision::{Collider, ContactInfo, ContactTarget, Shape};
pub use config::WorldConfig;
pub use constraint::{Constraint, DistanceKind, Stiffness};
pub use error::{Error, Result};
pub use fixed::{Q16, Q32};
pub use handle::{BodyHandle, ColliderHandle, ConstraintHandle, JointHandle, ParticleHandle};
pub use input::{Applied, Input};
pub use joint::{Frame, Motor, SliderMotor};
pub use math::{Mat3, Quat, Vec3};
pub use particle::ParticleDesc;
pub use real::{Real, ScalarKind};
pub use snapshot::{RestoreError, SnapshotError};
pub use stats::StepStats;
pub use world::{ParticleWorld, RigidWorld, World};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
