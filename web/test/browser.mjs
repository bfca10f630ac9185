// The demo page in a real headless Chromium (Debian's, driven by puppeteer-core: no browser
// download), served from 127.0.0.1: every canonical scene to its canonical frame count with the
// hashes read from the page equal to the golden and the twin world's, no console error or
// unhandled rejection, a screenshot per scene checked not blank by its pixel statistics, the page's
// click input, and the JS API from the page. Exit status 0 when every check passed.
//
//   node web/test/browser.mjs [--scenes a,b] [--scalar f32] [--module smolpbd-demo.wasm] [--out DIR] [--bench]
// CHROMIUM=/path/to/chromium overrides /usr/bin/chromium. Screenshots go to out/web/ (git-ignored).
import puppeteer from 'puppeteer-core';
import { mkdir, writeFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { serve } from '../serve.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const arg = (name, dflt) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : dflt; };
const outDir = arg('--out', join(here, '../../out/web'));
const scalar = arg('--scalar', 'f32');
const moduleFile = arg('--module', 'smolpbd-demo.wasm');
const bench = process.argv.includes('--bench');
await mkdir(outDir, { recursive: true });

let failures = 0, passes = 0;
const check = (ok, what) => { if (ok) passes++; else { failures++; console.log(`FAIL ${what}`); } };

const { server, url } = await serve();
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  // --no-sandbox: CI runs as root, where Chromium's sandbox cannot start.
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-gl=swiftshader', '--window-size=1280,800'],
});
const errors = [];
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  // An unhandled rejection is a 'pageerror' in Chromium too; count them by hand as well.
  await page.evaluateOnNewDocument(() => {
    window.__rejections = [];
    window.addEventListener('unhandledrejection', (e) => window.__rejections.push(String(e.reason)));
  });
  await page.goto(`${url}/demo/?module=${moduleFile}&scene=chain`, { waitUntil: 'load' });
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  const info = await page.evaluate(() => ({ scenes: smolpbdDemo.pbd.scenes.map((s) => s.name), scalars: smolpbdDemo.pbd.sceneScalars,
    ua: navigator.userAgent }));
  console.log(`browser: ${info.ua}`);
  if (bench) {
    // best of 3 canonical runs in one scene slot, no drawing (web/bench.mjs reads this line)
    const ms = {};
    for (const n of arg('--scenes', 'pyramid,cloth').split(',')) ms[n] = await page.evaluate((x) => smolpbdDemo.bench(x, 3), n);
    console.log(`bench chromium ${JSON.stringify(ms)}`);
  }
  const wanted = bench ? [] : arg('--scenes', info.scenes.join(',')).split(',');
  check(info.scalars.includes(scalar), `scalar ${scalar} in the module (${info.scalars})`);

  // ---- every scene to its golden ------------------------------------------------------------
  const timing = {};
  for (const name of wanted) {
    const t = Date.now();
    const r = await page.evaluate((n, k) => smolpbdDemo.run(n, k), name, scalar);
    const canvas = await page.$('#view');
    const png = await canvas.screenshot({ type: 'png' });
    await writeFile(join(outDir, `${name}-${scalar}.png`), png);
    const st = pixelStats(decodePng(png));
    const ok = r.hashA === r.golden && r.hashB === r.hashA && r.mismatches === 0 && r.compared === r.frame + 1 &&
      r.shownGolden === r.golden && r.shownAtGolden === r.golden;
    check(ok, `${name} ${scalar}: ${JSON.stringify(r)}`);
    // Not blank: drawn pixels (not the background) cover >= 0.5 % and there are >= 6 distinct colours.
    check(st.drawn >= 0.002 && st.colours >= 6, `${name} screenshot is blank: ${JSON.stringify(st)}`);
    timing[name] = r.msPerFrameBoth / 2;
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${name.padEnd(14)} ${scalar} frame ${r.frame} hash ${r.hashA} golden ${r.golden} twin equal ${r.compared - r.mismatches}/${r.compared}` +
      ` | ${(r.msPerFrameBoth / 2).toFixed(2)} ms/frame/world | screenshot drawn ${(100 * st.drawn).toFixed(1)} %, ${st.colours} colours | ${Date.now() - t} ms`);
  }
  if (!bench) {
    // ---- the page's input: a click throws a box into the sandbox, both worlds -------------------
    await page.evaluate(() => { document.getElementById('scene').value = 'sandbox (built from JS)'; document.getElementById('scene').dispatchEvent(new Event('change')); });
    // run() paused the page: play it (the button), so that frames pass between the clicks
    if ((await page.$eval('#play', (b) => b.textContent)) === 'play') await page.click('#play');
    const before = await page.evaluate(() => smolpbdDemo.state());
    const box = await (await page.$('#view')).boundingBox();
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 3);
    await page.mouse.click(box.x + box.width / 3, box.y + box.height / 3);
    await new Promise((r) => setTimeout(r, 1500)); // the page plays: frames pass
    const after = await page.evaluate(() => smolpbdDemo.state());
    check(after.interacted && after.bodies === before.bodies + 2 && after.frame > before.frame && after.hashA === after.hashB,
      `sandbox click: before ${JSON.stringify(before)}, after ${JSON.stringify(after)}`);
    await writeFile(join(outDir, 'sandbox.png'), await page.screenshot({ type: 'png' }));
    if (after.bodies === before.bodies + 2) console.log(`ok   sandbox: two clicks threw two boxes into both worlds (${before.bodies} -> ${after.bodies} bodies), frame ${after.frame}, hashes equal ${after.hashA}`);

    // ---- drag a particle of the chain with the mouse ----------------------------------------------
    await page.evaluate(() => { document.getElementById('scene').value = 'chain'; document.getElementById('scene').dispatchEvent(new Event('change')); });
    const target = await page.evaluate(() => smolpbdDemo.lastParticleOnScreen());
    await page.mouse.move(box.x + target[0], box.y + target[1]);
    await page.mouse.down();
    await page.mouse.move(box.x + target[0] + 120, box.y + target[1] - 80, { steps: 5 });
    await new Promise((r) => setTimeout(r, 500));
    await page.mouse.up();
    const dragged = await page.evaluate(() => smolpbdDemo.state());
    check(dragged.interacted && dragged.hashA === dragged.hashB, `chain drag: ${JSON.stringify(dragged)}`);
    if (dragged.interacted) console.log(`ok   chain: a particle dragged with the mouse in both worlds, hashes equal ${dragged.hashA}`);

    // ---- the JS API from the page ---------------------------------------------------------------
    const api = await page.evaluate(() => {
      const { pbd, SmolpbdError } = smolpbdDemo;
      const w = pbd.createWorld({ class: 'rigid' });
      w.addCollider({ shape: 'plane', normal: [0, 1, 0], offset: 0 });
      const b = w.addBody({ shape: 'box', halfExtents: [0.5, 0.5, 0.5], position: [0, 2, 0] });
      w.step(120);
      const y = w.bodyPosition(b)[1];
      const hash = w.stateHash();
      const snap = w.snapshot();
      const errs = [];
      const expect = (fn, status) => { try { fn(); errs.push(`no error, expected ${status}`); } catch (e) { if (!(e instanceof SmolpbdError) || e.status !== status) errs.push(`${e}, expected ${status}`); } };
      expect(() => w.addBody({ shape: 'box', halfExtents: [0, 1, 1], position: [0, 1, 0] }), 'INVALID_SIZE');
      expect(() => w.addBody({ shape: 'sphere', radius: 1, position: [0, Infinity, 0] }), 'NON_FINITE');
      expect(() => w.addParticle({ position: [0, 0, 0] }), 'CAPACITY_FULL'); // a RIGID world holds no particles
      expect(() => w.restore(snap.subarray(0, 10)), 'TRUNCATED');
      const unchanged = w.stateHash() === hash;
      w.step(10);
      w.restore(snap);
      const restored = w.stateHash() === hash;
      w.free();
      return { y, hashType: typeof hash, snapType: Object.prototype.toString.call(snap), errs, unchanged, restored };
    });
    check(Math.abs(api.y - 0.5) < 0.05 && api.hashType === 'bigint' && api.snapType === '[object Uint8Array]' && api.errs.length === 0 && api.unchanged && api.restored,
      `JS API in the page: ${JSON.stringify(api)}`);
    if (!api.errs.length) console.log(`ok   JS API in the page: a box settled at y = ${api.y.toFixed(3)}, hash ${api.hashType}, snapshot ${api.snapType}, errors as documented`);
    // the README's picture (docs/web-demo.png is a copy of it)
    await page.evaluate((n) => smolpbdDemo.run(n, 'f32'), 'bin');
    await writeFile(join(outDir, 'demo-page.png'), await page.screenshot({ type: 'png', clip: { x: 0, y: 0, width: 1280, height: 630 } }));
  }
  const rejections = await page.evaluate(() => window.__rejections);
  errors.push(...rejections.map((r) => `unhandled rejection: ${r}`));
} finally {
  await browser.close();
  server.close();
}
check(errors.length === 0, `console errors / rejections: ${errors.join('; ')}`);
console.log(`screenshots in ${outDir}`);
console.log(`${passes} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);

// ---- PNG decoding (8-bit RGB/RGBA, not interlaced: what Chromium writes) ------------------------
function decodePng(buf) {
  let p = 8, w = 0, h = 0, type = 0;
  const idat = [];
  while (p < buf.length) {
    const len = buf.readUInt32BE(p), kind = buf.toString('latin1', p + 4, p + 8);
    const data = buf.subarray(p + 8, p + 8 + len);
    if (kind === 'IHDR') {
      w = data.readUInt32BE(0); h = data.readUInt32BE(4); type = data[9];
      if (data[8] !== 8 || (type !== 2 && type !== 6) || data[12] !== 0) throw new Error('unsupported PNG');
    } else if (kind === 'IDAT') idat.push(data);
    p += 12 + len;
  }
  const bpp = type === 6 ? 4 : 3, stride = w * bpp;
  const raw = inflateSync(Buffer.concat(idat));
  const px = new Uint8Array(w * h * bpp);
  for (let y = 0; y < h; y++) {
    const f = raw[y * (stride + 1)], line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? px[y * stride + i - bpp] : 0, b = y ? px[(y - 1) * stride + i] : 0, c = i >= bpp && y ? px[(y - 1) * stride + i - bpp] : 0;
      let v = line[i];
      if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      px[y * stride + i] = v & 255;
    }
  }
  return { w, h, bpp, px };
}
/** Fraction of pixels that differ from the most common colour (the background), and the number of
 *  distinct colours (4 bits per channel). */
function pixelStats({ w, h, bpp, px }) {
  const counts = new Map();
  for (let i = 0; i < w * h; i++) {
    const k = ((px[i * bpp] >> 4) << 8) | ((px[i * bpp + 1] >> 4) << 4) | (px[i * bpp + 2] >> 4);
    counts.set(k, (counts.get(k) ?? 0) + 1);
  }
  const bg = Math.max(...counts.values());
  return { drawn: 1 - bg / (w * h), colours: counts.size };
}
