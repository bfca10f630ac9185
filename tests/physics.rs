//! Integration and conservation properties of the step: symplectic Euler free
//! fall, momentum of isolated systems, rigid-mode damping [PBD07 §3.5],
//! determinism of reruns.

// Index loops over small fixed tables read more clearly here.
#![allow(clippy::needless_range_loop)]

use smolpbd::scenes::{self, Scene};
use smolpbd::{DistanceKind, ParticleDesc, ParticleHandle, Stiffness, Vec3, World, WorldConfig};

type V = Vec3<f32>;

fn v(x: f32, y: f32, z: f32) -> V {
    Vec3::new(x, y, z)
}

/// A config without gravity, damping or collisions.
fn isolated(substeps: u32, iterations: u32) -> WorldConfig<f32> {
    WorldConfig { gravity: Vec3::ZERO, substeps, iterations, particle_collisions: false, ..WorldConfig::default() }
}

/// A small deterministic generator (64-bit LCG, Knuth's constants) so the
/// "random" systems are the same on every run and target.
struct Lcg(u64);
impl Lcg {
    fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 40) as f32) / ((1u64 << 24) as f32)
    }
    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }
    fn vec(&mut self, s: f32) -> V {
        v(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
    fn index(&mut self, n: usize) -> usize {
        ((self.next_f32() * n as f32) as usize).min(n - 1)
    }
}

// ----- free fall -------------------------------------------------------------

/// Symplectic Euler per substep h: `v_{k+1} = v_k + h g`, `x_{k+1} = x_k + h v_{k+1}`,
/// whose closed form is `x_n = x_0 + n h v_0 + h² g n(n+1)/2`, `v_n = v_0 + n h g`.
/// With dyadic data (dt = 1/64, g = −8, v₀ = (1, 2, −0.5)) every intermediate
/// is exactly representable in f32, so the step must reproduce the closed form
/// bit for bit (tolerance: 0 ulp).
#[test]
fn free_fall_with_dyadic_data_matches_closed_form_symplectic_euler_exactly() {
    // (substeps, frames)
    let table: [(u32, u32); 4] = [(1, 64), (2, 64), (4, 32), (8, 16)];
    for (substeps, frames) in table {
        let dt = 1.0f32 / 64.0;
        let g = v(0.0, -8.0, 0.0);
        let cfg = WorldConfig { gravity: g, dt, ..isolated(substeps, 1) };
        let mut w: World<f32, 1, 1, 1> = World::try_new(cfg).unwrap();
        let (x0, v0) = (v(0.25, 3.0, -1.0), v(1.0, 2.0, -0.5));
        let p = w.add_particle(ParticleDesc::new(x0).with_velocity(v0)).unwrap();
        let h = dt / substeps as f32;
        for f in 1..=frames {
            w.step().unwrap();
            let n = (f * substeps) as f32;
            let x_want = x0 + v0 * (n * h) + g * (h * h * n * (n + 1.0) / 2.0);
            let v_want = v0 + g * (n * h);
            assert_eq!(w.position(p).unwrap(), x_want, "x after frame {f}, substeps {substeps}");
            assert_eq!(w.velocity(p).unwrap(), v_want, "v after frame {f}, substeps {substeps}");
        }
    }
}

/// The same sequence with the default (non-dyadic) dt = 1/60 and g = −9.81,
/// compared with the closed form evaluated in f64. PBD reconstructs the
/// velocity as `v = (p − x)/h`, so the rounding of `p` (≤ ε|x|/2) enters `v`
/// amplified by `1/h` and is then integrated: after n substeps the position
/// error is bounded by about `n²/2 · ε|x|` and the velocity error by
/// `n ε|x| / h` (plus a few ulps of |v| per substep). Stated tolerances:
/// `(n²/2 + 4n) ε max|x|` for x, `n ε max|x| / h + 4n ε max|v|` for v.
#[test]
fn free_fall_with_default_config_tracks_closed_form_within_accumulated_rounding() {
    // (substeps, frames, v0)
    let table: [(u32, u32, [f64; 3]); 3] =
        [(1, 120, [0.0, 0.0, 0.0]), (4, 60, [3.0, 10.0, -2.0]), (8, 30, [-1.5, 0.5, 7.0])];
    for (substeps, frames, v0a) in table {
        let cfg = WorldConfig { substeps, particle_collisions: false, ..WorldConfig::default() };
        let g = cfg.gravity;
        let mut w: World<f32, 1, 1, 1> = World::try_new(cfg).unwrap();
        let x0 = [0.5f64, 100.0, -3.0];
        let p = w
            .add_particle(ParticleDesc::new(v(x0[0] as f32, x0[1] as f32, x0[2] as f32)).with_velocity(v(
                v0a[0] as f32,
                v0a[1] as f32,
                v0a[2] as f32,
            )))
            .unwrap();
        let h = (1.0f32 / 60.0 / substeps as f32) as f64;
        let gg = [g.x as f64, g.y as f64, g.z as f64];
        for _ in 0..frames {
            w.step().unwrap();
        }
        let n = (frames * substeps) as f64;
        let got_x = w.position(p).unwrap().to_array();
        let got_v = w.velocity(p).unwrap().to_array();
        let ulp = f32::EPSILON as f64;
        for a in 0..3 {
            let xw = x0[a] + n * h * v0a[a] + h * h * gg[a] * n * (n + 1.0) / 2.0;
            let vw = v0a[a] + n * h * gg[a];
            let xmax = x0.iter().chain(&[xw]).fold(1.0f64, |m, q| m.max(q.abs()));
            let vmax = v0a.iter().chain(&[vw]).fold(1.0f64, |m, q| m.max(q.abs()));
            let tol_x = (n * n / 2.0 + 4.0 * n) * ulp * xmax;
            let tol_v = n * ulp * xmax / h + 4.0 * n * ulp * vmax;
            assert!(
                (got_x[a] as f64 - xw).abs() <= tol_x,
                "substeps {substeps} axis {a}: x {} vs {xw} (tol {tol_x:e})",
                got_x[a]
            );
            assert!(
                (got_v[a] as f64 - vw).abs() <= tol_v,
                "substeps {substeps} axis {a}: v {} vs {vw} (tol {tol_v:e})",
                got_v[a]
            );
        }
    }
}

// ----- momentum ----------------------------------------------------------------

fn momenta<const P: usize, const C: usize>(w: &World<f32, P, C, 1>) -> (V, V, f32) {
    // (linear momentum, angular momentum about the origin, Σ m|v|(|x|+1) as a scale)
    let (mut lin, mut ang, mut scale) = (V::ZERO, V::ZERO, 0.0f32);
    for (h, x, _) in w.particles() {
        let wi = w.inv_mass(h).unwrap();
        if wi == 0.0 {
            continue;
        }
        let m = 1.0 / wi;
        let vel = w.velocity(h).unwrap();
        lin += vel * m;
        ang += x.cross(vel * m);
        scale += m * vel.length() * (x.length() + 1.0);
    }
    (lin, ang, scale)
}

/// A random isolated system: 24 free particles of masses 0.1–10 kg with random
/// velocities, tied by random distance (all three kinds, random rest lengths
/// and stiffnesses), bending and volume constraints; no gravity, no colliders.
fn random_isolated_system(seed: u64, substeps: u32, iterations: u32) -> World<f32, 24, 64, 1> {
    let mut rng = Lcg(seed);
    let mut w: World<f32, 24, 64, 1> = World::try_new(isolated(substeps, iterations)).unwrap();
    let mut hs: [Option<ParticleHandle>; 24] = [None; 24];
    for slot in hs.iter_mut() {
        let d = ParticleDesc::new(rng.vec(1.0)).with_mass(rng.range(0.1, 10.0)).with_velocity(rng.vec(2.0));
        *slot = Some(w.add_particle(d).unwrap());
    }
    let h = |i: usize| hs[i].unwrap();
    let kinds = [DistanceKind::Equal, DistanceKind::MaxLength, DistanceKind::MinLength];
    for c in 0..40 {
        let a = rng.index(24);
        let b = (a + 1 + rng.index(23)) % 24;
        let rest = rng.range(0.2, 1.5);
        let k = rng.range(0.2, 1.0);
        w.add_distance_with_rest(h(a), h(b), rest, kinds[c % 3], Stiffness::Pbd(k)).unwrap();
    }
    // Random quadruples: a volume and a bending each (random points are
    // non-degenerate with overwhelming probability; skip the rare failures).
    let mut added = 0;
    while added < 16 {
        let mut q = [0usize; 4];
        for (j, e) in q.iter_mut().enumerate() {
            *e = (rng.index(6) * 4 + j) % 24;
        }
        let k = Stiffness::Pbd(rng.range(0.3, 1.0));
        let [a, b, c, d] = q.map(h);
        let r = if added % 2 == 0 {
            w.add_volume(a, b, c, d, k).map(|_| ())
        } else {
            w.add_bending(a, b, c, d, k).map(|_| ())
        };
        if r.is_ok() {
            added += 1;
        }
    }
    w
}

/// Every correction is `Δxᵢ = −s wᵢ ∇ᵢC` with `Σᵢ ∇ᵢC = 0` (translation
/// invariance), so `Σ mᵢ Δxᵢ = 0`: an isolated system keeps its linear
/// momentum up to rounding. The rounding is that of the positions: every
/// write of `pᵢ` rounds by ≤ ε|pᵢ|/2, and `v = (p − x)/h` divides it by h.
/// Stated tolerance, checked at every one of 120 steps:
/// `|ΔP| ≤ substeps · Σᵢ mᵢ ε (|xᵢ| + h|vᵢ|) (iterations · degᵢ + 2) / h`,
/// with degᵢ the number of constraints on particle i. A wrong weight in any
/// projection would break it by `m|Δx|/h`, orders of magnitude more.
#[test]
fn mass_weighted_corrections_conserve_linear_momentum_of_isolated_system() {
    // (seed, substeps, iterations)
    let table: [(u64, u32, u32); 4] = [(1, 1, 1), (2, 4, 2), (3, 2, 8), (4, 8, 1)];
    for (seed, substeps, iterations) in table {
        let mut w = random_isolated_system(seed, substeps, iterations);
        let mut deg = [0u32; 24];
        for (_, c) in w.constraints() {
            let (idx, n) = c.particle_indices();
            for &i in &idx[..n] {
                deg[i as usize] += 1;
            }
        }
        let h = w.config().substep();
        let mut exchanged = 0.0f32;
        let mut worst = 0.0f32;
        for frame in 0..120 {
            let (p0, _, _) = momenta(&w);
            let mut bound = 0.0f32;
            let before: [(V, V, f32); 24] = {
                let mut a = [(V::ZERO, V::ZERO, 0.0); 24];
                for (hd, x, _) in w.particles() {
                    let m = 1.0 / w.inv_mass(hd).unwrap();
                    let vel = w.velocity(hd).unwrap();
                    a[hd.index() as usize] = (x, vel, m);
                }
                a
            };
            w.step().unwrap();
            for (hd, x, _) in w.particles() {
                let (x0, v0, m) = before[hd.index() as usize];
                let reach = x0.length().max(x.length()) + h * v0.length();
                bound += m * f32::EPSILON * reach * (iterations * deg[hd.index() as usize] + 2) as f32 / h;
                exchanged += m * (w.velocity(hd).unwrap() - v0).length();
            }
            bound *= substeps as f32;
            let (p1, _, _) = momenta(&w);
            let d = (p1 - p0).length();
            worst = worst.max(d / bound);
            assert!(d <= bound, "seed {seed} frame {frame}: |ΔP| = {d:e} > rounding bound {bound:e}");
        }
        // The constraints really exchanged momentum (far more than the bound).
        assert!(exchanged > 1.0, "seed {seed}: constraints exchanged only {exchanged}");
        assert!(worst < 1.0);
    }
}

/// One projection of a rotation-invariant constraint exerts no net torque:
/// `Σ xᵢ × ∇ᵢC = 0` (for volume this is an identity of the cross products;
/// for isometric bending `Σ Kᵢ xᵢ × u = u × u = 0`). With particles at rest,
/// one substep and one pass, the angular momentum after the step is
/// `Σ mᵢ xᵢ × Δxᵢ / h`, which must be 0 up to rounding. Tolerance: 1e-5 of
/// `Σ mᵢ |vᵢ| (|xᵢ| + 1)`.
#[test]
fn single_projection_exerts_no_net_force_or_torque() {
    for kind in ["distance", "bending", "volume"] {
        for seed in 10..20u64 {
            let mut rng = Lcg(seed);
            let mut w: World<f32, 4, 1, 1> = World::try_new(isolated(1, 1)).unwrap();
            let rest = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.3, 0.9, 0.0), v(0.6, -0.8, 0.1)];
            let mut hs = [None; 4];
            for i in 0..4 {
                let d = ParticleDesc::new(rest[i] + rng.vec(0.05)).with_mass(rng.range(0.2, 5.0));
                hs[i] = Some(w.add_particle(d).unwrap());
            }
            let [a, b, c, d] = hs.map(Option::unwrap);
            match kind {
                "distance" => w.add_distance_with_rest(a, b, 0.5, DistanceKind::Equal, Stiffness::RIGID).map(|_| ()),
                "bending" => w.add_bending(a, b, c, d, Stiffness::RIGID).map(|_| ()),
                _ => w.add_volume(a, b, c, d, Stiffness::RIGID).map(|_| ()),
            }
            .unwrap();
            // Deform: move each particle by a random offset (teleport, no velocity).
            for h in [a, b, c, d] {
                let x = w.position(h).unwrap();
                w.set_position(h, x + rng.vec(0.3)).unwrap();
            }
            w.step().unwrap();
            let (lin, ang, scale) = momenta(&w);
            assert!(scale > 1e-3, "{kind} seed {seed}: the projection did nothing");
            let tol = 1e-5 * scale;
            assert!(lin.length() <= tol, "{kind} seed {seed}: net force, P = {lin:?} (tol {tol:e})");
            assert!(ang.length() <= tol, "{kind} seed {seed}: net torque, L = {ang:?} (tol {tol:e})");
        }
    }
}

/// Over many steps PBD does not conserve angular momentum exactly (the
/// projection uses the predicted positions, and rotation is lost as
/// `sin(ωh)/(ωh)`), but the drift is a discretisation error of the
/// constrained equations of motion: it vanishes as h → 0. A spinning
/// isolated system held by rigid constraints that are satisfied at the start
/// (so that the continuous problem is well posed) must show at least 4× less
/// relative drift with 8× smaller substeps (first order gives 8×).
#[test]
fn angular_momentum_drift_of_isolated_system_shrinks_with_the_substep() {
    let drift = |substeps: u32| {
        let mut rng = Lcg(7);
        let mut w: World<f32, 12, 48, 1> = World::try_new(isolated(substeps, 1)).unwrap();
        let omega = v(0.0, 3.0, 1.0);
        let mut hs = [None; 12];
        for slot in hs.iter_mut() {
            let x = rng.vec(1.0);
            let vel = omega.cross(x) + rng.vec(0.3);
            let d = ParticleDesc::new(x).with_mass(rng.range(0.1, 10.0)).with_velocity(vel);
            *slot = Some(w.add_particle(d).unwrap());
        }
        let h = hs.map(Option::unwrap);
        for i in 0..12 {
            w.add_distance(h[i], h[(i + 1) % 12], DistanceKind::Equal, Stiffness::RIGID).unwrap();
            w.add_distance(h[i], h[(i + 5) % 12], DistanceKind::Equal, Stiffness::RIGID).unwrap();
        }
        for i in 0..4 {
            w.add_volume(h[i], h[i + 4], h[i + 8], h[(i + 3) % 12], Stiffness::RIGID).unwrap();
        }
        let (_, l0, _) = momenta(&w);
        for _ in 0..30 {
            w.step().unwrap();
        }
        let (_, l1, _) = momenta(&w);
        (l1 - l0).length() / l0.length()
    };
    let coarse = drift(1);
    let fine = drift(8);
    assert!(coarse > 1e-4, "the coarse run must show drift for the comparison to mean anything: {coarse:e}");
    assert!(fine * 4.0 <= coarse, "relative L drift: substeps 1 → {coarse:e}, substeps 8 → {fine:e}");
}

// ----- rigid-mode damping --------------------------------------------------------

/// A non-collinear cluster of 6 particles (masses 0.5–3 kg) in damping group 1.
fn cluster(
    cfg: WorldConfig<f32>,
    v_cm: V,
    omega: V,
    wobble: f32,
    damping: f32,
) -> (World<f32, 6, 16, 1>, [ParticleHandle; 6]) {
    let mut w: World<f32, 6, 16, 1> = World::try_new(cfg).unwrap();
    let xs =
        [v(0.0, 0.0, 0.0), v(1.0, 0.2, 0.0), v(0.1, 1.0, 0.3), v(0.2, 0.1, 1.0), v(0.9, 0.8, 0.7), v(-0.5, 0.4, 0.2)];
    let ms = [1.0, 0.5, 2.0, 3.0, 1.5, 0.7];
    let mut rng = Lcg(99);
    let mut hs = [None; 6];
    for i in 0..6 {
        let vel = v_cm + omega.cross(xs[i]) + rng.vec(wobble);
        let d = ParticleDesc::new(xs[i]).with_mass(ms[i]).with_velocity(vel).with_group(1);
        hs[i] = Some(w.add_particle(d).unwrap());
    }
    w.set_group_damping(1, damping).unwrap();
    (w, hs.map(Option::unwrap))
}

/// Rigid-mode damping removes only the velocity relative to the best-fit rigid
/// motion `v_cm + ω × r` [PBD07 §3.5]. A cluster moving rigidly (no
/// constraints, one substep so positions do not change before damping) keeps
/// every particle's velocity to 1e-5 relative, even with k = 0.9 — whereas
/// global damping of the same k would remove 90 %.
#[test]
fn rigid_mode_damping_leaves_rigid_translation_and_rotation_unchanged() {
    // (v_cm, ω, k)
    let table: [(V, V, f32); 4] = [
        (v(1.0, -2.0, 0.5), V::ZERO, 0.9),
        (V::ZERO, v(0.0, 0.0, 2.0), 0.9),
        (v(0.3, 0.0, -1.0), v(1.0, 2.0, -0.5), 0.5),
        (v(-4.0, 1.0, 0.0), v(-3.0, 0.2, 0.7), 1.0),
    ];
    for (v_cm, omega, k) in table {
        let (mut w, hs) = cluster(isolated(1, 1), v_cm, omega, 0.0, k);
        let before: [V; 6] = hs.map(|h| w.velocity(h).unwrap());
        w.step().unwrap();
        for (i, h) in hs.iter().enumerate() {
            let after = w.velocity(*h).unwrap();
            let tol = 1e-5 * before[i].length().max(1.0);
            assert!(
                (after - before[i]).length() <= tol,
                "v_cm {v_cm:?} ω {omega:?} k {k}: particle {i} {:?} -> {after:?}",
                before[i]
            );
        }
    }
}

/// Rigid-mode damping with k removes the fraction k of each particle's
/// deformation velocity `δvᵢ = vᵢ − (v_cm + ω × rᵢ)` and keeps the group's
/// linear and angular momentum (it is a mass-weighted projection). After one
/// step: the deformation kinetic energy is `(1 − k)²` of what it was
/// (tolerance 1e-4 relative) and P, L change by less than 1e-5 of their scale.
#[test]
fn rigid_mode_damping_removes_deformation_velocity_and_keeps_momentum() {
    let table: [(V, V, f32); 3] = [
        (v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), 0.5),
        (V::ZERO, v(2.0, -1.0, 0.5), 0.25),
        (v(0.0, 3.0, 0.0), V::ZERO, 1.0),
    ];
    for (v_cm, omega, k) in table {
        let (mut w, hs) = cluster(isolated(1, 1), v_cm, omega, 1.5, k);
        let def_ke = |w: &World<f32, 6, 16, 1>| {
            // The deformation energy about the group's own rigid fit.
            let (mut m_sum, mut xc, mut vc) = (0.0f32, V::ZERO, V::ZERO);
            for h in hs {
                let m = 1.0 / w.inv_mass(h).unwrap();
                m_sum += m;
                xc += w.position(h).unwrap() * m;
                vc += w.velocity(h).unwrap() * m;
            }
            xc *= 1.0 / m_sum;
            vc *= 1.0 / m_sum;
            let (mut l, mut i) = (V::ZERO, smolpbd::Mat3::<f32>::ZERO);
            for h in hs {
                let m = 1.0 / w.inv_mass(h).unwrap();
                let r = w.position(h).unwrap() - xc;
                l += r.cross(w.velocity(h).unwrap() * m);
                let s = smolpbd::Mat3::skew(r);
                i = i + s.mul_mat3(&s.transpose()).mul_scalar(m);
            }
            let om = i.inverse_checked(1e-12).unwrap().mul_vec3(l);
            let mut e = 0.0f32;
            for h in hs {
                let m = 1.0 / w.inv_mass(h).unwrap();
                let r = w.position(h).unwrap() - xc;
                let dv = w.velocity(h).unwrap() - (vc + om.cross(r));
                e += 0.5 * m * dv.length_squared();
            }
            e
        };
        // Measure the deformation energy at the positions damping sees (the
        // start of the step) and compare it with the after-step velocities at
        // those same positions: one substep, and free particles move in
        // straight lines, so damping is the only velocity change.
        let e0 = def_ke(&w);
        let (p0, l0, s0) = momenta(&w);
        let xs: [V; 6] = hs.map(|h| w.position(h).unwrap());
        w.step().unwrap();
        for i in 0..6 {
            w.set_position(hs[i], xs[i]).unwrap();
        }
        let e1 = def_ke(&w);
        let want = e0 * (1.0 - k) * (1.0 - k);
        assert!(e0 > 0.1, "the test cluster must deform");
        assert!((e1 - want).abs() <= 1e-4 * e0, "k {k}: deformation energy {e0} -> {e1}, want {want}");
        let (p1, l1, _) = momenta(&w);
        assert!((p1 - p0).length() <= 1e-5 * s0, "k {k}: P {p0:?} -> {p1:?}");
        assert!((l1 - l0).length() <= 1e-5 * s0, "k {k}: L {l0:?} -> {l1:?}");
    }
}

/// A rigid cluster (all pairs held by rigid distance constraints) spinning
/// and flying for 60 frames: with rigid-mode damping k = 0.5 its final
/// centre-of-mass velocity and angular momentum match the undamped run
/// within 1e-3 relative, because only deformation is damped. A control with
/// global damping 0.5 must differ by more than 10 % (so the test can fail).
#[test]
fn rigid_mode_damping_does_not_slow_a_rigidly_spinning_cluster() {
    let run = |group_k: f32, global: f32| {
        let cfg = WorldConfig { damping: global, ..isolated(4, 2) };
        let (mut w, hs) = cluster(cfg, v(0.5, 1.0, 0.0), v(0.3, 2.0, -1.0), 0.0, group_k);
        for i in 0..6 {
            for j in i + 1..6 {
                w.add_distance(hs[i], hs[j], DistanceKind::Equal, Stiffness::RIGID).unwrap();
            }
        }
        for _ in 0..60 {
            w.step().unwrap();
        }
        let (p, l, _) = momenta(&w);
        (p, l)
    };
    let (p_free, l_free) = run(0.0, 0.0);
    let (p_damped, l_damped) = run(0.5, 0.0);
    let (p_global, l_global) = run(0.0, 0.5);
    assert!((p_damped - p_free).length() <= 1e-3 * p_free.length(), "P {p_free:?} vs {p_damped:?}");
    assert!((l_damped - l_free).length() <= 1e-3 * l_free.length(), "L {l_free:?} vs {l_damped:?}");
    assert!((l_global - l_free).length() > 0.1 * l_free.length(), "control: global damping must slow it");
    assert!((p_global - p_free).length() > 0.1 * p_free.length(), "control: global damping must slow it");
}

// ----- determinism -----------------------------------------------------------------

/// A scene with every constraint kind and a removal, hashed every frame.
fn mixed_scene_hashes(frames: usize) -> [u64; 64] {
    let cfg = WorldConfig { particle_collisions: false, damping: 0.01, ..WorldConfig::default() };
    let mut w: World<f32, 16, 48, 1> = World::try_new(cfg).unwrap();
    let mut hs = [None; 9];
    for i in 0..9 {
        let (r, c) = ((i / 3) as f32, (i % 3) as f32);
        let d = ParticleDesc::new(v(c * 0.3, 2.0, r * 0.3)).with_mass(0.1 + 0.05 * i as f32).with_group(1);
        hs[i] = Some(w.add_particle(d).unwrap());
    }
    let h = hs.map(Option::unwrap);
    for r in 0..3 {
        for c in 0..3 {
            let i = r * 3 + c;
            if c < 2 {
                w.add_distance(h[i], h[i + 1], DistanceKind::Equal, Stiffness::Pbd(0.9)).unwrap();
            }
            if r < 2 {
                w.add_distance(h[i], h[i + 3], DistanceKind::MaxLength, Stiffness::RIGID).unwrap();
            }
        }
    }
    w.add_bending(h[4], h[1], h[0], h[2], Stiffness::Pbd(0.3)).unwrap();
    let top = w.add_particle(ParticleDesc::new(v(0.0, 2.5, 0.0)).with_mass(0.2)).unwrap();
    w.add_volume(h[0], h[1], h[3], top, Stiffness::Pbd(0.8)).unwrap();
    let pin = w.add_attachment(h[2], v(0.6, 2.0, 0.0), Stiffness::RIGID).unwrap();
    w.set_group_damping(1, 0.2).unwrap();
    let mut out = [0u64; 64];
    for (f, o) in out.iter_mut().enumerate().take(frames) {
        if f == 20 {
            w.remove_particle(h[8]).unwrap();
        }
        w.set_attachment_target(pin, v(0.6 + 0.01 * f as f32, 2.0, 0.0)).unwrap();
        w.step().unwrap();
        *o = w.state_hash();
    }
    out
}

/// Determinism: the same calls twice in one process give the same hash at
/// every frame (tolerance: bit-identical), and the hash actually changes from
/// frame to frame (so equality is not vacuous).
#[test]
fn rerun_of_the_same_scene_gives_identical_hash_sequence() {
    let a = mixed_scene_hashes(64);
    let b = mixed_scene_hashes(64);
    assert_eq!(a, b);
    let distinct = a.windows(2).filter(|p| p[0] != p[1]).count();
    assert_eq!(distinct, 63, "the state must change every frame");

    // Every scene's first 120 frames (or all): the full lengths run to their
    // golden hashes in harness/tests/scenes.rs, which a run that differed
    // from its own rerun could not match.
    for &scene in Scene::ALL {
        let mut first = [0u64; 120];
        let mut second = [0u64; 120];
        let n = scene.frames().min(120);
        let ha = scenes::run::<f32>(scene, n, &mut |f, h| first[f as usize - 1] = h).unwrap();
        let hb = scenes::run::<f32>(scene, n, &mut |f, h| second[f as usize - 1] = h).unwrap();
        assert_eq!(ha, hb, "{}", scene.name());
        assert!(first == second, "{}: per-frame hashes differ", scene.name());
    }
}
