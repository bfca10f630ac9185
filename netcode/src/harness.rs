//! Two peer processes on 127.0.0.1: spawn, wait (with a timeout), read
//! each one's report line.

use crate::peer::PeerReport;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `peer` twice, as player 0 on `port` and player 1 on `port + 1`,
/// each with `extra[player]` appended to its arguments, and returns both
/// reports. Kills both and fails after `timeout`.
///
/// # Errors
/// A peer that could not start, timed out, failed or printed no report.
pub fn run_pair(peer: &Path, port: u16, extra: [&[&str]; 2], timeout: Duration) -> Result<[PeerReport; 2], String> {
    let spawn = |player: usize| -> Result<Child, String> {
        let (local, remote) = (port + player as u16, port + 1 - player as u16);
        Command::new(peer)
            .args(["--port", &local.to_string(), "--remote", &format!("127.0.0.1:{remote}")])
            .args(["--player", &player.to_string()])
            .args(extra[player])
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("spawn {}: {e}", peer.display()))
    };
    let mut children = [spawn(0)?, spawn(1)?];
    let start = Instant::now();
    let mut done = [None, None];
    while done.iter().any(Option::is_none) {
        if start.elapsed() > timeout {
            for c in &mut children {
                let _ = c.kill();
                let _ = c.wait();
            }
            return Err(format!("the pair did not finish within {timeout:?}"));
        }
        for (c, d) in children.iter_mut().zip(&mut done) {
            if d.is_none() {
                *d = c.try_wait().map_err(|e| e.to_string())?;
            }
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let mut reports = Vec::new();
    for (player, (c, status)) in children.into_iter().zip(done).enumerate() {
        let out = c.wait_with_output().map_err(|e| e.to_string())?;
        let text = String::from_utf8_lossy(&out.stdout);
        let status = status.expect("finished");
        if !status.success() {
            return Err(format!("peer {player} failed ({status}): {text}"));
        }
        let line = text
            .lines()
            .rev()
            .find(|l| l.starts_with("player="))
            .ok_or(format!("peer {player}: no report in {text:?}"))?;
        reports.push(PeerReport::parse(line).ok_or(format!("peer {player}: unreadable report {line:?}"))?);
    }
    let [a, b]: [PeerReport; 2] = reports.try_into().map_err(|_| "two reports".to_owned())?;
    Ok([a, b])
}
