//! Host harness (placeholder until the harness work lands): runs every scene
//! and prints its final hash.
use smolpbd::scenes::{self, Scene};

mod replay;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(code) = replay::dispatch(&args) {
        std::process::exit(code);
    }
    for &s in Scene::ALL {
        let h = scenes::run::<f32>(s, s.frames(), &mut |_, _| {}).expect("scene builds");
        println!("{:10} {:016x}", s.name(), h);
    }
}
