//! smolpbd host harness: runs the canonical scenes, checks their golden
//! hashes and that a rerun is bit-identical, and draws a PNG strip of each.
//!
//! `cargo run --release` (no arguments) runs every scene and exits non-zero
//! on any golden or rerun mismatch; see `--help` for the subcommands.
//!
//! The harness is a library with a one-line binary (`src/main.rs`): its unit
//! tests live in `tests/units.rs`, so `cargo test` compiles the scene code
//! (every scene in every scalar) once per profile instead of twice.

pub mod camera;
pub mod render;
pub mod replay;
pub mod scalar;
pub mod soak;

use camera::Camera;
use clap::{Parser, Subcommand};
use render::Snapshot;
use scalar::ScalarArg;
use smolpbd::scenes::{self, Scene, SceneView};
use smolpbd::{Real, ScalarKind};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Stack for the worker thread that runs the scenes: `scenes::run` builds
/// each world on the stack, and the cloth world is ~0.5 MiB (up to 2 MiB of
/// stack in a debug build); 64 MiB leaves ample room for larger capacities.
const STACK: usize = 64 << 20;

#[derive(Parser, Debug)]
#[command(name = "smolpbd-harness", about = "Runs smolpbd's canonical scenes: hashes, goldens, pictures")]
struct Cli {
    /// Scalar the scenes run on.
    #[arg(long, value_enum, default_value = "f32", global = true)]
    scalar: ScalarArg,
    /// Where the default run writes its PNGs (default: harness/out).
    #[arg(long, global = true)]
    out_dir: Option<PathBuf>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Every scene: table of hashes, golden and rerun checks, one PNG each (the default).
    Check,
    /// Run one scene for N frames and report.
    Run {
        /// Scene name (chain, cloth, pour, soft_block, cradle).
        scene: String,
        /// Frames to run (default: the scene's canonical count).
        #[arg(long)]
        frames: Option<u32>,
    },
    /// Print the state hash of every frame (or every K frames).
    Hashes {
        /// Scene name; all scenes if omitted.
        scene: Option<String>,
        /// Print every K-th frame (and always the last).
        #[arg(long, default_value_t = 1)]
        every: u32,
        /// Frames to run (default: each scene's canonical count).
        #[arg(long)]
        frames: Option<u32>,
    },
    /// Draw a strip of frames of one scene into a PNG.
    Render {
        /// Scene name.
        scene: String,
        /// Frames to run (default: the scene's canonical count).
        #[arg(long)]
        frames: Option<u32>,
        /// Output PNG file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Print the golden table (Rust source) for pasting into src/scenes/mod.rs.
    Goldens,
    /// Print the size of each scene's world (the stack `scenes::run` needs).
    Sizes,
    /// Record a scripted input stream with per-frame hashes and keyframe
    /// snapshots: `record SCENE [--frames N] [--scalar f32|q16|q32] --out FILE`.
    Record {
        /// Arguments, as above (parsed by harness/src/replay.rs).
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Replay a recording and report the first divergent frame:
    /// `replay FILE [--perturb FRAME]`.
    Replay {
        /// Arguments, as above (parsed by harness/src/replay.rs).
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Snapshot round trip of every scene and scalar at the release length:
    /// `roundtrip [--steps N] [--scalar f32|q16|q32] [--scene NAME]`.
    Roundtrip {
        /// Arguments, as above (parsed by harness/src/replay.rs).
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Step every scene for many frames checking energy, finiteness and
    /// bounds: `soak [--frames N] [--scalar f32|q16|q32] [--scene NAME] [--no-progress]`.
    Soak {
        /// Arguments, as above (parsed by harness/src/soak.rs).
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
}

/// What one run of a scene produced.
struct Outcome {
    particles: usize,
    constraints: usize,
    bodies: usize,
    joints: usize,
    frames: u32,
    /// Wall time of the steps (and per-frame scene input), excluding the
    /// harness's own per-frame work.
    step_time: Duration,
    hashes: Vec<u64>,
    final_hash: u64,
    contacts_found: u64,
    contacts_dropped: u64,
    degenerate: u64,
    snapshots: Vec<Snapshot>,
}

fn run_scene<R: Real>(scene: Scene, frames: u32, capture: &[u32]) -> Result<Outcome, String> {
    let mut o = Outcome {
        particles: 0,
        bodies: 0,
        joints: 0,
        constraints: 0,
        frames,
        step_time: Duration::ZERO,
        hashes: Vec::with_capacity(frames as usize),
        final_hash: 0,
        contacts_found: 0,
        contacts_dropped: 0,
        degenerate: 0,
        snapshots: Vec::new(),
    };
    let mut last_end = Instant::now();
    let final_hash = scenes::run_view::<R>(scene, frames, &mut |f, w: &dyn SceneView<R>| {
        if f > 0 {
            o.step_time += last_end.elapsed();
            let st = w.last_stats();
            o.contacts_found += u64::from(st.contacts_found);
            o.contacts_dropped += u64::from(st.contacts_dropped);
            o.degenerate += u64::from(st.degenerate_skipped);
            o.hashes.push(w.state_hash());
        }
        o.particles = w.particle_count();
        o.constraints = w.constraint_count();
        o.bodies = w.body_count();
        o.joints = w.joint_count();
        if capture.contains(&f) {
            o.snapshots.push(Snapshot::capture(w));
        }
        last_end = Instant::now();
    })
    .map_err(|e| format!("scene {} failed: {e}", scene.name()))?;
    o.final_hash = final_hash;
    Ok(o)
}

fn scene_arg(name: &str) -> Result<Scene, String> {
    Scene::from_name(name).ok_or_else(|| {
        let names: Vec<_> = Scene::ALL.iter().map(|s| s.name()).collect();
        format!("unknown scene {name:?}; scenes: {}", names.join(", "))
    })
}

fn default_out_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("out")
}

fn mark(ok: bool) -> &'static str {
    if ok {
        "✓"
    } else {
        "✗"
    }
}

/// The default run: every scene, twice, with golden and rerun checks.
fn check<R: Real>(scalar: ScalarArg, out_dir: &Path) -> Result<bool, String> {
    println!("smolpbd harness: every scene on {} ({} build)", scalar.label(), build_profile());
    println!();
    println!(
        "{:<13} {:>9} {:>11} {:>6} {:>6} {:>6} {:>9}  {:<18} {:>6} {:>6} {:>7}",
        "scene",
        "particles",
        "constraints",
        "bodies",
        "joints",
        "frames",
        "ms/frame",
        "final hash",
        "golden",
        "rerun",
        "dropped"
    );
    let mut all_ok = true;
    let mut notes = Vec::new();
    let mut pngs = Vec::new();
    for &scene in Scene::ALL {
        let frames = scene.frames();
        let capture = render::strip_frames(frames);
        let first = run_scene::<R>(scene, frames, &capture)?;
        let second = run_scene::<R>(scene, frames, &[])?;
        let golden = scenes::golden(scene, R::KIND);
        let golden_ok = golden == Some(first.final_hash);
        let rerun_ok = first.hashes == second.hashes && first.final_hash == second.final_hash;
        let ms = first.step_time.as_secs_f64() * 1e3 / f64::from(frames.max(1));
        println!(
            "{:<13} {:>9} {:>11} {:>6} {:>6} {:>6} {:>9.3}  {:#018x} {:>6} {:>6} {:>7}",
            scene.name(),
            first.particles,
            first.constraints,
            first.bodies,
            first.joints,
            first.frames,
            ms,
            first.final_hash,
            mark(golden_ok),
            mark(rerun_ok),
            first.contacts_dropped,
        );
        match golden {
            None => notes.push(format!("{}: no golden recorded", scene.name())),
            Some(g) if !golden_ok => notes.push(format!(
                "{}: golden mismatch: expected {g:#018x}, got {:#018x}",
                scene.name(),
                first.final_hash
            )),
            Some(_) => {}
        }
        if !rerun_ok {
            let at = first.hashes.iter().zip(&second.hashes).position(|(a, b)| a != b);
            notes.push(format!("{}: rerun differs (first at frame {:?})", scene.name(), at.map(|i| i + 1)));
        }
        if first.contacts_dropped > 0 {
            notes.push(format!(
                "{}: {} contacts dropped for capacity (raise the scene's CONTACTS)",
                scene.name(),
                first.contacts_dropped
            ));
        }
        all_ok &= golden_ok && rerun_ok;
        let png = out_dir.join(format!("{}.png", scene.name()));
        render::write_strip(&first.snapshots, &Camera::for_scene(scene), &png)?;
        pngs.push((png, capture));
    }
    println!();
    for n in &notes {
        println!("note: {n}");
    }
    for (png, frames) in &pngs {
        println!("wrote {} (frames {:?})", png.display(), frames);
    }
    println!();
    println!("{}", if all_ok { "all scenes match" } else { "MISMATCH: see the ✗ above" });
    Ok(all_ok)
}

fn run_one<R: Real>(scene: Scene, frames: u32) -> Result<bool, String> {
    let o = run_scene::<R>(scene, frames, &[])?;
    let ms = o.step_time.as_secs_f64() * 1e3 / f64::from(frames.max(1));
    println!("scene        {}", scene.name());
    println!("scalar       {:?}", R::KIND);
    println!("particles    {}", o.particles);
    println!("constraints  {}", o.constraints);
    println!("frames       {frames}");
    println!("ms/frame     {ms:.3}");
    println!("final hash   {:#018x}", o.final_hash);
    println!("contacts     {} found, {} dropped (sum over steps)", o.contacts_found, o.contacts_dropped);
    println!("degenerate   {} corrections skipped", o.degenerate);
    if frames == scene.frames() {
        match scenes::golden(scene, R::KIND) {
            Some(g) if g == o.final_hash => println!("golden       ✓"),
            Some(g) => {
                println!("golden       ✗ expected {g:#018x}");
                return Ok(false);
            }
            None => println!("golden       ✗ no golden recorded"),
        }
    } else {
        println!("golden       (only checked at the canonical {} frames)", scene.frames());
    }
    Ok(true)
}

fn hashes<R: Real>(scene: Option<Scene>, every: u32, frames: Option<u32>) -> Result<bool, String> {
    let every = every.max(1);
    let list: Vec<Scene> = scene.map_or_else(|| Scene::ALL.to_vec(), |s| vec![s]);
    for s in list {
        let n = frames.unwrap_or(s.frames());
        scenes::run::<R>(s, n, &mut |f, h| {
            if f % every == 0 || f == n {
                println!("{} {f} {h:#018x}", s.name());
            }
        })
        .map_err(|e| format!("scene {} failed: {e}", s.name()))?;
    }
    Ok(true)
}

fn render_one<R: Real>(scene: Scene, frames: u32, out: &Path) -> Result<bool, String> {
    let capture = render::strip_frames(frames);
    let o = run_scene::<R>(scene, frames, &capture)?;
    render::write_strip(&o.snapshots, &Camera::for_scene(scene), out)?;
    println!("wrote {} (frames {:?}, final hash {:#018x})", out.display(), capture, o.final_hash);
    Ok(true)
}

fn goldens<R: Real>() -> Result<bool, String> {
    let label = match R::KIND {
        ScalarKind::F32 => "f32",
        ScalarKind::Q16_16 => "q16",
        _ => "q32",
    };
    println!("    // Recorded with `cargo run --release -- goldens --scalar {label}`.");
    println!("    match (scene, scalar) {{");
    for &s in Scene::ALL {
        let h =
            scenes::run::<R>(s, s.frames(), &mut |_, _| {}).map_err(|e| format!("scene {} failed: {e}", s.name()))?;
        println!("        (Scene::{s:?}, ScalarKind::{:?}) => Some({h:#018x}),", R::KIND);
    }
    println!("        _ => None,");
    println!("    }}");
    Ok(true)
}

fn sizes() -> Result<bool, String> {
    use core::mem::size_of;
    use smolpbd::scenes::{ChainWorld, ClothWorld, CradleWorld, PourWorld, SoftBlockWorld};
    println!("stack size of each scene's world (f32):");
    println!("chain       {:>8} bytes", size_of::<ChainWorld<f32>>());
    println!("cloth       {:>8} bytes", size_of::<ClothWorld<f32>>());
    println!("pour        {:>8} bytes", size_of::<PourWorld<f32>>());
    println!("soft_block  {:>8} bytes", size_of::<SoftBlockWorld<f32>>());
    println!("cradle      {:>8} bytes", size_of::<CradleWorld<f32>>());
    Ok(true)
}

fn build_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    }
}

fn dispatch(cli: Cli) -> Result<bool, String> {
    let out_dir = cli.out_dir.clone().unwrap_or_else(default_out_dir);
    let s = cli.scalar;
    match cli.command.unwrap_or(Command::Check) {
        Command::Check => with_scalar!(s, check(s, &out_dir)),
        Command::Run { scene, frames } => {
            let sc = scene_arg(&scene)?;
            with_scalar!(s, run_one(sc, frames.unwrap_or(sc.frames())))
        }
        Command::Hashes { scene, every, frames } => {
            let sc = scene.as_deref().map(scene_arg).transpose()?;
            with_scalar!(s, hashes(sc, every, frames))
        }
        Command::Render { scene, frames, out } => {
            let sc = scene_arg(&scene)?;
            with_scalar!(s, render_one(sc, frames.unwrap_or(sc.frames()), &out))
        }
        Command::Goldens => with_scalar!(s, goldens()),
        Command::Sizes => sizes(),
        // Normally intercepted in `main` before clap parses; kept here so
        // `--help` lists them.
        Command::Record { args } => replay_cmd("record", args),
        Command::Replay { args } => replay_cmd("replay", args),
        Command::Roundtrip { args } => replay_cmd("roundtrip", args),
        Command::Soak { args } => {
            let mut argv = vec![String::from("smolpbd-harness"), String::from("soak")];
            argv.extend(args);
            Ok(soak::dispatch(&argv) == Some(0))
        }
    }
}

fn replay_cmd(cmd: &str, args: Vec<String>) -> Result<bool, String> {
    let mut argv = vec![String::from("smolpbd-harness"), cmd.to_string()];
    argv.extend(args);
    Ok(replay::dispatch(&argv) == Some(0))
}

/// The harness's entry point (the binary's `main`).
pub fn main() -> ExitCode {
    // `record` and `replay` parse their own arguments (harness/src/replay.rs).
    let args: Vec<String> = std::env::args().collect();
    if let Some(code) = replay::dispatch(&args) {
        return ExitCode::from(u8::try_from(code).unwrap_or(2));
    }
    if let Some(code) = soak::dispatch(&args) {
        return ExitCode::from(u8::try_from(code).unwrap_or(2));
    }
    let cli = Cli::parse();
    let worker = std::thread::Builder::new().name("scenes".into()).stack_size(STACK).spawn(move || dispatch(cli));
    let result = match worker {
        Ok(handle) => handle.join().unwrap_or_else(|_| Err("the scene thread panicked".into())),
        Err(e) => Err(format!("cannot start the scene thread: {e}")),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
