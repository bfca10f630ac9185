//! `soak` in a fresh process: every scene in every scalar, a short soak that
//! must pass every check (finite, in bounds, energy gain within the bound of
//! harness/src/soak.rs). (cloth_bar in Q16.16, an open finding until the
//! fixed-point velocity carry of `Bodies::update_velocities`, is one of them:
//! it crossed the bound by frame 40.)

use std::process::{Command, Output};

/// Frames per scene: 120 (2 s) for the particle and small rigid scenes;
/// fewer for the contact scenes, which cost up to ~15 ms a frame in release
/// (`bin`) and several times that in this debug build, and 3 for the
/// 465-box benchmark `pyramid_large` (~40 ms a frame in release). `cloth_box`
/// runs past its push (frames 120..165) so the push's work is accounted.
fn frames(scene: &str) -> u32 {
    match scene {
        "pyramid_large" => 3,
        "bin" | "pyramid" => 20,
        "stack" | "dominoes" => 60,
        "cloth_box" => 170,
        _ => 120,
    }
}

fn soak(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_smolpbd-harness")).arg("soak").args(args).arg("--no-progress").output().unwrap()
}

#[test]
fn every_scene_soaks_in_every_scalar_with_energy_bounded_finite_and_in_bounds() {
    for scalar in ["f32", "q32", "q16"] {
        for scene in smolpbd::scenes::Scene::ALL {
            let name = scene.name();
            let n = frames(name).to_string();
            let out = soak(&["--frames", &n, "--scalar", scalar, "--scene", name]);
            let text = String::from_utf8_lossy(&out.stdout);
            assert_eq!(
                out.status.code(),
                Some(0),
                "soak {scalar} {name}: {text}{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("soak ")).collect();
            // One report line, every frame run, every check held.
            assert_eq!(lines.len(), 1, "{text}");
            let words: Vec<&str> = lines[0].split_whitespace().collect();
            assert_eq!(&words[1..5], [name, scalar, "frames", n.as_str()], "{}", lines[0]);
            assert!(lines[0].ends_with("ok"), "{}", lines[0]);
        }
    }
}

#[test]
fn cloth_box_push_work_is_counted_not_forgiven() {
    // The 300 N push (frames 120..165) feeds energy in: before its work
    // was counted, f32 cloth_box failed the 0.05 S bound at frame 149
    // (5.2e-2 S, measured). Counted (F·Δx of the box per frame), the gain
    // net of the push's work must stay within the bound (measured: −2.4e-1
    // S at frame 170, the ground's friction dissipates it).
    let out = soak(&["--frames", "170", "--scalar", "f32", "--scene", "cloth_box", "--trace", "10"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    let traced = text.lines().filter(|l| l.starts_with("trace cloth_box frame ")).count();
    assert_eq!(traced, 17, "a trace line every 10 frames: {text}");
}

#[test]
fn scene_lists_and_skips_select_the_scenes_soaked() {
    let out = soak(&["--frames", "5", "--scene", "chain,cradle,spin", "--skip", "cradle"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    let names: Vec<&str> = text.lines().filter_map(|l| l.split_whitespace().nth(1)).collect();
    assert_eq!(names, ["chain", "spin"], "{text}");
}

#[test]
fn soak_rejects_unknown_scene_scalar_and_bad_numbers_with_usage_status() {
    let cases: [&[&str]; 5] = [
        &["--scene", "nope"],
        &["--scene", "chain,nope"],
        &["--skip", "nope"],
        &["--scalar", "f16"],
        &["--trace", "0"],
    ];
    for args in cases {
        let out = soak(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}
