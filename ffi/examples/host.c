/* The chain and door scenes through the C ABI on the host: links libsmolpbd.a or libsmolpbd.so
 * (scripts/ffi.sh builds both), prints the examples' lines and exits 0 when every final state hash
 * equals its golden and every check passed (chain.c, door.c). */
#include <stdio.h>

#include "example.h"

void example_print(const char *line) { fputs(line, stdout); }

int main(void) {
    if (smolpbd_abi_version() != SMOLPBD_ABI_VERSION) {
        fprintf(stderr, "library ABI %u, header %u\n", (unsigned)smolpbd_abi_version(), SMOLPBD_ABI_VERSION);
        return 2;
    }
    puts("target host-c");
    int failures = example_chain();
    failures += example_door();
    printf("done %d\n", failures);
    return failures == 0 ? 0 : 1;
}
