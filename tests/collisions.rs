//! Collisions: static colliders, particle pairs, friction and restitution.
//!
//! Each test states its tolerance next to the assertion. Units: m, s, kg.

use smolpbd::collision::{pair_reach, ContactTarget};
use smolpbd::{Collider, Error, ParticleDesc, Quat, Shape, Vec3, World, WorldConfig};

type V = Vec3<f32>;
type Small = World<f32, 16, 4, 64, 4>;

const G: f32 = 9.81;

fn v(x: f32, y: f32, z: f32) -> V {
    V::new(x, y, z)
}

fn ground() -> Shape<f32> {
    Shape::Plane { normal: V::Y, offset: 0.0 }
}

fn frictionless() -> WorldConfig<f32> {
    WorldConfig { static_friction: 0.0, dynamic_friction: 0.0, ..WorldConfig::default() }
}

/// A deterministic generator for random configurations (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / ((1u64 << 24) as f32)
    }
}

// ----- validation ----------------------------------------------------------

#[test]
fn add_collider_rejects_bad_shapes_and_materials_and_leaves_world_unchanged() {
    let mut w = Small::new(WorldConfig::default());
    w.add_particle(ParticleDesc::new(v(0.0, 1.0, 0.0))).unwrap();
    let before = w.state_hash();
    let q = Quat::IDENTITY;
    let table: [(Collider<f32>, Error); 13] = [
        (Collider::new(Shape::Plane { normal: V::ZERO, offset: 0.0 }), Error::InvalidSize),
        (Collider::new(Shape::Plane { normal: v(f32::NAN, 1.0, 0.0), offset: 0.0 }), Error::NonFinite),
        (Collider::new(Shape::Plane { normal: V::Y, offset: f32::INFINITY }), Error::NonFinite),
        (Collider::new(Shape::Sphere { center: V::ZERO, radius: 0.0 }), Error::InvalidSize),
        (Collider::new(Shape::Sphere { center: V::ZERO, radius: -1.0 }), Error::InvalidSize),
        (
            Collider::new(Shape::Box { center: V::ZERO, rotation: q, half_extents: v(1.0, 0.0, 1.0) }),
            Error::InvalidSize,
        ),
        (
            Collider::new(Shape::Box {
                center: V::ZERO,
                rotation: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
                half_extents: V::ONE,
            }),
            Error::InvalidSize,
        ),
        (
            Collider::new(Shape::Box {
                center: V::ZERO,
                rotation: Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0),
                half_extents: V::ONE,
            }),
            Error::NonFinite,
        ),
        (Collider::new(Shape::Capsule { a: V::ZERO, b: V::X, radius: 0.0 }), Error::InvalidSize),
        (Collider::new(Shape::Capsule { a: V::ZERO, b: v(f32::INFINITY, 0.0, 0.0), radius: 1.0 }), Error::NonFinite),
        (Collider::new(ground()).with_friction(-0.1, 0.1), Error::InvalidConfig),
        (Collider::new(ground()).with_restitution(1.5), Error::InvalidConfig),
        (Collider::new(ground()).with_restitution(f32::NAN), Error::NonFinite),
    ];
    for (c, want) in table {
        assert_eq!(w.add_collider(c), Err(want), "{c:?}");
        assert_eq!(w.state_hash(), before, "a rejected collider must not change the world: {c:?}");
    }
}

#[test]
fn non_unit_box_rotation_is_normalised_on_insertion() {
    let mut w = Small::new(WorldConfig::default());
    let q = Quat::from_xyzw(0.0, 1.0, 0.0, 1.0); // |q| = √2: 90° about y once normalised
    let h = w.add_collider(Collider::new(Shape::Box { center: V::ZERO, rotation: q, half_extents: V::ONE })).unwrap();
    let Shape::Box { rotation, .. } = w.collider(h).unwrap().shape else { panic!("box expected") };
    // Tolerance: 1e-6 (f32 rounding of the normalisation).
    assert!((rotation.length() - 1.0).abs() < 1e-6, "{rotation:?}");
    assert!((rotation.y - core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
}

// ----- resting contact and robustness ---------------------------------------

/// (shape, particle start, gap of the particle surface to the shape surface).
type ShapeCase<'a> = (Shape<f32>, V, &'a dyn Fn(V) -> f32);

/// Signed distance from a point to the segment a–b, minus the capsule radius.
fn capsule_gap(x: V, a: V, b: V, r: f32) -> f32 {
    let ab = b - a;
    let t = ((x - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (x - (a + ab * t)).length() - r
}

#[test]
fn particle_resting_on_each_shape_does_not_penetrate_after_two_seconds() {
    let r = 0.05;
    let q = Quat::from_axis_angle(V::Y, 0.5).scale(2.0); // non-unit on purpose; top face stays up
    let (a, b) = (v(-0.5, 0.0, 0.0), v(0.5, 0.0, 0.0));
    // (shape, start, gap of the particle surface to the shape surface)
    let table: [ShapeCase; 4] = [
        (ground(), v(0.3, r, -0.2), &|x: V| x.y - r),
        (Shape::Sphere { center: V::ZERO, radius: 0.5 }, v(0.0, 0.5 + r, 0.0), &|x: V| x.length() - 0.5 - r),
        (
            Shape::Box { center: V::ZERO, rotation: q, half_extents: v(0.5, 0.25, 0.4) },
            v(0.1, 0.25 + r, 0.05),
            &|x: V| x.y - 0.25 - r,
        ),
        (Shape::Capsule { a, b, radius: 0.2 }, v(0.1, 0.2 + r, 0.0), &move |x: V| capsule_gap(x, a, b, 0.2) - r),
    ];
    for (shape, start, gap) in table {
        let mut w = Small::new(WorldConfig::default());
        w.add_collider(Collider::new(shape)).unwrap();
        let p = w.add_particle(ParticleDesc::new(start).with_radius(r)).unwrap();
        for _ in 0..120 {
            w.step().unwrap();
        }
        let x = w.position(p).unwrap();
        // Tolerance: 1 mm of penetration, and it stays where it was put (1 mm).
        assert!(gap(x) > -1e-3, "{shape:?}: penetration {} m", -gap(x));
        assert!((x - start).length() < 1e-3, "{shape:?}: drifted to {x:?}");
    }
}

#[test]
fn particle_inside_a_shape_gets_pushed_out_with_a_finite_normal() {
    let r = 0.05;
    let zero_g = WorldConfig { gravity: V::ZERO, ..WorldConfig::default() };
    let (a, b) = (v(-0.5, 0.0, 0.0), v(0.5, 0.0, 0.0));
    // (shape, start inside (at the centre / on the axis), gap function)
    let table: [ShapeCase; 4] = [
        (Shape::Sphere { center: v(1.0, 2.0, 3.0), radius: 0.5 }, v(1.0, 2.0, 3.0), &|x: V| {
            (x - v(1.0, 2.0, 3.0)).length() - 0.5 - r
        }),
        (Shape::Capsule { a, b, radius: 0.2 }, v(0.1, 0.0, 0.0), &move |x: V| capsule_gap(x, a, b, 0.2) - r),
        (Shape::Capsule { a: V::ZERO, b: V::ZERO, radius: 0.2 }, V::ZERO, &|x: V| x.length() - 0.2 - r),
        (Shape::Box { center: V::ZERO, rotation: Quat::IDENTITY, half_extents: v(0.3, 0.2, 0.4) }, V::ZERO, &|x: V| {
            // Pushed out through the nearest face (y, half extent 0.2).
            x.y.abs() - 0.2 - r
        }),
    ];
    for (shape, start, gap) in table {
        let mut w = Small::new(zero_g);
        w.add_collider(Collider::new(shape)).unwrap();
        let p = w.add_particle(ParticleDesc::new(start).with_radius(r)).unwrap();
        w.step().unwrap();
        let x = w.position(p).unwrap();
        let vel = w.velocity(p).unwrap();
        assert!(x.is_finite() && vel.is_finite(), "{shape:?}: {x:?} {vel:?}");
        // Tolerance: out within 1 µm after one step (the correction is exact),
        // and the push-out does not turn into a launch speed (restitution
        // clamps the normal velocity to max(−e v̄_n, 0) = 0): 1 mm/s.
        assert!(gap(x) > -1e-6, "{shape:?}: still {} m inside", -gap(x));
        assert!(vel.length() < 1e-3, "{shape:?}: launched at {vel:?}");
    }
}

#[test]
fn coincident_particles_separate_without_nan() {
    let mut w: World<f32, 8, 1, 64, 1> = World::new(WorldConfig::default());
    w.add_collider(Collider::new(ground())).unwrap();
    let hs: Vec<_> =
        (0..8).map(|_| w.add_particle(ParticleDesc::new(v(0.0, 1.0, 0.0)).with_radius(0.05)).unwrap()).collect();
    for _ in 0..120 {
        w.step().unwrap();
        for &h in &hs {
            assert!(w.position(h).unwrap().is_finite() && w.velocity(h).unwrap().is_finite());
        }
    }
    // They no longer sit on one point: every pair at least a radius apart
    // (they touch at 2r = 0.1; tolerance: half of that).
    for i in 0..8 {
        for j in i + 1..8 {
            let d = (w.position(hs[i]).unwrap() - w.position(hs[j]).unwrap()).length();
            assert!(d > 0.05, "particles {i} and {j} still {d} m apart");
        }
    }
}

// ----- restitution and friction --------------------------------------------

#[test]
fn dropped_particle_rebounds_to_e_squared_of_its_height() {
    let r = 0.05;
    let height = 1.0;
    for e in [0.5f32, 0.8] {
        let mut w = Small::new(WorldConfig { substeps: 8, ..WorldConfig::default() });
        w.add_collider(Collider::new(ground()).with_restitution(e)).unwrap();
        let p = w.add_particle(ParticleDesc::new(v(0.0, height + r, 0.0)).with_radius(r)).unwrap();
        let mut bounced = false;
        let mut peak = 0.0f32;
        for _ in 0..150 {
            w.step().unwrap();
            let (x, vel) = (w.position(p).unwrap(), w.velocity(p).unwrap());
            if vel.y > 0.0 {
                bounced = true;
            }
            if bounced {
                peak = peak.max(x.y - r);
                if vel.y < 0.0 {
                    break;
                }
            }
        }
        let want = e * e * height;
        // Tolerance: 2 % of the expected rebound height (measured: 0.8 % for
        // e = 0.5, 0.4 % for e = 0.8, with 8 substeps).
        assert!(bounced, "e = {e}: never bounced");
        assert!((peak - want).abs() < 0.02 * want, "e = {e}: rebound {peak} m, expected {want} m");
    }
}

#[test]
fn friction_stops_a_sliding_particle_within_the_kinetic_distance() {
    let r = 0.05;
    // (μ, initial speed)
    for (mu, speed) in [(0.4f32, 2.0f32), (0.2, 1.5)] {
        let mut w = Small::new(WorldConfig::default());
        w.add_collider(Collider::new(ground()).with_friction(mu, mu)).unwrap();
        let p =
            w.add_particle(ParticleDesc::new(v(0.0, r, 0.0)).with_radius(r).with_velocity(v(speed, 0.0, 0.0))).unwrap();
        for _ in 0..240 {
            w.step().unwrap();
        }
        let x = w.position(p).unwrap();
        let want = speed * speed / (2.0 * mu * G);
        // Tolerance: 3 % of v²/(2 μ g) (measured 0.8 %, 0.6 %); and it has
        // stopped (1 mm/s).
        assert!((x.x - want).abs() < 0.03 * want, "μ = {mu}: slid {} m, expected {want} m", x.x);
        assert!(w.velocity(p).unwrap().length() < 1e-3, "μ = {mu}: still moving");
    }
}

#[test]
fn particle_on_thirty_degree_slope_sticks_with_high_static_friction_and_slides_with_low() {
    let r = 0.05;
    let theta = core::f32::consts::FRAC_PI_6;
    let n = v(theta.sin(), theta.cos(), 0.0);
    let downhill = v(theta.cos(), -theta.sin(), 0.0);
    // (μ_s, μ_d, expected acceleration along the slope)
    let table = [(0.7f32, 0.7f32, 0.0f32), (0.2, 0.2, G * (theta.sin() - 0.2 * theta.cos()))];
    for (mu_s, mu_d, accel) in table {
        let mut w = Small::new(WorldConfig::default());
        w.add_collider(Collider::new(Shape::Plane { normal: n, offset: 0.0 }).with_friction(mu_s, mu_d)).unwrap();
        let start = n * r;
        let p = w.add_particle(ParticleDesc::new(start).with_radius(r)).unwrap();
        for _ in 0..60 {
            w.step().unwrap();
        }
        let t = 1.0;
        let x = w.position(p).unwrap();
        let speed = w.velocity(p).unwrap().dot(downhill);
        let slid = (x - start).dot(downhill);
        // It stays on the slope surface: 1 mm.
        assert!(((x.dot(n)) - r).abs() < 1e-3, "μ_s = {mu_s}: left the surface {x:?}");
        if accel == 0.0 {
            // tan 30° = 0.577 < 0.7: no motion (tolerance 1 mm in 1 s).
            assert!(slid.abs() < 1e-3, "μ_s = {mu_s}: slid {slid} m");
        } else {
            // Tolerance: 1 % on v = a t and on s = a t²/2 (measured 0.01 %, 0.8 %).
            assert!((speed - accel * t).abs() < 0.01 * accel * t, "speed {speed}, expected {}", accel * t);
            assert!((slid - accel * t * t / 2.0).abs() < 0.01 * accel * t * t / 2.0, "slid {slid} m");
        }
    }
}

// ----- particle pairs ----------------------------------------------------

#[test]
fn elastic_head_on_pair_matches_the_one_dimensional_collision_formula() {
    // (m_a, m_b, v_a, v_b)
    let table = [(1.0f32, 1.0f32, 1.0f32, -1.0f32), (1.0, 1.0, 2.0, 0.0), (1.0, 3.0, 1.0, 0.0), (2.0, 1.0, 1.0, -1.0)];
    for (ma, mb, va, vb) in table {
        let config = WorldConfig { gravity: V::ZERO, restitution: 1.0, ..WorldConfig::default() };
        let mut w = Small::new(config);
        let a = w
            .add_particle(
                ParticleDesc::new(v(-0.5, 0.0, 0.0)).with_mass(ma).with_radius(0.1).with_velocity(v(va, 0.0, 0.0)),
            )
            .unwrap();
        let b = w
            .add_particle(
                ParticleDesc::new(v(0.5, 0.0, 0.0)).with_mass(mb).with_radius(0.1).with_velocity(v(vb, 0.0, 0.0)),
            )
            .unwrap();
        let p0 = ma * va + mb * vb;
        for _ in 0..120 {
            w.step().unwrap();
        }
        let (ua, ub) = (w.velocity(a).unwrap(), w.velocity(b).unwrap());
        let wa = ((ma - mb) * va + 2.0 * mb * vb) / (ma + mb);
        let wb = ((mb - ma) * vb + 2.0 * ma * va) / (ma + mb);
        let rel = (va - vb).abs();
        // Tolerance: 0.5 % of the approach speed (measured < 0.01 %).
        assert!(
            (ua.x - wa).abs() < 0.005 * rel && (ub.x - wb).abs() < 0.005 * rel,
            "{ma} {mb}: got {ua:?} {ub:?}, want {wa} {wb}"
        );
        // Momentum: conserved to rounding. The corrections are mass-weighted
        // exactly; what remains is the f32 rounding of v = (p − x)/h, about
        // ulp(x)/h = 6e-8 × 240 ≈ 1.4e-5 m/s per particle and step, so the
        // tolerance is 1e-4 kg·m/s per kg of the pair.
        let p1 = ua * ma + ub * mb;
        assert!((p1 - v(p0, 0.0, 0.0)).length() < 1e-4 * (ma + mb), "momentum {p0} → {p1:?}");
    }
}

#[test]
fn newtons_cradle_passes_the_momentum_to_the_last_ball() {
    // Five balls (r = 0.1 m, 1 kg) in a row on a frictionless plane, 1 mm
    // apart, elastic between themselves (e = 1); the first is launched at
    // 1 m/s. The balls are 1 mm apart rather than exactly touching: PBD
    // resolves the contacts of one substep simultaneously, and exactly
    // touching balls would share the impulse like one inelastic cluster
    // (a known limit of per-contact restitution with simultaneous contacts).
    let r = 0.1;
    let gap = 1e-3;
    let config = WorldConfig { restitution: 1.0, substeps: 8, ..frictionless() };
    let mut w: World<f32, 8, 1, 64, 1> = World::new(config);
    w.add_collider(Collider::new(ground()).with_restitution(0.0)).unwrap();
    let mut balls = Vec::new();
    for k in 0..5 {
        let x = k as f32 * (2.0 * r + gap);
        balls.push(w.add_particle(ParticleDesc::new(v(x, r, 0.0)).with_radius(r)).unwrap());
    }
    w.apply_impulse(balls[0], v(1.0, 0.0, 0.0)).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let vx: Vec<f32> = balls.iter().map(|&b| w.velocity(b).unwrap().x).collect();
    // Tolerance: the last ball carries 99 % of the launch momentum, the
    // others at most 1 % each (measured: 0.99998 and < 4e-6); total momentum
    // conserved to 1e-4.
    assert!(vx[4] > 0.99, "last ball {vx:?}");
    for &u in &vx[..4] {
        assert!(u.abs() < 0.01, "{vx:?}");
    }
    assert!((vx.iter().sum::<f32>() - 1.0).abs() < 1e-4, "{vx:?}");
}

/// Random particles (some points, some fixed, some removed) in a cube.
fn random_world(seed: u64, n: usize, side: f32) -> Box<World<f32, 256, 1, 8192, 1>> {
    let config = WorldConfig { gravity: V::ZERO, substeps: 1, iterations: 1, ..WorldConfig::default() };
    let mut w = Box::new(World::new(config));
    let mut rng = Lcg(seed);
    let mut hs = Vec::new();
    for _ in 0..n {
        let x = v(rng.next() * side, rng.next() * side, rng.next() * side);
        let r = if rng.next() < 0.1 { 0.0 } else { 0.02 + 0.08 * rng.next() };
        let mut d = ParticleDesc::new(x).with_radius(r);
        if rng.next() < 0.2 {
            d = d.fixed();
        }
        hs.push(w.add_particle(d).unwrap());
    }
    for (k, h) in hs.iter().enumerate() {
        if k % 17 == 3 {
            w.remove_particle(*h).unwrap();
        }
    }
    w
}

#[test]
fn broadphase_pairs_equal_the_brute_force_sorted_pair_list() {
    // (seed, particles, cube side): dense and sparse configurations.
    for (seed, n, side) in [(1u64, 200usize, 1.0f32), (2, 256, 0.6), (3, 120, 2.5), (4, 256, 2.0)] {
        let mut w = random_world(seed, n, side);
        let snapshot: Vec<_> = w.particles().map(|(h, x, r)| (h.index(), x, r, w.inv_mass(h).unwrap())).collect();
        w.step().unwrap();
        assert_eq!(w.last_stats().contacts_dropped, 0, "capacity must not interfere");
        let got: Vec<(u32, u32)> = w
            .contacts()
            .filter_map(|c| match c.other {
                ContactTarget::Particle(j) => Some((c.particle, j)),
                ContactTarget::Collider(_) => None,
            })
            .collect();
        let mut want = Vec::new();
        for (a, &(i, xi, ri, wi)) in snapshot.iter().enumerate() {
            for &(j, xj, rj, wj) in &snapshot[a + 1..] {
                if ri > 0.0 && rj > 0.0 && !(wi == 0.0 && wj == 0.0) {
                    let reach = pair_reach(ri, rj);
                    if (xi - xj).length_squared() < reach * reach {
                        want.push((i.min(j), i.max(j)));
                    }
                }
            }
        }
        want.sort_unstable();
        assert!(!want.is_empty(), "seed {seed}: the configuration should have overlaps");
        assert_eq!(got, want, "seed {seed}: exact pair list (no tolerance)");
    }
}

#[test]
fn identical_worlds_give_identical_hashes_and_stats() {
    let build = || {
        let mut w = random_world(7, 200, 1.5);
        let mut c = *w.config();
        c.gravity = v(0.0, -G, 0.0);
        c.substeps = 4;
        c.iterations = 2;
        w.set_config(c).unwrap();
        w.add_collider(Collider::new(Shape::Plane { normal: V::Y, offset: -0.5 })).unwrap();
        w
    };
    let (mut a, mut b) = (build(), build());
    for _ in 0..60 {
        let (sa, sb) = (a.step().unwrap(), b.step().unwrap());
        assert_eq!(sa, sb);
        assert_eq!(a.state_hash(), b.state_hash());
    }
    assert!(a.last_stats().contacts_found > 0);
}

#[test]
fn contact_overflow_drops_the_last_contacts_deterministically_and_counts_them() {
    // 10 particles resting side by side (not touching each other) on a
    // plane, plus 4 coincident ones: 10 collider contacts + 4 particles'
    // collider contacts + 6 pairs per substep.
    fn build<const K: usize>() -> World<f32, 16, 1, K, 1> {
        let config = WorldConfig { substeps: 1, ..WorldConfig::default() };
        let mut w = World::new(config);
        w.add_collider(Collider::new(ground())).unwrap();
        for k in 0..10 {
            w.add_particle(ParticleDesc::new(v(k as f32 * 0.3, 0.1, 0.0)).with_radius(0.1)).unwrap();
        }
        for _ in 0..4 {
            w.add_particle(ParticleDesc::new(v(5.0, 1.0, 0.0)).with_radius(0.1)).unwrap();
        }
        w
    }
    let mut big = build::<64>();
    let mut small = build::<12>();
    let mut small2 = build::<12>();
    let sb = big.step().unwrap();
    let ss = small.step().unwrap();
    assert_eq!(sb.contacts_found, 10 + 6, "the 4 coincident ones float, they touch no plane: 10 + C(4,2)");
    assert_eq!(sb.contacts_dropped, 0);
    assert_eq!((ss.contacts_found, ss.contacts_dropped), (12, 4), "found ≤ capacity, the rest counted");
    // The kept contacts are the first 12 in canonical order.
    let kept: Vec<_> = small.contacts().map(|c| (c.particle, c.other)).collect();
    let all: Vec<_> = big.contacts().map(|c| (c.particle, c.other)).collect();
    assert_eq!(kept[..], all[..12]);
    // And dropping is deterministic: a second identical world agrees.
    for _ in 0..30 {
        let s2 = small2.step().unwrap();
        let s1 = if small2.frame() == 1 { ss } else { small.step().unwrap() };
        assert_eq!(s1, s2);
        assert!(s1.contacts_found <= 12);
        assert_eq!(small.state_hash(), small2.state_hash());
    }
}

#[test]
fn touching_balls_conserve_momentum_and_do_not_gain_energy() {
    // The exactly-touching variant of the cradle: PBD's simultaneous
    // contacts do not reproduce the ideal sequential result (see the cradle
    // test above), but they must still conserve momentum and never create
    // kinetic energy, even with e = 1.
    let r = 0.1;
    let config = WorldConfig { gravity: V::ZERO, restitution: 1.0, substeps: 8, ..frictionless() };
    let mut w: World<f32, 8, 1, 64, 1> = World::new(config);
    let balls: Vec<_> = (0..5)
        .map(|k| w.add_particle(ParticleDesc::new(v(k as f32 * 2.0 * r, 0.0, 0.0)).with_radius(r)).unwrap())
        .collect();
    w.set_velocity(balls[0], v(1.0, 0.0, 0.0)).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
        let vs: Vec<V> = balls.iter().map(|&b| w.velocity(b).unwrap()).collect();
        let momentum = vs.iter().fold(V::ZERO, |a, &b| a + b);
        let energy: f32 = vs.iter().map(|u| 0.5 * u.length_squared()).sum();
        // Tolerances: momentum to 1e-4 kg·m/s (rounding of (p − x)/h), energy
        // at most the initial 0.5 J plus 1e-4 J.
        assert!((momentum - v(1.0, 0.0, 0.0)).length() < 1e-4, "momentum {momentum:?}");
        assert!(energy < 0.5 + 1e-4, "kinetic energy grew to {energy} J");
    }
}

#[test]
fn snapshot_of_a_world_with_every_shape_restores_and_continues_identically() {
    type W = World<f32, 16, 4, 64, 4>;
    let build = || {
        let mut w = W::new(WorldConfig::default());
        let q = Quat::from_axis_angle(v(1.0, 1.0, 0.0), 0.3);
        w.add_collider(Collider::new(ground()).with_restitution(0.3)).unwrap();
        w.add_collider(Collider::new(Shape::Sphere { center: v(0.0, 0.3, 0.0), radius: 0.3 })).unwrap();
        w.add_collider(
            Collider::new(Shape::Box { center: v(1.0, 0.2, 0.0), rotation: q, half_extents: v(0.3, 0.2, 0.3) })
                .with_friction(0.9, 0.8),
        )
        .unwrap();
        w.add_collider(Collider::new(Shape::Capsule { a: v(-1.0, 0.2, -0.5), b: v(-1.0, 0.2, 0.5), radius: 0.2 }))
            .unwrap();
        for k in 0..12 {
            let x = v(-1.2 + 0.2 * k as f32, 1.0 + 0.05 * k as f32, 0.01 * k as f32);
            w.add_particle(ParticleDesc::new(x).with_radius(0.05)).unwrap();
        }
        w
    };
    let mut a = build();
    for _ in 0..30 {
        a.step().unwrap();
    }
    let mut buf = vec![0u8; W::SNAPSHOT_MAX_BYTES];
    let n = a.snapshot(&mut buf).unwrap();
    let mut b = build();
    b.restore(&buf[..n]).unwrap();
    assert_eq!(a.state_hash(), b.state_hash());
    // Exact (no tolerance): contacts are rebuilt each substep from the state.
    for _ in 0..60 {
        assert_eq!(a.step().unwrap(), b.step().unwrap());
        assert_eq!(a.state_hash(), b.state_hash());
    }
}

#[test]
fn extreme_shapes_and_particles_never_produce_nan() {
    // Sizes and positions at the edges of what validation accepts: huge and
    // tiny spheres, boxes and capsules, a degenerate capsule (a == b),
    // particles inside, at centres, huge radii and huge speeds. Property:
    // every position and velocity stays finite for 120 steps (no tolerance).
    let big = 1e30f32;
    let tiny = 1e-30f32;
    let shapes = [
        Shape::Plane { normal: v(1.0, 1.0, 0.0), offset: big },
        Shape::Sphere { center: V::ZERO, radius: big },
        Shape::Sphere { center: v(0.5, 0.5, 0.5), radius: tiny },
        Shape::Box { center: V::ZERO, rotation: Quat::from_xyzw(1.0, 2.0, 3.0, 4.0), half_extents: v(big, tiny, 1.0) },
        Shape::Capsule { a: V::ONE, b: V::ONE, radius: 0.5 },
        Shape::Capsule { a: v(-big, 0.0, 0.0), b: v(big, 0.0, 0.0), radius: big },
    ];
    let mut rng = Lcg(99);
    for (k, shape) in shapes.into_iter().enumerate() {
        let mut w: World<f32, 32, 1, 128, 2> = World::new(WorldConfig::default());
        w.add_collider(Collider::new(shape).with_restitution(1.0)).unwrap();
        w.add_collider(Collider::new(ground())).unwrap();
        for j in 0..32 {
            let x = if j % 4 == 0 { V::ZERO } else { v(rng.next(), rng.next(), rng.next()) * 2.0 - V::ONE };
            let r = [0.0, tiny, 0.05, 1e3][j % 4];
            let vel = if j % 5 == 0 { v(big, -big, big) } else { V::ZERO };
            w.add_particle(ParticleDesc::new(x).with_radius(r).with_velocity(vel)).unwrap();
        }
        for _ in 0..120 {
            w.step().unwrap();
        }
        for (h, x, _) in w.particles() {
            let u = w.velocity(h).unwrap();
            assert!(x.is_finite() && u.is_finite(), "shape {k}: particle {} at {x:?} with {u:?}", h.index());
        }
    }
}

// ----- fixed point ---------------------------------------------------------

/// Resting penetration on every shape, rebound height and slope acceleration
/// for scalar `R`; returns (worst penetration m, rebound/expected, accel/expected).
fn contact_figures<R: smolpbd::Real>() -> (f64, f64, f64) {
    let f = R::from_f64;
    let vr = |x: f64, y: f64, z: f64| Vec3::new(f(x), f(y), f(z));
    let r = 0.05;
    let mut worst = 0.0f64;
    let shapes = [
        (Shape::Plane { normal: Vec3::Y, offset: R::ZERO }, vr(0.3, r, -0.2)),
        (Shape::Sphere { center: Vec3::ZERO, radius: f(0.5) }, vr(0.0, 0.5 + r, 0.0)),
        (
            Shape::Box {
                center: Vec3::ZERO,
                rotation: Quat::from_axis_angle(Vec3::Y, f(0.5)),
                half_extents: vr(0.5, 0.25, 0.4),
            },
            vr(0.1, 0.25 + r, 0.05),
        ),
        (Shape::Capsule { a: vr(-0.5, 0.0, 0.0), b: vr(0.5, 0.0, 0.0), radius: f(0.2) }, vr(0.1, 0.2 + r, 0.0)),
    ];
    let surface = [0.0, 0.5, 0.25, 0.2];
    for ((shape, start), top) in shapes.into_iter().zip(surface) {
        let mut w: World<R, 4, 1, 8, 1> = World::new(WorldConfig::default());
        w.add_collider(Collider::new(shape)).unwrap();
        let p = w.add_particle(ParticleDesc::new(start).with_radius(f(r))).unwrap();
        for _ in 0..120 {
            w.step().unwrap();
        }
        // All four start straight above the shape's top point.
        let x = w.position(p).unwrap();
        let gap = match shape {
            Shape::Sphere { .. } => {
                (x.x.to_f64().powi(2) + x.y.to_f64().powi(2) + x.z.to_f64().powi(2)).sqrt() - top - r
            }
            Shape::Capsule { .. } => (x.y.to_f64().powi(2) + x.z.to_f64().powi(2)).sqrt() - top - r,
            _ => x.y.to_f64() - top - r,
        };
        worst = worst.max(-gap);
    }
    // Rebound with e = 0.5 from 1 m.
    let mut w: World<R, 4, 1, 8, 1> = World::new(WorldConfig { substeps: 8, ..WorldConfig::default() });
    w.add_collider(Collider::new(Shape::Plane { normal: Vec3::Y, offset: R::ZERO }).with_restitution(f(0.5))).unwrap();
    let p = w.add_particle(ParticleDesc::new(vr(0.0, 1.0 + r, 0.0)).with_radius(f(r))).unwrap();
    let (mut bounced, mut peak) = (false, 0.0f64);
    for _ in 0..150 {
        w.step().unwrap();
        let vy = w.velocity(p).unwrap().y.to_f64();
        bounced |= vy > 0.0;
        if bounced {
            peak = peak.max(w.position(p).unwrap().y.to_f64() - r);
            if vy < 0.0 {
                break;
            }
        }
    }
    // Slide on 30° with μ = 0.2 for 1 s.
    let th = core::f64::consts::FRAC_PI_6;
    let n = vr(th.sin(), th.cos(), 0.0);
    let mut w: World<R, 4, 1, 8, 1> = World::new(WorldConfig::default());
    w.add_collider(Collider::new(Shape::Plane { normal: n, offset: R::ZERO }).with_friction(f(0.2), f(0.2))).unwrap();
    let p = w.add_particle(ParticleDesc::new(n * f(r)).with_radius(f(r))).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let u = w.velocity(p).unwrap();
    let speed = (u.x.to_f64().powi(2) + u.y.to_f64().powi(2)).sqrt();
    let accel = 9.81 * (th.sin() - 0.2 * th.cos());
    (worst, peak / 0.25, speed / accel)
}

#[test]
fn contacts_work_on_fixed_point_scalars_too() {
    // (scalar, figures, resting tolerance m, relative tolerance). Q16.16
    // resolves 1.5e-5 m, so a velocity recovered as (p − x)/h at h = 1/240 s
    // is quantised to 3.7e-3 m/s per substep, against a speed gain of only
    // a·h ≈ 0.013 m/s on the slope; its products round toward −∞, so the
    // error is biased and adds up (measured: the slide is 12 % slow, and 7 %
    // slow without friction, while free fall is exact). Q16 gets 15 %;
    // f32 and Q32.32 (measured within 1 %) get 2 %.
    let table = [
        ("f32", contact_figures::<f32>(), 1e-3, 0.02),
        ("Q32", contact_figures::<smolpbd::Q32>(), 1e-3, 0.02),
        ("Q16", contact_figures::<smolpbd::Q16>(), 1e-3, 0.15),
    ];
    for (name, (pen, rebound, accel), pen_tol, rel_tol) in table {
        assert!(pen < pen_tol, "{name}: penetration {pen} m");
        assert!((rebound - 1.0).abs() < rel_tol, "{name}: rebound {rebound} of e² h");
        assert!((accel - 1.0).abs() < rel_tol, "{name}: slope acceleration {accel} of g(sin θ − μ cos θ)");
        eprintln!("{name}: penetration {pen:.2e} m, rebound {rebound:.4} of e²h, slide {accel:.4} of a t");
    }
}
