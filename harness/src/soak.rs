//! `soak`: every scene stepped for many frames (10⁶ by default), checking
//! on every frame that the step succeeds, that all state stays finite and
//! inside `config.bounds`, and that the total energy stays bounded (issue 8).
//!
//! ```text
//! smolpbd-harness soak [--frames N] [--scalar f32|q16|q32] [--scene NAME] [--no-progress]
//! ```
//!
//! Energy (J) is computed in f64 from the public accessors:
//! `E = Σ_particles (½ m |v|² − m g·x) + Σ_bodies (½ m |v|² + ½ ω·L − m g·x)`
//! over particles and bodies of finite mass (`m = 1/w`, `L` the body's
//! angular momentum), with the world's gravity `g`. Infinite-mass (static,
//! kinematic) particles and bodies are left out: they have no kinetic
//! energy the solver could give them and their potential is constant.
//!
//! The bound: PBD only removes energy (projection is dissipative, damping
//! and friction remove it), so `E(t) − E(0)` may rise above 0 only by
//! rounding and by the position-level error of the solve. It is stated in
//! the units of the scene, relative to the energy it takes to lift the whole
//! moving mass `M` by the scene's initial size `L` (bounding-box diagonal,
//! at least 1 m): `E(t) − E(0) ≤ SOAK_ENERGY_BOUND · M |g| L`. The soak
//! reports the largest observed ratio per scene. Exit status: 0 every check
//! held, 1 a check failed, 2 usage error.

use indicatif::{ProgressBar, ProgressStyle};
use smolpbd::scenes::{self, Scene, SceneView};
use smolpbd::{Real, World, Q16, Q32};

/// Allowed energy gain, in units of `M |g| L` (see the module doc). The
/// observed maxima (see the report) are far below this; it is a guard
/// against a solver that pumps energy in, not a tight fit.
pub const SOAK_ENERGY_BOUND: f64 = 0.05;

/// Handles `soak`; `None` if `args[1]` is not `soak`.
pub fn dispatch(args: &[String]) -> Option<i32> {
    if args.get(1).map(String::as_str) != Some("soak") {
        return None;
    }
    // Scene worlds are built on the stack (the pour's is several MiB in a
    // debug build): run on a thread with the harness's scene stack.
    let args = args.get(2..).unwrap_or(&[]).to_vec();
    let worker = std::thread::Builder::new().name("soak".into()).stack_size(64 << 20).spawn(move || soak_cmd(&args));
    let result = match worker {
        Ok(h) => h.join().unwrap_or_else(|_| Err("the soak thread panicked".into())),
        Err(e) => Err(format!("cannot start the soak thread: {e}")),
    };
    Some(match result {
        Ok(true) => 0,
        Ok(false) => 1,
        Err(e) => {
            eprintln!("soak: {e}");
            2
        }
    })
}

fn flag<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(String::as_str)
}

/// The contact scenes of issue 4, left out of the default soak for now.
pub const CONTACT_SCENES: [&str; 6] = ["stack", "pyramid", "bin", "dominoes", "cloth_box", "pyramid_large"];

/// Whether the default soak covers `scene`: every scene but
/// [`CONTACT_SCENES`] (the rigid ones
/// since the view exposes body velocities, angular momentum and mass:
/// [`SceneView::for_each_body_state`]).
pub fn soaked(scene: Scene) -> bool {
    // The contact scenes of issue 4 are not soak-checked yet (open: the
    // cloth_box's push feeds energy in, and pyramid_large is a benchmark).
    Scene::ALL.contains(&scene) && !CONTACT_SCENES.contains(&scene.name())
}

fn soak_cmd(args: &[String]) -> Result<bool, String> {
    let frames: u64 = match flag(args, "--frames") {
        Some(s) => s.parse().map_err(|_| format!("bad --frames {s:?}"))?,
        None => 1_000_000,
    };
    let scalar = flag(args, "--scalar").unwrap_or("f32");
    let progress = !args.iter().any(|a| a == "--no-progress");
    let list: Vec<Scene> = match flag(args, "--scene") {
        Some(n) => vec![Scene::from_name(n).ok_or(format!("unknown scene {n:?}"))?],
        None => Scene::ALL.iter().copied().filter(|&s| soaked(s)).collect(),
    };
    let mut all_ok = true;
    for scene in list {
        let r = match scalar {
            "f32" => soak::<f32>(scene, frames, progress),
            "q16" => soak::<Q16>(scene, frames, progress),
            "q32" => soak::<Q32>(scene, frames, progress),
            s => return Err(format!("unknown scalar {s:?} (f32, q16, q32)")),
        }?;
        println!(
            "soak {:8} {:4} frames {:>9}  E0 {:+.6e} J  max(E-E0)/(M|g|L) {:+.3e} (bound {:.0e}) at frame {}  {}",
            scene.name(),
            scalar,
            r.frames,
            r.e0,
            r.max_gain_ratio,
            SOAK_ENERGY_BOUND,
            r.max_gain_frame,
            match &r.failure {
                None => "ok".to_string(),
                Some(f) => format!("FAILED: {f}"),
            }
        );
        all_ok &= r.failure.is_none();
    }
    Ok(all_ok)
}

/// What one scene's soak observed.
#[derive(Debug)]
pub struct SoakReport {
    /// Frames stepped (fewer than asked if a check failed).
    pub frames: u64,
    /// Total energy at frame 0, J.
    pub e0: f64,
    /// The largest `(E(t) − E(0)) / (M |g| L)` seen.
    pub max_gain_ratio: f64,
    /// The frame where it was seen.
    pub max_gain_frame: u64,
    /// The first failed check, if any.
    pub failure: Option<String>,
}

/// Soaks `scene` for `frames` frames with scalar `R` (through
/// [`scenes::run_view`], so scenes that feed input every frame, like the
/// pour's spawner, run as they do everywhere else).
pub fn soak<R: Real>(scene: Scene, frames: u64, progress: bool) -> Result<SoakReport, String> {
    let frames32 = u32::try_from(frames).map_err(|_| format!("--frames {frames} above u32::MAX"))?;
    let bar = if progress { ProgressBar::new(frames) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} frames {per_sec} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(scene.name());
    let mut r = SoakReport { frames: 0, e0: 0.0, max_gain_ratio: f64::MIN, max_gain_frame: 0, failure: None };
    // Energy reference and its scale, re-taken whenever the particle or
    // body count changes (a spawn adds energy; between spawns the solver may
    // only lose it).
    let (mut e_ref, mut scale, mut count) = (0.0, 1.0, (usize::MAX, usize::MAX));
    let result = scenes::run_view::<R>(scene, frames32, &mut |f, w: &dyn SceneView<R>| {
        if r.failure.is_some() {
            return;
        }
        let e = view_energy(w);
        if (w.particle_count(), w.body_count()) != count {
            count = (w.particle_count(), w.body_count());
            e_ref = e;
            scale = view_energy_scale(w);
            if f == 0 {
                r.e0 = e;
            }
        }
        if f == 0 {
            return;
        }
        r.frames = u64::from(f);
        if let Err(msg) = view_check(w) {
            r.failure = Some(format!("frame {f}: {msg}"));
            return;
        }
        let ratio = (e - e_ref) / scale;
        if !ratio.is_finite() {
            r.failure = Some(format!("frame {f}: energy not finite"));
            return;
        }
        if ratio > r.max_gain_ratio {
            r.max_gain_ratio = ratio;
            r.max_gain_frame = u64::from(f);
        }
        if ratio > SOAK_ENERGY_BOUND {
            r.failure = Some(format!("frame {f}: energy gain {ratio:.3e} M|g|L above the bound"));
        }
        if f % 1024 == 0 {
            bar.set_position(u64::from(f));
        }
    });
    bar.finish_and_clear();
    if let Err(e) = result {
        r.failure.get_or_insert(format!("step failed: {e:?}"));
    }
    Ok(r)
}

/// `½ m |v|² − m g·x` of one item of inverse mass `w` (0 for `w ≤ 0`).
fn item_energy(w: f64, x: [f64; 3], v: [f64; 3], g: [f64; 3]) -> f64 {
    if w <= 0.0 {
        return 0.0;
    }
    let m = 1.0 / w;
    0.5 * m * dot(v, v) - m * dot(g, x)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn v3<R: Real>(v: smolpbd::Vec3<R>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

/// Total energy of a scene's particles and bodies (see the module doc), J.
fn view_energy<R: Real>(w: &dyn SceneView<R>) -> f64 {
    let g = v3(w.config().gravity);
    let mut e = 0.0;
    w.for_each_particle_state(&mut |x, v, inv_m| e += item_energy(inv_m.to_f64(), v3(x), v3(v), g));
    w.for_each_body_state(&mut |b| {
        let (x, v, omega, l) = (v3(b.position), v3(b.velocity), v3(b.angular_velocity), v3(b.angular_momentum));
        e += body_energy(b.inv_mass.to_f64(), x, v, omega, l, g);
    });
    e
}

/// `½ m |v|² − m g·x + ½ ω·L` of one body: the linear part as for a
/// particle (0 for infinite mass), plus the rotational kinetic energy
/// `½ ω·L` (`L = I ω` is zero about axes of infinite inertia, so a body
/// that cannot rotate contributes nothing there).
fn body_energy(w: f64, x: [f64; 3], v: [f64; 3], omega: [f64; 3], l: [f64; 3], g: [f64; 3]) -> f64 {
    item_energy(w, x, v, g) + 0.5 * dot(omega, l)
}

/// `M |g| L` of a scene's particles and bodies (see the module doc).
fn view_energy_scale<R: Real>(w: &dyn SceneView<R>) -> f64 {
    let mut b = Extent::new();
    w.for_each_particle_state(&mut |x, _, inv_m| b.add(v3(x), inv_m.to_f64()));
    w.for_each_body_state(&mut |s| b.add(v3(s.position), s.inv_mass.to_f64()));
    b.scale(v3(w.config().gravity))
}

/// Every particle and body finite and inside `config.bounds` (per component).
fn view_check<R: Real>(w: &dyn SceneView<R>) -> Result<(), String> {
    let b = w.config().bounds;
    let inside = |x: smolpbd::Vec3<R>| [x.x, x.y, x.z].iter().all(|c| *c >= -b && *c <= b);
    let mut bad = None;
    w.for_each_particle_state(&mut |x, v, _| {
        if bad.is_none() && !(x.is_finite() && v.is_finite()) {
            bad = Some(format!("particle not finite: x {x:?} v {v:?}"));
        }
        if bad.is_none() && !inside(x) {
            bad = Some(format!("particle outside bounds {b:?}: {x:?}"));
        }
    });
    w.for_each_body_state(&mut |s| {
        let finite = [s.position, s.velocity, s.angular_velocity, s.angular_momentum].iter().all(|v| v.is_finite());
        if bad.is_none() && !finite {
            bad = Some(format!("body not finite: {s:?}"));
        }
        if bad.is_none() && !inside(s.position) {
            bad = Some(format!("body outside bounds {b:?}: {:?}", s.position));
        }
    });
    bad.map_or(Ok(()), Err)
}

/// Bounding box and moving mass, for the bound's scale `M |g| L`.
struct Extent {
    lo: [f64; 3],
    hi: [f64; 3],
    mass: f64,
}

impl Extent {
    fn new() -> Self {
        Self { lo: [f64::MAX; 3], hi: [f64::MIN; 3], mass: 0.0 }
    }
    fn add(&mut self, x: [f64; 3], inv_m: f64) {
        for ((lo, hi), c) in self.lo.iter_mut().zip(self.hi.iter_mut()).zip(x) {
            *lo = lo.min(c);
            *hi = hi.max(c);
        }
        if inv_m > 0.0 {
            self.mass += 1.0 / inv_m;
        }
    }
    /// `M |g| L` with `|g|` and `L` at least 1 (a weightless or point-sized
    /// scene still gets a finite scale).
    fn scale(&self, g: [f64; 3]) -> f64 {
        let diag = (0..3).map(|k| (self.hi[k] - self.lo[k]).max(0.0).powi(2)).sum::<f64>().sqrt().max(1.0);
        self.mass.max(f64::MIN_POSITIVE) * dot(g, g).sqrt().max(1.0) * diag
    }
}

/// Total energy of any world (see the module doc), including rigid bodies
/// (`½ m |v|² + ½ ω·L − m g·x`), J. The soak itself goes through
/// [`SceneView`] ([`view_energy`]); the tests check that both agree.
#[cfg_attr(not(test), allow(dead_code))]
pub fn energy<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    w: &World<R, P, C, K, S, B, J, BK>,
) -> f64 {
    let g = v3(w.config().gravity);
    let mut e = 0.0;
    for (h, x, _) in w.particles() {
        let inv_m = w.inv_mass(h).map(|r| r.to_f64()).unwrap_or(0.0);
        let v = w.velocity(h).map(v3).unwrap_or([0.0; 3]);
        e += item_energy(inv_m, v3(x), v, g);
    }
    for (h, x, _, _) in w.bodies() {
        let inv_m = w.body_inv_mass(h).map(|r| r.to_f64()).unwrap_or(0.0);
        let v = w.body_velocity(h).map(v3).unwrap_or([0.0; 3]);
        let omega = w.body_angular_velocity(h).map(v3).unwrap_or([0.0; 3]);
        let l = w.body_angular_momentum(h).map(v3).unwrap_or([0.0; 3]);
        e += body_energy(inv_m, v3(x), v, omega, l, g);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use smolpbd::{ParticleDesc, Vec3, WorldConfig};

    #[test]
    fn energy_is_kinetic_plus_gravitational_potential_of_finite_mass_particles() {
        // (mass kg, height m, speed m/s, expected J) with g = 9.81 m/s² down;
        // a fixed particle at 10 m moving at 5 m/s is added to each world and
        // must contribute nothing. Tolerance 1e-4 J (f32 inputs).
        let table = [(1.0, 0.0, 0.0, 0.0), (2.0, 10.0, 0.0, 196.2), (0.5, 0.0, 4.0, 4.0), (3.0, -2.0, 1.0, -57.36)];
        for (m, y, v, want) in table {
            let mut w: World<f32, 4, 1, 1> = World::new(WorldConfig::default());
            let d = ParticleDesc::new(Vec3::new(0.0, y as f32, 0.0)).with_velocity(Vec3::new(v as f32, 0.0, 0.0));
            w.add_particle(d.with_mass(m as f32)).unwrap();
            let fixed = ParticleDesc::new(Vec3::new(0.0, 10.0, 0.0)).with_velocity(Vec3::new(5.0, 0.0, 0.0)).fixed();
            w.add_particle(fixed).unwrap();
            let e = energy(&w);
            assert!((e - want).abs() < 1e-4, "m={m} y={y} v={v}: E={e}, want {want}");
        }
    }

    #[test]
    fn body_energy_counts_linear_rotational_and_potential_parts_through_the_view() {
        // A 2 m sphere-less body with explicit mass properties: (mass kg,
        // principal inertia kg·m², height m, speed m/s, spin rad/s about x,
        // expected J = ½ m v² + ½ I ω² + m g h). A static body moving at
        // 3 m/s must add nothing. Tolerance 1e-3 J (f32 inputs, the spin
        // goes through the quaternion of the body).
        let table = [
            (1.0, 1.0, 0.0, 0.0, 0.0, 0.0),
            (2.0, 0.5, 3.0, 0.0, 0.0, 58.86),
            (4.0, 2.0, 0.0, 1.5, 0.0, 4.5),
            (1.0, 0.25, 0.0, 0.0, 4.0, 2.0),
            (3.0, 1.0, -1.0, 2.0, 2.0, -29.43 + 6.0 + 2.0),
        ];
        for (m, inertia, y, v, spin, want) in table {
            let mut w: World<f32, 1, 1, 1, 1, 2> = World::new(WorldConfig::default());
            let props = smolpbd::MassProperties::new(m as f32, Vec3::splat(inertia as f32)).unwrap();
            let d = smolpbd::BodyDesc::dynamic(Vec3::new(0.0, y as f32, 0.0), props)
                .with_velocity(Vec3::new(0.0, 0.0, v as f32))
                .with_angular_velocity(Vec3::new(spin as f32, 0.0, 0.0));
            w.add_body(d).unwrap();
            w.add_body(smolpbd::BodyDesc::fixed(Vec3::Y).with_velocity(Vec3::new(3.0, 0.0, 0.0))).unwrap();
            let (direct, viewed) = (energy(&w), view_energy::<f32>(&w));
            assert!((direct - want).abs() < 1e-3, "m={m} I={inertia} y={y} v={v} w={spin}: E={direct}, want {want}");
            assert!((viewed - direct).abs() < 1e-9, "view {viewed} vs world {direct}");
        }
    }
}
