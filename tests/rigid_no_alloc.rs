//! `step()` of worlds with rigid bodies, joints, body contacts and
//! particle–body attachments allocates nothing (a counting global allocator,
//! as in `tests/no_alloc.rs`).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, Ordering};

struct Counting;

static ARMED: AtomicBool = AtomicBool::new(false);

thread_local! {
    static COUNT_HERE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    // Per thread, so tests running in parallel never add to each other's count.
    static ALLOCS_HERE: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

fn counting_here() -> bool {
    ARMED.load(Ordering::Relaxed) && COUNT_HERE.try_with(|c| c.get()).unwrap_or(false)
}

// SAFETY: forwards every call to `System` unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if counting_here() {
            let _ = ALLOCS_HERE.try_with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counting_here() {
            let _ = ALLOCS_HERE.try_with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count_allocs(f: impl FnOnce()) -> usize {
    COUNT_HERE.with(|c| c.set(true));
    ALLOCS_HERE.with(|c| c.set(0));
    ARMED.store(true, Ordering::SeqCst);
    f();
    ARMED.store(false, Ordering::SeqCst);
    COUNT_HERE.with(|c| c.set(false));
    ALLOCS_HERE.with(|c| c.get())
}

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
        rigid_capsule_chain as cc, rigid_cloth_bar as cb, rigid_door as dr, rigid_drop as dp, rigid_spin as sp,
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
}
