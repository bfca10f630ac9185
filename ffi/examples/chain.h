/* The chain example shared by the host program and the Cortex-M4F firmware (chain.c). */
#ifndef SMOLPBD_EXAMPLE_CHAIN_H
#define SMOLPBD_EXAMPLE_CHAIN_H

/* Prints one line (ends in '\n'); provided by the program. */
void example_print(const char *line);
/* Builds and steps the chain scene, checks error paths; prints `hash`, `result`, `info` and `done N`
 * lines. Returns the number of failures (0: the hash equals the golden and every check passed). */
int example_run(void);

#endif
