//! `step()` of worlds with rigid bodies, joints, body contacts and
//! particle–body attachments allocates nothing (a counting global allocator,
//! as in `tests/no_alloc.rs`).

use crate::common::alloc::count_allocs;

#[test]
fn counting_allocator_sees_an_allocation() {
    let n = count_allocs(|| drop(std::hint::black_box(Vec::<u64>::with_capacity(16))));
    assert!(n >= 1, "the counting allocator missed an allocation");
}

#[test]
fn rigid_scenes_step_without_allocating() {
    // Each rigid scene built first (on the heap: the test thread's stack is
    // small), then 100 frames of `step()` and `state_hash()`: 0 allocations.
    use smolpbd::scenes::{
        rigid_bin as bn, rigid_capsule_chain as cc, rigid_cloth_bar as cb, rigid_cloth_box as cx, rigid_dominoes as dm,
        rigid_door as dr, rigid_drop as dp, rigid_spin as sp, rigid_stack as st,
    };
    macro_rules! check {
        ($m:ident, $t:ident) => {{
            let mut w = Box::new($m::$t::<f32>::new($m::config()));
            $m::populate(&mut w).unwrap();
            let n = count_allocs(|| {
                for _ in 0..100 {
                    w.step().unwrap();
                    std::hint::black_box(w.state_hash());
                }
            });
            assert_eq!(n, 0, "{}: step() allocated {n} times in 100 frames", stringify!($m));
        }};
    }
    check!(sp, SpinWorld);
    check!(cc, CapsuleChainWorld);
    check!(dr, DoorWorld);
    check!(dp, DropWorld);
    check!(cb, ClothBarWorld);
    // The contact scenes (issue 4): body–body and particle–body contacts,
    // the body broadphase and the narrow phase allocate nothing either.
    check!(st, StackWorld);
    check!(bn, BinWorld);
    check!(dm, DominoesWorld);
    check!(cx, ClothBoxWorld);
}
