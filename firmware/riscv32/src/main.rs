//! smolpbd scene hashes on RV32IMAC (riscv32imac-unknown-none-elf: no FPU, soft float), for QEMU
//! `virt` with `-bios none`. Prints the line format of `smolpbd_targets` on the UART; exit
//! status (sifive_test finisher) 0 if every golden hash matched, else the mismatch count.
#![no_std]
#![no_main]

use smolpbd_targets::{begin, outln, riscv_virt, run_all};

#[riscv_rt::entry]
fn main() -> ! {
    let mut out = riscv_virt::stdout();
    let mut target = riscv_virt::target("riscv32");
    begin(&target, &mut out);
    outln!(&mut out, "info float soft");
    outln!(&mut out, "info stack_bytes ", target.stack.size());
    smolpbd_targets::print_sizes(&mut out);
    let bad = run_all(&mut target, &mut out);
    riscv_virt::exit(bad)
}
