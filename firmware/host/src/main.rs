//! smolpbd scene hashes on a Linux host, in the line format of `smolpbd_targets`. The matrix
//! runs it natively (x86_64, the reference column) and cross-built for aarch64 under
//! `qemu-aarch64`. Exit status 0 if every golden hash matched, 1 otherwise.
//!
//! `smolpbd-fw-host [TARGET_NAME] [--prefix N]` (default name: the build's architecture, e.g.
//! `x86_64`). `--prefix N` cuts every (scene, scalar) to its first `min(frames, N)` frames and
//! prints `result ... prefix` (the matrix's `--dev-prefix`: the debug build is ~14x slower).

use std::io::Write as _;

/// Name and optional frame cap: no stack painting on a hosted OS (the OS has guard pages).
struct Host(&'static str, Option<u32>);

impl smolpbd_targets::Target for Host {
    fn name(&self) -> &'static str {
        self.0
    }
    fn frame_cap(&mut self, _: smolpbd_targets::Scene, _: smolpbd_targets::ScalarKind) -> Option<u32> {
        self.1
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
        let n = args.get(i + 1).and_then(|n| n.parse::<u32>().ok());
        let Some(n) = n.filter(|&n| n >= 1) else {
            eprintln!("smolpbd-fw-host: --prefix needs a frame count >= 1");
            std::process::exit(2);
        };
        cap = Some(n);
        args.drain(i..i + 2);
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
            let mut target = Host(name, cap);
            let mut out = Stdout(std::io::stdout().lock());
            smolpbd_targets::begin(&target, &mut out);
            if let Some(n) = cap {
                smolpbd_targets::outln!(&mut out, "info prefix ", n, " frames per run (--prefix)");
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
