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

// ---------------------------------------------------------------------------
// Box–box.

const CUBE: S = S::Cuboid([0.5, 0.5, 0.5]);
const H: f64 = core::f64::consts::FRAC_1_SQRT_2;

const BOX_BOX: &[Case] = &[
    Case {
        // B 0.98 above A, shifted (0.3, 0.2) in x, z: overlap rectangle
        // x ∈ [−0.2, 0.5], z ∈ [−0.3, 0.5], depth 0.02; A's +y face is the
        // reference face.
        name: "stacked cubes give the 4 corners of the overlap rectangle",
        a: CUBE,
        pa: at([10.0, 20.0, -5.0]),
        b: CUBE,
        pb: at([10.3, 20.98, -4.8]),
        margin: 0.0,
        expect: Some((
            [0.0, 1.0, 0.0],
            &[
                ([9.8, 20.5, -5.3], [9.8, 20.48, -5.3], -0.02),
                ([10.5, 20.5, -5.3], [10.5, 20.48, -5.3], -0.02),
                ([10.5, 20.5, -4.5], [10.5, 20.48, -4.5], -0.02),
                ([9.8, 20.5, -4.5], [9.8, 20.48, -4.5], -0.02),
            ],
        )),
        mirror: true,
    },
    Case {
        // The small box's face lies inside the big one's: its 4 bottom
        // corners, 0.01 deep. Mirrored, the small box's face is the
        // reference and the big face is clipped to it: the same points.
        name: "a small box on a big one touches at its 4 bottom corners",
        a: S::Cuboid([2.0, 0.5, 2.0]),
        pa: at([0.0; 3]),
        b: S::Cuboid([0.3, 0.2, 0.4]),
        pb: at([0.5, 0.69, -0.7]),
        margin: 0.0,
        expect: Some((
            [0.0, 1.0, 0.0],
            &[
                ([0.2, 0.5, -1.1], [0.2, 0.49, -1.1], -0.01),
                ([0.8, 0.5, -1.1], [0.8, 0.49, -1.1], -0.01),
                ([0.8, 0.5, -0.3], [0.8, 0.49, -0.3], -0.01),
                ([0.2, 0.5, -0.3], [0.2, 0.49, -0.3], -0.01),
            ],
        )),
        mirror: true,
    },
    Case {
        // A cube rotated 45° about z standing on its lower edge on B's top
        // face, 0.02 deep: B's face is the reference (A's faces are at 45°),
        // the incident face is A's lower-left face (the tie between its two
        // lower faces goes to the lower axis); its top edge is 0.5 above
        // the margin, so two points remain: the ends of A's edge.
        name: "a cube on its edge on a box face gives the edge's two ends",
        a: CUBE,
        pa: rot([0.0, 0.5 + H - 0.02, 0.0], Z, 45.0),
        b: CUBE,
        pb: at([0.0; 3]),
        margin: 0.0,
        expect: Some((
            [0.0, -1.0, 0.0],
            &[([0.0, 0.48, -0.5], [0.0, 0.5, -0.5], -0.02), ([0.0, 0.48, 0.5], [0.0, 0.5, 0.5], -0.02)],
        )),
        mirror: true,
    },
    Case {
        // A rotated 45° about x: its top edge runs along x at height √½.
        // B rotated 45° about z, 2√½ − 0.02 above: its bottom edge runs
        // along z at height √½ − 0.02. Edge axis x × z: one point.
        name: "boxes crossed at 90 degrees touch edge on edge at one point",
        a: CUBE,
        pa: rot([1.0, 2.0, 3.0], X, 45.0),
        b: CUBE,
        pb: rot([1.0, 2.0 + 2.0 * H - 0.02, 3.0], Z, 45.0),
        margin: 0.0,
        expect: Some(([0.0, 1.0, 0.0], &[([1.0, 2.0 + H, 3.0], [1.0, 2.0 + H - 0.02, 3.0], -0.02)])),
        mirror: true,
    },
    Case {
        // Boxes (1, 0.5, 2): face separations −2, −1, −4, so y wins with
        // the `+` sign; B's bottom face against A's top.
        name: "identical boxes at the same pose give 4 finite points along +y",
        a: BOX,
        pa: at(BOX_AT),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [0.0, 1.0, 0.0],
            &[
                ([9.0, 20.5, -7.0], [9.0, 19.5, -7.0], -1.0),
                ([11.0, 20.5, -7.0], [11.0, 19.5, -7.0], -1.0),
                ([11.0, 20.5, -3.0], [11.0, 19.5, -3.0], -1.0),
                ([9.0, 20.5, -3.0], [9.0, 19.5, -3.0], -1.0),
            ],
        )),
        mirror: false,
    },
    Case {
        name: "stacked cubes 0.1 apart give 4 speculative points within a 0.2 margin",
        a: CUBE,
        pa: at([0.0; 3]),
        b: CUBE,
        pb: at([0.0, 1.1, 0.0]),
        margin: 0.2,
        expect: Some((
            [0.0, 1.0, 0.0],
            &[
                ([-0.5, 0.5, -0.5], [-0.5, 0.6, -0.5], 0.1),
                ([0.5, 0.5, -0.5], [0.5, 0.6, -0.5], 0.1),
                ([0.5, 0.5, 0.5], [0.5, 0.6, 0.5], 0.1),
                ([-0.5, 0.5, 0.5], [-0.5, 0.6, 0.5], 0.1),
            ],
        )),
        mirror: true,
    },
    Case {
        name: "stacked cubes 0.1 apart are outside a 0.05 margin",
        a: CUBE,
        pa: at([0.0; 3]),
        b: CUBE,
        pb: at([0.0, 1.1, 0.0]),
        margin: 0.05,
        expect: None,
        mirror: true,
    },
    Case {
        // The edge axis separates (the face axes do not): 2√½ + 0.1 apart.
        name: "crossed boxes separated along the edge axis give none",
        a: CUBE,
        pa: rot([0.0; 3], X, 45.0),
        b: CUBE,
        pb: rot([0.0, 2.0 * H + 0.1, 0.0], Z, 45.0),
        margin: 0.05,
        expect: None,
        mirror: true,
    },
];

#[test]
fn box_box_face_edge_and_degenerate_cases_match_hand_computed_table() {
    run_all_scalars(BOX_BOX);
}

#[test]
fn box_rotated_45_degrees_on_a_box_reduces_the_octagon_to_4_points_deepest_first() {
    // B rotated 45° about y, 0.02 into A: the overlap of A's square
    // |x|, |z| ≤ 0.5 and B's diamond |x| + |z| ≤ √½ is the regular octagon
    // with vertices (±0.5, ±(√½ − 0.5)) and (±(√½ − 0.5), ±0.5). Reduced:
    // 4 distinct octagon vertices, the deepest first, and (all equally
    // deep) the square of the largest area with the first point's diagonal,
    // d²/2 with d the octagon's diameter.
    fn check<R: Real>() {
        let t = tol::<R>();
        let c = H - 0.5;
        let octagon = [[0.5, c], [c, 0.5], [-c, 0.5], [-0.5, c], [-0.5, -c], [-c, -0.5], [c, -0.5], [0.5, -c]];
        let m = run::<R>(CUBE, at([0.0; 3]), CUBE, rot([0.0, 0.98, 0.0], [0.0, 1.0, 0.0], 45.0), 0.0).expect("contact");
        check_contract(&m, 0.0, "octagon");
        assert_eq!(m.len, 4, "{m:?}");
        assert!(dist(back(m.normal), [0.0, 1.0, 0.0]) < t, "{m:?}");
        let mut idx = [usize::MAX; 4];
        for (slot, p) in idx.iter_mut().zip(m.points()) {
            let (a, b) = (back(p.on_a), back(p.on_b));
            assert!((a[1] - 0.5).abs() < t && (b[1] - 0.48).abs() < t, "on the faces: {p:?}");
            assert!((p.separation.to_f64() + 0.02).abs() < t, "depth 0.02: {p:?}");
            *slot = octagon
                .iter()
                .position(|o| (o[0] - b[0]).abs() < t && (o[1] - b[2]).abs() < t)
                .unwrap_or_else(|| panic!("{p:?} is not an octagon vertex ({:?})", R::KIND));
        }
        for i in 0..4 {
            for j in 0..i {
                assert_ne!(idx[i], idx[j], "distinct vertices: {idx:?}");
            }
        }
        let deepest = m.points().iter().map(|p| p.separation.to_f64()).fold(f64::MAX, f64::min);
        assert!(m.points[0].separation.to_f64() <= deepest + t, "deepest first");
        // Area of the quadrilateral p1, p3, p2, p4 (p1–p2 the diagonal).
        let q: quad::Quad = [idx[0], idx[2], idx[1], idx[3]].map(|i| octagon[i]);
        let area = quad::shoelace(&q).abs();
        let d = 2.0 * (0.25 + c * c).sqrt();
        assert!((area - d * d / 2.0).abs() < 4.0 * t, "area {area}, want {} ({:?})", d * d / 2.0, R::KIND);
    }
    check::<f32>();
    check::<Q32>();
    check::<Q16>();
}

mod quad {
    pub(super) type Quad = [[f64; 2]; 4];
    pub(super) fn shoelace(q: &Quad) -> f64 {
        let mut s = 0.0;
        for i in 0..4 {
            let (a, b) = (q[i], q[(i + 1) % 4]);
            s += a[0] * b[1] - a[1] * b[0];
        }
        s / 2.0
    }
}

#[test]
fn box_box_manifold_moves_with_a_rigid_motion_of_both_boxes() {
    // The stacked-cubes case moved by one rotation (37° about (1, 2, 3))
    // and a translation: the normal and points move with it, separations
    // stay (f32 and Q32 to their tolerances; Q16 to 4× its own).
    fn check<R: Real>() {
        let t = 4.0 * tol::<R>();
        let axis = v::<R>([1.0, 2.0, 3.0]);
        let q = Quat::from_axis_angle(axis, R::from_f64(37f64.to_radians()));
        let x = v::<R>([-3.0, 7.0, 2.0]);
        let shape = shape::<R>(CUBE);
        let m0 = collide(&shape, Vec3::ZERO, Quat::IDENTITY, &shape, v([0.3, 0.98, 0.2]), Quat::IDENTITY, R::ZERO)
            .expect("contact");
        let m1 = collide(&shape, x, q, &shape, x + q.mul_vec3(v([0.3, 0.98, 0.2])), q, R::ZERO).expect("contact");
        check_contract(&m1, 0.0, "moved");
        assert_eq!(m0.len, m1.len);
        assert!(dist(back(q.mul_vec3(m0.normal)), back(m1.normal)) < t);
        for (p0, p1) in m0.points().iter().zip(m1.points()) {
            assert!(dist(back(x + q.mul_vec3(p0.on_a)), back(p1.on_a)) < t, "{p0:?} {p1:?}");
            assert!(dist(back(x + q.mul_vec3(p0.on_b)), back(p1.on_b)) < t, "{p0:?} {p1:?}");
            assert!((p0.separation.to_f64() - p1.separation.to_f64()).abs() < t);
        }
    }
    check::<f32>();
    check::<Q32>();
    check::<Q16>();
}

// ---------------------------------------------------------------------------
// Capsule–box. Box B (1, 0.5, 2) at (10, 20, −5); capsules of radius 0.2,
// half height 0.6; "along x" is −90° about z.

const CAP: S = S::Capsule(0.2, 0.6);

const CAPSULE_BOX: &[Case] = &[
    Case {
        // Axis 0.19 above the +y face: 0.01 deep along its whole length
        // x ∈ [−0.5, 0.7] (box frame).
        name: "capsule lying on a box face touches at both ends",
        a: CAP,
        pa: rot([10.1, 20.69, -4.7], Z, -90.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [0.0, -1.0, 0.0],
            &[([9.5, 20.49, -4.7], [9.5, 20.5, -4.7], -0.01), ([10.7, 20.49, -4.7], [10.7, 20.5, -4.7], -0.01)],
        )),
        mirror: true,
    },
    Case {
        // Segment x ∈ [0.2, 1.4] over a face ending at x = 1: clipped there.
        name: "capsule lying over the edge of a face is clipped to the face",
        a: CAP,
        pa: rot([10.8, 20.69, -4.7], Z, -90.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [0.0, -1.0, 0.0],
            &[([10.2, 20.49, -4.7], [10.2, 20.5, -4.7], -0.01), ([11.0, 20.49, -4.7], [11.0, 20.5, -4.7], -0.01)],
        )),
        mirror: true,
    },
    Case {
        // Lower end of the axis 0.19 above the face.
        name: "capsule standing on its end touches at one point",
        a: CAP,
        pa: at([10.3, 21.29, -5.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([10.3, 20.49, -5.0], [10.3, 20.5, -5.0], -0.01)])),
        mirror: true,
    },
    Case {
        // Axis 0.05 inside the box: separating axis y, lying: both ends,
        // 0.45 − 0.5 − 0.2 = −0.25 deep.
        name: "capsule sunk into a box face keeps both ends",
        a: CAP,
        pa: rot([10.1, 20.45, -4.7], Z, -90.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [0.0, -1.0, 0.0],
            &[([9.5, 20.25, -4.7], [9.5, 20.5, -4.7], -0.25), ([10.7, 20.25, -4.7], [10.7, 20.5, -4.7], -0.25)],
        )),
        mirror: true,
    },
    Case {
        // Lower end of the axis 0.1 inside: face y, the deepest end.
        name: "capsule standing 0.3 deep in a face pushes out its lower end",
        a: CAP,
        pa: at([10.3, 21.0, -5.0]),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([0.0, -1.0, 0.0], &[([10.3, 20.2, -5.0], [10.3, 20.5, -5.0], -0.3)])),
        mirror: true,
    },
    Case {
        // Axis along z (90° about x takes body y to world z), 0.1 beyond
        // the +x+y edge in x and y: distance 0.1√2 from the edge, normal
        // (−√½, −√½, 0); lying along the edge: both ends of the axis.
        name: "capsule along a box edge touches it at both ends",
        a: CAP,
        pa: rot([11.1, 20.6, -5.0], X, 90.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [-H, -H, 0.0],
            &[
                ([11.1 - 0.2 * H, 20.6 - 0.2 * H, -5.6], [11.0, 20.5, -5.6], 0.1 * core::f64::consts::SQRT_2 - 0.2),
                ([11.1 - 0.2 * H, 20.6 - 0.2 * H, -4.4], [11.0, 20.5, -4.4], 0.1 * core::f64::consts::SQRT_2 - 0.2),
            ],
        )),
        mirror: true,
    },
    Case {
        // The same 1.8 further along z: the axis z ∈ [−3.8, −2.6] is clipped
        // to the edge's end at z = −3.
        name: "capsule along a box edge past its end is clipped to the edge",
        a: CAP,
        pa: rot([11.1, 20.6, -3.2], X, 90.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [-H, -H, 0.0],
            &[
                ([11.1 - 0.2 * H, 20.6 - 0.2 * H, -3.8], [11.0, 20.5, -3.8], 0.1 * core::f64::consts::SQRT_2 - 0.2),
                ([11.1 - 0.2 * H, 20.6 - 0.2 * H, -3.0], [11.0, 20.5, -3.0], 0.1 * core::f64::consts::SQRT_2 - 0.2),
            ],
        )),
        mirror: true,
    },
    Case {
        // Axis along (−1, 1, 0)/√2 (45° about z), across the +x+y edge,
        // centre 0.1 from the edge along the diagonal: the axis's middle is
        // its closest point (its ends are 0.495 off the faces), distance
        // 0.1, separation −0.1.
        name: "capsule crossing a box edge touches it at the axis's closest point",
        a: CAP,
        pa: rot([11.0 + 0.1 * H, 20.5 + 0.1 * H, -5.0], Z, 45.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some(([-H, -H, 0.0], &[([11.0 - 0.1 * H, 20.5 - 0.1 * H, -5.0], [11.0, 20.5, -5.0], -0.1)])),
        mirror: true,
    },
    Case {
        // Centred in the box along its y axis: face x (separation −1) wins
        // with `+`; lying along it: ends at y = ±0.5 (clipped), depth
        // 0 − 1 − 0.2.
        name: "capsule centred in a box leaves through +x with two points",
        a: CAP,
        pa: at(BOX_AT),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.0,
        expect: Some((
            [-1.0, 0.0, 0.0],
            &[([9.8, 19.5, -5.0], [11.0, 19.5, -5.0], -1.2), ([9.8, 20.5, -5.0], [11.0, 20.5, -5.0], -1.2)],
        )),
        mirror: true,
    },
    Case {
        name: "capsule above a box beyond the margin",
        a: CAP,
        pa: rot([10.1, 20.9, -4.7], Z, -90.0),
        b: BOX,
        pb: at(BOX_AT),
        margin: 0.1,
        expect: None,
        mirror: true,
    },
];

#[test]
fn capsule_box_lying_standing_edge_and_inside_match_hand_computed_table() {
    run_all_scalars(CAPSULE_BOX);
}

// ---------------------------------------------------------------------------
// Properties over many poses.

/// A small deterministic generator (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    /// Uniform in `[lo, hi)`.
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The shapes the sweeps pair up, including the degenerate ones: a point,
/// a capsule of half height 0, a flat box.
const SWEEP_SHAPES: [S; 7] = [
    S::Sphere(0.3),
    S::Sphere(0.0),
    S::Cuboid([0.5, 0.25, 0.4]),
    S::Cuboid([0.6, 0.01, 0.6]),
    S::Capsule(0.2, 0.5),
    S::Capsule(0.25, 0.0),
    CUBE,
];

fn random_pose(g: &mut Lcg, exact: bool) -> Pose {
    // Every 4th pose sits at the origin unrotated, so that coincident
    // centres and identical poses occur.
    if exact {
        return at([0.0; 3]);
    }
    Pose {
        x: [g.next(-0.8, 0.8), g.next(-0.8, 0.8), g.next(-0.8, 0.8)],
        axis: [g.next(-1.0, 1.0), g.next(-1.0, 1.0), g.next(-1.0, 1.0)],
        deg: g.next(-180.0, 180.0),
    }
}

#[test]
fn every_pair_over_random_and_coincident_poses_keeps_the_manifold_contract() {
    // 7 × 7 ordered shape pairs × 60 poses, in every scalar: unit normal,
    // consistent finite separations, at most 4 points, all below the margin
    // (check_contract); and a pair of different shapes seen from the other
    // side is the exact mirror (normal negated bit for bit, points swapped),
    // since the mirrored pair runs the same code.
    fn sweep<R: Real>() {
        let mut g = Lcg(0x5eed);
        let mut contacts = 0;
        for (ia, &a) in SWEEP_SHAPES.iter().enumerate() {
            for (ib, &b) in SWEEP_SHAPES.iter().enumerate() {
                for k in 0..60 {
                    let pa = random_pose(&mut g, k % 4 == 0);
                    let pb = random_pose(&mut g, k % 8 == 0);
                    let margin = g.next(0.0, 0.1);
                    let m = run::<R>(a, pa, b, pb, margin);
                    if let Some(m) = &m {
                        contacts += 1;
                        check_contract(m, margin, "sweep");
                    }
                    let kind = |s: S| core::mem::discriminant(&s);
                    if kind(a) != kind(b) {
                        let mirrored = run::<R>(b, pb, a, pa, margin);
                        assert_eq!(mirrored.map(Manifold::flipped), m, "mirror of pair ({ia}, {ib}) at {pa:?}, {pb:?}");
                    }
                }
            }
        }
        // The sweep must exercise contacts, not only misses.
        assert!(contacts > 7 * 7 * 60 / 3, "only {contacts} contacts");
    }
    sweep::<f32>();
    sweep::<Q32>();
    sweep::<Q16>();
}

#[test]
fn capsule_of_half_height_zero_collides_like_a_sphere() {
    // Against a rotated box and a capsule, over points around and inside
    // them: same normal, points and separation as the sphere, to tol.
    fn check<R: Real>() {
        let t = 4.0 * tol::<R>();
        let mut g = Lcg(7);
        let targets = [(BOX, rot([0.1, 0.2, 0.3], [1.0, 1.0, 0.0], 30.0)), (CAPSULE, CAPSULE_POSE)];
        for (shape_b, pb) in targets {
            for _ in 0..200 {
                let x = [g.next(-2.0, 6.5), g.next(-1.5, 1.5), g.next(-2.5, 2.5)];
                let sphere = run::<R>(S::Sphere(0.3), at(x), shape_b, pb, 0.5);
                let capsule = run::<R>(S::Capsule(0.3, 0.0), at(x), shape_b, pb, 0.5);
                match (sphere, capsule) {
                    (None, None) => {}
                    (Some(s), Some(c)) => {
                        // The fallback directions differ (a sphere on the
                        // capsule's axis: +x of B; capsule on capsule: +x of
                        // A), so only compare when the centre is off the core.
                        if s.points[0].separation.to_f64() < -0.29 {
                            continue;
                        }
                        assert_eq!(s.len, 1);
                        assert_eq!(c.len, 1, "{c:?}");
                        assert!(dist(back(s.normal), back(c.normal)) < t, "{s:?} vs {c:?}");
                        let (ps, pc) = (s.points[0], c.points[0]);
                        assert!(dist(back(ps.on_a), back(pc.on_a)) < t, "{s:?} vs {c:?}");
                        assert!(dist(back(ps.on_b), back(pc.on_b)) < t, "{s:?} vs {c:?}");
                        assert!((ps.separation.to_f64() - pc.separation.to_f64()).abs() < t, "{s:?} vs {c:?}");
                    }
                    (s, c) => {
                        // Only at the margin's edge may one miss and not the other.
                        let sep = s.or(c).map(|m| m.points[0].separation.to_f64()).unwrap_or(0.0);
                        assert!((sep - 0.5).abs() < t, "{x:?}: {s:?} vs {c:?}");
                    }
                }
            }
        }
    }
    check::<f32>();
    check::<Q32>();
    check::<Q16>();
}

#[test]
fn fixed_point_contacts_far_from_the_origin_match_those_at_the_origin() {
    // Q16.16 squares saturate near 181 m; every pair works on differences,
    // so the same configurations moved by (20000, −15000, 10000) m give the
    // same normals, separations and (shifted) points, to the tolerance.
    // f32 is not run: its spacing at 20000 m is 2 mm.
    fn check<R: Real>() {
        let t = tol::<R>();
        let shift = [20_000.0, -15_000.0, 10_000.0];
        let moved = |p: Pose| Pose { x: [p.x[0] + shift[0], p.x[1] + shift[1], p.x[2] + shift[2]], ..p };
        for table in [SPHERE_BOX, SPHERE_CAPSULE, CAPSULE_CAPSULE, BOX_BOX, CAPSULE_BOX] {
            for c in table {
                let near = run::<R>(c.a, c.pa, c.b, c.pb, c.margin);
                let far = run::<R>(c.a, moved(c.pa), c.b, moved(c.pb), c.margin);
                let (Some(near), Some(far)) = (near, far) else {
                    assert_eq!(near.is_some(), far.is_some(), "{} ({:?})", c.name, R::KIND);
                    continue;
                };
                assert_eq!(near.len, far.len, "{} ({:?})", c.name, R::KIND);
                assert!(dist(back(near.normal), back(far.normal)) < t, "{} ({:?})", c.name, R::KIND);
                for (pn, pf) in near.points().iter().zip(far.points()) {
                    let (a, b) = (back(pf.on_a), back(pf.on_b));
                    let unshift = |p: P3| [p[0] - shift[0], p[1] - shift[1], p[2] - shift[2]];
                    assert!(dist(back(pn.on_a), unshift(a)) < t, "{} ({:?}): {pn:?} {pf:?}", c.name, R::KIND);
                    assert!(dist(back(pn.on_b), unshift(b)) < t, "{} ({:?}): {pn:?} {pf:?}", c.name, R::KIND);
                    assert!((pn.separation.to_f64() - pf.separation.to_f64()).abs() < t, "{}", c.name);
                }
            }
        }
    }
    check::<Q32>();
    check::<Q16>();
}

#[test]
fn box_resting_on_a_box_under_small_tilts_keeps_a_four_point_face_manifold() {
    // A cube 5 mm into a big box's top face, tilted by up to ±0.6° about
    // x and z (and turned about y): with a 2 cm margin the manifold must
    // stay a face manifold (4 points, normal ±y within the tilt,
    // sin 0.85° < 0.016: the big box's face, or the cube's when the cube is
    // A and its face is preferred), not flicker to an edge axis. Edge axes
    // of nearly parallel edges are where rounding (Q16.16's especially)
    // would make one win.
    fn check<R: Real>() {
        let mut g = Lcg(11);
        for i in 0..300 {
            let (ax, az, ay) = (g.next(-0.6, 0.6), g.next(-0.6, 0.6), g.next(-45.0, 45.0));
            let q = |axis: P3, deg: f64| Quat::from_axis_angle(v::<R>(axis), R::from_f64(deg.to_radians()));
            let qb = q([1.0, 0.0, 0.0], ax) * q([0.0, 0.0, 1.0], az) * q([0.0, 1.0, 0.0], ay);
            let xb = v::<R>([g.next(-1.0, 1.0), 0.5 + 0.5 - 0.005, g.next(-1.0, 1.0)]);
            let big = shape::<R>(S::Cuboid([3.0, 0.5, 3.0]));
            let cube = shape::<R>(CUBE);
            for (flip, m) in [
                (false, collide(&big, Vec3::ZERO, Quat::IDENTITY, &cube, xb, qb, R::from_f64(0.02))),
                (true, collide(&cube, xb, qb, &big, Vec3::ZERO, Quat::IDENTITY, R::from_f64(0.02))),
            ] {
                let m = m.unwrap_or_else(|| panic!("case {i} ({:?}): no contact", R::KIND));
                let n = back(m.normal);
                let want = if flip { [0.0, -1.0, 0.0] } else { [0.0, 1.0, 0.0] };
                assert!(dist(n, want) < 0.016 && m.len == 4, "case {i} ({:?}, flip {flip}): {m:?}", R::KIND);
            }
        }
    }
    check::<f32>();
    check::<Q32>();
    check::<Q16>();
}

#[test]
fn segment_box_closest_point_matches_a_brute_force_search() {
    // The exact piecewise-quadratic minimiser against 20 001 samples of
    // the segment (in f64), over random segments around and through a box:
    // the sampled minimum is at or above the true one, so the distance the
    // method finds may exceed it only by rounding: 1e-5 m for f32 and Q32,
    // 2e-3 m for Q16.16 (tol).
    fn check<R: Real>() {
        let mut g = Lcg(3);
        let e = [1.0, 0.5, 2.0];
        for i in 0..300 {
            let c = [g.next(-2.5, 2.5), g.next(-2.0, 2.0), g.next(-3.5, 3.5)];
            let d = [g.next(-1.0, 1.0), g.next(-1.0, 1.0), g.next(-1.0, 1.0)];
            let l = dist(d, [0.0; 3]).max(1e-3);
            let u = [d[0] / l, d[1] / l, d[2] / l];
            let h = g.next(0.0, 1.5);
            let gap = |s: f64| {
                let p = [c[0] + s * u[0], c[1] + s * u[1], c[2] + s * u[2]];
                let q = [p[0].clamp(-e[0], e[0]), p[1].clamp(-e[1], e[1]), p[2].clamp(-e[2], e[2])];
                dist(p, q)
            };
            let brute = (0..=20_000).map(|k| gap(-h + 2.0 * h * k as f64 / 20_000.0)).fold(f64::MAX, f64::min);
            let s = segment_box_param(v::<R>(c), v::<R>(u), R::from_f64(h), v::<R>(e)).to_f64();
            assert!(s.abs() <= h + tol::<R>(), "case {i}: s = {s} outside ±{h}");
            assert!(
                gap(s) <= brute + tol::<R>().max(1e-5),
                "case {i} ({:?}): found {} at s = {s}, brute force {brute}",
                R::KIND,
                gap(s)
            );
        }
    }
    check::<f32>();
    check::<Q32>();
    check::<Q16>();
}
