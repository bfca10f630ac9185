//! A counting global allocator for the no-allocation tests: counts the
//! allocations made on the calling thread while `count_allocs` runs.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, Ordering};

/// Counts allocations made by the thread that set `ARMED` (other test-harness
/// threads may allocate at any time; only ours matters).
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

/// Runs `f` with allocation counting on for this thread; returns the count.
pub fn count_allocs(f: impl FnOnce()) -> usize {
    COUNT_HERE.with(|c| c.set(true));
    ALLOCS_HERE.with(|c| c.set(0));
    ARMED.store(true, Ordering::SeqCst);
    f();
    ARMED.store(false, Ordering::SeqCst);
    COUNT_HERE.with(|c| c.set(false));
    ALLOCS_HERE.with(|c| c.get())
}
