//! `soak`: every scene stepped for many frames (10⁶ by default), checking
//! on every frame that the step succeeds, that all state stays finite and
//! inside `config.bounds`, and that the total energy stays bounded (issue 8).
//!
//! ```text
//! smolpbd-harness soak [--frames N] [--scalar f32|q16|q32] [--scene NAME[,NAME…]]
//!                      [--skip NAME[,NAME…]] [--trace K] [--no-progress]
//! ```
//!
//! Without `--scene` every scene of [`Scene::ALL`] is soaked (the contact
//! scenes and the 465-box `pyramid_large` benchmark included; at ~40 ms a
//! frame it is the one to `--skip` in a short run). `--trace K` prints the
//! energy gain and the bound every `K` frames.
//!
//! ## Energy
//! Energy (J) is computed in f64 from the public accessors:
//! `E = Σ_particles (½ m |v|² − m g·x) + Σ_bodies (½ m |v|² + ½ ω·L − m g·x)`
//! over particles and bodies of finite mass (`m = 1/w`, `L` the body's
//! angular momentum), with the world's gravity `g`. Infinite-mass (static,
//! kinematic) particles and bodies are left out: they have no kinetic
//! energy the solver could give them and their potential is constant.
//! The reference `E_ref` is re-taken whenever the particle or body count
//! changes (the pour's spawner adds energy; between spawns the solver may
//! only lose it).
//!
//! Work done on the scene from outside is counted, not forgiven by a wider
//! bound: `cloth_box`'s push is a constant force `F` on the box during
//! frames `PUSH_START..PUSH_END`, whose work over a frame is exactly
//! `F·Δx_box`; it is added to `E_ref`. `door`'s velocity motor does work
//! `τ·Δθ` with `|τ| ≤ τ_max` (40 N·m): its allowance is `τ_max Σ |ω·a| dt`
//! over frames (`a` the hinge axis, `ω` at the end of each frame).
//!
//! ## The bound
//! The checked quantity is the gain `ΔE = E(t) − E_ref − W_push(t)`, in
//! units of `S = M |g| L` (the energy it takes to lift the whole moving mass
//! `M` by the scene's initial size `L`, bounding-box diagonal, with `|g|`
//! and `L` at least 1). It must satisfy, on every frame,
//!
//! `ΔE ≤ B₀ S + G(t) + Wₖ(t) + τ_max Σ|ω·a| dt`
//!
//! - `B₀ S` ([`SOAK_ENERGY_BOUND`] = 0.05): the solver itself. Projection is
//!   dissipative, damping and friction remove energy, so PBD can only gain
//!   by the position-level error of one iteration: a residual constraint
//!   error `e` left at the end of a substep is corrected in the next one and
//!   becomes a velocity `e/h` (a whip's tip, a joint at its limit, a contact
//!   pushed out at `contact_push_speed`). A guard against a solver that
//!   pumps energy in, not a tight fit (f32 scenes stay below 4·10⁻² S; the
//!   largest, door, is its motor's work).
//! - `G(t) = q/(2h²) Σ m_i |ĝ·(x_i(t) − x_i,ref)|`: gravity on the position
//!   lattice. Velocities are re-derived from positions every substep
//!   (`v = Δx/h`), so a body in free flight moves by a whole number `k` of
//!   quanta `q` per substep and gravity adds `round(h² |g| / q)` quanta to
//!   `k` each substep: it falls with `g'` where `|g' − |g|| ≤ q/(2h²)`
//!   (Q16.16 at 60 Hz: 1/240 s is 273 q, `h²|g|` 11.16 q → 11, g' 1.4 %
//!   low; 8 substeps 2.81 q → 3, +6.8 %; 16 substeps 0.69 q → 1, +43 %). It
//!   moves as if in a conservative field `g'`, so the energy measured with
//!   `g` is off by `(g' − g)` times its mass-weighted vertical travel:
//!   bounded, and at most `q/(2h²|g|)` of `S` per `L` of travel. (This is
//!   now a margin more than a term: particles keep the part of `h v` the
//!   position cannot hold in their velocity, `v + (p − p̃)/h`, and so do
//!   fixed-point bodies since the velocity carry of
//!   `Bodies::update_velocities`, which also ended the one failure of this
//!   bound, cloth_bar in Q16.16; free flight then falls with `g` to the
//!   velocity's resolution. Kinematic bodies and f32 bodies still use
//!   `Δx/h`, where f32's `q` makes the term negligible.)
//! - `Wₖ(t) = Z (2q/h) √n K_max`: the rounding walk. Each substep the
//!   state is rounded to the quantum (a position to `q/2`, a quaternion
//!   component to `q/2` after the product and normalisation), and the
//!   velocities re-derived from it (`ω = 2 Δq_xyz/(h Δq_w)`) change by up to
//!   `~2q/h` per component; unlike free-flight translation (where the
//!   lattice makes `v = Δx/h` idempotent) a rotation or a constraint maps
//!   lattice points off the lattice, so the change is a fresh, unbiased
//!   error every substep, and `E` changes by `p·δv + L·δω`: a random walk of
//!   `n` substeps since the reference with spread `√n (2q/h) K` for
//!   `K = √(Σ |p_i|² + Σ |L_i|²)` (`K_max` its largest value since the
//!   reference). `Z` = [`WALK_SIGMAS`] = 4: the spin scene, a free body at
//!   10 rad/s, walks by 1.45 `(2q/h)|L|` per substep in Q16.16 (|L| changed
//!   by 1.1·10⁻³ per substep rms over 8·10⁴ substeps, measured), so 4 is
//!   2.8 of its standard deviations; f32's spin drift (−1.8·10⁻³ of E in
//!   2·10⁴ frames) is within the same model. The check still catches a
//!   systematic gain, which grows like `n`, not `√n`.
//!
//! `q` is the scalar's quantum: `2⁻¹⁶` (Q16.16), `2⁻³²` (Q32.32), and for
//! f32 the spacing at the scene's largest coordinate, `2⁻²³ max(1, |x|_max)`
//! (a quaternion component is at most 1). `h` is the world's own substep
//! (`config.substep()`, rounded in fixed point). For Q32.32 both
//! resolution terms are negligible; for f32 the walk of a fast spin is the
//! largest; for Q16.16 they dominate: the resolution, not the solver,
//! limits how well Q16 keeps energy, and the soak prints how much of the
//! bound each scene used.
//!
//! The soak reports per scene the largest `ΔE/S` and the largest
//! `ΔE/bound`. Exit status: 0 every check held, 1 a check failed, 2 usage
//! error.

use indicatif::{ProgressBar, ProgressStyle};
use smolpbd::scenes::{self, rigid_cloth_box, rigid_door, Scene, SceneView};
use smolpbd::{Real, ScalarKind, World, Q16, Q32};

/// `B₀`: the solver's allowed energy gain, in units of `M |g| L` (see the
/// module doc). The observed f32 maxima are far below this but for the
/// door (its motor's work, also allowed separately); it is a guard against
/// a solver that pumps energy in, not a tight fit.
pub const SOAK_ENERGY_BOUND: f64 = 0.05;

/// `Z`: the rounding walk's allowance in units of its per-substep spread
/// `(2q/h) K` times `√n` (see the module doc).
pub const WALK_SIGMAS: f64 = 4.0;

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

/// Scenes named in a comma-separated list.
fn scene_list(list: &str) -> Result<Vec<Scene>, String> {
    list.split(',').map(|n| Scene::from_name(n).ok_or(format!("unknown scene {n:?}"))).collect()
}

fn soak_cmd(args: &[String]) -> Result<bool, String> {
    let frames: u64 = match flag(args, "--frames") {
        Some(s) => s.parse().map_err(|_| format!("bad --frames {s:?}"))?,
        None => 1_000_000,
    };
    let trace: u64 = match flag(args, "--trace") {
        Some(s) => s.parse().ok().filter(|&k| k > 0).ok_or(format!("bad --trace {s:?}"))?,
        None => 0,
    };
    let scalar = flag(args, "--scalar").unwrap_or("f32");
    if !["f32", "q16", "q32"].contains(&scalar) {
        return Err(format!("unknown scalar {scalar:?} (f32, q16, q32)"));
    }
    let progress = !args.iter().any(|a| a == "--no-progress");
    let mut list = match flag(args, "--scene") {
        Some(n) => scene_list(n)?,
        None => Scene::ALL.to_vec(),
    };
    if let Some(skip) = flag(args, "--skip") {
        let skip = scene_list(skip)?;
        list.retain(|s| !skip.contains(s));
    }
    let mut all_ok = true;
    for scene in list {
        let opts = Options { frames, progress, trace };
        let r = match scalar {
            "f32" => soak::<f32>(scene, opts),
            "q16" => soak::<Q16>(scene, opts),
            _ => soak::<Q32>(scene, opts),
        }?;
        println!(
            "soak {:13} {:3} frames {:>7}  E0 {:+.4e} J  max gain {:+.2e} S at frame {} (bound there {:.2e} S), \
             max gain/bound {:+.3} at frame {}  {}",
            scene.name(),
            scalar,
            r.frames,
            r.e0,
            r.max_gain_ratio,
            r.max_gain_frame,
            r.bound_at_max_gain,
            r.max_use,
            r.max_use_frame,
            match &r.failure {
                None => "ok".to_string(),
                Some(f) => format!("FAILED: {f}"),
            }
        );
        all_ok &= r.failure.is_none();
    }
    Ok(all_ok)
}

/// How to run one scene's soak.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Frames to step.
    pub frames: u64,
    /// Draw a progress bar.
    pub progress: bool,
    /// Print the gain and the bound every `trace` frames (0: never).
    pub trace: u64,
}

/// What one scene's soak observed.
#[derive(Debug)]
pub struct SoakReport {
    /// Frames stepped (fewer than asked if a check failed).
    pub frames: u64,
    /// Total energy at frame 0, J.
    pub e0: f64,
    /// The largest `ΔE / S` seen (see the module doc).
    pub max_gain_ratio: f64,
    /// The frame where it was seen.
    pub max_gain_frame: u64,
    /// The bound, in units of `S`, at that frame.
    pub bound_at_max_gain: f64,
    /// The largest `ΔE / bound` seen (1 is the limit).
    pub max_use: f64,
    /// The frame where it was seen.
    pub max_use_frame: u64,
    /// The first failed check, if any.
    pub failure: Option<String>,
}

/// Work done on a scene from outside (see the module doc).
#[derive(Clone, Copy, Debug)]
enum Driver {
    /// Nothing drives the scene.
    None,
    /// A constant force `force` (N) on body 0 during frames `frames`.
    Push { frames: (u32, u32), force: [f64; 3] },
    /// A velocity motor of at most `max_torque` N·m about world `axis` on
    /// body 0.
    Motor { axis: [f64; 3], max_torque: f64 },
}

fn driver<R: Real>(scene: Scene) -> Driver {
    match scene {
        Scene::ClothBox => Driver::Push {
            frames: (rigid_cloth_box::PUSH_START, rigid_cloth_box::PUSH_END),
            force: v3(rigid_cloth_box::push::<R>()),
        },
        // The door's hinge axis is world y (rigid_door::populate).
        Scene::Door => match rigid_door::motor::<R>() {
            smolpbd::Motor::Velocity { max_torque, .. } => {
                Driver::Motor { axis: [0.0, 1.0, 0.0], max_torque: max_torque.to_f64() }
            }
            _ => Driver::None,
        },
        _ => Driver::None,
    }
}

/// The scalar's quantum `q` at coordinates up to `max_abs` (see the module
/// doc).
pub fn quantum<R: Real>(max_abs: f64) -> f64 {
    match R::KIND {
        ScalarKind::F32 => f64::from(f32::EPSILON) * max_abs.max(1.0),
        ScalarKind::Q16_16 => 2f64.powi(-16),
        ScalarKind::Q32_32 => 2f64.powi(-32),
    }
}

/// The energy bookkeeping of a soak between two references (see the
/// module doc): everything in f64, from the public state.
#[derive(Debug, Default)]
pub struct Ledger {
    /// `E_ref`, J (the push's work added as it is done).
    pub e_ref: f64,
    /// `S = M |g| L`, J.
    pub scale: f64,
    /// The quantum `q`.
    pub q: f64,
    /// The substep `h`, s.
    pub h: f64,
    /// Substeps per frame.
    pub substeps: u64,
    /// `m_i ĝ·x_i` at the reference, per particle then body.
    pub fall_ref: Vec<f64>,
    /// Frames since the reference.
    pub frames: u64,
    /// `K_max`, J·s (kg·m²/s).
    pub k_max: f64,
    /// The motor's allowance so far, J.
    pub motor: f64,
}

impl Ledger {
    /// The bound on `ΔE` now, J, given `Σ m_i |ĝ·Δx_i|` (kg·m).
    pub fn bound(&self, travel: f64) -> f64 {
        let n = (self.frames * self.substeps) as f64;
        let lattice = if self.h > 0.0 { self.q / (2.0 * self.h * self.h) * travel } else { 0.0 };
        let walk = if self.h > 0.0 { WALK_SIGMAS * 2.0 * self.q / self.h * n.sqrt() * self.k_max } else { 0.0 };
        SOAK_ENERGY_BOUND * self.scale + lattice + walk + self.motor
    }
}

/// Soaks `scene` with scalar `R` (through [`scenes::run_view`], so scenes
/// that feed input every frame, like the pour's spawner and the cloth_box
/// push, run as they do everywhere else).
pub fn soak<R: Real>(scene: Scene, opts: Options) -> Result<SoakReport, String> {
    let frames32 = u32::try_from(opts.frames).map_err(|_| format!("--frames {} above u32::MAX", opts.frames))?;
    let bar = if opts.progress { ProgressBar::new(opts.frames) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{prefix:>13} [{bar:40}] {pos}/{len} frames {per_sec} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(scene.name());
    let mut r = SoakReport {
        frames: 0,
        e0: 0.0,
        max_gain_ratio: f64::MIN,
        max_gain_frame: 0,
        bound_at_max_gain: 0.0,
        max_use: f64::MIN,
        max_use_frame: 0,
        failure: None,
    };
    let drive = driver::<R>(scene);
    let mut ledger = Ledger::default();
    let (mut count, mut box_x) = ((usize::MAX, usize::MAX), None::<[f64; 3]>);
    let result = scenes::run_view::<R>(scene, frames32, &mut |f, w: &dyn SceneView<R>| {
        if r.failure.is_some() {
            return;
        }
        let config = w.config();
        let (g, dt) = (v3(config.gravity), config.dt.to_f64());
        let e = view_energy(w);
        let items = view_items(w);
        if (w.particle_count(), w.body_count()) != count {
            count = (w.particle_count(), w.body_count());
            let max_abs = items.iter().flat_map(|it| it.x).fold(0.0f64, |a, c| a.max(c.abs()));
            ledger = Ledger {
                e_ref: e,
                scale: view_energy_scale(w),
                q: quantum::<R>(max_abs),
                h: config.substep().to_f64(),
                substeps: u64::from(config.substeps),
                fall_ref: items.iter().map(|it| it.fall(g)).collect(),
                frames: 0,
                k_max: 0.0,
                motor: 0.0,
            };
            if f == 0 {
                r.e0 = e;
            }
        }
        let body0 = w.body_count().checked_sub(1).and_then(|_| items.get(w.particle_count()));
        if f == 0 {
            box_x = body0.map(|b| b.x);
            return;
        }
        r.frames = u64::from(f);
        ledger.frames += 1;
        if let Err(msg) = view_check(w) {
            r.failure = Some(format!("frame {f}: {msg}"));
            return;
        }
        match drive {
            Driver::Push { frames: (a, b), force } => {
                // The force acted during this frame's step: its work is F·Δx.
                if let (Some(x1), Some(x0)) = (body0.map(|b| b.x), box_x) {
                    if (a..b).contains(&f) {
                        ledger.e_ref += dot(force, [x1[0] - x0[0], x1[1] - x0[1], x1[2] - x0[2]]);
                    }
                }
            }
            Driver::Motor { axis, max_torque } => {
                if let Some(b) = body0 {
                    ledger.motor += max_torque * dot(b.omega, axis).abs() * dt;
                }
            }
            Driver::None => {}
        }
        box_x = body0.map(|b| b.x);
        let k = items.iter().map(|it| dot(it.p, it.p) + dot(it.l, it.l)).sum::<f64>().sqrt();
        ledger.k_max = ledger.k_max.max(k);
        let travel: f64 = items.iter().zip(&ledger.fall_ref).map(|(it, r0)| (it.fall(g) - r0).abs()).sum();
        let gain = e - ledger.e_ref;
        let bound = ledger.bound(travel);
        let (ratio, used) = (gain / ledger.scale, gain / bound);
        if !(ratio.is_finite() && used.is_finite()) {
            r.failure = Some(format!("frame {f}: energy not finite"));
            return;
        }
        if ratio > r.max_gain_ratio {
            r.max_gain_ratio = ratio;
            r.max_gain_frame = u64::from(f);
            r.bound_at_max_gain = bound / ledger.scale;
        }
        if used > r.max_use {
            r.max_use = used;
            r.max_use_frame = u64::from(f);
        }
        if opts.trace > 0 && u64::from(f) % opts.trace == 0 {
            bar.suspend(|| {
                println!("trace {} frame {f}: gain {ratio:+.3e} S, bound {:.3e} S", scene.name(), bound / ledger.scale)
            });
        }
        if gain > bound {
            r.failure =
                Some(format!("frame {f}: energy gain {ratio:.3e} S above the bound {:.3e} S", bound / ledger.scale));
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

/// One particle's or body's motion, in f64, for the bound's terms.
struct Item {
    /// Position, m.
    x: [f64; 3],
    /// Mass (0 for infinite mass), kg.
    m: f64,
    /// Linear momentum, kg·m/s.
    p: [f64; 3],
    /// Angular velocity, rad/s (zero for a particle).
    omega: [f64; 3],
    /// Angular momentum, kg·m²/s (zero for a particle).
    l: [f64; 3],
}

impl Item {
    /// `m ĝ·x`, kg·m (0 without gravity).
    fn fall(&self, g: [f64; 3]) -> f64 {
        let n = dot(g, g).sqrt();
        if n > 0.0 {
            self.m * dot(g, self.x) / n
        } else {
            0.0
        }
    }
}

/// Every particle (slot order), then every body (slot order).
fn view_items<R: Real>(w: &dyn SceneView<R>) -> Vec<Item> {
    let mut items = Vec::with_capacity(w.particle_count() + w.body_count());
    let mass = |inv_m: f64| if inv_m > 0.0 { 1.0 / inv_m } else { 0.0 };
    w.for_each_particle_state(&mut |x, v, inv_m| {
        let m = mass(inv_m.to_f64());
        let v = v3(v);
        items.push(Item { x: v3(x), m, p: [m * v[0], m * v[1], m * v[2]], omega: [0.0; 3], l: [0.0; 3] });
    });
    w.for_each_body_state(&mut |b| {
        let m = mass(b.inv_mass.to_f64());
        let v = v3(b.velocity);
        let l = if m > 0.0 { v3(b.angular_momentum) } else { [0.0; 3] };
        items.push(Item { x: v3(b.position), m, p: [m * v[0], m * v[1], m * v[2]], omega: v3(b.angular_velocity), l });
    });
    items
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
pub fn view_energy<R: Real>(w: &dyn SceneView<R>) -> f64 {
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
