//! RISC-V glue for QEMU `virt` (`-bios none`): output on the NS16550A UART at 0x1000_0000,
//! exit status through the "sifive_test" finisher at 0x10_0000.

use crate::{outln, put_panic, stack, BareMetal, Hex, LineWriter};

const UART0: usize = 0x1000_0000;
/// Line status register offset; bit 5 = transmit holding register empty.
const UART_LSR: usize = 5;
const LSR_THRE: u8 = 1 << 5;
const SIFIVE_TEST: usize = 0x10_0000;
/// Finisher codes: pass, or fail with `(status << 16) | FAIL`.
const FINISHER_PASS: u32 = 0x5555;
const FINISHER_FAIL: u32 = 0x3333;

fn putc(b: u8) {
    // SAFETY: the virt machine's UART registers; nothing else in this program uses them.
    unsafe {
        while core::ptr::read_volatile((UART0 + UART_LSR) as *const u8) & LSR_THRE == 0 {}
        core::ptr::write_volatile(UART0 as *mut u8, b);
    }
}

/// Writes lines to the UART (QEMU's `-nographic` serial console, i.e. its stdout).
pub fn stdout() -> LineWriter<impl FnMut(&[u8])> {
    LineWriter::new(|line: &[u8]| line.iter().copied().for_each(putc))
}

/// Ends the QEMU run: exit status 0 if `mismatches == 0`, else the count (capped at 255).
pub fn exit(mismatches: u32) -> ! {
    let v = if mismatches == 0 { FINISHER_PASS } else { (mismatches.min(255) << 16) | FINISHER_FAIL };
    // SAFETY: the virt machine's test finisher; writing it stops the machine.
    unsafe { core::ptr::write_volatile(SIFIVE_TEST as *mut u32, v) };
    #[allow(clippy::empty_loop)]
    loop {}
}

fn sp() -> usize {
    let sp: usize;
    // SAFETY: reads the stack pointer register, nothing else.
    unsafe { core::arch::asm!("mv {}, sp", out(reg) sp) };
    sp
}

/// The bare-metal target over riscv-rt's stack region `[__estack, _stack_start)`.
#[must_use]
pub fn target(name: &'static str) -> BareMetal {
    extern "C" {
        static _stack_start: u32;
        static __estack: u32;
    }
    // Only the addresses of the linker symbols are taken, never their contents.
    let (top, bottom) = (&raw const _stack_start as usize, &raw const __estack as usize);
    BareMetal {
        name,
        stack: stack::Region { bottom, top },
        sp,
        ticks: Some(instret),
        tick_mask: u32::MAX,
        insns_per_tick: 1,
    }
}

/// The retired-instruction counter (low 32 bits of `minstret`). QEMU counts it exactly only
/// with `-icount` (otherwise it follows host time).
fn instret() -> u32 {
    let n: usize;
    // SAFETY: reads a machine-mode CSR, nothing else.
    unsafe { core::arch::asm!("csrr {}, minstret", out(reg) n) };
    n as u32
}

/// Prints the panic and exits with status 1.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    let mut out = stdout();
    put_panic(&mut out, info);
    outln!(&mut out, "done 1");
    exit(1)
}

/// riscv-rt's `abort`, which its default exception and interrupt handlers call: print the trap
/// cause and end the run with status 1 instead of looping until the matrix's timeout.
#[no_mangle]
pub extern "C" fn abort() -> ! {
    let (mcause, mepc): (usize, usize);
    // SAFETY: reads two machine-mode CSRs, nothing else.
    unsafe { core::arch::asm!("csrr {0}, mcause", "csrr {1}, mepc", out(reg) mcause, out(reg) mepc) };
    let mut out = stdout();
    outln!(&mut out, "error - - trap mcause=0x", Hex(mcause as u64, 1), " mepc=0x", Hex(mepc as u64, 8));
    outln!(&mut out, "done 1");
    exit(1)
}
