//! Joint definitions (Box2D 2.3.0's `b2*JointDef`): plain data, validated when the joint is made.
//!
//! Local anchors are relative to the body origin, as in Box2D; the solver subtracts the centre
//! of mass itself.

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::error::{
    check_finite, check_finite_vec, check_max_force, check_non_negative, invalid, RigidResult,
};
use crate::handle::BodyHandle;
use crate::math::Transform;

/// A distance joint: keeps two anchor points at a fixed distance, rigidly or as a damped spring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DistanceJointDef {
    /// First body.
    pub body_a: BodyHandle,
    /// Second body.
    pub body_b: BodyHandle,
    /// Anchor on body A relative to its origin, m.
    pub local_anchor_a: Vec2,
    /// Anchor on body B relative to its origin, m.
    pub local_anchor_b: Vec2,
    /// Rest length, m.
    pub length: f32,
    /// Spring natural frequency, Hz (0 = rigid rod).
    pub frequency_hz: f32,
    /// Damping ratio (1 = critical).
    pub damping_ratio: f32,
    /// Largest force the joint may apply along its line, N (> 0; infinite = no limit, as in
    /// Box2D). A shoal extension, not in Box2D 2.3: the accumulated impulse of a step is
    /// clamped to ±`max_force`·dt, as Box2D clamps a motor's. A finite limit makes the joint an
    /// actuator of bounded strength, which can no longer push off an obstacle with whatever
    /// force it takes to reach its rest length.
    #[serde(
        default = "unlimited_force",
        skip_serializing_if = "is_unlimited_force"
    )]
    pub max_force: f32,
    /// Whether the two bodies may collide with each other.
    pub collide_connected: bool,
}

/// The default [`DistanceJointDef::max_force`]: no limit.
pub fn unlimited_force() -> f32 {
    f32::INFINITY
}

/// Whether `max_force` is the default, no limit (such a field is left out when written, as
/// scenario files hold finite numbers only).
pub fn is_unlimited_force(max_force: &f32) -> bool {
    *max_force == f32::INFINITY
}

impl DistanceJointDef {
    /// Box2D's defaults: anchors at the origins, rest length 1 m, rigid, no damping.
    pub fn new(body_a: BodyHandle, body_b: BodyHandle) -> Self {
        DistanceJointDef {
            body_a,
            body_b,
            local_anchor_a: Vec2::ZERO,
            local_anchor_b: Vec2::ZERO,
            length: 1.0,
            frequency_hz: 0.0,
            damping_ratio: 0.0,
            max_force: f32::INFINITY,
            collide_connected: false,
        }
    }

    /// Joins world points `anchor_a` on A and `anchor_b` on B (m), with their current distance
    /// as rest length (`b2DistanceJointDef::Initialize`).
    pub fn initialize(
        body_a: BodyHandle,
        xf_a: &Transform,
        body_b: BodyHandle,
        xf_b: &Transform,
        anchor_a: Vec2,
        anchor_b: Vec2,
    ) -> Self {
        DistanceJointDef {
            local_anchor_a: xf_a.apply_inv(anchor_a),
            local_anchor_b: xf_b.apply_inv(anchor_b),
            length: (anchor_b - anchor_a).length(),
            ..DistanceJointDef::new(body_a, body_b)
        }
    }

    fn validate(&self) -> RigidResult<()> {
        check_finite_vec("DistanceJointDef.local_anchor_a", self.local_anchor_a)?;
        check_finite_vec("DistanceJointDef.local_anchor_b", self.local_anchor_b)?;
        check_non_negative("DistanceJointDef.length", self.length)?;
        check_non_negative("DistanceJointDef.frequency_hz", self.frequency_hz)?;
        check_non_negative("DistanceJointDef.damping_ratio", self.damping_ratio)?;
        check_max_force("DistanceJointDef.max_force", self.max_force)
    }
}

/// A revolute joint: a shared point about which the bodies turn, with optional angle limits and
/// a motor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RevoluteJointDef {
    /// First body.
    pub body_a: BodyHandle,
    /// Second body.
    pub body_b: BodyHandle,
    /// Anchor on body A relative to its origin, m.
    pub local_anchor_a: Vec2,
    /// Anchor on body B relative to its origin, m.
    pub local_anchor_b: Vec2,
    /// Angle of B minus angle of A at which the joint angle is zero, rad.
    pub reference_angle: f32,
    /// Whether the angle limits act.
    pub enable_limit: bool,
    /// Lower joint angle, rad.
    pub lower_angle: f32,
    /// Upper joint angle, rad.
    pub upper_angle: f32,
    /// Whether the motor acts.
    pub enable_motor: bool,
    /// Target relative angular speed of the motor, rad/s.
    pub motor_speed: f32,
    /// Largest torque the motor may apply, N m.
    pub max_motor_torque: f32,
    /// Whether the two bodies may collide with each other.
    pub collide_connected: bool,
}

impl RevoluteJointDef {
    /// Box2D's defaults: anchors at the origins, no limit, no motor.
    pub fn new(body_a: BodyHandle, body_b: BodyHandle) -> Self {
        RevoluteJointDef {
            body_a,
            body_b,
            local_anchor_a: Vec2::ZERO,
            local_anchor_b: Vec2::ZERO,
            reference_angle: 0.0,
            enable_limit: false,
            lower_angle: 0.0,
            upper_angle: 0.0,
            enable_motor: false,
            motor_speed: 0.0,
            max_motor_torque: 0.0,
            collide_connected: false,
        }
    }

    /// Joins the bodies at world point `anchor` (m); `angle_a`, `angle_b` are the bodies'
    /// current angles (rad, unwrapped as the body stores them) and set the reference angle
    /// (`b2RevoluteJointDef::Initialize`).
    pub fn initialize(
        body_a: BodyHandle,
        xf_a: &Transform,
        angle_a: f32,
        body_b: BodyHandle,
        xf_b: &Transform,
        angle_b: f32,
        anchor: Vec2,
    ) -> Self {
        RevoluteJointDef {
            local_anchor_a: xf_a.apply_inv(anchor),
            local_anchor_b: xf_b.apply_inv(anchor),
            reference_angle: angle_b - angle_a,
            ..RevoluteJointDef::new(body_a, body_b)
        }
    }

    fn validate(&self) -> RigidResult<()> {
        check_finite_vec("RevoluteJointDef.local_anchor_a", self.local_anchor_a)?;
        check_finite_vec("RevoluteJointDef.local_anchor_b", self.local_anchor_b)?;
        check_finite("RevoluteJointDef.reference_angle", self.reference_angle)?;
        check_finite("RevoluteJointDef.lower_angle", self.lower_angle)?;
        check_finite("RevoluteJointDef.upper_angle", self.upper_angle)?;
        check_limits(
            "RevoluteJointDef.lower_angle",
            self.lower_angle,
            self.upper_angle,
            "must be <= upper_angle",
        )?;
        check_finite("RevoluteJointDef.motor_speed", self.motor_speed)?;
        check_non_negative("RevoluteJointDef.max_motor_torque", self.max_motor_torque)
    }
}

/// A prismatic joint: B slides along an axis fixed in A without relative rotation, with
/// optional translation limits and a motor. Frictionless unless the motor is enabled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrismaticJointDef {
    /// First body.
    pub body_a: BodyHandle,
    /// Second body.
    pub body_b: BodyHandle,
    /// Anchor on body A relative to its origin, m.
    pub local_anchor_a: Vec2,
    /// Anchor on body B relative to its origin, m.
    pub local_anchor_b: Vec2,
    /// Sliding axis in body A's frame (normalised when the joint is made).
    pub local_axis_a: Vec2,
    /// Angle of B minus angle of A held by the joint, rad.
    pub reference_angle: f32,
    /// Whether the translation limits act.
    pub enable_limit: bool,
    /// Lower translation, m.
    pub lower_translation: f32,
    /// Upper translation, m.
    pub upper_translation: f32,
    /// Whether the motor acts.
    pub enable_motor: bool,
    /// Target relative speed along the axis, m/s.
    pub motor_speed: f32,
    /// Largest force the motor may apply, N.
    pub max_motor_force: f32,
    /// Whether the two bodies may collide with each other.
    pub collide_connected: bool,
}

impl PrismaticJointDef {
    /// Box2D's defaults: anchors at the origins, axis +x of A, no limit, no motor.
    pub fn new(body_a: BodyHandle, body_b: BodyHandle) -> Self {
        PrismaticJointDef {
            body_a,
            body_b,
            local_anchor_a: Vec2::ZERO,
            local_anchor_b: Vec2::ZERO,
            local_axis_a: Vec2::X,
            reference_angle: 0.0,
            enable_limit: false,
            lower_translation: 0.0,
            upper_translation: 0.0,
            enable_motor: false,
            motor_speed: 0.0,
            max_motor_force: 0.0,
            collide_connected: false,
        }
    }

    /// Joins the bodies at world point `anchor` (m) sliding along world direction `axis`;
    /// angles as in [`RevoluteJointDef::initialize`] (`b2PrismaticJointDef::Initialize`).
    #[allow(clippy::too_many_arguments)] // mirrors Box2D's Initialize, one value per body and axis
    pub fn initialize(
        body_a: BodyHandle,
        xf_a: &Transform,
        angle_a: f32,
        body_b: BodyHandle,
        xf_b: &Transform,
        angle_b: f32,
        anchor: Vec2,
        axis: Vec2,
    ) -> Self {
        PrismaticJointDef {
            local_anchor_a: xf_a.apply_inv(anchor),
            local_anchor_b: xf_b.apply_inv(anchor),
            local_axis_a: xf_a.q.apply_inv(axis),
            reference_angle: angle_b - angle_a,
            ..PrismaticJointDef::new(body_a, body_b)
        }
    }

    fn validate(&self) -> RigidResult<()> {
        check_finite_vec("PrismaticJointDef.local_anchor_a", self.local_anchor_a)?;
        check_finite_vec("PrismaticJointDef.local_anchor_b", self.local_anchor_b)?;
        check_finite_vec("PrismaticJointDef.local_axis_a", self.local_axis_a)?;
        // Box2D's Normalize leaves vectors shorter than epsilon unchanged: no usable axis.
        if self.local_axis_a.length() < f32::EPSILON {
            return Err(invalid(
                "PrismaticJointDef.local_axis_a",
                self.local_axis_a,
                "must have non-zero length",
            ));
        }
        check_finite("PrismaticJointDef.reference_angle", self.reference_angle)?;
        check_finite(
            "PrismaticJointDef.lower_translation",
            self.lower_translation,
        )?;
        check_finite(
            "PrismaticJointDef.upper_translation",
            self.upper_translation,
        )?;
        check_limits(
            "PrismaticJointDef.lower_translation",
            self.lower_translation,
            self.upper_translation,
            "must be <= upper_translation",
        )?;
        check_finite("PrismaticJointDef.motor_speed", self.motor_speed)?;
        check_non_negative("PrismaticJointDef.max_motor_force", self.max_motor_force)
    }
}

/// A weld joint: glues two bodies at a point, rigidly or with a soft angular spring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeldJointDef {
    /// First body.
    pub body_a: BodyHandle,
    /// Second body.
    pub body_b: BodyHandle,
    /// Anchor on body A relative to its origin, m.
    pub local_anchor_a: Vec2,
    /// Anchor on body B relative to its origin, m.
    pub local_anchor_b: Vec2,
    /// Angle of B minus angle of A held by the joint, rad.
    pub reference_angle: f32,
    /// Angular spring natural frequency, Hz (0 = rigid).
    pub frequency_hz: f32,
    /// Angular damping ratio (1 = critical).
    pub damping_ratio: f32,
    /// Whether the two bodies may collide with each other.
    pub collide_connected: bool,
}

impl WeldJointDef {
    /// Box2D's defaults: anchors at the origins, rigid.
    pub fn new(body_a: BodyHandle, body_b: BodyHandle) -> Self {
        WeldJointDef {
            body_a,
            body_b,
            local_anchor_a: Vec2::ZERO,
            local_anchor_b: Vec2::ZERO,
            reference_angle: 0.0,
            frequency_hz: 0.0,
            damping_ratio: 0.0,
            collide_connected: false,
        }
    }

    /// Welds the bodies at world point `anchor` (m); angles as in
    /// [`RevoluteJointDef::initialize`] (`b2WeldJointDef::Initialize`).
    pub fn initialize(
        body_a: BodyHandle,
        xf_a: &Transform,
        angle_a: f32,
        body_b: BodyHandle,
        xf_b: &Transform,
        angle_b: f32,
        anchor: Vec2,
    ) -> Self {
        WeldJointDef {
            local_anchor_a: xf_a.apply_inv(anchor),
            local_anchor_b: xf_b.apply_inv(anchor),
            reference_angle: angle_b - angle_a,
            ..WeldJointDef::new(body_a, body_b)
        }
    }

    fn validate(&self) -> RigidResult<()> {
        check_finite_vec("WeldJointDef.local_anchor_a", self.local_anchor_a)?;
        check_finite_vec("WeldJointDef.local_anchor_b", self.local_anchor_b)?;
        check_finite("WeldJointDef.reference_angle", self.reference_angle)?;
        check_non_negative("WeldJointDef.frequency_hz", self.frequency_hz)?;
        check_non_negative("WeldJointDef.damping_ratio", self.damping_ratio)
    }
}

/// Any joint definition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum JointDef {
    /// See [`DistanceJointDef`].
    Distance(DistanceJointDef),
    /// See [`RevoluteJointDef`].
    Revolute(RevoluteJointDef),
    /// See [`PrismaticJointDef`].
    Prismatic(PrismaticJointDef),
    /// See [`WeldJointDef`].
    Weld(WeldJointDef),
}

impl JointDef {
    /// First body.
    pub fn body_a(&self) -> BodyHandle {
        match self {
            JointDef::Distance(d) => d.body_a,
            JointDef::Revolute(d) => d.body_a,
            JointDef::Prismatic(d) => d.body_a,
            JointDef::Weld(d) => d.body_a,
        }
    }

    /// Second body.
    pub fn body_b(&self) -> BodyHandle {
        match self {
            JointDef::Distance(d) => d.body_b,
            JointDef::Revolute(d) => d.body_b,
            JointDef::Prismatic(d) => d.body_b,
            JointDef::Weld(d) => d.body_b,
        }
    }

    /// Whether the two bodies may collide with each other.
    pub fn collide_connected(&self) -> bool {
        match self {
            JointDef::Distance(d) => d.collide_connected,
            JointDef::Revolute(d) => d.collide_connected,
            JointDef::Prismatic(d) => d.collide_connected,
            JointDef::Weld(d) => d.collide_connected,
        }
    }

    /// Rejects a joint of a body to itself, any non-finite number, a negative length,
    /// frequency, damping ratio, maximum motor torque or force, a lower limit above the upper
    /// one and a zero-length prismatic axis. Errors name the field and the value, e.g.
    /// `invalid DistanceJointDef.frequency_hz = -1.0: must be finite and >= 0`.
    pub fn validate(&self) -> RigidResult<()> {
        if self.body_a() == self.body_b() {
            let field = match self {
                JointDef::Distance(_) => "DistanceJointDef.body_b",
                JointDef::Revolute(_) => "RevoluteJointDef.body_b",
                JointDef::Prismatic(_) => "PrismaticJointDef.body_b",
                JointDef::Weld(_) => "WeldJointDef.body_b",
            };
            return Err(invalid(field, self.body_b(), "must differ from body_a"));
        }
        match self {
            JointDef::Distance(d) => d.validate(),
            JointDef::Revolute(d) => d.validate(),
            JointDef::Prismatic(d) => d.validate(),
            JointDef::Weld(d) => d.validate(),
        }
    }
}

impl From<DistanceJointDef> for JointDef {
    fn from(d: DistanceJointDef) -> Self {
        JointDef::Distance(d)
    }
}

impl From<RevoluteJointDef> for JointDef {
    fn from(d: RevoluteJointDef) -> Self {
        JointDef::Revolute(d)
    }
}

impl From<PrismaticJointDef> for JointDef {
    fn from(d: PrismaticJointDef) -> Self {
        JointDef::Prismatic(d)
    }
}

impl From<WeldJointDef> for JointDef {
    fn from(d: WeldJointDef) -> Self {
        JointDef::Weld(d)
    }
}

/// A limit pair must be ordered; the error reports both values.
pub(crate) fn check_limits(
    field: &'static str,
    lower: f32,
    upper: f32,
    reason: &'static str,
) -> RigidResult<()> {
    if lower <= upper {
        Ok(())
    } else {
        Err(invalid(field, lower, reason))
    }
}
