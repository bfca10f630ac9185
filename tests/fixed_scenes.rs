//! The canonical scenes as physics in f32, Q16.16 and Q32.32: the cloth keeps
//! its rest shape, the soft block its volume, neither gains energy; the rigid
//! scenes keep angular momentum (spin), come to rest (drop) and respect a
//! hinge's axis and limit (door). One table per property, a tolerance per
//! scalar; the f32 row is the same check `tests/physics.rs` / `tests/rigid.rs`
//! make. Run with `--nocapture` to see the measured values.

use smolpbd::scenes::{rigid_door, rigid_drop, rigid_spin, run_view, Scene, SceneView};
use smolpbd::{Constraint, Real, Vec3, Q16, Q32};

const G: f64 = 9.81;

fn f3<R: Real>(x: Vec3<R>) -> [f64; 3] {
    [x.x.to_f64(), x.y.to_f64(), x.z.to_f64()]
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn len(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Kinetic + potential energy of the particles (J), host-side in f64.
fn energy<R: Real>(w: &dyn SceneView<R>) -> f64 {
    let mut e = 0.0;
    w.for_each_particle_state(&mut |x, v, im| {
        let im = im.to_f64();
        if im > 0.0 {
            let m = 1.0 / im;
            e += 0.5 * m * dot(f3(v), f3(v)) + m * G * x.y.to_f64();
        }
    });
    e
}

/// Largest and RMS relative length error of the distance constraints, and
/// the sum of the tetrahedra's |volume| (m³).
fn shape<R: Real>(w: &dyn SceneView<R>) -> (f64, f64, f64) {
    let (mut worst, mut vol, mut sum2, mut count) = (0.0f64, 0.0, 0.0, 0usize);
    w.for_each_constraint(&mut |c| {
        let (idx, n) = c.particle_indices();
        let x: Vec<[f64; 3]> = idx[..n].iter().map(|&i| f3(w.position_at(i).unwrap())).collect();
        match c {
            Constraint::Distance(d) => {
                let r = d.rest_length().to_f64();
                let e = (len(sub(x[1], x[0])) - r).abs() / r;
                worst = worst.max(e);
                sum2 += e * e;
                count += 1;
            }
            Constraint::Volume(_) => vol += dot(cross(sub(x[1], x[0]), sub(x[2], x[0])), sub(x[3], x[0])).abs() / 6.0,
            _ => {}
        }
    });
    (worst, (sum2 / count.max(1) as f64).sqrt(), vol)
}

struct Particles {
    /// Largest relative distance-constraint error at the last frame.
    final_stretch: f64,
    /// RMS of the same.
    final_stretch_rms: f64,
    /// |Σ|V| − Σ|V₀|| / Σ|V₀| at the last frame (soft block).
    volume_error: f64,
    /// max over frames of E(t) − E(0), J.
    energy_gain: f64,
}

fn particles<R: Real>(scene: Scene) -> Particles {
    let (mut e0, mut gain, mut v0, mut last) = (0.0, f64::MIN, 0.0, (0.0, 0.0, 0.0));
    run_view::<R>(scene, scene.frames(), &mut |frame, w| {
        let e = energy(w);
        if frame == 0 {
            e0 = e;
            v0 = shape(w).2;
        } else {
            gain = gain.max(e - e0);
        }
        if frame == scene.frames() {
            last = shape(w);
        }
    })
    .unwrap();
    let volume_error = if v0 > 0.0 { (last.2 - v0).abs() / v0 } else { 0.0 };
    Particles { final_stretch: last.0, final_stretch_rms: last.1, volume_error, energy_gain: gain }
}

type ParticleRun = fn(Scene) -> Particles;
/// A rigid scene's measured triple.
type Run3<T> = fn() -> (f64, T, T);

#[test]
fn cloth_keeps_its_rest_shape_without_gaining_energy_in_every_scalar() {
    // (scalar, run, RMS stretch tolerance, max stretch tolerance, energy-gain
    // tolerance J). Draped over the sphere and pinned at two corners, the
    // f32 cloth's distance constraints end 1.4e-2 RMS off their rest lengths
    // and 0.14 at worst (the links by the pins carry the hanging weight; PBD
    // with 4 substeps × 2 iterations, measured). The fixed-point cloths end
    // in other folds (tests/fixed_trajectory.rs), so the same bounds with a
    // margin: RMS 2e-2, max 0.2 for all. Energy: PBD only dissipates; the
    // allowance is the potential energy of one Q16 lsb of height for the
    // whole cloth (1024 × 0.01 kg × g × 1.5e-5 m ≈ 1.5e-3 J).
    let table: [(&str, ParticleRun, f64, f64, f64); 3] = [
        ("f32", particles::<f32>, 2e-2, 0.2, 2e-3),
        ("Q16.16", particles::<Q16>, 2e-2, 0.2, 2e-3),
        ("Q32.32", particles::<Q32>, 2e-2, 0.2, 2e-3),
    ];
    for (name, run, rms_tol, max_tol, gain_tol) in table {
        let r = run(Scene::Cloth);
        println!(
            "cloth {name}: final stretch RMS {:.3e} max {:.3e}, energy gain {:.3e} J",
            r.final_stretch_rms, r.final_stretch, r.energy_gain
        );
        assert!(r.final_stretch_rms <= rms_tol, "cloth {name}: RMS stretch {} > {rms_tol}", r.final_stretch_rms);
        assert!(r.final_stretch <= max_tol, "cloth {name}: stretch {} > {max_tol}", r.final_stretch);
        assert!(r.energy_gain <= gain_tol, "cloth {name}: energy grew {} J", r.energy_gain);
    }
}

#[test]
fn soft_block_keeps_its_volume_without_gaining_energy_in_every_scalar() {
    // (scalar, run, volume tolerance, edge tolerance, energy-gain tolerance
    // J). The block lands, squashes and springs back: at 4 s its tetrahedra
    // (rigid volume constraints) hold their total volume to ~1e-3 in f32 and
    // its soft edges (k = 1/2) are within a few % of rest. Q16: positions are
    // 1.5e-5 m (1.5e-4 of a 10 cm cell) and the rest volume is stored to
    // 1e-4 (src/constraint/volume.rs): 3e-3. It blew up before that fix
    // (2.8 M|g|L gained at frame 22). Energy: none gained, beyond the
    // potential energy of 1 lsb of height (125 × 0.02 kg × g × 1.5e-5 m).
    let table: [(&str, ParticleRun, f64, f64, f64); 3] = [
        ("f32", particles::<f32>, 2e-3, 0.05, 1e-3),
        ("Q16.16", particles::<Q16>, 3e-3, 0.05, 1e-3),
        ("Q32.32", particles::<Q32>, 2e-3, 0.05, 1e-3),
    ];
    for (name, run, vol_tol, stretch_tol, gain_tol) in table {
        let r = run(Scene::SoftBlock);
        println!(
            "soft_block {name}: volume error {:.3e}, final edge stretch {:.3e}, energy gain {:.3e} J",
            r.volume_error, r.final_stretch, r.energy_gain
        );
        assert!(r.volume_error <= vol_tol, "soft_block {name}: volume off by {}", r.volume_error);
        assert!(r.final_stretch <= stretch_tol, "soft_block {name}: edges off by {}", r.final_stretch);
        assert!(r.energy_gain <= gain_tol, "soft_block {name}: energy grew {} J", r.energy_gain);
    }
}

/// Spin scene: worst |ΔL|/|L| over the run, and whether the intermediate
/// axis flipped (y·(q y) < −0.9) and came back (> 0.9).
fn spin<R: Real>() -> (f64, bool, bool) {
    let mut w = rigid_spin::SpinWorld::<R>::try_new(rigid_spin::config()).unwrap();
    let b = rigid_spin::populate(&mut w).unwrap();
    let l0 = f3(w.body_angular_momentum(b).unwrap());
    let (mut worst, mut flipped, mut back) = (0.0f64, false, false);
    for _ in 0..rigid_spin::FRAMES {
        w.step().unwrap();
        let up = w.body_orientation(b).unwrap().mul_vec3(Vec3::Y).y.to_f64();
        flipped |= up < -0.9;
        back |= flipped && up > 0.9;
        worst = worst.max(len(sub(f3(w.body_angular_momentum(b).unwrap()), l0)) / len(l0));
    }
    (worst, flipped, back)
}

#[test]
fn spinning_brick_keeps_angular_momentum_and_flips_in_every_scalar() {
    // Torque-free: L is conserved by the physics; the integrator's drift in
    // f32 is 1.25 % (tests/rigid.rs, bound 2 %). Q16: the quaternion and ω
    // in 1.5e-5 steps (Δq per substep is ~1400 lsb, so ~0.1 % of ω per
    // substep is rounding) measured 5.4 %; bound 8 %. (It was 7000 % until ω
    // divided by the integrator's own rounded h/2: src/body/mod.rs.) The
    // Dzhanibekov flip must happen in every scalar.
    let table: [(&str, Run3<bool>, f64); 3] =
        [("f32", spin::<f32>, 2e-2), ("Q16.16", spin::<Q16>, 8e-2), ("Q32.32", spin::<Q32>, 2e-2)];
    for (name, run, tol) in table {
        let (dl, flipped, back) = run();
        println!("spin {name}: |dL|/|L| {dl:.3e}, flipped {flipped}, back {back}");
        assert!(dl <= tol, "spin {name}: L drifted {dl} > {tol}");
        assert!(flipped && back, "spin {name}: the intermediate axis did not flip and return");
    }
}

/// Drop scene after its 5 s: the larger body speed (m/s), the sphere
/// centre's height error (m) and the box's lowest corner height (m).
fn drop_rest<R: Real>() -> (f64, f64, f64) {
    let mut w = rigid_drop::DropWorld::<R>::try_new(rigid_drop::config()).unwrap();
    let d = rigid_drop::populate(&mut w).unwrap();
    for _ in 0..rigid_drop::FRAMES {
        w.step().unwrap();
    }
    let speed = [d.cuboid, d.sphere].iter().map(|&h| len(f3(w.body_velocity(h).unwrap()))).fold(0.0, f64::max);
    let sphere = w.body_position(d.sphere).unwrap().y.to_f64() - 0.2;
    let (x, q) = (w.body_position(d.cuboid).unwrap(), w.body_orientation(d.cuboid).unwrap());
    let h = R::from_ratio(1, 5);
    let lowest = (0..8)
        .map(|k| {
            let c = Vec3::new(
                if k & 1 == 0 { -h } else { h },
                if k & 2 == 0 { -h } else { h },
                if k & 4 == 0 { -h } else { h },
            );
            (x + q.mul_vec3(c)).y.to_f64()
        })
        .fold(f64::MAX, f64::min);
    (speed, sphere, lowest)
}

#[test]
fn dropped_box_and_sphere_come_to_rest_in_every_scalar() {
    // (scalar, run, speed m/s, height tolerance m): resting on the plane
    // below 1 cm/s, sphere and box within 5 mm of contact in f32
    // (tests/rigid.rs); the same in Q32; Q16's velocities are rounded to
    // 1.5e-5 m / h = 7 mm/s per lsb of displacement, so its rest speed bound
    // is 2 cm/s.
    let table: [(&str, Run3<f64>, f64, f64); 3] = [
        ("f32", drop_rest::<f32>, 1e-2, 5e-3),
        ("Q16.16", drop_rest::<Q16>, 2e-2, 5e-3),
        ("Q32.32", drop_rest::<Q32>, 1e-2, 5e-3),
    ];
    for (name, run, v_tol, y_tol) in table {
        let (v, sphere, lowest) = run();
        println!(
            "drop {name}: speed {v:.3e} m/s, sphere height error {sphere:.3e} m, box lowest corner {lowest:.3e} m"
        );
        assert!(v <= v_tol, "drop {name}: still moving at {v} m/s");
        assert!(sphere.abs() <= y_tol && lowest.abs() <= y_tol, "drop {name}: not resting ({sphere}, {lowest})");
    }
}

/// Door scene: worst angle of the hinge axis from vertical (rad), worst
/// excess over the limits (rad), angle at the end minus the upper limit.
fn door<R: Real>() -> (f64, f64, f64) {
    let mut w = rigid_door::DoorWorld::<R>::try_new(rigid_door::config()).unwrap();
    let d = rigid_door::populate(&mut w).unwrap();
    let (lo, hi) = rigid_door::limits::<R>();
    let (lo, hi) = (lo.to_f64(), hi.to_f64());
    let (mut axis, mut over) = (0.0f64, 0.0f64);
    for _ in 0..rigid_door::FRAMES {
        w.step().unwrap();
        let a = f3(w.body_orientation(d.door).unwrap().mul_vec3(Vec3::Y));
        axis = axis.max(len(cross(a, [0.0, 1.0, 0.0])).atan2(a[1]));
        let angle = w.hinge_angle(d.hinge).unwrap().to_f64();
        over = over.max(angle - hi).max(lo - angle);
    }
    (axis, over, w.hinge_angle(d.hinge).unwrap().to_f64() - hi)
}

#[test]
fn door_keeps_its_hinge_axis_and_limit_in_every_scalar() {
    // (scalar, run, axis tolerance rad, limit tolerance rad): f32 keeps the
    // axis within 1e-3 rad and the limit within 0.01 rad and ends on its stop
    // (tests/rigid.rs). Q16's quaternion components are 1.5e-5 each, so the
    // axis is good to ~1e-4 rad per substep of rounding; bound 2e-3 rad.
    let table: [(&str, Run3<f64>, f64, f64); 3] =
        [("f32", door::<f32>, 1e-3, 1e-2), ("Q16.16", door::<Q16>, 2e-3, 1e-2), ("Q32.32", door::<Q32>, 1e-3, 1e-2)];
    for (name, run, axis_tol, limit_tol) in table {
        let (axis, over, end) = run();
        println!("door {name}: axis {axis:.3e} rad, over limit {over:.3e} rad, end - limit {end:.3e} rad");
        assert!(axis <= axis_tol, "door {name}: hinge axis off by {axis} rad");
        assert!(over <= limit_tol, "door {name}: limit exceeded by {over} rad");
        assert!(end.abs() <= limit_tol, "door {name}: ended {end} rad from its stop");
    }
}
