//! `record` and `replay`: a scene's input stream and every frame's hash,
//! written to a file and re-run in another process (issue 6).
//!
//! ```text
//! smolpbd-harness record SCENE [--frames N] [--scalar f32|q16|q32] --out FILE
//! smolpbd-harness replay FILE [--perturb FRAME]
//! smolpbd-harness roundtrip [--steps N] [--scalar f32|q16|q32] [--scene NAME]
//! ```
//!
//! `roundtrip` is issue 6's snapshot check at its release length, for every
//! scene and scalar (or the ones named): a world restored from the snapshot
//! taken at step 0 re-serialises to the same bytes, reproduces every one of
//! the original's hashes up to step `N / 2` and then serialises to exactly
//! the original's snapshot of step `N / 2`; restored from that snapshot
//! (mid-motion) it re-serialises to the same bytes and reproduces every one
//! of the original's next hashes up to step `N`, ending in the original's
//! final snapshot (`N` default 600; the rigid contact scenes 240;
//! `pyramid_large`, the 465-box benchmark, 60: [`default_roundtrip_steps`]).
//! `tests/snapshot.rs` runs the same check at the debug length.
//!
//! `record` builds the scene, and on every frame applies a scripted input
//! stream (an impulse on one live particle every 20 frames, the kind of input
//! a game sends) through [`World::apply`], steps, and writes the inputs and
//! the frame's state hash; every [`KEYFRAME`] frames it also writes a full
//! snapshot. `replay` rebuilds the scene, applies the *recorded* inputs and
//! compares every hash. At the first divergent frame it reports the frame,
//! runs on to the next keyframe and prints a field-level diff (which
//! particle, constraint or collider, which field, both values with their
//! bits) between the recorded snapshot and its own state there.
//! `--perturb FRAME` adds one tiny extra impulse at that frame, to see a
//! divergence report on purpose. Exit status: 0 all hashes match, 1
//! divergence, 2 usage or file error.
//!
//! File format (little-endian): `b"SPBR"`, format `u32` = 1, scalar `u8`
//! ([`ScalarKind`]), scene name (`u8` length, bytes), frames `u32`, keyframe
//! interval `u32`, the initial state hash `u64`; then per frame: input count
//! `u8`, each input as `u8` length + [`Input::encode`] bytes, the hash `u64`
//! after the step, and on keyframes a `u32` length + [`World::snapshot`]
//! bytes.

use smolpbd::scenes::{self, Scene, SceneVisitor};
use smolpbd::{Input, Real, ScalarKind, Vec3, World, WorldConfig, Q16, Q32};
use std::fmt::Write as _;

/// A full snapshot is stored every this many frames.
pub const KEYFRAME: u32 = 30;
const MAGIC: &[u8; 4] = b"SPBR";
const FORMAT: u32 = 1;

/// Handles `record` and `replay`; `None` if `args[1]` is neither (the
/// caller's own subcommands then run). `Some(exit status)` otherwise.
pub fn dispatch(args: &[String]) -> Option<i32> {
    let cmd = args.get(1)?.as_str();
    let rest = &args[2..];
    let result = match cmd {
        "record" => record_cmd(rest),
        "replay" => replay_cmd(rest),
        "roundtrip" => roundtrip_cmd(rest),
        _ => return None,
    };
    Some(match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("{cmd}: {e}");
            2
        }
    })
}

fn flag<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(String::as_str)
}

fn record_cmd(args: &[String]) -> Result<i32, String> {
    let usage = "usage: record SCENE [--frames N] [--scalar f32|q16|q32] --out FILE";
    let name = args.first().ok_or(usage)?;
    let scene = Scene::from_name(name).ok_or_else(|| format!("unknown scene {name:?}"))?;
    let frames = match flag(args, "--frames") {
        Some(n) => n.parse::<u32>().map_err(|e| format!("--frames: {e}"))?,
        None => scene.frames(),
    };
    let scalar = match flag(args, "--scalar").unwrap_or("f32") {
        "f32" => ScalarKind::F32,
        "q16" => ScalarKind::Q16_16,
        "q32" => ScalarKind::Q32_32,
        s => return Err(format!("unknown scalar {s:?}")),
    };
    let out = flag(args, "--out").ok_or(usage)?;
    let bytes = record(scene, scalar, frames)?;
    std::fs::write(out, &bytes).map_err(|e| format!("{out}: {e}"))?;
    println!("recorded {} ({scalar:?}), {frames} frames, {} bytes -> {out}", scene.name(), bytes.len());
    Ok(0)
}

fn replay_cmd(args: &[String]) -> Result<i32, String> {
    let file = args.first().ok_or("usage: replay FILE [--perturb FRAME]")?;
    let perturb = match flag(args, "--perturb") {
        Some(f) => Some(f.parse::<u32>().map_err(|e| format!("--perturb: {e}"))?),
        None => None,
    };
    let bytes = std::fs::read(file).map_err(|e| format!("{file}: {e}"))?;
    let report = replay(&bytes, perturb)?;
    print!("{}", report.text);
    Ok(if report.diverged_at.is_some() { 1 } else { 0 })
}

fn roundtrip_cmd(args: &[String]) -> Result<i32, String> {
    let steps = match flag(args, "--steps") {
        Some(n) => Some(n.parse::<usize>().map_err(|e| format!("--steps: {e}"))?),
        None => None,
    };
    let scalars = match flag(args, "--scalar") {
        None => vec![ScalarKind::F32, ScalarKind::Q16_16, ScalarKind::Q32_32],
        Some("f32") => vec![ScalarKind::F32],
        Some("q16") => vec![ScalarKind::Q16_16],
        Some("q32") => vec![ScalarKind::Q32_32],
        Some(s) => return Err(format!("unknown scalar {s:?}")),
    };
    let scenes: Vec<Scene> = match flag(args, "--scene") {
        None => Scene::ALL.to_vec(),
        Some(n) => vec![Scene::from_name(n).ok_or_else(|| format!("unknown scene {n:?}"))?],
    };
    let mut bad = 0;
    for &scalar in &scalars {
        for &scene in &scenes {
            let n = steps.unwrap_or_else(|| default_roundtrip_steps(scene));
            match roundtrip(scene, scalar, n) {
                Ok(()) => println!("roundtrip {} {scalar:?} {n} steps ok", scene.name()),
                Err(e) => {
                    println!("roundtrip {} {scalar:?} {n} steps FAILED: {e}", scene.name());
                    bad += 1;
                }
            }
        }
    }
    Ok(if bad == 0 { 0 } else { 1 })
}

/// The round trip's default length: 600 steps; 240 for the rigid contact
/// scenes (settled and resting by the midpoint, so both halves cover
/// motion and rest; in Q32.32 a frame of them costs 10–140 M instructions),
/// 60 for `pyramid_large`.
pub fn default_roundtrip_steps(scene: Scene) -> usize {
    match scene {
        Scene::PyramidLarge => 60,
        Scene::Stack | Scene::Pyramid | Scene::Bin | Scene::Dominoes | Scene::ClothBox => 240,
        _ => 600,
    }
}

/// The snapshot round trip of `scene` over `steps` steps (module docs).
pub fn roundtrip(scene: Scene, scalar: ScalarKind, steps: usize) -> Result<(), String> {
    let rt = RoundTrip { steps };
    let r = match scalar {
        ScalarKind::F32 => scenes::visit::<f32, _>(scene, rt),
        ScalarKind::Q16_16 => scenes::visit::<Q16, _>(scene, rt),
        ScalarKind::Q32_32 => scenes::visit::<Q32, _>(scene, rt),
    };
    r.map_err(|e| format!("building {}: {e}", scene.name()))?
}

struct RoundTrip {
    steps: usize,
}

impl<R: Real> SceneVisitor<R> for RoundTrip {
    type Output = Result<(), String>;
    fn visit<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    >(
        self,
        w: &mut World<R, P, C, K, S, B, J, BK>,
    ) -> Self::Output {
        let steps = self.steps;
        let at_start = snapshot_vec(w);
        // The copy lives on the heap: two of the largest worlds would not fit a small stack.
        let mut copy = Box::new(World::<R, P, C, K, S, B, J, BK>::new(WorldConfig::default()));
        let (mut hashes, mut mid) = (Vec::with_capacity(steps), Vec::new());
        for step in 1..=steps {
            if step == steps / 2 + 1 {
                mid = snapshot_vec(w);
            }
            w.step().map_err(|e| format!("step {step}: {e}"))?;
            hashes.push(w.state_hash());
        }
        let last = snapshot_vec(w);
        // Restored at step 0, the copy runs to the middle, where its snapshot must be the
        // original's byte for byte; restored from that snapshot it runs to the end. (Stepping the
        // first copy on to the end as well would repeat the second half: same bytes, same steps.)
        for (from, to, bytes, want_end) in [(0, steps / 2, &at_start, &mid), (steps / 2, steps, &mid, &last)] {
            copy.restore(bytes).map_err(|e| format!("restore @{from}: {e}"))?;
            if snapshot_vec(&copy) != *bytes {
                return Err(format!("restored @{from}: re-serialises to different bytes"));
            }
            for (i, &want) in hashes.iter().enumerate().take(to).skip(from) {
                copy.step().map_err(|e| format!("copy @{from}, step {}: {e}", i + 1))?;
                if copy.state_hash() != want {
                    return Err(format!("copy restored @{from} diverged at step {}", i + 1));
                }
            }
            if snapshot_vec(&copy) != *want_end {
                return Err(format!("copy restored @{from}: snapshot at step {to} differs"));
            }
        }
        Ok(())
    }
}

/// Records `frames` frames of `scene` with the scripted inputs.
pub fn record(scene: Scene, scalar: ScalarKind, frames: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT.to_le_bytes());
    out.push(scalar as u8);
    out.push(scene.name().len() as u8);
    out.extend_from_slice(scene.name().as_bytes());
    out.extend_from_slice(&frames.to_le_bytes());
    out.extend_from_slice(&KEYFRAME.to_le_bytes());
    let rec = Recorder { frames, out: &mut out };
    let r = match scalar {
        ScalarKind::F32 => scenes::visit::<f32, _>(scene, rec),
        ScalarKind::Q16_16 => scenes::visit::<Q16, _>(scene, rec),
        ScalarKind::Q32_32 => scenes::visit::<Q32, _>(scene, rec),
    };
    r.map_err(|e| format!("building {}: {e}", scene.name()))??;
    Ok(out)
}

/// The scripted inputs of frame `f` (1-based): every 20 frames (at 10, 30,
/// ...), an impulse of (0, 0.05, 0.02) N·s on one live particle, and (at 15,
/// 35, ...) an impulse of (0.5, 1, 0) N·s at 0.1 m off the centre of one
/// dynamic body; both chosen by the frame number.
fn script<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    f: u32,
    w: &World<R, P, C, K, S, B, J, BK>,
) -> Vec<Input<R>> {
    let n = w.particle_count();
    if f % 20 == 10 && n > 0 {
        let pick = (f as usize / 20 * 7) % n;
        let (particle, _, _) = w.particles().nth(pick).expect("pick < live count");
        let impulse = Vec3::new(R::ZERO, R::from_ratio(1, 20), R::from_ratio(1, 50));
        return vec![Input::Impulse { particle, impulse }];
    }
    let dynamic: Vec<_> =
        w.bodies().filter(|&(h, ..)| w.body_inv_mass(h).is_ok_and(|m| m > R::ZERO)).map(|(h, x, ..)| (h, x)).collect();
    if f % 20 == 15 && !dynamic.is_empty() {
        let (body, x) = dynamic[(f as usize / 20 * 7) % dynamic.len()];
        let impulse = Vec3::new(R::HALF, R::ONE, R::ZERO);
        let point = x + Vec3::new(R::ZERO, R::ZERO, R::from_ratio(1, 10));
        return vec![Input::BodyImpulse { body, impulse, point }];
    }
    Vec::new()
}

fn snapshot_vec<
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
) -> Vec<u8> {
    let mut b = vec![0u8; World::<R, P, C, K, S, B, J, BK>::SNAPSHOT_MAX_BYTES];
    let n = w.snapshot(&mut b).expect("SNAPSHOT_MAX_BYTES suffices");
    b.truncate(n);
    b
}

struct Recorder<'a> {
    frames: u32,
    out: &'a mut Vec<u8>,
}

impl<R: Real> SceneVisitor<R> for Recorder<'_> {
    type Output = Result<(), String>;
    fn visit<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    >(
        self,
        w: &mut World<R, P, C, K, S, B, J, BK>,
    ) -> Self::Output {
        self.out.extend_from_slice(&w.state_hash().to_le_bytes());
        let mut buf = [0u8; 256];
        for f in 1..=self.frames {
            let inputs = script(f, w);
            self.out.push(inputs.len() as u8);
            for i in &inputs {
                let n = i.encode(&mut buf).map_err(|e| e.to_string())?;
                self.out.push(n as u8);
                self.out.extend_from_slice(&buf[..n]);
                w.apply(i).map_err(|e| format!("frame {f}: {e}"))?;
            }
            w.step().map_err(|e| format!("frame {f}: {e}"))?;
            self.out.extend_from_slice(&w.state_hash().to_le_bytes());
            if f % KEYFRAME == 0 {
                let snap = snapshot_vec(w);
                self.out.extend_from_slice(&(snap.len() as u32).to_le_bytes());
                self.out.extend_from_slice(&snap);
            }
        }
        Ok(())
    }
}

/// What a replay found.
pub struct Report {
    /// The first frame whose hash differed (0: the initial state), if any.
    pub diverged_at: Option<u32>,
    /// The human-readable report (frame table summary and field diff).
    pub text: String,
}

struct Cursor<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let s = self.b.get(self.at..self.at + n).ok_or("recording is truncated")?;
        self.at += n;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
}

/// Re-runs a recording; `perturb` adds a tiny impulse at that frame.
pub fn replay(bytes: &[u8], perturb: Option<u32>) -> Result<Report, String> {
    let mut c = Cursor { b: bytes, at: 0 };
    if c.take(4)? != MAGIC {
        return Err("not a smolpbd recording".into());
    }
    if c.u32()? != FORMAT {
        return Err("unsupported recording format".into());
    }
    let scalar = c.u8()?;
    let len = c.u8()? as usize;
    let name = std::str::from_utf8(c.take(len)?).map_err(|e| e.to_string())?;
    let scene = Scene::from_name(name).ok_or_else(|| format!("unknown scene {name:?}"))?;
    let frames = c.u32()?;
    let keyframe = c.u32()?;
    let rep = Replayer { c, frames, keyframe, perturb };
    let r = match scalar {
        s if s == ScalarKind::F32 as u8 => scenes::visit::<f32, _>(scene, rep),
        s if s == ScalarKind::Q16_16 as u8 => scenes::visit::<Q16, _>(scene, rep),
        s if s == ScalarKind::Q32_32 as u8 => scenes::visit::<Q32, _>(scene, rep),
        s => return Err(format!("unknown scalar {s}")),
    };
    let mut report = r.map_err(|e| format!("building {name}: {e}"))??;
    report.text = format!("replay {name}, {frames} frames: ") + &report.text;
    Ok(report)
}

struct Replayer<'a> {
    c: Cursor<'a>,
    frames: u32,
    keyframe: u32,
    perturb: Option<u32>,
}

impl<R: Real> SceneVisitor<R> for Replayer<'_> {
    type Output = Result<Report, String>;
    fn visit<
        const P: usize,
        const C: usize,
        const K: usize,
        const S: usize,
        const B: usize,
        const J: usize,
        const BK: usize,
    >(
        mut self,
        w: &mut World<R, P, C, K, S, B, J, BK>,
    ) -> Self::Output {
        let mut text = String::new();
        let initial = self.c.u64()?;
        if initial != w.state_hash() {
            let _ = writeln!(text, "the initial state differs (scene built differently)");
            return Ok(Report { diverged_at: Some(0), text });
        }
        let mut diverged: Option<u32> = None;
        for f in 1..=self.frames {
            let n = self.c.u8()?;
            for _ in 0..n {
                let len = self.c.u8()? as usize;
                let (input, used) = Input::<R>::decode(self.c.take(len)?).map_err(|e| format!("frame {f}: {e}"))?;
                if used != len {
                    return Err(format!("frame {f}: input length mismatch"));
                }
                // A rejected input was rejected in the recording too (the
                // recorder stops on errors), so an error here is a divergence
                // that the hash below will show.
                let _ = w.apply(&input);
            }
            if self.perturb == Some(f) {
                // The first free particle, else the first dynamic body.
                let free = w.particles().map(|(h, _, _)| h).find(|&h| w.inv_mass(h).is_ok_and(|m| m > R::ZERO));
                let small = Vec3::new(R::ZERO, R::from_ratio(1, 1000), R::ZERO);
                if let Some(h) = free {
                    let _ = w.apply_impulse(h, small);
                } else {
                    let dynamic =
                        |&(h, _): &(smolpbd::BodyHandle, Vec3<R>)| w.body_inv_mass(h).is_ok_and(|m| m > R::ZERO);
                    let body = w.bodies().map(|(h, x, ..)| (h, x)).find(dynamic);
                    if let Some((h, x)) = body {
                        let _ = w.apply_body_impulse(h, small, x);
                    }
                }
            }
            w.step().map_err(|e| format!("frame {f}: {e}"))?;
            let want = self.c.u64()?;
            let got = w.state_hash();
            if got != want && diverged.is_none() {
                diverged = Some(f);
                let _ = writeln!(text, "first divergent frame {f}: hash {got:016x}, recorded {want:016x}");
            }
            if f % self.keyframe == 0 {
                let len = self.c.u32()? as usize;
                let recorded = self.c.take(len)?;
                if diverged.is_some() {
                    let mut other = World::<R, P, C, K, S, B, J, BK>::new(WorldConfig::default());
                    other.restore(recorded).map_err(|e| format!("recorded snapshot of frame {f}: {e}"))?;
                    let _ = writeln!(text, "field differences at keyframe {f} (recorded vs replayed):");
                    text += &diff(&other, w, 20);
                    return Ok(Report { diverged_at: diverged, text });
                }
                if recorded != snapshot_vec(w).as_slice() {
                    // Equal hashes but different bytes: cannot happen (the
                    // hash covers the snapshot body), but say so if it does.
                    let _ = writeln!(text, "frame {f}: snapshot bytes differ although hashes match");
                    return Ok(Report { diverged_at: Some(f), text });
                }
            }
        }
        if self.c.at != self.c.b.len() {
            return Err("bytes after the last frame".into());
        }
        if diverged.is_none() {
            let _ = writeln!(text, "all {} frame hashes match (final {:016x})", self.frames, w.state_hash());
        } else {
            let _ = writeln!(text, "(no keyframe after the divergence to diff)");
        }
        Ok(Report { diverged_at: diverged, text })
    }
}

fn real<R: Real>(x: R) -> String {
    format!("{} (bits {:0w$x})", x.to_f64(), x.to_bits(), w = 2 * R::BYTES)
}

/// Field-level differences between two worlds of the same type, at most
/// `limit` lines: frame, config, then per particle slot every field, then
/// constraints and colliders (their `Debug` forms).
pub fn diff<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    a: &World<R, P, C, K, S, B, J, BK>,
    b: &World<R, P, C, K, S, B, J, BK>,
    limit: usize,
) -> String {
    let mut lines: Vec<String> = Vec::new();
    if a.frame() != b.frame() {
        lines.push(format!("  frame: {} vs {}", a.frame(), b.frame()));
    }
    if a.config() != b.config() {
        lines.push(format!("  config: {:?} vs {:?}", a.config(), b.config()));
    }
    let pa: Vec<_> = a.particles().collect();
    let pb: Vec<_> = b.particles().collect();
    if pa.len() != pb.len() {
        lines.push(format!("  live particles: {} vs {}", pa.len(), pb.len()));
    }
    for (&(ha, xa, ra), &(hb, xb, rb)) in pa.iter().zip(&pb) {
        if ha != hb {
            lines.push(format!("  particle handles: {ha:?} vs {hb:?}"));
            continue;
        }
        let va = a.velocity(ha).unwrap_or(Vec3::ZERO);
        let vb = b.velocity(hb).unwrap_or(Vec3::ZERO);
        let fields = [("position", xa, xb), ("velocity", va, vb)];
        for (field, u, v) in fields {
            for (axis, p, q) in [("x", u.x, v.x), ("y", u.y, v.y), ("z", u.z, v.z)] {
                if p.to_bits() != q.to_bits() {
                    lines.push(format!(
                        "  particle {} (gen {}): {field}.{axis} {} vs {}",
                        ha.index(),
                        ha.generation(),
                        real(p),
                        real(q)
                    ));
                }
            }
        }
        if ra.to_bits() != rb.to_bits() {
            lines.push(format!("  particle {}: radius {} vs {}", ha.index(), real(ra), real(rb)));
        }
        let (wa, wb) = (a.inv_mass(ha).unwrap_or(R::ZERO), b.inv_mass(hb).unwrap_or(R::ZERO));
        if wa.to_bits() != wb.to_bits() {
            lines.push(format!("  particle {}: inverse mass {} vs {}", ha.index(), real(wa), real(wb)));
        }
    }
    let ca: Vec<_> = a.constraints().collect();
    let cb: Vec<_> = b.constraints().collect();
    if ca.len() != cb.len() {
        lines.push(format!("  constraints: {} vs {}", ca.len(), cb.len()));
    }
    for ((ha, x), (hb, y)) in ca.iter().zip(&cb) {
        if ha != hb || x != y {
            lines.push(format!("  constraint {}: {x:?} vs {y:?}", ha.index()));
        }
    }
    let sa: Vec<_> = a.colliders().collect();
    let sb: Vec<_> = b.colliders().collect();
    for ((ha, x), (hb, y)) in sa.iter().zip(&sb) {
        if ha != hb || x != y {
            lines.push(format!("  collider {}: {x:?} vs {y:?}", ha.index()));
        }
    }
    if sa.len() != sb.len() {
        lines.push(format!("  colliders: {} vs {}", sa.len(), sb.len()));
    }
    diff_bodies(a, b, &mut lines);
    let ja: Vec<_> = a.joints().collect();
    let jb: Vec<_> = b.joints().collect();
    if ja.len() != jb.len() {
        lines.push(format!("  joints: {} vs {}", ja.len(), jb.len()));
    }
    for ((ha, x), (hb, y)) in ja.iter().zip(&jb) {
        if ha != hb {
            lines.push(format!("  joint handles: {ha:?} vs {hb:?}"));
        } else if x != y {
            diff_debug(&format!("joint {} (gen {})", ha.index(), ha.generation()), x, y, &mut lines);
        }
    }
    if lines.is_empty() {
        // Pending forces / kinematic targets and damping groups are not
        // visible through the public API; the hash still covers them.
        lines.push("  (no difference in the fields the API exposes: pending inputs or damping groups)".into());
    }
    let total = lines.len();
    let mut out: String = lines.into_iter().take(limit).map(|l| l + "\n").collect();
    if total > limit {
        let _ = writeln!(out, "  ... and {} more", total - limit);
    }
    out
}

/// Per live body slot, every field the API exposes whose bits differ.
fn diff_bodies<
    R: Real,
    const P: usize,
    const C: usize,
    const K: usize,
    const S: usize,
    const B: usize,
    const J: usize,
    const BK: usize,
>(
    a: &World<R, P, C, K, S, B, J, BK>,
    b: &World<R, P, C, K, S, B, J, BK>,
    lines: &mut Vec<String>,
) {
    let ba: Vec<_> = a.bodies().collect();
    let bb: Vec<_> = b.bodies().collect();
    if ba.len() != bb.len() {
        lines.push(format!("  live bodies: {} vs {}", ba.len(), bb.len()));
    }
    for (&(ha, xa, qa, sa), &(hb, xb, qb, sb)) in ba.iter().zip(&bb) {
        if ha != hb {
            lines.push(format!("  body handles: {ha:?} vs {hb:?}"));
            continue;
        }
        let get = |w: &World<R, P, C, K, S, B, J, BK>, h| {
            [
                w.body_velocity(h).unwrap_or(Vec3::ZERO),
                w.body_angular_velocity(h).unwrap_or(Vec3::ZERO),
                w.body_inv_inertia(h).unwrap_or(Vec3::ZERO),
            ]
        };
        let (va, vb) = (get(a, ha), get(b, hb));
        let vectors = [
            ("position", xa, xb),
            ("velocity", va[0], vb[0]),
            ("angular_velocity", va[1], vb[1]),
            ("inv_inertia", va[2], vb[2]),
        ];
        let mut reals: Vec<(String, R, R)> = Vec::new();
        for (field, u, v) in vectors {
            for (axis, p, q) in [("x", u.x, v.x), ("y", u.y, v.y), ("z", u.z, v.z)] {
                reals.push((format!("{field}.{axis}"), p, q));
            }
        }
        for (axis, p, q) in [("x", qa.x, qb.x), ("y", qa.y, qb.y), ("z", qa.z, qb.z), ("w", qa.w, qb.w)] {
            reals.push((format!("orientation.{axis}"), p, q));
        }
        let (ma, mb) = (a.body_inv_mass(ha).unwrap_or(R::ZERO), b.body_inv_mass(hb).unwrap_or(R::ZERO));
        reals.push(("inverse mass".into(), ma, mb));
        for (field, p, q) in reals {
            if p.to_bits() != q.to_bits() {
                lines.push(format!(
                    "  body {} (gen {}): {field} {} vs {}",
                    ha.index(),
                    ha.generation(),
                    real(p),
                    real(q)
                ));
            }
        }
        if sa != sb {
            lines.push(format!("  body {}: shape {sa:?} vs {sb:?}", ha.index()));
        }
    }
}

/// The leaves of a `Debug` form, as (path, value): `Hinge(Hinge { base:
/// JointBase { b1: 0, .. } })` gives `("Hinge.Hinge.base.b1", "0")`, ... Used
/// to name the differing fields of two values of a type whose fields are
/// not public (joints).
fn debug_leaves(s: &str) -> Vec<(String, String)> {
    let (mut out, mut path, mut key, mut tok) = (Vec::new(), Vec::<String>::new(), String::new(), String::new());
    for c in s.chars() {
        match c {
            '{' | '(' | '[' => {
                let name = if key.is_empty() { tok.trim().to_string() } else { std::mem::take(&mut key) };
                path.push(name);
                tok.clear();
            }
            ':' => key = std::mem::take(&mut tok).trim().to_string(),
            ',' | '}' | ')' | ']' => {
                let v = tok.trim();
                if !v.is_empty() {
                    let mut p: Vec<&str> = path.iter().map(String::as_str).filter(|s| !s.is_empty()).collect();
                    if !key.is_empty() {
                        p.push(&key);
                    }
                    out.push((p.join("."), v.to_string()));
                }
                tok.clear();
                key.clear();
                if c != ',' {
                    path.pop();
                }
            }
            _ => tok.push(c),
        }
    }
    out
}

/// One line per leaf field whose `Debug` value differs (all of both forms
/// if their shapes differ, e.g. two joint kinds).
fn diff_debug<T: std::fmt::Debug>(what: &str, x: &T, y: &T, lines: &mut Vec<String>) {
    let (lx, ly) = (debug_leaves(&format!("{x:?}")), debug_leaves(&format!("{y:?}")));
    let same_shape = lx.len() == ly.len() && lx.iter().zip(&ly).all(|(a, b)| a.0 == b.0);
    if !same_shape {
        lines.push(format!("  {what}: {x:?} vs {y:?}"));
        return;
    }
    for ((path, u), (_, v)) in lx.iter().zip(&ly) {
        if u != v {
            lines.push(format!("  {what}: {path} {u} vs {v}"));
        }
    }
}
