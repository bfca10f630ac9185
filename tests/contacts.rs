//! Rigid contacts between bodies and between particles and bodies (issue 4),
//! through the public World API.
//!
//! Each test states the physical or contractual property it checks and its
//! tolerance; "measured" figures come from `--nocapture` on f32.

use smolpbd::{BodyDesc, Collider, Material, ParticleDesc, Quat, Shape, Vec3, World, WorldConfig};

/// Bodies only: 1 particle slot, 8 colliders, 64 bodies, 8 joints, 512 body contacts.
type BodyWorld = World<f32, 1, 1, 1, 8, 64, 8, 512>;

fn zero_g() -> WorldConfig<f32> {
    WorldConfig { gravity: Vec3::ZERO, ..WorldConfig::default() }
}

fn ground() -> Collider<f32> {
    Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.0 })
}

/// Two equal spheres meeting head-on at ±1 m/s, no gravity; the x
/// velocities after 1 s.
fn head_on(e: f32) -> (f32, f32) {
    let mut w = BodyWorld::new(zero_g());
    let bouncy = Material::new(0.0, 0.0, e);
    let a =
        BodyDesc::sphere(Vec3::new(-0.5, 0.0, 0.0), 0.1, 1000.0).unwrap().with_velocity(Vec3::X).with_material(bouncy);
    let b =
        BodyDesc::sphere(Vec3::new(0.5, 0.0, 0.0), 0.1, 1000.0).unwrap().with_velocity(-Vec3::X).with_material(bouncy);
    let (a, b) = (w.add_body(a).unwrap(), w.add_body(b).unwrap());
    for _ in 0..60 {
        w.step().unwrap();
    }
    (w.body_velocity(a).unwrap().x, w.body_velocity(b).unwrap().x)
}

#[test]
fn equal_spheres_with_restitution_one_exchange_velocities() {
    // e = 1, equal masses: the velocities swap, ±1 m/s → ∓1 m/s (1 %, issue 4).
    let (va, vb) = head_on(1.0);
    eprintln!("e = 1: va {va}, vb {vb}");
    assert!((va + 1.0).abs() < 0.01 && (vb - 1.0).abs() < 0.01, "va {va}, vb {vb} (expected −1, +1 within 1 %)");
}

#[test]
fn equal_spheres_with_restitution_zero_stick() {
    // e = 0: perfectly inelastic, both end at rest (the common velocity of
    // equal and opposite momenta), within 1 % of the approach speed.
    let (va, vb) = head_on(0.0);
    eprintln!("e = 0: va {va}, vb {vb}");
    assert!(va.abs() < 0.01 && vb.abs() < 0.01, "va {va}, vb {vb} (expected 0, 0 within 0.01 m/s)");
}

#[test]
fn a_moving_sphere_hands_its_velocity_to_a_resting_one() {
    // e = 1, equal masses, one at rest: the mover stops and the other leaves
    // at its speed (Newton's cradle), 1 %.
    let mut w = BodyWorld::new(zero_g());
    let m = Material::new(0.0, 0.0, 1.0);
    let a = BodyDesc::sphere(Vec3::new(-0.5, 0.0, 0.0), 0.1, 1000.0).unwrap().with_velocity(Vec3::X * 2.0);
    let b = BodyDesc::sphere(Vec3::ZERO, 0.1, 1000.0).unwrap();
    let a = w.add_body(a.with_material(m)).unwrap();
    let b = w.add_body(b.with_material(m)).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let (va, vb) = (w.body_velocity(a).unwrap().x, w.body_velocity(b).unwrap().x);
    eprintln!("va {va}, vb {vb}");
    assert!(va.abs() < 0.02 && (vb - 2.0).abs() < 0.02, "va {va}, vb {vb} (expected 0, 2 within 1 %)");
}

#[test]
fn deep_initial_overlap_separates_no_faster_than_the_push_speed() {
    // Two spheres of radius 0.5 placed with centres 0.2 m apart (0.8 m of
    // overlap), no gravity: they separate over several frames, and their
    // speed never exceeds `contact_push_speed` (3 m/s) by more than 1 %;
    // after 1 s they are apart (separation ≥ −1 mm).
    let mut w = BodyWorld::new(zero_g());
    let a = w.add_body(BodyDesc::sphere(Vec3::new(-0.1, 0.0, 0.0), 0.5, 1000.0).unwrap()).unwrap();
    let b = w.add_body(BodyDesc::sphere(Vec3::new(0.1, 0.0, 0.0), 0.5, 1000.0).unwrap()).unwrap();
    let push = WorldConfig::<f32>::default().contact_push_speed;
    let mut fastest = 0.0f32;
    for _ in 0..60 {
        w.step().unwrap();
        fastest = fastest.max(w.body_velocity(a).unwrap().length()).max(w.body_velocity(b).unwrap().length());
    }
    let gap = (w.body_position(b).unwrap() - w.body_position(a).unwrap()).length() - 1.0;
    eprintln!("fastest {fastest} m/s, gap {gap} m");
    assert!(fastest <= push * 1.01, "separated at {fastest} m/s (clamp {push})");
    assert!(gap >= -1e-3, "still overlapping by {gap} m after 1 s");
}

#[test]
fn a_sphere_rests_on_a_sphere_on_the_ground() {
    // Two spheres stacked on the ground, the top one offset by nothing:
    // after 5 s the top sphere's centre is at 3 r within 1 mm (no sinking,
    // no bouncing) and nothing moves faster than 1 cm/s.
    let mut w = BodyWorld::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(ground()).unwrap();
    let r = 0.25;
    let _low = w.add_body(BodyDesc::sphere(Vec3::new(0.0, r, 0.0), r, 1000.0).unwrap()).unwrap();
    let top = w.add_body(BodyDesc::sphere(Vec3::new(0.0, 3.0 * r + 0.01, 0.0), r, 1000.0).unwrap()).unwrap();
    for _ in 0..300 {
        w.step().unwrap();
    }
    let y = w.body_position(top).unwrap().y;
    let v = w.body_velocity(top).unwrap().length();
    eprintln!("top y {y} (3r = {}), |v| {v}", 3.0 * r);
    assert!((y - 3.0 * r).abs() < 1e-3, "top sphere at {y}, expected {} ± 1 mm", 3.0 * r);
    assert!(v < 0.01, "top sphere moving at {v} m/s");
}

#[test]
fn a_particle_lands_on_a_static_sphere_body_and_rests_on_top() {
    // A particle of radius 2 cm dropped on a static sphere body of radius
    // 0.5 m: after 2 s it rests on top, its centre 0.52 m above the body's
    // centre within 1 mm.
    type Mixed = World<f32, 4, 1, 16, 8, 4, 4, 64>;
    let mut w = Mixed::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    let body = BodyDesc::fixed(Vec3::ZERO).with_shape(smolpbd::BodyShape::Sphere { radius: 0.5 });
    w.add_body(body).unwrap();
    let p = w.add_particle(ParticleDesc::new(Vec3::new(0.0, 1.0, 0.0)).with_radius(0.02)).unwrap();
    for _ in 0..120 {
        w.step().unwrap();
    }
    let y = w.position(p).unwrap().y;
    eprintln!("particle y {y}");
    assert!((y - 0.52).abs() < 1e-3, "particle at {y}, expected 0.52 ± 1 mm");
}

#[test]
fn orientation_of_a_sphere_does_not_matter_for_a_head_on_hit() {
    // The same e = 1 exchange with both spheres rotated by 0.7 rad about z:
    // the result equals the unrotated run within 1e-4 m/s (measured 1.5e-5: rounding of the rotated contact points; a sphere's
    // contact depends on its centre only).
    let mut w = BodyWorld::new(zero_g());
    let q = Quat::from_axis_angle(Vec3::Z, 0.7);
    let m = Material::new(0.0, 0.0, 1.0);
    let mk = |x: f32, v: f32| {
        BodyDesc::sphere(Vec3::new(x, 0.0, 0.0), 0.1, 1000.0).unwrap().with_velocity(Vec3::X * v).with_material(m)
    };
    let a = w.add_body(mk(-0.5, 1.0).with_orientation(q)).unwrap();
    let b = w.add_body(mk(0.5, -1.0).with_orientation(q)).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let (va, vb) = (w.body_velocity(a).unwrap().x, w.body_velocity(b).unwrap().x);
    let (ra, rb) = head_on(1.0);
    assert!((va - ra).abs() < 1e-4 && (vb - rb).abs() < 1e-4, "rotated {va}, {vb} vs {ra}, {rb}");
}

#[test]
fn a_sphere_rolls_down_a_20_degree_incline_at_five_sevenths_g_sin_theta() {
    // A solid sphere on a 20° plane with μ_s = μ_d = 0.6 (above the no-slip
    // threshold (2/7) tan 20° = 0.104) rolls without slipping: its centre
    // accelerates at (5/7) g sin θ = 2.396 m/s² (issue 4: within 5 %), and
    // the contact point's slip speed |v − ω × r n| stays under 2 % of v.
    let theta = 20f32.to_radians();
    let n = Vec3::new(-theta.sin(), theta.cos(), 0.0);
    let mut w = BodyWorld::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(Collider::new(Shape::Plane { normal: n, offset: 0.0 }).with_friction(0.6, 0.6)).unwrap();
    let r = 0.1;
    let s = w.add_body(BodyDesc::sphere(n * r, r, 1000.0).unwrap()).unwrap();
    // Down the slope: tangent (−cos θ, −sin θ, 0).
    let down = Vec3::new(-theta.cos(), -theta.sin(), 0.0);
    let mut v_at = [0.0f32; 2];
    let mut worst_slip = 0.0f32;
    for frame in 1..=120 {
        w.step().unwrap();
        let v = w.body_velocity(s).unwrap();
        let om = w.body_angular_velocity(s).unwrap();
        let slip = (v + om.cross(-n * r)).length();
        if frame >= 30 {
            worst_slip = worst_slip.max(slip / v.length());
        }
        if frame == 30 {
            v_at[0] = v.dot(down);
        }
        if frame == 120 {
            v_at[1] = v.dot(down);
        }
    }
    let a = (v_at[1] - v_at[0]) / 1.5;
    let expected = 5.0 / 7.0 * 9.81 * theta.sin();
    eprintln!("a {a} m/s² (expected {expected}), worst slip {worst_slip}");
    assert!((a - expected).abs() < 0.05 * expected, "a = {a}, expected {expected} ± 5 %");
    assert!(worst_slip < 0.02, "contact slips at {worst_slip} of v");
}

#[test]
fn a_box_sliding_on_the_ground_stops_within_v_squared_over_2_mu_g() {
    // A 0.2 m cube launched at 3 m/s along a plane with μ_d = 0.4 stops in
    // v²/(2 μ g) = 1.147 m (issue 4: within 5 %).
    let mut w = BodyWorld::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(ground().with_friction(0.5, 0.4)).unwrap();
    let h = 0.1;
    let b = w
        .add_body(BodyDesc::cuboid(Vec3::new(0.0, h, 0.0), Vec3::splat(h), 500.0).unwrap().with_velocity(Vec3::X * 3.0))
        .unwrap();
    for _ in 0..180 {
        w.step().unwrap();
    }
    let d = w.body_position(b).unwrap().x;
    let expected = 9.0 / (2.0 * 0.4 * 9.81);
    eprintln!("stopped after {d} m (expected {expected})");
    assert!(w.body_velocity(b).unwrap().length() < 1e-3, "still moving");
    assert!((d - expected).abs() < 0.05 * expected, "stopped after {d} m, expected {expected} ± 5 %");
}

/// Largest displacement of the top box and largest rotation of any box (rad)
/// after `frames` frames of boxes `(centre, half extents)` on the ground.
fn settle(boxes: &[Vec3<f32>], half: Vec3<f32>, frames: u32) -> (f32, f32) {
    type Pile = World<f32, 1, 1, 1, 8, 64, 1, 1024>;
    // 16 substeps: at 8 the top of the 10-box stack drifted 1.0 cm and
    // turned 0.8° in 10 s (measured), at 16 1.5 mm and 0.13° (small steps
    // [SMALL] are what holds a tall stack, not iterations: 8 × 2 gave 3.9 mm).
    let mut w = Box::new(Pile::new(WorldConfig { substeps: 16, iterations: 1, ..WorldConfig::default() }));
    w.add_collider(ground()).unwrap();
    let hs: Vec<_> = boxes.iter().map(|&c| w.add_body(BodyDesc::cuboid(c, half, 500.0).unwrap()).unwrap()).collect();
    let top = *hs.last().unwrap();
    let start = w.body_position(top).unwrap();
    for _ in 0..frames {
        w.step().unwrap();
    }
    let moved = (w.body_position(top).unwrap() - start).length();
    let turned = hs.iter().map(|&h| 2.0 * w.body_orientation(h).unwrap().w.abs().min(1.0).acos()).fold(0.0, f32::max);
    (moved, turned)
}

#[test]
fn a_stack_of_ten_boxes_stands_for_ten_seconds() {
    // Ten 0.5 m cubes stacked face to face, 10 s at 60 Hz: the top box moves
    // less than 1 cm and no box turns more than 1° (issue 4).
    let half = Vec3::splat(0.25);
    let boxes: Vec<_> = (0..10).map(|k| Vec3::new(0.0, 0.25 + k as f32 * 0.5, 0.0)).collect();
    let (moved, turned) = settle(&boxes, half, 600);
    eprintln!("stack: top moved {moved} m, max rotation {}°", turned.to_degrees());
    assert!(moved < 0.01, "top box moved {moved} m");
    assert!(turned.to_degrees() < 1.0, "a box turned {}°", turned.to_degrees());
}

#[test]
fn a_pyramid_of_55_boxes_stands_for_ten_seconds() {
    // A pyramid with a base of 10 cubes of 0.5 m (5 mm apart in a row, rows
    // face to face), 10 s: the top box moves less than 1 cm and no box turns
    // more than 1° (issue 4).
    let half = Vec3::splat(0.25);
    let mut boxes = Vec::new();
    for row in 0..10 {
        let n = 10 - row;
        for k in 0..n {
            let x = (k as f32 - (n - 1) as f32 / 2.0) * 0.505;
            boxes.push(Vec3::new(x, 0.25 + row as f32 * 0.5, 0.0));
        }
    }
    let (moved, turned) = settle(&boxes, half, 600);
    eprintln!("pyramid: top moved {moved} m, max rotation {}°", turned.to_degrees());
    assert!(moved < 0.01, "top box moved {moved} m");
    assert!(turned.to_degrees() < 1.0, "a box turned {}°", turned.to_degrees());
}

#[test]
fn a_fast_small_sphere_does_not_tunnel_through_a_thin_box() {
    // A sphere of 0.1 m diameter at 20 m/s against a static 0.1 m thick
    // plate, 60 Hz with the default substeps (4: 8.3 cm per substep, more
    // than the plate is thick): it must end on the near side (issue 4).
    let mut w = BodyWorld::new(zero_g());
    let plate =
        BodyDesc::fixed(Vec3::ZERO).with_shape(smolpbd::BodyShape::Cuboid { half_extents: Vec3::new(0.05, 1.0, 1.0) });
    w.add_body(plate).unwrap();
    for (k, start) in [-1.0f32, -0.93, -0.871, -0.8333].into_iter().enumerate() {
        let s = w
            .add_body(
                BodyDesc::sphere(Vec3::new(start, 0.2 * k as f32 - 0.3, 0.0), 0.05, 1000.0)
                    .unwrap()
                    .with_velocity(Vec3::X * 20.0),
            )
            .unwrap();
        for _ in 0..30 {
            w.step().unwrap();
        }
        let x = w.body_position(s).unwrap().x;
        eprintln!("start {start}: x {x}");
        assert!(x < -0.05, "sphere from {start} ended at x = {x}: through the plate");
        w.remove_body(s).unwrap();
    }
}

#[test]
fn touching_coincident_and_nested_shapes_give_finite_states() {
    // Every pair of the three shapes placed (a) exactly touching, (b) at the
    // same centre and orientation, (c) one nested inside the other, with and
    // without rotation, 1 m above the ground: over 60 frames every body
    // state stays finite and no body is faster than the push speed plus
    // what 1 s of gravity adds (9.81 m/s) plus 1 m/s.
    use smolpbd::BodyShape;
    let shapes = [
        BodyShape::Sphere { radius: 0.3 },
        BodyShape::Cuboid { half_extents: Vec3::new(0.3, 0.2, 0.1) },
        BodyShape::Capsule { radius: 0.1, half_height: 0.3 },
    ];
    let small = |s: BodyShape<f32>| match s {
        BodyShape::Sphere { radius } => BodyShape::Sphere { radius: radius * 0.2 },
        BodyShape::Cuboid { half_extents } => BodyShape::Cuboid { half_extents: half_extents * 0.2 },
        BodyShape::Capsule { radius, half_height } => {
            BodyShape::Capsule { radius: radius * 0.2, half_height: half_height * 0.2 }
        }
    };
    let push = WorldConfig::<f32>::default().contact_push_speed;
    for a in shapes {
        for b in shapes {
            for (case, offset, rot, inner) in [
                ("coincident", Vec3::ZERO, Quat::IDENTITY, false),
                (
                    "coincident rotated",
                    Vec3::ZERO,
                    Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.9),
                    false,
                ),
                ("touching", Vec3::new(0.6, 0.0, 0.0), Quat::IDENTITY, false),
                ("nested", Vec3::new(0.01, 0.02, 0.0), Quat::from_axis_angle(Vec3::Z, 0.3), true),
            ] {
                let mut w = BodyWorld::new(WorldConfig::default());
                w.add_collider(ground()).unwrap();
                let sb = if inner { small(b) } else { b };
                let mk = |s: BodyShape<f32>, x: Vec3<f32>, q: Quat<f32>| {
                    let props = smolpbd::MassProperties::cuboid(Vec3::splat(0.2), 500.0).unwrap();
                    BodyDesc::dynamic(x, props).with_shape(s).with_orientation(q)
                };
                let c = Vec3::new(0.0, 1.0, 0.0);
                let ha = w.add_body(mk(a, c, Quat::IDENTITY)).unwrap();
                let hb = w.add_body(mk(sb, c + offset, rot)).unwrap();
                for _ in 0..60 {
                    w.step().unwrap();
                    for h in [ha, hb] {
                        let (x, v) = (w.body_position(h).unwrap(), w.body_velocity(h).unwrap());
                        let fine = x.is_finite() && v.is_finite() && w.body_orientation(h).unwrap().is_finite();
                        assert!(fine, "{a:?} vs {b:?}, {case}: non-finite state");
                        assert!(v.length() < push + 1.0 + 10.0, "{a:?} vs {b:?}, {case}: {v:?} m/s");
                    }
                }
            }
        }
    }
}

#[test]
fn degenerate_shapes_and_bad_materials_are_rejected_and_change_nothing() {
    // Zero or negative extents, non-finite sizes, negative friction,
    // restitution outside [0, 1] and NaN coefficients: `add_body` returns the
    // error and the world's state hash is unchanged (issue 4, bad input).
    use smolpbd::{BodyShape, Error};
    let mut w = BodyWorld::new(WorldConfig::default());
    w.add_body(BodyDesc::sphere(Vec3::Y, 0.1, 1000.0).unwrap()).unwrap();
    let ok = BodyDesc::dynamic(Vec3::ZERO, smolpbd::MassProperties::cuboid(Vec3::splat(0.1), 500.0).unwrap());
    let cases: [(&str, BodyDesc<f32>, Error); 10] = [
        ("zero radius", ok.with_shape(BodyShape::Sphere { radius: 0.0 }), Error::InvalidSize),
        ("negative radius", ok.with_shape(BodyShape::Sphere { radius: -1.0 }), Error::InvalidSize),
        (
            "zero extent",
            ok.with_shape(BodyShape::Cuboid { half_extents: Vec3::new(0.1, 0.0, 0.1) }),
            Error::InvalidSize,
        ),
        (
            "negative extent",
            ok.with_shape(BodyShape::Cuboid { half_extents: Vec3::new(0.1, 0.1, -0.1) }),
            Error::InvalidSize,
        ),
        (
            "NaN extent",
            ok.with_shape(BodyShape::Cuboid { half_extents: Vec3::new(f32::NAN, 0.1, 0.1) }),
            Error::NonFinite,
        ),
        (
            "negative capsule height",
            ok.with_shape(BodyShape::Capsule { radius: 0.1, half_height: -0.2 }),
            Error::InvalidSize,
        ),
        (
            "infinite capsule radius",
            ok.with_shape(BodyShape::Capsule { radius: f32::INFINITY, half_height: 0.2 }),
            Error::NonFinite,
        ),
        ("negative friction", ok.with_material(Material::new(-0.1, 0.3, 0.0)), Error::InvalidConfig),
        ("restitution above 1", ok.with_material(Material::new(0.5, 0.3, 1.5)), Error::InvalidConfig),
        ("NaN restitution", ok.with_material(Material::new(0.5, 0.3, f32::NAN)), Error::NonFinite),
    ];
    for (name, desc, want) in cases {
        let before = w.state_hash();
        assert_eq!(w.add_body(desc).map(drop), Err(want), "{name}");
        assert_eq!(w.state_hash(), before, "{name}: the world changed");
    }
}
