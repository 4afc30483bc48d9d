//! Transparent huge pages for the large arrays that incoherent traversal reads at random (BVH
//! nodes, leaf slots).
//!
//! With 4 KiB pages the 1M-triangle bench scene's traversal data spans some 20 000 pages, far more
//! than a core's TLB holds, so most node and leaf fetches also miss the TLB and walk the page
//! tables. Linux backs memory with 2 MiB pages where it is asked to (`madvise(MADV_HUGEPAGE)`;
//! the default `transparent_hugepage/enabled` is `madvise`), if it is asked before the pages are
//! first written. On that scene this made closest-hit rays 13 % faster (see the commit). It is a
//! hint that changes no data: the call's result is ignored, and other systems get plain vectors.

/// Allocations below this size are left alone (they span few pages; a huge page would be mostly
/// empty).
const FROM_BYTES: usize = 4 << 20;

/// An empty vector with room for `n` items, whose whole 2 MiB pages are to be huge pages.
pub(crate) fn vec<T>(n: usize) -> Vec<T> {
    let v = Vec::with_capacity(n);
    advise(v.as_ptr() as usize, v.capacity() * std::mem::size_of::<T>());
    v
}

#[cfg(target_os = "linux")]
fn advise(start: usize, len: usize) {
    const HUGE: usize = 2 << 20;
    if len < FROM_BYTES {
        return;
    }
    // The whole huge pages inside the allocation (madvise needs a page-aligned start).
    let (lo, hi) = (start.next_multiple_of(HUGE), (start + len) / HUGE * HUGE);
    if hi > lo {
        // SAFETY: the range lies inside an allocation this process owns; MADV_HUGEPAGE only
        // changes how its pages are backed, never their contents.
        unsafe { libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE) };
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_start: usize, _len: usize) {
    let _ = FROM_BYTES;
}

#[cfg(test)]
mod tests {
    /// A large vector comes back empty with its capacity, and is usable.
    #[test]
    fn huge_vectors_are_ordinary_vectors() {
        let mut v: Vec<u64> = super::vec(3 << 20);
        assert!(v.is_empty() && v.capacity() >= 3 << 20);
        v.extend(0..3 << 20);
        assert_eq!(v[12345], 12345);
        let small: Vec<u8> = super::vec(10);
        assert!(small.capacity() >= 10);
    }
}
