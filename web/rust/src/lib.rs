//! smolpbd for the web: one `no_std` wasm32 module with two export sets.
//!
//! - **The C ABI of `ffi/`** (`smolpbd_world_init`, `smolpbd_particle_add`, ... : every function of
//!   `ffi/include/smolpbd.h`), linked unchanged: worlds of the capacity classes in memory the caller
//!   hands in, every argument validated, status codes. The JS wrapper (`web/smolpbd.js`) builds any
//!   world through it; nothing here validates twice.
//! - **The canonical scenes** (`smolpbd_web_*`, [`scene`]): a few scene slots kept in module memory and
//!   stepped in place, their drawing arrays, their golden hashes, and two interactions (drag a
//!   particle, launch a body), for the demo page and its determinism panel.
//!
//! The module imports one function, `env.abort`, which the C ABI's panic handler calls; the JS wrapper
//! turns it into an exception (there is no panic by construction: `ffi/README.md`). Memory above
//! `__heap_base` is unused by Rust (no allocator): the JS wrapper hands it out as world storage.
#![no_std]

// Link the C ABI: its #[no_mangle] functions become this module's exports.
use ffi as _;

pub mod scene;
