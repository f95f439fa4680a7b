// Direct Young-Laplace solution (doc/physics.md section 2): reference values,
// accuracy checks (first integral), cross-checks against Willett's fit and
// the toroidal approximation, symmetry, rupture and the volume inverse.
#include "capillary/young_laplace.h"

#include <gtest/gtest.h>

#include <cmath>

#include "capillary/rupture.h"
#include "capillary/toroidal.h"
#include "capillary/willett.h"

namespace capillary {
namespace {

constexpr double kDeg = M_PI / 180.0;

// F* = F / (2 pi gamma R), R = effective radius (doc/physics.md section 1).
double force_star(const BridgeParams& p, double F) {
  return F / (2.0 * M_PI * p.gamma * effective_radius(p.R1, p.R2));
}

// The first integral evaluated at one contact line of radius R and filling
// angle d: 2 pi gamma R sin d sin(d + theta) - pi R^2 sin^2 d P
// (doc/physics.md section 2).
double contact_line_force(const BridgeParams& p, double R, double d, double P) {
  const double s = std::sin(d);
  return 2.0 * M_PI * p.gamma * R * s * std::sin(d + p.theta) - M_PI * R * R * s * s * P;
}

TEST(YoungLaplaceTest, EqualSpheresContactForceNearWillett) {
  // Equal spheres, theta = 0, V/R^3 = 0.01, s = 0: doc/physics.md expects F* near
  // 0.87 (Willett full fit 0.8715, toroidal 0.869 at V = 0.0083). The exact
  // solution gives 0.8844 (checked independently by an x-parametrised
  // integration from the neck).
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  const double V = 0.01 * 1e-9;
  const YoungLaplaceBridge b = solve_young_laplace(p, V, 0.0);
  ASSERT_TRUE(b.exists);
  EXPECT_NEAR(force_star(p, b.force), 0.8844, 2e-4);
  EXPECT_NEAR(force_star(p, b.force), 0.8715, 0.02);
  EXPECT_LT(b.pressure, 0.0);
  EXPECT_NEAR(b.filling_angle_1, b.filling_angle_2, 1e-9);  // symmetric bridge
}

TEST(YoungLaplaceTest, FirstIntegralAgreesAtBothContactLines) {
  // F* = rho cos(phi) + u* rho^2 / 2 is constant along the profile: the
  // force from either contact line must agree (an accuracy check of the
  // integration and of the end point).
  for (double theta : {0.0, 40.0 * kDeg, 85.0 * kDeg}) {
    for (double r : {1.0, 1.6}) {
      for (double v : {1e-5, 1e-3, 0.1}) {
        const BridgeParams p{1e-3, r * 1e-3, theta, 0.07};
        const double V = v * 1e-9;
        const double smax = young_laplace_max_separation(p, V);
        ASSERT_GT(smax, 0.0);
        for (double x : {0.0, 0.5, 0.95}) {
          const YoungLaplaceBridge b = solve_young_laplace(p, V, x * smax);
          ASSERT_TRUE(b.exists);
          const double F1 = contact_line_force(p, p.R1, b.filling_angle_1, b.pressure);
          const double F2 = contact_line_force(p, p.R2, b.filling_angle_2, b.pressure);
          const double scale = 2.0 * M_PI * p.gamma * p.R1;
          EXPECT_NEAR(F1, b.force, 1e-9 * scale);
          EXPECT_NEAR(F2, b.force, 1e-7 * scale) << "theta " << theta << " r " << r << " v " << v;
        }
      }
    }
  }
}

TEST(YoungLaplaceTest, SymmetricInTheTwoRadii) {
  const BridgeParams a{0.8e-3, 1.1e-3, 30.0 * kDeg, 0.05};
  const BridgeParams b{1.1e-3, 0.8e-3, 30.0 * kDeg, 0.05};
  const double V = 2e-12, s = 2e-5;
  const YoungLaplaceBridge x = solve_young_laplace(a, V, s);
  const YoungLaplaceBridge y = solve_young_laplace(b, V, s);
  ASSERT_TRUE(x.exists && y.exists);
  EXPECT_DOUBLE_EQ(x.pressure, y.pressure);
  EXPECT_DOUBLE_EQ(x.force, y.force);
  EXPECT_DOUBLE_EQ(x.filling_angle_1, y.filling_angle_2);
  EXPECT_DOUBLE_EQ(x.filling_angle_2, y.filling_angle_1);
  EXPECT_DOUBLE_EQ(young_laplace_max_separation(a, V), young_laplace_max_separation(b, V));
  // The small sphere carries the larger filling angle.
  EXPECT_GT(x.filling_angle_1, x.filling_angle_2);
}

TEST(YoungLaplaceTest, ForceApproachesWillettAtSmallVolume) {
  // Within the fit's range (V/R^3 in [1e-4, 1e-2]) the exact force agrees
  // with Willett's full fit to a few percent at all reduced gaps; the exact
  // contact force tends to cos(theta) as V -> 0 (the fit overshoots it below
  // V/R^3 ~ 1e-5, where it is extrapolated).
  for (double theta : {0.0, 20.0 * kDeg}) {
    const BridgeParams p{1e-3, 1e-3, theta, 0.05};
    for (double v : {1e-4, 1e-3, 1e-2}) {
      const double V = v * 1e-9;
      for (double S : {0.0, 0.05, 0.2, 0.5}) {  // s = S sqrt(V / R)
        const double s = S * std::sqrt(V / p.R1);
        const YoungLaplaceBridge b = solve_young_laplace(p, V, s);
        ASSERT_TRUE(b.exists);
        EXPECT_NEAR(b.force / willett_force(p, V, s), 1.0, 0.035)
            << "theta " << theta << " v " << v << " S " << S;
      }
    }
    double previous = 1.0;
    for (double v : {1e-2, 1e-4, 1e-6}) {
      const YoungLaplaceBridge b = solve_young_laplace(p, v * 1e-9, 0.0);
      const double gap_to_limit = std::fabs(force_star(p, b.force) - std::cos(theta));
      EXPECT_LT(gap_to_limit, previous);
      previous = gap_to_limit;
    }
    EXPECT_LT(previous, 0.02);
  }
}

TEST(YoungLaplaceTest, ToroidalPressureApproachedWhereApproximationIsGood) {
  // Equal spheres at contact: the toroidal pressure approaches the exact one
  // as the bridge shrinks (difference ~ half-filling angle).
  const BridgeParams p{1.0, 1.0, 0.0, 1.0};
  double previous = 1.0;
  for (double b : {0.5, 0.3, 0.2, 0.1, 0.05}) {
    const ToroidalBridge t = toroidal_bridge(p, 0.0, b);
    const YoungLaplaceBridge y = solve_young_laplace(p, t.volume, 0.0);
    ASSERT_TRUE(y.exists);
    const double rel = std::fabs(y.pressure / t.pressure - 1.0);
    EXPECT_LT(rel, previous) << "b = " << b;
    EXPECT_LT(rel, 0.2 * b);
    previous = rel;
    // The exact half-filling angle is close to the toroidal one.
    EXPECT_NEAR(y.filling_angle_1, b, 0.05 * b);
  }
  EXPECT_LT(previous, 6e-3);
}

TEST(YoungLaplaceTest, RuptureDistanceOfTheOrderOfLian) {
  // Measured s_max / Lian's (1 + theta/2) V^(1/3): 1.00-1.10 at theta = 0,
  // 0.92-1.10 up to 40 deg, down to ~0.75 for 85 deg (see the doc page).
  for (double theta : {0.0, 20.0 * kDeg, 40.0 * kDeg, 85.0 * kDeg}) {
    for (double r : {1.0, 2.0}) {
      for (double v : {1e-5, 1e-3, 0.1}) {
        const BridgeParams p{1e-3, r * 1e-3, theta, 0.05};
        const double V = v * 1e-9;
        const double ratio = young_laplace_max_separation(p, V) / lian_rupture_distance(theta, V);
        EXPECT_GT(ratio, 0.65) << "theta " << theta << " r " << r << " v " << v;
        EXPECT_LT(ratio, 1.15) << "theta " << theta << " r " << r << " v " << v;
        if (theta == 0.0) {
          EXPECT_NEAR(ratio, 1.0, 0.1);
        }
      }
    }
  }
}

TEST(YoungLaplaceTest, NoBridgeBeyondRuptureAndContactValueForOverlap) {
  const BridgeParams p{1e-3, 1.2e-3, 10.0 * kDeg, 0.05};
  const double V = 1e-12;
  const double smax = young_laplace_max_separation(p, V);
  ASSERT_GT(smax, 0.0);
  EXPECT_TRUE(solve_young_laplace(p, V, 0.999 * smax).exists);
  EXPECT_FALSE(solve_young_laplace(p, V, 1.001 * smax).exists);
  const YoungLaplaceBridge c = solve_young_laplace(p, V, 0.0);
  const YoungLaplaceBridge o = solve_young_laplace(p, V, -1e-5);
  EXPECT_EQ(c.pressure, o.pressure);
  EXPECT_EQ(c.force, o.force);
  // Pulling apart at fixed volume weakens the bridge.
  EXPECT_LT(solve_young_laplace(p, V, 0.5 * smax).force, c.force);
}

TEST(YoungLaplaceTest, RobustOverRadiusRatioAngleAndVolume) {
  for (double theta : {0.0, 30.0 * kDeg, 60.0 * kDeg, 85.0 * kDeg}) {
    for (double r : {1.0, 1.3, 2.0}) {
      for (double v : {1e-5, 1e-3, 0.1}) {  // V / R1^3
        const BridgeParams p{1e-3, r * 1e-3, theta, 0.05};
        const double V = v * 1e-9;
        const double smax = young_laplace_max_separation(p, V);
        EXPECT_GT(smax, 0.0) << theta << " " << r << " " << v;
        for (double x : {0.0, 0.3, 0.9, 1.0}) {
          EXPECT_TRUE(solve_young_laplace(p, V, x * smax).exists) << theta << " " << r << " " << v;
        }
      }
    }
  }
}

TEST(YoungLaplaceTest, VolumeInvertsPressureOnThePressureStableSide) {
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  const double V = 0.05 * 1e-9, s = 2e-5;
  const YoungLaplaceBridge b = solve_young_laplace(p, V, s);
  ASSERT_TRUE(b.exists);
  EXPECT_NEAR(young_laplace_volume(p, b.pressure, s) / V, 1.0, 1e-6);
  // Far more suction than any bridge at this gap can sustain: none.
  EXPECT_EQ(young_laplace_volume(p, 1e3 * b.pressure, s), 0.0);
}

}  // namespace
}  // namespace capillary
