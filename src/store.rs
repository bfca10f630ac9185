//! Storage and views: the solver is generic over the scalar only.
//!
//! A [`crate::World`] owns fixed-capacity arrays (`heapless::Vec<T, N>`, one
//! per field of each structure-of-arrays store). The solver never sees a
//! capacity: every stage works on *views* of those arrays (slices, or
//! `heapless::VecView<T>` where a length changes: its capacity is a run-time
//! value), so any number of world shapes of one scalar link one copy of the
//! solver.
//!
//! A view borrows its arrays either shared ([`Shared`], for the `&self`
//! API: state hash, snapshot, queries) or exclusively ([`Unique`], for
//! everything that writes), chosen by the [`Access`] marker; code that only
//! reads is generic over the marker.

use core::ops::{Deref, DerefMut};
use heapless::VecView;

/// How a view borrows its store: shared ([`Shared`]), exclusively with the
/// lengths fixed ([`Unique`]: the solver, which never adds or removes a
/// slot, sees plain slices), or exclusively with the lengths free to change
/// ([`Grow`]: inserting, restoring, resetting).
pub(crate) trait Access {
    /// The reference type of a borrowed field that is not an array.
    type Ref<'a, T: ?Sized + 'a>: Deref<Target = T>;
    /// The reference type of a borrowed array.
    type Arr<'a, T: 'a>: Deref<Target = [T]>;
}

/// Shared borrow (`&self` methods).
pub(crate) enum Shared {}
/// Exclusive borrow of the arrays' elements (the step).
pub(crate) enum Unique {}
/// Exclusive borrow that can change the arrays' lengths.
pub(crate) enum Grow {}

impl Access for Shared {
    type Ref<'a, T: ?Sized + 'a> = &'a T;
    type Arr<'a, T: 'a> = &'a [T];
}
impl Access for Unique {
    type Ref<'a, T: ?Sized + 'a> = &'a mut T;
    type Arr<'a, T: 'a> = &'a mut [T];
}
impl Access for Grow {
    type Ref<'a, T: ?Sized + 'a> = &'a mut T;
    type Arr<'a, T: 'a> = GrowVec<'a, T>;
}

/// A [`Grow`] view of one array: its elements as a slice, plus `push`,
/// `clear` and `capacity`.
pub(crate) struct GrowVec<'a, T>(pub(crate) &'a mut VecView<T>);

impl<T> GrowVec<'_, T> {
    /// Appends `v`; `Err(v)` when the array is full.
    #[inline]
    pub(crate) fn push(&mut self, v: T) -> Result<(), T> {
        self.0.push(v)
    }
    /// Removes every element.
    #[inline]
    pub(crate) fn clear(&mut self) {
        self.0.clear();
    }
    /// The array's capacity.
    #[inline]
    pub(crate) fn capacity(&self) -> usize {
        self.0.capacity()
    }
}

impl<T> Deref for GrowVec<'_, T> {
    type Target = [T];
    #[inline]
    fn deref(&self) -> &[T] {
        self.0
    }
}

impl<T> DerefMut for GrowVec<'_, T> {
    #[inline]
    fn deref_mut(&mut self) -> &mut [T] {
        self.0
    }
}

/// Declares a structure-of-arrays store and its view.
///
/// `struct View / Store<..> { field: T, .. } extra { name: T => V = init, .. }`
/// gives `Store<.., const N: usize>` with a `heapless::Vec<T, N>` per field
/// plus the `extra` values (of type `T`, which may name `N`), a `const fn
/// new()`, and `View<'a, .., A>` with `A::Arr<'a, T>` per field and
/// `A::Ref<'a, V>` per extra (`V` = `T`, or `[X]` for an extra `[X; N]`), made by
/// `Store::view` / `Store::view_mut` / `Store::grow`.
macro_rules! soa {
    (
        $(#[$meta:meta])*
        struct $view:ident / $store:ident <$($g:ident),*> {
            $( $(#[$fm:meta])* $f:ident : $t:ty ),* $(,)?
        }
        extra { $( $(#[$em:meta])* $e:ident : $et:ty => $vt:ty = $init:expr ),* $(,)? }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug)]
        pub(crate) struct $store<$($g,)* const N: usize> {
            $( $(#[$fm])* pub(crate) $f: heapless::Vec<$t, N>, )*
            $( $(#[$em])* pub(crate) $e: $et, )*
        }

        $(#[$meta])*
        ///
        /// A view of the store (see [`crate::store`]).
        pub(crate) struct $view<'a, $($g: 'a,)* A: $crate::store::Access = $crate::store::Unique> {
            $( $(#[$fm])* pub(crate) $f: A::Arr<'a, $t>, )*
            $( $(#[$em])* pub(crate) $e: A::Ref<'a, $vt>, )*
        }

        #[allow(dead_code)]
        impl<$($g: $crate::real::Real,)* const N: usize> $store<$($g,)* N> {
            pub(crate) const fn new() -> Self {
                Self { $( $f: heapless::Vec::new(), )* $( $e: $init, )* }
            }
            /// A shared view. (A store with `N = 0` has empty arrays: its
            /// views are `&[]`, constants, not the arrays' addresses and
            /// lengths read from the store; a particle-only world's empty
            /// body store then costs the views of `World::step`,
            /// `state_hash`, ... next to nothing.)
            #[inline]
            pub(crate) fn view(&self) -> $view<'_, $($g,)* $crate::store::Shared> {
                $view { $( $f: if N == 0 { &[] } else { &self.$f[..] }, )* $( $e: &self.$e, )* }
            }
            /// An exclusive view with the lengths fixed.
            #[inline]
            pub(crate) fn view_mut(&mut self) -> $view<'_, $($g,)* $crate::store::Unique> {
                $view { $( $f: if N == 0 { &mut [] } else { &mut self.$f[..] }, )* $( $e: &mut self.$e, )* }
            }
            /// An exclusive view that can change the lengths.
            #[inline]
            pub(crate) fn grow(&mut self) -> $view<'_, $($g,)* $crate::store::Grow> {
                $view { $( $f: $crate::store::GrowVec(self.$f.as_mut_view()), )* $( $e: &mut self.$e, )* }
            }
        }

        #[allow(dead_code)]
        impl<'a, $($g: $crate::real::Real,)*> $view<'a, $($g,)* $crate::store::Unique> {
            /// A shorter exclusive view of the same arrays.
            #[inline]
            pub(crate) fn reborrow(&mut self) -> $view<'_, $($g,)* $crate::store::Unique> {
                $view { $( $f: &mut *self.$f, )* $( $e: &mut *self.$e, )* }
            }
            /// A shared view of the same arrays.
            #[inline]
            pub(crate) fn shared(&self) -> $view<'_, $($g,)* $crate::store::Shared> {
                $view { $( $f: &*self.$f, )* $( $e: &*self.$e, )* }
            }
        }

        #[allow(dead_code)]
        impl<'a, $($g: $crate::real::Real,)*> $view<'a, $($g,)* $crate::store::Grow> {
            /// Empties every array (the extras are left as they are). An
            /// array without capacity is always empty: skipped (inlined for a
            /// store with `N = 0`, the whole call folds away).
            pub(crate) fn clear_arrays(&mut self) {
                $( if self.$f.capacity() != 0 { self.$f.clear(); } )*
            }
            /// The same arrays with their lengths fixed.
            #[inline]
            pub(crate) fn unique(&mut self) -> $view<'_, $($g,)* $crate::store::Unique> {
                $view { $( $f: &mut self.$f[..], )* $( $e: &mut *self.$e, )* }
            }
        }
    };
}
pub(crate) use soa;
