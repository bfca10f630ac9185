//! A bad network on loopback: [`LossyLink`] wraps GGRS's own
//! [`UdpNonBlockingSocket`] and, on the sending side, drops a share of the
//! packets and holds the others for a latency drawn per packet (so packets
//! also arrive out of order, as on a real path with jitter). The draws come
//! from a seeded PRNG (splitmix64), so which packets are dropped and how
//! long each waits is the same on every run; when they leave depends on
//! the wall clock, which is what the rollback has to absorb.

use crate::game::splitmix;
use ggrs::{Message, NonBlockingSocket, UdpNonBlockingSocket};
use std::cell::Cell;
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// How the link misbehaves.
#[derive(Clone, Copy, Debug)]
pub struct LinkConfig {
    /// Shortest one-way latency.
    pub latency_min: Duration,
    /// Longest one-way latency (uniform between the two).
    pub latency_max: Duration,
    /// Share of packets dropped, in per mille.
    pub loss_per_mille: u32,
    /// PRNG seed.
    pub seed: u64,
}

impl Default for LinkConfig {
    /// 30–60 ms one way, 5 % loss.
    fn default() -> Self {
        Self {
            latency_min: Duration::from_millis(30),
            latency_max: Duration::from_millis(60),
            loss_per_mille: 50,
            seed: 1,
        }
    }
}

/// What the link did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Packets GGRS asked to send.
    pub sent: u64,
    /// Packets dropped.
    pub dropped: u64,
    /// Packets delivered to the UDP socket (after their latency).
    pub delivered: u64,
    /// Packets received.
    pub received: u64,
}

/// GGRS's UDP socket behind simulated latency and loss.
pub struct LossyLink {
    inner: UdpNonBlockingSocket,
    config: LinkConfig,
    state: u64,
    /// Packets waiting for their time, in send order (each with its own
    /// due time: the queue is scanned, not popped from the front only).
    queue: VecDeque<(Instant, Message, SocketAddr)>,
    /// What the link did so far (shared: the session owns the link).
    stats: Rc<Cell<LinkStats>>,
}

impl LossyLink {
    /// Binds GGRS's socket to `port` (all interfaces; the peers talk over
    /// 127.0.0.1).
    ///
    /// # Errors
    /// If the port cannot be bound.
    pub fn bind(port: u16, config: LinkConfig) -> std::io::Result<Self> {
        let inner = UdpNonBlockingSocket::bind_to_port(port)?;
        Ok(Self { inner, config, state: config.seed, queue: VecDeque::new(), stats: Rc::default() })
    }

    fn next(&mut self) -> u64 {
        self.state = self.state.wrapping_add(1);
        splitmix(self.state)
    }

    /// Sends every packet whose time has come.
    pub fn flush(&mut self) {
        let now = Instant::now();
        let mut i = 0;
        while i < self.queue.len() {
            if self.queue[i].0 <= now {
                let (_, msg, addr) = self.queue.remove(i).expect("in range");
                self.inner.send_to(&msg, &addr);
                self.count(|s| s.delivered += 1);
            } else {
                i += 1;
            }
        }
    }

    /// A handle on the link's counters, readable after the session took the
    /// link.
    #[must_use]
    pub fn stats(&self) -> Rc<Cell<LinkStats>> {
        Rc::clone(&self.stats)
    }

    fn count(&self, f: impl FnOnce(&mut LinkStats)) {
        let mut s = self.stats.get();
        f(&mut s);
        self.stats.set(s);
    }

    /// Packets still held.
    #[must_use]
    pub fn in_flight(&self) -> usize {
        self.queue.len()
    }
}

impl NonBlockingSocket<SocketAddr> for LossyLink {
    fn send_to(&mut self, msg: &Message, addr: &SocketAddr) {
        self.count(|s| s.sent += 1);
        let r = self.next();
        if (r % 1000) < u64::from(self.config.loss_per_mille) {
            self.count(|s| s.dropped += 1);
            return;
        }
        let span = self.config.latency_max.saturating_sub(self.config.latency_min).as_micros() as u64;
        let wait = self.config.latency_min + Duration::from_micros((r >> 16) % (span + 1));
        self.queue.push_back((Instant::now() + wait, msg.clone(), *addr));
        self.flush();
    }

    fn receive_all_messages(&mut self) -> Vec<(SocketAddr, Message)> {
        self.flush();
        let got = self.inner.receive_all_messages();
        self.count(|s| s.received += got.len() as u64);
        got
    }
}
