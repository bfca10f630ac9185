/* The chain and door scenes in Q16.16 and Q32.32 worlds through the C ABI (host): values are the raw
 * fixed-point bits (smolpbd_q16 / smolpbd_q32), computed with the library's fixed-point arithmetic so
 * that every value equals what smolpbd::scenes::chain::populate and rigid_door::populate compute in
 * Rust. Prints `result <scene> <q16|q32> ok <frames> <hash> <golden>` per scene and scalar, then
 * `done <failures>`; exits 0 when every final hash equals its golden (SMOLPBD_*_GOLDEN_Q16/_Q32). */
#include <stdio.h>
#include <stdlib.h>

#include "smolpbd.h"

static int failures;

static void expect(smolpbd_status got, const char *what) {
    if (got == SMOLPBD_STATUS_OK) return;
    printf("fail %s: status %d\n", what, (int)got);
    failures++;
}
#define OK(call) expect((call), #call)

static void result(const char *scene, const char *scalar, smolpbd_world *w, uint32_t frames, uint64_t golden) {
    uint64_t h = 0;
    for (uint32_t i = 0; i < frames; i++) OK(smolpbd_world_step(w, NULL));
    OK(smolpbd_world_state_hash(w, &h));
    printf("result %s %s %s %u %016llx %016llx\n", scene, scalar, h == golden ? "ok" : "mismatch", (unsigned)frames,
           (unsigned long long)h, (unsigned long long)golden);
    if (h != golden) failures++;
}

/* One chain and one door per scalar S (q16, q32) with value type T: the same calls with `_S` names. */
#define SCENES(S, T, CLASS_SMALL, CLASS_RIGID, CHAIN_GOLDEN, DOOR_GOLDEN)                                     \
    static void chain_##S(void *mem, size_t len) {                                                            \
        smolpbd_config_##S cfg;                                                                               \
        smolpbd_world *w;                                                                                     \
        OK(smolpbd_config_default_##S(&cfg));                                                                 \
        cfg.substeps = 8;                                                                                     \
        cfg.iterations = 1;                                                                                   \
        cfg.particle_collisions = 0;                                                                          \
        OK(smolpbd_world_init_##S(mem, len, CLASS_SMALL, &cfg, &w));                                          \
        T one = smolpbd_##S##_from_int(1), tenth = smolpbd_##S##_from_ratio(1, 10);                          \
        smolpbd_vec3_##S top = {0, smolpbd_##S##_from_int(4), 0};                                             \
        smolpbd_vec3_##S n = smolpbd_vec3_normalize_##S((smolpbd_vec3_##S){one, smolpbd_##S##_sub(0, one), 0}); \
        smolpbd_vec3_##S step = {smolpbd_##S##_mul(n.x, tenth), smolpbd_##S##_mul(n.y, tenth),                \
                                 smolpbd_##S##_mul(n.z, tenth)};                                              \
        smolpbd_particle_desc_##S d;                                                                          \
        smolpbd_particle prev, p;                                                                             \
        smolpbd_constraint c;                                                                                 \
        OK(smolpbd_particle_desc_default_##S(top, &d));                                                       \
        d.inv_mass = 0;                                                                                       \
        OK(smolpbd_particle_add_##S(w, &d, &prev));                                                           \
        for (int i = 1; i < 32; i++) {                                                                        \
            T f = smolpbd_##S##_from_int(i);                                                                  \
            d.position.x = smolpbd_##S##_add(top.x, smolpbd_##S##_mul(step.x, f));                            \
            d.position.y = smolpbd_##S##_add(top.y, smolpbd_##S##_mul(step.y, f));                            \
            d.position.z = smolpbd_##S##_add(top.z, smolpbd_##S##_mul(step.z, f));                            \
            d.inv_mass = smolpbd_##S##_div(one, tenth); /* ParticleDesc::with_mass(0.1) */                    \
            OK(smolpbd_particle_add_##S(w, &d, &p));                                                          \
            OK(smolpbd_distance_add_##S(w, prev, p, SMOLPBD_DISTANCE_EQUAL, one, &c));                        \
            prev = p;                                                                                         \
        }                                                                                                     \
        smolpbd_vec3_##S at;                                                                                  \
        result("chain", #S, w, SMOLPBD_CHAIN_FRAMES, CHAIN_GOLDEN);                                           \
        OK(smolpbd_particle_position_##S(w, p, &at));                                                         \
        printf("chain %s free end at (%.6f, %.6f, %.6f) m\n", #S, smolpbd_##S##_to_double(at.x),             \
               smolpbd_##S##_to_double(at.y), smolpbd_##S##_to_double(at.z));                                \
        OK(smolpbd_world_end(w));                                                                             \
    }                                                                                                         \
    static void door_##S(void *mem, size_t len) {                                                             \
        smolpbd_config_##S cfg;                                                                               \
        smolpbd_world *w;                                                                                     \
        OK(smolpbd_config_default_##S(&cfg));                                                                 \
        cfg.substeps = 8;                                                                                     \
        cfg.iterations = 1;                                                                                   \
        cfg.particle_collisions = 0;                                                                          \
        OK(smolpbd_world_init_##S(mem, len, CLASS_RIGID, &cfg, &w));                                          \
        T one = smolpbd_##S##_from_int(1), half = smolpbd_##S##_from_ratio(1, 2);                            \
        smolpbd_body_desc_##S bd;                                                                             \
        smolpbd_body door;                                                                                    \
        OK(smolpbd_body_desc_cuboid_##S((smolpbd_vec3_##S){half, one, 0},                                     \
                                        (smolpbd_vec3_##S){half, one, smolpbd_##S##_from_ratio(1, 40)},       \
                                        smolpbd_##S##_from_int(250), &bd));                                   \
        OK(smolpbd_body_add_##S(w, &bd, &door));                                                              \
        smolpbd_joint_desc_##S j;                                                                             \
        smolpbd_joint hinge;                                                                                  \
        smolpbd_vec3_##S y = {0, one, 0};                                                                     \
        OK(smolpbd_joint_desc_default_##S(SMOLPBD_JOINT_HINGE, &j));                                          \
        OK(smolpbd_frame_with_axis_##S((smolpbd_vec3_##S){0, one, 0}, y, &j.frame1));                        \
        OK(smolpbd_frame_with_axis_##S((smolpbd_vec3_##S){smolpbd_##S##_sub(0, half), 0, 0}, y, &j.frame2));  \
        j.has_body2 = 1;                                                                                      \
        j.body2 = door;                                                                                       \
        j.has_limits = 1;                                                                                     \
        j.lo = smolpbd_##S##_sub(0, smolpbd_##S##_from_ratio(1, 10));                                         \
        j.hi = smolpbd_##S##_from_ratio(6, 5);                                                                \
        j.motor.kind = SMOLPBD_MOTOR_VELOCITY;                                                                \
        j.motor.speed = smolpbd_##S##_from_ratio(3, 2);                                                       \
        j.motor.max_effort = smolpbd_##S##_from_int(40);                                                      \
        OK(smolpbd_joint_add_##S(w, &j, &hinge));                                                             \
        result("door", #S, w, SMOLPBD_DOOR_FRAMES, DOOR_GOLDEN);                                              \
        T angle;                                                                                              \
        OK(smolpbd_hinge_angle_##S(w, hinge, &angle));                                                        \
        printf("door %s hinge angle %.6f rad\n", #S, smolpbd_##S##_to_double(angle));                         \
        OK(smolpbd_world_end(w));                                                                             \
    }

SCENES(q16, smolpbd_q16, SMOLPBD_CLASS_SMALL_Q16, SMOLPBD_CLASS_RIGID_Q16, SMOLPBD_CHAIN_GOLDEN_Q16,
       SMOLPBD_DOOR_GOLDEN_Q16)
SCENES(q32, smolpbd_q32, SMOLPBD_CLASS_SMALL_Q32, SMOLPBD_CLASS_RIGID_Q32, SMOLPBD_CHAIN_GOLDEN_Q32,
       SMOLPBD_DOOR_GOLDEN_Q32)

int main(void) {
    /* one storage big enough for every world here (the largest: RIGID_Q32), 8-aligned */
    size_t len = SMOLPBD_RIGID_Q32_WORLD_BYTES;
    void *mem = aligned_alloc(SMOLPBD_WORLD_ALIGN, len);
    if (!mem) return 2;
    chain_q16(mem, len);
    door_q16(mem, len);
    chain_q32(mem, len);
    door_q32(mem, len);
    /* the wrong scalar: an f32 call on a Q16 world changes nothing */
    smolpbd_world *w;
    smolpbd_vec3 x;
    OK(smolpbd_world_init_q16(mem, len, SMOLPBD_CLASS_SMALL_Q16, NULL, &w));
    if (smolpbd_particle_position(w, (smolpbd_particle){0, 0}, &x) != SMOLPBD_STATUS_WRONG_SCALAR) {
        puts("fail: an f32 call on a Q16 world");
        failures++;
    }
    free(mem);
    printf("done %d\n", failures);
    return failures == 0 ? 0 : 1;
}
