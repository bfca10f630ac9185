//! `body_restore`: see `smolpbd_fuzz::body_restore` (fuzz/src/lib.rs) for the invariants.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| smolpbd_fuzz::body_restore(data));
