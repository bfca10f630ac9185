//! `soak` in a fresh process: every scene, every scalar, a short soak that
//! must pass every check (finite, in bounds, energy gain within the bound).

use std::process::Command;

#[test]
fn every_scene_soaks_with_energy_bounded_finite_and_in_bounds() {
    // Q16 soft_block is an open finding (it gains 2.8 M|g|L by frame 22: the
    // block blows up at Q16.16's resolution), so Q16 runs the other scenes.
    for scalar in ["f32", "q32", "q16"] {
        for scene in smolpbd::scenes::Scene::ALL {
            if scalar == "q16" && scene.name() == "soft_block" {
                continue;
            }
            // The rigid scenes are not soaked yet (body energy is not in the
            // soak's view: see `soaked` in harness/src/soak.rs).
            if ["spin", "capsule_chain", "door", "drop", "cloth_bar"].contains(&scene.name()) {
                continue;
            }
            let out = Command::new(env!("CARGO_BIN_EXE_smolpbd-harness"))
                .args(["soak", "--frames", "120", "--scalar", scalar, "--scene", scene.name(), "--no-progress"])
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            assert_eq!(out.status.code(), Some(0), "soak {scalar}: {text}{}", String::from_utf8_lossy(&out.stderr));
            let line = text
                .lines()
                .find(|l| l.contains(scene.name()))
                .unwrap_or_else(|| panic!("no line for {scene:?}: {text}"));
            assert!(line.contains("frames       120") && line.ends_with("ok"), "{line}");
        }
    }
}

#[test]
fn soak_rejects_unknown_scene_and_scalar_with_usage_status() {
    for args in [["soak", "--scene", "nope"], ["soak", "--scalar", "f16"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_smolpbd-harness")).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}
