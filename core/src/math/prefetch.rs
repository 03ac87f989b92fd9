//! Software prefetch: start loading a value into the cache before it is read (traversal's
//! next boxes, a batch's next queries read out of order). A hint with no observable effect
//! but time; on other architectures it does nothing.

/// Start loading every cache line `value` spans: one prefetch every 64 bytes from its first
/// byte, and one of its last byte when the value is not a whole number of aligned lines (so a
/// 48-byte query straddling two lines gets both).
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        const LINE: usize = 64;
        let p = value as *const T as *const i8;
        let size = std::mem::size_of::<T>();
        let mut off = 0;
        while off < size {
            // SAFETY: a prefetch never faults, and the address is inside the live value.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(off)) };
            off += LINE;
        }
        if size > 0 && !(std::mem::align_of::<T>() >= LINE && size.is_multiple_of(LINE)) {
            // SAFETY: as above; the value's last byte.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(size - 1)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
