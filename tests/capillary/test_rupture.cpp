// Rupture distance laws against hand values (doc/physics.md section 1).
#include <gtest/gtest.h>

#include <cmath>

#include "capillary/rupture.h"

namespace capillary {
namespace {

TEST(LianRupture, HandValues) {
  // theta = 0: s_c = V^(1/3); V = 1e-9 m^3 -> 1e-3 m.
  EXPECT_NEAR(lian_rupture_distance(0.0, 1e-9), 1e-3, 1e-18);
  // V = 1e-10, theta = 0: 4.641588834e-4 m.
  EXPECT_NEAR(lian_rupture_distance(0.0, 1e-10), 4.641588834e-4, 1e-13);
  // theta = 0.5 rad: factor 1.25; V = 8e-12 -> 1.25 * 2e-4 = 2.5e-4 m.
  EXPECT_NEAR(lian_rupture_distance(0.5, 8e-12), 2.5e-4, 1e-18);
  // theta = 20 deg = 0.3490658504 rad: factor 1.174532925; V = 1e-12.
  EXPECT_NEAR(lian_rupture_distance(degrees_to_radians(20.0), 1e-12),
              1.174532925e-4, 1e-13);
}

TEST(WillettRupture, HandValues) {
  // R = 1 mm, V = 1e-11 (V* = 0.01): V*^(1/3) = 0.2154434690,
  // V*^(2/3) = 0.04641588834 -> s_c = 0.22008505784 mm at theta = 0.
  EXPECT_NEAR(willett_rupture_distance(0.0, 1e-11, 1e-3), 2.2008505784e-4, 1e-14);
  // V* = 0.001 at R = 2 mm (V = 8e-12): (0.1 + 0.1 * 0.01) * 2 mm = 0.202 mm,
  // times (1 + 0.25) at theta = 0.5 rad -> 0.2525 mm.
  EXPECT_NEAR(willett_rupture_distance(0.5, 8e-12, 2e-3), 2.525e-4, 1e-15);
}

TEST(RuptureDistance, DispatchUsesEffectiveRadiusForWillett) {
  const BridgeParams p{0.75e-3, 1.5e-3, 0.0, 0.05};  // R = 1 mm
  EXPECT_DOUBLE_EQ(rupture_distance(RuptureLaw::Willett, p, 1e-11),
                   willett_rupture_distance(0.0, 1e-11, 1e-3));
  EXPECT_DOUBLE_EQ(rupture_distance(RuptureLaw::Lian, p, 1e-11),
                   lian_rupture_distance(0.0, 1e-11));
  const BridgeParams q{1.5e-3, 0.75e-3, 0.0, 0.05};
  EXPECT_DOUBLE_EQ(rupture_distance(RuptureLaw::Willett, q, 1e-11),
                   rupture_distance(RuptureLaw::Willett, p, 1e-11));
}

TEST(RuptureDistance, GrowsWithVolumeAndAngle) {
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  BridgeParams wetter = p;
  wetter.theta = 0.4;
  for (RuptureLaw law : {RuptureLaw::Lian, RuptureLaw::Willett}) {
    EXPECT_LT(rupture_distance(law, p, 1e-12), rupture_distance(law, p, 1e-11));
    EXPECT_LT(rupture_distance(law, p, 1e-11), rupture_distance(law, wetter, 1e-11));
    EXPECT_EQ(rupture_distance(law, p, 0.0), 0.0);
  }
  // The two laws agree to leading order: Willett = Lian (1 + 0.1 V*^(1/3)).
  EXPECT_NEAR(rupture_distance(RuptureLaw::Willett, p, 1e-12) /
                  rupture_distance(RuptureLaw::Lian, p, 1e-12),
              1.01, 1e-12);
}

TEST(RuptureLawNames, Parse) {
  EXPECT_EQ(parse_rupture_law("lian"), RuptureLaw::Lian);
  EXPECT_EQ(parse_rupture_law("willett"), RuptureLaw::Willett);
  EXPECT_FALSE(parse_rupture_law("Lian").has_value());
  EXPECT_FALSE(parse_rupture_law("laplace").has_value());
  EXPECT_FALSE(parse_rupture_law("").has_value());
  EXPECT_FALSE(parse_rupture_law("lian ").has_value());
  for (RuptureLaw law : {RuptureLaw::Lian, RuptureLaw::Willett})
    EXPECT_EQ(parse_rupture_law(rupture_law_name(law)), law);
}

}  // namespace
}  // namespace capillary
