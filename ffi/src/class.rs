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
use smolpbd::{world, Capacities};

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
            _ => Err(Status::NotAWorld),
        }
    }
}

/// Runs `$body` (a block evaluating to `Result<(), Status>`, in which `$x`
/// is the concrete `&mut World` of the world's class) and returns its
/// [`Status`]. The body is expanded once per class.
macro_rules! world_mut {
    ($w:expr, |$x:ident| $body:block) => {{
        // SAFETY: the function's C contract (ffi/README.md "Storage and safety"):
        // `$w` is NULL or a world pointer from smolpbd_world_init, used by
        // one call at a time.
        match unsafe { $crate::class::resolve_mut($w) } {
            Err(e) => e,
            #[cfg(feature = "class-small")]
            Ok($crate::class::AnyMut::Small($x)) => $crate::status::Status::of((|| $body)()),
            #[cfg(feature = "class-medium")]
            Ok($crate::class::AnyMut::Medium($x)) => $crate::status::Status::of((|| $body)()),
            #[cfg(feature = "class-rigid")]
            Ok($crate::class::AnyMut::Rigid($x)) => $crate::status::Status::of((|| $body)()),
            #[cfg(feature = "class-mixed")]
            Ok($crate::class::AnyMut::Mixed($x)) => $crate::status::Status::of((|| $body)()),
        }
    }};
}

/// [`world_mut!`] for calls that only read the world.
macro_rules! world_ref {
    ($w:expr, |$x:ident| $body:block) => {{
        // SAFETY: as in world_mut!.
        match unsafe { $crate::class::resolve_ref($w) } {
            Err(e) => e,
            #[cfg(feature = "class-small")]
            Ok($crate::class::AnyRef::Small($x)) => $crate::status::Status::of((|| $body)()),
            #[cfg(feature = "class-medium")]
            Ok($crate::class::AnyRef::Medium($x)) => $crate::status::Status::of((|| $body)()),
            #[cfg(feature = "class-rigid")]
            Ok($crate::class::AnyRef::Rigid($x)) => $crate::status::Status::of((|| $body)()),
            #[cfg(feature = "class-mixed")]
            Ok($crate::class::AnyRef::Mixed($x)) => $crate::status::Status::of((|| $body)()),
        }
    }};
}

pub(crate) use {world_mut, world_ref};
