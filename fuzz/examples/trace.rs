//! Replays one input through `world_ops` with tracing on:
//! `cargo +nightly run --manifest-path fuzz/Cargo.toml --example trace -- FILE`.
fn main() {
    let path = std::env::args().nth(1).expect("usage: trace FILE");
    let data = std::fs::read(path).expect("readable input");
    smolpbd_fuzz::TRACE.store(true, std::sync::atomic::Ordering::Relaxed);
    smolpbd_fuzz::world_ops(&data);
}
