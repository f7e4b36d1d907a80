//! The Sfakiotakis–Tsakiris quadratic drag model (docs/model.md §2): no particles; every face in
//! contact with the water feels `F_T = -λ_T sgn(v_T) v_T²` along the face and
//! `F_N = -λ_N sgn(v_N) v_N²` across it, with `λ = ½ ρ C l`.

use crate::swimmer::Swimmer;
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_rigid::math::cross;
use shoal_rigid::{BodyHandle, RigidResult, World};

/// Coefficients of the drag model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DragDef {
    /// Fluid density ρ in `λ_T = ½ ρ C l`, kg/m² (1 in the paper; only scales the forces).
    pub density: f32,
    /// Shape coefficient C of the tangential drag (1 in the paper).
    pub shape_coefficient: f32,
    /// `λ_N / λ_T` (10 in the paper, as for some swimming animals).
    pub normal_to_tangential: f32,
}

impl Default for DragDef {
    fn default() -> Self {
        DragDef {
            density: 1.0,
            shape_coefficient: 1.0,
            normal_to_tangential: 10.0,
        }
    }
}

/// A face that feels drag.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum DragFace {
    /// A segment fixed in one rigid body (body frame, m); the force acts at its midpoint.
    Rigid {
        /// The body.
        body: BodyHandle,
        /// First end, body frame, m.
        local_a: Vec2,
        /// Second end, body frame, m.
        local_b: Vec2,
    },
    /// A face spanning two bodies' origins (a pseudo-soft side between two nodes); its
    /// velocity is the mean of the two ends' and the force is shared equally.
    Span {
        /// Body at the first end.
        a: BodyHandle,
        /// Body at the second end.
        b: BodyHandle,
    },
}

/// The force on one face moving at `velocity` (m/s, relative to still water) with unit tangent
/// `tangent` and length `length` (m), N.
pub fn face_force(def: &DragDef, tangent: Vec2, length: f32, velocity: Vec2) -> Vec2 {
    let normal = Vec2::new(-tangent.y, tangent.x);
    let lambda_t = 0.5 * def.density * def.shape_coefficient * length;
    let lambda_n = def.normal_to_tangential * lambda_t;
    let v_t = velocity.dot(tangent);
    let v_n = velocity.dot(normal);
    // -sgn(v) v² = -v |v|
    -lambda_t * v_t * v_t.abs() * tangent - lambda_n * v_n * v_n.abs() * normal
}

/// Applies the drag force of every face to the world's bodies (as forces for the next step of
/// `dt` seconds). The force is explicit, so on light bodies a large `λ |v| dt / m` would
/// overshoot and reverse the face's velocity within one step, and grow without bound; each
/// component is therefore capped at the force that would just stop the face in one step (a
/// no-op at the paper's masses, where `λ |v| dt / m` stays below about 0.4).
pub fn apply_drag(
    def: &DragDef,
    faces: &[DragFace],
    world: &mut World,
    dt: f32,
) -> RigidResult<()> {
    for face in faces {
        match *face {
            DragFace::Rigid {
                body,
                local_a,
                local_b,
            } => {
                let b = world.body(body);
                let xf = b.transform();
                let (pa, pb) = (xf.apply(local_a), xf.apply(local_b));
                let mid = 0.5 * (pa + pb);
                let length = pa.distance(pb);
                if length <= f32::EPSILON {
                    continue;
                }
                let tangent = (pb - pa) / length;
                let v = b.linear_velocity_from_world_point(mid);
                let r = mid - b.world_center();
                let (inv_m, inv_i) = (b.inv_mass(), b.inv_inertia());
                let inv_mass_along = |d: Vec2| inv_m + inv_i * cross(r, d) * cross(r, d);
                let f = capped_face_force(def, tangent, length, v, dt, inv_mass_along);
                world.apply_force(body, f, mid, true)?;
            }
            DragFace::Span { a, b } => {
                let (ba, bb) = (world.body(a), world.body(b));
                let (pa, pb) = (ba.position(), bb.position());
                let length = pa.distance(pb);
                if length <= f32::EPSILON {
                    continue;
                }
                let v = 0.5 * (ba.linear_velocity() + bb.linear_velocity());
                // Half the force on each end moves the midpoint by (inv_a + inv_b) / 4 per unit.
                let inv = 0.25 * (ba.inv_mass() + bb.inv_mass());
                let f = capped_face_force(def, (pb - pa) / length, length, v, dt, |_| inv);
                world.apply_force(a, 0.5 * f, pa, true)?;
                world.apply_force(b, 0.5 * f, pb, true)?;
            }
        }
    }
    Ok(())
}

/// [`face_force`] with each component capped so that one step of it at most stops the face
/// along that direction; `inv_mass_along(d)` is the face point's inverse effective mass along `d`.
fn capped_face_force(
    def: &DragDef,
    tangent: Vec2,
    length: f32,
    velocity: Vec2,
    dt: f32,
    inv_mass_along: impl Fn(Vec2) -> f32,
) -> Vec2 {
    let normal = Vec2::new(-tangent.y, tangent.x);
    let f = face_force(def, tangent, length, velocity);
    let cap = |d: Vec2| {
        let fd = f.dot(d);
        let inv = inv_mass_along(d);
        if inv > 0.0 {
            let stop = velocity.dot(d).abs() / (inv * dt);
            fd.clamp(-stop, stop)
        } else {
            fd
        }
    };
    cap(tangent) * tangent + cap(normal) * normal
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_opposes_motion_and_is_quadratic() {
        let def = DragDef::default();
        // A 2 m face along x moving at (1, 2): λ_T = 1, λ_N = 10.
        let f = face_force(&def, Vec2::X, 2.0, Vec2::new(1.0, 2.0));
        assert!((f - Vec2::new(-1.0, -40.0)).length() < 1e-5);
        let f2 = face_force(&def, Vec2::X, 2.0, Vec2::new(-2.0, -4.0));
        assert!((f2 - Vec2::new(4.0, 160.0)).length() < 1e-4);
    }
}

/// The drag environment: no particles; every step each of the swimmer's faces feels the
/// quadratic drag of its velocity relative to still water.
#[derive(Clone, Debug, Default)]
pub struct DragEnvironment {
    /// Coefficients.
    pub def: DragDef,
    faces: Vec<DragFace>,
}

/// Rigid sub-steps per simulation step under drag when the step settings leave it open
/// ([`StepSettings::rigid_substeps`](crate::StepSettings::rigid_substeps)). The drag is
/// explicit and the paper's rigid solve has one iteration; at 1 ms the jet swimmer's 3 m arms
/// sweep water at up to 30 m/s and their drag impulse per step is comparable with their
/// momentum, which one iteration cannot resolve. 8 sub-steps converge the jet's strokes
/// (docs/reproduction.md, the jet under drag). The controller still runs once per simulation
/// step.
pub const DEFAULT_DRAG_SUBSTEPS: u32 = 8;

impl DragDef {
    /// Rejects non-positive, non-finite or absurdly large coefficients, naming the field.
    pub fn validate(&self) -> crate::EnvResult<()> {
        for (field, v) in [
            ("DragDef.density", self.density),
            ("DragDef.shape_coefficient", self.shape_coefficient),
            ("DragDef.normal_to_tangential", self.normal_to_tangential),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::error::invalid(field, v, "must be finite and > 0"));
            }
            if v > crate::limits::MAX_DRAG_COEFFICIENT {
                return Err(crate::error::invalid(
                    field,
                    v,
                    "must be <= 1e6 (limits::MAX_DRAG_COEFFICIENT)",
                ));
            }
        }
        Ok(())
    }
}

impl DragEnvironment {
    /// A drag environment with coefficients `def`.
    pub fn new(def: DragDef) -> DragEnvironment {
        DragEnvironment {
            def,
            faces: Vec::new(),
        }
    }
}

impl crate::environment::Environment for DragEnvironment {
    fn name(&self) -> &'static str {
        "drag"
    }

    fn setup(
        &mut self,
        world: &mut World,
        swimmer: &Swimmer,
        _step: &crate::StepSettings,
    ) -> crate::EnvResult<()> {
        self.def.validate()?;
        self.faces = drag_faces(swimmer, world);
        Ok(())
    }

    fn default_rigid_substeps(&self) -> u32 {
        DEFAULT_DRAG_SUBSTEPS
    }

    fn prepare_step(
        &mut self,
        world: &mut World,
        _swimmer: &Swimmer,
        dt: f32,
    ) -> crate::EnvResult<()> {
        apply_drag(&self.def, &self.faces, world, dt)?;
        Ok(())
    }

    fn fluid(&self) -> Option<&shoal_particles::ParticleSystem> {
        None
    }

    fn fluid_mut(&mut self) -> Option<&mut shoal_particles::ParticleSystem> {
        None
    }
}

/// The faces of `swimmer` that meet the water, for the drag model: the triangle's three sides
/// between nodes; the jet swimmer's triangle sides.
pub fn drag_faces(swimmer: &Swimmer, world: &World) -> Vec<DragFace> {
    match swimmer {
        Swimmer::Triangle { swimmer, .. } => swimmer
            .body
            .faces
            .iter()
            .map(|f| DragFace::Span {
                a: swimmer.body.nodes[f.a],
                b: swimmer.body.nodes[f.b],
            })
            .collect(),
        Swimmer::Jet { swimmer, .. } => {
            let mut faces = Vec::with_capacity(9);
            for &t in &swimmer.triangles {
                let shape = *world.fixture(world.body(t).fixtures()[0]).shape();
                if let shoal_rigid::Shape::Polygon(p) = shape {
                    let v = p.vertices();
                    for i in 0..v.len() {
                        faces.push(DragFace::Rigid {
                            body: t,
                            local_a: v[i],
                            local_b: v[(i + 1) % v.len()],
                        });
                    }
                }
            }
            faces
        }
        Swimmer::SoftBody(s) => s
            .body
            .faces
            .iter()
            .map(|f| DragFace::Span {
                a: s.body.nodes[f.a],
                b: s.body.nodes[f.b],
            })
            .collect(),
    }
}
