//! The full particle tank (docs/model.md §2): a walled square filled with the paper's two
//! overlapping water groups.

use crate::environment::Environment;
use crate::error::{invalid, EnvResult};
use crate::guard::{WaterHeld, MIN_HELD_CLOSED};
use crate::settings::StepSettings;
use crate::swimmer::Swimmer;
use crate::water::WaterDef;
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_particles::{ParticleGroupDef, ParticleSystem};
use shoal_rigid::{BodyDef, BodyHandle, FixtureDef, PolygonShape, Shape, World};

/// A walled square tank.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TankDef {
    /// Interior side length, m (20 m in the paper's performance runs).
    pub side: f32,
    /// Centre of the tank, m (the gradient source sits here in the paper).
    pub center: Vec2,
    /// Wall thickness, m (walls are boxes just outside the interior).
    pub wall_thickness: f32,
    /// Number of identical overlapping water groups filling the interior (2 in the paper, to
    /// raise pressure).
    pub groups: u32,
    /// The water.
    pub water: WaterDef,
}

impl Default for TankDef {
    fn default() -> Self {
        TankDef {
            side: 20.0,
            center: Vec2::ZERO,
            wall_thickness: 1.0,
            groups: 2,
            water: WaterDef::default(),
        }
    }
}

impl TankDef {
    /// Checks the numbers.
    pub fn validate(&self) -> EnvResult<()> {
        if !(self.side.is_finite() && self.side > 0.0) {
            return Err(invalid("TankDef.side", self.side, "must be finite and > 0"));
        }
        if !self.center.is_finite() {
            return Err(invalid("TankDef.center", self.center, "must be finite"));
        }
        if !(self.wall_thickness.is_finite() && self.wall_thickness > 0.0) {
            return Err(invalid(
                "TankDef.wall_thickness",
                self.wall_thickness,
                "must be finite and > 0",
            ));
        }
        if self.groups == 0 {
            return Err(invalid("TankDef.groups", self.groups, "must be >= 1"));
        }
        self.water.validate()?;
        Ok(())
    }
}

/// Creates a static walled square of interior side `side` centred at `center`: four boxes of
/// thickness `thickness` just outside the interior, on one static body.
pub fn build_walls(
    world: &mut World,
    center: Vec2,
    side: f32,
    thickness: f32,
) -> EnvResult<BodyHandle> {
    let body = world.create_body(&BodyDef {
        position: center,
        ..BodyDef::default()
    })?;
    let h = 0.5 * side;
    let t = 0.5 * thickness;
    let boxes = [
        (Vec2::new(0.0, -h - t), h + thickness, t),
        (Vec2::new(h + t, 0.0), t, h + thickness),
        (Vec2::new(0.0, h + t), h + thickness, t),
        (Vec2::new(-h - t, 0.0), t, h + thickness),
    ];
    for (c, hx, hy) in boxes {
        let shape = Shape::Polygon(PolygonShape::new_oriented_box(hx, hy, c, 0.0)?);
        world.create_fixture(body, &FixtureDef::new(shape))?;
    }
    Ok(body)
}

/// Removes the particles created inside the swimmer's nodes and scales (the hollow cavity keeps
/// its water, as in the paper); returns how many.
pub fn clear_swimmer_volume(fluid: &mut ParticleSystem, world: &World, swimmer: &Swimmer) -> usize {
    let mut removed = 0;
    for b in swimmer.bodies() {
        let body = world.body(b);
        let xf = body.transform();
        for &f in body.fixtures() {
            removed += fluid.destroy_in_shape(world.fixture(f).shape(), &xf);
        }
    }
    removed
}

/// The tank environment.
pub struct Tank {
    /// Its definition.
    pub def: TankDef,
    fluid: ParticleSystem,
    walls: Option<BodyHandle>,
    particles_at_setup: usize,
}

impl Tank {
    /// A tank from `def` (water is created at setup, stepped as the simulation's settings say).
    pub fn new(def: TankDef) -> EnvResult<Tank> {
        def.validate()?;
        let fluid = ParticleSystem::new(def.water.particle_def(&StepSettings::default()))?;
        Ok(Tank {
            def,
            fluid,
            walls: None,
            particles_at_setup: 0,
        })
    }

    /// The wall body, once set up.
    pub fn walls(&self) -> Option<BodyHandle> {
        self.walls
    }
}

impl Environment for Tank {
    fn name(&self) -> &'static str {
        "tank"
    }

    fn setup(
        &mut self,
        world: &mut World,
        swimmer: &Swimmer,
        step: &StepSettings,
    ) -> EnvResult<()> {
        self.fluid = ParticleSystem::new(self.def.water.particle_def(step))?;
        let d = &self.def;
        self.walls = Some(build_walls(world, d.center, d.side, d.wall_thickness)?);
        let shape = Shape::Polygon(PolygonShape::new_box(0.5 * d.side, 0.5 * d.side)?);
        for _ in 0..d.groups {
            self.fluid
                .create_group(&ParticleGroupDef::new(shape, d.center))?;
        }
        clear_swimmer_volume(&mut self.fluid, world, swimmer);
        self.particles_at_setup = self.fluid.live_count();
        Ok(())
    }

    fn prepare_step(&mut self, _world: &mut World, _swimmer: &Swimmer, _dt: f32) -> EnvResult<()> {
        Ok(())
    }

    fn fluid(&self) -> Option<&ParticleSystem> {
        Some(&self.fluid)
    }

    fn fluid_mut(&mut self) -> Option<&mut ParticleSystem> {
        Some(&mut self.fluid)
    }

    fn water_held(&self) -> Option<WaterHeld> {
        // Inside the walls' outer faces: a particle pressed into a wall is not lost yet.
        let reach = 0.5 * self.def.side + self.def.wall_thickness;
        let held = self
            .fluid
            .positions()
            .iter()
            .filter(|p| (**p - self.def.center).abs().max_element() <= reach)
            .count();
        Some(WaterHeld {
            held,
            expected: self.particles_at_setup,
            min_fraction: MIN_HELD_CLOSED,
        })
    }
}
