//! shoal-env: filled by later work.
