//! Narrow-phase manifolds and the broad phase.

pub mod manifold;

pub use manifold::{
    ContactFeature, FeatureType, Manifold, ManifoldPoint, ManifoldType, WorldManifold,
};
