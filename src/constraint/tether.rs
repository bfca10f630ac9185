//! Long-range attachments ("tethers") [Kim, Chentanez & Müller 2012, *Long
//! Range Attachments — A Method to Simulate Inextensible Clothing in Computer
//! Games*]: for each anchor particle, a unilateral distance constraint
//! `|p − p_anchor| ≤ d_geo` from every particle the anchor reaches, where
//! `d_geo` is the shortest path from the anchor to the particle over the
//! constraint graph (the rest lengths of the distance constraints).
//!
//! Gauss-Seidel PBD moves a correction one constraint further per pass, so a
//! cloth of `n` rows hanging from its top edge needs about `n` passes before
//! the bottom row feels the pin, and until then it sags and stretches (the
//! 64×64 cloth at 4 × 2 passes: hundreds of percent at the pins). A tether
//! reaches the anchor in one projection: no particle can be farther from the
//! pin than its path along the cloth, whatever the pass count. A tether is
//! slack (no correction) while the cloth is within it, so it changes nothing
//! that the cloth's own constraints allow.
//!
//! A tether is an ordinary [`DistanceKind::MaxLength`] distance constraint
//! (particle, anchor, `d_geo`): it is stored, snapshotted, hashed and
//! removed like any other. [`crate::World::add_tethers`] adds them.
//!
//! The search is allocation-free: the distances and "reached" marks live in
//! the world's particle broadphase scratch (one entry per particle slot,
//! rebuilt by every substep, not state), and the shortest paths come from
//! Bellman–Ford relaxation sweeps over the constraint slots, alternately
//! forward and backward, until a sweep changes nothing (at most one sweep per
//! particle slot, plus one). The result does not depend on the sweep order:
//! at the fixed point each distance is the smallest path sum (each sum
//! rounded along the path, from the anchor), the same bits on every target.
//! Cost: (sweeps + 1) × constraints per anchor, twice (count, then add); a
//! cloth grid converges in a few dozen sweeps.

use super::{Constraint, DistanceKind};

/// How [`crate::World::add_tethers`] measures a tether's length between a
/// particle and its anchor, in the configuration at the call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TetherLength {
    /// The shortest path over the distance constraints (their rest lengths):
    /// right for any rest shape (a cloth that is curved or folded at the call
    /// may still unfold). A path along a grid's edges is longer than the
    /// straight line across the cloth (up to 8 % on a grid with diagonals),
    /// and that much stretch the tether allows.
    Geodesic,
    /// The straight distance at the call: the geodesic of a cloth that is
    /// flat (or a rope that is straight) at the call, with no slack; shorter
    /// than the geodesic of a curved one, which it would then keep from
    /// unfolding. Only particles connected to the anchor get a tether.
    Straight,
}
use crate::handle::Slot;
use crate::real::Real;

/// Shortest paths from particle slot `source` over the distance constraints
/// of kinds [`DistanceKind::Equal`] and [`DistanceKind::MaxLength`] (a strut
/// does not limit stretch) in `slots`: afterwards `reached[i] != 0` for
/// every slot the source reaches and `dist[i]` holds the distance's
/// [`Real::exact_bits`]. `dist` and `reached` have one entry per particle
/// slot; a constraint naming a slot outside them is skipped.
pub(crate) fn shortest_paths<R: Real>(
    slots: &[Slot<Constraint<R>>],
    source: usize,
    dist: &mut [u64],
    reached: &mut [u32],
) {
    reached.fill(0);
    let (Some(d0), Some(r0)) = (dist.get_mut(source), reached.get_mut(source)) else {
        return;
    };
    *d0 = R::ZERO.exact_bits();
    *r0 = 1;
    let sweeps = reached.len() + 1;
    let mut forward = true;
    for _ in 0..sweeps {
        let mut changed = false;
        let mut relax = |slot: &Slot<Constraint<R>>| {
            let Some(Constraint::Distance(d)) = &slot.item else { return };
            if d.kind == DistanceKind::MinLength {
                return;
            }
            for (u, v) in [(d.a, d.b), (d.b, d.a)] {
                let (u, v) = (u as usize, v as usize);
                let (Some(&ru), Some(&rv), Some(&du), Some(&dv)) =
                    (reached.get(u), reached.get(v), dist.get(u), dist.get(v))
                else {
                    continue;
                };
                if ru == 0 {
                    continue;
                }
                // A distance that overflowed (f32: rest lengths summing past
                // `f32::MAX`) reads as `None`: no path on from it, and any
                // finite path replaces it.
                let Some(du) = R::from_bits(du) else { continue };
                let nd = du + d.rest;
                if rv == 0 || R::from_bits(dv).is_none_or(|dv| nd < dv) {
                    if let (Some(rv), Some(dv)) = (reached.get_mut(v), dist.get_mut(v)) {
                        *rv = 1;
                        *dv = nd.exact_bits();
                        changed = true;
                    }
                }
            }
        };
        if forward {
            slots.iter().for_each(&mut relax);
        } else {
            slots.iter().rev().for_each(&mut relax);
        }
        if !changed {
            break;
        }
        forward = !forward;
    }
}

impl<R: Real> crate::insert::Links<'_, R> {
    /// [`crate::World::add_tethers`], with the particles' inverse masses `w`
    /// and the search's scratch `dist` and `reached`, one entry per particle
    /// slot.
    pub(crate) fn tethers(
        &mut self,
        anchors: &[crate::handle::ParticleHandle],
        length: TetherLength,
        stiffness: super::Stiffness<R>,
        w: &[R],
        dist: &mut [u64],
        reached: &mut [u32],
    ) -> crate::error::Result<usize> {
        use crate::error::Error;
        super::Solve::new(stiffness, 1)?;
        // Validate every anchor (and reject repeats) before anything else.
        for (k, &h) in anchors.iter().enumerate() {
            self.at(h)?;
            if anchors.get(..k).is_some_and(|before| before.contains(&h)) {
                return Err(Error::DuplicateParticle);
            }
        }
        // Pass 1: count the tethers and check that every one can be built;
        // pass 2 adds them (the searches see the same graph both times: a
        // tether joins two particles already joined, so it changes no
        // reachability, and the count is exact). On `Err` nothing changed.
        let mut count = 0usize;
        for add in [false, true] {
            if add && count > self.constraints.capacity() - self.constraints.len() {
                return Err(Error::CapacityFull);
            }
            for &h in anchors {
                let (anchor, xa) = self.at(h)?;
                shortest_paths(self.constraints.slots(), anchor as usize, dist, reached);
                for (i, ((&r, &bits), &w)) in reached.iter().zip(dist.iter()).zip(w).enumerate() {
                    // Only particles that move: a fixed or kinematic one
                    // (inverse mass 0) needs no tether.
                    if r == 0 || i == anchor as usize || w <= R::ZERO {
                        continue;
                    }
                    let rest = match length {
                        TetherLength::Geodesic => R::from_bits(bits).ok_or(Error::NonFinite)?,
                        TetherLength::Straight => {
                            let xi = self.x.get(i).copied().ok_or(Error::InvalidHandle)?;
                            let l = (xi - xa).length();
                            if !l.is_finite() {
                                return Err(Error::NonFinite);
                            }
                            l
                        }
                    };
                    if add {
                        let c = super::Distance::new(
                            i as u32,
                            anchor,
                            rest,
                            DistanceKind::MaxLength,
                            stiffness,
                            self.config.passes(),
                        )?;
                        self.insert(Constraint::Distance(c))?;
                    } else {
                        count += 1;
                    }
                }
            }
        }
        Ok(count)
    }
}
