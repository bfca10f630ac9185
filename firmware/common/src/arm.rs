//! Cortex-M glue (QEMU `mps2-an385` / `mps2-an386`): output and exit status through semihosting.

use cortex_m_semihosting::{debug, hio};

use crate::{outln, put_panic, stack, BareMetal, Hex, LineWriter};

/// Writes lines to the host's stdout through semihosting (one SYS_WRITE per line).
pub fn stdout() -> LineWriter<impl FnMut(&[u8])> {
    let mut host = hio::hstdout().ok();
    LineWriter::new(move |line: &[u8]| {
        if let Some(h) = host.as_mut() {
            let _ = h.write_all(line);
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
    start_timer0();
    BareMetal {
        name,
        stack: stack::Region { bottom, top },
        sp: || cortex_m::register::msp::read() as usize,
        ticks: Some(timer0_up),
        tick_mask: u32::MAX,
        // The 25 MHz peripheral clock, 1 instruction per ns under -icount shift=0.
        insns_per_tick: 40,
    }
}

/// CMSDK APB timer 0 of the mps2 boards (AN385, AN386): a 32-bit down-counter on the 25 MHz
/// peripheral clock. Used rather than SysTick (24 bits: it wraps every 671 M instructions, which
/// one frame of the Q32.32 cloth on the Cortex-M0 exceeds) for the `perf` lines and the
/// `ci-prefix` budget; 32 bits wrap every 171 G instructions.
const TIMER0_CTRL: usize = 0x4000_0000;
const TIMER0_VALUE: usize = 0x4000_0004;
const TIMER0_RELOAD: usize = 0x4000_0008;

/// Starts timer 0 free-running from 0xFFFF_FFFF, no interrupt (CTRL: EN). Under
/// `qemu-system-arm -icount shift=N` it follows the instruction count like SysTick does.
fn start_timer0() {
    // SAFETY: the board's timer 0 registers; nothing else in this program uses the timer.
    unsafe {
        core::ptr::write_volatile(TIMER0_CTRL as *mut u32, 0);
        core::ptr::write_volatile(TIMER0_RELOAD as *mut u32, u32::MAX);
        core::ptr::write_volatile(TIMER0_VALUE as *mut u32, u32::MAX);
        core::ptr::write_volatile(TIMER0_CTRL as *mut u32, 1);
    }
}

/// Timer 0 as an up-counter (mod 2^32).
fn timer0_up() -> u32 {
    // SAFETY: reading the current value register has no side effect.
    u32::MAX - unsafe { core::ptr::read_volatile(TIMER0_VALUE as *const u32) }
}

#[allow(dead_code)] // SysTick, kept for boards without the CMSDK timer
const SYST_CSR: usize = 0xE000_E010;
#[allow(dead_code)]
const SYST_RVR: usize = 0xE000_E014;
#[allow(dead_code)]
const SYST_CVR: usize = 0xE000_E018;
/// SysTick is a 24-bit down-counter.
#[allow(dead_code)]
const SYST_MAX: u32 = 0x00FF_FFFF;

/// Starts SysTick free-running on the processor clock, no interrupt (CSR: ENABLE | CLKSOURCE).
/// Under `qemu-system-arm -icount shift=N` the clock follows the instruction count: the mps2
/// boards' 25 MHz clock makes one tick 40 ns, and each instruction takes 2^N ns of virtual time,
/// so instructions = ticks × 40 / 2^N (the matrix does that sum).
#[allow(dead_code)]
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
#[allow(dead_code)]
fn systick_up() -> u32 {
    // SAFETY: reading the current value register has no side effect.
    SYST_MAX - unsafe { core::ptr::read_volatile(SYST_CVR as *const u32) }
}

/// Prints the panic and exits with status 1.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    let mut out = stdout();
    put_panic(&mut out, info);
    outln!(&mut out, "done 1");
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
    let h = |v: u32| Hex(u64::from(v), 8);
    outln!(&mut out, "error - - HardFault cfsr=0x", h(cfsr), " mmfar=0x", h(mmfar), " bfar=0x", h(bfar));
    outln!(&mut out, "done 1");
    exit(1)
}
