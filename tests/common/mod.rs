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
