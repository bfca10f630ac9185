/* The canonical `chain` scene built through the C ABI, exactly as smolpbd::scenes::chain::populate
 * builds it in Rust (the same calls with the same arguments in the same order, the same config), then
 * stepped for its 300 frames; its final state hash must be the golden SMOLPBD_CHAIN_GOLDEN_F32. On the
 * way: a save state rolled back and a snapshot restored mid-run (the hash sequence must not change),
 * and the documented error codes of a few wrong calls, each leaving the world unchanged.
 *
 * Freestanding C11 (no libc): the host program (host.c) and the Cortex-M4F firmware
 * (cortex-m4f/main.c) link this file and provide `example_print`. Build with -ffp-contract=off: the
 * set-up arithmetic below must round like Rust's (no fused multiply-add). */
#include "example.h"

/* --- output without libc ---------------------------------------------------------------------- */
static char line[128];
static unsigned len;
static int failures;
void ex_put_str(const char *s) {
    while (*s && len < sizeof line - 2) line[len++] = *s++;
}
void ex_put_hex(uint64_t v, int digits) {
    while (digits-- > 0 && len < sizeof line - 2) line[len++] = "0123456789abcdef"[(v >> (4 * digits)) & 15];
}
void ex_put_dec(uint64_t v) {
    char tmp[20];
    int n = 0;
    do { tmp[n++] = (char)('0' + v % 10); v /= 10; } while (v);
    while (n-- > 0 && len < sizeof line - 2) line[len++] = tmp[n];
}
void ex_flush(void) {
    line[len++] = '\n';
    line[len] = 0;
    example_print(line);
    len = 0;
}
void ex_expect(smolpbd_status got, smolpbd_status want, const char *what) {
    if (got == want) return;
    failures++;
    ex_put_str("fail ");
    ex_put_str(what);
    ex_put_str(": status ");
    ex_put_dec((uint64_t)got);
    ex_put_str(", expected ");
    ex_put_dec((uint64_t)want);
    ex_flush();
}
int ex_failures(void) { return failures; }
uint64_t ex_hash(const smolpbd_world *w) {
    uint64_t h = 0;
    EX_OK(smolpbd_world_state_hash(w, &h));
    return h;
}
void ex_hash_line(const char *scene, uint32_t frame, uint64_t hash) {
    ex_put_str("hash ");
    ex_put_str(scene);
    ex_put_str(" f32 ");
    ex_put_dec(frame);
    ex_put_str(" ");
    ex_put_hex(hash, 16);
    ex_flush();
}
void ex_result_line(const char *scene, uint32_t frames, uint64_t hash, uint64_t golden) {
    ex_put_str("result ");
    ex_put_str(scene);
    ex_put_str(hash == golden ? " f32 ok " : " f32 mismatch ");
    ex_put_dec(frames);
    ex_put_str(" ");
    ex_put_hex(hash, 16);
    ex_put_str(" ");
    ex_put_hex(golden, 16);
    ex_flush();
    if (hash != golden) failures++;
}

/* --- storage: static, in .bss (the world is built in place, never on the stack) ---------------- */
static SMOLPBD_WORLD_STORAGE(SMALL) chain_storage;
static SMOLPBD_WORLD_STORAGE(SMALL) scratch_storage;
static union { uint8_t bytes[SMOLPBD_SMALL_SNAPSHOT_MAX_BYTES]; uint64_t align_; } snapshot;
static union { uint8_t bytes[SMOLPBD_SMALL_SAVE_STATE_MAX_BYTES]; uint64_t align_; } save;

/* smolpbd::scenes::chain: 32 particles 0.1 m apart from (0, 4, 0) along (1, -1, 0)/sqrt 2, the first
 * fixed, 0.1 kg each, rigid distance constraints between neighbours. */
#define LINKS 32
static smolpbd_particle chain_first, chain_last;
static smolpbd_world *build_chain(void) {
    smolpbd_config config;
    EX_OK(smolpbd_config_default(&config));
    config.substeps = 8; /* chain::config: substeps 8, iterations 1, no particle collisions */
    config.iterations = 1;
    config.particle_collisions = 0;
    smolpbd_world *w = 0;
    EX_OK(smolpbd_world_init(&chain_storage, sizeof chain_storage, SMOLPBD_CLASS_SMALL, &config, &w));

    const smolpbd_vec3 top = {0.0f, 4.0f, 0.0f};
    smolpbd_vec3 step = smolpbd_vec3_normalize((smolpbd_vec3){1.0f, -1.0f, 0.0f});
    const float tenth = 0.1f; /* R::from_ratio(1, 10): correctly rounded 1/10 */
    step = (smolpbd_vec3){step.x * tenth, step.y * tenth, step.z * tenth};

    smolpbd_particle_desc d;
    EX_OK(smolpbd_particle_desc_default(top, &d));
    d.inv_mass = 0.0f; /* ParticleDesc::fixed */
    smolpbd_particle prev, p;
    EX_OK(smolpbd_particle_add(w, &d, &prev));
    chain_first = prev;
    for (int i = 1; i < LINKS; i++) {
        const float fi = (float)i; /* R::from_int(i) */
        const smolpbd_vec3 x = {top.x + step.x * fi, top.y + step.y * fi, top.z + step.z * fi};
        EX_OK(smolpbd_particle_desc_default(x, &d));
        d.inv_mass = 1.0f / tenth; /* with_mass(1/10): recip */
        EX_OK(smolpbd_particle_add(w, &d, &p));
        smolpbd_constraint c;
        EX_OK(smolpbd_distance_add(w, prev, p, SMOLPBD_DISTANCE_EQUAL, 1.0f, &c));
        prev = p;
    }
    chain_last = prev;
    return w;
}

/* Wrong calls on a scratch world and on the chain: each returns its documented code and changes
 * nothing (the state hash is the same before and after). */
static void error_paths(smolpbd_world *chain) {
    const uint64_t before = ex_hash(chain);
    smolpbd_world *s = 0;
    smolpbd_vec3 v = {0};
    smolpbd_particle_desc d;
    EX_OK(smolpbd_particle_desc_default(v, &d));

    /* storage: too small, misaligned, unknown class, NULL */
    smolpbd_class_info info;
    EX_OK(smolpbd_class_get_info(SMOLPBD_CLASS_SMALL, &info));
    if (info.world_bytes > sizeof scratch_storage || info.world_align > SMOLPBD_WORLD_ALIGN)
        ex_expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "class storage within the header's constants");
    ex_expect(smolpbd_world_init(&scratch_storage, info.world_bytes - 1, SMOLPBD_CLASS_SMALL, 0, &s),
           SMOLPBD_STATUS_BUFFER_TOO_SMALL, "init into a buffer one byte short");
    ex_expect(smolpbd_world_init(scratch_storage.bytes + 4, sizeof scratch_storage - 8, SMOLPBD_CLASS_SMALL, 0, &s),
           SMOLPBD_STATUS_MISALIGNED, "init into misaligned storage");
    ex_expect(smolpbd_world_init(&scratch_storage, sizeof scratch_storage, 99, 0, &s), SMOLPBD_STATUS_UNKNOWN_CLASS,
           "init of class 99");
    ex_expect(smolpbd_world_step(0, 0), SMOLPBD_STATUS_NULL_POINTER, "step of NULL");
    ex_expect(smolpbd_world_step((smolpbd_world *)(void *)&snapshot, 0), SMOLPBD_STATUS_NOT_A_WORLD,
           "step of memory that is not a world");
    smolpbd_config bad;
    EX_OK(smolpbd_config_default(&bad));
    bad.substeps = 0;
    ex_expect(smolpbd_world_init(&scratch_storage, sizeof scratch_storage, SMOLPBD_CLASS_SMALL, &bad, &s),
           SMOLPBD_STATUS_INVALID_CONFIG, "init with 0 substeps");

    /* a scratch world: stale handle, capacity of the class, NULL outputs, bad enum values */
    EX_OK(smolpbd_world_init(&scratch_storage, sizeof scratch_storage, SMOLPBD_CLASS_SMALL, 0, &s));
    smolpbd_particle a, b;
    EX_OK(smolpbd_particle_add(s, &d, &a));
    EX_OK(smolpbd_particle_remove(s, a, 0));
    ex_expect(smolpbd_particle_position(s, a, &v), SMOLPBD_STATUS_STALE_HANDLE, "position of a removed particle");
    EX_OK(smolpbd_particle_add(s, &d, &b)); /* reuses the slot: the old handle still fails */
    ex_expect(smolpbd_particle_set_velocity(s, a, v), SMOLPBD_STATUS_STALE_HANDLE, "old handle after slot reuse");
    ex_expect(smolpbd_particle_position(s, (smolpbd_particle){63, 0}, &v), SMOLPBD_STATUS_INVALID_HANDLE,
           "handle beyond the stored particles");
    ex_expect(smolpbd_particle_add(s, &d, 0), SMOLPBD_STATUS_NULL_POINTER, "add without an output");
    smolpbd_body_desc bd;
    EX_OK(smolpbd_body_desc_sphere(v, 0.1f, 1000.0f, &bd));
    smolpbd_body body;
    ex_expect(smolpbd_body_add(s, &bd, &body), SMOLPBD_STATUS_CAPACITY_FULL, "a body in a particle-only class");
    smolpbd_constraint c;
    ex_expect(smolpbd_distance_add(s, b, b, 7, 1.0f, &c), SMOLPBD_STATUS_INVALID_ARGUMENT, "distance kind 7");
    ex_expect(smolpbd_body_desc_sphere(v, -1.0f, 1000.0f, &bd), SMOLPBD_STATUS_INVALID_SIZE, "sphere of radius -1");
    EX_OK(smolpbd_world_end(s));
    ex_expect(smolpbd_world_step(s, 0), SMOLPBD_STATUS_NOT_A_WORLD, "step of an ended world");

    /* on the chain itself: every wrong call leaves its hash unchanged */
    const smolpbd_particle first = chain_first;
    const float inf = 1.0f / 0.0f;
    ex_expect(smolpbd_particle_set_position(chain, first, (smolpbd_vec3){inf, 0.0f, 0.0f}), SMOLPBD_STATUS_NON_FINITE,
           "an infinite position");
    ex_expect(smolpbd_particle_set_inv_mass(chain, first, -1.0f), SMOLPBD_STATUS_INVALID_MASS, "inverse mass -1");
    ex_expect(smolpbd_distance_add(chain, first, first, SMOLPBD_DISTANCE_EQUAL, 1.0f, &c),
           SMOLPBD_STATUS_DUPLICATE_PARTICLE, "a particle constrained to itself");
    ex_expect(smolpbd_distance_add(chain, first, chain_last, SMOLPBD_DISTANCE_EQUAL, 2.0f, &c),
           SMOLPBD_STATUS_INVALID_STIFFNESS, "stiffness 2");
    ex_expect(smolpbd_distance_add(chain, first, chain_last, SMOLPBD_DISTANCE_EQUAL, 1.0f, 0),
           SMOLPBD_STATUS_NULL_POINTER, "a constraint without an output");
    size_t n = 0;
    ex_expect(smolpbd_world_snapshot(chain, snapshot.bytes, 16, &n), SMOLPBD_STATUS_BUFFER_TOO_SMALL,
           "snapshot into 16 bytes");
    if (n <= 16 || n > sizeof snapshot) ex_expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "needed size reported");
    static const uint8_t zeros[16];
    ex_expect(smolpbd_world_restore(chain, zeros, sizeof zeros), SMOLPBD_STATUS_BAD_MAGIC, "restore of 16 zero bytes");
    ex_expect(smolpbd_world_restore(chain, 0, 16), SMOLPBD_STATUS_NULL_POINTER, "restore from NULL");
    if (ex_hash(chain) != before) ex_expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "world unchanged by errors");
}

int example_chain(void) {
    const int before = failures;
    smolpbd_world *w = build_chain();
    error_paths(w);
    uint64_t mid = 0;
    size_t snap_len = 0, save_len = 0;
    for (uint32_t f = 1; f <= SMOLPBD_CHAIN_FRAMES; f++) {
        EX_OK(smolpbd_world_step(w, 0));
        if (f == 100) { /* save, step on, roll back: the run continues as if nothing happened */
            EX_OK(smolpbd_world_save_state(w, save.bytes, sizeof save, &save_len));
            mid = ex_hash(w);
            for (int k = 0; k < 7; k++) EX_OK(smolpbd_world_step(w, 0));
            EX_OK(smolpbd_world_load_state(w, save.bytes, save_len));
            if (ex_hash(w) != mid) ex_expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "load_state round trip");
        }
        if (f == 200) { /* the same with a snapshot (the whole world, CRC-checked) */
            EX_OK(smolpbd_world_snapshot(w, snapshot.bytes, sizeof snapshot, &snap_len));
            mid = ex_hash(w);
            EX_OK(smolpbd_world_reset(w, 0));
            EX_OK(smolpbd_world_restore(w, snapshot.bytes, snap_len));
            if (ex_hash(w) != mid) ex_expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "snapshot round trip");
        }
        if (f % 60 == 0 || f == SMOLPBD_CHAIN_FRAMES) ex_hash_line("chain", f, ex_hash(w));
    }
    ex_result_line("chain", SMOLPBD_CHAIN_FRAMES, ex_hash(w), SMOLPBD_CHAIN_GOLDEN_F32);
    ex_put_str("info snapshot_bytes ");
    ex_put_dec(snap_len);
    ex_put_str(" save_state_bytes ");
    ex_put_dec(save_len);
    ex_flush();
    return failures - before;
}
