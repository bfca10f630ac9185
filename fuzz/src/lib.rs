//! The bodies of the fuzz targets, shared by the cargo-fuzz binaries
//! (`fuzz/fuzz_targets/*.rs`, nightly, libFuzzer) and by the stable replay
//! test (`tests/fuzz_replay.rs`, which includes this file with `#[path]`), so
//! that stable CI runs exactly the code the fuzzer runs.
//!
//! Each body takes arbitrary bytes, decodes them with the small hand-written
//! [`Bytes`] reader (exhausted input reads as zeros, so every byte string is a
//! valid program) and panics only when an invariant of the API is broken.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

use smolpbd::joint::Joint;
use smolpbd::{
    BodyDesc, BodyHandle, BodyShape, Collider, ColliderHandle, Constraint, ConstraintHandle, DistanceKind, Frame,
    Input, JointDesc, JointHandle, JointKind, MassProperties, Material, Motor, ParticleDesc, ParticleHandle, Quat,
    Real, Shape, SliderMotor, Stiffness, TetherLength, Vec3, World, WorldConfig, Q16, Q32,
};

/// When set, every decoded op and the world after it are printed to stderr
/// (for reading a minimised crasher: `fuzz/examples/trace.rs`).
pub static TRACE: AtomicBool = AtomicBool::new(false);

/// The world the `world_ops` and `determinism` targets drive: small
/// capacities so that `CapacityFull` is reached often.
pub type OpsWorld<R> = smolpbd::world!(R { particles: 12, constraints: 16, contacts: 8, colliders: 3 });

/// The world the body half of `world_ops`, `determinism` and
/// `restore_bytes` drives: particles, bodies, joints (including particle
/// attachments) and body contacts, with small capacities.
pub type BodyWorld<R> = smolpbd::world!(R {
    particles: 6,
    constraints: 6,
    contacts: 6,
    colliders: 3,
    bodies: 4,
    joints: 6,
    body_contacts: 8
});

/// Steps per input are bounded so that one input runs in milliseconds even
/// with 64 substeps × 64 iterations.
pub const MAX_STEPS: u32 = 48;

/// A reader over the fuzz bytes; reads past the end give zeros.
#[derive(Clone)]
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    /// A reader at the start of `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }
    /// Whether every byte has been read.
    pub fn is_empty(&self) -> bool {
        self.pos >= self.data.len()
    }
    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    /// The next little-endian `u16`.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    /// The next little-endian `u32`.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// A real number biased toward the interesting ones: signed zeros, ±1,
    /// NaN, ±∞, `f32::MAX`, a subnormal, ±10⁶, 10³⁰, a moderate value in
    /// ±128 (most often), or raw `f32` bits.
    pub fn real(&mut self) -> f64 {
        let tag = self.u8() % 32;
        match tag {
            0 => 0.0,
            1 => -0.0,
            2 => 1.0,
            3 => -1.0,
            4 => f64::NAN,
            5 => f64::INFINITY,
            6 => f64::NEG_INFINITY,
            7 => f32::MAX as f64,
            8 => 1e-40,
            9 => 1e6,
            10 => -1e6,
            11 => 1e30,
            12..=27 => self.u16() as i16 as f64 / 256.0,
            _ => f32::from_bits(self.u32()) as f64,
        }
    }
    /// A real in `[0, 1]` most of the time (stiffness, damping), else any.
    pub fn unit(&mut self) -> f64 {
        let b = self.u8();
        if b < 224 {
            b as f64 / 223.0
        } else {
            self.real()
        }
    }
    /// A vector of three [`Bytes::real`]s.
    pub fn vec3<R: FuzzReal>(&mut self) -> Vec3<R> {
        Vec3::new(R::from_fuzz(self.real()), R::from_fuzz(self.real()), R::from_fuzz(self.real()))
    }
    /// An index into a pool of `n > 0` items.
    pub fn pick(&mut self, n: usize) -> usize {
        self.u8() as usize % n
    }
}

/// A scalar the fuzz bodies can run on.
pub trait FuzzReal: Real {
    /// The value nearest `x`. For `f32` non-finite values pass through (the
    /// API must reject them); a fixed-point scalar saturates.
    fn from_fuzz(x: f64) -> Self;
}

impl FuzzReal for f32 {
    fn from_fuzz(x: f64) -> Self {
        x as f32
    }
}

impl FuzzReal for Q16 {
    fn from_fuzz(x: f64) -> Self {
        Q16::from_f64(x)
    }
}

impl FuzzReal for Q32 {
    fn from_fuzz(x: f64) -> Self {
        Q32::from_f64(x)
    }
}

/// Handles handed out so far (stale ones are kept on purpose) plus a few
/// whose index is beyond the world's capacity.
#[derive(Clone)]
struct Pool {
    particles: Vec<ParticleHandle>,
    constraints: Vec<ConstraintHandle>,
    colliders: Vec<ColliderHandle>,
    bodies: Vec<BodyHandle>,
    joints: Vec<JointHandle>,
}

impl Pool {
    /// The pool every program starts with, made once (handles carry no
    /// scalar, so one pool serves every world; making it is a good part of
    /// a short program's time).
    fn start() -> Self {
        static START: OnceLock<Pool> = OnceLock::new();
        START.get_or_init(Self::new::<f32>).clone()
    }
    fn new<R: FuzzReal>() -> Self {
        // Handles from a bigger world: indices 12.. are out of range for OpsWorld.
        let mut big = <smolpbd::world!(R { particles: 16, constraints: 1, contacts: 1, colliders: 4 })>::new(
            WorldConfig::default(),
        );
        let mut particles = Vec::new();
        for i in 0..16 {
            if let Ok(h) = big.add_particle(ParticleDesc::new(Vec3::splat(R::from_int(i)))) {
                if i >= 12 {
                    particles.push(h);
                }
            }
        }
        let mut colliders = Vec::new();
        for i in 0..4 {
            let s = Shape::Sphere { center: Vec3::splat(R::from_int(i)), radius: R::ONE };
            if let Ok(h) = big.add_collider(Collider::new(s)) {
                if i >= 3 {
                    colliders.push(h);
                }
            }
        }
        // Body and joint handles from a bigger world: indices 4.. (bodies)
        // and 6.. (joints) are out of range for BodyWorld.
        let mut big = <smolpbd::world!(R {
            particles: 1,
            constraints: 1,
            contacts: 1,
            colliders: 1,
            bodies: 6,
            joints: 8
        })>::new(WorldConfig::default());
        let mut bodies = Vec::new();
        for i in 0..6 {
            if let Ok(h) = big.add_body(BodyDesc::fixed(Vec3::splat(R::from_int(i)))) {
                if i >= 4 {
                    bodies.push(h);
                }
            }
        }
        let mut joints = Vec::new();
        for i in 0..8 {
            let d = JointDesc::new(
                JointKind::Fixed,
                bodies.first().copied(),
                Frame::at(Vec3::ZERO),
                None,
                Frame::at(Vec3::ZERO),
            );
            if let Ok(h) = big.add_joint(d) {
                if i >= 6 {
                    joints.push(h);
                }
            }
        }
        Self { particles, constraints: Vec::new(), colliders, bodies, joints }
    }
    fn body(&self, b: &mut Bytes) -> BodyHandle {
        self.bodies[b.pick(self.bodies.len())]
    }
    /// A body, or the static world (`None`) one time in four.
    fn side(&self, b: &mut Bytes) -> Option<BodyHandle> {
        if b.u8().is_multiple_of(4) {
            None
        } else {
            Some(self.body(b))
        }
    }
    fn joint(&self, b: &mut Bytes) -> JointHandle {
        self.joints[b.pick(self.joints.len())]
    }
    fn particle(&self, b: &mut Bytes) -> ParticleHandle {
        self.particles[b.pick(self.particles.len())]
    }
    fn constraint(&self, b: &mut Bytes) -> Option<ConstraintHandle> {
        if self.constraints.is_empty() {
            None
        } else {
            Some(self.constraints[b.pick(self.constraints.len())])
        }
    }
    fn collider(&self, b: &mut Bytes) -> ColliderHandle {
        self.colliders[b.pick(self.colliders.len())]
    }
}

fn stiffness<R: FuzzReal>(b: &mut Bytes) -> Stiffness<R> {
    Stiffness::Pbd(R::from_fuzz(b.unit()))
}

fn kind(b: &mut Bytes) -> DistanceKind {
    match b.u8() % 3 {
        0 => DistanceKind::Equal,
        1 => DistanceKind::MaxLength,
        _ => DistanceKind::MinLength,
    }
}

/// A config: the current one with one to three fields replaced.
fn mutate_config<R: FuzzReal>(mut c: WorldConfig<R>, b: &mut Bytes) -> WorldConfig<R> {
    for _ in 0..1 + b.u8() % 3 {
        match b.u8() % 14 {
            0 => c.gravity = b.vec3(),
            1 => c.dt = R::from_fuzz(b.real()),
            2 => c.substeps = (b.u8() % 70) as u32,
            3 => c.iterations = (b.u8() % 70) as u32,
            4 => c.damping = R::from_fuzz(b.unit()),
            5 => c.static_friction = R::from_fuzz(b.real()),
            6 => c.dynamic_friction = R::from_fuzz(b.real()),
            7 => c.restitution = R::from_fuzz(b.unit()),
            8 => c.particle_collisions = b.u8() & 1 == 1,
            9 => c.max_speed = R::from_fuzz(b.real()),
            10 => c.bounds = R::from_fuzz(b.real()),
            11 => c.sleep_frames = u32::from(b.u8() % 8),
            12 => c.sleep_linear_speed = R::from_fuzz(b.real()),
            _ => c.sleep_angular_speed = R::from_fuzz(b.real()),
        }
    }
    c
}

fn collider<R: FuzzReal>(b: &mut Bytes) -> Collider<R> {
    let shape = if b.u8() & 1 == 0 {
        Shape::Plane { normal: b.vec3(), offset: R::from_fuzz(b.real()) }
    } else {
        Shape::Sphere { center: b.vec3(), radius: R::from_fuzz(b.real()) }
    };
    let mut c = Collider::new(shape);
    let m = b.u8();
    if m & 1 != 0 {
        c.static_friction = Some(R::from_fuzz(b.real()));
    }
    if m & 2 != 0 {
        c.dynamic_friction = Some(R::from_fuzz(b.real()));
    }
    if m & 4 != 0 {
        c.restitution = Some(R::from_fuzz(b.unit()));
    }
    c
}

/// Checks what must hold of any world at any time and, after a step, what
/// the step promises:
/// - every value the public getters read back is finite: the
///   configuration, each particle's position, velocity, inverse mass and
///   radius, each constraint's rest length, rest volume or target, each
///   collider's shape and material, each contact's normal and correction,
///   each body's pose, velocities, inverse mass and inertia, angular
///   momentum and shape, each joint's anchors, hinge angle and slider
///   position;
/// - bodies have a unit orientation (the integrator renormalises; 10⁻³
///   relative, the API's own tolerance);
/// - after a step, every particle (fixed and kinematic ones too) is inside
///   `config.bounds` and no faster than `config.max_speed` (relative slack
///   10⁻⁴ for the rounding of the clamp, plus 10⁻³ m/s for fixed point's
///   LSBs); the bodies' bounds and speeds are checked by [`step_checked`].
pub fn check_world<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
    after_step: bool,
) {
    let cfg = w.config();
    let reals = [
        cfg.dt,
        cfg.damping,
        cfg.static_friction,
        cfg.dynamic_friction,
        cfg.restitution,
        cfg.max_speed,
        cfg.bounds,
        cfg.contact_push_speed,
        cfg.sleep_linear_speed,
        cfg.sleep_angular_speed,
    ];
    assert!(cfg.gravity.is_finite() && reals.iter().all(|r| r.is_finite()), "non-finite config {cfg:?}");
    let bounds = cfg.bounds.to_f64();
    let max_speed = cfg.max_speed.to_f64();
    for (h, x, r) in w.particles() {
        let v = w.velocity(h).expect("a listed particle is live");
        let m = w.inv_mass(h).expect("a listed particle is live");
        assert!(
            x.is_finite() && v.is_finite() && r.is_finite() && m.is_finite(),
            "non-finite particle {h:?}: x={x:?} v={v:?} r={r:?} w={m:?}"
        );
        assert_eq!(w.position(h), Ok(x), "position() and particles() disagree");
        if after_step {
            for c in x.to_array() {
                assert!(c.to_f64().abs() <= bounds, "particle {h:?} at {x:?} outside bounds {bounds}");
            }
            let speed = v.to_array().iter().map(|c| c.to_f64() * c.to_f64()).sum::<f64>().sqrt();
            assert!(speed <= max_speed * (1.0 + 1e-4) + 1e-3, "particle {h:?} speed {speed} > max_speed {max_speed}");
        }
    }
    for (h, c) in w.constraints() {
        let ok = match c {
            Constraint::Distance(d) => d.rest_length().is_finite(),
            Constraint::Attachment(a) => a.target().is_finite(),
            Constraint::Volume(v) => v.rest_volume().is_finite(),
            Constraint::Bending(_) => true,
        };
        assert!(ok, "non-finite constraint {h:?}: {c:?}");
    }
    for (h, c) in w.colliders() {
        let shape = match c.shape {
            Shape::Plane { normal, offset } => normal.is_finite() && offset.is_finite(),
            Shape::Sphere { center, radius } => center.is_finite() && radius.is_finite(),
            Shape::Box { center, rotation, half_extents } => {
                center.is_finite() && rotation.is_finite() && half_extents.is_finite()
            }
            Shape::Capsule { a, b, radius } => a.is_finite() && b.is_finite() && radius.is_finite(),
        };
        let material = [c.static_friction, c.dynamic_friction, c.restitution];
        assert!(shape && material.iter().flatten().all(|r| r.is_finite()), "non-finite collider {h:?}: {c:?}");
    }
    for c in w.contacts() {
        assert!(c.normal.is_finite() && c.normal_correction.is_finite(), "non-finite contact {c:?}");
    }
    for (h, x, q, shape) in w.bodies() {
        let v = w.body_velocity(h).expect("a listed body is live");
        let om = w.body_angular_velocity(h).expect("a listed body is live");
        let m = w.body_inv_mass(h).expect("a listed body is live");
        let ii = w.body_inv_inertia(h).expect("a listed body is live");
        let l = w.body_angular_momentum(h).expect("a listed body is live");
        let shape_ok = match shape {
            None => true,
            Some(BodyShape::Sphere { radius }) => radius.is_finite(),
            Some(BodyShape::Cuboid { half_extents }) => half_extents.is_finite(),
            Some(BodyShape::Capsule { radius, half_height }) => radius.is_finite() && half_height.is_finite(),
        };
        assert!(
            x.is_finite() && q.is_finite() && v.is_finite() && om.is_finite() && m.is_finite() && ii.is_finite(),
            "non-finite body {h:?}: x={x:?} q={q:?} v={v:?} omega={om:?} m⁻¹={m:?} I⁻¹={ii:?}"
        );
        assert!(l.is_finite() && shape_ok, "non-finite body {h:?}: L={l:?} (omega={om:?} I⁻¹={ii:?}) {shape:?}");
        let n2 = q.length_squared().to_f64();
        assert!((n2 - 1.0).abs() <= 3e-3, "body {h:?} orientation not unit: |q|² = {n2}");
    }
    for (h, j) in w.joints() {
        let (a1, a2) = w.joint_anchors(h).expect("a listed joint is live");
        assert!(a1.is_finite() && a2.is_finite(), "non-finite anchors of joint {h:?}: {a1:?} {a2:?} ({j:?})");
        let reading = match j {
            Joint::Hinge(_) => w.hinge_angle(h).expect("a hinge"),
            Joint::Prismatic(_) => w.slider_position(h).expect("a slider"),
            _ => R::ZERO,
        };
        assert!(reading.is_finite(), "non-finite reading {reading:?} of joint {h:?}: {j:?}");
    }
}

/// Runs `f` on the world; if it fails, the world's state hash must be unchanged.
fn unchanged_on_err<W, T, E: core::fmt::Debug>(
    w: &mut W,
    hash: impl Fn(&W) -> u64,
    f: impl FnOnce(&mut W) -> Result<T, E>,
) -> Option<T> {
    let before = hash(w);
    match f(w) {
        Ok(t) => Some(t),
        Err(e) => {
            assert_eq!(hash(w), before, "API error {e:?} changed the state");
            None
        }
    }
}

/// Decodes one operation from `b` and applies it to `w`, checking that a
/// failed call changed nothing; steps count against [`MAX_STEPS`].
///
/// A world without bodies decodes `byte % 24` (the particle ops and steps);
/// a world with bodies decodes `byte % 40`, where 24..36 are body and joint
/// ops ([`apply_body_op`]) and 36..40 more steps. (So the checked-in
/// particle corpus and regressions keep their meaning.)
fn apply_op<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
    pool: &mut Pool,
    b: &mut Bytes,
    steps: &mut u32,
) {
    let hash = |w: &World<R, P, C, K, S, B, J, BK>| w.state_hash();
    let code = if B == 0 { b.u8() % 24 } else { b.u8() % 40 };
    if TRACE.load(Ordering::Relaxed) {
        eprintln!("op {code} at byte {}", b.pos - 1);
    }
    if (24..36).contains(&code) {
        apply_body_op(w, pool, b, code);
        return;
    }
    match code {
        0 | 1 => {
            let mut d = ParticleDesc::new(b.vec3()).with_velocity(b.vec3());
            d = match b.u8() % 4 {
                0 => d.fixed(),
                1 => d.with_mass(R::from_fuzz(b.real())),
                2 => d.with_inv_mass(R::from_fuzz(b.real())),
                _ => d,
            };
            d = d.with_radius(R::from_fuzz(b.unit())).with_group(b.u8() % 18);
            if let Some(h) = unchanged_on_err(w, hash, |w| w.add_particle(d)) {
                pool.particles.push(h);
            }
        }
        2 => {
            let h = pool.particle(b);
            // The cascade removes constraints and particle attachments (joints).
            let before = w.constraint_count() + w.joint_count();
            if let Some(n) = unchanged_on_err(w, hash, |w| w.remove_particle(h)) {
                assert_eq!(
                    w.constraint_count() + w.joint_count() + n as usize,
                    before,
                    "remove_particle's cascade count"
                );
                assert!(w.position(h).is_err(), "a removed particle's handle is stale");
            }
        }
        3 | 4 => {
            let (a, c) = (pool.particle(b), pool.particle(b));
            let (k, s) = (kind(b), stiffness(b));
            let r = if b.u8() & 1 == 0 {
                unchanged_on_err(w, hash, |w| w.add_distance(a, c, k, s))
            } else {
                let rest = R::from_fuzz(b.real());
                unchanged_on_err(w, hash, |w| w.add_distance_with_rest(a, c, rest, k, s))
            };
            pool.constraints.extend(r);
        }
        5 => {
            let (a, t, s) = (pool.particle(b), b.vec3(), stiffness(b));
            pool.constraints.extend(unchanged_on_err(w, hash, |w| w.add_attachment(a, t, s)));
        }
        6 => {
            if let Some(h) = pool.constraint(b) {
                let t = b.vec3();
                unchanged_on_err(w, hash, |w| w.set_attachment_target(h, t));
            }
        }
        7 | 8 => {
            let q = [pool.particle(b), pool.particle(b), pool.particle(b), pool.particle(b)];
            let s = stiffness(b);
            let sel = b.u8();
            let r = if sel & 1 == 0 {
                unchanged_on_err(w, hash, |w| w.add_bending(q[0], q[1], q[2], q[3], s))
            } else if sel & 0x80 == 0 {
                unchanged_on_err(w, hash, |w| w.add_volume(q[0], q[1], q[2], q[3], s))
            } else {
                // Tethers to one to four of the particles (repeats are an
                // error), by shortest path or straight distance; each is a
                // constraint, so the count is the growth of the count.
                let anchors = &q[..1 + (sel as usize >> 1) % 4];
                let length = if sel & 0x40 == 0 { TetherLength::Geodesic } else { TetherLength::Straight };
                let before = w.constraint_count();
                if let Some(n) = unchanged_on_err(w, hash, |w| w.add_tethers(anchors, length, s)) {
                    assert_eq!(w.constraint_count(), before + n, "add_tethers counts what it adds");
                }
                None
            };
            pool.constraints.extend(r);
        }
        9 => {
            if let Some(h) = pool.constraint(b) {
                if unchanged_on_err(w, hash, |w| w.remove_constraint(h)).is_some() {
                    assert!(w.constraint(h).is_err(), "a removed constraint's handle is stale");
                }
            }
        }
        10 => {
            let c = collider(b);
            pool.colliders.extend(unchanged_on_err(w, hash, |w| w.add_collider(c)));
        }
        11 => {
            let h = pool.collider(b);
            unchanged_on_err(w, hash, |w| w.remove_collider(h));
        }
        12 => {
            let (h, x) = (pool.particle(b), b.vec3());
            unchanged_on_err(w, hash, |w| w.set_position(h, x));
        }
        13 => {
            let (h, v) = (pool.particle(b), b.vec3());
            unchanged_on_err(w, hash, |w| w.set_velocity(h, v));
        }
        14 => {
            let (h, m) = (pool.particle(b), R::from_fuzz(b.real()));
            unchanged_on_err(w, hash, |w| w.set_inv_mass(h, m));
        }
        15 => {
            let (h, f) = (pool.particle(b), b.vec3());
            unchanged_on_err(w, hash, |w| w.apply_force(h, f));
        }
        16 => {
            let (h, j) = (pool.particle(b), b.vec3());
            unchanged_on_err(w, hash, |w| w.apply_impulse(h, j));
        }
        17 => {
            let (h, x) = (pool.particle(b), b.vec3());
            unchanged_on_err(w, hash, |w| w.set_kinematic_target(h, x));
        }
        18 => {
            let (g, k) = (b.u8() % 18, R::from_fuzz(b.unit()));
            unchanged_on_err(w, hash, |w| w.set_group_damping(g, k));
        }
        19 => {
            let c = mutate_config(*w.config(), b);
            if unchanged_on_err(w, hash, |w| w.set_config(c)).is_some() {
                assert_eq!(*w.config(), c);
            }
        }
        _ => {
            for _ in 0..1 + b.u8() % 4 {
                if *steps >= MAX_STEPS {
                    return;
                }
                *steps += 1;
                step_checked(w);
            }
        }
    }
}

/// A quaternion: the identity, one from an axis and an angle (any axis,
/// even zero or huge), a raw one (usually not unit: the API must reject it
/// or normalise it within its 10⁻³ tolerance), or a negated identity.
fn quat<R: FuzzReal>(b: &mut Bytes) -> Quat<R> {
    match b.u8() % 4 {
        0 => Quat::IDENTITY,
        1 => Quat::from_axis_angle(b.vec3(), R::from_fuzz(b.real())),
        2 => {
            let v: Vec3<R> = b.vec3();
            Quat::from_xyzw(v.x, v.y, v.z, R::from_fuzz(b.real()))
        }
        _ => Quat::from_xyzw(R::ZERO, R::ZERO, R::ZERO, -R::ONE),
    }
}

/// A body description: static, a sphere, box or capsule from a density,
/// explicit mass properties, or every field raw; then optionally rotated
/// and moving. `None` if a constructor rejected its input.
fn body_desc<R: FuzzReal>(b: &mut Bytes) -> Option<BodyDesc<R>> {
    let x = b.vec3();
    let (r, hh, rho) = (R::from_fuzz(b.unit()), R::from_fuzz(b.unit()), R::from_fuzz(b.real()));
    let mut d = match b.u8() % 6 {
        0 => BodyDesc::fixed(x),
        1 => BodyDesc::sphere(x, r, rho).ok()?,
        2 => BodyDesc::cuboid(x, b.vec3(), rho).ok()?,
        3 => BodyDesc::capsule(x, r, hh, rho).ok()?,
        4 => BodyDesc::dynamic(x, MassProperties::new(R::from_fuzz(b.real()), b.vec3()).ok()?),
        _ => BodyDesc {
            position: x,
            orientation: quat(b),
            velocity: b.vec3(),
            angular_velocity: b.vec3(),
            inv_mass: R::from_fuzz(b.real()),
            inv_inertia: b.vec3(),
            shape: match b.u8() % 4 {
                0 => None,
                1 => Some(BodyShape::Sphere { radius: r }),
                2 => Some(BodyShape::Cuboid { half_extents: b.vec3() }),
                _ => Some(BodyShape::Capsule { radius: r, half_height: hh }),
            },
            material: {
                // Any mix of set and unset coefficients, any values
                // (validation rejects the bad ones).
                let mask = b.u8();
                let mut coef = |bit: u8| if mask & bit != 0 { Some(R::from_fuzz(b.real())) } else { None };
                Material { static_friction: coef(1), dynamic_friction: coef(2), restitution: coef(4) }
            },
        },
    };
    let m = b.u8();
    if m & 1 != 0 {
        d = d.with_orientation(quat(b));
    }
    if m & 2 != 0 {
        d = d.with_velocity(b.vec3());
    }
    if m & 4 != 0 {
        d = d.with_angular_velocity(b.vec3());
    }
    Some(d)
}

fn limits<R: FuzzReal>(b: &mut Bytes) -> Option<(R, R)> {
    if b.u8() & 1 == 0 {
        None
    } else {
        Some((R::from_fuzz(b.real()), R::from_fuzz(b.real())))
    }
}

fn motor<R: FuzzReal>(b: &mut Bytes) -> Motor<R> {
    match b.u8() % 3 {
        0 => Motor::Off,
        1 => Motor::Angle { target: R::from_fuzz(b.real()), stiffness: stiffness(b) },
        _ => Motor::Velocity { speed: R::from_fuzz(b.real()), max_torque: R::from_fuzz(b.real()) },
    }
}

fn slider_motor<R: FuzzReal>(b: &mut Bytes) -> SliderMotor<R> {
    match b.u8() % 3 {
        0 => SliderMotor::Off,
        1 => SliderMotor::Position { target: R::from_fuzz(b.real()), stiffness: stiffness(b) },
        _ => SliderMotor::Velocity { speed: R::from_fuzz(b.real()), max_force: R::from_fuzz(b.real()) },
    }
}

fn frame<R: FuzzReal>(b: &mut Bytes) -> Frame<R> {
    if b.u8() & 1 == 0 {
        Frame::with_axis(b.vec3(), b.vec3())
    } else {
        Frame { anchor: b.vec3(), rotation: quat(b) }
    }
}

/// A joint description of any kind between two bodies of the pool (or the
/// static world), with arbitrary frames, limits, motors, stiffness and damping.
fn joint_desc<R: FuzzReal>(pool: &Pool, b: &mut Bytes) -> JointDesc<R> {
    let kind = match b.u8() % 5 {
        0 => JointKind::Ball {
            swing: if b.u8() & 1 == 0 { None } else { Some(R::from_fuzz(b.real())) },
            twist: limits(b),
        },
        1 => JointKind::Hinge { limits: limits(b), motor: motor(b) },
        2 => JointKind::Fixed,
        3 => JointKind::Prismatic { limits: limits(b), motor: slider_motor(b) },
        _ => JointKind::Distance { rest: R::from_fuzz(b.real()), kind: kind(b) },
    };
    let (b1, f1, b2, f2) = (pool.side(b), frame(b), pool.side(b), frame(b));
    let mut d = JointDesc::new(kind, b1, f1, b2, f2).with_stiffness(stiffness(b));
    if b.u8() & 1 != 0 {
        d = d.with_damping(R::from_fuzz(b.real()), R::from_fuzz(b.real()));
    }
    d
}

/// The body and joint ops of [`apply_op`] (codes 24..36), each checked to
/// change nothing when it fails.
fn apply_body_op<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
    pool: &mut Pool,
    b: &mut Bytes,
    code: u8,
) {
    let hash = |w: &World<R, P, C, K, S, B, J, BK>| w.state_hash();
    match code {
        24 | 25 => {
            if let Some(d) = body_desc(b) {
                pool.bodies.extend(unchanged_on_err(w, hash, |w| w.add_body(d)));
            }
        }
        26 => {
            let h = pool.body(b);
            let before = w.joint_count();
            if let Some(n) = unchanged_on_err(w, hash, |w| w.remove_body(h)) {
                assert_eq!(w.joint_count() + n as usize, before, "remove_body's cascade count");
                assert!(w.body_position(h).is_err(), "a removed body's handle is stale");
            }
        }
        27 | 28 => {
            let d = joint_desc(pool, b);
            pool.joints.extend(unchanged_on_err(w, hash, |w| w.add_joint(d)));
        }
        29 => {
            let h = pool.joint(b);
            if unchanged_on_err(w, hash, |w| w.remove_joint(h)).is_some() {
                assert!(w.joint(h).is_err(), "a removed joint's handle is stale");
            }
        }
        30 => {
            let (h, x, q) = (pool.body(b), b.vec3(), quat(b));
            unchanged_on_err(w, hash, |w| w.set_body_pose(h, x, q));
        }
        31 => {
            let (h, v, om) = (pool.body(b), b.vec3(), b.vec3());
            unchanged_on_err(w, hash, |w| w.set_body_velocity(h, v, om));
        }
        32 => {
            let (h, f) = (pool.body(b), b.vec3());
            match b.u8() % 3 {
                0 => unchanged_on_err(w, hash, |w| w.apply_body_force(h, f)),
                1 => unchanged_on_err(w, hash, |w| w.apply_body_torque(h, f)),
                _ => {
                    let at = b.vec3();
                    unchanged_on_err(w, hash, |w| w.apply_body_force_at(h, f, at))
                }
            };
        }
        33 => {
            let (h, j, at) = (pool.body(b), b.vec3(), b.vec3());
            unchanged_on_err(w, hash, |w| w.apply_body_impulse(h, j, at));
        }
        34 => match b.u8() % 5 {
            0 => {
                let (h, x, q) = (pool.body(b), b.vec3(), quat(b));
                unchanged_on_err(w, hash, |w| w.set_body_kinematic_target(h, x, q));
            }
            1 => {
                let (h, m) = (pool.joint(b), motor(b));
                unchanged_on_err(w, hash, |w| w.set_hinge_motor(h, m));
            }
            3 => {
                let h = pool.body(b);
                if unchanged_on_err(w, hash, |w| w.wake_body(h)).is_some() {
                    assert_eq!(w.is_body_sleeping(h), Ok(false), "a woken body sleeps");
                }
            }
            4 => {
                let (h, can) = (pool.body(b), b.u8() & 1 == 1);
                if unchanged_on_err(w, hash, |w| w.set_body_can_sleep(h, can)).is_some() {
                    assert_eq!(w.body_can_sleep(h), Ok(can));
                    assert!(can || w.is_body_sleeping(h) == Ok(false), "a body that may not sleep sleeps");
                }
            }
            _ => {
                let (h, m) = (pool.joint(b), slider_motor(b));
                unchanged_on_err(w, hash, |w| w.set_slider_motor(h, m));
            }
        },
        _ => {
            let (p, h, anchor, k) = (pool.particle(b), pool.body(b), b.vec3(), stiffness(b));
            pool.joints.extend(unchanged_on_err(w, hash, |w| w.add_particle_attachment(p, h, anchor, k)));
        }
    }
}

/// One step with every post-condition checked.
pub fn step_checked<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
) {
    let frame = w.frame();
    let live = w.particle_count() as u64;
    let bodies = w.body_count() as u64;
    let constraints = w.constraint_count() as u64;
    let substeps = w.config().substeps as u64;
    let passes = substeps * w.config().iterations as u64;
    let stats = unchanged_on_err(w, |w| w.state_hash(), |w| w.step());
    let Some(stats) = stats else { return };
    // After a step every body is inside the bounds and no faster than
    // `max_speed` in v and ω. The clamp scales `v / max_speed` back to
    // max_speed, so it holds within that ratio's resolution: 1e-5 relative
    // slack in f32 and Q32.32, 1e-4 in Q16.16 (a component of the ratio is
    // a multiple of 1.5e-5 there; the particle check allows 1e-4 too).
    let slack = if R::KIND == smolpbd::ScalarKind::Q16_16 { 1e-4 } else { 1e-5 };
    let (bounds, vmax) = (w.config().bounds, w.config().max_speed.to_f64() * (1.0 + slack));
    for (h, x, _, _) in w.bodies() {
        let a = x.abs();
        assert!(a.x <= bounds && a.y <= bounds && a.z <= bounds, "body {h:?} outside the bounds: {x:?}");
        let (v, om) = (w.body_velocity(h).expect("live"), w.body_angular_velocity(h).expect("live"));
        if w.is_body_sleeping(h).expect("live") {
            assert!(v == Vec3::ZERO && om == Vec3::ZERO, "sleeping body {h:?} moves: {v:?} {om:?}");
        }
        let om_max = (w.config().max_speed * R::from_int(1000)).to_f64() * (1.0 + slack);
        assert!(v.length().to_f64() <= vmax && om.length().to_f64() <= om_max, "body {h:?} too fast: {v:?} {om:?}");
    }
    assert_eq!(w.frame(), frame + 1, "a step advances the frame counter by one");
    assert_eq!(w.last_stats(), stats, "last_stats reports the step's stats");
    // Particle and body contacts count in one total.
    assert!(stats.contacts_found as u64 <= (K + BK) as u64 * substeps, "more contacts than capacity: {stats:?}");
    // Clamped at most once after the projections and once after the velocity
    // pass; a body's v after the projections, then v and ω after the
    // velocity pass.
    assert!(stats.speed_clamped as u64 <= (2 * live + 3 * bodies) * substeps, "speed clamps: {stats:?}");
    // Counted at most once in the prediction (integration) and once after
    // the projections.
    assert!(stats.bounds_clamped as u64 <= 2 * (live + bodies) * substeps, "bounds clamps: {stats:?}");
    // (Joints and body contacts may count several skipped parts per pass;
    // the bound is checked for particle worlds only.)
    if B == 0 && J == 0 {
        assert!(
            stats.degenerate_skipped as u64 <= (constraints + K as u64) * passes,
            "degenerate count exceeds projections: {stats:?}"
        );
    }
    check_world(w, true);
}

/// `world_ops`: an arbitrary sequence of API calls and steps on an
/// [`OpsWorld<f32>`] (particles, constraints, colliders); panics if an
/// invariant breaks: a failed call changed the state, a step broke a
/// post-condition of [`step_checked`], a value read back is not finite
/// ([`check_world`]), or the world's snapshot after an op does not restore
/// to the same state, or a restored fork diverges ([`world_ops_in`]).
pub fn world_ops(data: &[u8]) {
    world_ops_in::<f32, 12, 16, 8, 3, 0, 0, 0>(data);
}

/// `body_ops`: the `world_ops` programs on a [`BodyWorld<f32>`] and a
/// [`BodyWorld<Q32>`] (the particle ops plus rigid bodies, joints, particle
/// attachments, body kinematic targets, motors, body forces and impulses),
/// then the `determinism` check (twin, restore after every op, snapshot
/// forks every [`REFORK_OPS`] ops) on a [`BodyWorld<f32>`]; panics if an
/// invariant breaks. (The restore checks and forks of [`world_ops_in`] run
/// on the Q32 world; the f32 world has `determinism`'s.)
pub fn body_ops(data: &[u8]) {
    // (The f32 world's restore checks are `determinism_in`'s.)
    ops_in::<f32, 6, 6, 6, 3, 4, 6, 8>(data, false);
    world_ops_in::<Q32, 6, 6, 6, 3, 4, 6, 8>(data);
    determinism_in::<6, 6, 6, 3, 4, 6, 8>(data);
}

/// `body_restore`: [`restore_bytes`] into a [`BodyWorld<f32>`] (snapshots
/// of body worlds built by the `body_ops` decoder, edited, cut or raw).
pub fn body_restore(data: &[u8]) {
    restore_bytes_in::<6, 6, 6, 3, 4, 6, 8>(data);
}

/// [`world_ops`] on the particle world with any scalar.
pub fn world_ops_with<R: FuzzReal>(data: &[u8]) {
    world_ops_in::<R, 12, 16, 8, 3, 0, 0, 0>(data);
}

/// [`world_ops`] on a world of any scalar and capacities.
///
/// After every op: [`check_world`], and the world's snapshot restores into
/// a second world of the same type to the same state hash
/// ([`restores_to_same_state`]). At pseudo-random ops (one in
/// [`FORK_ODDS`], chosen by a hash of the input, so the programs decode as
/// before) that restored world is forked and fed the next [`FORK_OPS`] ops
/// of the program in lockstep with the original (steps included); the two
/// must stay bit-identical.
pub fn world_ops_in<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    data: &[u8],
) {
    ops_in::<R, P, C, K, S, B, J, BK>(data, true);
}

/// [`world_ops_in`], with the restore checks and forks only if `restores`
/// (`body_ops` leaves them to `determinism_in` for its f32 world).
fn ops_in<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    data: &[u8],
    restores: bool,
) {
    let mut b = Bytes::new(data);
    let mut w = World::<R, P, C, K, S, B, J, BK>::try_new(WorldConfig::default()).expect("default config is valid");
    let mut pool = Pool::start();
    let mut steps = 0;
    let mut restored = w.clone();
    // (No state hashes to 0 in practice: the first op is always checked.)
    let mut last = 0;
    let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let seed = fnv1a(data);
    let mut fork: Option<Fork<'_, World<R, P, C, K, S, B, J, BK>>> = None;
    let mut op = 0;
    while !b.is_empty() {
        apply_op(&mut w, &mut pool, &mut b, &mut steps);
        if let Some(f) = fork.as_mut() {
            apply_op(&mut f.world, &mut f.pool, &mut f.bytes, &mut f.steps);
            assert_eq!(f.world.state_hash(), w.state_hash(), "a world restored at op {} diverged at op {op}", f.from);
            assert_eq!(f.bytes.pos, b.pos, "a restored world decoded the program differently at op {op}");
            if op - f.from >= FORK_OPS {
                fork = None;
            }
        }
        if TRACE.load(Ordering::Relaxed) {
            eprintln!("  config {:?}", w.config());
            for (h, x, _) in w.particles() {
                eprintln!("  {h:?} x={x:?} v={:?} w={:?}", w.velocity(h), w.inv_mass(h));
            }
            for (h, x, q, shape) in w.bodies() {
                let (v, om, ii) = (w.body_velocity(h), w.body_angular_velocity(h), w.body_inv_inertia(h));
                eprintln!(
                    "  {h:?} x={x:?} q={q:?} v={v:?} omega={om:?} inv_inertia={ii:?} m⁻¹={:?} {shape:?}",
                    w.body_inv_mass(h)
                );
            }
            for (h, c) in w.colliders() {
                eprintln!("  {h:?} {c:?}");
            }
        }
        check_world(&w, false);
        if restores {
            restores_to_same_state(&w, &mut restored, &mut buf, &mut last, op);
            if fork.is_none() && !b.is_empty() && mix(seed, op).is_multiple_of(FORK_ODDS) {
                let world = restored.clone();
                fork = Some(Fork { world, pool: pool.clone(), steps, bytes: b.clone(), from: op });
            }
        }
        op += 1;
    }
}

/// A world restored from another's snapshot, fed the rest of the program
/// in lockstep with it: its own handle pool, step count and reader.
struct Fork<'a, W> {
    world: W,
    pool: Pool,
    steps: u32,
    bytes: Bytes<'a>,
    /// The op after which it was restored.
    from: usize,
}

/// How many ops a [`world_ops_in`] fork follows the original for.
pub const FORK_OPS: usize = 4;

/// A [`world_ops_in`] fork starts after one op in this many (when none runs).
pub const FORK_ODDS: u64 = 8;

/// 64-bit FNV-1a of the input: the seed of the fork choices.
fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// SplitMix64's finaliser of `seed + op`: a pseudo-random value per op.
fn mix(seed: u64, op: usize) -> u64 {
    let mut z = seed.wrapping_add((op as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The world's snapshot (into `buf`, `SNAPSHOT_MAX_BYTES` long) restores
/// into `into` (a world of the same type holding some earlier state, as a
/// rollback would find it) to the same state hash and frame. `last` is the
/// hash of the state checked last (that `into` holds): if the world's is
/// still that one (the op failed or changed nothing), the check is not
/// repeated.
pub fn restores_to_same_state<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
    into: &mut World<R, P, C, K, S, B, J, BK>,
    buf: &mut [u8],
    last: &mut u64,
    op: usize,
) {
    let hash = w.state_hash();
    if hash == *last {
        return;
    }
    *last = hash;
    let n = w.snapshot(buf).expect("SNAPSHOT_MAX_BYTES always suffices");
    if let Err(e) = into.restore(&buf[..n]) {
        panic!("the world's own snapshot after op {op} does not restore: {e:?}");
    }
    assert_eq!(into.state_hash(), hash, "restored from its own snapshot after op {op}, another state");
    assert_eq!(into.frame(), w.frame(), "restored after op {op}, another frame");
}

/// `determinism`: two worlds fed the same calls stay bit-identical; after
/// every op the world's snapshot restores into a second world to the same
/// state hash; and a world forked by snapshot → restore into a fresh world
/// (what a lockstep peer receives) at op `data[0] % 16` and again every
/// [`REFORK_OPS`] ops after it, to the end of the program, is continued
/// with the same calls and stays identical to the original, op by op, on
/// an [`OpsWorld<f32>`] (the body world is checked the same way by
/// [`body_ops`]).
pub fn determinism(data: &[u8]) {
    determinism_in::<12, 16, 8, 3, 0, 0, 0>(data);
}

/// The `determinism` fork is made again from the original every this many ops.
pub const REFORK_OPS: usize = 16;

fn determinism_in<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    data: &[u8],
) {
    let fork_at = data.first().copied().unwrap_or(0) as usize % 16;
    let mut b1 = Bytes::new(data.get(1..).unwrap_or(&[]));
    let mut b2 = Bytes::new(data.get(1..).unwrap_or(&[]));
    let mut a = World::<f32, P, C, K, S, B, J, BK>::try_new(WorldConfig::default()).expect("default config is valid");
    let mut twin = a.clone();
    let mut restored = a.clone();
    // (No state hashes to 0 in practice: the first op is always checked.)
    let mut last = 0;
    let mut buf = vec![0u8; World::<f32, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let (mut pa, mut pt) = (Pool::start(), Pool::start());
    let (mut sa, mut st) = (0, 0);
    let mut forked: Option<Fork<'_, World<f32, P, C, K, S, B, J, BK>>> = None;
    let mut op = 0;
    while !b1.is_empty() {
        if op >= fork_at && (op - fork_at).is_multiple_of(REFORK_OPS) {
            let world = fork(&a);
            assert_eq!(world.state_hash(), a.state_hash(), "a fork starts equal");
            forked = Some(Fork { world, pool: pa.clone(), steps: sa, bytes: b1.clone(), from: op });
        }
        apply_op(&mut a, &mut pa, &mut b1, &mut sa);
        apply_op(&mut twin, &mut pt, &mut b2, &mut st);
        assert_eq!(a.state_hash(), twin.state_hash(), "same calls, different state at op {op}");
        if let Some(f) = forked.as_mut() {
            apply_op(&mut f.world, &mut f.pool, &mut f.bytes, &mut f.steps);
            assert_eq!(a.state_hash(), f.world.state_hash(), "world forked before op {} diverged at op {op}", f.from);
        }
        restores_to_same_state(&a, &mut restored, &mut buf, &mut last, op);
        op += 1;
    }
}

/// A copy of `w` made the way a lockstep peer would receive it: its
/// snapshot restored into a fresh world.
fn fork<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<f32, P, C, K, S, B, J, BK>,
) -> World<f32, P, C, K, S, B, J, BK> {
    let mut buf = vec![0u8; World::<f32, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).expect("SNAPSHOT_MAX_BYTES always suffices");
    let mut f = World::<f32, P, C, K, S, B, J, BK>::try_new(WorldConfig::default()).expect("default config is valid");
    f.restore(&buf[..n]).expect("a world's own snapshot restores");
    f
}

/// A world built by running `program` through the `world_ops` decoder
/// (every op checked as in `world_ops`), at most `max_steps` steps.
fn world_from<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    program: &[u8],
    max_steps: u32,
) -> World<R, P, C, K, S, B, J, BK> {
    let mut b = Bytes::new(program);
    let mut w = World::<R, P, C, K, S, B, J, BK>::try_new(WorldConfig::default()).expect("default config is valid");
    let mut pool = Pool::start();
    let mut steps = MAX_STEPS.saturating_sub(max_steps);
    while !b.is_empty() {
        apply_op(&mut w, &mut pool, &mut b, &mut steps);
    }
    w
}

/// `restore_bytes`: arbitrary bytes fed to `restore` as untrusted network
/// input, into an [`OpsWorld<f32>`] (into a body world: [`body_restore`]).
/// The first byte picks how the bytes are made:
/// - `0`: the rest of the input, raw;
/// - `1`: a valid snapshot of a world built from a program, with byte
///   edits (position, value) applied and the CRC-32 recomputed, so that the
///   edits reach the body's validation;
/// - `2`: as `1`, then cut or extended by up to 255 bytes (CRC recomputed
///   over what is left);
/// - `3`: as `1` without fixing the CRC (an edited body must then fail).
///
/// Invariants: `restore` never panics; on `Err` the destination world (a
/// non-trivial one, built from a program) is unchanged and
/// `check_snapshot` gives the same error; on `Ok` `check_snapshot` agrees,
/// the world re-snapshots to a canonical form (restoring the re-snapshot
/// into a fresh world gives the same bytes and the same state hash; with no
/// edits the re-snapshot is the input itself), and it then steps with every
/// `step_checked` post-condition (finite, in bounds, speeds clamped). Time
/// is one pass over the buffer, so it is bounded by its length (libFuzzer's
/// `-timeout` in `scripts/fuzz.sh` would report a slow input).
pub fn restore_bytes(data: &[u8]) {
    restore_bytes_in::<12, 16, 8, 3, 0, 0, 0>(data);
}

fn restore_bytes_in<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    data: &[u8],
) {
    type W<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    > = World<f32, P, C, K, S, B, J, BK>;
    let mut b = Bytes::new(data);
    let mode = b.u8() % 4;
    // Program lengths: destination, then source world.
    let (dst_len, src_len) = (b.u8() as usize % 64, b.u8() as usize);
    let rest = data.get(3..).unwrap_or(&[]);
    let (dst_prog, rest) = rest.split_at(dst_len.min(rest.len()));
    let mut dst = world_from::<f32, P, C, K, S, B, J, BK>(dst_prog, 4);
    let mut edits = 0;
    let bytes: Vec<u8> = if mode == 0 {
        rest.to_vec()
    } else {
        let (src_prog, edit_bytes) = rest.split_at(src_len.min(rest.len()));
        let src = world_from::<f32, P, C, K, S, B, J, BK>(src_prog, 8);
        let mut buf = vec![0u8; W::<P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
        let n = src.snapshot(&mut buf).expect("SNAPSHOT_MAX_BYTES always suffices");
        buf.truncate(n);
        let original = buf.clone();
        let mut e = Bytes::new(edit_bytes);
        let count = if edit_bytes.is_empty() { 0 } else { 1 + e.u8() % 8 };
        for _ in 0..count {
            let pos = e.u16() as usize % buf.len();
            buf[pos] = e.u8();
        }
        if mode == 2 {
            let d = e.u8() as usize;
            if e.u8() & 1 == 0 {
                buf.truncate(buf.len().saturating_sub(d));
            } else {
                buf.extend((0..d).map(|i| i as u8));
            }
        }
        // Edits that undo each other leave the snapshot as it was.
        edits = usize::from(buf != original);
        if mode != 3 && buf.len() >= smolpbd::snapshot::HEADER_BYTES + 4 {
            let end = buf.len() - 4;
            let crc = smolpbd::snapshot::crc32(&buf[..end]);
            buf[end..].copy_from_slice(&crc.to_le_bytes());
        }
        buf
    };
    let before = dst.state_hash();
    let checked = W::<P, C, K, S, B, J, BK>::check_snapshot(&bytes);
    match dst.restore(&bytes) {
        Err(e) => {
            assert_eq!(dst.state_hash(), before, "restore error {e:?} changed the world");
            assert_eq!(checked, Err(e), "check_snapshot and restore disagree");
            assert!(mode != 1 || edits > 0, "an unedited snapshot was rejected: {e:?}");
        }
        Ok(()) => {
            assert_eq!(checked, Ok(()), "check_snapshot rejected what restore accepted");
            // (A CRC-32 collision of an edited body is possible in principle,
            // with probability 2⁻³² per input; none has been seen.)
            assert!(mode != 3 || edits == 0, "an edit with a stale CRC was accepted");
            let mut again = vec![0u8; W::<P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
            let n = dst.snapshot(&mut again).expect("SNAPSHOT_MAX_BYTES always suffices");
            again.truncate(n);
            if mode == 1 && edits == 0 {
                assert_eq!(again, bytes, "an unedited snapshot does not re-snapshot to itself");
            }
            let mut fresh =
                W::<P, C, K, S, B, J, BK>::try_new(WorldConfig::default()).expect("default config is valid");
            fresh.restore(&again).expect("a re-snapshot restores");
            let mut third = vec![0u8; W::<P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
            let m = fresh.snapshot(&mut third).expect("SNAPSHOT_MAX_BYTES always suffices");
            assert_eq!(&third[..m], &again[..], "re-snapshot is not canonical");
            assert_eq!(fresh.state_hash(), dst.state_hash(), "restored worlds differ");
            check_world(&dst, false);
            for _ in 0..3 {
                step_checked(&mut dst);
            }
        }
    }
}

/// One scalar operation's result against its reference: `got` must be
/// within `tol_lsb` lsb (of a scalar with `frac` fraction bits) of `want`
/// saturated to `[min, max]`, plus four f64 ulps of the largest of `want`
/// and the arguments (the f64 reference's own rounding: a Q32.32 value above
/// 2²¹ does not fit f64's 53 bits exactly).
#[allow(clippy::too_many_arguments)]
fn close(op: &str, args: &[f64], got: f64, want: f64, tol_lsb: f64, frac: i32, min: f64, max: f64) {
    let want = want.clamp(min, max);
    let lsb = 2f64.powi(-frac);
    let scale = args.iter().fold(want.abs(), |m, a| m.max(a.abs()));
    let tol = tol_lsb * lsb + 4.0 * f64::EPSILON * scale;
    assert!((got - want).abs() <= tol, "{op}{args:?}: got {got}, want {want} (tolerance {tol})");
}

/// A raw value biased toward the edges: 0, ±1 lsb, ±1, MAX, MIN, small
/// values, or any raw bits.
fn raw_q(b: &mut Bytes, bits: u32) -> i64 {
    let any = if bits == 32 { b.u32() as i32 as i64 } else { (b.u32() as u64 | (b.u32() as u64) << 32) as i64 };
    let one = 1i64 << (bits / 2);
    let (max, min) = if bits == 32 { (i32::MAX as i64, i32::MIN as i64) } else { (i64::MAX, i64::MIN) };
    match b.u8() % 12 {
        0 => 0,
        1 => 1,
        2 => -1,
        3 => one,
        4 => -one,
        5 => max,
        6 => min,
        7 => max - b.u8() as i64,
        8 => min + b.u8() as i64,
        9 | 10 => (b.u16() as i16 as i64) << (bits / 2 - 8), // ±128 in 1/256 steps
        _ => any,
    }
}

macro_rules! scalar_checks {
    ($name:ident, $q:ty, $bits:expr) => {
        /// The documented behaviour of every operation of the scalar, against
        /// an f64 reference (see `smolpbd::fixed`): `+ − ×` saturate, `×`
        /// and `÷` round to nearest (½ lsb), `x/0 = ±MAX` (or 0 for `0/0`),
        /// `recip(0) = MAX`, `−` and `abs` saturate (`−MIN = MAX`), `sqrt`
        /// rounds to nearest and is 0 for `x ≤ 0`, `length3` is within ½ lsb
        /// without intermediate saturation, `from_int` saturates,
        /// `from_ratio` rounds to nearest, `sin_cos` within 1 lsb.
        fn $name(b: &mut Bytes) {
            const FRAC: i32 = $bits / 2;
            let q = |r: i64| <$q>::from_raw(r as _);
            let (min, max) = (<$q>::MIN.to_f64(), <$q>::MAX.to_f64());
            let half = 0.5;
            let (ra, rb, rc) = (raw_q(b, $bits), raw_q(b, $bits), raw_q(b, $bits));
            let (x, y, z) = (q(ra), q(rb), q(rc));
            let (fx, fy, fz) = (x.to_f64(), y.to_f64(), z.to_f64());
            let c2 =
                |op: &str, got: $q, want: f64, tol: f64| close(op, &[fx, fy], got.to_f64(), want, tol, FRAC, min, max);
            let c1 = |op: &str, got: $q, want: f64, tol: f64| close(op, &[fx], got.to_f64(), want, tol, FRAC, min, max);
            match b.u8() % 12 {
                0 => c2("add", x + y, fx + fy, 0.0),
                1 => c2("sub", x - y, fx - fy, 0.0),
                2 => c2("mul", x * y, fx * fy, half),
                3 => {
                    if ry_is_zero(rb) {
                        let want = if fx > 0.0 {
                            max
                        } else if fx < 0.0 {
                            -max
                        } else {
                            0.0
                        };
                        assert_eq!((x / y).to_f64(), want, "div{:?} by zero", [fx, fy]);
                    } else {
                        c2("div", x / y, fx / fy, half);
                    }
                }
                4 => c1("neg", -x, -fx, 0.0),
                5 => c1("abs", x.abs(), fx.abs(), 0.0),
                6 => c1("sqrt", x.sqrt(), fx.max(0.0).sqrt(), half),
                7 => {
                    if ry_is_zero(ra) {
                        assert_eq!(x.recip().to_f64(), max, "recip(0)");
                    } else {
                        c1("recip", x.recip(), 1.0 / fx, half);
                    }
                }
                8 => {
                    let l = <$q as Real>::length3(x, y, z);
                    close(
                        "length3",
                        &[fx, fy, fz],
                        l.to_f64(),
                        (fx * fx + fy * fy + fz * fz).sqrt(),
                        half,
                        FRAC,
                        min,
                        max,
                    );
                }
                9 => {
                    let i = b.u32() as i32;
                    close("from_int", &[i as f64], <$q>::from_int(i).to_f64(), i as f64, 0.0, FRAC, min, max);
                }
                10 => {
                    let (n, d) = (b.u32() as i32, b.u16() as i16 as i32);
                    let want = if d == 0 { 0.0 } else { n as f64 / d as f64 };
                    close(
                        "from_ratio",
                        &[n as f64, d as f64],
                        <$q>::from_ratio(n, d).to_f64(),
                        want,
                        half,
                        FRAC,
                        min,
                        max,
                    );
                }
                _ => {
                    let (s, co) = x.sin_cos();
                    close("sin", &[fx], s.to_f64(), fx.sin(), 1.0, FRAC, min, max);
                    close("cos", &[fx], co.to_f64(), fx.cos(), 1.0, FRAC, min, max);
                }
            }
        }
    };
}

fn ry_is_zero(r: i64) -> bool {
    r == 0
}

scalar_checks!(check_q16, Q16, 32);
scalar_checks!(check_q32, Q32, 64);

/// `scalar`: the fixed-point operations of [`Q16`] and [`Q32`] against an
/// f64 reference within their documented error, saturation included (each
/// record of the input is one operation on one scalar).
pub fn scalar(data: &[u8]) {
    let mut b = Bytes::new(data);
    while !b.is_empty() {
        if b.u8() & 1 == 0 {
            check_q16(&mut b);
        } else {
            check_q32(&mut b);
        }
    }
}

/// The world's snapshot, exactly as long as written.
fn snapshot_bytes<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
) -> Vec<u8> {
    let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).expect("SNAPSHOT_MAX_BYTES always suffices");
    buf.truncate(n);
    buf
}

/// The world's save state, exactly as long as written (and as
/// `state_size` says).
fn save_bytes<
    R: FuzzReal,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
) -> Vec<u8> {
    let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SAVE_STATE_MAX_BYTES];
    let n = w.save_state(&mut buf).expect("SAVE_STATE_MAX_BYTES always suffices");
    assert_eq!(n, w.state_size(), "save_state and state_size disagree");
    buf.truncate(n);
    buf
}

/// `load_state`: bytes fed to [`World::load_state`] of a world with
/// particles, bodies and joints, built from a program. The first byte picks
/// how the bytes are made:
/// - `0`: the rest of the input, raw;
/// - `1`: the world's own save state (taken, then the world stepped on),
///   with byte edits (position, value) applied;
/// - `2`: as `1`, then cut or extended by up to 255 bytes.
///
/// Invariants: `load_state` never panics; on `Err` the world is unchanged
/// (state hash, snapshot and save state); on `Ok` an unedited save gives
/// back the saved state hash, and whatever the edits the world is one the
/// API could have built: its snapshot restores into a fresh world (every
/// check of `restore`), it passes `check_world` and steps with every
/// `step_checked` post-condition.
pub fn load_state(data: &[u8]) {
    load_state_in::<6, 6, 6, 3, 4, 6, 8>(data);
}

fn load_state_in<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    data: &[u8],
) {
    type W<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    > = World<f32, P, C, K, S, B, J, BK>;
    let (snapshot, save) = (snapshot_bytes::<f32, P, C, K, S, B, J, BK>, save_bytes::<f32, P, C, K, S, B, J, BK>);
    let mut b = Bytes::new(data);
    let mode = b.u8() % 3;
    let prog_len = b.u8() as usize;
    let rest = data.get(2..).unwrap_or(&[]);
    let (prog, rest) = rest.split_at(prog_len.min(rest.len()));
    let mut w = world_from::<f32, P, C, K, S, B, J, BK>(prog, 6);
    let mut edits = 0;
    let mut saved_hash = None;
    let bytes: Vec<u8> = if mode == 0 {
        rest.to_vec()
    } else {
        let mut buf = save(&w);
        saved_hash = Some(w.state_hash());
        for _ in 0..2 {
            let _ = w.step();
        }
        let original = buf.clone();
        let mut e = Bytes::new(rest);
        let count = if rest.is_empty() { 0 } else { e.u8() % 8 };
        for _ in 0..count {
            let pos = e.u16() as usize % buf.len();
            buf[pos] = e.u8();
        }
        if mode == 2 {
            let d = e.u8() as usize;
            if e.u8() & 1 == 0 {
                buf.truncate(buf.len().saturating_sub(d));
            } else {
                buf.extend((0..d).map(|i| i as u8));
            }
        }
        edits = usize::from(buf != original);
        buf
    };
    let (hash, snap, state) = (w.state_hash(), snapshot(&w), save(&w));
    match w.load_state(&bytes) {
        Err(e) => {
            assert_eq!(w.state_hash(), hash, "load_state error {e:?} changed the world's hash");
            assert_eq!(snapshot(&w), snap, "load_state error {e:?} changed the world");
            assert_eq!(save(&w), state, "load_state error {e:?} changed the world's dynamic state");
            assert!(mode == 0 || edits > 0, "an unedited save state was rejected: {e:?}");
        }
        Ok(()) => {
            if let (Some(h), 0) = (saved_hash, edits) {
                assert_eq!(w.state_hash(), h, "an unedited save state did not give back the saved state");
            }
            let mut fresh =
                W::<P, C, K, S, B, J, BK>::try_new(WorldConfig::default()).expect("default config is valid");
            fresh.restore(&snapshot(&w)).expect("a loaded world is one restore accepts");
            assert_eq!(fresh.state_hash(), w.state_hash(), "restored copy differs");
            check_world(&w, false);
            for _ in 0..3 {
                step_checked(&mut w);
            }
        }
    }
}

/// `input_decode`: arbitrary bytes as one frame of inputs received from a
/// peer, decoded back to back with `Input::decode` and applied with
/// `World::apply` to a world built from a program. The first byte picks the
/// scalar (`% 3`: f32, Q16.16, Q32.32), the second the length of the
/// program that builds the world ([`apply_op`]); the rest is the frame.
///
/// Invariants: `decode` never panics; it takes at least one byte, no more
/// than are left, and at most `Input::MAX_ENCODED_BYTES`; a decoded input
/// encodes to the same number of bytes and decodes back to itself (decoding
/// canonicalises −0, so the bytes may differ there only); on `Err` from
/// `apply` the world is unchanged (state hash, snapshot and save state); on
/// `Ok` every `check_world` property holds. Decoding stops at the first
/// malformed input (a peer's frame is rejected from there). The world then
/// steps with every `step_checked` post-condition.
pub fn input_decode(data: &[u8]) {
    let mut b = Bytes::new(data);
    let scalar = b.u8() % 3;
    let prog_len = b.u8() as usize;
    let rest = data.get(2..).unwrap_or(&[]);
    let (prog, frame) = rest.split_at(prog_len.min(rest.len()));
    match scalar {
        0 => input_decode_in::<f32>(prog, frame),
        1 => input_decode_in::<Q16>(prog, frame),
        _ => input_decode_in::<Q32>(prog, frame),
    }
}

fn input_decode_in<R: FuzzReal>(prog: &[u8], frame: &[u8]) {
    type W<R> = World<R, 6, 6, 6, 3, 4, 6, 8>;
    let image = |w: &W<R>| (w.state_hash(), snapshot_bytes(w), save_bytes(w));
    let mut w = world_from::<R, 6, 6, 6, 3, 4, 6, 8>(prog, 6);
    let mut pos = 0;
    while let Some(bytes) = frame.get(pos..).filter(|b| !b.is_empty()) {
        let Ok((input, n)) = Input::<R>::decode(bytes) else { break };
        assert!(
            (1..=bytes.len().min(Input::<R>::MAX_ENCODED_BYTES)).contains(&n),
            "decode took {n} bytes of {}",
            bytes.len()
        );
        let mut enc = vec![0u8; Input::<R>::MAX_ENCODED_BYTES];
        let m = input.encode(&mut enc).expect("MAX_ENCODED_BYTES always suffices");
        assert_eq!(m, n, "{input:?} encodes to {m} bytes but decoded from {n}");
        assert_eq!(Input::<R>::decode(&enc[..m]), Ok((input, m)), "{input:?} does not decode back to itself");
        let before = image(&w);
        match w.apply(&input) {
            Err(e) => assert!(image(&w) == before, "apply({input:?}) failed with {e:?} but changed the world"),
            Ok(_) => check_world(&w, false),
        }
        pos += n;
    }
    for _ in 0..2 {
        step_checked(&mut w);
    }
}
