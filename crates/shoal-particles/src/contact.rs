//! The particle–particle contact record, shared by the search, the stages and the SIMD damping.

use glam::Vec2;

/// A particle–particle contact. `a` precedes `b` in key order; `normal` points from `a` to `b`.
/// `repr(C)`: the AVX-512 search writes whole records (`search/avx512.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Contact {
    /// Slot of the first particle.
    pub a: u32,
    /// Slot of the second particle.
    pub b: u32,
    /// `1 - distance/d`, with liquidfun's fast inverse square root.
    pub weight: f32,
    /// `(p_b - p_a) · b2InvSqrt(|p_b - p_a|²)` (not exactly unit length; zero for twins).
    pub normal: Vec2,
}
