//! The scenes, described once as plain data; `smol.rs` and `rap.rs` build
//! the same description in their engine, so the two worlds cannot differ in
//! dimensions, placement or density.

/// Density of every dynamic body, kg/m³ (water; both engines compute the
/// mass and inertia from the shape and this density).
pub const DENSITY: f32 = 1000.0;

/// A body's shape, centred on its centre of mass; a capsule's axis is body y.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Cuboid { half: [f32; 3] },
    Sphere { radius: f32 },
    /// `half_height` is the half length of the axis segment (the capsule
    /// reaches `half_height + radius` from its centre).
    Capsule { radius: f32, half_height: f32 },
}

/// A body: a dynamic body of `shape` at `at`, rotated by `angle` rad about
/// the unit `axis`; or, with no shape, a static body (a joint anchor).
#[derive(Clone, Copy, Debug)]
pub struct Body {
    pub shape: Option<Shape>,
    pub at: [f32; 3],
    pub axis: [f32; 3],
    pub angle: f32,
}

/// A static axis-aligned box (a wall of the open box).
#[derive(Clone, Copy, Debug)]
pub struct Wall {
    pub center: [f32; 3],
    pub half: [f32; 3],
}

/// A ball joint between bodies `b1` and `b2` (indices into `bodies`), at
/// `a1` in `b1`'s frame and `a2` in `b2`'s. The joined pair does not collide.
#[derive(Clone, Copy, Debug)]
pub struct Joint {
    pub b1: usize,
    pub a1: [f32; 3],
    pub b2: usize,
    pub a2: [f32; 3],
}

/// What a scene measures after (or during) its run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figure {
    /// Drift of the top box (the last body) and of the worst box from their
    /// initial positions, at the end.
    Drift,
    /// Horizontal (x–z) drift of the top box (the last body), at the end.
    TopHorizontalDrift,
    /// Deepest overlap of any sphere with another sphere, the ground or a
    /// wall: at the end, and the maximum over the last 60 frames.
    Penetration,
    /// Largest distance between the two anchors of any joint, maximum over
    /// every frame of the run.
    JointError,
}

/// One scene: bodies, a ground plane at y = 0 (or none), walls, joints.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: &'static str,
    pub bodies: Vec<Body>,
    pub ground: bool,
    pub walls: Vec<Wall>,
    pub joints: Vec<Joint>,
    pub figure: Figure,
    /// Frames of a run (sleeping off); sleeping on runs this many untimed
    /// first and times the next this many.
    pub frames: u32,
}

pub const NAMES: [&str; 5] = ["pyramid20", "pyramid30", "spheres512", "stack10", "chain20"];

fn upright(shape: Shape, at: [f32; 3]) -> Body {
    Body { shape: Some(shape), at, axis: [0.0, 1.0, 0.0], angle: 0.0 }
}

/// A pyramid of unit cubes with `base` along its base: rows centred on
/// x = 0, 1 cm gaps within a row (as smolpbd's canonical pyramid, scaled:
/// 5 mm between its 0.5 m cubes), each row resting face to face on the one
/// below; bottom row first, so the top box is the last body.
fn pyramid(name: &'static str, base: usize) -> Scene {
    let pitch = 1.01;
    let mut bodies = Vec::new();
    for row in 0..base {
        let n = base - row;
        for k in 0..n {
            let x = pitch * (k as f32 - (n as f32 - 1.0) / 2.0);
            bodies.push(upright(Shape::Cuboid { half: [0.5; 3] }, [x, 0.5 + row as f32, 0.0]));
        }
    }
    Scene { name, bodies, ground: true, walls: vec![], joints: vec![], figure: Figure::Drift, frames: 300 }
}

/// `(i · mul) mod m − m/2`: a deterministic spread over the index (no RNG).
fn spread(i: usize, mul: usize, m: usize) -> f32 {
    ((i * mul) % m) as f32 - (m / 2) as f32
}

/// 512 spheres of radius 0.1 m on an 8 × 8 × 8 lattice (0.24 m pitch in x
/// and z with ±1 cm offsets, layers 0.25 m apart from 0.2 m up) dropped into
/// an open box 2 m square inside: the ground and four walls 0.1 m thick,
/// 2.5 m high.
fn spheres() -> Scene {
    let (side, r, pitch) = (8usize, 0.1f32, 0.24f32);
    let first = -pitch * (side as f32 - 1.0) / 2.0;
    let mut bodies = Vec::new();
    for i in 0..side * side * side {
        let (layer, cell) = (i / (side * side), i % (side * side));
        let (cx, cz) = (cell % side, cell / side);
        let at = [
            first + pitch * cx as f32 + spread(i, 7, 21) / 1000.0,
            0.2 + 0.25 * layer as f32,
            first + pitch * cz as f32 + spread(i, 13, 21) / 1000.0,
        ];
        bodies.push(upright(Shape::Sphere { radius: r }, at));
    }
    let (inner, t, hh) = (1.0f32, 0.05f32, 1.25f32);
    let outer = inner + 2.0 * t;
    let walls = vec![
        Wall { center: [inner + t, hh, 0.0], half: [t, hh, outer] },
        Wall { center: [-(inner + t), hh, 0.0], half: [t, hh, outer] },
        Wall { center: [0.0, hh, inner + t], half: [outer, hh, t] },
        Wall { center: [0.0, hh, -(inner + t)], half: [outer, hh, t] },
    ];
    Scene { name: "spheres512", bodies, ground: true, walls, joints: vec![], figure: Figure::Penetration, frames: 300 }
}

/// Ten unit cubes stacked face to face on the ground (exactly touching).
fn stack() -> Scene {
    let bodies = (0..10).map(|k| upright(Shape::Cuboid { half: [0.5; 3] }, [0.0, 0.5 + k as f32, 0.0])).collect();
    Scene {
        name: "stack10",
        bodies,
        ground: true,
        walls: vec![],
        joints: vec![],
        figure: Figure::TopHorizontalDrift,
        frames: 600,
    }
}

/// smolpbd's canonical `capsule_chain`: 20 capsules (radius 0.04 m, 0.3 m
/// from joint to joint) on ball joints from a static body at 7 m, released
/// from the horizontal (capsule axes along world x). No ground.
fn chain() -> Scene {
    let (links, r, hl) = (20usize, 0.04f32, 0.15f32);
    let top = [0.0, 7.0, 0.0];
    let mut bodies = vec![Body { shape: None, at: top, axis: [0.0, 1.0, 0.0], angle: 0.0 }];
    let mut joints = Vec::new();
    for i in 0..links {
        bodies.push(Body {
            shape: Some(Shape::Capsule { radius: r, half_height: hl - r }),
            at: [hl * (2 * i + 1) as f32, 7.0, 0.0],
            // Body y along world x: a quarter turn about −z.
            axis: [0.0, 0.0, 1.0],
            angle: -1.570_80,
        });
        let a1 = if i == 0 { [0.0; 3] } else { [0.0, hl, 0.0] };
        joints.push(Joint { b1: i, a1, b2: i + 1, a2: [0.0, -hl, 0.0] });
    }
    Scene { name: "chain20", bodies, ground: false, walls: vec![], joints, figure: Figure::JointError, frames: 300 }
}

pub fn by_name(name: &str) -> Option<Scene> {
    Some(match name {
        "pyramid20" => pyramid("pyramid20", 20),
        "pyramid30" => pyramid("pyramid30", 30),
        "spheres512" => spheres(),
        "stack10" => stack(),
        "chain20" => chain(),
        _ => return None,
    })
}

/// Signed overlap of a sphere (centre `c`, radius `r`) with an axis-aligned
/// box: `r` minus the distance from `c` to the box, or `r` plus the depth of
/// `c` inside it.
fn sphere_box_overlap(c: [f32; 3], r: f32, w: &Wall) -> f32 {
    let mut outside = 0.0f32;
    let mut inside = f32::INFINITY;
    for a in 0..3 {
        let d = (c[a] - w.center[a]).abs() - w.half[a];
        if d > 0.0 {
            outside += d * d;
        }
        inside = inside.min(-d);
    }
    if outside > 0.0 {
        r - outside.sqrt()
    } else {
        r + inside
    }
}

/// The deepest overlap of any sphere with another, the ground or a wall, m
/// (negative when nothing touches), from the bodies' centres, and what it
/// is between ("ground", "wall" or "sphere").
pub fn worst_penetration(scene: &Scene, x: &[[f32; 3]]) -> (f32, &'static str) {
    let radius = |i: usize| match scene.bodies[i].shape {
        Some(Shape::Sphere { radius }) => radius,
        _ => unreachable!("the penetration figure is for sphere scenes"),
    };
    let mut worst = (f32::NEG_INFINITY, "none");
    let mut see = |d: f32, what| {
        if d > worst.0 {
            worst = (d, what);
        }
    };
    for i in 0..x.len() {
        let ri = radius(i);
        if scene.ground {
            see(ri - x[i][1], "ground");
        }
        for w in &scene.walls {
            see(sphere_box_overlap(x[i], ri, w), "wall");
        }
        for j in i + 1..x.len() {
            see(ri + radius(j) - dist(x[i], x[j]), "sphere");
        }
    }
    worst
}

pub fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}
