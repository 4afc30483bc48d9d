//! A fixed-capacity list of `Copy` values whose unused capacity is never written: a grating's
//! orders are kept in arrays of [`super::grating_orders::MAX_ORDERS`] = 65 entries, of which a
//! grating typically fills 7, and zeroing the rest at every construction cost more than filling them.

use std::mem::MaybeUninit;

/// The first `len` of `CAP` slots, initialised; the rest never read.
#[derive(Clone, Copy)]
pub struct Prefix<T: Copy, const CAP: usize> {
    len: usize,
    data: [MaybeUninit<T>; CAP],
}

impl<T: Copy, const CAP: usize> Prefix<T, CAP> {
    pub const fn new() -> Self {
        Prefix {
            len: 0,
            data: [MaybeUninit::uninit(); CAP],
        }
    }

    /// Appends `v`; panics when full (a caller's bound was wrong).
    #[inline]
    pub fn push(&mut self, v: T) {
        assert!(self.len < CAP, "Prefix of {CAP} is full");
        self.data[self.len] = MaybeUninit::new(v);
        self.len += 1;
    }

    /// Empties the list (its capacity is left as it is).
    #[inline]
    pub fn clear(&mut self) {
        self.len = 0;
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[inline]
    pub fn as_slice(&self) -> &[T] {
        // SAFETY: the first `len` slots were written by `push` (and `len` ≤ CAP).
        unsafe { std::slice::from_raw_parts(self.data.as_ptr().cast::<T>(), self.len) }
    }

    #[inline]
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        // SAFETY: as in `as_slice`.
        unsafe { std::slice::from_raw_parts_mut(self.data.as_mut_ptr().cast::<T>(), self.len) }
    }
}

impl<T: Copy, const CAP: usize> Default for Prefix<T, CAP> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Copy + std::fmt::Debug, const CAP: usize> std::fmt::Debug for Prefix<T, CAP> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl<T: Copy + PartialEq, const CAP: usize> PartialEq for Prefix<T, CAP> {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_what_was_pushed_and_compares_by_it() {
        let mut a = Prefix::<f64, 4>::new();
        assert!(a.is_empty());
        a.push(1.5);
        a.push(-2.0);
        assert_eq!(a.as_slice(), &[1.5, -2.0]);
        a.as_mut_slice()[1] = 3.0;
        let mut b = Prefix::<f64, 4>::new();
        b.push(1.5);
        assert_ne!(a, b);
        b.push(3.0);
        assert_eq!(a, b);
        assert_eq!(format!("{a:?}"), "[1.5, 3.0]");
    }

    #[test]
    #[should_panic(expected = "full")]
    fn pushing_past_the_capacity_panics() {
        let mut a = Prefix::<u8, 1>::new();
        a.push(1);
        a.push(2);
    }
}
