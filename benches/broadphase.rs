//! Cost of the particle collision pass against the particle count.
//!
//! `cargo bench --bench broadphase -- --warm-up-time 1 --measurement-time 3`
//!
//! Each world is a jittered cubic lattice of particles (radius 5 cm, spacing
//! 10.5 cm, so every particle has a few speculative pair contacts within the
//! margin, and some overlap) at constant density, zero gravity, 1 substep
//! and 1 iteration: one `step()` is then the broadphase (counting sort
//! into the hashed grid, 27-cell queries), contact generation, one
//! projection pass and the velocity pass, plus the per-particle stages.
//! Throughput is in particles, so a linear cost shows as a flat `elem/s`
//! from 10² to 10⁴ particles. The worlds are boxed (the 10⁴ world is ~4.7 MB)
//! and built on a thread with a large stack, since `World::new` builds the
//! value before it is moved into the box.

use criterion::{BenchmarkId, Criterion, Throughput};
use smolpbd::{ParticleDesc, Vec3, World, WorldConfig};
use std::hint::black_box;
use std::time::Duration;

/// Builds `n` particles (n must fit in P) in a jittered lattice.
fn world<const P: usize, const K: usize>(n: usize) -> Box<World<f32, P, 1, K, 1>> {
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
                if w.particle_count() == n {
                    break 'fill;
                }
                let x =
                    Vec3::new(i as f32 * 0.105 + jitter(), j as f32 * 0.105 + jitter(), k as f32 * 0.105 + jitter());
                w.add_particle(ParticleDesc::new(x).with_radius(0.05)).unwrap();
            }
        }
    }
    w
}

fn bench_n<const P: usize, const K: usize>(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    let mut w = world::<P, K>(P);
    let s = w.step().unwrap();
    assert_eq!(s.contacts_dropped, 0, "the contact capacity must not cap the work");
    g.throughput(Throughput::Elements(P as u64));
    g.bench_function(BenchmarkId::new("step", P), |b| b.iter(|| black_box(w.step().unwrap())));
}

fn main() {
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(|| {
            let mut c = Criterion::default()
                .warm_up_time(Duration::from_secs(1))
                .measurement_time(Duration::from_secs(3))
                .sample_size(20)
                .configure_from_args();
            let mut g = c.benchmark_group("particle_collisions");
            bench_n::<100, 1_600>(&mut g);
            bench_n::<1_000, 16_000>(&mut g);
            bench_n::<10_000, 160_000>(&mut g);
            g.finish();
            c.final_summary();
        })
        .unwrap()
        .join()
        .unwrap();
}
