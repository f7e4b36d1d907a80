//! The mobile tank (docs/model.md §2, the paper's Figure 16): a small walled tank that follows the
//! swimmer and holds pressure like the full tank; water that the trailing wall would sweep up
//! is re-created at the leading wall, so the water stays still in the world while the tank
//! slides over it (a current relative to the tank, none relative to still water around the
//! swimmer).
//!
//! How the walls move. Two options exist, and they differ in what the particle solver sees:
//! - a kinematic wall body given a velocity: liquidfun's anti-tunnelling ray starts at the
//!   particle carried along with the body's motion over the previous step (`xf · xf0⁻¹ · p`),
//!   and the body-contact damping sees the wall's velocity, so the trailing wall physically
//!   pushes the water ahead of it — a piston that drags a current along with the swimmer;
//! - a static wall body teleported with `set_transform`, which sets both transforms: no sweep,
//!   no wall velocity, the walls are a frame and not a piston.
//!
//! The tank's walls are not physical objects moving through the water; they stand for the
//! still water beyond them. So we teleport, and recycle: water the trailing wall leaves behind
//! re-enters at the leading wall.
//!
//! What is recycled must be the water that still water would bring in, and this is where the
//! wall's structure matters. liquidfun's collision holds a row of particles on every static
//! face, within its 5 mm slop (the next rows stand 0.12, 0.21, 0.33 m in), so the first 5 mm
//! hold about twenty times the bulk's density. A periodic wrap of whatever a small move leaves
//! beyond the trailing face (the paper's continuous follow, `step: 0`: the tank moves every
//! step by a first-order follow of the swimmer) therefore takes particles from that row only
//! and adds them to the leading face's row: over 5 mm of travel a whole row (0.12 m of water)
//! changes face. The leading face ends up over-dense, the trailing one bare, and the pressure
//! difference drives the water backwards: an idle swimmer's tank wobbling by 0.01–0.1 mm a
//! step sloshes at ±1.2 m/s, and under the synchronous gait the water streams back at −1 m/s
//! (docs/accuracy.md §6).
//!
//! So by default (`step` 0.12 m) the walls move in whole steps. They stand still, exactly a
//! static tank, until the follow point is a step away along an axis; then they jump one step,
//! and the water that the still water beyond the leading face brings in over a step (the
//! tank's mean density × step × side, fractions carried to the next jump) leaves through the
//! trailing face and enters at the leading one. What leaves is what lies nearest the trailing
//! wall (its row and whatever the jump put inside it), and each particle enters at the
//! distance from the leading face that it had from the trailing one: the row the trailing face
//! held becomes the leading face's row, the leading face's old row becomes the second, and the
//! count that crosses does not depend on how the water is layered. Velocities and parked
//! collision forces travel with the particles, so recycling moves no momentum. The swimmer's
//! speeds do not depend on the step chosen (0.06, 0.12 and 0.24 m give 1.02, 1.01 and 1.11 m/s
//! for the synchronous gait), where a purely geometric rule's did (0.70–1.86 m/s).

use crate::cloud::side_around_swimmer;
use crate::environment::Environment;
use crate::error::{invalid, positive, EnvResult};
use crate::guard::{WaterHeld, MIN_HELD_CLOSED};
use crate::settings::StepSettings;
use crate::swimmer::Swimmer;
use crate::tank::{build_walls, clear_swimmer_volume};
use crate::water::WaterDef;
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_particles::{ParticleGroupDef, ParticleSystem};
use shoal_rigid::settings::LINEAR_SLOP;
use shoal_rigid::{BodyHandle, PolygonShape, Shape, World};

/// The mobile tank's parameters; defaults follow the paper's tank.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MobileTankDef {
    /// Interior side, m. `None` sizes it from the swimmer: its length plus
    /// `reach_body_lengths` body lengths on each side (8 m for the triangle, 12 m for the jet).
    pub side: Option<f32>,
    /// How far the swimmer's influence on the water reaches beyond its faces, body lengths
    /// (1.5, docs/model.md §2).
    pub reach_body_lengths: f32,
    /// Wall thickness, m.
    pub wall_thickness: f32,
    /// Identical overlapping water groups filling the interior (2, as in the tank).
    pub groups: u32,
    /// Time constant of the tank centre's first-order follow of the swimmer's centre, s.
    /// Several stroke periods, so the walls follow travel, not the stroke's wobble. A longer
    /// one lets the triangle swim faster: much of what it gains in a closed tank comes from the
    /// flow it builds up against the fixed walls, which a moving tank does not keep
    /// (docs/reproduction.md, Fig. 13).
    pub follow_time_constant: f32,
    /// With `step` 0 (the continuous follow): largest distance the tank moves in one step, m
    /// (50 mm: 50 m/s, far above any swimmer's speed). The wrap is exact for any move shorter than the wall thickness: particles the
    /// trailing wall's new place leaves outside the interior are wrapped before the step, so
    /// even a move beyond liquidfun's 5 mm slop jumps no wall over a particle.
    pub max_step_displacement: f32,
    /// Length of the tank's moves, m; 0 moves it every step (the paper's continuous follow,
    /// whose recycling sloshes the water: module docs). With a step the walls stand still
    /// until the follow point is a whole step away along an axis, then jump by one step and
    /// recycle a step's worth of water from the trailing face to the leading one. 0.12 m is the
    /// spacing of the rows the water forms against a static wall.
    pub step: f32,
    /// Particles farther than this outside the interior, m (that is, deep in or beyond a
    /// wall), are deleted as strays.
    pub stray_margin: f32,
    /// The water.
    pub water: WaterDef,
}

impl Default for MobileTankDef {
    fn default() -> Self {
        MobileTankDef {
            side: None,
            reach_body_lengths: 1.5,
            wall_thickness: 1.0,
            groups: 2,
            follow_time_constant: 0.25,
            max_step_displacement: 0.05,
            step: 0.12,
            stray_margin: 0.5,
            water: WaterDef::default(),
        }
    }
}

impl MobileTankDef {
    /// Checks the numbers.
    pub fn validate(&self) -> EnvResult<()> {
        if let Some(side) = self.side {
            positive("MobileTankDef.side", side)?;
        }
        if !(self.reach_body_lengths.is_finite() && self.reach_body_lengths >= 0.0) {
            return Err(invalid(
                "MobileTankDef.reach_body_lengths",
                self.reach_body_lengths,
                "must be finite and >= 0",
            ));
        }
        positive("MobileTankDef.wall_thickness", self.wall_thickness)?;
        if self.groups == 0 {
            return Err(invalid("MobileTankDef.groups", self.groups, "must be >= 1"));
        }
        positive(
            "MobileTankDef.follow_time_constant",
            self.follow_time_constant,
        )?;
        positive(
            "MobileTankDef.max_step_displacement",
            self.max_step_displacement,
        )?;
        if self.max_step_displacement >= self.wall_thickness {
            return Err(invalid(
                "MobileTankDef.max_step_displacement",
                self.max_step_displacement,
                "must be below wall_thickness",
            ));
        }
        if !(self.step.is_finite() && self.step >= 0.0 && self.step < self.wall_thickness) {
            return Err(invalid(
                "MobileTankDef.step",
                self.step,
                "must be finite, >= 0 and below wall_thickness",
            ));
        }
        positive("MobileTankDef.stray_margin", self.stray_margin)?;
        self.water.validate()?;
        Ok(())
    }
}

/// The mobile tank environment.
pub struct MobileTank {
    /// Its definition.
    pub def: MobileTankDef,
    fluid: ParticleSystem,
    walls: Option<BodyHandle>,
    side: f32,
    center: Vec2,
    follow: Vec2,
    owed: f32,
    order: Vec<(f32, u32)>,
    /// Per slot: recycled by the current jump (scratch of `recycle_row`).
    chosen: Vec<bool>,
    recycled: u64,
    strays_deleted: u64,
    particles_at_setup: usize,
}

impl MobileTank {
    /// A mobile tank from `def` (walls and water are created at setup, around the swimmer).
    pub fn new(def: MobileTankDef) -> EnvResult<MobileTank> {
        def.validate()?;
        let fluid = ParticleSystem::new(def.water.particle_def(&StepSettings::default()))?;
        Ok(MobileTank {
            def,
            fluid,
            walls: None,
            side: 0.0,
            center: Vec2::ZERO,
            follow: Vec2::ZERO,
            owed: 0.0,
            order: Vec::new(),
            chosen: Vec::new(),
            recycled: 0,
            strays_deleted: 0,
            particles_at_setup: 0,
        })
    }

    /// Interior side, m (known after setup).
    pub fn side(&self) -> f32 {
        self.side
    }

    /// Centre of the tank (its wall body's origin), m.
    pub fn center(&self) -> Vec2 {
        self.center
    }

    /// The wall body, once set up.
    pub fn walls(&self) -> Option<BodyHandle> {
        self.walls
    }

    /// Particles moved from the trailing to the leading edge so far.
    pub fn recycled(&self) -> u64 {
        self.recycled
    }

    /// Strays deleted so far.
    pub fn strays_deleted(&self) -> u64 {
        self.strays_deleted
    }

    /// Wraps the particles the tank's move by `delta` left behind its trailing walls, and
    /// deletes strays.
    fn recycle(&mut self, delta: Vec2) -> EnvResult<()> {
        let h = 0.5 * self.side;
        let stray = h + self.def.stray_margin;
        // Slots appended by re-creation are beyond `n` and already inside.
        let n = self.fluid.len();
        for slot in 0..n {
            let p = self.fluid.positions()[slot];
            let u = p - self.center;
            let mut shift = Vec2::ZERO;
            for axis in 0..2 {
                if delta[axis] > 0.0 && u[axis] < -h {
                    shift[axis] = self.side;
                } else if delta[axis] < 0.0 && u[axis] > h {
                    shift[axis] = -self.side;
                }
            }
            let handle = self.fluid.handle(slot);
            if shift != Vec2::ZERO {
                // A zombie's handle is stale: skip it rather than resurrect it.
                if self.fluid.destroy_particle(handle).is_ok() {
                    // It enters as the still water beyond the leading wall stands for.
                    // Carrying its velocity over would carry the swimmer's wake, and the
                    // wall-clamped velocity liquidfun stores in particles pressed on the
                    // trailing wall, to the front as a head current.
                    let color = self.fluid.colors()[slot];
                    self.fluid.create_particle(p + shift, Vec2::ZERO, color)?;
                    self.recycled += 1;
                }
            } else if (u.x.abs() > stray || u.y.abs() > stray)
                && self.fluid.destroy_particle(handle).is_ok()
            {
                self.strays_deleted += 1;
            }
        }
        Ok(())
    }

    /// After a jump of the tank by `step` along `axis` in the direction `sign` (±1): as much
    /// water as the still water beyond the leading face brings in over one step (the tank's
    /// mean density × step × side, fractions carried to the next jump) leaves through the
    /// trailing face and enters at the leading one. The particles nearest the trailing wall go
    /// (the row it held on its face and whatever the jump put inside it first), each to the
    /// distance from the leading face that it had from the trailing one, so the row a static
    /// face holds forms on the leading face and none is doubled. Particles the jump leaves just
    /// beyond the trailing face are put back on it, as liquidfun's collision holds a row on a
    /// static face. Velocities and the collision's parked forces go with the particles: the
    /// recycling moves no momentum.
    fn recycle_row(&mut self, axis: usize, sign: f32) -> EnvResult<()> {
        let h = 0.5 * self.side;
        let step = self.def.step;
        let stray = h + self.def.stray_margin;
        let n = self.fluid.len();
        self.owed += self.fluid.live_count() as f32 * step / self.side;
        let k = (self.owed.floor() as usize).min(n);
        self.owed -= k as f32;
        // The k particles nearest the trailing wall: keys are the distance from the trailing
        // face before the jump. (Zombies exist only after a jump along the other axis in the
        // same step; one chosen is skipped below.)
        self.order.clear();
        for slot in 0..n {
            let u = self.fluid.positions()[slot] - self.center;
            let e = sign * u[axis] + h + step;
            self.order.push((e, slot as u32));
        }
        if k > 0 && k < n {
            self.order
                .select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
        }
        self.chosen.clear();
        self.chosen.resize(n, false);
        for &(_, slot) in &self.order[..k] {
            self.chosen[slot as usize] = true;
        }
        for slot in 0..n {
            let chosen = self.chosen[slot];
            let p = self.fluid.positions()[slot];
            let u = p - self.center;
            let handle = self.fluid.handle(slot);
            let depth = -h - sign * u[axis];
            if u.x.abs() > stray || u.y.abs() > stray {
                if self.fluid.destroy_particle(handle).is_ok() {
                    self.strays_deleted += 1;
                }
                continue;
            }
            if !chosen && depth <= 0.0 {
                continue;
            }
            let mut w = u;
            w[axis] = if chosen {
                sign * (h - (step - depth).max(LINEAR_SLOP))
            } else {
                sign * (-h + LINEAR_SLOP)
            };
            let (v, f, color) = (
                self.fluid.velocities()[slot],
                self.fluid.forces()[slot],
                self.fluid.colors()[slot],
            );
            // A zombie's handle is stale: skip it rather than resurrect it.
            if self.fluid.destroy_particle(handle).is_ok() {
                let created = self.fluid.create_particle(self.center + w, v, color)?;
                if let Some(s) = self.fluid.index_of(created) {
                    self.fluid.add_force_at(s, f);
                }
                if chosen {
                    self.recycled += 1;
                }
            }
        }
        Ok(())
    }
}

impl Environment for MobileTank {
    fn name(&self) -> &'static str {
        "mobile_tank"
    }

    fn setup(
        &mut self,
        world: &mut World,
        swimmer: &Swimmer,
        step: &StepSettings,
    ) -> EnvResult<()> {
        self.fluid = ParticleSystem::new(self.def.water.particle_def(step))?;
        let d = &self.def;
        self.side = side_around_swimmer(
            world,
            swimmer,
            d.side,
            d.reach_body_lengths,
            "MobileTankDef.side",
        )?;
        self.center = swimmer.pose(world).center;
        self.follow = self.center;
        self.walls = Some(build_walls(
            world,
            self.center,
            self.side,
            d.wall_thickness,
        )?);
        let shape = Shape::Polygon(PolygonShape::new_box(0.5 * self.side, 0.5 * self.side)?);
        for _ in 0..d.groups {
            self.fluid
                .create_group(&ParticleGroupDef::new(shape, self.center))?;
        }
        clear_swimmer_volume(&mut self.fluid, world, swimmer);
        self.particles_at_setup = self.fluid.live_count();
        Ok(())
    }

    fn prepare_step(&mut self, world: &mut World, swimmer: &Swimmer, dt: f32) -> EnvResult<()> {
        let target = swimmer.pose(world).center;
        let a = (dt / self.def.follow_time_constant).min(1.0);
        if self.def.step > 0.0 {
            self.follow += a * (target - self.follow);
            for axis in 0..2 {
                let off = self.follow[axis] - self.center[axis];
                if off.abs() >= self.def.step {
                    let sign = off.signum();
                    self.center[axis] += sign * self.def.step;
                    if let Some(walls) = self.walls {
                        world.set_transform(walls, self.center, 0.0)?;
                    }
                    self.recycle_row(axis, sign)?;
                }
            }
            return Ok(());
        }
        let delta = (a * (target - self.center)).clamp_length_max(self.def.max_step_displacement);
        if delta == Vec2::ZERO {
            return Ok(());
        }
        self.center += delta;
        if let Some(walls) = self.walls {
            world.set_transform(walls, self.center, 0.0)?;
        }
        self.recycle(delta)
    }

    fn fluid(&self) -> Option<&ParticleSystem> {
        Some(&self.fluid)
    }

    fn fluid_mut(&mut self) -> Option<&mut ParticleSystem> {
        Some(&mut self.fluid)
    }

    fn water_held(&self) -> Option<WaterHeld> {
        // Recycling moves particles across the tank; only strays are lost.
        Some(WaterHeld {
            held: self.fluid.live_count(),
            expected: self.particles_at_setup,
            min_fraction: MIN_HELD_CLOSED,
        })
    }
}
