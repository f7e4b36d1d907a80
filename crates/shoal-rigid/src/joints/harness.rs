//! A joints-only stand-in for the island solver, for unit tests before the World exists. It
//! follows `b2Island::Solve` step for step, without contacts, damping or sleep: integrate
//! velocities, init + warm-start joints, velocity iterations, integrate positions with Box2D's
//! per-step translation/rotation clamps, position iterations with early exit.

use glam::Vec2;

use crate::handle::BodyHandle;
use crate::math::{Rot, Transform};
use crate::settings::{MAX_ROTATION, MAX_TRANSLATION};
use crate::solver_data::{Position, SolverBody, SolverData, TimeStep, Velocity};

use super::{Joint, JointDef};

/// Reads a liquidfun reference trace (`tests/data/liquidfun/<name>` of the repository, or under
/// `$SHOAL_SHARED/reference/liquidfun` if that is set): column names and numeric rows.
pub(crate) fn read_trace(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = match std::env::var("SHOAL_SHARED") {
        Ok(d) => std::path::PathBuf::from(d).join("reference/liquidfun"),
        Err(_) => {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/liquidfun")
        }
    };
    let text = std::fs::read_to_string(dir.join(name)).expect("reference trace readable");
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse().expect("number"))
                .collect()
        })
        .collect();
    (header, rows)
}

/// A body of the rig. Zero inverse mass and inertia make it static (not integrated).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RigBody {
    /// Centre of mass, world frame, m.
    pub c: Vec2,
    /// Angle, rad.
    pub a: f32,
    /// Velocity, m/s.
    pub v: Vec2,
    /// Angular velocity, rad/s.
    pub w: f32,
    /// Centre of mass, body frame, m.
    pub local_center: Vec2,
    /// 1/kg.
    pub inv_mass: f32,
    /// 1/(kg m²).
    pub inv_i: f32,
    /// Force applied every step at the centre of mass, N.
    pub force: Vec2,
    /// Torque applied every step, N m.
    pub torque: f32,
}

impl RigBody {
    /// A dynamic body of `mass` (kg) and `inertia` about its centre (kg m²) centred at `c`.
    pub fn dynamic(c: Vec2, mass: f32, inertia: f32) -> Self {
        RigBody {
            c,
            a: 0.0,
            v: Vec2::ZERO,
            w: 0.0,
            local_center: Vec2::ZERO,
            inv_mass: 1.0 / mass,
            inv_i: if inertia > 0.0 { 1.0 / inertia } else { 0.0 },
            force: Vec2::ZERO,
            torque: 0.0,
        }
    }

    /// A dynamic body with one fixture of `shape` at `density` (kg/m²), origin at `origin`,
    /// with mass properties as `b2Body::ResetMassData` derives them (same f32 operations).
    pub fn from_shape(origin: Vec2, shape: &crate::shape::Shape, density: f32) -> Self {
        let md = shape.compute_mass(density);
        let mass = 0.0 + md.mass;
        let inv_mass = 1.0 / mass;
        let local_center = (Vec2::ZERO + md.mass * md.center) * inv_mass;
        let inertia = (0.0 + md.inertia) - mass * local_center.dot(local_center);
        let xf = Transform::new(origin, 0.0);
        RigBody {
            c: xf.apply(local_center),
            local_center,
            inv_mass,
            inv_i: 1.0 / inertia,
            ..RigBody::dynamic(origin, 1.0, 1.0)
        }
    }

    /// A static body with its origin at `p`.
    pub fn fixed(p: Vec2) -> Self {
        RigBody {
            inv_mass: 0.0,
            inv_i: 0.0,
            ..RigBody::dynamic(p, 1.0, 0.0)
        }
    }

    fn is_dynamic(&self) -> bool {
        self.inv_mass > 0.0
    }

    /// Box2D's `SynchronizeTransform`: the origin from the centre of mass and angle.
    pub fn transform(&self) -> Transform {
        let q = Rot::new(self.a);
        Transform {
            p: self.c - q.apply(self.local_center),
            q,
        }
    }

    /// Mass, kg (0 when static).
    pub fn mass(&self) -> f32 {
        if self.inv_mass > 0.0 {
            1.0 / self.inv_mass
        } else {
            0.0
        }
    }

    /// Rotational inertia about the centre of mass, kg m² (0 when it cannot turn).
    pub fn inertia(&self) -> f32 {
        if self.inv_i > 0.0 {
            1.0 / self.inv_i
        } else {
            0.0
        }
    }
}

/// Bodies and joints stepped as one island.
pub(crate) struct Rig {
    pub bodies: Vec<RigBody>,
    pub joints: Vec<Joint>,
    pub gravity: Vec2,
    pub warm_starting: bool,
    inv_dt0: f32,
    positions: Vec<Position>,
    velocities: Vec<Velocity>,
}

impl Rig {
    pub fn new(gravity: Vec2) -> Self {
        Rig {
            bodies: Vec::new(),
            joints: Vec::new(),
            gravity,
            warm_starting: true,
            inv_dt0: 0.0,
            positions: Vec::new(),
            velocities: Vec::new(),
        }
    }

    pub fn add_body(&mut self, body: RigBody) -> BodyHandle {
        self.bodies.push(body);
        BodyHandle(self.bodies.len() as u32 - 1)
    }

    pub fn add_joint(&mut self, def: impl Into<JointDef>) -> usize {
        let joint = Joint::new(&def.into()).expect("valid joint definition");
        self.joints.push(joint);
        self.joints.len() - 1
    }

    pub fn body(&self, h: BodyHandle) -> &RigBody {
        &self.bodies[h.0 as usize]
    }

    pub fn body_mut(&mut self, h: BodyHandle) -> &mut RigBody {
        &mut self.bodies[h.0 as usize]
    }

    /// One `b2World::Step` of the island; returns whether the position iterations converged.
    pub fn step(&mut self, dt: f32, velocity_iterations: u32, position_iterations: u32) -> bool {
        let inv_dt = if dt > 0.0 { 1.0 / dt } else { 0.0 };
        let step = TimeStep {
            dt,
            inv_dt,
            dt_ratio: self.inv_dt0 * dt,
            velocity_iterations,
            position_iterations,
            warm_starting: self.warm_starting,
        };
        let h = dt;

        self.positions.clear();
        self.velocities.clear();
        for b in &self.bodies {
            let (mut v, mut w) = (b.v, b.w);
            if b.is_dynamic() {
                v += h * (self.gravity + b.inv_mass * b.force);
                w += h * b.inv_i * b.torque;
            }
            self.positions.push(Position { c: b.c, a: b.a });
            self.velocities.push(Velocity { v, w });
        }

        let solver_bodies: Vec<(SolverBody, SolverBody)> = self
            .joints
            .iter()
            .map(|j| (self.solver_body(j.body_a()), self.solver_body(j.body_b())))
            .collect();

        let mut data = SolverData {
            step,
            positions: &mut self.positions,
            velocities: &mut self.velocities,
        };
        for (j, &(a, b)) in self.joints.iter_mut().zip(&solver_bodies) {
            j.init_velocity_constraints(&mut data, a, b);
        }
        for _ in 0..velocity_iterations {
            for j in &mut self.joints {
                j.solve_velocity_constraints(&mut data);
            }
        }

        for (p, vel) in data.positions.iter_mut().zip(data.velocities.iter_mut()) {
            let translation = h * vel.v;
            if translation.dot(translation) > MAX_TRANSLATION * MAX_TRANSLATION {
                vel.v *= MAX_TRANSLATION / translation.length();
            }
            let rotation = h * vel.w;
            if rotation * rotation > MAX_ROTATION * MAX_ROTATION {
                vel.w *= MAX_ROTATION / rotation.abs();
            }
            p.c += h * vel.v;
            p.a += h * vel.w;
        }

        let mut solved = false;
        for _ in 0..position_iterations {
            let mut joints_ok = true;
            for j in &mut self.joints {
                let ok = j.solve_position_constraints(&mut data);
                joints_ok = joints_ok && ok;
            }
            if joints_ok {
                solved = true;
                break;
            }
        }

        for (b, (p, v)) in self
            .bodies
            .iter_mut()
            .zip(self.positions.iter().zip(&self.velocities))
        {
            b.c = p.c;
            b.a = p.a;
            b.v = v.v;
            b.w = v.w;
        }
        self.inv_dt0 = inv_dt;
        solved
    }

    fn solver_body(&self, h: BodyHandle) -> SolverBody {
        let b = &self.bodies[h.0 as usize];
        SolverBody {
            index: h.0 as usize,
            local_center: b.local_center,
            inv_mass: b.inv_mass,
            inv_i: b.inv_i,
        }
    }

    /// Total linear momentum, kg m/s.
    pub fn linear_momentum(&self) -> Vec2 {
        self.bodies.iter().map(|b| b.mass() * b.v).sum()
    }

    /// Total angular momentum about the world origin, kg m²/s.
    pub fn angular_momentum(&self) -> f32 {
        self.bodies
            .iter()
            .map(|b| b.inertia() * b.w + b.mass() * crate::math::cross(b.c, b.v))
            .sum()
    }
}
