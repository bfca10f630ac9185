//! Shared by the integration tests that include it.
pub mod alloc;
pub mod peer;
pub mod snap;
