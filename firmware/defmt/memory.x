/* QEMU mps2-an386 (AN386, Cortex-M4): ZBT SSRAM1 4 MiB at 0x0 holds code (QEMU loads the ELF
   there), ZBT SSRAM2&3 4 MiB at 0x2000_0000 holds data, bss and the stack (cortex-m-rt puts the
   stack at the top of RAM, growing down towards the end of .bss/.uninit). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
