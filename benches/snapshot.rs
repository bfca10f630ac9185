//! Snapshot and restore time, and snapshot size, for the bench chain and
//! cloth (`benches/common`), the canonical cloth scene, the rigid scenes
//! capsule_chain (bodies and joints only) and cloth_bar (a cloth hanging
//! from a hinged bar), and the contact scenes pyramid (55 boxes) and
//! cloth_box (a cloth lying on a box), each stepped 60 frames first so that
//! the state is in motion (the pyramid and the cloth_box in contact).
//!
//! `cargo bench --bench snapshot -- --warm-up-time 1 --measurement-time 3`
//!
//! Throughput is in snapshot bytes (criterion prints bytes/s). Before the
//! measurements each world prints its size, split as the format writes it
//! (`src/snapshot.rs`, `src/state.rs`): the fixed part (header, CRC, frame,
//! configuration, section counts, damping groups: the snapshot of an empty
//! world), the particle and body records (fixed-size, 6 + 14 reals and
//! 15 + 36 reals per slot; `tests/snapshot_sizes.rs` asserts both) and the
//! rest (constraints, colliders, joints); and the whole snapshot divided by
//! the particles or bodies (what a slot costs with its share of everything
//! else). Restore includes the full validation pass (it validates, then
//! applies: two passes).

mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::{Real, World, WorldConfig};
use std::hint::black_box;

/// Bytes of one particle record: generation u32, flags u8, group u8, then
/// x, v (3 reals each), inverse mass, radius, force, target (3 reals).
const fn particle_record(real: usize) -> usize {
    6 + 14 * real
}

/// Bytes of one body record: generation u32, flags u8, 33 reals of pose,
/// velocities, mass, forces and target, the shape tag u8 with 3 reals, the
/// material mask u8 with 3 reals, the sleep timer u32 and island u32.
const fn body_record(real: usize) -> usize {
    15 + 36 * real
}

fn bench_world<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    c: &mut Criterion,
    name: &str,
    w: &mut World<f32, P, C, K, S, B, J, BK>,
) {
    for _ in 0..60 {
        w.step().unwrap();
    }
    type Wt<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    > = World<f32, P, C, K, S, B, J, BK>;
    let mut buf = vec![0u8; Wt::<P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let fixed = Wt::<P, C, K, S, B, J, BK>::new(WorldConfig::default()).snapshot(&mut buf).unwrap();
    let n = w.snapshot(&mut buf).unwrap();
    let (particles, constraints) = (w.particle_count(), w.constraint_count());
    let (bodies, joints) = (w.body_count(), w.joint_count());
    let (pr, br) = (particle_record(f32::BYTES) * particles, body_record(f32::BYTES) * bodies);
    let per = |k: usize| if k == 0 { "-".to_string() } else { format!("{:.1}", n as f64 / k as f64) };
    println!(
        "snapshot {name}: {n} bytes = {fixed} fixed + {pr} particle records ({particles} x {}) + {br} body records \
         ({bodies} x {}) + {} for {constraints} constraints, {} colliders, {joints} joints; whole snapshot per \
         particle {}, per body {} (bound SNAPSHOT_MAX_BYTES = {})",
        particle_record(f32::BYTES),
        body_record(f32::BYTES),
        n - fixed - pr - br,
        w.colliders().count(),
        per(particles),
        per(bodies),
        Wt::<P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES
    );
    let mut g = c.benchmark_group("snapshot");
    g.throughput(Throughput::Bytes(n as u64));
    g.bench_function(name, |b| b.iter(|| black_box(w.snapshot(black_box(&mut buf)).unwrap())));
    g.finish();
    let bytes = buf[..n].to_vec();
    let mut g = c.benchmark_group("restore");
    g.throughput(Throughput::Bytes(n as u64));
    g.bench_function(name, |b| b.iter(|| w.restore(black_box(&bytes)).unwrap()));
    g.finish();
}

/// Benches a canonical scene's world (built by `scenes::visit`).
struct SceneBench<'a> {
    c: &'a mut Criterion,
    name: &'static str,
}

impl SceneVisitor<f32> for SceneBench<'_> {
    type Output = ();
    fn visit<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    >(
        self,
        w: &mut World<f32, P, C, K, S, B, J, BK>,
    ) {
        bench_world(self.c, self.name, w);
    }
}

fn snapshots(c: &mut Criterion) {
    bench_world(c, "chain", &mut *common::chain(8, 1));
    bench_world(c, "cloth", &mut *common::cloth(true, 4, 2, common::Order::Natural));
    for scene in [Scene::Cloth, Scene::CapsuleChain, Scene::ClothBar, Scene::Pyramid, Scene::ClothBox] {
        let name = match scene {
            Scene::Cloth => "cloth_scene",
            s => s.name(),
        };
        scenes::visit::<f32, _>(scene, SceneBench { c, name }).unwrap();
    }
}

criterion_group!(benches, snapshots);
criterion_main!(benches);
