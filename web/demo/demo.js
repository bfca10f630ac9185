// The smolpbd demo page: the canonical scenes (and a sandbox world built with the JS API) drawn by a
// small canvas renderer, with a determinism panel. No bundler, no dependencies: serve web/ and open
// /demo/. It loads smolpbd-demo.wasm (f32 scenes and the RIGID class: the sandbox); `?module=smolpbd.wasm`
// loads the full module (Q16.16 and Q32.32 scenes, every class) instead.
import { load, SmolpbdError, Status } from '../smolpbd.js';

const params = new URLSearchParams(location.search);
const moduleFile = params.get('module') ?? 'smolpbd-demo.wasm';
const pbd = await load(new URL(`../${moduleFile}`, import.meta.url));
const $ = (id) => document.getElementById(id);
const hex = (h) => h.toString(16).padStart(16, '0');

// ---- simulations -------------------------------------------------------------------------------

/** A canonical scene in both scene slots (world A drawn, world B its twin). */
class SceneSim {
  constructor(name, scalar) {
    this.name = name;
    this.a = pbd.createScene(name, { scalar, slot: 0 });
    this.b = pbd.createScene(name, { scalar, slot: 1 });
    this.golden = this.a.golden;
    this.frames = this.a.info.frames;
    this.interacted = false;
  }
  step() { this.a.step(1); this.b.step(1); }
  get frame() { return this.a.frame; }
  get hashA() { return this.a.hash; }
  get hashB() { return this.b.hash; }
  draw() {
    return { particles: this.a.particles(), bodies: this.a.bodies(), shapes: this.a.shapes(), colliders: this.a.colliders() };
  }
  drag(i, p) { this.interacted = true; this.a.drag(i, p); this.b.drag(i, p); }
  clickBody(i, ray) {
    this.interacted = true;
    const v = [ray[0] * 8, ray[1] * 8 + 3, ray[2] * 8];
    this.a.launch(i, v); this.b.launch(i, v);
  }
  clickEmpty() {}
}

/** A world built from JavaScript with the package API (a RIGID-class world), twice. */
class SandboxSim {
  constructor() {
    this.name = 'sandbox';
    this.golden = null;
    this.frames = 0;
    this.interacted = false;
    this.worlds = [this.build(), this.build()];
  }
  build() {
    const w = pbd.createWorld({ class: 'rigid', config: { sleepFrames: 30 } });
    w.addCollider({ shape: 'plane', normal: [0, 1, 0], offset: 0 });
    const bodies = [], shapes = [];
    const add = (d, shape) => { bodies.push(w.addBody(d)); shapes.push(shape); };
    for (let layer = 0; layer < 5; layer++) {
      for (let i = 0; i < 5 - layer; i++) {
        const x = (i - (4 - layer) / 2) * 0.42;
        add({ shape: 'box', halfExtents: [0.2, 0.2, 0.2], position: [x, 0.2 + layer * 0.4, 0], density: 500 }, [2, 0.2, 0.2, 0.2]);
      }
    }
    add({ shape: 'sphere', radius: 0.3, position: [1.6, 0.3, 0.4], density: 300 }, [1, 0.3, 0, 0]);
    add({ shape: 'capsule', radius: 0.12, halfHeight: 0.3, position: [-1.5, 0.12, 0.3], orientation: [0, 0, Math.SQRT1_2, Math.SQRT1_2] }, [3, 0.12, 0.3, 0]);
    return { w, bodies, shapes };
  }
  step() { for (const { w } of this.worlds) w.step(); }
  get frame() { return this.worlds[0].w.frame; }
  get hashA() { return this.worlds[0].w.stateHash(); }
  get hashB() { return this.worlds[1].w.stateHash(); }
  draw() {
    const { w, bodies, shapes } = this.worlds[0];
    const poses = w.readBodyPoses(bodies);
    const n = bodies.length;
    const b = new Float32Array(8 * n), s = new Float32Array(4 * n);
    for (let i = 0; i < n; i++) {
      b.set(poses.subarray(7 * i, 7 * i + 7), 8 * i);
      b[8 * i + 7] = 1;
      s.set(shapes[i], 4 * i);
    }
    return { particles: new Float32Array(0), bodies: b, shapes: s, colliders: new Float32Array([0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]) };
  }
  drag() {}
  clickBody(i, ray, eye) { this.clickEmpty(ray, eye); }
  /** Throws a new box from the camera along the click ray (the oldest thrown one goes at 64). */
  clickEmpty(ray, eye) {
    this.interacted = true;
    for (const sim of this.worlds) {
      if (sim.bodies.length >= pbd.classes.rigid.bodies) {
        sim.w.removeBody(sim.bodies[27]);
        sim.bodies.splice(27, 1); sim.shapes.splice(27, 1);
      }
      const p = [eye[0] + ray[0], eye[1] + ray[1], eye[2] + ray[2]];
      sim.bodies.push(sim.w.addBody({ shape: 'box', halfExtents: [0.15, 0.15, 0.15], position: p, density: 800,
        velocity: [ray[0] * 12, ray[1] * 12, ray[2] * 12], angularVelocity: [1, 2, 0] }));
      sim.shapes.push([2, 0.15, 0.15, 0.15]);
    }
  }
}

// ---- camera and renderer ---------------------------------------------------------------------

const canvas = $('view');
const ctx = canvas.getContext('2d');
const cam = { target: [0, 1, 0], yaw: 0.6, pitch: 0.35, dist: 6, fov: 50 * Math.PI / 180 };
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => { const l = Math.hypot(...a) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
const rot = (q, v) => { // q v q*
  const [x, y, z, w] = q;
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]), v[2] + w * t[2] + (x * t[1] - y * t[0])];
};
function basis() {
  const cp = Math.cos(cam.pitch);
  const eye = [cam.target[0] + cam.dist * cp * Math.sin(cam.yaw), cam.target[1] + cam.dist * Math.sin(cam.pitch), cam.target[2] + cam.dist * cp * Math.cos(cam.yaw)];
  const f = norm(sub(cam.target, eye));
  const r = norm(cross(f, [0, 1, 0]));
  const u = cross(r, f);
  const focal = canvas.height / 2 / Math.tan(cam.fov / 2);
  return { eye, f, r, u, focal, cx: canvas.width / 2, cy: canvas.height / 2 };
}
function project(B, p) {
  const d = sub(p, B.eye);
  const z = dot(d, B.f);
  return [B.cx + B.focal * dot(d, B.r) / z, B.cy - B.focal * dot(d, B.u) / z, z];
}
function rayAt(B, sx, sy) {
  return norm([0, 1, 2].map((k) => B.f[k] + (sx - B.cx) / B.focal * B.r[k] - (sy - B.cy) / B.focal * B.u[k]));
}
const LIGHT = norm([0.4, 1, 0.6]);
const BOX_FACES = [[[1, 0, 0], [1, 3, 7, 5]], [[-1, 0, 0], [0, 4, 6, 2]], [[0, 1, 0], [2, 6, 7, 3]], [[0, -1, 0], [0, 1, 5, 4]], [[0, 0, 1], [4, 5, 7, 6]], [[0, 0, -1], [0, 2, 3, 1]]];
const hue = (i) => `${(i * 47) % 360}`;
const shade = (h, n, sat = 60, alpha = 1) => `hsl(${h} ${sat}% ${Math.round(28 + 42 * Math.max(0, dot(n, LIGHT)))}% / ${alpha})`;

function boxPrims(B, prims, c, q, e, color, sat, alpha = 1) {
  const corners = [];
  for (let i = 0; i < 8; i++) {
    const l = [(i & 1 ? 1 : -1) * e[0], (i & 2 ? 1 : -1) * e[1], (i & 4 ? 1 : -1) * e[2]];
    const w = rot(q, l);
    corners.push(project(B, [c[0] + w[0], c[1] + w[1], c[2] + w[2]]));
  }
  if (corners.some((p) => p[2] < 0.05)) return;
  const z = project(B, c)[2];
  for (const [n, idx] of BOX_FACES) {
    const wn = rot(q, n);
    const h = e[n[0] ? 0 : n[1] ? 1 : 2];
    const fc = [c[0] + wn[0] * h, c[1] + wn[1] * h, c[2] + wn[2] * h];
    if (dot(wn, sub(B.eye, fc)) <= 0) continue; // back face
    prims.push({ z, draw() {
      ctx.beginPath();
      idx.forEach((k, j) => (j ? ctx.lineTo(corners[k][0], corners[k][1]) : ctx.moveTo(corners[k][0], corners[k][1])));
      ctx.closePath();
      ctx.fillStyle = shade(color, wn, sat, alpha);
      ctx.fill();
      ctx.strokeStyle = 'rgba(0,0,0,0.35)';
      ctx.stroke();
    } });
  }
}
function ballPrim(B, prims, c, r, fill, minPx = 1.2) {
  const p = project(B, c);
  if (p[2] < 0.05) return;
  const pr = Math.max(minPx, B.focal * r / p[2]);
  prims.push({ z: p[2], draw() { ctx.beginPath(); ctx.arc(p[0], p[1], pr, 0, 2 * Math.PI); ctx.fillStyle = fill; ctx.fill(); } });
}
function capsulePrim(B, prims, a, b, r, fill) {
  const pa = project(B, a), pb = project(B, b);
  if (pa[2] < 0.05 || pb[2] < 0.05) return;
  const z = (pa[2] + pb[2]) / 2;
  prims.push({ z, draw() {
    ctx.lineCap = 'round';
    ctx.lineWidth = 2 * Math.max(1, B.focal * r / z);
    ctx.strokeStyle = fill;
    ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
    ctx.lineWidth = 1;
  } });
}
function drawPlane(B, n, d) {
  n = norm(n);
  const t1 = norm(cross(n, Math.abs(n[1]) > 0.9 ? [1, 0, 0] : [0, 1, 0]));
  const t2 = cross(n, t1);
  const o = [n[0] * d + cam.target[0] * (1 - Math.abs(n[0])), n[1] * d, n[2] * d + cam.target[2] * (1 - Math.abs(n[2]))];
  const size = Math.max(4, cam.dist * 1.5), steps = 20;
  ctx.strokeStyle = 'rgba(140,160,180,0.25)';
  for (let k = 0; k <= steps; k++) {
    const s = -size + 2 * size * k / steps;
    for (const [u, v] of [[t1, t2], [t2, t1]]) {
      const a = [0, 1, 2].map((i) => o[i] + u[i] * s - v[i] * size), b = [0, 1, 2].map((i) => o[i] + u[i] * s + v[i] * size);
      const pa = project(B, a), pb = project(B, b);
      if (pa[2] < 0.05 || pb[2] < 0.05) continue;
      ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
    }
  }
}

function render(sim) {
  const B = basis();
  ctx.fillStyle = '#0d0f12';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const { particles: P, bodies: Q, shapes: S, colliders: C } = sim.draw();
  const prims = [];
  for (let i = 0; i < C.length; i += 12) {
    const k = C[i];
    if (k === 0) drawPlane(B, [C[i + 1], C[i + 2], C[i + 3]], C[i + 4]);
    else if (k === 1) ballPrim(B, prims, [C[i + 1], C[i + 2], C[i + 3]], C[i + 4], '#3a4452');
    else if (k === 2) boxPrims(B, prims, [C[i + 1], C[i + 2], C[i + 3]], [C[i + 4], C[i + 5], C[i + 6], C[i + 7]], [C[i + 8], C[i + 9], C[i + 10]], 210, 10, 0.3);
    else if (k === 3) capsulePrim(B, prims, [C[i + 1], C[i + 2], C[i + 3]], [C[i + 4], C[i + 5], C[i + 6]], C[i + 7], '#3a4452');
  }
  for (let i = 0, j = 0; i < P.length; i += 4, j++) {
    // A particle without a collision radius is a point mass: drawn as a 4 px dot.
    ballPrim(B, prims, [P[i], P[i + 1], P[i + 2]], P[i + 3], `hsl(${190 + (j % 32) * 2} 70% 60%)`, P[i + 3] > 0 ? 1.2 : 4);
  }
  for (let i = 0, b = 0; i < Q.length; i += 8, b++) {
    const c = [Q[i], Q[i + 1], Q[i + 2]], q = [Q[i + 3], Q[i + 4], Q[i + 5], Q[i + 6]];
    const fixed = Q[i + 7] === 0;
    const s = 4 * b, kind = S[s];
    const h = fixed ? 210 : hue(b), sat = fixed ? 8 : 60;
    // static bodies (walls, floors) see-through, so that what they hold shows
    if (kind === 2 || kind === 0) boxPrims(B, prims, c, q, kind === 2 ? [S[s + 1], S[s + 2], S[s + 3]] : [0.05, 0.05, 0.05], h, sat, fixed ? 0.3 : 1);
    else if (kind === 1) ballPrim(B, prims, c, S[s + 1], shade(h, [0, 1, 0], sat));
    else if (kind === 3) {
      const ax = rot(q, [0, S[s + 2], 0]);
      capsulePrim(B, prims, [c[0] - ax[0], c[1] - ax[1], c[2] - ax[2]], [c[0] + ax[0], c[1] + ax[1], c[2] + ax[2]], S[s + 1], shade(h, [0, 1, 0], sat));
    }
  }
  prims.sort((x, y) => y.z - x.z);
  for (const p of prims) p.draw();
  return { B, P, Q };
}

/** Points the camera at the scene's items. */
function fit(sim) {
  const { particles: P, bodies: Q, shapes: S } = sim.draw();
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const grow = (x, y, z, r) => { [x, y, z].forEach((v, k) => { lo[k] = Math.min(lo[k], v - r); hi[k] = Math.max(hi[k], v + r); }); };
  for (let i = 0; i < P.length; i += 4) grow(P[i], P[i + 1], P[i + 2], P[i + 3]);
  for (let i = 0, b = 0; i < Q.length; i += 8, b++) grow(Q[i], Q[i + 1], Q[i + 2], Math.max(S[4 * b + 1], S[4 * b + 2], S[4 * b + 3], 0.05));
  if (!(lo[0] < Infinity)) { cam.target = [0, 1, 0]; cam.dist = 6; return; }
  cam.target = [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2);
  const radius = Math.max(0.5, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2);
  cam.dist = Math.min(60, 1.3 * radius / Math.tan(cam.fov / 2));
}

// ---- page state --------------------------------------------------------------------------------

const SANDBOX = 'sandbox (built from JS)';
let sim = null, playing = true, history = [], mismatches = 0, compared = 0, goldenSeen = null;
let physMs = 0, drawMs = 0, drag = null;

const sceneSel = $('scene'), scalarSel = $('scalar');
for (const s of pbd.scenes) sceneSel.add(new Option(`${s.name} (${s.frames} frames)`, s.name));
sceneSel.add(new Option(SANDBOX, SANDBOX));
for (const k of pbd.sceneScalars) scalarSel.add(new Option(k, k));
sceneSel.value = params.get('scene') ?? 'pyramid';

function start() {
  const name = sceneSel.value;
  sim = name === SANDBOX ? new SandboxSim() : new SceneSim(name, scalarSel.value);
  history = [[0, sim.hashA, sim.hashB]];
  mismatches = sim.hashA === sim.hashB ? 0 : 1;
  compared = 1;
  goldenSeen = null;
  fit(sim);
  render(sim);
  panel();
}

/** One frame of both worlds; the twins' hashes compared. */
function advance() {
  const t = performance.now();
  sim.step();
  physMs = 0.9 * physMs + 0.1 * (performance.now() - t);
  const [a, b] = [sim.hashA, sim.hashB];
  compared++;
  if (a !== b) mismatches++;
  history.push([sim.frame, a, b]);
  if (history.length > 12) history.shift();
  if (sim.frames && sim.frame === sim.frames) goldenSeen = { hash: a, interacted: sim.interacted };
}

function panel() {
  const rows = history.slice().reverse().map(([f, a, b]) =>
    `<tr><td>${f}</td><td>${hex(a)}</td><td>${hex(b)}</td><td class="${a === b ? 'ok' : 'bad'}">${a === b ? 'equal' : 'DIFFERENT'}</td></tr>`);
  $('hashes').innerHTML = rows.join('');
  let g = '';
  if (sim.golden != null) {
    g = `<div>golden hash of the canonical run (frame ${sim.frames}, ${scalarSel.value}): <code id="golden">${hex(sim.golden)}</code></div>`;
    if (goldenSeen) {
      const ok = goldenSeen.hash === sim.golden;
      g += goldenSeen.interacted
        ? `<div class="dim">world A at frame ${sim.frames}: <code id="at-golden">${hex(goldenSeen.hash)}</code> (you interacted: the golden applies to the untouched run)</div>`
        : `<div class="${ok ? 'ok' : 'bad'}">world A at frame ${sim.frames}: <code id="at-golden">${hex(goldenSeen.hash)}</code> ${ok ? 'equals the golden' : 'DIFFERS from the golden'}</div>`;
    } else g += `<div class="dim">world A reaches frame ${sim.frames} in ${Math.max(0, sim.frames - sim.frame)} frames</div>`;
  } else g = '<div class="dim">no golden: a world built in the page (the twins must still agree)</div>';
  $('summary').innerHTML = `<div class="${mismatches ? 'bad' : 'ok'}" id="twins" data-compared="${compared}" data-mismatches="${mismatches}">` +
    `${compared} frames compared, ${mismatches ? `${mismatches} DIFFERENT` : 'every hash equal'}</div>${g}`;
  $('stats').textContent = `frame ${sim.frame} · physics ${physMs.toFixed(2)} ms/frame (both worlds) · draw ${drawMs.toFixed(1)} ms`;
}

function loop() {
  if (playing && sim) {
    if (drag) sim.drag(drag.index, drag.point);
    advance();
    const t = performance.now();
    render(sim);
    drawMs = 0.9 * drawMs + 0.1 * (performance.now() - t);
    panel();
  }
  requestAnimationFrame(loop);
}

$('play').onclick = () => { playing = !playing; $('play').textContent = playing ? 'pause' : 'play'; };
$('step').onclick = () => { playing = false; $('play').textContent = 'play'; advance(); render(sim); panel(); };
$('reset').onclick = start;
sceneSel.onchange = start;
scalarSel.onchange = start;

// ---- input -------------------------------------------------------------------------------------

let orbit = null;
canvas.addEventListener('pointerdown', (ev) => {
  const rect = canvas.getBoundingClientRect();
  const sx = (ev.clientX - rect.left) * canvas.width / rect.width, sy = (ev.clientY - rect.top) * canvas.height / rect.height;
  if (ev.shiftKey || ev.button !== 0) { orbit = { x: ev.clientX, y: ev.clientY, yaw: cam.yaw, pitch: cam.pitch }; return; }
  const B = basis();
  const ray = rayAt(B, sx, sy);
  const { particles: P, bodies: Q, shapes: S } = sim.draw();
  let best = null;
  for (let i = 0, j = 0; i < P.length; i += 4, j++) {
    const p = project(B, [P[i], P[i + 1], P[i + 2]]);
    const d = Math.hypot(p[0] - sx, p[1] - sy);
    if (p[2] > 0.05 && d < 16 && (!best || d < best.d)) best = { kind: 'particle', i: j, d, z: p[2] };
  }
  for (let i = 0, b = 0; i < Q.length; i += 8, b++) {
    if (Q[i + 7] === 0) continue; // static
    const p = project(B, [Q[i], Q[i + 1], Q[i + 2]]);
    const reach = Math.max(12, B.focal * Math.max(S[4 * b + 1], S[4 * b + 2], S[4 * b + 3]) / p[2]);
    const d = Math.hypot(p[0] - sx, p[1] - sy);
    if (p[2] > 0.05 && d < reach && (!best || d < best.d)) best = { kind: 'body', i: b, d };
  }
  try {
    if (best?.kind === 'particle') {
      drag = { index: best.i, z: best.z, point: [0, 1, 2].map((k) => B.eye[k] + ray[k] * best.z / dot(ray, B.f)) };
      sim.drag(drag.index, drag.point);
      canvas.setPointerCapture(ev.pointerId);
    } else if (best?.kind === 'body') sim.clickBody(best.i, ray, B.eye);
    else sim.clickEmpty(ray, B.eye);
  } catch (e) { report(e); }
});
canvas.addEventListener('pointermove', (ev) => {
  if (orbit) {
    cam.yaw = orbit.yaw - (ev.clientX - orbit.x) * 0.01;
    cam.pitch = Math.max(-0.2, Math.min(1.5, orbit.pitch + (ev.clientY - orbit.y) * 0.01));
    if (!playing) render(sim);
    return;
  }
  if (!drag) return;
  const rect = canvas.getBoundingClientRect();
  const B = basis();
  const ray = rayAt(B, (ev.clientX - rect.left) * canvas.width / rect.width, (ev.clientY - rect.top) * canvas.height / rect.height);
  drag.point = [0, 1, 2].map((k) => B.eye[k] + ray[k] * drag.z / dot(ray, B.f));
});
const up = () => { drag = null; orbit = null; };
canvas.addEventListener('pointerup', up);
canvas.addEventListener('pointercancel', up);
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('wheel', (ev) => { ev.preventDefault(); cam.dist *= Math.exp(ev.deltaY * 0.001); if (!playing) render(sim); }, { passive: false });

function report(e) {
  // A rejected interaction (say, a full world) is shown, not thrown: the page goes on.
  $('stats').textContent = e instanceof SmolpbdError ? `rejected: ${e.message}` : String(e);
  if (!(e instanceof SmolpbdError)) throw e;
}

// ---- the test hook (web/test/browser.mjs) ----------------------------------------------------

/** Runs `name` in `scalar` for `frames` frames (default: its canonical length) without drawing
 *  each frame, then draws it; returns what the page shows. */
async function run(name, scalar = 'f32', frames) {
  playing = false;
  $('play').textContent = 'play';
  sceneSel.value = name;
  scalarSel.value = scalar;
  start();
  const n = frames ?? sim.frames;
  const t = performance.now();
  for (let f = 0; f < n; f++) {
    advance();
    if (f % 30 === 29) await new Promise((r) => setTimeout(r, 0)); // keep the page responsive
  }
  const ms = (performance.now() - t) / n;
  render(sim);
  panel();
  const at = document.getElementById('at-golden');
  return { frame: sim.frame, hashA: hex(sim.hashA), hashB: hex(sim.hashB), compared, mismatches,
    golden: sim.golden == null ? null : hex(sim.golden), shownGolden: document.getElementById('golden')?.textContent ?? null,
    shownAtGolden: at?.textContent ?? null, msPerFrameBoth: ms };
}
/** Best ms per frame of `reps` canonical runs of `name` in one slot (no drawing): web/bench.mjs. */
async function bench(name, reps = 3) {
  playing = false;
  let best = Infinity;
  for (let i = 0; i < reps; i++) {
    const r = pbd.createScene(name, { slot: 0 });
    const t = performance.now();
    r.step(r.info.frames);
    best = Math.min(best, (performance.now() - t) / r.info.frames);
    if (r.hash !== r.golden) throw new Error(`${name}: hash ${hex(r.hash)} is not the golden`);
    await new Promise((res) => setTimeout(res, 0));
  }
  start();
  return best;
}
window.smolpbdDemo = {
  pbd, run, bench, SmolpbdError, Status,
  state: () => ({ frame: sim.frame, name: sim.name, interacted: sim.interacted, hashA: hex(sim.hashA), hashB: hex(sim.hashB),
    bodies: sim.draw().bodies.length / 8, particles: sim.draw().particles.length / 4, compared, mismatches }),
  /** Where the last particle is drawn, in CSS pixels from the canvas's top left. */
  lastParticleOnScreen() {
    const P = sim.draw().particles, B = basis(), rect = canvas.getBoundingClientRect();
    const p = project(B, [P[P.length - 4], P[P.length - 3], P[P.length - 2]]);
    return [p[0] * rect.width / canvas.width, p[1] * rect.height / canvas.height];
  },
};
start();
requestAnimationFrame(loop);
document.body.dataset.ready = '1';
