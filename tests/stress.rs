//! Stress tests: inputs far outside the comfortable range. Each asserts the
//! step's contract — no panic, `Ok`, every position and velocity finite,
//! positions inside `config.bounds`, speeds at most `config.max_speed`
//! (relative slack 1e-4 for the rounding of the clamp).

use smolpbd::{Collider, DistanceKind, ParticleDesc, Shape, Stiffness, Vec3, World, WorldConfig};

type W = World<f32, 32, 48, 16, 4>;

fn assert_contract(w: &W, what: &str) {
    let c = w.config();
    for (h, x, _) in w.particles() {
        let v = w.velocity(h).unwrap();
        assert!(x.is_finite() && v.is_finite(), "{what}: non-finite {h:?} x={x:?} v={v:?}");
        for k in x.to_array() {
            assert!(k.abs() <= c.bounds, "{what}: {h:?} at {x:?} outside ±{}", c.bounds);
        }
        assert!(v.length() <= c.max_speed * (1.0 + 1e-4), "{what}: {h:?} speed {} > {}", v.length(), c.max_speed);
    }
}

fn run(w: &mut W, frames: u32, what: &str) {
    for _ in 0..frames {
        w.step().unwrap_or_else(|e| panic!("{what}: step failed: {e:?}"));
        assert_contract(w, what);
    }
}

/// A 4×4 grid of particles joined by distance constraints, on a floor.
fn grid(w: &mut W, at: impl Fn(i32, i32) -> Vec3<f32>, mass: impl Fn(i32) -> f32) {
    let mut hs = Vec::new();
    for i in 0..16 {
        let d = ParticleDesc::new(at(i % 4, i / 4)).with_mass(mass(i)).with_radius(0.05);
        hs.push(w.add_particle(d).unwrap());
    }
    for i in 0..16 {
        for j in [i + 1, i + 4] {
            if j < 16 && (j != i + 1 || i % 4 != 3) {
                w.add_distance_with_rest(hs[i], hs[j], 0.1, DistanceKind::Equal, Stiffness::RIGID).unwrap();
            }
        }
    }
    let floor = Shape::Plane { normal: Vec3::Y, offset: 0.0 };
    w.add_collider(Collider::new(floor)).unwrap();
}

fn spaced(i: i32, j: i32) -> Vec3<f32> {
    Vec3::new(i as f32 * 0.1, 1.0, j as f32 * 0.1)
}

#[test]
fn velocities_of_a_million_metres_per_second_stay_finite_and_clamped() {
    let mut w = W::new(WorldConfig::default());
    grid(&mut w, spaced, |_| 1.0);
    for (k, (h, _, _)) in w.particles().collect::<Vec<_>>().into_iter().enumerate() {
        let s = if k % 2 == 0 { 1e6 } else { -1e6 };
        w.set_velocity(h, Vec3::new(s, -s, s * 0.5)).unwrap();
    }
    run(&mut w, 120, "1e6 m/s");
}

#[test]
fn mass_ratio_of_a_million_to_one_stays_finite() {
    let mut w = W::new(WorldConfig::default());
    grid(&mut w, spaced, |i| if i % 2 == 0 { 1e6 } else { 1.0 });
    run(&mut w, 300, "mass ratio 1e6");
}

#[test]
fn all_particles_at_one_point_separate_without_nan() {
    let mut w = W::new(WorldConfig::default());
    grid(&mut w, |_, _| Vec3::new(0.0, 1.0, 0.0), |_| 1.0);
    run(&mut w, 200, "one point");
}

#[test]
fn every_constraint_degenerate_is_skipped_and_counted() {
    // Rest length 0.1 between coincident particles: no direction to push.
    let mut w = W::new(WorldConfig { gravity: Vec3::ZERO, particle_collisions: false, ..WorldConfig::default() });
    grid(&mut w, |_, _| Vec3::new(0.0, 1.0, 0.0), |_| 1.0);
    let s = w.step().unwrap();
    assert!(s.degenerate_skipped > 0, "coincident particles must count as degenerate: {s:?}");
    assert_contract(&w, "degenerate");
    run(&mut w, 50, "degenerate");
}

#[test]
fn contact_capacity_exceeded_every_frame_drops_and_counts() {
    // 32 particles in a 0.2 m heap with 16 contact slots per substep.
    let mut w = W::new(WorldConfig::default());
    for i in 0..32 {
        let x = Vec3::new((i % 4) as f32 * 0.02, 0.05 + (i / 4) as f32 * 0.02, 0.0);
        w.add_particle(ParticleDesc::new(x).with_radius(0.05)).unwrap();
    }
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: 0.0 })).unwrap();
    for _ in 0..60 {
        let s = w.step().unwrap();
        assert!(s.contacts_dropped > 0, "capacity must overflow every frame: {s:?}");
        assert!(s.contacts_found <= 16 * w.config().substeps, "{s:?}");
        assert_contract(&w, "contact overflow");
    }
}

#[test]
fn ten_times_the_iterations_and_substeps_stays_finite() {
    let c = WorldConfig::<f32>::default();
    let mut w = W::new(WorldConfig { substeps: c.substeps * 10, iterations: c.iterations * 10, ..c });
    grid(&mut w, spaced, |_| 1.0);
    run(&mut w, 30, "10x passes");
}
