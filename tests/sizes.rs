//! Memory layout figures documented in docs/BENCHMARKS.md (and the README).
//! A failing assertion means a layout changed: update the documented table
//! in the same commit, saying why.
//!
//! Per-slot sizes are measured through the public `World` type: the size
//! difference of two worlds whose capacity differs by 8 slots, divided by 8
//! (a step of 8 avoids counting the alignment padding of heapless arrays of
//! `u8` / 12-byte elements, which a step of 1 would).

// The documented sizes are those of the default build; the `xpbd` feature adds
// a Lagrange multiplier to every constraint and joint, so it has other sizes.
#![cfg(not(feature = "xpbd"))]

use core::mem::size_of;
use smolpbd::constraint::{Attachment, Bending, Distance, Volume};
use smolpbd::scenes::ChainWorld;
use smolpbd::{Collider, Constraint, World, Q16, Q32};

/// Bytes per slot of each capacity parameter of `World<R, ..>`, in order:
/// particle, constraint, contact, collider, body, joint, body contact.
fn per_slot<R: smolpbd::Real>() -> [usize; 7] {
    let base = size_of::<World<R, 64, 64, 64, 8, 64, 64, 64>>();
    [
        (size_of::<World<R, 72, 64, 64, 8, 64, 64, 64>>() - base) / 8,
        (size_of::<World<R, 64, 72, 64, 8, 64, 64, 64>>() - base) / 8,
        (size_of::<World<R, 64, 64, 72, 8, 64, 64, 64>>() - base) / 8,
        (size_of::<World<R, 64, 64, 64, 16, 64, 64, 64>>() - base) / 8,
        (size_of::<World<R, 64, 64, 64, 8, 72, 64, 64>>() - base) / 8,
        (size_of::<World<R, 64, 64, 64, 8, 64, 72, 64>>() - base) / 8,
        (size_of::<World<R, 64, 64, 64, 8, 64, 64, 72>>() - base) / 8,
    ]
}

#[test]
fn constraint_kinds_and_collider_have_the_documented_sizes() {
    // (name, actual f32 / Q16.16 / Q32.32, documented f32 / Q16.16 / Q32.32), bytes.
    let table = [
        (
            "Distance",
            [size_of::<Distance<f32>>(), size_of::<Distance<Q16>>(), size_of::<Distance<Q32>>()],
            [24, 24, 40],
        ),
        (
            "Attachment",
            [size_of::<Attachment<f32>>(), size_of::<Attachment<Q16>>(), size_of::<Attachment<Q32>>()],
            [24, 24, 48],
        ),
        ("Bending", [size_of::<Bending<f32>>(), size_of::<Bending<Q16>>(), size_of::<Bending<Q32>>()], [40, 40, 64]),
        ("Volume", [size_of::<Volume<f32>>(), size_of::<Volume<Q16>>(), size_of::<Volume<Q32>>()], [28, 28, 40]),
        (
            "Constraint",
            [size_of::<Constraint<f32>>(), size_of::<Constraint<Q16>>(), size_of::<Constraint<Q32>>()],
            [44, 44, 72],
        ),
        (
            "Collider",
            [size_of::<Collider<f32>>(), size_of::<Collider<Q16>>(), size_of::<Collider<Q32>>()],
            [68, 68, 136],
        ),
    ];
    for (name, actual, documented) in table {
        assert_eq!(actual, documented, "size_of::<{name}<f32 / Q16 / Q32>>() changed: update docs/BENCHMARKS.md");
    }
}

#[test]
fn world_storage_per_slot_has_the_documented_size() {
    // (scalar, actual, documented), bytes per slot in `per_slot` order.
    // Particle (f32): state x, v, force, target (4 × Vec3), w, radius,
    // generation, flags, group = 62; scratch p (the prediction, 12) and the
    // broadphase's cell key (u64) and 3 u32 lists (20).
    // Body (f32): state 162 (docs/BENCHMARKS.md lists it); scratch x_prev,
    // q_prev (28), the body broadphase (20) and three scratch lanes (12).
    let table = [
        ("f32", per_slot::<f32>(), [94, 48, 40, 72, 222, 136, 84]),
        ("Q16", per_slot::<Q16>(), [94, 48, 40, 72, 222, 136, 84]),
        ("Q32", per_slot::<Q32>(), [162, 80, 72, 144, 410, 264, 160]),
    ];
    for (scalar, actual, documented) in table {
        assert_eq!(actual, documented, "World<{scalar}> bytes per slot changed: update docs/BENCHMARKS.md");
    }
}

#[test]
fn scene_worlds_have_the_documented_sizes() {
    // The whole world is a fixed header (config, counters, damping groups,
    // stats, empty body storage: 568 bytes for f32) plus the per-slot sizes
    // above: for the chain, 568 + 32·94 + 31·48 + 1·40 + 1·72 = 5176 bytes.
    let [p, c, k, s, ..] = per_slot::<f32>();
    assert_eq!(size_of::<World<f32, 0, 0, 0, 0>>(), 568, "empty f32 world header");
    assert_eq!(size_of::<ChainWorld<f32>>(), 568 + 32 * p + 31 * c + k + s, "the chain is header + slots");
    // (world, actual, documented), bytes.
    let table = [
        ("ChainWorld<f32>", size_of::<ChainWorld<f32>>(), 5176),
        ("ChainWorld<Q32>", size_of::<ChainWorld<Q32>>(), 8560),
    ];
    for (name, actual, documented) in table {
        assert_eq!(actual, documented, "size_of::<{name}>() changed: update docs/BENCHMARKS.md");
    }
}

#[test]
fn joint_kinds_and_joint_have_the_documented_sizes() {
    use smolpbd::joint::{Ball, BodyDistance, Fixed, Hinge, Joint, ParticleAttach, Prismatic};
    // (name, actual f32 / Q16.16 / Q32.32, documented f32 / Q16.16 / Q32.32), bytes.
    let table = [
        ("Ball", [size_of::<Ball<f32>>(), size_of::<Ball<Q16>>(), size_of::<Ball<Q32>>()], [116, 116, 224]),
        ("Hinge", [size_of::<Hinge<f32>>(), size_of::<Hinge<Q16>>(), size_of::<Hinge<Q32>>()], [128, 128, 248]),
        (
            "Prismatic",
            [size_of::<Prismatic<f32>>(), size_of::<Prismatic<Q16>>(), size_of::<Prismatic<Q32>>()],
            [128, 128, 248],
        ),
        ("Fixed", [size_of::<Fixed<f32>>(), size_of::<Fixed<Q16>>(), size_of::<Fixed<Q32>>()], [88, 88, 168]),
        (
            "BodyDistance",
            [size_of::<BodyDistance<f32>>(), size_of::<BodyDistance<Q16>>(), size_of::<BodyDistance<Q32>>()],
            [96, 96, 184],
        ),
        (
            "ParticleAttach",
            [size_of::<ParticleAttach<f32>>(), size_of::<ParticleAttach<Q16>>(), size_of::<ParticleAttach<Q32>>()],
            [28, 28, 48],
        ),
        ("Joint", [size_of::<Joint<f32>>(), size_of::<Joint<Q16>>(), size_of::<Joint<Q32>>()], [132, 132, 256]),
    ];
    for (name, actual, documented) in table {
        assert_eq!(actual, documented, "size_of::<{name}<f32 / Q16 / Q32>>() changed: update docs/BENCHMARKS.md");
    }
}
