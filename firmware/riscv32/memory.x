/* QEMU virt with -bios none: the CPU jumps to DRAM at 0x8000_0000, where QEMU loads the ELF.
   virt's default RAM is 128 MiB; we claim 16 MiB: code and data at the bottom, the stack at
   the top of RAM growing down (riscv-rt's .stack region fills the rest). */
MEMORY
{
  RAM : ORIGIN = 0x80000000, LENGTH = 16M
}

REGION_ALIAS("REGION_TEXT", RAM);
REGION_ALIAS("REGION_RODATA", RAM);
REGION_ALIAS("REGION_DATA", RAM);
REGION_ALIAS("REGION_BSS", RAM);
REGION_ALIAS("REGION_HEAP", RAM);
REGION_ALIAS("REGION_STACK", RAM);
