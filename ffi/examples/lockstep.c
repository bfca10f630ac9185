/* Lockstep over input bytes, and reading the world back, through the C ABI (host).
 *
 * Two peers run the `chain` scene (SMALL worlds). Every 20 frames peer A encodes an input (a kick of
 * the free end, then a new particle dropped on the chain) with smolpbd_input_encode and "sends" the
 * bytes; both peers apply the same bytes with smolpbd_world_apply_input before the same step, and their
 * state hashes stay equal at every frame. A damaged message is rejected and changes nothing. Then the
 * read-back calls: the particle contacts of the last substep, a constraint's settings, and in a RIGID
 * world the door's hinge (description, anchors, angle) and the body contacts of a box on the ground.
 * Prints `lockstep ok <frames> <hash>` and `readback ...` lines, then `done <failures>`. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "smolpbd.h"

static int failures;
static void check(int ok, const char *what) {
    if (ok) return;
    printf("fail %s\n", what);
    failures++;
}
#define OK(call) check((call) == SMOLPBD_STATUS_OK, #call)

static smolpbd_world *chain(void *mem, size_t len) {
    smolpbd_config cfg;
    smolpbd_world *w;
    OK(smolpbd_config_default(&cfg));
    cfg.substeps = 8;
    cfg.iterations = 1;
    cfg.particle_collisions = 0;
    OK(smolpbd_world_init(mem, len, SMOLPBD_CLASS_SMALL, &cfg, &w));
    smolpbd_vec3 n = smolpbd_vec3_normalize((smolpbd_vec3){1, -1, 0});
    smolpbd_particle_desc d;
    smolpbd_particle prev, p;
    smolpbd_constraint c;
    OK(smolpbd_particle_desc_default((smolpbd_vec3){0, 4, 0}, &d));
    d.inv_mass = 0;
    OK(smolpbd_particle_add(w, &d, &prev));
    for (int i = 1; i < 32; i++) {
        float f = (float)i;
        d.position = (smolpbd_vec3){n.x * 0.1f * f, 4 + n.y * 0.1f * f, 0};
        d.inv_mass = 1.0f / 0.1f;
        d.radius = 0.05f;
        OK(smolpbd_particle_add(w, &d, &p));
        OK(smolpbd_distance_add(w, prev, p, SMOLPBD_DISTANCE_EQUAL, 1.0f, &c));
        prev = p;
    }
    return w;
}

int main(void) {
    size_t len = SMOLPBD_RIGID_WORLD_BYTES; /* the largest world used here */
    void *mem_a = aligned_alloc(SMOLPBD_WORLD_ALIGN, len), *mem_b = aligned_alloc(SMOLPBD_WORLD_ALIGN, len);
    if (!mem_a || !mem_b) return 2;
    smolpbd_world *a = chain(mem_a, len), *b = chain(mem_b, len);
    uint8_t msg[SMOLPBD_INPUT_MAX_BYTES];
    size_t msg_len = 0, used = 0;
    uint64_t ha = 0, hb = 0;
    int frames = 120, equal = 1;
    for (int f = 0; f < frames; f++) {
        if (f == 20 || f == 40) {
            smolpbd_input in;
            memset(&in, 0, sizeof in);
            if (f == 20) {
                in.kind = SMOLPBD_INPUT_IMPULSE;
                in.particle = (smolpbd_particle){31, 0};
                in.vector = (smolpbd_vec3){0.2f, 0.5f, 0.1f};
            } else {
                in.kind = SMOLPBD_INPUT_ADD_PARTICLE;
                OK(smolpbd_particle_desc_default((smolpbd_vec3){1.0f, 3.5f, 0}, &in.particle_desc));
                in.particle_desc.radius = 0.05f;
            }
            OK(smolpbd_input_encode(&in, msg, sizeof msg, &msg_len));
            /* a damaged copy of the message (an unknown tag) is rejected by both, changing nothing */
            uint8_t bad[SMOLPBD_INPUT_MAX_BYTES];
            memcpy(bad, msg, msg_len);
            bad[0] = 0xEE;
            OK(smolpbd_world_state_hash(b, &hb));
            check(smolpbd_world_apply_input(b, bad, msg_len, &used, NULL) == SMOLPBD_STATUS_INVALID_TAG, "bad tag");
            check(smolpbd_world_apply_input(b, msg, msg_len - 1, &used, NULL) == SMOLPBD_STATUS_TRUNCATED, "cut");
            OK(smolpbd_world_state_hash(b, &ha));
            check(ha == hb, "a rejected message changes nothing");
            smolpbd_applied got_a, got_b;
            OK(smolpbd_world_apply_input(a, msg, msg_len, &used, &got_a));
            check(used == msg_len, "the whole message is one input");
            OK(smolpbd_world_apply_input(b, msg, msg_len, &used, &got_b));
            check(memcmp(&got_a, &got_b, sizeof got_a) == 0, "both peers did the same");
        }
        OK(smolpbd_world_step(a, NULL));
        OK(smolpbd_world_step(b, NULL));
        OK(smolpbd_world_state_hash(a, &ha));
        OK(smolpbd_world_state_hash(b, &hb));
        equal &= ha == hb;
    }
    check(equal, "the peers' hashes are equal at every frame");
    printf("lockstep %s %d %016llx\n", equal ? "ok" : "desync", frames, (unsigned long long)ha);

    /* read-back: contacts of the last substep (the dropped particle on the chain, if touching) and a
     * constraint's settings */
    size_t n = 0;
    smolpbd_status s = smolpbd_world_contacts(a, NULL, 0, &n);
    check(s == SMOLPBD_STATUS_OK || s == SMOLPBD_STATUS_BUFFER_TOO_SMALL, "contact count");
    smolpbd_contact contacts[SMOLPBD_SMALL_WORLD_BYTES / 1024];
    size_t got = 0;
    if (n <= sizeof contacts / sizeof contacts[0]) OK(smolpbd_world_contacts(a, contacts, n, &got));
    smolpbd_constraint_info ci;
    OK(smolpbd_constraint_get(a, (smolpbd_constraint){0, 0}, &ci));
    check(ci.kind == SMOLPBD_CONSTRAINT_DISTANCE && ci.count == 2 && ci.particles[1].index == 1, "constraint 0");
    check(ci.rest > 0.0999f && ci.rest < 0.1001f, "rest length 0.1 m");
    printf("readback contacts %u constraint0 distance rest %.4f\n", (unsigned)got, (double)ci.rest);
    OK(smolpbd_world_end(a));
    OK(smolpbd_world_end(b));

    /* a RIGID world: a box on the ground and the door's hinge */
    smolpbd_world *r;
    OK(smolpbd_world_init(mem_a, len, SMOLPBD_CLASS_RIGID, NULL, &r));
    smolpbd_collider_desc ground = {.shape = SMOLPBD_SHAPE_PLANE};
    ground.data.plane = (smolpbd_plane){{0, 1, 0}, 0};
    smolpbd_collider col;
    OK(smolpbd_collider_add(r, &ground, &col));
    smolpbd_body_desc bd;
    smolpbd_body box, door;
    OK(smolpbd_body_desc_cuboid((smolpbd_vec3){3, 0.25f, 0}, (smolpbd_vec3){0.25f, 0.25f, 0.25f}, 500, &bd));
    OK(smolpbd_body_add(r, &bd, &box));
    OK(smolpbd_body_desc_cuboid((smolpbd_vec3){0.5f, 1.05f, 0}, (smolpbd_vec3){0.5f, 1, 0.025f}, 250, &bd));
    OK(smolpbd_body_add(r, &bd, &door));
    smolpbd_joint_desc jd;
    smolpbd_joint hinge;
    OK(smolpbd_joint_desc_default(SMOLPBD_JOINT_HINGE, &jd));
    OK(smolpbd_frame_with_axis((smolpbd_vec3){0, 1.05f, 0}, (smolpbd_vec3){0, 1, 0}, &jd.frame1));
    OK(smolpbd_frame_with_axis((smolpbd_vec3){-0.5f, 0, 0}, (smolpbd_vec3){0, 1, 0}, &jd.frame2));
    jd.has_body2 = 1;
    jd.body2 = door;
    jd.has_limits = 1;
    jd.lo = -0.1f;
    jd.hi = 1.2f;
    jd.motor.kind = SMOLPBD_MOTOR_VELOCITY;
    jd.motor.speed = 1.5f;
    jd.motor.max_effort = 40;
    OK(smolpbd_joint_add(r, &jd, &hinge));
    for (int f = 0; f < 120; f++) OK(smolpbd_world_step(r, NULL));
    smolpbd_joint_info ji;
    OK(smolpbd_joint_get(r, hinge, &ji));
    check(ji.kind == SMOLPBD_JOINT_HINGE && ji.desc.has_limits == 1 && ji.desc.hi == 1.2f, "hinge settings");
    check(ji.desc.motor.kind == SMOLPBD_MOTOR_VELOCITY && ji.desc.motor.speed == 1.5f, "hinge motor");
    check(ji.reading > 1.15f && ji.reading < 1.25f, "the motor holds the door on its 1.2 rad stop");
    smolpbd_body_contact bc[64];
    OK(smolpbd_world_body_contacts(r, bc, 64, &n));
    /* the box's corners press on the ground; the door's bottom corners, 5 cm above it, are speculative
     * contacts (normal_correction 0) */
    int up = 1, pressed = 0;
    for (size_t i = 0; i < n; i++) {
        up &= bc[i].other_kind == SMOLPBD_CONTACT_COLLIDER && bc[i].normal.y > 0.999f;
        pressed += bc[i].body == box.index && bc[i].normal_correction > 0;
    }
    check(up && pressed >= 3, "the box rests on the ground: contacts with upward normals that push");
    printf("readback hinge angle %.4f rad, box contacts %u\n", (double)ji.reading, (unsigned)n);
    OK(smolpbd_world_end(r));
    free(mem_a);
    free(mem_b);
    printf("done %d\n", failures);
    return failures == 0 ? 0 : 1;
}
