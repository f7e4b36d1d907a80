//! shoal-swimmers: filled by later work.
