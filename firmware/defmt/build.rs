//! Puts memory.x where the linker (cortex-m-rt's link.x) finds it, and rebuilds when it changes.
use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    fs::copy("memory.x", out.join("memory.x")).expect("copy memory.x");
    // cortex-m-rt's `device` feature includes device.x; src/main.rs points every vector at
    // DefaultHandler, so it is empty.
    fs::write(out.join("device.x"), "/* no device interrupt handlers: see src/main.rs */\n").expect("write device.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
}
