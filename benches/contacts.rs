//! Rigid contacts (issue 4): time per frame of every contact scene, the
//! large pyramid as the headline with ns per contact-iteration, and the
//! body broadphase cost from 10² to 10⁴ bodies (f32).
//!
//! `cargo bench --bench contacts -- --warm-up-time 1 --measurement-time 3`
//!
//! * `contact_frame/*`: one frame of each scene from a fixed state: the
//!   scene is run (untimed) to a representative frame — the standing stack
//!   and pyramids at frame 60 (settled), the bin at 120 (the pile forming),
//!   the dominoes at 120 (mid-cascade), the cloth on the box at 140 (during
//!   the push) — and every sample steps a clone of that world once
//!   (`iter_batched`, the clone untimed). Throughput is in
//!   contact-iterations of that frame (`StepStats::contacts_found`, the
//!   body contacts found once per frame, × substeps × iterations: each is
//!   evaluated in every pass of every substep): ns per contact-iteration is
//!   `1e9 / (elem/s)` and includes every stage of the step (integration,
//!   broadphase, narrow phase, solve, velocity pass); time per frame is
//!   criterion's time.
//! * `body_broadphase/step/N`: N spheres (radius 5 cm) on a jittered cubic
//!   lattice 10.5 cm apart, zero gravity, 1 substep × 1 iteration, so
//!   `step()` is the body broadphase, the sphere–sphere narrow phase of the
//!   few pairs within the speculative margin, one projection pass and the
//!   velocity pass. Throughput in bodies: a linear cost is a flat `elem/s`.
//!
//! `--profile pyramid_large <frames>` (used by `scripts/callgrind.sh` with
//! `BENCH=contacts`) runs 10 warm-up frames of the large pyramid and then
//! `frames` frames inside `profiled_frames` and prints its contact-iterations
//! per frame; `--min-time pyramid_large <frames>` prints the fastest frame.

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput};
use smolpbd::scenes::{rigid_bin, rigid_cloth_box, rigid_dominoes, rigid_pyramid, rigid_pyramid_large, rigid_stack};
use smolpbd::{BodyDesc, Vec3, World, WorldConfig};
use std::hint::black_box;
use std::time::Duration;

/// Steps `w` to `frame` with the scene's per-frame input.
fn advance<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<f32, P, C, K, S, B, J, BK>,
    frame: u32,
    input: impl Fn(&mut World<f32, P, C, K, S, B, J, BK>, u32),
) {
    for f in 1..=frame {
        input(w, f);
        w.step().unwrap();
    }
}

/// Benches one frame of `w` (frame `frame + 1`, with `input`) from its
/// current state, printing its contacts.
#[allow(clippy::too_many_arguments)]
fn bench_frame<
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    w: Box<World<f32, P, C, K, S, B, J, BK>>,
    frame: u32,
    input: impl Fn(&mut World<f32, P, C, K, S, B, J, BK>, u32) + Copy,
) {
    let mut probe = w.clone();
    input(&mut probe, frame + 1);
    let s = probe.step().unwrap();
    assert_eq!(s.contacts_dropped, 0, "{name}: the contact capacity must not cap the work");
    let ci = u64::from(s.contacts_found) * u64::from(w.config().substeps * w.config().iterations);
    println!(
        "{name}: {} bodies, {} contacts per frame (found once), {ci} contact-iterations",
        w.body_count(),
        s.contacts_found
    );
    g.throughput(Throughput::Elements(ci.max(1)));
    g.bench_function(name, |b| {
        b.iter_batched(
            || w.clone(),
            |mut w| {
                input(&mut w, frame + 1);
                black_box(w.step().unwrap());
                w
            },
            BatchSize::LargeInput,
        )
    });
}

fn none<W>(_: &mut W, _: u32) {}

macro_rules! scene {
    ($m:ident, $ty:ident, $frame:expr, $input:expr) => {{
        let mut w = Box::new($m::$ty::<f32>::new($m::config()));
        $m::populate(&mut w).unwrap();
        advance(&mut w, $frame, $input);
        w
    }};
}

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("contact_frame");
    g.sample_size(10);
    let w = scene!(rigid_pyramid_large, PyramidLargeWorld, 60, none);
    bench_frame(&mut g, "pyramid_large", w, 60, none);
    let w = scene!(rigid_stack, StackWorld, 60, none);
    bench_frame(&mut g, "stack", w, 60, none);
    let w = scene!(rigid_pyramid, PyramidWorld, 60, none);
    bench_frame(&mut g, "pyramid", w, 60, none);
    let w = scene!(rigid_bin, BinWorld, 120, none);
    bench_frame(&mut g, "bin", w, 120, none);
    let w = scene!(rigid_dominoes, DominoesWorld, 120, none);
    bench_frame(&mut g, "dominoes", w, 120, none);
    let push = |w: &mut rigid_cloth_box::ClothBoxWorld<f32>, f| rigid_cloth_box::before_step(w, f).unwrap();
    let w = scene!(rigid_cloth_box, ClothBoxWorld, 140, push);
    bench_frame(&mut g, "cloth_box", w, 140, push);
    g.finish();
}

/// `n` spheres (n ≤ B) on a jittered lattice, zero gravity, 1 substep.
fn spheres<const B: usize, const BK: usize>(n: usize) -> Box<World<f32, 1, 1, 1, 1, B, 0, BK>> {
    let config = WorldConfig { gravity: Vec3::ZERO, substeps: 1, iterations: 1, ..WorldConfig::default() };
    let mut w = Box::new(World::new(config));
    let side = (n as f64).cbrt().ceil() as usize;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut jitter = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.01
    };
    'fill: for i in 0..side {
        for j in 0..side {
            for k in 0..side {
                if w.body_count() == n {
                    break 'fill;
                }
                let x =
                    Vec3::new(i as f32 * 0.105 + jitter(), j as f32 * 0.105 + jitter(), k as f32 * 0.105 + jitter());
                w.add_body(BodyDesc::sphere(x, 0.05, 1000.0).unwrap()).unwrap();
            }
        }
    }
    w
}

fn bench_bodies<const B: usize, const BK: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
) {
    let mut w = spheres::<B, BK>(B);
    let s = w.step().unwrap();
    assert_eq!(s.contacts_dropped, 0, "the contact capacity must not cap the work");
    println!("body_broadphase/{B}: {} contacts per step", s.contacts_found);
    g.throughput(Throughput::Elements(B as u64));
    g.bench_function(BenchmarkId::new("step", B), |b| b.iter(|| black_box(w.step().unwrap())));
}

fn broadphase(c: &mut Criterion) {
    let mut g = c.benchmark_group("body_broadphase");
    g.sample_size(20);
    bench_bodies::<100, 800>(&mut g);
    bench_bodies::<1_000, 8_000>(&mut g);
    bench_bodies::<10_000, 80_000>(&mut g);
    g.finish();
}

#[inline(never)]
fn profiled_frames<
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
) -> u32 {
    let mut contacts = 0;
    for _ in 0..frames {
        let passes = w.config().substeps * w.config().iterations;
        contacts += black_box(w.step().unwrap()).contacts_found * passes;
    }
    contacts
}

fn profile(world: &str, frames: u32, min_time: bool) {
    assert_eq!(world, "pyramid_large", "--profile: the only world is pyramid_large");
    let mut w = scene!(rigid_pyramid_large, PyramidLargeWorld, 10, none);
    let frames = frames.max(1);
    if min_time {
        let (mut best, mut ci) = (f64::MAX, 0);
        for _ in 0..frames {
            let t = std::time::Instant::now();
            ci = profiled_frames(&mut *w, 1);
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("{world}: min {:.1} µs/frame, {:.2} ns/contact-iteration", best * 1e6, best * 1e9 / f64::from(ci));
    } else {
        let ci = profiled_frames(&mut *w, frames) / frames;
        println!("{world}: {ci} contact-iterations per frame");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            if let Some(i) = args.iter().position(|a| a == "--profile" || a == "--min-time") {
                let world = args.get(i + 1).map_or("pyramid_large", String::as_str);
                let frames = args.get(i + 2).and_then(|s| s.parse().ok()).unwrap_or(20);
                profile(world, frames, args[i] == "--min-time");
                return;
            }
            let mut c = Criterion::default()
                .warm_up_time(Duration::from_secs(1))
                .measurement_time(Duration::from_secs(3))
                .configure_from_args();
            frames(&mut c);
            broadphase(&mut c);
            c.final_summary();
        })
        .unwrap()
        .join()
        .unwrap();
}
