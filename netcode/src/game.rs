//! The game: an arena with a ground and four walls, two player balls, a
//! stack of four crates, a match ball and an 8 × 8 cloth banner pinned at
//! its top corners. Each player rolls their ball with a force, kicks it
//! (an impulse, with a cooldown) and tugs "their" bottom corner of the
//! banner. A goal is scored when the match ball crosses a goal line; it is
//! put back on the centre spot.
//!
//! Everything that influences the future is either in the smolpbd world
//! (saved with [`smolpbd::World::save_state`]) or in [`Vars`] (a few bytes
//! saved beside it), and every frame runs the same code in the same order
//! on every peer: inputs of player 0, then player 1, then the step, then
//! the goal check.

use serde::{Deserialize, Serialize};
use smolpbd::{
    world, BodyDesc, BodyHandle, Collider, DistanceKind, ParticleDesc, ParticleHandle, Quat, Shape, Stiffness, Vec3,
    WorldConfig,
};

/// Cloth banner particles per side.
pub const CLOTH: usize = 8;
/// Crates in the stack.
pub const CRATES: usize = 4;
/// Players.
pub const PLAYERS: usize = 2;

/// The world: every capacity named. Particle contacts are the banner's
/// with the ground and the walls; body contacts are the bodies' with the
/// ground, the walls and each other (up to 4 points a pair) plus the
/// banner's with the bodies.
pub type ArenaWorld = world!(f32 {
    particles: CLOTH * CLOTH,
    constraints: 2 * CLOTH * (CLOTH - 1) + 2 * (CLOTH - 1) * (CLOTH - 1),
    contacts: 2 * CLOTH * CLOTH,
    colliders: 5,
    bodies: PLAYERS + CRATES + 1,
    body_contacts: 256,
});

/// Half the arena's length along x (the goal lines are inside it), m.
pub const HALF_X: f32 = 3.0;
/// Half the arena's width along z, m.
pub const HALF_Z: f32 = 2.0;
/// The match ball is in a goal past this |x|, m.
pub const GOAL_X: f32 = 2.6;
/// Rolling force of a held direction, N.
pub const PUSH: f32 = 120.0;
/// Kick impulse, N·s (mostly up, a little along the held direction).
pub const KICK: f32 = 40.0;
/// Frames between two kicks of one player.
pub const KICK_COOLDOWN: u8 = 30;
/// Tug force on the player's banner corner, N.
pub const TUG: f32 = 1.5;

/// One player's input for one frame: one byte of buttons, the only thing
/// that crosses the network. Discrete (held buttons), so GGRS's "repeat
/// last" prediction is right on most frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct PadInput(pub u8);

impl PadInput {
    /// Roll towards −x.
    pub const LEFT: u8 = 1;
    /// Roll towards +x.
    pub const RIGHT: u8 = 2;
    /// Roll towards −z.
    pub const UP: u8 = 4;
    /// Roll towards +z.
    pub const DOWN: u8 = 8;
    /// Kick (an upward impulse), when the cooldown allows.
    pub const KICK: u8 = 16;
    /// Tug the player's banner corner in the held direction.
    pub const TUG: u8 = 32;

    /// Whether every bit of `b` is pressed.
    #[must_use]
    pub fn has(self, b: u8) -> bool {
        self.0 & b == b
    }

    /// The held direction in the ground plane (not normalised: diagonals
    /// are √2 longer, as on a d-pad).
    #[must_use]
    pub fn direction(self) -> Vec3<f32> {
        let axis = |neg, pos| f32::from(u8::from(self.has(pos))) - f32::from(u8::from(self.has(neg)));
        Vec3::new(axis(Self::LEFT, Self::RIGHT), 0.0, axis(Self::UP, Self::DOWN))
    }
}

/// Game state that is not in the world: saved beside it, hashed into the
/// upper 64 bits of the checksum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Vars {
    /// The GGRS frame this state is at (frames advanced since the start).
    pub frame: i32,
    /// Frames until each player may kick again.
    pub cooldown: [u8; PLAYERS],
    /// Goals scored by each player.
    pub score: [u16; PLAYERS],
}

impl Vars {
    /// Encoded size, bytes.
    pub const BYTES: usize = 4 + PLAYERS + 2 * PLAYERS;

    /// Fixed-width little-endian encoding.
    #[must_use]
    pub fn encode(&self) -> [u8; Self::BYTES] {
        let mut b = [0; Self::BYTES];
        b[..4].copy_from_slice(&self.frame.to_le_bytes());
        b[4..6].copy_from_slice(&self.cooldown);
        b[6..8].copy_from_slice(&self.score[0].to_le_bytes());
        b[8..10].copy_from_slice(&self.score[1].to_le_bytes());
        b
    }

    /// The inverse of [`Vars::encode`].
    #[must_use]
    pub fn decode(b: &[u8; Self::BYTES]) -> Self {
        Self {
            frame: i32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            cooldown: [b[4], b[5]],
            score: [u16::from_le_bytes([b[6], b[7]]), u16::from_le_bytes([b[8], b[9]])],
        }
    }

    /// FNV-1a (64-bit) over the encoding, finished with [`splitmix`] (FNV
    /// alone mixes its last bytes into few bits).
    #[must_use]
    pub fn hash(&self) -> u64 {
        splitmix(
            self.encode().iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)),
        )
    }
}

/// A deliberate nondeterminism, for showing that GGRS catches one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fault {
    /// None: the game is deterministic.
    #[default]
    None,
    /// Gravity one ulp stronger on every step (one peer built differently).
    GravityUlp,
    /// Gravity one ulp stronger on the steps that re-simulate a frame
    /// already simulated once (a rollback that does not reproduce the
    /// first run: what a `SyncTestSession` is for).
    GravityUlpOnResim,
}

/// The handles of the things the game logic touches. They are the same on
/// every peer: the arena is built by the same calls in the same order.
#[derive(Clone, Copy, Debug)]
pub struct Handles {
    /// Each player's ball.
    pub players: [BodyHandle; PLAYERS],
    /// The crates.
    pub crates: [BodyHandle; CRATES],
    /// The match ball.
    pub ball: BodyHandle,
    /// Each player's banner corner (bottom left, bottom right).
    pub corners: [ParticleHandle; PLAYERS],
}

/// Where the match ball is put back after a goal, m.
pub const BALL_SPOT: Vec3<f32> = Vec3::new(0.0, 0.15, 0.0);

/// Config: 8 substeps, no particle self-collision, a little damping.
#[must_use]
pub fn config() -> WorldConfig<f32> {
    WorldConfig { substeps: 8, iterations: 1, particle_collisions: false, damping: 0.01, ..WorldConfig::default() }
}

/// Builds the arena into an empty `world`.
///
/// # Errors
/// None with these capacities; a smaller world would return `CapacityFull`.
pub fn populate(w: &mut ArenaWorld) -> smolpbd::Result<Handles> {
    let plane = |normal, offset| Collider::new(Shape::Plane { normal, offset });
    w.add_collider(plane(Vec3::Y, 0.0))?;
    w.add_collider(plane(Vec3::X, -HALF_X))?;
    w.add_collider(plane(-Vec3::X, -HALF_X))?;
    w.add_collider(plane(Vec3::Z, -HALF_Z))?;
    w.add_collider(plane(-Vec3::Z, -HALF_Z))?;
    let players = [
        w.add_body(BodyDesc::sphere(Vec3::new(-1.5, 0.2, 0.0), 0.2, 500.0)?)?,
        w.add_body(BodyDesc::sphere(Vec3::new(1.5, 0.2, 0.0), 0.2, 500.0)?)?,
    ];
    // A 2 × 2 stack of crates (two on the ground, two on top), off centre.
    let h = 0.15;
    let mut crates = [players[0]; CRATES];
    for (k, c) in crates.iter_mut().enumerate() {
        let at = Vec3::new(-0.16 + 0.32 * (k % 2) as f32, h + 2.0 * h * (k / 2) as f32, -0.9);
        *c = w.add_body(BodyDesc::cuboid(at, Vec3::splat(h), 300.0)?)?;
    }
    let ball = w.add_body(BodyDesc::sphere(BALL_SPOT, 0.15, 200.0)?)?;
    // The banner hangs in the plane z = 1.2, pinned at its top corners.
    let spacing = 0.1;
    let x0 = -spacing * (CLOTH - 1) as f32 / 2.0;
    let mut grid = [None; CLOTH * CLOTH];
    for r in 0..CLOTH {
        for c in 0..CLOTH {
            let x = Vec3::new(x0 + spacing * c as f32, 1.0 - spacing * r as f32, 1.2);
            let d = ParticleDesc::new(x).with_mass(0.01).with_radius(0.03);
            let pinned = r == 0 && (c == 0 || c == CLOTH - 1);
            grid[r * CLOTH + c] = Some(w.add_particle(if pinned { d.fixed() } else { d })?);
        }
    }
    let p = |i: usize| grid[i].ok_or(smolpbd::Error::InvalidHandle);
    let (k, shear) = (Stiffness::RIGID, Stiffness::Pbd(0.5));
    for r in 0..CLOTH {
        for c in 0..CLOTH {
            let i = r * CLOTH + c;
            if c + 1 < CLOTH {
                w.add_distance(p(i)?, p(i + 1)?, DistanceKind::Equal, k)?;
            }
            if r + 1 < CLOTH {
                w.add_distance(p(i)?, p(i + CLOTH)?, DistanceKind::Equal, k)?;
            }
            if r + 1 < CLOTH && c + 1 < CLOTH {
                w.add_distance(p(i)?, p(i + CLOTH + 1)?, DistanceKind::Equal, shear)?;
                w.add_distance(p(i + 1)?, p(i + CLOTH)?, DistanceKind::Equal, shear)?;
            }
        }
    }
    let bottom = (CLOTH - 1) * CLOTH;
    Ok(Handles { players, crates, ball, corners: [p(bottom)?, p(bottom + CLOTH - 1)?] })
}

/// The game: the world, the game's own variables, the handles, and a
/// fault switch. `frontier` (the highest frame simulated so far) only
/// counts re-simulated frames and selects [`Fault::GravityUlpOnResim`]'s
/// frames; it is not game state.
pub struct Game {
    /// The physics.
    pub world: Box<ArenaWorld>,
    /// The game's own state.
    pub vars: Vars,
    /// What the logic touches.
    pub handles: Handles,
    /// A deliberate nondeterminism (off by default).
    pub fault: Fault,
    /// The highest frame reached so far.
    pub frontier: i32,
    /// Frames simulated again after a load.
    pub resimulated: u64,
    /// Frames advanced in all (first runs and re-simulations).
    pub advanced: u64,
    /// Loads (rollbacks).
    pub loads: u64,
    /// Contacts dropped (capacity) over all steps: 0 with these capacities.
    pub contacts_dropped: u64,
}

impl Game {
    /// A new game at frame 0, its world (45 KB) on the heap.
    #[must_use]
    pub fn new() -> Self {
        let mut world = Box::new(ArenaWorld::zeroed());
        world.reset(config()).expect("the arena's config is valid");
        let handles = populate(&mut world).expect("the arena fits its capacities");
        Self {
            world,
            vars: Vars::default(),
            handles,
            fault: Fault::None,
            frontier: 0,
            resimulated: 0,
            advanced: 0,
            loads: 0,
            contacts_dropped: 0,
        }
    }

    /// The checksum GGRS compares: the world's state hash in the low 64
    /// bits, the game variables' hash in the high 64.
    #[must_use]
    pub fn checksum(&self) -> u128 {
        (u128::from(self.vars.hash()) << 64) | u128::from(self.world.state_hash())
    }

    /// Saves the state into `buf` (resized to fit; its allocation is
    /// reused): the world's save state, then [`Vars`].
    pub fn save_into(&self, buf: &mut Vec<u8>) {
        let n = self.world.state_size();
        buf.resize(n + Vars::BYTES, 0);
        let written = self.world.save_state(&mut buf[..n]).expect("sized by state_size");
        debug_assert_eq!(written, n);
        buf[n..].copy_from_slice(&self.vars.encode());
    }

    /// Loads a state written by [`Game::save_into`].
    ///
    /// # Panics
    /// If `buf` is not a save of this game (a bug, never a network input:
    /// save states never leave the process).
    pub fn load_from(&mut self, buf: &[u8]) {
        let (world, vars) = buf.split_at(buf.len() - Vars::BYTES);
        self.world.load_state(world).expect("a save state of this world");
        self.vars = Vars::decode(vars.try_into().expect("Vars::BYTES"));
        self.loads += 1;
    }

    /// Advances one frame with both players' inputs (player 0's first).
    pub fn advance(&mut self, inputs: [PadInput; PLAYERS]) {
        let resim = self.vars.frame < self.frontier;
        let h = self.handles;
        for (p, input) in inputs.into_iter().enumerate() {
            let dir = input.direction();
            // Inputs are validated by the API (finite, live handle); the
            // handles are live and the values finite, so these cannot fail.
            let _ = self.world.apply_body_force(h.players[p], dir * PUSH);
            if input.has(PadInput::KICK) && self.vars.cooldown[p] == 0 {
                let at = self.world.body_position(h.players[p]).unwrap_or(Vec3::ZERO);
                let _ = self.world.apply_body_impulse(h.players[p], Vec3::new(0.0, KICK, 0.0) + dir * 4.0, at);
                self.vars.cooldown[p] = KICK_COOLDOWN;
            }
            self.vars.cooldown[p] = self.vars.cooldown[p].saturating_sub(1);
            if input.has(PadInput::TUG) {
                let _ = self.world.apply_force(h.corners[p], (dir + Vec3::new(0.0, 0.5, 0.0)) * TUG);
            }
        }
        let perturb = match self.fault {
            Fault::None => false,
            Fault::GravityUlp => true,
            Fault::GravityUlpOnResim => resim,
        };
        if perturb {
            self.step_with_gravity_ulp();
        } else {
            self.world.step().expect("a valid world steps");
        }
        self.contacts_dropped += u64::from(self.world.last_stats().contacts_dropped);
        self.check_goal();
        self.vars.frame += 1;
        self.advanced += 1;
        if resim {
            self.resimulated += 1;
        }
        self.frontier = self.frontier.max(self.vars.frame);
    }

    /// One step with |g| one ulp larger, then the configuration put back
    /// (so the save state's configuration is the nominal one and only the
    /// dynamics carry the difference).
    fn step_with_gravity_ulp(&mut self) {
        let nominal = *self.world.config();
        let mut c = nominal;
        c.gravity.y = f32::from_bits(c.gravity.y.to_bits() + 1);
        self.world.set_config(c).expect("valid");
        self.world.step().expect("a valid world steps");
        self.world.set_config(nominal).expect("valid");
    }

    /// A goal: the match ball past a goal line scores for the other side's
    /// player and goes back to the centre spot, at rest.
    fn check_goal(&mut self) {
        let ball = self.handles.ball;
        let Ok(x) = self.world.body_position(ball) else { return };
        let scorer = if x.x < -GOAL_X {
            1
        } else if x.x > GOAL_X {
            0
        } else {
            return;
        };
        self.vars.score[scorer] = self.vars.score[scorer].saturating_add(1);
        let _ = self.world.set_body_pose(ball, BALL_SPOT, Quat::IDENTITY);
        let _ = self.world.set_body_velocity(ball, Vec3::ZERO, Vec3::ZERO);
    }
}

impl Default for Game {
    fn default() -> Self {
        Self::new()
    }
}

/// A scripted player: holds a random set of buttons for 6 to 37 frames,
/// then another (splitmix64 of the player, the seed and the segment), and
/// kicks on the first frame of one segment in four. A pure function of
/// `(seed, player, frame)`, so a test or the other process can replay it.
#[must_use]
pub fn bot(seed: u64, player: usize, frame: i32) -> PadInput {
    // Segments of varying length: walk the segment starts from frame 0.
    // (Frames are at most a few thousand here; the walk is cheap.)
    let mut start = 0i32;
    let mut seg = 0u64;
    let key = seed ^ ((player as u64 + 1) << 40);
    loop {
        let len = 6 + (splitmix(key ^ seg) % 32) as i32;
        if frame < start + len {
            break;
        }
        start += len;
        seg += 1;
    }
    let r = splitmix(key ^ seg ^ 0x5eed_0000);
    // Directions: never both of an axis.
    let mut b = match r % 9 {
        0 => 0,
        1 => PadInput::LEFT,
        2 => PadInput::RIGHT,
        3 => PadInput::UP,
        4 => PadInput::DOWN,
        5 => PadInput::LEFT | PadInput::UP,
        6 => PadInput::LEFT | PadInput::DOWN,
        7 => PadInput::RIGHT | PadInput::UP,
        _ => PadInput::RIGHT | PadInput::DOWN,
    };
    if (r >> 8).is_multiple_of(3) {
        b |= PadInput::TUG;
    }
    if frame == start && (r >> 16).is_multiple_of(4) {
        b |= PadInput::KICK;
    }
    PadInput(b)
}

/// splitmix64 (Steele, Lea, Flood 2014): a well-mixed 64-bit hash.
#[must_use]
pub fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
