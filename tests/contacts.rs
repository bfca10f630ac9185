//! Rigid contacts between bodies and between particles and bodies (issue 4),
//! through the public World API, as physics in every scalar: f32, Q16.16
//! and Q32.32 (issue 5: "the same properties as the f32 tests, with
//! tolerances stated for each scalar").
//!
//! Each physics check is one generic function `fn name<R: Real>()`;
//! `per_scalar!` turns it into a test per scalar (`name::f32`, `name::q16`,
//! `name::q32`), so the slow ones run on separate test threads and a
//! failure names its scalar. Tolerances are picked per scalar with
//! `tol::<R>([f32, Q16, Q32])`, each argued next to it. Measured figures
//! (`--nocapture`) are quoted in the comments; the scenes are set up
//! through `R::from_f64` (host set-up only: the solver never sees a float).

use smolpbd::{BodyDesc, Collider, Material, ParticleDesc, Quat, Real, ScalarKind, Shape, Vec3, World, WorldConfig};

/// Bodies only: 1 particle slot, 8 colliders, 64 bodies, 8 joints, 512 body contacts.
type BodyWorld<R> = World<R, 1, 1, 1, 8, 64, 8, 512>;

use crate::common::per_scalar;

/// The tolerance for `R` from a `[f32, Q16.16, Q32.32]` row.
fn tol<R: Real>(row: [f64; 3]) -> f64 {
    match R::KIND {
        ScalarKind::Q16_16 => row[1],
        ScalarKind::Q32_32 => row[2],
        _ => row[0],
    }
}

/// A scalar from a host constant (set-up only).
fn r<R: Real>(x: f64) -> R {
    R::from_f64(x)
}

fn v3<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
    Vec3::new(r(x), r(y), r(z))
}

/// `|a|` in f64 (measured on the host, not by the scalar under test).
fn len<R: Real>(a: Vec3<R>) -> f64 {
    (a.x.to_f64().powi(2) + a.y.to_f64().powi(2) + a.z.to_f64().powi(2)).sqrt()
}

/// Rotation angle of a (near-)unit quaternion, rad, in f64.
fn angle<R: Real>(q: Quat<R>) -> f64 {
    2.0 * q.w.to_f64().abs().min(1.0).acos()
}

fn name<R: Real>() -> &'static str {
    match R::KIND {
        ScalarKind::Q16_16 => "Q16.16",
        ScalarKind::Q32_32 => "Q32.32",
        _ => "f32",
    }
}

fn zero_g<R: Real>() -> WorldConfig<R> {
    WorldConfig { gravity: Vec3::ZERO, ..WorldConfig::default() }
}

fn ground<R: Real>() -> Collider<R> {
    Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO })
}

/// Two equal spheres meeting head-on at ±1 m/s, no gravity; the x
/// velocities after 1 s.
fn head_on<R: Real>(e: f64, q: Quat<R>) -> (f64, f64) {
    let mut w = BodyWorld::<R>::new(zero_g());
    let m = Material::new(R::ZERO, R::ZERO, r(e));
    let mk = |x: f64, v: f64| {
        BodyDesc::sphere(v3(x, 0.0, 0.0), r(0.1), r(1000.0))
            .unwrap()
            .with_velocity(v3(v, 0.0, 0.0))
            .with_material(m)
            .with_orientation(q)
    };
    let a = w.add_body(mk(-0.5, 1.0)).unwrap();
    let b = w.add_body(mk(0.5, -1.0)).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    (w.body_velocity(a).unwrap().x.to_f64(), w.body_velocity(b).unwrap().x.to_f64())
}

per_scalar!(
    equal_spheres_with_restitution_one_exchange_velocities,
    equal_spheres_with_restitution_zero_stick,
    a_moving_sphere_hands_its_velocity_to_a_resting_one,
    orientation_of_a_sphere_does_not_matter_for_a_head_on_hit,
    deep_initial_overlap_separates_no_faster_than_the_push_speed,
    a_sphere_rests_on_a_sphere_on_the_ground,
    a_particle_lands_on_a_static_sphere_body_and_rests_on_top,
    a_light_particle_rests_on_a_heavy_free_box_without_sinking,
    a_sphere_rolls_down_a_20_degree_incline_at_five_sevenths_g_sin_theta,
    a_box_sliding_on_the_ground_stops_within_v_squared_over_2_mu_g,
    a_stack_of_ten_boxes_stands_for_ten_seconds,
    a_pyramid_of_55_boxes_stands_for_ten_seconds,
    a_fast_small_sphere_does_not_tunnel_through_a_thin_box,
    touching_coincident_and_nested_shapes_give_finite_states,
);

fn equal_spheres_with_restitution_one_exchange_velocities<R: Real>() {
    // e = 1, equal masses: the velocities swap, ±1 m/s → ∓1 m/s (1 %, issue 4).
    let (va, vb) = head_on::<R>(1.0, Quat::IDENTITY);
    let t = tol::<R>([0.01, 0.01, 0.01]);
    eprintln!("{}: e = 1: va {va}, vb {vb}", name::<R>());
    assert!((va + 1.0).abs() < t && (vb - 1.0).abs() < t, "{}: va {va}, vb {vb} (expected −1, +1 ± {t})", name::<R>());
}

fn equal_spheres_with_restitution_zero_stick<R: Real>() {
    // e = 0: perfectly inelastic, both end at rest (the common velocity of
    // equal and opposite momenta), within 1 % of the approach speed.
    let (va, vb) = head_on::<R>(0.0, Quat::IDENTITY);
    let t = tol::<R>([0.01, 0.01, 0.01]);
    eprintln!("{}: e = 0: va {va}, vb {vb}", name::<R>());
    assert!(va.abs() < t && vb.abs() < t, "{}: va {va}, vb {vb} (expected 0, 0 ± {t} m/s)", name::<R>());
}

fn a_moving_sphere_hands_its_velocity_to_a_resting_one<R: Real>() {
    // e = 1, equal masses, one at rest: the mover stops and the other leaves
    // at its speed (Newton's cradle), 1 %.
    let mut w = BodyWorld::<R>::new(zero_g());
    let m = Material::new(R::ZERO, R::ZERO, R::ONE);
    let a = BodyDesc::sphere(v3(-0.5, 0.0, 0.0), r(0.1), r(1000.0)).unwrap().with_velocity(v3(2.0, 0.0, 0.0));
    let b = BodyDesc::sphere(Vec3::ZERO, r(0.1), r(1000.0)).unwrap();
    let a = w.add_body(a.with_material(m)).unwrap();
    let b = w.add_body(b.with_material(m)).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let (va, vb) = (w.body_velocity(a).unwrap().x.to_f64(), w.body_velocity(b).unwrap().x.to_f64());
    let t = tol::<R>([0.02, 0.02, 0.02]);
    eprintln!("{}: va {va}, vb {vb}", name::<R>());
    assert!(va.abs() < t && (vb - 2.0).abs() < t, "{}: va {va}, vb {vb} (expected 0, 2 ± {t})", name::<R>());
}

fn orientation_of_a_sphere_does_not_matter_for_a_head_on_hit<R: Real>() {
    // The same e = 1 exchange with both spheres rotated by 0.7 rad about z:
    // the result equals the unrotated run within 1e-4 m/s (f32 measured
    // 1.5e-5: rounding of the rotated contact points; a sphere's contact
    // depends on its centre only).
    let q = Quat::from_axis_angle(Vec3::Z, r(0.7));
    let (va, vb) = head_on::<R>(1.0, q);
    let (ra, rb) = head_on::<R>(1.0, Quat::IDENTITY);
    let t = tol::<R>([1e-4, 1e-4, 1e-4]);
    eprintln!("{}: rotated {va}, {vb} vs {ra}, {rb}", name::<R>());
    assert!((va - ra).abs() < t && (vb - rb).abs() < t, "{}: rotated {va}, {vb} vs {ra}, {rb}", name::<R>());
}

fn deep_initial_overlap_separates_no_faster_than_the_push_speed<R: Real>() {
    // Two spheres of radius 0.5 placed with centres 0.2 m apart (0.8 m of
    // overlap), no gravity: they separate over several frames at the rate
    // `contact_push_speed` (3 m/s) allows. The rate is measured from the
    // positions, frame to frame (the bodies' velocities end each frame at
    // zero: the depenetration is not a bounce, restitution 0 takes the
    // normal velocity out): it never exceeds the clamp by more than 1 %, and
    // reaches at least 90 % of it (so the clamp, not something slower, is
    // what limits it; 0.8 m at 3 m/s is ~16 frames). After 1 s they are
    // apart (separation ≥ −1 mm) and at rest (< 1 mm/s).
    let mut w = BodyWorld::<R>::new(zero_g());
    let a = w.add_body(BodyDesc::sphere(v3(-0.1, 0.0, 0.0), r(0.5), r(1000.0)).unwrap()).unwrap();
    let b = w.add_body(BodyDesc::sphere(v3(0.1, 0.0, 0.0), r(0.5), r(1000.0)).unwrap()).unwrap();
    let config = zero_g::<R>();
    let (push, dt) = (config.contact_push_speed.to_f64(), config.dt.to_f64());
    let gap = |w: &BodyWorld<R>| len(w.body_position(b).unwrap() - w.body_position(a).unwrap()) - 1.0;
    let (mut fastest, mut last) = (0.0f64, gap(&w));
    for _ in 0..60 {
        w.step().unwrap();
        let now = gap(&w);
        fastest = fastest.max((now - last) / dt);
        last = now;
    }
    let v = len(w.body_velocity(a).unwrap()).max(len(w.body_velocity(b).unwrap()));
    eprintln!("{}: fastest separation {fastest} m/s, gap {last} m, |v| {v}", name::<R>());
    assert!(fastest <= push * 1.01, "{}: separated at {fastest} m/s (clamp {push})", name::<R>());
    assert!(fastest >= push * 0.9, "{}: separated at only {fastest} m/s (clamp {push})", name::<R>());
    assert!(last >= -1e-3, "{}: still overlapping by {last} m after 1 s", name::<R>());
    assert!(v < 1e-3, "{}: still moving at {v} m/s after 1 s", name::<R>());
}

fn a_sphere_rests_on_a_sphere_on_the_ground<R: Real>() {
    // Two spheres stacked on the ground, the top one offset by nothing:
    // after 5 s the top sphere's centre is at 3 r within 1 mm (no sinking,
    // no bouncing) and nothing moves faster than 1 cm/s.
    let mut w = BodyWorld::<R>::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(ground()).unwrap();
    let rad = 0.25;
    let _low = w.add_body(BodyDesc::sphere(v3(0.0, rad, 0.0), r(rad), r(1000.0)).unwrap()).unwrap();
    let top = w.add_body(BodyDesc::sphere(v3(0.0, 3.0 * rad + 0.01, 0.0), r(rad), r(1000.0)).unwrap()).unwrap();
    for _ in 0..300 {
        w.step().unwrap();
    }
    let y = w.body_position(top).unwrap().y.to_f64();
    let v = len(w.body_velocity(top).unwrap());
    let (ty, tv) = (tol::<R>([1e-3, 1e-3, 1e-3]), tol::<R>([0.01, 0.01, 0.01]));
    eprintln!("{}: top y {y} (3r = {}), |v| {v}", name::<R>(), 3.0 * rad);
    assert!((y - 3.0 * rad).abs() < ty, "{}: top sphere at {y}, expected {} ± {ty} m", name::<R>(), 3.0 * rad);
    assert!(v < tv, "{}: top sphere moving at {v} m/s", name::<R>());
}

fn a_particle_lands_on_a_static_sphere_body_and_rests_on_top<R: Real>() {
    // A particle of radius 2 cm dropped on a static sphere body of radius
    // 0.5 m: after 2 s it rests on top, its centre 0.52 m above the body's
    // centre within 1 mm.
    type Mixed<R> = World<R, 4, 1, 16, 8, 4, 4, 64>;
    let mut w = Mixed::<R>::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    let body = BodyDesc::fixed(Vec3::ZERO).with_shape(smolpbd::BodyShape::Sphere { radius: r(0.5) });
    w.add_body(body).unwrap();
    let p = w.add_particle(ParticleDesc::new(v3(0.0, 1.0, 0.0)).with_radius(r(0.02))).unwrap();
    for _ in 0..120 {
        w.step().unwrap();
    }
    let y = w.position(p).unwrap().y.to_f64();
    let t = tol::<R>([1e-3, 1e-3, 1e-3]);
    eprintln!("{}: particle y {y}", name::<R>());
    assert!((y - 0.52).abs() < t, "{}: particle at {y}, expected 0.52 ± {t} m", name::<R>());
}

fn a_light_particle_rests_on_a_heavy_free_box_without_sinking<R: Real>() {
    // A 10 g particle of radius 2 cm dropped on a free 2 kg, 0.2 m box
    // resting on the ground: over the second second the particle's centre
    // stays 0.22 m above the ground (the box's top plus its radius) and the
    // box stays down, both within 0.1 mm (6.5 lsb of Q16.16). The contact's
    // multiplier c/(w_body + w_particle) = c/100.5 is below Q16's resolution
    // for any gap under 50 lsb, so the particle's correction, formed as
    // that multiplier times w_p = 100, moved in steps of 100 lsb (1.5 mm)
    // and the particle sank up to 0.73 mm (measured); it is now formed as
    // (w_p/w)·c, and the box's share goes through the fixed-point velocity
    // carry like a joint's. Measured now: f32 and Q32 2e-7 m, Q16 3.2e-5 m
    // (particle) and 2.1e-5 m (box).
    type Mixed<R> = World<R, 4, 1, 16, 8, 4, 4, 64>;
    let mut w = Mixed::<R>::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(ground()).unwrap();
    let b = w.add_body(BodyDesc::cuboid(v3(0.0, 0.1, 0.0), Vec3::splat(r(0.1)), r(250.0)).unwrap()).unwrap();
    let desc = ParticleDesc::new(v3(0.0, 0.3, 0.0)).with_radius(r(0.02)).with_mass(r(0.01));
    let p = w.add_particle(desc).unwrap();
    let (mut worst_p, mut worst_b) = (0.0f64, 0.0f64);
    for f in 0..120 {
        w.step().unwrap();
        if f >= 60 {
            worst_p = worst_p.max((w.position(p).unwrap().y.to_f64() - 0.22).abs());
            worst_b = worst_b.max((w.body_position(b).unwrap().y.to_f64() - 0.1).abs());
        }
    }
    let t = 1e-4;
    eprintln!("{}: particle off 0.22 m by up to {worst_p:.2e} m, box off 0.1 m by {worst_b:.2e} m", name::<R>());
    assert!(worst_p < t, "{}: particle off its rest height by {worst_p} m (± {t})", name::<R>());
    assert!(worst_b < t, "{}: box off its rest height by {worst_b} m (± {t})", name::<R>());
}

fn a_sphere_rolls_down_a_20_degree_incline_at_five_sevenths_g_sin_theta<R: Real>() {
    // A solid sphere on a 20° plane with μ_s = μ_d = 0.6 (above the no-slip
    // threshold (2/7) tan 20° = 0.104) rolls without slipping: its centre
    // accelerates at (5/7) g sin θ = 2.396 m/s² (issue 4: within 5 %), and
    // the contact point's slip speed |v − ω × r n| stays under 2 % of v.
    let theta = 20f64.to_radians();
    let n = v3::<R>(-theta.sin(), theta.cos(), 0.0);
    let mut w = BodyWorld::<R>::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(Collider::new(Shape::Plane { normal: n, offset: R::ZERO }).with_friction(r(0.6), r(0.6))).unwrap();
    let rad = 0.1;
    let s = w.add_body(BodyDesc::sphere(n * r(rad), r(rad), r(1000.0)).unwrap()).unwrap();
    // Down the slope: tangent (−cos θ, −sin θ, 0).
    let down = [-theta.cos(), -theta.sin(), 0.0];
    let nf = [-theta.sin(), theta.cos(), 0.0];
    let mut v_at = [0.0f64; 2];
    let mut worst_slip = 0.0f64;
    for frame in 1..=120 {
        w.step().unwrap();
        let v = w.body_velocity(s).unwrap();
        let om = w.body_angular_velocity(s).unwrap();
        let (v, om) = ([v.x.to_f64(), v.y.to_f64(), v.z.to_f64()], [om.x.to_f64(), om.y.to_f64(), om.z.to_f64()]);
        // Contact point velocity v + ω × (−r n).
        let c = [-rad * nf[0], -rad * nf[1], -rad * nf[2]];
        let cross = [om[1] * c[2] - om[2] * c[1], om[2] * c[0] - om[0] * c[2], om[0] * c[1] - om[1] * c[0]];
        let slip = ((v[0] + cross[0]).powi(2) + (v[1] + cross[1]).powi(2) + (v[2] + cross[2]).powi(2)).sqrt();
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let along = v[0] * down[0] + v[1] * down[1] + v[2] * down[2];
        if frame >= 30 {
            worst_slip = worst_slip.max(slip / speed);
        }
        if frame == 30 {
            v_at[0] = along;
        }
        if frame == 120 {
            v_at[1] = along;
        }
    }
    let a = (v_at[1] - v_at[0]) / 1.5;
    let expected = 5.0 / 7.0 * 9.81 * theta.sin();
    // Relative tolerance of a, and of the slip: 5 % and 2 % in every
    // scalar. f32 and Q32 measure a within 0.1 % and slip 2.8e-4; Q16.16
    // −0.6 % and 0.9 %. The friction that turns the sphere is a positional
    // impulse of m (2/7) g sin θ h² = 1.7e-5 kg·m per substep at 60 Hz × 8,
    // 1.1 lsb, and the translation it gives is 0.27 lsb: before fixed-point
    // bodies kept the velocity below the position lattice
    // (Bodies::update_velocities) that part rounded away every substep and
    // Q16 rolled 14 % too fast (the bound was 20 % then).
    let (ta, ts) = (0.05, 0.02);
    eprintln!("{}: a {a} m/s² (expected {expected}), worst slip {worst_slip}", name::<R>());
    assert!((a - expected).abs() < ta * expected, "{}: a = {a}, expected {expected} ± {ta}", name::<R>());
    assert!(worst_slip < ts, "{}: contact slips at {worst_slip} of v", name::<R>());
}

fn a_box_sliding_on_the_ground_stops_within_v_squared_over_2_mu_g<R: Real>() {
    // A 0.2 m cube launched at 3 m/s along a plane with μ_d = 0.4 stops in
    // v²/(2 μ g) = 1.147 m (issue 4: within 5 %).
    let mut w = BodyWorld::<R>::new(WorldConfig { substeps: 8, iterations: 1, ..WorldConfig::default() });
    w.add_collider(ground().with_friction(r(0.5), r(0.4))).unwrap();
    let h = 0.1;
    let b = w
        .add_body(
            BodyDesc::cuboid(v3(0.0, h, 0.0), Vec3::splat(r(h)), r(500.0)).unwrap().with_velocity(v3(3.0, 0.0, 0.0)),
        )
        .unwrap();
    for _ in 0..180 {
        w.step().unwrap();
    }
    let d = w.body_position(b).unwrap().x.to_f64();
    let speed = len(w.body_velocity(b).unwrap());
    let expected = 9.0 / (2.0 * 0.4 * 9.81);
    let (tv, td) = (tol::<R>([1e-3, 1e-3, 1e-3]), tol::<R>([0.05, 0.05, 0.05]));
    eprintln!("{}: stopped after {d} m (expected {expected}), |v| {speed}", name::<R>());
    assert!(speed < tv, "{}: still moving at {speed} m/s", name::<R>());
    assert!((d - expected).abs() < td * expected, "{}: stopped after {d} m, expected {expected} ± {td}", name::<R>());
}

/// Largest displacement of the top box, largest rotation of any box (rad)
/// and the top box's final position, after `frames` frames of boxes
/// `(centre, half extents)` on the ground.
fn settle<R: Real>(boxes: &[[f64; 3]], half: f64, frames: u32) -> (f64, f64, [f64; 3]) {
    type Pile<R> = World<R, 1, 1, 1, 8, 64, 1, 1024>;
    // 16 substeps: at 8 the top of the 10-box stack drifted 1.0 cm and
    // turned 0.8° in 10 s (measured), at 16 1.5 mm and 0.13° (small steps
    // [SMALL] are what holds a tall stack, not iterations: 8 × 2 gave 3.9 mm).
    let mut w = Box::new(Pile::<R>::new(WorldConfig { substeps: 16, iterations: 1, ..WorldConfig::default() }));
    w.add_collider(ground()).unwrap();
    let hs: Vec<_> = boxes
        .iter()
        .map(|c| w.add_body(BodyDesc::cuboid(v3(c[0], c[1], c[2]), Vec3::splat(r(half)), r(500.0)).unwrap()).unwrap())
        .collect();
    let top = *hs.last().unwrap();
    let start = w.body_position(top).unwrap();
    for _ in 0..frames {
        w.step().unwrap();
    }
    let end = w.body_position(top).unwrap();
    let moved = len(end - start);
    let turned = hs.iter().map(|&h| angle(w.body_orientation(h).unwrap())).fold(0.0, f64::max);
    (moved, turned, [end.x.to_f64(), end.y.to_f64(), end.z.to_f64()])
}

fn a_stack_of_ten_boxes_stands_for_ten_seconds<R: Real>() {
    // Ten 0.5 m cubes stacked face to face, 10 s at 60 Hz: no box turns more
    // than 1° and the top box stays within 1 mm of its height 4.75 m (it
    // neither sinks nor jitters up), in every scalar. Its drift: f32 and
    // Q32 measure 1.5 mm and 0.13°, Q16.16 4.8 mm and 0° (bound 1 cm, issue
    // 4, all three). Before fixed-point bodies kept the velocity below the
    // position lattice (Bodies::update_velocities) Q16's top box crept by
    // whole-lsb steps, 1.5 cm/s at 60 Hz × 16 against a Coulomb budget per
    // substep μ_s g h² of 0.35 lsb: 5.8 cm (the bound was 10 cm then).
    // Regression: before rotations rounded symmetrically
    // (src/body/correction.rs `half`), Q16's ×½ ties toward +∞ spun every
    // box of this stack about the vertical, 77° in 10 s.
    let boxes: Vec<_> = (0..10).map(|k| [0.0, 0.25 + k as f64 * 0.5, 0.0]).collect();
    let (moved, turned, end) = settle::<R>(&boxes, 0.25, 600);
    let (tm, tr, ty) = (0.01, 1.0, 1e-3);
    eprintln!("{}: stack: top moved {moved} m, max rotation {}°, top at {end:?}", name::<R>(), turned.to_degrees());
    assert!(moved < tm, "{}: top box moved {moved} m (bound {tm})", name::<R>());
    assert!(turned.to_degrees() < tr, "{}: a box turned {}°", name::<R>(), turned.to_degrees());
    assert!((end[1] - 4.75).abs() < ty, "{}: top box at height {} (4.75 ± {ty} m)", name::<R>(), end[1]);
}

#[test]
fn the_stack_top_after_five_seconds_stays_near_the_f32_one_in_fixed_point() {
    // The fixed-point-vs-f32 deviation of a contact scene (README, fixed
    // point): the top box of the 10-box stack after 5 s (300 frames), in
    // Q16.16 and Q32.32 against f32. Measured: Q32 5.1 µm (rounding only,
    // bound 0.1 mm); Q16 3.3 mm (bound 1 cm, the stack test's drift bound;
    // 6.3 cm before the fixed-point velocity carry, see the stack test).
    let boxes: Vec<_> = (0..10).map(|k| [0.0, 0.25 + k as f64 * 0.5, 0.0]).collect();
    let reference = settle::<f32>(&boxes, 0.25, 300).2;
    let dist = |p: [f64; 3]| {
        ((p[0] - reference[0]).powi(2) + (p[1] - reference[1]).powi(2) + (p[2] - reference[2]).powi(2)).sqrt()
    };
    let table: [(&str, [f64; 3], f64); 2] = [
        ("Q16.16", settle::<smolpbd::Q16>(&boxes, 0.25, 300).2, 0.01),
        ("Q32.32", settle::<smolpbd::Q32>(&boxes, 0.25, 300).2, 1e-4),
    ];
    for (name, top, bound) in table {
        let d = dist(top);
        eprintln!("stack top after 5 s: {name} {top:?} vs f32 {reference:?}: {d:.3e} m");
        assert!(d < bound, "{name}: top box {d} m from f32's (bound {bound} m)");
    }
}

fn a_pyramid_of_55_boxes_stands_for_ten_seconds<R: Real>() {
    // A pyramid with a base of 10 cubes of 0.5 m (5 mm apart in a row, rows
    // face to face), 10 s: the top box moves less than 1 cm and no box turns
    // more than 1° (issue 4).
    let mut boxes = Vec::new();
    for row in 0..10 {
        let n = 10 - row;
        for k in 0..n {
            let x = (k as f64 - (n - 1) as f64 / 2.0) * 0.505;
            boxes.push([x, 0.25 + row as f64 * 0.5, 0.0]);
        }
    }
    // Measured over 10 s: f32 and Q32 0.21 mm, Q16.16 9.1 mm, all below
    // 0.02°; one bound for all. (Q16 measured 2.2 mm before fixed-point
    // bodies kept their sub-lattice velocity: a resting box's velocity now
    // hovers within one velocity step, ±7 mm/s at 16 substeps, instead of
    // returning to 0 with its position, and the top of the pyramid creeps
    // more, the stack less; the closest this test comes to its bound.) A
    // debug build runs 5 s (the pyramid scene's length, and most of the
    // drift: f32 0.2 mm by then), which keeps the three scalars' debug run
    // near 25 s instead of 50 s on the shared 2-core machine; release
    // runs the full 10 s.
    let frames = if cfg!(debug_assertions) { 300 } else { 600 };
    let (moved, turned, end) = settle::<R>(&boxes, 0.25, frames);
    let (tm, tr) = (0.01, 1.0);
    eprintln!(
        "{}: pyramid after {frames} frames: top moved {moved} m, max rotation {}°, top at {end:?}",
        name::<R>(),
        turned.to_degrees()
    );
    assert!(moved < tm, "{}: top box moved {moved} m", name::<R>());
    assert!(turned.to_degrees() < tr, "{}: a box turned {}°", name::<R>(), turned.to_degrees());
}

fn a_fast_small_sphere_does_not_tunnel_through_a_thin_box<R: Real>() {
    // A sphere of 0.1 m diameter at 20 m/s against a static 0.1 m thick
    // plate, 60 Hz with the default substeps (4: 8.3 cm per substep, more
    // than the plate is thick): it must end on the near side (issue 4).
    let mut w = BodyWorld::<R>::new(zero_g());
    let plate = BodyDesc::fixed(Vec3::ZERO).with_shape(smolpbd::BodyShape::Cuboid { half_extents: v3(0.05, 1.0, 1.0) });
    w.add_body(plate).unwrap();
    for (k, start) in [-1.0f64, -0.93, -0.871, -0.8333].into_iter().enumerate() {
        let s = w
            .add_body(
                BodyDesc::sphere(v3(start, 0.2 * k as f64 - 0.3, 0.0), r(0.05), r(1000.0))
                    .unwrap()
                    .with_velocity(v3(20.0, 0.0, 0.0)),
            )
            .unwrap();
        for _ in 0..30 {
            w.step().unwrap();
        }
        let x = w.body_position(s).unwrap().x.to_f64();
        eprintln!("{}: start {start}: x {x}", name::<R>());
        assert!(x < -0.05, "{}: sphere from {start} ended at x = {x}: through the plate", name::<R>());
        w.remove_body(s).unwrap();
    }
}

fn touching_coincident_and_nested_shapes_give_finite_states<R: Real>() {
    // Every pair of the three shapes placed (a) exactly touching, (b) at the
    // same centre and orientation, (c) one nested inside the other, with and
    // without rotation, 1 m above the ground: over 60 frames every body
    // state stays finite and no body is faster than the push speed plus
    // what 1 s of gravity adds (9.81 m/s) plus 1 m/s.
    use smolpbd::BodyShape;
    let shapes = [
        BodyShape::Sphere { radius: r(0.3) },
        BodyShape::Cuboid { half_extents: v3(0.3, 0.2, 0.1) },
        BodyShape::Capsule { radius: r(0.1), half_height: r(0.3) },
    ];
    let fifth = r::<R>(0.2);
    let small = |s: BodyShape<R>| match s {
        BodyShape::Sphere { radius } => BodyShape::Sphere { radius: radius * fifth },
        BodyShape::Cuboid { half_extents } => BodyShape::Cuboid { half_extents: half_extents * fifth },
        BodyShape::Capsule { radius, half_height } => {
            BodyShape::Capsule { radius: radius * fifth, half_height: half_height * fifth }
        }
    };
    let push = WorldConfig::<R>::default().contact_push_speed.to_f64();
    let axis = v3::<R>(1.0, 2.0, 3.0).normalize();
    for a in shapes {
        for b in shapes {
            for (case, offset, rot, inner) in [
                ("coincident", Vec3::ZERO, Quat::IDENTITY, false),
                ("coincident rotated", Vec3::ZERO, Quat::from_axis_angle(axis, r(0.9)), false),
                ("touching", v3(0.6, 0.0, 0.0), Quat::IDENTITY, false),
                ("nested", v3(0.01, 0.02, 0.0), Quat::from_axis_angle(Vec3::Z, r(0.3)), true),
            ] {
                let mut w = BodyWorld::<R>::new(WorldConfig::default());
                w.add_collider(ground()).unwrap();
                let sb = if inner { small(b) } else { b };
                let mk = |s: BodyShape<R>, x: Vec3<R>, q: Quat<R>| {
                    let props = smolpbd::MassProperties::cuboid(Vec3::splat(r(0.2)), r(500.0)).unwrap();
                    BodyDesc::dynamic(x, props).with_shape(s).with_orientation(q)
                };
                let c = v3(0.0, 1.0, 0.0);
                let ha = w.add_body(mk(a, c, Quat::IDENTITY)).unwrap();
                let hb = w.add_body(mk(sb, c + offset, rot)).unwrap();
                for _ in 0..60 {
                    w.step().unwrap();
                    for h in [ha, hb] {
                        let (x, v) = (w.body_position(h).unwrap(), w.body_velocity(h).unwrap());
                        let fine = x.is_finite() && v.is_finite() && w.body_orientation(h).unwrap().is_finite();
                        assert!(fine, "{}: {a:?} vs {b:?}, {case}: non-finite state", name::<R>());
                        assert!(len(v) < push + 1.0 + 10.0, "{}: {a:?} vs {b:?}, {case}: {v:?} m/s", name::<R>());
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
    // f32 only: fixed point has no NaN or infinity to reject.
    use smolpbd::{BodyShape, Error};
    let mut w = BodyWorld::<f32>::new(WorldConfig::default());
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
