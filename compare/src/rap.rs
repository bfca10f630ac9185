//! The scenes in rapier3d 0.36.1 (f32, enhanced-determinism): 4 solver
//! iterations (its substeps; the default), friction 0.5, restitution 0,
//! density 1000, gravity −9.81, dt 1/60.

use crate::scene::{self, Scene};
use crate::Sim;
use rapier3d::prelude::*;

pub struct Rap {
    w: PhysicsWorld,
    bodies: Vec<RigidBodyHandle>,
    joints: Vec<scene::Joint>,
}

fn v(a: [f32; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

const FRICTION: f32 = 0.5;
const ITERATIONS: usize = 4;

pub fn settings(_scene: &Scene) -> String {
    format!("{ITERATIONS} substeps (num_solver_iterations), μ 0.5")
}

/// `sleep`: the bodies may sleep (rapier's default activation); otherwise
/// every dynamic body is built with `can_sleep(false)`.
pub fn new(scene: &Scene, sleep: bool) -> Box<dyn Sim> {
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::new(0.0, -9.81, 0.0);
    w.integration_parameters.dt = 1.0 / 60.0;
    w.integration_parameters.num_solver_iterations = ITERATIONS;
    let statics = w.bodies.insert(RigidBodyBuilder::fixed());
    if scene.ground {
        // A fixed box whose top face is the plane y = 0 (smolpbd: a plane),
        // far wider than any scene.
        let ground = ColliderBuilder::cuboid(100.0, 1.0, 100.0)
            .translation(Vector::new(0.0, -1.0, 0.0))
            .friction(FRICTION)
            .restitution(0.0);
        w.colliders.insert_with_parent(ground, statics, &mut w.bodies);
    }
    for wall in &scene.walls {
        let c = ColliderBuilder::cuboid(wall.half[0], wall.half[1], wall.half[2])
            .translation(v(wall.center))
            .friction(FRICTION)
            .restitution(0.0);
        w.colliders.insert_with_parent(c, statics, &mut w.bodies);
    }
    let mut bodies = Vec::new();
    for b in &scene.bodies {
        let rot = v(b.axis) * b.angle;
        let Some(shape) = b.shape else {
            bodies.push(w.bodies.insert(RigidBodyBuilder::fixed().translation(v(b.at))));
            continue;
        };
        let rb = RigidBodyBuilder::dynamic().translation(v(b.at)).rotation(rot).can_sleep(sleep);
        let h = w.bodies.insert(rb);
        let c = match shape {
            scene::Shape::Cuboid { half } => ColliderBuilder::cuboid(half[0], half[1], half[2]),
            scene::Shape::Sphere { radius } => ColliderBuilder::ball(radius),
            scene::Shape::Capsule { radius, half_height } => ColliderBuilder::capsule_y(half_height, radius),
        };
        w.colliders.insert_with_parent(
            c.density(scene::DENSITY).friction(FRICTION).restitution(0.0),
            h,
            &mut w.bodies,
        );
        bodies.push(h);
    }
    for j in &scene.joints {
        // smolpbd never collides a joined pair; rapier does unless told.
        let joint = SphericalJointBuilder::new().local_anchor1(v(j.a1)).local_anchor2(v(j.a2)).contacts_enabled(false);
        w.impulse_joints.insert(bodies[j.b1], bodies[j.b2], joint, true);
    }
    Box::new(Rap { w, bodies, joints: scene.joints.clone() })
}

impl Sim for Rap {
    fn step(&mut self) {
        self.w.step();
    }
    fn positions(&self) -> Vec<[f32; 3]> {
        self.bodies
            .iter()
            .map(|&h| {
                let p = self.w.bodies[h].translation();
                [p.x, p.y, p.z]
            })
            .collect()
    }
    fn joint_error(&self) -> f32 {
        self.joints
            .iter()
            .map(|j| {
                let p1 = self.w.bodies[self.bodies[j.b1]].position().transform_point(v(j.a1));
                let p2 = self.w.bodies[self.bodies[j.b2]].position().transform_point(v(j.a2));
                (p1 - p2).length()
            })
            .fold(0.0, f32::max)
    }
    fn notes(&self) -> String {
        let dynamic = self.bodies.iter().filter(|&&h| self.w.bodies[h].is_dynamic()).count();
        let asleep = self.bodies.iter().filter(|&&h| self.w.bodies[h].is_sleeping()).count();
        format!("rapier: {asleep}/{dynamic} bodies asleep at the end")
    }
}
