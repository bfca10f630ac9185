//! Shared by the integration tests that include it.
pub mod alloc;
pub mod peer;
pub mod snap;

/// `#[test]`s `f32`, `q16` and `q32` in a module named after the generic check.
macro_rules! per_scalar_tests {
    ($($check:ident),* $(,)?) => {$(
        mod $check {
            #[test]
            fn f32() {
                super::$check::<f32>();
            }
            #[test]
            fn q16() {
                super::$check::<smolpbd::Q16>();
            }
            #[test]
            fn q32() {
                super::$check::<smolpbd::Q32>();
            }
        }
    )*};
}
pub(crate) use per_scalar_tests as per_scalar;

/// A heap world built from zeroed memory, never on the stack.
///
/// Sound because every all-zero `World` is the value `World::zeroed()` (a
/// documented guarantee of the crate, checked by
/// `storage::zeroed_heap_memory_is_the_zeroed_world`). (`alloc_zeroed` rather
/// than `Box::new_zeroed`, which needs Rust 1.92.)
pub(crate) fn boxed_zeroed<W>() -> Box<W> {
    use std::alloc::{alloc_zeroed, handle_alloc_error, Layout};
    let layout = Layout::new::<W>();
    assert!(layout.size() > 0);
    // SAFETY: the layout is `W`'s and not zero-sized; the memory is zeroed,
    // and `W` is a `smolpbd::World`, whose all-zero bit pattern is a valid
    // value (`World::zeroed`: lengths 0, scalars 0, `MaybeUninit` slot
    // buffers); `Box::from_raw` takes ownership of the global allocation.
    unsafe {
        let ptr = alloc_zeroed(layout).cast::<W>();
        if ptr.is_null() {
            handle_alloc_error(layout);
        }
        Box::from_raw(ptr)
    }
}
