//! The data the constraint solvers work on during one step (Box2D 2.3's `b2TimeStep`,
//! `b2Position`, `b2Velocity`, `b2SolverData`), shared by the contact solver and the joints.

use glam::Vec2;

/// Parameters of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStep {
    /// Time step, s.
    pub dt: f32,
    /// Inverse time step, 1/s (0 when `dt` is 0).
    pub inv_dt: f32,
    /// `dt` of this step over `dt` of the previous one (0 on the first step), scales warm starts.
    pub dt_ratio: f32,
    /// Velocity iterations.
    pub velocity_iterations: u32,
    /// Position iterations.
    pub position_iterations: u32,
    /// Whether accumulated impulses of the last step seed this one.
    pub warm_starting: bool,
}

/// Position of a body's centre of mass during the solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Position {
    /// Centre of mass, world frame, m.
    pub c: Vec2,
    /// Angle, rad.
    pub a: f32,
}

/// Velocity of a body during the solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Velocity {
    /// Linear velocity of the centre of mass, m/s.
    pub v: Vec2,
    /// Angular velocity, rad/s.
    pub w: f32,
}

/// Positions and velocities of the bodies being solved, indexed by [`SolverBody::index`].
pub struct SolverData<'a> {
    /// The step.
    pub step: TimeStep,
    /// Body positions.
    pub positions: &'a mut [Position],
    /// Body velocities.
    pub velocities: &'a mut [Velocity],
}

/// What a constraint needs to know of a body it acts on, captured when the step starts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolverBody {
    /// Index into [`SolverData::positions`] and [`SolverData::velocities`].
    pub index: usize,
    /// Centre of mass in the body frame, m.
    pub local_center: Vec2,
    /// Inverse mass, 1/kg (0 for static and kinematic bodies).
    pub inv_mass: f32,
    /// Inverse rotational inertia about the centre of mass, 1/(kg m²) (0 when fixed).
    pub inv_i: f32,
}
