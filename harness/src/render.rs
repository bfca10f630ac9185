//! Drawing frames of a scene into a PNG strip with tiny-skia.

use crate::camera::Camera;
use smolpbd::scenes::SceneView;
use smolpbd::{BodyShape, Constraint, Real, Shape, Vec3};
use std::path::Path;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, PixmapPaint, Stroke, Transform};

/// Panel size, px.
pub const PANEL: u32 = 360;
/// Frames per strip.
pub const STRIP: u32 = 6;

/// A static collider, reduced to what is drawn.
#[derive(Clone, Debug)]
pub enum ColliderShape {
    /// `n·x = d`.
    Plane { normal: [f64; 3], offset: f64 },
    /// A sphere.
    Sphere { center: [f64; 3], radius: f64 },
    /// An oriented box, as its eight corners (x fastest, then y, then z).
    Cuboid { corners: [[f64; 3]; 8] },
    /// A capsule: segment and radius.
    Capsule { a: [f64; 3], b: [f64; 3], radius: f64 },
}

/// One frame, copied out of the world in `f64` for drawing.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// Position, radius, inverse mass.
    pub particles: Vec<([f64; 3], f64, f64)>,
    /// Distance constraints as segments.
    pub lines: Vec<([f64; 3], [f64; 3])>,
    /// Static colliders.
    pub colliders: Vec<ColliderShape>,
    /// Rigid bodies (drawn with the same shapes as colliders, in another colour).
    pub bodies: Vec<ColliderShape>,
}

/// The eight corners of a box with centre `c`, rotation `q` and half extents `e`.
fn box_corners<R: Real>(c: Vec3<R>, q: smolpbd::Quat<R>, e: Vec3<R>) -> [[f64; 3]; 8] {
    let mut out = [[0.0; 3]; 8];
    for (k, o) in out.iter_mut().enumerate() {
        let sx = if k & 1 == 0 { -e.x } else { e.x };
        let sy = if k & 2 == 0 { -e.y } else { e.y };
        let sz = if k & 4 == 0 { -e.z } else { e.z };
        *o = v3(c + q.mul_vec3(Vec3::new(sx, sy, sz)));
    }
    out
}

fn v3<R: Real>(v: Vec3<R>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

impl Snapshot {
    /// Copies what is drawn out of `w`.
    pub fn capture<R: Real>(w: &dyn SceneView<R>) -> Self {
        let mut s = Snapshot::default();
        w.for_each_particle(&mut |x, r, inv_mass| s.particles.push((v3(x), r.to_f64(), inv_mass.to_f64())));
        w.for_each_constraint(&mut |c| {
            if let Constraint::Distance(_) = c {
                let (idx, _) = c.particle_indices();
                if let (Some(a), Some(b)) = (w.position_at(idx[0]), w.position_at(idx[1])) {
                    s.lines.push((v3(a), v3(b)));
                }
            }
        });
        w.for_each_collider(&mut |c| {
            let shape = match c.shape {
                Shape::Plane { normal, offset } => ColliderShape::Plane { normal: v3(normal), offset: offset.to_f64() },
                Shape::Sphere { center, radius } => {
                    ColliderShape::Sphere { center: v3(center), radius: radius.to_f64() }
                }
                Shape::Box { center, rotation, half_extents } => {
                    ColliderShape::Cuboid { corners: box_corners(center, rotation, half_extents) }
                }
                Shape::Capsule { a, b, radius } => {
                    ColliderShape::Capsule { a: v3(a), b: v3(b), radius: radius.to_f64() }
                }
            };
            s.colliders.push(shape);
        });
        w.for_each_body(&mut |x, q, shape| {
            let drawn = match shape {
                Some(BodyShape::Sphere { radius }) => ColliderShape::Sphere { center: v3(x), radius: radius.to_f64() },
                Some(BodyShape::Cuboid { half_extents }) => {
                    ColliderShape::Cuboid { corners: box_corners(x, q, half_extents) }
                }
                Some(BodyShape::Capsule { radius, half_height }) => {
                    let d = q.mul_vec3(Vec3::new(R::ZERO, half_height, R::ZERO));
                    ColliderShape::Capsule { a: v3(x - d), b: v3(x + d), radius: radius.to_f64() }
                }
                // A body without a shape: a small marker box.
                None => {
                    let e = Vec3::splat(R::from_ratio(1, 20));
                    ColliderShape::Cuboid { corners: box_corners(x, q, e) }
                }
            };
            s.bodies.push(drawn);
        });
        s
    }
}

/// The frames a strip of `STRIP` panels shows for a run of `frames` frames:
/// evenly spaced from the initial state (0) to the last frame.
pub fn strip_frames(frames: u32) -> Vec<u32> {
    let n = STRIP.min(frames + 1).max(1);
    if n == 1 {
        return vec![0];
    }
    (0..n).map(|i| (u64::from(i) * u64::from(frames) / u64::from(n - 1)) as u32).collect()
}

fn paint(r: u8, g: u8, b: u8, a: u8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(r, g, b, a);
    p.anti_alias = true;
    p
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn normalize(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        scale(a, 1.0 / l)
    } else {
        a
    }
}

/// Draws a sphere, box or capsule: a disc; the box's six faces filled
/// translucently with their edges; a capsule as a round-capped stroke as
/// wide as its diameter (exact outline for an orthographic camera).
fn draw_solid(
    pm: &mut Pixmap,
    shape: &ColliderShape,
    to_screen: &dyn Fn([f64; 3]) -> (f32, f32, f64),
    px: f64,
    fill: (u8, u8, u8),
    edge: (u8, u8, u8),
) {
    let stroke = Stroke { width: 1.5, ..Stroke::default() };
    match *shape {
        ColliderShape::Sphere { center, radius } => {
            let (x, y, _) = to_screen(center);
            if let Some(path) = PathBuilder::from_circle(x, y, (radius * px) as f32) {
                pm.fill_path(
                    &path,
                    &paint(fill.0, fill.1, fill.2, 170),
                    FillRule::Winding,
                    Transform::identity(),
                    None,
                );
                pm.stroke_path(&path, &paint(edge.0, edge.1, edge.2, 255), &stroke, Transform::identity(), None);
            }
        }
        ColliderShape::Cuboid { corners } => {
            const FACES: [[usize; 4]; 6] =
                [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
            for face in FACES {
                let mut pb = PathBuilder::new();
                for (i, &k) in face.iter().enumerate() {
                    let (x, y, _) = to_screen(corners[k]);
                    if i == 0 {
                        pb.move_to(x, y);
                    } else {
                        pb.line_to(x, y);
                    }
                }
                pb.close();
                if let Some(path) = pb.finish() {
                    pm.fill_path(
                        &path,
                        &paint(fill.0, fill.1, fill.2, 60),
                        FillRule::Winding,
                        Transform::identity(),
                        None,
                    );
                    pm.stroke_path(&path, &paint(edge.0, edge.1, edge.2, 220), &stroke, Transform::identity(), None);
                }
            }
        }
        ColliderShape::Capsule { a, b, radius } => {
            let (ax, ay, _) = to_screen(a);
            let (bx, by, _) = to_screen(b);
            let mut pb = PathBuilder::new();
            pb.move_to(ax, ay);
            pb.line_to(bx + 0.01, by);
            if let Some(path) = pb.finish() {
                let w = (2.0 * radius * px) as f32;
                let outer = Stroke { width: w + 2.0, line_cap: tiny_skia::LineCap::Round, ..Stroke::default() };
                let inner = Stroke { width: w, line_cap: tiny_skia::LineCap::Round, ..Stroke::default() };
                pm.stroke_path(&path, &paint(edge.0, edge.1, edge.2, 255), &outer, Transform::identity(), None);
                pm.stroke_path(&path, &paint(fill.0, fill.1, fill.2, 255), &inner, Transform::identity(), None);
            }
        }
        ColliderShape::Plane { .. } => {}
    }
}

/// Draws one frame into a `PANEL`×`PANEL` pixmap.
pub fn draw_panel(s: &Snapshot, cam: &Camera) -> Pixmap {
    let mut pm = Pixmap::new(PANEL, PANEL).expect("panel size is non-zero");
    pm.fill(Color::from_rgba8(250, 250, 247, 255));
    let px = f64::from(PANEL) / cam.span;
    let to_screen = |p: [f64; 3]| -> (f32, f32, f64) {
        let v = cam.view(p);
        ((f64::from(PANEL) / 2.0 + v[0] * px) as f32, (f64::from(PANEL) / 2.0 - v[1] * px) as f32, v[2])
    };

    // Static colliders first: a plane as a square patch around the point of
    // the plane nearest the camera centre (a line when seen edge-on), a
    // sphere as its outline disc (exact for an orthographic camera).
    for c in &s.colliders {
        match *c {
            ColliderShape::Plane { normal, offset } => {
                let n = normalize(normal);
                let o = add(cam.center, scale(n, offset - dot(n, cam.center)));
                let helper = if n[1].abs() < 0.9 { [0.0, 1.0, 0.0] } else { [1.0, 0.0, 0.0] };
                let u = scale(normalize(cross(n, helper)), cam.plane_half);
                let w = scale(normalize(cross(n, u)), cam.plane_half);
                let corners = [add(add(o, u), w), add(sub(o, u), w), sub(sub(o, u), w), sub(add(o, u), w)];
                let mut pb = PathBuilder::new();
                for (i, &c) in corners.iter().enumerate() {
                    let (x, y, _) = to_screen(c);
                    if i == 0 {
                        pb.move_to(x, y);
                    } else {
                        pb.line_to(x, y);
                    }
                }
                pb.close();
                if let Some(path) = pb.finish() {
                    pm.fill_path(&path, &paint(120, 130, 150, 40), FillRule::Winding, Transform::identity(), None);
                    let stroke = Stroke { width: 1.5, ..Stroke::default() };
                    pm.stroke_path(&path, &paint(80, 90, 110, 200), &stroke, Transform::identity(), None);
                }
            }
            ColliderShape::Sphere { center, radius } => {
                let (x, y, _) = to_screen(center);
                if let Some(path) = PathBuilder::from_circle(x, y, (radius * px) as f32) {
                    pm.fill_path(&path, &paint(150, 170, 200, 160), FillRule::Winding, Transform::identity(), None);
                    let stroke = Stroke { width: 1.5, ..Stroke::default() };
                    pm.stroke_path(&path, &paint(70, 90, 130, 255), &stroke, Transform::identity(), None);
                }
            }
            ColliderShape::Cuboid { .. } | ColliderShape::Capsule { .. } => {
                draw_solid(&mut pm, c, &to_screen, px, (150, 170, 200), (70, 90, 130));
            }
        }
    }
    // Rigid bodies.
    for b in &s.bodies {
        draw_solid(&mut pm, b, &to_screen, px, (90, 170, 110), (30, 90, 50));
    }

    // Distance constraints as thin lines, in one path.
    if !s.lines.is_empty() {
        let mut pb = PathBuilder::new();
        for &(a, b) in &s.lines {
            let (ax, ay, _) = to_screen(a);
            let (bx, by, _) = to_screen(b);
            pb.move_to(ax, ay);
            pb.line_to(bx, by);
        }
        if let Some(path) = pb.finish() {
            let width = if s.lines.len() > 1000 { 0.6 } else { 1.2 };
            let stroke = Stroke { width, ..Stroke::default() };
            pm.stroke_path(&path, &paint(40, 60, 90, 170), &stroke, Transform::identity(), None);
        }
    }

    // Particles as discs, far ones first; fixed particles in red.
    let mut order: Vec<(f64, usize)> =
        s.particles.iter().enumerate().map(|(i, &(x, _, _))| (to_screen(x).2, i)).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let many = s.particles.len() > 600;
    for &(_, i) in &order {
        let (x, r, inv_mass) = s.particles[i];
        let (sx, sy, _) = to_screen(x);
        let pr = ((r * px) as f32).max(if many { 1.2 } else { 2.5 });
        let (fill, edge) = if inv_mass == 0.0 {
            (paint(210, 50, 40, 255), paint(120, 20, 10, 255))
        } else {
            (paint(240, 160, 50, 255), paint(120, 70, 20, 255))
        };
        if let Some(path) = PathBuilder::from_circle(sx, sy, pr) {
            pm.fill_path(&path, &fill, FillRule::Winding, Transform::identity(), None);
            if pr > 2.0 {
                let stroke = Stroke { width: 0.8, ..Stroke::default() };
                pm.stroke_path(&path, &edge, &stroke, Transform::identity(), None);
            }
        }
    }
    pm
}

/// Draws the snapshots side by side (frame order) and writes the PNG.
pub fn write_strip(snapshots: &[Snapshot], cam: &Camera, out: &Path) -> Result<(), String> {
    let n = snapshots.len().max(1) as u32;
    let gap = 4;
    let mut strip = Pixmap::new(n * PANEL + (n - 1) * gap, PANEL).ok_or("strip too large")?;
    strip.fill(Color::from_rgba8(60, 60, 60, 255));
    for (k, s) in snapshots.iter().enumerate() {
        let panel = draw_panel(s, cam);
        let x = k as i32 * (PANEL + gap) as i32;
        strip.draw_pixmap(x, 0, panel.as_ref(), &PixmapPaint::default(), Transform::identity(), None);
    }
    if let Some(dir) = out.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
    }
    strip.save_png(out).map_err(|e| format!("cannot write {}: {e}", out.display()))
}
