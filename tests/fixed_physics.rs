//! The chain scene as physics, in f32, Q16.16 and Q32.32: links keep their
//! length, energy does not grow, and the fixed-point trajectories stay close
//! to the f32 one over the canonical 5 s (300 frames at 60 Hz).
//!
//! Run with `--nocapture` to see the measured table.

use smolpbd::scenes::{build_chain, Scene, CHAIN_LINKS};
use smolpbd::{Real, Q16, Q32};

/// Rest length of a link, m (the scene's 0.1 m spacing).
const LINK: f64 = 0.1;
const G: f64 = 9.81;

struct Run {
    /// Largest | |x_i − x_{i+1}| − 0.1 | over all links and frames, m.
    max_link_error: f64,
    /// Total energy (kinetic + potential, J) at frame 0 and at the end.
    energy_start: f64,
    energy_end: f64,
    /// Position of the free end after every frame (f64 on the host).
    trajectory: Vec<[f64; 3]>,
}

fn energy<R: Real>(w: &smolpbd::scenes::ChainWorld<R>) -> f64 {
    let mut e = 0.0;
    for (h, x, _) in w.particles() {
        let inv_m = w.inv_mass(h).unwrap().to_f64();
        if inv_m == 0.0 {
            continue;
        }
        let m = 1.0 / inv_m;
        let v = w.velocity(h).unwrap();
        let v2 = v.x.to_f64().powi(2) + v.y.to_f64().powi(2) + v.z.to_f64().powi(2);
        e += 0.5 * m * v2 + m * G * x.y.to_f64();
    }
    e
}

fn simulate<R: Real>() -> Run {
    let mut w = build_chain::<R>().expect("chain builds");
    let energy_start = energy(&w);
    let mut max_link_error: f64 = 0.0;
    let mut trajectory = Vec::new();
    for _ in 0..Scene::Chain.frames() {
        w.step().expect("step");
        let xs: Vec<[f64; 3]> = w.particles().map(|(_, x, _)| [x.x.to_f64(), x.y.to_f64(), x.z.to_f64()]).collect();
        assert_eq!(xs.len(), CHAIN_LINKS);
        for pair in xs.windows(2) {
            let d = ((pair[0][0] - pair[1][0]).powi(2)
                + (pair[0][1] - pair[1][1]).powi(2)
                + (pair[0][2] - pair[1][2]).powi(2))
            .sqrt();
            max_link_error = max_link_error.max((d - LINK).abs());
        }
        trajectory.push(xs[CHAIN_LINKS - 1]);
    }
    Run { max_link_error, energy_start, energy_end: energy(&w), trajectory }
}

fn deviation(a: &[[f64; 3]], b: &[[f64; 3]], frames: usize) -> f64 {
    a.iter()
        .zip(b)
        .take(frames)
        .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn chain_keeps_link_length_and_energy_and_tracks_f32_in_every_scalar() {
    let reference = simulate::<f32>();
    let q16 = simulate::<Q16>();
    let q32 = simulate::<Q32>();
    // (name, run, link-length tolerance m, energy growth tolerance J,
    //  deviation bound after 1 s m, after 5 s m)
    // Link error: PBD with one pass per substep leaves the links ~2 mm long
    // under the whipping load (measured 2.16e-3 m in f32); Q16's rounding
    // adds ~0.6 mm. Energy: PBD only dissipates; the allowance covers the
    // potential energy quantisation (31 · 0.1 kg · g · lsb ≈ 5e-4 J in Q16).
    // Deviation: Q32 tracks f32 to ~1e-4 m; Q16's substep h = 137 lsb is
    // 0.35 % longer than 1/480 s, so its clock runs ahead (measured
    // 2.4e-2 m after 1 s, 8.1e-2 m after 5 s, ~2/3 of which an f32 run with
    // Q16's h reproduces).
    // With the `micromath` feature the f32 reference itself uses an
    // approximate sqrt (≤ 1.7e-3 relative): measured Q32-vs-f32 deviation
    // 7.3e-3 / 2.0e-2 m, so the bounds for the fixed-point rows widen.
    let (d1, d5) = if cfg!(feature = "micromath") { (0.05, 0.1) } else { (1e-3, 1e-3) };
    let table: [(&str, &Run, f64, f64, f64, f64); 3] = [
        ("f32", &reference, 3e-3, 1e-3, 0.0, 0.0),
        ("Q16.16", &q16, 4e-3, 1e-2, 0.1, 0.3),
        ("Q32.32", &q32, 3e-3, 1e-3, d1, d5),
    ];
    println!("scalar  max link error (m)  energy start -> end (J)  last-particle deviation from f32: 1 s / 5 s (m)");
    for (name, run, link_tol, energy_tol, dev1_tol, dev5_tol) in table {
        let dev1 = deviation(&run.trajectory, &reference.trajectory, 60);
        let dev5 = deviation(&run.trajectory, &reference.trajectory, 300);
        println!(
            "{name:7} {:18.3e}  {:9.4} -> {:9.4}        {dev1:.3e} / {dev5:.3e}",
            run.max_link_error, run.energy_start, run.energy_end
        );
        assert!(run.max_link_error <= link_tol, "{name}: link error {} > {link_tol} m", run.max_link_error);
        assert!(
            run.energy_end <= run.energy_start + energy_tol,
            "{name}: energy grew {} -> {} J",
            run.energy_start,
            run.energy_end
        );
        assert!(dev1 <= dev1_tol && dev5 <= dev5_tol, "{name}: deviation {dev1} / {dev5} m");
        // The chain really moved (the tip falls ~2 m): a deviation bound is
        // meaningful only against a trajectory that goes somewhere.
        let first = run.trajectory[0];
        let last = run.trajectory[run.trajectory.len() - 1];
        assert!((first[1] - last[1]).abs() > 0.5 || (first[0] - last[0]).abs() > 0.5, "{name} did not move");
    }
}

/// A particle launched at 30 000 m/s from near the edge of Q16's range must
/// saturate and clamp, not wrap around to the other side (a wrap in release,
/// a panic in debug). Checked as properties so the same assertion holds in
/// both profiles: the result is clamped onto the bounds on the side it was
/// heading, and the speed is clamped to `max_speed`.
fn far_out_of_range_saturates_without_wrapping<R: Real>(start: i32, speed: i32) {
    use smolpbd::{ParticleDesc, Vec3, World, WorldConfig};
    let config = WorldConfig { bounds: R::from_int(30_000), max_speed: R::from_int(1000), ..WorldConfig::default() };
    let mut w: World<R, 2, 1, 1, 1> = World::try_new(config).unwrap();
    let x0 = Vec3::new(R::from_int(start), R::from_int(-start), R::ZERO);
    let p = w.add_particle(ParticleDesc::new(x0)).unwrap();
    w.set_velocity(p, Vec3::new(R::from_int(speed), R::from_int(-speed), R::ZERO)).unwrap();
    for frame in 0..120 {
        let stats = w.step().unwrap();
        let x = w.position(p).unwrap();
        let v = w.velocity(p).unwrap();
        assert!(x.x > R::ZERO && x.y < R::ZERO, "{:?}: wrapped to {x:?}", R::KIND);
        assert!(x.x <= config.bounds && x.y >= -config.bounds, "{:?}: out of bounds {x:?}", R::KIND);
        // A few ulp / lsb above max_speed allowed for the rounding of the clamp.
        let four = R::from_int(4);
        let limit = config.max_speed * (R::ONE + R::EPSILON * four) + R::EPSILON * four;
        assert!(v.length() <= limit, "{:?}: speed {v:?}", R::KIND);
        // (Started outside the bounds, Q16's correction velocity saturates
        // and may cancel the launch speed instead: also no wrap.)
        if frame == 0 && R::from_int(start) < config.bounds {
            assert!(stats.speed_clamped > 0, "{:?}: speed not clamped", R::KIND);
        }
    }
    // Started inside the bounds: it ends pressed onto them. (Started outside,
    // the first clamp's displacement turns into an inward velocity instead.)
    if R::from_int(start) < config.bounds {
        let x = w.position(p).unwrap();
        assert_eq!((x.x, x.y), (config.bounds, -config.bounds), "{:?}: pinned at the bounds", R::KIND);
    }
}

#[test]
fn far_out_of_range_motion_saturates_in_every_scalar() {
    far_out_of_range_saturates_without_wrapping::<f32>(29_000, 30_000);
    far_out_of_range_saturates_without_wrapping::<Q16>(29_000, 30_000);
    far_out_of_range_saturates_without_wrapping::<Q32>(29_000, 30_000);
    // At the very edge of Q16's range: x + h·v would exceed 32768.
    far_out_of_range_saturates_without_wrapping::<f32>(32_700, 32_767);
    far_out_of_range_saturates_without_wrapping::<Q16>(32_700, 32_767);
    far_out_of_range_saturates_without_wrapping::<Q32>(32_700, 32_767);
}
