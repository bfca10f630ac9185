//! Tests of the Q16.16 and Q32.32 calls (written once, expanded per
//! scalar): the canonical scenes built through the ABI with the library's
//! fixed-point arithmetic equal their goldens, and a call of the wrong
//! scalar changes nothing.

use crate::class::*;
use crate::status::Status;
use crate::types::*;
use crate::world::*;
use core::ptr::{null, null_mut};
use smolpbd::scenes::{golden, Scene};
use smolpbd::ScalarKind;

struct Storage(Vec<u64>);
impl Storage {
    fn new(bytes: usize) -> Self {
        Storage(vec![0; bytes.div_ceil(8)])
    }
}

fn step(w: *mut SmolpbdWorld, n: u32) {
    for _ in 0..n {
        // SAFETY: a world; NULL stats are allowed.
        assert_eq!(unsafe { smolpbd_world_step(w, null_mut()) }, Status::Ok);
    }
}

fn hash(w: *const SmolpbdWorld) -> u64 {
    let mut h = 0;
    // SAFETY: a world, a valid output.
    assert_eq!(unsafe { smolpbd_world_state_hash(w, &mut h) }, Status::Ok);
    h
}

macro_rules! fixed_tests {
    ($m:ident, $api:ident, $kind:expr, $bits:ty, $classes:expr, $rigid:expr,
     init: $init:ident, config_default: $config_default:ident, vec3: $vec3:ident,
     normalize: $normalize:ident, from_int: $from_int:ident, from_ratio: $from_ratio:ident,
     add: $add:ident, sub: $sub:ident, mul: $mul:ident, div: $div:ident,
     particle_add: $particle_add:ident, distance_add: $distance_add:ident, position: $position:ident,
     inv_mass: $inv_mass:ident, body_desc_cuboid: $cuboid:ident, body_add: $body_add:ident,
     joint_desc_default: $joint_desc_default:ident, frame_with_axis: $frame_with_axis:ident,
     joint_add: $joint_add:ident, hinge_angle: $hinge_angle:ident,
     f32_position: $f32_position:ident, goldens: $chain_golden:expr, $door_golden:expr, types: $config:ident $pdesc:ident $bdesc:ident $jdesc:ident) => {
        mod $m {
            use super::*;
            use crate::fixed::*;
            use crate::$api::body::*;
            use crate::$api::desc::*;
            use crate::$api::particle::*;
            use crate::$api::values::*;
            use crate::$api::world::*;

            type V = $vec3;
            type Config = $config;
            type ParticleDesc = $pdesc;
            type BodyDesc = $bdesc;
            type JointDesc = $jdesc;

            fn make(class: u32, cfg: &Config) -> (Storage, *mut SmolpbdWorld) {
                let mut info = ClassInfo::default();
                // SAFETY: a valid output.
                assert_eq!(unsafe { smolpbd_class_get_info(class, &mut info) }, Status::Ok);
                let mut s = Storage::new(info.world_bytes);
                let mut w = null_mut();
                // SAFETY: storage of the class's size, 8-aligned; valid pointers.
                let st = unsafe { $init(s.0.as_mut_ptr().cast(), s.0.len() * 8, class, cfg, &mut w) };
                assert_eq!(st, Status::Ok);
                (s, w)
            }

            /// `smolpbd::scenes::chain::config()`, from the ABI's default.
            fn scene_config() -> Config {
                let mut c = core::mem::MaybeUninit::<Config>::uninit();
                // SAFETY: a valid output.
                assert_eq!(unsafe { $config_default(c.as_mut_ptr()) }, Status::Ok);
                // SAFETY: initialised by the call.
                let mut c = unsafe { c.assume_init() };
                c.substeps = 8;
                c.iterations = 1;
                c.particle_collisions = 0;
                c
            }

            /// The chain as `smolpbd::scenes::chain::populate` builds it, in
            /// the library's fixed-point arithmetic.
            fn chain(class: u32) -> (Storage, *mut SmolpbdWorld) {
                let (s, w) = make(class, &scene_config());
                let one = $from_int(1);
                let top = V { x: 0, y: $from_int(4), z: 0 };
                let n = $normalize(V { x: one, y: $sub(0, one), z: 0 });
                let tenth = $from_ratio(1, 10);
                let st = V { x: $mul(n.x, tenth), y: $mul(n.y, tenth), z: $mul(n.z, tenth) };
                let mut d =
                    ParticleDesc { position: top, velocity: V { x: 0, y: 0, z: 0 }, inv_mass: 0, radius: 0, group: 0 };
                let mut prev = ParticleHandle::default();
                // SAFETY: a world and valid pointers.
                unsafe {
                    assert_eq!($particle_add(w, &d, &mut prev), Status::Ok);
                    for i in 1..32 {
                        let f = $from_int(i);
                        d.position = V {
                            x: $add(top.x, $mul(st.x, f)),
                            y: $add(top.y, $mul(st.y, f)),
                            z: $add(top.z, $mul(st.z, f)),
                        };
                        d.inv_mass = $div(one, tenth);
                        let mut p = ParticleHandle::default();
                        assert_eq!($particle_add(w, &d, &mut p), Status::Ok);
                        let mut c = ConstraintHandle::default();
                        assert_eq!($distance_add(w, prev, p, SMOLPBD_DISTANCE_EQUAL, one, &mut c), Status::Ok);
                        prev = p;
                    }
                }
                (s, w)
            }

            #[test]
            fn chain_through_the_abi_equals_the_golden() {
                let g = golden(Scene::Chain, $kind).unwrap();
                assert_eq!(g, $chain_golden, "the header's golden");
                assert_eq!(golden(Scene::Door, $kind), Some($door_golden), "the header's golden");
                for class in $classes {
                    let (_s, w) = chain(class);
                    step(w, Scene::Chain.frames());
                    assert_eq!(hash(w), g, "class {class}");
                }
            }

            #[test]
            fn door_through_the_abi_equals_the_golden() {
                let g = golden(Scene::Door, $kind).unwrap();
                for class in $rigid {
                    let (_s, w) = make(class, &scene_config());
                    let half = $from_ratio(1, 2);
                    let one = $from_int(1);
                    let mut d = core::mem::MaybeUninit::<BodyDesc>::uninit();
                    let mut door = BodyHandle::default();
                    let mut j = core::mem::MaybeUninit::<JointDesc>::uninit();
                    let mut hinge = JointHandle::default();
                    // SAFETY: a world and valid pointers.
                    unsafe {
                        let centre = V { x: half, y: one, z: 0 };
                        let ext = V { x: half, y: one, z: $from_ratio(1, 40) };
                        assert_eq!($cuboid(centre, ext, $from_int(250), d.as_mut_ptr()), Status::Ok);
                        assert_eq!($body_add(w, d.as_ptr(), &mut door), Status::Ok);
                        assert_eq!($joint_desc_default(SMOLPBD_JOINT_HINGE, j.as_mut_ptr()), Status::Ok);
                        let mut jd = j.assume_init();
                        let y = V { x: 0, y: one, z: 0 };
                        assert_eq!($frame_with_axis(V { x: 0, y: one, z: 0 }, y, &mut jd.frame1), Status::Ok);
                        assert_eq!($frame_with_axis(V { x: $sub(0, half), y: 0, z: 0 }, y, &mut jd.frame2), Status::Ok);
                        jd.has_body2 = 1;
                        jd.body2 = door;
                        jd.has_limits = 1;
                        jd.lo = $sub(0, $from_ratio(1, 10));
                        jd.hi = $from_ratio(6, 5);
                        jd.motor.kind = SMOLPBD_MOTOR_VELOCITY;
                        jd.motor.speed = $from_ratio(3, 2);
                        jd.motor.max_effort = $from_int(40);
                        assert_eq!($joint_add(w, &jd, &mut hinge), Status::Ok);
                    }
                    step(w, Scene::Door.frames());
                    assert_eq!(hash(w), g, "class {class}");
                    let mut angle: $bits = 0;
                    // SAFETY: a world, a valid output.
                    assert_eq!(unsafe { $hinge_angle(w, hinge, &mut angle) }, Status::Ok);
                    // The motor holds the door on its 1.2 rad stop (within 0.01 rad).
                    let a = smolpbd::Real::to_f64(crate::scalar::$m::r(angle));
                    assert!((a - 1.2).abs() < 0.01, "hinge angle {a}");
                }
            }

            #[test]
            fn calls_of_another_scalar_are_wrong_scalar_and_change_nothing() {
                let (_s, w) = chain($classes[0]);
                step(w, 5);
                let before = hash(w);
                let p = ParticleHandle { index: 1, generation: 0 };
                let mut x = crate::api_f32::values::Vec3 { x: 7.0, y: 7.0, z: 7.0 };
                let mut m: $bits = 7;
                // SAFETY: a world and valid outputs.
                unsafe {
                    assert_eq!(crate::api_f32::particle::$f32_position(w, p, &mut x), Status::WrongScalar);
                    assert_eq!($inv_mass(w, p, &mut m), Status::Ok);
                    assert_eq!(m, $div($from_int(1), $from_ratio(1, 10)), "the inverse mass as given, exactly");
                    let mut y = V { x: 0, y: 0, z: 0 };
                    assert_eq!($position(w, p, &mut y), Status::Ok);
                    let (_f, f32_world) = {
                        let mut s = Storage::new(SMOLPBD_SMALL_WORLD_BYTES);
                        let mut fw = null_mut();
                        let st = crate::api_f32::world::smolpbd_world_init(
                            s.0.as_mut_ptr().cast(),
                            s.0.len() * 8,
                            SMOLPBD_CLASS_SMALL,
                            null(),
                            &mut fw,
                        );
                        assert_eq!(st, Status::Ok);
                        (s, fw)
                    };
                    let mut z = V { x: 1, y: 2, z: 3 };
                    assert_eq!($position(f32_world, p, &mut z), Status::WrongScalar);
                    assert_eq!((z.x, z.y, z.z), (1, 2, 3), "output unchanged");
                    // A world of this scalar cannot be made by the f32 init, nor an f32 one by this init.
                    let mut s = Storage::new(SMOLPBD_SMALL_Q32_WORLD_BYTES);
                    let mut nw = null_mut();
                    assert_eq!(
                        crate::api_f32::world::smolpbd_world_init(
                            s.0.as_mut_ptr().cast(),
                            s.0.len() * 8,
                            $classes[0],
                            null(),
                            &mut nw
                        ),
                        Status::WrongScalar
                    );
                    assert_eq!(
                        $init(s.0.as_mut_ptr().cast(), s.0.len() * 8, SMOLPBD_CLASS_SMALL, null(), &mut nw),
                        Status::WrongScalar
                    );
                    assert!(nw.is_null() && s.0.iter().all(|&b| b == 0), "nothing written");
                }
                assert_eq!(x.x, 7.0, "output unchanged");
                assert_eq!(hash(w), before, "world unchanged");
            }
        }
    };
}

#[cfg(feature = "q16")]
fixed_tests!(q16, api_q16, ScalarKind::Q16_16, i32,
    [SMOLPBD_CLASS_SMALL_Q16, SMOLPBD_CLASS_MEDIUM_Q16, SMOLPBD_CLASS_MIXED_Q16],
    [SMOLPBD_CLASS_RIGID_Q16, SMOLPBD_CLASS_MIXED_Q16],
    init: smolpbd_world_init_q16, config_default: smolpbd_config_default_q16, vec3: Vec3Q16,
    normalize: smolpbd_vec3_normalize_q16, from_int: smolpbd_q16_from_int, from_ratio: smolpbd_q16_from_ratio,
    add: smolpbd_q16_add, sub: smolpbd_q16_sub, mul: smolpbd_q16_mul, div: smolpbd_q16_div,
    particle_add: smolpbd_particle_add_q16, distance_add: smolpbd_distance_add_q16,
    position: smolpbd_particle_position_q16, inv_mass: smolpbd_particle_inv_mass_q16,
    body_desc_cuboid: smolpbd_body_desc_cuboid_q16, body_add: smolpbd_body_add_q16,
    joint_desc_default: smolpbd_joint_desc_default_q16, frame_with_axis: smolpbd_frame_with_axis_q16,
    joint_add: smolpbd_joint_add_q16, hinge_angle: smolpbd_hinge_angle_q16,
    f32_position: smolpbd_particle_position, goldens: crate::SMOLPBD_CHAIN_GOLDEN_Q16, crate::SMOLPBD_DOOR_GOLDEN_Q16, types: ConfigQ16 ParticleDescQ16 BodyDescQ16 JointDescQ16);

#[cfg(feature = "q32")]
fixed_tests!(q32, api_q32, ScalarKind::Q32_32, i64,
    [SMOLPBD_CLASS_SMALL_Q32, SMOLPBD_CLASS_MEDIUM_Q32, SMOLPBD_CLASS_MIXED_Q32],
    [SMOLPBD_CLASS_RIGID_Q32, SMOLPBD_CLASS_MIXED_Q32],
    init: smolpbd_world_init_q32, config_default: smolpbd_config_default_q32, vec3: Vec3Q32,
    normalize: smolpbd_vec3_normalize_q32, from_int: smolpbd_q32_from_int, from_ratio: smolpbd_q32_from_ratio,
    add: smolpbd_q32_add, sub: smolpbd_q32_sub, mul: smolpbd_q32_mul, div: smolpbd_q32_div,
    particle_add: smolpbd_particle_add_q32, distance_add: smolpbd_distance_add_q32,
    position: smolpbd_particle_position_q32, inv_mass: smolpbd_particle_inv_mass_q32,
    body_desc_cuboid: smolpbd_body_desc_cuboid_q32, body_add: smolpbd_body_add_q32,
    joint_desc_default: smolpbd_joint_desc_default_q32, frame_with_axis: smolpbd_frame_with_axis_q32,
    joint_add: smolpbd_joint_add_q32, hinge_angle: smolpbd_hinge_angle_q32,
    f32_position: smolpbd_particle_position, goldens: crate::SMOLPBD_CHAIN_GOLDEN_Q32, crate::SMOLPBD_DOOR_GOLDEN_Q32, types: ConfigQ32 ParticleDescQ32 BodyDescQ32 JointDescQ32);
