//! Rigid bodies: cost per joint-iteration of the capsule chain and time per
//! frame of every rigid scene (`smolpbd::scenes::rigid_*` builders, f32).
//!
//! `cargo bench --bench rigid -- --warm-up-time 1 --measurement-time 3`
//!
//! * `rigid_frame/capsule_chain` steps one chain world repeatedly (the
//!   state carries over; the chain has no contacts, so the cost per frame
//!   does not depend on the state). Throughput is in joint-iterations
//!   (joints × substeps × iterations): ns per joint-iteration is
//!   `1e9 / (elem/s)`, including the per-body stages (integration, velocity
//!   update, joint velocity pass).
//! * `rigid_run/*` is a full run of each scene from its start (the world is
//!   built in the untimed setup): every frame of `FRAMES`, so the contact
//!   scenes' changing contact count is averaged as in use. Throughput is in
//!   frames: time per frame is `1 / (elem/s)`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use smolpbd::scenes::{rigid_capsule_chain, rigid_cloth_bar, rigid_door, rigid_drop, rigid_spin};
use std::hint::black_box;

fn chain_world() -> Box<rigid_capsule_chain::CapsuleChainWorld<f32>> {
    let mut w = Box::new(rigid_capsule_chain::CapsuleChainWorld::<f32>::new(rigid_capsule_chain::config()));
    rigid_capsule_chain::populate(&mut w).unwrap();
    w
}

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("rigid_frame");
    let mut w = chain_world();
    let cfg = rigid_capsule_chain::config::<f32>();
    let joint_iterations = rigid_capsule_chain::LINKS as u64 * u64::from(cfg.substeps * cfg.iterations);
    g.throughput(Throughput::Elements(joint_iterations));
    g.bench_function("capsule_chain", |b| b.iter(|| black_box(w.step().unwrap())));
    g.finish();
}

/// Benches a full run: `build` (untimed) then `frames` steps.
fn run<W, B: Fn() -> Box<W>, S: Fn(&mut W)>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    frames: u32,
    build: B,
    step: S,
) {
    g.throughput(Throughput::Elements(u64::from(frames)));
    g.bench_function(name, |b| {
        b.iter_batched(
            &build,
            |mut w| {
                for _ in 0..frames {
                    step(&mut w);
                }
                w
            },
            BatchSize::LargeInput,
        )
    });
}

fn scene_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("rigid_run");
    g.sample_size(10);
    run(
        &mut g,
        "spin",
        rigid_spin::FRAMES,
        || {
            let mut w = Box::new(rigid_spin::SpinWorld::<f32>::new(rigid_spin::config()));
            rigid_spin::populate(&mut w).unwrap();
            w
        },
        |w| {
            black_box(w.step().unwrap());
        },
    );
    run(&mut g, "capsule_chain", rigid_capsule_chain::FRAMES, chain_world, |w| {
        black_box(w.step().unwrap());
    });
    run(
        &mut g,
        "door",
        rigid_door::FRAMES,
        || {
            let mut w = Box::new(rigid_door::DoorWorld::<f32>::new(rigid_door::config()));
            rigid_door::populate(&mut w).unwrap();
            w
        },
        |w| {
            black_box(w.step().unwrap());
        },
    );
    run(
        &mut g,
        "drop",
        rigid_drop::FRAMES,
        || {
            let mut w = Box::new(rigid_drop::DropWorld::<f32>::new(rigid_drop::config()));
            rigid_drop::populate(&mut w).unwrap();
            w
        },
        |w| {
            black_box(w.step().unwrap());
        },
    );
    run(
        &mut g,
        "cloth_bar",
        rigid_cloth_bar::FRAMES,
        || {
            let mut w = Box::new(rigid_cloth_bar::ClothBarWorld::<f32>::new(rigid_cloth_bar::config()));
            rigid_cloth_bar::populate(&mut w).unwrap();
            w
        },
        |w| {
            black_box(w.step().unwrap());
        },
    );
    g.finish();
}

criterion_group!(benches, frames, scene_runs);
criterion_main!(benches);
