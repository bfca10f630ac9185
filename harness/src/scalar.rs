//! The `--scalar` choice and the dispatch from it to generic code.

use clap::ValueEnum;

/// Which scalar the scenes run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScalarArg {
    /// IEEE-754 binary32 through libm.
    F32,
    /// Q16.16 fixed point (`smolpbd::Q16`).
    Q16,
    /// Q32.32 fixed point (`smolpbd::Q32`).
    Q32,
}

impl ScalarArg {
    /// The spelling used in reports and on the command line.
    pub fn label(self) -> &'static str {
        match self {
            ScalarArg::F32 => "f32",
            ScalarArg::Q16 => "q16",
            ScalarArg::Q32 => "q32",
        }
    }
}

/// Calls `$f::<R>($args...)` with the Rust scalar type for `$scalar`
/// (a new scalar gets one more arm here and in [`ScalarArg`]).
#[macro_export]
macro_rules! with_scalar {
    ($scalar:expr, $f:ident ( $($args:expr),* )) => {
        match $scalar {
            $crate::scalar::ScalarArg::F32 => $f::<f32>($($args),*),
            $crate::scalar::ScalarArg::Q16 => $f::<smolpbd::Q16>($($args),*),
            $crate::scalar::ScalarArg::Q32 => $f::<smolpbd::Q32>($($args),*),
        }
    };
}
