//! Narrow-phase tests (hand-checked cases).
