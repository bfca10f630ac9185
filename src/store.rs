//! Storage and views: the solver is generic over the scalar only.
//!
//! A [`crate::World`] owns fixed-capacity arrays (`heapless::Vec<T, N>`, one
//! per field of each structure-of-arrays store). The solver never sees a
//! capacity: every stage works on *views* of those arrays
//! (`heapless::VecView<T>`, whose capacity is a run-time value), so any
//! number of world shapes of one scalar link one copy of the solver.
//!
//! A view borrows its arrays either shared ([`Shared`], for the `&self`
//! API: state hash, snapshot, queries) or exclusively ([`Unique`], for
//! everything that writes), chosen by the [`Access`] marker; code that only
//! reads is generic over the marker.

use core::ops::Deref;

/// How a view borrows its store: `&'a T` ([`Shared`]) or `&'a mut T`
/// ([`Unique`]).
pub(crate) trait Access {
    /// The reference type of a borrowed field.
    type Ref<'a, T: ?Sized + 'a>: Deref<Target = T>;
}

/// Shared borrow (`&self` methods).
pub(crate) enum Shared {}
/// Exclusive borrow (`&mut self` methods).
pub(crate) enum Unique {}

impl Access for Shared {
    type Ref<'a, T: ?Sized + 'a> = &'a T;
}
impl Access for Unique {
    type Ref<'a, T: ?Sized + 'a> = &'a mut T;
}

/// Declares a structure-of-arrays store and its view.
///
/// `struct View / Store<..> { field: T, .. } extra { name: T => V = init, .. }`
/// gives `Store<.., const N: usize>` with a `heapless::Vec<T, N>` per field
/// plus the `extra` values (of type `T`, which may name `N`), a `const fn
/// new()`, and `View<'a, .., A>` with `A::Ref<'a, VecView<T>>` per field and
/// `A::Ref<'a, V>` per extra (`V` = `T`, or `[X]` for an extra `[X; N]`), made by
/// `Store::view` / `Store::view_mut` (and `View::reborrow` for a shorter
/// exclusive view).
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
            $( $(#[$fm])* pub(crate) $f: A::Ref<'a, heapless::VecView<$t>>, )*
            $( $(#[$em])* pub(crate) $e: A::Ref<'a, $vt>, )*
        }

        #[allow(dead_code)]
        impl<$($g: $crate::real::Real,)* const N: usize> $store<$($g,)* N> {
            pub(crate) const fn new() -> Self {
                Self { $( $f: heapless::Vec::new(), )* $( $e: $init, )* }
            }
            /// A shared view.
            #[inline]
            pub(crate) fn view(&self) -> $view<'_, $($g,)* $crate::store::Shared> {
                $view { $( $f: self.$f.as_view(), )* $( $e: &self.$e, )* }
            }
            /// An exclusive view.
            #[inline]
            pub(crate) fn view_mut(&mut self) -> $view<'_, $($g,)* $crate::store::Unique> {
                $view { $( $f: self.$f.as_mut_view(), )* $( $e: &mut self.$e, )* }
            }
        }

        #[allow(dead_code)]
        impl<'a, $($g: $crate::real::Real,)*> $view<'a, $($g,)* $crate::store::Unique> {
            /// A shorter exclusive view of the same arrays.
            #[inline]
            pub(crate) fn reborrow(&mut self) -> $view<'_, $($g,)* $crate::store::Unique> {
                $view { $( $f: &mut *self.$f, )* $( $e: &mut *self.$e, )* }
            }
            /// Empties every array (the extras are left as they are).
            pub(crate) fn clear_arrays(&mut self) {
                $( self.$f.clear(); )*
            }
            /// A shared view of the same arrays.
            #[inline]
            pub(crate) fn shared(&self) -> $view<'_, $($g,)* $crate::store::Shared> {
                $view { $( $f: &*self.$f, )* $( $e: &*self.$e, )* }
            }
        }
    };
}
pub(crate) use soa;
