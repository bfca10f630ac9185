//! smolpbd beside rapier3d: the same scenes, f32, 60 Hz, one process.
//!
//! `cargo run --release` runs every scene with sleeping off and on in both
//! engines and prints a markdown table; `--help` lists the options.

mod rap;
mod scene;
mod smol;

use scene::{Figure, Scene};
use std::hint::black_box;
use std::process::Command;
use std::time::{Duration, Instant};

/// One engine's world of one scene.
pub trait Sim {
    /// One frame (1/60 s).
    fn step(&mut self);
    /// Centre of every body, in the scene's order.
    fn positions(&self) -> Vec<[f32; 3]>;
    /// Largest anchor-to-anchor distance of any joint, m.
    fn joint_error(&self) -> f32;
    /// Anything worth a footnote (dropped contacts, bodies asleep).
    fn notes(&self) -> String;
}

/// Frames that are not measured (sleeping on: the first half). Not inlined,
/// and its body differs from [`timed_step`]'s (the `black_box` constant):
/// with identical bodies LLVM merges the two functions into one symbol and
/// callgrind would count these frames too.
#[inline(never)]
fn warm_step(sim: &mut dyn Sim) {
    sim.step();
    black_box(0u32);
}

/// The measured frames: the only function whose instructions callgrind
/// counts (`--collect-atstart=no --toggle-collect=*timed_step*`).
#[inline(never)]
fn timed_step(sim: &mut dyn Sim) {
    sim.step();
    black_box(1u32);
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Engine {
    Smol,
    Rapier,
}

impl Engine {
    fn name(self) -> &'static str {
        match self {
            Engine::Smol => "smolpbd",
            Engine::Rapier => "rapier",
        }
    }
}

struct Options {
    scenes: Vec<String>,
    engines: Vec<Engine>,
    sleeps: Vec<bool>,
    frames: Option<u32>,
    valgrind: bool,
    ir_frames: u32,
    ir_sleep: bool,
    child: bool,
    collect_last: Option<u32>,
}

const HELP: &str = "smolpbd-compare: the same scenes in smolpbd and rapier3d 0.36.1

USAGE: cargo run --release -- [OPTIONS]

  --scene NAME        pyramid20 | pyramid30 | spheres512 | stack10 | chain20 (default: all)
  --engine E          smolpbd | rapier (default: both)
  --sleep on|off      (default: both)
  --frames N          frames per run instead of each scene's own (sleeping on runs N untimed, then times N)
  --no-valgrind       no instruction columns
  --ir-frames K       callgrind counts frames 1..K of a sleeping-off run (default 30)
  --ir-sleep          also count sleeping-on rows: the whole run under valgrind, the last K timed frames counted (slow)
";

fn parse() -> Options {
    let mut o = Options {
        scenes: scene::NAMES.iter().map(|s| s.to_string()).collect(),
        engines: vec![Engine::Smol, Engine::Rapier],
        sleeps: vec![false, true],
        frames: None,
        valgrind: true,
        ir_frames: 30,
        ir_sleep: false,
        child: false,
        collect_last: None,
    };
    let mut args = std::env::args().skip(1);
    let need = |a: Option<String>, what: &str| a.unwrap_or_else(|| die(&format!("{what} needs a value")));
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scene" => {
                let s = need(args.next(), "--scene");
                if scene::by_name(&s).is_none() {
                    die(&format!("unknown scene {s}"));
                }
                o.scenes = vec![s];
            }
            "--engine" => {
                o.engines = match need(args.next(), "--engine").as_str() {
                    "smolpbd" => vec![Engine::Smol],
                    "rapier" => vec![Engine::Rapier],
                    e => die(&format!("unknown engine {e}")),
                }
            }
            "--sleep" => {
                o.sleeps = match need(args.next(), "--sleep").as_str() {
                    "on" => vec![true],
                    "off" => vec![false],
                    s => die(&format!("--sleep on|off, not {s}")),
                }
            }
            "--frames" => o.frames = Some(need(args.next(), "--frames").parse().unwrap_or_else(|_| die("--frames N"))),
            "--ir-frames" => {
                o.ir_frames = need(args.next(), "--ir-frames").parse().unwrap_or_else(|_| die("--ir-frames K"))
            }
            "--ir-sleep" => o.ir_sleep = true,
            "--no-valgrind" => o.valgrind = false,
            "--child" => o.child = true,
            "--collect-last" => o.collect_last = Some(need(args.next(), "--collect-last").parse().unwrap()),
            "--help" | "-h" => {
                print!("{HELP}");
                std::process::exit(0);
            }
            a => die(&format!("unknown argument {a} (--help)")),
        }
    }
    o
}

fn die(msg: &str) -> ! {
    eprintln!("error: {msg}");
    std::process::exit(2);
}

/// What one run measured.
struct Run {
    frames_timed: u32,
    frames_total: u32,
    ms_per_frame: f64,
    /// The stability figure, m (the one the ratio is taken of).
    figure: f32,
    /// The figure in words.
    figure_text: String,
    notes: String,
}

fn mm(x: f32) -> String {
    format!("{:.3} mm", x * 1000.0)
}

/// Builds `scene` in `engine` and runs it: `frames` frames, or with
/// sleeping on `frames` untimed then `frames` timed. With `collect_last`
/// only the last that many timed frames go through [`timed_step`] (the
/// callgrind child); the figures are measured outside the timed calls.
fn run(scene: &Scene, engine: Engine, sleep: bool, frames: u32, collect_last: Option<u32>) -> Run {
    let mut sim = match engine {
        Engine::Smol => smol::new(scene, sleep),
        Engine::Rapier => rap::new(scene, sleep),
    };
    let warm = if sleep { frames } else { 0 };
    let total = warm + frames;
    let collect_from = total - collect_last.unwrap_or(frames).min(frames);
    let x0 = sim.positions();
    let mut timed = Duration::ZERO;
    let mut joint_error = 0.0f32;
    let (mut pen_max, mut pen_with) = (f32::NEG_INFINITY, "none");
    for f in 0..total {
        if f < collect_from {
            warm_step(&mut *sim);
        } else {
            let t = Instant::now();
            timed_step(black_box(&mut *sim));
            timed += t.elapsed();
        }
        match scene.figure {
            Figure::JointError => joint_error = joint_error.max(sim.joint_error()),
            Figure::Penetration if f + 60 >= total => {
                let (d, what) = scene::worst_penetration(scene, &sim.positions());
                if d > pen_max {
                    (pen_max, pen_with) = (d, what);
                }
            }
            _ => {}
        }
    }
    let x = sim.positions();
    let top = x.len() - 1;
    let (figure, figure_text) = match scene.figure {
        Figure::Drift => {
            let worst = x.iter().zip(&x0).map(|(a, b)| scene::dist(*a, *b)).fold(0.0, f32::max);
            let t = scene::dist(x[top], x0[top]);
            let h = scene::dist([x[top][0], 0.0, x[top][2]], [x0[top][0], 0.0, x0[top][2]]);
            (t, format!("top {} (x–z {}), worst box {}", mm(t), mm(h), mm(worst)))
        }
        Figure::TopHorizontalDrift => {
            let d = scene::dist([x[top][0], 0.0, x[top][2]], [x0[top][0], 0.0, x0[top][2]]);
            (d, format!("top {} (x–z)", mm(d)))
        }
        Figure::Penetration => {
            let (end, with) = scene::worst_penetration(scene, &x);
            (pen_max, format!("end {} ({with}), max of last 60 frames {} ({pen_with})", mm(end), mm(pen_max)))
        }
        Figure::JointError => (joint_error, format!("max {}", mm(joint_error))),
    };
    let timed_frames = total - collect_from;
    Run {
        frames_timed: timed_frames,
        frames_total: total,
        ms_per_frame: timed.as_secs_f64() * 1e3 / f64::from(timed_frames.max(1)),
        figure,
        figure_text,
        notes: sim.notes(),
    }
}

fn have_valgrind() -> bool {
    Command::new("valgrind").arg("--version").output().map(|o| o.status.success()).unwrap_or(false)
}

/// Instructions per counted frame: this binary again, under callgrind,
/// counting only inside [`timed_step`]. Sleeping off: frames 1..K. Sleeping
/// on (`--ir-sleep`): the whole run, the last K timed frames counted.
fn instructions(scene: &Scene, engine: Engine, sleep: bool, frames: u32, k: u32) -> Option<f64> {
    let exe = std::env::current_exe().ok()?;
    let out = format!("/tmp/smolpbd-compare-{}-{}-{}-{}.callgrind", std::process::id(), scene.name, engine.name(), sleep);
    let k = k.min(frames);
    let frames_arg = if sleep { frames } else { k };
    let status = Command::new("nice")
        .args(["-n", "10", "valgrind", "--tool=callgrind", "--collect-atstart=no", "--toggle-collect=*timed_step*"])
        .arg(format!("--callgrind-out-file={out}"))
        .arg(&exe)
        .args(["--child", "--no-valgrind", "--scene", scene.name, "--engine", engine.name()])
        .args(["--sleep", if sleep { "on" } else { "off" }])
        .args(["--frames", &frames_arg.to_string(), "--collect-last", &k.to_string()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .ok()?;
    if !status.success() {
        eprintln!("callgrind run of {} {} failed: {status}", scene.name, engine.name());
        return None;
    }
    let text = std::fs::read_to_string(&out).ok()?;
    let _ = std::fs::remove_file(&out);
    let line = text.lines().find(|l| l.starts_with("totals:")).or_else(|| text.lines().find(|l| l.starts_with("summary:")))?;
    let ir: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(ir / f64::from(k))
}

fn fmt_ms(x: Option<f64>) -> String {
    match x {
        Some(v) if v >= 0.1 => format!("{v:.2}"),
        Some(v) => format!("{v:.4}"),
        None => "–".into(),
    }
}

fn fmt_ir(x: Option<f64>) -> String {
    match x {
        Some(v) if v >= 1e6 => format!("{:.1} M", v / 1e6),
        Some(v) => format!("{:.0} k", v / 1e3),
        None => "–".into(),
    }
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => {
            let r = a / b;
            match r {
                r if r >= 100.0 => format!("{r:.0}×"),
                r if r >= 10.0 => format!("{r:.1}×"),
                r if r >= 0.1 => format!("{r:.2}×"),
                r => format!("{r:.3}×"),
            }
        }
        _ => "–".into(),
    }
}

fn main() {
    let o = parse();
    // A large stack for the worlds' construction (a ~1 MiB smolpbd world may
    // pass through the stack in `Box::new(World::new(..))`).
    let h = std::thread::Builder::new().stack_size(64 << 20).spawn(move || main_inner(o)).unwrap();
    h.join().unwrap();
}

fn main_inner(o: Options) {
    if o.child {
        let scene = scene::by_name(&o.scenes[0]).unwrap();
        let frames = o.frames.unwrap_or(scene.frames);
        let r = run(&scene, o.engines[0], o.sleeps[0], frames, o.collect_last);
        println!("{} {:.4} ms/frame {}", r.frames_timed, r.ms_per_frame, r.figure_text);
        return;
    }
    let valgrind = o.valgrind && have_valgrind();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("smolpbd vs rapier3d 0.36.1 (enhanced-determinism), f32, dt 1/60, gravity −9.81, density 1000, restitution 0");
    println!("load average at start: {}", load.split_whitespace().take(3).collect::<Vec<_>>().join(" "));
    if valgrind {
        println!(
            "instructions: callgrind, inside the stepping function only; sleeping off: frames 1–{}{}",
            o.ir_frames,
            if o.ir_sleep { "; sleeping on: the last timed frames of the whole run" } else { "; sleeping on: not counted (--ir-sleep)" }
        );
    }
    println!();
    println!(
        "| scene | sleeping | frames timed of run | smolpbd settings | rapier settings | smolpbd ms/frame | rapier ms/frame | time ratio smolpbd/rapier{} | smolpbd stability | rapier stability | stability ratio smolpbd/rapier |",
        if valgrind { " | smolpbd instr/frame | rapier instr/frame | instr ratio" } else { "" }
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|{}", if valgrind { "---|---|---|" } else { "" });
    let mut notes = Vec::new();
    for name in &o.scenes {
        let scene = scene::by_name(name).unwrap();
        let frames = o.frames.unwrap_or(scene.frames);
        for &sleep in &o.sleeps {
            let mut runs: [Option<Run>; 2] = [None, None];
            let mut irs: [Option<f64>; 2] = [None, None];
            for &e in &o.engines {
                let i = e as usize;
                let r = run(&scene, e, sleep, frames, None);
                eprintln!("{} {} sleep {}: {:.3} ms/frame, {}", name, e.name(), sleep, r.ms_per_frame, r.figure_text);
                if !r.notes.is_empty() {
                    notes.push(format!("{name}, sleeping {}: {}", if sleep { "on" } else { "off" }, r.notes));
                }
                runs[i] = Some(r);
                if valgrind && (!sleep || o.ir_sleep) {
                    irs[i] = instructions(&scene, e, sleep, frames, o.ir_frames);
                    eprintln!("  instructions/frame {}", fmt_ir(irs[i]));
                }
            }
            let ms = |r: &Option<Run>| r.as_ref().map(|r| r.ms_per_frame);
            let fig = |r: &Option<Run>| r.as_ref().map_or("–".to_string(), |r| r.figure_text.clone());
            let stab = |r: &Option<Run>| r.as_ref().map(|r| f64::from(r.figure));
            let timed = runs.iter().flatten().next().map(|r| {
                if r.frames_total > r.frames_timed {
                    format!("{}–{} of {}", r.frames_total - r.frames_timed + 1, r.frames_total, r.frames_total)
                } else {
                    format!("1–{} of {}", r.frames_total, r.frames_total)
                }
            });
            let sleeping = if sleep { "on" } else { "off" };
            let ir_cols = if valgrind {
                format!(" | {} | {} | {}", fmt_ir(irs[0]), fmt_ir(irs[1]), ratio(irs[0], irs[1]))
            } else {
                String::new()
            };
            println!(
                "| {} | {} | {} | {} | {} | {} | {} | {}{} | {} | {} | {} |",
                name,
                sleeping,
                timed.unwrap_or_default(),
                smol::settings(&scene),
                rap::settings(&scene),
                fmt_ms(ms(&runs[0])),
                fmt_ms(ms(&runs[1])),
                ratio(ms(&runs[0]), ms(&runs[1])),
                ir_cols,
                fig(&runs[0]),
                fig(&runs[1]),
                ratio(stab(&runs[0]), stab(&runs[1])),
            );
        }
    }
    if !notes.is_empty() {
        println!();
        for n in notes {
            println!("- {n}");
        }
    }
}
