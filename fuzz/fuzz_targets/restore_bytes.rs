//! `restore_bytes`: see `smolpbd_fuzz::restore_bytes` (fuzz/src/lib.rs) for the invariants.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| smolpbd_fuzz::restore_bytes(data));
