//! smolpbd scene hashes on a Linux host, in the line format of `smolpbd_targets`. The matrix
//! runs it natively (x86_64, the reference column) and cross-built for aarch64 under
//! `qemu-aarch64`. Exit status 0 if every golden hash matched, 1 otherwise.
//!
//! `smolpbd-fw-host [TARGET_NAME]` (default: the build's architecture, e.g. `x86_64`).

use std::io::Write as _;

/// Name-only target: no stack painting on a hosted OS (the OS has guard pages).
struct Host(&'static str);

impl smolpbd_targets::Target for Host {
    fn name(&self) -> &'static str {
        self.0
    }
}

/// `fmt::Write` over locked stdout.
struct Stdout<'a>(std::io::StdoutLock<'a>);

impl core::fmt::Write for Stdout<'_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        self.0.write_all(s.as_bytes()).map_err(|_| core::fmt::Error)
    }
}

fn main() {
    let name: &'static str = match std::env::args().nth(1) {
        Some(n) => Box::leak(n.into_boxed_str()),
        None => std::env::consts::ARCH,
    };
    // The scene worlds live on the stack (the cloth world needs ~300 KiB); run on a thread
    // with a generous stack rather than rely on the main thread's limit.
    let bad = std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let mut target = Host(name);
            let mut out = Stdout(std::io::stdout().lock());
            smolpbd_targets::begin(&target, &mut out);
            smolpbd_targets::print_sizes(&mut out);
            smolpbd_targets::print_world_sizes(&mut out);
            smolpbd_targets::run_all(&mut target, &mut out)
        })
        .expect("spawn runner thread")
        .join()
        .expect("runner thread panicked");
    std::process::exit(i32::from(bad != 0));
}
