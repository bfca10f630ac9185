//! `load_state`: see `smolpbd_fuzz::load_state` (fuzz/src/lib.rs) for the invariants.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| smolpbd_fuzz::load_state(data));
