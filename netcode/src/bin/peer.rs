//! One peer of a two-player GGRS `P2PSession` over UDP on a lossy,
//! delayed link; prints one report line (`player=... checksum=...`).
//!
//! ```text
//! peer --port 7000 --remote 127.0.0.1:7001 --player 0 [--frames 1000] [--hz 60] [--delay 0]
//!      [--latency 30-60] [--loss-per-mille 50] [--interval 10] [--fault none|gravity-ulp|gravity-ulp-on-resim]
//!      [--seed 7] [--timeout 50]
//! ```

use smolpbd_netcode::game::Fault;
use smolpbd_netcode::peer::{run, PeerOptions};
use std::time::Duration;

fn main() {
    match parse(std::env::args().skip(1).collect()).and_then(|o| run(&o)) {
        Ok(report) => println!("{report}"),
        Err(e) => {
            eprintln!("peer: {e}");
            std::process::exit(1);
        }
    }
}

fn parse(args: Vec<String>) -> Result<PeerOptions, String> {
    let get = |k: &str| -> Option<String> {
        let i = args.iter().position(|a| a == k)?;
        args.get(i + 1).cloned()
    };
    let num = |v: Option<String>, k: &str| -> Result<Option<u64>, String> {
        v.map(|v| v.parse::<u64>().map_err(|e| format!("{k} {v}: {e}"))).transpose()
    };
    let port = num(get("--port"), "--port")?.ok_or("--port is required")? as u16;
    let remote = get("--remote").ok_or("--remote is required")?.parse().map_err(|e| format!("--remote: {e}"))?;
    let player = num(get("--player"), "--player")?.ok_or("--player is required")? as usize;
    if player > 1 {
        return Err("--player is 0 or 1".into());
    }
    let mut o = PeerOptions::new(port, remote, player);
    if let Some(v) = num(get("--frames"), "--frames")? {
        o.frames = v as i32;
    }
    if let Some(v) = num(get("--hz"), "--hz")? {
        o.hz = v as u32;
    }
    if let Some(v) = num(get("--delay"), "--delay")? {
        o.input_delay = v as usize;
    }
    if let Some(v) = num(get("--interval"), "--interval")? {
        o.desync_interval = v as u32;
    }
    if let Some(v) = num(get("--loss-per-mille"), "--loss-per-mille")? {
        o.link.loss_per_mille = v as u32;
    }
    if let Some(v) = num(get("--seed"), "--seed")? {
        o.seed = v;
    }
    if let Some(v) = num(get("--timeout"), "--timeout")? {
        o.timeout = Duration::from_secs(v);
    }
    if let Some(v) = get("--latency") {
        let (a, b) = v.split_once('-').ok_or("--latency MIN-MAX (ms)")?;
        let ms = |s: &str| s.parse::<u64>().map(Duration::from_millis).map_err(|e| format!("--latency: {e}"));
        (o.link.latency_min, o.link.latency_max) = (ms(a)?, ms(b)?);
    }
    o.fault = match get("--fault").as_deref() {
        None | Some("none") => Fault::None,
        Some("gravity-ulp") => Fault::GravityUlp,
        Some("gravity-ulp-on-resim") => Fault::GravityUlpOnResim,
        Some(f) => return Err(format!("--fault {f}: none, gravity-ulp or gravity-ulp-on-resim")),
    };
    Ok(o)
}
