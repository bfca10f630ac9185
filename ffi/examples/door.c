/* The canonical `door` scene built through the C ABI, exactly as smolpbd::scenes::rigid_door::populate
 * builds it in Rust (the same calls with the same arguments, the same config): a 1 x 2 m door of 25 kg
 * on a vertical hinge with limits, driven by a velocity motor; 180 frames, then the final state hash
 * must be the golden SMOLPBD_DOOR_GOLDEN_F32. A RIGID world: the host program and the Cortex-M4F image
 * of the whole ABI run it (the firmware example links only the SMALL class). Freestanding C11; build
 * with -ffp-contract=off. */
#include "example.h"

static SMOLPBD_WORLD_STORAGE(RIGID) door_storage;

int example_door(void) {
    const int before = ex_failures();
    smolpbd_config config;
    EX_OK(smolpbd_config_default(&config));
    config.substeps = 8; /* rigid_door::config */
    config.iterations = 1;
    config.particle_collisions = 0;
    smolpbd_world *w = 0;
    EX_OK(smolpbd_world_init(&door_storage, sizeof door_storage, SMOLPBD_CLASS_RIGID, &config, &w));

    /* the panel: half extents (1/2, 1, 1/40) m, 250 kg/m3, centred at (1/2, 1, 0) */
    smolpbd_body_desc panel;
    EX_OK(smolpbd_body_desc_cuboid((smolpbd_vec3){0.5f, 1.0f, 0.0f}, (smolpbd_vec3){0.5f, 1.0f, 0.025f}, 250.0f, &panel));
    smolpbd_body door;
    EX_OK(smolpbd_body_add(w, &panel, &door));
    /* the hinge: world frame at (0, 1, 0), door frame at its left edge, both about +y */
    smolpbd_joint_desc hinge_desc;
    EX_OK(smolpbd_joint_desc_default(SMOLPBD_JOINT_HINGE, &hinge_desc));
    EX_OK(smolpbd_frame_with_axis((smolpbd_vec3){0.0f, 1.0f, 0.0f}, (smolpbd_vec3){0.0f, 1.0f, 0.0f}, &hinge_desc.frame1));
    EX_OK(smolpbd_frame_with_axis((smolpbd_vec3){-0.5f, 0.0f, 0.0f}, (smolpbd_vec3){0.0f, 1.0f, 0.0f}, &hinge_desc.frame2));
    hinge_desc.has_body2 = 1;
    hinge_desc.body2 = door;
    hinge_desc.has_limits = 1; /* rigid_door::limits: -1/10 .. 6/5 rad */
    hinge_desc.lo = -0.1f;
    hinge_desc.hi = 1.2f;
    hinge_desc.motor.kind = SMOLPBD_MOTOR_VELOCITY; /* rigid_door::motor: 3/2 rad/s, at most 40 N m */
    hinge_desc.motor.speed = 1.5f;
    hinge_desc.motor.max_effort = 40.0f;
    smolpbd_joint hinge;
    EX_OK(smolpbd_joint_add(w, &hinge_desc, &hinge));

    /* wrong calls: a slider reading of a hinge, a joint of the door with itself */
    float angle = 0.0f;
    ex_expect(smolpbd_slider_position(w, hinge, &angle), SMOLPBD_STATUS_WRONG_KIND, "slider position of a hinge");
    smolpbd_joint_desc self = hinge_desc;
    self.has_body1 = 1;
    self.body1 = door;
    smolpbd_joint j;
    ex_expect(smolpbd_joint_add(w, &self, &j), SMOLPBD_STATUS_DUPLICATE_PARTICLE, "a joint of a body with itself");

    for (uint32_t f = 1; f <= SMOLPBD_DOOR_FRAMES; f++) {
        EX_OK(smolpbd_world_step(w, 0));
        if (f % 60 == 0) ex_hash_line("door", f, ex_hash(w));
    }
    EX_OK(smolpbd_hinge_angle(w, hinge, &angle));
    if (!(angle > 1.1f && angle < 1.3f)) ex_expect(SMOLPBD_STATUS_UNKNOWN, SMOLPBD_STATUS_OK, "door at its 1.2 rad limit");
    ex_result_line("door", SMOLPBD_DOOR_FRAMES, ex_hash(w), SMOLPBD_DOOR_GOLDEN_F32);
    return ex_failures() - before;
}
