// Type-checked by scripts/web.sh (tsc --noEmit --strict): the declarations describe the API as the
// node tests use it, and wrong uses do not compile.
import { load, SmolpbdError, Status, type BodyHandle, type ParticleHandle, type StatusName } from '../smolpbd.js';

async function example(): Promise<bigint> {
  const pbd = await load();
  const w = pbd.createWorld({ class: 'mixed', config: { substeps: 8, gravity: [0, -9.81, 0] } });
  const a: ParticleHandle = w.addParticle({ position: [0, 2, 0], fixed: true });
  const b = w.addParticle({ position: [1, 2, 0], mass: 0.5, radius: 0.05 });
  w.addDistance(a, b, { kind: 'max', rest: 1.2 });
  w.addCollider({ shape: 'plane', normal: [0, 1, 0], offset: 0, material: { restitution: 0.2 } });
  const box: BodyHandle = w.addBody({ shape: 'box', halfExtents: [0.2, 0.2, 0.2], position: { x: 0, y: 1, z: 0 } });
  w.addJoint({ kind: 'hinge', body2: box, frame1: { anchor: [0, 1, 0], axis: [0, 0, 1] }, limits: [-1, 1], motor: { kind: 'velocity', speed: 1, maxEffort: 5 } });
  const stats = w.step(10);
  const n: number = stats.contactsFound;
  const xyz: Float32Array = w.readParticlePositions([a, b]);
  const snap: Uint8Array = w.snapshot();
  w.restore(snap);
  const r = pbd.createScene('cloth', { scalar: 'f32', slot: 1 });
  r.step();
  const g: bigint | null = r.golden;
  try {
    w.addParticle({ position: [NaN, 0, 0] });
  } catch (e) {
    if (e instanceof SmolpbdError) {
      const s: StatusName = e.status;
      const c: number = e.code === Status.NON_FINITE ? 1 : 0;
      void s; void c;
    }
  }
  // @ts-expect-error a body handle is not a particle handle
  w.particlePosition(box);
  // @ts-expect-error no such class
  pbd.createWorld({ class: 'huge' });
  // @ts-expect-error a collider needs its shape's fields
  w.addCollider({ shape: 'sphere', center: [0, 0, 0] });
  const q = pbd.createWorld({ class: 'small', scalar: 'q32' });
  const A = pbd.arith('q32');
  q.addParticle({ position: pbd.normalize([1, 1, 0], 'q32').map((c) => A.mul(c, A.ratio(1, 10))) });
  // @ts-expect-error no such scalar
  pbd.createWorld({ scalar: 'q64' });
  void n; void xyz; void g;
  return w.stateHash();
}
void example;
