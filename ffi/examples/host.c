/* The chain scene through the C ABI on the host: links libsmolpbd.a (scripts/ffi.sh builds it), prints
 * the example's lines and exits 0 when the final state hash equals the golden (chain.c). */
#include <stdio.h>

#include "chain.h"
#include "smolpbd.h"

void example_print(const char *line) { fputs(line, stdout); }

int main(void) {
    if (smolpbd_abi_version() != SMOLPBD_ABI_VERSION) {
        fprintf(stderr, "library ABI %u, header %u\n", (unsigned)smolpbd_abi_version(), SMOLPBD_ABI_VERSION);
        return 2;
    }
    puts("target host-c");
    return example_run() == 0 ? 0 : 1;
}
