//! The `--scalar` choice and the dispatch from it to generic code.

use clap::ValueEnum;

/// Which scalar the scenes run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScalarArg {
    /// IEEE-754 binary32 through libm.
    F32,
    /// Q16.16 fixed point (not in the core yet).
    Q16,
    /// Q32.32 fixed point (not in the core yet).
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

/// Calls `$f::<R>($args...)` with the Rust scalar type for `$scalar`, or
/// evaluates to an `Err(String)` for a scalar the core does not have yet.
/// To wire in a new scalar, replace its `Err` arm with a call like the f32
/// one (e.g. `ScalarArg::Q16 => Ok($f::<smolpbd::Q16>($($args),*))`).
#[macro_export]
macro_rules! with_scalar {
    ($scalar:expr, $f:ident ( $($args:expr),* )) => {
        match $scalar {
            $crate::scalar::ScalarArg::F32 => Ok($f::<f32>($($args),*)),
            other => Err(format!("scalar {} is not available in this build of smolpbd yet", other.label())),
        }
    };
}
