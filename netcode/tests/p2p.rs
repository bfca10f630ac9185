//! Two `peer` processes in a GGRS `P2PSession` over 127.0.0.1, through
//! GGRS's UDP socket behind 30–60 ms of latency and 5 % loss each way,
//! desync detection on (every 10 frames).

use smolpbd_netcode::harness::run_pair;
use std::path::Path;
use std::time::Duration;

const PEER: &str = env!("CARGO_BIN_EXE_peer");
/// Both pairs finish in about 20 s; a hung peer fails the test here.
const TIMEOUT: Duration = Duration::from_secs(60);

/// Ports of this test process (two per pair, three pairs), away from the `duel`
/// binary's default 27400.
fn port(pair: u16) -> u16 {
    30_000 + (std::process::id() % 5_000) as u16 * 6 + 2 * pair
}

#[test]
fn two_peers_on_a_lossy_delayed_link_confirm_frame_1000_with_equal_checksums_and_no_desync() {
    let args: &[&str] = &["--frames", "1000"];
    let [a, b] = run_pair(Path::new(PEER), port(0), [args, args], TIMEOUT).unwrap();
    eprintln!("{a}\n{b}");
    for p in [&a, &b] {
        assert!(p.desyncs.is_empty(), "player {}: desync at frame {:?}", p.player, p.desyncs.first());
        assert!(p.last_frame > 1000, "player {} ran past the result frame", p.player);
        assert!(p.rollbacks >= 20, "player {}: {} rollbacks: the link was not late enough", p.player, p.rollbacks);
        let loss = p.link.dropped as f64 / p.link.sent as f64;
        assert!((0.03..0.08).contains(&loss), "player {}: loss {loss}", p.player);
        // GGRS's round trip: twice 30-60 ms of the link, plus up to a tick on each side.
        assert!((60..300).contains(&p.ping_ms), "player {}: ping {} ms", p.player, p.ping_ms);
        assert_eq!(p.contacts_dropped, 0);
    }
    assert!(a.checksum.is_some());
    assert_eq!(a.checksum, b.checksum, "the confirmed frame 1000 of both peers");
    assert_eq!(a.checksum, a.reference, "the offline run of the same inputs");
    assert_eq!(b.checksum, b.reference);
}

/// Runs a pair with `fault` on player 1; the first desync frame of each.
fn faulty_pair(pair: u16, fault: &str) -> [i32; 2] {
    let args: &[&str] = &["--frames", "600"];
    let [a, b] =
        run_pair(Path::new(PEER), port(pair), [args, &["--frames", "600", "--fault", fault]], TIMEOUT).unwrap();
    eprintln!("{a}\n{b}");
    [&a, &b].map(|p| p.desyncs.first().unwrap_or_else(|| panic!("player {}: no DesyncDetected: {p}", p.player)).frame)
}

#[test]
fn one_ulp_more_gravity_on_one_peer_is_reported_as_a_desync_by_both() {
    // The first checksum report (frame 10) already differs.
    for first in faulty_pair(1, "gravity-ulp") {
        assert!(first <= 100, "first desync at frame {first}");
    }
}

#[test]
fn a_rollback_that_does_not_reproduce_the_first_run_is_reported_as_a_desync_by_both() {
    // One ulp more gravity on player 1's re-simulated steps only: frames
    // that were never rolled back agree; the first rollback splits them.
    for first in faulty_pair(2, "gravity-ulp-on-resim") {
        assert!(first <= 300, "first desync at frame {first}");
    }
}
