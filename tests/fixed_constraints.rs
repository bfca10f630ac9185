//! Every constraint kind as physics in f32, Q16.16 and Q32.32: the same
//! set-ups as `tests/constraints.rs`, built generically, with a tolerance
//! per scalar. Host-side measurements go through `to_f64`.

use smolpbd::{Constraint, DistanceKind, ParticleDesc, Real, Stiffness, Vec3, World, WorldConfig, Q16, Q32};

type W<R> = World<R, 8, 16, 1, 1>;

fn v<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
    Vec3::new(R::from_f64(x), R::from_f64(y), R::from_f64(z))
}
fn f(x: Vec3<impl Real>) -> [f64; 3] {
    [x.x.to_f64(), x.y.to_f64(), x.z.to_f64()]
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn isolated<R: Real>(substeps: u32, iterations: u32) -> WorldConfig<R> {
    WorldConfig { gravity: Vec3::ZERO, substeps, iterations, particle_collisions: false, ..WorldConfig::default() }
}

/// Volume after squashing the apex to `frac` of its height and one step of
/// 16 passes, relative to the rest volume, for the tetrahedron scaled to
/// `size` metres (1 m: 0.13 m³; 0.1 m: 1.3·10⁻⁴ m³, 8.7 lsb of m³ in Q16).
/// The rest volume is measured from the positions as the scalar holds them
/// (`rest_volume()` itself is rounded to 1 lsb of m³ in fixed point, and a
/// tetrahedron over 2 m has its edges scaled down by a power of two, which
/// rounds them to ~2⁻¹⁶ relative: checked against that measurement within
/// 1 lsb or 10⁻⁴ relative).
fn volume_error<R: Real>(size: f64, frac: f64) -> f64 {
    let mut w = W::<R>::try_new(isolated(1, 16)).unwrap();
    let rest = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.3, 1.0, 0.0], [0.4, 0.3, 0.8]].map(|p| p.map(|c| c * size));
    let ms = [1.0, 2.0, 0.5, 1.5];
    let h: Vec<_> = (0..4)
        .map(|i| w.add_particle(ParticleDesc::new(v(rest[i][0], rest[i][1], rest[i][2])).with_mass(R::from_f64(ms[i]))))
        .collect::<Result<_, _>>()
        .unwrap();
    let volume = |w: &W<R>| {
        let x: Vec<[f64; 3]> = h.iter().map(|&p| f(w.position(p).unwrap())).collect();
        dot(cross(sub(x[1], x[0]), sub(x[2], x[0])), sub(x[3], x[0])) / 6.0
    };
    let v0 = volume(&w);
    let c = w.add_volume(h[0], h[1], h[2], h[3], Stiffness::RIGID).unwrap();
    match w.constraint(c).unwrap() {
        Constraint::Volume(vol) => {
            let r = vol.rest_volume().to_f64();
            let lsb = R::EPSILON.to_f64().max(v0.abs() * 1e-4);
            assert!((r - v0).abs() <= lsb, "{:?}: rest_volume {r} vs {v0}", R::KIND);
        }
        other => panic!("wrong kind {other:?}"),
    }
    w.set_position(h[3], v(0.4 * size, 0.3 * size, 0.8 * frac * size)).unwrap();
    w.step().unwrap();
    (volume(&w) - v0).abs() / v0
}

/// A Q16.16 rest volume must fit `V · 2⁹` (below 64 m³): a 20 m
/// tetrahedron (1067 m³) is refused with `InvalidSize` and the world is
/// unchanged, where f32 and Q32 take it.
#[test]
fn q16_refuses_a_rest_volume_its_unit_cannot_hold() {
    fn add<R: Real>() -> (Result<smolpbd::ConstraintHandle, smolpbd::Error>, bool) {
        let mut w = W::<R>::try_new(isolated(1, 1)).unwrap();
        let rest = [[0.0, 0.0, 0.0], [20.0, 0.0, 0.0], [6.0, 20.0, 0.0], [8.0, 6.0, 16.0]];
        let h: Vec<_> = rest.iter().map(|p| w.add_particle(ParticleDesc::new(v(p[0], p[1], p[2]))).unwrap()).collect();
        let before = w.state_hash();
        let r = w.add_volume(h[0], h[1], h[2], h[3], Stiffness::RIGID);
        (r, before == w.state_hash())
    }
    let (r, unchanged) = add::<Q16>();
    assert_eq!((r.err(), unchanged), (Some(smolpbd::Error::InvalidSize), true));
    assert!(add::<Q32>().0.is_ok() && add::<f32>().0.is_ok());
}

/// A scalar's [`volume_error`].
type VolumeRun = fn(f64, f64) -> f64;

#[test]
fn volume_constraint_restores_squashed_tetrahedra_in_every_scalar() {
    // (scalar, size m, apex fraction, relative tolerance): Q16's 1.5e-5 m
    // positions on the 1 m tetrahedron give ~1e-4 relative; at 0.1 m the
    // position rounding (1.5e-4 of an edge) gives ~1e-3, and the solver
    // must not add to it (it computes in scaled units with the rest volume
    // in (1/8 m)³; in m³ it was 8.7 lsb, ±6 %). At 2 cm the stored rest
    // volume itself is only 36 lsb of (1/8 m)³ (±1.4 %; measured 5.2e-3):
    // the README's lower limit of safe Q16 tetrahedra. Q32 and f32 hold 1e-4
    // down to 2 cm.
    let table: [(&str, VolumeRun, f64, f64, f64); 14] = [
        ("f32", volume_error::<f32>, 1.0, 0.3, 1e-4),
        ("f32", volume_error::<f32>, 1.0, -0.5, 1e-4),
        ("f32", volume_error::<f32>, 0.02, 0.3, 1e-4),
        ("Q16", volume_error::<Q16>, 1.0, 0.3, 1e-3),
        ("Q16", volume_error::<Q16>, 1.0, -0.5, 1e-3),
        ("Q16", volume_error::<Q16>, 0.1, 0.3, 2e-3),
        ("Q16", volume_error::<Q16>, 0.1, -0.5, 2e-3),
        ("Q16", volume_error::<Q16>, 0.02, 0.3, 1.4e-2),
        ("Q16", volume_error::<Q16>, 5.0, 0.3, 1e-3),
        ("Q32", volume_error::<Q32>, 1.0, 0.3, 1e-4),
        ("Q32", volume_error::<Q32>, 1.0, -0.5, 1e-4),
        ("Q32", volume_error::<Q32>, 0.1, 0.3, 1e-4),
        ("Q32", volume_error::<Q32>, 0.02, -0.5, 1e-4),
        ("Q32", volume_error::<Q32>, 20.0, 0.3, 1e-4),
    ];
    for (name, run, size, frac, tol) in table {
        let e = run(size, frac);
        println!("{name} volume, {size} m, apex at {frac}: relative error {e:.3e}");
        assert!(e <= tol, "{name} {size} m apex {frac}: {e} > {tol}");
    }
}

/// Fold height of a hinge (k = 0.2 bending, rigid edges, damping 0.05) after
/// 240 frames, relative to the initial 60° fold.
fn hinge_fold_left<R: Real>() -> f64 {
    let cfg = WorldConfig { damping: R::from_ratio(1, 20), ..isolated::<R>(4, 2) };
    let mut w = W::<R>::try_new(cfg).unwrap();
    let flat = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.4, 0.8, 0.0], [0.6, -0.7, 0.0]];
    let ms = [0.1, 0.2, 0.3, 0.4];
    let h: Vec<_> = (0..4)
        .map(|i| w.add_particle(ParticleDesc::new(v(flat[i][0], flat[i][1], flat[i][2])).with_mass(R::from_f64(ms[i]))))
        .collect::<Result<_, _>>()
        .unwrap();
    for (a, b) in [(0, 1), (0, 2), (1, 2), (0, 3), (1, 3)] {
        w.add_distance(h[a], h[b], DistanceKind::Equal, Stiffness::RIGID).unwrap();
    }
    w.add_bending(h[0], h[1], h[2], h[3], Stiffness::Pbd(R::from_ratio(1, 5))).unwrap();
    // Fold wing 3 by 60° about the x axis; sin/cos through the scalar itself.
    let (s, c) = R::from_f64(60f64.to_radians()).sin_cos();
    let y3 = R::from_f64(flat[3][1]);
    w.set_position(h[3], Vec3::new(R::from_f64(flat[3][0]), y3 * c, -(y3 * s))).unwrap();
    let height = |w: &W<R>| {
        let x: Vec<[f64; 3]> = h.iter().map(|&p| f(w.position(p).unwrap())).collect();
        let n = cross(sub(x[1], x[0]), sub(x[2], x[0]));
        (dot(sub(x[3], x[0]), n) / dot(n, n).sqrt()).abs()
    };
    let h0 = height(&w);
    assert!(h0 > 0.5, "folded: {h0}");
    for _ in 0..240 {
        w.step().unwrap();
    }
    height(&w) / h0
}

#[test]
fn folded_hinge_returns_toward_flat_in_every_scalar() {
    // (scalar, result, bound): f32 reaches < 2 % (tests/constraints.rs).
    let table: [(&str, f64, f64); 3] = [
        ("f32", hinge_fold_left::<f32>(), 0.02),
        ("Q16", hinge_fold_left::<Q16>(), 0.02),
        ("Q32", hinge_fold_left::<Q32>(), 0.02),
    ];
    for (name, left, bound) in table {
        println!("{name} hinge: fold height left {left:.3e} of the initial");
        assert!(left <= bound, "{name}: {left} > {bound}");
    }
}

/// Distance left between a soft attachment (k = 0.3, per-pass stiffness by
/// bisection in the scalar) and its still target after 60 frames, from 1 m.
fn soft_attachment_left<R: Real>() -> f64 {
    let cfg = WorldConfig { damping: R::from_ratio(1, 5), ..isolated::<R>(4, 2) };
    let mut w = W::<R>::try_new(cfg).unwrap();
    let p = w.add_particle(ParticleDesc::new(v(1.0, 0.0, 1.0)).with_mass(R::HALF)).unwrap();
    let target = v(0.0, 0.5, 0.0);
    w.add_attachment(p, target, Stiffness::Pbd(R::from_ratio(3, 10))).unwrap();
    for _ in 0..60 {
        w.step().unwrap();
    }
    let d = sub(f(w.position(p).unwrap()), f(target));
    dot(d, d).sqrt()
}

#[test]
fn soft_attachment_converges_in_every_scalar() {
    // (scalar, distance left m, bound m): f32 converges below 1e-3 m; Q16's
    // per-pass k' is rounded to 1 lsb, and the last lsb of motion may stick.
    let table: [(&str, f64, f64); 3] = [
        ("f32", soft_attachment_left::<f32>(), 1e-3),
        ("Q16", soft_attachment_left::<Q16>(), 1e-3),
        ("Q32", soft_attachment_left::<Q32>(), 1e-3),
    ];
    for (name, left, bound) in table {
        println!("{name} soft attachment: {left:.3e} m left");
        assert!(left <= bound, "{name}: {left} > {bound}");
    }
}
