//! The 64×64 cloth hanging from two corners (`smolpbd::scenes::cloth_hanging`),
//! with and without long-range attachments (`World::add_tethers`): first the
//! stretch figures of a 10 s hang (worst structural edge over the last second
//! and over the whole run, RMS over the last second), then the cost of a
//! frame once it hangs (criterion), f32.
//!
//! `cargo bench --bench tethers -- --warm-up-time 1 --measurement-time 3`

use criterion::Criterion;
use smolpbd::scenes::cloth_hanging::{self, HangingWorld, N};
use smolpbd::{TetherLength, WorldConfig};
use std::hint::black_box;
use std::time::Duration;

fn world(config: WorldConfig<f32>, tethers: Option<TetherLength>) -> Box<HangingWorld<f32>> {
    // Built on the stack of `main`'s thread (256 MiB), then boxed.
    let mut w = Box::new(HangingWorld::zeroed());
    w.set_config(config).unwrap();
    cloth_hanging::populate(&mut *w, N, tethers).unwrap();
    w
}

/// The worst relative stretch of the structural edges now.
fn stretch(w: &HangingWorld<f32>) -> (f64, f64) {
    let (mut worst, mut sum, mut n) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in cloth_hanging::structural_edges(N) {
        let d = w.position_at(a as u32).unwrap() - w.position_at(b as u32).unwrap();
        let e = f64::from(d.length()) / 0.05 - 1.0;
        worst = worst.max(e);
        sum += e * e;
        n += 1.0;
    }
    (worst, sum / n)
}

fn main() {
    std::thread::Builder::new().stack_size(256 << 20).spawn(run).unwrap().join().unwrap();
}

fn run() {
    let four_by_two = WorldConfig::default();
    let cases: [(&str, WorldConfig<f32>, Option<TetherLength>); 6] = [
        ("default (4 x 2), no tethers", four_by_two, None),
        ("default (4 x 2), straight tethers", four_by_two, Some(TetherLength::Straight)),
        ("default (4 x 2), geodesic tethers", four_by_two, Some(TetherLength::Geodesic)),
        ("scene (8 x 1, 1 % damping), no tethers", cloth_hanging::config(), None),
        ("scene (8 x 1, 1 % damping), straight tethers", cloth_hanging::config(), Some(TetherLength::Straight)),
        ("scene (8 x 1, 1 % damping), geodesic tethers", cloth_hanging::config(), Some(TetherLength::Geodesic)),
    ];
    println!("64x64 cloth hanging 10 s from two corners: worst structural edge stretch");
    for (label, config, tethers) in cases {
        let mut w = world(config, tethers);
        let (mut all, mut last, mut sq, mut n) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for f in 1..=600 {
            w.step().unwrap();
            let (e, e2) = stretch(&w);
            all = all.max(e);
            if f > 540 {
                last = last.max(e);
                sq += e2;
                n += 1.0;
            }
        }
        println!(
            "  {label}: last second {:.2} %, whole run {:.2} %, RMS (last second) {:.3} %",
            last * 100.0,
            all * 100.0,
            (sq / n).sqrt() * 100.0
        );
    }
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    let mut g = c.benchmark_group("cloth_hanging_64");
    for (name, config, tethers) in [
        ("scene_tethers", cloth_hanging::config(), Some(TetherLength::Straight)),
        ("scene_no_tethers", cloth_hanging::config(), None),
        ("default_tethers", four_by_two, Some(TetherLength::Straight)),
    ] {
        let mut w = world(config, tethers);
        for _ in 0..120 {
            w.step().unwrap();
        }
        g.bench_function(name, |b| b.iter(|| black_box(w.step().unwrap())));
    }
    g.finish();
    c.final_summary();
}
