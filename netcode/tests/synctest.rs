//! `SyncTestSession`: every frame is simulated, then GGRS rolls back
//! `check_distance` frames, re-simulates them and compares the checksums of
//! the re-simulated saves with the first ones.

use ggrs::{GgrsError, SessionBuilder};
use smolpbd_netcode::game::{bot, Fault, Game, PLAYERS};
use smolpbd_netcode::peer::reference;
use smolpbd_netcode::session::{handle_requests, Rollback};

const SEED: u64 = 7;
/// Frames: a few hundred (past the first kicks, goals and banner tugs).
const FRAMES: i32 = 300;

/// Runs a sync test of `frames` frames; the game and the session's result.
fn sync_test(frames: i32, check_distance: usize, fault: Fault) -> (Game, Result<(), GgrsError>) {
    let mut session = SessionBuilder::<Rollback>::new()
        .with_num_players(PLAYERS)
        .unwrap()
        .with_max_prediction_window(check_distance + 1)
        .with_check_distance(check_distance)
        .start_synctest_session()
        .unwrap();
    let mut game = Game::new();
    game.fault = fault;
    for f in 0..frames {
        for p in 0..PLAYERS {
            session.add_local_input(p, bot(SEED, p, f)).unwrap();
        }
        match session.advance_frame() {
            Ok(requests) => handle_requests(&mut game, requests, |_, _| {}),
            Err(e) => return (game, Err(e)),
        }
    }
    (game, Ok(()))
}

#[test]
fn sync_test_with_check_distance_7_passes_and_ends_at_the_straight_runs_checksum() {
    let d = 7;
    let (game, result) = sync_test(FRAMES, d, Fault::None);
    result.expect("the game is deterministic under rollback");
    assert_eq!(game.vars.frame, FRAMES);
    // Every frame after the first d + 1 loads the save of d frames before
    // and re-simulates those d frames.
    let rollbacks = (FRAMES - d as i32 - 1) as u64;
    assert_eq!(game.loads, rollbacks);
    assert_eq!(game.resimulated, rollbacks * d as u64);
    assert_eq!(game.advanced, FRAMES as u64 + game.resimulated);
    assert_eq!(game.contacts_dropped, 0, "the capacities hold every contact");
    // The same inputs without a session: the same checksum, world and vars.
    assert_eq!(game.checksum(), reference(SEED, 0, FRAMES));
    eprintln!(
        "sync test: {FRAMES} frames, check distance {d}, {} rollbacks, {} frames re-simulated, score {:?}, checksum {:032x}",
        game.loads,
        game.resimulated,
        game.vars.score,
        game.checksum()
    );
}

#[test]
fn sync_test_reports_one_ulp_of_gravity_on_resimulated_frames_as_a_mismatched_checksum() {
    let d = 7;
    let (game, result) = sync_test(FRAMES, d, Fault::GravityUlpOnResim);
    match result {
        Err(GgrsError::MismatchedChecksum { current_frame, mismatched_frames }) => {
            // The first re-simulation is of frames 1..=7 at frame 8; its
            // saves are compared on the next advance.
            assert!(current_frame <= 2 * d as i32 + 2, "caught at frame {current_frame}");
            assert!(!mismatched_frames.is_empty());
            eprintln!("sync test with one ulp of gravity on re-simulated frames: mismatch at frame {current_frame}, frames {mismatched_frames:?}");
        }
        other => panic!("expected MismatchedChecksum, got {other:?} at frame {}", game.vars.frame),
    }
}

#[test]
fn sync_test_with_check_distance_1_to_7_passes_on_a_short_run() {
    for d in 1..=7 {
        let (game, result) = sync_test(60, d, Fault::None);
        result.unwrap_or_else(|e| panic!("check distance {d}: {e}"));
        assert_eq!(game.checksum(), reference(SEED, 0, 60), "check distance {d}");
    }
}
