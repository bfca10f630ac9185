//! The error type of every fallible API call.
//!
//! On `Err` nothing changed: the world's [`crate::World::state_hash`] is the
//! same before and after the call.

use core::fmt;

/// What a user can get wrong when calling the API.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// A value was NaN or infinite.
    NonFinite,
    /// A mass was zero, negative or NaN (use an inverse mass of 0 for a
    /// static or kinematic particle), or an inverse mass was negative.
    InvalidMass,
    /// A radius, length, extent or other size was negative (or zero where
    /// it must be positive).
    InvalidSize,
    /// A stiffness was outside `[0, 1]` (or a compliance was negative).
    InvalidStiffness,
    /// A handle refers to an item that was removed (generation mismatch).
    StaleHandle,
    /// A handle's index is outside the world's capacity or storage.
    InvalidHandle,
    /// The fixed-capacity storage for this kind of item is full.
    CapacityFull,
    /// The rest configuration is degenerate: a zero-length bending edge, a
    /// zero-area triangle, a zero-volume tetrahedron, or repeated particles.
    DegenerateRestShape,
    /// The same particle appears twice where distinct particles are needed.
    DuplicateParticle,
    /// A configuration field is out of its documented range.
    InvalidConfig,
    /// The operation does not apply to this item (for example moving the
    /// target of a constraint that is not an attachment).
    WrongKind,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Error::NonFinite => "value is NaN or infinite",
            Error::InvalidMass => "mass must be positive and finite (inverse mass non-negative)",
            Error::InvalidSize => "size is negative, zero or out of range",
            Error::InvalidStiffness => "stiffness must be in [0, 1] and compliance non-negative",
            Error::StaleHandle => "handle refers to a removed item",
            Error::InvalidHandle => "handle index is out of range",
            Error::CapacityFull => "fixed capacity is full",
            Error::DegenerateRestShape => "rest configuration is degenerate",
            Error::DuplicateParticle => "the same particle is used twice",
            Error::InvalidConfig => "configuration field out of range",
            Error::WrongKind => "operation does not apply to this kind of item",
        };
        f.write_str(s)
    }
}

impl core::error::Error for Error {}

/// Shorthand for results of the world API.
pub type Result<T> = core::result::Result<T, Error>;
