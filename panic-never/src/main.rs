//! The "panic-never" proof: this binary calls `World::step`,
//! `World::restore`, `World::snapshot`, `World::load_state`,
//! `World::save_state`, `Input::decode` and `World::apply` of the canonical world types
//! (`ChainWorld<f32>` and a world type with every feature), and its `#[panic_handler]`
//! calls a function that is declared but defined nowhere. After optimisation
//! (LTO, `opt-level = 3`) the linker keeps the panic handler only if some
//! panic path survived, so the link fails exactly when one remains: every
//! bounds check, `unwrap`, overflow check and slice index in the step and in
//! restore has been proved unreachable by the optimiser.
//!
//! Build with `scripts/panic-never.sh` (release is required: a debug build
//! keeps every check).
#![no_std]
#![no_main]
// `unsafe` only for the call to the undefined symbol (and `no_mangle` for the entry).

use core::hint::black_box;
use smolpbd::scenes::ChainWorld;

/// A world type with every feature: particles, constraints of every kind,
/// particle contacts, colliders, rigid bodies, joints and body contacts
/// (every capacity non-zero, so no stage is compiled out).
type FullWorld = smolpbd::world!(f32 {
    particles: 16,
    constraints: 16,
    contacts: 16,
    colliders: 4,
    bodies: 4,
    joints: 4,
    body_contacts: 8
});

extern "Rust" {
    /// Defined nowhere: referencing it makes the link fail.
    fn panic_path_remains_in_smolpbd() -> !;
}

/// With `--features locate` the symbol exists, the binary links, and
/// `scripts/panic-never.sh --locate` lists who calls the panic machinery.
#[cfg(feature = "locate")]
mod locate {
    #[no_mangle]
    pub extern "Rust" fn panic_path_remains_in_smolpbd() -> ! {
        loop {
            core::hint::spin_loop();
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never called if the link succeeds; if it is reachable the link fails.
    unsafe { panic_path_remains_in_smolpbd() }
}

/// Stand-in for bytes received from a peer.
static SNAPSHOT: [u8; 64] = [0; 64];

/// The entry point the linker keeps; the world is opaque to the optimiser
/// (`black_box`), so nothing is proved from its contents.
#[no_mangle]
pub extern "C" fn _start() -> ! {
    let mut w: ChainWorld<f32> = ChainWorld::new(smolpbd::WorldConfig::default());
    let w = black_box(&mut w);
    let _ = black_box(w.step());
    // Untrusted bytes from the network: restore must reject anything bad
    // without a panic. `SNAPSHOT` is opaque, so nothing is assumed about it.
    let buf: &[u8] = black_box(&SNAPSHOT);
    let _ = black_box(w.restore(buf));
    let mut out = [0u8; 64];
    let _ = black_box(w.snapshot(black_box(&mut out[..])));
    // A rollback save state: any bytes, no panic path either.
    let _ = black_box(w.load_state(black_box(&SNAPSHOT)));
    let _ = black_box(w.save_state(black_box(&mut out[..])));
    // The same three calls on the every-feature world. Its contents are
    // opaque too: whatever a user or a restore put in it, no panic path.
    let mut f: FullWorld = FullWorld::new(smolpbd::WorldConfig::default());
    let f = black_box(&mut f);
    let _ = black_box(f.step());
    let _ = black_box(f.restore(black_box(&SNAPSHOT)));
    let _ = black_box(f.snapshot(black_box(&mut out[..])));
    let _ = black_box(f.load_state(black_box(&SNAPSHOT)));
    let _ = black_box(f.save_state(black_box(&mut out[..])));
    // A frame of inputs from a peer: decoded back to back and applied;
    // malformed bytes and inputs that do not fit the world are errors.
    let mut frame: &[u8] = black_box(&SNAPSHOT);
    while let Ok((input, n)) = smolpbd::Input::<f32>::decode(frame) {
        let _ = black_box(w.apply(black_box(&input)));
        let _ = black_box(f.apply(black_box(&input)));
        frame = frame.get(n..).unwrap_or(&[]);
    }
    // Decode and apply in one call (what the C ABI's smolpbd_world_apply_input does).
    let _ = black_box(w.apply_encoded(black_box(&SNAPSHOT)));
    let _ = black_box(f.apply_encoded(black_box(&SNAPSHOT)));
    loop {
        core::hint::spin_loop();
    }
}
