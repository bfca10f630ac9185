//! `scalar`: see `smolpbd_fuzz::scalar` (fuzz/src/lib.rs) for the invariants.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| smolpbd_fuzz::scalar(data));
