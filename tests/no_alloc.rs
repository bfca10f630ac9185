//! `step()` allocates nothing: a counting global allocator wraps the system
//! one, the world is built first (the test harness itself allocates), then
//! the counter is reset and 100 frames are stepped.

// Index loops over small fixed tables read more clearly here.
#![allow(clippy::needless_range_loop)]

use smolpbd::scenes::{self, Scene};
use smolpbd::{DistanceKind, ParticleDesc, Stiffness, Vec3, World, WorldConfig};

use crate::common::alloc::count_allocs;

/// The counter works: a `Vec` allocation inside the window is seen (so a
/// zero below is not vacuous).
#[test]
fn counting_allocator_sees_an_allocation() {
    let n = count_allocs(|| {
        let v: Vec<u64> = std::hint::black_box(Vec::with_capacity(16));
        drop(v);
    });
    assert!(n >= 1, "the counting allocator missed an allocation");
}

/// A world with every constraint kind, rigid-mode damping, a kinematic
/// particle, forces and a removal: 100 frames of `step()` (and the per-frame
/// API calls a game makes) allocate nothing (tolerance: 0 allocations).
#[test]
fn step_allocates_nothing() {
    let cfg = WorldConfig { damping: 0.01, ..WorldConfig::default() };
    let mut w: World<f32, 32, 96, 64> = World::try_new(cfg).unwrap();
    let mut hs = [None; 16];
    for i in 0..16 {
        let (r, c) = ((i / 4) as f32, (i % 4) as f32);
        let d = ParticleDesc::new(Vec3::new(c * 0.2, 2.0, r * 0.2)).with_mass(0.1).with_radius(0.05).with_group(1);
        hs[i] = Some(w.add_particle(if i == 0 { d.fixed() } else { d }).unwrap());
    }
    let h = hs.map(Option::unwrap);
    for r in 0..4 {
        for c in 0..4 {
            let i = r * 4 + c;
            if c < 3 {
                w.add_distance(h[i], h[i + 1], DistanceKind::Equal, Stiffness::Pbd(0.9)).unwrap();
            }
            if r < 3 {
                w.add_distance(h[i], h[i + 4], DistanceKind::MaxLength, Stiffness::RIGID).unwrap();
            }
            if r < 3 && c < 3 {
                w.add_bending(h[i], h[i + 5], h[i + 1], h[i + 4], Stiffness::Pbd(0.2)).unwrap();
            }
        }
    }
    let apex = w.add_particle(ParticleDesc::new(Vec3::new(0.1, 2.3, 0.1))).unwrap();
    w.add_volume(h[0], h[1], h[4], apex, Stiffness::Pbd(0.7)).unwrap();
    let pin = w.add_attachment(h[3], Vec3::new(0.6, 2.0, 0.0), Stiffness::RIGID).unwrap();
    w.set_group_damping(1, 0.1).unwrap();
    let n = count_allocs(|| {
        for f in 0..100 {
            w.set_attachment_target(pin, Vec3::new(0.6, 2.0 + 0.001 * f as f32, 0.0)).unwrap();
            w.set_kinematic_target(h[0], Vec3::new(0.0, 2.0, 0.001 * f as f32)).unwrap();
            w.apply_force(h[5], Vec3::new(0.1, 0.0, 0.0)).unwrap();
            if f == 50 {
                w.remove_particle(h[15]).unwrap();
            }
            w.step().unwrap();
            std::hint::black_box(w.state_hash());
        }
    });
    assert_eq!(n, 0, "step() allocated {n} times in 100 frames");
    assert!(w.frame() == 100);
}

/// The canonical scenes build on the stack and step without allocating
/// (their first 30 frames; the core links no allocator at all, and the
/// longer runs of every scene are in the other tests).
#[test]
fn canonical_scenes_allocate_nothing() {
    for &scene in Scene::ALL {
        let frames = scene.frames().min(30);
        let mut last = 0u64;
        let n = count_allocs(|| {
            last = scenes::run::<f32>(scene, frames, &mut |_, h| {
                std::hint::black_box(h);
            })
            .unwrap();
        });
        assert_eq!(n, 0, "{}: {n} allocations", scene.name());
        assert_ne!(last, 0);
    }
}
