//! The BVH's large arrays in memory that the kernel is asked to back with transparent huge
//! pages (2 MB), as Embree asks for its own BVH (`madvise(MADV_HUGEPAGE)` in its allocator).
//! Random rays over a mesh far larger than the cache miss the TLB at nearly every node or
//! packet when those sit in 4 KB pages; one 2 MB page covers 8 192 nodes. Only advice: where
//! huge pages are off (`/sys/kernel/mm/transparent_hugepage/enabled` is `never`), on other
//! systems, or for arrays smaller than two huge pages, nothing changes, and the contents never
//! change either way.

/// Bytes in one transparent huge page (x86-64 and most Linux targets).
const HUGE_PAGE: usize = 2 << 20;

/// `v`, moved into a fresh allocation advised for huge pages before the move writes it (the
/// kernel backs memory when it is first touched; memory the allocator hands back already
/// touched keeps its pages), when it is at least two huge pages long (so it holds at least one
/// whole aligned huge page); else `v` itself. The move copies the array once, at build time.
/// The advice stays on the memory after the array is freed, which only means that memory may
/// be backed by huge pages later too.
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

/// Ask for huge pages over the whole aligned huge pages of `[start, start + bytes)`; the range
/// advised and whether the kernel took the advice, if the range holds one.
#[cfg(target_os = "linux")]
fn advise_huge(start: *mut u8, bytes: usize) -> Option<(usize, usize, bool)> {
    let begin = (start as usize).next_multiple_of(HUGE_PAGE);
    let end = (start as usize + bytes) / HUGE_PAGE * HUGE_PAGE;
    if end <= begin {
        return None;
    }
    // SAFETY: `[begin, end)` lies inside one live allocation of at least `bytes` bytes from
    // `start` (the caller's fresh `Vec` capacity), and is page-aligned. The advice changes how
    // the kernel backs the pages, never their contents; an error (huge pages not built into
    // the kernel) only means the advice is not taken.
    let done =
        unsafe { libc::madvise(begin as *mut libc::c_void, end - begin, libc::MADV_HUGEPAGE) == 0 };
    Some((begin, end, done))
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_start: *mut u8, _bytes: usize) -> Option<(usize, usize, bool)> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The move keeps every element, and small arrays stay where they are.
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

    /// The range advised is whole aligned huge pages inside the allocation, and (where the
    /// kernel took the advice) the mapping that holds it carries the huge-page flag (`hg` in
    /// `/proc/self/smaps`).
    #[cfg(target_os = "linux")]
    #[test]
    fn the_advice_covers_whole_huge_pages_inside_the_allocation() {
        let bytes = 5 * HUGE_PAGE + 12_345;
        let mut v: Vec<u8> = Vec::with_capacity(bytes);
        let start = v.as_mut_ptr() as usize;
        let (begin, end, done) = advise_huge(v.as_mut_ptr(), bytes).expect("5 huge pages long");
        assert!(begin >= start && end <= start + bytes && end - begin >= 4 * HUGE_PAGE);
        assert_eq!((begin % HUGE_PAGE, end % HUGE_PAGE), (0, 0));
        assert!(advise_huge(v.as_mut_ptr(), HUGE_PAGE / 2).is_none());
        if !done {
            eprintln!("the kernel did not take the advice (no transparent huge pages)");
            return;
        }
        let smaps = std::fs::read_to_string("/proc/self/smaps").expect("/proc/self/smaps");
        let mut inside = false;
        let mut flagged = false;
        for line in smaps.lines() {
            let range = line.split(' ').next().and_then(|r| r.split_once('-'));
            if let Some((lo, hi)) = range
                && let (Ok(lo), Ok(hi)) =
                    (usize::from_str_radix(lo, 16), usize::from_str_radix(hi, 16))
            {
                inside = lo <= begin && begin < hi;
            } else if inside && let Some(flags) = line.strip_prefix("VmFlags:") {
                flagged = flags.split_whitespace().any(|f| f == "hg");
                break;
            }
        }
        assert!(flagged, "the mapping at {begin:#x} has no `hg` flag");
    }
}
