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
