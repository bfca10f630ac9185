/* The chain scene through the C ABI on a Cortex-M4F (mps2-an386 under qemu-system-arm, semihosting):
 * links the thumbv7em-none-eabihf libsmolpbd.a, prints the same lines as the host program and exits
 * with status 0 when the final state hash equals the golden (../chain.c). Built with -DEXAMPLE_DOOR
 * (and a library with the RIGID class) it runs the door scene too (../door.c). */
#include <stdint.h>

#include "../example.h"
#include "semihosting.h"
#include "smolpbd.h"

void example_print(const char *line) { semihosting_write0(line); }

int main(void) {
    semihosting_write0("target cortex-m4f-c\n");
    uint32_t fpscr;
    __asm volatile("vmrs %0, fpscr" : "=r"(fpscr));
    static char info[] = "info fpscr 0x00000000\n";
    for (int i = 0; i < 8; i++) info[13 + i] = "0123456789abcdef"[(fpscr >> (28 - 4 * i)) & 15];
    semihosting_write0(info);
    if (fpscr & (1u << 24)) {
        semihosting_write0("error - - FPSCR.FZ (flush-to-zero) is set\n");
        return 1;
    }
    if (smolpbd_abi_version() != SMOLPBD_ABI_VERSION) {
        semihosting_write0("error - - library and header ABI versions differ\n");
        return 1;
    }
    int failures = example_chain();
#ifdef EXAMPLE_DOOR
    failures += example_door();
#endif
    ex_put_str("done ");
    ex_put_dec((uint64_t)failures);
    ex_flush();
    return failures;
}
