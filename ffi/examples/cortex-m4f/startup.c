/* Minimal start-up for the Cortex-M4F on mps2-an386: the vector table, a reset handler that copies
 * .data, zeroes .bss (where the world storage lives) and enables the FPU, and semihosting output.
 * Freestanding: no C library. */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;
int main(void);

static void fault_handler(void) {
    semihosting_write0("error - - fault (HardFault or other exception)\n");
    semihosting_exit(1);
}

void reset_handler(void) {
    for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
    for (uint32_t *dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
    /* CPACR: full access to CP10 and CP11 (the FPU), then barriers before the first FP instruction.
     * Nothing writes FPSCR: flush-to-zero stays off (main checks it). */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    semihosting_exit(main() == 0 ? 0 : 1);
}

/* The 16 system vectors (the board's interrupts are never enabled). */
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&__stack_top), reset_handler, fault_handler, fault_handler, fault_handler, fault_handler,
    fault_handler, 0, 0, 0, 0, fault_handler, fault_handler, 0, fault_handler, fault_handler,
};

/* ARM semihosting: BKPT 0xAB with the operation in r0 and its argument in r1. */
static uint32_t semihosting_call(uint32_t op, const void *arg) {
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Output goes to the host's stdout: SYS_OPEN of ":tt" for writing (mode 4) gives its handle (QEMU
 * sends SYS_WRITE0 to stderr instead), then SYS_WRITE. */
void semihosting_write0(const char *s) {
    static int32_t handle = -1;
    if (handle < 0) {
        const uint32_t open_args[3] = {(uint32_t)(uintptr_t)":tt", 4, 3};
        handle = (int32_t)semihosting_call(0x01, open_args);
    }
    uint32_t n = 0;
    while (s[n]) n++;
    const uint32_t write_args[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)s, n};
    semihosting_call(0x05, write_args);
}

void semihosting_exit(int status) {
    /* SYS_EXIT with ADP_Stopped_ApplicationExit (QEMU exits 0) or ADP_Stopped_RunTimeErrorUnknown (1) */
    semihosting_call(0x18, (const void *)(uintptr_t)(status == 0 ? 0x20026u : 0x20023u));
    for (;;) {}
}
