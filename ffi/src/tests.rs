//! Tests of the C ABI, called as C calls it.
use crate::class::*;

#[test]
fn print_layouts() {
    for c in 1..=4 {
        println!("class {c} {:?}", layout(c));
    }
}
