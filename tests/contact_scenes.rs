//! The contact scenes of issue 4 (`smolpbd::scenes::rigid_{stack, pyramid,
//! bin, dominoes, cloth_box}`) do what their docs say, on f32, over their
//! canonical frame counts. (The large pyramid, 465 boxes, is only a
//! benchmark: its standing is the small pyramid's property at scale, seen in
//! the harness picture; it is too slow for a debug test.)
//!
//! Each world is boxed (a `Box::new(World::new(..))` still builds the value
//! on the stack first; the largest here, the bin's 0.4 MB, fits a default
//! 2 MiB test thread).

use smolpbd::scenes::{rigid_bin, rigid_cloth_box, rigid_dominoes, rigid_pyramid, rigid_stack};
use smolpbd::{Quat, Vec3, World};

/// Rotation angle of a unit quaternion, rad.
fn angle(q: Quat<f32>) -> f32 {
    2.0 * q.w.abs().min(1.0).acos()
}

/// Steps `w` `frames` times and checks that no contact was dropped.
fn run<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<f32, P, C, K, S, B, J, BK>,
    frames: u32,
    mut before: impl FnMut(&mut World<f32, P, C, K, S, B, J, BK>, u32),
) {
    for f in 1..=frames {
        before(w, f);
        let s = w.step().unwrap();
        assert_eq!(s.contacts_dropped, 0, "frame {f}: contacts dropped (raise the scene's CONTACTS)");
    }
}

/// (largest displacement, largest rotation in rad) of any body of `w`
/// between `start` and now.
fn drift<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<f32, P, C, K, S, B, J, BK>,
    start: &[Vec3<f32>],
) -> (f32, f32) {
    w.bodies()
        .zip(start)
        .fold((0.0f32, 0.0f32), |(d, r), ((_, x, q, _), &x0)| (d.max((x - x0).length()), r.max(angle(q))))
}

#[test]
fn the_stack_scene_stands_with_every_box_within_a_centimetre_and_a_degree() {
    // Over the scene's 5 s no box moves more than 1 cm and none turns
    // more than 1° (issue 4's standing criterion for 10 s; measured
    // figures in the eprintln).
    let mut w = Box::new(rigid_stack::StackWorld::<f32>::new(rigid_stack::config()));
    rigid_stack::populate(&mut w).unwrap();
    let start: Vec<_> = w.bodies().map(|b| b.1).collect();
    run(&mut w, rigid_stack::FRAMES, |_, _| {});
    let (d, r) = drift(&w, &start);
    eprintln!("stack: max displacement {d} m, max rotation {}°", r.to_degrees());
    assert!(d < 0.01 && r.to_degrees() < 1.0, "stack moved {d} m, turned {}°", r.to_degrees());
}

#[test]
fn the_pyramid_scene_stands_with_every_box_within_a_centimetre_and_a_degree() {
    let mut w = Box::new(rigid_pyramid::PyramidWorld::<f32>::new(rigid_pyramid::config()));
    rigid_pyramid::populate(&mut w).unwrap();
    let start: Vec<_> = w.bodies().map(|b| b.1).collect();
    run(&mut w, rigid_pyramid::FRAMES, |_, _| {});
    let (d, r) = drift(&w, &start);
    eprintln!("pyramid: max displacement {d} m, max rotation {}°", r.to_degrees());
    assert!(d < 0.01 && r.to_degrees() < 1.0, "pyramid moved {d} m, turned {}°", r.to_degrees());
}

#[test]
fn every_domino_falls_in_order_after_the_sphere_hits_the_first() {
    // A domino has fallen once it has turned more than 45° (lying on the
    // next one it is at ~60–80°). They must fall in row order (each frame
    // of first fall no earlier than the previous domino's) and all 30 by
    // the end; the sphere stays behind the row's start (it hands its
    // momentum to the first domino, x < 0.5 m).
    let mut w = Box::new(rigid_dominoes::DominoesWorld::<f32>::new(rigid_dominoes::config()));
    rigid_dominoes::populate(&mut w).unwrap();
    let mut fell = [0u32; rigid_dominoes::DOMINOES];
    run(&mut w, rigid_dominoes::FRAMES, |w, f| {
        for ((_, _, q, _), at) in w.bodies().zip(fell.iter_mut()) {
            if *at == 0 && angle(q) > core::f32::consts::FRAC_PI_4 {
                *at = f;
            }
        }
    });
    eprintln!("dominoes fell at frames {fell:?}");
    assert!(fell.iter().all(|&f| f > 0), "not all fell: {fell:?}");
    assert!(fell.windows(2).all(|p| p[0] <= p[1]), "out of order: {fell:?}");
    let sphere = w.bodies().last().unwrap().1;
    assert!(sphere.x < 0.5, "sphere at {sphere:?}");
}

#[test]
fn the_bin_contents_settle_inside_the_bin() {
    // After 5 s every body's centre is inside the bin (|x|, |z| < 0.8 m,
    // 0 < y < 1.2 m), at most 5 of the 200 move faster than 5 cm/s and none
    // faster than 0.5 m/s: a sphere may keep rolling slowly on the pile, as
    // no rolling resistance is modelled (measured in the eprintln).
    let mut w = Box::new(rigid_bin::BinWorld::<f32>::new(rigid_bin::config()));
    rigid_bin::populate(&mut w).unwrap();
    run(&mut w, rigid_bin::FRAMES, |_, _| {});
    let (mut fastest, mut moving) = (0.0f32, 0);
    for (h, x, _, shape) in w.bodies() {
        assert!(x.x.abs() < 0.8 && x.z.abs() < 0.8 && x.y > 0.0 && x.y < 1.2, "body outside the bin at {x:?}");
        let v = w.body_velocity(h).unwrap().length();
        if v > 0.05 {
            moving += 1;
            eprintln!("bin: {shape:?} at {x:?} moving at {v} m/s");
        }
        fastest = fastest.max(v);
    }
    let top = w.bodies().map(|b| b.1.y).fold(0.0f32, f32::max);
    eprintln!("bin: fastest {fastest} m/s, {moving} above 5 cm/s, highest centre {top} m");
    assert!(fastest < 0.5 && moving <= 5, "{moving} bodies above 5 cm/s, fastest {fastest} m/s");
}

#[test]
fn the_cloth_rests_on_the_box_and_rides_along_when_it_is_pushed() {
    // Before the push (frame PUSH_START − 1) the cloth rests on the box:
    // its highest particle is within 3 cm of the box top plus a particle
    // radius (0.62 m). At the end the box has slid more than 0.5 m along +x
    // and the cloth's centroid moved with it within 5 cm in x, and still
    // lies on top (highest particle within 3 cm of 0.62 m).
    let mut w = Box::new(rigid_cloth_box::ClothBoxWorld::<f32>::new(rigid_cloth_box::config()));
    rigid_cloth_box::populate(&mut w).unwrap();
    let centroid = |w: &rigid_cloth_box::ClothBoxWorld<f32>| {
        let (s, n) = w.particles().fold((Vec3::ZERO, 0.0f32), |(s, n), p| (s + p.1, n + 1.0));
        s * (1.0 / n)
    };
    let highest = |w: &rigid_cloth_box::ClothBoxWorld<f32>| w.particles().map(|p| p.1.y).fold(f32::MIN, f32::max);
    let mut before = (Vec3::ZERO, Vec3::ZERO, 0.0);
    run(&mut w, rigid_cloth_box::FRAMES, |w, f| {
        if f == rigid_cloth_box::PUSH_START {
            before = (w.bodies().next().unwrap().1, centroid(w), highest(w));
        }
        rigid_cloth_box::before_step(w, f).unwrap();
    });
    let (box0, cloth0, top0) = before;
    let box1 = w.bodies().next().unwrap().1;
    let (cloth1, top1) = (centroid(&w), highest(&w));
    let slid = box1.x - box0.x;
    eprintln!("cloth_box: box slid {slid} m, cloth {} m; top {top0} → {top1}", cloth1.x - cloth0.x);
    assert!((top0 - 0.62).abs() < 0.03, "cloth top at {top0} before the push");
    assert!(slid > 0.5, "box slid only {slid} m");
    assert!(((cloth1.x - cloth0.x) - slid).abs() < 0.05, "cloth moved {} m, box {slid} m", cloth1.x - cloth0.x);
    assert!((top1 - 0.62).abs() < 0.03, "cloth top at {top1} after the push");
}
