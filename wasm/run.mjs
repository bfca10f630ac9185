// Runs every smolpbd scene in the wasm32 module under Node and prints the line format of
// firmware/common (see firmware/README.md), so scripts/target-matrix.sh compares it like any
// other target. Exit status 0 if every golden hash matched, 1 otherwise.
//
//   node wasm/run.mjs [path/to/smolpbd_wasm.wasm]
// default path: wasm/target/wasm32-unknown-unknown/release/smolpbd_wasm.wasm
import { readFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const here = dirname(fileURLToPath(import.meta.url));
const path = process.argv[2] ?? join(here, 'target/wasm32-unknown-unknown/release/smolpbd_wasm.wasm');
const { instance } = await WebAssembly.instantiate(await readFile(path), {});
const x = instance.exports;

const ABI_VERSION = 1;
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
for (let id = 0; id < x.smolpbd_scene_count(); id++) {
  const name = new TextDecoder().decode(
    new Uint8Array(x.memory.buffer, x.smolpbd_scene_name_ptr(id), x.smolpbd_scene_name_len(id)));
  const frames = x.smolpbd_scene_frames(id);
  for (const [kind, kn] of SCALARS) {
    if (!x.smolpbd_scalar_available(kind)) { say(`skip ${name} ${kn} scalar type not in smolpbd yet`); continue; }
    const status = x.smolpbd_run(id, kind, frames);
    if (status !== 0) {
      say(`error ${name} ${kn} status ${status} core error ${x.smolpbd_last_error()}`);
      bad++;
      continue;
    }
    for (let i = 0; i < x.smolpbd_trace_len(); i++) {
      say(`hash ${name} ${kn} ${x.smolpbd_trace_frame(i)} ${hex(x.smolpbd_trace_hi(i), x.smolpbd_trace_lo(i))}`);
    }
    const h = hex(x.smolpbd_hash_hi(), x.smolpbd_hash_lo());
    let verdict = 'nogolden', g = '-';
    if (x.smolpbd_golden_status(id, kind) === 1) {
      g = hex(x.smolpbd_golden_hi(id, kind), x.smolpbd_golden_lo(id, kind));
      verdict = g === h ? 'ok' : 'mismatch';
      if (verdict === 'mismatch') bad++;
    }
    say(`result ${name} ${kn} ${verdict} ${frames} ${h} ${g}`);
  }
}
say(`done ${bad}`);
console.log(out.join('\n'));
process.exit(bad === 0 ? 0 : 1);
