//! Checked access to the pointers C passes in: NULL is
//! [`Status::NullPointer`], a misaligned pointer [`Status::Misaligned`], a
//! length beyond `isize::MAX` [`Status::InvalidArgument`]. What cannot be checked (that a non-NULL
//! pointer points to memory of the right size) is the caller's contract
//! (ffi/README.md "Storage and safety").

use crate::status::Status;

/// Reads the C struct at `p`.
///
/// # Safety
/// `p` is NULL or points to a readable, initialised `T`.
pub(crate) unsafe fn read<T: Copy>(p: *const T) -> Result<T, Status> {
    if p.is_null() {
        return Err(Status::NullPointer);
    }
    if !p.is_aligned() {
        return Err(Status::Misaligned);
    }
    // SAFETY: non-null, aligned (checked) and readable (the contract); every
    // `T` read here is a struct of floats and integers, valid for any bytes.
    Ok(unsafe { core::ptr::read(p) })
}

/// An output pointer that was checked; [`Out::put`] writes it once the call
/// has succeeded (so on error every output is unchanged).
pub(crate) struct Out<T>(*mut T);

/// Checks the output pointer `p`.
pub(crate) fn out<T>(p: *mut T) -> Result<Out<T>, Status> {
    if p.is_null() {
        return Err(Status::NullPointer);
    }
    if !p.is_aligned() {
        return Err(Status::Misaligned);
    }
    Ok(Out(p))
}

/// Checks an output pointer that may be NULL (the caller does not want it).
pub(crate) fn out_opt<T>(p: *mut T) -> Result<Option<Out<T>>, Status> {
    if p.is_null() {
        Ok(None)
    } else {
        out(p).map(Some)
    }
}

impl<T> Out<T> {
    /// Writes `v`.
    pub(crate) fn put(self, v: T) {
        // SAFETY: non-null and aligned (checked by `out`); writable by the C
        // contract of every function that takes an output pointer. `T` is a
        // plain C type with no destructor, so nothing is dropped.
        unsafe { core::ptr::write(self.0, v) }
    }
}

/// The `len` bytes at `p` (NULL is allowed when `len` is 0).
///
/// # Safety
/// `p` is NULL or points to `len` readable bytes that nothing writes during
/// the call.
pub(crate) unsafe fn bytes<'a>(p: *const u8, len: usize) -> Result<&'a [u8], Status> {
    if len == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Status::NullPointer);
    }
    if len > isize::MAX as usize {
        return Err(Status::InvalidArgument);
    }
    // SAFETY: non-null, `len ≤ isize::MAX`, readable and not written during
    // the call (the contract); bytes need no alignment.
    Ok(unsafe { core::slice::from_raw_parts(p, len) })
}

/// The `len` bytes at `p`, writable (NULL is allowed when `len` is 0).
///
/// # Safety
/// `p` is NULL or points to `len` writable bytes that nothing else accesses
/// during the call, and that do not overlap the world.
pub(crate) unsafe fn bytes_mut<'a>(p: *mut u8, len: usize) -> Result<&'a mut [u8], Status> {
    if len == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Status::NullPointer);
    }
    if len > isize::MAX as usize {
        return Err(Status::InvalidArgument);
    }
    // SAFETY: as in `bytes`, and exclusively ours for the call.
    Ok(unsafe { core::slice::from_raw_parts_mut(p, len) })
}
