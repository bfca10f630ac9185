//! The scene runner shared by every cross-target build of smolpbd (Cortex-M4F, Cortex-M0,
//! RISC-V, wasm32, aarch64/x86_64 Linux), so that every target prints the same lines.
//!
//! # Line format (one line per record, ASCII, `\n`-terminated, fields separated by one space)
//!
//! ```text
//! target <name>                                   first line: which build this is
//! info <key> <value>                              free-form facts (FPSCR, free stack, ...)
//! hash <scene> <scalar> <frame> <16 hex digits>   state hash after frames 1, 10, 60, 120, ... and
//!                                                 after the last frame (frame numbers are 1-based)
//! result <scene> <scalar> <verdict> <frames> <16 hex> <golden 16 hex or ->
//!                                                 verdict: ok (= golden), mismatch (!= golden),
//!                                                 nogolden (none recorded), error (run failed),
//!                                                 prefix (cut short by `ci-prefix`: the hashes are
//!                                                 a prefix of the full run, no golden applies)
//! stack <scene> <scalar> <bytes>                  stack high-water mark of that run (where measured)
//! skip <scene> <scalar> <reason with spaces>      not run, and why (see `Target::fits`)
//! error <scene> <scalar> <what>                   the run returned an error (counted as a mismatch)
//! perf <scene> <scalar> <frames> <sum> <max>      clock ticks over frames 2..=frames (sum, and the
//!                                                 largest one frame took); frame 1 is left out (it
//!                                                 includes building the world). Where measured.
//! size <what> <scalar> <bytes>                    RAM of the world types (`size_of`), where printed
//! budget <scene> <scalar> <frame1> <budget> <n>   `ci-prefix`: instructions frame 1 took alone, the
//!                                                 budget per run, and the frames run (budget_frames)
//! done <n_mismatch>                               last line: mismatches + errors; 0 = pass
//! ```
//!
//! # Features
//!
//! - Scenes and scalars (additive; the defaults are `all-scenes` and `all-scalars`): a build
//!   links only the scene worlds and scalars it runs, so a firmware pays flash for nothing else.
//!   `all-scenes` runs every `Scene::ALL` through `smolpbd::scenes::run` (a scene added to the
//!   core runs here with no change); without it, `scene-<name>` features pick scenes one by one
//!   (each through its own generic runner, [`run_scene`], which monomorphises only that world
//!   type). `scalar-f32`, `scalar-q16`, `scalar-q32` pick the scalars (`all-scalars` = the three).
//! - `chain-cloth` = `scene-chain` + `scene-cloth` + `scalar-f32`: the 32 KiB flash budget build
//!   of the Cortex-M4F (built with `--no-default-features`).
//! - `ci-prefix`: run each (scene, scalar) for as many frames as fit [`CI_BUDGET`] emulated
//!   instructions on this target, from frame 1's measured cost ([`budget_frames`]; the CI
//!   build). A cut run prints `result ... prefix`; the matrix compares its hashes as a prefix of
//!   the x86_64 sequence.
//! - `perturb-gravity`: the chain's gravity one ulp stronger (f32), so that
//!   `scripts/target-matrix.sh --self-test` can check that the matrix catches a changed build.
//!
//! `<scene>` is `Scene::name()`, `<scalar>` is one of `f32`, `q16_16`, `q32_32`.
//! Hashes are lower-case hex, zero-padded to 16 digits. `scripts/target-matrix.sh` parses this.
#![no_std]

mod out;
pub use out::{end_line, put_dec, Field, Hex, Out};

use smolpbd::scenes::golden;
#[cfg(feature = "all-scenes")]
use smolpbd::scenes::run;
pub use smolpbd::scenes::Scene;
pub use smolpbd::ScalarKind;

/// Every how many frames a `hash` line is printed (and after frames 1 and 10, and the last).
pub const HASH_EVERY: u32 = 60;

/// Whether a `hash` line is printed after `frame` of a run of `frames` frames: frames 1 and 10
/// (so that a run cut to 1 or 10 frames by `ci-prefix` still compares), every [`HASH_EVERY`]
/// and the last.
#[must_use]
pub fn prints_hash(frame: u32, frames: u32) -> bool {
    frame == 1 || frame == 10 || frame.is_multiple_of(HASH_EVERY) || frame == frames
}

/// Emulated instructions a `ci-prefix` run of one (scene, scalar) may cost (see
/// [`budget_frames`]).
pub const CI_BUDGET: u64 = 50_000_000;

/// The `ci-prefix` rule, an instruction budget per (scene, scalar) and target: the firmware
/// first runs frame 1 alone and counts its instructions (`frame1`, which includes building the
/// world, so it overstates a typical frame), then runs the scene for the largest `N` among
/// frames 1, 10, 60, 120, ... (frames the full x86_64 run prints a hash for, so the cut run's
/// last hash is compared too) and `frames` itself such that `N * frame1 <= CI_BUDGET`. Frame 1
/// always runs, however much it costs. A scene whose frames all fit runs in full (and is
/// compared with its golden). New scenes need no table: their cost is measured.
#[must_use]
pub fn budget_frames(frames: u32, frame1: u64) -> u32 {
    let fits = |n: u32| u64::from(n).saturating_mul(frame1) <= CI_BUDGET;
    if fits(frames) {
        return frames;
    }
    let mut best = 1;
    let mut n = 10;
    while n < frames && fits(n) {
        best = n;
        n = if n == 10 { HASH_EVERY } else { n + HASH_EVERY };
    }
    best
}

/// Frames `scene` runs in this build before any run-time cap: `scene.frames()` (the
/// `ci-prefix` cut is decided per run from the measured cost, [`budget_frames`]).
#[must_use]
pub fn frames_of(scene: Scene, _scalar: ScalarKind) -> u32 {
    scene.frames()
}

/// The scalars the matrix covers, in output order.
pub const ALL_SCALARS: &[ScalarKind] = &[ScalarKind::F32, ScalarKind::Q16_16, ScalarKind::Q32_32];

/// Whether this build runs `scalar` (features `scalar-f32`, `scalar-q16`, `scalar-q32`).
#[must_use]
pub fn scalar_in_build(scalar: ScalarKind) -> bool {
    match scalar {
        ScalarKind::F32 => cfg!(feature = "scalar-f32"),
        ScalarKind::Q16_16 => cfg!(feature = "scalar-q16"),
        ScalarKind::Q32_32 => cfg!(feature = "scalar-q32"),
    }
}

/// Whether this build runs `scene` (`all-scenes`, or its `scene-<name>` feature).
#[must_use]
pub fn scene_in_build(scene: Scene) -> bool {
    cfg!(feature = "all-scenes")
        || match scene {
            Scene::Chain => cfg!(feature = "scene-chain"),
            Scene::Cloth => cfg!(feature = "scene-cloth"),
            Scene::Pour => cfg!(feature = "scene-pour"),
            Scene::SoftBlock => cfg!(feature = "scene-soft-block"),
            Scene::Cradle => cfg!(feature = "scene-cradle"),
            Scene::Spin => cfg!(feature = "scene-spin"),
            Scene::CapsuleChain => cfg!(feature = "scene-capsule-chain"),
            Scene::Door => cfg!(feature = "scene-door"),
            Scene::Drop => cfg!(feature = "scene-drop"),
            Scene::ClothBar => cfg!(feature = "scene-cloth-bar"),
            // A scene added to the core after this list runs only with `all-scenes`.
            #[allow(unreachable_patterns)]
            _ => false,
        }
}

/// Short lower-case name of a scalar, as used in the output lines.
#[must_use]
pub fn scalar_name(s: ScalarKind) -> &'static str {
    match s {
        ScalarKind::F32 => "f32",
        ScalarKind::Q16_16 => "q16_16",
        ScalarKind::Q32_32 => "q32_32",
    }
}

/// Whether a (scene, scalar) pair runs on a target, and if not why.
pub enum Fit {
    /// Run it.
    Run,
    /// Skip it, printing this reason (a stated rule, never a silent skip).
    Skip(&'static str),
    /// Skip it: the scene's measured stack need (plus 25 %) exceeds the target's stack region.
    StackTooSmall {
        /// Bytes the scene needs (from [`STACK_NEED`]).
        need: u32,
        /// Bytes the target's stack region has.
        have: u32,
    },
}

/// Stack each scene needs, in bytes: the largest `stack` line over the bare-metal targets, release
/// build (the worlds live on the stack). The skip rule: a bare-metal target skips a scene when
/// need + 25 % exceeds its stack region, printing `skip <scene> <scalar> needs N bytes of stack,
/// has M`. A scene not listed here is run; if it overflows, the guard word at the bottom of the
/// region (or a HardFault / trap) turns it into an `error` line, never silent corruption.
/// Update from the matrix's `stack` lines when scenes change.
pub const STACK_NEED: &[(&str, u32)] = &[
    ("chain", 32_388),
    // measured on the `ci-prefix` runs, max over M4F / M0 / RV32 (cloth, soft_block 1 frame)
    ("cloth", 866_056),
    ("pour", 384_980),
    ("soft_block", 114_368),
    ("cradle", 8_624),
    // rigid scenes, the same way (Q32.32, the largest)
    ("spin", 4_848),
    ("capsule_chain", 20_656),
    ("door", 8_024),
    ("drop", 11_640),
    ("cloth_bar", 56_704),
];

/// The measured stack need of `scene` (see [`STACK_NEED`]).
#[must_use]
pub fn stack_need(scene: Scene) -> Option<u32> {
    STACK_NEED.iter().find(|(n, _)| *n == scene.name()).map(|&(_, b)| b)
}

/// What a target provides to the runner.
pub trait Target {
    /// Name printed on the `target` line (e.g. `cortex-m4f`).
    fn name(&self) -> &'static str;
    /// Decide whether to run `scene` with `scalar` here. Default: everything runs.
    fn fits(&mut self, _scene: Scene, _scalar: ScalarKind) -> Fit {
        Fit::Run
    }
    /// A frame cap for this run, chosen at run time (the host runner's `--prefix N`): the run
    /// stops after `min(frames, cap)` frames and prints `result ... prefix`. Default: none.
    fn frame_cap(&mut self, _scene: Scene, _scalar: ScalarKind) -> Option<u32> {
        None
    }
    /// Called just before a run (e.g. to paint the stack).
    fn before_run(&mut self) {}
    /// Called just after a run: the stack high-water mark in bytes, if the target measures it,
    /// and whether the stack overflowed its region.
    fn after_run(&mut self) -> Option<StackUse> {
        None
    }
    /// A free-running clock (timer 0 on the mps2 boards, `minstret` on RISC-V), read after each frame
    /// for the `perf` line; it wraps at [`Target::tick_mask`]. `None`: not measured here.
    fn ticks(&mut self) -> Option<u32> {
        None
    }
    /// The clock's counter mask (its width): a frame's ticks are `(now - before) & mask`.
    fn tick_mask(&self) -> u32 {
        u32::MAX
    }
    /// Emulated instructions per clock tick (40 for the mps2 timer at 25 MHz under `-icount shift=0`,
    /// 1 for `minstret`): the `ci-prefix` budget counts instructions.
    fn insns_per_tick(&self) -> u32 {
        1
    }
}

/// A measured stack use.
#[derive(Clone, Copy, Debug)]
pub struct StackUse {
    /// Bytes between the top of the stack and the deepest word written.
    pub bytes: u32,
    /// The guard word at the bottom of the region was overwritten.
    pub overflowed: bool,
}

/// Whether the core crate has a `Real` type for this scalar yet. A scalar without one is a
/// stated skip (`skip <scene> <scalar> scalar type not in smolpbd yet`).
#[must_use]
pub fn scalar_available(scalar: ScalarKind) -> bool {
    matches!(scalar, ScalarKind::F32 | ScalarKind::Q16_16 | ScalarKind::Q32_32)
}

/// Runs `scene` on the `Real` type of `scalar` (only called when [`scalar_available`] and
/// [`scalar_in_build`]). A scalar left out of the build links none of its code.
fn run_scalar(
    scene: Scene,
    scalar: ScalarKind,
    frames: u32,
    on_frame: &mut dyn FnMut(u32, u64),
) -> Result<u64, RunError> {
    match scalar {
        #[cfg(feature = "perturb-gravity")]
        ScalarKind::F32 if scene.name() == "chain" => perturbed::run(scene, frames, on_frame).map_err(RunError::Core),
        #[cfg(feature = "scalar-f32")]
        ScalarKind::F32 => run_scene::<f32>(scene, frames, on_frame),
        #[cfg(feature = "scalar-q16")]
        ScalarKind::Q16_16 => run_scene::<smolpbd::Q16>(scene, frames, on_frame),
        #[cfg(feature = "scalar-q32")]
        ScalarKind::Q32_32 => run_scene::<smolpbd::Q32>(scene, frames, on_frame),
        #[allow(unreachable_patterns)]
        _ => Err(RunError::NotInBuild),
    }
}

/// Runs `scene` with scalar `R`: every scene through `scenes::run` with `all-scenes`, otherwise
/// only the scenes whose `scene-<name>` feature is on, each through [`drive`] on its own world
/// type (so a build with two scenes monomorphises the solver for two world types only).
pub fn run_scene<R: smolpbd::Real>(
    scene: Scene,
    frames: u32,
    on_frame: &mut dyn FnMut(u32, u64),
) -> Result<u64, RunError> {
    #[cfg(feature = "all-scenes")]
    {
        run::<R>(scene, frames, on_frame).map_err(RunError::Core)
    }
    #[cfg(not(feature = "all-scenes"))]
    {
        picked::run::<R>(scene, frames, on_frame)
    }
}

/// Builds a scene's world in place (on this function's stack frame, not inlined, so only the
/// running scene's world is on the stack), fills it with `populate`, then steps it `frames`
/// times, calling `before_step(world, frame)` before each step (the pour spawns its balls there)
/// and `on_frame(frame, state_hash)` after it: the same calls as `smolpbd::scenes::run`.
#[inline(never)]
pub fn drive<
    R: smolpbd::Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    config: smolpbd::WorldConfig<R>,
    populate: impl FnOnce(&mut smolpbd::World<R, P, C, K, S, B, J, BK>) -> smolpbd::Result<()>,
    mut before_step: impl FnMut(&mut smolpbd::World<R, P, C, K, S, B, J, BK>, u32) -> smolpbd::Result<()>,
    frames: u32,
    on_frame: &mut dyn FnMut(u32, u64),
) -> smolpbd::Result<u64> {
    let mut w = smolpbd::World::<R, P, C, K, S, B, J, BK>::new(config);
    populate(&mut w)?;
    for f in 1..=frames {
        before_step(&mut w, f)?;
        w.step()?;
        on_frame(f, w.state_hash());
    }
    Ok(w.state_hash())
}

/// The scenes picked one by one (`scene-<name>` features, without `all-scenes`).
#[cfg(not(feature = "all-scenes"))]
mod picked {
    #[allow(unused_imports)]
    use smolpbd::scenes::{self as sc, Scene};
    use smolpbd::Real;

    #[allow(unused_imports)]
    use super::drive;
    use super::RunError;

    /// No per-frame hook.
    #[allow(dead_code)]
    fn none<W>(_: &mut W, _: u32) -> smolpbd::Result<()> {
        Ok(())
    }

    pub fn run<R: Real>(scene: Scene, frames: u32, on_frame: &mut dyn FnMut(u32, u64)) -> Result<u64, RunError> {
        #[allow(unused_variables)]
        let f = frames;
        let r = match scene {
            #[cfg(feature = "scene-chain")]
            Scene::Chain => drive(sc::chain::config::<R>(), sc::chain::populate, none, f, on_frame),
            #[cfg(feature = "scene-cloth")]
            Scene::Cloth => {
                #[cfg(feature = "scalar-f32")]
                if matches!(R::KIND, smolpbd::ScalarKind::F32) {
                    return super::static_cloth::run(f, on_frame).map_err(RunError::Core);
                }
                drive(sc::cloth::config::<R>(), sc::cloth::populate, none, f, on_frame)
            }
            #[cfg(feature = "scene-pour")]
            Scene::Pour => drive(sc::pour::config::<R>(), sc::pour::populate, sc::pour::before_step, f, on_frame),
            #[cfg(feature = "scene-soft-block")]
            Scene::SoftBlock => drive(sc::soft_block::config::<R>(), sc::soft_block::populate, none, f, on_frame),
            #[cfg(feature = "scene-cradle")]
            Scene::Cradle => drive(sc::cradle::config::<R>(), sc::cradle::populate, none, f, on_frame),
            #[cfg(feature = "scene-spin")]
            Scene::Spin => {
                drive(sc::rigid_spin::config::<R>(), |w| sc::rigid_spin::populate(w).map(|_| ()), none, f, on_frame)
            }
            #[cfg(feature = "scene-capsule-chain")]
            Scene::CapsuleChain => drive(
                sc::rigid_capsule_chain::config::<R>(),
                |w| sc::rigid_capsule_chain::populate(w).map(|_| ()),
                none,
                f,
                on_frame,
            ),
            #[cfg(feature = "scene-door")]
            Scene::Door => {
                drive(sc::rigid_door::config::<R>(), |w| sc::rigid_door::populate(w).map(|_| ()), none, f, on_frame)
            }
            #[cfg(feature = "scene-drop")]
            Scene::Drop => {
                drive(sc::rigid_drop::config::<R>(), |w| sc::rigid_drop::populate(w).map(|_| ()), none, f, on_frame)
            }
            #[cfg(feature = "scene-cloth-bar")]
            Scene::ClothBar => drive(
                sc::rigid_cloth_bar::config::<R>(),
                |w| sc::rigid_cloth_bar::populate(w).map(|_| ()),
                none,
                f,
                on_frame,
            ),
            #[allow(unreachable_patterns)]
            _ => return Err(RunError::NotInBuild),
        };
        r.map_err(RunError::Core)
    }
}

/// The picked cloth scene in f32 runs in a `static` world instead of on the stack: the 0.5 MB
/// world is `World::zeroed()`, all zero bytes, so it is placed in `.bss` (zeroed at boot, no copy
/// in flash; the footprint's data column stays near 0), and it is configured at run time with
/// `World::reset`. The same calls as `drive`, so the same hashes.
#[cfg(all(feature = "scene-cloth", feature = "scalar-f32", not(feature = "all-scenes")))]
mod static_cloth {
    use core::cell::UnsafeCell;
    use smolpbd::scenes::{cloth, ClothWorld};

    struct Slot(UnsafeCell<ClothWorld<f32>>);
    // SAFETY: the firmware is single-threaded and `run` is never re-entered, so the world has
    // one user at a time.
    unsafe impl Sync for Slot {}

    static CLOTH: Slot = Slot(UnsafeCell::new(ClothWorld::zeroed()));

    pub fn run(frames: u32, on_frame: &mut dyn FnMut(u32, u64)) -> smolpbd::Result<u64> {
        // SAFETY: see `Slot`: this is the only reference to the world while it lives.
        let w = unsafe { &mut *CLOTH.0.get() };
        w.reset(cloth::config())?;
        cloth::populate(w)?;
        for f in 1..=frames {
            w.step()?;
            on_frame(f, w.state_hash());
        }
        Ok(w.state_hash())
    }
}

/// Why a run produced no hash.
#[derive(Debug)]
pub enum RunError {
    /// The core crate returned an error (printed with its `Debug` form).
    Core(smolpbd::Error),
    /// The scene or the scalar is not in this build (its feature is off).
    NotInBuild,
}

/// The name of a core error as its `Debug` form prints it (`CapacityFull`), for the `error`
/// lines, without `core::fmt`. `Error` is `#[non_exhaustive]`: a variant added to the core after
/// this list prints as `Error`, until its arm is added here.
#[must_use]
pub fn error_name(e: smolpbd::Error) -> &'static str {
    use smolpbd::Error as E;
    match e {
        E::NonFinite => "NonFinite",
        E::InvalidMass => "InvalidMass",
        E::InvalidSize => "InvalidSize",
        E::InvalidStiffness => "InvalidStiffness",
        E::StaleHandle => "StaleHandle",
        E::InvalidHandle => "InvalidHandle",
        E::CapacityFull => "CapacityFull",
        E::DegenerateRestShape => "DegenerateRestShape",
        E::DuplicateParticle => "DuplicateParticle",
        E::InvalidConfig => "InvalidConfig",
        E::WrongKind => "WrongKind",
        _ => "Error",
    }
}

/// Prints the first line, `target <name>`; `info` lines may follow, then [`run_all`].
pub fn begin(target: &dyn Target, out: &mut dyn Out) {
    outln!(out, "target ", target.name());
}

/// Runs every scene of this build with every scalar of this build ([`scene_in_build`],
/// [`scalar_in_build`]), printing the lines above to `out` (after [`begin`]). Returns the number
/// of mismatches (a golden that differs, or a run that errored).
pub fn run_all(target: &mut dyn Target, out: &mut dyn Out) -> u32 {
    out!(out, "info build scenes");
    for &scene in Scene::ALL.iter().filter(|&&s| scene_in_build(s)) {
        out!(out, " ", scene.name());
    }
    out!(out, " scalars");
    for &scalar in ALL_SCALARS.iter().filter(|&&k| scalar_in_build(k)) {
        out!(out, " ", scalar_name(scalar));
    }
    outln!(out);
    let mut bad = 0u32;
    for &scene in Scene::ALL {
        for &scalar in ALL_SCALARS {
            if scene_in_build(scene) && scalar_in_build(scalar) {
                bad += run_one(target, out, scene, scalar);
            }
        }
    }
    if cfg!(feature = "all-scenes") {
        for &scalar in ALL_SCALARS.iter().filter(|&&k| scalar_in_build(k)) {
            bad += run_ops(target, out, scalar);
        }
    }
    outln!(out, "done ", bad);
    bad
}

/// Frames of the random-operation program on a target with a clock (bare metal, emulated by
/// qemu-system, ~30 M instructions a second): its first 10, within the spirit of the `ci-prefix`
/// budget (hosted targets run all of `smolpbd::scenes::ops::FRAMES`).
pub const OPS_BARE_FRAMES: u32 = 10;

/// The seeded random-operation program (`smolpbd::scenes::ops`, seed `ops::SEED`) in `scalar`,
/// printed like a scene named `ops`: a `hash` line every 60 frames and a `result` line (verdict
/// `nogolden`, or `prefix` when cut to [`OPS_BARE_FRAMES`]; it has no golden, the matrix compares
/// it with x86_64), then `info ops <scalar> accepted A rejected R snapshots S`. Returns 1 if it
/// failed (an error or a snapshot that did not restore to the same hash).
pub fn run_ops(target: &mut dyn Target, out: &mut dyn Out, scalar: ScalarKind) -> u32 {
    use smolpbd::scenes::ops::{self, OpsFailure};
    let kn = scalar_name(scalar);
    let mask = target.tick_mask();
    let before = target.ticks();
    let frames = if before.is_some() { OPS_BARE_FRAMES.min(ops::FRAMES) } else { ops::FRAMES };
    let mut on_frame = |frame: u32, hash: u64| {
        if prints_hash(frame, frames) {
            outln!(out, "hash ops ", kn, " ", frame, " ", Hex(hash, 16));
        }
    };
    let r = match scalar {
        #[cfg(feature = "scalar-f32")]
        ScalarKind::F32 => Some(ops::run::<f32>(ops::SEED, frames, &mut on_frame)),
        #[cfg(feature = "scalar-q16")]
        ScalarKind::Q16_16 => Some(ops::run::<smolpbd::Q16>(ops::SEED, frames, &mut on_frame)),
        #[cfg(feature = "scalar-q32")]
        ScalarKind::Q32_32 => Some(ops::run::<smolpbd::Q32>(ops::SEED, frames, &mut on_frame)),
        #[allow(unreachable_patterns)]
        _ => None,
    };
    match r {
        None => {
            outln!(out, "skip ops ", kn, " not in this build (features)");
            0
        }
        Some(Ok(sum)) => {
            if let (Some(b), Some(a)) = (before, target.ticks()) {
                let insns = u64::from(a.wrapping_sub(b) & mask) * u64::from(target.insns_per_tick());
                outln!(out, "info ops_", kn, "_instructions ", insns, " for ", frames, " frames");
            }
            let verdict = if frames < ops::FRAMES { "prefix " } else { "nogolden " };
            outln!(out, "result ops ", kn, " ", verdict, frames, " ", Hex(sum.hash, 16), " -");
            outln!(
                out,
                "info ops_",
                kn,
                " accepted ",
                sum.accepted,
                " rejected ",
                sum.rejected,
                " snapshots ",
                sum.snapshots
            );
            0
        }
        Some(Err(OpsFailure::Core(e))) => {
            outln!(out, "error ops ", kn, " ", error_name(e));
            1
        }
        Some(Err(OpsFailure::SnapshotRoundTrip { frame })) => {
            outln!(out, "error ops ", kn, " snapshot_roundtrip_at_frame_", frame);
            1
        }
    }
}

/// The `<scene> <scalar>` of a line, printed as one field (one call instead of three at each
/// of the runner's lines: flash).
struct Key<'a>(&'a str, &'a str);

impl Field for Key<'_> {
    #[inline(never)]
    fn put_to(&self, out: &mut dyn Out) {
        out.put(self.0.as_bytes());
        out.put(b" ");
        out.put(self.1.as_bytes());
    }
}

/// Runs one (scene, scalar) pair; returns 1 if it is a mismatch or an error.
pub fn run_one(target: &mut dyn Target, out: &mut dyn Out, scene: Scene, scalar: ScalarKind) -> u32 {
    let key = Key(scene.name(), scalar_name(scalar));
    if !scalar_available(scalar) {
        outln!(out, "skip ", key, " scalar type not in smolpbd yet");
        return 0;
    }
    match target.fits(scene, scalar) {
        Fit::Run => {}
        Fit::Skip(why) => {
            outln!(out, "skip ", key, " ", why);
            return 0;
        }
        Fit::StackTooSmall { need, have } => {
            outln!(out, "skip ", key, " needs ", need, " bytes of stack, has ", have);
            return 0;
        }
    }
    let mut frames = frames_of(scene, scalar).min(target.frame_cap(scene, scalar).unwrap_or(u32::MAX));
    // A ci-prefix run cut to frame 1 is its measuring run: (result, frame-1 hash, stack).
    let mut one = None;
    if cfg!(feature = "ci-prefix") {
        // The instruction budget (budget_frames): frame 1 alone first, counted. A target with no
        // clock runs frame 1 only. If the budget allows frame 1 only, this run is the run (the
        // same bits as frame 1 of a second run, at half the cost of the costliest scenes).
        let mask = target.tick_mask();
        target.before_run();
        let before = target.ticks();
        let mut h1 = None;
        let r1 = run_scalar(scene, scalar, 1, &mut |_, h| h1 = Some(h));
        let cost = match (before, target.ticks()) {
            (Some(b), Some(a)) => Some(u64::from(a.wrapping_sub(b) & mask) * u64::from(target.insns_per_tick())),
            _ => None,
        };
        let n = cost.map_or(1, |c| budget_frames(frames, c));
        outln!(out, "budget ", key, " ", cost.unwrap_or(0), " ", CI_BUDGET, " ", n);
        frames = frames.min(n);
        if frames == 1 {
            one = Some((r1, h1, target.after_run()));
        }
    }
    let cut = frames < scene.frames();
    let (result, stack) = if let Some((r1, h1, stack)) = one {
        if let Some(h) = h1 {
            outln!(out, "hash ", key, " ", 1u32, " ", Hex(h, 16));
        }
        (r1, stack)
    } else {
        target.before_run();
        let mask = target.tick_mask();
        let (mut last, mut sum, mut max) = (target.ticks(), 0u64, 0u32);
        let result = {
            let mut on_frame = |frame: u32, hash: u64| {
                // The clock is read first, so the frame's ticks cover step + state_hash only.
                if let (Some(before), Some(now)) = (last, target.ticks()) {
                    let d = now.wrapping_sub(before) & mask;
                    if frame > 1 {
                        sum += u64::from(d);
                        max = max.max(d);
                    }
                }
                if prints_hash(frame, frames) {
                    outln!(out, "hash ", key, " ", frame, " ", Hex(hash, 16));
                }
                last = target.ticks();
            };
            run_scalar(scene, scalar, frames, &mut on_frame)
        };
        let stack = target.after_run();
        if last.is_some() && frames > 1 {
            outln!(out, "perf ", key, " ", frames, " ", sum, " ", max);
        }
        (result, stack)
    };
    if let Some(s) = stack {
        outln!(out, "stack ", key, " ", s.bytes);
    }
    let gold = golden(scene, scalar);
    match result {
        Err(RunError::Core(e)) => {
            outln!(out, "error ", key, " ", error_name(e));
            1
        }
        Err(RunError::NotInBuild) => {
            outln!(out, "skip ", key, " not in this build (features)");
            0
        }
        Ok(_) if stack.is_some_and(|s| s.overflowed) => {
            outln!(out, "error ", key, " stack overflow (guard word overwritten)");
            1
        }
        Ok(h) if cut => {
            outln!(out, "result ", key, " prefix ", frames, " ", Hex(h, 16), " -");
            0
        }
        Ok(h) => {
            let (verdict, bad) = match gold {
                Some(g) if g == h => ("ok", 0),
                Some(_) => ("mismatch", 1),
                None => ("nogolden", 0),
            };
            out!(out, "result ", key, " ", verdict, " ", frames, " ", Hex(h, 16), " ");
            match gold {
                Some(g) => outln!(out, Hex(g, 16)),
                None => outln!(out, "-"),
            }
            bad
        }
    }
}

/// An [`Out`] that collects one line and hands it to `flush` at each `\n` (or when its 160-byte
/// buffer is full), so a slow sink (a semihosting call, a UART) is hit once per line, not once
/// per field. The sinks take bytes, so a split line needs no UTF-8 boundary handling.
pub struct LineWriter<F: FnMut(&[u8])> {
    buf: [u8; 160],
    len: usize,
    flush: F,
}

impl<F: FnMut(&[u8])> LineWriter<F> {
    /// A writer that calls `flush` with each complete line (including its `\n`).
    pub const fn new(flush: F) -> Self {
        Self { buf: [0; 160], len: 0, flush }
    }

    fn emit(&mut self) {
        (self.flush)(self.buf.get(..self.len).unwrap_or(&[]));
        self.len = 0;
    }
}

impl<F: FnMut(&[u8])> Out for LineWriter<F> {
    fn put(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if self.len >= self.buf.len() {
                self.emit();
            }
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
            if b == b'\n' {
                self.emit();
            }
        }
    }
}

/// The `panic` line of the bare-metal panic handlers: `panic at <file>:<line>:<col>`. The
/// message is not printed: the panics left in the flash-budget build are the core's bounds checks,
/// whose message is formatted (`core::fmt`, see [`Out`]), and reading even a fixed message keeps
/// that formatting code linked (~950 bytes: the arguments' `usize` `Display` and its digit
/// table). The location names the source line.
pub fn put_panic(out: &mut dyn Out, info: &core::panic::PanicInfo<'_>) {
    out!(out, "panic");
    if let Some(l) = info.location() {
        out!(out, " at ", l.file(), ":", l.line(), ":", l.column());
    }
    outln!(out);
}

/// Stack painting for bare-metal targets: fill the unused stack with a pattern before a run,
/// find the deepest overwritten word after it.
pub mod stack {
    use super::StackUse;

    const PAINT: u32 = 0x5AFE_C0DE;

    /// The stack region `[bottom, top)` (word-aligned addresses; the stack grows down from `top`).
    #[derive(Clone, Copy)]
    pub struct Region {
        /// Lowest address the stack may reach (end of .bss/.uninit).
        pub bottom: usize,
        /// Initial stack pointer.
        pub top: usize,
    }

    impl Region {
        /// Bytes in the region.
        #[must_use]
        pub fn size(&self) -> usize {
            self.top - self.bottom
        }

        /// Paints `[bottom, sp - margin)` with the pattern.
        ///
        /// # Safety
        /// `bottom..top` must be this program's stack region, with nothing else living in it, and
        /// the caller's frames must lie above `current_sp - 256`.
        #[inline(never)]
        pub unsafe fn paint(&self, current_sp: usize) {
            let end = (current_sp.saturating_sub(256)) & !3;
            let mut p = self.bottom;
            while p < end {
                // SAFETY: below the live stack, inside the region (caller's contract).
                unsafe { core::ptr::write_volatile(p as *mut u32, PAINT) };
                p += 4;
            }
        }

        /// Finds the deepest word that is no longer the pattern.
        ///
        /// # Safety
        /// As for [`Region::paint`], which must have been called first.
        #[inline(never)]
        pub unsafe fn measure(&self) -> StackUse {
            let mut p = self.bottom;
            // SAFETY: reading inside the region (caller's contract).
            while p < self.top && unsafe { core::ptr::read_volatile(p as *const u32) } == PAINT {
                p += 4;
            }
            StackUse { bytes: (self.top - p) as u32, overflowed: p == self.bottom }
        }
    }
}

/// The `perturb-gravity` build: the chain with gravity one ulp stronger, stepped like
/// `scenes::run` does (the self-test's deliberately wrong build).
#[cfg(feature = "perturb-gravity")]
mod perturbed {
    use smolpbd::scenes::{self, Scene, SceneVisitor};
    use smolpbd::World;

    struct Perturb<'a> {
        frames: u32,
        on_frame: &'a mut dyn FnMut(u32, u64),
    }

    impl SceneVisitor<f32> for Perturb<'_> {
        type Output = smolpbd::Result<u64>;
        fn visit<
            const P: usize,
            const C: usize,
            const K: usize,
            const S: usize,
            const B: usize,
            const J: usize,
            const BK: usize,
        >(
            self,
            w: &mut World<f32, P, C, K, S, B, J, BK>,
        ) -> Self::Output {
            let mut config = *w.config();
            // -9.81 → the next f32 away from zero: one ulp more gravity.
            config.gravity.y = f32::from_bits(config.gravity.y.to_bits() + 1);
            w.set_config(config)?;
            let mut h = w.state_hash();
            for f in 1..=self.frames {
                w.step()?;
                h = w.state_hash();
                (self.on_frame)(f, h);
            }
            Ok(h)
        }
    }

    pub fn run(scene: Scene, frames: u32, on_frame: &mut dyn FnMut(u32, u64)) -> smolpbd::Result<u64> {
        scenes::visit::<f32, _>(scene, Perturb { frames, on_frame })?
    }
}

/// RAM of the world types on this target, from `size_of`: `size <what> <scalar> <bytes>` for the
/// fixed part of a world and per particle, constraint, contact and collider slot (the
/// difference of two capacities 64 apart, divided by 64, so padding does not count).
/// Compile-time constants: no code beyond the printing.
pub fn print_sizes(out: &mut dyn Out) {
    fn rows<R: smolpbd::Real>(out: &mut dyn Out, scalar: &str) {
        use core::mem::size_of;
        use smolpbd::World;
        let base = size_of::<World<R, 0, 0, 0, 0>>();
        let per = |n: usize| (n - base) / 64;
        let rows = [
            ("world_fixed", base),
            ("per_particle", per(size_of::<World<R, 64, 0, 0, 0>>())),
            ("per_constraint", per(size_of::<World<R, 0, 64, 0, 0>>())),
            ("per_contact", per(size_of::<World<R, 0, 0, 64, 0>>())),
            ("per_collider", per(size_of::<World<R, 0, 0, 0, 64>>())),
        ];
        for (what, bytes) in rows {
            outln!(out, "size ", what, " ", scalar, " ", bytes);
        }
    }
    #[cfg(feature = "scalar-f32")]
    rows::<f32>(out, "f32");
    #[cfg(feature = "scalar-q16")]
    rows::<smolpbd::Q16>(out, "q16_16");
    #[cfg(feature = "scalar-q32")]
    rows::<smolpbd::Q32>(out, "q32_32");
}

/// The whole world of each scene, f32: `size world_<scene> f32 <bytes> particles P constraints C
/// contacts K colliders S` (builds each scene once, on the stack: hosted targets only). Prints
/// nothing in a build without `scalar-f32` (the i586 column: f32 does not compile on x87).
pub fn print_world_sizes(out: &mut dyn Out) {
    #[cfg(feature = "scalar-f32")]
    world_sizes_f32(out);
    #[cfg(not(feature = "scalar-f32"))]
    let _ = out;
}

#[cfg(feature = "scalar-f32")]
fn world_sizes_f32(out: &mut dyn Out) {
    use core::mem::size_of;
    use smolpbd::scenes::{self, SceneVisitor};
    use smolpbd::World;
    struct SizeOf;
    impl SceneVisitor<f32> for SizeOf {
        type Output = (usize, [usize; 4]);
        fn visit<
            const P: usize,
            const C: usize,
            const K: usize,
            const S: usize,
            const B: usize,
            const J: usize,
            const BK: usize,
        >(
            self,
            _: &mut World<f32, P, C, K, S, B, J, BK>,
        ) -> Self::Output {
            (size_of::<World<f32, P, C, K, S, B, J, BK>>(), [P, C, K, S])
        }
    }
    for &scene in Scene::ALL {
        if let Ok((bytes, [p, c, k, s])) = scenes::visit::<f32, _>(scene, SizeOf) {
            outln!(
                out,
                "size world_",
                scene.name(),
                " f32 ",
                bytes,
                " particles ",
                p,
                " constraints ",
                c,
                " contacts ",
                k,
                " colliders ",
                s
            );
        }
    }
}

#[cfg(feature = "cortex-m")]
pub mod arm;
#[cfg(feature = "riscv-virt")]
pub mod riscv_virt;

/// The common bare-metal [`Target`]: a name and a painted stack region; skips a scene by the
/// [`STACK_NEED`] rule, and reports an overflow as an error after the run.
pub struct BareMetal {
    /// Name on the `target` line.
    pub name: &'static str,
    /// The stack region, painted before each run and measured after it.
    pub stack: stack::Region,
    /// Reads the current stack pointer.
    pub sp: fn() -> usize,
    /// Reads the free-running clock for the `perf` lines (see [`Target::ticks`]).
    pub ticks: Option<fn() -> u32>,
    /// Its counter mask.
    pub tick_mask: u32,
    /// Emulated instructions per tick of that clock.
    pub insns_per_tick: u32,
}

impl Target for BareMetal {
    fn name(&self) -> &'static str {
        self.name
    }
    fn fits(&mut self, scene: Scene, _scalar: ScalarKind) -> Fit {
        let have = self.stack.size() as u32;
        match stack_need(scene) {
            Some(need) if need.saturating_add(need / 4) > have => Fit::StackTooSmall { need, have },
            _ => Fit::Run,
        }
    }
    fn before_run(&mut self) {
        // SAFETY: `stack` is this program's stack region (built from the linker's symbols by the
        // arm / riscv_virt modules) and we are running on it, below `sp`.
        unsafe { self.stack.paint((self.sp)()) }
    }
    fn after_run(&mut self) -> Option<StackUse> {
        // SAFETY: as above; painted in before_run.
        Some(unsafe { self.stack.measure() })
    }
    fn ticks(&mut self) -> Option<u32> {
        self.ticks.map(|f| f())
    }
    fn tick_mask(&self) -> u32 {
        self.tick_mask
    }
    fn insns_per_tick(&self) -> u32 {
        self.insns_per_tick
    }
}

#[cfg(test)]
mod tests {
    use super::{budget_frames, error_name, CI_BUDGET};

    /// The `error` lines name a core error as its `Debug` form did before the firmware stopped
    /// using `core::fmt` (so a variant missing from `error_name` fails here, not silently).
    #[test]
    fn error_name_matches_debug() {
        extern crate std;
        use smolpbd::Error as E;
        let all = [
            E::NonFinite,
            E::InvalidMass,
            E::InvalidSize,
            E::InvalidStiffness,
            E::StaleHandle,
            E::InvalidHandle,
            E::CapacityFull,
            E::DegenerateRestShape,
            E::DuplicateParticle,
            E::InvalidConfig,
            E::WrongKind,
        ];
        for e in all {
            assert_eq!(error_name(e), std::format!("{e:?}"));
        }
    }

    /// (frames, frame-1 instructions, frames to run): the largest checkpoint (1, 10, 60k) or the
    /// whole run within CI_BUDGET at that cost; frame 1 always runs.
    #[test]
    fn budget_frames_takes_the_largest_checkpoint_within_the_budget() {
        let m = 1_000_000u64;
        let table: &[(u32, u64, u32)] = &[
            (300, 0, 300),                   // free: the whole run
            (300, CI_BUDGET / 300, 300),     // exactly the budget for all frames: whole run
            (300, CI_BUDGET / 300 + 1, 240), // one instruction more: the last checkpoint below
            (300, m / 10, 300),              // 30 M for all 300 frames
            (300, m, 10),                    // 60 M for 60 frames > 50 M: 10 frames
            (300, 5 * m, 10),                // exactly 50 M for 10 frames
            (300, 5 * m + 1, 1),
            (300, 400 * m, 1), // over the budget: frame 1 still runs
            (5, 20 * m, 1),    // a short scene: all 5 would cost 100 M
            (5, m, 5),
            (600, m / 2, 60), // 60 frames = 30 M, 120 = 60 M
        ];
        for &(frames, cost, want) in table {
            assert_eq!(budget_frames(frames, cost), want, "frames {frames}, frame-1 cost {cost}");
        }
    }
}
