//! Loops over a mesh's triangles or vertices: on rayon's pool for large meshes, on the calling
//! thread for small ones, where handing the work to the pool costs more than doing it (a scene may
//! hold thousands of small meshes). The items are independent and the results keep their order,
//! so the output is the same either way, for any number of threads.

use rayon::prelude::*;

/// Below this many items a loop runs on the calling thread.
const SEQUENTIAL_BELOW: usize = 1 << 13;

/// `out.extend(items.iter().map(f))`.
pub(crate) fn extend<S: Sync, T: Send>(
    out: &mut Vec<T>,
    items: &[S],
    f: impl Fn(&S) -> T + Sync + Send,
) {
    if items.len() < SEQUENTIAL_BELOW {
        out.extend(items.iter().map(f));
    } else {
        out.par_extend(items.par_iter().map(f));
    }
}

/// `items.iter().map(f).collect()`, into a vector whose large pages are huge pages
/// ([`crate::huge`]: mesh positions and normals are read at random for hit records).
pub(crate) fn map<S: Sync, T: Send>(items: &[S], f: impl Fn(&S) -> T + Sync + Send) -> Vec<T> {
    let mut out = crate::huge::vec(items.len());
    extend(&mut out, items, f);
    out
}

/// `items.iter().map(f).unzip()`, into vectors whose large pages are huge pages
/// ([`crate::huge`]): the leaf slots, which traversal reads at random.
pub(crate) fn unzip_huge<S: Sync, A: Send, B: Send>(
    items: &[S],
    f: impl Fn(&S) -> (A, B) + Sync + Send,
) -> (Vec<A>, Vec<B>) {
    let (mut a, mut b) = (crate::huge::vec(items.len()), crate::huge::vec(items.len()));
    if items.len() < SEQUENTIAL_BELOW {
        for (x, y) in items.iter().map(f) {
            a.push(x);
            b.push(y);
        }
    } else {
        // Into the vectors' own allocations (rayon reuses them when they are large enough).
        items.par_iter().map(f).unzip_into_vecs(&mut a, &mut b);
    }
    (a, b)
}

/// `items.iter().copied().filter(keep).collect()`.
pub(crate) fn filter<T: Copy + Send + Sync>(
    items: &[T],
    keep: impl Fn(&T) -> bool + Sync + Send,
) -> Vec<T> {
    if items.len() < SEQUENTIAL_BELOW {
        items.iter().copied().filter(keep).collect()
    } else {
        items.par_iter().copied().filter(keep).collect()
    }
}

/// `items.iter_mut().for_each(f)`.
pub(crate) fn for_each_mut<T: Send>(items: &mut [T], f: impl Fn(&mut T) + Sync + Send) {
    if items.len() < SEQUENTIAL_BELOW {
        items.iter_mut().for_each(f);
    } else {
        items.par_iter_mut().for_each(f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both sides of the size threshold give what the sequential loops give, in order.
    #[test]
    fn results_keep_their_order_on_both_sides_of_the_threshold() {
        for n in [0, 5, SEQUENTIAL_BELOW + 1001] {
            let items: Vec<u64> = (0..n as u64).map(|i| i * 7919 % 1013).collect();
            let f = |x: &u64| x * 3 + 1;
            let expected: Vec<u64> = items.iter().map(f).collect();
            assert_eq!(map(&items, f), expected);
            let mut out = vec![42];
            extend(&mut out, &items, f);
            assert_eq!(out[1..], expected[..]);
            let (a, b) = unzip_huge(&items, |x| (*x, f(x)));
            assert_eq!((a.as_slice(), b), (items.as_slice(), expected.clone()));
            let odd: Vec<u64> = items.iter().copied().filter(|x| x % 2 == 1).collect();
            assert_eq!(filter(&items, |x| x % 2 == 1), odd);
            let mut m = items.clone();
            for_each_mut(&mut m, |x| *x = f(x));
            assert_eq!(m, expected);
        }
    }
}
