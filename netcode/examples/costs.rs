//! What a rollback costs per frame in this game, against one advance:
//! `save_state` + vars into a reused buffer, `load_state`, a `clone_from` of
//! the world (the alternative), `state_hash` (the checksum), and the sizes.
//! `cargo run --release --example costs`
use smolpbd_netcode::game::*;
use std::time::Instant;
fn main() {
    let mut g = Game::new();
    for f in 0..300 {
        g.advance([bot(7, 0, f), bot(7, 1, f)]);
    }
    let n = 20000;
    let mut buf = Vec::new();
    let t = Instant::now();
    for _ in 0..n {
        g.save_into(&mut buf);
        std::hint::black_box(&buf);
    }
    let save = t.elapsed() / n;
    let t = Instant::now();
    for _ in 0..n {
        g.load_from(std::hint::black_box(&buf));
    }
    let load = t.elapsed() / n;
    let mut w2 = g.world.clone();
    let t = Instant::now();
    for _ in 0..n {
        w2.clone_from(std::hint::black_box(&g.world));
    }
    let clone = t.elapsed() / n;
    let t = Instant::now();
    for _ in 0..n {
        std::hint::black_box(g.world.state_hash());
    }
    let hash = t.elapsed() / n;
    let t = Instant::now();
    for f in 300..1300 {
        g.advance([bot(7, 0, f), bot(7, 1, f)]);
    }
    let step = t.elapsed() / 1000;
    println!("save {save:?} load {load:?} clone_from {clone:?} state_hash {hash:?} advance {step:?}; save {} B, size_of {} B", buf.len(), std::mem::size_of::<ArenaWorld>());
}
