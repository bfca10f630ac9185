// Types of smolpbd.js: deterministic Position-Based Dynamics in WebAssembly.
//
// Units: metres, kilograms, seconds, radians. Vectors are `[x, y, z]` (or `{x, y, z}`), quaternions
// `[x, y, z, w]` (body → world). Values are f32 inside the simulation: a JS number is rounded to
// the nearest f32 when it enters (that rounding is the same in every engine).

/** A 3-vector: `[x, y, z]`, a typed array of at least 3, or `{x, y, z}`. */
export type Vec3 = readonly [number, number, number] | ArrayLike<number> | { x: number; y: number; z: number };
/** A quaternion `[x, y, z, w]` or `{x, y, z, w}`. */
export type Quat = readonly [number, number, number, number] | ArrayLike<number> | { x: number; y: number; z: number; w: number };

/** Names of the status codes (the C ABI's `smolpbd_status`, and the scene exports' negative codes). */
export type StatusName =
  | 'OK' | 'NON_FINITE' | 'INVALID_MASS' | 'INVALID_SIZE' | 'INVALID_STIFFNESS' | 'STALE_HANDLE' | 'INVALID_HANDLE'
  | 'CAPACITY_FULL' | 'DEGENERATE_REST_SHAPE' | 'DUPLICATE_PARTICLE' | 'INVALID_CONFIG' | 'WRONG_KIND'
  | 'TRUNCATED' | 'TRAILING_BYTES' | 'BAD_MAGIC' | 'UNSUPPORTED_VERSION' | 'LAYOUT_MISMATCH' | 'CHECKSUM_MISMATCH'
  | 'INVALID_TAG' | 'CAPACITY_EXCEEDED' | 'INDEX_OUT_OF_RANGE' | 'DEAD_PARTICLE' | 'DEAD_BODY' | 'DEAD_SLOT_NOT_EMPTY'
  | 'TOPOLOGY_CHANGED' | 'NULL_POINTER' | 'BUFFER_TOO_SMALL' | 'MISALIGNED' | 'NOT_A_WORLD' | 'UNKNOWN_CLASS'
  | 'INVALID_ARGUMENT' | 'WRONG_SCALAR' | 'UNKNOWN' | 'UNKNOWN_SCENE' | 'UNKNOWN_SCALAR' | 'SCALAR_UNAVAILABLE' | 'INVALID_SLOT'
  | 'NO_SUCH_ITEM' | 'EMPTY_SLOT' | 'PANIC';

/** Code of each status name: 1–11 `smolpbd::Error`, 32–44 `smolpbd::RestoreError`, 64–69 the C
 *  boundary (ffi/README.md "Status codes"), negative: this package's scene and wrapper checks. */
export declare const Status: Readonly<Record<StatusName, number>>;

/**
 * What every failed call throws. The call changed nothing (the world is as before), except a
 * `PANIC`, which would be a bug in smolpbd (no input causes one) and leaves the instance unusable.
 */
export declare class SmolpbdError extends Error {
  readonly name: 'SmolpbdError';
  /** The numeric status code. */
  readonly code: number;
  /** Its name, e.g. `'NON_FINITE'`. */
  readonly status: StatusName;
  /** The C ABI function (or wrapper operation) that refused. */
  readonly op: string;
}

/** Capacity classes of the C ABI (ffi/README.md "Capacity classes"); a build may leave some out. */
export type ClassName = 'small' | 'medium' | 'rigid' | 'mixed';
/** `f32`, `q16` (Q16.16 on int32) and `q32` (Q32.32 on int64): worlds and scenes (the full module; the demo module is f32). */
export type ScalarName = 'f32' | 'q16' | 'q32';
export declare const CLASSES: Readonly<Record<ClassName, number>>;
export declare const SCALARS: Readonly<Record<ScalarName, number>>;

/** Facts of a capacity class (`smolpbd_class_get_info`). */
export interface ClassInfo {
  readonly worldBytes: number; readonly worldAlign: number; readonly snapshotMaxBytes: number; readonly saveStateMaxBytes: number;
  readonly particles: number; readonly constraints: number; readonly contacts: number; readonly colliders: number;
  readonly bodies: number; readonly joints: number; readonly bodyContacts: number;
}

/** World configuration; every field documented in the core's `WorldConfig` (README "The step"). */
export interface Config {
  /** m/s², default `[0, -9.81, 0]`. */ gravity: number[];
  /** Frame time, s, default 1/60. */ dt: number;
  /** Substeps per frame, default 4. */ substeps: number;
  /** Solver iterations per substep, default 2. */ iterations: number;
  /** Velocity damping, 1/s, default 0. */ damping: number;
  /** Default μ_s, 0.5. */ staticFriction: number;
  /** Default μ_d, 0.4. */ dynamicFriction: number;
  /** Default restitution, 0. */ restitution: number;
  /** Particle–particle collisions, default true. */ particleCollisions: boolean;
  /** Speed clamp, m/s, default 1000. */ maxSpeed: number;
  /** Position clamp, m, default 10 000. */ bounds: number;
  /** Largest contact push-out speed, m/s, default 3. */ contactPushSpeed: number;
  /** Frames at rest before a body sleeps (0: never), default 0. */ sleepFrames: number;
  /** Sleep threshold, m/s. */ sleepLinearSpeed: number;
  /** Sleep threshold, rad/s. */ sleepAngularSpeed: number;
}

/** An item handle: a slot index and its generation. A removed item's handle is `STALE_HANDLE`, never another item. */
export interface Handle<K extends string> { readonly kind: K; readonly index: number; readonly generation: number }
export type ParticleHandle = Handle<'particle'>;
export type ConstraintHandle = Handle<'constraint'>;
export type ColliderHandle = Handle<'collider'>;
export type BodyHandle = Handle<'body'>;
export type JointHandle = Handle<'joint'>;

export interface Material { staticFriction?: number; dynamicFriction?: number; restitution?: number }

export interface ParticleDesc {
  /** m, default origin. */ position?: Vec3;
  /** m/s, default 0. */ velocity?: Vec3;
  /** kg (stored as its f32 reciprocal); default 1. */ mass?: number;
  /** 1/kg, `≥ 0`, 0 = fixed; overrides `mass`. */ invMass?: number;
  /** Infinite mass. */ fixed?: boolean;
  /** Collision radius, m, `≥ 0`, default 0. */ radius?: number;
  /** Rigid-mode damping group 0..=16. */ group?: number;
}

export type ColliderDesc = { material?: Material } & (
  | { shape: 'plane'; normal: Vec3; offset?: number }
  | { shape: 'sphere'; center: Vec3; radius: number }
  | { shape: 'box'; center: Vec3; rotation?: Quat; halfExtents: Vec3 }
  | { shape: 'capsule'; a: Vec3; b: Vec3; radius: number });

export type BodyShapeDesc =
  | { shape: 'sphere'; radius: number }
  | { shape: 'box'; halfExtents: Vec3 }
  | { shape: 'capsule'; radius: number; halfHeight: number }
  | { shape: 'none' };

export type BodyDesc = {
  position?: Vec3; orientation?: Quat; velocity?: Vec3; angularVelocity?: Vec3; material?: Material;
} & (
  | { shape: 'box'; halfExtents: Vec3; density?: number }
  | { shape: 'sphere'; radius: number; density?: number }
  | { shape: 'capsule'; radius: number; halfHeight: number; density?: number }
  | { shape: 'fixed'; collision?: BodyShapeDesc }
  | { shape?: undefined; mass: number; inertia: Vec3; collision?: BodyShapeDesc });

/** A joint frame in body coordinates (world coordinates on the static side); its x axis is the joint axis. */
export type Frame = { anchor?: Vec3; rotation?: Quat } | { anchor?: Vec3; axis: Vec3 };
export interface Motor { kind: 'off' | 'position' | 'velocity'; target?: number; stiffness?: number; speed?: number; maxEffort?: number }
export interface JointDesc {
  kind: 'ball' | 'hinge' | 'fixed' | 'prismatic' | 'distance';
  /** Omit for the static world. */ body1?: BodyHandle;
  /** Omit for the static world. */ body2?: BodyHandle;
  frame1?: Frame; frame2?: Frame;
  stiffness?: number; linearDamping?: number; angularDamping?: number;
  /** Ball: swing cone, rad. */ swing?: number;
  /** Ball twist, hinge angle (rad) or slider position (m) range. */ limits?: readonly [number, number];
  motor?: Motor;
  /** Distance joint. */ rest?: number; distanceKind?: 'equal' | 'max' | 'min';
}

export interface StepStats { contactsFound: number; contactsDropped: number; degenerateSkipped: number; speedClamped: number; boundsClamped: number }
export interface Counts { particles: number; constraints: number; colliders: number; bodies: number; joints: number }

/** A canonical scene of `smolpbd::scenes`. */
export interface SceneInfo {
  readonly id: number; readonly name: string;
  /** Its canonical frame count. */ readonly frames: number;
  /** The golden state hash after `frames` frames, per scalar (`null`: none recorded). */
  readonly golden: Readonly<Record<ScalarName, bigint | null>>;
}

/** Loads the module: a URL or path of `smolpbd.wasm` (default: the one beside smolpbd.js), its bytes, a `Response` or a compiled module. */
export declare function load(source?: string | URL | BufferSource | Response | WebAssembly.Module): Promise<Smolpbd>;

/** One instance of the module: its linear memory, worlds and scene slots. Single-threaded. */
export declare class Smolpbd {
  /** The raw exports: the C ABI of ffi/include/smolpbd.h and `smolpbd_web_*` (web/rust/src/scene.rs). */
  readonly exports: WebAssembly.Exports;
  readonly memory: WebAssembly.Memory;
  readonly abiVersion: number;
  /** The canonical scenes. */
  readonly scenes: readonly SceneInfo[];
  /** Scalars the scenes run in with this module. */
  readonly sceneScalars: readonly ScalarName[];
  /** Scalars worlds can be built in with this module. */
  readonly worldScalars: readonly ScalarName[];
  /** The f32 capacity classes built into this module. */
  readonly classes: Readonly<Partial<Record<ClassName, ClassInfo>>>;
  /** Facts of a class in a scalar (a Q32.32 world is larger); undefined if not built in. */
  classInfo(cls: ClassName, scalar?: ScalarName): ClassInfo | undefined;
  /** The default configuration of a scalar (default f32). */
  defaultConfig(scalar?: ScalarName): Config;
  /** `v / |v|` rounded as the Rust API's `Vec3::normalize` in `scalar` (for set-up that must match a Rust-built world bit for bit). */
  normalize(v: Vec3, scalar?: ScalarName): [number, number, number];
  /**
   * Set-up arithmetic rounded as `scalar` rounds it (JavaScript numbers are f64): f32 rounds after
   * every operation, Q16.16 / Q32.32 use the library's saturating operations. Values are numbers
   * (exact for every Q16.16 value, and for Q32.32 below 2^21 in magnitude).
   */
  arith(scalar?: ScalarName): {
    from(a: number): number; ratio(num: number, den: number): number;
    add(a: number, b: number): number; sub(a: number, b: number): number; mul(a: number, b: number): number; div(a: number, b: number): number;
  };
  /**
   * A new empty world (`smolpbd_world_init`, `_q16`, `_q32`) of a capacity class (default
   * `'mixed'`) and scalar (default `'f32'`), with the default configuration changed by `config`.
   * Throws `UNKNOWN_CLASS`, `INVALID_CONFIG`, `SCALAR_UNAVAILABLE`. Call `free()` when done: the
   * memory is the module's. In a Q16.16 / Q32.32 world every number is converted to the nearest
   * fixed-point value (ties to even, saturating); a non-finite one is `NON_FINITE`.
   */
  createWorld(options?: { class?: ClassName; scalar?: ScalarName; config?: Partial<Config> }): World;
  /** Builds a canonical scene in scene slot `slot` (0 or 1; default 0), at frame 0. An earlier `SceneRun` of that slot stops working (`EMPTY_SLOT`). */
  createScene(scene: string | number, options?: { scalar?: ScalarName; slot?: number }): SceneRun;
}

/**
 * A world in module memory. Every method validates through the C ABI (the Rust API's checks) and
 * throws `SmolpbdError` with the world unchanged.
 */
export declare class World {
  readonly className: ClassName;
  readonly scalar: ScalarName;
  readonly info: ClassInfo;
  /** The world's address in module memory (`smolpbd_world *`), 0 once freed. */
  readonly ptr: number;
  /** Ends the world and frees its memory; later calls throw `NOT_A_WORLD`. */
  free(): void;

  addParticle(desc?: ParticleDesc): ParticleHandle;
  /** Removes the particle and its constraints; returns how many constraints went. */
  removeParticle(h: ParticleHandle): number;
  particlePosition(h: ParticleHandle): [number, number, number];
  particleVelocity(h: ParticleHandle): [number, number, number];
  particleInvMass(h: ParticleHandle): number;
  particleRadius(h: ParticleHandle): number;
  setParticlePosition(h: ParticleHandle, x: Vec3): void;
  setParticleVelocity(h: ParticleHandle, v: Vec3): void;
  setParticleInvMass(h: ParticleHandle, w: number): void;
  applyParticleForce(h: ParticleHandle, f: Vec3): void;
  applyParticleImpulse(h: ParticleHandle, j: Vec3): void;
  /** For a particle of infinite mass: where it moves during the next step (`WRONG_KIND` otherwise). */
  setParticleKinematicTarget(h: ParticleHandle, x: Vec3): void;

  /** A distance constraint (`rest` default: the current distance; `kind` default `'equal'`; stiffness in [0, 1], default 1). */
  addDistance(a: ParticleHandle, b: ParticleHandle, options?: { rest?: number; kind?: 'equal' | 'max' | 'min'; stiffness?: number }): ConstraintHandle;
  addAttachment(p: ParticleHandle, target: Vec3, stiffness?: number): ConstraintHandle;
  setAttachmentTarget(c: ConstraintHandle, target: Vec3): void;
  addBending(e0: ParticleHandle, e1: ParticleHandle, o0: ParticleHandle, o1: ParticleHandle, stiffness?: number): ConstraintHandle;
  addVolume(a: ParticleHandle, b: ParticleHandle, c: ParticleHandle, d: ParticleHandle, stiffness?: number): ConstraintHandle;
  removeConstraint(c: ConstraintHandle): void;

  addCollider(desc: ColliderDesc): ColliderHandle;
  removeCollider(c: ColliderHandle): void;

  /** A rigid body (`CAPACITY_FULL` in a particle-only class). */
  addBody(desc: BodyDesc): BodyHandle;
  /** Removes the body and its joints; returns how many joints went. */
  removeBody(h: BodyHandle): number;
  bodyPosition(h: BodyHandle): [number, number, number];
  bodyOrientation(h: BodyHandle): [number, number, number, number];
  bodyVelocity(h: BodyHandle): [number, number, number];
  bodyAngularVelocity(h: BodyHandle): [number, number, number];
  bodyInvMass(h: BodyHandle): number;
  setBodyPose(h: BodyHandle, position: Vec3, orientation: Quat): void;
  setBodyVelocity(h: BodyHandle, velocity: Vec3, angularVelocity?: Vec3): void;
  applyBodyForce(h: BodyHandle, f: Vec3): void;
  applyBodyTorque(h: BodyHandle, t: Vec3): void;
  /** Impulse `j` (N s) at world point `point` (default: the centre of mass). */
  applyBodyImpulse(h: BodyHandle, j: Vec3, point?: Vec3): void;
  wakeBody(h: BodyHandle): void;
  isBodySleeping(h: BodyHandle): boolean;

  addJoint(desc: JointDesc): JointHandle;
  /** Attaches a particle to a body at a body-space anchor. */
  addParticleAttachment(p: ParticleHandle, body: BodyHandle, anchor: Vec3, stiffness?: number): JointHandle;
  removeJoint(j: JointHandle): void;
  hingeAngle(j: JointHandle): number;
  sliderPosition(j: JointHandle): number;
  setHingeMotor(j: JointHandle, motor: Motor): void;
  setSliderMotor(j: JointHandle, motor: Motor): void;

  /** Steps `n` frames (default 1); returns the last step's statistics. */
  step(n?: number): StepStats;
  /** The state hash: equal hashes after the same calls on every target and browser. */
  stateHash(): bigint;
  /** Frames stepped since the world was made. */
  readonly frame: number;
  counts(): Counts;
  readonly config: Config;
  /** Changes the given configuration fields (`INVALID_CONFIG` if out of range). */
  setConfig(config: Partial<Config>): void;
  /** A full snapshot (a copy: independent of module memory); restores into any world of this class. */
  snapshot(): Uint8Array;
  /** Restores a snapshot, every byte checked (`TRUNCATED`, `BAD_MAGIC`, `CHECKSUM_MISMATCH`, `LAYOUT_MISMATCH`, ...). */
  restore(bytes: Uint8Array): void;
  /** The dynamic state only, for rollback (a copy). */
  saveState(): Uint8Array;
  /** Loads a save state of this world's topology (`TOPOLOGY_CHANGED` after an add, remove, restore or reset). */
  loadState(bytes: Uint8Array): void;

  /**
   * `[x, y, z]` of each particle, in one `Float32Array` that is a **view of module memory**, filled
   * by the module with no JS object per item. Valid until the next `readParticlePositions` /
   * `readBodyPoses` on this world, `free()`, or anything that may grow the memory (creating a world,
   * `snapshot`, `saveState`, `restore`, `loadState`); `.slice()` it to keep it. A fixed-point world's
   * values are converted to f32 here (for drawing): `particlePosition` gives one exactly.
   */
  readParticlePositions(handles: readonly ParticleHandle[]): Float32Array;
  /** Like `readParticlePositions`: `[x, y, z, qx, qy, qz, qw]` per body. */
  readBodyPoses(handles: readonly BodyHandle[]): Float32Array;
}

/**
 * A canonical scene in a scene slot, built by the core's own scene code and stepped in place. Its
 * drawing arrays are views of module memory, valid until the next `step`, `drag`, `launch` or
 * `createScene` on the slot, or a memory growth.
 */
export declare class SceneRun {
  readonly slot: number;
  readonly info: SceneInfo;
  readonly scalar: ScalarName;
  /** The golden hash of the canonical run (after `info.frames` frames), or null. */
  readonly golden: bigint | null;
  /** Steps `n` frames (default 1), the scene's scripted inputs included. */
  step(n?: number): void;
  readonly frame: number;
  readonly hash: bigint;
  /** Puts live particle number `i` (drawing order) at `p`, at rest (`NO_SUCH_ITEM`, `NON_FINITE`). */
  drag(i: number, p: Vec3): void;
  /** Sets live body number `i`'s velocity to `v` and wakes it. */
  launch(i: number, v: Vec3): void;
  /** `[x, y, z, radius]` per live particle. */
  particles(): Float32Array;
  /** `[x, y, z, qx, qy, qz, qw, invMass]` per live body. */
  bodies(): Float32Array;
  /** `[kind, a, b, c]` per live body: 0 none, 1 sphere (a = radius), 2 box (half extents), 3 capsule (a = radius, b = half height). */
  shapes(): Float32Array;
  /** 12 floats per static collider: `[kind, ...]`: 0 plane (normal, offset), 1 sphere (centre, radius), 2 box (centre, rotation, half extents), 3 capsule (a, b, radius). */
  colliders(): Float32Array;
}
