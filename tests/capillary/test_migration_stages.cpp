// Model M2's stages (capillary/migration_stages.h) on hand-built networks of
// two to eight grains, against volumes worked out by hand from the rules of
// doc/physics.md section 3: the sharing of ruptured bridges by direction,
// the merging of a fifth rupture, formation from films and bridges, film
// flow's sign and rate, the reach check, and the parallel pattern of a
// bridge held in two copies (section 5).
#include <gtest/gtest.h>

#include <cmath>

#include "capillary/migration.h"
#include "capillary/migration_stages.h"
#include "network.h"

namespace {

using capillary::Contact;
using capillary::MigrationParams;
using capillary::MigrationStages;
using testnet::at;
using testnet::MirrorExchange;
using testnet::Network;
using testnet::SimpleLaw;

const double R = 1e-3;       // grain radius [m]
const double kGamma = 0.07;  // P_f = gamma / R = 70 Pa
const double kA = 5e-9;      // P = -a / V: -500 Pa at 1e-11 m^3
const double kSc = 1e-4;     // rupture distance [m]
const double kTouch = -1e-6, kStretched = 1.5e-4, kSeparated = 5e-5;  // gaps
const std::array<double, 3> kO{0.0, 0.0, 0.0};

MigrationParams params(double formation_volume = 1e-12, double rate = 0.0) {
  MigrationParams p;
  p.formation_volume = formation_volume;
  p.film_flow_rate = rate;
  return p;
}

// Share of bridge a (against b) in the half of a rupture at direction d, for
// bridges of equal pressure: weights (P_f - P) / L with L = R |u - d|.
double share(const std::array<double, 3>& a, const std::array<double, 3>& b,
             const std::array<double, 3>& d) {
  auto dist = [&](const std::array<double, 3>& u) {
    return std::sqrt((u[0] - d[0]) * (u[0] - d[0]) + (u[1] - d[1]) * (u[1] - d[1]) +
                     (u[2] - d[2]) * (u[2] - d[2]));
  };
  return (1.0 / dist(a)) / (1.0 / dist(a) + 1.0 / dist(b));
}

std::array<double, 3> unit(double x, double y, double z) {
  const double n = std::sqrt(x * x + y * y + z * z);
  return {x / n, y / n, z / n};
}

TEST(MigrationStages, TwoRupturesOfOneGrainAreSharedByTheirOwnDirections) {
  // Grain 0 loses its bridges to 1 (+x) and 2 (+y) in one step; its
  // bridges to 3 (-x, touching) and 4 (+z, within s_c) survive.
  const auto ex = unit(1, 0, 0), ey = unit(0, 1, 0), mx = unit(-1, 0, 0), ez = unit(0, 0, 1);
  Network net(R, {kO, at(kO, ex, 2 * R + kStretched), at(kO, ey, 2 * R + kStretched),
                  at(kO, mx, 2 * R + kTouch), at(kO, ez, 2 * R + kSeparated)});
  const double V1 = 2e-11, V2 = 4e-11, V = 1e-11;
  double* b1 = net.add(0, 1, V1);
  double* b2 = net.add(0, 2, V2);
  double* b3 = net.add(0, 3, V);
  double* b4 = net.add(0, 4, V);
  const double before = net.total();
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  const auto done = stages.step(net.contacts, net.grains(), params());

  EXPECT_EQ(done.ruptures, 2.0);
  EXPECT_EQ(done.formations, 0.0);
  EXPECT_EQ(*b1, 0.0);
  EXPECT_EQ(*b2, 0.0);
  // The rupture towards +x: L = 2R to bridge 3, sqrt(2) R to bridge 4; the
  // one towards +y: sqrt(2) R to both, so half each.
  const double s3_x = (1.0 / 2.0) / (1.0 / 2.0 + 1.0 / std::sqrt(2.0));
  EXPECT_NEAR(share(mx, ez, ex), s3_x, 1e-15);
  EXPECT_NEAR(*b3, V + 0.5 * V1 * s3_x + 0.5 * V2 * 0.5, 1e-12 * V);
  EXPECT_NEAR(*b4, V + 0.5 * V1 * (1 - s3_x) + 0.5 * V2 * 0.5, 1e-12 * V);
  // The partners have no other bridge: their halves are film.
  EXPECT_EQ(net.film[1], 0.5 * V1);
  EXPECT_EQ(net.film[2], 0.5 * V2);
  EXPECT_EQ(net.film[0], 0.0);
  EXPECT_NEAR(net.total(), before, 1e-15 * before);
}

TEST(MigrationStages, AFifthRuptureJoinsTheFourth) {
  // Five ruptures of grain 0 in one step (kMax = 4 kept apart): the fifth's
  // half is shared with the fourth's direction. Survivors at -x and at
  // (x + z)/sqrt(2), so that the shares depend on the direction.
  const std::array<std::array<double, 3>, 5> dirs = {unit(0, 1, 0), unit(0, -1, 0), unit(0, 0, 1),
                                                     unit(0, 0, -1), unit(0, 1, 1)};
  const auto a = unit(-1, 0, 0), b = unit(1, 0, 1);
  std::vector<std::array<double, 3>> x{kO};
  for (const auto& d : dirs) x.push_back(at(kO, d, 2 * R + kStretched));
  x.push_back(at(kO, a, 2 * R + kTouch));
  x.push_back(at(kO, b, 2 * R + kTouch));
  Network net(R, x);
  const double vols[5] = {1e-11, 2e-11, 3e-11, 4e-11, 5e-11}, V = 1e-11;
  for (int k = 0; k < 5; ++k) net.add(0, 1 + k, vols[k]);
  double* ba = net.add(0, 6, V);
  double* bb = net.add(0, 7, V);
  const double before = net.total();
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  stages.step(net.contacts, net.grains(), params());

  double want_a = V, want_b = V;
  for (int k = 0; k < 5; ++k) {
    const auto& d = dirs[k < 4 ? k : 3];  // the fifth joins the fourth
    want_a += 0.5 * vols[k] * share(a, b, d);
    want_b += 0.5 * vols[k] * share(b, a, d);
  }
  EXPECT_NEAR(*ba, want_a, 1e-12 * V);
  EXPECT_NEAR(*bb, want_b, 1e-12 * V);
  // With its own direction the fifth would have gone otherwise:
  EXPECT_GT(std::fabs(share(a, b, dirs[4]) - share(a, b, dirs[3])), 0.05);
  EXPECT_NEAR(net.total(), before, 1e-15 * before);
  // The grain's event row: four events, the last holding two halves.
  capillary::GrainEvents ev = stages.events(0);
  EXPECT_EQ(ev.count(), 4);
  EXPECT_EQ(ev.half_volume(3), 0.5 * vols[3] + 0.5 * vols[4]);
}

TEST(MigrationStages, RuptureWeightsFollowThePressure) {
  // Two survivors at the same distance from the rupture point: the one at
  // the lower (more negative) pressure, i.e. the smaller bridge, draws more,
  // in proportion to P_f - P.
  const auto ex = unit(1, 0, 0), ey = unit(0, 1, 0), my = unit(0, -1, 0);
  Network net(R, {kO, at(kO, ex, 2 * R + kStretched), at(kO, ey, 2 * R + kTouch),
                  at(kO, my, 2 * R + kTouch)});
  const double Vr = 3e-11, Vsmall = 1e-11, Vlarge = 5e-11;
  net.add(0, 1, Vr);
  double* small = net.add(0, 2, Vsmall);
  double* large = net.add(0, 3, Vlarge);
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  stages.step(net.contacts, net.grains(), params());
  const double w_small = kGamma / R + kA / Vsmall, w_large = kGamma / R + kA / Vlarge;
  EXPECT_NEAR(*small, Vsmall + 0.5 * Vr * w_small / (w_small + w_large), 1e-12 * Vsmall);
  EXPECT_NEAR(*large, Vlarge + 0.5 * Vr * w_large / (w_small + w_large), 1e-12 * Vsmall);
}

TEST(MigrationStages, NoShareAboveTheFilmPressure) {
  // A bridge whose pressure is above the film's (P > gamma / R) takes
  // nothing; with no other bridge the half stays as film.
  const auto ex = unit(1, 0, 0), mx = unit(-1, 0, 0);
  Network net(R, {kO, at(kO, ex, 2 * R + kStretched), at(kO, mx, 2 * R + kTouch)});
  net.add(0, 1, 2e-11);
  double* full = net.add(0, 2, 1e-11);
  SimpleLaw law(kGamma, -1e-9, kSc);  // P = +100 Pa > 70 Pa
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  stages.step(net.contacts, net.grains(), params());
  EXPECT_EQ(*full, 1e-11);
  EXPECT_EQ(net.film[0], 1e-11);
  EXPECT_EQ(net.film[1], 1e-11);
}

// Formation: grains 0 and 1 touch without a bridge; grain 0 also has a bridge
// of Vb to grain 2.
struct FormationCase {
  Network net{R, {kO, at(kO, unit(1, 0, 0), 2 * R + kTouch), at(kO, unit(-1, 0, 0), 2 * R + kTouch)}};
  double* fresh;
  double* old;
  FormationCase(double Vb, double film0, double film1) {
    fresh = net.add(0, 1, 0.0);
    old = net.add(0, 2, Vb);
    net.film[0] = film0;
    net.film[1] = film1;
  }
  capillary::MigrationCounts run(double formation_volume) {
    SimpleLaw law(kGamma, kA, kSc);
    capillary::SerialExchange exchange;
    MigrationStages stages(law, exchange);
    return stages.step(net.contacts, net.grains(), params(formation_volume));
  }
};

TEST(MigrationStages, FormationTakesTheFilmThenDrawsTheRestFromTheBridges) {
  const double Vb = 1e-11, Vf = 1e-12;
  FormationCase f(Vb, 1e-13, 0.0);  // film below the demand Vf/2
  const double before = f.net.total();
  const auto done = f.run(Vf);
  // grain 0: 1e-13 of film, 4e-13 drawn from its bridge (4 %); grain 1: nothing
  EXPECT_EQ(done.formations, 1.0);
  EXPECT_NEAR(*f.fresh, 0.5 * Vf, 1e-15 * Vf);
  EXPECT_NEAR(*f.old, Vb * (1.0 - 0.04), 1e-15 * Vb);
  EXPECT_EQ(f.net.film[0], 0.0);
  EXPECT_NEAR(f.net.total(), before, 1e-15 * before);
}

TEST(MigrationStages, FormationWithMoreFilmThanTheDemandTakesAllOfIt) {
  const double Vb = 1e-11, Vf = 1e-12;
  FormationCase f(Vb, 3e-12, 2e-13);
  f.run(Vf);
  EXPECT_EQ(*f.fresh, 3e-12 + 2e-13);  // both films, whole
  EXPECT_EQ(*f.old, Vb);               // nothing drawn
  EXPECT_EQ(f.net.film[0], 0.0);
  EXPECT_EQ(f.net.film[1], 0.0);
}

TEST(MigrationStages, FormationDrawsAtMostAQuarterOfABridge) {
  const double Vb = 1e-11;
  FormationCase f(Vb, 0.0, 0.0);
  f.run(1e-10);  // demand 5e-11 at grain 0, five times its bridges
  EXPECT_NEAR(*f.fresh, 0.25 * Vb, 1e-15 * Vb);
  EXPECT_NEAR(*f.old, 0.75 * Vb, 1e-15 * Vb);
}

TEST(MigrationStages, FormationDrawsFromTheBridgesAsTheRuptureLeftThem) {
  // In one step grain 0 loses its bridge to 1 (+x), keeps the one to 2 (-x)
  // and touches 3 (+y) for the first time. The rupture's half goes to the
  // bridge to 2 first; the new bridge then draws Vf/2 from that bridge as
  // it is after the sharing: V2 = V + V1/2 - Vf/2, and the liquid is conserved.
  Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kStretched), at(kO, unit(-1, 0, 0), 2 * R + kTouch),
                  at(kO, unit(0, 1, 0), 2 * R + kTouch)});
  const double V1 = 2e-11, V = 1e-11, Vf = 1e-12;
  net.add(0, 1, V1);
  double* kept = net.add(0, 2, V);
  double* fresh = net.add(0, 3, 0.0);
  const double before = net.total();
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  const auto done = stages.step(net.contacts, net.grains(), params(Vf));
  EXPECT_EQ(done.ruptures, 1.0);
  EXPECT_EQ(done.formations, 1.0);
  EXPECT_NEAR(*fresh, 0.5 * Vf, 1e-15 * V);
  EXPECT_NEAR(*kept, V + 0.5 * V1 - 0.5 * Vf, 1e-15 * V);
  EXPECT_NEAR(net.total(), before, 1e-15 * before);
}

TEST(MigrationStages, DryGrainsMakeADryContact) {
  Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kTouch)});
  double* fresh = net.add(0, 1, 0.0);
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  const auto done = stages.step(net.contacts, net.grains(), params());
  EXPECT_EQ(*fresh, 0.0);
  EXPECT_EQ(done.formations, 0.0);
}

TEST(MigrationStages, DefaultFormationVolume) {
  // doc/fix_liquid_bridge.md, "Default": V0 / 20; with no initial bridge
  // 1/20 of the liquid per grain; with no grain 1/10 of insert_film.
  EXPECT_DOUBLE_EQ(capillary::default_formation_volume(2e-11, 7e-10, 10.0, 3e-12), 1e-12);
  EXPECT_DOUBLE_EQ(capillary::default_formation_volume(0.0, 3e-11, 3.0, 3e-12), 5e-13);
  EXPECT_DOUBLE_EQ(capillary::default_formation_volume(0.0, 0.0, 0.0, 4e-12), 4e-13);
}

TEST(MigrationStages, FilmFlowRunsDownThePressureAtItsRate) {
  // Chain 0 - 1 - 2: bridge A (0-1) of 2e-11 at P = -250 Pa, B (1-2) of
  // 1e-11 at -500 Pa. dV_A = mu dt (P_B - P_A) < 0, dV_B = -dV_A.
  Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kTouch), at(kO, unit(1, 0, 0), 4 * R + 2 * kTouch)});
  double* A = net.add(0, 1, 2e-11);
  double* B = net.add(1, 2, 1e-11);
  const double rate = 1e-15;  // m^3/Pa
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  stages.step(net.contacts, net.grains(), params(1e-12, rate));
  EXPECT_NEAR(*A, 2e-11 - 250.0 * rate, 1e-15 * 2e-11);
  EXPECT_NEAR(*B, 1e-11 + 250.0 * rate, 1e-15 * 2e-11);
  EXPECT_LT(*A, 2e-11);
}

TEST(MigrationStages, FilmFlowStabilityNumberAndGuard) {
  Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kTouch), at(kO, unit(1, 0, 0), 4 * R + 2 * kTouch)});
  net.add(0, 1, 2e-11);
  net.add(1, 2, 1e-11);
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  // rate (n_i + n_j) |dP/dV|, the largest for B: n = 2 + 1, dP/dV = a / V^2
  // by central differences at +-1 %: a / (0.9999 V^2).
  const double rate = 1e-15;
  EXPECT_NEAR(stages.film_flow_stability(net.contacts, net.grains(), rate),
              rate * 3.0 * kA / (0.9999 * 1e-22), 1e-9);
  // A step that would take half of a bridge stops with an error.
  EXPECT_THROW(stages.step(net.contacts, net.grains(), params(1e-12, 1e-13)), capillary::StageError);
}

TEST(MigrationStages, ABridgeBeyondTheReachStops) {
  Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kSeparated)});
  net.add(0, 1, 1e-11);
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  MigrationParams p = params();
  p.reach.factor = 0.05;  // 0.1 mm of reach for s_c = 0.1 mm plus a skin
  p.reach.skin = 1e-5;
  try {
    stages.step(net.contacts, net.grains(), p);
    FAIL() << "no error";
  } catch (const capillary::StageError& e) {
    EXPECT_FALSE(e.collective);
    EXPECT_NE(std::string(e.what()).find("raise max_bridge_volume"), std::string::npos);
  }
  p.reach.factor = 0.06;  // 0.12 mm: in reach
  EXPECT_NO_THROW(stages.step(net.contacts, net.grains(), p));
}

// A reach that follows the bridges (Reach::limit above the factor): a bridge
// beyond the working reach but inside the limit is reported for the fix to
// widen the reach, and the step goes on as with a longer reach; beyond the
// limit it stops as before.
TEST(MigrationStages, ABridgeBeyondTheWorkingReachInsideItsLimitIsReported) {
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  MigrationParams p = params();
  p.reach.factor = 0.05;  // 0.1 mm: s_c = 0.1 mm plus the skin is beyond it
  p.reach.skin = 1e-5;
  p.reach.limit = 0.06;   // 0.12 mm: inside
  Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kSeparated)});
  double* V = net.add(0, 1, 1e-11);
  const capillary::MigrationCounts done = stages.step(net.contacts, net.grains(), p);
  EXPECT_EQ(done.outgrown_volume, 1e-11);
  EXPECT_EQ(done.ruptures, 0.0);
  EXPECT_EQ(*V, 1e-11);
  EXPECT_EQ(stages.outgrowth().count, 1.0);
  p.reach.factor = 0.06;  // in the working reach: nothing to report
  EXPECT_EQ(stages.step(net.contacts, net.grains(), p).outgrown_volume, 0.0);
  p.reach.factor = 0.05;
  p.reach.limit = 0.054;  // 0.108 mm: beyond the limit too
  EXPECT_THROW(stages.step(net.contacts, net.grains(), p), capillary::StageError);
}

// The rupture decision is gap >= s_c exactly: a bridge a tenth beyond s_c
// ruptures, one 5 % short of it holds (BridgeLaw::ruptured's default).
TEST(MigrationStages, ABridgeRupturesJustBeyondItsRuptureDistanceAndHoldsJustShort) {
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  for (double factor : {1.1, 0.95}) {
    Network net(R, {kO, at(kO, unit(1, 0, 0), 2 * R + factor * kSc)});
    double* V = net.add(0, 1, 1e-11);
    const capillary::MigrationCounts done = stages.step(net.contacts, net.grains(), params());
    if (factor > 1.0) {
      EXPECT_EQ(*V, 0.0) << factor;
      EXPECT_EQ(done.ruptures, 1.0) << factor;
    } else {
      EXPECT_EQ(*V, 1e-11) << factor;
      EXPECT_EQ(done.ruptures, 0.0) << factor;
    }
  }
}

// A reach sized for bridges up to V_max between grains of radius >= R_min
// (Reach::sized_for) takes those bridges as in reach without their s_c;
// larger bridges, or smaller grains, are checked.
TEST(MigrationStages, TheReachCheckTrustsItsSizingAndChecksTheRest) {
  capillary::Reach reach;
  reach.factor = 0.05;  // too short for this law's s_c: every check fails
  reach.skin = 1e-5;
  reach.sized_volume = 2e-11;
  reach.sized_radius = R;
  EXPECT_TRUE(reach.sized_for(2e-11, R, 2 * R));
  EXPECT_FALSE(reach.sized_for(2.000001e-11, R, R));
  EXPECT_FALSE(reach.sized_for(1e-11, R, 0.999999 * R));
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  MigrationStages stages(law, exchange);
  MigrationParams p = params();
  p.reach = reach;
  Network sized(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kSeparated)});
  sized.add(0, 1, 1e-11);
  EXPECT_NO_THROW(stages.step(sized.contacts, sized.grains(), p));
  Network larger(R, {kO, at(kO, unit(1, 0, 0), 2 * R + kSeparated)});
  larger.add(0, 1, 3e-11);
  EXPECT_THROW(stages.step(larger.contacts, larger.grains(), p), capillary::StageError);
}

// The parallel pattern (doc/physics.md section 5) in one process: grains 0
// and 1 sit at opposite faces of a periodic box of length kBox, so that
// their bridge is held twice, as (0, image of 1) and (1, image of 0). Owned
// grains 0-3, ghosts 4 (image of 0) and 5 (image of 1), their rows copied
// from the originals by the exchange, as Comm does between ranks.
const double kBox = 10e-3;

Network periodic_pair(double gap) {
  const std::array<double, 3> x0{0.5 * R, 0, 0}, x1{kBox - 1.5 * R - gap, 0, 0};
  return Network(R, {x0, x1, at(x0, unit(0, 1, 0), 2 * R + kStretched),
                     at(x1, unit(0, 1, 0), 2 * R + kTouch), {x0[0] + kBox, 0, 0},
                     {x1[0] - kBox, 0, 0}},
                 4);
}

TEST(MigrationStages, ABridgeHeldInTwoCopiesGetsOneUpdate) {
  // Grain 0 loses its bridge to grain 2 (+y): all of its half goes to the
  // bridge 0 - 1, whose two copies must both receive it.
  Network net = periodic_pair(kTouch);
  const double V = 1e-11, V2 = 3e-11;
  double* a = net.add(0, 5, V);
  double* b = net.add(1, 4, V);
  double* r2 = net.add(0, 2, V2);
  MirrorExchange exchange;
  exchange.ghost_of = {{4, 0}, {5, 1}};
  SimpleLaw law(kGamma, kA, kSc);
  MigrationStages stages(law, exchange);
  const double before = net.total();
  const auto done = stages.step(net.contacts, net.grains(), params());
  EXPECT_EQ(done.ruptures, 1.0);
  EXPECT_EQ(*r2, 0.0);
  EXPECT_NEAR(*a, V + 0.5 * V2, 1e-15 * V);
  EXPECT_EQ(*a, *b);  // both copies, bit for bit
  EXPECT_EQ(net.film[2], 0.5 * V2);
  EXPECT_EQ(net.film[0], 0.0);
  EXPECT_NEAR(net.total(), before, 1e-15 * before);
}

// The bridge 0 - 1 of periodic_pair, held in two copies (0 - 5 and 1 - 4),
// stretched past s_c; grain 0 has a bridge to 2, grain 1 one to 3, both
// touching. The network's pointers, the exchange and the law with it.
struct CopiedRupture {
  static constexpr double V = 2e-11, V2 = 1e-11, V3 = 1e-11;
  Network net = periodic_pair(kStretched);
  double *a, *b, *b2, *b3;
  MirrorExchange exchange;
  SimpleLaw law{kGamma, kA, kSc};
  CopiedRupture() {
    net.x[2] = at(net.x[0], unit(0, 1, 0), 2 * R + kTouch);  // 2 touches 0 here
    a = net.add(0, 5, V);
    b = net.add(1, 4, V);
    b2 = net.add(0, 2, V2);
    b3 = net.add(1, 3, V3);
    exchange.ghost_of = {{4, 0}, {5, 1}};
  }
};

TEST(MigrationStages, ARuptureOfABridgeHeldInTwoCopiesGivesEachGrainItsHalfOnce) {
  // The bridge 0 - 1 (two copies) ruptures: grains 0 and 1 each give
  // exactly V/2 to their other bridge, and the rupture counts once.
  CopiedRupture n;
  const double V = n.V;
  MigrationStages stages(n.law, n.exchange);
  const double before = n.net.total();
  const auto done = stages.step(n.net.contacts, n.net.grains(), params());
  EXPECT_EQ(done.ruptures, 1.0);  // two copies of one bridge, half each
  EXPECT_EQ(*n.a, 0.0);
  EXPECT_EQ(*n.b, 0.0);
  EXPECT_NEAR(*n.b2, n.V2 + 0.5 * V, 1e-15 * V);
  EXPECT_NEAR(*n.b3, n.V3 + 0.5 * V, 1e-15 * V);
  EXPECT_NEAR(n.net.total(), before, 1e-15 * before);
}

TEST(MigrationStages, AStepStartsWithoutTheEventsOfTheLast) {
  // begin() clears only the rows the last step wrote (the owned grains it
  // recorded, the ghost rows its forward set): after a rupture held in two
  // copies, every row and flag is clear again, also where the grains shrank
  // to the owned ones and grew back. A rupture of the next step then shares
  // only its own events: grain 1, without one now, keeps its bridge.
  CopiedRupture n;
  Network& net = n.net;
  MigrationStages stages(n.law, n.exchange);
  stages.step(net.contacts, net.grains(), params());
  for (int g : {0, 1, 4, 5}) ASSERT_TRUE(stages.has_events(g)) << g;  // (the step had them)
  capillary::Grains owned_only = net.grains();
  owned_only.n_all = owned_only.n_owned;
  stages.begin(owned_only);
  stages.begin(net.grains());
  for (int g = 0; g < static_cast<int>(net.x.size()); ++g) {
    EXPECT_EQ(stages.events(g).count(), 0) << g;
    EXPECT_FALSE(stages.has_events(g)) << g;
  }
  // Next step: 0 - 2 stretched past s_c; 0's only other bridges are gone.
  const double s = 2 * R + kStretched;
  net.x[2] = at(net.x[0], unit(0, 1, 0), s);
  net.contacts[2] = Contact(0, 2, true, n.b2, std::array<double, 3>{0, -s, 0}.data(), s * s, 2 * R);
  const double b2_before = *n.b2, b3_before = *n.b3;
  const auto done = stages.step(net.contacts, net.grains(), params());
  EXPECT_EQ(done.ruptures, 1.0);
  EXPECT_EQ(*n.b2, 0.0);
  EXPECT_EQ(*n.b3, b3_before);  // no stale event of grain 1 reached it
  EXPECT_EQ(net.film[0] + net.film[2], b2_before);  // both halves became film
  EXPECT_EQ(stages.events(0).count(), 1);
}

}  // namespace
