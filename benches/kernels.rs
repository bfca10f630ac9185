//! The constraint kernel in isolation: ns per constraint-iteration.
//!
//! `cargo bench --bench kernels -- --warm-up-time 1 --measurement-time 3`
//!
//! * `distance/*` steps a world with one substep and 64 iterations, so the
//!   per-particle stages are amortised and the time is (almost) all
//!   `World::project_constraints`. Throughput is in constraint-iterations:
//!   ns per constraint-iteration = `1e9 / (elem/s)`.
//! * `reference/cloth` is the same Gauss-Seidel distance pass written
//!   directly on flat arrays (u32 indices, rest length, `[f32; 3]`
//!   positions), with no validation, no stats and no generic scalar: what the
//!   hardware can do, the floor the solver is compared against.
//!
//! Instruction counts (independent of machine load): `scripts/callgrind.sh`,
//! which runs this binary with `--profile <world> <frames>`.

mod common;

use common::Order;
use criterion::{criterion_group, Criterion, Throughput};
use std::hint::black_box;

/// Iterations per frame of the kernel worlds.
const KERNEL_ITERATIONS: u32 = 64;

fn distance(c: &mut Criterion) {
    let mut g = c.benchmark_group("distance");
    let mut chain = common::chain(1, KERNEL_ITERATIONS);
    g.throughput(Throughput::Elements(common::constraint_iterations(&*chain)));
    g.bench_function("chain", |b| b.iter(|| black_box(chain.step().unwrap())));
    for (name, order) in [("cloth", Order::Natural), ("cloth_coloured", Order::Coloured)] {
        let mut cloth = common::cloth(false, 1, KERNEL_ITERATIONS, order);
        g.throughput(Throughput::Elements(common::constraint_iterations(&*cloth)));
        g.bench_function(name, |b| b.iter(|| black_box(cloth.step().unwrap())));
    }
    g.finish();
}

/// The cloth's distance constraints as plain arrays.
struct Flat {
    p: Vec<[f32; 3]>,
    w: Vec<f32>,
    c: Vec<(u32, u32, f32)>,
}

impl Flat {
    fn from_cloth(order: Order) -> Self {
        let world = common::cloth(false, 1, 1, order);
        let p: Vec<[f32; 3]> = world.particles().map(|(_, x, _)| [x.x, x.y, x.z]).collect();
        let w = world.particles().map(|(h, _, _)| world.inv_mass(h).unwrap()).collect();
        let c = world
            .constraints()
            .map(|(_, c)| {
                let (idx, _) = c.particle_indices();
                let (a, b) = (p[idx[0] as usize], p[idx[1] as usize]);
                let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
                (idx[0], idx[1], (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
            })
            .collect();
        Self { p, w, c }
    }
    /// One Gauss-Seidel pass, stretched by 1 % first so there is work to do.
    fn pass(&mut self) {
        for &(a, b, rest) in &self.c {
            let (a, b) = (a as usize, b as usize);
            let (wa, wb) = (self.w[a], self.w[b]);
            let (pa, pb) = (self.p[a], self.p[b]);
            let d = [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]];
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let wsum = wa + wb;
            if wsum == 0.0 || len <= 1e-6 {
                continue;
            }
            let s = (len - rest * 0.99) / (wsum * len);
            for (k, dk) in d.into_iter().enumerate() {
                self.p[a][k] -= dk * (s * wa);
                self.p[b][k] += dk * (s * wb);
            }
        }
    }
}

fn reference(c: &mut Criterion) {
    let mut g = c.benchmark_group("reference");
    for (name, order) in [("cloth", Order::Natural), ("cloth_coloured", Order::Coloured)] {
        let mut flat = Flat::from_cloth(order);
        g.throughput(Throughput::Elements(flat.c.len() as u64));
        g.bench_function(name, |b| {
            b.iter(|| {
                flat.pass();
                black_box(&flat.p);
            })
        });
    }
    g.finish();
}

/// Steps `frames` frames; the only function callgrind collects in
/// (`--toggle-collect`), so building and warming up are not counted.
#[inline(never)]
fn profiled_frames<const P: usize, const C: usize, const K: usize, const S: usize>(
    w: &mut smolpbd::World<f32, P, C, K, S>,
    frames: u32,
) {
    for _ in 0..frames {
        black_box(w.step().unwrap());
    }
}

/// `--profile <world> <frames>`: 10 warm-up frames, then `frames` frames
/// inside `profiled_frames`; prints the projections per frame.
///
/// `--min-time <world> <frames>` instead times every one of those frames and
/// prints the fastest: on a shared, loaded machine the minimum is the figure
/// least disturbed by other processes (criterion's mean is not).
fn profile(world: &str, frames: u32, min_time: bool) {
    macro_rules! go {
        ($w:expr) => {{
            let mut w = $w;
            for _ in 0..10 {
                w.step().unwrap();
            }
            let ci = common::constraint_iterations(&*w);
            if min_time {
                let mut best = f64::MAX;
                for _ in 0..frames {
                    let t = std::time::Instant::now();
                    profiled_frames(&mut *w, 1);
                    best = best.min(t.elapsed().as_secs_f64());
                }
                println!(
                    "{world}: min {:.1} µs/frame, {:.2} ns/constraint-iteration",
                    best * 1e6,
                    best * 1e9 / ci as f64
                );
            } else {
                profiled_frames(&mut *w, frames);
                println!("{world}: {ci} constraint-iterations per frame");
            }
        }};
    }
    match world {
        "chain" => go!(common::chain(8, 1)),
        "cloth" => go!(common::cloth(true, 4, 2, Order::Natural)),
        "cloth_coloured" => go!(common::cloth(true, 4, 2, Order::Coloured)),
        "cloth_distance_only" => go!(common::cloth(false, 4, 2, Order::Natural)),
        "kernel_chain" => go!(common::chain(1, KERNEL_ITERATIONS)),
        "kernel_cloth" => go!(common::cloth(false, 1, KERNEL_ITERATIONS, Order::Natural)),
        "kernel_cloth_coloured" => go!(common::cloth(false, 1, KERNEL_ITERATIONS, Order::Coloured)),
        "reference" | "reference_coloured" => {
            let order = if world == "reference" { Order::Natural } else { Order::Coloured };
            let mut flat = Flat::from_cloth(order);
            let mut best = f64::MAX;
            for _ in 0..frames {
                let t = std::time::Instant::now();
                flat.pass();
                black_box(&flat.p);
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("{world}: min {:.2} ns/constraint-iteration", best * 1e9 / flat.c.len() as f64);
        }
        _ => panic!("unknown world {world}"),
    }
}

criterion_group!(benches, distance, reference);

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--profile" || a == "--min-time") {
        let usage = "--profile|--min-time <world> <frames>";
        let world = args.get(i + 1).expect(usage);
        let frames = args.get(i + 2).and_then(|f| f.parse().ok()).expect(usage);
        profile(world, frames, args[i] == "--min-time");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
