//! smolpbd scene hashes on a Linux host, in the line format of `smolpbd_targets`. The matrix
//! runs it natively (x86_64, the reference column) and cross-built for aarch64 under
//! `qemu-aarch64`. Exit status 0 if every golden hash matched, 1 otherwise.
//!
//! `smolpbd-fw-host [TARGET_NAME] [--prefix N]` (default name: the build's architecture, e.g.
//! `x86_64`). `--prefix N` cuts every (scene, scalar) to its first `min(frames, N)` frames and
//! prints `result ... prefix` (the matrix's `--dev-prefix`: the debug build is ~14x slower).
//! `--prefix-scene NAME N` (repeatable) cuts only that scene, in every scalar (the matrix's
//! aarch64 column: the 465-box `pyramid_large` under qemu-user).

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
