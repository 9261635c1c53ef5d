//! What [`super::SeaColour`] keeps when it takes a new scene: every program, target and table
//! is built from inputs it states, and the pipeline built for the new scene shares it with the
//! one it replaces while those inputs are equal (a program whose `#define`s are the same, a
//! target of the same size, a table of the same water and directions).
use std::ops::Deref;
use std::rc::Rc;

/// A value and the inputs it was built from.
pub(super) struct Kept<K, T> {
    inputs: K,
    value: Rc<T>,
}

impl<K: PartialEq, T> Kept<K, T> {
    /// `old`'s value where it was built from `inputs`, else `build(&inputs)`.
    pub(super) fn reuse<E>(
        old: Option<&Kept<K, T>>,
        inputs: K,
        build: impl FnOnce(&K) -> Result<T, E>,
    ) -> Result<Kept<K, T>, E> {
        let value = match old {
            Some(o) if o.inputs == inputs => o.value.clone(),
            _ => Rc::new(build(&inputs)?),
        };
        Ok(Kept { inputs, value })
    }
}

impl<K, T> Deref for Kept<K, T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.value
    }
}
