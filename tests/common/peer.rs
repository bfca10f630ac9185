//! The rollback session of `tests/rollback.rs` and
//! `tests/rollback_contacts.rs`, after GGRS's `P2PSession` and
//! `SyncTestSession`, generic over the game (its scene, its players' inputs
//! and how a frame is applied).
//!
//! Two simulated peers each own one input stream and send every frame's
//! input (encoded with `Input::encode`) to the other over a link with a
//! fixed delay. A peer does not wait: it predicts the remote input (the last
//! one it received), simulates, and saves a snapshot at the start of every
//! frame in a ring. When a remote input arrives that differs from the
//! prediction used for its frame, the peer restores the snapshot of that
//! frame (the state at the first mispredicted frame is confirmed: every
//! input before it is known and was applied correctly) and re-simulates up
//! to the present.

use smolpbd::Input;

/// Snapshots kept: the most frames a peer may run ahead of its confirmed
/// frame (GGRS's `max_prediction` + 1).
pub const RING: usize = 8;

/// A frame's input from one peer (or nothing).
pub type FrameInput = Option<Input<f32>>;

/// What the session needs of a game.
pub trait Game {
    /// The world and the handles the players see.
    type Scene;
    /// The scene at frame 0, the same on every peer.
    fn scene() -> Self::Scene;
    /// Peer `peer`'s input for frame `f`: a function of the frame and of the
    /// handles the peer sees (never of its predicted state, which differs
    /// between peers).
    fn input(peer: usize, f: usize, s: &Self::Scene) -> FrameInput;
    /// Applies both peers' inputs (peer 0's first: the order is part of the
    /// protocol) and steps.
    fn advance(s: &mut Self::Scene, inputs: [&FrameInput; 2]);
    /// The world's snapshot.
    fn snap(s: &Self::Scene) -> Vec<u8>;
    /// Restores the world from its own snapshot.
    fn restore(s: &mut Self::Scene, bytes: &[u8]);
    /// The world's state hash.
    fn hash(s: &Self::Scene) -> u64;
}

/// Implements [`Game`] for the unit struct `$game` from the calling file's
/// `scene() -> Scene` (its world in `Scene::world`), `player_input(peer, f,
/// &Scene)` and `advance(&mut world, inputs)`.
macro_rules! game {
    ($game:ident) => {
        impl crate::common::peer::Game for $game {
            type Scene = Scene;
            fn scene() -> Scene {
                scene()
            }
            fn input(peer: usize, f: usize, s: &Scene) -> crate::common::peer::FrameInput {
                player_input(peer, f, s)
            }
            fn advance(s: &mut Scene, inputs: [&crate::common::peer::FrameInput; 2]) {
                advance(&mut s.world, inputs);
            }
            fn snap(s: &Scene) -> Vec<u8> {
                crate::common::snap::snap(&s.world)
            }
            fn restore(s: &mut Scene, bytes: &[u8]) {
                s.world.restore(bytes).expect("own snapshot restores");
            }
            fn hash(s: &Scene) -> u64 {
                s.world.state_hash()
            }
        }
    };
}
pub(crate) use game;

/// An input on the wire: a tag byte, then `Input::encode`.
pub fn encode(i: &FrameInput) -> Vec<u8> {
    let mut b = vec![0u8; 1 + Input::<f32>::MAX_ENCODED_BYTES];
    match i {
        None => b.truncate(1),
        Some(i) => {
            b[0] = 1;
            let n = i.encode(&mut b[1..]).unwrap();
            b.truncate(1 + n);
        }
    }
    b
}

/// The inverse of [`encode`]; the message must be consumed exactly.
pub fn decode(b: &[u8]) -> FrameInput {
    match b[0] {
        0 => None,
        _ => {
            let (i, n) = Input::decode(&b[1..]).unwrap();
            assert_eq!(n + 1, b.len(), "message fully consumed");
            Some(i)
        }
    }
}

/// One peer of the session.
pub struct Peer<G: Game> {
    pub id: usize,
    pub s: G::Scene,
    /// Next frame to simulate (the world is at its start).
    pub frame: usize,
    local: Vec<FrameInput>,
    /// Remote inputs received so far (they arrive in order).
    pub remote: Vec<FrameInput>,
    /// The remote input each simulated frame used (received or predicted).
    used: Vec<FrameInput>,
    /// `ring[f % RING]`: snapshot at the start of frame `f`.
    ring: Vec<Vec<u8>>,
    pub rollbacks: usize,
    pub resimulated: usize,
}

impl<G: Game> Peer<G> {
    pub fn new(id: usize) -> Self {
        Peer {
            id,
            s: G::scene(),
            frame: 0,
            local: Vec::new(),
            remote: Vec::new(),
            used: Vec::new(),
            ring: vec![Vec::new(); RING],
            rollbacks: 0,
            resimulated: 0,
        }
    }
    /// The remote input for frame `f`: received, else the last received
    /// ("repeat last", GGRS's default prediction), else nothing.
    fn remote_for(&self, f: usize) -> FrameInput {
        match self.remote.get(f) {
            Some(i) => *i,
            None => self.remote.last().copied().flatten(),
        }
    }
    /// Saves a snapshot, applies the frame's inputs in peer order, steps.
    fn simulate(&mut self, f: usize) {
        self.ring[f % RING] = G::snap(&self.s);
        let remote = self.remote_for(f);
        let (mine, theirs) = (self.local[f], remote);
        let inputs = if self.id == 0 { [&mine, &theirs] } else { [&theirs, &mine] };
        G::advance(&mut self.s, inputs);
        if self.used.len() == f {
            self.used.push(remote);
        } else {
            self.used[f] = remote;
        }
    }
    /// Takes in a remote input (for the next frame in order); rolls back and
    /// re-simulates if the prediction used for that frame was wrong.
    pub fn receive(&mut self, bytes: &[u8]) {
        let f = self.remote.len();
        let input = decode(bytes);
        self.remote.push(input);
        if f < self.frame && self.used[f] != input {
            assert!(self.frame - f < RING, "peer {} ran {} frames ahead of frame {f}", self.id, self.frame - f);
            G::restore(&mut self.s, &self.ring[f % RING]);
            self.rollbacks += 1;
            for g in f..self.frame {
                self.simulate(g);
                self.resimulated += 1;
            }
        }
    }
    /// Produces this frame's local input (to send) and simulates the frame.
    pub fn tick(&mut self) -> Vec<u8> {
        let f = self.frame;
        let mine = G::input(self.id, f, &self.s);
        self.local.push(mine);
        self.simulate(f);
        self.frame += 1;
        encode(&mine)
    }
}

/// Runs two peers over a link with `delay` frames of latency each way.
pub fn run_peers<G: Game>(delay: usize, frames: usize) -> [Peer<G>; 2] {
    let mut peers = [Peer::<G>::new(0), Peer::<G>::new(1)];
    // In flight: (arrival frame, destination, bytes), in sending order.
    let mut wire: Vec<(usize, usize, Vec<u8>)> = Vec::new();
    for t in 0..frames {
        // Deliver what arrives by now, in order.
        let (now, later): (Vec<_>, Vec<_>) = wire.drain(..).partition(|m| m.0 <= t);
        wire = later;
        for (_, to, bytes) in now {
            peers[to].receive(&bytes);
        }
        for (p, peer) in peers.iter_mut().enumerate() {
            let bytes = peer.tick();
            wire.push((t + delay, 1 - p, bytes));
        }
    }
    // The link drains: the last inputs arrive and the last corrections run.
    for (_, to, bytes) in wire {
        peers[to].receive(&bytes);
    }
    peers
}

/// GGRS's SyncTest: on every frame, roll back `k` frames, re-simulate them
/// with the same inputs and compare every re-simulated hash with the
/// straight run's `hashes`; the end state must equal its snapshot `bytes`.
pub fn sync_test<G: Game>(k: usize, hashes: &[u64], bytes: &[u8]) {
    let mut s = G::scene();
    let mut ring: Vec<Vec<u8>> = vec![Vec::new(); k + 1];
    let mut inputs = Vec::new();
    for (t, &want) in hashes.iter().enumerate() {
        inputs.push([G::input(0, t, &s), G::input(1, t, &s)]);
        ring[t % (k + 1)] = G::snap(&s);
        G::advance(&mut s, [&inputs[t][0], &inputs[t][1]]);
        assert_eq!(G::hash(&s), want, "k={k}: frame {t} differs from the straight run");
        if t + 1 >= k {
            let from = t + 1 - k;
            G::restore(&mut s, &ring[from % (k + 1)]);
            for g in from..=t {
                ring[g % (k + 1)] = G::snap(&s);
                G::advance(&mut s, [&inputs[g][0], &inputs[g][1]]);
                assert_eq!(G::hash(&s), hashes[g], "k={k}: re-simulated frame {g} (at {t}) differs");
            }
        }
    }
    assert_eq!(G::snap(&s), bytes, "k={k}: final state");
}
