//! Pairs of `peer` processes over 127.0.0.1 (the binary beside this one),
//! all at once: a clean pair; a pair where player 1 has one ulp more
//! gravity on every step; a pair where player 1 has it on re-simulated
//! steps only (a rollback that does not reproduce the first run). Both
//! faulty pairs must be reported as desyncs. Prints the figures and exits
//! non-zero if the clean pair's confirmed checksums differ (from each
//! other or from the offline run), if it saw a desync, or if a faulty pair
//! did not.
//!
//! `duel [--frames 1000] [--port 27400] [--timeout 60]`

use smolpbd_netcode::harness::run_pair;
use smolpbd_netcode::peer::PeerReport;
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |k: &str| args.iter().position(|a| a == k).and_then(|i| args.get(i + 1)).cloned();
    let frames = get("--frames").unwrap_or_else(|| "1000".into());
    let port: u16 = get("--port").and_then(|p| p.parse().ok()).unwrap_or(27400);
    let timeout = Duration::from_secs(get("--timeout").and_then(|t| t.parse().ok()).unwrap_or(60));
    let peer =
        std::env::current_exe().expect("own path").with_file_name(format!("peer{}", std::env::consts::EXE_SUFFIX));
    let start = Instant::now();
    let clean = {
        let (peer, frames) = (peer.clone(), frames.clone());
        std::thread::spawn(move || {
            let f: &[&str] = &["--frames", &frames];
            run_pair(&peer, port, [f, f], timeout)
        })
    };
    let faulty = |fault: &'static str, port: u16| {
        let peer = peer.clone();
        std::thread::spawn(move || {
            run_pair(&peer, port, [&["--frames", "600"], &["--frames", "600", "--fault", fault]], timeout)
        })
    };
    let faulty = [
        ("one ulp more gravity on player 1", faulty("gravity-ulp", port + 2)),
        ("one ulp more gravity on player 1's re-simulated steps", faulty("gravity-ulp-on-resim", port + 4)),
    ];
    let clean = clean.join().expect("the clean pair's thread");
    let mut ok = true;
    match &clean {
        Ok(r) => {
            println!("clean pair (30-60 ms one way, 5 % loss each way, input delay 0, 60 Hz):");
            table(r);
            let agree = r[0].checksum.is_some() && r[0].checksum == r[1].checksum && r[0].checksum == r[0].reference;
            let desyncs = r[0].desyncs.len() + r[1].desyncs.len();
            println!("final checksums equal (and equal to the offline run): {agree}; desyncs: {desyncs}");
            ok &= agree && desyncs == 0;
        }
        Err(e) => {
            println!("clean pair failed: {e}");
            ok = false;
        }
    }
    for (what, pair) in faulty {
        match pair.join().expect("a faulty pair's thread") {
            Ok(r) => {
                println!("pair with {what}:");
                table(&r);
                let caught = r.iter().all(|p| !p.desyncs.is_empty());
                println!("desync reported by both peers: {caught}");
                ok &= caught;
            }
            Err(e) => {
                println!("pair with {what} failed: {e}");
                ok = false;
            }
        }
    }
    println!("wall time of the three pairs: {:.1} s", start.elapsed().as_secs_f64());
    std::process::exit(i32::from(!ok));
}

fn table(r: &[PeerReport; 2]) {
    let hex = |c: Option<u128>| c.map_or_else(|| "-".to_owned(), |c| format!("{c:032x}"));
    println!(
        "  {:>6} {:>6} {:>6} {:>9} {:>7} {:>6} {:>5} {:>6} {:>7} {:>5} {:>8} {:>6} {:>7}  checksum of the confirmed frame",
        "player", "target", "last", "rollbacks", "resim", "stalls", "sent", "lost", "lost %", "ping", "desyncs", "first", "wall s"
    );
    for p in r {
        let first = p.desyncs.first().map_or_else(|| "-".to_owned(), |d| d.frame.to_string());
        println!(
            "  {:>6} {:>6} {:>6} {:>9} {:>7} {:>6} {:>5} {:>6} {:>7.1} {:>5} {:>8} {:>6} {:>7.1}  {}",
            p.player,
            p.frame,
            p.last_frame,
            p.rollbacks,
            p.resimulated,
            p.stalls,
            p.link.sent,
            p.link.dropped,
            100.0 * p.link.dropped as f64 / p.link.sent.max(1) as f64,
            p.ping_ms,
            p.desyncs.len(),
            first,
            p.wall.as_secs_f64(),
            hex(p.checksum)
        );
    }
    println!("  offline run of the same inputs: {}", hex(r[0].reference));
}
