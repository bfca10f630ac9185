// Node tests of the package (node --test web/test/): the JS API over the C ABI, and the canonical
// scenes of the full module against the core's golden hashes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { load, SmolpbdError, Status } from '../smolpbd.js';

const pbd = await load(process.env.SMOLPBD_WASM ?? new URL('../smolpbd.wasm', import.meta.url));
const f = Math.fround;
// Scenes that take over ~1 s in Q32.32 under node.
const HEAVY = new Set(['cloth', 'pour', 'soft_block', 'capsule_chain', 'stack', 'pyramid', 'bin', 'dominoes', 'cloth_box', 'pyramid_large']);

/** The canonical chain scene (smolpbd::scenes::chain::populate), built call for call from JS in
 *  `scalar`, its set-up arithmetic rounded as the core rounds it (`pbd.arith`, `pbd.normalize`). */
function chainFromJs(scalar = 'f32') {
  const w = pbd.createWorld({ class: 'small', scalar, config: { substeps: 8, iterations: 1, particleCollisions: false } });
  const A = pbd.arith(scalar);
  const top = [0, 4, 0];
  const tenth = A.ratio(1, 10);
  const step = pbd.normalize([1, -1, 0], scalar).map((c) => A.mul(c, tenth));
  let prev = w.addParticle({ position: top, invMass: 0 });
  const first = prev;
  for (let i = 1; i < 32; i++) {
    const x = top.map((t, k) => A.add(t, A.mul(step[k], i)));
    const p = w.addParticle({ position: x, mass: tenth });
    w.addDistance(prev, p, { kind: 'equal', stiffness: 1 });
    prev = p;
  }
  return { w, first, last: prev };
}

const expectError = (fn, status) => assert.throws(fn, (e) => e instanceof SmolpbdError && e.status === status && e.code === Status[status]);

for (const scalar of ['f32', 'q16', 'q32']) {
  test(`a chain built from JS in ${scalar} reaches the Rust scene golden hash`, { skip: !pbd.worldScalars.includes(scalar) && 'not in this build' }, () => {
    const { w } = chainFromJs(scalar);
    const chain = pbd.scenes.find((s) => s.name === 'chain');
    w.step(chain.frames);
    assert.equal(typeof w.stateHash(), 'bigint');
    assert.equal(w.stateHash(), chain.golden[scalar]);
    assert.equal(w.frame, chain.frames);
    assert.equal(w.scalar, scalar);
    w.free();
  });
}

test('fixed-point worlds: values convert to the nearest fixed-point number, non-finite ones are refused', { skip: !pbd.worldScalars.includes('q32') && 'not in this build' }, () => {
  for (const scalar of ['q16', 'q32']) {
    const w = pbd.createWorld({ class: 'rigid', scalar });
    assert.equal(w.info.bodies, pbd.classes.rigid.bodies);
    const b = w.addBody({ shape: 'sphere', radius: 0.25, position: [0.1, 2, 0] });
    w.addCollider({ shape: 'plane', normal: [0, 1, 0], offset: 0 });
    const q = 2 ** (scalar === 'q16' ? 16 : 32);
    assert.equal(w.bodyPosition(b)[0], Math.round(0.1 * q) / q, 'the nearest fixed-point value');
    const h = w.stateHash();
    expectError(() => w.addBody({ shape: 'sphere', radius: NaN, position: [0, 1, 0] }), 'NON_FINITE');
    expectError(() => w.setBodyVelocity(b, [Infinity, 0, 0]), 'NON_FINITE');
    expectError(() => w.addBody({ shape: 'sphere', radius: -1, position: [0, 1, 0] }), 'INVALID_SIZE');
    assert.equal(w.stateHash(), h);
    w.step(120);
    const y = w.bodyPosition(b)[1];
    assert.ok(Math.abs(y - 0.25) < 0.02, `${scalar}: the ball rests on the ground, y = ${y}`);
    const poses = w.readBodyPoses([b]);
    assert.ok(Math.abs(poses[1] - y) < 1e-6 && poses.buffer === pbd.memory.buffer);
    const snap = w.snapshot();
    const f32 = pbd.createWorld({ class: 'rigid' });
    expectError(() => f32.restore(snap), 'LAYOUT_MISMATCH'); // a snapshot restores into its own class and scalar only
    f32.free();
    w.free();
  }
});

test('snapshot and save state round trips reproduce the hash sequence', () => {
  const { w } = chainFromJs();
  w.step(50);
  const snap = w.snapshot();
  const save = w.saveState();
  assert.ok(snap instanceof Uint8Array && snap.length > 0 && save.length > 0 && save.length < snap.length);
  const seq = [];
  for (let i = 0; i < 20; i++) { w.step(); seq.push(w.stateHash()); }
  w.loadState(save); // (a save state loads into the world of its topology: before any restore)
  for (let i = 0; i < 20; i++) { w.step(); assert.equal(w.stateHash(), seq[i], `frame ${51 + i} after load_state`); }
  w.restore(snap);
  for (let i = 0; i < 20; i++) { w.step(); assert.equal(w.stateHash(), seq[i], `frame ${51 + i} after restore`); }
  expectError(() => w.loadState(save), 'TOPOLOGY_CHANGED');
  // a snapshot restores into another world of the class too
  const other = pbd.createWorld({ class: 'small' });
  other.restore(snap);
  other.step(20);
  assert.equal(other.stateHash(), seq[19]);
  w.free(); other.free();
});

test('bad input raises the documented SmolpbdError and changes nothing', () => {
  const { w, last } = chainFromJs();
  const h = w.stateHash();
  expectError(() => w.addParticle({ position: [NaN, 0, 0] }), 'NON_FINITE');
  expectError(() => w.addParticle({ position: [0, 0, 0], mass: -1 }), 'INVALID_MASS');
  expectError(() => w.addParticle({ position: [0, 0, 0], radius: -1 }), 'INVALID_SIZE');
  expectError(() => w.addDistance(last, last), 'DUPLICATE_PARTICLE');
  expectError(() => w.addDistance(last, { index: 0, generation: 0 }, { stiffness: 2 }), 'INVALID_STIFFNESS');
  expectError(() => w.addBody({ shape: 'box', halfExtents: [1, 1, 1] }), 'CAPACITY_FULL'); // SMALL: no bodies
  expectError(() => w.addCollider({ shape: 'cone' }), 'INVALID_ARGUMENT');
  expectError(() => w.addCollider({ shape: 'sphere', center: [0, 0, 0], radius: 0 }), 'INVALID_SIZE');
  expectError(() => w.particlePosition({ index: 999, generation: 0 }), 'INVALID_HANDLE');
  expectError(() => w.particlePosition({ index: 'x', generation: 0 }), 'INVALID_HANDLE');
  expectError(() => w.restore(new Uint8Array([1, 2, 3])), 'BAD_MAGIC');
  expectError(() => w.restore(new Uint8Array(64)), 'BAD_MAGIC');
  expectError(() => w.restore(w.snapshot().subarray(0, 40)), 'TRUNCATED');
  expectError(() => w.restore([1, 2, 3]), 'INVALID_ARGUMENT'); // bytes must be a Uint8Array
  expectError(() => w.setConfig({ dt: -1 }), 'INVALID_CONFIG');
  assert.equal(w.stateHash(), h, 'no failed call changed the world');
  w.removeParticle(last);
  expectError(() => w.particlePosition(last), 'STALE_HANDLE');
  const snap = w.snapshot();
  snap[snap.length - 1] ^= 1;
  expectError(() => w.restore(snap), 'CHECKSUM_MISMATCH');
  w.free();
  expectError(() => w.step(), 'NOT_A_WORLD');
  expectError(() => pbd.createWorld({ class: 'huge' }), 'UNKNOWN_CLASS');
  expectError(() => pbd.createWorld({ scalar: 'q64' }), 'SCALAR_UNAVAILABLE');
  expectError(() => pbd.createScene('nope'), 'UNKNOWN_SCENE');
});

for (const scalar of pbd.worldScalars) {
test(`rigid bodies, joints and colliders from JS in ${scalar}: boxes settle on the ground, a hinge turns`, () => {
  const w = pbd.createWorld({ class: 'rigid', scalar });
  w.addCollider({ shape: 'plane', normal: [0, 1, 0], offset: 0, material: { restitution: 0 } });
  const boxes = [];
  for (let i = 0; i < 4; i++) boxes.push(w.addBody({ shape: 'box', halfExtents: [0.25, 0.25, 0.25], position: [0, 0.3 + 0.55 * i, 0] }));
  const ball = w.addBody({ shape: 'sphere', radius: 0.2, position: [2, 1, 0], velocity: [0, 0, 1] });
  const cap = w.addBody({ shape: 'capsule', radius: 0.1, halfHeight: 0.3, position: [-2, 1, 0] });
  const door = w.addBody({ shape: 'box', halfExtents: [0.5, 1, 0.05], position: [0, 1.2, 3] });
  const hinge = w.addJoint({ kind: 'hinge', body2: door, frame1: { anchor: [-0.5, 1.2, 3], axis: [0, 1, 0] }, frame2: { anchor: [-0.5, 0, 0], axis: [0, 1, 0] },
    motor: { kind: 'velocity', speed: 1, maxEffort: 100 } });
  assert.deepEqual(w.counts(), { particles: 0, constraints: 0, colliders: 1, bodies: 7, joints: 1 });
  w.step(240);
  const poses = w.readBodyPoses([...boxes, ball, cap]);
  assert.equal(poses.buffer, pbd.memory.buffer, 'a view of module memory, not a copy');
  assert.equal(poses.length, 7 * 6);
  for (let i = 0; i < 6; i++) {
    const [, y, , qx, qy, qz, qw] = poses.subarray(7 * i, 7 * i + 7);
    assert.ok(Number.isFinite(y) && y > 0.05 && y < 3, `body ${i} above the ground: y = ${y}`);
    assert.ok(Math.abs(Math.hypot(qx, qy, qz, qw) - 1) < 1e-4);
  }
  for (let i = 0; i < 4; i++) assert.ok(Math.abs(w.bodyPosition(boxes[i])[0]) < 0.3, 'the stack stands');
  assert.ok(Math.abs(w.hingeAngle(hinge)) > 0.1, `the motor turned the door: ${w.hingeAngle(hinge)}`);
  const gone = w.addBody({ shape: 'sphere', radius: 0.1, position: [5, 5, 5] });
  w.removeBody(gone);
  expectError(() => w.addJoint({ kind: 'ball', body2: gone }), 'STALE_HANDLE');
  expectError(() => w.addJoint({ kind: 'ball', body2: { index: 63, generation: 0 } }), 'INVALID_HANDLE');
  expectError(() => w.addJoint({ kind: 'spring', body2: ball }), 'INVALID_ARGUMENT');
  expectError(() => w.setSliderMotor(hinge, { kind: 'velocity', speed: 1, maxEffort: 1 }), 'WRONG_KIND');
  assert.equal(w.removeBody(door), 1, 'the hinge went with the door');
  assert.equal(w.counts().joints, 0);
  w.free();
});

test(`a mixed world in ${scalar}: particles attached to a body, positions read into one view`, () => {
  const w = pbd.createWorld({ class: 'mixed', scalar });
  const bar = w.addBody({ shape: 'box', halfExtents: [1, 0.05, 0.05], position: [0, 2, 0], density: 200 });
  w.addJoint({ kind: 'ball', body2: bar, frame1: { anchor: [0, 2, 0] }, frame2: { anchor: [0, 0, 0] } });
  const ps = [];
  for (let i = 0; i < 8; i++) {
    const p = w.addParticle({ position: [-0.875 + 0.25 * i, 1.9, 0], mass: 0.05, radius: 0.02 });
    if (ps.length) w.addDistance(ps[ps.length - 1], p);
    ps.push(p);
  }
  w.addParticleAttachment(ps[0], bar, [-0.875, -0.1, 0]);
  w.addParticleAttachment(ps[7], bar, [0.875, -0.1, 0]);
  w.step(60);
  const xyz = w.readParticlePositions(ps);
  assert.equal(xyz.length, 24);
  for (let i = 0; i < 8; i++) assert.deepEqual([...xyz.subarray(3 * i, 3 * i + 3)], w.particlePosition(ps[i]).map(f));
  assert.ok(xyz[3 * 4 + 1] < 1.9, 'the middle sagged');
  w.free();
});
}

test('worlds are freed and their memory reused', () => {
  const before = pbd.memory.buffer.byteLength;
  for (let i = 0; i < 20; i++) pbd.createWorld({ class: 'medium' }).free();
  const grown = pbd.memory.buffer.byteLength - before;
  assert.ok(grown <= 2 * pbd.classes.medium.worldBytes, `memory grew by ${grown} bytes for 20 worlds made and freed`);
});

// The browser test runs every scene in f32 to its golden; here the cheap ones (and all with
// SMOLPBD_ALL_SCENES=1).
test('the canonical scenes in f32 reach their golden hashes, and the twin slots agree', () => {
  for (const s of pbd.scenes.filter((s) => process.env.SMOLPBD_ALL_SCENES || !HEAVY.has(s.name))) {
    const a = pbd.createScene(s.name, { slot: 0 });
    const b = pbd.createScene(s.name, { slot: 1 });
    const n = Math.min(s.frames, 30);
    for (let i = 0; i < n; i++) { a.step(); b.step(); assert.equal(a.hash, b.hash, `${s.name} frame ${a.frame}`); }
    a.step(s.frames - n);
    assert.equal(a.frame, s.frames);
    assert.equal(a.hash, s.golden.f32, s.name);
    assert.equal(b.frame, n);
    assert.ok(a.particles().length + a.bodies().length > 0);
  }
});

// Q16.16 and Q32.32 of the full module: every scene that takes under ~1 s in Q32 (the others run in
// the cross-target matrix's wasm32 column, through wasm/, and here by hand: SMOLPBD_ALL_SCENES=1).
for (const scalar of ['q16', 'q32']) {
  test(`the canonical scenes in ${scalar} reach their golden hashes`, { skip: !pbd.sceneScalars.includes(scalar) && 'not in this build' }, () => {
    const scenes = pbd.scenes.filter((s) => process.env.SMOLPBD_ALL_SCENES || !HEAVY.has(s.name));
    assert.ok(scenes.length >= 6);
    for (const s of scenes) {
      const r = pbd.createScene(s.name, { scalar });
      r.step(s.frames);
      assert.equal(r.hash, s.golden[scalar], `${s.name} ${scalar}`);
    }
  });
}

test('scene interactions: a dragged particle moves, a launched body flies, stale runs are refused', () => {
  const r = pbd.createScene('chain');
  const p = r.particles();
  const last = p.length / 4 - 1;
  r.drag(last, [1, 1, 1]);
  assert.deepEqual([...r.particles().subarray(4 * last, 4 * last + 3)], [1, 1, 1]);
  expectError(() => r.drag(999, [0, 0, 0]), 'NO_SUCH_ITEM');
  expectError(() => r.drag(0, [NaN, 0, 0]), 'NON_FINITE');
  const d = pbd.createScene('drop');
  const y0 = d.bodies()[1];
  d.launch(0, [0, 20, 0]);
  d.step(10);
  assert.ok(d.bodies()[1] > y0 + 1, 'launched upwards');
  expectError(() => r.step(), 'EMPTY_SLOT'); // slot 0 now holds the drop
});

test('every scene with particles can drag one, every scene with dynamic bodies can launch one', () => {
  for (const s of pbd.scenes) {
    const r = pbd.createScene(s.name);
    const np = r.particles().length / 4;
    if (np > 0) {
      r.drag(np - 1, [0, 1, 0]);
      assert.deepEqual([...r.particles().subarray(4 * (np - 1), 4 * np - 1)], [0, 1, 0], s.name);
    } else expectError(() => r.drag(0, [0, 1, 0]), 'NO_SUCH_ITEM');
    const b = r.bodies();
    const dynamic = [...Array(b.length / 8).keys()].find((i) => b[8 * i + 7] > 0);
    if (dynamic !== undefined) {
      const h = r.hash;
      r.launch(dynamic, [0, 5, 0]);
      assert.notEqual(r.hash, h, `${s.name}: the launch changed the state`);
    } else expectError(() => r.launch(0, [0, 5, 0]), b.length ? 'WRONG_KIND' : 'NO_SUCH_ITEM');
  }
});
