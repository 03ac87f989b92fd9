//! The BVH's large arrays in memory that the kernel is asked to back with transparent huge
//! pages (2 MB), as Embree asks for its own BVH (`madvise(MADV_HUGEPAGE)` in its allocator).
//! Random rays over a mesh far larger than the cache miss the TLB at nearly every node or
//! packet when those sit in 4 KB pages; one 2 MB page covers 8 192 nodes. Only advice: where
//! huge pages are off (`/sys/kernel/mm/transparent_hugepage/enabled` is `never`), on other
//! systems, or for arrays smaller than one huge page, the array is left as it is, and the
//! contents never change either way.

/// Bytes in one transparent huge page (x86-64 and most Linux targets).
const HUGE_PAGE: usize = 2 << 20;

/// `v`, moved into fresh memory advised for huge pages before it is first written (the kernel
/// backs memory on first touch), when it spans at least one whole aligned huge page; else `v`
/// itself. The move copies the array once, at build time.
pub(crate) fn in_huge_pages<T: Clone>(v: Vec<T>) -> Vec<T> {
    let bytes = std::mem::size_of_val(v.as_slice());
    if !cfg!(target_os = "linux") || bytes < 2 * HUGE_PAGE {
        return v;
    }
    let mut out: Vec<T> = Vec::with_capacity(v.len());
    advise_huge(out.as_mut_ptr().cast::<u8>(), bytes);
    out.extend_from_slice(&v);
    out
}

/// Ask for huge pages over the whole aligned huge pages of `[start, start + bytes)`.
#[cfg(target_os = "linux")]
fn advise_huge(start: *mut u8, bytes: usize) {
    let begin = (start as usize).next_multiple_of(HUGE_PAGE);
    let end = (start as usize + bytes) / HUGE_PAGE * HUGE_PAGE;
    if end > begin {
        // SAFETY: `[begin, end)` lies inside one live allocation of at least `bytes` bytes
        // from `start` (the caller's fresh `Vec` capacity), and is page-aligned. The advice
        // changes how the kernel backs the pages, never their contents; an error (huge pages
        // off, an old kernel) only means the advice is not taken, so it is ignored.
        unsafe {
            libc::madvise(begin as *mut libc::c_void, end - begin, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_start: *mut u8, _bytes: usize) {}

#[cfg(test)]
mod tests {
    use super::*;

    /// The move keeps every element, small arrays stay where they are, and a large one (on
    /// Linux) lands in a new allocation.
    #[test]
    fn moving_into_huge_pages_keeps_the_contents() {
        let small: Vec<u32> = (0..1000).collect();
        let at = small.as_ptr();
        let small = in_huge_pages(small);
        assert_eq!(small.as_ptr(), at);
        assert!(small.iter().enumerate().all(|(i, &x)| x == i as u32));
        let large: Vec<u64> = (0..(3 * HUGE_PAGE / 8) as u64).map(|i| i * 7).collect();
        let at = large.as_ptr();
        let large = in_huge_pages(large);
        assert_eq!(large.len(), 3 * HUGE_PAGE / 8);
        assert!(large.iter().enumerate().all(|(i, &x)| x == i as u64 * 7));
        assert_eq!(large.as_ptr() != at, cfg!(target_os = "linux"));
    }
}
