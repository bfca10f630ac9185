//! Cost of the scalars: sqrt, mul, div, `length3` per scalar on 1024 values,
//! and one frame of the canonical chain in f32, Q16.16 and Q32.32.
//!
//! `cargo bench --bench scalar -- --warm-up-time 1 --measurement-time 2`
//! (add `--features micromath` for the `sqrt/f32_micromath` row; with the
//! feature, `sqrt/f32_real` and the f32 chain use it too).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smolpbd::scenes::build_chain;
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

criterion_group!(benches, scalars, chain_frame);
criterion_main!(benches);
