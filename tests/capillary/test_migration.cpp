// The liquid-migration rules of fix liquid/bridge (src/capillary/migration.h,
// doc/physics.md section 3) against hand values and their invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "capillary/migration.h"
#include "suction_oracle.h"

namespace capillary {
namespace {

TEST(RuptureWeight, HandValues) {
  // R = 1 mm, gamma = 0.05: P_f = 50 Pa. Opposite contact points: L = 2 R.
  const double up[3] = {0.0, 0.0, 1.0}, down[3] = {0.0, 0.0, -1.0};
  EXPECT_NEAR(rupture_weight(1e-3, 0.05, up, down, -150.0), 200.0 / 2e-3, 1e-9);
  // At right angles: L = sqrt(2) R.
  const double side[3] = {1.0, 0.0, 0.0};
  EXPECT_NEAR(rupture_weight(1e-3, 0.05, side, down, 0.0), 50.0 / (std::sqrt(2.0) * 1e-3),
              1e-9);
}

TEST(RuptureWeight, NoShareAboveTheFilmPressure) {
  const double up[3] = {0.0, 0.0, 1.0}, down[3] = {0.0, 0.0, -1.0};
  EXPECT_EQ(rupture_weight(1e-3, 0.05, up, down, 50.0), 0.0);
  EXPECT_EQ(rupture_weight(1e-3, 0.05, up, down, 80.0), 0.0);
  EXPECT_GT(rupture_weight(1e-3, 0.05, up, down, 49.0), 0.0);
}

TEST(RuptureWeight, NearerBridgesWeighMoreAndCoincidentPointsStayFinite) {
  const double rupture[3] = {0.0, 0.0, -1.0};
  const double near[3] = {0.0, 0.6, -0.8}, far[3] = {0.0, 0.0, 1.0};
  EXPECT_GT(rupture_weight(1e-3, 0.05, near, rupture, -100.0),
            rupture_weight(1e-3, 0.05, far, rupture, -100.0));
  const double w = rupture_weight(1e-3, 0.05, rupture, rupture, -100.0);
  EXPECT_TRUE(std::isfinite(w));
  EXPECT_NEAR(w, 150.0 / (kMinWeightDistance * 1e-3), 1e-6 * w);
}

TEST(FormationDraw, FilmFirstThenBridges) {
  // Demand 0.5 * 1e-12 * 2 = 1e-12; film 4e-13 covers part; the rest 6e-13
  // from 1e-11 in bridges: draw 0.06.
  const FormationDraw d = formation_draw(1e-12, 2.0, 4e-13, 1e-11);
  EXPECT_NEAR(d.draw_fraction, 0.06, 1e-15);
  EXPECT_NEAR(d.supply, 0.5e-12, 1e-27);
  // A film larger than the demand goes to the new bridges entirely.
  const FormationDraw all_film = formation_draw(1e-12, 1.0, 3e-12, 1e-11);
  EXPECT_EQ(all_film.draw_fraction, 0.0);
  EXPECT_DOUBLE_EQ(all_film.supply, 3e-12);
}

TEST(FormationDraw, DrawIsCappedAndNeedsBridges) {
  const FormationDraw capped = formation_draw(1e-10, 1.0, 0.0, 1e-11);
  EXPECT_EQ(capped.draw_fraction, kMaxDrawFraction);
  EXPECT_DOUBLE_EQ(capped.supply, kMaxDrawFraction * 1e-11);
  const FormationDraw dry = formation_draw(1e-12, 3.0, 0.0, 0.0);
  EXPECT_EQ(dry.draw_fraction, 0.0);
  EXPECT_EQ(dry.supply, 0.0);
}

TEST(FormationDraw, ConservesTheEndsLiquid) {
  // What the new bridges get is what the film and the bridges give.
  for (double film : {0.0, 1e-13, 7e-13}) {
    const double n = 3.0, bridges = 2e-12;
    const FormationDraw d = formation_draw(1e-12, n, film, bridges);
    EXPECT_NEAR(n * d.supply, film + d.draw_fraction * bridges, 1e-27);
  }
}

TEST(FilmFlow, IncrementConservesAlongAGrain) {
  // Three bridges on one grain (the other ends bare): the increments sum to 0.
  const std::vector<double> P = {-100.0, -40.0, -10.0};
  double S = 0.0;
  for (double p : P) S += p;
  double sum = 0.0;
  for (double p : P) {
    const double own_end = film_flow_increment(1e-15, S, 3.0, p, 1.0, p);
    sum += own_end;
  }
  EXPECT_NEAR(sum, 0.0, 1e-25);
  // Liquid flows to the bridge of lowest pressure... from the others:
  // dV_0 = rate (S - 3 P_0) = 1e-15 * (-150 + 300) > 0 (most suction gains).
  EXPECT_NEAR(film_flow_increment(1e-15, S, 3.0, P[0], 1.0, P[0]), 1.5e-13, 1e-25);
  EXPECT_TRUE(film_flow_step_stable(1e-12, -0.4e-12));
  EXPECT_FALSE(film_flow_step_stable(1e-12, -0.5e-12));
}

// f(x) = total * (exp(-(x - x_root)) - 1): falls through 0 at x_root.
struct Smooth {
  double x_root, total;
  double operator()(double x) const { return total * (std::exp(-(x - x_root)) - 1.0); }
  ValueAndSlope with_slope(double x) const {
    const double e = std::exp(-(x - x_root));
    return {total * (e - 1.0), -total * e};
  }
};

TEST(SuctionRoot, BracketFromEitherSide) {
  const Smooth f{2.0, 1.0};
  SuctionBracket b;
  ASSERT_EQ(bracket_suction(f, 1.0, -7.0, 14.0, 1.0, b), BracketResult::Found);
  EXPECT_GT(b.f_lo, 0.0);
  EXPECT_LE(b.f_hi, 0.0);
  EXPECT_LT(b.lo, 2.0);
  EXPECT_GE(b.hi, 2.0);
  ASSERT_EQ(bracket_suction(f, 5.0, -7.0, 14.0, 1.0, b), BracketResult::Found);
  EXPECT_LT(b.lo, 2.0);
  EXPECT_GE(b.hi, 2.0);
}

TEST(SuctionRoot, BracketReportsNoRoot) {
  SuctionBracket b;
  // Holds more than the total even at the largest suction.
  EXPECT_EQ(bracket_suction([](double) { return 1.0; }, 0.0, -1.0, 1.0, 1.0, b),
            BracketResult::NoBridge);
  // Holds less than the total even at the smallest suction (but some).
  EXPECT_EQ(bracket_suction([](double) { return -0.5; }, 0.0, -1.0, 1.0, 1.0, b),
            BracketResult::HoldsLess);
  // Below the table's range no bridge at all.
  EXPECT_EQ(bracket_suction([](double) { return -1.0; }, 0.0, -1.0, 1.0, 1.0, b),
            BracketResult::NoBridge);
}

TEST(SuctionRoot, IllinoisAndNewtonAgreeOnASmoothRoot) {
  const Smooth f{2.345, 3.0};
  SuctionBracket b;
  ASSERT_EQ(bracket_suction(f, 1.0, -7.0, 14.0, 3.0, b), BracketResult::Found);
  const double illinois = illinois_root(f, b, 1e-10);
  int calls = 0;
  const double newton =
      newton_root([&](double x) { return f.with_slope(x); }, b, 1e-10, &calls);
  EXPECT_NEAR(illinois, 2.345, 1e-10);
  EXPECT_NEAR(newton, 2.345, 1e-10);
  EXPECT_LE(f(newton), 0.0);  // the side holding at most the total
  EXPECT_LE(calls, 8);        // quadratic convergence from a close bracket
}

TEST(SuctionRoot, NewtonReturnsTheSideBelowAJump) {
  // A sum of volumes that jumps down at x = 1 (bridges cease to exist) across
  // the total: the root is the jump, taken on the side holding less.
  auto f = [](double x) -> ValueAndSlope {
    return x < 1.0 ? ValueAndSlope{0.3 - 0.1 * x, -0.1} : ValueAndSlope{-0.2 - 0.1 * x, -0.1};
  };
  SuctionBracket b{0.0, f(0.0).f, 3.0, f(3.0).f};
  int calls = 0;
  const double x = newton_root(f, b, 1e-10, &calls);
  EXPECT_NEAR(x, 1.0, 1e-10);
  EXPECT_GE(x, 1.0);
  EXPECT_LE(f(x).f, 0.0);
  EXPECT_LT(calls, 60);
}

TEST(SuctionRoot, NewtonWithAWrongSlopeStillConverges) {
  // A slope of the wrong sign (or none) falls back to bisection.
  const Smooth f{0.7, 1.0};
  SuctionBracket b{0.0, f(0.0), 2.0, f(2.0)};
  const double x = newton_root([&](double y) { return ValueAndSlope{f(y), 0.0}; }, b, 1e-10);
  EXPECT_NEAR(x, 0.7, 1e-10);
}

// The search ends at a point holding at most the total within the
// tolerance of the root by its slope (f convex, falling, jumping only
// down: the root lies in (x - tolerance, x]); a last Newton step below
// 1e-8 goes half a tolerance beyond it, so that a close start (M1's
// estimated one) needs two passes, and a start that is already such a point
// one.
TEST(SuctionRoot, TheSearchEndsWithinTheToleranceOnTheSideHoldingLess) {
  const double root = 2.345, tol = 1e-13;
  const Smooth f{root, 3.0};
  auto fs = [&](double x) { return f.with_slope(x); };
  for (double offset : {-3e-9, -2e-11, 4e-14}) {  // (Newton steps below 1e-8; the last: done)
    double x = 0.0;
    int calls = 0;
    ASSERT_EQ(solve_suction_root(fs, root + offset, -7.0, 14.0, 3.0, tol, x, &calls),
              BracketResult::Found) << offset;
    EXPECT_LE(f(x), 0.0) << offset;
    EXPECT_GE(x, root - 1e-15) << offset;  // (the root itself to round-off)
    EXPECT_LE(x - root, tol) << offset;
    EXPECT_EQ(calls, offset > 0.0 ? 1 : 2) << offset;
  }
  // From further away the bracketed Newton ends the same way.
  double x = 0.0;
  int calls = 0;
  ASSERT_EQ(solve_suction_root(fs, root - 0.03, -7.0, 14.0, 3.0, tol, x, &calls),
            BracketResult::Found);
  EXPECT_LE(f(x), 0.0);
  EXPECT_LE(x - root, tol);
  EXPECT_LE(calls, 6);
  // A jump across the total just above the root's Newton estimate: the
  // point below the jump does not end the search (f there is not within the
  // tolerance by its slope), the bracket finds the jump.
  auto jump = [&](double y) {
    ValueAndSlope v = f.with_slope(y);
    if (y >= root - 1e-10) v.f -= 1.0;  // (bridges ceasing to exist)
    return v;
  };
  ASSERT_EQ(solve_suction_root(jump, root - 0.03, -7.0, 14.0, 3.0, tol, x, &calls),
            BracketResult::Found);
  EXPECT_NEAR(x, root - 1e-10, tol);
  EXPECT_GE(x, root - 1e-10);
  EXPECT_LE(jump(x).f, 0.0);
}

TEST(SuctionRoot, WholeSolveFromEitherSideAndItsOutcomes) {
  const Smooth f{2.345, 3.0};
  auto fs = [&](double x) { return f.with_slope(x); };
  for (double x0 : {-3.0, 2.0, 2.3449, 2.4, 9.0}) {
    double x = 0.0;
    int calls = 0;
    ASSERT_EQ(solve_suction_root(fs, x0, -7.0, 14.0, 3.0, 1e-10, x, &calls),
              BracketResult::Found) << x0;
    EXPECT_NEAR(x, 2.345, 1e-10) << x0;
    EXPECT_LE(f(x), 0.0) << x0;
  }
  // From a close start (the last root): a handful of passes.
  double x = 0.0;
  int calls = 0;
  solve_suction_root(fs, 2.3, -7.0, 14.0, 3.0, 1e-10, x, &calls);
  EXPECT_LE(calls, 6);
  // The same outcomes as bracket_suction.
  auto holds_more = [](double) { return ValueAndSlope{1.0, -0.0}; };
  EXPECT_EQ(solve_suction_root(holds_more, 0.0, -1.0, 1.0, 1.0, 1e-10, x),
            BracketResult::NoBridge);
  auto holds_less = [](double) { return ValueAndSlope{-0.5, 0.0}; };
  EXPECT_EQ(solve_suction_root(holds_less, 0.0, -1.0, 1.0, 1.0, 1e-10, x),
            BracketResult::HoldsLess);
  auto none = [](double) { return ValueAndSlope{-1.0, 0.0}; };
  EXPECT_EQ(solve_suction_root(none, 0.0, -1.0, 1.0, 1.0, 1e-10, x), BracketResult::NoBridge);
}

}  // namespace
}  // namespace capillary
