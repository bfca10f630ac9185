//! Cost of the scalars: sqrt, mul, div, `length3` per scalar on 1024 values,
//! one frame of the canonical chain in f32, Q16.16 and Q32.32, and every
//! canonical scene in every scalar.
//!
//! `cargo bench --bench scalar -- --warm-up-time 1 --measurement-time 2`
//! (add `--features micromath` for the `sqrt/f32_micromath` row; with the
//! feature, `sqrt/f32_real` and the f32 chain use it too). One scalar's
//! scenes: `... -- 'scene_frame/.*/q16' --warm-up-time 1 --measurement-time 2`.
//!
//! * `scene_frame/<scene>/<scalar>`: the first [`bench_frames`] frames of
//!   the canonical run (`scenes::run_view`: build, 60 frames, 3 for
//!   pyramid_large, the final hash) per iteration, flat sampling, 10 samples
//!   (criterion's minimum); throughput is in frames, so criterion's time per
//!   element is the mean time per frame over those frames. They are the frames
//!   `FRAMES=60 scripts/callgrind-scenes.sh` counts (`FRAMES=3` for
//!   pyramid_large), so time and instructions compare; the build is inside the
//!   timing, at most 2.5 % of it (cloth_box; `--profile-build` below). Whole
//!   canonical runs would take ~15 min per pass here (10 iterations of up to
//!   ~30 s each for pyramid_large in Q32); the harness's `check` times those.
//! * `--profile <scene> <scalar> [frames]` runs that canonical run (or its
//!   first `frames` frames) once inside
//!   `profiled_run` and `--profile-build <scene> <scalar>` only builds the
//!   world inside `profiled_build`, for callgrind's `--toggle-collect`
//!   (`scripts/callgrind-scenes.sh` prints instructions per frame from them).

use criterion::{criterion_group, Criterion, SamplingMode, Throughput};
use smolpbd::scenes::{self, build_chain, Scene, SceneVisitor};
use smolpbd::{Real, Q16, Q32};
use std::hint::black_box;

const N: usize = 1024;

/// N positive inputs spread over [0.01, 100) (set-up through f64).
fn inputs<R: Real>() -> Vec<R> {
    (0..N).map(|i| R::from_f64(0.01 + 100.0 * i as f64 / N as f64)).collect()
}

fn ops<R: Real>(c: &mut Criterion, name: &str) {
    let xs = inputs::<R>();
    let mut g = c.benchmark_group(format!("ops/{name}"));
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("sqrt", |b| b.iter(|| xs.iter().fold(R::ZERO, |a, &x| a + black_box(x).sqrt())));
    g.bench_function("mul", |b| b.iter(|| xs.iter().fold(R::ONE, |a, &x| (a * black_box(x)).min(R::TWO))));
    g.bench_function("div", |b| b.iter(|| xs.iter().fold(R::ONE, |a, &x| (a / black_box(x)).max(R::HALF))));
    g.bench_function("length3", |b| {
        b.iter(|| xs.windows(3).fold(R::ZERO, |a, w| a + R::length3(black_box(w[0]), w[1], w[2])))
    });
    g.finish();
}

fn sqrt_f32(c: &mut Criterion) {
    let xs = inputs::<f32>();
    let mut g = c.benchmark_group("sqrt");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("f32_libm", |b| b.iter(|| xs.iter().fold(0.0f32, |a, &x| a + libm::sqrtf(black_box(x)))));
    #[cfg(feature = "micromath")]
    g.bench_function("f32_micromath", |b| {
        b.iter(|| xs.iter().fold(0.0f32, |a, &x| a + smolpbd::real::sqrt_micromath(black_box(x))))
    });
    g.finish();
}

fn scalars(c: &mut Criterion) {
    sqrt_f32(c);
    ops::<f32>(c, "f32");
    ops::<Q16>(c, "q16");
    ops::<Q32>(c, "q32");
}

fn chain_frame(c: &mut Criterion) {
    let mut g = c.benchmark_group("chain_frame");
    let mut a = Box::new(build_chain::<f32>().unwrap());
    g.bench_function("f32", |b| b.iter(|| black_box(a.step().unwrap())));
    let mut q = Box::new(build_chain::<Q16>().unwrap());
    g.bench_function("q16", |b| b.iter(|| black_box(q.step().unwrap())));
    let mut q = Box::new(build_chain::<Q32>().unwrap());
    g.bench_function("q32", |b| b.iter(|| black_box(q.step().unwrap())));
    g.finish();
}

/// One canonical run of `scene` (its first `frames` frames), the final hash.
fn canonical_run<R: Real>(scene: Scene, frames: u32) -> u64 {
    scenes::run_view::<R>(scene, frames, &mut |_, _| {}).unwrap()
}

/// Frames per `scene_frame` iteration: the canonical run's first 60 (3 of
/// pyramid_large, ~0.3 G instructions each in f32), the window the callgrind
/// table counts.
fn bench_frames(scene: Scene) -> u32 {
    let frames = if scene == Scene::PyramidLarge { 3 } else { 60 };
    scene.frames().min(frames)
}

fn scene_frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("scene_frame");
    g.sample_size(10).sampling_mode(SamplingMode::Flat);
    for &scene in Scene::ALL {
        let frames = bench_frames(scene);
        g.throughput(Throughput::Elements(u64::from(frames)));
        g.bench_function(format!("{}/f32", scene.name()), |b| {
            b.iter(|| canonical_run::<f32>(black_box(scene), frames))
        });
        g.bench_function(format!("{}/q16", scene.name()), |b| {
            b.iter(|| canonical_run::<Q16>(black_box(scene), frames))
        });
        g.bench_function(format!("{}/q32", scene.name()), |b| {
            b.iter(|| canonical_run::<Q32>(black_box(scene), frames))
        });
    }
    g.finish();
}

/// The canonical run; the only function callgrind collects in
/// (`--toggle-collect=*profiled_run*`).
#[inline(never)]
fn profiled_run<R: Real>(scene: Scene, frames: u32) -> u64 {
    canonical_run::<R>(scene, frames)
}

/// A visitor that only looks at the built world.
struct Built;
impl<R: Real> SceneVisitor<R> for Built {
    type Output = u64;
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
        world: &mut smolpbd::World<R, P, C, K, S, B, J, BK>,
    ) -> u64 {
        world.state_hash()
    }
}

/// Building the scene's world (and one state hash, as the run ends with);
/// subtracted from [`profiled_run`] by the callgrind script.
#[inline(never)]
fn profiled_build<R: Real>(scene: Scene) -> u64 {
    scenes::visit::<R, _>(scene, Built).unwrap()
}

fn profile(scene: &str, scalar: &str, frames: Option<u32>, build_only: bool) {
    let scene = *Scene::ALL.iter().find(|s| s.name() == scene).unwrap_or_else(|| panic!("unknown scene {scene}"));
    let frames = frames.unwrap_or(scene.frames()).min(scene.frames());
    let h = match (scalar, build_only) {
        ("f32", false) => profiled_run::<f32>(scene, frames),
        ("q16", false) => profiled_run::<Q16>(scene, frames),
        ("q32", false) => profiled_run::<Q32>(scene, frames),
        ("f32", true) => profiled_build::<f32>(scene),
        ("q16", true) => profiled_build::<Q16>(scene),
        ("q32", true) => profiled_build::<Q32>(scene),
        _ => panic!("unknown scalar {scalar} (f32, q16, q32)"),
    };
    println!("{} {scalar}: {frames} frames, hash {h:#018x}", scene.name());
}

criterion_group!(benches, scalars, chain_frame, scene_frames);

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--profile" || a == "--profile-build") {
        let usage = "--profile|--profile-build <scene> <f32|q16|q32> [frames]";
        let scene = args.get(i + 1).expect(usage);
        let scalar = args.get(i + 2).expect(usage);
        let frames = args.get(i + 3).map(|f| f.parse().expect(usage));
        profile(scene, scalar, frames, args[i] == "--profile-build");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
