//! The status code every function returns.

use smolpbd::{Error, RestoreError, SnapshotError};

/// What a call did: `SMOLPBD_STATUS_OK`, or why it changed nothing.
///
/// Codes 1–31 mirror `smolpbd::Error` (an invalid argument), 32–63
/// `smolpbd::RestoreError` (bytes a restore or a load rejected; a value
/// that fails an API check inside them is reported with the code of that
/// check, 1–31), 64 and up are the C boundary's own. On any code but
/// `SMOLPBD_STATUS_OK` the world and every output are unchanged, except
/// that `SMOLPBD_STATUS_BUFFER_TOO_SMALL` stores the bytes needed in the
/// call's size output.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Success.
    Ok = 0,
    /// A value was NaN or infinite.
    NonFinite = 1,
    /// A mass was zero, negative or not finite, or an inverse mass negative.
    InvalidMass = 2,
    /// A radius, length, extent or other size was out of range (or a
    /// quaternion not of unit length).
    InvalidSize = 3,
    /// A stiffness was outside `[0, 1]` (or a damping negative).
    InvalidStiffness = 4,
    /// The handle's item was removed (its generation is old).
    StaleHandle = 5,
    /// The handle's index is outside the world's storage.
    InvalidHandle = 6,
    /// The class's capacity for this kind of item is full (a particle-only
    /// class has no room for bodies or joints at all).
    CapacityFull = 7,
    /// A degenerate rest shape (zero-length edge, zero-area triangle,
    /// zero-volume tetrahedron).
    DegenerateRestShape = 8,
    /// The same particle twice where distinct ones are needed.
    DuplicateParticle = 9,
    /// A configuration field is out of its documented range.
    InvalidConfig = 10,
    /// The call does not apply to this kind of item (e.g. the hinge motor of
    /// a ball joint, the kinematic target of a particle with mass).
    WrongKind = 11,
    /// The bytes end before the data they announce.
    Truncated = 32,
    /// Bytes after the end of the data.
    TrailingBytes = 33,
    /// Not a smolpbd snapshot or save state (bad magic).
    BadMagic = 34,
    /// A format version this library does not read.
    UnsupportedVersion = 35,
    /// Written by a world of another class, scalar or library version.
    LayoutMismatch = 36,
    /// The snapshot's CRC-32 does not match: the bytes were damaged.
    ChecksumMismatch = 37,
    /// An enum tag, flag set or boolean byte has no meaning.
    InvalidTag = 38,
    /// More slots than the class's capacity.
    CapacityExceeded = 39,
    /// A constraint names a particle slot beyond the stored particles.
    IndexOutOfRange = 40,
    /// A constraint names a removed particle.
    DeadParticle = 41,
    /// A joint names a removed or missing body.
    DeadBody = 42,
    /// A removed slot carries state.
    DeadSlotNotEmpty = 43,
    /// A save state of another topology: items were added or removed (or
    /// the world restored or reset) since it was saved.
    TopologyChanged = 44,
    /// A required pointer argument was NULL.
    NullPointer = 64,
    /// The caller's buffer is smaller than the bytes needed (stored in the
    /// call's size output).
    BufferTooSmall = 65,
    /// A pointer is not aligned for its type (world storage:
    /// `SMOLPBD_WORLD_ALIGN`).
    Misaligned = 66,
    /// The world pointer does not point to a world made by
    /// `smolpbd_world_init` (or the world was ended with
    /// `smolpbd_world_end`).
    NotAWorld = 67,
    /// The class number is not one of `smolpbd_class`, or its class was not
    /// built into this library (Cargo features `class-*`).
    UnknownClass = 68,
    /// An enum-valued argument (shape, joint kind, motor kind, distance kind)
    /// or a flag has no meaning.
    InvalidArgument = 69,
    /// The world's class has another scalar than the call's values (an f32
    /// call on a Q16.16 world, a `_q16` call on an f32 world, ...).
    WrongScalar = 70,
    /// An error this version of the bindings does not know (a newer core).
    Unknown = 127,
}

impl From<Error> for Status {
    fn from(e: Error) -> Self {
        match e {
            Error::NonFinite => Status::NonFinite,
            Error::InvalidMass => Status::InvalidMass,
            Error::InvalidSize => Status::InvalidSize,
            Error::InvalidStiffness => Status::InvalidStiffness,
            Error::StaleHandle => Status::StaleHandle,
            Error::InvalidHandle => Status::InvalidHandle,
            Error::CapacityFull => Status::CapacityFull,
            Error::DegenerateRestShape => Status::DegenerateRestShape,
            Error::DuplicateParticle => Status::DuplicateParticle,
            Error::InvalidConfig => Status::InvalidConfig,
            Error::WrongKind => Status::WrongKind,
            _ => Status::Unknown,
        }
    }
}

impl From<RestoreError> for Status {
    fn from(e: RestoreError) -> Self {
        match e {
            RestoreError::Truncated => Status::Truncated,
            RestoreError::TrailingBytes => Status::TrailingBytes,
            RestoreError::BadMagic => Status::BadMagic,
            RestoreError::UnsupportedVersion => Status::UnsupportedVersion,
            RestoreError::LayoutMismatch => Status::LayoutMismatch,
            RestoreError::ChecksumMismatch => Status::ChecksumMismatch,
            RestoreError::NonFinite => Status::NonFinite,
            RestoreError::InvalidTag => Status::InvalidTag,
            RestoreError::CapacityExceeded => Status::CapacityExceeded,
            RestoreError::IndexOutOfRange => Status::IndexOutOfRange,
            RestoreError::DeadParticle => Status::DeadParticle,
            RestoreError::DeadBody => Status::DeadBody,
            RestoreError::DeadSlotNotEmpty => Status::DeadSlotNotEmpty,
            RestoreError::TopologyChanged => Status::TopologyChanged,
            RestoreError::Invalid(e) => e.into(),
            _ => Status::Unknown,
        }
    }
}

impl From<SnapshotError> for Status {
    fn from(e: SnapshotError) -> Self {
        match e {
            SnapshotError::BufferTooSmall { .. } => Status::BufferTooSmall,
            _ => Status::Unknown,
        }
    }
}

impl Status {
    /// `Ok` for `Ok(())`, the error's code otherwise.
    pub(crate) fn of(r: Result<(), Status>) -> Self {
        match r {
            Ok(()) => Status::Ok,
            Err(s) => s,
        }
    }
}
