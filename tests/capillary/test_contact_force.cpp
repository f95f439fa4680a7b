// LiquidBridgeContact::force (src/liquid_bridge_contact.h, the pair loop's
// call per bridge) against the composition it replaced: params(), s_c from
// rupture_distance() and capillary_force()'s dispatch, bit for bit, for every
// force and rupture law, at random bridges and at gaps within 1e-13 of s_c.
// Header-only part of the LIGGGHTS glue: no LIGGGHTS needed.
#include "liquid_bridge_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

double previous_force(const liquid::LiquidBridgeContact& c, int it, int jt, double Ri, double Rj,
                      double volume, double gap) {
  if (c.force_law() == capillary::ForceLaw::Off) return 0.0;
  const capillary::BridgeParams p = c.params(it, jt, Ri, Rj);
  if (gap <= 0.0) return capillary::capillary_force(c.force_law(), p, volume, 0.0, HUGE_VAL);
  const double s_c = capillary::rupture_distance(c.rupture_law(), p, volume);
  return capillary::capillary_force(c.force_law(), p, volume, gap, s_c);
}

TEST(LiquidBridgeContact, ForceIsThePreviousCompositionBitForBit) {
  const double angles[3] = {0.0, 0.2, 0.5};  // two atom types: three pair angles
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int near_rupture = 0, beyond = 0;
  for (auto law : {capillary::ForceLaw::Willett, capillary::ForceLaw::WillettSimple,
                   capillary::ForceLaw::Laplace, capillary::ForceLaw::Off})
    for (auto rupture : {capillary::RuptureLaw::Lian, capillary::RuptureLaw::Willett}) {
      // (The table law on equal grains of one angle: one table node to build.)
      const bool table = law == capillary::ForceLaw::Laplace;
      const double no_angles[3] = {0.0, 0.0, 0.0};
      liquid::LiquidBridgeContact c;
      c.set_laws(law, rupture);
      c.configure(0.05, table ? no_angles : angles, 2);
      for (int n = 0; n < 3000; ++n) {
        const int it = 1 + n % 2, jt = 1 + (n / 2) % 2;
        const double Ri = 0.4e-3 + 0.2e-3 * u(rng);
        const double Rj = table ? Ri : 0.4e-3 + 0.2e-3 * u(rng);
        const double R = capillary::effective_radius(Ri, Rj);
        const double V = std::exp(std::log(1e-5) + std::log(1e4) * u(rng)) * R * R * R;
        const double s_c = c.rupture_distance(it, jt, Ri, Rj, V);
        double gap;
        switch (n % 5) {
          case 0: gap = -1e-5 * u(rng); break;                      // overlap
          case 1: gap = s_c * (1.0 + 1e-13 * (2.0 * u(rng) - 1.0)); break;  // at s_c
          case 2: gap = s_c * (1.0 + u(rng)); break;                // beyond
          default: gap = s_c * u(rng); break;
        }
        if (n % 5 == 1) ++near_rupture;
        if (gap >= s_c) ++beyond;
        const double before = previous_force(c, it, jt, Ri, Rj, V, gap);
        ASSERT_EQ(c.force(it, jt, Ri, Rj, V, gap), before)
            << "law " << static_cast<int>(law) << " n " << n;
        ASSERT_EQ(c.beyond_rupture(it, jt, Ri, Rj, V, gap), gap >= s_c) << n;
        ASSERT_EQ(c.force(it, jt, Ri, Rj, 0.0, gap), 0.0);  // no liquid, no force
      }
    }
  EXPECT_GT(near_rupture, 1000);
  EXPECT_GT(beyond, 2000);
}

}  // namespace
