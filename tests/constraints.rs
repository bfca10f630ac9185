//! Each constraint kind does what its equation says: distance (equal, rope,
//! strut), the k' iteration-count correction [PBD07 §3.3], attachment,
//! isometric bending [Bergou 2006], tetrahedral volume; and handles,
//! removal and solve order.

// Index loops over small fixed tables read more clearly here.
#![allow(clippy::needless_range_loop)]

use smolpbd::{
    ConstraintHandle, DistanceKind, Error, ParticleDesc, ParticleHandle, Stiffness, Vec3, World, WorldConfig,
};

type V = Vec3<f32>;
type W = World<f32, 16, 32, 1>;

fn v(x: f32, y: f32, z: f32) -> V {
    Vec3::new(x, y, z)
}

fn isolated(substeps: u32, iterations: u32) -> WorldConfig<f32> {
    WorldConfig { gravity: Vec3::ZERO, substeps, iterations, particle_collisions: false, ..WorldConfig::default() }
}

fn world(substeps: u32, iterations: u32) -> W {
    W::try_new(isolated(substeps, iterations)).unwrap()
}

fn dist(w: &W, a: ParticleHandle, b: ParticleHandle) -> f32 {
    (w.position(a).unwrap() - w.position(b).unwrap()).length()
}

// ----- distance --------------------------------------------------------------

/// With k = 1, one substep and one iteration, a single projection puts the
/// pair exactly at the rest length (the constraint is linear along the line
/// of centres). Tolerance: 1e-6 relative. Also: the correction is split by
/// inverse mass, so the centre of mass does not move (1e-6 absolute).
#[test]
fn rigid_distance_projection_satisfies_the_constraint_in_one_pass() {
    // (x_a, x_b, m_a (0 = fixed), m_b, rest)
    let table: [(V, V, f32, f32, f32); 6] = [
        (v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0), 1.0, 1.0, 1.0),
        (v(0.0, 0.0, 0.0), v(0.1, 0.2, 0.3), 1.0, 3.0, 1.5),
        (v(1.0, -2.0, 0.5), v(-1.0, 0.7, 2.0), 0.2, 5.0, 0.25),
        (v(0.0, 0.0, 0.0), v(0.0, 0.0, 4.0), 0.0, 2.0, 1.0),
        (v(3.0, 3.0, 3.0), v(3.0, 3.1, 3.0), 7.0, 0.0, 2.0),
        (v(0.0, 0.0, 0.0), v(1e-3, 0.0, 0.0), 1.0, 1.0, 10.0),
    ];
    for (xa, xb, ma, mb, rest) in table {
        let mut w = world(1, 1);
        let desc =
            |x: V, m: f32| if m == 0.0 { ParticleDesc::new(x).fixed() } else { ParticleDesc::new(x).with_mass(m) };
        let a = w.add_particle(desc(xa, ma)).unwrap();
        let b = w.add_particle(desc(xb, mb)).unwrap();
        w.add_distance_with_rest(a, b, rest, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        w.step().unwrap();
        let d = dist(&w, a, b);
        assert!((d - rest).abs() <= 1e-6 * rest.max(1.0), "{xa:?}-{xb:?}: |d| = {d}, rest {rest}");
        if ma > 0.0 && mb > 0.0 {
            let cm0 = (xa * ma + xb * mb) * (1.0 / (ma + mb));
            let cm1 = (w.position(a).unwrap() * ma + w.position(b).unwrap() * mb) * (1.0 / (ma + mb));
            assert!((cm1 - cm0).length() <= 1e-6 * (1.0 + cm0.length()), "centre of mass moved: {cm0:?} -> {cm1:?}");
        } else if ma == 0.0 {
            assert_eq!(w.position(a).unwrap(), xa, "a fixed particle is never moved");
        } else {
            assert_eq!(w.position(b).unwrap(), xb, "a fixed particle is never moved");
        }
    }
}

/// A rope (`MaxLength`) only pulls and a strut (`MinLength`) only pushes:
/// on their inactive side the particles are untouched (bit-exact), on the
/// active side a rigid projection reaches the rest length (1e-6 relative).
#[test]
fn unilateral_distance_constraints_act_only_on_their_side() {
    // (kind, initial distance, rest, active)
    let table: [(DistanceKind, f32, f32, bool); 6] = [
        (DistanceKind::MaxLength, 2.0, 1.0, true),
        (DistanceKind::MaxLength, 0.5, 1.0, false),
        (DistanceKind::MaxLength, 1.0, 1.0, false),
        (DistanceKind::MinLength, 0.5, 1.0, true),
        (DistanceKind::MinLength, 2.0, 1.0, false),
        (DistanceKind::Equal, 0.5, 1.0, true),
    ];
    for (kind, d0, rest, active) in table {
        let mut w = world(1, 1);
        let a = w.add_particle(ParticleDesc::new(v(0.0, 0.0, 0.0))).unwrap();
        let b = w.add_particle(ParticleDesc::new(v(0.0, d0, 0.0)).with_mass(2.0)).unwrap();
        w.add_distance_with_rest(a, b, rest, kind, Stiffness::RIGID).unwrap();
        w.step().unwrap();
        let d = dist(&w, a, b);
        if active {
            assert!((d - rest).abs() <= 1e-6, "{kind:?} from {d0}: |d| = {d}, want {rest}");
        } else {
            assert_eq!(w.position(a).unwrap(), v(0.0, 0.0, 0.0), "{kind:?} from {d0} must not act");
            assert_eq!(w.position(b).unwrap(), v(0.0, d0, 0.0), "{kind:?} from {d0} must not act");
        }
    }
}

/// The error `|d| − rest` of a k = 0.5 spring between two equal free masses
/// (no gravity, starting at rest) after `steps` steps.
fn spring_errors(substeps: u32, iterations: u32, k: f32, steps: usize) -> [f32; 8] {
    let mut w = world(substeps, iterations);
    let a = w.add_particle(ParticleDesc::new(v(0.0, 0.0, 0.0))).unwrap();
    let b = w.add_particle(ParticleDesc::new(v(2.0, 0.0, 0.0))).unwrap();
    w.add_distance_with_rest(a, b, 1.0, DistanceKind::Equal, Stiffness::Pbd(k)).unwrap();
    let mut out = [0.0; 8];
    for e in out.iter_mut().take(steps) {
        w.step().unwrap();
        *e = dist(&w, a, b) - 1.0;
    }
    out
}

/// [PBD07 §3.3]: with `k' = 1 − (1 − k)^(1/n)` per pass, n passes remove the
/// fraction k of the error whatever n is. One step of one substep from rest:
/// the remaining error is `(1 − k) e₀` for iterations 1, 2, 4, 8 (tolerance
/// 1e-5 relative), while applying the raw k n times would leave `(1 − k)ⁿ e₀`
/// (the table's last column), which the measurement must *not* match.
#[test]
fn per_pass_stiffness_makes_error_removal_independent_of_iteration_count() {
    let k = 0.5f32;
    // (iterations, remaining fraction with the raw k: (1 − k)^n)
    let table: [(u32, f32); 4] = [(1, 0.5), (2, 0.25), (4, 0.0625), (8, 0.003_906_25)];
    for (iterations, raw) in table {
        let e = spring_errors(1, iterations, k, 1)[0];
        let want = 1.0 - k; // e₀ = 1
        assert!((e - want).abs() <= 1e-5, "iterations {iterations}: remaining {e}, want {want}");
        if iterations > 1 {
            assert!((e - raw).abs() > 0.1, "iterations {iterations}: indistinguishable from uncorrected k ({raw})");
        }
    }
}

/// With substeps, k' is spread over `substeps × iterations` passes, so each
/// substep removes the fraction `1 − r` with `r = (1 − k)^(1/substeps)` of the
/// error it sees; between substeps the velocity `(p − x)/h` carries the motion
/// on. For this 1-D spring starting at rest that gives the recurrence
/// `e₁ = r e₀`, `e_{j+1} = r (2 e_j − e_{j−1})` per substep. The measured error
/// after each of 8 steps must follow it (tolerance 1e-4 absolute) and must not
/// depend on the iteration count (1, 2, 4, 8 give the same sequence within
/// 1e-4). Note: the substep count *does* change the dynamics (PBD stiffness is
/// time-step dependent; XPBD's compliance is not, see tests/xpbd.rs).
#[test]
fn per_pass_stiffness_with_substeps_follows_the_substep_recurrence_for_every_iteration_count() {
    let k = 0.5f32;
    for substeps in [1u32, 2, 4] {
        let r = (1.0f64 - k as f64).powf(1.0 / substeps as f64);
        let mut want = [0.0f64; 8];
        let (mut prev, mut cur) = (1.0f64, r);
        let mut j = 1;
        for (s, slot) in want.iter_mut().enumerate() {
            while j < (s + 1) * substeps as usize {
                let next = r * (2.0 * cur - prev);
                prev = cur;
                cur = next;
                j += 1;
            }
            *slot = cur;
        }
        let reference = spring_errors(substeps, 1, k, 8);
        for iterations in [1u32, 2, 4, 8] {
            let got = spring_errors(substeps, iterations, k, 8);
            for s in 0..8 {
                assert!(
                    (got[s] as f64 - want[s]).abs() <= 1e-4,
                    "substeps {substeps} iterations {iterations} step {s}: error {} vs recurrence {}",
                    got[s],
                    want[s]
                );
                assert!(
                    (got[s] - reference[s]).abs() <= 1e-4,
                    "substeps {substeps}: iterations {iterations} differs from 1 at step {s}"
                );
            }
        }
    }
}

// ----- attachment --------------------------------------------------------------

/// A rigid attachment puts its particle exactly on the target every step,
/// however the target moves, gravity included (tolerance 1e-5). A soft one
/// (k = 0.3) lags behind a moving target and converges once it stops:
/// the remaining distance after 60 still frames is below 1e-3.
#[test]
fn attachment_follows_a_moving_target() {
    let cfg = WorldConfig { particle_collisions: false, ..WorldConfig::default() };
    let mut w: W = W::try_new(cfg).unwrap();
    let hard = w.add_particle(ParticleDesc::new(v(1.0, 0.0, 0.0)).with_mass(0.5)).unwrap();
    let soft = w.add_particle(ParticleDesc::new(v(1.0, 0.0, 1.0)).with_mass(0.5)).unwrap();
    let ch = w.add_attachment(hard, v(1.0, 0.0, 0.0), Stiffness::RIGID).unwrap();
    let cs = w.add_attachment(soft, v(1.0, 0.0, 1.0), Stiffness::Pbd(0.3)).unwrap();
    let mut max_lag = 0.0f32;
    for f in 0..120 {
        let t = f as f32 / 60.0;
        let (s, c) = (2.0 * t).sin_cos();
        let target = v(c, s, 0.0) * (1.0 + t);
        w.set_attachment_target(ch, target).unwrap();
        w.set_attachment_target(cs, target + v(0.0, 0.0, 1.0)).unwrap();
        w.step().unwrap();
        let got = w.position(hard).unwrap();
        assert!((got - target).length() <= 1e-5, "frame {f}: {got:?} vs target {target:?}");
        max_lag = max_lag.max((w.position(soft).unwrap() - (target + v(0.0, 0.0, 1.0))).length());
    }
    assert!(max_lag > 0.01, "a soft attachment lags behind a moving target (lag {max_lag})");
    let last = match w.constraint(cs).unwrap() {
        smolpbd::Constraint::Attachment(a) => a.target(),
        other => panic!("wrong kind {other:?}"),
    };
    // Hold the target still; gravity sags the soft particle by a bounded amount,
    // so turn gravity off to see pure convergence.
    w.set_config(WorldConfig { gravity: Vec3::ZERO, damping: 0.2, ..*w.config() }).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let rem = (w.position(soft).unwrap() - last).length();
    assert!(rem < 1e-3, "soft attachment did not converge on a still target: {rem}");
}

// ----- bending -------------------------------------------------------------------

/// Positions of a 4×4 patch in the plane through `o` spanned by `u`, `t`.
fn patch(o: V, u: V, t: V) -> [V; 16] {
    let mut xs = [V::ZERO; 16];
    for (i, x) in xs.iter_mut().enumerate() {
        let (r, c) = ((i / 4) as f32, (i % 4) as f32);
        // A slightly irregular grid, so the cotangent weights are not all equal.
        *x = o + u * (c * 0.25 + 0.03 * r) + t * (r * 0.2 + 0.02 * c * c);
    }
    xs
}

/// Builds the patch with structural distance constraints and isometric
/// bending across every interior edge of its triangulation.
fn cloth(xs: &[V; 16], k_bend: f32, iterations: u32) -> (World<f32, 16, 96, 1>, [ParticleHandle; 16]) {
    let mut w: World<f32, 16, 96, 1> = World::try_new(isolated(4, iterations)).unwrap();
    let mut hs = [None; 16];
    for i in 0..16 {
        hs[i] = Some(w.add_particle(ParticleDesc::new(xs[i]).with_mass(0.1)).unwrap());
    }
    let h = hs.map(Option::unwrap);
    let id = |r: usize, c: usize| r * 4 + c;
    for r in 0..4 {
        for c in 0..4 {
            if c < 3 {
                w.add_distance(h[id(r, c)], h[id(r, c + 1)], DistanceKind::Equal, Stiffness::RIGID).unwrap();
            }
            if r < 3 {
                w.add_distance(h[id(r, c)], h[id(r + 1, c)], DistanceKind::Equal, Stiffness::RIGID).unwrap();
            }
            if r < 3 && c < 3 {
                // Diagonal of the quad: the shared edge of its two triangles.
                w.add_distance(h[id(r, c)], h[id(r + 1, c + 1)], DistanceKind::Equal, Stiffness::RIGID).unwrap();
                w.add_bending(
                    h[id(r, c)],
                    h[id(r + 1, c + 1)],
                    h[id(r, c + 1)],
                    h[id(r + 1, c)],
                    Stiffness::Pbd(k_bend),
                )
                .unwrap();
            }
        }
    }
    (w, h)
}

/// Flat rest shape: a tilted, irregular flat patch with bending and
/// distance constraints and no gravity stays exactly where it is — no
/// drift out of its plane nor within it over 300 frames (tolerance 1e-5 m),
/// because the curvature vector `u = Σ Kᵢ xᵢ` of a flat configuration is 0.
#[test]
fn flat_cloth_patch_stays_flat_without_drift() {
    let u = v(1.0, 0.3, -0.2).normalize();
    let t = u.cross(v(0.2, 1.0, 0.5)).normalize();
    let n = u.cross(t);
    let o = v(0.4, 1.0, -0.7);
    let xs = patch(o, u, t);
    let (mut w, h) = cloth(&xs, 0.5, 2);
    for _ in 0..300 {
        w.step().unwrap();
    }
    for i in 0..16 {
        let x = w.position(h[i]).unwrap();
        assert!((x - o).dot(n).abs() <= 1e-5, "particle {i} left the plane by {}", (x - o).dot(n));
        assert!((x - xs[i]).length() <= 1e-5, "particle {i} drifted by {}", (x - xs[i]).length());
    }
}

/// The out-of-plane height of vertex 3 of a hinge (edge 0–1, wings 2, 3)
/// above the plane of the triangle (0, 1, 2).
fn hinge_height(w: &W, h: &[ParticleHandle; 4]) -> f32 {
    let x = h.map(|p| w.position(p).unwrap());
    let n = (x[1] - x[0]).cross(x[2] - x[0]).normalize();
    (x[3] - x[0]).dot(n)
}

/// Two triangles folded 60° about their shared edge, held by rigid edges and
/// isometric bending k = 0.2 (damping 0.05 per step), return toward flat:
/// after 240 frames the fold height is below 2 % of the initial one. The
/// bending projection is mass-weighted with `Σ Kᵢ = 0`, so the hinge's
/// linear momentum stays 0 up to rounding, masses 0.1–0.4 kg. The rounding
/// of positions is amplified by `1/h` in `v = (p − x)/h` and accumulates, so
/// the stated tolerance is relative to the momentum moving through the
/// hinge: `|Σ mᵢvᵢ| ≤ 1e-3 · max Σ mᵢ|vᵢ|`.
#[test]
fn folded_hinge_returns_toward_flat_and_keeps_momentum() {
    let cfg = WorldConfig { damping: 0.05, ..isolated(4, 2) };
    let mut w: W = W::try_new(cfg).unwrap();
    let flat = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.4, 0.8, 0.0), v(0.6, -0.7, 0.0)];
    let ms = [0.1, 0.2, 0.3, 0.4];
    let mut hs = [None; 4];
    for i in 0..4 {
        hs[i] = Some(w.add_particle(ParticleDesc::new(flat[i]).with_mass(ms[i])).unwrap());
    }
    let h = hs.map(Option::unwrap);
    for (a, b) in [(0, 1), (0, 2), (1, 2), (0, 3), (1, 3)] {
        w.add_distance(h[a], h[b], DistanceKind::Equal, Stiffness::RIGID).unwrap();
    }
    w.add_bending(h[0], h[1], h[2], h[3], Stiffness::Pbd(0.2)).unwrap();
    // Fold wing 3 by 60° about the x axis (an isometry: edge lengths kept).
    let (s, c) = (60f32.to_radians()).sin_cos();
    let x3 = flat[3];
    w.set_position(h[3], v(x3.x, x3.y * c, -x3.y * s)).unwrap();
    let h0 = hinge_height(&w, &h).abs();
    assert!(h0 > 0.5);
    let mut gross = 0.0f32;
    for f in 0..240 {
        w.step().unwrap();
        let mut p = V::ZERO;
        let mut g = 0.0f32;
        for i in 0..4 {
            p += w.velocity(h[i]).unwrap() * ms[i];
            g += w.velocity(h[i]).unwrap().length() * ms[i];
        }
        gross = gross.max(g);
        assert!(p.length() <= 1e-3 * gross, "frame {f}: momentum {p:?} (gross {gross})");
    }
    assert!(gross > 0.05, "the hinge must actually move");
    let h1 = hinge_height(&w, &h).abs();
    assert!(h1 <= 0.02 * h0, "fold height {h0} -> {h1}");
    // It returned by unfolding, not by collapsing: the edges kept their length.
    assert!((dist(&w, h[0], h[3]) - flat[3].length()).abs() < 1e-3);
}

// ----- volume ----------------------------------------------------------------------

fn signed_volume(x: [V; 4]) -> f32 {
    (x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) / 6.0
}

/// A rigid volume constraint restores the rest volume of a squashed
/// tetrahedron (apex pushed to 30 % and to 1 % of its height) and of an
/// inverted one (apex mirrored through the base: volume −V₀), coming back to
/// the rest *sign*. One step of 16 iterations (the constraint is cubic in the
/// positions, so each pass is one Newton step); tolerance 1e-4 relative.
#[test]
fn volume_constraint_restores_squashed_and_inverted_tetrahedra() {
    // (apex height as a fraction of the rest height: 1 = rest, −1 = mirrored)
    let table: [f32; 4] = [0.3, 0.01, -1.0, -0.5];
    for frac in table {
        let mut w = world(1, 16);
        let rest = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.3, 1.0, 0.0), v(0.4, 0.3, 0.8)];
        let ms = [1.0, 2.0, 0.5, 1.5];
        let mut hs = [None; 4];
        for i in 0..4 {
            hs[i] = Some(w.add_particle(ParticleDesc::new(rest[i]).with_mass(ms[i])).unwrap());
        }
        let h = hs.map(Option::unwrap);
        let c = w.add_volume(h[0], h[1], h[2], h[3], Stiffness::RIGID).unwrap();
        let v0 = match w.constraint(c).unwrap() {
            smolpbd::Constraint::Volume(vol) => vol.rest_volume(),
            other => panic!("wrong kind {other:?}"),
        };
        assert!((v0 - signed_volume(rest)).abs() < 1e-6 && v0 > 0.0);
        w.set_position(h[3], v(0.4, 0.3, 0.8 * frac)).unwrap();
        w.step().unwrap();
        let x = h.map(|p| w.position(p).unwrap());
        let vol = signed_volume(x);
        assert!((vol - v0).abs() <= 1e-4 * v0, "apex at {frac}: volume {vol}, rest {v0}");
    }
}

// ----- handles, removal and order --------------------------------------------------

/// After `remove_particle` the old handle is rejected with `StaleHandle`,
/// also once the slot has been reused by a new particle (which gets a fresh
/// generation); removing a particle removes every constraint that uses it.
#[test]
fn stale_handles_are_rejected_and_removal_cascades_to_constraints() {
    let mut w = world(1, 1);
    let a = w.add_particle(ParticleDesc::new(v(0.0, 0.0, 0.0))).unwrap();
    let b = w.add_particle(ParticleDesc::new(v(1.0, 0.0, 0.0))).unwrap();
    let c = w.add_particle(ParticleDesc::new(v(0.0, 1.0, 0.0))).unwrap();
    let d = w.add_particle(ParticleDesc::new(v(0.0, 0.0, 1.0))).unwrap();
    let ab = w.add_distance(a, b, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    let cd = w.add_distance(c, d, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    let vol = w.add_volume(a, b, c, d, Stiffness::RIGID).unwrap();
    let att = w.add_attachment(b, v(1.0, 0.0, 0.0), Stiffness::RIGID).unwrap();
    let bend = w.add_bending(c, d, a, b, Stiffness::RIGID).unwrap();
    assert_eq!(w.constraint_count(), 5);

    assert_eq!(w.remove_particle(b), Ok(4), "ab, the volume, the attachment and the bending use b");
    assert_eq!(w.constraint_count(), 1);
    for h in [ab, vol, att, bend] {
        assert_eq!(w.constraint(h).err(), Some(Error::StaleHandle));
        assert_eq!(w.remove_constraint(h), Err(Error::StaleHandle));
    }
    assert!(w.constraint(cd).is_ok());
    assert_eq!(w.position(b), Err(Error::StaleHandle));
    assert_eq!(w.remove_particle(b), Err(Error::StaleHandle));

    // The freed slot is reused, with a new generation: the old handle stays stale.
    let e = w.add_particle(ParticleDesc::new(v(5.0, 0.0, 0.0))).unwrap();
    assert_eq!(e.index(), b.index(), "the lowest free slot is reused");
    assert_ne!(e.generation(), b.generation());
    assert_eq!(w.position(b), Err(Error::StaleHandle));
    assert_eq!(w.set_velocity(b, V::ZERO), Err(Error::StaleHandle));
    assert_eq!(w.add_distance(a, b, DistanceKind::Equal, Stiffness::RIGID), Err(Error::StaleHandle));
    assert_eq!(w.position(e), Ok(v(5.0, 0.0, 0.0)));
    // Same for constraint slots.
    let new = w.add_distance(a, e, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    assert_eq!(new.index(), ab.index());
    assert_eq!(w.constraint(ab).err(), Some(Error::StaleHandle));
    assert!(w.constraint(new).is_ok());
}

/// Solve order is slot order, and a new item takes the lowest free slot, so
/// the order after removals depends only on the call sequence: two worlds
/// fed the same interleaving of adds, removes and steps have the same hash
/// after every call (bit-identical), and the live constraints come out in
/// the same handle order.
#[test]
fn solve_order_after_removals_is_deterministic() {
    fn run() -> ([u64; 40], [Option<ConstraintHandle>; 32]) {
        let cfg = WorldConfig { particle_collisions: false, ..WorldConfig::default() };
        let mut w: W = W::try_new(cfg).unwrap();
        let mut hashes = [0u64; 40];
        let mut ps = [None; 16];
        let mut n = 0;
        for i in 0..12 {
            let d = ParticleDesc::new(v(i as f32 * 0.2, 1.0, (i % 3) as f32 * 0.1)).with_mass(0.1 + i as f32 * 0.01);
            ps[i] = Some(w.add_particle(if i == 0 { d.fixed() } else { d }).unwrap());
        }
        let p = |ps: &[Option<ParticleHandle>; 16], i: usize| ps[i].unwrap();
        let mut cs = [None; 32];
        for i in 0..11 {
            cs[i] = Some(w.add_distance(p(&ps, i), p(&ps, i + 1), DistanceKind::Equal, Stiffness::Pbd(0.8)).unwrap());
        }
        for step in 0..40 {
            match step {
                5 => {
                    w.remove_constraint(cs[3].unwrap()).unwrap();
                    w.remove_constraint(cs[7].unwrap()).unwrap();
                }
                8 => {
                    cs[12] =
                        Some(w.add_distance(p(&ps, 2), p(&ps, 9), DistanceKind::MaxLength, Stiffness::RIGID).unwrap());
                    cs[13] =
                        Some(w.add_distance(p(&ps, 5), p(&ps, 10), DistanceKind::MinLength, Stiffness::RIGID).unwrap());
                }
                12 => {
                    w.remove_particle(p(&ps, 6)).unwrap();
                }
                15 => {
                    ps[6] = Some(w.add_particle(ParticleDesc::new(v(1.0, 0.5, 0.0))).unwrap());
                    cs[14] =
                        Some(w.add_distance(p(&ps, 6), p(&ps, 11), DistanceKind::Equal, Stiffness::RIGID).unwrap());
                }
                _ => {}
            }
            w.step().unwrap();
            hashes[step] = w.state_hash();
        }
        let mut order = [None; 32];
        for (slot, (h, _)) in order.iter_mut().zip(w.constraints()) {
            *slot = Some(h);
            n += 1;
        }
        assert!(n > 8);
        (hashes, order)
    }
    let (h1, o1) = run();
    let (h2, o2) = run();
    assert_eq!(h1, h2);
    assert_eq!(o1, o2);
    // Slot order: the handles come out sorted by index.
    let idx: Vec<u32> = o1.iter().flatten().map(|h| h.index()).collect();
    assert!(idx.windows(2).all(|p| p[0] < p[1]), "{idx:?}");
}
