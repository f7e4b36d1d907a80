//! liquidfun's float helpers, reproduced bit for bit because the reference traces depend on them.

/// `b2InvSqrt`: the Quake fast inverse square root with one Newton step. It under-estimates by up
/// to ~1.75e-3, which is why lattice-neighbour weights are 0.250855 instead of 0.25, and it maps 0
/// to a finite 1.98e19 so coincident particles get weight exactly 1 and normal (0, 0).
#[inline]
pub fn inv_sqrt(x: f32) -> f32 {
    let xhalf = 0.5 * x;
    let i = 0x5f37_59df_i32.wrapping_sub((x.to_bits() as i32) >> 1);
    let y = f32::from_bits(i as u32);
    y * (1.5 - xhalf * y * y)
}

/// `b2Max(a, b)`: `a > b ? a : b` (one `maxss`; unlike `f32::max` it does not special-case NaN,
/// which keeps the damping chain short and matches liquidfun even for NaN inputs).
#[inline(always)]
pub fn b2_max(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// `b2Min(a, b)`: `a < b ? a : b`.
#[inline(always)]
pub fn b2_min(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_weight_matches_liquidfun() {
        // Two particles one stride (0.1875 m) apart with d = 0.25 m: liquidfun reports 0.250855.
        let q = 0.1875f32 * 0.1875;
        let w = 1.0 - q * inv_sqrt(q) * (1.0 / 0.25);
        assert!((w - 0.250855).abs() < 1e-6, "w = {w}");
    }

    #[test]
    fn zero_gives_finite_huge_value() {
        let y = inv_sqrt(0.0);
        assert!(y.is_finite() && y > 1e19);
        assert_eq!(1.0 - 0.0 * y * 4.0, 1.0);
    }
}
