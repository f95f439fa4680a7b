// fix liquid/bridge's neighbour reach (src/liquid_neighbour_reach.h): the
// factor for max_bridge_volume, and `reach bridges`' working reach between
// the deck's floor and the limit of init.
#include <gtest/gtest.h>

#include "capillary/bridge.h"
#include "capillary/rupture.h"
#include "liquid_bridge_contact.h"
#include "liquid_neighbour_reach.h"

namespace {

struct Reach : ::testing::Test {
  liquid::LiquidBridgeContact contact;
  liquid::NeighbourReach reach;
  const double rmin = 0.45e-3, rmax = 0.5e-3, skin = 0.05e-3, theta = 0.2;
  const double vmax = 4e-11;
  void SetUp() override {
    const double angles[2] = {0.0, theta};
    contact.set_laws(capillary::ForceLaw::Willett, capillary::RuptureLaw::Lian);
    contact.configure(0.05, angles, 1);
    reach.set_contact(&contact);
  }
  double s_c(double volume) const {
    return capillary::rupture_distance(capillary::RuptureLaw::Lian,
                                       capillary::BridgeParams{rmin, rmin, theta, 0.05}, volume);
  }
};

// The factor keeps a bridge of max_bridge_volume between the smallest grains
// in reach with one skin to spare (and not much more).
TEST_F(Reach, CoversTheLargestBridgeBetweenTheSmallestGrainsWithASkin) {
  const double factor = reach.size_for(vmax, rmin, rmax, theta, skin);
  EXPECT_EQ(factor, 1.0 + reach.covered_gap_factor());
  EXPECT_GE((factor - 1.0) * 2.0 * rmin, s_c(vmax) + skin);
  EXPECT_LT((factor - 1.0) * 2.0 * rmin, 1.1 * s_c(vmax) + skin);
  EXPECT_EQ(reach.rmin(), rmin);
  EXPECT_EQ(reach.rmax(), rmax);
}

// `reach bridges`: bridges up to a volume, never below the deck's factor,
// never beyond the one the ghost cutoff was sized for; and the factor it
// set itself is not taken for the deck's.
TEST_F(Reach, WorkingReachStaysBetweenTheFloorAndTheLimit) {
  const double limit = reach.size_for(vmax, rmin, rmax, theta, skin);
  reach.note_floor(1.08);  // (above the reach of the tiniest bridge: one skin)
  reach.start_run(limit);
  const double small = reach.working_factor(1e-16, vmax);
  EXPECT_EQ(small, 1.08);  // the floor
  const double mid = reach.working_factor(vmax / 8, vmax);
  EXPECT_GT(mid, 1.08);
  EXPECT_LT(mid, limit);
  EXPECT_GE((mid - 1.0) * 2.0 * rmin, s_c(vmax / 8) + skin);
  EXPECT_EQ(reach.volume(), vmax / 8);
  reach.note_floor(mid);  // (LIGGGHTS' factor is now this fix's own)
  EXPECT_EQ(reach.working_factor(1e-16, vmax), 1.08);
  EXPECT_EQ(reach.working_factor(10 * vmax, vmax), limit);
  EXPECT_EQ(reach.volume(), vmax);
}

// A bridge that outgrew the reach widens it for twice its volume, never
// narrows it, and is counted; the stages' bounds follow the working volume.
TEST_F(Reach, WideningGrowsAndCountsAndTheStagesSeeTheWorkingVolume) {
  const double limit = reach.size_for(vmax, rmin, rmax, theta, skin);
  reach.start_run(limit);
  capillary::Reach fixed = reach.reach(limit, skin, vmax);
  EXPECT_EQ(fixed.sized_volume, vmax);
  EXPECT_EQ(fixed.limit, 0.0);  // max_bridge_volume's reach cannot grow
  const double f0 = reach.working_factor(vmax / 16, vmax);
  const double f1 = reach.widened_factor(vmax / 8, 0.0, vmax);
  EXPECT_GT(f1, f0);
  EXPECT_EQ(reach.volume(), vmax / 4);  // the margin of two
  EXPECT_EQ(reach.widened_factor(vmax / 64, 0.0, vmax), f1);  // never narrower
  EXPECT_EQ(reach.widenings(), 2);
  capillary::Reach working = reach.reach(f1, skin, vmax);
  EXPECT_EQ(working.sized_volume, vmax / 4);
  EXPECT_EQ(working.limit, limit - 1.0);
  EXPECT_EQ(working.factor, f1 - 1.0);
  reach.start_run(limit);
  EXPECT_EQ(reach.widenings(), 0);
  EXPECT_EQ(reach.volume(), 0.0);
}

// `reach auto` follows the bridges unless a style that reads LIGGGHTS'
// contact_distance_factor is defined: every fix wall/gran variant and the
// pair/gran/local computes; other styles (mesh/surface, wedge/periodic,
// liquid/bridge/local) do not count. `bridges` and `max_bridge_volume` say
// it themselves.
TEST(ReachMode, AutoFollowsTheBridgesUnlessTheFactorIsReadElsewhere) {
  using namespace liquid;
  for (const char* style : {"wall/gran", "wall/gran/hertz/history", "pair/gran/local",
                            "wall/gran/local"})
    EXPECT_TRUE(reads_contact_distance_factor(style)) << style;
  for (const char* style : {"mesh/surface", "wedge/periodic", "liquid/bridge/local", "gravity",
                            "wall", "pair/local"})
    EXPECT_FALSE(reads_contact_distance_factor(style)) << style;
  using ReachMode = LiquidBridgeSettings::ReachMode;
  EXPECT_TRUE(reach_follows_bridges(ReachMode::Auto, false));
  EXPECT_FALSE(reach_follows_bridges(ReachMode::Auto, true));
  EXPECT_TRUE(reach_follows_bridges(ReachMode::Bridges, true));
  EXPECT_FALSE(reach_follows_bridges(ReachMode::MaxBridgeVolume, false));
  LiquidBridgeSettings s;
  EXPECT_STREQ(s.reach_name(), "auto");
  s.reach_mode = ReachMode::MaxBridgeVolume;
  EXPECT_STREQ(s.reach_name(), "max_bridge_volume");
}

}  // namespace
