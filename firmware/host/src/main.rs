//! smolpbd scene hashes on a Linux host, in the line format of `smolpbd_targets`. The matrix
//! runs it natively (x86_64, the reference column) and cross-built for aarch64 under
//! `qemu-aarch64`. Exit status 0 if every golden hash matched, 1 otherwise.
//!
//! `smolpbd-fw-host [TARGET_NAME] [--prefix N]` (default name: the build's architecture, e.g.
//! `x86_64`). `--prefix N` cuts every (scene, scalar) to its first `min(frames, N)` frames and
//! prints `result ... prefix` (the matrix's `--dev-prefix`: the debug build is ~14x slower).
//! `--prefix-scene NAME N` (repeatable) cuts only that scene, in every scalar (the matrix's
//! aarch64 column: the 465-box `pyramid_large` under qemu-user).
//!
//! `smolpbd-fw-host xsnap write SCENE SCALAR FRAMES FILE` builds the scene, steps it `FRAMES`
//! frames, writes its snapshot to `FILE`, steps 60 frames more and prints `xsnap <hash>` (the
//! state hash then). `smolpbd-fw-host xsnap read SCENE SCALAR FILE` builds the scene's world,
//! restores `FILE` into it, checks that it re-serialises to the same bytes, steps 60 frames and
//! prints `xsnap <hash>`. The matrix's cross-endian check writes on s390x and reads on x86_64,
//! and the reverse (scripts/target-matrix.sh).

use std::io::Write as _;

/// Name, optional frame cap and per-scene caps: no stack painting on a hosted OS (the OS has
/// guard pages).
struct Host(&'static str, Option<u32>, Vec<(String, u32)>);

impl smolpbd_targets::Target for Host {
    fn name(&self) -> &'static str {
        self.0
    }
    fn frame_cap(&mut self, scene: smolpbd_targets::Scene, _: smolpbd_targets::ScalarKind) -> Option<u32> {
        self.2.iter().find(|(name, _)| name == scene.name()).map(|&(_, n)| n).or(self.1)
    }
}

/// Parses a frame count >= 1 or exits with status 2.
fn frames_arg(flag: &str, arg: Option<&String>) -> u32 {
    match arg.and_then(|n| n.parse::<u32>().ok()).filter(|&n| n >= 1) {
        Some(n) => n,
        None => {
            eprintln!("smolpbd-fw-host: {flag} needs a frame count >= 1");
            std::process::exit(2);
        }
    }
}

/// The runner's output over locked stdout.
struct Stdout<'a>(std::io::StdoutLock<'a>);

impl smolpbd_targets::Out for Stdout<'_> {
    fn put(&mut self, bytes: &[u8]) {
        // A closed stdout (a pipe whose reader went away) loses the rest of the output; the
        // exit status still says whether the run passed.
        let _ = self.0.write_all(bytes);
    }
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("xsnap") {
        // The largest world (the cloth) lives on the stack of the visit.
        let code = std::thread::Builder::new()
            .stack_size(64 << 20)
            .spawn(move || xsnap::main(&args[1..]))
            .expect("spawn xsnap thread")
            .join()
            .expect("xsnap thread panicked");
        std::process::exit(code);
    }
    let mut cap = None;
    if let Some(i) = args.iter().position(|a| a == "--prefix") {
        cap = Some(frames_arg("--prefix", args.get(i + 1)));
        args.drain(i..i + 2);
    }
    let mut scene_caps = Vec::new();
    while let Some(i) = args.iter().position(|a| a == "--prefix-scene") {
        let Some(name) = args.get(i + 1).filter(|n| smolpbd_targets::Scene::from_name(n).is_some()) else {
            eprintln!("smolpbd-fw-host: --prefix-scene needs a scene name and a frame count");
            std::process::exit(2);
        };
        scene_caps.push((name.clone(), frames_arg("--prefix-scene", args.get(i + 2))));
        args.drain(i..(i + 3).min(args.len()));
    }
    let name: &'static str = match args.into_iter().next() {
        Some(n) => Box::leak(n.into_boxed_str()),
        None => std::env::consts::ARCH,
    };
    // The scene worlds live on the stack (the cloth world needs ~300 KiB); run on a thread
    // with a generous stack rather than rely on the main thread's limit.
    let bad = std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let mut target = Host(name, cap, scene_caps);
            let mut out = Stdout(std::io::stdout().lock());
            smolpbd_targets::begin(&target, &mut out);
            if let Some(n) = cap {
                smolpbd_targets::outln!(&mut out, "info prefix ", n, " frames per run (--prefix)");
            }
            for (scene, n) in &target.2 {
                smolpbd_targets::outln!(
                    &mut out,
                    "info prefix_scene ",
                    scene.as_str(),
                    " ",
                    *n,
                    " frames (--prefix-scene)"
                );
            }
            smolpbd_targets::print_sizes(&mut out);
            smolpbd_targets::print_world_sizes(&mut out);
            smolpbd_targets::run_all(&mut target, &mut out)
        })
        .expect("spawn runner thread")
        .join()
        .expect("runner thread panicked");
    std::process::exit(i32::from(bad != 0));
}

/// The cross-endian snapshot check (module docs).
mod xsnap {
    use smolpbd::scenes::{self, Scene, SceneVisitor};
    use smolpbd::{Real, World, Q16, Q32};

    /// Frames stepped after the snapshot (write) or the restore (read).
    const AFTER: u32 = 60;

    enum Job {
        Write { frames: u32, file: String },
        Read { file: String },
    }

    impl<R: Real> SceneVisitor<R> for Job {
        type Output = Result<u64, String>;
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
            w: &mut World<R, P, C, K, S, B, J, BK>,
        ) -> Self::Output {
            let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
            match self {
                Job::Write { frames, file } => {
                    for f in 1..=frames {
                        w.step().map_err(|e| format!("step {f}: {e}"))?;
                    }
                    let n = w.snapshot(&mut buf).map_err(|e| format!("snapshot: {e:?}"))?;
                    std::fs::write(&file, &buf[..n]).map_err(|e| format!("{file}: {e}"))?;
                }
                Job::Read { file } => {
                    let bytes = std::fs::read(&file).map_err(|e| format!("{file}: {e}"))?;
                    w.restore(&bytes).map_err(|e| format!("restore: {e:?}"))?;
                    let n = w.snapshot(&mut buf).map_err(|e| format!("snapshot: {e:?}"))?;
                    if buf[..n] != bytes[..] {
                        return Err("the restored world re-serialises to other bytes".into());
                    }
                }
            }
            for f in 1..=AFTER {
                w.step().map_err(|e| format!("step {f} after: {e}"))?;
            }
            Ok(w.state_hash())
        }
    }

    pub fn main(args: &[String]) -> i32 {
        let usage = "usage: xsnap write SCENE SCALAR FRAMES FILE | xsnap read SCENE SCALAR FILE";
        let (job, scene, scalar) = match args {
            [m, scene, scalar, frames, file] if m == "write" => match frames.parse() {
                Ok(frames) => (Job::Write { frames, file: file.clone() }, scene, scalar),
                Err(_) => {
                    eprintln!("{usage}");
                    return 2;
                }
            },
            [m, scene, scalar, file] if m == "read" => (Job::Read { file: file.clone() }, scene, scalar),
            _ => {
                eprintln!("{usage}");
                return 2;
            }
        };
        let Some(scene) = Scene::from_name(scene) else {
            eprintln!("xsnap: unknown scene {scene}");
            return 2;
        };
        let r = match scalar.as_str() {
            // (f32 does not compile on x87: smolpbd's Real::TARGET_CHECK)
            #[cfg(not(all(target_arch = "x86", not(target_feature = "sse2"))))]
            "f32" => scenes::visit::<f32, _>(scene, job),
            "q16_16" => scenes::visit::<Q16, _>(scene, job),
            "q32_32" => scenes::visit::<Q32, _>(scene, job),
            _ => {
                eprintln!("xsnap: scalar f32, q16_16 or q32_32");
                return 2;
            }
        };
        match r {
            Ok(Ok(h)) => {
                println!("xsnap {h:016x}");
                0
            }
            Ok(Err(e)) => {
                println!("xsnap error {e}");
                1
            }
            Err(e) => {
                println!("xsnap error building the scene: {e}");
                1
            }
        }
    }
}
