//! XPBD compliance [XPBD]: `α = 0` is rigid PBD, a compliant constraint is a
//! spring of stiffness `1/α` whose behaviour does not depend on the substep
//! or iteration count.
#![cfg(feature = "xpbd")]
// Index loops over small fixed tables read more clearly here.
#![allow(clippy::needless_range_loop)]

use smolpbd::{DistanceKind, ParticleDesc, Stiffness, Vec3, World, WorldConfig};

type V = Vec3<f32>;
type W = World<f32, 16, 32, 1>;

fn v(x: f32, y: f32, z: f32) -> V {
    Vec3::new(x, y, z)
}

/// A pinned chain of 8 links with the given stiffness on every link, each
/// link created 0–30 % longer than its rest length 0.2 m, stepped `frames`
/// frames; the final positions.
fn chain(stiffness: Stiffness<f32>, substeps: u32, iterations: u32, frames: u32) -> [V; 8] {
    let cfg = WorldConfig { substeps, iterations, particle_collisions: false, ..WorldConfig::default() };
    let mut w = W::try_new(cfg).unwrap();
    let mut prev = w.add_particle(ParticleDesc::new(v(0.0, 3.0, 0.0)).fixed()).unwrap();
    let mut hs = [prev; 8];
    for i in 1..8 {
        let x = v(0.2 * i as f32 + 0.01 * (i * i) as f32, 3.0, 0.1 * i as f32);
        let h = w.add_particle(ParticleDesc::new(x).with_mass(0.1 * i as f32)).unwrap();
        w.add_distance_with_rest(prev, h, 0.2, DistanceKind::Equal, stiffness).unwrap();
        hs[i] = h;
        prev = h;
    }
    for _ in 0..frames {
        w.step().unwrap();
    }
    hs.map(|h| w.position(h).unwrap())
}

/// With α = 0, `Δλ = −C / Σ wᵢ|∇C|²` and the correction is PBD's with
/// k' = 1: one step of a stretched chain lands on the same positions within
/// 2e-5 m. The two paths round differently (PBD computes the mass shares
/// `k'·w/Σw` first), so they are not bit-identical, and a one-ulp difference
/// (2.4e-7 at the chain's 3 m height) is re-read as a velocity `δ/h` at the
/// end of each substep, so it roughly doubles per substep: measured 5.6e-6
/// after 8 substeps. A swinging chain is chaotic, so after 90 frames the two
/// trajectories are compared by what the solver controls — the largest link
/// stretch agrees within 1 mm + 20% — and by their centre-of-mass height,
/// which follows the same energy and agrees within 1 cm.
#[test]
fn zero_compliance_behaves_like_rigid_pbd() {
    for (substeps, iterations) in [(1u32, 1u32), (4, 2), (8, 1), (2, 8)] {
        let pbd = chain(Stiffness::RIGID, substeps, iterations, 1);
        let xpbd = chain(Stiffness::Compliance(0.0), substeps, iterations, 1);
        for i in 0..8 {
            assert!(
                (pbd[i] - xpbd[i]).length() <= 2e-5,
                "substeps {substeps} iterations {iterations} particle {i}: {:?} vs {:?}",
                pbd[i],
                xpbd[i]
            );
        }
        let pbd = chain(Stiffness::RIGID, substeps, iterations, 90);
        let xpbd = chain(Stiffness::Compliance(0.0), substeps, iterations, 90);
        let stretch = |r: &[V; 8]| (1..8).map(|i| ((r[i] - r[i - 1]).length() - 0.2).abs()).fold(0.0f32, f32::max);
        let (sa, sb) = (stretch(&pbd), stretch(&xpbd));
        assert!(
            (sa - sb).abs() <= 1e-3 + 0.2 * sa,
            "substeps {substeps} iterations {iterations}: stretch {sa} vs {sb}"
        );
        let height = |r: &[V; 8]| (1..8).map(|i| 0.1 * i as f32 * r[i].y).sum::<f32>() / 2.8;
        let (a, b) = (height(&pbd), height(&xpbd));
        assert!((a - b).abs() <= 0.01, "substeps {substeps} iterations {iterations}: centre of mass at {a} vs {b}");
    }
}

/// A mass m hanging from a fixed pin on a compliant constraint settles where
/// the constraint force `λ/h²` balances gravity: `C = −α̃ λ = α m g`, a
/// spring of stiffness 1/α. Table over (kind, α, m, substeps, iterations);
/// global damping d = 0.05 per step settles the oscillation in 600 frames.
/// Because Algorithm 1 damps *after* adding gravity to v, every substep's
/// gravity increment is damped by `d' = 1 − (1 − d)^(1/substeps)` too, so the
/// effective load is `(1 − d') m g` (1.3 % less for 4 substeps); the
/// expectation includes that factor. Tolerance: 0.5 % of `α m g`.
#[test]
fn hanging_mass_on_compliant_constraint_stretches_by_alpha_m_g() {
    let g = 9.81f32;
    #[rustfmt::skip]
    let table: [(&str, f32, f32, u32, u32); 9] = [
        ("distance", 1e-3, 1.0, 4, 1),
        ("distance", 1e-3, 1.0, 1, 1),
        ("distance", 1e-3, 1.0, 8, 4),
        ("distance", 1e-4, 2.0, 4, 2),
        ("distance", 1e-2, 0.5, 2, 1),
        ("distance", 1e-2, 0.5, 16, 1),
        ("attachment", 1e-3, 1.0, 4, 1),
        ("attachment", 5e-3, 0.3, 1, 4),
        ("attachment", 5e-3, 0.3, 8, 1),
    ];
    for (kind, alpha, m, substeps, iterations) in table {
        let cfg =
            WorldConfig { substeps, iterations, damping: 0.05, particle_collisions: false, ..WorldConfig::default() };
        let mut w = W::try_new(cfg).unwrap();
        let top = v(0.0, 2.0, 0.0);
        let pin = w.add_particle(ParticleDesc::new(top).fixed()).unwrap();
        let bob = w.add_particle(ParticleDesc::new(v(0.0, 1.0, 0.0)).with_mass(m)).unwrap();
        // Either way the unloaded bob sits 1 m below the pin.
        match kind {
            "distance" => w.add_distance(pin, bob, DistanceKind::Equal, Stiffness::Compliance(alpha)).map(|_| ()),
            _ => w.add_attachment(bob, v(0.0, 1.0, 0.0), Stiffness::Compliance(alpha)).map(|_| ()),
        }
        .unwrap();
        for _ in 0..600 {
            w.step().unwrap();
        }
        let x = w.position(bob).unwrap();
        let stretch = (top - x).length() - 1.0;
        let damped_load = 0.95f64.powf(1.0 / substeps as f64) as f32;
        let want = alpha * m * g * damped_load;
        assert!(
            (stretch - want).abs() <= 0.005 * want,
            "{kind} α {alpha} m {m} substeps {substeps} iterations {iterations}: stretch {stretch}, want {want}"
        );
        // Settled: what is left is the velocity-reconstruction noise of
        // `(p − x)/h` (tens of ε|x|/h, ~4e-3 m/s at 16 substeps).
        let speed = w.velocity(bob).unwrap().length();
        assert!(speed < 1e-2, "{kind} α {alpha} substeps {substeps}: not settled, |v| = {speed} m/s");
    }
}

/// The oscillation period of a mass on a compliant spring, measured between
/// successive stretch maxima over 3 s without damping, frame resolution.
fn period(alpha: f32, m: f32, substeps: u32, iterations: u32) -> f32 {
    let cfg =
        WorldConfig { substeps, iterations, gravity: Vec3::ZERO, particle_collisions: false, ..WorldConfig::default() };
    let mut w = W::try_new(cfg).unwrap();
    let a = w.add_particle(ParticleDesc::new(v(0.0, 0.0, 0.0)).fixed()).unwrap();
    let b = w.add_particle(ParticleDesc::new(v(1.05, 0.0, 0.0)).with_mass(m)).unwrap();
    w.add_distance_with_rest(a, b, 1.0, DistanceKind::Equal, Stiffness::Compliance(alpha)).unwrap();
    let dt = w.config().dt;
    let (mut prev2, mut prev1) = (f32::MIN, f32::MIN);
    let mut maxima = [0.0f32; 64];
    let mut n = 0;
    for f in 0..180 {
        w.step().unwrap();
        let s = w.position(b).unwrap().x - 1.0;
        if prev1 > prev2 && prev1 >= s && f > 1 && n < 64 {
            // Parabolic interpolation of the peak between frames f−2, f−1, f.
            let denom = prev2 - 2.0 * prev1 + s;
            let off = if denom != 0.0 { 0.5 * (prev2 - s) / denom } else { 0.0 };
            maxima[n] = (f as f32 - 1.0 + off) * dt;
            n += 1;
        }
        prev2 = prev1;
        prev1 = s;
    }
    assert!(n >= 3, "too few oscillations observed");
    (maxima[n - 1] - maxima[0]) / (n - 1) as f32
}

/// Stiffness independent of the substep and iteration count: the spring's
/// period matches `2π √(α m)` within 3 % for substeps 2–16 and iterations
/// 1–4 (XPBD's compliance is a material property; PBD's k is not).
#[test]
fn compliant_spring_period_is_independent_of_substeps_and_iterations() {
    let (alpha, m) = (2e-3f32, 1.0f32);
    let want = 2.0 * core::f32::consts::PI * (alpha * m).sqrt();
    for (substeps, iterations) in [(2u32, 1u32), (4, 1), (8, 1), (16, 1), (4, 2), (4, 4), (8, 2)] {
        let t = period(alpha, m, substeps, iterations);
        assert!(
            (t - want).abs() <= 0.03 * want,
            "substeps {substeps} iterations {iterations}: period {t} s, want {want} s"
        );
    }
}
