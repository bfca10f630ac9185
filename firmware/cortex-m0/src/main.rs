//! smolpbd scene hashes on a Cortex-M0 (thumbv6m-none-eabi: no FPU, soft float), run under QEMU
//! `mps2-an385` (see .cargo/config.toml for why not `microbit`). Prints the line format of
//! `smolpbd_targets` through semihosting; exit status 0 if every golden hash matched, 1 otherwise.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use smolpbd_targets::{arm, begin, outln, run_all};

#[entry]
fn main() -> ! {
    let mut out = arm::stdout();
    let mut target = arm::target("cortex-m0");
    begin(&target, &mut out);
    outln!(&mut out, "info float soft");
    outln!(&mut out, "info stack_bytes ", target.stack.size());
    smolpbd_targets::print_sizes(&mut out);
    let bad = run_all(&mut target, &mut out);
    arm::exit(bad)
}
