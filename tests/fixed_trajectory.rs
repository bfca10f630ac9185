//! Fixed-point against f32 over 5 s (300 frames at 60 Hz) of the chain and
//! the cloth scenes: every particle's position after every frame, compared
//! with the f32 run of the same scene. Reports the largest and the RMS
//! distance (over all particles and frames) and the largest at the last
//! frame, relative to the scene's size `L` (chain: 31 links × 0.1 m =
//! 3.1 m; cloth: 31 × 5 cm = 1.55 m on a side).
//!
//! Why Q16 deviates at all: its substep `h = 1/480 s` is 137 lsb where
//! 136.5 would be exact (src/fixed/mod.rs), so its clock runs 0.35 % ahead;
//! a pendulum of period ~2 s is then ~0.05 rad ahead after 5 s, up to ~0.1 m at the free
//! end of a 3 m chain. Q32's `h` is exact to 2.3·10⁻¹⁰ s, so it differs
//! from f32 only by rounding (f32's own 10⁻⁷ relative), grown by the
//! chain's sensitivity. The cloth is different: where its folds slide off
//! the sphere is decided by tiny differences, so both fixed-point runs end
//! up a fold's size away from f32 (see the cloth test).
//!
//! Run with `--nocapture` for the table (the README quotes it).

use smolpbd::scenes::{run_view, Scene};
use smolpbd::{Real, Q16, Q32};

const FRAMES: u32 = 300;

/// Positions of every particle after every frame `1..=FRAMES`.
fn trajectory<R: Real>(scene: Scene) -> Vec<Vec<[f64; 3]>> {
    let mut out = Vec::new();
    run_view::<R>(scene, FRAMES, &mut |frame, w| {
        if frame > 0 {
            let mut xs = Vec::new();
            w.for_each_particle(&mut |x, _, _| xs.push([x.x.to_f64(), x.y.to_f64(), x.z.to_f64()]));
            out.push(xs);
        }
    })
    .expect("scene runs");
    out
}

struct Deviation {
    max: f64,
    rms: f64,
    last_max: f64,
}

fn deviation(a: &[Vec<[f64; 3]>], b: &[Vec<[f64; 3]>]) -> Deviation {
    assert_eq!(a.len(), b.len());
    let (mut max, mut sum2, mut n, mut last_max) = (0.0f64, 0.0, 0usize, 0.0f64);
    for (k, (fa, fb)) in a.iter().zip(b).enumerate() {
        assert_eq!(fa.len(), fb.len(), "same particles every frame");
        for (p, q) in fa.iter().zip(fb) {
            let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
            max = max.max(d2.sqrt());
            sum2 += d2;
            n += 1;
            if k + 1 == a.len() {
                last_max = last_max.max(d2.sqrt());
            }
        }
    }
    Deviation { max, rms: (sum2 / n as f64).sqrt(), last_max }
}

/// Furthest any particle moved from its first-frame position: the deviation
/// bounds mean something only against motion much larger than them.
fn travel(t: &[Vec<[f64; 3]>]) -> f64 {
    let first = &t[0];
    t.iter()
        .flat_map(|f| {
            f.iter()
                .zip(first)
                .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt())
        })
        .fold(0.0, f64::max)
}

/// (scalar, max/L, rms/L) tolerances per scene.
type Tolerances = [(&'static str, f64, f64); 2];

fn compare(scene: Scene, size: f64, tol: Tolerances) {
    let reference = trajectory::<f32>(scene);
    let moved = travel(&reference);
    assert!(moved > 0.3 * size, "{scene:?}: the f32 run moved only {moved} m");
    println!("{:?} over {FRAMES} frames, L = {size} m, f32 particles travel up to {moved:.2} m", scene);
    println!("scalar   max |x - x_f32| (m)   RMS (m)     at frame {FRAMES}: max (m)   max/L     RMS/L");
    let runs = [("Q16.16", trajectory::<Q16>(scene)), ("Q32.32", trajectory::<Q32>(scene))];
    for ((name, run), (tol_name, max_tol, rms_tol)) in runs.iter().zip(tol) {
        assert_eq!(*name, tol_name);
        let d = deviation(run, &reference);
        println!(
            "{name}   {:18.3e}   {:9.3e}   {:22.3e}   {:7.2e}   {:7.2e}",
            d.max,
            d.rms,
            d.last_max,
            d.max / size,
            d.rms / size
        );
        assert!(d.max <= max_tol * size, "{scene:?} {name}: max deviation {} m > {max_tol} L", d.max);
        assert!(d.rms <= rms_tol * size, "{scene:?} {name}: RMS deviation {} m > {rms_tol} L", d.rms);
    }
}

// Tolerances are about 2-3x the measured deviation (README, fixed-point
// section), each justified by the physics below; `micromath` (an approximate
// f32 sqrt in the reference itself) widens the Q32 rows to Q16's.

#[test]
fn chain_trajectory_in_fixed_point_tracks_f32_for_five_seconds() {
    // Q16: the 0.35 % fast clock (module doc) puts the free end a few cm off
    // (a 0.05 rad phase lead of a 3 m pendulum is ~0.1 L at most; measured
    // 0.026 L max, 0.006 L RMS). Q32: rounding only (measured 3e-5 L).
    let q32 = if cfg!(feature = "micromath") { (0.05, 0.015) } else { (3e-4, 5e-5) };
    compare(Scene::Chain, 3.1, [("Q16.16", 0.05, 0.015), ("Q32.32", q32.0, q32.1)]);
}

#[test]
fn cloth_trajectory_in_fixed_point_tracks_f32_for_five_seconds() {
    // The cloth, pinned at two corners, drapes over a sphere: which way a
    // fold slides off the sphere is a symmetry-breaking choice that a tiny
    // difference decides, so once a fixed-point run takes another fold the
    // deviation is the size of a fold (~0.2 m), not of the rounding. Even
    // Q32's rounding-level differences do it (measured 0.12 L max during
    // the drape, 0.009 L RMS); Q16 0.149 L max, 0.048 L RMS. Bounds: 0.25 L
    // max for both; RMS 0.08 L (Q16) and 0.03 L (Q32).
    let q32 = if cfg!(feature = "micromath") { (0.25, 0.08) } else { (0.25, 0.03) };
    compare(Scene::Cloth, 1.55, [("Q16.16", 0.25, 0.08), ("Q32.32", q32.0, q32.1)]);
}
