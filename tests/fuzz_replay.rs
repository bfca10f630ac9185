//! The fuzz targets on stable: every checked-in corpus input
//! (`fuzz/corpus/<target>/`), every minimised crasher as a named regression
//! test (`fuzz/regressions/<target>/`), and a bounded number of inputs from a
//! seeded PRNG through the same bodies the cargo-fuzz binaries run
//! (`fuzz/src/lib.rs`). A body panics when an invariant breaks, so each test
//! here fails exactly when the fuzzer would report a crash.

#[allow(dead_code)]
#[path = "../fuzz/src/lib.rs"]
mod bodies;

use std::path::Path;

/// Every file under `fuzz/<dir>/<target>/`, sorted by name (deterministic order).
fn inputs(dir: &str, target: &str) -> Vec<(String, Vec<u8>)> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz").join(dir).join(target);
    let Ok(rd) = std::fs::read_dir(&d) else { return Vec::new() };
    let mut v: Vec<_> = rd
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).expect("readable")))
        .collect();
    v.sort();
    v
}

fn replay(target: &str, body: fn(&[u8])) -> usize {
    let mut n = 0;
    for dir in ["corpus", "regressions"] {
        for (name, data) in inputs(dir, target) {
            let r = std::panic::catch_unwind(|| body(&data));
            assert!(r.is_ok(), "fuzz/{dir}/{target}/{name} broke an invariant");
            n += 1;
        }
    }
    n
}

/// SplitMix64: a fixed, seeded stream so the "random" inputs are the same on
/// every run and machine.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// `count` inputs of 0..`max_len` bytes from the seed. Every fourth input is
/// biased toward small bytes (moderate values, low opcodes) so that long,
/// mostly-valid programs are covered as well as noise.
fn prng_inputs(seed: u64, count: usize, max_len: usize) -> impl Iterator<Item = Vec<u8>> {
    let mut rng = SplitMix(seed);
    (0..count).map(move |i| {
        let len = (rng.next() as usize) % max_len;
        (0..len)
            .map(|_| {
                let b = rng.next() as u8;
                if i % 4 == 3 {
                    b % 28
                } else {
                    b
                }
            })
            .collect()
    })
}

fn prng_run(seed: u64, count: usize, max_len: usize, body: fn(&[u8])) {
    for (i, data) in prng_inputs(seed, count, max_len).enumerate() {
        let r = std::panic::catch_unwind(|| body(&data));
        assert!(r.is_ok(), "seed {seed:#x} input {i} broke an invariant: {data:02x?}");
    }
}

#[test]
fn world_ops_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("world_ops", bodies::world_ops);
}

#[test]
fn world_ops_seeded_random_programs_keep_invariants() {
    prng_run(0x5eed_0001, 1000, 600, bodies::world_ops);
}

#[test]
fn determinism_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("determinism", bodies::determinism);
}

#[test]
fn determinism_seeded_random_programs_stay_identical() {
    prng_run(0x5eed_0002, 300, 600, bodies::determinism);
}

/// A minimised crasher from `fuzz/regressions/<target>/<name>`, replayed as
/// the test `<name>` (what broke, and the fix, are in the commit that added it).
macro_rules! regression {
    ($target:ident, $name:ident) => {
        #[test]
        fn $name() {
            bodies::$target(include_bytes!(concat!(
                "../fuzz/regressions/",
                stringify!($target),
                "/",
                stringify!($name)
            )));
        }
    };
}

// A fixed particle teleported to x = f32::MAX: `(p − x)/h` overflowed to −∞
// and the speed clamp turned it into NaN (fixed in `update_velocities`).
regression!(world_ops, fixed_particle_at_f32_max_gave_nan_velocity);
// A particle at f32::MAX moving at f32::MAX with an attachment: `x + h v`
// predicted +∞ and the attachment computed ∞ − ∞ (fixed: the prediction is
// clamped to the bounds, and the attachment skips a non-finite correction).
regression!(world_ops, attached_particle_near_f32_max_predicted_infinity);
// max_speed = 10³⁰: |v|² overflowed to ∞ and ∞ > ∞ is false, so the speed
// clamp let √3·10³⁰ m/s through (fixed: the length is compared in units of
// max_speed).
regression!(world_ops, speed_clamp_overflowed_for_huge_max_speed);
// Two particles at (f32::MAX, ±f32::MAX, f32::MAX) in contact: their
// difference is (0, ∞, 0), and `normalize_or_zero` divided it by its
// infinite length, so the pair contact's normal read back as (0, NaN, 0).
// Fixed: `normalize_or_zero` of a vector whose length overflows is zero,
// as documented, and the contact takes its fallback normal.
regression!(world_ops, pair_contact_normal_not_finite);
// A restored snapshot with particles at 10⁶ m (bounds 10⁴: legal, the API
// may teleport a particle outside and the step brings it back) and a radius
// of 2·10³⁴ m over a total inverse mass of 10⁻⁶: the pair contact's
// correction overflowed to ∞·0 = NaN, and the step's last-resort fallback
// kept the particle at its old, out-of-bounds position. Fixed: the contact
// skips a non-finite correction, and the fallback clamps to the bounds
// ("no particle leaves the world" holds after every step).
regression!(restore_bytes, restored_particle_outside_bounds);
// A world the API accepted whose own snapshot `restore` rejected
// (`NonFinite`): `add_volume` on corners near ±f32::MAX, whose edges
// overflow to ∞ and cross product to ∞ − ∞ = NaN; both range checks were
// false for NaN, so a NaN rest volume was stored (and snapshotted). Fixed:
// a non-finite rest volume is `InvalidSize` (checked before the degenerate
// test, which NaN passed).
regression!(restore_bytes, own_snapshot_rejected_non_finite);

// A static collider whose surface lies near f32::MAX: each pass pushed the
// particle by ~10³⁸ m and the contact's accumulated correction λ_n (what
// `contacts()` reports, and the friction bound μ λ) overflowed to ∞ (found
// by the read-back property). Fixed: λ_n saturates at `R::MAX`.
regression!(world_ops, collider_near_f32_max_contact_correction_overflowed_to_infinity);
// A body at rest with an inverse inertia of 10⁻⁴⁰ on one axis (a legal,
// subnormal value): `body_angular_momentum` multiplied ω = 0 by
// 1/10⁻⁴⁰ = ∞ and returned NaN (found by the read-back property: every
// value a getter returns is finite). Fixed: an axis at rest has no angular
// momentum, and I ω beyond the scalar's range saturates.
regression!(body_ops, resting_body_with_subnormal_inverse_inertia_had_nan_angular_momentum);

#[test]
fn empty_and_tiny_inputs_are_valid_programs() {
    for data in [&[][..], &[0], &[255], &[20, 0, 0, 0], &[0xff; 64]] {
        bodies::world_ops(data);
        bodies::determinism(data);
        bodies::restore_bytes(data);
        bodies::scalar(data);
        bodies::body_ops(data);
        bodies::body_restore(data);
    }
}

#[test]
fn restore_bytes_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("restore_bytes", bodies::restore_bytes);
}

#[test]
fn restore_bytes_seeded_random_inputs_keep_invariants() {
    prng_run(0x5eed_0003, 400, 400, bodies::restore_bytes);
}

#[test]
fn scalar_corpus_and_regressions_replay_within_documented_error() {
    replay("scalar", bodies::scalar);
}

#[test]
fn scalar_seeded_random_operations_stay_within_documented_error() {
    prng_run(0x5eed_0004, 2000, 200, bodies::scalar);
}

#[test]
fn body_ops_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("body_ops", bodies::body_ops);
}

#[test]
fn body_restore_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("body_restore", bodies::body_restore);
}

/// Every input under `fuzz/open/<target>/` (findings not fixed yet) still
/// breaks an invariant: when one stops failing, it was fixed (move it to
/// `fuzz/regressions/` with a named test) or the target changed.
#[test]
fn open_findings_still_fail_until_fixed() {
    // An input under fuzz/open/<target>/ is a finding not yet fixed: it
    // must still fail; once fixed it moves to fuzz/regressions/. None is
    // open today.
    let targets = [
        ("world_ops", bodies::world_ops as fn(&[u8])),
        ("body_ops", bodies::body_ops),
        ("body_restore", bodies::body_restore),
        ("restore_bytes", bodies::restore_bytes),
    ];
    for (target, body) in targets {
        for (name, data) in inputs("open", target) {
            let r = std::panic::catch_unwind(|| body(&data));
            assert!(r.is_err(), "fuzz/open/{target}/{name} no longer fails: move it to fuzz/regressions/");
        }
    }
}

// The body step had no bounds or speed clamp, so a body added (or
// restored) at f32::MAX moving at f32::MAX overflowed to ∞ − ∞ = NaN in one
// step, and in Q32.32 a 3.5 µg capsule body inside a static sphere collider
// of radius Q32::MAX (2³¹ m) ended one step with |q|² ≈ 2³⁰ (the body
// contact saturated and the normalisation could not recover). Fixed: bodies
// saturate their velocity update at `max_speed`, clamp positions to the
// bounds, keep `x_prev`/`q_prev` if a pose is not finite, and limit v and ω
// after the solve and the velocity pass, as particles do; `Quat::normalize`
// pre-divides a quaternion with a large component.
regression!(body_ops, body_at_f32_max_moving_at_f32_max_becomes_nan);
regression!(body_ops, q32_light_capsule_in_a_max_radius_sphere_collider_gets_non_unit_orientation);
regression!(body_restore, restored_body_steps_to_nan);
// A restored fixed body (inverse mass and inertia 0) at y = 10⁶ m with a
// joint anchor far out: the anchor's inertia quadratic form computed
// ∞ · 0 = NaN, the `denom <= min_denominator` guard is false for NaN, the
// NaN reached the body's pose, and the last-resort fallback put the body
// back at its pre-clamp position, outside the bounds. Fixed: the
// multiplier's guards reject a NaN denominator, and the
// fallback clamps to the bounds, as for particles.
regression!(body_restore, restored_fixed_body_far_anchor_left_outside_bounds);
// A restored body moving at -3.4e38 m/s (under a max_speed of f32::MAX):
// `length()` was the plain √(x² + y² + z²), whose square overflowed to ∞, so
// the speed read as ∞ ("too fast"), and the engine's clamps, which use the
// same length, scaled by max/∞. Fixed: the f32 `length3` scales components
// whose squares overflow or underflow by an exact power of two (the plain
// formula, bit for bit, everywhere else: no golden changed).
regression!(body_restore, restored_body_too_fast_after_step);
// A restored world whose max_speed was subnormal (~1e-40 m/s): the speed
// clamp scaled v and ω in subnormal numbers, whose few significant bits left
// them above the limit by more than the 1e-5 the oracle allows. Found by a
// 30-min body_restore campaign (250 864 executions). Fixed: a max_speed
// below Real::TINY (1e-30 in f32) is InvalidConfig (docs of the field).
regression!(body_restore, restored_body_subnormal_speed_too_fast);

#[test]
fn body_ops_seeded_random_programs_keep_invariants() {
    prng_run(0x5eed_0005, 300, 600, bodies::body_ops);
}

#[test]
fn body_restore_seeded_random_inputs_keep_invariants() {
    prng_run(0x5eed_0006, 300, 400, bodies::body_restore);
}

#[test]
fn load_state_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("load_state", bodies::load_state);
}

#[test]
fn load_state_seeded_random_inputs_keep_invariants() {
    for data in [&[][..], &[0], &[1], &[2, 0], &[255], &[0xff; 64]] {
        bodies::load_state(data);
    }
    prng_run(0x5eed_0007, 300, 400, bodies::load_state);
}
// A loaded save state put a slider's anchors at ±1e30 and f32::MAX: the
// reading `(p₂ − p₁)·axis` overflowed to ∞ − ∞ = NaN (fixed: the reading
// falls back to the saturated anchors at a quarter scale and saturates).
regression!(load_state, loaded_joint_reading_not_finite);

#[test]
fn input_decode_corpus_and_regressions_replay_without_breaking_invariants() {
    replay("input_decode", bodies::input_decode);
}

/// A frame a peer might send, encoded: items added (a particle, a kinematic
/// particle, two boxes and a hinge), then pushed, posed,
/// driven and removed through the handles the adds return (the handles are
/// found by applying the same inputs to a fresh world of the fuzz body's type).
fn peer_frame<R: smolpbd::Real>() -> Vec<u8> {
    use smolpbd::{BodyDesc, Frame, Input, JointDesc, JointKind, Motor, ParticleDesc, Stiffness, Vec3};
    let r = |x: f64| R::from_f64(x);
    let v = |x: f64, y: f64, z: f64| Vec3::new(r(x), r(y), r(z));
    let mut w = smolpbd::World::<R, 6, 6, 6, 3, 4, 6, 8>::new(smolpbd::WorldConfig::default());
    let mut out = Vec::new();
    let mut send = |w: &mut smolpbd::World<R, 6, 6, 6, 3, 4, 6, 8>, input: Input<R>| {
        let mut buf = vec![0u8; Input::<R>::MAX_ENCODED_BYTES];
        let n = input.encode(&mut buf).expect("fits");
        out.extend_from_slice(&buf[..n]);
        w.apply(&input).expect("a valid input")
    };
    use smolpbd::Applied::{Added, AddedBody, AddedJoint};
    let Added(p) = send(&mut w, Input::AddParticle(ParticleDesc::new(v(0.0, 2.0, 0.0)).with_radius(r(0.1)))) else {
        unreachable!()
    };
    let Added(k) = send(&mut w, Input::AddParticle(ParticleDesc::new(v(1.0, 2.0, 0.0)).fixed())) else {
        unreachable!()
    };
    let cube = BodyDesc::cuboid(v(0.0, 1.0, 0.0), Vec3::splat(r(0.25)), r(500.0)).expect("valid");
    let AddedBody(a) = send(&mut w, Input::AddBody(cube)) else { unreachable!() };
    let AddedBody(b) = send(&mut w, Input::AddBody(BodyDesc { position: v(0.6, 1.0, 0.0), ..cube })) else {
        unreachable!()
    };
    let hinge = JointDesc::new(
        JointKind::Hinge { limits: Some((r(-0.5), r(0.5))), motor: Motor::Off },
        Some(a),
        Frame::at(v(0.3, 0.0, 0.0)),
        Some(b),
        Frame::at(v(-0.3, 0.0, 0.0)),
    );
    let AddedJoint(j) = send(&mut w, Input::AddJoint(hinge)) else { unreachable!() };
    send(&mut w, Input::Impulse { particle: p, impulse: v(0.1, 0.0, 0.0) });
    send(&mut w, Input::Force { particle: p, force: v(0.0, 3.0, 0.0) });
    send(&mut w, Input::BodyImpulse { body: a, impulse: v(0.0, 0.0, 2.0), point: v(0.0, 1.2, 0.0) });
    let q = smolpbd::Quat::IDENTITY;
    send(&mut w, Input::BodyPose { body: b, position: v(0.6, 1.1, 0.0), orientation: q });
    send(&mut w, Input::BodyVelocity { body: b, velocity: v(0.0, -1.0, 0.0), angular_velocity: v(0.0, 0.5, 0.0) });
    send(
        &mut w,
        Input::HingeMotor { joint: j, motor: Motor::Angle { target: r(0.25), stiffness: Stiffness::Pbd(r(0.5)) } },
    );
    send(&mut w, Input::KinematicTarget { particle: k, target: v(1.0, 2.1, 0.0) });
    send(&mut w, Input::RemoveJoint(j));
    send(&mut w, Input::RemoveBody(a));
    send(&mut w, Input::RemoveParticle(p));
    out
}

#[test]
fn input_decode_peer_frames_with_byte_edits_keep_invariants() {
    // Each frame whole (every input applies), then with 1–4 byte edits
    // (an edited input may decode to another valid input, fail to apply or
    // stop the frame), in each scalar.
    let frames = [peer_frame::<f32>(), peer_frame::<smolpbd::Q16>(), peer_frame::<smolpbd::Q32>()];
    let mut rng = SplitMix(0x5eed_0008);
    for (scalar, frame) in frames.iter().enumerate() {
        let mut data = vec![scalar as u8, 0];
        data.extend_from_slice(frame);
        bodies::input_decode(&data);
        if std::env::var_os("SMOLPBD_WRITE_INPUT_CORPUS").is_some() {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/input_decode");
            std::fs::create_dir_all(&dir).expect("corpus dir");
            std::fs::write(dir.join(format!("peer_frame_{scalar}")), &data).expect("written");
        }
        for _ in 0..150 {
            let mut edited = data.clone();
            for _ in 0..1 + rng.next() % 4 {
                let pos = 2 + (rng.next() as usize) % frame.len();
                edited[pos] = rng.next() as u8;
            }
            let r = std::panic::catch_unwind(|| bodies::input_decode(&edited));
            assert!(r.is_ok(), "an edited peer frame broke an invariant: {edited:02x?}");
        }
    }
    prng_run(0x5eed_0009, 200, 300, bodies::input_decode);
}
// A Q16.16 body after the speed clamp at 1000.0100 m/s with max_speed 1000:
// the clamp scales `v / max_speed`, whose components have Q16.16's 1.5·10⁻⁵
// resolution, so it holds max_speed within a few 10⁻⁵ relative, and the
// fuzz check's 10⁻⁵ slack (right for f32 and Q32) was tighter than the
// scalar can represent (fixed in the check: 10⁻⁴ in Q16.16, as for
// particles). The first fuzz target to step Q16.16 bodies found it.
regression!(input_decode, q16_body_speed_clamp_within_resolution);
// Particles with radii near the scalar's range in contact with each other:
// the pair contact's summed correction `λ −= C` overflowed to ∞ over the
// passes and `contacts()` read it back (world_ops, and restore_bytes from a
// restored world; found 2 and 6 minutes into 31-minute campaigns). The
// collider contact saturated its sum at `R::MAX` since an earlier finding;
// the pair contact now does too (every finite sum unchanged).
regression!(world_ops, pair_contact_correction_sum_overflowed);
regression!(restore_bytes, restored_pair_contact_correction_sum_overflowed);
