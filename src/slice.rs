//! Panic-free slice access for the solver (see `panic-never/README.md`).
//!
//! Particle and body indices are validated when a constraint, contact or
//! joint is created, but that invariant lives across calls, where the
//! optimiser cannot see it; plain indexing then keeps a bounds-check panic
//! path in the step. These helpers return `None` instead, which the callers
//! treat as a degenerate (skipped) correction.

/// Mutable references to two distinct elements `a != b`, or `None` if
/// `a == b` or either is out of range (via `split_at_mut`, no `unsafe`).
#[inline]
pub(crate) fn pair_mut<T>(s: &mut [T], a: usize, b: usize) -> Option<(&mut T, &mut T)> {
    if a < b {
        let (lo, hi) = s.split_at_mut_checked(b)?;
        Some((lo.get_mut(a)?, hi.first_mut()?))
    } else if b < a {
        let (lo, hi) = s.split_at_mut_checked(a)?;
        Some((hi.first_mut()?, lo.get_mut(b)?))
    } else {
        None
    }
}

/// `$v.$f[$i] = $e` for each field, through `get_mut` (a missing slot is
/// skipped): the setters' writes to one slot of a structure-of-arrays store
/// without an index panic path.
macro_rules! set_at {
    ($v:expr, $i:expr, { $($f:ident = $e:expr),* $(,)? }) => {{
        let i: usize = $i;
        $( if let Some(s) = $v.$f.get_mut(i) { *s = $e; } )*
    }};
}
pub(crate) use set_at;

#[cfg(test)]
mod tests {
    use super::pair_mut;

    #[test]
    fn pair_mut_returns_both_elements_in_argument_order_or_none() {
        // (a, b, expected (s[a], s[b]) or None) over s = [10, 11, 12, 13].
        type Row = (usize, usize, Option<(i32, i32)>);
        let table: [Row; 6] = [
            (0, 3, Some((10, 13))),
            (3, 0, Some((13, 10))),
            (1, 2, Some((11, 12))),
            (2, 2, None),
            (0, 4, None),
            (9, 1, None),
        ];
        for (a, b, want) in table {
            let mut s = [10, 11, 12, 13];
            let got = pair_mut(&mut s, a, b).map(|(x, y)| (*x, *y));
            assert_eq!(got, want, "pair_mut({a}, {b})");
        }
    }
}
