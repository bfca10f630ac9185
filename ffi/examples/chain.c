/* The canonical `chain` scene built through the C ABI, exactly as smolpbd::scenes::chain::populate
 * builds it in Rust (the same calls with the same arguments in the same order, the same config), then
 * stepped for its 300 frames; its final state hash must be the golden SMOLPBD_CHAIN_GOLDEN_F32. On the
 * way: a save state rolled back and a snapshot restored mid-run (the hash sequence must not change),
 * and the documented error codes of a few wrong calls, each leaving the world unchanged.
 *
 * Freestanding C11 (no libc): the host program (host.c) and the Cortex-M4F firmware
 * (cortex-m4f/main.c) link this file and provide `example_print`. Build with -ffp-contract=off: the
 * set-up arithmetic below must round like Rust's (no fused multiply-add). */
#include "chain.h"

#include "smolpbd.h"

/* --- output without libc ---------------------------------------------------------------------- */
static char line[128];
static unsigned len;
static void put_str(const char *s) {
    while (*s && len < sizeof line - 1) line[len++] = *s++;
}
static void put_hex(uint64_t v, int digits) {
    while (digits-- > 0 && len < sizeof line - 1) line[len++] = "0123456789abcdef"[(v >> (4 * digits)) & 15];
}
static void put_dec(uint64_t v) {
    char tmp[20];
    int n = 0;
    do { tmp[n++] = (char)('0' + v % 10); v /= 10; } while (v);
    while (n-- > 0 && len < sizeof line - 1) line[len++] = tmp[n];
}
static void flush(void) {
    line[len++] = '\n';
    line[len] = 0;
    example_print(line);
    len = 0;
}

static int failures;
/* `expect(call, code, what)`: the call returned the documented code, or a `fail` line. */
static void expect(smolpbd_status got, smolpbd_status want, const char *what) {
    if (got == want) return;
    failures++;
    put_str("fail ");
    put_str(what);
    put_str(": status ");
    put_dec((uint64_t)got);
    put_str(", expected ");
    put_dec((uint64_t)want);
    flush();
}
#define OK(call) expect((call), SMOLPBD_STATUS_OK, #call)

static uint64_t hash_of(const smolpbd_world *w) {
    uint64_t h = 0;
    OK(smolpbd_world_state_hash(w, &h));
    return h;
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
    OK(smolpbd_config_default(&config));
    config.substeps = 8; /* chain::config: substeps 8, iterations 1, no particle collisions */
    config.iterations = 1;
    config.particle_collisions = 0;
    smolpbd_world *w = 0;
    OK(smolpbd_world_init(&chain_storage, sizeof chain_storage, SMOLPBD_CLASS_SMALL, &config, &w));

    const smolpbd_vec3 top = {0.0f, 4.0f, 0.0f};
    smolpbd_vec3 step = smolpbd_vec3_normalize((smolpbd_vec3){1.0f, -1.0f, 0.0f});
    const float tenth = 0.1f; /* R::from_ratio(1, 10): correctly rounded 1/10 */
    step = (smolpbd_vec3){step.x * tenth, step.y * tenth, step.z * tenth};

    smolpbd_particle_desc d;
    OK(smolpbd_particle_desc_default(top, &d));
    d.inv_mass = 0.0f; /* ParticleDesc::fixed */
    smolpbd_particle prev, p;
    OK(smolpbd_particle_add(w, &d, &prev));
    chain_first = prev;
    for (int i = 1; i < LINKS; i++) {
        const float fi = (float)i; /* R::from_int(i) */
        const smolpbd_vec3 x = {top.x + step.x * fi, top.y + step.y * fi, top.z + step.z * fi};
        OK(smolpbd_particle_desc_default(x, &d));
        d.inv_mass = 1.0f / tenth; /* with_mass(1/10): recip */
        OK(smolpbd_particle_add(w, &d, &p));
        smolpbd_constraint c;
        OK(smolpbd_distance_add(w, prev, p, SMOLPBD_DISTANCE_EQUAL, 1.0f, &c));
        prev = p;
    }
    chain_last = prev;
    return w;
}

/* Wrong calls on a scratch world and on the chain: each returns its documented code and changes
 * nothing (the state hash is the same before and after). */
static void error_paths(smolpbd_world *chain) {
    const uint64_t before = hash_of(chain);
    smolpbd_world *s = 0;
    smolpbd_vec3 v = {0};
    smolpbd_particle_desc d;
    OK(smolpbd_particle_desc_default(v, &d));

    /* storage: too small, misaligned, unknown class, NULL */
    smolpbd_class_info info;
    OK(smolpbd_class_get_info(SMOLPBD_CLASS_SMALL, &info));
    if (info.world_bytes > sizeof scratch_storage || info.world_align > SMOLPBD_WORLD_ALIGN)
        expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "class storage within the header's constants");
    expect(smolpbd_world_init(&scratch_storage, info.world_bytes - 1, SMOLPBD_CLASS_SMALL, 0, &s),
           SMOLPBD_STATUS_BUFFER_TOO_SMALL, "init into a buffer one byte short");
    expect(smolpbd_world_init(scratch_storage.bytes + 4, sizeof scratch_storage - 8, SMOLPBD_CLASS_SMALL, 0, &s),
           SMOLPBD_STATUS_MISALIGNED, "init into misaligned storage");
    expect(smolpbd_world_init(&scratch_storage, sizeof scratch_storage, 99, 0, &s), SMOLPBD_STATUS_UNKNOWN_CLASS,
           "init of class 99");
    expect(smolpbd_world_step(0, 0), SMOLPBD_STATUS_NULL_POINTER, "step of NULL");
    expect(smolpbd_world_step((smolpbd_world *)(void *)&snapshot, 0), SMOLPBD_STATUS_NOT_A_WORLD,
           "step of memory that is not a world");
    smolpbd_config bad;
    OK(smolpbd_config_default(&bad));
    bad.substeps = 0;
    expect(smolpbd_world_init(&scratch_storage, sizeof scratch_storage, SMOLPBD_CLASS_SMALL, &bad, &s),
           SMOLPBD_STATUS_INVALID_CONFIG, "init with 0 substeps");

    /* a scratch world: stale handle, capacity of the class, NULL outputs, bad enum values */
    OK(smolpbd_world_init(&scratch_storage, sizeof scratch_storage, SMOLPBD_CLASS_SMALL, 0, &s));
    smolpbd_particle a, b;
    OK(smolpbd_particle_add(s, &d, &a));
    OK(smolpbd_particle_remove(s, a, 0));
    expect(smolpbd_particle_position(s, a, &v), SMOLPBD_STATUS_STALE_HANDLE, "position of a removed particle");
    OK(smolpbd_particle_add(s, &d, &b)); /* reuses the slot: the old handle still fails */
    expect(smolpbd_particle_set_velocity(s, a, v), SMOLPBD_STATUS_STALE_HANDLE, "old handle after slot reuse");
    expect(smolpbd_particle_position(s, (smolpbd_particle){63, 0}, &v), SMOLPBD_STATUS_INVALID_HANDLE,
           "handle beyond the stored particles");
    expect(smolpbd_particle_add(s, &d, 0), SMOLPBD_STATUS_NULL_POINTER, "add without an output");
    smolpbd_body_desc bd;
    OK(smolpbd_body_desc_sphere(v, 0.1f, 1000.0f, &bd));
    smolpbd_body body;
    expect(smolpbd_body_add(s, &bd, &body), SMOLPBD_STATUS_CAPACITY_FULL, "a body in a particle-only class");
    smolpbd_constraint c;
    expect(smolpbd_distance_add(s, b, b, 7, 1.0f, &c), SMOLPBD_STATUS_INVALID_ARGUMENT, "distance kind 7");
    expect(smolpbd_body_desc_sphere(v, -1.0f, 1000.0f, &bd), SMOLPBD_STATUS_INVALID_SIZE, "sphere of radius -1");
    OK(smolpbd_world_end(s));
    expect(smolpbd_world_step(s, 0), SMOLPBD_STATUS_NOT_A_WORLD, "step of an ended world");

    /* on the chain itself: every wrong call leaves its hash unchanged */
    const smolpbd_particle first = chain_first;
    const float inf = 1.0f / 0.0f;
    expect(smolpbd_particle_set_position(chain, first, (smolpbd_vec3){inf, 0.0f, 0.0f}), SMOLPBD_STATUS_NON_FINITE,
           "an infinite position");
    expect(smolpbd_particle_set_inv_mass(chain, first, -1.0f), SMOLPBD_STATUS_INVALID_MASS, "inverse mass -1");
    expect(smolpbd_distance_add(chain, first, first, SMOLPBD_DISTANCE_EQUAL, 1.0f, &c),
           SMOLPBD_STATUS_DUPLICATE_PARTICLE, "a particle constrained to itself");
    expect(smolpbd_distance_add(chain, first, chain_last, SMOLPBD_DISTANCE_EQUAL, 2.0f, &c),
           SMOLPBD_STATUS_INVALID_STIFFNESS, "stiffness 2");
    expect(smolpbd_distance_add(chain, first, chain_last, SMOLPBD_DISTANCE_EQUAL, 1.0f, 0),
           SMOLPBD_STATUS_NULL_POINTER, "a constraint without an output");
    size_t n = 0;
    expect(smolpbd_world_snapshot(chain, snapshot.bytes, 16, &n), SMOLPBD_STATUS_BUFFER_TOO_SMALL,
           "snapshot into 16 bytes");
    if (n <= 16 || n > sizeof snapshot) expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "needed size reported");
    static const uint8_t zeros[16];
    expect(smolpbd_world_restore(chain, zeros, sizeof zeros), SMOLPBD_STATUS_BAD_MAGIC, "restore of 16 zero bytes");
    expect(smolpbd_world_restore(chain, 0, 16), SMOLPBD_STATUS_NULL_POINTER, "restore from NULL");
    if (hash_of(chain) != before) expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "world unchanged by errors");
}

int example_run(void) {
    failures = 0;
    smolpbd_world *w = build_chain();
    error_paths(w);
    uint64_t mid = 0;
    size_t snap_len = 0, save_len = 0;
    for (uint32_t f = 1; f <= SMOLPBD_CHAIN_FRAMES; f++) {
        OK(smolpbd_world_step(w, 0));
        if (f == 100) { /* save, step on, roll back: the run continues as if nothing happened */
            OK(smolpbd_world_save_state(w, save.bytes, sizeof save, &save_len));
            mid = hash_of(w);
            for (int k = 0; k < 7; k++) OK(smolpbd_world_step(w, 0));
            OK(smolpbd_world_load_state(w, save.bytes, save_len));
            if (hash_of(w) != mid) expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "load_state round trip");
        }
        if (f == 200) { /* the same with a snapshot (the whole world, CRC-checked) */
            OK(smolpbd_world_snapshot(w, snapshot.bytes, sizeof snapshot, &snap_len));
            mid = hash_of(w);
            OK(smolpbd_world_reset(w, 0));
            OK(smolpbd_world_restore(w, snapshot.bytes, snap_len));
            if (hash_of(w) != mid) expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "snapshot round trip");
        }
        if (f % 60 == 0 || f == SMOLPBD_CHAIN_FRAMES) {
            put_str("hash chain f32 ");
            put_dec(f);
            put_str(" ");
            put_hex(hash_of(w), 16);
            flush();
        }
    }
    const uint64_t h = hash_of(w);
    put_str("result chain f32 ");
    put_str(h == SMOLPBD_CHAIN_GOLDEN_F32 ? "ok " : "mismatch ");
    put_dec(SMOLPBD_CHAIN_FRAMES);
    put_str(" ");
    put_hex(h, 16);
    put_str(" ");
    put_hex(SMOLPBD_CHAIN_GOLDEN_F32, 16);
    flush();
    if (h != SMOLPBD_CHAIN_GOLDEN_F32) failures++;
    put_str("info snapshot_bytes ");
    put_dec(snap_len);
    put_str(" save_state_bytes ");
    put_dec(save_len);
    flush();
    put_str("done ");
    put_dec((uint64_t)failures);
    flush();
    return failures;
}
