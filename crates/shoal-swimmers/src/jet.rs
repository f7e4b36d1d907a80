//! The jet-propelled swimmer (docs/model.md §4): three slender isosceles triangles hinged at a common
//! apex (the nose), whose gaps form a left and a right chamber open at the back. Closing a
//! chamber expels its water; small circles ride on every triangle vertex.

use crate::error::{invalid, SwimmerResult};
use crate::pi::PiController;
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_rigid::joints::{JointDef, RevoluteJointDef};
use shoal_rigid::{
    BodyDef, BodyHandle, BodyType, CircleShape, Filter, FixtureDef, JointHandle, PolygonShape,
    Shape, World,
};

/// Parameters of the jet swimmer; defaults are the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JetSwimmerDef {
    /// Length of each triangle's two long sides, m.
    pub long_side: f32,
    /// Width of each triangle's base, m.
    pub base_width: f32,
    /// Mass of each triangle, kg.
    pub triangle_mass: f32,
    /// Rest angular spacing between adjacent triangles, rad (`alpha_r`, pi/12): the angle of
    /// the chamber between the facing long sides. (Read as the spacing of the triangle axes it
    /// would let a chamber closing to `0.1 alpha_r` push two triangles 4 degrees into each
    /// other, crushing the water between them into both bodies.)
    pub rest_spacing: f32,
    /// Diameter of the vertex circles, m.
    pub vertex_diameter: f32,
    /// Density of the vertex circles, kg/m² (0.01: about 2e-5 kg each).
    pub vertex_density: f32,
    /// Largest torque of each chamber motor, N m (500; the paper does not give it). It sets
    /// how hard the chambers can squeeze the water: much weaker motors cannot open the
    /// chambers against it, much stronger ones crush water between the chamber walls to
    /// liquidfun's velocity limit (docs/reproduction.md, the jet swimmer).
    pub max_motor_torque: f32,
    /// Negative collision group of all the swimmer's fixtures.
    pub collision_group: i16,
}

impl Default for JetSwimmerDef {
    fn default() -> Self {
        JetSwimmerDef {
            long_side: 3.0,
            base_width: 0.3,
            triangle_mass: 0.47,
            rest_spacing: std::f32::consts::PI / 12.0,
            vertex_diameter: 0.05,
            vertex_density: 0.01,
            max_motor_torque: 500.0,
            collision_group: -2,
        }
    }
}

/// Which chambers a stroke drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum JetStroke {
    /// Both chambers alike: straight travel.
    Both,
    /// Left chamber only (turns the swimmer right).
    LeftOnly,
    /// Right chamber only (turns the swimmer left).
    RightOnly,
}

/// Index of the middle triangle in [`JetSwimmer::triangles`].
pub const MIDDLE: usize = 0;
/// Index of the left triangle.
pub const LEFT: usize = 1;
/// Index of the right triangle.
pub const RIGHT: usize = 2;

/// A built jet swimmer.
#[derive(Clone, Debug, PartialEq)]
pub struct JetSwimmer {
    /// The definition it was built from.
    pub def: JetSwimmerDef,
    /// Triangle bodies: middle, left, right (origins at the shared apex).
    pub triangles: [BodyHandle; 3],
    /// Vertex circles, three per triangle (apex, then the two base corners).
    pub vertex_circles: Vec<BodyHandle>,
    /// Chamber hinge joints (middle–left, middle–right), motors enabled.
    pub chamber_joints: [JointHandle; 2],
    /// Reference angle of each chamber joint (body B angle − body A angle at rest), rad.
    pub reference_angles: [f32; 2],
}

impl JetSwimmerDef {
    /// Checks the definition as [`JetSwimmerDef::build`] does: every size positive and finite,
    /// the base narrower than two long sides, the vertex circles narrower than the base, the
    /// three triangles and two chambers within a half-turn, a negative collision group.
    pub fn validate(&self) -> SwimmerResult<()> {
        for (field, v) in [
            ("JetSwimmerDef.long_side", self.long_side),
            ("JetSwimmerDef.base_width", self.base_width),
            ("JetSwimmerDef.triangle_mass", self.triangle_mass),
            ("JetSwimmerDef.rest_spacing", self.rest_spacing),
            ("JetSwimmerDef.vertex_diameter", self.vertex_diameter),
            ("JetSwimmerDef.vertex_density", self.vertex_density),
            ("JetSwimmerDef.max_motor_torque", self.max_motor_torque),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(field, v, "must be finite and > 0"));
            }
        }
        if self.base_width >= 2.0 * self.long_side {
            return Err(invalid(
                "JetSwimmerDef.base_width",
                self.base_width,
                "must be < 2 * long_side",
            ));
        }
        if self.vertex_diameter >= self.base_width {
            return Err(invalid(
                "JetSwimmerDef.vertex_diameter",
                self.vertex_diameter,
                "must be below base_width: the base corners' circles would overlap",
            ));
        }
        // The three triangles and the two chambers between them must fit in a half-turn:
        // wider, the outer triangles reach round behind the middle one.
        if 3.0 * self.apex_angle() + 2.0 * self.rest_spacing >= std::f32::consts::PI {
            return Err(invalid(
                "JetSwimmerDef.rest_spacing",
                self.rest_spacing,
                "with the three apex angles must be below pi (the triangles would overlap)",
            ));
        }
        if self.collision_group >= 0 {
            return Err(invalid(
                "JetSwimmerDef.collision_group",
                self.collision_group,
                "must be negative",
            ));
        }
        Ok(())
    }

    /// Angle at a triangle's apex, rad.
    pub fn apex_angle(&self) -> f32 {
        2.0 * (0.5 * self.base_width / self.axis_length()).atan()
    }

    /// Length of a triangle's axis from apex to base midpoint, m.
    pub fn axis_length(&self) -> f32 {
        (self.long_side * self.long_side - 0.25 * self.base_width * self.base_width).sqrt()
    }

    /// Builds the swimmer with its nose `axis_length / 2` ahead of `center` along `heading`.
    /// Order: triangles (middle, left, right), vertex circles, chamber joints, circle joints.
    pub fn build(
        &self,
        world: &mut World,
        center: Vec2,
        heading: f32,
    ) -> SwimmerResult<JetSwimmer> {
        self.validate()?;
        let filter = Filter {
            group_index: self.collision_group,
            ..Filter::default()
        };
        let axis = self.axis_length();
        let nose = center + 0.5 * axis * Vec2::new(heading.cos(), heading.sin());
        let half_base = 0.5 * self.base_width;
        // Local frame: apex at the origin, the triangle extends along -x.
        let local = [
            Vec2::ZERO,
            Vec2::new(-axis, -half_base),
            Vec2::new(-axis, half_base),
        ];
        let shape = Shape::Polygon(PolygonShape::new(&local)?);
        let area = 0.5 * self.base_width * axis;
        let density = self.triangle_mass / area;
        // The left triangle's back axis is rotated towards the swimmer's left (+90 degrees from
        // the heading), i.e. its body angle is heading - (alpha_r + apex angle); the right one
        // mirrors it. Axes are a chamber plus a triangle's apex angle apart.
        let axis_spacing = self.rest_spacing + self.apex_angle();
        let angles = [heading, heading - axis_spacing, heading + axis_spacing];
        let mut triangles = [BodyHandle(0); 3];
        for (k, &angle) in angles.iter().enumerate() {
            let body = world.create_body(&BodyDef {
                body_type: BodyType::Dynamic,
                position: nose,
                angle,
                allow_sleep: false,
                ..BodyDef::default()
            })?;
            world.create_fixture(
                body,
                &FixtureDef {
                    density,
                    filter,
                    ..FixtureDef::new(shape)
                },
            )?;
            triangles[k] = body;
        }
        let circle = Shape::Circle(CircleShape::new(Vec2::ZERO, 0.5 * self.vertex_diameter)?);
        let mut vertex_circles = Vec::with_capacity(9);
        for &tri in &triangles {
            let xf = world.body(tri).transform();
            for &v in &local {
                let body = world.create_body(&BodyDef {
                    body_type: BodyType::Dynamic,
                    position: xf.apply(v),
                    allow_sleep: false,
                    ..BodyDef::default()
                })?;
                world.create_fixture(
                    body,
                    &FixtureDef {
                        density: self.vertex_density,
                        filter,
                        ..FixtureDef::new(circle)
                    },
                )?;
                vertex_circles.push(body);
            }
        }
        let mut chamber_joints = [JointHandle(0); 2];
        let mut reference_angles = [0.0; 2];
        for (k, side) in [LEFT, RIGHT].into_iter().enumerate() {
            let reference = angles[side] - angles[MIDDLE];
            chamber_joints[k] = world.create_joint(&JointDef::Revolute(RevoluteJointDef {
                local_anchor_a: Vec2::ZERO,
                local_anchor_b: Vec2::ZERO,
                reference_angle: reference,
                enable_motor: true,
                motor_speed: 0.0,
                max_motor_torque: self.max_motor_torque,
                ..RevoluteJointDef::new(triangles[MIDDLE], triangles[side])
            }))?;
            reference_angles[k] = reference;
        }
        for (t, &tri) in triangles.iter().enumerate() {
            for (v, &local_v) in local.iter().enumerate() {
                let c = vertex_circles[3 * t + v];
                world.create_joint(&JointDef::Revolute(RevoluteJointDef {
                    local_anchor_a: local_v,
                    local_anchor_b: Vec2::ZERO,
                    reference_angle: world.body(c).angle() - world.body(tri).angle(),
                    ..RevoluteJointDef::new(tri, c)
                }))?;
            }
        }
        Ok(JetSwimmer {
            def: *self,
            triangles,
            vertex_circles,
            chamber_joints,
            reference_angles,
        })
    }
}

/// Reference chamber opening `alpha = amplitude_fraction * alpha_r * sin(angular_frequency * t)`
/// (docs/model.md §4: 0.9 and 45 rad/s), and a PI speed controller per chamber that drives the hinge
/// motor so the joint angle tracks it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JetController {
    /// Stroke amplitude as a fraction of `alpha_r` (0.9).
    pub amplitude_fraction: f32,
    /// Angular frequency of the stroke, rad/s (45).
    pub angular_frequency: f32,
    /// Which chambers are driven; undriven chambers are held at rest spacing.
    pub stroke: JetStroke,
    /// Waveform of the opening.
    pub shape: crate::pacemaker::StrokeShape,
    /// Time before which the stroke is gated off, s.
    pub start_time: f32,
    /// Angle-error-to-motor-speed controllers, left then right chamber.
    pub pi: [PiController; 2],
}

impl Default for JetController {
    fn default() -> Self {
        // Gains: with the reference rate fed forward, kp = 60 1/s corrects errors with a 17 ms
        // time constant, well under the 140 ms stroke period (45 rad/s), while kp·dt = 0.06
        // keeps the discrete loop far from overshoot; ki = 600 1/s² (zero at ki/kp = 10 rad/s,
        // below the stroke frequency) removes the steady lag a water load causes. See the
        // tracking tests.
        let pi = PiController::new(60.0, 600.0, 60.0);
        JetController {
            amplitude_fraction: 0.9,
            angular_frequency: 45.0,
            stroke: JetStroke::Both,
            shape: crate::pacemaker::StrokeShape::Sine,
            start_time: 0.7,
            pi: [pi, pi],
        }
    }
}

impl JetSwimmer {
    /// Chamber joint angles (body B − body A − reference), rad: left then right. Positive
    /// left-joint angle closes the left chamber; positive right-joint angle opens the right one.
    pub fn joint_angles(&self, world: &World) -> [f32; 2] {
        let middle = world.body(self.triangles[MIDDLE]).angle();
        [
            world.body(self.triangles[LEFT]).angle() - middle - self.reference_angles[0],
            world.body(self.triangles[RIGHT]).angle() - middle - self.reference_angles[1],
        ]
    }

    /// Chamber openings above rest spacing, rad: left then right (positive = wider).
    pub fn chamber_openings(&self, world: &World) -> [f32; 2] {
        let [l, r] = self.joint_angles(world);
        [-l, r]
    }

    /// Centre: mean of the three triangle centroids, m.
    pub fn center(&self, world: &World) -> Vec2 {
        let sum: Vec2 = self
            .triangles
            .iter()
            .map(|&t| world.body(t).world_center())
            .sum();
        sum / 3.0
    }

    /// Heading: direction of the middle triangle from its base towards the nose, rad.
    pub fn heading(&self, world: &World) -> f32 {
        world.body(self.triangles[MIDDLE]).angle()
    }

    /// Nose (shared apex) position, m.
    pub fn nose(&self, world: &World) -> Vec2 {
        world.body(self.triangles[MIDDLE]).position()
    }
}

impl JetController {
    /// Reference opening above rest, rad, of each chamber at time `t` (s).
    pub fn reference_openings(&self, def: &JetSwimmerDef, t: f32) -> [f32; 2] {
        if t < self.start_time {
            return [0.0, 0.0];
        }
        let alpha = self.amplitude_fraction
            * def.rest_spacing
            * self.shape.value(self.angular_frequency * t);
        match self.stroke {
            JetStroke::Both => [alpha, alpha],
            JetStroke::LeftOnly => [alpha, 0.0],
            JetStroke::RightOnly => [0.0, alpha],
        }
    }

    /// Sets both chamber motors' speeds for the step from `t` to `t + dt` (s): the reference's
    /// own rate (feed-forward, so a moving reference is followed without the lag of a pure
    /// position loop, `rate / kp`) plus the PI correction of the current tracking error.
    pub fn apply(
        &mut self,
        world: &mut World,
        swimmer: &JetSwimmer,
        t: f32,
        dt: f32,
    ) -> SwimmerResult<()> {
        let reference = self.reference_openings(&swimmer.def, t);
        let next = self.reference_openings(&swimmer.def, t + dt);
        let opening = swimmer.chamber_openings(world);
        // Joint-angle sign of each chamber's opening: left opens with a negative joint angle.
        let sign = [-1.0, 1.0];
        for k in 0..2 {
            let joint = world.joint_mut(swimmer.chamber_joints[k]);
            let revolute = joint.as_revolute_mut().ok_or_else(|| {
                invalid("JetSwimmer.chamber_joints", k, "is not a revolute joint")
            })?;
            // The motor torque of the last step at its limit: the error cannot be corrected
            // faster, so the integral is held (anti-windup).
            let saturated = dt > 0.0
                && revolute.motor_torque(1.0 / dt).abs() >= 0.999 * revolute.max_motor_torque();
            let error = reference[k] - opening[k];
            let correction = if saturated {
                self.pi[k].update_held(error)
            } else {
                self.pi[k].update(error, dt)
            };
            let feed_forward = (next[k] - reference[k]) / dt;
            revolute.set_motor_speed(sign[k] * (feed_forward + correction))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(def: JetSwimmerDef) -> String {
        def.validate().unwrap_err().to_string()
    }

    #[test]
    fn impossible_geometries_are_refused_naming_the_field() {
        JetSwimmerDef::default().validate().unwrap();
        let d = JetSwimmerDef::default();
        for base_width in [6.0, 7.0] {
            let e = refused(JetSwimmerDef { base_width, ..d });
            assert!(e.contains("JetSwimmerDef.base_width"), "{e}");
        }
        let e = refused(JetSwimmerDef {
            vertex_diameter: 0.3,
            ..d
        });
        assert!(e.contains("JetSwimmerDef.vertex_diameter"), "{e}");
        let e = refused(JetSwimmerDef {
            rest_spacing: 1.5,
            ..d
        });
        assert!(e.contains("JetSwimmerDef.rest_spacing"), "{e}");
        for long_side in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            let e = refused(JetSwimmerDef { long_side, ..d });
            assert!(e.contains("JetSwimmerDef.long_side"), "{e}");
        }
        let e = refused(JetSwimmerDef {
            collision_group: 0,
            ..d
        });
        assert!(e.contains("JetSwimmerDef.collision_group"), "{e}");
    }
}
