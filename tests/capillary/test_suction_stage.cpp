// Model M1's solve over hand-built networks (capillary/suction_stage.h): with
// V(P) = -a / P at every candidate contact the common pressure is known in
// closed form, P = -n a / total; ruptures between solves; the P = 0 path
// where no bridge can hold liquid; a bridge held in two copies; with the
// Young-Laplace table, the solve's estimated start against a plain root find.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "capillary/bridge.h"
#include "capillary/suction_stage.h"
#include "network.h"
#include "suction_oracle.h"

namespace {

using capillary::SuctionStage;
using testnet::at;
using testnet::Network;
using testnet::SimpleLaw;

const double R = 1e-3, kGamma = 0.07, kA = 5e-9, kSc = 1e-5;
const std::array<double, 3> kO{0.0, 0.0, 0.0};

// Grains 0..3 in a square of side 2R + gap: bridges 0-1 (touching), 1-2
// (separated, within s_c), a touching dry pair 2-3 and a separated dry
// pair 3-0 (no candidate).
struct Square {
  Network net{R, {kO, {2 * R - 1e-6, 0, 0}, {2 * R - 1e-6, 2 * R + 5e-6, 0}, {0, 2 * R - 1e-6, 0}}};
  double *b01, *b12, *d23, *d30;
  Square() {
    b01 = net.add(0, 1, 1e-11);
    b12 = net.add(1, 2, 2e-11);
    d23 = net.add(2, 3, 0.0);
    d30 = net.add(0, 3, 0.0);
    net.film[0] = 1e-12;
  }
};

TEST(SuctionStage, SolveSetsTheCommonPressureOfTheTotal) {
  Square sq;
  // (the dry pair 3-0 is not touching: gap of the square's side)
  sq.net.contacts[3].gap = 3e-5;
  const double total = sq.net.total();
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  SuctionStage stage(law, exchange);
  const auto r = stage.solve_step(sq.net.contacts, sq.net.grains(), capillary::Reach{}, total, 0.0);
  const double P = -3.0 * kA / total;  // three candidates hold V = -a/P each
  EXPECT_NEAR(r.pressure, P, 1e-11 * std::fabs(P));
  EXPECT_NEAR(*sq.b01, total / 3.0, 1e-11 * total);
  EXPECT_EQ(*sq.b01, *sq.b12);
  EXPECT_EQ(*sq.b12, *sq.d23);
  EXPECT_EQ(*sq.d30, 0.0);
  EXPECT_EQ(r.formations, 1.0);
  EXPECT_EQ(r.ruptures, 0.0);
  // what the bridges do not hold is film, evenly; volumes + films = total
  double films = 0.0;
  for (double f : sq.net.film) films += f;
  EXPECT_NEAR(*sq.b01 + *sq.b12 + *sq.d23 + films, total, 1e-15 * total);
  EXPECT_EQ(sq.net.film[0], sq.net.film[3]);
  EXPECT_GT(stage.evaluations(), 0);
}

TEST(SuctionStage, TheRootDoesNotDependOnWhereTheSearchStarts) {
  for (double start : {0.0, -5.0, -480.0, -1e5}) {
    Square sq;
    sq.net.contacts[3].gap = 3e-5;
    const double total = sq.net.total();
    SimpleLaw law(kGamma, kA, kSc);
    capillary::SerialExchange exchange;
    SuctionStage stage(law, exchange);
    const auto r = stage.solve_step(sq.net.contacts, sq.net.grains(), capillary::Reach{}, total, start);
    EXPECT_NEAR(r.pressure, -3.0 * kA / total, 1e-11 * 3.0 * kA / total) << start;
  }
}

TEST(SuctionStage, BetweenSolvesARuptureLeavesHalfToEachGrain) {
  Square sq;
  sq.net.contacts[1].gap = 2e-5;  // 1-2 past s_c = 1e-5
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  SuctionStage stage(law, exchange);
  const double before = sq.net.total();
  EXPECT_EQ(stage.rupture_step(sq.net.contacts, sq.net.grains(), capillary::Reach{}), 1.0);
  EXPECT_EQ(*sq.b12, 0.0);
  EXPECT_EQ(sq.net.film[1], 1e-11);
  EXPECT_EQ(sq.net.film[2], 1e-11);
  EXPECT_EQ(*sq.b01, 1e-11);
  EXPECT_NEAR(sq.net.total(), before, 1e-15 * before);
}

TEST(SuctionStage, NoCandidateMeansPressureZeroAndNothingChanges) {
  Network net(R, {kO, at(kO, {1, 0, 0}, 2 * R + 3e-5)});
  double* d = net.add(0, 1, 0.0);  // separated and dry: no candidate
  net.film[0] = 2e-11;
  net.film[1] = 1e-11;
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  SuctionStage stage(law, exchange);
  const auto r = stage.solve_step(net.contacts, net.grains(), capillary::Reach{}, 3e-11, -300.0);
  EXPECT_EQ(r.pressure, 0.0);
  EXPECT_EQ(*d, 0.0);
  EXPECT_EQ(net.film[0], 2e-11);
  EXPECT_EQ(net.film[1], 1e-11);
}

TEST(SuctionStage, ABridgeHeldInTwoCopiesHoldsTheTotalOnce) {
  // Grains 0, 1 owned, 2 and 3 their images (one bridge in two copies,
  // each counted half): the bridge must hold the whole total.
  const double L = 10e-3;
  Network net(R, {{0.5 * R, 0, 0}, {L - 1.5 * R + 1e-6, 0, 0}, {0.5 * R + L, 0, 0}, {-1.5 * R + 1e-6, 0, 0}}, 2);
  double* a = net.add(0, 3, 1e-11);
  double* b = net.add(1, 2, 1e-11);
  const double total = net.total();
  EXPECT_EQ(total, 1e-11);
  SimpleLaw law(kGamma, kA, kSc);
  capillary::SerialExchange exchange;
  SuctionStage stage(law, exchange);
  const auto r = stage.solve_step(net.contacts, net.grains(), capillary::Reach{}, total, 0.0);
  EXPECT_NEAR(r.pressure, -kA / total, 1e-11 * kA / total);
  EXPECT_NEAR(*a, total, 1e-11 * total);
  EXPECT_EQ(*a, *b);
}

// A bridge set beyond the reach stops the solve. With a limit above the
// working reach (Reach::limit) that holds it, the same solve sets its
// volumes and reports the largest bridge beyond the working reach; so does
// a step between solves.
TEST(SuctionStage, ABridgeSetBeyondTheReachStopsOrIsReportedWithinTheLimit) {
  SimpleLaw law(kGamma, kA, 2e-4);  // s_c = 0.2 mm
  capillary::SerialExchange exchange;
  SuctionStage stage(law, exchange);
  capillary::Reach reach;
  reach.factor = 0.05;  // 0.1 mm
  Square stops;
  stops.net.contacts[3].gap = 3e-5;
  EXPECT_THROW(stage.solve_step(stops.net.contacts, stops.net.grains(), reach,
                                stops.net.total(), 0.0),
               capillary::StageError);
  Square sq;
  sq.net.contacts[3].gap = 3e-5;
  reach.limit = 0.2;  // 0.4 mm
  const auto r = stage.solve_step(sq.net.contacts, sq.net.grains(), reach, sq.net.total(), 0.0);
  EXPECT_LT(r.pressure, 0.0);
  const double largest = std::max(std::max(*sq.b01, *sq.b12), *sq.d23);
  EXPECT_GT(largest, 0.0);
  EXPECT_EQ(stage.outgrown_volume(), largest);
  stage.rupture_step(sq.net.contacts, sq.net.grains(), reach);
  EXPECT_EQ(stage.outgrown_volume(), largest);
  reach.factor = 0.2;  // in the working reach
  stage.rupture_step(sq.net.contacts, sq.net.grains(), reach);
  EXPECT_EQ(stage.outgrown_volume(), 0.0);
}

// The Young-Laplace table as the law (M1 with its scans, as the fix has it).
class TableLaw : public capillary::BridgeLaw {
 public:
  TableLaw(double gamma, double theta, const std::vector<double>& radius)
      : gamma_(gamma), theta_(theta), radius_(radius),
        table_(capillary::LaplaceTable::for_contact_angle(theta)) {}
  capillary::BridgeParams params(const capillary::Contact& c) const {
    return {radius_[c.i], radius_[c.j], theta_, gamma_};
  }
  double surface_tension() const override { return gamma_; }
  double rupture_distance(const capillary::Contact& c, double volume) const override {
    return table_.max_separation(params(c), volume);
  }
  double laplace_pressure(const capillary::Contact& c, double volume) const override {
    return table_.pressure(params(c), volume, c.gap < 0.0 ? 0.0 : c.gap);
  }
  double volume_at_pressure(const capillary::Contact& c, double pressure, double* dvdp,
                            capillary::LaplaceTable::VolumeScan* scan) const override {
    return table_.volume(params(c), pressure, c.gap < 0.0 ? 0.0 : c.gap, dvdp, scan);
  }
  // The same without a scan: the plain root of each bridge.
  double plain_volume(const capillary::Contact& c, double pressure) const {
    return table_.volume(params(c), pressure, c.gap < 0.0 ? 0.0 : c.gap);
  }

 private:
  double gamma_, theta_;
  const std::vector<double>& radius_;
  const capillary::LaplaceTable& table_;
};

// Pairs of grains (radii 0.9-1.1 mm) with bridges of assorted volumes at
// assorted gaps (touching to 40 % of the rupture distance), as M1 meets them.
struct Pairs {
  Network net;
  Pairs(int n, unsigned seed) : net(R, positions(n, seed)) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 2 * n; ++k) net.radius[k] = R * (0.9 + 0.2 * u(rng));
    net.volumes.reserve(n);
    for (int k = 0; k < n; ++k) net.add(2 * k, 2 * k + 1, 1e-12 * (0.3 + 3.0 * u(rng)));
  }
  // Pair k on its own line, 4 R apart; its gap set later (set_gaps).
  static std::vector<std::array<double, 3>> positions(int n, unsigned) {
    std::vector<std::array<double, 3>> x;
    for (int k = 0; k < n; ++k) {
      x.push_back({0.0, 4.0 * R * k, 0.0});
      x.push_back({2.0 * R, 4.0 * R * k, 0.0});
    }
    return x;
  }
  void set_gaps(const TableLaw& law, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (auto& c : net.contacts)
      c.gap = -1e-7 + 0.4 * u(rng) * law.rupture_distance(c, *c.volume);
  }
};

// The plain root of sum_i V_i(P) = total (no scans, Illinois; the oracle).
double plain_pressure(const Pairs& pairs, const TableLaw& law, double total) {
  double rsum = 0.0;
  for (double r : pairs.net.radius) rsum += r;
  const double scale = kGamma / (rsum / pairs.net.radius.size());
  auto f = [&](double x) {
    double held = 0.0;
    for (const auto& c : pairs.net.contacts)  // (the candidates: bridged or touching)
      if (*c.volume > 0.0 || c.gap < 0.0) held += law.plain_volume(c, -scale * std::exp(x));
    return held - total;
  };
  capillary::SuctionBracket b;
  EXPECT_EQ(capillary::bracket_suction(f, std::log(10.0), std::log(1e-3), std::log(1e6), total, b),
            capillary::BracketResult::Found);
  return -scale * std::exp(capillary::illinois_root(f, b, 1e-15));
}

// M1's estimated start (two passes of one evaluation per bridge, then the
// exact root find from their Newton step) gives the plain root find's
// pressure to its tolerance, over a few solves with the gaps moving in
// between; the bridges hold at most the total, the films the rest; and the
// estimates pay off: few passes per solve.
TEST(SuctionStage, TheEstimatedStartGivesThePlainRootOverSolves) {
  Pairs pairs(60, 7u);
  TableLaw law(kGamma, 0.0, pairs.net.radius);
  pairs.set_gaps(law, 11u);
  const double total = pairs.net.total();
  capillary::SerialExchange exchange;
  SuctionStage stage(law, exchange);
  double last = 0.0;  // (the first solve: no estimates)
  long passes_before = 0;
  for (int solve = 0; solve < 5; ++solve) {
    const double P_plain = plain_pressure(pairs, law, total);
    const auto r = stage.solve_step(pairs.net.contacts, pairs.net.grains(), capillary::Reach{},
                                    total, last);
    ASSERT_LT(r.pressure, 0.0) << solve;
    EXPECT_LT(std::fabs(std::log(r.pressure / P_plain)), 2e-13) << solve;
    double held = 0.0, films = 0.0;
    for (const auto& c : pairs.net.contacts) held += *c.volume;
    for (double f : pairs.net.film) films += f;
    EXPECT_LE(held, total * (1.0 + 1e-15)) << solve;
    EXPECT_NEAR(held + films, total, 1e-14 * total) << solve;
    const long passes = stage.evaluations() - passes_before;
    passes_before = stage.evaluations();
    if (solve > 0) {
      EXPECT_LE(passes, 6) << solve;  // (2 estimated, 2-4 exact)
    }
    last = r.pressure;
    // the grains move: every gap a little, one bridge stretched a lot
    for (auto& c : pairs.net.contacts) c.gap += 2e-8 * std::sin(3.0 * solve + c.i);
    pairs.net.contacts[solve].gap += 0.2 * law.rupture_distance(pairs.net.contacts[solve], *pairs.net.contacts[solve].volume);
  }
}

}  // namespace
