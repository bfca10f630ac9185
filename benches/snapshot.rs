//! Snapshot and restore time, and snapshot size, for the bench chain and
//! cloth (`benches/common`), each stepped 60 frames first so that the state
//! is in motion.
//!
//! `cargo bench --bench snapshot -- --warm-up-time 1 --measurement-time 3`
//!
//! Throughput is in snapshot bytes (criterion prints bytes/s). The sizes,
//! with bytes per particle, are printed before the measurements. Restore
//! includes the full validation pass (it validates, then applies: two passes).

mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smolpbd::World;
use std::hint::black_box;

fn bench_world<const P: usize, const C: usize, const K: usize, const S: usize>(
    c: &mut Criterion,
    name: &str,
    w: &mut World<f32, P, C, K, S>,
) {
    for _ in 0..60 {
        w.step().unwrap();
    }
    let mut buf = vec![0u8; World::<f32, P, C, K, S>::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut buf).unwrap();
    let (particles, constraints) = (w.particle_count(), w.constraint_count());
    println!(
        "snapshot {name}: {n} bytes for {particles} particles and {constraints} constraints = {:.1} bytes/particle \
         (bound SNAPSHOT_MAX_BYTES = {})",
        n as f64 / particles as f64,
        World::<f32, P, C, K, S>::SNAPSHOT_MAX_BYTES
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

fn snapshots(c: &mut Criterion) {
    bench_world(c, "chain", &mut *common::chain(8, 1));
    bench_world(c, "cloth", &mut *common::cloth(true, 4, 2, common::Order::Natural));
}

criterion_group!(benches, snapshots);
criterion_main!(benches);
