//! Rollback save states (`World::save_state` / `World::load_state`) against
//! the alternatives, for the canonical cloth scene (1024 particles, 6727
//! constraints) and the pyramid (55 boxes in contact), in f32 and Q16.16,
//! each stepped 60 frames first so that the state is in motion:
//! - `save_state` / `load_state`: the dynamic state only (load validates
//!   every value, then copies);
//! - `clone_into`: `World::clone_from` into an existing world, the other
//!   way to keep a rollback ring (a world-sized copy per frame, no checks);
//! - `snapshot` / `restore`: the validated full snapshot, for comparison.
//!
//! `nice -n 10 cargo bench --bench savestate -- --warm-up-time 1 --measurement-time 3`
//!
//! Throughput is in the bytes each one moves: the save state's, the
//! world's `size_of` for the clone, the snapshot's.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::{Real, World, Q16};
use std::hint::black_box;

struct Bench<'a> {
    c: &'a mut Criterion,
    name: String,
}

impl<R: Real> SceneVisitor<R> for Bench<'_> {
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
        w: &mut World<R, P, C, K, S, B, J, BK>,
    ) {
        let (c, name) = (self.c, self.name);
        for _ in 0..60 {
            w.step().unwrap();
        }
        let mut buf = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SAVE_STATE_MAX_BYTES];
        let n = w.save_state(&mut buf).unwrap();
        buf.truncate(n);
        let mut snap = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
        let m = w.snapshot(&mut snap).unwrap();
        snap.truncate(m);
        let size = core::mem::size_of::<World<R, P, C, K, S, B, J, BK>>();
        println!("{name}: save state {n} bytes, snapshot {m} bytes, world (clone) {size} bytes");
        let mut g = c.benchmark_group("save_state");
        g.throughput(Throughput::Bytes(n as u64));
        g.bench_function(&name, |b| b.iter(|| black_box(w.save_state(black_box(&mut buf[..])).unwrap())));
        g.finish();
        let mut g = c.benchmark_group("load_state");
        g.throughput(Throughput::Bytes(n as u64));
        g.bench_function(&name, |b| b.iter(|| w.load_state(black_box(&buf[..])).unwrap()));
        g.finish();
        // The clone target is a world already in the ring (heap), as a
        // rollback ring of clones would hold it.
        let mut ring: Box<World<R, P, C, K, S, B, J, BK>> = Box::new(w.clone());
        let mut g = c.benchmark_group("clone_into");
        g.throughput(Throughput::Bytes(size as u64));
        g.bench_function(&name, |b| b.iter(|| (*ring).clone_from(black_box(&*w))));
        g.finish();
        let mut g = c.benchmark_group("snapshot_full");
        g.throughput(Throughput::Bytes(m as u64));
        g.bench_function(&name, |b| b.iter(|| black_box(w.snapshot(black_box(&mut snap[..])).unwrap())));
        g.finish();
        let mut g = c.benchmark_group("restore_full");
        g.throughput(Throughput::Bytes(m as u64));
        g.bench_function(&name, |b| b.iter(|| w.restore(black_box(&snap[..])).unwrap()));
        g.finish();
    }
}

fn run<R: Real>(c: &mut Criterion, suffix: &str) {
    for scene in [Scene::Cloth, Scene::Pyramid] {
        let name = format!("{}_{suffix}", scene.name());
        scenes::visit::<R, _>(scene, Bench { c: &mut *c, name }).unwrap();
    }
}

fn savestates(c: &mut Criterion) {
    run::<f32>(c, "f32");
    run::<Q16>(c, "q16");
}

criterion_group!(benches, savestates);
criterion_main!(benches);
