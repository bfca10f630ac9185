//! Replays one input through `body_ops`' f32 world with tracing on:
//! `cargo +nightly run --manifest-path fuzz/Cargo.toml --example trace_body -- FILE`.
fn main() {
    let path = std::env::args().nth(1).expect("usage: trace_body FILE");
    let data = std::fs::read(path).expect("readable input");
    smolpbd_fuzz::TRACE.store(true, std::sync::atomic::Ordering::Relaxed);
    smolpbd_fuzz::world_ops_in::<f32, 6, 6, 6, 3, 4, 6, 8>(&data);
}
