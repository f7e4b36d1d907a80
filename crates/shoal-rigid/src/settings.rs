//! Box2D 2.3.0 tuning constants (`b2Settings.h`), SI units.

/// Collision and constraint tolerance, m.
pub const LINEAR_SLOP: f32 = 0.005;
/// Angular tolerance, rad (2 degrees).
pub const ANGULAR_SLOP: f32 = 2.0 / 180.0 * std::f32::consts::PI;
/// Skin radius of polygons and edges, m.
pub const POLYGON_RADIUS: f32 = 2.0 * LINEAR_SLOP;
/// Maximum number of vertices of a convex polygon.
pub const MAX_POLYGON_VERTICES: usize = 8;
/// Fattening of broad-phase AABBs, m.
pub const AABB_EXTENSION: f32 = 0.1;
/// Predictive multiplier of broad-phase AABB displacement.
pub const AABB_MULTIPLIER: f32 = 2.0;
/// Relative velocity below which collisions are inelastic, m/s.
pub const VELOCITY_THRESHOLD: f32 = 1.0;
/// Largest position correction per position iteration, m.
pub const MAX_LINEAR_CORRECTION: f32 = 0.2;
/// Largest angular correction per position iteration, rad (8 degrees).
pub const MAX_ANGULAR_CORRECTION: f32 = 8.0 / 180.0 * std::f32::consts::PI;
/// Largest translation per step, m.
pub const MAX_TRANSLATION: f32 = 2.0;
/// Largest rotation per step, rad.
pub const MAX_ROTATION: f32 = 0.5 * std::f32::consts::PI;
/// Position-correction fraction of the contact solver.
pub const BAUMGARTE: f32 = 0.2;
/// Position-correction fraction of the time-of-impact solver.
pub const TOI_BAUMGARTE: f32 = 0.75;
/// Time a body must be still before sleeping, s.
pub const TIME_TO_SLEEP: f32 = 0.5;
/// Linear speed below which a body may sleep, m/s.
pub const LINEAR_SLEEP_TOLERANCE: f32 = 0.01;
/// Angular speed below which a body may sleep, rad/s (2 degrees/s).
pub const ANGULAR_SLEEP_TOLERANCE: f32 = 2.0 / 180.0 * std::f32::consts::PI;
/// Points in a contact manifold.
pub const MAX_MANIFOLD_POINTS: usize = 2;
