//! Generational handles and the slot storage behind them.
//!
//! A handle is `Copy`: an index plus the generation of the slot when the item
//! was inserted. Removing an item bumps its slot's generation, so an old
//! handle is rejected with [`Error::StaleHandle`] instead of reaching a new
//! item that reused the slot.
//!
//! Order: items live in slots `0..high_water`. Every solver loop visits them
//! in slot order, skipping empty slots. A new item takes the lowest free slot
//! (or the next new slot at the end), so the solve order after any sequence of
//! insertions and removals is fully determined by that sequence.

use crate::error::{Error, Result};
use core::marker::PhantomData;
use core::ops::{Deref, DerefMut};
use heapless::{Vec, VecView};

macro_rules! handle_type {
    ($(#[$m:meta])* $name:ident) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub struct $name {
            pub(crate) index: u32,
            pub(crate) generation: u32,
        }
        impl $name {
            /// The handle with this slot index and generation, as
            /// [`Self::index`] and [`Self::generation`] gave them (for
            /// bindings, such as the C ABI, and for serialising handles). A
            /// made-up handle is safe: the world rejects it with
            /// [`Error::InvalidHandle`] or [`Error::StaleHandle`] unless it
            /// names a live item.
            #[must_use]
            pub const fn from_raw(index: u32, generation: u32) -> Self {
                Self { index, generation }
            }
            /// The slot index (also the position in solve order).
            #[must_use]
            pub const fn index(self) -> u32 {
                self.index
            }
            /// The slot generation this handle was issued for.
            #[must_use]
            pub const fn generation(self) -> u32 {
                self.generation
            }
        }
    };
}

handle_type!(
    /// A particle in a [`crate::World`].
    ParticleHandle
);
handle_type!(
    /// A constraint in a [`crate::World`].
    ConstraintHandle
);
handle_type!(
    /// A static collider in a [`crate::World`].
    ColliderHandle
);
handle_type!(
    /// A rigid body in a [`crate::World`].
    BodyHandle
);
handle_type!(
    /// A joint in a [`crate::World`].
    JointHandle
);

/// Flag bit of a live slot in the particle and body stores.
pub(crate) const ALIVE: u8 = 1;

/// The generation of slot `index` of a structure-of-arrays store if the
/// slot is live ([`check_soa`]'s store layout), `None` for a free or missing
/// slot: the handle of a slot named by index (a constraint's particles, a
/// contact's body).
pub(crate) fn live_generation(generations: &[u32], flags: &[u8], index: u32) -> Option<u32> {
    let i = index as usize;
    match (flags.get(i), generations.get(i)) {
        (Some(&f), Some(&generation)) if f & ALIVE != 0 => Some(generation),
        _ => None,
    }
}

/// Checks a handle's (`index`, `generation`) against a structure-of-arrays
/// store's per-slot `generations` and `flags` ([`ALIVE`]: the slot is live;
/// the particle and the body stores), which have one entry per slot. Not
/// generic: one copy serves every store and every capacity.
pub(crate) fn check_soa(generations: &[u32], flags: &[u8], index: u32, generation: u32) -> Result<usize> {
    let i = index as usize;
    match (generations.get(i), flags.get(i)) {
        (Some(&g), Some(&f)) if g == generation && f & ALIVE != 0 => Ok(i),
        (Some(_), Some(_)) => Err(Error::StaleHandle),
        _ => Err(Error::InvalidHandle),
    }
}

/// One slot: the item (if alive) and its generation.
#[derive(Clone, Debug)]
pub(crate) struct Slot<T> {
    pub(crate) generation: u32,
    pub(crate) item: Option<T>,
}

/// Fixed-capacity generational storage, iterated in slot order.
///
/// `Slots<T>` is the capacity-free view the solver works on; a world owns a
/// [`SlotStore<T, N>`], which unsizes to it (and derefs to it).
#[derive(Clone, Debug)]
pub(crate) struct Slots<T, V: ?Sized = VecView<Slot<T>>> {
    live: u32,
    _item: PhantomData<T>,
    slots: V,
}

/// [`Slots`] that own `N` slots.
pub(crate) type SlotStore<T, const N: usize> = Slots<T, Vec<Slot<T>, N>>;

impl<T, const N: usize> SlotStore<T, N> {
    pub(crate) const fn new() -> Self {
        Self { live: 0, _item: PhantomData, slots: Vec::new() }
    }
}

impl<T, const N: usize> Deref for SlotStore<T, N> {
    type Target = Slots<T>;
    #[inline]
    fn deref(&self) -> &Slots<T> {
        self
    }
}

impl<T, const N: usize> DerefMut for SlotStore<T, N> {
    #[inline]
    fn deref_mut(&mut self) -> &mut Slots<T> {
        self
    }
}

impl<T> Slots<T> {
    /// Number of live items.
    pub(crate) fn len(&self) -> usize {
        self.live as usize
    }
    /// Number of slots, live or free.
    pub(crate) fn capacity(&self) -> usize {
        self.slots.capacity()
    }
    /// The slot index the next insertion would use, if any.
    pub(crate) fn next_free(&self) -> Option<usize> {
        if let Some(i) = self.slots.iter().position(|s| s.item.is_none()) {
            return Some(i);
        }
        if self.slots.len() < self.slots.capacity() {
            Some(self.slots.len())
        } else {
            None
        }
    }
    /// Inserts into the lowest free slot; returns (index, generation).
    pub(crate) fn insert(&mut self, item: T) -> Result<(u32, u32)> {
        let i = self.next_free().ok_or(Error::CapacityFull)?;
        // (`get_mut`/`get`, not indexing: `i` is a slot, but at opt-level
        // "z" the optimiser does not see it; scripts/panic-never.sh)
        if i == self.slots.len() {
            self.slots.push(Slot { generation: 0, item: Some(item) }).map_err(|_| Error::CapacityFull)?;
        } else {
            self.slots.get_mut(i).ok_or(Error::CapacityFull)?.item = Some(item);
        }
        let generation = self.slots.get(i).map(|s| s.generation).ok_or(Error::CapacityFull)?;
        self.live += 1;
        Ok((i as u32, generation))
    }
    /// Checks that (index, generation) names a live item.
    pub(crate) fn check(&self, index: u32, generation: u32) -> Result<usize> {
        let s = self.slots.get(index as usize).ok_or(Error::InvalidHandle)?;
        if s.generation != generation || s.item.is_none() {
            return Err(Error::StaleHandle);
        }
        Ok(index as usize)
    }
    pub(crate) fn get(&self, index: u32, generation: u32) -> Result<&T> {
        let i = self.check(index, generation)?;
        self.slots.get(i).and_then(|s| s.item.as_ref()).ok_or(Error::StaleHandle)
    }
    pub(crate) fn get_mut(&mut self, index: u32, generation: u32) -> Result<&mut T> {
        let i = self.check(index, generation)?;
        self.slots.get_mut(i).and_then(|s| s.item.as_mut()).ok_or(Error::StaleHandle)
    }
    /// Removes the item; its slot's generation is bumped (wrapping).
    pub(crate) fn remove(&mut self, index: u32, generation: u32) -> Result<T> {
        let i = self.check(index, generation)?;
        let s = self.slots.get_mut(i).ok_or(Error::InvalidHandle)?;
        let item = s.item.take().ok_or(Error::StaleHandle)?;
        s.generation = s.generation.wrapping_add(1);
        self.live -= 1;
        Ok(item)
    }
    /// Removes by slot index only (internal cascades).
    pub(crate) fn remove_at(&mut self, i: usize) -> Option<T> {
        let s = self.slots.get_mut(i)?;
        let item = s.item.take()?;
        s.generation = s.generation.wrapping_add(1);
        self.live -= 1;
        Some(item)
    }
    /// Empties the storage (restore).
    pub(crate) fn clear(&mut self) {
        self.slots.clear();
        self.live = 0;
    }
    /// Appends a slot exactly as given (restore: generations and empty slots
    /// come from the snapshot).
    pub(crate) fn push_slot(&mut self, generation: u32, item: Option<T>) -> Result<()> {
        let live = item.is_some() as u32;
        self.slots.push(Slot { generation, item }).map_err(|_| Error::CapacityFull)?;
        self.live += live;
        Ok(())
    }
    /// All slots (live and empty) in slot order.
    pub(crate) fn slots(&self) -> &[Slot<T>] {
        &self.slots
    }
    /// All slots, mutable, in slot order.
    pub(crate) fn slots_mut(&mut self) -> &mut [Slot<T>] {
        &mut self.slots
    }
    /// Live items with their slot index and generation, in slot order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (u32, u32, &T)> {
        self.slots.iter().enumerate().filter_map(|(i, s)| s.item.as_ref().map(|t| (i as u32, s.generation, t)))
    }
    /// Live items, mutable, in slot order.
    pub(crate) fn iter_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.slots.iter_mut().filter_map(|s| s.item.as_mut())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_handle_is_rejected_after_slot_reuse() {
        let mut s: SlotStore<u8, 4> = SlotStore::new();
        let (a, ga) = s.insert(1).unwrap();
        let (b, _) = s.insert(2).unwrap();
        assert_eq!((a, b), (0, 1));
        s.remove(a, ga).unwrap();
        assert_eq!(s.get(a, ga), Err(Error::StaleHandle));
        let (c, gc) = s.insert(3).unwrap();
        assert_eq!(c, 0, "the lowest free slot is reused");
        assert_ne!(gc, ga);
        assert_eq!(s.get(c, gc), Ok(&3));
        assert_eq!(s.get(9, 0), Err(Error::InvalidHandle));
    }

    #[test]
    fn from_raw_round_trips_index_and_generation() {
        let h = ParticleHandle::from_raw(7, 3);
        assert_eq!((h.index(), h.generation()), (7, 3));
        assert_eq!(BodyHandle::from_raw(h.index(), h.generation()), BodyHandle { index: 7, generation: 3 });
    }

    #[test]
    fn insert_into_full_storage_is_an_error() {
        let mut s: SlotStore<u8, 2> = SlotStore::new();
        s.insert(1).unwrap();
        s.insert(2).unwrap();
        assert_eq!(s.insert(3), Err(Error::CapacityFull));
        assert_eq!(s.len(), 2);
    }
}
