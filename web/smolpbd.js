// smolpbd for JavaScript: a typed wrapper over the module's C ABI (ffi/include/smolpbd.h) and its
// canonical-scene exports. No dependencies; works in browsers and in Node >= 18. Types and docs:
// smolpbd.d.ts. Every argument check is the C ABI's own (the Rust API's): this file only converts
// JavaScript values to the ABI's structs and status codes to SmolpbdError.

/** Status codes of the C ABI (`smolpbd_status`) and of the scene exports (negative). */
export const Status = Object.freeze({
  OK: 0,
  NON_FINITE: 1, INVALID_MASS: 2, INVALID_SIZE: 3, INVALID_STIFFNESS: 4, STALE_HANDLE: 5,
  INVALID_HANDLE: 6, CAPACITY_FULL: 7, DEGENERATE_REST_SHAPE: 8, DUPLICATE_PARTICLE: 9,
  INVALID_CONFIG: 10, WRONG_KIND: 11,
  TRUNCATED: 32, TRAILING_BYTES: 33, BAD_MAGIC: 34, UNSUPPORTED_VERSION: 35, LAYOUT_MISMATCH: 36,
  CHECKSUM_MISMATCH: 37, INVALID_TAG: 38, CAPACITY_EXCEEDED: 39, INDEX_OUT_OF_RANGE: 40,
  DEAD_PARTICLE: 41, DEAD_BODY: 42, DEAD_SLOT_NOT_EMPTY: 43, TOPOLOGY_CHANGED: 44,
  NULL_POINTER: 64, BUFFER_TOO_SMALL: 65, MISALIGNED: 66, NOT_A_WORLD: 67, UNKNOWN_CLASS: 68,
  INVALID_ARGUMENT: 69, UNKNOWN: 127,
  UNKNOWN_SCENE: -1, UNKNOWN_SCALAR: -2, SCALAR_UNAVAILABLE: -3, INVALID_SLOT: -6,
  NO_SUCH_ITEM: -7, EMPTY_SLOT: -8,
  /** The module aborted (a bug: no input can cause it); the instance is unusable afterwards. */
  PANIC: -100,
});
const NAMES = new Map(Object.entries(Status).map(([k, v]) => [v, k]));

/** The error every failed call throws; nothing changed in the world (the C ABI's guarantee). */
export class SmolpbdError extends Error {
  constructor(code, op) {
    const status = NAMES.get(code) ?? 'UNKNOWN';
    super(`${op}: ${status} (${code})`);
    this.name = 'SmolpbdError';
    /** @type {number} */ this.code = code;
    /** @type {string} */ this.status = status;
    /** @type {string} */ this.op = op;
  }
}

export const CLASSES = Object.freeze({ small: 1, medium: 2, rigid: 3, mixed: 4 });
export const SCALARS = Object.freeze({ f32: 1, q16: 2, q32: 3 });
const SHAPES = { plane: 0, sphere: 1, box: 2, capsule: 3 };
const BODY_SHAPES = { none: 0, sphere: 1, box: 2, capsule: 3 };
const JOINTS = { ball: 0, hinge: 1, fixed: 2, prismatic: 3, distance: 4 };
const MOTORS = { off: 0, position: 1, velocity: 2 };
const DISTANCES = { equal: 0, max: 1, min: 2 };
// An enum name the ABI does not know is passed as this value, so the ABI rejects it
// (INVALID_ARGUMENT) like any other bad enum value.
const BAD_ENUM = 0xffffffff;
const enumOf = (table, v, dflt) => (v === undefined ? dflt : (table[v] ?? BAD_ENUM));

// Struct layouts of ffi/include/smolpbd.h on wasm32 (C layout: 4-byte floats, size_t and pointers).
const SZ = { vec3: 12, quat: 16, handle: 8, particleDesc: 36, bodyDesc: 108, jointDesc: 140,
  colliderDesc: 60, config: 68, classInfo: 44, stats: 20, counts: 20, motor: 20, frame: 28 };

const SCRATCH = 4096;

/**
 * Loads the module. `source`: a URL or path of `smolpbd.wasm` (default: beside this file), its
 * bytes, a `Response`, or a compiled `WebAssembly.Module`.
 */
export async function load(source) {
  let module;
  if (source instanceof WebAssembly.Module) module = source;
  else module = await WebAssembly.compile(await bytesOf(source ?? new URL('./smolpbd.wasm', import.meta.url)));
  return new Smolpbd(module);
}

async function bytesOf(src) {
  if (src instanceof ArrayBuffer || ArrayBuffer.isView(src)) return src;
  if (typeof Response !== 'undefined' && src instanceof Response) return src.arrayBuffer();
  const url = src instanceof URL ? src : new URL(String(src), typeof location !== 'undefined' ? location.href : `file://${process.cwd()}/`);
  if (url.protocol === 'file:') {
    const { readFile } = await import('node:fs/promises');
    return readFile(url);
  }
  const r = await fetch(url);
  if (!r.ok) throw new Error(`smolpbd: fetching ${url}: HTTP ${r.status}`);
  return r.arrayBuffer();
}

/** One instance of the module: its memory, its worlds and its scene slots. */
export class Smolpbd {
  constructor(module) {
    let self = null;
    const instance = new WebAssembly.Instance(module, {
      env: { abort() { if (self) self.poisoned = true; throw new SmolpbdError(Status.PANIC, 'abort'); } },
    });
    self = this;
    this.poisoned = false;
    /** The raw exports (the C ABI and `smolpbd_web_*`). */
    this.exports = instance.exports;
    /** The module's linear memory. */
    this.memory = instance.exports.memory;
    const x = this.exports;
    // Structs by value are passed by reference in the wasm C ABI (3 parameters here); a module
    // built with another convention would misread every call.
    if (x.smolpbd_particle_set_position.length !== 3) throw new Error('smolpbd: module ABI is not the wasm32 C ABI this wrapper expects');
    this.abiVersion = x.smolpbd_abi_version();
    // Heap: everything from __heap_base up is ours (Rust has no allocator here).
    this.heap = new Heap(this.memory, x.__heap_base.value);
    this.scratch = this.heap.alloc(SCRATCH, 16);
    this.scenes = [];
    for (let id = 0; id < x.smolpbd_web_scene_count(); id++) {
      const name = new TextDecoder().decode(this.u8(x.smolpbd_web_scene_name_ptr(id), x.smolpbd_web_scene_name_len(id)));
      const golden = {};
      for (const [k, v] of Object.entries(SCALARS)) {
        golden[k] = x.smolpbd_web_golden_status(id, v) === 1
          ? (BigInt(x.smolpbd_web_golden_hi(id, v) >>> 0) << 32n) | BigInt(x.smolpbd_web_golden_lo(id, v) >>> 0) : null;
      }
      this.scenes.push(Object.freeze({ id, name, frames: x.smolpbd_web_scene_frames(id), golden: Object.freeze(golden) }));
    }
    /** Scalars the scene exports run in this build (`f32` always). */
    this.sceneScalars = Object.keys(SCALARS).filter((k) => x.smolpbd_web_scalar_available(SCALARS[k]) === 1);
    /** Capacity classes built in, with their facts. */
    this.classes = {};
    for (const [name, id] of Object.entries(CLASSES)) {
      const p = this.scratch;
      if (x.smolpbd_class_get_info(id, p) !== 0) continue;
      const v = this.dv();
      const u = (o) => v.getUint32(p + o, true);
      this.classes[name] = Object.freeze({ worldBytes: u(0), worldAlign: u(4), snapshotMaxBytes: u(8), saveStateMaxBytes: u(12),
        particles: u(16), constraints: u(20), contacts: u(24), colliders: u(28), bodies: u(32), joints: u(36), bodyContacts: u(40) });
    }
    Object.freeze(this.classes);
    this.slotRuns = [];
  }

  dv() { return new DataView(this.memory.buffer); }
  u8(ptr, len) { return new Uint8Array(this.memory.buffer, ptr, len); }
  f32(ptr, len) { return new Float32Array(this.memory.buffer, ptr, len); }

  /** Calls a raw export and throws SmolpbdError unless it returned OK. */
  call(op, ...args) {
    if (this.poisoned) throw new SmolpbdError(Status.PANIC, op);
    const s = this.exports[op](...args);
    if (s !== 0) throw new SmolpbdError(s, op);
  }

  /** `v / |v|` rounded exactly as the Rust API's `Vec3::normalize` (`smolpbd_vec3_normalize`), for
   *  set-up arithmetic that must match a Rust-built world bit for bit. */
  normalize(v) {
    const s = this.scratch;
    putF(this.dv(), s + 16, vec(v, 'normalize'));
    this.exports.smolpbd_vec3_normalize(s, s + 16);
    return getV(this.dv(), s);
  }

  /** The default world configuration (`smolpbd_config_default`). */
  defaultConfig() {
    this.call('smolpbd_config_default', this.scratch);
    return readConfig(this.dv(), this.scratch);
  }

  /**
   * A new world of a capacity class (`smolpbd_world_init`), in memory of this instance.
   * @param {{class?: string, scalar?: string, config?: object}} [options]
   */
  createWorld(options = {}) {
    return new World(this, options);
  }

  /** Builds canonical scene `scene` (name or id) in scene slot `slot` (0 or 1), at frame 0. */
  createScene(scene, { scalar = 'f32', slot = 0 } = {}) {
    const info = typeof scene === 'number' ? this.scenes[scene] : this.scenes.find((s) => s.name === scene);
    if (!info) throw new SmolpbdError(Status.UNKNOWN_SCENE, 'createScene');
    const k = SCALARS[scalar];
    if (k === undefined) throw new SmolpbdError(Status.UNKNOWN_SCALAR, 'createScene');
    if (!Number.isInteger(slot) || slot < 0 || slot > 0xffffffff) throw new SmolpbdError(Status.INVALID_SLOT, 'createScene');
    if (this.slotRuns[slot]) this.slotRuns[slot].live = false;
    this.call('smolpbd_web_scene_create', slot, info.id, k);
    const run = new SceneRun(this, slot, info, scalar);
    this.slotRuns[slot] = run;
    return run;
  }
}

/** First-fit allocator over the memory above __heap_base; grows the memory when it must. */
class Heap {
  constructor(memory, base) {
    this.memory = memory;
    this.free = [[align(base, 16), memory.buffer.byteLength - align(base, 16)]]; // [start, len], sorted
  }
  alloc(len, al = 8) {
    len = align(Math.max(len, 1), 8);
    for (;;) {
      for (let i = 0; i < this.free.length; i++) {
        const [s, l] = this.free[i];
        const a = align(s, al);
        if (a + len <= s + l) {
          const parts = [];
          if (a > s) parts.push([s, a - s]);
          if (a + len < s + l) parts.push([a + len, s + l - a - len]);
          this.free.splice(i, 1, ...parts);
          return a;
        }
      }
      const end = this.memory.buffer.byteLength;
      const pages = Math.ceil((len + al) / 65536);
      this.memory.grow(pages); // throws RangeError when the browser refuses: out of memory
      this.release(end, pages * 65536);
    }
  }
  release(start, len) {
    len = align(len, 8);
    const f = this.free;
    let i = f.findIndex(([s]) => s > start);
    if (i < 0) i = f.length;
    f.splice(i, 0, [start, len]);
    if (i + 1 < f.length && f[i][0] + f[i][1] === f[i + 1][0]) { f[i][1] += f[i + 1][1]; f.splice(i + 1, 1); }
    if (i > 0 && f[i - 1][0] + f[i - 1][1] === f[i][0]) { f[i - 1][1] += f[i][1]; f.splice(i, 1); }
  }
}
const align = (x, a) => Math.ceil(x / a) * a;

// ---- struct writers and readers ----------------------------------------------------------------

function vec(v, op) {
  if (Array.isArray(v) || ArrayBuffer.isView(v)) return [Number(v[0]), Number(v[1]), Number(v[2])];
  if (v && typeof v === 'object') return [Number(v.x), Number(v.y), Number(v.z)];
  throw new SmolpbdError(Status.NON_FINITE, op); // not a vector at all: no finite components
}
function quat(q, op) {
  if (q === undefined) return [0, 0, 0, 1];
  if (Array.isArray(q) || ArrayBuffer.isView(q)) return [Number(q[0]), Number(q[1]), Number(q[2]), Number(q[3])];
  if (q && typeof q === 'object') return [Number(q.x), Number(q.y), Number(q.z), Number(q.w)];
  throw new SmolpbdError(Status.NON_FINITE, op);
}
const putF = (dv, p, xs) => xs.forEach((x, i) => dv.setFloat32(p + 4 * i, x, true));
const getV = (dv, p, n = 3) => Array.from({ length: n }, (_, i) => dv.getFloat32(p + 4 * i, true));
const isU32 = (x) => Number.isInteger(x) && x >= 0 && x <= 0xffffffff;
function putHandle(dv, p, h, op) {
  // A handle is two u32; anything else would convert to some other slot, so it is refused here.
  if (!h || !isU32(h.index) || !isU32(h.generation)) throw new SmolpbdError(Status.INVALID_HANDLE, op);
  dv.setUint32(p, h.index, true);
  dv.setUint32(p + 4, h.generation, true);
}
const handleAt = (dv, p, kind) => Object.freeze({ kind, index: dv.getUint32(p, true), generation: dv.getUint32(p + 4, true) });
const flag = (b) => (b === undefined || b === false || b === 0 ? 0 : b === true || b === 1 ? 1 : 2 /* rejected */);

function readConfig(dv, p) {
  return { gravity: getV(dv, p), dt: dv.getFloat32(p + 12, true), substeps: dv.getUint32(p + 16, true),
    iterations: dv.getUint32(p + 20, true), damping: dv.getFloat32(p + 24, true),
    staticFriction: dv.getFloat32(p + 28, true), dynamicFriction: dv.getFloat32(p + 32, true),
    restitution: dv.getFloat32(p + 36, true), particleCollisions: dv.getUint8(p + 40) === 1,
    maxSpeed: dv.getFloat32(p + 44, true), bounds: dv.getFloat32(p + 48, true),
    contactPushSpeed: dv.getFloat32(p + 52, true), sleepFrames: dv.getUint32(p + 56, true),
    sleepLinearSpeed: dv.getFloat32(p + 60, true), sleepAngularSpeed: dv.getFloat32(p + 64, true) };
}
function writeConfig(dv, p, c, op) {
  const u32 = (x) => (isU32(x) ? x : 0xffffffff); // out of range for every u32 field: INVALID_CONFIG
  if (c.gravity !== undefined) putF(dv, p, vec(c.gravity, op));
  const f = [['dt', 12], ['damping', 24], ['staticFriction', 28], ['dynamicFriction', 32], ['restitution', 36],
    ['maxSpeed', 44], ['bounds', 48], ['contactPushSpeed', 52], ['sleepLinearSpeed', 60], ['sleepAngularSpeed', 64]];
  for (const [k, o] of f) if (c[k] !== undefined) dv.setFloat32(p + o, Number(c[k]), true);
  for (const [k, o] of [['substeps', 16], ['iterations', 20], ['sleepFrames', 56]]) if (c[k] !== undefined) dv.setUint32(p + o, u32(c[k]), true);
  if (c.particleCollisions !== undefined) dv.setUint8(p + 40, flag(c.particleCollisions));
}
function writeMaterial(dv, p, m) {
  dv.setUint32(p, 0, true);
  if (!m) return;
  let mask = 0;
  if (m.staticFriction !== undefined) { mask |= 1; dv.setFloat32(p + 4, Number(m.staticFriction), true); }
  if (m.dynamicFriction !== undefined) { mask |= 2; dv.setFloat32(p + 8, Number(m.dynamicFriction), true); }
  if (m.restitution !== undefined) { mask |= 4; dv.setFloat32(p + 12, Number(m.restitution), true); }
  dv.setUint32(p, mask, true);
}
function writeFrame(dv, p, fr, op) {
  if (!fr) return;
  if (fr.anchor !== undefined) putF(dv, p, vec(fr.anchor, op));
  if (fr.rotation !== undefined) putF(dv, p + 12, quat(fr.rotation, op));
}
function writeMotor(dv, p, m) {
  if (!m) return;
  dv.setUint32(p, enumOf(MOTORS, m.kind, 0), true);
  for (const [k, o] of [['target', 4], ['stiffness', 8], ['speed', 12], ['maxEffort', 16]]) if (m[k] !== undefined) dv.setFloat32(p + o, Number(m[k]), true);
}
const readStats = (dv, p) => ({ contactsFound: dv.getUint32(p, true), contactsDropped: dv.getUint32(p + 4, true),
  degenerateSkipped: dv.getUint32(p + 8, true), speedClamped: dv.getUint32(p + 12, true), boundsClamped: dv.getUint32(p + 16, true) });

/**
 * A world in this instance's memory (`smolpbd_world_init`). Every method throws SmolpbdError on
 * a bad argument, and the world is then unchanged.
 */
export class World {
  constructor(pbd, { class: cls = 'mixed', scalar = 'f32', config } = {}) {
    this.pbd = pbd;
    const op = 'smolpbd_world_init';
    if (scalar !== 'f32') throw new SmolpbdError(Status.SCALAR_UNAVAILABLE, op); // the C ABI is f32
    const id = CLASSES[cls];
    const info = pbd.classes[cls];
    if (id === undefined || !info) throw new SmolpbdError(Status.UNKNOWN_CLASS, op);
    const s = pbd.scratch;
    pbd.call('smolpbd_config_default', s);
    if (config) writeConfig(pbd.dv(), s, config, op);
    const mem = pbd.heap.alloc(info.worldBytes, info.worldAlign);
    try {
      pbd.call(op, mem, info.worldBytes, id, s, s + 128);
    } catch (e) {
      pbd.heap.release(mem, info.worldBytes);
      throw e;
    }
    /** The world's address in module memory (the C ABI's `smolpbd_world *`). */
    this.ptr = pbd.dv().getUint32(s + 128, true);
    this.mem = mem;
    this.className = cls;
    this.scalar = 'f32';
    this.info = info;
    this.readBuf = 0;
    this.readCap = 0;
  }

  /** Ends the world and returns its memory; any later call throws NOT_A_WORLD. */
  free() {
    if (!this.ptr) return;
    this.pbd.exports.smolpbd_world_end(this.ptr);
    this.pbd.heap.release(this.mem, this.info.worldBytes);
    if (this.readCap) this.pbd.heap.release(this.readBuf, this.readCap);
    this.ptr = 0;
  }

  w(op) {
    if (!this.ptr) throw new SmolpbdError(Status.NOT_A_WORLD, op);
    return this.ptr;
  }
  // call(op, fill(dv, scratch) -> args): writes arguments into the scratch area, calls, returns scratch.
  c(op, fill) {
    const w = this.w(op);
    const s = this.pbd.scratch;
    const args = fill(this.pbd.dv(), s);
    this.pbd.call(op, w, ...args);
    return s;
  }
  get1(op, h, kind, n) { // a getter taking one handle, writing n floats at s+64
    const s = this.c(op, (dv, s) => { putHandle(dv, s, h, op); return [s, s + 64]; });
    return n === 1 ? this.pbd.dv().getFloat32(s + 64, true) : getV(this.pbd.dv(), s + 64, n);
  }
  set1(op, h, v, n) { // a setter taking one handle and one vector (n = 3) / quaternion
    this.c(op, (dv, s) => { putHandle(dv, s, h, op); putF(dv, s + 16, n === 4 ? quat(v, op) : vec(v, op)); return [s, s + 16]; });
  }
  add(op, kind, fill) { // an insertion whose last argument is the output handle at s+256
    const s = this.c(op, (dv, s) => [...fill(dv, s), s + 256]);
    return handleAt(this.pbd.dv(), s + 256, kind);
  }

  // ---- particles -----------------------------------------------------------------------------
  /** Adds a particle; `mass` (kg) or `invMass` (1/kg, 0 = fixed), `radius` (m), `group`. */
  addParticle(d = {}) {
    const op = 'smolpbd_particle_add';
    return this.add(op, 'particle', (dv, s) => {
      putF(dv, s + 512, vec(d.position ?? [0, 0, 0], op));
      this.pbd.call('smolpbd_particle_desc_default', s + 512, s + 64);
      if (d.velocity !== undefined) putF(dv, s + 64 + 12, vec(d.velocity, op));
      if (d.invMass !== undefined) dv.setFloat32(s + 64 + 24, Number(d.invMass), true);
      else if (d.mass !== undefined) dv.setFloat32(s + 64 + 24, Math.fround(1 / Math.fround(Number(d.mass))), true);
      if (d.fixed) dv.setFloat32(s + 64 + 24, 0, true);
      if (d.radius !== undefined) dv.setFloat32(s + 64 + 28, Number(d.radius), true);
      if (d.group !== undefined) dv.setUint8(s + 64 + 32, Number.isInteger(d.group) && d.group >= 0 && d.group < 256 ? d.group : 255);
      return [s + 64];
    });
  }
  /** Removes a particle and the constraints on it; returns how many constraints went with it. */
  removeParticle(h) {
    const op = 'smolpbd_particle_remove';
    const s = this.c(op, (dv, s) => { putHandle(dv, s, h, op); return [s, s + 64]; });
    return this.pbd.dv().getUint32(s + 64, true);
  }
  particlePosition(h) { return this.get1('smolpbd_particle_position', h, 'particle', 3); }
  particleVelocity(h) { return this.get1('smolpbd_particle_velocity', h, 'particle', 3); }
  particleInvMass(h) { return this.get1('smolpbd_particle_inv_mass', h, 'particle', 1); }
  particleRadius(h) { return this.get1('smolpbd_particle_radius', h, 'particle', 1); }
  setParticlePosition(h, x) { this.set1('smolpbd_particle_set_position', h, x, 3); }
  setParticleVelocity(h, v) { this.set1('smolpbd_particle_set_velocity', h, v, 3); }
  applyParticleForce(h, f) { this.set1('smolpbd_particle_apply_force', h, f, 3); }
  applyParticleImpulse(h, j) { this.set1('smolpbd_particle_apply_impulse', h, j, 3); }
  setParticleKinematicTarget(h, x) { this.set1('smolpbd_particle_set_kinematic_target', h, x, 3); }
  setParticleInvMass(h, w) {
    const op = 'smolpbd_particle_set_inv_mass';
    this.c(op, (dv, s) => { putHandle(dv, s, h, op); return [s, Number(w)]; });
  }

  // ---- particle constraints ------------------------------------------------------------------
  /** A distance constraint; `rest` defaults to the current distance; `kind` equal | max | min. */
  addDistance(a, b, { rest, kind, stiffness = 1 } = {}) {
    const op = rest === undefined ? 'smolpbd_distance_add' : 'smolpbd_distance_add_with_rest';
    const k = enumOf(DISTANCES, kind, 0);
    return this.add(op, 'constraint', (dv, s) => {
      putHandle(dv, s, a, op); putHandle(dv, s + 8, b, op);
      return rest === undefined ? [s, s + 8, k, Number(stiffness)] : [s, s + 8, Number(rest), k, Number(stiffness)];
    });
  }
  /** Pins a particle to a world point with stiffness `stiffness`. */
  addAttachment(p, target, stiffness = 1) {
    const op = 'smolpbd_attachment_add';
    return this.add(op, 'constraint', (dv, s) => { putHandle(dv, s, p, op); putF(dv, s + 16, vec(target, op)); return [s, s + 16, Number(stiffness)]; });
  }
  setAttachmentTarget(c, target) { this.set1('smolpbd_attachment_set_target', c, target, 3); }
  /** Isometric bending over the edge `e0–e1` between the triangles' opposite vertices `o0`, `o1`. */
  addBending(e0, e1, o0, o1, stiffness = 1) {
    const op = 'smolpbd_bending_add';
    return this.add(op, 'constraint', (dv, s) => { [e0, e1, o0, o1].forEach((h, i) => putHandle(dv, s + 8 * i, h, op)); return [s, s + 8, s + 16, s + 24, Number(stiffness)]; });
  }
  /** Keeps the volume of tetrahedron `a b c d`. */
  addVolume(a, b, c, d, stiffness = 1) {
    const op = 'smolpbd_volume_add';
    return this.add(op, 'constraint', (dv, s) => { [a, b, c, d].forEach((h, i) => putHandle(dv, s + 8 * i, h, op)); return [s, s + 8, s + 16, s + 24, Number(stiffness)]; });
  }
  removeConstraint(c) {
    const op = 'smolpbd_constraint_remove';
    this.c(op, (dv, s) => { putHandle(dv, s, c, op); return [s]; });
  }

  // ---- static colliders ----------------------------------------------------------------------
  /** A static collider: `{shape: 'plane', normal, offset}`, `{shape: 'sphere', center, radius}`,
   *  `{shape: 'box', center, rotation, halfExtents}`, `{shape: 'capsule', a, b, radius}`; `material`. */
  addCollider(d) {
    const op = 'smolpbd_collider_add';
    return this.add(op, 'collider', (dv, s) => {
      const p = s + 64;
      new Uint8Array(dv.buffer, p, SZ.colliderDesc).fill(0);
      const kind = enumOf(SHAPES, d?.shape, BAD_ENUM);
      dv.setUint32(p, kind, true);
      const q = p + 4;
      if (kind === 0) { putF(dv, q, vec(d.normal, op)); dv.setFloat32(q + 12, Number(d.offset ?? 0), true); }
      if (kind === 1) { putF(dv, q, vec(d.center, op)); dv.setFloat32(q + 12, Number(d.radius), true); }
      if (kind === 2) { putF(dv, q, vec(d.center, op)); putF(dv, q + 12, quat(d.rotation, op)); putF(dv, q + 28, vec(d.halfExtents, op)); }
      if (kind === 3) { putF(dv, q, vec(d.a, op)); putF(dv, q + 12, vec(d.b, op)); dv.setFloat32(q + 24, Number(d.radius), true); }
      writeMaterial(dv, p + 44, d?.material);
      return [p];
    });
  }
  removeCollider(c) {
    const op = 'smolpbd_collider_remove';
    this.c(op, (dv, s) => { putHandle(dv, s, c, op); return [s]; });
  }

  // ---- rigid bodies --------------------------------------------------------------------------
  /**
   * Adds a rigid body. `shape`: `'box'` (`halfExtents`), `'sphere'` (`radius`), `'capsule'`
   * (`radius`, `halfHeight`) with `density` (kg/m³, default 1000) computing the mass properties as
   * the Rust API does; `'fixed'` (static, no shape unless `collision` is given); or `mass` and
   * `inertia` with an optional `collision` shape. Optional `orientation`, `velocity`,
   * `angularVelocity`, `material`.
   */
  addBody(d = {}) {
    const op = 'smolpbd_body_add';
    return this.add(op, 'body', (dv, s) => {
      const p = s + 64, t = s + 512;
      putF(dv, t, vec(d.position ?? [0, 0, 0], op));
      const density = Number(d.density ?? 1000);
      switch (d.shape) {
        case 'box': putF(dv, t + 16, vec(d.halfExtents, op)); this.pbd.call('smolpbd_body_desc_cuboid', t, t + 16, density, p); break;
        case 'sphere': this.pbd.call('smolpbd_body_desc_sphere', t, Number(d.radius), density, p); break;
        case 'capsule': this.pbd.call('smolpbd_body_desc_capsule', t, Number(d.radius), Number(d.halfHeight), density, p); break;
        case 'fixed': this.pbd.call('smolpbd_body_desc_fixed', t, p); break;
        case undefined: putF(dv, t + 16, vec(d.inertia, op)); this.pbd.call('smolpbd_body_desc_dynamic', t, Number(d.mass), t + 16, p); break;
        default: throw new SmolpbdError(Status.INVALID_ARGUMENT, op);
      }
      if (d.collision) { // a shape for a fixed or mass/inertia body
        const c = d.collision;
        dv.setUint32(p + 68, enumOf(BODY_SHAPES, c.shape, BAD_ENUM), true);
        if (c.radius !== undefined) dv.setFloat32(p + 72, Number(c.radius), true);
        if (c.halfHeight !== undefined) dv.setFloat32(p + 76, Number(c.halfHeight), true);
        if (c.halfExtents !== undefined) putF(dv, p + 80, vec(c.halfExtents, op));
      }
      if (d.orientation !== undefined) putF(dv, p + 12, quat(d.orientation, op));
      if (d.velocity !== undefined) putF(dv, p + 28, vec(d.velocity, op));
      if (d.angularVelocity !== undefined) putF(dv, p + 40, vec(d.angularVelocity, op));
      if (d.material !== undefined) writeMaterial(dv, p + 92, d.material);
      return [p];
    });
  }
  /** Removes a body and its joints; returns how many joints went with it. */
  removeBody(h) {
    const op = 'smolpbd_body_remove';
    const s = this.c(op, (dv, s) => { putHandle(dv, s, h, op); return [s, s + 64]; });
    return this.pbd.dv().getUint32(s + 64, true);
  }
  bodyPosition(h) { return this.get1('smolpbd_body_position', h, 'body', 3); }
  bodyOrientation(h) { return this.get1('smolpbd_body_orientation', h, 'body', 4); }
  bodyVelocity(h) { return this.get1('smolpbd_body_velocity', h, 'body', 3); }
  bodyAngularVelocity(h) { return this.get1('smolpbd_body_angular_velocity', h, 'body', 3); }
  bodyInvMass(h) { return this.get1('smolpbd_body_inv_mass', h, 'body', 1); }
  applyBodyForce(h, f) { this.set1('smolpbd_body_apply_force', h, f, 3); }
  applyBodyTorque(h, t) { this.set1('smolpbd_body_apply_torque', h, t, 3); }
  setBodyPose(h, position, orientation) {
    const op = 'smolpbd_body_set_pose';
    this.c(op, (dv, s) => { putHandle(dv, s, h, op); putF(dv, s + 16, vec(position, op)); putF(dv, s + 32, quat(orientation, op)); return [s, s + 16, s + 32]; });
  }
  setBodyVelocity(h, velocity, angularVelocity = [0, 0, 0]) {
    const op = 'smolpbd_body_set_velocity';
    this.c(op, (dv, s) => { putHandle(dv, s, h, op); putF(dv, s + 16, vec(velocity, op)); putF(dv, s + 32, vec(angularVelocity, op)); return [s, s + 16, s + 32]; });
  }
  /** An impulse `j` (N s) at world point `point` (default: the centre of mass). */
  applyBodyImpulse(h, j, point) {
    const op = 'smolpbd_body_apply_impulse';
    const at = point ?? this.bodyPosition(h);
    this.c(op, (dv, s) => { putHandle(dv, s, h, op); putF(dv, s + 16, vec(j, op)); putF(dv, s + 32, vec(at, op)); return [s, s + 16, s + 32]; });
  }
  wakeBody(h) {
    const op = 'smolpbd_body_wake';
    this.c(op, (dv, s) => { putHandle(dv, s, h, op); return [s]; });
  }
  isBodySleeping(h) {
    const op = 'smolpbd_body_is_sleeping';
    const s = this.c(op, (dv, s) => { putHandle(dv, s, h, op); return [s, s + 64]; });
    return this.pbd.dv().getUint8(s + 64) === 1;
  }

  // ---- joints --------------------------------------------------------------------------------
  /**
   * Adds a joint. `kind` ball | hinge | fixed | prismatic | distance; `body1`, `body2` (omit one
   * for the static world); `frame1`, `frame2` (`{anchor, rotation}` or `{anchor, axis}`);
   * `stiffness`, `linearDamping`, `angularDamping`; `limits: [lo, hi]`; `swing`; `motor`;
   * `rest`, `distanceKind`.
   */
  addJoint(d = {}) {
    const op = 'smolpbd_joint_add';
    return this.add(op, 'joint', (dv, s) => {
      const p = s + 64;
      this.pbd.call('smolpbd_joint_desc_default', enumOf(JOINTS, d.kind, BAD_ENUM), p);
      if (d.body1) { dv.setUint8(p + 4, 1); putHandle(dv, p + 8, d.body1, op); }
      if (d.body2) { dv.setUint8(p + 5, 1); putHandle(dv, p + 16, d.body2, op); }
      for (const [fr, o] of [[d.frame1, 24], [d.frame2, 52]]) {
        if (fr?.axis !== undefined) {
          putF(dv, s + 512, vec(fr.anchor ?? [0, 0, 0], op)); putF(dv, s + 528, vec(fr.axis, op));
          this.pbd.call('smolpbd_frame_with_axis', s + 512, s + 528, p + o);
        } else writeFrame(dv, p + o, fr, op);
      }
      for (const [k, o] of [['stiffness', 80], ['linearDamping', 84], ['angularDamping', 88], ['rest', 132]]) if (d[k] !== undefined) dv.setFloat32(p + o, Number(d[k]), true);
      if (d.swing !== undefined) { dv.setUint8(p + 92, 1); dv.setFloat32(p + 96, Number(d.swing), true); }
      if (d.limits !== undefined) { dv.setUint8(p + 100, 1); dv.setFloat32(p + 104, Number(d.limits[0]), true); dv.setFloat32(p + 108, Number(d.limits[1]), true); }
      writeMotor(dv, p + 112, d.motor);
      if (d.distanceKind !== undefined) dv.setUint32(p + 136, enumOf(DISTANCES, d.distanceKind, BAD_ENUM), true);
      return [p];
    });
  }
  /** Attaches particle `p` to body `b` at body-space `anchor` with stiffness `k`. */
  addParticleAttachment(p, b, anchor, k = 1) {
    const op = 'smolpbd_particle_attachment_add';
    return this.add(op, 'joint', (dv, s) => { putHandle(dv, s, p, op); putHandle(dv, s + 8, b, op); putF(dv, s + 16, vec(anchor, op)); return [s, s + 8, s + 16, Number(k)]; });
  }
  removeJoint(j) {
    const op = 'smolpbd_joint_remove';
    this.c(op, (dv, s) => { putHandle(dv, s, j, op); return [s]; });
  }
  hingeAngle(j) { return this.get1('smolpbd_hinge_angle', j, 'joint', 1); }
  sliderPosition(j) { return this.get1('smolpbd_slider_position', j, 'joint', 1); }
  setHingeMotor(j, m) { this.motor('smolpbd_hinge_set_motor', j, m); }
  setSliderMotor(j, m) { this.motor('smolpbd_slider_set_motor', j, m); }
  motor(op, j, m) {
    this.c(op, (dv, s) => { putHandle(dv, s, j, op); new Uint8Array(dv.buffer, s + 16, SZ.motor).fill(0); writeMotor(dv, s + 16, m ?? { kind: 'off' }); return [s, s + 16]; });
  }

  // ---- the world -----------------------------------------------------------------------------
  /** Steps `n` frames (default 1); returns the last step's statistics. */
  step(n = 1) {
    const op = 'smolpbd_world_step';
    const w = this.w(op);
    const s = this.pbd.scratch;
    for (let i = 0; i < n; i++) this.pbd.call(op, w, s);
    return readStats(this.pbd.dv(), s);
  }
  /** The state hash (covers everything that influences the future), as an unsigned 64-bit bigint. */
  stateHash() {
    const s = this.c('smolpbd_world_state_hash', (dv, s) => [s]);
    return this.pbd.dv().getBigUint64(s, true);
  }
  /** Frames stepped since the world was made (or reset). */
  get frame() {
    const s = this.c('smolpbd_world_frame', (dv, s) => [s]);
    return Number(this.pbd.dv().getBigUint64(s, true));
  }
  /** Live items. */
  counts() {
    const s = this.c('smolpbd_world_counts', (dv, s) => [s]);
    const dv = this.pbd.dv();
    return { particles: dv.getUint32(s, true), constraints: dv.getUint32(s + 4, true), colliders: dv.getUint32(s + 8, true),
      bodies: dv.getUint32(s + 12, true), joints: dv.getUint32(s + 16, true) };
  }
  /** The configuration. */
  get config() { return readConfig(this.pbd.dv(), this.c('smolpbd_world_config', (dv, s) => [s])); }
  /** Changes configuration fields (the others are kept). */
  setConfig(c) {
    const op = 'smolpbd_world_set_config';
    const cur = this.c('smolpbd_world_config', (dv, s) => [s]);
    this.c(op, (dv, s) => { writeConfig(dv, cur, c, op); return [cur]; });
  }
  /** A self-contained snapshot (a copy, independent of module memory). */
  snapshot() { return this.bytesOut('smolpbd_world_snapshot', this.info.snapshotMaxBytes); }
  /** Restores a snapshot of a world of the same class (checked: length, magic, CRC, every value). */
  restore(bytes) { this.bytesIn('smolpbd_world_restore', bytes); }
  /** The dynamic state only (for rollback), a copy. */
  saveState() { return this.bytesOut('smolpbd_world_save_state', this.info.saveStateMaxBytes); }
  /** Loads a save state of this world's topology. */
  loadState(bytes) { this.bytesIn('smolpbd_world_load_state', bytes); }
  bytesOut(op, cap) {
    const w = this.w(op);
    const buf = this.pbd.heap.alloc(cap, 8);
    try {
      this.pbd.call(op, w, buf, cap, this.pbd.scratch);
      const len = this.pbd.dv().getUint32(this.pbd.scratch, true);
      return this.pbd.u8(buf, len).slice();
    } finally { this.pbd.heap.release(buf, cap); }
  }
  bytesIn(op, bytes) {
    const w = this.w(op);
    if (!(bytes instanceof Uint8Array)) throw new SmolpbdError(Status.INVALID_ARGUMENT, op);
    const buf = this.pbd.heap.alloc(bytes.length, 8);
    try {
      this.pbd.u8(buf, bytes.length).set(bytes);
      this.pbd.call(op, w, buf, bytes.length);
    } finally { this.pbd.heap.release(buf, bytes.length); }
  }

  /**
   * Positions of `handles` (particles: `[x, y, z]` each; bodies: `[x, y, z, qx, qy, qz, qw]`
   * each) into one Float32Array that is a view of module memory: valid until the next read*
   * call on this world, `free()`, or anything that grows the memory (making a world or a
   * snapshot); copy it (`.slice()`) to keep it.
   */
  readParticlePositions(handles) {
    const n = handles.length, op = 'smolpbd_particle_position';
    const out = this.readArea(12 * n);
    const w = this.w(op), s = this.pbd.scratch, f = this.pbd.exports[op];
    for (let i = 0; i < n; i++) {
      putHandle(this.pbd.dv(), s, handles[i], op);
      const st = f(w, s, out + 12 * i);
      if (st !== 0) throw new SmolpbdError(st, op);
    }
    return this.pbd.f32(out, 3 * n);
  }
  /** See readParticlePositions: 7 floats per body, position then orientation. */
  readBodyPoses(handles) {
    const n = handles.length, op = 'smolpbd_body_position';
    const out = this.readArea(28 * n);
    const w = this.w(op), s = this.pbd.scratch, x = this.pbd.exports;
    for (let i = 0; i < n; i++) {
      putHandle(this.pbd.dv(), s, handles[i], op);
      let st = x.smolpbd_body_position(w, s, out + 28 * i);
      if (st === 0) st = x.smolpbd_body_orientation(w, s, out + 28 * i + 12);
      if (st !== 0) throw new SmolpbdError(st, op);
    }
    return this.pbd.f32(out, 7 * n);
  }
  readArea(bytes) {
    if (bytes > this.readCap) {
      if (this.readCap) this.pbd.heap.release(this.readBuf, this.readCap);
      this.readCap = Math.max(bytes, 2 * this.readCap, 256);
      this.readBuf = this.pbd.heap.alloc(this.readCap, 8);
    }
    return this.readBuf;
  }
}

/** A canonical scene in a scene slot, stepped in place (the demo's worlds). */
export class SceneRun {
  constructor(pbd, slot, info, scalar) {
    this.pbd = pbd; this.slot = slot; this.info = info; this.scalar = scalar; this.live = true;
    /** The golden hash of the canonical run (after `info.frames` frames), or null. */
    this.golden = info.golden[scalar];
  }
  x(op) {
    if (!this.live) throw new SmolpbdError(Status.EMPTY_SLOT, op); // the slot was reused
    return this.pbd.exports;
  }
  /** Steps `n` frames (the scene's own scripted inputs included). */
  step(n = 1) { this.x('step'); this.pbd.call('smolpbd_web_scene_step', this.slot, n); }
  get frame() { return this.x('frame').smolpbd_web_scene_frame(this.slot); }
  /** The state hash now, as a bigint. */
  get hash() {
    const x = this.x('hash');
    return (BigInt(x.smolpbd_web_scene_hash_hi(this.slot) >>> 0) << 32n) | BigInt(x.smolpbd_web_scene_hash_lo(this.slot) >>> 0);
  }
  /** Moves live particle number `i` to `p`, at rest. */
  drag(i, p) { this.x('drag'); const v = vec(p, 'drag'); this.pbd.call('smolpbd_web_scene_drag', this.slot, i >>> 0, v[0], v[1], v[2]); }
  /** Sets live body number `i`'s velocity to `v` and wakes it. */
  launch(i, v) { this.x('launch'); const u = vec(v, 'launch'); this.pbd.call('smolpbd_web_scene_launch', this.slot, i >>> 0, u[0], u[1], u[2]); }
  // Views of the drawing arrays: valid until the next step/drag/launch/create on this slot or a
  // memory growth.
  /** `[x, y, z, radius]` per live particle. */
  particles() { const x = this.x('particles'); return this.pbd.f32(x.smolpbd_web_particle_ptr(this.slot), 4 * x.smolpbd_web_particle_count(this.slot)); }
  /** `[x, y, z, qx, qy, qz, qw, invMass]` per live body. */
  bodies() { const x = this.x('bodies'); return this.pbd.f32(x.smolpbd_web_body_ptr(this.slot), 8 * x.smolpbd_web_body_count(this.slot)); }
  /** `[kind, a, b, c]` per live body: 0 none, 1 sphere (a = r), 2 box (half extents), 3 capsule (a = r, b = half height). */
  shapes() { const x = this.x('shapes'); return this.pbd.f32(x.smolpbd_web_body_shapes_ptr(this.slot), 4 * x.smolpbd_web_body_count(this.slot)); }
  /** 12 floats per static collider: `[kind, ...]` (0 plane n, d; 1 sphere c, r; 2 box c, q, e; 3 capsule a, b, r). */
  colliders() { const x = this.x('colliders'); return this.pbd.f32(x.smolpbd_web_collider_ptr(this.slot), 12 * x.smolpbd_web_collider_count(this.slot)); }
}
