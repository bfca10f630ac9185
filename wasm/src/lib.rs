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
//! | `smolpbd_ops_run(scalar, frames) -> i32` | runs the seeded random-operation program (`smolpbd::scenes::ops`); status (`-5`: a snapshot did not restore to the same hash) |
//! | `smolpbd_ops_frames() -> u32` | its canonical frame count |
//! | `smolpbd_hash_lo/hi() -> u32` | final state hash of the last successful run |
//! | `smolpbd_trace_len() -> u32` | recorded hashes of the last run (frames 1, 10, 60, 120, ... and last) |
//! | `smolpbd_trace_frame(i) -> u32` | frame number of entry `i` (1-based frames) |
//! | `smolpbd_trace_lo/hi(i) -> u32` | state hash after that frame |
//!
//!
//! Stepping (for drawing; ABI 3): one current scene at a time, **kept between calls**: its world
//! lives in module memory (a static sized for the largest scene world, the cloth in Q32.32) and
//! each `smolpbd_scene_step(n)` advances it `n` frames in place, O(n).
//!
//! | export | meaning |
//! |---|---|
//! | `smolpbd_scene_create(scene, scalar) -> i32` | build `scene` as the current scene, frame 0; status |
//! | `smolpbd_scene_step(n) -> i32` | advance the current scene `n` frames; status |
//! | `smolpbd_scene_live() -> i32` | 1: the current scene is kept and stepped in place; 0: replayed from frame 0 on each step (a scene added to the core after this module's list; same results, O(frame)); -1: none |
//! | `smolpbd_scene_frame() -> u32` | frames stepped so far |
//! | `smolpbd_scene_hash_lo/hi() -> u32` | state hash at the current frame |
//! | `smolpbd_particle_count() -> u32` | live particles at the current frame (at most [`MAX_DRAW`]) |
//! | `smolpbd_particles_ptr() -> u32` | address of `count` × `[x, y, z, radius]` little-endian `f32` |
//! | `smolpbd_body_count() -> u32` | live rigid bodies at the current frame (at most [`MAX_BODIES`]) |
//! | `smolpbd_bodies_ptr() -> u32` | address of `count` × `[x, y, z, qx, qy, qz, qw, 0]` `f32`: centre of mass, m, and orientation (unit quaternion, body → world), in slot order |
//! | `smolpbd_body_shapes_ptr() -> u32` | address of `count` × `[kind, a, b, c]` `f32`: kind 0 no shape, 1 sphere (a = radius), 2 box (a, b, c = half extents along the body axes), 3 capsule along body y (a = radius, b = half height) |
//!
//! The particle and body arrays are refreshed by every successful `create` / `step` and stay
//! valid until the next one (read them through a view of `memory.buffer` made after the call:
//! the memory may grow). Positions are converted to `f32` for drawing only (the simulation runs
//! in the chosen scalar). A failed `smolpbd_scene_step` leaves the scene at the last frame that
//! stepped (`smolpbd_scene_frame`); a failed `smolpbd_scene_create` leaves no current scene.
//!
//! `scalar` is the `ScalarKind` discriminant: 1 = f32, 2 = Q16.16, 3 = Q32.32.
//! Status: [`OK`] 0, [`ERR_SCENE`] -1 bad scene id, [`ERR_SCALAR`] -2 bad scalar,
//! [`ERR_UNAVAILABLE`] -3 scalar type not in this build, [`ERR_CORE`] -4 the core returned an
//! error (`smolpbd_last_error() -> u32` gives its index in `smolpbd::Error`'s declaration order).
//! A failed call leaves the previous hash and trace untouched.
#![no_std]

use core::cell::UnsafeCell;
use core::mem::MaybeUninit;

use smolpbd::scenes::{self, Scene, SceneView};
use smolpbd::{BodyShape, Q16, Q32};
use smolpbd::{Real, ScalarKind};

/// Version of this export list; 2 added the stepping exports, 3 keeps the stepped world between
/// calls and adds the body exports and `smolpbd_scene_live`, 4 adds the random-operation program
/// (`smolpbd_ops_run`, `smolpbd_ops_frames`).
pub const ABI_VERSION: u32 = 4;
/// Most particles `smolpbd_particles_ptr` holds (the cloth has 1024, the pour 512).
pub const MAX_DRAW: usize = 2048;
/// Most bodies `smolpbd_bodies_ptr` holds (issue 4's pyramids have up to 465 boxes).
pub const MAX_BODIES: usize = 1024;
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
/// Status: a snapshot of the random-operation program did not restore to the same state hash.
pub const ERR_OPS_SNAPSHOT: i32 = -5;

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

/// The stepping API's current scene and what was last copied out of it for drawing.
struct Current {
    scene: Option<(Scene, ScalarKind)>,
    frame: u32,
    hash: u64,
    count: usize,
    particles: [[f32; 4]; MAX_DRAW],
    bodies: usize,
    poses: [[f32; 8]; MAX_BODIES],
    shapes: [[f32; 4]; MAX_BODIES],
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
    bodies: 0,
    poses: [[0.0; 8]; MAX_BODIES],
    shapes: [[0.0; 4]; MAX_BODIES],
}));

fn current() -> &'static mut Current {
    // SAFETY: single-threaded, and every export takes this reference once and drops it on return.
    unsafe { &mut *CURRENT.0.get() }
}

/// A scene's world kept between calls: one variant per canonical scene, built by the scene's own
/// `config` + `populate`, stepped like `scenes::run` steps it (the pour's `before_step` spawns
/// its balls before the step of each frame).
// One static slot sized for the largest world, no allocator: the size difference is the point.
#[allow(clippy::large_enum_variant)]
enum Live<R: Real> {
    Chain(scenes::ChainWorld<R>),
    Cloth(scenes::ClothWorld<R>),
    Pour(scenes::PourWorld<R>),
    SoftBlock(scenes::SoftBlockWorld<R>),
    Cradle(scenes::CradleWorld<R>),
    Spin(scenes::rigid_spin::SpinWorld<R>),
    CapsuleChain(scenes::rigid_capsule_chain::CapsuleChainWorld<R>),
    Door(scenes::rigid_door::DoorWorld<R>),
    Drop(scenes::rigid_drop::DropWorld<R>),
    ClothBar(scenes::rigid_cloth_bar::ClothBarWorld<R>),
}

impl<R: Real> Live<R> {
    /// The empty world of `scene` (`None`: a scene this list does not know, stepped by replay).
    fn empty(scene: Scene) -> Option<Self> {
        use scenes as sc;
        use smolpbd::World;
        Some(match scene {
            Scene::Chain => Live::Chain(World::new(sc::chain::config())),
            Scene::Cloth => Live::Cloth(World::new(sc::cloth::config())),
            Scene::Pour => Live::Pour(World::new(sc::pour::config())),
            Scene::SoftBlock => Live::SoftBlock(World::new(sc::soft_block::config())),
            Scene::Cradle => Live::Cradle(World::new(sc::cradle::config())),
            Scene::Spin => Live::Spin(World::new(sc::rigid_spin::config())),
            Scene::CapsuleChain => Live::CapsuleChain(World::new(sc::rigid_capsule_chain::config())),
            Scene::Door => Live::Door(World::new(sc::rigid_door::config())),
            Scene::Drop => Live::Drop(World::new(sc::rigid_drop::config())),
            Scene::ClothBar => Live::ClothBar(World::new(sc::rigid_cloth_bar::config())),
            #[allow(unreachable_patterns)]
            _ => return None,
        })
    }

    fn populate(&mut self) -> smolpbd::Result<()> {
        use scenes as sc;
        match self {
            Live::Chain(w) => sc::chain::populate(w),
            Live::Cloth(w) => sc::cloth::populate(w),
            Live::Pour(w) => sc::pour::populate(w),
            Live::SoftBlock(w) => sc::soft_block::populate(w),
            Live::Cradle(w) => sc::cradle::populate(w),
            Live::Spin(w) => sc::rigid_spin::populate(w).map(|_| ()),
            Live::CapsuleChain(w) => sc::rigid_capsule_chain::populate(w).map(|_| ()),
            Live::Door(w) => sc::rigid_door::populate(w).map(|_| ()),
            Live::Drop(w) => sc::rigid_drop::populate(w).map(|_| ()),
            Live::ClothBar(w) => sc::rigid_cloth_bar::populate(w).map(|_| ()),
        }
    }

    /// Steps frame `frame` (1-based).
    fn step(&mut self, frame: u32) -> smolpbd::Result<()> {
        match self {
            Live::Chain(w) => w.step().map(|_| ()),
            Live::Cloth(w) => w.step().map(|_| ()),
            Live::Pour(w) => {
                scenes::pour::before_step(w, frame)?;
                w.step().map(|_| ())
            }
            Live::SoftBlock(w) => w.step().map(|_| ()),
            Live::Cradle(w) => w.step().map(|_| ()),
            Live::Spin(w) => w.step().map(|_| ()),
            Live::CapsuleChain(w) => w.step().map(|_| ()),
            Live::Door(w) => w.step().map(|_| ()),
            Live::Drop(w) => w.step().map(|_| ()),
            Live::ClothBar(w) => w.step().map(|_| ()),
        }
    }

    fn view(&self) -> &dyn SceneView<R> {
        match self {
            Live::Chain(w) => w,
            Live::Cloth(w) => w,
            Live::Pour(w) => w,
            Live::SoftBlock(w) => w,
            Live::Cradle(w) => w,
            Live::Spin(w) => w,
            Live::CapsuleChain(w) => w,
            Live::Door(w) => w,
            Live::Drop(w) => w,
            Live::ClothBar(w) => w,
        }
    }
}

/// The kept world, in its scalar.
enum AnyLive {
    None,
    F32(Live<f32>),
    Q16(Live<Q16>),
    Q32(Live<Q32>),
}

/// The kept world's storage (~0.9 MB, the Q32.32 cloth) and whether it holds a value yet. It
/// starts as zero bytes, not as `AnyLive::None`, so that it lands in zero-initialised memory
/// (`.bss`) instead of adding its size to the `.wasm` file as a data segment.
struct GlobalLive(UnsafeCell<MaybeUninit<AnyLive>>, UnsafeCell<bool>);
// SAFETY: as for `Global`.
unsafe impl Sync for GlobalLive {}
static LIVE: GlobalLive = GlobalLive(UnsafeCell::new(MaybeUninit::zeroed()), UnsafeCell::new(false));

fn live() -> &'static mut AnyLive {
    // SAFETY: single-threaded, and every export takes this reference once and drops it on
    // return. The first call writes a valid value before anything reads the storage.
    unsafe {
        let (slot, init) = (&mut *LIVE.0.get(), &mut *LIVE.1.get());
        if !*init {
            slot.write(AnyLive::None);
            *init = true;
        }
        slot.assume_init_mut()
    }
}

/// Copies the hash, the particles and the bodies of `w` into `cur` (drawing only: the
/// conversions to `f32` are outside the simulation).
fn grab<R: Real>(w: &dyn SceneView<R>, cur: &mut Current) {
    let f = |r: R| r.to_f64() as f32;
    cur.hash = w.state_hash();
    let mut n = 0usize;
    let particles = &mut cur.particles;
    w.for_each_particle(&mut |x, r, _| {
        if n < MAX_DRAW {
            particles[n] = [f(x.x), f(x.y), f(x.z), f(r)];
            n += 1;
        }
    });
    cur.count = n;
    let mut n = 0usize;
    let (poses, shapes) = (&mut cur.poses, &mut cur.shapes);
    w.for_each_body(&mut |x, q, shape| {
        if n < MAX_BODIES {
            poses[n] = [f(x.x), f(x.y), f(x.z), f(q.x), f(q.y), f(q.z), f(q.w), 0.0];
            shapes[n] = match shape {
                None => [0.0; 4],
                Some(BodyShape::Sphere { radius }) => [1.0, f(radius), 0.0, 0.0],
                Some(BodyShape::Cuboid { half_extents: e }) => [2.0, f(e.x), f(e.y), f(e.z)],
                Some(BodyShape::Capsule { radius, half_height }) => [3.0, f(radius), f(half_height), 0.0],
                #[allow(unreachable_patterns)]
                Some(_) => [0.0; 4],
            };
            n += 1;
        }
    });
    cur.bodies = n;
}

/// Steps the kept world `n` frames from `cur.frame`, updating `cur` after the last good frame.
fn step_live<R: Real>(w: &mut Live<R>, n: u32, cur: &mut Current) -> i32 {
    let mut status = OK;
    for _ in 0..n {
        let Some(next) = cur.frame.checked_add(1) else { return ERR_SCENE };
        if let Err(e) = w.step(next) {
            state().last_error = error_index(e);
            status = ERR_CORE;
            break;
        }
        cur.frame = next;
    }
    grab(w.view(), cur);
    status
}

/// Replays `scene` to `frame` and records the hash, particles and bodies of that frame: the
/// stepping of a scene [`Live`] does not list.
fn replay<R: Real>(scene: Scene, frame: u32, cur: &mut Current) -> i32 {
    let mut copy = |f: u32, w: &dyn SceneView<R>| {
        if f == frame {
            grab(w, cur);
        }
    };
    match scenes::run_view::<R>(scene, frame, &mut copy) {
        Ok(_) => {
            cur.frame = frame;
            OK
        }
        Err(e) => {
            state().last_error = error_index(e);
            ERR_CORE
        }
    }
}

/// Makes `scene` the kept world (built in place in [`LIVE`]), or, for a scene [`Live`] does not
/// list, the replayed one.
fn create<R: Real>(scene: Scene, wrap: fn(Live<R>) -> AnyLive, cur: &mut Current) -> i32 {
    let slot = live();
    *slot = AnyLive::None;
    cur.frame = 0;
    let Some(empty) = Live::<R>::empty(scene) else { return replay::<R>(scene, 0, cur) };
    *slot = wrap(empty);
    let built = match slot {
        AnyLive::F32(w) => w.populate().map(|()| grab(w.view(), cur)),
        AnyLive::Q16(w) => w.populate().map(|()| grab(w.view(), cur)),
        AnyLive::Q32(w) => w.populate().map(|()| grab(w.view(), cur)),
        AnyLive::None => Ok(()),
    };
    match built {
        Ok(()) => OK,
        Err(e) => {
            *slot = AnyLive::None;
            state().last_error = error_index(e);
            ERR_CORE
        }
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_create(id: u32, kind: u32) -> i32 {
    let Some(s) = scene(id) else { return ERR_SCENE };
    let Some(k) = scalar(kind) else { return ERR_SCALAR };
    let cur = current();
    cur.scene = None;
    let status = match k {
        ScalarKind::F32 => create::<f32>(s, AnyLive::F32, cur),
        ScalarKind::Q16_16 => create::<Q16>(s, AnyLive::Q16, cur),
        ScalarKind::Q32_32 => create::<Q32>(s, AnyLive::Q32, cur),
    };
    if status == OK {
        cur.scene = Some((s, k));
    }
    status
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_step(n: u32) -> i32 {
    let cur = current();
    let Some((s, k)) = cur.scene else { return ERR_SCENE };
    match live() {
        AnyLive::F32(w) => step_live(w, n, cur),
        AnyLive::Q16(w) => step_live(w, n, cur),
        AnyLive::Q32(w) => step_live(w, n, cur),
        AnyLive::None => {
            let Some(frame) = cur.frame.checked_add(n) else { return ERR_SCENE };
            match k {
                ScalarKind::F32 => replay::<f32>(s, frame, cur),
                ScalarKind::Q16_16 => replay::<Q16>(s, frame, cur),
                ScalarKind::Q32_32 => replay::<Q32>(s, frame, cur),
            }
        }
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_scene_live() -> i32 {
    match (current().scene, live()) {
        (None, _) => -1,
        (Some(_), AnyLive::None) => 0,
        (Some(_), _) => 1,
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_body_count() -> u32 {
    current().bodies as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_bodies_ptr() -> u32 {
    current().poses.as_ptr() as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_body_shapes_ptr() -> u32 {
    current().shapes.as_ptr() as u32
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

/// Runs the seeded random-operation program (`smolpbd::scenes::ops`, seed `ops::SEED`) for
/// `frames` frames with scalar `kind`, recording the trace and hash like [`smolpbd_run`]. Status
/// `ERR_CORE` with `smolpbd_last_error` for a core error, `ERR_OPS_SNAPSHOT` when a snapshot did
/// not restore to the same state hash.
#[no_mangle]
pub extern "C" fn smolpbd_ops_run(kind: u32, frames: u32) -> i32 {
    use smolpbd::scenes::ops::{self, OpsFailure};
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
        ScalarKind::F32 => ops::run::<f32>(ops::SEED, frames, &mut record),
        ScalarKind::Q16_16 => ops::run::<smolpbd::Q16>(ops::SEED, frames, &mut record),
        ScalarKind::Q32_32 => ops::run::<smolpbd::Q32>(ops::SEED, frames, &mut record),
    };
    match result {
        Ok(sum) => {
            st.hash = sum.hash;
            st.trace = trace;
            st.trace_len = len;
            OK
        }
        Err(OpsFailure::Core(e)) => {
            st.last_error = error_index(e);
            ERR_CORE
        }
        Err(OpsFailure::SnapshotRoundTrip { .. }) => ERR_OPS_SNAPSHOT,
    }
}

/// The frame count of the random-operation program.
#[no_mangle]
pub extern "C" fn smolpbd_ops_frames() -> u32 {
    smolpbd::scenes::ops::FRAMES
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
