// Runs every smolpbd scene in the wasm32 module under Node and prints the line format of
// firmware/common (see firmware/README.md), so scripts/target-matrix.sh compares it like any
// other target. Exit status 0 if every golden hash matched, 1 otherwise.
//
//   node wasm/run.mjs [path/to/smolpbd_wasm.wasm] [--prefix-scene NAME N]...
// default path: wasm/target/wasm32-unknown-unknown/release/smolpbd_wasm.wasm
// --prefix-scene NAME N (repeatable) runs that scene for its first min(frames, N) frames in every
// scalar and prints `result ... prefix` (no golden applies), as the host runner's option does.
import { readFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const caps = new Map(); // scene name -> frame cap
for (let i = args.indexOf('--prefix-scene'); i >= 0; i = args.indexOf('--prefix-scene')) {
  const n = Number(args[i + 2]);
  if (args[i + 1] === undefined || !(Number.isInteger(n) && (n === 1 || n === 10 || (n > 0 && n % 60 === 0)))) {
    console.error('run.mjs: --prefix-scene NAME N, N = 1, 10 or a multiple of 60');
    process.exit(2);
  }
  caps.set(args[i + 1], n);
  args.splice(i, 3);
}
const path = args[0] ?? join(here, 'target/wasm32-unknown-unknown/release/smolpbd_wasm.wasm');
const { instance } = await WebAssembly.instantiate(await readFile(path), {});
const x = instance.exports;

const ABI_VERSION = 4;
const SCALARS = [[1, 'f32'], [2, 'q16_16'], [3, 'q32_32']]; // ScalarKind discriminants
const hex = (hi, lo) => ((BigInt(hi >>> 0) << 32n) | BigInt(lo >>> 0)).toString(16).padStart(16, '0');
const out = [];
const say = (line) => out.push(line);

if (x.smolpbd_abi_version() !== ABI_VERSION) {
  console.log(`target wasm32\nerror - - abi version ${x.smolpbd_abi_version()}, expected ${ABI_VERSION}\ndone 1`);
  process.exit(1);
}
say('target wasm32');
let bad = 0;
// Each scene's f32 trace (frame -> hash) from the whole run, for the stepping-API check below.
const traces = new Map();
for (let id = 0; id < x.smolpbd_scene_count(); id++) {
  const name = new TextDecoder().decode(
    new Uint8Array(x.memory.buffer, x.smolpbd_scene_name_ptr(id), x.smolpbd_scene_name_len(id)));
  const full = x.smolpbd_scene_frames(id);
  const frames = Math.min(full, caps.get(name) ?? full);
  const cut = frames < full;
  for (const [kind, kn] of SCALARS) {
    if (!x.smolpbd_scalar_available(kind)) { say(`skip ${name} ${kn} scalar type not in smolpbd yet`); continue; }
    const status = x.smolpbd_run(id, kind, frames);
    if (status !== 0) {
      say(`error ${name} ${kn} status ${status} core error ${x.smolpbd_last_error()}`);
      bad++;
      continue;
    }
    const trace = new Map();
    for (let i = 0; i < x.smolpbd_trace_len(); i++) {
      trace.set(x.smolpbd_trace_frame(i), hex(x.smolpbd_trace_hi(i), x.smolpbd_trace_lo(i)));
      say(`hash ${name} ${kn} ${x.smolpbd_trace_frame(i)} ${hex(x.smolpbd_trace_hi(i), x.smolpbd_trace_lo(i))}`);
    }
    if (kind === 1) traces.set(id, trace);
    const h = hex(x.smolpbd_hash_hi(), x.smolpbd_hash_lo());
    let verdict = 'nogolden', g = '-';
    if (cut) {
      verdict = 'prefix';
    } else if (x.smolpbd_golden_status(id, kind) === 1) {
      g = hex(x.smolpbd_golden_hi(id, kind), x.smolpbd_golden_lo(id, kind));
      verdict = g === h ? 'ok' : 'mismatch';
      if (verdict === 'mismatch') bad++;
    }
    say(`result ${name} ${kn} ${verdict} ${frames} ${h} ${g}`);
  }
}
// The seeded random-operation program (smolpbd::scenes::ops), printed as a scene named `ops`
// with no golden: the matrix compares it with x86_64.
for (const [kind, kn] of SCALARS) {
  const frames = x.smolpbd_ops_frames();
  const status = x.smolpbd_ops_run(kind, frames);
  if (status !== 0) {
    say(`error ops ${kn} status ${status} core error ${x.smolpbd_last_error()}`);
    bad++;
    continue;
  }
  for (let i = 0; i < x.smolpbd_trace_len(); i++) {
    say(`hash ops ${kn} ${x.smolpbd_trace_frame(i)} ${hex(x.smolpbd_trace_hi(i), x.smolpbd_trace_lo(i))}`);
  }
  say(`result ops ${kn} nogolden ${frames} ${hex(x.smolpbd_hash_hi(), x.smolpbd_hash_lo())} -`);
}
// The stepping API keeps the world between calls (ABI 3) and must reach the same states as a
// whole run: every scene in f32, stepped 1 frame, then 9 calls of 1 frame (frame 10), then 50
// (frame 60), then to the end; each hash (frames 1, 10, 60, last) is compared with the run's
// trace. The drawing arrays must be finite, with unit quaternions (|q| within 1e-5 of 1).
for (let id = 0; id < x.smolpbd_scene_count(); id++) {
  const name = new TextDecoder().decode(
    new Uint8Array(x.memory.buffer, x.smolpbd_scene_name_ptr(id), x.smolpbd_scene_name_len(id)));
  const full = x.smolpbd_scene_frames(id);
  const frames = Math.min(full, caps.get(name) ?? full);
  const want = traces.get(id);
  if (want === undefined) continue; // its f32 run failed: already reported above
  let status = x.smolpbd_scene_create(id, 1);
  const live = x.smolpbd_scene_live();
  let left = frames;
  const steps = [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 50, frames - 60]
    .map((n) => { const m = Math.max(0, Math.min(n, left)); left -= m; return m; })
    .filter((n) => n > 0);
  let checked = 0, expected = 0;
  for (const n of steps) {
    if (status !== 0) break;
    status = x.smolpbd_scene_step(n);
    const f = x.smolpbd_scene_frame();
    const h = hex(x.smolpbd_scene_hash_hi(), x.smolpbd_scene_hash_lo());
    if (want.has(f)) {
      checked++;
      if (want.get(f) !== h) { say(`error ${name} f32 stepping API: frame ${f} hash ${h}, run gave ${want.get(f)}`); bad++; }
    }
  }
  for (const f of new Set([1, 10, 60, frames])) if (want.has(f) && f <= frames) expected++;
  const count = x.smolpbd_particle_count();
  const xyzr = new Float32Array(x.memory.buffer, x.smolpbd_particles_ptr(), 4 * count);
  const nb = x.smolpbd_body_count();
  const poses = new Float32Array(x.memory.buffer, x.smolpbd_bodies_ptr(), 8 * nb);
  const shapes = new Float32Array(x.memory.buffer, x.smolpbd_body_shapes_ptr(), 4 * nb);
  let unit = true;
  for (let b = 0; b < nb; b++) {
    const [qx, qy, qz, qw] = poses.subarray(8 * b + 3, 8 * b + 7);
    if (!(Math.abs(Math.hypot(qx, qy, qz, qw) - 1) < 1e-5)) unit = false;
  }
  const finite = xyzr.every(Number.isFinite) && poses.every(Number.isFinite) && shapes.every(Number.isFinite);
  if (status !== 0 || checked !== expected || !finite || !unit || count + nb === 0 || live < 0) {
    say(`error ${name} f32 stepping API: status ${status}, ${checked}/${expected} hashes checked, ` +
        `${count} particles, ${nb} bodies, finite ${finite}, unit quaternions ${unit}, live ${live}`); bad++;
  } else {
    say(`info stepping ${name} f32 frames ${x.smolpbd_scene_frame()} particles ${count} bodies ${nb} ` +
        `${live === 1 ? 'kept' : 'replayed'} ok`);
  }
}
say(`done ${bad}`);
console.log(out.join('\n'));
process.exit(bad === 0 ? 0 : 1);
