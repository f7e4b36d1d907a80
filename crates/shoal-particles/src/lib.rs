//! shoal-particles: filled by later work.
