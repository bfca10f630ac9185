//! Time per frame of the bench worlds and of every canonical scene.
//!
//! `cargo bench --bench scenes -- --warm-up-time 1 --measurement-time 3`
//!
//! * `frame/*` steps one world repeatedly (state carries over between
//!   iterations; none of these worlds has contacts, so the cost per frame
//!   does not depend on the state). Throughput is in constraint-iterations
//!   (constraints × substeps × iterations), so criterion's `elem/s` gives
//!   ns per constraint-iteration as `1e9 / (elem/s)`; that figure includes
//!   the per-particle stages (forces, prediction, velocity update).
//! * `scene_run/*` is a full canonical run (`scenes::run`: build, every
//!   frame, a state hash after every frame); throughput is in frames.

mod common;

use common::Order;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use smolpbd::scenes::{self, Scene};
use std::hint::black_box;

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame");
    let mut chain = common::chain(8, 1);
    g.throughput(Throughput::Elements(common::constraint_iterations(&*chain)));
    g.bench_function("chain", |b| b.iter(|| black_box(chain.step().unwrap())));
    for (name, bending, order) in [
        ("cloth", true, Order::Natural),
        ("cloth_coloured", true, Order::Coloured),
        ("cloth_distance_only", false, Order::Natural),
    ] {
        let mut cloth = common::cloth(bending, 4, 2, order);
        g.throughput(Throughput::Elements(common::constraint_iterations(&*cloth)));
        g.bench_function(name, |b| b.iter(|| black_box(cloth.step().unwrap())));
    }
    g.finish();
}

fn scene_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("scene_run");
    g.sample_size(10);
    for &scene in Scene::ALL {
        g.throughput(Throughput::Elements(u64::from(scene.frames())));
        g.bench_function(scene.name(), |b| {
            b.iter_batched(
                || (),
                |()| scenes::run::<f32>(scene, scene.frames(), &mut |_, _| {}).unwrap(),
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, frames, scene_runs);
criterion_main!(benches);
