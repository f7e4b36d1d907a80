//! The broad phase and the contact list (Box2D 2.3's `b2ContactManager`): new pairs become
//! contacts, `collide` updates every manifold and drops contacts whose fat AABBs separated.

use super::arena::Arena;
use super::contact::{Contact, Side};
use crate::body::{Body, BodyType, ContactEdge};
use crate::collision::{can_collide, should_swap, BroadPhase};
use crate::fixture::Fixture;
use crate::handle::{BodyHandle, FixtureHandle};

pub(crate) struct ContactManager {
    pub broad_phase: BroadPhase<FixtureHandle>,
    pub contacts: Arena<Contact>,
    /// Head of the world contact list (most recently created first).
    pub head: Option<u32>,
    /// Reused buffer of new broad-phase pairs.
    pairs: Vec<(FixtureHandle, FixtureHandle)>,
}

impl ContactManager {
    pub fn new() -> ContactManager {
        ContactManager {
            broad_phase: BroadPhase::new(),
            contacts: Arena::default(),
            head: None,
            pairs: Vec::new(),
        }
    }

    /// Turns new broad-phase pairs into contacts (`FindNewContacts`). Pairs are gathered first
    /// and then added in the broad phase's order, which is what Box2D's callback does.
    pub fn find_new_contacts(&mut self, bodies: &mut Arena<Body>, fixtures: &Arena<Fixture>) {
        let mut pairs = std::mem::take(&mut self.pairs);
        pairs.clear();
        self.broad_phase.update_pairs(|a, b| pairs.push((a, b)));
        for &(a, b) in &pairs {
            self.add_pair(a, b, bodies, fixtures);
        }
        self.pairs = pairs;
    }

    /// Box2D's `b2ContactManager::AddPair`.
    fn add_pair(
        &mut self,
        fa: FixtureHandle,
        fb: FixtureHandle,
        bodies: &mut Arena<Body>,
        fixtures: &Arena<Fixture>,
    ) {
        let (fixture_a, fixture_b) = (&fixtures[fa.0], &fixtures[fb.0]);
        let (ba, bb) = (fixture_a.body, fixture_b.body);
        if ba == bb {
            return;
        }
        let exists = bodies[bb.0].contact_edges.iter().rev().any(|e| {
            if e.other != ba {
                return false;
            }
            let c = &self.contacts[e.contact];
            (c.fixture_a == fa && c.fixture_b == fb) || (c.fixture_a == fb && c.fixture_b == fa)
        });
        if exists {
            return;
        }
        if !bodies[bb.0].should_collide(ba, bodies[ba.0].body_type) {
            return;
        }
        if !fixture_a.filter.should_collide(&fixture_b.filter) {
            return;
        }
        let (ka, kb) = (fixture_a.shape.kind(), fixture_b.shape.kind());
        if !can_collide(ka, kb) {
            return;
        }
        let (fa, fb, ba, bb) = if should_swap(ka, kb) {
            (fb, fa, bb, ba)
        } else {
            (fa, fb, ba, bb)
        };
        let (fixture_a, fixture_b) = (&fixtures[fa.0], &fixtures[fb.0]);
        let contact = Contact::new(
            fa,
            fb,
            ba,
            bb,
            (fixture_a.friction * fixture_b.friction).sqrt(),
            fixture_a.restitution.max(fixture_b.restitution),
        );
        let id = self.contacts.insert(contact);
        self.link_front(id);
        bodies[ba.0].contact_edges.push(ContactEdge {
            contact: id,
            other: bb,
        });
        bodies[bb.0].contact_edges.push(ContactEdge {
            contact: id,
            other: ba,
        });
        if !fixture_a.is_sensor && !fixture_b.is_sensor {
            bodies[ba.0].wake();
            bodies[bb.0].wake();
        }
    }

    fn link_front(&mut self, id: u32) {
        let old_head = self.head;
        {
            let c = &mut self.contacts[id];
            c.prev = None;
            c.next = old_head;
        }
        if let Some(h) = old_head {
            self.contacts[h].prev = Some(id);
        }
        self.head = Some(id);
    }

    /// Box2D's `b2ContactManager::Destroy` (+ `b2Contact::Destroy`, which wakes the bodies of a
    /// touching non-sensor contact).
    pub fn destroy(&mut self, id: u32, bodies: &mut Arena<Body>, fixtures: &Arena<Fixture>) {
        let Some(c) = self.contacts.remove(id) else {
            return;
        };
        match c.prev {
            Some(p) => self.contacts[p].next = c.next,
            None => self.head = c.next,
        }
        if let Some(n) = c.next {
            self.contacts[n].prev = c.prev;
        }
        for b in [c.body_a, c.body_b] {
            let edges = &mut bodies[b.0].contact_edges;
            if let Some(pos) = edges.iter().position(|e| e.contact == id) {
                edges.remove(pos);
            }
        }
        let sensor = fixtures[c.fixture_a.0].is_sensor || fixtures[c.fixture_b.0].is_sensor;
        if c.manifold.point_count > 0 && !sensor {
            bodies[c.body_a.0].wake();
            bodies[c.body_b.0].wake();
        }
    }

    /// Box2D's `b2ContactManager::Collide`: the narrow phase for every contact with an awake
    /// non-static body, in world-list order (a touching change wakes bodies, which can enable
    /// contacts later in the list, so the order is kept).
    pub fn collide(&mut self, bodies: &mut Arena<Body>, fixtures: &Arena<Fixture>) {
        let mut cursor = self.head;
        while let Some(id) = cursor {
            let c = &self.contacts[id];
            cursor = c.next;
            let (fa, fb, ba, bb) = (c.fixture_a, c.fixture_b, c.body_a, c.body_b);
            let (fixture_a, fixture_b) = (&fixtures[fa.0], &fixtures[fb.0]);
            if c.filter_flag {
                if !bodies[bb.0].should_collide(ba, bodies[ba.0].body_type)
                    || !fixture_a.filter.should_collide(&fixture_b.filter)
                {
                    self.destroy(id, bodies, fixtures);
                    continue;
                }
                self.contacts[id].filter_flag = false;
            }
            let active = |b: BodyHandle| {
                let body = &bodies[b.0];
                body.awake && body.body_type != BodyType::Static
            };
            if !active(ba) && !active(bb) {
                continue;
            }
            let (Some(pa), Some(pb)) = (fixture_a.proxy, fixture_b.proxy) else {
                // A disabled body lost its proxies; its contacts cannot persist.
                self.destroy(id, bodies, fixtures);
                continue;
            };
            if !self.broad_phase.test_overlap(pa, pb) {
                self.destroy(id, bodies, fixtures);
                continue;
            }
            self.update_contact(id, bodies, fixtures);
        }
    }

    /// Re-evaluates one contact at the bodies' current transforms; a touching change wakes
    /// both bodies (Box2D's `b2Contact::Update`).
    pub fn update_contact(&mut self, id: u32, bodies: &mut Arena<Body>, fixtures: &Arena<Fixture>) {
        let c = &self.contacts[id];
        let (ba, bb) = (c.body_a, c.body_b);
        let (fixture_a, fixture_b) = (&fixtures[c.fixture_a.0], &fixtures[c.fixture_b.0]);
        let side_a = Side {
            shape: &fixture_a.shape,
            xf: bodies[ba.0].xf,
            is_sensor: fixture_a.is_sensor,
        };
        let side_b = Side {
            shape: &fixture_b.shape,
            xf: bodies[bb.0].xf,
            is_sensor: fixture_b.is_sensor,
        };
        if self.contacts[id].update(side_a, side_b) {
            bodies[ba.0].wake();
            bodies[bb.0].wake();
        }
    }

    /// Flags every contact of `body` with `other` for re-filtering (joint created/destroyed).
    pub fn flag_between(&mut self, body: &Body, other: BodyHandle) {
        for e in body.contact_edges.iter().rev() {
            if e.other == other {
                self.contacts[e.contact].filter_flag = true;
            }
        }
    }

    /// Contacts in world-list order.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &Contact)> {
        let mut cursor = self.head;
        std::iter::from_fn(move || {
            let id = cursor?;
            let c = &self.contacts[id];
            cursor = c.next;
            Some((id, c))
        })
    }
}
