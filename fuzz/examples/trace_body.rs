//! Replays one input through `body_ops`' body world with tracing on (f32,
//! or Q32 with a second argument `q32`):
//! `cargo +nightly run --manifest-path fuzz/Cargo.toml --example trace_body -- FILE [q32]`.
fn main() {
    let path = std::env::args().nth(1).expect("usage: trace_body FILE [q32]");
    let data = std::fs::read(path).expect("readable input");
    smolpbd_fuzz::TRACE.store(true, std::sync::atomic::Ordering::Relaxed);
    if std::env::args().nth(2).as_deref() == Some("q32") {
        smolpbd_fuzz::world_ops_in::<smolpbd::Q32, 6, 6, 6, 3, 4, 6, 8>(&data);
    } else {
        smolpbd_fuzz::world_ops_in::<f32, 6, 6, 6, 3, 4, 6, 8>(&data);
    }
}
