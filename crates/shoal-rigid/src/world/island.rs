//! Islands: building them by depth-first search (Box2D 2.3's `b2World::Solve`) and solving
//! each (`b2Island::Solve`). The buffers live in the world and are reused every step.

use super::arena::Arena;
use super::contact::Contact;
use super::contact_solver::ContactSolver;
use super::joint_store::JointStore;
use super::World;
use crate::body::{Body, BodyType};
use crate::fixture::Fixture;
use crate::handle::{BodyHandle, JointHandle};
use crate::settings::{
    ANGULAR_SLEEP_TOLERANCE, LINEAR_SLEEP_TOLERANCE, MAX_ROTATION, MAX_TRANSLATION, TIME_TO_SLEEP,
};
use crate::solver_data::{Position, SolverData, TimeStep, Velocity};
use glam::Vec2;

/// Per-step scratch of the island solver.
#[derive(Default)]
pub(crate) struct Island {
    pub bodies: Vec<BodyHandle>,
    pub contacts: Vec<u32>,
    pub joints: Vec<JointHandle>,
    stack: Vec<BodyHandle>,
    positions: Vec<Position>,
    velocities: Vec<Velocity>,
    solver: ContactSolver,
}

impl Island {
    pub(crate) fn clear(&mut self) {
        self.bodies.clear();
        self.contacts.clear();
        self.joints.clear();
    }

    pub(crate) fn add_body(&mut self, h: BodyHandle, body: &mut Body) {
        body.island_index = self.bodies.len();
        self.bodies.push(h);
    }
}

/// What one island solve needs besides its own buffers.
pub(crate) struct IslandContext<'a> {
    pub step: &'a TimeStep,
    pub gravity: Vec2,
    pub allow_sleep: bool,
    pub bodies: &'a mut Arena<Body>,
    pub contacts: &'a mut Arena<Contact>,
    pub fixtures: &'a Arena<Fixture>,
    pub joints: &'a mut JointStore,
}

impl World {
    /// Box2D 2.3's `b2World::Solve` (with liquidfun's `xf0` update first).
    pub(crate) fn solve(&mut self, step: &TimeStep) {
        for &h in &self.body_order {
            let b = &mut self.bodies[h.0];
            b.xf0 = b.xf;
            b.island_flag = false;
        }
        let mut cursor = self.cm.head;
        while let Some(id) = cursor {
            let c = &mut self.cm.contacts[id];
            c.island_flag = false;
            cursor = c.next;
        }
        self.joints.clear_island_flags();

        let island = &mut self.island;
        for seed_index in (0..self.body_order.len()).rev() {
            let seed = self.body_order[seed_index];
            {
                let b = &self.bodies[seed.0];
                if b.island_flag || !b.awake || !b.enabled || b.body_type == BodyType::Static {
                    continue;
                }
            }
            island.clear();
            island.stack.clear();
            island.stack.push(seed);
            self.bodies[seed.0].island_flag = true;
            while let Some(h) = island.stack.pop() {
                let body = &mut self.bodies[h.0];
                island.add_body(h, body);
                body.wake();
                // Static bodies do not carry an island across them.
                if body.body_type == BodyType::Static {
                    continue;
                }
                for k in (0..self.bodies[h.0].contact_edges.len()).rev() {
                    let edge = self.bodies[h.0].contact_edges[k];
                    let c = &mut self.cm.contacts[edge.contact];
                    if c.island_flag || !c.enabled || !c.touching {
                        continue;
                    }
                    if self.fixtures[c.fixture_a.0].is_sensor
                        || self.fixtures[c.fixture_b.0].is_sensor
                    {
                        continue;
                    }
                    island.contacts.push(edge.contact);
                    c.island_flag = true;
                    let other = &mut self.bodies[edge.other.0];
                    if other.island_flag {
                        continue;
                    }
                    other.island_flag = true;
                    island.stack.push(edge.other);
                }
                for k in (0..self.bodies[h.0].joint_edges.len()).rev() {
                    let edge = self.bodies[h.0].joint_edges[k];
                    if self.joints.island_flag(edge.joint) {
                        continue;
                    }
                    let other = &mut self.bodies[edge.other.0];
                    if !other.enabled {
                        continue;
                    }
                    island.joints.push(edge.joint);
                    self.joints.set_island_flag(edge.joint);
                    if other.island_flag {
                        continue;
                    }
                    other.island_flag = true;
                    island.stack.push(edge.other);
                }
            }
            island.solve(IslandContext {
                step,
                gravity: self.gravity,
                allow_sleep: self.allow_sleep,
                bodies: &mut self.bodies,
                contacts: &mut self.cm.contacts,
                fixtures: &self.fixtures,
                joints: &mut self.joints,
            });
            // Static bodies may take part in other islands.
            for &h in &island.bodies {
                let b = &mut self.bodies[h.0];
                if b.body_type == BodyType::Static {
                    b.island_flag = false;
                }
            }
        }

        for k in (0..self.body_order.len()).rev() {
            let h = self.body_order[k];
            let b = &self.bodies[h.0];
            if !b.island_flag || b.body_type == BodyType::Static {
                continue;
            }
            self.synchronize_fixtures(h);
        }
        self.cm.find_new_contacts(&mut self.bodies, &self.fixtures);
    }
}

impl Island {
    /// Box2D 2.3's `b2Island::Solve`.
    fn solve(&mut self, ctx: IslandContext) {
        let h = ctx.step.dt;
        self.positions.clear();
        self.velocities.clear();
        for &bh in &self.bodies {
            let b = &mut ctx.bodies[bh.0];
            let c = b.sweep.c;
            let a = b.sweep.a;
            let mut v = b.linear_velocity;
            let mut w = b.angular_velocity;
            b.sweep.c0 = c;
            b.sweep.a0 = a;
            if b.body_type == BodyType::Dynamic {
                v += h * (b.gravity_scale * ctx.gravity + b.inv_mass * b.force);
                w += h * b.inv_inertia * b.torque;
                // Padé approximation of exp(-h·damping): stable for any step.
                v *= 1.0 / (1.0 + h * b.linear_damping);
                w *= 1.0 / (1.0 + h * b.angular_damping);
            }
            self.positions.push(Position { c, a });
            self.velocities.push(Velocity { v, w });
        }

        self.solver.init(
            ctx.step,
            &self.contacts,
            ctx.contacts,
            ctx.bodies,
            ctx.fixtures,
        );
        self.solver.initialize_velocity_constraints(
            &self.positions,
            &self.velocities,
            ctx.contacts,
        );
        if ctx.step.warm_starting {
            self.solver.warm_start(&mut self.velocities);
        }
        let mut data = SolverData {
            step: *ctx.step,
            positions: &mut self.positions,
            velocities: &mut self.velocities,
        };
        ctx.joints
            .init_velocity_constraints(&self.joints, &mut data, ctx.bodies);
        for _ in 0..ctx.step.velocity_iterations {
            ctx.joints
                .solve_velocity_constraints(&self.joints, &mut data);
            self.solver.solve_velocity_constraints(data.velocities);
        }
        self.solver.store_impulses(ctx.contacts);

        for (p, vel) in self.positions.iter_mut().zip(self.velocities.iter_mut()) {
            let translation = h * vel.v;
            if translation.dot(translation) > MAX_TRANSLATION * MAX_TRANSLATION {
                let ratio = MAX_TRANSLATION / translation.length();
                vel.v *= ratio;
            }
            let rotation = h * vel.w;
            if rotation * rotation > MAX_ROTATION * MAX_ROTATION {
                let ratio = MAX_ROTATION / rotation.abs();
                vel.w *= ratio;
            }
            p.c += h * vel.v;
            p.a += h * vel.w;
        }

        let mut position_solved = false;
        let mut data = SolverData {
            step: *ctx.step,
            positions: &mut self.positions,
            velocities: &mut self.velocities,
        };
        for _ in 0..ctx.step.position_iterations {
            let contacts_okay = self.solver.solve_position_constraints(data.positions);
            let joints_okay = ctx
                .joints
                .solve_position_constraints(&self.joints, &mut data);
            if contacts_okay && joints_okay {
                position_solved = true;
                break;
            }
        }

        for (i, &bh) in self.bodies.iter().enumerate() {
            let b = &mut ctx.bodies[bh.0];
            b.sweep.c = self.positions[i].c;
            b.sweep.a = self.positions[i].a;
            b.linear_velocity = self.velocities[i].v;
            b.angular_velocity = self.velocities[i].w;
            b.synchronize_transform();
        }

        if ctx.allow_sleep {
            let mut min_sleep_time = f32::MAX;
            let lin_tol_sqr = LINEAR_SLEEP_TOLERANCE * LINEAR_SLEEP_TOLERANCE;
            let ang_tol_sqr = ANGULAR_SLEEP_TOLERANCE * ANGULAR_SLEEP_TOLERANCE;
            for &bh in &self.bodies {
                let b = &mut ctx.bodies[bh.0];
                if b.body_type == BodyType::Static {
                    continue;
                }
                if !b.auto_sleep
                    || b.angular_velocity * b.angular_velocity > ang_tol_sqr
                    || b.linear_velocity.dot(b.linear_velocity) > lin_tol_sqr
                {
                    b.sleep_time = 0.0;
                    min_sleep_time = 0.0;
                } else {
                    b.sleep_time += h;
                    min_sleep_time = min_sleep_time.min(b.sleep_time);
                }
            }
            if min_sleep_time >= TIME_TO_SLEEP && position_solved {
                for &bh in &self.bodies {
                    ctx.bodies[bh.0].sleep();
                }
            }
        }
    }
}

impl Island {
    /// Box2D 2.3's `b2Island::SolveTOI`: push the two impact bodies (island indices `toi_a`,
    /// `toi_b`) out of penetration, take that as the new start of their sweep, then solve
    /// velocities without warm starting and integrate the rest of the step.
    pub(crate) fn solve_toi(
        &mut self,
        sub_step: &TimeStep,
        toi_a: usize,
        toi_b: usize,
        bodies: &mut Arena<Body>,
        contacts: &Arena<Contact>,
        fixtures: &Arena<Fixture>,
    ) {
        self.positions.clear();
        self.velocities.clear();
        for &bh in &self.bodies {
            let b = &bodies[bh.0];
            self.positions.push(Position {
                c: b.sweep.c,
                a: b.sweep.a,
            });
            self.velocities.push(Velocity {
                v: b.linear_velocity,
                w: b.angular_velocity,
            });
        }
        self.solver
            .init(sub_step, &self.contacts, contacts, bodies, fixtures);
        for _ in 0..sub_step.position_iterations {
            if self
                .solver
                .solve_toi_position_constraints(&mut self.positions, toi_a, toi_b)
            {
                break;
            }
        }
        // Leap of faith: the corrected pose is the new safe start of the impact bodies' sweeps.
        for i in [toi_a, toi_b] {
            let b = &mut bodies[self.bodies[i].0];
            b.sweep.c0 = self.positions[i].c;
            b.sweep.a0 = self.positions[i].a;
        }
        // Warm-start impulses were applied by the discrete solve; TOI impulses are not stored
        // (they can be large).
        self.solver
            .initialize_velocity_constraints(&self.positions, &self.velocities, contacts);
        for _ in 0..sub_step.velocity_iterations {
            self.solver.solve_velocity_constraints(&mut self.velocities);
        }
        let h = sub_step.dt;
        for (i, &bh) in self.bodies.iter().enumerate() {
            let (mut c, mut a) = (self.positions[i].c, self.positions[i].a);
            let (mut v, mut w) = (self.velocities[i].v, self.velocities[i].w);
            let translation = h * v;
            if translation.dot(translation) > MAX_TRANSLATION * MAX_TRANSLATION {
                v *= MAX_TRANSLATION / translation.length();
            }
            let rotation = h * w;
            if rotation * rotation > MAX_ROTATION * MAX_ROTATION {
                w *= MAX_ROTATION / rotation.abs();
            }
            c += h * v;
            a += h * w;
            self.positions[i] = Position { c, a };
            self.velocities[i] = Velocity { v, w };
            let b = &mut bodies[bh.0];
            b.sweep.c = c;
            b.sweep.a = a;
            b.linear_velocity = v;
            b.angular_velocity = w;
            b.synchronize_transform();
        }
    }
}
