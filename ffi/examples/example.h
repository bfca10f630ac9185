/* What the C examples share (chain.c, door.c): the program's line output, and the helpers that format
 * lines and count failed checks without a C library. */
#ifndef SMOLPBD_EXAMPLE_H
#define SMOLPBD_EXAMPLE_H

#include <stdint.h>

#include "smolpbd.h"

/* Prints one line (ends in '\n'); provided by the program (host.c, cortex-m4f/main.c). */
void example_print(const char *line);

/* The chain scene (smolpbd::scenes::chain) in a SMALL world, with a save-state rollback, a snapshot
 * restore and wrong calls on the way: prints `hash` and `result` lines. Returns its failures. */
int example_chain(void);
/* The door scene (smolpbd::scenes::rigid_door) in a RIGID world: a body, a motorised hinge with
 * limits. Prints `hash` and `result` lines; returns its failures. */
int example_door(void);

/* Line building: text, 16-digit hex, decimal; ex_flush prints the line. */
void ex_put_str(const char *s);
void ex_put_hex(uint64_t v, int digits);
void ex_put_dec(uint64_t v);
void ex_flush(void);
/* One check: the call returned the documented code (else a `fail` line, counted). */
void ex_expect(smolpbd_status got, smolpbd_status want, const char *what);
#define EX_OK(call) ex_expect((call), SMOLPBD_STATUS_OK, #call)
/* Failed checks so far. */
int ex_failures(void);
/* The `hash <scene> f32 <frame> <hash>` line. */
void ex_hash_line(const char *scene, uint32_t frame, uint64_t hash);
/* The `result <scene> f32 ok|mismatch <frames> <hash> <golden>` line; counts a mismatch. */
void ex_result_line(const char *scene, uint32_t frames, uint64_t hash, uint64_t golden);
/* The state hash of `w` (a failed call is counted). */
uint64_t ex_hash(const smolpbd_world *w);

#endif
