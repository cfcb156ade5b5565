//! The left-pack permutation table shared by every token's [`super::Simd::pack_order`].

/// For each 8-bit mask, the lanes whose bit is set, in order, one byte each, then zeros:
/// the permutation that packs the kept lanes of a vector to its front.
pub(super) static PACK: [u64; 256] = {
    let mut t = [0u64; 256];
    let mut m = 0;
    while m < 256 {
        let (mut v, mut k, mut l) = (0u64, 0, 0);
        while l < 8 {
            if m & (1 << l) != 0 {
                v |= (l as u64) << (8 * k);
                k += 1;
            }
            l += 1;
        }
        t[m] = v;
        m += 1;
    }
    t
};
