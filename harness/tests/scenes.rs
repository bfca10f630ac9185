//! Contract tests of the canonical scenes. They run on a thread with a
//! large stack because `scenes::run` builds each world on the stack (the
//! cloth needs up to 2 MiB in a debug build, a test thread's default).

use smolpbd::scenes::{self, Scene};

/// Runs `f` on a thread with a 64 MiB stack.
fn on_big_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new().stack_size(64 << 20).spawn(f).expect("spawn").join().expect("test thread");
}

/// Each scene builds through the API with exactly the particle and
/// constraint counts its module documents (the pour starts empty and holds
/// all 512 balls once its last layer is spawned, at frame 94).
#[test]
fn scenes_build_with_their_documented_counts() {
    on_big_stack(|| {
        let table: [(Scene, u32, usize, usize); 6] = [
            (Scene::Chain, 0, 32, 31),
            (Scene::Cloth, 0, 1024, 2 * 32 * 31 + 2 * 31 * 31 + (31 * 31 + 2 * 31 * 30)),
            (Scene::Pour, 0, 0, 0),
            (Scene::Pour, 94, 512, 0),
            (Scene::SoftBlock, 0, 125, 540 + 320),
            (Scene::Cradle, 0, 10, 5),
        ];
        for (scene, frame, particles, constraints) in table {
            let mut seen = None;
            scenes::run_view::<f32>(scene, frame, &mut |f, w| {
                if f == frame {
                    seen = Some((w.particle_count(), w.constraint_count()));
                }
            })
            .expect("scene builds");
            assert_eq!(seen, Some((particles, constraints)), "{} at frame {frame}", scene.name());
        }
    });
}

/// `run` reports every frame's hash, 1-based, and returns the last one; a
/// second run gives the same sequence, bit for bit (no tolerance).
#[test]
fn scene_runs_are_repeatable_frame_by_frame() {
    on_big_stack(|| {
        for &scene in Scene::ALL {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            let ha = scenes::run::<f32>(scene, 8, &mut |f, h| {
                assert_eq!(f as usize, a.len() + 1, "frames are reported in order, 1-based");
                a.push(h);
            })
            .expect("scene runs");
            let hb = scenes::run::<f32>(scene, 8, &mut |_, h| b.push(h)).expect("scene runs");
            assert_eq!(a.len(), 8, "{}", scene.name());
            assert_eq!(a.last(), Some(&ha), "{}", scene.name());
            assert_eq!((a, ha), (b, hb), "{}", scene.name());
        }
    });
}

/// Every scene's name maps back to it, and an unknown name to nothing.
#[test]
fn scene_names_round_trip() {
    for &s in Scene::ALL {
        assert_eq!(Scene::from_name(s.name()), Some(s));
    }
    assert_eq!(Scene::from_name("no-such-scene"), None);
}

/// Every scene, run for its canonical frame count on f32, ends on its
/// recorded golden hash (bit-exact; a missing golden fails too). The same
/// hashes in debug and release is part of the determinism contract.
#[test]
fn every_scene_matches_its_f32_golden_hash() {
    every_scene_matches_its_golden::<f32>(|_| true);
}

#[test]
fn every_scene_matches_its_q16_golden_hash() {
    every_scene_matches_its_golden::<smolpbd::Q16>(|_| true);
}

// Q32.32 in two tests, so that the test threads share the work: the 465-box
// pyramid_large is about half of it.
#[test]
fn every_scene_but_pyramid_large_matches_its_q32_golden_hash() {
    every_scene_matches_its_golden::<smolpbd::Q32>(|s| s != Scene::PyramidLarge);
}

#[test]
fn pyramid_large_matches_its_q32_golden_hash() {
    every_scene_matches_its_golden::<smolpbd::Q32>(|s| s == Scene::PyramidLarge);
}

fn every_scene_matches_its_golden<R: smolpbd::Real>(pick: fn(Scene) -> bool) {
    on_big_stack(move || {
        for &scene in Scene::ALL.iter().filter(|&&s| pick(s)) {
            let h = scenes::run::<R>(scene, scene.frames(), &mut |_, _| {}).expect("scene runs");
            let golden = scenes::golden(scene, R::KIND);
            assert_eq!(
                golden,
                Some(h),
                "{} ({:?}): regenerate with `cargo run --release -- goldens --scalar ...` if intended",
                scene.name(),
                R::KIND
            );
        }
    });
}
