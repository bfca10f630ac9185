//! `determinism`: see `smolpbd_fuzz::determinism` (fuzz/src/lib.rs) for the invariants.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| smolpbd_fuzz::determinism(data));
