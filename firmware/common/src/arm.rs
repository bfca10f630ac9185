//! Cortex-M glue (QEMU `mps2-an385` / `mps2-an386`): output and exit status through semihosting.

use core::fmt::Write;
use cortex_m_semihosting::{debug, hio};

use crate::{stack, BareMetal, LineWriter};

/// Writes lines to the host's stdout through semihosting (one SYS_WRITE per line).
pub fn stdout() -> LineWriter<impl FnMut(&str)> {
    let mut host = hio::hstdout().ok();
    LineWriter::new(move |line: &str| {
        if let Some(h) = host.as_mut() {
            let _ = h.write_all(line.as_bytes());
        }
    })
}

/// Ends the QEMU run: exit status 0 if `mismatches == 0`, else 1.
pub fn exit(mismatches: u32) -> ! {
    debug::exit(if mismatches == 0 { debug::EXIT_SUCCESS } else { debug::EXIT_FAILURE });
    #[allow(clippy::empty_loop)]
    loop {}
}

/// The bare-metal target over cortex-m-rt's stack region `[_stack_end, _stack_start)`.
#[must_use]
pub fn target(name: &'static str) -> BareMetal {
    extern "C" {
        static _stack_start: u32;
        static _stack_end: u32;
    }
    // Only the addresses of the linker symbols are taken, never their contents.
    let (top, bottom) = (&raw const _stack_start as usize, &raw const _stack_end as usize);
    start_systick();
    BareMetal {
        name,
        stack: stack::Region { bottom, top },
        sp: || cortex_m::register::msp::read() as usize,
        ticks: Some(systick_up),
        tick_mask: SYST_MAX,
        // SysTick on the 25 MHz processor clock, 1 instruction per ns under -icount shift=0.
        insns_per_tick: 40,
    }
}

const SYST_CSR: usize = 0xE000_E010;
const SYST_RVR: usize = 0xE000_E014;
const SYST_CVR: usize = 0xE000_E018;
/// SysTick is a 24-bit down-counter.
const SYST_MAX: u32 = 0x00FF_FFFF;

/// Starts SysTick free-running on the processor clock, no interrupt (CSR: ENABLE | CLKSOURCE).
/// Under `qemu-system-arm -icount shift=N` the clock follows the instruction count: the mps2
/// boards' 25 MHz clock makes one tick 40 ns, and each instruction takes 2^N ns of virtual time,
/// so instructions = ticks × 40 / 2^N (the matrix does that sum).
fn start_systick() {
    // SAFETY: the architectural SysTick registers; nothing else in this program uses SysTick.
    unsafe {
        core::ptr::write_volatile(SYST_CSR as *mut u32, 0);
        core::ptr::write_volatile(SYST_RVR as *mut u32, SYST_MAX);
        core::ptr::write_volatile(SYST_CVR as *mut u32, 0);
        core::ptr::write_volatile(SYST_CSR as *mut u32, 0b101);
    }
}

/// SysTick as an up-counter (mod 2^24).
fn systick_up() -> u32 {
    // SAFETY: reading the current value register has no side effect.
    SYST_MAX - unsafe { core::ptr::read_volatile(SYST_CVR as *const u32) }
}

/// Prints the panic and exits with status 1.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    let mut out = stdout();
    let _ = writeln!(out, "panic {info}");
    let _ = writeln!(out, "done 1");
    exit(1)
}

/// A HardFault (a bad access, or a stack that ran off the bottom of RAM) ends the run with
/// status 1 instead of cortex-m-rt's default endless loop, so the matrix does not wait for its
/// timeout. Prints the configurable fault status (CFSR) and the fault addresses (MMFAR, BFAR).
/// (An overflow that leaves no room for the exception frame locks the core up; QEMU then stops
/// by itself with "Lockup".)
#[no_mangle]
pub extern "C" fn HardFault() -> ! {
    const CFSR: usize = 0xE000_ED28;
    const MMFAR: usize = 0xE000_ED34;
    const BFAR: usize = 0xE000_ED38;
    // SAFETY: System Control Block registers, always readable in privileged mode.
    let [cfsr, mmfar, bfar] = [CFSR, MMFAR, BFAR].map(|a| unsafe { core::ptr::read_volatile(a as *const u32) });
    let mut out = stdout();
    let _ = writeln!(out, "error - - HardFault cfsr=0x{cfsr:08x} mmfar=0x{mmfar:08x} bfar=0x{bfar:08x}");
    let _ = writeln!(out, "done 1");
    exit(1)
}
