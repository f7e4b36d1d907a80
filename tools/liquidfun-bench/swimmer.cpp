// shoal's triangular swimmer (the paper's pseudo-soft triangle) built in liquidfun 1.1 itself, to
// measure what liquidfun does where shoal's swimmer meets a tank wall (docs/walls.md). Built by
// tools/liquidfun-bench/build.sh into target/liquidfun-bench/lfswimmer; shoal's side of every
// mode is `cargo run --release --example lf_swimmer -- MODE ...` with the same arguments, which
// prints the same text, so the two can be diffed.
//
// The scene is shoal's, call for call in the same order and with the same f32 arithmetic:
// `TriangleSwimmerDef::default()` built by `SoftBodyDef::build` (3 node bodies, 6 scale bodies,
// 3 distance joints, per face a revolute at each node and a prismatic between the scales), then
// the tank of `Tank::setup` (one static wall body of four 1 m boxes; two overlapping water
// groups, r 0.125, density 0.005; the particles inside the swimmer's fixtures destroyed), then
// per step the synchronous open-loop gait of `shoal::experiments::open_loop_gait(0, 0, 90,
// Sine)` (both actuated sides' rest length 2 + 0.5 sin(90 t), 2 before t = 0.7 s, t the f64 step
// count times dt rounded to f32) and `Step(0.001, 1, 1, 1)`.
//
//   lfswimmer trace SIDE X0 STEPS [EVERY]  CSV every EVERY steps (1): step, centroid, mass
//                                          centre and its velocity, live particles
//   lfswimmer bodies SIDE X0 STEPS         every body's state every step (to find where two
//                                          runs part)
//   lfswimmer wall SIDE X0 SECONDS         peak centroid speed over 0.14 s windows, farthest x
//                                          and rebound, as tests/wall_hard_case.rs `tank_run`,
//                                          the peak mass-centre speed (every step) and the
//                                          first wall contact
//   lfswimmer dry                          the dry kick: the 8 m tank's walls, no water, the
//                                          centroid 1.4 m from the wall, peak mass-centre speed
//                                          over 3 s, as `dry_wall_kick`
// SIDE is the tank's interior side (m), X0 the start centroid's x (m, heading +x).
#include <Box2D/Box2D.h>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

static const float kPi = 3.14159265358979323846f;  // Rust's std::f32::consts::PI
static const float kDt = 0.001f;

struct Swimmer {
  b2Body* nodes[3];
  b2Body* scales[6];  // per face (left, right, back): the scale at a, the scale at b
  b2DistanceJoint* springs[3];
  b2Body* all[9];  // nodes, then scales (SoftBody::bodies)
};

// TriangleSwimmerDef::default() at centroid `center`, heading `heading`, built as
// SoftBodyDef::build builds it.
static Swimmer build_swimmer(b2World& w, b2Vec2 center, float heading) {
  const float side = 2.0f, node_radius = 0.005f, node_mass = 1.0f;
  const float scale_length = 1.5f, scale_thickness = 0.05f, scale_mass = 0.25f,
              overhang = 0.05f;
  const int edge_a[3] = {0, 0, 1}, edge_b[3] = {1, 2, 2};
  const float edge_hz[3] = {100.0f, 100.0f, 10.0f};
  Swimmer s;
  float r = side / sqrtf(3.0f);
  float third = 2.0f * kPi / 3.0f;
  float angles[3] = {heading, heading + third, heading - third};
  b2Vec2 v[3];
  for (int i = 0; i < 3; ++i) v[i] = center + r * b2Vec2(cosf(angles[i]), sinf(angles[i]));

  b2Filter filter;
  filter.groupIndex = -1;
  b2CircleShape node_shape;
  node_shape.m_radius = node_radius;
  float node_density = node_mass / (kPi * node_radius * node_radius);
  for (int i = 0; i < 3; ++i) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = v[i];
    bd.allowSleep = false;
    s.nodes[i] = w.CreateBody(&bd);
    b2FixtureDef fd;
    fd.shape = &node_shape;
    fd.density = node_density;
    fd.filter = filter;
    s.nodes[i]->CreateFixture(&fd);
  }

  // Every edge of the one triangle is exterior.
  b2PolygonShape scale_shape;
  scale_shape.SetAsBox(0.5f * scale_length, 0.5f * scale_thickness,
                       b2Vec2(0.5f * scale_length - overhang, 0.0f), 0.0f);
  float scale_density = scale_mass / (scale_length * scale_thickness);
  float face_angle[3];
  for (int e = 0; e < 3; ++e) {
    b2Vec2 pa = v[edge_a[e]], pb = v[edge_b[e]];
    b2Vec2 d = pb - pa;
    face_angle[e] = atan2f(d.y, d.x);
    for (int k = 0; k < 2; ++k) {
      b2BodyDef bd;
      bd.type = b2_dynamicBody;
      bd.position = k == 0 ? pa : pb;
      bd.angle = k == 0 ? face_angle[e] : face_angle[e] + kPi;
      bd.allowSleep = false;
      b2Body* b = w.CreateBody(&bd);
      b2FixtureDef fd;
      fd.shape = &scale_shape;
      fd.density = scale_density;
      fd.filter = filter;
      b->CreateFixture(&fd);
      s.scales[2 * e + k] = b;
    }
  }

  for (int e = 0; e < 3; ++e) {
    b2DistanceJointDef jd;
    jd.bodyA = s.nodes[edge_a[e]];
    jd.bodyB = s.nodes[edge_b[e]];
    jd.localAnchorA.SetZero();
    jd.localAnchorB.SetZero();
    jd.length = b2Distance(v[edge_a[e]], v[edge_b[e]]);
    jd.frequencyHz = edge_hz[e];
    jd.dampingRatio = 1.0f;
    jd.collideConnected = false;
    s.springs[e] = static_cast<b2DistanceJoint*>(w.CreateJoint(&jd));
  }

  for (int e = 0; e < 3; ++e) {
    b2Body* node[2] = {s.nodes[edge_a[e]], s.nodes[edge_b[e]]};
    b2Body* scale[2] = {s.scales[2 * e], s.scales[2 * e + 1]};
    for (int k = 0; k < 2; ++k) {
      // A revolute pinning the scale to its node at the node's origin.
      b2RevoluteJointDef jd;
      jd.bodyA = node[k];
      jd.bodyB = scale[k];
      jd.localAnchorA.SetZero();
      jd.localAnchorB = b2MulT(scale[k]->GetTransform(), node[k]->GetTransform().p);
      jd.referenceAngle = scale[k]->GetAngle() - node[k]->GetAngle();
      w.CreateJoint(&jd);
    }
    // The prismatic: anchored at the face midpoint, sliding along the face (scale a's +x).
    b2Vec2 mid = 0.5f * (v[edge_a[e]] + v[edge_b[e]]);
    b2PrismaticJointDef jd;
    jd.bodyA = scale[0];
    jd.bodyB = scale[1];
    jd.localAnchorA = b2MulT(scale[0]->GetTransform(), mid);
    jd.localAnchorB = b2MulT(scale[1]->GetTransform(), mid);
    jd.localAxisA.Set(1.0f, 0.0f);
    jd.referenceAngle = (face_angle[e] + kPi) - face_angle[e];
    w.CreateJoint(&jd);
  }
  for (int i = 0; i < 3; ++i) s.all[i] = s.nodes[i];
  for (int i = 0; i < 6; ++i) s.all[3 + i] = s.scales[i];
  return s;
}

// shoal::env::tank::build_walls: four boxes of thickness `thickness` outside the interior.
static b2Body* build_walls(b2World& w, float side, float thickness) {
  b2BodyDef bd;
  b2Body* body = w.CreateBody(&bd);
  float h = 0.5f * side, t = 0.5f * thickness;
  struct { b2Vec2 c; float hx, hy; } boxes[4] = {
      {b2Vec2(0.0f, -h - t), h + thickness, t},
      {b2Vec2(h + t, 0.0f), t, h + thickness},
      {b2Vec2(0.0f, h + t), h + thickness, t},
      {b2Vec2(-h - t, 0.0f), t, h + thickness},
  };
  for (auto& b : boxes) {
    b2PolygonShape s;
    s.SetAsBox(b.hx, b.hy, b.c, 0.0f);
    b2FixtureDef fd;
    fd.shape = &s;
    body->CreateFixture(&fd);
  }
  return body;
}

// Tank::setup's water: `groups` overlapping groups filling the interior, then the particles
// inside the swimmer's fixtures (nodes, then scales) destroyed.
static b2ParticleSystem* fill_tank(b2World& w, const Swimmer& s, float side, int groups) {
  b2ParticleSystemDef pd;
  pd.radius = 0.125f;
  pd.density = 0.005f;
  b2ParticleSystem* ps = w.CreateParticleSystem(&pd);
  b2PolygonShape box;
  box.SetAsBox(0.5f * side, 0.5f * side);
  for (int g = 0; g < groups; ++g) {
    b2ParticleGroupDef gd;
    gd.shape = &box;
    gd.position.Set(0.0f, 0.0f);
    ps->CreateParticleGroup(gd);
  }
  for (const b2Body* b : s.all)
    for (const b2Fixture* f = b->GetFixtureList(); f; f = f->GetNext())
      ps->DestroyParticlesInShape(*f->GetShape(), b->GetTransform());
  return ps;
}

// The open-loop sync gait's rest length at step `step` (Pacemaker::rest_lengths, phase 0).
static float rest_length(long step) {
  float t = (float)((double)step * (double)kDt);
  if (t < 0.7f) return 2.0f;
  float wt = 90.0f * t;
  return 2.0f + 0.5f * sinf(wt + 0.0f);
}

struct Scene {
  b2World world{b2Vec2(0.0f, 0.0f)};
  Swimmer swimmer;
  b2ParticleSystem* fluid = nullptr;
  b2Body* walls = nullptr;
  long steps = 0;
  long first_contact = -1;  // first step that ended with a swimmer body touching the walls

  // SIDE > 0: the tank of that side with water; otherwise the 8 m tank's walls and no water.
  Scene(float side, b2Vec2 start, bool water) {
    swimmer = build_swimmer(world, start, 0.0f);
    walls = build_walls(world, side, 1.0f);
    if (water) fluid = fill_tank(world, swimmer, side, 2);
  }

  void step() {
    float rest = rest_length(steps);
    swimmer.springs[0]->SetLength(rest);
    swimmer.springs[1]->SetLength(rest);
    world.Step(kDt, 1, 1, 1);
    ++steps;
    if (first_contact < 0)
      for (b2Contact* c = world.GetContactList(); c; c = c->GetNext())
        if (c->IsTouching() && (c->GetFixtureA()->GetBody() == walls ||
                                c->GetFixtureB()->GetBody() == walls))
          first_contact = steps;
  }

  b2Body* body(int i) const { return swimmer.all[i]; }

  b2Vec2 centroid() const {
    b2Vec2 sum(0.0f, 0.0f);
    for (int i = 0; i < 3; ++i) sum = sum + swimmer.nodes[i]->GetPosition();
    return b2Vec2(sum.x / 3.0f, sum.y / 3.0f);
  }

  // Mass centre and its velocity over the nine bodies (nodes, then scales).
  void mass_centre(b2Vec2* c, b2Vec2* v) const {
    float m = 0.0f;
    b2Vec2 mc(0.0f, 0.0f), p(0.0f, 0.0f);
    for (int i = 0; i < 9; ++i) {
      const b2Body* b = body(i);
      m = m + b->GetMass();
      mc = mc + b->GetMass() * b->GetWorldCenter();
      p = p + b->GetMass() * b->GetLinearVelocity();
    }
    *c = b2Vec2(mc.x / m, mc.y / m);
    *v = b2Vec2(p.x / m, p.y / m);
  }

  // Largest force (N) of the two actuated sides in the step just taken.
  float actuator_force() const {
    float f = 0.0f;
    for (int i = 0; i < 2; ++i) f = b2Max(f, swimmer.springs[i]->GetReactionForce(1.0f / kDt).Length());
    return f;
  }
};

// Particles not destroyed (liquidfun drops destroyed ones at the next step's start; shoal's
// `live_count` never counts them).
static int live_particles(const b2ParticleSystem* ps) {
  if (!ps) return 0;
  int n = 0;
  for (int i = 0; i < ps->GetParticleCount(); ++i)
    if (!(ps->GetFlagsBuffer()[i] & b2_zombieParticle)) ++n;
  return n;
}

static void print_trace_row(const Scene& s) {
  b2Vec2 c = s.centroid(), mc, mv;
  s.mass_centre(&mc, &mv);
  printf("%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", s.steps, c.x, c.y, mc.x, mc.y, mv.x, mv.y,
         live_particles(s.fluid));
}

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "";
  if (!strcmp(mode, "trace") || !strcmp(mode, "bodies")) {
    if (argc < 5) return fprintf(stderr, "usage: lfswimmer %s SIDE X0 STEPS [EVERY]\n", mode), 2;
    float side = atof(argv[2]), x0 = atof(argv[3]);
    long steps = atol(argv[4]), every = argc > 5 ? atol(argv[5]) : 1;
    Scene s(side, b2Vec2(x0, 0.0f), true);
    bool bodies = !strcmp(mode, "bodies");
    if (bodies) printf("step,body,x,y,angle,vx,vy,omega\n");
    else printf("step,cx,cy,mx,my,mvx,mvy,particles\n");
    for (;;) {
      if (bodies) {
        for (int i = 0; i < 9; ++i) {
          const b2Body* b = s.body(i);
          printf("%ld,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.steps, i, b->GetPosition().x,
                 b->GetPosition().y, b->GetAngle(), b->GetLinearVelocity().x,
                 b->GetLinearVelocity().y, b->GetAngularVelocity());
        }
      } else if (s.steps % every == 0) {
        print_trace_row(s);
      }
      if (s.steps == steps) break;
      s.step();
    }
    return 0;
  }
  if (!strcmp(mode, "wall")) {
    if (argc < 5) return fprintf(stderr, "usage: lfswimmer wall SIDE X0 SECONDS\n"), 2;
    float side = atof(argv[2]), x0 = atof(argv[3]);
    double seconds = atof(argv[4]);
    Scene s(side, b2Vec2(x0, 0.0f), true);
    // tank_run: centroid sampled every 10 ms; peak speed over 14-sample windows from 0.84 s.
    const int window = 14;
    float peak = 0.0f, far = -FLT_MAX, rebound = 0.0f, force = 0.0f, mass_peak = 0.0f;
    b2Vec2 trail[window];
    for (b2Vec2& t : trail) t = s.centroid();
    long samples = lround(seconds / 0.01);
    for (long i = 0; i < samples; ++i) {
      for (int k = 0; k < 10; ++k) {
        s.step();
        if (i >= 70) force = b2Max(force, s.actuator_force());
        b2Vec2 mc, mv;
        s.mass_centre(&mc, &mv);
        mass_peak = b2Max(mass_peak, mv.Length());
      }
      b2Vec2 c = s.centroid();
      if (i >= 70 + window) peak = b2Max(peak, (c - trail[i % window]).Length() / ((float)window * 0.01f));
      trail[i % window] = c;
      far = b2Max(far, c.x);
      rebound = b2Max(rebound, far - c.x);
    }
    char contact[32] = "none";
    if (s.first_contact >= 0) snprintf(contact, sizeof contact, "%.3f s", s.first_contact * (double)kDt);
    printf("liquidfun: peak %.2f m/s, farthest %.2f m, rebound %.2f m, actuator force %.0f N, "
           "mass-centre peak %.2f m/s, first wall contact %s\n", peak, far, rebound, force,
           mass_peak, contact);
    return 0;
  }
  if (!strcmp(mode, "dry")) {
    Scene s(8.0f, b2Vec2(4.0f - 1.4f, 0.0f), false);
    float peak = 0.0f, force = 0.0f;
    for (int i = 0; i < 3000; ++i) {
      s.step();
      if (i >= 700) force = b2Max(force, s.actuator_force());
      b2Vec2 mc, mv;
      s.mass_centre(&mc, &mv);
      peak = b2Max(peak, mv.Length());
    }
    printf("no water: peak mass-centre speed %.2f m/s, actuator force %.0f N\n", peak, force);
    return 0;
  }
  fprintf(stderr, "usage: lfswimmer trace|bodies|wall|dry ... (see the comment at the top)\n");
  return 2;
}
