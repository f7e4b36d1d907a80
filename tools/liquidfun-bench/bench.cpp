// Side-by-side harness for liquidfun 1.1 (tools/liquidfun-bench/build.sh builds it from the
// `liquidfun` crate's bundled C++ source), with the scene settings of the reference traces
// (tests/data/liquidfun/README.md). `lfbench dambreak` prints the reference dam-break trace;
// `lfbench tank SIDE GROUPS WARMUP STEPS` prints fluid_tank's RESULT line. The swimmer at the
// tank wall is swimmer.cpp (lfswimmer).
#include <Box2D/Box2D.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>
#include <algorithm>

static void walls(b2World& w, float lx, float ly, float ux, float uy) {
  b2BodyDef bd; b2Body* b = w.CreateBody(&bd);
  float t = 1.0f, h = 0.5f * t; float cx = 0.5f*(lx+ux), cy = 0.5f*(ly+uy);
  float ex = 0.5f*(ux-lx), ey = 0.5f*(uy-ly);
  b2PolygonShape s;
  s.SetAsBox(ex + t, h, b2Vec2(cx, ly - h), 0); b->CreateFixture(&s, 0);
  s.SetAsBox(h, ey + t, b2Vec2(ux + h, cy), 0); b->CreateFixture(&s, 0);
  s.SetAsBox(ex + t, h, b2Vec2(cx, uy + h), 0); b->CreateFixture(&s, 0);
  s.SetAsBox(h, ey + t, b2Vec2(lx - h, cy), 0); b->CreateFixture(&s, 0);
}

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "tank";
  if (!strcmp(mode, "dambreak")) {
    b2World w(b2Vec2(0, -10));
    b2ParticleSystemDef pd; pd.radius = 0.125f; pd.density = 0.005f;
    b2ParticleSystem* ps = w.CreateParticleSystem(&pd);
    b2PolygonShape box; box.SetAsBox(1, 1);
    b2ParticleGroupDef gd; gd.shape = &box; gd.position.Set(1, 1);
    ps->CreateParticleGroup(gd);
    walls(w, 0, 0, 4, 4);
    int rec[] = {0,1,2,5,10,20,50,100,500}; int ri = 0;
    printf("step,index,x,y,vx,vy\n");
    for (int step = 0; step <= 500; ++step) {
      if (step == rec[ri]) {
        const b2Vec2* p = ps->GetPositionBuffer(); const b2Vec2* v = ps->GetVelocityBuffer();
        for (int i = 0; i < ps->GetParticleCount(); ++i)
          printf("%d,%d,%.9g,%.9g,%.9g,%.9g\n", step, i, p[i].x, p[i].y, v[i].x, v[i].y);
        ++ri; if (ri == 9) break;
      }
      w.Step(0.001f, 1, 1, 1);
    }
    return 0;
  }
  float side = argc > 2 ? atof(argv[2]) : 20; int groups = argc > 3 ? atoi(argv[3]) : 2;
  int warm = argc > 4 ? atoi(argv[4]) : 200; int steps = argc > 5 ? atoi(argv[5]) : 2000;
  b2World w(b2Vec2(0, 0));
  b2ParticleSystemDef pd; pd.radius = 0.125f; pd.density = 0.005f;
  b2ParticleSystem* ps = w.CreateParticleSystem(&pd);
  b2PolygonShape box; box.SetAsBox(side / 2, side / 2);
  for (int g = 0; g < groups; ++g) { b2ParticleGroupDef gd; gd.shape = &box; gd.position.Set(0, 0); ps->CreateParticleGroup(gd); }
  walls(w, -side/2, -side/2, side/2, side/2);
  for (int i = 0; i < warm; ++i) w.Step(0.001f, 1, 1, 1);
  std::vector<double> t(steps); double contacts = 0;
  for (int i = 0; i < steps; ++i) {
    auto a = std::chrono::steady_clock::now();
    w.Step(0.001f, 1, 1, 1);
    auto b = std::chrono::steady_clock::now();
    t[i] = std::chrono::duration<double, std::milli>(b - a).count();
    contacts += ps->GetContactCount();
  }
  std::vector<double> s = t; std::nth_element(s.begin(), s.begin() + steps/2, s.end());
  double med = s[steps/2];
  printf("RESULT particles=%d mean_contacts=%.1f ms_per_step=%.4f particle_steps_per_s=%.4g\n",
         ps->GetParticleCount(), contacts / steps, med, ps->GetParticleCount() / med * 1e3);
  return 0;
}
