//! Hand-computed narrow-phase cases, run in f32, Q16.16 and Q32.32.
//!
//! Every case is a table row (shapes, poses, margin, expected normal and
//! points) checked to a tolerance per scalar ([`tol`]): 1e-5 m for f32,
//! 1e-6 m for Q32.32, 2e-3 m for Q16.16 (its LSB is 1.5e-5 m and a rotated
//! pose goes through a fixed-point sine, a quaternion product and a
//! normalisation, each a few LSB). Every manifold is also checked for its
//! contract: unit normal, `separation = n · (on_b − on_a)`, every
//! separation below the margin, at most four points, all finite.

use super::*;
use crate::fixed::{Q16, Q32};
use crate::real::ScalarKind;

/// A shape in f64, converted to each scalar.
#[derive(Clone, Copy, Debug)]
enum S {
    Sphere(f64),
    Cuboid([f64; 3]),
    Capsule(f64, f64),
}

type P3 = [f64; 3];

/// A pose: position and rotation (axis, degrees).
#[derive(Clone, Copy, Debug)]
struct Pose {
    x: P3,
    axis: P3,
    deg: f64,
}

const fn at(x: P3) -> Pose {
    Pose { x, axis: [0.0, 0.0, 1.0], deg: 0.0 }
}

const fn rot(x: P3, axis: P3, deg: f64) -> Pose {
    Pose { x, axis, deg }
}

/// One expected contact point: `(on_a, on_b, separation)`.
type Pt = (P3, P3, f64);

struct Case {
    name: &'static str,
    a: S,
    pa: Pose,
    b: S,
    pb: Pose,
    margin: f64,
    /// `None`: no contact expected.
    expect: Option<(P3, &'static [Pt])>,
    /// Whether `collide(b, a)` must give the mirrored manifold (false for
    /// fallback normals, which are tied to one side).
    mirror: bool,
}

fn tol<R: Real>() -> f64 {
    match R::KIND {
        ScalarKind::F32 => 1e-5,
        ScalarKind::Q32_32 => 1e-6,
        ScalarKind::Q16_16 => 2e-3,
    }
}

fn v<R: Real>(p: P3) -> Vec3<R> {
    Vec3::new(R::from_f64(p[0]), R::from_f64(p[1]), R::from_f64(p[2]))
}

fn back<R: Real>(p: Vec3<R>) -> P3 {
    [p.x.to_f64(), p.y.to_f64(), p.z.to_f64()]
}

fn shape<R: Real>(s: S) -> BodyShape<R> {
    match s {
        S::Sphere(r) => BodyShape::Sphere { radius: R::from_f64(r) },
        S::Cuboid(e) => BodyShape::Cuboid { half_extents: v(e) },
        S::Capsule(r, h) => BodyShape::Capsule { radius: R::from_f64(r), half_height: R::from_f64(h) },
    }
}

fn pose<R: Real>(p: Pose) -> (Vec3<R>, Quat<R>) {
    (v(p.x), Quat::from_axis_angle(v(p.axis), R::from_f64(p.deg.to_radians())))
}

fn dist(a: P3, b: P3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn neg(a: P3) -> P3 {
    [-a[0], -a[1], -a[2]]
}

fn run<R: Real>(a: S, pa: Pose, b: S, pb: Pose, margin: f64) -> Option<Manifold<R>> {
    let (xa, qa) = pose::<R>(pa);
    let (xb, qb) = pose::<R>(pb);
    collide(&shape::<R>(a), xa, qa, &shape::<R>(b), xb, qb, R::from_f64(margin))
}

/// The contract every manifold keeps, whatever the input.
fn check_contract<R: Real>(m: &Manifold<R>, margin: f64, what: &str) {
    let t = tol::<R>();
    let what = (what, R::KIND);
    let n = back(m.normal);
    assert!(m.len >= 1 && m.len <= MAX_POINTS, "{what:?}: len {}", m.len);
    assert!(m.normal.is_finite(), "{what:?}: normal not finite");
    let nl = dist(n, [0.0; 3]);
    assert!((nl - 1.0).abs() < 2.0 * t, "{what:?}: |n| = {nl}");
    for p in m.points() {
        assert!(p.on_a.is_finite() && p.on_b.is_finite() && p.separation.is_finite(), "{what:?}: not finite");
        let (a, b) = (back(p.on_a), back(p.on_b));
        let s = n[0] * (b[0] - a[0]) + n[1] * (b[1] - a[1]) + n[2] * (b[2] - a[2]);
        let sep = p.separation.to_f64();
        // n·(on_b − on_a) to the tolerance, relative to the lever of the
        // points (the normal's rounding times their distance).
        assert!((s - sep).abs() < 4.0 * t * (1.0 + dist(a, b)), "{what:?}: separation {sep} vs n·(b−a) = {s}");
        assert!(sep < margin + t, "{what:?}: separation {sep} not below the margin {margin}");
    }
}

/// Whether the manifold holds each expected point (in any order) to `tol`,
/// and no other.
fn matches<R: Real>(m: &Manifold<R>, n: P3, pts: &[Pt], swap: bool, t: f64) -> Result<(), &'static str> {
    if dist(back(m.normal), n) > t {
        return Err("wrong normal");
    }
    if m.len != pts.len() {
        return Err("wrong number of points");
    }
    for &(ea, eb, es) in pts {
        let (ea, eb) = if swap { (eb, ea) } else { (ea, eb) };
        let found = m.points().iter().any(|p| {
            dist(back(p.on_a), ea) < t && dist(back(p.on_b), eb) < t && (p.separation.to_f64() - es).abs() < t
        });
        if !found {
            return Err("an expected point is missing");
        }
    }
    Ok(())
}

fn run_table<R: Real>(cases: &[Case]) {
    let t = tol::<R>();
    for c in cases {
        let what = (c.name, R::KIND);
        let got = run::<R>(c.a, c.pa, c.b, c.pb, c.margin);
        match (&got, c.expect) {
            (None, None) => {}
            (Some(m), None) => panic!("{what:?}: expected no contact, got {m:?}"),
            (None, Some(_)) => panic!("{what:?}: expected a contact, got none"),
            (Some(m), Some((n, pts))) => {
                check_contract(m, c.margin, c.name);
                if let Err(e) = matches(m, n, pts, false, t) {
                    panic!("{what:?}: {e}: got {m:?}, want n = {n:?}, {pts:?}");
                }
            }
        }
        if c.mirror {
            let mirrored = run::<R>(c.b, c.pb, c.a, c.pa, c.margin);
            match (mirrored, c.expect) {
                (None, None) => {}
                (Some(m), Some((n, pts))) => {
                    check_contract(&m, c.margin, c.name);
                    if let Err(e) = matches(&m, neg(n), pts, true, t) {
                        panic!("{what:?} mirrored: {e}: got {m:?}, want n = {:?}, {pts:?} swapped", neg(n));
                    }
                }
                (m, _) => panic!("{what:?} mirrored: got {m:?}"),
            }
        }
    }
}

fn run_all_scalars(cases: &[Case]) {
    run_table::<f32>(cases);
    run_table::<Q32>(cases);
    run_table::<Q16>(cases);
}

const Z: P3 = [0.0, 0.0, 1.0];
const X: P3 = [1.0, 0.0, 0.0];

// ---------------------------------------------------------------------------

/// Spheres: contact along the centre line; coincident centres use `+y`.
const SPHERE_SPHERE: &[Case] = &[
    Case {
        name: "overlapping spheres",
        a: S::Sphere(0.5),
        pa: at([1.0, 2.0, 3.0]),
        b: S::Sphere(0.5),
        pb: at([1.9, 2.0, 3.0]),
        margin: 0.0,
        expect: Some(([1.0, 0.0, 0.0], &[([1.5, 2.0, 3.0], [1.4, 2.0, 3.0], -0.1)])),
        mirror: true,
    },
    Case {
        name: "coincident spheres fall back to +y",
        a: S::Sphere(0.5),
        pa: at([1.0, 2.0, 3.0]),
        b: S::Sphere(0.25),
        pb: at([1.0, 2.0, 3.0]),
        margin: 0.0,
        expect: Some(([0.0, 1.0, 0.0], &[([1.0, 2.5, 3.0], [1.0, 1.75, 3.0], -0.75)])),
        mirror: false,
    },
    Case {
        name: "spheres farther apart than the margin",
        a: S::Sphere(0.5),
        pa: at([0.0; 3]),
        b: S::Sphere(0.5),
        pb: at([1.2, 0.0, 0.0]),
        margin: 0.2,
        expect: None,
        mirror: true,
    },
];

#[test]
fn sphere_sphere_cases_match_hand_computed_table() {
    run_all_scalars(SPHERE_SPHERE);
}

/// Box B: half extents (1, 0.5, 2) at (10, 20, −5).
const BOX: S = S::Cuboid([1.0, 0.5, 2.0]);
const BOX_AT: P3 = [10.0, 20.0, -5.0];

const SPHERE_BOX: &[Case] = &[
    Case {
        name: "sphere on the box's +y face",
        a: S::Sphere(0.25),
        pa: at([10.0, 20.7, -5.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([10.0, 20.45, -5.0], [10.0, 20.5, -5.0], -0.05)])),
        mirror: true,
    },
    Case {
        // Offset (0.3, 0.4) from the edge x = 1, y = 0.5: distance 0.5.
        name: "sphere on the box's +x+y edge",
        a: S::Sphere(0.6),
        pa: at([11.3, 20.9, -4.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([-0.6, -0.8, 0.0], &[([10.94, 20.42, -4.0], [11.0, 20.5, -4.0], -0.1)])),
        mirror: true,
    },
    Case {
        // Offset (0.2, 0.2, 0.1) from the corner: distance 0.3.
        name: "sphere on the box's +++ corner",
        a: S::Sphere(0.4),
        pa: at([11.2, 20.7, -2.9]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [-2.0 / 3.0, -2.0 / 3.0, -1.0 / 3.0],
            &[([11.2 - 0.8 / 3.0, 20.7 - 0.8 / 3.0, -2.9 - 0.4 / 3.0], [11.0, 20.5, -3.0], -0.1)],
        )),
        mirror: true,
    },
    Case {
        // Depths to the faces: x 0.8, y 0.2, z 1.5: out through +y.
        name: "sphere centre inside the box leaves through the nearest face",
        a: S::Sphere(0.1),
        pa: at([10.2, 20.3, -4.5]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([10.2, 20.2, -4.5], [10.2, 20.5, -4.5], -0.3)])),
        mirror: true,
    },
    Case {
        // A cube: every face at depth 1, the lowest axis (+x) wins.
        name: "sphere centre at the centre of a cube leaves through +x",
        a: S::Sphere(0.1),
        pa: at(BOX_AT),
        b: S::Cuboid([1.0, 1.0, 1.0]),
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([-1.0, 0.0, 0.0], &[([9.9, 20.0, -5.0], [11.0, 20.0, -5.0], -1.1)])),
        mirror: true,
    },
    Case {
        // Rotated 90° about z: body x is world y. The sphere 1.2 above the
        // centre is 0.2 over the body +x face.
        name: "sphere on a rotated box",
        a: S::Sphere(0.25),
        pa: at([10.0, 21.2, -5.0]),
        b: BOX,
        pb: rot(BOX_AT, Z, 90.0),
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([10.0, 20.95, -5.0], [10.0, 21.0, -5.0], -0.05)])),
        mirror: true,
    },
    Case {
        name: "point (radius 0) inside the box",
        a: S::Sphere(0.0),
        pa: at([10.3, 20.4, -4.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([10.3, 20.4, -4.0], [10.3, 20.5, -4.0], -0.1)])),
        mirror: true,
    },
    Case {
        name: "point 0.1 above the face within a 0.2 margin",
        a: S::Sphere(0.0),
        pa: at([10.0, 20.6, -5.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.2,
        expect: Some(([0.0, -1.0, 0.0], &[([10.0, 20.6, -5.0], [10.0, 20.5, -5.0], 0.1)])),
        mirror: true,
    },
    Case {
        name: "point 0.1 above the face outside a 0.05 margin",
        a: S::Sphere(0.0),
        pa: at([10.0, 20.6, -5.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.05,
        expect: None,
        mirror: true,
    },
];

#[test]
fn sphere_box_face_edge_corner_and_inside_match_hand_computed_table() {
    run_all_scalars(SPHERE_BOX);
}

#[test]
fn collide_point_accepts_radius_zero() {
    // Through the particle helper: a point 0.1 inside the box's +y face.
    fn check<R: Real>() {
        let shape = shape::<R>(BOX);
        let m = collide_point(v::<R>([10.0, 20.4, -5.0]), R::ZERO, &shape, v(BOX_AT), Quat::IDENTITY, R::ZERO)
            .expect("contact");
        check_contract(&m, 0.0, "collide_point");
        matches(&m, [0.0, -1.0, 0.0], &[([10.0, 20.4, -5.0], [10.0, 20.5, -5.0], -0.1)], false, tol::<R>()).unwrap();
    }
    check::<f32>();
    check::<Q32>();
    check::<Q16>();
}

/// Capsule B: radius 0.3, half height 1, at (5, 0, 0), rotated −90° about z
/// so its axis (body y) is world x: the segment runs from x = 4 to x = 6.
const CAPSULE: S = S::Capsule(0.3, 1.0);
const CAPSULE_POSE: Pose = rot([5.0, 0.0, 0.0], Z, -90.0);

const SPHERE_CAPSULE: &[Case] = &[
    Case {
        name: "sphere on the capsule's side",
        a: S::Sphere(0.5),
        pa: at([5.5, 0.7, 0.0]),
        b: CAPSULE,
        pb: CAPSULE_POSE,
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([5.5, 0.2, 0.0], [5.5, 0.3, 0.0], -0.1)])),
        mirror: true,
    },
    Case {
        // Offset (0.3, 0.4) from the end (6, 0, 0): touching (separation 0).
        name: "sphere touching the capsule's end cap",
        a: S::Sphere(0.2),
        pa: at([6.3, 0.4, 0.0]),
        b: CAPSULE,
        pb: CAPSULE_POSE,
        margin: 0.01,
        expect: Some(([-0.6, -0.8, 0.0], &[([6.18, 0.24, 0.0], [6.18, 0.24, 0.0], 0.0)])),
        mirror: true,
    },
    Case {
        // R(−90°, z) maps the capsule's body +x to world −y.
        name: "sphere centre on the capsule's axis falls back to the capsule's body +x",
        a: S::Sphere(0.2),
        pa: at([5.2, 0.0, 0.0]),
        b: CAPSULE,
        pb: CAPSULE_POSE,
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([5.2, -0.2, 0.0], [5.2, 0.3, 0.0], -0.5)])),
        mirror: false,
    },
    Case {
        name: "sphere beyond the capsule's end and the margin",
        a: S::Sphere(0.2),
        pa: at([6.6, 0.0, 0.0]),
        b: CAPSULE,
        pb: CAPSULE_POSE,
        margin: 0.05,
        expect: None,
        mirror: true,
    },
];

#[test]
fn sphere_capsule_side_end_and_axis_match_hand_computed_table() {
    run_all_scalars(SPHERE_CAPSULE);
}

/// Capsules along world x (−90° about z).
const ALONG_X: P3 = Z;
const CAPSULE_CAPSULE: &[Case] = &[
    Case {
        // A along y at the origin, B along z (90° about x) at (0.35, 0.5, 0):
        // closest points (0, 0.5, 0) and (0.35, 0.5, 0).
        name: "crossing capsules touch at one point",
        a: S::Capsule(0.2, 1.0),
        pa: at([0.0; 3]),
        b: S::Capsule(0.2, 1.0),
        pb: rot([0.35, 0.5, 0.0], X, 90.0),
        margin: 0.0,
        expect: Some(([1.0, 0.0, 0.0], &[([0.2, 0.5, 0.0], [0.15, 0.5, 0.0], -0.05)])),
        mirror: true,
    },
    Case {
        // A: x ∈ [−1, 1] at y = 0; B: x ∈ [−0.4, 1.6] at y = 0.45; overlap
        // x ∈ [−0.4, 1], gap 0.45 − 0.5 = −0.05.
        name: "parallel capsules touch at the two ends of their overlap",
        a: S::Capsule(0.25, 1.0),
        pa: rot([0.0; 3], ALONG_X, -90.0),
        b: S::Capsule(0.25, 1.0),
        pb: rot([0.6, 0.45, 0.0], ALONG_X, -90.0),
        margin: 0.0,
        expect: Some((
            [0.0, 1.0, 0.0],
            &[([-0.4, 0.25, 0.0], [-0.4, 0.2, 0.0], -0.05), ([1.0, 0.25, 0.0], [1.0, 0.2, 0.0], -0.05)],
        )),
        mirror: true,
    },
    Case {
        // B tilted 2° about z (within the lying tolerance): its left end is
        // lower. Its ends at x = 0.6 ∓ cos2° are at y = 0.45 ∓ sin2°; over
        // A's segment the overlap is x ∈ [0.6 − cos2°, 1]; its low end has
        // separation 0.45 − sin2° − 0.5 = −0.0849, its other end (B's axis
        // at x = 1, y = 0.4634) −0.0366, which the margin −0.04 drops.
        name: "tilted lying capsules: the end that rises above the margin is dropped",
        a: S::Capsule(0.25, 1.0),
        pa: rot([0.0; 3], ALONG_X, -90.0),
        b: S::Capsule(0.25, 1.0),
        pb: rot([0.6, 0.45, 0.0], ALONG_X, -88.0),
        margin: -0.04,
        expect: Some(([0.0, 1.0, 0.0], &[([-0.399391, 0.25, 0.0], [-0.399391, 0.165101, 0.0], -0.084899)])),
        mirror: false,
    },
    Case {
        name: "identical capsules fall back to A's body +x with two points",
        a: S::Capsule(0.25, 1.0),
        pa: at([1.0, 2.0, 3.0]),
        b: S::Capsule(0.25, 1.0),
        pb: at([1.0, 2.0, 3.0]),
        margin: 0.0,
        expect: Some((
            [1.0, 0.0, 0.0],
            &[([1.25, 1.0, 3.0], [0.75, 1.0, 3.0], -0.5), ([1.25, 3.0, 3.0], [0.75, 3.0, 3.0], -0.5)],
        )),
        mirror: false,
    },
    Case {
        // Axes y and z through one centre: the normal is y × z = +x.
        name: "capsules crossing through one centre fall back to the axes' cross product",
        a: S::Capsule(0.25, 1.0),
        pa: at([1.0, 2.0, 3.0]),
        b: S::Capsule(0.25, 1.0),
        pb: rot([1.0, 2.0, 3.0], X, 90.0),
        margin: 0.0,
        expect: Some(([1.0, 0.0, 0.0], &[([1.25, 2.0, 3.0], [0.75, 2.0, 3.0], -0.5)])),
        mirror: false,
    },
    Case {
        name: "parallel capsules farther apart than the margin",
        a: S::Capsule(0.25, 1.0),
        pa: rot([0.0; 3], ALONG_X, -90.0),
        b: S::Capsule(0.25, 1.0),
        pb: rot([0.6, 0.7, 0.0], ALONG_X, -90.0),
        margin: 0.1,
        expect: None,
        mirror: true,
    },
];

#[test]
fn capsule_capsule_crossing_parallel_and_degenerate_match_hand_computed_table() {
    run_all_scalars(CAPSULE_CAPSULE);
}
