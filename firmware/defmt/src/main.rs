//! smolpbd's `defmt` feature on a Cortex-M4F (QEMU `mps2-an386`): steps the canonical chain
//! scene in f32 and logs the world's configuration, the step statistics, a handle, a position
//! and an error with `defmt` (the derives of `smolpbd/defmt`) over semihosting, then the final
//! state hash beside its golden. Exits with status 0 if the hash equals the golden.
//! `scripts/defmt.sh` builds it, runs it and decodes the log with `defmt-print`.
#![no_std]
#![no_main]

use cortex_m as _; // its single-core critical section (defmt-semihosting needs one)
use cortex_m_rt::entry;
use defmt_semihosting as _; // the global logger
use smolpbd::scenes::{self, chain, ChainWorld, Scene};
use smolpbd::{Real, ScalarKind, Vec3, WorldConfig, Q16, Q32};

/// The mps2-an386's 32 external interrupt vectors, all to cortex-m-rt's `DefaultHandler`.
#[link_section = ".vector_table.interrupts"]
#[no_mangle]
pub static __INTERRUPTS: [unsafe extern "C" fn(); 32] = [{
    extern "C" {
        fn DefaultHandler();
    }
    DefaultHandler
}; 32];

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    semihosting::process::exit(2)
}

#[entry]
fn main() -> ! {
    let mut w = ChainWorld::<f32>::new(chain::config());
    defmt::info!("config {}", w.config());
    if let Err(e) = chain::populate(&mut w) {
        defmt::error!("populate failed: {}", e);
        semihosting::process::exit(1)
    }
    // A rejected call: the error derives Format too (and the world is unchanged).
    let bad = WorldConfig { dt: f32::NAN, ..chain::config() };
    defmt::info!("set_config(dt = NaN) -> {}", w.set_config(bad));
    let frames = Scene::Chain.frames();
    for frame in 1..=frames {
        if let Err(e) = w.step() {
            defmt::error!("step {} failed: {}", frame, e);
            semihosting::process::exit(1)
        }
        if frame % 60 == 0 {
            defmt::info!("frame {} stats {}", frame, w.last_stats());
        }
    }
    let tip = w.particles().last().map(|(h, x, _)| (h, x));
    if let Some((h, x)) = tip {
        defmt::info!("tip {} at {}", h, x);
    }
    // The fixed-point scalars print their value.
    defmt::info!("scalars {} {}", Q16::from_f64(-1.5), Vec3::new(Q32::ONE, Q32::HALF, Q32::ZERO));
    let hash = w.state_hash();
    let golden = scenes::golden(Scene::Chain, ScalarKind::F32);
    let ok = golden == Some(hash);
    defmt::info!("result chain f32 {} {=u64:016x} golden {=u64:016x}", frames, hash, golden.unwrap_or(0));
    semihosting::process::exit(if ok { 0 } else { 1 })
}
