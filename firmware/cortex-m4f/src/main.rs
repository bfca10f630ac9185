//! smolpbd scene hashes on a Cortex-M4F with the hardware FPU (thumbv7em-none-eabihf),
//! for QEMU `mps2-an386`. Prints the line format of `smolpbd_targets` through semihosting and
//! exits with status 0 if every golden hash matched, 1 otherwise.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use smolpbd_targets::{arm, begin, outln, run_all, Hex};

/// FPSCR.FZ, flush-to-zero: must be off (the determinism contract forbids flushing subnormals).
const FPSCR_FZ: u32 = 1 << 24;

/// The external interrupt vectors of the mps2-an386 (QEMU gives its Cortex-M4 32 IRQ lines),
/// all to cortex-m-rt's `DefaultHandler`: this firmware enables no interrupt. (Without a device
/// crate cortex-m-rt would emit the architectural maximum, 240 vectors, 960 bytes of flash; a
/// firmware for another board takes its vectors from the board's device crate instead.)
#[link_section = ".vector_table.interrupts"]
#[no_mangle]
pub static __INTERRUPTS: [unsafe extern "C" fn(); 32] = [{
    extern "C" {
        fn DefaultHandler();
    }
    DefaultHandler
}; 32];

#[entry]
fn main() -> ! {
    let mut out = arm::stdout();
    let mut target = arm::target("cortex-m4f");
    begin(&target, &mut out);
    // cortex-m-rt's reset handler enables the FPU (CPACR) on hard-float targets; we only read.
    let fpscr = cortex_m::register::fpscr::read().bits();
    outln!(&mut out, "info fpscr 0x", Hex(u64::from(fpscr), 8));
    if fpscr & FPSCR_FZ != 0 {
        outln!(&mut out, "error - - FPSCR.FZ (flush-to-zero) is set");
        outln!(&mut out, "done 1");
        arm::exit(1);
    }
    outln!(&mut out, "info stack_bytes ", target.stack.size());
    smolpbd_targets::print_sizes(&mut out);
    let bad = run_all(&mut target, &mut out);
    arm::exit(bad)
}
