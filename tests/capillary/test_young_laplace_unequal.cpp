// Young-Laplace bridges between UNEQUAL spheres against an independent
// reference: the axisymmetric Young-Laplace ODE integrated here by a plain
// RK4 shooting method, sharing no code with young_laplace.cpp (which
// continues the solution in the dimensionless (u*, d1, L) manifold).
//
// Meridian by arclength t, phi the angle of its tangent with the axis:
//   x' = cos phi,  y' = sin phi,  phi' = cos phi / y - P / gamma,
// (P/gamma = 1/r_azimuthal - 1/r_meridian; a neck has phi' > 0). The profile
// starts on the large sphere (radius R2, centre at x = 0) at filling angle d2
// with phi = pi/2 - d2 - theta and runs towards the small sphere (radius R1,
// centre at -(R1 + R2 + s)); the pressure P is shot for the contact angle
// there, phi = d1 + theta - pi/2. Volume: the solid of revolution between the
// contact planes minus the two spherical caps; force: the first integral at
// the large sphere's contact line (physics.md section 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "capillary/laplace_table.h"
#include "capillary/young_laplace.h"

namespace capillary {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Shot {
  double residual;     // phi at the small sphere minus the contact-angle condition
  double d1;           // filling angle on the small sphere
  double volume;       // liquid volume
  bool reached;        // the profile met the small sphere
};

struct Geometry {
  double R1, R2, s, theta;
};

// Integrates from the large sphere's contact line with pressure P (gamma = 1)
// until the profile meets the small sphere (or misses it: reached = false);
// nullopt only if the integration does not end.
std::optional<Shot> shoot(const Geometry& g, double d2, double P) {
  const double c1 = -(g.R1 + g.R2 + g.s);
  double x = -g.R2 * std::cos(d2), y = g.R2 * std::sin(d2);
  double phi = M_PI / 2 - d2 - g.theta;
  // Walk towards -x: t runs backwards, so the state derivative is negated.
  auto f = [&](double, double yy, double pp, double d[3]) {
    d[0] = -std::cos(pp);
    d[1] = -std::sin(pp);
    d[2] = -(std::cos(pp) / yy - P);
  };
  const double h = 4e-5 * g.R1;
  double integral = 0.0;  // int pi y^2 dx, accumulated with dx < 0
  auto inside_small = [&](double xx, double yy) { return std::hypot(xx - c1, yy) - g.R1; };
  double gprev = inside_small(x, y), min_gap = gprev;
  for (int step = 0; step < 2000000; ++step) {
    double k1[3], k2[3], k3[3], k4[3];
    f(x, y, phi, k1);
    f(x + 0.5 * h * k1[0], y + 0.5 * h * k1[1], phi + 0.5 * h * k1[2], k2);
    f(x + 0.5 * h * k2[0], y + 0.5 * h * k2[1], phi + 0.5 * h * k2[2], k3);
    f(x + h * k3[0], y + h * k3[1], phi + h * k3[2], k4);
    const double xn = x + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    const double yn = y + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    const double pn = phi + h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    const double gn = inside_small(xn, yn);
    min_gap = std::min(min_gap, gn);
    // Missed the small sphere (passed it, curled back, reached the axis):
    // minus its closest approach, so that the residual changes sign
    // continuously through tangency (theta = 0 is a tangent contact).
    if (!(yn > 0.0) || xn < c1 || std::fabs(pn) > 2 * M_PI)
      return Shot{-min_gap / g.R1, 0.0, 0.0, false};
    if (gn <= 0.0) {  // crossed the small sphere: interpolate the end point
      const double a = gprev / (gprev - gn);
      const double xe = x + a * (xn - x), ye = y + a * (yn - y), pe = phi + a * (pn - phi);
      integral += M_PI * 0.5 * (y * y + ye * ye) * (x - xe);
      const double d1 = std::atan2(ye, xe - c1);
      const auto cap = [](double R, double d) {
        const double hc = R * (1.0 - std::cos(d));
        return M_PI * hc * hc * (3.0 * R - hc) / 3.0;
      };
      return Shot{pe - (d1 + g.theta - M_PI / 2), d1, integral - cap(g.R1, d1) - cap(g.R2, d2),
                  true};
    }
    integral += M_PI * 0.5 * (y * y + yn * yn) * (x - xn);  // trapezoid, O(h^2)
    x = xn; y = yn; phi = pn; gprev = gn;
  }
  return std::nullopt;
}

// The bridge with filling angle d2 on the large sphere: the root in P of the
// contact-angle residual with the smallest suction (the stable, large-neck
// branch), by a scan in log(suction) and bisection.
struct Reference {
  double P, volume, d1, force;
};

std::optional<Reference> reference_bridge(const Geometry& g, double d2) {
  std::vector<double> us;
  for (double lu = std::log(0.5 / g.R2); lu < std::log(2e3 / g.R2); lu += 0.1) us.push_back(std::exp(lu));
  std::optional<Shot> prev;
  double uprev = 0.0;
  for (double u : us) {
    const auto shot = shoot(g, d2, -u);
    if (shot && prev && (shot->residual > 0.0) != (prev->residual > 0.0)) {
      double lo = uprev, hi = u;
      const bool lo_positive = prev->residual > 0.0;
      for (int it = 0; it < 45; ++it) {
        const double mid = std::sqrt(lo * hi);
        const auto m = shoot(g, d2, -mid);
        if (!m) return std::nullopt;
        ((m->residual > 0.0) == lo_positive ? lo : hi) = mid;
      }
      double P = -std::sqrt(lo * hi);
      auto end = shoot(g, d2, P);
      if (!end || !end->reached) {  // the crossing side of a tangent contact
        P = lo_positive ? -lo : -hi;
        end = shoot(g, d2, P);
      }
      if (!end || !end->reached) return std::nullopt;
      const double sd = std::sin(d2);
      // gamma = 1: force of the first integral at the large sphere's contact line
      const double F = 2 * M_PI * g.R2 * sd * std::sin(d2 + g.theta) - M_PI * g.R2 * g.R2 * sd * sd * P;
      return Reference{P, end->volume, end->d1, F};
    }
    if (shot) { prev = shot; uprev = u; }
  }
  return std::nullopt;
}

TEST(YoungLaplaceUnequalSpheres, MatchesAnIndependentOdeIntegration) {
  int compared = 0;
  double worst_direct = 0.0, worst_table = 0.0;
  for (double ratio : {1.5, 2.5}) {
    for (double theta_deg : {0.0, 30.0}) {
      for (double gap : {0.0, 0.02}) {
        for (double d2_deg : {10.0, 18.0}) {
          const double R1 = 1e-3, R2 = ratio * 1e-3;
          const Geometry g{R1, R2, gap * R1, theta_deg * kDeg};
          const auto ref = reference_bridge(g, d2_deg * kDeg);
          ASSERT_TRUE(ref) << "no reference bridge at ratio " << ratio << " theta " << theta_deg
                           << " gap " << gap << " d2 " << d2_deg;
          ASSERT_GT(ref->volume, 0.0);
          const double gamma = 0.05;
          const BridgeParams p{R1, R2, g.theta, gamma};
          const YoungLaplaceBridge b = solve_young_laplace(p, ref->volume, g.s);
          ASSERT_TRUE(b.exists);
          // The direct solve: pressure, force and both filling angles.
          const double P = gamma * ref->P, F = gamma * ref->force;
          EXPECT_NEAR(b.pressure / P, 1.0, 1e-5) << ratio << " " << theta_deg << " " << gap;
          EXPECT_NEAR(b.force / F, 1.0, 1e-5);
          // (theta = 0: the reference meets the small sphere tangentially,
          // so its end point is only found to about a step, 4e-5 R1)
          EXPECT_NEAR(b.filling_angle_1, ref->d1, theta_deg == 0.0 ? 1e-4 : 1e-5);
          EXPECT_NEAR(b.filling_angle_2, d2_deg * kDeg, 1e-5);
          worst_direct = std::max(worst_direct, std::fabs(b.pressure / P - 1.0));
          // The table the simulation uses, within its stated bound.
          const LaplaceTable& table = LaplaceTable::for_contact_angle(g.theta);
          EXPECT_NEAR(table.pressure(p, ref->volume, g.s) / P, 1.0, LaplaceTable::kRelativeErrorBound);
          EXPECT_NEAR(table.force(p, ref->volume, g.s) / F, 1.0, LaplaceTable::kRelativeErrorBound);
          worst_table = std::max(worst_table, std::fabs(table.pressure(p, ref->volume, g.s) / P - 1.0));
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 16);
  std::printf("unequal spheres vs independent ODE: worst pressure error direct %.2e, table %.2e\n",
              worst_direct, worst_table);
}

}  // namespace
}  // namespace capillary
