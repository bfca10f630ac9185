//! Capacity classes, the world storage layout, and how a C world pointer
//! becomes a Rust world.
//!
//! A world lives in memory the caller provides (a `static` buffer in
//! `.bss`, a struct field, the heap): `SMOLPBD_<CLASS>_WORLD_BYTES` bytes
//! aligned to `SMOLPBD_WORLD_ALIGN`. `smolpbd_world_init` zeroes it (the
//! all-zero bytes are an empty world, `World::zeroed()`, a guarantee of the
//! core), then configures it in place with `World::reset`: the world never
//! passes through the stack. The storage starts with a header (a magic
//! word and the class), so every call can check that it was given a world
//! and of which class, and dispatch to that class's world type.

use crate::status::Status;
use smolpbd::{world, Capacities, ScalarKind, WorldConfig};

/// Capacities of `SMOLPBD_CLASS_SMALL`: a rope, a net or a small soft body
/// on a microcontroller (the `chain` scene: 32 particles, 31 constraints).
pub const SMALL: Capacities =
    Capacities { particles: 64, constraints: 256, contacts: 128, colliders: 8, ..Capacities::NONE };
/// Capacities of `SMOLPBD_CLASS_MEDIUM`: a 32×32 cloth with bending (the
/// `cloth` scene: 1024 particles, 6727 constraints) or a particle pile.
pub const MEDIUM: Capacities =
    Capacities { particles: 1024, constraints: 8192, contacts: 2048, colliders: 16, ..Capacities::NONE };
/// Capacities of `SMOLPBD_CLASS_RIGID`: rigid bodies with joints and
/// contacts (the 55-box `pyramid` fits).
pub const RIGID: Capacities =
    Capacities { bodies: 64, joints: 64, body_contacts: 1024, colliders: 16, ..Capacities::NONE };
/// Capacities of `SMOLPBD_CLASS_MIXED`: particles and bodies together (the
/// `cloth_bar` scene: a 10×10 cloth on a hinged bar).
pub const MIXED: Capacities = Capacities {
    particles: 256,
    constraints: 1024,
    contacts: 512,
    colliders: 16,
    bodies: 16,
    joints: 64,
    body_contacts: 256,
};

/// The world type of `SMOLPBD_CLASS_SMALL`.
pub type SmallWorld = world!(f32, SMALL);
/// The world type of `SMOLPBD_CLASS_MEDIUM`.
pub type MediumWorld = world!(f32, MEDIUM);
/// The world type of `SMOLPBD_CLASS_RIGID`.
pub type RigidWorld = world!(f32, RIGID);
/// The world type of `SMOLPBD_CLASS_MIXED`.
pub type MixedWorld = world!(f32, MIXED);
/// The world type of `SMOLPBD_CLASS_SMALL_Q16`.
pub type SmallQ16World = world!(smolpbd::Q16, SMALL);
/// The world type of `SMOLPBD_CLASS_MEDIUM_Q16`.
pub type MediumQ16World = world!(smolpbd::Q16, MEDIUM);
/// The world type of `SMOLPBD_CLASS_RIGID_Q16`.
pub type RigidQ16World = world!(smolpbd::Q16, RIGID);
/// The world type of `SMOLPBD_CLASS_MIXED_Q16`.
pub type MixedQ16World = world!(smolpbd::Q16, MIXED);
/// The world type of `SMOLPBD_CLASS_SMALL_Q32`.
pub type SmallQ32World = world!(smolpbd::Q32, SMALL);
/// The world type of `SMOLPBD_CLASS_MEDIUM_Q32`.
pub type MediumQ32World = world!(smolpbd::Q32, MEDIUM);
/// The world type of `SMOLPBD_CLASS_RIGID_Q32`.
pub type RigidQ32World = world!(smolpbd::Q32, RIGID);
/// The world type of `SMOLPBD_CLASS_MIXED_Q32`.
pub type MixedQ32World = world!(smolpbd::Q32, MIXED);

/// Class: up to 64 particles, 256 constraints, 128 particle contacts per
/// substep, 8 colliders; f32.
pub const SMOLPBD_CLASS_SMALL: u32 = 1;
/// Class: up to 1024 particles, 8192 constraints, 2048 particle contacts
/// per substep, 16 colliders; f32.
pub const SMOLPBD_CLASS_MEDIUM: u32 = 2;
/// Class: up to 64 bodies, 64 joints, 1024 body contacts per detection, 16
/// colliders; f32.
pub const SMOLPBD_CLASS_RIGID: u32 = 3;
/// Class: up to 256 particles, 1024 constraints, 512 particle contacts,
/// 16 colliders, 16 bodies, 64 joints (particle attachments included),
/// 256 body contacts; f32.
pub const SMOLPBD_CLASS_MIXED: u32 = 4;

/// Class: the capacities of `SMOLPBD_CLASS_SMALL`, Q16.16 (values `smolpbd_q16`).
pub const SMOLPBD_CLASS_SMALL_Q16: u32 = 17;
/// Class: the capacities of `SMOLPBD_CLASS_MEDIUM`, Q16.16.
pub const SMOLPBD_CLASS_MEDIUM_Q16: u32 = 18;
/// Class: the capacities of `SMOLPBD_CLASS_RIGID`, Q16.16.
pub const SMOLPBD_CLASS_RIGID_Q16: u32 = 19;
/// Class: the capacities of `SMOLPBD_CLASS_MIXED`, Q16.16.
pub const SMOLPBD_CLASS_MIXED_Q16: u32 = 20;
/// Class: the capacities of `SMOLPBD_CLASS_SMALL`, Q32.32 (values `smolpbd_q32`).
pub const SMOLPBD_CLASS_SMALL_Q32: u32 = 33;
/// Class: the capacities of `SMOLPBD_CLASS_MEDIUM`, Q32.32.
pub const SMOLPBD_CLASS_MEDIUM_Q32: u32 = 34;
/// Class: the capacities of `SMOLPBD_CLASS_RIGID`, Q32.32.
pub const SMOLPBD_CLASS_RIGID_Q32: u32 = 35;
/// Class: the capacities of `SMOLPBD_CLASS_MIXED`, Q32.32.
pub const SMOLPBD_CLASS_MIXED_Q32: u32 = 36;

/// Alignment every world storage needs, bytes (`_Alignas(SMOLPBD_WORLD_ALIGN)`).
pub const SMOLPBD_WORLD_ALIGN: usize = 8;

// Storage bytes of each class: at least `size_of` the class's `Slot` on
// every target (checked at compile time below; the exact figure of a build
// is `smolpbd_class_get_info`'s `world_bytes`). The 64-bit figures, which
// the tests check exactly on 64-bit hosts; 32-bit targets need 176 bytes
// less (`usize` lengths).
/// Storage bytes of a `SMOLPBD_CLASS_SMALL` world (every target).
pub const SMOLPBD_SMALL_WORLD_BYTES: usize = 24576;
/// Storage bytes of a `SMOLPBD_CLASS_MEDIUM` world (every target).
pub const SMOLPBD_MEDIUM_WORLD_BYTES: usize = 573120;
/// Storage bytes of a `SMOLPBD_CLASS_RIGID` world (every target).
pub const SMOLPBD_RIGID_WORLD_BYTES: usize = 110656;
/// Storage bytes of a `SMOLPBD_CLASS_MIXED` world (every target).
pub const SMOLPBD_MIXED_WORLD_BYTES: usize = 129184;

/// Largest snapshot of a `SMOLPBD_CLASS_SMALL` world, bytes (`World::SNAPSHOT_MAX_BYTES`).
pub const SMOLPBD_SMALL_SNAPSHOT_MAX_BYTES: usize = 15413;
/// Largest snapshot of a `SMOLPBD_CLASS_MEDIUM` world, bytes.
pub const SMOLPBD_MEDIUM_SNAPSHOT_MAX_BYTES: usize = 408725;
/// Largest snapshot of a `SMOLPBD_CLASS_RIGID` world, bytes.
pub const SMOLPBD_RIGID_SNAPSHOT_MAX_BYTES: usize = 18389;
/// Largest snapshot of a `SMOLPBD_CLASS_MIXED` world, bytes.
pub const SMOLPBD_MIXED_SNAPSHOT_MAX_BYTES: usize = 69637;
/// Largest save state of a `SMOLPBD_CLASS_SMALL` world, bytes (`World::SAVE_STATE_MAX_BYTES`).
pub const SMOLPBD_SMALL_SAVE_STATE_MAX_BYTES: usize = 6693;
/// Largest save state of a `SMOLPBD_CLASS_MEDIUM` world, bytes.
pub const SMOLPBD_MEDIUM_SAVE_STATE_MAX_BYTES: usize = 152805;
/// Largest save state of a `SMOLPBD_CLASS_RIGID` world, bytes.
pub const SMOLPBD_RIGID_SAVE_STATE_MAX_BYTES: usize = 9893;
/// Largest save state of a `SMOLPBD_CLASS_MIXED` world, bytes.
pub const SMOLPBD_MIXED_SAVE_STATE_MAX_BYTES: usize = 28981;

/// Storage bytes of a `SMOLPBD_CLASS_SMALL_Q16` world (every target).
pub const SMOLPBD_SMALL_Q16_WORLD_BYTES: usize = 24576;
/// Largest snapshot of a `SMOLPBD_CLASS_SMALL_Q16` world, bytes.
pub const SMOLPBD_SMALL_Q16_SNAPSHOT_MAX_BYTES: usize = 15413;
/// Largest save state of a `SMOLPBD_CLASS_SMALL_Q16` world, bytes.
pub const SMOLPBD_SMALL_Q16_SAVE_STATE_MAX_BYTES: usize = 6693;
/// Storage bytes of a `SMOLPBD_CLASS_MEDIUM_Q16` world (every target).
pub const SMOLPBD_MEDIUM_Q16_WORLD_BYTES: usize = 573120;
/// Largest snapshot of a `SMOLPBD_CLASS_MEDIUM_Q16` world, bytes.
pub const SMOLPBD_MEDIUM_Q16_SNAPSHOT_MAX_BYTES: usize = 408725;
/// Largest save state of a `SMOLPBD_CLASS_MEDIUM_Q16` world, bytes.
pub const SMOLPBD_MEDIUM_Q16_SAVE_STATE_MAX_BYTES: usize = 152805;
/// Storage bytes of a `SMOLPBD_CLASS_RIGID_Q16` world (every target).
pub const SMOLPBD_RIGID_Q16_WORLD_BYTES: usize = 110656;
/// Largest snapshot of a `SMOLPBD_CLASS_RIGID_Q16` world, bytes.
pub const SMOLPBD_RIGID_Q16_SNAPSHOT_MAX_BYTES: usize = 18389;
/// Largest save state of a `SMOLPBD_CLASS_RIGID_Q16` world, bytes.
pub const SMOLPBD_RIGID_Q16_SAVE_STATE_MAX_BYTES: usize = 9893;
/// Storage bytes of a `SMOLPBD_CLASS_MIXED_Q16` world (every target).
pub const SMOLPBD_MIXED_Q16_WORLD_BYTES: usize = 129184;
/// Largest snapshot of a `SMOLPBD_CLASS_MIXED_Q16` world, bytes.
pub const SMOLPBD_MIXED_Q16_SNAPSHOT_MAX_BYTES: usize = 69637;
/// Largest save state of a `SMOLPBD_CLASS_MIXED_Q16` world, bytes.
pub const SMOLPBD_MIXED_Q16_SAVE_STATE_MAX_BYTES: usize = 28981;
/// Storage bytes of a `SMOLPBD_CLASS_SMALL_Q32` world (every target).
pub const SMOLPBD_SMALL_Q32_WORLD_BYTES: usize = 41904;
/// Largest snapshot of a `SMOLPBD_CLASS_SMALL_Q32` world, bytes.
pub const SMOLPBD_SMALL_Q32_SNAPSHOT_MAX_BYTES: usize = 24649;
/// Largest save state of a `SMOLPBD_CLASS_SMALL_Q32` world, bytes.
pub const SMOLPBD_SMALL_Q32_SAVE_STATE_MAX_BYTES: usize = 13209;
/// Storage bytes of a `SMOLPBD_CLASS_MEDIUM_Q32` world (every target).
pub const SMOLPBD_MEDIUM_Q32_WORLD_BYTES: usize = 971696;
/// Largest snapshot of a `SMOLPBD_CLASS_MEDIUM_Q32` world, bytes.
pub const SMOLPBD_MEDIUM_Q32_SNAPSHOT_MAX_BYTES: usize = 630857;
/// Largest save state of a `SMOLPBD_CLASS_MEDIUM_Q32` world, bytes.
pub const SMOLPBD_MEDIUM_Q32_SAVE_STATE_MAX_BYTES: usize = 304473;
/// Storage bytes of a `SMOLPBD_CLASS_RIGID_Q32` world (every target).
pub const SMOLPBD_RIGID_Q32_WORLD_BYTES: usize = 209968;
/// Largest snapshot of a `SMOLPBD_CLASS_RIGID_Q32` world, bytes.
pub const SMOLPBD_RIGID_Q32_SNAPSHOT_MAX_BYTES: usize = 34441;
/// Largest save state of a `SMOLPBD_CLASS_RIGID_Q32` world, bytes.
pub const SMOLPBD_RIGID_Q32_SAVE_STATE_MAX_BYTES: usize = 18969;
/// Storage bytes of a `SMOLPBD_CLASS_MIXED_Q32` world (every target).
pub const SMOLPBD_MIXED_Q32_WORLD_BYTES: usize = 227664;
/// Largest snapshot of a `SMOLPBD_CLASS_MIXED_Q32` world, bytes.
pub const SMOLPBD_MIXED_Q32_SNAPSHOT_MAX_BYTES: usize = 113593;
/// Largest save state of a `SMOLPBD_CLASS_MIXED_Q32` world, bytes.
pub const SMOLPBD_MIXED_Q32_SAVE_STATE_MAX_BYTES: usize = 57321;

/// "SPBW" little-endian: the first word of an initialised world's storage.
pub(crate) const MAGIC: u32 = u32::from_le_bytes(*b"SPBW");

/// A world's storage: header, then the world.
#[repr(C)]
pub(crate) struct Slot<W> {
    pub(crate) magic: u32,
    pub(crate) class: u32,
    pub(crate) world: W,
}

/// The opaque world: C sees `smolpbd_world *`, which points to the
/// caller's storage once `smolpbd_world_init` has made a world in it.
pub struct SmolpbdWorld {
    _opaque: [u8; 0],
}

macro_rules! check_class {
    ($w:ty, $bytes:expr, $snap:expr, $save:expr) => {
        const _: () = assert!(core::mem::size_of::<Slot<$w>>() <= $bytes, "class storage constant too small");
        const _: () = assert!(core::mem::align_of::<Slot<$w>>() <= SMOLPBD_WORLD_ALIGN);
        const _: () = assert!(<$w>::SNAPSHOT_MAX_BYTES <= $snap);
        const _: () = assert!(<$w>::SAVE_STATE_MAX_BYTES <= $save);
    };
}
check_class!(
    SmallWorld,
    SMOLPBD_SMALL_WORLD_BYTES,
    SMOLPBD_SMALL_SNAPSHOT_MAX_BYTES,
    SMOLPBD_SMALL_SAVE_STATE_MAX_BYTES
);
check_class!(
    MediumWorld,
    SMOLPBD_MEDIUM_WORLD_BYTES,
    SMOLPBD_MEDIUM_SNAPSHOT_MAX_BYTES,
    SMOLPBD_MEDIUM_SAVE_STATE_MAX_BYTES
);
check_class!(
    RigidWorld,
    SMOLPBD_RIGID_WORLD_BYTES,
    SMOLPBD_RIGID_SNAPSHOT_MAX_BYTES,
    SMOLPBD_RIGID_SAVE_STATE_MAX_BYTES
);
check_class!(
    MixedWorld,
    SMOLPBD_MIXED_WORLD_BYTES,
    SMOLPBD_MIXED_SNAPSHOT_MAX_BYTES,
    SMOLPBD_MIXED_SAVE_STATE_MAX_BYTES
);

#[cfg(feature = "q16")]
check_class!(
    SmallQ16World,
    SMOLPBD_SMALL_Q16_WORLD_BYTES,
    SMOLPBD_SMALL_Q16_SNAPSHOT_MAX_BYTES,
    SMOLPBD_SMALL_Q16_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q16")]
check_class!(
    MediumQ16World,
    SMOLPBD_MEDIUM_Q16_WORLD_BYTES,
    SMOLPBD_MEDIUM_Q16_SNAPSHOT_MAX_BYTES,
    SMOLPBD_MEDIUM_Q16_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q16")]
check_class!(
    RigidQ16World,
    SMOLPBD_RIGID_Q16_WORLD_BYTES,
    SMOLPBD_RIGID_Q16_SNAPSHOT_MAX_BYTES,
    SMOLPBD_RIGID_Q16_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q16")]
check_class!(
    MixedQ16World,
    SMOLPBD_MIXED_Q16_WORLD_BYTES,
    SMOLPBD_MIXED_Q16_SNAPSHOT_MAX_BYTES,
    SMOLPBD_MIXED_Q16_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q32")]
check_class!(
    SmallQ32World,
    SMOLPBD_SMALL_Q32_WORLD_BYTES,
    SMOLPBD_SMALL_Q32_SNAPSHOT_MAX_BYTES,
    SMOLPBD_SMALL_Q32_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q32")]
check_class!(
    MediumQ32World,
    SMOLPBD_MEDIUM_Q32_WORLD_BYTES,
    SMOLPBD_MEDIUM_Q32_SNAPSHOT_MAX_BYTES,
    SMOLPBD_MEDIUM_Q32_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q32")]
check_class!(
    RigidQ32World,
    SMOLPBD_RIGID_Q32_WORLD_BYTES,
    SMOLPBD_RIGID_Q32_SNAPSHOT_MAX_BYTES,
    SMOLPBD_RIGID_Q32_SAVE_STATE_MAX_BYTES
);
#[cfg(feature = "q32")]
check_class!(
    MixedQ32World,
    SMOLPBD_MIXED_Q32_WORLD_BYTES,
    SMOLPBD_MIXED_Q32_SNAPSHOT_MAX_BYTES,
    SMOLPBD_MIXED_Q32_SAVE_STATE_MAX_BYTES
);

/// Facts of one class: `(size_of Slot, align_of Slot, snapshot max, save state max)`.
pub(crate) fn layout(class: u32) -> Result<(usize, usize, usize, usize), Status> {
    macro_rules! of {
        ($w:ty) => {
            Ok((
                core::mem::size_of::<Slot<$w>>(),
                core::mem::align_of::<Slot<$w>>(),
                <$w>::SNAPSHOT_MAX_BYTES,
                <$w>::SAVE_STATE_MAX_BYTES,
            ))
        };
    }
    match class {
        #[cfg(feature = "class-small")]
        SMOLPBD_CLASS_SMALL => of!(SmallWorld),
        #[cfg(feature = "class-medium")]
        SMOLPBD_CLASS_MEDIUM => of!(MediumWorld),
        #[cfg(feature = "class-rigid")]
        SMOLPBD_CLASS_RIGID => of!(RigidWorld),
        #[cfg(feature = "class-mixed")]
        SMOLPBD_CLASS_MIXED => of!(MixedWorld),
        #[cfg(all(feature = "q16", feature = "class-small"))]
        SMOLPBD_CLASS_SMALL_Q16 => of!(SmallQ16World),
        #[cfg(all(feature = "q16", feature = "class-medium"))]
        SMOLPBD_CLASS_MEDIUM_Q16 => of!(MediumQ16World),
        #[cfg(all(feature = "q16", feature = "class-rigid"))]
        SMOLPBD_CLASS_RIGID_Q16 => of!(RigidQ16World),
        #[cfg(all(feature = "q16", feature = "class-mixed"))]
        SMOLPBD_CLASS_MIXED_Q16 => of!(MixedQ16World),
        #[cfg(all(feature = "q32", feature = "class-small"))]
        SMOLPBD_CLASS_SMALL_Q32 => of!(SmallQ32World),
        #[cfg(all(feature = "q32", feature = "class-medium"))]
        SMOLPBD_CLASS_MEDIUM_Q32 => of!(MediumQ32World),
        #[cfg(all(feature = "q32", feature = "class-rigid"))]
        SMOLPBD_CLASS_RIGID_Q32 => of!(RigidQ32World),
        #[cfg(all(feature = "q32", feature = "class-mixed"))]
        SMOLPBD_CLASS_MIXED_Q32 => of!(MixedQ32World),
        _ => Err(Status::UnknownClass),
    }
}

/// A world of some class, borrowed mutably.
pub(crate) enum AnyMut<'a> {
    #[cfg(feature = "class-small")]
    Small(&'a mut SmallWorld),
    #[cfg(feature = "class-medium")]
    Medium(&'a mut MediumWorld),
    #[cfg(feature = "class-rigid")]
    Rigid(&'a mut RigidWorld),
    #[cfg(feature = "class-mixed")]
    Mixed(&'a mut MixedWorld),
    #[cfg(all(feature = "q16", feature = "class-small"))]
    SmallQ16(&'a mut SmallQ16World),
    #[cfg(all(feature = "q16", feature = "class-medium"))]
    MediumQ16(&'a mut MediumQ16World),
    #[cfg(all(feature = "q16", feature = "class-rigid"))]
    RigidQ16(&'a mut RigidQ16World),
    #[cfg(all(feature = "q16", feature = "class-mixed"))]
    MixedQ16(&'a mut MixedQ16World),
    #[cfg(all(feature = "q32", feature = "class-small"))]
    SmallQ32(&'a mut SmallQ32World),
    #[cfg(all(feature = "q32", feature = "class-medium"))]
    MediumQ32(&'a mut MediumQ32World),
    #[cfg(all(feature = "q32", feature = "class-rigid"))]
    RigidQ32(&'a mut RigidQ32World),
    #[cfg(all(feature = "q32", feature = "class-mixed"))]
    MixedQ32(&'a mut MixedQ32World),
}

/// A world of some class, borrowed shared.
pub(crate) enum AnyRef<'a> {
    #[cfg(feature = "class-small")]
    Small(&'a SmallWorld),
    #[cfg(feature = "class-medium")]
    Medium(&'a MediumWorld),
    #[cfg(feature = "class-rigid")]
    Rigid(&'a RigidWorld),
    #[cfg(feature = "class-mixed")]
    Mixed(&'a MixedWorld),
    #[cfg(all(feature = "q16", feature = "class-small"))]
    SmallQ16(&'a SmallQ16World),
    #[cfg(all(feature = "q16", feature = "class-medium"))]
    MediumQ16(&'a MediumQ16World),
    #[cfg(all(feature = "q16", feature = "class-rigid"))]
    RigidQ16(&'a RigidQ16World),
    #[cfg(all(feature = "q16", feature = "class-mixed"))]
    MixedQ16(&'a MixedQ16World),
    #[cfg(all(feature = "q32", feature = "class-small"))]
    SmallQ32(&'a SmallQ32World),
    #[cfg(all(feature = "q32", feature = "class-medium"))]
    MediumQ32(&'a MediumQ32World),
    #[cfg(all(feature = "q32", feature = "class-rigid"))]
    RigidQ32(&'a RigidQ32World),
    #[cfg(all(feature = "q32", feature = "class-mixed"))]
    MixedQ32(&'a MixedQ32World),
}

/// The class of the world at `w`, after checking the pointer and the header.
///
/// # Safety
/// `w` is NULL or points to at least 8 readable bytes (the header of a
/// world storage; any bytes there are handled).
unsafe fn class_of(w: *const SmolpbdWorld) -> Result<u32, Status> {
    if w.is_null() {
        return Err(Status::NullPointer);
    }
    if !(w as usize).is_multiple_of(SMOLPBD_WORLD_ALIGN) {
        return Err(Status::Misaligned);
    }
    // SAFETY: non-null and aligned (checked), readable by the contract.
    let head = unsafe { core::ptr::read(w as *const [u32; 2]) };
    if head[0] != MAGIC {
        return Err(Status::NotAWorld);
    }
    Ok(head[1])
}

/// The world at `w`, mutably.
///
/// # Safety
/// `w` is NULL or points to storage that `smolpbd_world_init` initialised
/// (or to at least 8 readable bytes that do not start with its magic), and
/// nothing else accesses that world for `'a`.
pub(crate) unsafe fn resolve_mut<'a>(w: *mut SmolpbdWorld) -> Result<AnyMut<'a>, Status> {
    // SAFETY: the caller's contract includes class_of's.
    let class = unsafe { class_of(w) }?;
    // SAFETY: (every arm) the header says `smolpbd_world_init` made a world
    // of this class here, so the storage holds an initialised `Slot` of its
    // world type (aligned: checked in class_of, and init checked the
    // size); the caller guarantees exclusive access for 'a.
    unsafe {
        match class {
            #[cfg(feature = "class-small")]
            SMOLPBD_CLASS_SMALL => Ok(AnyMut::Small(&mut (*(w as *mut Slot<SmallWorld>)).world)),
            #[cfg(feature = "class-medium")]
            SMOLPBD_CLASS_MEDIUM => Ok(AnyMut::Medium(&mut (*(w as *mut Slot<MediumWorld>)).world)),
            #[cfg(feature = "class-rigid")]
            SMOLPBD_CLASS_RIGID => Ok(AnyMut::Rigid(&mut (*(w as *mut Slot<RigidWorld>)).world)),
            #[cfg(feature = "class-mixed")]
            SMOLPBD_CLASS_MIXED => Ok(AnyMut::Mixed(&mut (*(w as *mut Slot<MixedWorld>)).world)),
            #[cfg(all(feature = "q16", feature = "class-small"))]
            SMOLPBD_CLASS_SMALL_Q16 => Ok(AnyMut::SmallQ16(&mut (*(w as *mut Slot<SmallQ16World>)).world)),
            #[cfg(all(feature = "q16", feature = "class-medium"))]
            SMOLPBD_CLASS_MEDIUM_Q16 => Ok(AnyMut::MediumQ16(&mut (*(w as *mut Slot<MediumQ16World>)).world)),
            #[cfg(all(feature = "q16", feature = "class-rigid"))]
            SMOLPBD_CLASS_RIGID_Q16 => Ok(AnyMut::RigidQ16(&mut (*(w as *mut Slot<RigidQ16World>)).world)),
            #[cfg(all(feature = "q16", feature = "class-mixed"))]
            SMOLPBD_CLASS_MIXED_Q16 => Ok(AnyMut::MixedQ16(&mut (*(w as *mut Slot<MixedQ16World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-small"))]
            SMOLPBD_CLASS_SMALL_Q32 => Ok(AnyMut::SmallQ32(&mut (*(w as *mut Slot<SmallQ32World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-medium"))]
            SMOLPBD_CLASS_MEDIUM_Q32 => Ok(AnyMut::MediumQ32(&mut (*(w as *mut Slot<MediumQ32World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-rigid"))]
            SMOLPBD_CLASS_RIGID_Q32 => Ok(AnyMut::RigidQ32(&mut (*(w as *mut Slot<RigidQ32World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-mixed"))]
            SMOLPBD_CLASS_MIXED_Q32 => Ok(AnyMut::MixedQ32(&mut (*(w as *mut Slot<MixedQ32World>)).world)),
            _ => Err(Status::NotAWorld),
        }
    }
}

/// The world at `w`, shared.
///
/// # Safety
/// As [`resolve_mut`], except that other shared readers may coexist.
pub(crate) unsafe fn resolve_ref<'a>(w: *const SmolpbdWorld) -> Result<AnyRef<'a>, Status> {
    // SAFETY: the caller's contract includes class_of's.
    let class = unsafe { class_of(w) }?;
    // SAFETY: (every arm) as in resolve_mut, shared.
    unsafe {
        match class {
            #[cfg(feature = "class-small")]
            SMOLPBD_CLASS_SMALL => Ok(AnyRef::Small(&(*(w as *const Slot<SmallWorld>)).world)),
            #[cfg(feature = "class-medium")]
            SMOLPBD_CLASS_MEDIUM => Ok(AnyRef::Medium(&(*(w as *const Slot<MediumWorld>)).world)),
            #[cfg(feature = "class-rigid")]
            SMOLPBD_CLASS_RIGID => Ok(AnyRef::Rigid(&(*(w as *const Slot<RigidWorld>)).world)),
            #[cfg(feature = "class-mixed")]
            SMOLPBD_CLASS_MIXED => Ok(AnyRef::Mixed(&(*(w as *const Slot<MixedWorld>)).world)),
            #[cfg(all(feature = "q16", feature = "class-small"))]
            SMOLPBD_CLASS_SMALL_Q16 => Ok(AnyRef::SmallQ16(&(*(w as *const Slot<SmallQ16World>)).world)),
            #[cfg(all(feature = "q16", feature = "class-medium"))]
            SMOLPBD_CLASS_MEDIUM_Q16 => Ok(AnyRef::MediumQ16(&(*(w as *const Slot<MediumQ16World>)).world)),
            #[cfg(all(feature = "q16", feature = "class-rigid"))]
            SMOLPBD_CLASS_RIGID_Q16 => Ok(AnyRef::RigidQ16(&(*(w as *const Slot<RigidQ16World>)).world)),
            #[cfg(all(feature = "q16", feature = "class-mixed"))]
            SMOLPBD_CLASS_MIXED_Q16 => Ok(AnyRef::MixedQ16(&(*(w as *const Slot<MixedQ16World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-small"))]
            SMOLPBD_CLASS_SMALL_Q32 => Ok(AnyRef::SmallQ32(&(*(w as *const Slot<SmallQ32World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-medium"))]
            SMOLPBD_CLASS_MEDIUM_Q32 => Ok(AnyRef::MediumQ32(&(*(w as *const Slot<MediumQ32World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-rigid"))]
            SMOLPBD_CLASS_RIGID_Q32 => Ok(AnyRef::RigidQ32(&(*(w as *const Slot<RigidQ32World>)).world)),
            #[cfg(all(feature = "q32", feature = "class-mixed"))]
            SMOLPBD_CLASS_MIXED_Q32 => Ok(AnyRef::MixedQ32(&(*(w as *const Slot<MixedQ32World>)).world)),
            _ => Err(Status::NotAWorld),
        }
    }
}

/// Runs `$body` (a block evaluating to `Result<(), Status>`, in which `$x`
/// is the concrete `&mut World` of the world's class) for a world whose
/// class is one of `[Variant (cfg), ...]`, and returns its [`Status`];
/// a world of another class is `WrongScalar`. The body is expanded once
/// per class.
macro_rules! dispatch {
    ($resolve:ident, $any:ident, $w:expr, |$x:ident| $body:block, [$($v:ident ($($cfg:tt)*)),* $(,)?]) => {{
        // SAFETY: the function's C contract (ffi/README.md "Storage and safety"):
        // `$w` is NULL or a world pointer from smolpbd_world_init, used by
        // one call at a time.
        match unsafe { $crate::class::$resolve($w) } {
            Err(e) => e,
            $(
                #[cfg($($cfg)*)]
                Ok($crate::class::$any::$v($x)) => $crate::status::Status::of((|| $body)()),
            )*
            #[allow(unreachable_patterns)]
            Ok(_) => $crate::status::Status::WrongScalar,
        }
    }};
}

/// [`dispatch!`] over every class, mutably (the calls that take no scalar value).
macro_rules! world_mut {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_mut,
            AnyMut,
            $w,
            |$x| $body,
            [
                Small(feature = "class-small"),
                Medium(feature = "class-medium"),
                Rigid(feature = "class-rigid"),
                Mixed(feature = "class-mixed"),
                SmallQ16(all(feature = "q16", feature = "class-small")),
                MediumQ16(all(feature = "q16", feature = "class-medium")),
                RigidQ16(all(feature = "q16", feature = "class-rigid")),
                MixedQ16(all(feature = "q16", feature = "class-mixed")),
                SmallQ32(all(feature = "q32", feature = "class-small")),
                MediumQ32(all(feature = "q32", feature = "class-medium")),
                RigidQ32(all(feature = "q32", feature = "class-rigid")),
                MixedQ32(all(feature = "q32", feature = "class-mixed"))
            ]
        )
    };
}
/// [`world_mut!`] for calls that only read the world.
macro_rules! world_ref {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_ref,
            AnyRef,
            $w,
            |$x| $body,
            [
                Small(feature = "class-small"),
                Medium(feature = "class-medium"),
                Rigid(feature = "class-rigid"),
                Mixed(feature = "class-mixed"),
                SmallQ16(all(feature = "q16", feature = "class-small")),
                MediumQ16(all(feature = "q16", feature = "class-medium")),
                RigidQ16(all(feature = "q16", feature = "class-rigid")),
                MixedQ16(all(feature = "q16", feature = "class-mixed")),
                SmallQ32(all(feature = "q32", feature = "class-small")),
                MediumQ32(all(feature = "q32", feature = "class-medium")),
                RigidQ32(all(feature = "q32", feature = "class-rigid")),
                MixedQ32(all(feature = "q32", feature = "class-mixed"))
            ]
        )
    };
}
/// [`dispatch!`] over the f32 classes, mutably (any other class: `WrongScalar`).
macro_rules! world_mut_f32 {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_mut,
            AnyMut,
            $w,
            |$x| $body,
            [
                Small(feature = "class-small"),
                Medium(feature = "class-medium"),
                Rigid(feature = "class-rigid"),
                Mixed(feature = "class-mixed")
            ]
        )
    };
}
/// [`world_mut_f32!`], shared.
macro_rules! world_ref_f32 {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_ref,
            AnyRef,
            $w,
            |$x| $body,
            [
                Small(feature = "class-small"),
                Medium(feature = "class-medium"),
                Rigid(feature = "class-rigid"),
                Mixed(feature = "class-mixed")
            ]
        )
    };
}
/// [`dispatch!`] over the Q16.16 classes, mutably.
#[cfg(feature = "q16")]
macro_rules! world_mut_q16 {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_mut,
            AnyMut,
            $w,
            |$x| $body,
            [
                SmallQ16(all(feature = "q16", feature = "class-small")),
                MediumQ16(all(feature = "q16", feature = "class-medium")),
                RigidQ16(all(feature = "q16", feature = "class-rigid")),
                MixedQ16(all(feature = "q16", feature = "class-mixed"))
            ]
        )
    };
}
/// [`world_mut_q16!`], shared.
#[cfg(feature = "q16")]
macro_rules! world_ref_q16 {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_ref,
            AnyRef,
            $w,
            |$x| $body,
            [
                SmallQ16(all(feature = "q16", feature = "class-small")),
                MediumQ16(all(feature = "q16", feature = "class-medium")),
                RigidQ16(all(feature = "q16", feature = "class-rigid")),
                MixedQ16(all(feature = "q16", feature = "class-mixed"))
            ]
        )
    };
}
/// [`dispatch!`] over the Q32.32 classes, mutably.
#[cfg(feature = "q32")]
macro_rules! world_mut_q32 {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_mut,
            AnyMut,
            $w,
            |$x| $body,
            [
                SmallQ32(all(feature = "q32", feature = "class-small")),
                MediumQ32(all(feature = "q32", feature = "class-medium")),
                RigidQ32(all(feature = "q32", feature = "class-rigid")),
                MixedQ32(all(feature = "q32", feature = "class-mixed"))
            ]
        )
    };
}
/// [`world_mut_q32!`], shared.
#[cfg(feature = "q32")]
macro_rules! world_ref_q32 {
    ($w:expr, |$x:ident| $body:block) => {
        $crate::class::dispatch!(
            resolve_ref,
            AnyRef,
            $w,
            |$x| $body,
            [
                SmallQ32(all(feature = "q32", feature = "class-small")),
                MediumQ32(all(feature = "q32", feature = "class-medium")),
                RigidQ32(all(feature = "q32", feature = "class-rigid")),
                MixedQ32(all(feature = "q32", feature = "class-mixed"))
            ]
        )
    };
}

pub(crate) use {dispatch, world_mut, world_mut_f32, world_ref, world_ref_f32};
#[cfg(feature = "q16")]
pub(crate) use {world_mut_q16, world_ref_q16};
#[cfg(feature = "q32")]
pub(crate) use {world_mut_q32, world_ref_q32};

/// The scalar of `class` (`SMOLPBD_CLASS_*`: 1–4 f32, 17–20 Q16.16,
/// 33–36 Q32.32).
pub(crate) fn scalar_of(class: u32) -> ScalarKind {
    match class >> 4 {
        1 => ScalarKind::Q16_16,
        2 => ScalarKind::Q32_32,
        _ => ScalarKind::F32,
    }
}

/// Configures zeroed storage `mem` as a world of `class` (one of the
/// scalar's; sizes and alignment checked by the caller).
macro_rules! init_fn {
    ($name:ident, $r:ty, [$(($($cfg:tt)*) $c:ident => $w:ty),* $(,)?]) => {
        #[allow(unused_variables)]
        pub(crate) fn $name(mem: *mut core::ffi::c_void, class: u32, cfg: WorldConfig<$r>) {
            match class {
                $(
                    #[cfg($($cfg)*)]
                    $c => {
                        // SAFETY: see smolpbd_world_init: zeroed (all-zero
                        // bytes are a valid Slot), aligned, large enough,
                        // exclusively ours.
                        let slot = unsafe { &mut *(mem as *mut Slot<$w>) };
                        // Cannot fail: `cfg` was validated.
                        let _ = slot.world.reset(cfg);
                        slot.class = class;
                        slot.magic = MAGIC;
                    }
                )*
                _ => {}
            }
        }
    };
}
init_fn!(init_f32, f32, [
    (feature = "class-small") SMOLPBD_CLASS_SMALL => SmallWorld,
    (feature = "class-medium") SMOLPBD_CLASS_MEDIUM => MediumWorld,
    (feature = "class-rigid") SMOLPBD_CLASS_RIGID => RigidWorld,
    (feature = "class-mixed") SMOLPBD_CLASS_MIXED => MixedWorld,
]);
#[cfg(feature = "q16")]
init_fn!(init_q16, smolpbd::Q16, [
    (feature = "class-small") SMOLPBD_CLASS_SMALL_Q16 => SmallQ16World,
    (feature = "class-medium") SMOLPBD_CLASS_MEDIUM_Q16 => MediumQ16World,
    (feature = "class-rigid") SMOLPBD_CLASS_RIGID_Q16 => RigidQ16World,
    (feature = "class-mixed") SMOLPBD_CLASS_MIXED_Q16 => MixedQ16World,
]);
#[cfg(feature = "q32")]
init_fn!(init_q32, smolpbd::Q32, [
    (feature = "class-small") SMOLPBD_CLASS_SMALL_Q32 => SmallQ32World,
    (feature = "class-medium") SMOLPBD_CLASS_MEDIUM_Q32 => MediumQ32World,
    (feature = "class-rigid") SMOLPBD_CLASS_RIGID_Q32 => RigidQ32World,
    (feature = "class-mixed") SMOLPBD_CLASS_MIXED_Q32 => MixedQ32World,
]);
