//! Long-range attachments (`World::add_tethers`, issue 15 item 1): a cloth
//! hanging from two corners stretches only as far as its own constraints let
//! it locally; the tethers' lengths are the shortest paths over the cloth.

use crate::common::{boxed_zeroed, per_scalar};
use smolpbd::scenes::cloth_hanging;
use smolpbd::{
    world, DistanceKind, Error, ParticleDesc, ParticleHandle, Real, Stiffness, TetherLength, Vec3, World, WorldConfig,
};

type Cloth64<R> = cloth_hanging::HangingWorld<R>;
type Cloth32<R> = World<R, { 32 * 32 }, { cloth_hanging::constraints(32) }, 1, 1>;

/// Steps the `n × n` cloth of [`cloth_hanging::populate`] `frames` times:
/// the worst and the RMS relative stretch of its structural edges (rest
/// 5 cm) over the frames after `from`.
fn hang<R: Real, const P: usize, const C: usize>(
    w: &mut World<R, P, C, 1, 1>,
    n: usize,
    from: u32,
    frames: u32,
) -> (f64, f64) {
    let (mut worst, mut sum, mut count) = (0.0f64, 0.0f64, 0u64);
    for f in 1..=frames {
        w.step().unwrap();
        if f > from {
            for (a, b) in cloth_hanging::structural_edges(n) {
                let d = w.position_at(a as u32).unwrap() - w.position_at(b as u32).unwrap();
                let e = d.length().to_f64() / 0.05 - 1.0;
                worst = worst.max(e);
                sum += e * e;
                count += 1;
            }
        }
    }
    (worst, (sum / count as f64).sqrt())
}

#[test]
fn a_64x64_cloth_hanging_from_two_corners_with_tethers_stretches_under_5_percent() {
    // Dropped flat, hanging from the two corners of one edge for 10 s at the
    // settings of `cloth_hanging::config` (8 × 1, 1 % damping): the worst
    // structural edge over the last second (0.64 %; 7.5 % at the worst
    // moment of the fall: `cargo bench --bench tethers`). Without tethers
    // the same cloth stretches ~85 % there (over the 2nd second: > 50 %).
    let mut w = boxed_zeroed::<Cloth64<f32>>();
    w.set_config(cloth_hanging::config()).unwrap();
    let tethers = cloth_hanging::populate(&mut *w, 64, Some(TetherLength::Straight));
    assert_eq!(tethers, Ok(2 * (64 * 64 - 2)));
    let (worst, rms) = hang(&mut *w, 64, 540, 600);
    assert!(worst < 0.05 && rms < 0.01, "worst {:.2} %, rms {:.3} %", worst * 100.0, rms * 100.0);

    let mut w = boxed_zeroed::<Cloth64<f32>>();
    w.set_config(cloth_hanging::config()).unwrap();
    cloth_hanging::populate(&mut *w, 64, None).unwrap();
    let (worst, _) = hang(&mut *w, 64, 60, 120);
    assert!(worst > 0.5, "without tethers: worst {:.1} %", worst * 100.0);
}

#[test]
fn a_32x32_cloth_at_the_default_config_with_tethers_stretches_under_5_percent() {
    // WorldConfig::default() (4 × 2, no damping): the worst edge over the
    // last second of 10 s (3.6 %; without tethers 57 %).
    let mut w = boxed_zeroed::<Cloth32<f32>>();
    w.set_config(WorldConfig::default()).unwrap();
    cloth_hanging::populate(&mut *w, 32, Some(TetherLength::Straight)).unwrap();
    let (worst, _) = hang(&mut *w, 32, 540, 600);
    assert!(worst < 0.05, "worst {:.2} %", worst * 100.0);
}

/// A world for the small graphs below.
type Small<R> = world!(R { particles: 16, constraints: 64, contacts: 1, colliders: 1 });

fn p<R: Real>(w: &mut Small<R>, x: i32, y: i32, fixed: bool) -> ParticleHandle {
    let d = ParticleDesc::new(Vec3::new(R::from_int(x), R::from_int(y), R::ZERO));
    w.add_particle(if fixed { d.fixed() } else { d }).unwrap()
}

/// The tethers' (particle slot, anchor slot, length) in slot order.
fn tethers<R: Real>(w: &Small<R>, from: usize) -> Vec<(u32, u32, f64)> {
    w.constraints()
        .skip(from)
        .map(|(_, c)| match c {
            smolpbd::Constraint::Distance(d) => {
                assert_eq!(d.kind(), DistanceKind::MaxLength);
                let ([a, b, ..], _) = c.particle_indices();
                (a, b, d.rest_length().to_f64())
            }
            other => panic!("not a tether: {other:?}"),
        })
        .collect()
}

fn tether_lengths_are_shortest_paths_over_the_constraints<R: Real>() {
    // An L of sticks from the fixed anchor 0 at (0, 0): 1 at (3, 0), 2 at
    // (3, 4), and a second way to 2 through 3 at (0, 4) and a strut (which
    // does not limit stretch) from 0 to 3; 4 is fixed, 5 unconnected.
    let mut w = Small::<R>::new(WorldConfig::default());
    let a = p(&mut w, 0, 0, true);
    let (b, c, d) = (p(&mut w, 3, 0, false), p(&mut w, 3, 4, false), p(&mut w, 0, 4, false));
    let (e, _f) = (p(&mut w, 6, 0, true), p(&mut w, 9, 9, false));
    let stick = |w: &mut Small<R>, x, y| w.add_distance(x, y, DistanceKind::Equal, Stiffness::RIGID).unwrap();
    stick(&mut w, a, b);
    stick(&mut w, b, c);
    stick(&mut w, c, d);
    stick(&mut w, b, e);
    w.add_distance(a, d, DistanceKind::MinLength, Stiffness::RIGID).unwrap();
    let n = w.constraints().count();
    let before = w.state_hash();
    // Geodesic: 1 is 3 m away, 2 is 3 + 4 = 7 m, 3 is 7 + 3 = 10 m (not
    // 4 m through the strut); 4 (fixed) and 5 (unreached) get none.
    assert_eq!(w.add_tethers(&[a], TetherLength::Geodesic, Stiffness::RIGID), Ok(3));
    assert_ne!(w.state_hash(), before);
    assert_eq!(tethers(&w, n), [(1, 0, 3.0), (2, 0, 7.0), (3, 0, 10.0)]);
    // Straight: the distances now, 3, 5 and 4 m, to the second anchor too.
    let n = w.constraints().count();
    assert_eq!(w.add_tethers(&[a], TetherLength::Straight, Stiffness::RIGID), Ok(3));
    assert_eq!(tethers(&w, n), [(1, 0, 3.0), (2, 0, 5.0), (3, 0, 4.0)]);
    // A moving anchor: the tethers go to it from every other moving particle.
    let n = w.constraints().count();
    assert_eq!(w.add_tethers(&[c], TetherLength::Geodesic, Stiffness::RIGID), Ok(2));
    assert_eq!(tethers(&w, n), [(1, 2, 4.0), (3, 2, 3.0)]);
}

fn bad_tethers_leave_the_world_unchanged<R: Real>() {
    let mut w = Small::<R>::new(WorldConfig::default());
    let a = p(&mut w, 0, 0, true);
    let mut last = a;
    for x in 1..16 {
        let q = p(&mut w, x, 0, false);
        w.add_distance(last, q, DistanceKind::Equal, Stiffness::RIGID).unwrap();
        last = q;
    }
    let before = w.state_hash();
    let snap = (w.constraints().count(), before);
    let g = TetherLength::Geodesic;
    assert_eq!(w.add_tethers(&[a, a], g, Stiffness::RIGID), Err(Error::DuplicateParticle));
    assert_eq!(w.add_tethers(&[a], g, Stiffness::Pbd(R::TWO)), Err(Error::InvalidStiffness));
    w.remove_particle(last).unwrap();
    let mid = w.state_hash();
    assert_eq!(w.add_tethers(&[last], g, Stiffness::RIGID), Err(Error::StaleHandle));
    // The 14 sticks left and 14 tethers to one anchor fit in 64; the tethers
    // to five anchors (a, 14, and four moving ones, 13 each) do not.
    let more: Vec<_> = w.particles().map(|(h, _, _)| h).take(5).collect();
    assert_eq!(w.add_tethers(&more, g, Stiffness::RIGID), Err(Error::CapacityFull));
    assert_eq!(w.state_hash(), mid);
    assert_eq!(w.add_tethers(&[], g, Stiffness::RIGID), Ok(0));
    assert_eq!(w.add_tethers(&[a], g, Stiffness::RIGID), Ok(14));
    assert_ne!(snap.1, w.state_hash());
}

per_scalar!(tether_lengths_are_shortest_paths_over_the_constraints, bad_tethers_leave_the_world_unchanged);
