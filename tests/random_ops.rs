//! The seeded random-operation program (`smolpbd::scenes::ops`, issue 20):
//! the determinism contract on a workload of API calls the canonical scenes
//! do not make. The cross-target matrix runs the same program on every
//! column; here, in every scalar: it runs to the end, every snapshot it takes
//! restores to the same state hash, it really exercises the API (accepted
//! and rejected calls, snapshots), and it is reproducible.

use smolpbd::scenes::ops::{self, OpsFailure, Summary};
use smolpbd::Real;

use crate::common::per_scalar;

per_scalar!(
    the_program_runs_to_the_end_and_every_snapshot_restores_to_the_same_hash,
    the_program_is_reproducible_frame_by_frame,
    other_seeds_run_and_give_other_worlds,
);

fn run<R: Real>(seed: u64, frames: u32) -> (Result<Summary, OpsFailure>, Vec<u64>) {
    let mut hashes = Vec::new();
    let r = ops::run::<R>(seed, frames, &mut |_, h| hashes.push(h));
    (r, hashes)
}

/// No failure over the canonical program; and it is not a program that does
/// nothing: over 300 frames (~450 operations) at least 150 calls are
/// accepted, at least 20 rejected (full capacities, stale handles, invalid
/// pairs: each must leave the world unchanged) and at least 10 snapshots are
/// restored (each checked to give the same state hash inside `run`).
fn the_program_runs_to_the_end_and_every_snapshot_restores_to_the_same_hash<R: Real>() {
    let (r, hashes) = run::<R>(ops::SEED, ops::FRAMES);
    let sum = r.unwrap_or_else(|e| panic!("{:?}: {e:?}", R::KIND));
    assert_eq!(hashes.len(), ops::FRAMES as usize);
    assert!(sum.accepted >= 150, "{sum:?}");
    assert!(sum.rejected >= 20, "{sum:?}");
    assert!(sum.snapshots >= 10, "{sum:?}");
}

/// Two runs of the same seed give the same hash after every frame.
fn the_program_is_reproducible_frame_by_frame<R: Real>() {
    let (a, ha) = run::<R>(ops::SEED, 120);
    let (b, hb) = run::<R>(ops::SEED, 120);
    assert_eq!(a, b);
    assert_eq!(ha, hb);
}

/// Eight other seeds run without failure for 120 frames, and their worlds
/// differ from the canonical one's (the seed drives the program).
fn other_seeds_run_and_give_other_worlds<R: Real>() {
    let (base, _) = run::<R>(ops::SEED, 120);
    let base = base.unwrap();
    for seed in 1..=8u64 {
        let (r, _) = run::<R>(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15), 120);
        let sum = r.unwrap_or_else(|e| panic!("{:?} seed {seed}: {e:?}", R::KIND));
        assert_ne!(sum.hash, base.hash, "seed {seed}");
    }
}
