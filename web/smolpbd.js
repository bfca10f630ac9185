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
  INVALID_ARGUMENT: 69, WRONG_SCALAR: 70, UNKNOWN: 127,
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

// Struct layouts of ffi/include/smolpbd.h on wasm32 (C layout: size_t and pointers are 4 bytes), for
// each scalar: a value is an f32 (4 bytes), a smolpbd_q16 (int32_t) or a smolpbd_q32 (int64_t, 8-byte
// aligned), in the same field order for every scalar. 's' is a scalar field.
const SPECS = {
  vec3: [['x', 's'], ['y', 's'], ['z', 's']],
  quat: [['x', 's'], ['y', 's'], ['z', 's'], ['w', 's']],
  handle: [['index', 'u32'], ['generation', 'u32']],
  particleDesc: [['position', 'vec3'], ['velocity', 'vec3'], ['inv_mass', 's'], ['radius', 's'], ['group', 'u8']],
  bodyShape: [['kind', 'u32'], ['radius', 's'], ['half_height', 's'], ['half_extents', 'vec3']],
  material: [['mask', 'u32'], ['static_friction', 's'], ['dynamic_friction', 's'], ['restitution', 's']],
  bodyDesc: [['position', 'vec3'], ['orientation', 'quat'], ['velocity', 'vec3'], ['angular_velocity', 'vec3'], ['inv_mass', 's'],
    ['inv_inertia', 'vec3'], ['shape', 'bodyShape'], ['material', 'material']],
  frame: [['anchor', 'vec3'], ['rotation', 'quat']],
  motor: [['kind', 'u32'], ['target', 's'], ['stiffness', 's'], ['speed', 's'], ['max_effort', 's']],
  jointDesc: [['kind', 'u32'], ['has_body1', 'u8'], ['has_body2', 'u8'], ['body1', 'handle'], ['body2', 'handle'], ['frame1', 'frame'],
    ['frame2', 'frame'], ['stiffness', 's'], ['linear_damping', 's'], ['angular_damping', 's'], ['has_swing', 'u8'], ['swing', 's'],
    ['has_limits', 'u8'], ['lo', 's'], ['hi', 's'], ['motor', 'motor'], ['rest', 's'], ['distance_kind', 'u32']],
  plane: [['normal', 'vec3'], ['offset', 's']],
  sphere: [['center', 'vec3'], ['radius', 's']],
  box: [['center', 'vec3'], ['rotation', 'quat'], ['half_extents', 'vec3']],
  capsule: [['a', 'vec3'], ['b', 'vec3'], ['radius', 's']],
  colliderDesc: [['shape', 'u32'], ['data', ['plane', 'sphere', 'box', 'capsule']], ['material', 'material']],
  config: [['gravity', 'vec3'], ['dt', 's'], ['substeps', 'u32'], ['iterations', 'u32'], ['damping', 's'], ['static_friction', 's'],
    ['dynamic_friction', 's'], ['restitution', 's'], ['particle_collisions', 'u8'], ['max_speed', 's'], ['bounds', 's'],
    ['contact_push_speed', 's'], ['sleep_frames', 'u32'], ['sleep_linear_speed', 's'], ['sleep_angular_speed', 's']],
};
/** `{size, align, <field>: offset}` of struct `name` with scalars of `ss` bytes (C rules). */
function layoutOf(name, ss, memo) {
  if (memo[name]) return memo[name];
  const L = { size: 0, align: 1 };
  let off = 0;
  const place = (size, align) => { off = Math.ceil(off / align) * align; const at = off; off += size; L.align = Math.max(L.align, align); return at; };
  for (const [field, type] of SPECS[name]) {
    if (type === 's') L[field] = place(ss, ss);
    else if (type === 'u32') L[field] = place(4, 4);
    else if (type === 'u8') L[field] = place(1, 1);
    else if (Array.isArray(type)) { // a union
      const ms = type.map((t) => layoutOf(t, ss, memo));
      L[field] = place(Math.max(...ms.map((m) => Math.ceil(m.size / m.align) * m.align)), Math.max(...ms.map((m) => m.align)));
    } else { const m = layoutOf(type, ss, memo); L[field] = place(Math.ceil(m.size / m.align) * m.align, m.align); L[`${field}$`] = m; }
  }
  L.size = Math.ceil(off / L.align) * L.align;
  return (memo[name] = L);
}

/**
 * One scalar's view of the C ABI: function names (`_q16` / `_q32` twins), class numbers, struct
 * layouts, and the conversion of JavaScript numbers to the ABI's values. f32: the ABI rounds and
 * checks (NaN is NON_FINITE there). Q16.16 / Q32.32: the ABI takes raw bits, so a non-finite
 * number is refused here (NON_FINITE, as the f32 calls do) and a finite one becomes the nearest
 * fixed-point value (the library's `smolpbd_qN_from_double`: ties to even, saturating).
 */
class Scalar {
  constructor(x, name) {
    this.name = name;
    this.suffix = name === 'f32' ? '' : `_${name}`;
    this.bytes = name === 'q32' ? 8 : 4;
    this.classBase = { f32: 0, q16: 16, q32: 32 }[name];
    this.x = x;
    this.available = name === 'f32' || typeof x[`smolpbd_${name}_from_double`] === 'function';
    const memo = {};
    this.L = {};
    for (const k of Object.keys(SPECS)) this.L[k] = layoutOf(k, this.bytes, memo);
  }
  fn(name) { return `${name}${this.suffix}`; }
  /** A JS number as the ABI's by-value argument. */
  arg(v, op) {
    const n = Number(v);
    if (this.name === 'f32') return n;
    if (!Number.isFinite(n)) throw new SmolpbdError(Status.NON_FINITE, op);
    return this.x[`smolpbd_${this.name}_from_double`](n);
  }
  put(dv, p, v, op) {
    const a = this.arg(v, op);
    if (this.name === 'f32') dv.setFloat32(p, a, true);
    else if (this.name === 'q16') dv.setInt32(p, a, true);
    else dv.setBigInt64(p, a, true);
  }
  get(dv, p) {
    if (this.name === 'f32') return dv.getFloat32(p, true);
    if (this.name === 'q16') return this.x.smolpbd_q16_to_double(dv.getInt32(p, true));
    return this.x.smolpbd_q32_to_double(dv.getBigInt64(p, true));
  }
  putN(dv, p, xs, op) { xs.forEach((v, i) => this.put(dv, p + this.bytes * i, v, op)); }
  getN(dv, p, n) { return Array.from({ length: n }, (_, i) => this.get(dv, p + this.bytes * i)); }
}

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
    /** The scalars of the C ABI in this module, and their layouts. */
    this.scalars = {};
    for (const k of Object.keys(SCALARS)) this.scalars[k] = new Scalar(x, k);
    /** Scalars worlds can be built in with this module (`f32` always). */
    this.worldScalars = Object.keys(SCALARS).filter((k) => this.scalars[k].available);
    this.infos = {};
    for (const k of this.worldScalars) {
      this.infos[k] = {};
      for (const [name, id] of Object.entries(CLASSES)) {
        const p = this.scratch;
        if (x.smolpbd_class_get_info(id + this.scalars[k].classBase, p) !== 0) continue;
        const v = this.dv();
        const u = (o) => v.getUint32(p + o, true);
        this.infos[k][name] = Object.freeze({ worldBytes: u(0), worldAlign: u(4), snapshotMaxBytes: u(8), saveStateMaxBytes: u(12),
          particles: u(16), constraints: u(20), contacts: u(24), colliders: u(28), bodies: u(32), joints: u(36), bodyContacts: u(40) });
      }
      Object.freeze(this.infos[k]);
    }
    /** The f32 capacity classes built in, with their facts (`classInfo` for the other scalars). */
    this.classes = this.infos.f32;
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

  /** Facts of capacity class `cls` in `scalar` (undefined: not built in). */
  classInfo(cls, scalar = 'f32') { return this.infos[scalar]?.[cls]; }

  /** `v / |v|` rounded exactly as the Rust API's `Vec3::normalize` in `scalar`
   *  (`smolpbd_vec3_normalize`), for set-up arithmetic that must match a Rust-built world bit for bit. */
  normalize(v, scalar = 'f32') {
    const S = this.scalar(scalar, 'normalize'), s = this.scratch;
    S.putN(this.dv(), s + 64, vec(v, 'normalize'), 'normalize');
    this.exports[S.fn('smolpbd_vec3_normalize')](s, s + 64);
    return S.getN(this.dv(), s, 3);
  }

  /**
   * Set-up arithmetic rounded as the world's scalar rounds it (JavaScript numbers are f64): f32
   * `Math.fround` after each operation; Q16.16 / Q32.32 the library's saturating operations.
   * Values are JavaScript numbers (exact for every Q16.16 value and for Q32.32 below 2^21).
   */
  arith(scalar = 'f32') {
    const S = this.scalar(scalar, 'arith');
    if (S.name === 'f32') {
      const f = Math.fround;
      return { from: (a) => f(a), ratio: (n, d) => f(f(n) / f(d)), add: (a, b) => f(f(a) + f(b)), sub: (a, b) => f(f(a) - f(b)),
        mul: (a, b) => f(f(a) * f(b)), div: (a, b) => f(f(a) / f(b)) };
    }
    const x = this.exports, q = S.name, to = (r) => x[`smolpbd_${q}_to_double`](r), raw = (a) => S.arg(a, 'arith');
    const op2 = (name) => (a, b) => to(x[`smolpbd_${q}_${name}`](raw(a), raw(b)));
    return { from: (a) => to(raw(a)), ratio: (n, d) => to(x[`smolpbd_${q}_from_ratio`](n, d)), add: op2('add'), sub: op2('sub'), mul: op2('mul'), div: op2('div') };
  }

  scalar(name, op) {
    const S = this.scalars[name];
    if (!S) throw new SmolpbdError(Status.UNKNOWN_SCALAR, op);
    if (!S.available) throw new SmolpbdError(Status.SCALAR_UNAVAILABLE, op);
    return S;
  }

  /** The default world configuration (`smolpbd_config_default`) of `scalar`. */
  defaultConfig(scalar = 'f32') {
    const S = this.scalar(scalar, 'defaultConfig');
    this.call(S.fn('smolpbd_config_default'), this.scratch);
    return readConfig(S, this.dv(), this.scratch);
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
const isU32 = (x) => Number.isInteger(x) && x >= 0 && x <= 0xffffffff;
function putHandle(dv, p, h, op) {
  // A handle is two u32; anything else would convert to some other slot, so it is refused here.
  if (!h || !isU32(h.index) || !isU32(h.generation)) throw new SmolpbdError(Status.INVALID_HANDLE, op);
  dv.setUint32(p, h.index, true);
  dv.setUint32(p + 4, h.generation, true);
}
const handleAt = (dv, p, kind) => Object.freeze({ kind, index: dv.getUint32(p, true), generation: dv.getUint32(p + 4, true) });
const flag = (b) => (b === undefined || b === false || b === 0 ? 0 : b === true || b === 1 ? 1 : 2 /* rejected */);
const CONFIG_SCALARS = [['dt', 'dt'], ['damping', 'damping'], ['staticFriction', 'static_friction'], ['dynamicFriction', 'dynamic_friction'],
  ['restitution', 'restitution'], ['maxSpeed', 'max_speed'], ['bounds', 'bounds'], ['contactPushSpeed', 'contact_push_speed'],
  ['sleepLinearSpeed', 'sleep_linear_speed'], ['sleepAngularSpeed', 'sleep_angular_speed']];
const CONFIG_U32 = [['substeps', 'substeps'], ['iterations', 'iterations'], ['sleepFrames', 'sleep_frames']];

function readConfig(S, dv, p) {
  const L = S.L.config;
  const c = { gravity: S.getN(dv, p + L.gravity, 3) };
  for (const [k, f] of CONFIG_SCALARS) c[k] = S.get(dv, p + L[f]);
  for (const [k, f] of CONFIG_U32) c[k] = dv.getUint32(p + L[f], true);
  c.particleCollisions = dv.getUint8(p + L.particle_collisions) === 1;
  return c;
}
function writeConfig(S, dv, p, c, op) {
  const L = S.L.config;
  if (c.gravity !== undefined) S.putN(dv, p + L.gravity, vec(c.gravity, op), op);
  for (const [k, f] of CONFIG_SCALARS) if (c[k] !== undefined) S.put(dv, p + L[f], c[k], op);
  // out of range for every u32 field: INVALID_CONFIG from the ABI
  for (const [k, f] of CONFIG_U32) if (c[k] !== undefined) dv.setUint32(p + L[f], isU32(c[k]) ? c[k] : 0xffffffff, true);
  if (c.particleCollisions !== undefined) dv.setUint8(p + L.particle_collisions, flag(c.particleCollisions));
}
function writeMaterial(S, dv, p, m, op) {
  const L = S.L.material;
  let mask = 0;
  if (m?.staticFriction !== undefined) { mask |= 1; S.put(dv, p + L.static_friction, m.staticFriction, op); }
  if (m?.dynamicFriction !== undefined) { mask |= 2; S.put(dv, p + L.dynamic_friction, m.dynamicFriction, op); }
  if (m?.restitution !== undefined) { mask |= 4; S.put(dv, p + L.restitution, m.restitution, op); }
  dv.setUint32(p + L.mask, mask, true);
}
function writeMotor(S, dv, p, m, op) {
  if (!m) return;
  const L = S.L.motor;
  dv.setUint32(p + L.kind, enumOf(MOTORS, m.kind, 0), true);
  for (const [k, f] of [['target', 'target'], ['stiffness', 'stiffness'], ['speed', 'speed'], ['maxEffort', 'max_effort']]) if (m[k] !== undefined) S.put(dv, p + L[f], m[k], op);
}
const readStats = (dv, p) => ({ contactsFound: dv.getUint32(p, true), contactsDropped: dv.getUint32(p + 4, true),
  degenerateSkipped: dv.getUint32(p + 8, true), speedClamped: dv.getUint32(p + 12, true), boundsClamped: dv.getUint32(p + 16, true) });

// Scratch layout of a call: s + 0.. handles (up to 4 × 8 B), s + 64.. the main struct (< 448 B), s + 512..
// vectors passed by reference (3 × 64 B), s + 1024 outputs.
const H = 0, ST = 64, V = 512, OUT = 1024;

/**
 * A world in this instance's memory (`smolpbd_world_init`). Every method throws SmolpbdError on
 * a bad argument, and the world is then unchanged.
 */
export class World {
  constructor(pbd, { class: cls = 'mixed', scalar = 'f32', config } = {}) {
    this.pbd = pbd;
    const S = pbd.scalars[scalar];
    const op = S ? S.fn('smolpbd_world_init') : 'smolpbd_world_init';
    if (!S || !S.available) throw new SmolpbdError(Status.SCALAR_UNAVAILABLE, op);
    const info = pbd.classInfo(cls, scalar);
    if (!info) throw new SmolpbdError(Status.UNKNOWN_CLASS, op);
    this.S = S;
    const s = pbd.scratch;
    pbd.call(S.fn('smolpbd_config_default'), s + ST);
    if (config) writeConfig(S, pbd.dv(), s + ST, config, op);
    const mem = pbd.heap.alloc(info.worldBytes, info.worldAlign);
    try {
      pbd.call(op, mem, info.worldBytes, CLASSES[cls] + S.classBase, s + ST, s + OUT);
    } catch (e) {
      pbd.heap.release(mem, info.worldBytes);
      throw e;
    }
    /** The world's address in module memory (the C ABI's `smolpbd_world *`). */
    this.ptr = pbd.dv().getUint32(s + OUT, true);
    this.mem = mem;
    this.className = cls;
    this.scalar = scalar;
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
  // c(op, fill(dv, scratch) -> args): writes arguments into the scratch area, calls op (this
  // scalar's twin when `scalar` is set) on the world, returns the scratch address.
  c(name, fill, scalar = true) {
    const op = scalar ? this.S.fn(name) : name;
    const w = this.w(op);
    const s = this.pbd.scratch;
    const args = fill(this.pbd.dv(), s, op);
    this.pbd.call(op, w, ...args);
    return s;
  }
  vecAt(dv, p, v, op) { this.S.putN(dv, p, vec(v, op), op); return p; }
  quatAt(dv, p, q, op) { this.S.putN(dv, p, quat(q, op), op); return p; }
  get1(name, h, n) { // a getter taking one handle, writing n values at OUT
    const s = this.c(name, (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, s + OUT]; });
    const dv = this.pbd.dv();
    return n === 1 ? this.S.get(dv, s + OUT) : this.S.getN(dv, s + OUT, n);
  }
  set1(name, h, v, n) { // a setter taking one handle and one vector (n = 3) or quaternion (4)
    this.c(name, (dv, s, op) => { putHandle(dv, s + H, h, op); n === 4 ? this.quatAt(dv, s + V, v, op) : this.vecAt(dv, s + V, v, op); return [s + H, s + V]; });
  }
  add(name, kind, fill, scalar = true) { // an insertion whose last argument is the output handle
    const s = this.c(name, (dv, s, op) => [...fill(dv, s, op), s + OUT], scalar);
    return handleAt(this.pbd.dv(), s + OUT, kind);
  }

  // ---- particles -----------------------------------------------------------------------------
  /** Adds a particle; `mass` (kg) or `invMass` (1/kg, 0 = fixed), `radius` (m), `group`. */
  addParticle(d = {}) {
    const { S, pbd } = this, L = S.L.particleDesc;
    return this.add('smolpbd_particle_add', 'particle', (dv, s, op) => {
      const p = s + ST;
      pbd.call(S.fn('smolpbd_particle_desc_default'), this.vecAt(dv, s + V, d.position ?? [0, 0, 0], op), p);
      if (d.velocity !== undefined) this.vecAt(dv, p + L.velocity, d.velocity, op);
      if (d.invMass !== undefined) S.put(dv, p + L.inv_mass, d.invMass, op);
      else if (d.mass !== undefined) this.putInvMass(dv, p + L.inv_mass, d.mass, op);
      if (d.fixed) S.put(dv, p + L.inv_mass, 0, op);
      if (d.radius !== undefined) S.put(dv, p + L.radius, d.radius, op);
      if (d.group !== undefined) dv.setUint8(p + L.group, Number.isInteger(d.group) && d.group >= 0 && d.group < 256 ? d.group : 255);
      return [p];
    });
  }
  // `with_mass(m)` stores the reciprocal, rounded in the world's scalar.
  putInvMass(dv, p, m, op) {
    const { S } = this;
    const n = Number(m);
    if (S.name === 'f32') { dv.setFloat32(p, Math.fround(1 / Math.fround(n)), true); return; }
    const raw = S.arg(n, op);
    const inv = raw === 0 || raw === 0n ? raw : S.x[`smolpbd_${S.name}_div`](S.x[`smolpbd_${S.name}_from_int`](1), raw);
    if (S.name === 'q16') dv.setInt32(p, inv, true); else dv.setBigInt64(p, inv, true);
  }
  /** Removes a particle and the constraints on it; returns how many constraints went with it. */
  removeParticle(h) {
    const s = this.c('smolpbd_particle_remove', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, s + OUT]; }, false);
    return this.pbd.dv().getUint32(s + OUT, true);
  }
  particlePosition(h) { return this.get1('smolpbd_particle_position', h, 3); }
  particleVelocity(h) { return this.get1('smolpbd_particle_velocity', h, 3); }
  particleInvMass(h) { return this.get1('smolpbd_particle_inv_mass', h, 1); }
  particleRadius(h) { return this.get1('smolpbd_particle_radius', h, 1); }
  setParticlePosition(h, x) { this.set1('smolpbd_particle_set_position', h, x, 3); }
  setParticleVelocity(h, v) { this.set1('smolpbd_particle_set_velocity', h, v, 3); }
  applyParticleForce(h, f) { this.set1('smolpbd_particle_apply_force', h, f, 3); }
  applyParticleImpulse(h, j) { this.set1('smolpbd_particle_apply_impulse', h, j, 3); }
  setParticleKinematicTarget(h, x) { this.set1('smolpbd_particle_set_kinematic_target', h, x, 3); }
  setParticleInvMass(h, w) {
    this.c('smolpbd_particle_set_inv_mass', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, this.S.arg(w, op)]; });
  }

  // ---- particle constraints ------------------------------------------------------------------
  /** A distance constraint; `rest` defaults to the current distance; `kind` equal | max | min. */
  addDistance(a, b, { rest, kind, stiffness = 1 } = {}) {
    const k = enumOf(DISTANCES, kind, 0);
    return this.add(rest === undefined ? 'smolpbd_distance_add' : 'smolpbd_distance_add_with_rest', 'constraint', (dv, s, op) => {
      putHandle(dv, s, a, op); putHandle(dv, s + 8, b, op);
      const kk = this.S.arg(stiffness, op);
      return rest === undefined ? [s, s + 8, k, kk] : [s, s + 8, this.S.arg(rest, op), k, kk];
    });
  }
  /** Pins a particle to a world point with stiffness `stiffness`. */
  addAttachment(p, target, stiffness = 1) {
    return this.add('smolpbd_attachment_add', 'constraint', (dv, s, op) => {
      putHandle(dv, s, p, op); return [s, this.vecAt(dv, s + V, target, op), this.S.arg(stiffness, op)];
    });
  }
  setAttachmentTarget(c, target) { this.set1('smolpbd_attachment_set_target', c, target, 3); }
  /** Isometric bending over the edge `e0–e1` between the triangles' opposite vertices `o0`, `o1`. */
  addBending(e0, e1, o0, o1, stiffness = 1) { return this.add4('smolpbd_bending_add', [e0, e1, o0, o1], stiffness); }
  /** Keeps the volume of tetrahedron `a b c d`. */
  addVolume(a, b, c, d, stiffness = 1) { return this.add4('smolpbd_volume_add', [a, b, c, d], stiffness); }
  add4(name, hs, k) {
    return this.add(name, 'constraint', (dv, s, op) => { hs.forEach((h, i) => putHandle(dv, s + 8 * i, h, op)); return [s, s + 8, s + 16, s + 24, this.S.arg(k, op)]; });
  }
  removeConstraint(c) { this.c('smolpbd_constraint_remove', (dv, s, op) => { putHandle(dv, s, c, op); return [s]; }, false); }

  // ---- static colliders ----------------------------------------------------------------------
  /** A static collider: `{shape: 'plane', normal, offset}`, `{shape: 'sphere', center, radius}`,
   *  `{shape: 'box', center, rotation, halfExtents}`, `{shape: 'capsule', a, b, radius}`; `material`. */
  addCollider(d) {
    const { S } = this, L = S.L.colliderDesc;
    return this.add('smolpbd_collider_add', 'collider', (dv, s, op) => {
      const p = s + ST;
      new Uint8Array(dv.buffer, p, L.size).fill(0);
      const kind = enumOf(SHAPES, d?.shape, BAD_ENUM);
      dv.setUint32(p + L.shape, kind, true);
      const q = p + L.data;
      if (kind === 0) { const U = S.L.plane; this.vecAt(dv, q + U.normal, d.normal, op); S.put(dv, q + U.offset, d.offset ?? 0, op); }
      if (kind === 1) { const U = S.L.sphere; this.vecAt(dv, q + U.center, d.center, op); S.put(dv, q + U.radius, d.radius, op); }
      if (kind === 2) { const U = S.L.box; this.vecAt(dv, q + U.center, d.center, op); this.quatAt(dv, q + U.rotation, d.rotation, op); this.vecAt(dv, q + U.half_extents, d.halfExtents, op); }
      if (kind === 3) { const U = S.L.capsule; this.vecAt(dv, q + U.a, d.a, op); this.vecAt(dv, q + U.b, d.b, op); S.put(dv, q + U.radius, d.radius, op); }
      writeMaterial(S, dv, p + L.material, d?.material, op);
      return [p];
    });
  }
  removeCollider(c) { this.c('smolpbd_collider_remove', (dv, s, op) => { putHandle(dv, s, c, op); return [s]; }, false); }

  // ---- rigid bodies --------------------------------------------------------------------------
  /**
   * Adds a rigid body. `shape`: `'box'` (`halfExtents`), `'sphere'` (`radius`), `'capsule'`
   * (`radius`, `halfHeight`) with `density` (kg/m³, default 1000) computing the mass properties as
   * the Rust API does; `'fixed'` (static, no shape unless `collision` is given); or `mass` and
   * `inertia` with an optional `collision` shape. Optional `orientation`, `velocity`,
   * `angularVelocity`, `material`.
   */
  addBody(d = {}) {
    const { S, pbd } = this, L = S.L.bodyDesc;
    return this.add('smolpbd_body_add', 'body', (dv, s, op) => {
      const p = s + ST, t = s + V, u = s + V + 64;
      this.vecAt(dv, t, d.position ?? [0, 0, 0], op);
      const density = () => S.arg(d.density ?? 1000, op);
      switch (d.shape) {
        case 'box': pbd.call(S.fn('smolpbd_body_desc_cuboid'), t, this.vecAt(dv, u, d.halfExtents, op), density(), p); break;
        case 'sphere': pbd.call(S.fn('smolpbd_body_desc_sphere'), t, S.arg(d.radius, op), density(), p); break;
        case 'capsule': pbd.call(S.fn('smolpbd_body_desc_capsule'), t, S.arg(d.radius, op), S.arg(d.halfHeight, op), density(), p); break;
        case 'fixed': pbd.call(S.fn('smolpbd_body_desc_fixed'), t, p); break;
        case undefined: pbd.call(S.fn('smolpbd_body_desc_dynamic'), t, S.arg(d.mass, op), this.vecAt(dv, u, d.inertia, op), p); break;
        default: throw new SmolpbdError(Status.INVALID_ARGUMENT, op);
      }
      if (d.collision) { // a shape for a fixed or mass/inertia body
        const c = d.collision, q = p + L.shape, B = S.L.bodyShape;
        dv.setUint32(q + B.kind, enumOf(BODY_SHAPES, c.shape, BAD_ENUM), true);
        if (c.radius !== undefined) S.put(dv, q + B.radius, c.radius, op);
        if (c.halfHeight !== undefined) S.put(dv, q + B.half_height, c.halfHeight, op);
        if (c.halfExtents !== undefined) this.vecAt(dv, q + B.half_extents, c.halfExtents, op);
      }
      if (d.orientation !== undefined) this.quatAt(dv, p + L.orientation, d.orientation, op);
      if (d.velocity !== undefined) this.vecAt(dv, p + L.velocity, d.velocity, op);
      if (d.angularVelocity !== undefined) this.vecAt(dv, p + L.angular_velocity, d.angularVelocity, op);
      if (d.material !== undefined) writeMaterial(S, dv, p + L.material, d.material, op);
      return [p];
    });
  }
  /** Removes a body and its joints; returns how many joints went with it. */
  removeBody(h) {
    const s = this.c('smolpbd_body_remove', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, s + OUT]; }, false);
    return this.pbd.dv().getUint32(s + OUT, true);
  }
  bodyPosition(h) { return this.get1('smolpbd_body_position', h, 3); }
  bodyOrientation(h) { return this.get1('smolpbd_body_orientation', h, 4); }
  bodyVelocity(h) { return this.get1('smolpbd_body_velocity', h, 3); }
  bodyAngularVelocity(h) { return this.get1('smolpbd_body_angular_velocity', h, 3); }
  bodyInvMass(h) { return this.get1('smolpbd_body_inv_mass', h, 1); }
  applyBodyForce(h, f) { this.set1('smolpbd_body_apply_force', h, f, 3); }
  applyBodyTorque(h, t) { this.set1('smolpbd_body_apply_torque', h, t, 3); }
  setBodyPose(h, position, orientation) {
    this.c('smolpbd_body_set_pose', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, this.vecAt(dv, s + V, position, op), this.quatAt(dv, s + V + 64, orientation, op)]; });
  }
  setBodyVelocity(h, velocity, angularVelocity = [0, 0, 0]) {
    this.c('smolpbd_body_set_velocity', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, this.vecAt(dv, s + V, velocity, op), this.vecAt(dv, s + V + 64, angularVelocity, op)]; });
  }
  /** An impulse `j` (N s) at world point `point` (default: the centre of mass). */
  applyBodyImpulse(h, j, point) {
    const at = point ?? this.bodyPosition(h);
    this.c('smolpbd_body_apply_impulse', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, this.vecAt(dv, s + V, j, op), this.vecAt(dv, s + V + 64, at, op)]; });
  }
  wakeBody(h) { this.c('smolpbd_body_wake', (dv, s, op) => { putHandle(dv, s, h, op); return [s]; }, false); }
  isBodySleeping(h) {
    const s = this.c('smolpbd_body_is_sleeping', (dv, s, op) => { putHandle(dv, s + H, h, op); return [s + H, s + OUT]; }, false);
    return this.pbd.dv().getUint8(s + OUT) === 1;
  }

  // ---- joints --------------------------------------------------------------------------------
  /**
   * Adds a joint. `kind` ball | hinge | fixed | prismatic | distance; `body1`, `body2` (omit one
   * for the static world); `frame1`, `frame2` (`{anchor, rotation}` or `{anchor, axis}`);
   * `stiffness`, `linearDamping`, `angularDamping`; `limits: [lo, hi]`; `swing`; `motor`;
   * `rest`, `distanceKind`.
   */
  addJoint(d = {}) {
    const { S, pbd } = this, L = S.L.jointDesc, F = S.L.frame;
    return this.add('smolpbd_joint_add', 'joint', (dv, s, op) => {
      const p = s + ST;
      pbd.call(S.fn('smolpbd_joint_desc_default'), enumOf(JOINTS, d.kind, BAD_ENUM), p);
      if (d.body1) { dv.setUint8(p + L.has_body1, 1); putHandle(dv, p + L.body1, d.body1, op); }
      if (d.body2) { dv.setUint8(p + L.has_body2, 1); putHandle(dv, p + L.body2, d.body2, op); }
      for (const [fr, o] of [[d.frame1, L.frame1], [d.frame2, L.frame2]]) {
        if (!fr) continue;
        if (fr.axis !== undefined) {
          pbd.call(S.fn('smolpbd_frame_with_axis'), this.vecAt(dv, s + V, fr.anchor ?? [0, 0, 0], op), this.vecAt(dv, s + V + 64, fr.axis, op), p + o);
        } else {
          if (fr.anchor !== undefined) this.vecAt(dv, p + o + F.anchor, fr.anchor, op);
          if (fr.rotation !== undefined) this.quatAt(dv, p + o + F.rotation, fr.rotation, op);
        }
      }
      for (const [k, f] of [['stiffness', 'stiffness'], ['linearDamping', 'linear_damping'], ['angularDamping', 'angular_damping'], ['rest', 'rest']]) {
        if (d[k] !== undefined) S.put(dv, p + L[f], d[k], op);
      }
      if (d.swing !== undefined) { dv.setUint8(p + L.has_swing, 1); S.put(dv, p + L.swing, d.swing, op); }
      if (d.limits !== undefined) { dv.setUint8(p + L.has_limits, 1); S.put(dv, p + L.lo, d.limits[0], op); S.put(dv, p + L.hi, d.limits[1], op); }
      writeMotor(S, dv, p + L.motor, d.motor, op);
      if (d.distanceKind !== undefined) dv.setUint32(p + L.distance_kind, enumOf(DISTANCES, d.distanceKind, BAD_ENUM), true);
      return [p];
    });
  }
  /** Attaches particle `p` to body `b` at body-space `anchor` with stiffness `k`. */
  addParticleAttachment(p, b, anchor, k = 1) {
    return this.add('smolpbd_particle_attachment_add', 'joint', (dv, s, op) => {
      putHandle(dv, s, p, op); putHandle(dv, s + 8, b, op); return [s, s + 8, this.vecAt(dv, s + V, anchor, op), this.S.arg(k, op)];
    });
  }
  removeJoint(j) { this.c('smolpbd_joint_remove', (dv, s, op) => { putHandle(dv, s, j, op); return [s]; }, false); }
  hingeAngle(j) { return this.get1('smolpbd_hinge_angle', j, 1); }
  sliderPosition(j) { return this.get1('smolpbd_slider_position', j, 1); }
  setHingeMotor(j, m) { this.motor('smolpbd_hinge_set_motor', j, m); }
  setSliderMotor(j, m) { this.motor('smolpbd_slider_set_motor', j, m); }
  motor(name, j, m) {
    this.c(name, (dv, s, op) => {
      putHandle(dv, s + H, j, op);
      new Uint8Array(dv.buffer, s + ST, this.S.L.motor.size).fill(0);
      writeMotor(this.S, dv, s + ST, m ?? { kind: 'off' }, op);
      return [s + H, s + ST];
    });
  }

  // ---- the world -----------------------------------------------------------------------------
  /** Steps `n` frames (default 1); returns the last step's statistics. */
  step(n = 1) {
    const op = 'smolpbd_world_step';
    const w = this.w(op);
    const s = this.pbd.scratch + OUT;
    for (let i = 0; i < n; i++) this.pbd.call(op, w, s);
    return readStats(this.pbd.dv(), s);
  }
  /** The state hash (covers everything that influences the future), as an unsigned 64-bit bigint. */
  stateHash() {
    const s = this.c('smolpbd_world_state_hash', (dv, s) => [s + OUT], false);
    return this.pbd.dv().getBigUint64(s + OUT, true);
  }
  /** Frames stepped since the world was made (or reset). */
  get frame() {
    const s = this.c('smolpbd_world_frame', (dv, s) => [s + OUT], false);
    return Number(this.pbd.dv().getBigUint64(s + OUT, true));
  }
  /** Live items. */
  counts() {
    const s = this.c('smolpbd_world_counts', (dv, s) => [s + OUT], false) + OUT;
    const dv = this.pbd.dv();
    return { particles: dv.getUint32(s, true), constraints: dv.getUint32(s + 4, true), colliders: dv.getUint32(s + 8, true),
      bodies: dv.getUint32(s + 12, true), joints: dv.getUint32(s + 16, true) };
  }
  /** The configuration. */
  get config() { return readConfig(this.S, this.pbd.dv(), this.c('smolpbd_world_config', (dv, s) => [s + ST]) + ST); }
  /** Changes configuration fields (the others are kept). */
  setConfig(c) {
    this.c('smolpbd_world_config', (dv, s) => [s + ST]);
    this.c('smolpbd_world_set_config', (dv, s, op) => { writeConfig(this.S, dv, s + ST, c, op); return [s + ST]; });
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
      this.pbd.call(op, w, buf, cap, this.pbd.scratch + OUT);
      const len = this.pbd.dv().getUint32(this.pbd.scratch + OUT, true);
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
   * snapshot); copy it (`.slice()`) to keep it. In a Q16.16 / Q32.32 world the values are
   * converted to f32 (for drawing); read one item with particlePosition for its exact value.
   */
  readParticlePositions(handles) { return this.readInto(handles, 'smolpbd_particle_position', null, 3); }
  /** See readParticlePositions: 7 floats per body, position then orientation. */
  readBodyPoses(handles) { return this.readInto(handles, 'smolpbd_body_position', 'smolpbd_body_orientation', 7); }
  readInto(handles, posFn, rotFn, per) {
    const { S } = this, n = handles.length, op = S.fn(posFn), x = this.pbd.exports;
    const w = this.w(op), s = this.pbd.scratch;
    const fp = x[op], fq = rotFn && x[S.fn(rotFn)];
    if (S.name === 'f32') { // the module writes straight into the view
      const out = this.readArea(4 * per * n);
      for (let i = 0; i < n; i++) {
        putHandle(this.pbd.dv(), s + H, handles[i], op);
        let st = fp(w, s + H, out + 4 * per * i);
        if (st === 0 && fq) st = fq(w, s + H, out + 4 * per * i + 12);
        if (st !== 0) throw new SmolpbdError(st, op);
      }
      return this.pbd.f32(out, per * n);
    }
    const out = this.readArea(4 * per * n);
    for (let i = 0; i < n; i++) {
      const dv = this.pbd.dv();
      putHandle(dv, s + H, handles[i], op);
      let st = fp(w, s + H, s + OUT);
      if (st === 0 && fq) st = fq(w, s + H, s + OUT + 3 * S.bytes);
      if (st !== 0) throw new SmolpbdError(st, op);
      const vals = S.getN(dv, s + OUT, per);
      for (let k = 0; k < per; k++) dv.setFloat32(out + 4 * (per * i + k), vals[k], true);
    }
    return this.pbd.f32(out, per * n);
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
