//! A one-entry memo: the value for the last key asked for. The beams (or Stokes vectors) of one
//! vertex are scattered one wavelength after another, and much of what each needs depends on the
//! wavelength only through a material constant (an index η) or not at all (the event's frames):
//! for a material without dispersion it is found for the first wavelength and reused, bit for bit,
//! by the others.

/// The value of the last key asked for ([`Last::get_or`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Last<K, V> {
    entry: Option<(K, V)>,
}

impl<K, V> Default for Last<K, V> {
    fn default() -> Self {
        Self { entry: None }
    }
}

impl<K: PartialEq, V> Last<K, V> {
    /// The value kept for `key`, else `find()` kept for it.
    #[inline]
    pub(super) fn get_or(&mut self, key: K, find: impl FnOnce() -> V) -> &V {
        if !matches!(&self.entry, Some((k, _)) if *k == key) {
            self.entry = None;
        }
        &self.entry.get_or_insert_with(|| (key, find())).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_once_per_run_of_equal_keys() {
        let mut last = Last::default();
        let mut found = 0;
        for (key, want) in [(1, 10), (1, 10), (2, 20), (2, 20), (1, 10)] {
            let v = *last.get_or(key, || {
                found += 1;
                key * 10
            });
            assert_eq!(v, want);
        }
        assert_eq!(found, 3);
        // A key that equals nothing (NaN) is found every time.
        let mut nan = Last::default();
        let mut calls = 0;
        for _ in 0..2 {
            nan.get_or(f64::NAN, || calls += 1);
        }
        assert_eq!(calls, 2);
    }
}
