//! Snapshot and restore time, and snapshot size, for the bench chain and
//! cloth (`benches/common`) and the rigid scenes capsule_chain (bodies and
//! joints only) and cloth_bar (a cloth hanging from a hinged bar), each
//! stepped 60 frames first so that the state is in motion.
//!
//! `cargo bench --bench snapshot -- --warm-up-time 1 --measurement-time 3`
//!
//! Throughput is in snapshot bytes (criterion prints bytes/s). The sizes,
//! with bytes per particle, are printed before the measurements. Restore
//! includes the full validation pass (it validates, then applies: two passes).

mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::World;
use std::hint::black_box;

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
    let mut buf = vec![0u8; World::<f32, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).unwrap();
    let (particles, constraints) = (w.particle_count(), w.constraint_count());
    let (bodies, joints) = (w.body_count(), w.joint_count());
    let per = |k: usize| if k == 0 { "-".to_string() } else { format!("{:.1}", n as f64 / k as f64) };
    println!(
        "snapshot {name}: {n} bytes for {particles} particles, {constraints} constraints, {bodies} bodies, \
         {joints} joints = {} bytes/particle, {} bytes/body (bound SNAPSHOT_MAX_BYTES = {})",
        per(particles),
        per(bodies),
        World::<f32, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES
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
    for (scene, name) in [(Scene::CapsuleChain, "capsule_chain"), (Scene::ClothBar, "cloth_bar")] {
        scenes::visit::<f32, _>(scene, SceneBench { c, name }).unwrap();
    }
}

criterion_group!(benches, snapshots);
criterion_main!(benches);
