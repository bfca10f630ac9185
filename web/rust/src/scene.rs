//! The canonical scenes (`smolpbd::scenes`) in [`SLOTS`] scene slots, kept in module memory and
//! stepped in place, for the demo page: two slots let it step two worlds of one scene side by side
//! and compare their hashes every frame.
//!
//! | export | meaning |
//! |---|---|
//! | `smolpbd_web_scene_count() -> u32` | scenes; ids `0..count` in `Scene::ALL` order |
//! | `smolpbd_web_scene_name_ptr/len(scene) -> u32` | its UTF-8 name in linear memory (0 for a bad id) |
//! | `smolpbd_web_scene_frames(scene) -> u32` | its canonical frame count (0 for a bad id) |
//! | `smolpbd_web_scalar_available(scalar) -> i32` | 1 if this build runs the scenes in `scalar` |
//! | `smolpbd_web_golden_status(scene, scalar) -> i32` | 1 golden recorded, 0 none, < 0 bad argument |
//! | `smolpbd_web_golden_lo/hi(scene, scalar) -> u32` | its 32-bit halves (`smolpbd::scenes::golden`) |
//! | `smolpbd_web_scene_create(slot, scene, scalar) -> i32` | builds the scene in the slot, frame 0 |
//! | `smolpbd_web_scene_step(slot, n) -> i32` | advances it `n` frames (the scene's own per-frame inputs included) |
//! | `smolpbd_web_scene_frame(slot) -> u32` | frames stepped |
//! | `smolpbd_web_scene_hash_lo/hi(slot) -> u32` | the state hash now |
//! | `smolpbd_web_scene_drag(slot, particle, x, y, z) -> i32` | puts live particle number `particle` (drawing order) at `(x, y, z)`, at rest |
//! | `smolpbd_web_scene_launch(slot, body, vx, vy, vz) -> i32` | sets live body number `body`'s velocity (and wakes it) |
//! | `smolpbd_web_particle_count/ptr(slot)` | `count` × `[x, y, z, radius]` `f32` |
//! | `smolpbd_web_body_count/ptr(slot)`, `smolpbd_web_body_shapes_ptr(slot)` | `count` × `[x, y, z, qx, qy, qz, qw, inv_mass]` and `[kind, a, b, c]` (0 none, 1 sphere r, 2 box half extents, 3 capsule r, half height) |
//! | `smolpbd_web_collider_count/ptr(slot)` | `count` × 12 `f32`: `[kind, ...]`: 0 plane `n, offset`; 1 sphere `c, r`; 2 box `c, q, half extents`; 3 capsule `a, b, r` |
//!
//! `scalar` is the `ScalarKind` discriminant: 1 f32, 2 Q16.16, 3 Q32.32. Status: 0 success; 1–31 the
//! C ABI's codes for `smolpbd::Error` (`ffi/README.md`, the same table the JS wrapper uses);
//! [`ERR_SCENE`], [`ERR_SCALAR`], [`ERR_UNAVAILABLE`], [`ERR_SLOT`], [`ERR_INDEX`], [`ERR_EMPTY`].
//! A failed create leaves the slot empty; a failed step leaves it at the last frame that stepped; a
//! failed drag or launch changes nothing. The drawing arrays are refreshed by every successful call
//! that changes the slot and stay valid until the next such call on that slot (positions converted
//! to `f32` for drawing only).
use core::cell::UnsafeCell;
use core::mem::MaybeUninit;

use ffi::status::Status;
use smolpbd::scenes::{self, Scene, SceneView};
use smolpbd::{BodyShape, Real, ScalarKind, Shape, Vec3, World};

/// Scene slots (the demo's main world and its determinism twin).
pub const SLOTS: usize = 2;
/// Most particles a slot's drawing array holds (the cloth has 1024, the pour 512).
pub const MAX_DRAW: usize = 2048;
/// Most bodies a slot's drawing arrays hold (the large pyramid has 465 boxes).
pub const MAX_BODIES: usize = 1024;
/// Most static colliders a slot's drawing array holds.
pub const MAX_COLLIDERS: usize = 16;
/// Status: scene id out of range.
pub const ERR_SCENE: i32 = -1;
/// Status: not a `ScalarKind` discriminant.
pub const ERR_SCALAR: i32 = -2;
/// Status: the scalar is not built into this module (Cargo features `q16`, `q32`).
pub const ERR_UNAVAILABLE: i32 = -3;
/// Status: slot number out of range.
pub const ERR_SLOT: i32 = -6;
/// Status: no live particle or body of that number.
pub const ERR_INDEX: i32 = -7;
/// Status: the slot holds no scene.
pub const ERR_EMPTY: i32 = -8;

/// A scene's world, one variant per canonical scene, built by the scene's own `config` + `populate`
/// and stepped as `scenes::run` steps it (the pour and the cloth box apply their per-frame inputs
/// before each step).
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
    Stack(scenes::rigid_stack::StackWorld<R>),
    Pyramid(scenes::rigid_pyramid::PyramidWorld<R>),
    Bin(scenes::rigid_bin::BinWorld<R>),
    Dominoes(scenes::rigid_dominoes::DominoesWorld<R>),
    ClothBox(scenes::rigid_cloth_box::ClothBoxWorld<R>),
    PyramidLarge(scenes::rigid_pyramid_large::PyramidLargeWorld<R>),
}

/// `each!(live, w => expr)`: `expr` for the world of whichever scene `live` holds.
macro_rules! each {
    ($live:expr, $w:ident => $e:expr) => {
        match $live {
            Live::Chain($w) => $e,
            Live::Cloth($w) => $e,
            Live::Pour($w) => $e,
            Live::SoftBlock($w) => $e,
            Live::Cradle($w) => $e,
            Live::Spin($w) => $e,
            Live::CapsuleChain($w) => $e,
            Live::Door($w) => $e,
            Live::Drop($w) => $e,
            Live::ClothBar($w) => $e,
            Live::Stack($w) => $e,
            Live::Pyramid($w) => $e,
            Live::Bin($w) => $e,
            Live::Dominoes($w) => $e,
            Live::ClothBox($w) => $e,
            Live::PyramidLarge($w) => $e,
        }
    };
}

impl<R: Real> Live<R> {
    /// The empty world of `scene` (its configuration, nothing in it).
    fn empty(scene: Scene) -> Self {
        use scenes as sc;
        match scene {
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
            Scene::Stack => Live::Stack(World::new(sc::rigid_stack::config())),
            Scene::Pyramid => Live::Pyramid(World::new(sc::rigid_pyramid::config())),
            Scene::Bin => Live::Bin(World::new(sc::rigid_bin::config())),
            Scene::Dominoes => Live::Dominoes(World::new(sc::rigid_dominoes::config())),
            Scene::ClothBox => Live::ClothBox(World::new(sc::rigid_cloth_box::config())),
            Scene::PyramidLarge => Live::PyramidLarge(World::new(sc::rigid_pyramid_large::config())),
        }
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
            Live::Stack(w) => sc::rigid_stack::populate(w),
            Live::Pyramid(w) => sc::rigid_pyramid::populate(w),
            Live::Bin(w) => sc::rigid_bin::populate(w),
            Live::Dominoes(w) => sc::rigid_dominoes::populate(w),
            Live::ClothBox(w) => sc::rigid_cloth_box::populate(w),
            Live::PyramidLarge(w) => sc::rigid_pyramid_large::populate(w),
        }
    }

    /// Steps frame `frame` (1-based): the scene's input for that frame, then the step.
    fn step(&mut self, frame: u32) -> smolpbd::Result<()> {
        match self {
            Live::Pour(w) => scenes::pour::before_step(w, frame)?,
            Live::ClothBox(w) => scenes::rigid_cloth_box::before_step(w, frame)?,
            _ => {}
        }
        each!(self, w => w.step().map(|_| ()))
    }

    fn view(&self) -> &dyn SceneView<R> {
        each!(self, w => w)
    }

    // Drag and launch only for the scenes that hold particles / bodies: the others have no item of
    // that number either (`ERR_INDEX` all the same), and each arm is a copy of the code for its
    // world shape (~1.2 KB of the .wasm each).
    fn drag(&mut self, index: u32, x: Vec3<R>) -> Result<(), i32> {
        match self {
            Live::Chain(w) => drag(w, index, x),
            Live::Cloth(w) => drag(w, index, x),
            Live::Pour(w) => drag(w, index, x),
            Live::SoftBlock(w) => drag(w, index, x),
            Live::Cradle(w) => drag(w, index, x),
            Live::ClothBar(w) => drag(w, index, x),
            Live::ClothBox(w) => drag(w, index, x),
            _ => Err(ERR_INDEX),
        }
    }

    fn launch(&mut self, index: u32, v: Vec3<R>) -> Result<(), i32> {
        match self {
            Live::Spin(w) => launch(w, index, v),
            Live::CapsuleChain(w) => launch(w, index, v),
            Live::Door(w) => launch(w, index, v),
            Live::Drop(w) => launch(w, index, v),
            Live::ClothBar(w) => launch(w, index, v),
            Live::Stack(w) => launch(w, index, v),
            Live::Pyramid(w) => launch(w, index, v),
            Live::Bin(w) => launch(w, index, v),
            Live::Dominoes(w) => launch(w, index, v),
            Live::ClothBox(w) => launch(w, index, v),
            Live::PyramidLarge(w) => launch(w, index, v),
            _ => Err(ERR_INDEX),
        }
    }
}

/// Puts the `index`-th live particle at `x`, at rest (position first: on error nothing changed).
fn drag<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
    index: u32,
    x: Vec3<R>,
) -> Result<(), i32> {
    let Some((h, _, _)) = w.particles().nth(index as usize) else { return Err(ERR_INDEX) };
    let v0 = w.velocity(h).map_err(code)?;
    w.set_position(h, x).map_err(code)?;
    if let Err(e) = w.set_velocity(h, Vec3::ZERO) {
        // Cannot fail after set_position accepted the handle; undo anyway rather than half-apply.
        let _ = w.set_velocity(h, v0);
        return Err(code(e));
    }
    Ok(())
}

/// Sets the `index`-th live body's linear velocity to `v` (its spin kept) and wakes it.
fn launch<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &mut World<R, P, C, K, S, B, J, BK>,
    index: u32,
    v: Vec3<R>,
) -> Result<(), i32> {
    let Some((h, _, _, _)) = w.bodies().nth(index as usize) else { return Err(ERR_INDEX) };
    let omega = w.body_angular_velocity(h).map_err(code)?;
    w.set_body_velocity(h, v, omega).map_err(code)?;
    w.wake_body(h).map_err(code)
}

fn code(e: smolpbd::Error) -> i32 {
    Status::from(e) as i32
}

/// A slot's world, in its scalar.
// One static slot sized for the largest world (the Q32.32 large pyramid, ~1.5 MB), no allocator.
#[allow(clippy::large_enum_variant)]
enum AnyLive {
    None,
    F32(Live<f32>),
    #[cfg(feature = "q16")]
    Q16(Live<smolpbd::Q16>),
    #[cfg(feature = "q32")]
    Q32(Live<smolpbd::Q32>),
}

/// `with_live!(any, w => expr)`: `expr` for the `Live<R>` of whichever scalar; `$none` if empty.
macro_rules! with_live {
    ($any:expr, $w:ident => $e:expr, $none:expr) => {
        match $any {
            AnyLive::None => $none,
            AnyLive::F32($w) => $e,
            #[cfg(feature = "q16")]
            AnyLive::Q16($w) => $e,
            #[cfg(feature = "q32")]
            AnyLive::Q32($w) => $e,
        }
    };
}

/// What was last copied out of a slot's world.
struct Drawn {
    frame: u32,
    hash: u64,
    particles: usize,
    xyzr: [[f32; 4]; MAX_DRAW],
    bodies: usize,
    poses: [[f32; 8]; MAX_BODIES],
    shapes: [[f32; 4]; MAX_BODIES],
    colliders: usize,
    collider_data: [[f32; 12]; MAX_COLLIDERS],
}

struct Slot {
    live: AnyLive,
    drawn: Drawn,
}

/// The slots (~2 MB with the Q32.32 cloth; zero bytes, not a value, so that they land in `.bss`
/// instead of adding their size to the `.wasm` file) and whether each holds a value yet.
struct Slots(UnsafeCell<MaybeUninit<[Slot; SLOTS]>>, UnsafeCell<bool>);
// SAFETY: wasm32-unknown-unknown without the atomics feature is single-threaded.
unsafe impl Sync for Slots {}
static SLOT_STORAGE: Slots = Slots(UnsafeCell::new(MaybeUninit::zeroed()), UnsafeCell::new(false));

fn slot(i: u32) -> Option<&'static mut Slot> {
    // SAFETY: single-threaded, and every export takes this reference once and drops it on return.
    // The first call writes valid values (an empty world, zero drawing arrays: all-zero bytes of
    // `Drawn` are valid, and `live` is overwritten) before anything reads the storage.
    let slots = unsafe {
        let (s, init) = (&mut *SLOT_STORAGE.0.get(), &mut *SLOT_STORAGE.1.get());
        if !*init {
            for k in 0..SLOTS {
                core::ptr::addr_of_mut!((*s.as_mut_ptr())[k].live).write(AnyLive::None);
            }
            *init = true;
        }
        s.assume_init_mut()
    };
    slots.get_mut(i as usize)
}

/// Copies the hash, particles, bodies and colliders of `w` into `d` (drawing only: the conversions
/// to `f32` are outside the simulation).
fn grab<R: Real>(w: &dyn SceneView<R>, d: &mut Drawn) {
    let f = |r: R| r.to_f64() as f32;
    let v = |x: Vec3<R>| [f(x.x), f(x.y), f(x.z)];
    d.hash = w.state_hash();
    let mut n = 0usize;
    let xyzr = &mut d.xyzr;
    w.for_each_particle(&mut |x, r, _| {
        if n < MAX_DRAW {
            xyzr[n] = [f(x.x), f(x.y), f(x.z), f(r)];
            n += 1;
        }
    });
    d.particles = n;
    let mut n = 0usize;
    let (poses, shapes) = (&mut d.poses, &mut d.shapes);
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
    d.bodies = n;
    // The inverse mass (0: static) in the pose's last lane: the demo only launches dynamic bodies.
    let mut n = 0usize;
    w.for_each_body_state(&mut |s| {
        if n < d.bodies {
            d.poses[n][7] = f(s.inv_mass);
            n += 1;
        }
    });
    let mut n = 0usize;
    let cd = &mut d.collider_data;
    w.for_each_collider(&mut |c| {
        if n < MAX_COLLIDERS {
            let mut row = [0.0f32; 12];
            match c.shape {
                Shape::Plane { normal, offset } => {
                    row[0] = 0.0;
                    row[1..4].copy_from_slice(&v(normal));
                    row[4] = f(offset);
                }
                Shape::Sphere { center, radius } => {
                    row[0] = 1.0;
                    row[1..4].copy_from_slice(&v(center));
                    row[4] = f(radius);
                }
                Shape::Box { center, rotation: q, half_extents } => {
                    row[0] = 2.0;
                    row[1..4].copy_from_slice(&v(center));
                    row[4..8].copy_from_slice(&[f(q.x), f(q.y), f(q.z), f(q.w)]);
                    row[8..11].copy_from_slice(&v(half_extents));
                }
                Shape::Capsule { a, b, radius } => {
                    row[0] = 3.0;
                    row[1..4].copy_from_slice(&v(a));
                    row[4..7].copy_from_slice(&v(b));
                    row[7] = f(radius);
                }
                #[allow(unreachable_patterns)]
                _ => row[0] = -1.0,
            }
            cd[n] = row;
            n += 1;
        }
    });
    d.colliders = n;
}

fn create<R: Real>(s: &mut Slot, scene: Scene, wrap: fn(Live<R>) -> AnyLive) -> i32 {
    s.live = AnyLive::None;
    s.drawn.frame = 0;
    s.live = wrap(Live::<R>::empty(scene));
    let built = with_live!(&mut s.live, w => w.populate().map(|()| grab(w.view(), &mut s.drawn)), Ok(()));
    match built {
        Ok(()) => 0,
        Err(e) => {
            s.live = AnyLive::None;
            code(e)
        }
    }
}

fn step<R: Real>(w: &mut Live<R>, n: u32, d: &mut Drawn) -> i32 {
    let mut status = 0;
    for _ in 0..n {
        let Some(next) = d.frame.checked_add(1) else {
            status = ERR_INDEX;
            break;
        };
        if let Err(e) = w.step(next) {
            status = code(e);
            break;
        }
        d.frame = next;
    }
    grab(w.view(), d);
    status
}

fn scene(id: u32) -> Option<Scene> {
    Scene::ALL.get(id as usize).copied()
}

fn scalar(kind: u32) -> Result<ScalarKind, i32> {
    match kind {
        1 => Ok(ScalarKind::F32),
        2 if cfg!(feature = "q16") => Ok(ScalarKind::Q16_16),
        3 if cfg!(feature = "q32") => Ok(ScalarKind::Q32_32),
        2 | 3 => Err(ERR_UNAVAILABLE),
        _ => Err(ERR_SCALAR),
    }
}

fn vec3<R: Real>(x: f32, y: f32, z: f32) -> Result<Vec3<R>, i32> {
    if !(x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err(Status::NonFinite as i32);
    }
    Ok(Vec3::new(R::from_f64(f64::from(x)), R::from_f64(f64::from(y)), R::from_f64(f64::from(z))))
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_count() -> u32 {
    Scene::ALL.len() as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_frames(id: u32) -> u32 {
    scene(id).map_or(0, Scene::frames)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_name_ptr(id: u32) -> u32 {
    scene(id).map_or(0, |s| s.name().as_ptr() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_name_len(id: u32) -> u32 {
    scene(id).map_or(0, |s| s.name().len() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scalar_available(kind: u32) -> i32 {
    i32::from(scalar(kind).is_ok())
}

/// The golden hash of a scene in a scalar, whether or not this build runs that scalar.
fn golden(id: u32, kind: u32) -> Result<Option<u64>, i32> {
    let s = scene(id).ok_or(ERR_SCENE)?;
    let k = match kind {
        1 => ScalarKind::F32,
        2 => ScalarKind::Q16_16,
        3 => ScalarKind::Q32_32,
        _ => return Err(ERR_SCALAR),
    };
    Ok(scenes::golden(s, k))
}

#[no_mangle]
pub extern "C" fn smolpbd_web_golden_status(id: u32, kind: u32) -> i32 {
    golden(id, kind).map_or_else(|e| e, |g| i32::from(g.is_some()))
}

#[no_mangle]
pub extern "C" fn smolpbd_web_golden_lo(id: u32, kind: u32) -> u32 {
    golden(id, kind).ok().flatten().unwrap_or(0) as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_web_golden_hi(id: u32, kind: u32) -> u32 {
    (golden(id, kind).ok().flatten().unwrap_or(0) >> 32) as u32
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_create(slot_id: u32, id: u32, kind: u32) -> i32 {
    let Some(s) = slot(slot_id) else { return ERR_SLOT };
    let Some(sc) = scene(id) else { return ERR_SCENE };
    let k = match scalar(kind) {
        Ok(k) => k,
        Err(e) => return e,
    };
    match k {
        ScalarKind::F32 => create::<f32>(s, sc, AnyLive::F32),
        #[cfg(feature = "q16")]
        ScalarKind::Q16_16 => create::<smolpbd::Q16>(s, sc, AnyLive::Q16),
        #[cfg(feature = "q32")]
        ScalarKind::Q32_32 => create::<smolpbd::Q32>(s, sc, AnyLive::Q32),
        #[allow(unreachable_patterns)]
        _ => ERR_UNAVAILABLE,
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_step(slot_id: u32, n: u32) -> i32 {
    let Some(s) = slot(slot_id) else { return ERR_SLOT };
    with_live!(&mut s.live, w => step(w, n, &mut s.drawn), ERR_EMPTY)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_drag(slot_id: u32, particle: u32, x: f32, y: f32, z: f32) -> i32 {
    let Some(s) = slot(slot_id) else { return ERR_SLOT };
    let r = with_live!(&mut s.live, w => vec3(x, y, z).and_then(|p| w.drag(particle, p)).map(|()| grab(w.view(), &mut s.drawn)), Err(ERR_EMPTY));
    r.err().unwrap_or(0)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_launch(slot_id: u32, body: u32, vx: f32, vy: f32, vz: f32) -> i32 {
    let Some(s) = slot(slot_id) else { return ERR_SLOT };
    let r = with_live!(&mut s.live, w => vec3(vx, vy, vz).and_then(|v| w.launch(body, v)).map(|()| grab(w.view(), &mut s.drawn)), Err(ERR_EMPTY));
    r.err().unwrap_or(0)
}

/// `f(drawn)` for a slot that holds a scene, else `default`.
fn drawn<T>(slot_id: u32, default: T, f: impl FnOnce(&Drawn) -> T) -> T {
    match slot(slot_id) {
        Some(s) if !matches!(s.live, AnyLive::None) => f(&s.drawn),
        _ => default,
    }
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_frame(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.frame)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_hash_lo(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.hash as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_scene_hash_hi(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| (d.hash >> 32) as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_particle_count(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.particles as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_particle_ptr(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.xyzr.as_ptr() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_body_count(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.bodies as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_body_ptr(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.poses.as_ptr() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_body_shapes_ptr(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.shapes.as_ptr() as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_collider_count(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.colliders as u32)
}

#[no_mangle]
pub extern "C" fn smolpbd_web_collider_ptr(slot_id: u32) -> u32 {
    drawn(slot_id, 0, |d| d.collider_data.as_ptr() as u32)
}
