//! The calls that carry scalar values, for f32 worlds (`float`).
//!
//! The source of `api_q16` (`smolpbd_q16`, `_q16` calls) and `api_q32`
//! (`smolpbd_q32`, `_q32` calls): `scripts/ffi-gen.py` writes them from
//! this module (`scripts/ffi.sh` fails if they are stale). Write scalar
//! values through `sc` (`sc::R`, `sc::r`, `sc::c`) and C scalar fields as
//! `f32`, so the same text is right for every scalar.

pub mod body;
pub mod desc;
pub mod input;
pub mod particle;
pub mod readback;
pub mod values;
pub mod world;
