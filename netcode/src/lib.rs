//! Rollback netcode for a smolpbd game with [GGRS](https://github.com/gschup/ggrs) 0.13.
//!
//! - [`game`]: the game (a smolpbd world with rigid bodies and a cloth,
//!   two players' one-byte inputs, save and load, the checksum);
//! - [`session`]: GGRS's `Config` for it and the request handler;
//! - [`socket`]: GGRS's UDP socket behind simulated latency and loss;
//! - [`peer`]: one peer of a `P2PSession` (the `peer` binary);
//! - [`harness`]: two peer processes on loopback (the `duel` binary).
//!
//! `tests/synctest.rs` runs `SyncTestSession`s; `tests/p2p.rs` runs the
//! two processes. See README.md.

#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod game;
pub mod harness;
pub mod peer;
pub mod session;
pub mod socket;
