//! One peer of a two-player [`ggrs::P2PSession`] over UDP, driven by a
//! scripted player ([`bot`]) on a fixed tick, until the frame `frames` is
//! confirmed; then it reports that frame's checksum, which both peers must
//! agree on, and the checksum of an offline run of the same inputs.

use crate::game::{bot, Fault, Game, PadInput, PLAYERS};
use crate::session::{handle_requests, Rollback};
use crate::socket::{LinkConfig, LinkStats, LossyLink};
use ggrs::{DesyncDetection, GgrsEvent, PlayerType, SessionBuilder, SessionState};
use std::fmt;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// How a peer runs.
#[derive(Clone, Debug)]
pub struct PeerOptions {
    /// Local UDP port.
    pub port: u16,
    /// The other peer.
    pub remote: SocketAddr,
    /// This peer's player number, 0 or 1 (the other is the remote's).
    pub player: usize,
    /// The frame whose confirmed checksum is the result.
    pub frames: i32,
    /// Tick rate, Hz (also GGRS's `fps`).
    pub hz: u32,
    /// Local input delay, frames.
    pub input_delay: usize,
    /// GGRS's prediction window, frames.
    pub max_prediction: usize,
    /// Desync detection interval, frames.
    pub desync_interval: u32,
    /// The simulated network.
    pub link: LinkConfig,
    /// A deliberate nondeterminism on this peer.
    pub fault: Fault,
    /// Seed of the scripted players.
    pub seed: u64,
    /// Give up after this long.
    pub timeout: Duration,
}

impl PeerOptions {
    /// Defaults: 1000 frames at 60 Hz, input delay 0 (every late remote input
    /// is a rollback: the most work for the rollback), prediction window 8,
    /// checksums every 10 frames, 30–60 ms and 5 % loss, a 50 s timeout.
    #[must_use]
    pub fn new(port: u16, remote: SocketAddr, player: usize) -> Self {
        Self {
            port,
            remote,
            player,
            frames: 1000,
            hz: 60,
            input_delay: 0,
            max_prediction: 8,
            desync_interval: 10,
            link: LinkConfig { seed: 0x11 + player as u64, ..LinkConfig::default() },
            fault: Fault::None,
            seed: 7,
            timeout: Duration::from_secs(50),
        }
    }
}

/// A `DesyncDetected` event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Desync {
    /// The frame whose checksums differ.
    pub frame: i32,
    /// Ours.
    pub local: u128,
    /// The remote's.
    pub remote: u128,
}

/// What a peer did.
#[derive(Clone, Debug, Default)]
pub struct PeerReport {
    /// The player.
    pub player: usize,
    /// The frame of `checksum`.
    pub frame: i32,
    /// The checksum of `frame` once confirmed (None: not reached, as when
    /// a desync stopped the run).
    pub checksum: Option<u128>,
    /// The same frame's checksum in an offline run of the same inputs (no
    /// network, no rollback).
    pub reference: Option<u128>,
    /// The session's frame at the end.
    pub last_frame: i32,
    /// Loads (rollbacks).
    pub rollbacks: u64,
    /// Frames simulated again after a rollback.
    pub resimulated: u64,
    /// Frames advanced in all.
    pub advanced: u64,
    /// Ticks on which GGRS did not advance (prediction window full).
    pub stalls: u64,
    /// `WaitRecommendation` events.
    pub wait_recommendations: u64,
    /// `DesyncDetected` events.
    pub desyncs: Vec<Desync>,
    /// The link's counters.
    pub link: LinkStats,
    /// Round trip GGRS measured last, ms.
    pub ping_ms: u128,
    /// Goals (the game's own state, for the curious).
    pub score: [u16; PLAYERS],
    /// Contacts dropped for capacity, all steps.
    pub contacts_dropped: u64,
    /// From start to the end of the session.
    pub wall: Duration,
}

impl fmt::Display for PeerReport {
    /// One line of `key=value`, parsed back by [`PeerReport::parse`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let hex = |c: Option<u128>| c.map_or_else(|| "-".to_owned(), |c| format!("{c:032x}"));
        let first = self.desyncs.first().map_or_else(|| "-".to_owned(), |d| d.frame.to_string());
        write!(
            f,
            "player={} frame={} checksum={} reference={} last_frame={} rollbacks={} resimulated={} advanced={} \
             stalls={} waits={} desyncs={} first_desync={} sent={} dropped={} delivered={} received={} ping_ms={} \
             score={}:{} contacts_dropped={} wall_ms={}",
            self.player,
            self.frame,
            hex(self.checksum),
            hex(self.reference),
            self.last_frame,
            self.rollbacks,
            self.resimulated,
            self.advanced,
            self.stalls,
            self.wait_recommendations,
            self.desyncs.len(),
            first,
            self.link.sent,
            self.link.dropped,
            self.link.delivered,
            self.link.received,
            self.ping_ms,
            self.score[0],
            self.score[1],
            self.contacts_dropped,
            self.wall.as_millis(),
        )
    }
}

impl PeerReport {
    /// Reads a line written by `Display` (the desyncs' count and first
    /// frame only).
    #[must_use]
    pub fn parse(line: &str) -> Option<Self> {
        let get = |k: &str| line.split(' ').find_map(|kv| kv.strip_prefix(k)?.strip_prefix('='));
        let num = |k: &str| get(k)?.parse::<u64>().ok();
        let hex = |k: &str| {
            let v = get(k)?;
            Some(if v == "-" { None } else { Some(u128::from_str_radix(v, 16).ok()?) })
        };
        let ndesync = num("desyncs")? as usize;
        let first = get("first_desync")?.parse::<i32>().ok();
        let (s0, s1) = get("score")?.split_once(':')?;
        Some(Self {
            player: num("player")? as usize,
            frame: get("frame")?.parse().ok()?,
            checksum: hex("checksum")?,
            reference: hex("reference")?,
            last_frame: get("last_frame")?.parse().ok()?,
            rollbacks: num("rollbacks")?,
            resimulated: num("resimulated")?,
            advanced: num("advanced")?,
            stalls: num("stalls")?,
            wait_recommendations: num("waits")?,
            desyncs: (0..ndesync).map(|_| Desync { frame: first.unwrap_or(-1), local: 0, remote: 0 }).collect(),
            link: LinkStats {
                sent: num("sent")?,
                dropped: num("dropped")?,
                delivered: num("delivered")?,
                received: num("received")?,
            },
            ping_ms: u128::from(num("ping_ms")?),
            score: [s0.parse().ok()?, s1.parse().ok()?],
            contacts_dropped: num("contacts_dropped")?,
            wall: Duration::from_millis(num("wall_ms")?),
        })
    }
}

/// The inputs of frame `f` as a session with input delay `delay` sees
/// them: each player's scripted input of frame `f − delay`, and the
/// default (no buttons) for the first `delay` frames.
#[must_use]
pub fn delayed_inputs(seed: u64, delay: usize, f: i32) -> [PadInput; PLAYERS] {
    let at = f - delay as i32;
    core::array::from_fn(|p| if at < 0 { PadInput::default() } else { bot(seed, p, at) })
}

/// The offline run: `frames` frames of [`delayed_inputs`], no session.
#[must_use]
pub fn reference(seed: u64, delay: usize, frames: i32) -> u128 {
    let mut game = Game::new();
    for f in 0..frames {
        game.advance(delayed_inputs(seed, delay, f));
    }
    game.checksum()
}

/// After the result (or the first desync), keep the session running this
/// long so the other peer gets the inputs and checksums it still needs.
const LINGER: Duration = Duration::from_millis(1500);

/// Runs one peer to the end.
///
/// # Errors
/// A socket or session error, or the timeout.
pub fn run(opt: &PeerOptions) -> Result<PeerReport, String> {
    let start = Instant::now();
    let remote = 1 - opt.player;
    let link = LossyLink::bind(opt.port, opt.link).map_err(|e| format!("bind port {}: {e}", opt.port))?;
    let link_stats = link.stats();
    let mut session = SessionBuilder::<Rollback>::new()
        .with_num_players(PLAYERS)
        .and_then(|b| b.with_fps(opt.hz as usize))
        .map(|b| {
            b.with_input_delay(opt.input_delay)
                .with_max_prediction_window(opt.max_prediction)
                .with_desync_detection_mode(DesyncDetection::On { interval: opt.desync_interval })
                .with_disconnect_timeout(Duration::from_secs(3))
        })
        .and_then(|b| b.add_player(PlayerType::Local, opt.player))
        .and_then(|b| b.add_player(PlayerType::Remote(opt.remote), remote))
        .and_then(|b| b.start_p2p_session(link))
        .map_err(|e| format!("session: {e}"))?;

    let mut game = Game::new();
    game.fault = opt.fault;
    let mut report = PeerReport { player: opt.player, frame: opt.frames, ..PeerReport::default() };
    // Checksums of the latest save of each recent frame (GGRS keeps at most
    // `max_prediction + 1` frames unconfirmed).
    let mut saves = [(-1i32, 0u128); 256];
    let tick = Duration::from_secs_f64(1.0 / f64::from(opt.hz));
    let mut next_tick = Instant::now();
    let mut linger_until: Option<Instant> = None;
    loop {
        let now = Instant::now();
        if now - start > opt.timeout {
            return Err(format!("timeout after {:?} at frame {}: {report}", opt.timeout, session.current_frame()));
        }
        if linger_until.is_some_and(|t| now >= t) {
            break;
        }
        session.poll_remote_clients();
        let frame_now = session.current_frame();
        for event in session.events() {
            match event {
                GgrsEvent::DesyncDetected { frame, local_checksum, remote_checksum, .. } => {
                    report.desyncs.push(Desync { frame, local: local_checksum, remote: remote_checksum });
                    linger_until.get_or_insert(now + LINGER);
                }
                GgrsEvent::WaitRecommendation { .. } => report.wait_recommendations += 1,
                GgrsEvent::Disconnected { addr } if linger_until.is_none() => {
                    return Err(format!("{addr} disconnected at frame {frame_now}: {report}"));
                }
                _ => {}
            }
        }
        if now >= next_tick && session.current_state() == SessionState::Running {
            // A peer ahead of the other runs its ticks 10 % longer (GGRS's
            // time synchronisation, as in its examples).
            next_tick += if session.frames_ahead() > 0 { tick.mul_f64(1.1) } else { tick };
            if next_tick + tick * 8 < now {
                next_tick = now; // (after a stall of the whole process: no burst)
            }
            let frame = session.current_frame();
            session.add_local_input(opt.player, bot(opt.seed, opt.player, frame)).map_err(|e| format!("input: {e}"))?;
            let requests = session.advance_frame().map_err(|e| format!("advance: {e}"))?;
            let confirmed = session.confirmed_frame();
            handle_requests(&mut game, requests, |f, c| saves[f as usize % saves.len()] = (f, c));
            if session.current_frame() == frame {
                report.stalls += 1;
            }
            // Every save of a frame up to `confirmed + 1` is now final: the
            // rollback to the inputs confirmed so far ran in this call.
            if report.checksum.is_none() && confirmed >= opt.frames {
                let (f, c) = saves[opt.frames as usize % saves.len()];
                assert_eq!(f, opt.frames, "the save of the result frame is still in the ring");
                report.checksum = Some(c);
                linger_until.get_or_insert(now + LINGER);
            }
            if let Ok(stats) = session.network_stats(remote) {
                report.ping_ms = stats.ping;
            }
        }
        // Wake for the next tick, and at least every millisecond to deliver
        // the link's held packets on time.
        let wait = next_tick.saturating_duration_since(Instant::now()).min(Duration::from_millis(1));
        std::thread::sleep(wait);
    }
    report.last_frame = session.current_frame();
    report.rollbacks = game.loads;
    report.resimulated = game.resimulated;
    report.advanced = game.advanced;
    report.link = link_stats.get();
    report.score = game.vars.score;
    report.contacts_dropped = game.contacts_dropped;
    report.wall = start.elapsed();
    if report.checksum.is_some() {
        report.reference = Some(reference(opt.seed, opt.input_delay, opt.frames));
    }
    Ok(report)
}
