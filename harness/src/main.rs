//! Host harness (placeholder until the harness work lands): runs every scene
//! and prints its final hash.
use smolpbd::scenes::{self, Scene};

fn main() {
    for &s in Scene::ALL {
        let h = scenes::run::<f32>(s, s.frames(), &mut |_, _| {}).expect("scene builds");
        println!("{:10} {:016x}", s.name(), h);
    }
}
