// Willett 2000 force fits and the force-law dispatch against doc/physics.md
// section 1's reference values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "capillary/capillary_force.h"
#include "capillary/willett.h"

namespace capillary {
namespace {

// Equal unit spheres with gamma = 1: F* = F / (2 pi R gamma) = F / (2 pi).
double full_fit_star(double vstar, double s_over_R, double theta = 0.0) {
  const BridgeParams p{1.0, 1.0, theta, 1.0};
  return willett_force(p, vstar, s_over_R) / (2.0 * M_PI);
}
double simple_star(double vstar, double s_over_R, double theta = 0.0) {
  const BridgeParams p{1.0, 1.0, theta, 1.0};
  return willett_simple_force(p, vstar, s_over_R) / (2.0 * M_PI);
}

const double kGaps[4] = {0.0, 0.01, 0.05, 0.1};  // s / R of the table

// doc/physics.md section 1 table, printed to 4 decimals: within half a unit.
TEST(WillettFullFit, ReferenceTableVstar001) {
  const double expected[4] = {0.8715, 0.8073, 0.4710, 0.2532};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(full_fit_star(0.01, kGaps[i]), expected[i], 0.5e-4) << "s/R=" << kGaps[i];
}

TEST(WillettFullFit, ReferenceTableVstar0001) {
  const double expected[4] = {0.9188, 0.6212, 0.1295, 0.0426};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(full_fit_star(0.001, kGaps[i]), expected[i], 0.5e-4) << "s/R=" << kGaps[i];
}

TEST(WillettFullFit, ReferenceTableTheta20Degrees) {
  const double expected[4] = {0.8031, 0.7505, 0.4438, 0.2436};
  const double theta = degrees_to_radians(20.0);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(full_fit_star(0.01, kGaps[i], theta), expected[i], 0.5e-4)
        << "s/R=" << kGaps[i];
}

TEST(WillettSimple, ReferenceTableVstar001) {
  const double expected[4] = {1.000, 0.8850, 0.4651, 0.2198};
  const double tol[4] = {0.5e-3, 0.5e-4, 0.5e-4, 0.5e-4};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(simple_star(0.01, kGaps[i]), expected[i], tol[i]) << "s/R=" << kGaps[i];
}

TEST(WillettSimple, ContactValueIsCosTheta) {
  const double theta = degrees_to_radians(30.0);
  EXPECT_DOUBLE_EQ(simple_star(0.01, 0.0, theta), std::cos(theta));
}

// Dimensional row: R = 0.85 mm, gamma = 0.05 N/m, theta = 0, V = 1e-10 m^3;
// |F| printed to 6 significant digits.
TEST(WillettFullFit, DimensionalReferenceRow) {
  const BridgeParams p{0.85e-3, 0.85e-3, 0.0, 0.05};
  const double V = 1e-10;
  const double gaps[4] = {8.5e-6, 4.25e-5, 8.5e-5, 1.7e-4};
  const double forces[4] = {2.00457e-4, 1.86285e-4, 1.65529e-4, 1.27618e-4};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(willett_force(p, V, gaps[i]), forces[i], 0.5e-9) << "s=" << gaps[i];
}

// Unequal spheres enter only through the Derjaguin radius: 0.75 and 1.5 mm
// give R = 1 mm exactly.
TEST(WillettFullFit, UsesDerjaguinEffectiveRadius) {
  const BridgeParams unequal{0.75e-3, 1.5e-3, 0.1, 0.07};
  const BridgeParams equal{1e-3, 1e-3, 0.1, 0.07};
  for (double s : {0.0, 1e-6, 1e-5, 5e-5}) {
    EXPECT_NEAR(willett_force(unequal, 2e-11, s), willett_force(equal, 2e-11, s),
                1e-14 * willett_force(equal, 2e-11, 0.0));
    EXPECT_NEAR(willett_simple_force(unequal, 2e-11, s),
                willett_simple_force(equal, 2e-11, s),
                1e-14 * willett_simple_force(equal, 2e-11, 0.0));
  }
}

TEST(WillettFullFit, SymmetricInR1AndR2) {
  for (double theta : {0.0, 0.3, 0.7}) {
    const BridgeParams a{0.8e-3, 0.9e-3, theta, 0.05};
    const BridgeParams b{0.9e-3, 0.8e-3, theta, 0.05};
    for (double s : {-1e-6, 0.0, 2e-6, 3e-5, 1e-4}) {
      EXPECT_DOUBLE_EQ(willett_force(a, 5e-11, s), willett_force(b, 5e-11, s));
      EXPECT_DOUBLE_EQ(willett_simple_force(a, 5e-11, s),
                       willett_simple_force(b, 5e-11, s));
    }
  }
}

// Positive and strictly decreasing with the gap over the physical range
// (up to Lian's rupture distance V^(1/3)), for several volumes and angles.
TEST(WillettFullFit, PositiveAndDecreasingWithGap) {
  for (double theta : {0.0, degrees_to_radians(20.0), degrees_to_radians(40.0)}) {
    for (double vstar : {1e-4, 1e-3, 1e-2, 0.1}) {
      const BridgeParams p{1e-3, 1.1e-3, theta, 0.05};
      const double R = effective_radius(p.R1, p.R2);
      const double V = vstar * R * R * R;
      const double sc = std::cbrt(V);
      double prev_full = willett_force(p, V, 0.0);
      double prev_simple = willett_simple_force(p, V, 0.0);
      EXPECT_GT(prev_full, 0.0);
      EXPECT_GT(prev_simple, 0.0);
      for (int k = 1; k <= 200; ++k) {
        const double s = sc * k / 200.0;
        const double full = willett_force(p, V, s);
        const double simple = willett_simple_force(p, V, s);
        EXPECT_GT(full, 0.0);
        EXPECT_GT(simple, 0.0);
        EXPECT_LT(full, prev_full) << "theta=" << theta << " V*=" << vstar << " s=" << s;
        EXPECT_LT(simple, prev_simple);
        prev_full = full;
        prev_simple = simple;
      }
    }
  }
}

TEST(WillettFullFit, ContinuousAtContactAndOverlapUsesContactValue) {
  const BridgeParams p{1e-3, 1e-3, 0.2, 0.05};
  const double V = 1e-11;
  const double contact = willett_force(p, V, 0.0);
  EXPECT_NEAR(willett_force(p, V, 1e-12), contact, 1e-6 * contact);
  EXPECT_DOUBLE_EQ(willett_force(p, V, -1e-5), contact);
  EXPECT_DOUBLE_EQ(willett_simple_force(p, V, -1e-5), willett_simple_force(p, V, 0.0));
  // F*(s=0) = exp(f1(L)).
  const WillettFit fit(0.2);
  EXPECT_DOUBLE_EQ(contact / (2.0 * M_PI * 1e-3 * 0.05),
                   fit.contact_dimensionless_force(std::log(V / 1e-9)));
}

// fuzz_single_bridge's case: V* ~ 1e-9 at 67 deg, far outside the fit,
// where f2 < 0 would make the force at a gap infinite: it is the contact
// value there, and finite at every gap.
TEST(WillettFullFit, FarOutsideTheFitTheForceStaysAtMostTheContactValue) {
  const BridgeParams p{0.0070421306368272834, 0.0084621447377127793, 1.1756634456910311,
                       0.39971038012935961};
  const double V = 4.5424394471191267e-16;
  const double contact = willett_force(p, V, 0.0);
  ASSERT_TRUE(std::isfinite(contact) && contact > 0.0);
  for (double s : {1e-12, 1.4774541629537042e-08, 1e-7, 1e-6, 1e-5}) {
    const double F = willett_force(p, V, s);
    EXPECT_TRUE(std::isfinite(F)) << s;
    EXPECT_GE(F, 0.0) << s;
    EXPECT_LE(F, contact) << s;
  }
  EXPECT_EQ(willett_force(p, V, 1.4774541629537042e-08), contact);
}

TEST(WillettFullFit, FitObjectMatchesFreeFunction) {
  const BridgeParams p{0.8e-3, 0.9e-3, 0.35, 0.05};
  const WillettFit fit(p.theta);
  const double R = effective_radius(p.R1, p.R2);
  for (double s : {0.0, 1e-6, 1e-5, 1e-4}) {
    const double f = willett_force(p, 4e-11, s);
    EXPECT_NEAR(fit.force(R, p.gamma, 4e-11, s), f, 1e-14 * f);  // 1/R rounding
  }
}

// The coefficient table can be built at compile time (one per material pair).
TEST(WillettFullFit, FitIsConstexpr) {
  constexpr WillettFit fit0(0.0);
  static_assert(fit0.f1[0] == -0.44507 && fit0.f2[0] == 1.9222 &&
                    fit0.f3[3] == 0.0008585 && fit0.f4[2] == 0.0018574,
                "theta = 0 gives the constant terms");
  constexpr WillettFit fit1(1.0);
  // a + b + c at theta = 1 rad.
  EXPECT_DOUBLE_EQ(fit1.f1[0], -0.44507 + 0.050832 - 1.1466);
  EXPECT_DOUBLE_EQ(fit1.f4[1], 0.03345 + 0.04543 - 0.09056);
}

TEST(WillettFullFit, NoVolumeNoForce) {
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  EXPECT_EQ(willett_force(p, 0.0, 1e-6), 0.0);
  EXPECT_EQ(willett_simple_force(p, 0.0, 1e-6), 0.0);
  EXPECT_EQ(willett_force(p, -1e-12, 0.0), 0.0);
}

// ---- force-law names and dispatch (capillary_force.h) ----

TEST(ForceLaw, ParsesNames) {
  EXPECT_EQ(parse_force_law("willett"), ForceLaw::Willett);
  EXPECT_EQ(parse_force_law("willett/simple"), ForceLaw::WillettSimple);
  EXPECT_EQ(parse_force_law("laplace"), ForceLaw::Laplace);
  EXPECT_EQ(parse_force_law("off"), ForceLaw::Off);
  EXPECT_FALSE(parse_force_law("lian").has_value());
  EXPECT_FALSE(parse_force_law("Willett").has_value());
  EXPECT_FALSE(parse_force_law("").has_value());
  EXPECT_FALSE(parse_force_law("willett/").has_value());
}

TEST(ForceLaw, NamesRoundTrip) {
  for (ForceLaw law : {ForceLaw::Willett, ForceLaw::WillettSimple, ForceLaw::Laplace,
                       ForceLaw::Off})
    EXPECT_EQ(parse_force_law(force_law_name(law)), law);
}

TEST(ForceLaw, DispatchAndRuptureCutoff) {
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  const double V = 1e-11, sc = 2e-4;
  EXPECT_EQ(capillary_force(ForceLaw::Willett, p, V, 1e-5, sc), willett_force(p, V, 1e-5));
  EXPECT_EQ(capillary_force(ForceLaw::WillettSimple, p, V, 1e-5, sc),
            willett_simple_force(p, V, 1e-5));
  EXPECT_EQ(capillary_force(ForceLaw::Off, p, V, 1e-5, sc), 0.0);
  // Zero at and beyond rupture, for every law.
  for (ForceLaw law : {ForceLaw::Willett, ForceLaw::WillettSimple, ForceLaw::Laplace,
                       ForceLaw::Off}) {
    EXPECT_EQ(capillary_force(law, p, V, sc, sc), 0.0) << force_law_name(law);
    EXPECT_EQ(capillary_force(law, p, V, 2 * sc, sc), 0.0) << force_law_name(law);
  }
  EXPECT_GT(capillary_force(ForceLaw::Willett, p, V, std::nextafter(sc, 0.0), sc), 0.0);
}

TEST(ForceLaw, LaplaceDispatchGivesAttraction) {
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  const double V = 1e-11;  // V* = 0.01
  const double f = capillary_force(ForceLaw::Laplace, p, V, 0.0, 1.0);
  EXPECT_TRUE(std::isfinite(f));
  EXPECT_GT(f, 0.0);
  // doc/physics.md section 2: at small V the Young-Laplace contact force
  // approaches the Willett fit (0.8715 at V* = 0.01); Willett's fit is a few
  // per cent accurate.
  EXPECT_NEAR(f, willett_force(p, V, 0.0), 0.05 * willett_force(p, V, 0.0));
}

}  // namespace
}  // namespace capillary
