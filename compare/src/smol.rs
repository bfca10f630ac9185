//! The scenes in smolpbd: f32, the substeps and iterations of its canonical
//! scenes (`src/scenes/rigid_*.rs`), default materials.

use crate::scene::{self, Scene};
use crate::Sim;
use smolpbd::{BodyDesc, BodyHandle, Collider, Frame, JointDesc, JointHandle, JointKind, Quat, Vec3, World, WorldConfig};

/// A scene's world: `S` colliders, `B` bodies, `J` joints, `BK` body
/// contacts per substep; no particle storage.
type W<const S: usize, const B: usize, const J: usize, const BK: usize> = World<f32, 0, 0, 0, S, B, J, BK>;

pub struct Smol<const S: usize, const B: usize, const J: usize, const BK: usize> {
    w: Box<W<S, B, J, BK>>,
    bodies: Vec<BodyHandle>,
    joints: Vec<JointHandle>,
    dropped: u64,
}

fn v(a: [f32; 3]) -> Vec3<f32> {
    Vec3::new(a[0], a[1], a[2])
}

/// The settings of the canonical scene the scene is modelled on: 16
/// substeps × 1 iteration for the stack, the pyramids and the capsule chain
/// (`rigid_stack`, `rigid_pyramid`, `rigid_capsule_chain`), 8 × 1 for the
/// poured bin (`rigid_bin`); default friction (static 0.5, dynamic 0.4),
/// restitution 0, gravity −9.81, dt 1/60.
///
/// Sleeping on: `sleep_frames = 120`, rapier's default `time_until_sleep`
/// of 2 s, with the default sleep speeds (0.05 m/s, 0.05 rad/s).
fn config(scene: &Scene, sleep: bool) -> WorldConfig<f32> {
    let substeps = if scene.name == "spheres512" { 8 } else { 16 };
    let sleep_frames = if sleep { 120 } else { 0 };
    WorldConfig { substeps, iterations: 1, particle_collisions: false, sleep_frames, ..WorldConfig::default() }
}

fn build<const S: usize, const B: usize, const J: usize, const BK: usize>(scene: &Scene, sleep: bool) -> Box<dyn Sim> {
    let cfg = config(scene, sleep);
    // On the heap, as benches/rigid.rs does (the large worlds are ~1 MiB).
    let mut w: Box<W<S, B, J, BK>> = Box::new(World::new(cfg));
    if scene.ground {
        w.add_collider(Collider::new(smolpbd::Shape::Plane { normal: Vec3::Y, offset: 0.0 })).unwrap();
    }
    for wall in &scene.walls {
        w.add_collider(Collider::new(smolpbd::Shape::Box {
            center: v(wall.center),
            rotation: Quat::IDENTITY,
            half_extents: v(wall.half),
        }))
        .unwrap();
    }
    let mut bodies = Vec::new();
    for b in &scene.bodies {
        let at = v(b.at);
        let desc = match b.shape {
            None => BodyDesc::fixed(at),
            Some(scene::Shape::Cuboid { half }) => BodyDesc::cuboid(at, v(half), scene::DENSITY).unwrap(),
            Some(scene::Shape::Sphere { radius }) => BodyDesc::sphere(at, radius, scene::DENSITY).unwrap(),
            Some(scene::Shape::Capsule { radius, half_height }) => {
                BodyDesc::capsule(at, radius, half_height, scene::DENSITY).unwrap()
            }
        };
        let desc = if b.angle != 0.0 { desc.with_orientation(Quat::from_axis_angle(v(b.axis), b.angle)) } else { desc };
        bodies.push(w.add_body(desc).unwrap());
    }
    let kind = JointKind::Ball { swing: None, twist: None };
    let joints = scene
        .joints
        .iter()
        .map(|j| {
            let desc =
                JointDesc::new(kind, Some(bodies[j.b1]), Frame::at(v(j.a1)), Some(bodies[j.b2]), Frame::at(v(j.a2)));
            w.add_joint(desc).unwrap()
        })
        .collect();
    Box::new(Smol { w, bodies, joints, dropped: 0 })
}

/// The scene's world, with the capacities it needs.
pub fn new(scene: &Scene, sleep: bool) -> Box<dyn Sim> {
    match scene.name {
        // Body contacts per substep, counted as in rigid_pyramid.rs: 4 per
        // base box with the ground, 4 per resting pair (2 per box above the
        // base) and 4 per side pair: 2360 for base 20, 5340 for base 30.
        "pyramid20" => build::<1, 210, 0, 4096>(scene, sleep),
        "pyramid30" => build::<1, 465, 0, 8192>(scene, sleep),
        // 20 per body, as rigid_bin.rs (any dropped are reported).
        "spheres512" => build::<5, 512, 0, 10240>(scene, sleep),
        "stack10" => build::<1, 10, 0, 64>(scene, sleep),
        "chain20" => build::<1, 21, 20, 80>(scene, sleep),
        _ => unreachable!(),
    }
}

pub fn settings(scene: &Scene) -> String {
    let c = config(scene, false);
    format!("{} substeps × {} iteration, μs 0.5 / μd 0.4", c.substeps, c.iterations)
}

impl<const S: usize, const B: usize, const J: usize, const BK: usize> Sim for Smol<S, B, J, BK> {
    fn step(&mut self) {
        let stats = self.w.step().unwrap();
        self.dropped += u64::from(stats.contacts_dropped);
    }
    fn positions(&self) -> Vec<[f32; 3]> {
        self.bodies
            .iter()
            .map(|&h| {
                let p = self.w.body_position(h).unwrap();
                [p.x, p.y, p.z]
            })
            .collect()
    }
    fn joint_error(&self) -> f32 {
        self.joints
            .iter()
            .map(|&h| {
                let (a, b) = self.w.joint_anchors(h).unwrap();
                (a - b).length()
            })
            .fold(0.0, f32::max)
    }
    fn notes(&self) -> String {
        let asleep = self.bodies.iter().filter(|&&h| self.w.is_body_sleeping(h).unwrap()).count();
        let dynamic = self.bodies.iter().filter(|&&h| self.w.body_inv_mass(h).unwrap() > 0.0).count();
        let mut n = format!("smolpbd: {asleep}/{dynamic} bodies asleep at the end");
        if self.dropped > 0 {
            n += &format!("; smolpbd dropped {} body contacts (capacity full)", self.dropped);
        }
        n
    }
}
