//! `input_decode`: see `smolpbd_fuzz::input_decode` (fuzz/src/lib.rs) for the invariants.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| smolpbd_fuzz::input_decode(data));
