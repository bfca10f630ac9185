//! smolpbd scene hashes on a Cortex-M4F with the hardware FPU (thumbv7em-none-eabihf),
//! for QEMU `mps2-an386`. Prints the line format of `smolpbd_targets` through semihosting and
//! exits with status 0 if every golden hash matched, 1 otherwise.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m_rt::entry;
use smolpbd_targets::{arm, begin, run_all};

/// FPSCR.FZ, flush-to-zero: must be off (the determinism contract forbids flushing subnormals).
const FPSCR_FZ: u32 = 1 << 24;

#[entry]
fn main() -> ! {
    let mut out = arm::stdout();
    let mut target = arm::target("cortex-m4f");
    begin(&target, &mut out);
    // cortex-m-rt's reset handler enables the FPU (CPACR) on hard-float targets; we only read.
    let fpscr = cortex_m::register::fpscr::read().bits();
    let _ = writeln!(out, "info fpscr 0x{fpscr:08x}");
    if fpscr & FPSCR_FZ != 0 {
        let _ = writeln!(out, "error - - FPSCR.FZ (flush-to-zero) is set");
        let _ = writeln!(out, "done 1");
        arm::exit(1);
    }
    let _ = writeln!(out, "info stack_bytes {}", target.stack.size());
    smolpbd_targets::print_sizes(&mut out);
    let bad = run_all(&mut target, &mut out);
    arm::exit(bad)
}
