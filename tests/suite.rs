//! The core crate's integration tests, compiled as one test binary (one
//! crate, one link): every `tests/NAME.rs` is a module here, so a scene world
//! type used by several files is compiled once, not once per file (`cargo
//! test` compile time). Run one file's tests with `cargo test --test suite
//! NAME::` (e.g. `cargo test --test suite contacts::`).
//!
//! Cargo.toml sets `autotests = false`: a new `tests/NAME.rs` must be added
//! below, and `every_test_file_is_a_module_of_the_suite` fails until it is.

mod common;

mod bad_input;
mod collisions;
mod constraints;
mod contact_scenes;
mod contacts;
mod far_from_origin;
mod fixed_constraints;
mod fixed_micromath;
mod fixed_physics;
mod fixed_scalar;
mod fixed_scenes;
mod fixed_trajectory;
mod fuzz_replay;
mod no_alloc;
mod physics;
mod random_ops;
mod rigid;
mod rigid_no_alloc;
mod rollback;
mod rollback_contacts;
mod savestate;
mod sizes;
mod sleep;
mod snapshot;
mod snapshot_format;
mod storage;
mod stress;
mod tethers;
mod xpbd;

/// A `tests/*.rs` file that is not a module above would silently never run
/// (`autotests = false`): every one must appear as `mod NAME;` in this file.
#[test]
fn every_test_file_is_a_module_of_the_suite() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let me = std::fs::read_to_string(dir.join("suite.rs")).unwrap();
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else { continue };
        if path.extension().is_some_and(|e| e == "rs") && stem != "suite" && !me.contains(&format!("\nmod {stem};\n")) {
            missing.push(stem.to_string());
        }
    }
    assert!(missing.is_empty(), "tests/*.rs files missing from tests/suite.rs: {missing:?}");
}
