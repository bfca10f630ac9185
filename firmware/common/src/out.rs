//! The output of every target without `core::fmt`: a byte sink ([`Out`]), the fields of a line
//! ([`Field`]: strings, decimal integers, [`Hex`]) and the macros [`out!`](crate::out) and
//! [`outln!`](crate::outln) that put them one after the other.
//!
//! Why not `write!`: `core::fmt` (`fmt::write`, `Formatter::pad`/`pad_integral`, the integer
//! `Display`/`LowerHex` impls, their digit tables and the 64-bit division they call) is ~3 KB of
//! flash, too much for the Cortex-M4F's chain + cloth flash budget build (firmware/README.md). The line
//! format needs only strings, unsigned decimals and zero-padded lower-case hex, which these
//! writers print exactly as `{}` and `{:0Nx}` do.

/// Where the lines go (semihosting, a UART, stdout).
pub trait Out {
    /// Appends `bytes` (ASCII in practice; a panic message may hold any UTF-8).
    fn put(&mut self, bytes: &[u8]);
}

/// One field of a line: how it prints itself.
pub trait Field {
    /// Appends this field to `out`.
    fn put_to(&self, out: &mut dyn Out);
}

impl Field for str {
    fn put_to(&self, out: &mut dyn Out) {
        out.put(self.as_bytes());
    }
}

impl<T: Field + ?Sized> Field for &T {
    fn put_to(&self, out: &mut dyn Out) {
        (**self).put_to(out);
    }
}

/// `n / 10` and `n % 10` in 16-bit steps of 32-bit arithmetic: long division by a one-digit
/// divisor, so that printing a `u64` links no 64-bit division routine (`__aeabi_uldivmod`,
/// ~1 KB on 32-bit Arm). Each step divides `r * 2^16 + limb < 10 * 2^16`.
fn div10(n: u64) -> (u64, u32) {
    let (mut q, mut r) = (0u64, 0u32);
    for shift in [48u32, 32, 16, 0] {
        let cur = (r << 16) | ((n >> shift) as u32 & 0xFFFF);
        q |= u64::from(cur / 10) << shift;
        r = cur % 10;
    }
    (q, r)
}

/// Appends `n` in decimal, no padding (as `{}` prints it).
pub fn put_dec(out: &mut dyn Out, mut n: u64) {
    let mut buf = [0u8; 20]; // u64::MAX has 20 digits
    let mut used = 0;
    for slot in buf.iter_mut().rev() {
        let (q, r) = div10(n);
        *slot = b'0' + r as u8;
        used += 1;
        n = q;
        if n == 0 {
            break;
        }
    }
    out.put(buf.get(buf.len() - used..).unwrap_or(&[]));
}

impl Field for u64 {
    fn put_to(&self, out: &mut dyn Out) {
        put_dec(out, *self);
    }
}

impl Field for u32 {
    fn put_to(&self, out: &mut dyn Out) {
        put_dec(out, u64::from(*self));
    }
}

impl Field for usize {
    fn put_to(&self, out: &mut dyn Out) {
        put_dec(out, *self as u64);
    }
}

/// `Hex(value, digits)`: lower-case hex, zero-padded to at least `digits` digits (as `{:0Nx}`
/// prints it; `Hex(v, 1)` is `{:x}`).
#[derive(Clone, Copy)]
pub struct Hex(pub u64, pub usize);

impl Field for Hex {
    fn put_to(&self, out: &mut dyn Out) {
        let Hex(v, digits) = *self;
        const N: usize = 16;
        let mut buf = [0u8; N];
        let mut start = N;
        for (i, slot) in buf.iter_mut().enumerate() {
            let nibble = (v >> (60 - 4 * i)) & 0xF;
            *slot = b"0123456789abcdef"[nibble as usize];
            // The first digit printed: the highest non-zero nibble, or the padding width.
            if start == N && (nibble != 0 || N - i <= digits.max(1)) {
                start = i;
            }
        }
        out.put(buf.get(start..).unwrap_or(&[]));
    }
}

/// `out!(out, field, field, ...)`: appends the fields ([`Field`]: `&str`, `u32`, `u64`, `usize`,
/// [`Hex`]) to `out` (a `&mut dyn Out`, or `&mut` a writer).
#[macro_export]
macro_rules! out {
    ($out:expr $(, $field:expr)* $(,)?) => {{
        let o: &mut dyn $crate::Out = $out;
        $( $crate::Field::put_to(&$field, o); )*
    }};
}

/// `outln!(out, field, ...)`: [`out!`](crate::out) and a `\n`.
#[macro_export]
macro_rules! outln {
    ($out:expr $(, $field:expr)* $(,)?) => {{
        let o: &mut dyn $crate::Out = $out;
        $( $crate::Field::put_to(&$field, o); )*
        $crate::end_line(o);
    }};
}

/// Ends a line: `\n` (one out-of-line call at each of the runner's lines instead of a `put`
/// with its arguments: flash).
#[inline(never)]
pub fn end_line(out: &mut dyn Out) {
    out.put(b"\n");
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::{Field, Hex, Out};
    use std::format;
    use std::string::String;
    use std::vec::Vec;

    struct Buf(Vec<u8>);
    impl Out for Buf {
        fn put(&mut self, bytes: &[u8]) {
            self.0.extend_from_slice(bytes);
        }
    }
    fn show(f: &dyn Field) -> String {
        let mut b = Buf(Vec::new());
        f.put_to(&mut b);
        String::from_utf8(b.0).unwrap()
    }

    /// The writers print exactly what `core::fmt` prints (the matrix compares the lines of
    /// targets built before and after the change).
    #[test]
    fn decimal_and_hex_match_core_fmt() {
        let values = [
            0u64,
            1,
            9,
            10,
            99,
            100,
            65_535,
            65_536,
            655_359,
            4_294_967_295,
            4_294_967_296,
            1 << 53,
            10_000_000_000_000_000_000,
            u64::MAX - 1,
            u64::MAX,
            0x5afe_c0de_0000_0001,
        ];
        for &v in &values {
            assert_eq!(show(&v), format!("{v}"), "decimal {v}");
            assert_eq!(show(&Hex(v, 16)), format!("{v:016x}"), "hex16 {v}");
            assert_eq!(show(&Hex(v, 8)), format!("{v:08x}"), "hex8 {v}");
            assert_eq!(show(&Hex(v, 1)), format!("{v:x}"), "hex {v}");
            let w = v as u32;
            assert_eq!(show(&w), format!("{w}"), "u32 {w}");
        }
        assert_eq!(show(&"hash"), "hash");
    }

    #[test]
    fn macros_put_fields_in_order_and_end_the_line() {
        let mut b = Buf(Vec::new());
        crate::outln!(&mut b, "hash ", "chain", " ", 60u32, " ", Hex(0xab, 16));
        crate::out!(&mut b, "x", 5usize);
        assert_eq!(String::from_utf8(b.0).unwrap(), "hash chain 60 00000000000000ab\nx5");
    }
}
