//! The particle cloud (docs/model.md §2; the paper's "reduced particle-based simulation"): water only
//! in a square centred on the swimmer and moving with it, held by a weak inward force, with one
//! particle a step exchanged from a random place to just outside the edge the swimmer swims
//! towards, which induces a current against the swimmer's motion.

use crate::environment::Environment;
use crate::error::{invalid, non_negative, positive, EnvResult};
use crate::guard::{WaterHeld, MIN_HELD_CLOUD};
use crate::settings::StepSettings;
use crate::swimmer::Swimmer;
use crate::tank::clear_swimmer_volume;
use crate::water::WaterDef;
use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use shoal_particles::{ParticleGroupDef, ParticleSystem};
use shoal_rigid::{PolygonShape, Shape, World};

/// The particle cloud's parameters; defaults are the paper's behaviour.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParticleCloudDef {
    /// Side of the confining square, m. `None` sizes it from the swimmer: its length plus
    /// `reach_body_lengths` body lengths on each side (3.2 m for the 2.1 m triangle).
    pub side: Option<f32>,
    /// Margin of the confining square beyond the swimmer on each side, body lengths (0.25).
    /// The weakly held water, created over `creation_area_ratio` times the square, spreads
    /// past it: with the triangle its edge settles about 0.9–1.1 body lengths beyond the faces
    /// (the swimmer's influence on the water falls to almost nil at about 1.5, docs/model.md
    /// §2). It holds about 1,040 particles, a twenty-second of the 20 m tank's. 0.25 is the
    /// smallest margin measured that keeps Swimmer B's chemotaxis (docs/reproduction.md); what
    /// it costs in the open-loop gaits, and the other sizes, are in docs/accuracy.md.
    pub reach_body_lengths: f32,
    /// Area the water is created over, as a multiple of the confining square's area (2: the
    /// paper confines the cloud to about half the area it is created in, to raise pressure).
    pub creation_area_ratio: f32,
    /// Identical overlapping water groups created (2, as in the tank).
    pub groups: u32,
    /// Inward acceleration per metre a particle is beyond the boundary, 1/s² (applied per
    /// axis, only outside). "Weak" is relative to liquidfun's pressure, whose acceleration is
    /// about `pressure_strength · d / dt²` ≈ 12 500 m/s² per unit of excess weight at the
    /// paper's settings: 1000 1/s² cannot compress the water (its bulk stays at about the
    /// size it was created, with a halo beyond the edge), but holds it; much weaker springs
    /// lose particles past the stray margin and leave the water too thin to push on.
    pub restoring_stiffness: f32,
    /// Largest inward restoring acceleration of the spring part, m/s² (bounds the push on far
    /// strays).
    pub max_restoring_acceleration: f32,
    /// Take the restoring spring's net push back from all the water, spread evenly, so that
    /// holding the water together adds no momentum to it (`false`, the paper's plain spring).
    /// The spring acts in the frame of the square, which moves with the swimmer, so water
    /// left behind at the trailing edge is pulled along and drags the cloud with the swimmer
    /// (the positive feedback of docs/model.md §2; Swimmer C's runaway in docs/reproduction.md).
    /// Taking the push back is no cure: swimmer and cloud then form a closed system whose
    /// centre of mass cannot move, the 0.25 kg of water cannot take up the 4.5 kg swimmer's
    /// momentum, and the swimmer stalls. The open water the cloud stands for must be able to
    /// absorb momentum; the mobile tank's walls do.
    pub momentum_neutral_restoring: bool,
    /// Damping rate of the outward velocity of particles beyond the boundary, 1/s (inward
    /// motion is left alone, so injected particles drift in freely). Without it the spray of
    /// the two groups' violent start (docs/model.md §1: kicks near 50 m/s) outruns any weak spring.
    pub restoring_damping: f32,
    /// Particles deleted at random and re-created in front each step (1 in the paper). The
    /// injection shifts the cloud's centroid forward without moving water, which cancels the
    /// positive feedback of the moving boundary dragging the water along with the swimmer; at
    /// the paper's 1 a step it cancels only part of it here, at 2 a step it holds the water
    /// nearly still (docs/reproduction.md, Swimmer C).
    pub exchanges_per_step: u32,
    /// How far outside the boundary new particles are created, m.
    pub injection_offset: f32,
    /// Time constant of the swimmer-velocity average that picks the leading edges, s (several
    /// stroke periods, so the choice follows travel, not the stroke).
    pub velocity_time_constant: f32,
    /// Below this averaged swimmer speed, m/s, the injection edge is chosen uniformly.
    pub min_heading_speed: f32,
    /// Particles farther than this beyond the boundary, m, are deleted as strays.
    pub stray_margin: f32,
    /// Extra injections per step, beyond the exchanges, that replace deleted strays until the
    /// count is back to its initial value.
    pub max_refill_per_step: u32,
    /// The colour tag of new particles alternates every this many injections.
    pub band_injections: u32,
    /// Colour tag of the water created at setup.
    pub water_color: u32,
    /// The two alternating colour tags of injected particles.
    pub band_colors: [u32; 2],
    /// Seed of the exchange RNG (which particle, which edge, where on it).
    pub seed: u64,
    /// The water.
    pub water: WaterDef,
}

impl Default for ParticleCloudDef {
    fn default() -> Self {
        ParticleCloudDef {
            side: None,
            reach_body_lengths: 0.25,
            creation_area_ratio: 2.0,
            groups: 2,
            restoring_stiffness: 1000.0,
            max_restoring_acceleration: 5000.0,
            momentum_neutral_restoring: false,
            restoring_damping: 50.0,
            exchanges_per_step: 1,
            injection_offset: 0.25,
            velocity_time_constant: 0.25,
            min_heading_speed: 0.01,
            stray_margin: 3.0,
            max_refill_per_step: 4,
            band_injections: 250,
            water_color: 0,
            band_colors: [1, 2],
            seed: 0,
            water: WaterDef::default(),
        }
    }
}

impl ParticleCloudDef {
    /// Checks the numbers.
    pub fn validate(&self) -> EnvResult<()> {
        if let Some(side) = self.side {
            positive("ParticleCloudDef.side", side)?;
        }
        non_negative(
            "ParticleCloudDef.reach_body_lengths",
            self.reach_body_lengths,
        )?;
        if !(self.creation_area_ratio.is_finite() && self.creation_area_ratio >= 1.0) {
            return Err(invalid(
                "ParticleCloudDef.creation_area_ratio",
                self.creation_area_ratio,
                "must be finite and >= 1",
            ));
        }
        if self.groups == 0 {
            return Err(invalid(
                "ParticleCloudDef.groups",
                self.groups,
                "must be >= 1",
            ));
        }
        positive(
            "ParticleCloudDef.restoring_stiffness",
            self.restoring_stiffness,
        )?;
        if self.restoring_stiffness > crate::limits::MAX_RESTORING_STIFFNESS {
            return Err(invalid(
                "ParticleCloudDef.restoring_stiffness",
                self.restoring_stiffness,
                "must be <= 1e12 (limits::MAX_RESTORING_STIFFNESS)",
            ));
        }
        positive(
            "ParticleCloudDef.max_restoring_acceleration",
            self.max_restoring_acceleration,
        )?;
        non_negative("ParticleCloudDef.restoring_damping", self.restoring_damping)?;
        non_negative("ParticleCloudDef.injection_offset", self.injection_offset)?;
        positive(
            "ParticleCloudDef.velocity_time_constant",
            self.velocity_time_constant,
        )?;
        non_negative("ParticleCloudDef.min_heading_speed", self.min_heading_speed)?;
        positive("ParticleCloudDef.stray_margin", self.stray_margin)?;
        if self.stray_margin <= self.injection_offset {
            return Err(invalid(
                "ParticleCloudDef.stray_margin",
                self.stray_margin,
                "must exceed injection_offset (new particles would be strays)",
            ));
        }
        if self.band_injections == 0 {
            return Err(invalid(
                "ParticleCloudDef.band_injections",
                self.band_injections,
                "must be >= 1",
            ));
        }
        self.water.validate()?;
        Ok(())
    }
}

/// The swimmer's length for sizing environments, m: the largest distance across its fixtures
/// (their vertices and circles, skins included). Unlike an axis-aligned box this does not
/// depend on the heading, so every start of a set gets the same amount of water (sized from
/// the box, runs of one 40-start cloud set held between 1,234 and 1,444 particles).
pub fn swimmer_length(world: &World, swimmer: &Swimmer) -> f32 {
    let mut points: Vec<(Vec2, f32)> = Vec::new();
    for b in swimmer.bodies() {
        let xf = world.body(b).transform();
        for &f in world.body(b).fixtures() {
            match *world.fixture(f).shape() {
                Shape::Circle(c) => points.push((xf.apply(c.center), c.radius)),
                Shape::Polygon(ref p) => {
                    points.extend(p.vertices().iter().map(|&v| (xf.apply(v), p.radius)))
                }
                Shape::Edge(e) => {
                    points.push((xf.apply(e.v1), e.radius));
                    points.push((xf.apply(e.v2), e.radius));
                }
            }
        }
    }
    let mut longest = 0.0f32;
    for (i, &(a, ra)) in points.iter().enumerate() {
        for &(b, rb) in &points[i + 1..] {
            longest = longest.max(a.distance(b) + ra + rb);
        }
    }
    if longest.is_finite() {
        longest
    } else {
        0.0
    }
}

/// Exponential average of the swimmer's velocity from its centre's steps.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct VelocityAverage {
    last: Option<Vec2>,
    /// The average, m/s.
    pub(crate) value: Vec2,
}

impl VelocityAverage {
    pub(crate) fn update(&mut self, center: Vec2, dt: f32, time_constant: f32) {
        if let Some(last) = self.last {
            let a = (dt / time_constant).min(1.0);
            self.value += a * ((center - last) / dt - self.value);
        }
        self.last = Some(center);
    }
}

/// The particle cloud environment.
///
/// ```
/// use glam::Vec2;
/// use shoal_env::{ParticleCloud, ParticleCloudDef, Simulation, StepSettings, SwimmerSpec};
/// use shoal_swimmers::Chemotaxis;
///
/// let cloud = ParticleCloud::new(ParticleCloudDef { seed: 3, ..Default::default() }).unwrap();
/// let sim = Simulation::new(
///     &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerA),
///     Vec2::ZERO,
///     0.0,
///     Box::new(cloud),
///     Vec2::new(10.0, 0.0),
///     StepSettings::default(),
/// )
/// .unwrap();
/// // Sized from the 2 m triangle: a 3.2 m square, water created over twice its area.
/// assert!((950..1150).contains(&sim.sample().particles));
/// ```
pub struct ParticleCloud {
    /// Its definition.
    pub def: ParticleCloudDef,
    fluid: ParticleSystem,
    rng: Pcg64,
    side: f32,
    center: Vec2,
    velocity: VelocityAverage,
    target_count: usize,
    injections: u64,
    strays_deleted: u64,
}

impl ParticleCloud {
    /// A cloud from `def` (water is created at setup, around the swimmer).
    pub fn new(def: ParticleCloudDef) -> EnvResult<ParticleCloud> {
        def.validate()?;
        let fluid = ParticleSystem::new(def.water.particle_def(&StepSettings::default()))?;
        let rng = Pcg64::seed_from_u64(def.seed);
        Ok(ParticleCloud {
            def,
            fluid,
            rng,
            side: 0.0,
            center: Vec2::ZERO,
            velocity: VelocityAverage::default(),
            target_count: 0,
            injections: 0,
            strays_deleted: 0,
        })
    }

    /// Side of the confining square, m (known after setup).
    pub fn side(&self) -> f32 {
        self.side
    }

    /// Centre of the confining square, m (the swimmer's centre at the last upkeep).
    pub fn center(&self) -> Vec2 {
        self.center
    }

    /// Live particle count the cloud keeps (its count after setup).
    pub fn target_count(&self) -> usize {
        self.target_count
    }

    /// Particles injected so far.
    pub fn injections(&self) -> u64 {
        self.injections
    }

    /// Strays deleted so far.
    pub fn strays_deleted(&self) -> u64 {
        self.strays_deleted
    }

    /// The averaged swimmer velocity that picks the injection edge, m/s.
    pub fn swimmer_velocity(&self) -> Vec2 {
        self.velocity.value
    }

    /// Pushes particles beyond the boundary inwards, and deletes strays; returns how many
    /// strays were deleted.
    fn restore(&mut self, dt: f32) -> usize {
        let d = &self.def;
        let h = 0.5 * self.side;
        let stray = h + d.stray_margin;
        let live_before = self.fluid.live_count();
        // Explicit damping would reverse the velocity for rate * dt > 1; cap it at removal.
        let damp = (d.restoring_damping * dt).min(1.0);
        let mut spring_push = Vec2::ZERO;
        for slot in 0..self.fluid.len() {
            let u = self.fluid.positions()[slot] - self.center;
            if u.x.abs() > stray || u.y.abs() > stray {
                // Destroying twice is a no-op, so a zombie slot costs nothing here.
                let handle = self.fluid.handle(slot);
                let _ = self.fluid.destroy_particle(handle);
                continue;
            }
            let excess = Vec2::new(
                (u.x.abs() - h).max(0.0) * u.x.signum(),
                (u.y.abs() - h).max(0.0) * u.y.signum(),
            );
            if excess != Vec2::ZERO {
                let spring = (-d.restoring_stiffness * excess)
                    .clamp_length_max(d.max_restoring_acceleration);
                let v = self.fluid.velocities()[slot];
                // Outward velocity along each axis on which the particle is outside.
                let outward = Vec2::new(
                    if excess.x * v.x > 0.0 { v.x } else { 0.0 },
                    if excess.y * v.y > 0.0 { v.y } else { 0.0 },
                );
                spring_push += spring * dt;
                self.fluid
                    .add_velocity_at(slot, spring * dt - damp * outward);
            }
        }
        let slots = self.fluid.len();
        if d.momentum_neutral_restoring && slots > 0 && spring_push != Vec2::ZERO {
            // Every particle has the same mass, so an even share of the velocity change
            // cancels the spring's momentum (up to the share of the few slots destroyed this
            // step, which are dropped at the next sort).
            let share = -spring_push / slots as f32;
            for slot in 0..slots {
                self.fluid.add_velocity_at(slot, share);
            }
        }
        let deleted = live_before - self.fluid.live_count();
        self.strays_deleted += deleted as u64;
        deleted
    }

    /// Deletes one live particle chosen at random (a few tries past zombies).
    fn delete_random(&mut self) {
        let n = self.fluid.len();
        if n == 0 {
            return;
        }
        for _ in 0..8 {
            let slot = self.rng.gen_range(0..n);
            let handle = self.fluid.handle(slot);
            if self.fluid.destroy_particle(handle).is_ok() {
                return;
            }
        }
    }

    /// Creates one particle just outside an edge the swimmer is moving towards.
    fn inject(&mut self) -> EnvResult<()> {
        let d = &self.def;
        let v = self.velocity.value;
        let (ax, ay) = (v.x.abs(), v.y.abs());
        let normal = if ax + ay < d.min_heading_speed {
            [Vec2::X, Vec2::Y, -Vec2::X, -Vec2::Y][self.rng.gen_range(0..4)]
        } else if self.rng.gen::<f32>() * (ax + ay) < ax {
            Vec2::new(v.x.signum(), 0.0)
        } else {
            Vec2::new(0.0, v.y.signum())
        };
        let h = 0.5 * self.side;
        let along = self.rng.gen_range(-h..h);
        let tangent = normal.perp();
        let p = self.center + (h + d.injection_offset) * normal + along * tangent;
        let band = (self.injections / d.band_injections as u64) % 2;
        let color = d.band_colors[band as usize];
        self.fluid.create_particle(p, Vec2::ZERO, color)?;
        self.injections += 1;
        Ok(())
    }
}

/// The side of a square of water around the swimmer: `side` if given, else the swimmer's
/// length plus `reach_body_lengths` body lengths on each side (where its influence on the water
/// has faded, docs/model.md §2).
pub(crate) fn side_around_swimmer(
    world: &World,
    swimmer: &Swimmer,
    side: Option<f32>,
    reach_body_lengths: f32,
    field: &'static str,
) -> EnvResult<f32> {
    let length = swimmer_length(world, swimmer);
    let side = side.unwrap_or(length * (1.0 + 2.0 * reach_body_lengths));
    if side.is_finite() && side > 0.0 {
        Ok(side)
    } else {
        Err(invalid(
            field,
            side,
            "sized from the swimmer, came out non-positive",
        ))
    }
}

impl Environment for ParticleCloud {
    fn name(&self) -> &'static str {
        "cloud"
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
            "ParticleCloudDef.side",
        )?;
        self.center = swimmer.pose(world).center;
        let created = self.side * d.creation_area_ratio.sqrt();
        let shape = Shape::Polygon(PolygonShape::new_box(0.5 * created, 0.5 * created)?);
        for _ in 0..d.groups {
            let mut group = ParticleGroupDef::new(shape, self.center);
            group.color = d.water_color;
            self.fluid.create_group(&group)?;
        }
        clear_swimmer_volume(&mut self.fluid, world, swimmer);
        self.target_count = self.fluid.live_count();
        Ok(())
    }

    fn prepare_step(&mut self, world: &mut World, swimmer: &Swimmer, dt: f32) -> EnvResult<()> {
        self.center = swimmer.pose(world).center;
        self.velocity
            .update(self.center, dt, self.def.velocity_time_constant);
        self.restore(dt);
        for _ in 0..self.def.exchanges_per_step {
            self.delete_random();
            self.inject()?;
        }
        let missing = self.target_count.saturating_sub(self.fluid.live_count());
        for _ in 0..missing.min(self.def.max_refill_per_step as usize) {
            self.inject()?;
        }
        Ok(())
    }

    fn fluid(&self) -> Option<&ParticleSystem> {
        Some(&self.fluid)
    }

    fn fluid_mut(&mut self) -> Option<&mut ParticleSystem> {
        Some(&mut self.fluid)
    }

    fn water_held(&self) -> Option<WaterHeld> {
        Some(WaterHeld {
            held: self.fluid.live_count(),
            expected: self.target_count,
            min_fraction: MIN_HELD_CLOUD,
        })
    }
}
