//! Drawing frames of a scene into a PNG strip with tiny-skia.

use crate::camera::Camera;
use smolpbd::scenes::SceneView;
use smolpbd::{Constraint, Real, Shape, Vec3};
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
    /// A shape this harness does not know how to draw yet.
    Other,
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
            #[allow(unreachable_patterns)] // box and capsule are being added to the core
            let shape = match c.shape {
                Shape::Plane { normal, offset } => ColliderShape::Plane { normal: v3(normal), offset: offset.to_f64() },
                Shape::Sphere { center, radius } => {
                    ColliderShape::Sphere { center: v3(center), radius: radius.to_f64() }
                }
                _ => ColliderShape::Other,
            };
            s.colliders.push(shape);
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
            ColliderShape::Other => {}
        }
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
