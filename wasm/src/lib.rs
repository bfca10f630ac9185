//! smolpbd's canonical scenes as a `no_std` WebAssembly module with a small C-ABI interface.
//!
//! No wasm-bindgen, no imports: every export takes and returns `u32`/`i32`, so the module loads
//! with a bare `WebAssembly.instantiate(bytes, {})` and the same signatures serve a C header.
//! `wasm/run.mjs` is the reference client. Single-threaded: the "last run" is module state.
//!
//! | export | meaning |
//! |---|---|
//! | `smolpbd_abi_version() -> u32` | this interface's version, [`ABI_VERSION`] |
//! | `smolpbd_scene_count() -> u32` | number of scenes; scene ids are `0..count` |
//! | `smolpbd_scene_frames(scene) -> u32` | canonical frame count, 0 for a bad id |
//! | `smolpbd_scene_name_ptr(scene) -> u32` | address of the UTF-8 name in linear memory (0 if bad id) |
//! | `smolpbd_scene_name_len(scene) -> u32` | its length in bytes |
//! | `smolpbd_scalar_available(scalar) -> i32` | 1 if the scalar can run here, else 0 |
//! | `smolpbd_golden_status(scene, scalar) -> i32` | 1 golden recorded, 0 none, <0 bad argument |
//! | `smolpbd_golden_lo/hi(scene, scalar) -> u32` | its low / high 32 bits (0 if none) |
//! | `smolpbd_run(scene, scalar, frames) -> i32` | runs `frames` frames from the start; status |
//! | `smolpbd_hash_lo/hi() -> u32` | final state hash of the last successful run |
//! | `smolpbd_trace_len() -> u32` | recorded hashes of the last run (frames 1, 10, 60, 120, ... and last) |
//! | `smolpbd_trace_frame(i) -> u32` | frame number of entry `i` (1-based frames) |
//! | `smolpbd_trace_lo/hi(i) -> u32` | state hash after that frame |
//!
//!
//! Stepping (for drawing, ABI 2): one current scene at a time.
//!
//! | export | meaning |
//! |---|---|
//! | `smolpbd_scene_create(scene, scalar) -> i32` | make `scene` current, at frame 0; status |
//! | `smolpbd_scene_step(n) -> i32` | advance the current scene `n` frames; status |
//! | `smolpbd_scene_frame() -> u32` | frames stepped so far |
//! | `smolpbd_scene_hash_lo/hi() -> u32` | state hash at the current frame |
//! | `smolpbd_particle_count() -> u32` | live particles at the current frame (at most [`MAX_DRAW`]) |
//! | `smolpbd_particles_ptr() -> u32` | address of `count` × `[x, y, z, radius]` little-endian `f32` |
//!
//! The core does not hand out a scene's world to keep between calls yet (`scenes` builds it on
//! the stack inside `run_view`), so `smolpbd_scene_step` replays the scene from frame 0 to the new
//! frame: O(frame) per call, fine for the short canonical scenes, not for an endless demo. When
//! the scenes module offers a world that outlives the call, the same exports step it in place.
//!
//! `scalar` is the `ScalarKind` discriminant: 1 = f32, 2 = Q16.16, 3 = Q32.32.
//! Status: [`OK`] 0, [`ERR_SCENE`] -1 bad scene id, [`ERR_SCALAR`] -2 bad scalar,
//! [`ERR_UNAVAILABLE`] -3 scalar type not in this build, [`ERR_CORE`] -4 the core returned an
//! error (`smolpbd_last_error() -> u32` gives its index in `smolpbd::Error`'s declaration order).
//! A failed call leaves the previous hash and trace untouched.
#![no_std]

use core::cell::UnsafeCell;

use smolpbd::scenes::{self, Scene, SceneView};
use smolpbd::{Real, ScalarKind};

/// Version of this export list; 2 added the stepping exports.
pub const ABI_VERSION: u32 = 2;
/// Most particles `smolpbd_particles_ptr` holds (the cloth has 1024, the pour 512).
pub const MAX_DRAW: usize = 2048;
/// Status: success.
pub const OK: i32 = 0;
/// Status: scene id out of range.
pub const ERR_SCENE: i32 = -1;
/// Status: not a `ScalarKind` discriminant.
pub const ERR_SCALAR: i32 = -2;
/// Status: the scalar has no `Real` type in this build of smolpbd.
pub const ERR_UNAVAILABLE: i32 = -3;
/// Status: the core returned an error; see `smolpbd_last_error`.
pub const ERR_CORE: i32 = -4;

/// A hash is recorded every this many frames (and after frames 1 and 10, and the last frame).
pub const TRACE_EVERY: u32 = 60;
/// Capacity of the trace; a longer run keeps the first entries and the final hash.
pub const TRACE_CAP: usize = 1024;

struct State {
    hash: u64,
    last_error: u32,
    trace_len: usize,
    trace: [(u32, u64); TRACE_CAP],
}

/// Module state. wasm32-unknown-unknown without the atomics feature is single-threaded, so a
/// plain cell is enough.
struct Global(UnsafeCell<State>);
// SAFETY: single-threaded target (see above); no reference outlives one export call.
unsafe impl Sync for Global {}

/// The stepping API's current scene.
struct Current {
    scene: Option<(Scene, ScalarKind)>,
    frame: u32,
    hash: u64,
    count: usize,
    particles: [[f32; 4]; MAX_DRAW],
}

static STATE: Global =
    Global(UnsafeCell::new(State { hash: 0, last_error: 0, trace_len: 0, trace: [(0, 0); TRACE_CAP] }));

struct GlobalCurrent(UnsafeCell<Current>);
// SAFETY: as for `Global`.
unsafe impl Sync for GlobalCurrent {}
static CURRENT: GlobalCurrent = GlobalCurrent(UnsafeCell::new(Current {
    scene: None,
    frame: 0,
    hash: 0,
    count: 0,
    particles: [[0.0; 4]; MAX_DRAW],
}));

fn current() -> &'static mut Current {
    // SAFETY: single-threaded, and every export takes this reference once and drops it on return.
    unsafe { &mut *CURRENT.0.get() }
}

/// Replays `scene` to `frame` and records the hash and the particles of that frame.
fn replay<R: Real>(scene: Scene, frame: u32, cur: &mut Current) -> i32 {
    let (mut hash, mut count) = (0u64, 0usize);
    let mut particles = [[0.0f32; 4]; MAX_DRAW];
    let mut grab = |f: u32, w: &dyn SceneView<R>| {
        if f == frame {
            hash = w.state_hash();
            count = 0;
            w.for_each_particle(&mut |x, r, _| {
                if count < MAX_DRAW {
                    // Drawing only: the conversion to f32 is outside the simulation.
                    particles[count] =
                        [x.x.to_f64() as f32, x.y.to_f64() as f32, x.z.to_f64() as f32, r.to_f64() as f32];
                    count += 1;
                }
            });
        }
    };
    match scenes::run_view::<R>(scene, frame, &mut grab) {
        Ok(_) => {
            cur.frame = frame;
            cur.hash = hash;
            cur.count = count;
            cur.particles = particles;
            OK
        }
        Err(e) => {
            state().last_error = error_index(e);
            ERR_CORE
        }
    }
}

fn replay_any(scene: Scene, kind: ScalarKind, frame: u32, cur: &mut Current) -> i32 {
    match kind {
        ScalarKind::F32 => replay::<f32>(scene, frame, cur),
        ScalarKind::Q16_16 => replay::<smolpbd::Q16>(scene, frame, cur),
        ScalarKind::Q32_32 => replay::<smolpbd::Q32>(scene, frame, cur),
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_create(id: u32, kind: u32) -> i32 {
    let Some(s) = scene(id) else { return ERR_SCENE };
    let Some(k) = scalar(kind) else { return ERR_SCALAR };
    let cur = current();
    let status = replay_any(s, k, 0, cur);
    if status == OK {
        cur.scene = Some((s, k));
    }
    status
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_step(n: u32) -> i32 {
    let cur = current();
    let Some((s, k)) = cur.scene else { return ERR_SCENE };
    let Some(frame) = cur.frame.checked_add(n) else { return ERR_SCENE };
    replay_any(s, k, frame, cur)
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_frame() -> u32 {
    current().frame
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_hash_lo() -> u32 {
    current().hash as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_hash_hi() -> u32 {
    (current().hash >> 32) as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_particle_count() -> u32 {
    current().count as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_particles_ptr() -> u32 {
    current().particles.as_ptr() as u32
}

fn state() -> &'static mut State {
    // SAFETY: single-threaded, and every export takes this reference once and drops it on return.
    unsafe { &mut *STATE.0.get() }
}

fn scene(id: u32) -> Option<Scene> {
    Scene::ALL.get(id as usize).copied()
}

fn scalar(kind: u32) -> Option<ScalarKind> {
    match kind {
        1 => Some(ScalarKind::F32),
        2 => Some(ScalarKind::Q16_16),
        3 => Some(ScalarKind::Q32_32),
        _ => None,
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_abi_version() -> u32 {
    ABI_VERSION
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_count() -> u32 {
    Scene::ALL.len() as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_frames(id: u32) -> u32 {
    scene(id).map_or(0, Scene::frames)
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_name_ptr(id: u32) -> u32 {
    scene(id).map_or(0, |s| s.name().as_ptr() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_name_len(id: u32) -> u32 {
    scene(id).map_or(0, |s| s.name().len() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_scalar_available(kind: u32) -> i32 {
    i32::from(matches!(scalar(kind), Some(ScalarKind::F32 | ScalarKind::Q16_16 | ScalarKind::Q32_32)))
}

fn golden(id: u32, kind: u32) -> Result<Option<u64>, i32> {
    let s = scene(id).ok_or(ERR_SCENE)?;
    let k = scalar(kind).ok_or(ERR_SCALAR)?;
    Ok(scenes::golden(s, k))
}

#[no_mangle]
pub extern "C" fn smolpbd_golden_status(id: u32, kind: u32) -> i32 {
    golden(id, kind).map_or_else(|e| e, |g| i32::from(g.is_some()))
}

#[no_mangle]
pub extern "C" fn smolpbd_golden_lo(id: u32, kind: u32) -> u32 {
    golden(id, kind).ok().flatten().unwrap_or(0) as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_golden_hi(id: u32, kind: u32) -> u32 {
    (golden(id, kind).ok().flatten().unwrap_or(0) >> 32) as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_run(id: u32, kind: u32, frames: u32) -> i32 {
    let Some(s) = scene(id) else { return ERR_SCENE };
    let Some(k) = scalar(kind) else { return ERR_SCALAR };
    let st = state();
    let mut trace = [(0u32, 0u64); TRACE_CAP];
    let mut len = 0usize;
    let mut record = |frame: u32, hash: u64| {
        if (frame == 1 || frame == 10 || frame.is_multiple_of(TRACE_EVERY) || frame == frames) && len < TRACE_CAP {
            trace[len] = (frame, hash);
            len += 1;
        }
    };
    let result = match k {
        ScalarKind::F32 => scenes::run::<f32>(s, frames, &mut record),
        ScalarKind::Q16_16 => scenes::run::<smolpbd::Q16>(s, frames, &mut record),
        ScalarKind::Q32_32 => scenes::run::<smolpbd::Q32>(s, frames, &mut record),
    };
    match result {
        Ok(h) => {
            st.hash = h;
            st.trace = trace;
            st.trace_len = len;
            OK
        }
        Err(e) => {
            st.last_error = error_index(e);
            ERR_CORE
        }
    }
}

/// Index of `e` in `smolpbd::Error`'s declaration order; `u32::MAX` for a variant added after
/// this list was written (the enum is `#[non_exhaustive]`).
fn error_index(e: smolpbd::Error) -> u32 {
    use smolpbd::Error as E;
    match e {
        E::NonFinite => 0,
        E::InvalidMass => 1,
        E::InvalidSize => 2,
        E::InvalidStiffness => 3,
        E::StaleHandle => 4,
        E::InvalidHandle => 5,
        E::CapacityFull => 6,
        E::DegenerateRestShape => 7,
        E::DuplicateParticle => 8,
        E::InvalidConfig => 9,
        E::WrongKind => 10,
        _ => u32::MAX,
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_last_error() -> u32 {
    state().last_error
}

#[no_mangle]
pub extern "C" fn smolpbd_hash_lo() -> u32 {
    state().hash as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_hash_hi() -> u32 {
    (state().hash >> 32) as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_trace_len() -> u32 {
    state().trace_len as u32
}

fn trace(i: u32) -> (u32, u64) {
    let st = state();
    if (i as usize) < st.trace_len {
        st.trace[i as usize]
    } else {
        (0, 0)
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_trace_frame(i: u32) -> u32 {
    trace(i).0
}

#[no_mangle]
pub extern "C" fn smolpbd_trace_lo(i: u32) -> u32 {
    trace(i).1 as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_trace_hi(i: u32) -> u32 {
    (trace(i).1 >> 32) as u32
}

/// No std, no unwinding: a panic traps (`unreachable`), which the host sees as a
/// `WebAssembly.RuntimeError`.
#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    core::arch::wasm32::unreachable()
}
