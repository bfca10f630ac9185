//! `record` in one process, `replay` in a fresh one: every hash matches; a
//! perturbed replay exits with status 1 and names the divergent frame.

use std::process::Command;

fn harness() -> Command {
    Command::new(env!("CARGO_BIN_EXE_smolpbd-harness"))
}

#[test]
fn a_recording_replays_in_a_fresh_process_with_every_hash_matching() {
    let dir = std::env::temp_dir().join(format!("smolpbd-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("chain.rec");
    let file = file.to_str().unwrap();
    for scalar in ["f32", "q32"] {
        let rec =
            harness().args(["record", "chain", "--frames", "120", "--scalar", scalar, "--out", file]).output().unwrap();
        assert!(rec.status.success(), "record: {}", String::from_utf8_lossy(&rec.stderr));
        let rep = harness().args(["replay", file]).output().unwrap();
        let out = String::from_utf8_lossy(&rep.stdout);
        assert_eq!(rep.status.code(), Some(0), "replay {scalar}: {out}");
        assert!(out.contains("all 120 frame hashes match"), "{out}");
        let bad = harness().args(["replay", file, "--perturb", "50"]).output().unwrap();
        let out = String::from_utf8_lossy(&bad.stdout);
        assert_eq!(bad.status.code(), Some(1), "perturbed replay {scalar}: {out}");
        assert!(out.contains("first divergent frame 50"), "{out}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_contact_scene_recording_replays_in_a_fresh_process_and_a_perturbed_replay_names_the_body() {
    // The stack (ten boxes resting on each other): the script's inputs are
    // body impulses at frames 15, 35, 55; the perturbation (1 mN·s up at
    // frame 40) hits the first dynamic body, the bottom box, and through the
    // contacts the boxes above it.
    let dir = std::env::temp_dir().join(format!("smolpbd-replay-contacts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("stack.rec");
    let file = file.to_str().unwrap();
    let rec = harness().args(["record", "stack", "--frames", "60", "--out", file]).output().unwrap();
    assert!(rec.status.success(), "record: {}", String::from_utf8_lossy(&rec.stderr));
    let rep = harness().args(["replay", file]).output().unwrap();
    let out = String::from_utf8_lossy(&rep.stdout);
    assert_eq!(rep.status.code(), Some(0), "replay: {out}");
    assert!(out.contains("all 60 frame hashes match"), "{out}");
    let bad = harness().args(["replay", file, "--perturb", "40"]).output().unwrap();
    let out = String::from_utf8_lossy(&bad.stdout);
    assert_eq!(bad.status.code(), Some(1), "perturbed replay: {out}");
    assert!(out.contains("first divergent frame 40"), "{out}");
    // The field-level diff at keyframe 60 names a body's position with both values.
    assert!(out.contains("field differences at keyframe 60"), "{out}");
    assert!(
        out.lines().any(|l| l.contains("body ") && l.contains("(gen 0): position.") && l.contains(" vs ")),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
