//! Continuous collision (Box2D 2.3's `b2World::SolveTOI`): after the discrete solve, find the
//! earliest time of impact between a fast body (a bullet, or any dynamic body against a
//! static or kinematic one) and what it swept through, move both bodies back to that time,
//! solve a small island there and integrate the rest of the step; repeat until no impact is
//! left. Particles are not involved (liquidfun has its own anti-tunnelling pass).

use super::World;
use crate::body::BodyType;
use crate::collision::{time_of_impact, DistanceProxy, ToiInput, ToiState};
use crate::solver_data::TimeStep;

/// Largest number of sub-steps one contact may cause per step (`b2_maxSubSteps`).
const MAX_SUB_STEPS: u32 = 8;
/// Contacts per TOI island (`b2_maxTOIContacts`); bodies are limited to twice that.
const MAX_TOI_CONTACTS: usize = 32;

impl World {
    pub(crate) fn solve_toi(&mut self, step: &TimeStep) {
        for &h in &self.body_order {
            let b = &mut self.bodies[h.0];
            b.island_flag = false;
            b.sweep.alpha0 = 0.0;
        }
        let mut cursor = self.cm.head;
        while let Some(id) = cursor {
            let c = &mut self.cm.contacts[id];
            c.toi_flag = false;
            c.island_flag = false;
            c.toi_count = 0;
            c.toi = 1.0;
            cursor = c.next;
        }

        while let Some((min_contact, min_alpha)) = self.find_min_toi() {
            let (ba, bb) = {
                let c = &self.cm.contacts[min_contact];
                (c.body_a, c.body_b)
            };
            let backup_a = self.bodies[ba.0].sweep;
            let backup_b = self.bodies[bb.0].sweep;
            self.bodies[ba.0].advance(min_alpha);
            self.bodies[bb.0].advance(min_alpha);

            // The impact pose likely has new contact points.
            self.cm
                .update_contact(min_contact, &mut self.bodies, &self.fixtures);
            let c = &mut self.cm.contacts[min_contact];
            c.toi_flag = false;
            c.toi_count += 1;
            if !c.enabled || !c.touching {
                // Not solid after all: restore the sweeps and skip this contact.
                c.enabled = false;
                for (h, backup) in [(ba, backup_a), (bb, backup_b)] {
                    let b = &mut self.bodies[h.0];
                    b.sweep = backup;
                    b.synchronize_transform();
                }
                continue;
            }
            self.bodies[ba.0].wake();
            self.bodies[bb.0].wake();

            let island = &mut self.island;
            island.clear();
            for h in [ba, bb] {
                let b = &mut self.bodies[h.0];
                island.add_body(h, b);
                b.island_flag = true;
            }
            island.contacts.push(min_contact);
            self.cm.contacts[min_contact].island_flag = true;

            // Static, kinematic and bullet bodies touching the impact bodies join the island,
            // advanced to the impact time.
            for h in [ba, bb] {
                if self.bodies[h.0].body_type != BodyType::Dynamic {
                    continue;
                }
                for k in (0..self.bodies[h.0].contact_edges.len()).rev() {
                    if island.bodies.len() == 2 * MAX_TOI_CONTACTS
                        || island.contacts.len() == MAX_TOI_CONTACTS
                    {
                        break;
                    }
                    let edge = self.bodies[h.0].contact_edges[k];
                    let contact = &self.cm.contacts[edge.contact];
                    if contact.island_flag {
                        continue;
                    }
                    let other = &self.bodies[edge.other.0];
                    if other.body_type == BodyType::Dynamic
                        && !self.bodies[h.0].bullet
                        && !other.bullet
                    {
                        continue;
                    }
                    if self.fixtures[contact.fixture_a.0].is_sensor
                        || self.fixtures[contact.fixture_b.0].is_sensor
                    {
                        continue;
                    }
                    let backup = other.sweep;
                    if !other.island_flag {
                        self.bodies[edge.other.0].advance(min_alpha);
                    }
                    self.cm
                        .update_contact(edge.contact, &mut self.bodies, &self.fixtures);
                    let contact = &mut self.cm.contacts[edge.contact];
                    if !contact.enabled || !contact.touching {
                        let other = &mut self.bodies[edge.other.0];
                        other.sweep = backup;
                        other.synchronize_transform();
                        continue;
                    }
                    contact.island_flag = true;
                    island.contacts.push(edge.contact);
                    let other = &mut self.bodies[edge.other.0];
                    if other.island_flag {
                        continue;
                    }
                    other.island_flag = true;
                    if other.body_type != BodyType::Static {
                        other.wake();
                    }
                    island.add_body(edge.other, other);
                }
            }

            let dt = (1.0 - min_alpha) * step.dt;
            let sub_step = TimeStep {
                dt,
                inv_dt: 1.0 / dt,
                dt_ratio: 1.0,
                velocity_iterations: step.velocity_iterations,
                position_iterations: 20,
                warm_starting: false,
            };
            let (toi_a, toi_b) = (
                self.bodies[ba.0].island_index,
                self.bodies[bb.0].island_index,
            );
            island.solve_toi(
                &sub_step,
                toi_a,
                toi_b,
                &mut self.bodies,
                &self.cm.contacts,
                &self.fixtures,
            );

            // Reset island flags, move proxies, and invalidate the TOIs of displaced bodies.
            for i in 0..self.island.bodies.len() {
                let h = self.island.bodies[i];
                let b = &mut self.bodies[h.0];
                b.island_flag = false;
                if b.body_type != BodyType::Dynamic {
                    continue;
                }
                self.synchronize_fixtures(h);
                for e in &self.bodies[h.0].contact_edges {
                    let c = &mut self.cm.contacts[e.contact];
                    c.toi_flag = false;
                    c.island_flag = false;
                }
            }
            // New contacts may have formed (and stale ones go at the next collide).
            self.cm.find_new_contacts(&mut self.bodies, &self.fixtures);
        }
    }

    /// The contact with the earliest time of impact this step, if any is before the end,
    /// caching each contact's TOI (Box2D's first loop of `SolveTOI`).
    fn find_min_toi(&mut self) -> Option<(u32, f32)> {
        let mut min: Option<(u32, f32)> = None;
        let mut min_alpha = 1.0f32;
        let mut cursor = self.cm.head;
        while let Some(id) = cursor {
            let c = &self.cm.contacts[id];
            cursor = c.next;
            if !c.enabled || c.toi_count > MAX_SUB_STEPS {
                continue;
            }
            let alpha = if c.toi_flag {
                c.toi
            } else {
                let (fa, fb) = (&self.fixtures[c.fixture_a.0], &self.fixtures[c.fixture_b.0]);
                if fa.is_sensor || fb.is_sensor {
                    continue;
                }
                let (ba, bb) = (c.body_a, c.body_b);
                let (body_a, body_b) = (&self.bodies[ba.0], &self.bodies[bb.0]);
                let active_a = body_a.awake && body_a.body_type != BodyType::Static;
                let active_b = body_b.awake && body_b.body_type != BodyType::Static;
                if !active_a && !active_b {
                    continue;
                }
                let collide_a = body_a.bullet || body_a.body_type != BodyType::Dynamic;
                let collide_b = body_b.bullet || body_b.body_type != BodyType::Dynamic;
                // Two non-bullet dynamic bodies are left to the discrete solver.
                if !collide_a && !collide_b {
                    continue;
                }
                // Put the sweeps on the same time interval.
                let (alpha_a, alpha_b) = (body_a.sweep.alpha0, body_b.sweep.alpha0);
                let alpha0 = if alpha_a < alpha_b {
                    self.bodies[ba.0].sweep.advance(alpha_b);
                    alpha_b
                } else if alpha_b < alpha_a {
                    self.bodies[bb.0].sweep.advance(alpha_a);
                    alpha_a
                } else {
                    alpha_a
                };
                let input = ToiInput {
                    proxy_a: DistanceProxy::new(&fa.shape),
                    proxy_b: DistanceProxy::new(&fb.shape),
                    sweep_a: self.bodies[ba.0].sweep,
                    sweep_b: self.bodies[bb.0].sweep,
                    t_max: 1.0,
                };
                let output = time_of_impact(&input);
                let alpha = if output.state == ToiState::Touching {
                    (alpha0 + (1.0 - alpha0) * output.t).min(1.0)
                } else {
                    1.0
                };
                let c = &mut self.cm.contacts[id];
                c.toi = alpha;
                c.toi_flag = true;
                alpha
            };
            if alpha < min_alpha {
                min = Some((id, alpha));
                min_alpha = alpha;
            }
        }
        match min {
            Some((_, alpha)) if 1.0 - 10.0 * f32::EPSILON < alpha => None,
            other => other,
        }
    }
}
