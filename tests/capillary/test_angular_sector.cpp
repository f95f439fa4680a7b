// The angular-periodic sector's geometry (src/capillary/angular_sector.h),
// checked against polar coordinates computed independently with atan2.
#include "capillary/angular_sector.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

using capillary::AngularSector;
using capillary::ZRotation;

namespace {

double polar_angle(const double p[3]) { return std::atan2(p[1], p[0]); }
double polar_radius(const double p[3]) { return std::hypot(p[0], p[1]); }
void at(double r, double phi, double z, double p[3]) {
  p[0] = r * std::cos(phi);
  p[1] = r * std::sin(phi);
  p[2] = z;
}

}  // namespace

TEST(ZRotation, TurnsVectorsAboutZAndKeepsLengthAndZ) {
  const ZRotation rot(0.3);
  double v[3] = {2.0, 0.5, -1.25};
  const double r0 = polar_radius(v), phi0 = polar_angle(v);
  rot.apply(v);
  EXPECT_NEAR(polar_radius(v), r0, 1e-15);
  EXPECT_NEAR(polar_angle(v), phi0 + 0.3, 1e-15);
  EXPECT_EQ(v[2], -1.25);
  rot.inverse().apply(v);
  EXPECT_NEAR(v[0], 2.0, 1e-15);
  EXPECT_NEAR(v[1], 0.5, 1e-15);
}

TEST(ZRotation, KeepsCrossProducts) {
  // omega x r rotates like omega and r: spins are rotated as vectors.
  const ZRotation rot(1.1);
  double a[3] = {0.3, -1.0, 0.7}, b[3] = {1.5, 0.2, -0.4};
  double axb[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  rot.apply(a);
  rot.apply(b);
  rot.apply(axb);
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], axb[k], 1e-14);
}

TEST(AngularSector, RejectsEmptyAndWiderThanPi) {
  EXPECT_THROW(AngularSector(0.2, 0.2), std::invalid_argument);
  EXPECT_THROW(AngularSector(0.2, 0.1), std::invalid_argument);
  EXPECT_THROW(AngularSector(0.0, 3.2), std::invalid_argument);
  EXPECT_NO_THROW(AngularSector(0.0, M_PI));
}

TEST(AngularSector, FaceDistancesAreRSinOfTheAngleToTheFace) {
  const AngularSector s(0.1, 0.1 + 0.0873);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(0.05, 0.2), phi(-0.5, 0.7), z(-1.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    double p[3];
    const double rr = r(rng), ph = phi(rng);
    at(rr, ph, z(rng), p);
    EXPECT_NEAR(s.distance_lower(p), rr * std::sin(ph - s.phi_lo()), 1e-15);
    EXPECT_NEAR(s.distance_upper(p), rr * std::sin(s.phi_hi() - ph), 1e-15);
    EXPECT_EQ(s.contains(p), ph >= s.phi_lo() && ph <= s.phi_hi());
  }
}

TEST(AngularSector, CrossingPointsComeBackThroughTheOtherFace) {
  const double alpha = 0.0873;
  const AngularSector s(0.0, alpha);
  double p[3];
  bool lost = true;
  at(0.15, alpha + 0.01, 0.3, p);  // beyond the upper face
  EXPECT_EQ(s.turns_into_sector(p, &lost), -1);
  EXPECT_FALSE(lost);
  s.rotation(-1).apply(p);
  EXPECT_NEAR(polar_angle(p), 0.01, 1e-14);
  EXPECT_NEAR(polar_radius(p), 0.15, 1e-15);
  EXPECT_EQ(p[2], 0.3);

  at(0.15, -0.02, 0.0, p);  // beyond the lower face
  EXPECT_EQ(s.turns_into_sector(p, &lost), +1);
  at(0.15, 0.05, 0.0, p);  // inside
  EXPECT_EQ(s.turns_into_sector(p, &lost), 0);
  EXPECT_FALSE(lost);
  at(0.15, 0.5, 0.0, p);  // farther than one sector: lost
  EXPECT_EQ(s.turns_into_sector(p, &lost), 0);
  EXPECT_TRUE(lost);
}

TEST(AngularSector, ImagesOfPointsNearTheFacesLieJustBeyondTheOtherFace) {
  const double alpha = 0.3, cut = 0.004;
  const AngularSector s(-0.1, -0.1 + alpha);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> r(0.1, 0.2), phi(s.phi_lo(), s.phi_hi());
  int near = 0;
  for (int n = 0; n < 2000; ++n) {
    double p[3];
    const double rr = r(rng), ph = phi(rng);
    at(rr, ph, 0.0, p);
    const auto turns = s.image_turns(p, cut);
    const bool near_lo = rr * std::sin(ph - s.phi_lo()) < cut;
    const bool near_hi = rr * std::sin(s.phi_hi() - ph) < cut;
    ASSERT_EQ(turns.size(), static_cast<size_t>(near_lo + near_hi));
    near += near_lo + near_hi;
    for (int t : turns) {
      double q[3] = {p[0], p[1], p[2]};
      s.rotation(t).apply(q);
      EXPECT_FALSE(s.contains(q));
      // the image sits as far beyond the other face as p sits inside its face
      if (t == +1) EXPECT_NEAR(-s.distance_upper(q), s.distance_lower(p), 1e-15);
      else EXPECT_NEAR(-s.distance_lower(q), s.distance_upper(p), 1e-15);
    }
  }
  EXPECT_GT(near, 20);  // the sample did reach the faces
}

TEST(AngularSector, FacesAreHalfPlanesNotWholePlanes) {
  // For alpha = pi both faces lie in one plane; a point near the lower face
  // gets only the image across the lower face, not a second one.
  const AngularSector s(0.0, M_PI);
  double p[3];
  at(0.1, 0.01, 0.0, p);
  const auto turns = s.image_turns(p, 0.005);
  ASSERT_EQ(turns.size(), 1u);
  EXPECT_EQ(turns[0], +1);
}

TEST(AngularSector, NarrownessIsTwoRSinHalfAngleAgainstTwoCutoffs) {
  const AngularSector s(0.0, 0.0873);
  const double cut = 0.004;
  const double r_min = cut / std::sin(0.5 * 0.0873);
  EXPECT_TRUE(s.too_narrow_at(0.99 * r_min, cut));
  EXPECT_FALSE(s.too_narrow_at(1.01 * r_min, cut));
}

TEST(HistoryVectorOffsets, FindsXyzTriplesByName) {
  using capillary::history_vector_offsets;
  EXPECT_EQ(history_vector_offsets({"shearx", "sheary", "shearz"}), (std::vector<int>{0}));
  EXPECT_EQ(history_vector_offsets({"liquid_volume", "shearx", "sheary", "shearz",
                                    "r_torquex_old", "r_torquey_old", "r_torquez_old"}),
            (std::vector<int>{1, 4}));
  // not a vector: wrong order, different stems, scalars
  EXPECT_TRUE(history_vector_offsets({"sheary", "shearx", "shearz"}).empty());
  EXPECT_TRUE(history_vector_offsets({"ax", "by", "cz"}).empty());
  EXPECT_TRUE(history_vector_offsets({"x", "y"}).empty());
  EXPECT_TRUE(history_vector_offsets({"xx", "xy", "xz"}) == (std::vector<int>{0}));
}
