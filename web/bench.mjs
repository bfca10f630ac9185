// Frame time of the pyramid and cloth scenes (f32, the canonical runs from frame 0, best of 3):
// native x86_64 (the harness: `smolpbd-harness run SCENE`, release), node (this package's
// smolpbd.wasm) and headless Chromium (the demo page's module). Run it with `scripts/web.sh --bench`,
// which builds what it needs. Prints a Markdown table.
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { cpus } from 'node:os';
import { load } from './smolpbd.js';

const here = dirname(fileURLToPath(import.meta.url));
const harness = process.env.HARNESS ?? join(here, '../target/release/smolpbd-harness');
const SCENES = ['pyramid', 'cloth'];
const REPS = 3;

const native = {};
for (const s of SCENES) {
  let best = Infinity;
  for (let i = 0; i < REPS; i++) {
    const out = execFileSync(harness, ['run', s], { encoding: 'utf8' });
    best = Math.min(best, Number(/ms\/frame\s+([\d.]+)/.exec(out)[1]));
  }
  native[s] = best;
}

const pbd = await load(join(here, 'smolpbd.wasm'));
const node = {};
for (const s of SCENES) {
  let best = Infinity;
  for (let i = 0; i < REPS; i++) {
    const r = pbd.createScene(s);
    const t = performance.now();
    r.step(r.info.frames);
    best = Math.min(best, (performance.now() - t) / r.info.frames);
    if (r.hash !== r.golden) throw new Error(`${s}: not the golden hash`);
  }
  node[s] = best;
}

const out = execFileSync(process.execPath, [join(here, 'test/browser.mjs'), '--bench', '--scenes', SCENES.join(',')], { encoding: 'utf8' });
const chromium = JSON.parse(/bench chromium (\{.*\})/.exec(out)[1]);
const version = /HeadlessChrome\/([\d.]+)/.exec(out)?.[1] ?? '?';

console.log(`machine: ${cpus()[0].model}, ${cpus().length} cores; node ${process.version}; Chromium ${version}`);
console.log('| scene | native x86_64 | node (wasm) | Chromium (wasm) | node / native | Chromium / native |');
console.log('|---|---:|---:|---:|---:|---:|');
for (const s of SCENES) {
  console.log(`| ${s} | ${native[s].toFixed(2)} ms | ${node[s].toFixed(2)} ms | ${chromium[s].toFixed(2)} ms | ${(node[s] / native[s]).toFixed(2)}× | ${(chromium[s] / native[s]).toFixed(2)}× |`);
}
