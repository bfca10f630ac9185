//! Unit tests of integration and corrections on bare body storage.

use super::*;
use crate::constraint::{Solve, Stiffness};
use crate::Q16;

type Bs<'a> = Bodies<'a, f32, crate::store::Grow>;
type Store = BodyStore<f32, 4>;

fn box_props() -> MassProperties<f32> {
    // Asymmetric box: moments 1 : 2 : 3-ish.
    MassProperties::cuboid(Vec3::new(0.1, 0.2, 0.3), 1000.0).unwrap()
}

fn angular_momentum(b: &Bs<'_>, i: usize) -> Vec3<f32> {
    // L = R I_b Rᵀ ω
    let q = b.q[i];
    let wb = q.conjugate().mul_vec3(b.omega[i]);
    let ib = Vec3::new(1.0 / b.inv_inertia[i].x, 1.0 / b.inv_inertia[i].y, 1.0 / b.inv_inertia[i].z);
    q.mul_vec3(wb.mul_elem(ib))
}

fn kinetic_energy(b: &Bs<'_>, i: usize) -> f32 {
    let wb = b.q[i].conjugate().mul_vec3(b.omega[i]);
    let ib = Vec3::new(1.0 / b.inv_inertia[i].x, 1.0 / b.inv_inertia[i].y, 1.0 / b.inv_inertia[i].z);
    0.5 * wb.mul_elem(wb).dot(ib)
}

fn spin(b: &mut Bs<'_>, steps: usize, substeps: usize) {
    let h = 1.0 / 60.0 / substeps as f32;
    for _ in 0..steps * substeps {
        let zero_g = crate::config::WorldConfig { gravity: Vec3::ZERO, ..crate::config::WorldConfig::default() };
        let mut stats = StepStats::default();
        b.unique().refresh_active(zero_g.bounds);
        b.unique().integrate(h, &zero_g, 1, &mut stats);
        b.unique().begin_solve();
        b.unique().update_velocities(h, 1.0 / h, &zero_g, &mut stats);
    }
}

#[test]
fn spin_about_a_principal_axis_conserves_angular_momentum_and_energy() {
    // Symmetric body about its symmetry axis: ω × Iω = 0, so the spin must
    // stay put. Tolerance: |ΔL|/|L| < 0.5% over 10 s at 60 Hz (issue 3).
    let props = MassProperties::cylinder(0.2f32, 0.05, 1000.0).unwrap();
    let mut store = Store::new();
    let mut b = store.grow();
    let q0 = Quat::from_axis_angle(Vec3::new(1.0, 0.0, 1.0), 0.4);
    let d =
        BodyDesc::dynamic(Vec3::ZERO, props).with_orientation(q0).with_angular_velocity(q0.mul_vec3(Vec3::Y * 10.0));
    b.insert(&d.validated().unwrap()).unwrap();
    let l0 = angular_momentum(&b, 0);
    let e0 = kinetic_energy(&b, 0);
    spin(&mut b, 600, 4);
    let l1 = angular_momentum(&b, 0);
    assert!((l1 - l0).length() / l0.length() < 0.005, "L drifted: {l0:?} -> {l1:?}");
    assert!(kinetic_energy(&b, 0) <= e0 * 1.0001, "energy grew");
}

#[test]
fn quaternion_norm_stays_unit_over_1e5_steps() {
    let mut store = Store::new();
    let mut b = store.grow();
    let d = BodyDesc::dynamic(Vec3::ZERO, box_props()).with_angular_velocity(Vec3::new(3.0, -7.0, 11.0));
    b.insert(&d.validated().unwrap()).unwrap();
    let h = 1.0 / 240.0;
    let mut worst = 0.0f32;
    for _ in 0..100_000 {
        let zero_g = crate::config::WorldConfig { gravity: Vec3::ZERO, ..crate::config::WorldConfig::default() };
        let mut stats = StepStats::default();
        b.unique().refresh_active(zero_g.bounds);
        b.unique().integrate(h, &zero_g, 1, &mut stats);
        b.unique().begin_solve();
        b.unique().update_velocities(h, 1.0 / h, &zero_g, &mut stats);
        worst = worst.max((b.q[0].length() - 1.0).abs());
    }
    assert!(worst < 1e-6, "worst |q| - 1 = {worst}");
}

#[test]
fn spin_near_the_intermediate_axis_flips() {
    // Dzhanibekov effect: spinning about the intermediate axis (y for the
    // 0.1 × 0.2 × 0.3 box: I_x > I_y > I_z ... here I = m(h_y²+h_z²)/3 etc.)
    // with a small perturbation, the body axis along ω reverses within a few
    // seconds while |L| stays (nearly) constant.
    let props = box_props();
    let i = props.inertia;
    assert!(i.x > i.y && i.y > i.z, "y must be the intermediate axis: {i:?}");
    let mut store = Store::new();
    let mut b = store.grow();
    let d = BodyDesc::dynamic(Vec3::ZERO, props).with_angular_velocity(Vec3::new(0.01, 6.0, 0.01));
    b.insert(&d.validated().unwrap()).unwrap();
    let l0 = angular_momentum(&b, 0);
    let mut flipped = false;
    for _ in 0..600 {
        spin(&mut b, 1, 8);
        let body_y = b.q[0].mul_vec3(Vec3::Y);
        if body_y.dot(l0.normalize()) < -0.9 {
            flipped = true;
            break;
        }
    }
    assert!(flipped, "the intermediate axis never flipped in 10 s");
    let l1 = angular_momentum(&b, 0);
    assert!((l1.length() - l0.length()).abs() / l0.length() < 0.02, "|L| changed by more than 2%");
}

#[test]
fn positional_correction_closes_a_gap_and_conserves_momentum() {
    // Two free bodies, attachment points 0.1 m off-centre, 0.05 m apart.
    let mut store = Store::new();
    let mut b = store.grow();
    let p = MassProperties::sphere(0.1f32, 1000.0).unwrap();
    b.insert(&BodyDesc::dynamic(Vec3::ZERO, p)).unwrap();
    b.insert(&BodyDesc::dynamic(Vec3::new(0.25, 0.0, 0.0), p)).unwrap();
    let mut solve = Solve::new(Stiffness::RIGID, 1).unwrap();
    let (r1, r2) = (Vec3::new(0.1, 0.0, 0.0), Vec3::new(-0.1, 0.0, 0.0));
    let momentum = |b: &Bs<'_>| b.x[0] / b.inv_mass[0] + b.x[1] / b.inv_mass[1];
    let m0 = momentum(&b);
    for _ in 0..20 {
        let p1 = b.x[0] + b.q[0].mul_vec3(r1);
        let p2 = b.x[1] + b.q[1].mul_vec3(r2);
        let d = p1 - p2;
        let c = d.length();
        if c < 1e-7 {
            break;
        }
        let (wr1, wr2) = (b.q[0].mul_vec3(r1), b.q[1].mul_vec3(r2));
        correction::positional(&mut b.unique(), &mut solve, 0.0, Some(0), Some(1), wr1, wr2, d / c, c).unwrap();
    }
    let gap = (b.x[0] + b.q[0].mul_vec3(r1)) - (b.x[1] + b.q[1].mul_vec3(r2));
    assert!(gap.length() < 1e-5, "gap {gap:?}");
    // Mass-weighted position sum (∝ centre of mass) unchanged to rounding.
    assert!((momentum(&b) - m0).length() < 1e-2 * 1e-3 / b.inv_mass[0], "centre of mass moved");
}

#[test]
fn bad_body_descriptions_are_rejected() {
    let ok = BodyDesc::dynamic(Vec3::ZERO, box_props());
    assert!(ok.validated().is_ok());
    let nan = BodyDesc { position: Vec3::new(f32::NAN, 0.0, 0.0), ..ok };
    assert_eq!(nan.validated(), Err(Error::NonFinite));
    let neg = BodyDesc { inv_mass: -1.0, ..ok };
    assert_eq!(neg.validated(), Err(Error::InvalidMass));
    let zero_q = ok.with_orientation(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0));
    assert_eq!(zero_q.validated(), Err(Error::InvalidSize));
    let slightly_off = ok.with_orientation(Quat::from_xyzw(0.0, 0.0, 0.0, 1.0005));
    let v = slightly_off.validated().unwrap();
    assert!((v.orientation.length() - 1.0).abs() < 1e-6, "a nearly unit quaternion is normalised");
}

/// The thin bar of `cloth_bar` (1 m × 6 cm × 6 cm, 2 kg, `I_x` = 1.2·10⁻³
/// kg m²) hanging from a static point 0.5 m off its centre of mass: the
/// anchor's mobility `K` has eigenvalues 0.5, 2 and 209 (radial, along the
/// bar, tangential).
fn thin_bar<R: Real>() -> (BodyStore<R, 4>, Vec3<R>) {
    let mut b = BodyStore::<R, 4>::new();
    let half = Vec3::new(R::HALF, R::from_ratio(3, 100), R::from_ratio(3, 100));
    let p = MassProperties::cuboid(half, R::from_ratio(5000, 9)).unwrap();
    b.grow().insert(&BodyDesc::dynamic(Vec3::ZERO, p)).unwrap();
    (b, Vec3::new(R::ZERO, R::HALF, R::ZERO))
}

#[test]
fn point_correction_on_a_thin_bar_closes_the_gap_along_any_direction() {
    // (gap direction (y = radial, z = tangential), gap m). One projection of
    // the linearised point constraint closes it up to the second-order term
    // of the rotation, |Δθ|²·0.5 m/2 with Δθ ≤ gap/0.5 m: tolerance 2 % of
    // the gap. The scalar correction along the gap (impulse ∝ d̂) left the
    // mixed directions open by up to ~10× the gap, sideways.
    let table: [(Vec3<f32>, f32); 5] = [
        (Vec3::new(0.0, 1.0, 0.0), 1e-3),
        (Vec3::new(0.0, 0.0, 1.0), 1e-3),
        (Vec3::new(0.0, 1.0, 0.05), 1e-3),
        (Vec3::new(0.3, 1.0, 0.02), 1e-3),
        (Vec3::new(1.0, 0.0, 0.0), 1e-3),
    ];
    for (dir, gap) in table {
        let (mut store, r) = thin_bar::<f32>();
        let mut b = store.grow();
        let mut solve = Solve::new(Stiffness::RIGID, 1).unwrap();
        // Target point (static world) `gap` away from the anchor along `dir`:
        // d = p_world − p_anchor is side 1 − side 2 with side 1 the world.
        let target = r + dir.normalize() * gap;
        let d = target - (b.x[0] + b.q[0].mul_vec3(r));
        let rw = b.q[0].mul_vec3(r);
        correction::point(&mut b.unique(), &mut solve, 0.0, None, Some(0), Vec3::ZERO, rw, 0.0, d).unwrap();
        let left = (target - (b.x[0] + b.q[0].mul_vec3(r))).length();
        assert!(left < 0.02 * gap, "dir {dir:?}: {left:e} m of {gap:e} m left");
    }
}

#[test]
fn point_correction_on_a_thin_bar_is_not_lost_to_fixed_point_rounding() {
    // A 50 µm tangential gap (gravity's g h² at 8 substeps is 43 µm) on the
    // thin bar in Q16.16: the multiplier c/w = 5·10⁻⁵/209 is 0.015 lsb and
    // rounded to 0, so the bar did not turn until the gap reached ~3 mm (then
    // by a 6·10⁻³ rad step). The correction forms (I⁻¹(r×n)/w)·c instead:
    // at most 3 lsb (46 µm) left, in both directions.
    for sign in [1, -1] {
        let (mut store, r) = thin_bar::<Q16>();
        let mut b = store.grow();
        let mut solve = Solve::new(Stiffness::RIGID, 1).unwrap();
        let gap = Q16::from_ratio(sign * 5, 100_000);
        let target = r + Vec3::new(Q16::ZERO, Q16::ZERO, gap);
        let d = target - (b.x[0] + b.q[0].mul_vec3(r));
        let rw = b.q[0].mul_vec3(r);
        correction::point(&mut b.unique(), &mut solve, Q16::ZERO, None, Some(0), Vec3::ZERO, rw, Q16::ZERO, d).unwrap();
        let left = (target - (b.x[0] + b.q[0].mul_vec3(r))).length().to_f64();
        assert!(left <= 3.0 / 65536.0, "sign {sign}: {left:e} m of 5e-5 m left");
        assert!(b.q[0] != Quat::IDENTITY, "the bar turned");
    }
}
