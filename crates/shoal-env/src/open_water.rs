//! Open water: a square patch of still water around the swimmer, bounded by a ring of anchored
//! particles at the full tank's fill, the shoal's default reduced environment.
//!
//! What it stands for. The swimmer feels water within about a body length of its faces
//! (docs/model.md §2); beyond that the tank's water is at rest and at its rest fill. The patch
//! keeps the first and replaces the second by its boundary:
//! - the **ring**: a band at least one contact range wide (whole sites) just outside the patch, of particles held at
//!   the sites of a lattice fixed in the world, at the number density of the tank's water (two
//!   groups at liquidfun's stride: `2 / stride²`). Liquidfun's weight-to-pressure rule sees them
//!   as water, so water at the patch's edge has the weight, and so the pressure, it has inside
//!   the tank, without a confining spring; held at rest, they are the far field the swimmer's
//!   wake pushes against;
//! - **whole lattice steps**: the patch follows the swimmer by moving its ring one site at a
//!   time. Ring particles the move leaves inside the patch are released as still water; water
//!   the move leaves inside the ring, or beyond it, is deleted; new ring sites get new anchored
//!   particles. No particle is ever pushed by a moving boundary, so the water does not travel
//!   with the swimmer (the cloud's spring, acting in the swimmer's frame, drags its halo along);
//! - **absorption**: free water that presses more than half a site into the ring is deleted,
//!   as it would flow on into the still water beyond.

use crate::cloud::side_around_swimmer;
use crate::environment::Environment;
use crate::error::{invalid, non_negative, positive, EnvResult};
use crate::settings::StepSettings;
use crate::swimmer::Swimmer;
use crate::tank::clear_swimmer_volume;
use crate::water::WaterDef;
use glam::{IVec2, Vec2};
use serde::{Deserialize, Serialize};
use shoal_particles::{ParticleHandle, ParticleSystem};
use shoal_rigid::World;

/// Open water's parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OpenWaterDef {
    /// Side of the patch of free water, m. `None` sizes it from the swimmer: its length plus
    /// `reach_body_lengths` body lengths on each side.
    pub side: Option<f32>,
    /// Margin of the patch beyond the swimmer on each side, body lengths.
    pub reach_body_lengths: f32,
    /// Width of the anchored ring, in particle diameters (1: liquidfun's contact range, so
    /// water at the patch's edge sees a full neighbourhood).
    pub ring_diameters: f32,
    /// Number density of the ring and the initial water, in particles per liquidfun lattice
    /// cell (`stride²`). The tank's two overlapping groups are 2; more makes up for the water
    /// the compliant ring lets spread. It also sets the ring's width in sites,
    /// `ceil(ring_diameters · diameter / spacing)` with `spacing = stride / √fill`: up to 2.2 the
    /// ring is two sites (0.25 m) wide and the anti-phase gait swims forwards, from 2.25 three
    /// (0.36 m) and it backs as in the tank (docs/accuracy.md, "The default reduced
    /// environment").
    pub fill: f32,
    /// Time over which a ring particle is brought back to its site, s (0: within the step,
    /// a rigid anchor; longer holds it compliantly, so it yields to the flow like water).
    /// Rigid, the ring half a body length from the faces blocks the flow around the swimmer;
    /// 0.15 s lets the water leak away. Between, the gaits' agreement with the tank is best at
    /// 0.025–0.03 s (docs/accuracy.md).
    pub ring_hold_time: f32,
    /// How far, m, the swimmer's centre may move from the patch's centre along an axis before
    /// the patch moves by whole sites to catch up (hysteresis, so the stroke's wobble does not
    /// move the ring back and forth; at least half a site). The swimmer runs this far ahead of
    /// the patch's centre, closer to the leading ring, so the forward gait depends on it.
    /// The default (0.1 m), with `fill` 2.4 and `ring_hold_time` 0.025 s, was chosen from a scan
    /// over sixteen random starts for the synchronous, lead and anti-phase gaits' agreement with
    /// the tank, and checked on sixteen others (docs/accuracy.md).
    pub follow_slack: f32,
    /// Relaxation rate, 1/s, of free water's velocity towards rest in the band of width
    /// `sponge_width` inside the ring (0: none).
    pub sponge_rate: f32,
    /// Width of the sponge band, m.
    pub sponge_width: f32,
    /// Colour tag of free water.
    pub water_color: u32,
    /// Colour tag of ring particles (it identifies them; must differ from `water_color`).
    pub ring_color: u32,
    /// The water.
    pub water: WaterDef,
}

impl Default for OpenWaterDef {
    fn default() -> Self {
        OpenWaterDef {
            side: None,
            reach_body_lengths: 0.25,
            ring_diameters: 1.0,
            fill: 2.4,
            ring_hold_time: 0.025,
            follow_slack: 0.1,
            sponge_rate: 0.0,
            sponge_width: 0.3,
            water_color: 0,
            ring_color: 3,
            water: WaterDef::default(),
        }
    }
}

impl OpenWaterDef {
    /// Checks the numbers.
    pub fn validate(&self) -> EnvResult<()> {
        if let Some(side) = self.side {
            positive("OpenWaterDef.side", side)?;
        }
        non_negative("OpenWaterDef.reach_body_lengths", self.reach_body_lengths)?;
        positive("OpenWaterDef.ring_diameters", self.ring_diameters)?;
        positive("OpenWaterDef.fill", self.fill)?;
        non_negative("OpenWaterDef.ring_hold_time", self.ring_hold_time)?;
        non_negative("OpenWaterDef.follow_slack", self.follow_slack)?;
        non_negative("OpenWaterDef.sponge_rate", self.sponge_rate)?;
        non_negative("OpenWaterDef.sponge_width", self.sponge_width)?;
        if self.ring_color == self.water_color {
            return Err(invalid(
                "OpenWaterDef.ring_color",
                self.ring_color,
                "must differ from water_color",
            ));
        }
        self.water.validate()?;
        Ok(())
    }
}

/// One anchored ring particle.
#[derive(Clone, Copy, Debug)]
struct Anchor {
    site: IVec2,
    handle: ParticleHandle,
}

/// The open-water environment.
pub struct OpenWater {
    /// Its definition.
    pub def: OpenWaterDef,
    fluid: ParticleSystem,
    /// Site spacing of the ring's lattice, m.
    spacing: f32,
    /// Patch half-width in sites (free water within `(inner + 0.5) · spacing` of the centre).
    inner: i32,
    /// Ring width in sites.
    ring: i32,
    /// Patch centre, in sites.
    center: IVec2,
    anchors: Vec<Anchor>,
    kept: Vec<Anchor>,
    /// `hold`'s scratch: free particles to delete, and those in the sponge band.
    doomed: Vec<u32>,
    damped: Vec<u32>,
    released: u64,
    absorbed: u64,
}

impl OpenWater {
    /// Open water from `def` (the water is created at setup, around the swimmer).
    pub fn new(def: OpenWaterDef) -> EnvResult<OpenWater> {
        def.validate()?;
        let fluid = ParticleSystem::new(def.water.particle_def(&StepSettings::default()))?;
        // `fill` particles per lattice cell of liquidfun's stride.
        let stride = 0.75 * def.water.diameter();
        let spacing = stride / def.fill.sqrt();
        Ok(OpenWater {
            def,
            fluid,
            spacing,
            inner: 0,
            ring: 0,
            center: IVec2::ZERO,
            anchors: Vec::new(),
            kept: Vec::new(),
            doomed: Vec::new(),
            damped: Vec::new(),
            released: 0,
            absorbed: 0,
        })
    }

    /// Side of the patch of free water, m (known after setup).
    pub fn side(&self) -> f32 {
        (2 * self.inner + 1) as f32 * self.spacing
    }

    /// Centre of the patch, m.
    pub fn center(&self) -> Vec2 {
        self.site_position(self.center)
    }

    /// Anchored ring particles.
    pub fn ring_count(&self) -> usize {
        self.anchors.len()
    }

    /// Ring particles released as free water so far (the patch moving forward).
    pub fn released(&self) -> u64 {
        self.released
    }

    /// Free particles deleted so far (left behind, or pressed into the ring).
    pub fn absorbed(&self) -> u64 {
        self.absorbed
    }

    fn site_position(&self, site: IVec2) -> Vec2 {
        site.as_vec2() * self.spacing
    }

    /// Chebyshev distance of `site` from the centre, in sites.
    fn site_distance(&self, site: IVec2) -> i32 {
        (site - self.center).abs().max_element()
    }

    fn in_ring(&self, site: IVec2) -> bool {
        let r = self.site_distance(site);
        r > self.inner && r <= self.inner + self.ring
    }

    /// Creates anchored particles on every ring site around `center` that `had` (the previous
    /// ring's test) did not cover.
    fn fill_ring(&mut self, had: impl Fn(IVec2) -> bool) -> EnvResult<()> {
        let reach = self.inner + self.ring;
        for y in -reach..=reach {
            for x in -reach..=reach {
                let site = self.center + IVec2::new(x, y);
                if self.in_ring(site) && !had(site) {
                    let p = self.site_position(site);
                    let handle = self
                        .fluid
                        .create_particle(p, Vec2::ZERO, self.def.ring_color)?;
                    self.anchors.push(Anchor { site, handle });
                }
            }
        }
        Ok(())
    }

    /// Moves the patch to `to` (in sites): releases ring particles now inside, deletes those
    /// now outside, anchors the new ring sites.
    fn move_to(&mut self, to: IVec2) -> EnvResult<()> {
        let from = self.center;
        let (inner, ring) = (self.inner, self.ring);
        let old_ring = move |site: IVec2| {
            let r = (site - from).abs().max_element();
            r > inner && r <= inner + ring
        };
        self.center = to;
        self.kept.clear();
        let mut anchors = std::mem::take(&mut self.anchors);
        for a in anchors.drain(..) {
            if self.in_ring(a.site) {
                self.kept.push(a);
                continue;
            }
            let Some(slot) = self.fluid.index_of(a.handle) else {
                continue;
            };
            let p = self.fluid.positions()[slot];
            let _ = self.fluid.destroy_particle(a.handle);
            if self.site_distance(a.site) <= self.inner {
                // Still water the patch has moved over: free it, at rest where it stands.
                self.fluid
                    .create_particle(p, Vec2::ZERO, self.def.water_color)?;
                self.released += 1;
            }
        }
        self.anchors = anchors;
        std::mem::swap(&mut self.anchors, &mut self.kept);
        self.fill_ring(old_ring)
    }

    /// Holds the ring at its sites, deletes free water beyond the patch, relaxes the sponge.
    fn hold(&mut self, dt: f32) {
        for a in &self.anchors {
            if let Some(slot) = self.fluid.index_of(a.handle) {
                // The velocity that brings it back to its site over this step: the solver's
                // push of the last step is undone, and the ring stays at rest on average.
                let p = self.fluid.positions()[slot];
                let site = a.site.as_vec2() * self.spacing;
                self.fluid.velocities_mut()[slot] = (site - p) / dt.max(self.def.ring_hold_time);
            }
        }
        let c = self.site_position(self.center);
        let edge = (self.inner as f32 + 0.5) * self.spacing;
        let limit = edge + 0.5 * self.spacing;
        let sponge_from = edge - self.def.sponge_width;
        let relax = (self.def.sponge_rate * dt).min(1.0);
        // One read-only pass finds what to delete and what to damp; the writes follow.
        self.doomed.clear();
        self.damped.clear();
        let ring = self.def.ring_color;
        for (slot, (&p, &color)) in self
            .fluid
            .positions()
            .iter()
            .zip(self.fluid.colors())
            .enumerate()
        {
            if color == ring {
                continue;
            }
            let r = (p - c).abs().max_element();
            if r > limit {
                self.doomed.push(slot as u32);
            } else if relax > 0.0 && r > sponge_from {
                self.damped.push(slot as u32);
            }
        }
        for &slot in &self.doomed {
            let handle = self.fluid.handle(slot as usize);
            if self.fluid.destroy_particle(handle).is_ok() {
                self.absorbed += 1;
            }
        }
        let v = self.fluid.velocities_mut();
        for &slot in &self.damped {
            v[slot as usize] *= 1.0 - relax;
        }
    }
}

impl Environment for OpenWater {
    fn name(&self) -> &'static str {
        "open_water"
    }

    fn setup(
        &mut self,
        world: &mut World,
        swimmer: &Swimmer,
        step: &StepSettings,
    ) -> EnvResult<()> {
        self.fluid = ParticleSystem::new(self.def.water.particle_def(step))?;
        let d = &self.def;
        let side = side_around_swimmer(
            world,
            swimmer,
            d.side,
            d.reach_body_lengths,
            "OpenWaterDef.side",
        )?;
        self.inner = ((0.5 * side / self.spacing - 0.5).round() as i32).max(1);
        self.ring = ((d.ring_diameters * d.water.diameter() / self.spacing).ceil() as i32).max(1);
        self.center = (swimmer.pose(world).center / self.spacing)
            .round()
            .as_ivec2();
        // The water starts at rest on the ring's lattice: the tank's fill, without the two
        // coincident groups' violent start.
        let n = self.inner;
        for y in -n..=n {
            for x in -n..=n {
                let p = self.site_position(self.center + IVec2::new(x, y));
                self.fluid.create_particle(p, Vec2::ZERO, d.water_color)?;
            }
        }
        self.fill_ring(|_| false)?;
        clear_swimmer_volume(&mut self.fluid, world, swimmer);
        Ok(())
    }

    fn prepare_step(&mut self, world: &mut World, swimmer: &Swimmer, dt: f32) -> EnvResult<()> {
        let target = swimmer.pose(world).center;
        let offset = target - self.site_position(self.center);
        let slack = self.def.follow_slack.max(0.5 * self.spacing);
        let mut to = self.center;
        for axis in 0..2 {
            if offset[axis].abs() > slack {
                to[axis] = (target[axis] / self.spacing).round() as i32;
            }
        }
        if to != self.center {
            self.move_to(to)?;
        }
        self.hold(dt);
        Ok(())
    }

    fn fluid(&self) -> Option<&ParticleSystem> {
        Some(&self.fluid)
    }

    fn fluid_mut(&mut self) -> Option<&mut ParticleSystem> {
        Some(&mut self.fluid)
    }
}
