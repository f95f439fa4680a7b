// Tabulated Young-Laplace bridge (laplace_table.h): the stated error bound
// against direct solves at random off-grid points, continuity across grid
// lines, monotonicity in V, conventions, volume inverse, sharing and threads.
#include "capillary/laplace_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <algorithm>
#include <vector>

#include "capillary/young_laplace.h"
#include "scanned_volume.h"

namespace capillary {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Two roots V of P(V) = P at one gap agree to round-off: in V itself
// (1e-14 relative) or in the pressure difference their difference stands for
// (dV over dV/dP, 1e-13 relative to P: ln V is ill-conditioned where dP/dV is
// small, P where it is large).
double root_difference(double v_a, double v_b, double dvolume_dpressure, double pressure) {
  const double dv = std::fabs(v_a - v_b);
  return std::min(dv / (1e-14 * std::fabs(v_b)), dv / (1e-13 * std::fabs(dvolume_dpressure * pressure)));
}

// Relative error with the floors of LaplaceTable::kRelativeErrorBound.
double pressure_error(const BridgeParams& p, double table, double exact) {
  const double R = effective_radius(p.R1, p.R2);
  return std::fabs(table - exact) / std::max(std::fabs(exact), p.gamma / R);
}
double force_error(const BridgeParams& p, double table, double exact) {
  const double R = effective_radius(p.R1, p.R2);
  return std::fabs(table - exact) / std::max(std::fabs(exact), 0.02 * M_PI * p.gamma * R);
}

// Random off-grid points (fixed seed): V/R^3 log-uniform over the validity
// range, gap uniform in [0, 0.98 s_max], radius ratio uniform in [1, r_max],
// either order.
void check_error_bound(double theta, double r_max, int samples, unsigned seed) {
  const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  double worst_P = 0.0, worst_F = 0.0, worst_s = 0.0;
  for (int n = 0; n < samples; ++n) {
    const double r = 1.0 + (r_max - 1.0) * uniform(rng);
    BridgeParams p{0.9e-3, 0.9e-3 * r, theta, 0.05};
    if (uniform(rng) < 0.5) std::swap(p.R1, p.R2);
    const double R = effective_radius(p.R1, p.R2);
    const double V = std::exp(l0 + (l1 - l0) * uniform(rng)) * R * R * R;
    const double smax = young_laplace_max_separation(p, V);
    ASSERT_GT(smax, 0.0);
    const double s = 0.98 * smax * uniform(rng);
    const YoungLaplaceBridge exact = solve_young_laplace(p, V, s);
    ASSERT_TRUE(exact.exists);
    worst_s = std::max(worst_s, std::fabs(table.max_separation(p, V) / smax - 1.0));
    worst_P = std::max(worst_P, pressure_error(p, table.pressure(p, V, s), exact.pressure));
    worst_F = std::max(worst_F, force_error(p, table.force(p, V, s), exact.force));
  }
  EXPECT_LT(worst_P, LaplaceTable::kRelativeErrorBound) << "theta " << theta;
  EXPECT_LT(worst_F, LaplaceTable::kRelativeErrorBound) << "theta " << theta;
  EXPECT_LT(worst_s, LaplaceTable::kRelativeErrorBound) << "theta " << theta;
  std::printf("[ table    ] theta %4.1f deg, r <= %.2f: worst rel. error P %.1e F %.1e s_max %.1e\n",
              theta / kDeg, r_max, worst_P, worst_F, worst_s);
}

TEST(LaplaceTableTest, ErrorBoundAgainstDirectSolvesPolydisperse) {
  check_error_bound(0.0, 1.3, 60, 12345u);
}

TEST(LaplaceTableTest, ErrorBoundAgainstDirectSolvesLargeRatio) {
  // R2/R1 around 2: the widest ratio-node spacing inside the stated range.
  check_error_bound(20.0 * kDeg, 2.0, 30, 99u);
}

TEST(LaplaceTableTest, ErrorBoundAgainstDirectSolvesLargeAngles) {
  // Near-equal spheres (a few ratio nodes) at larger contact angles, where
  // the rupture is the symmetry-breaking branch point.
  check_error_bound(40.0 * kDeg, 1.02, 30, 777u);
  check_error_bound(85.0 * kDeg, 1.02, 30, 4242u);
}

// Cell boundaries of the documented grid: ln(V/R^3) nodes.
std::vector<double> volume_grid_lines() {
  std::vector<double> lines;
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  for (int i = 0; i < 41; ++i) lines.push_back(l0 + (l1 - l0) * i / 40.0);
  return lines;
}

TEST(LaplaceTableTest, ContinuousAcrossGridLinesAndInGap) {
  const LaplaceTable& table = LaplaceTable::for_contact_angle(0.0);
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  const double R = 1e-3;
  for (double l : volume_grid_lines()) {
    const double V = std::exp(l) * R * R * R;
    for (double x : {0.0, 0.3, 0.9}) {
      const double s = x * table.max_separation(p, V);
      const double eps = 1e-9;
      const double Pm = table.pressure(p, V * (1 - eps), s), Pp = table.pressure(p, V * (1 + eps), s);
      const double Fm = table.force(p, V * (1 - eps), s), Fp = table.force(p, V * (1 + eps), s);
      EXPECT_NEAR(Pm, Pp, 1e-6 * std::fabs(Pm) + 1e-9);
      EXPECT_NEAR(Fm, Fp, 1e-6 * std::fabs(Fm) + 1e-15);
    }
  }
  // Dense scan in the gap at fixed volume: no jumps larger than the local
  // slope allows (C0 and bounded derivative), s from 0 to 0.99 s_max (closer
  // to rupture P ~ sqrt(s_max - s) has an unbounded slope).
  const double V = 3e-3 * R * R * R;
  const double smax = table.max_separation(p, V);
  double prev = table.pressure(p, V, 0.0);
  const int n = 20000;
  for (int k = 1; k < 99 * n / 100; ++k) {
    const double P = table.pressure(p, V, smax * k / n);
    EXPECT_LT(std::fabs(P - prev), 2e-3 * std::fabs(prev) + 0.05) << "k = " << k;
    prev = P;
  }
}

TEST(LaplaceTableTest, ContinuousAcrossRatioNodes) {
  // Radius ratios just below and above the ratio nodes c_k = (0.05 k)^3
  // (c = (R2 - R1) / (R2 + R1)), where the lookup switches from blending
  // nodes k - 1, k to blending k, k + 1, and equal spheres (one node only)
  // against a ratio next to 1 (two nodes): no jumps.
  const LaplaceTable& table = LaplaceTable::for_contact_angle(0.0);
  auto check = [&](double c_lo, double c_hi) {
    const double R1 = 1e-3;
    const BridgeParams lo{R1, R1 * (1 + c_lo) / (1 - c_lo), 0.0, 0.05};
    const BridgeParams hi{R1, R1 * (1 + c_hi) / (1 - c_hi), 0.0, 0.05};
    const double R = effective_radius(lo.R1, lo.R2);
    for (double v : {1e-4, 1e-2}) {
      const double V = v * R * R * R;
      for (double x : {0.0, 0.5}) {
        const double s = x * table.max_separation(lo, V);
        const double Pl = table.pressure(lo, V, s), Ph = table.pressure(hi, V, s);
        const double Fl = table.force(lo, V, s), Fh = table.force(hi, V, s);
        EXPECT_NEAR(Pl, Ph, 1e-8 * std::fabs(Pl)) << "c " << c_lo;
        EXPECT_NEAR(Fl, Fh, 1e-8 * std::fabs(Fl)) << "c " << c_lo;
      }
    }
  };
  check(0.0, 1e-12);
  for (int k = 1; k <= 8; ++k) {
    const double c = std::pow(0.05 * k, 3);
    check(c * (1 - 1e-10), c * (1 + 1e-10));
  }
}

TEST(LaplaceTableTest, ContactPressureMonotoneInVolume) {
  // At contact the suction falls with volume; the monotone Hermite
  // interpolation keeps that between the nodes (dense sampling).
  for (double theta : {0.0, 40.0 * kDeg}) {
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    const BridgeParams p{1e-3, 1.1e-3, theta, 0.05};
    const double R = effective_radius(p.R1, p.R2);
    double prev = -1e300;
    for (int k = 0; k <= 4000; ++k) {
      const double l = std::log(LaplaceTable::kMinVolume) +
                       (std::log(LaplaceTable::kMaxVolume) - std::log(LaplaceTable::kMinVolume)) * k / 4000;
      const double P = table.pressure(p, std::exp(l) * R * R * R, 0.0);
      EXPECT_GT(P, prev) << "k = " << k;
      prev = P;
    }
    // The rupture distance grows with volume too.
    double smax_prev = 0.0;
    for (int k = 0; k <= 400; ++k) {
      const double V = std::exp(std::log(1e-6) + 12.6 * k / 400) * R * R * R;
      const double smax = table.max_separation(p, V);
      EXPECT_GT(smax, smax_prev);
      smax_prev = smax;
    }
  }
}

TEST(LaplaceTableTest, Conventions) {
  const LaplaceTable& table = LaplaceTable::for_contact_angle(0.0);
  const BridgeParams p{1e-3, 1.15e-3, 0.0, 0.05}, q{1.15e-3, 1e-3, 0.0, 0.05};
  const double V = 1e-12;
  const double smax = table.max_separation(p, V);
  EXPECT_EQ(table.pressure(p, V, 1.0001 * smax), 0.0);  // no bridge
  EXPECT_EQ(table.force(p, V, 1.0001 * smax), 0.0);
  EXPECT_LT(table.pressure(p, V, 0.9999 * smax), 1e9);
  EXPECT_GT(table.force(p, V, 0.9999 * smax), 0.0);
  EXPECT_EQ(table.pressure(p, V, -1e-5), table.pressure(p, V, 0.0));  // overlap = contact
  EXPECT_EQ(table.force(p, V, -1e-5), table.force(p, V, 0.0));
  EXPECT_EQ(table.pressure(p, V, 1e-5), table.pressure(q, V, 1e-5));  // R1 <-> R2
  EXPECT_EQ(table.force(p, V, 1e-5), table.force(q, V, 1e-5));
  EXPECT_EQ(table.max_separation(p, V), table.max_separation(q, V));
  EXPECT_EQ(table.pressure(p, 0.0, 0.0), 0.0);
  // Outside the volume range: finite, and following the scaling laws.
  const double R = effective_radius(p.R1, p.R2);
  const double tiny = 1e-8 * R * R * R;
  EXPECT_NEAR(table.max_separation(p, tiny) / table.max_separation(p, 10 * tiny),
              std::cbrt(0.1), 1e-9);
  EXPECT_LT(table.pressure(p, tiny, 0.0), 0.0);
}

TEST(LaplaceTableTest, VolumeInvertsPressure) {
  const LaplaceTable& table = LaplaceTable::for_contact_angle(0.0);
  const BridgeParams p{1e-3, 1.2e-3, 0.0, 0.05};
  const double R = effective_radius(p.R1, p.R2);
  for (double v : {0.02, 0.1}) {  // pressure-stable side at this gap
    const double V = v * R * R * R, s = 0.1 * table.max_separation(p, V);
    const double P = table.pressure(p, V, s);
    EXPECT_NEAR(table.volume(p, P, s) / V, 1.0, 1e-6);
    EXPECT_NEAR(young_laplace_volume(p, P, s) / V, 1.0, 2 * LaplaceTable::kRelativeErrorBound);
  }
  EXPECT_EQ(table.volume(p, -1e9, 1e-5), 0.0);  // no bridge sustains this suction
}

// Random bridges (fixed seed) over the validity range, and target pressures
// from bridges at the same gap (so that most have a solution) or drawn at
// random (some have none): volume() finds what the scan finds, to round-off,
// and its dV/dP matches a central difference of the interpolant. (Of 24 000
// such draws at six angles, the scan missed 16 genuine roots and agreed on
// every other to 1e-13.)
TEST(LaplaceTableTest, VolumeAgreesWithScanAndDerivativeWithDifferences) {
  std::mt19937 rng(8u);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  double worst_V = 0.0, worst_d = 0.0;
  int found = 0, none = 0, missed_by_scan = 0;
  for (double theta : {0.0, 20.0 * kDeg, 60.0 * kDeg}) {
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    for (int n = 0; n < 150; ++n) {
      const double r = 1.0 + 0.3 * uniform(rng);
      const BridgeParams p{0.9e-3, 0.9e-3 * r, theta, 0.05};
      const double R = effective_radius(p.R1, p.R2);
      const double V0 = std::exp(l0 + (l1 - l0) * uniform(rng)) * R * R * R;
      const double s = 0.95 * uniform(rng) * table.max_separation(p, V0);
      const double P = n % 5 == 4 ? -p.gamma / R * std::exp(8.0 * uniform(rng))
                                  : table.pressure(p, V0, s) * (1.0 + 0.02 * (uniform(rng) - 0.5));
      double dVdP = -1.0;
      const double V = table.volume(p, P, s, &dVdP);
      const double ref = scanned_volume(table, p, P, s);
      if (V == 0.0) {
        EXPECT_EQ(ref, 0.0) << "theta " << theta << " n " << n;
        EXPECT_EQ(dVdP, 0.0);
        ++none;
        continue;
      }
      if (ref == 0.0) {
        // The scan's samples (half a volume cell apart) can miss two roots
        // close to the largest suction at this gap; volume() looks for the
        // turn of P inside a cell. A genuine root, then:
        EXPECT_NEAR(table.pressure(p, V, s) / P, 1.0, 1e-11) << "theta " << theta << " n " << n;
        ++missed_by_scan;
        continue;
      }
      ++found;
      worst_V = std::max(worst_V, std::fabs(V / ref - 1.0));
      EXPECT_NEAR(V / ref, 1.0, 1e-11) << "theta " << theta << " n " << n;
      EXPECT_NEAR(table.pressure(p, V, s) / P, 1.0, 1e-11);
      // Central difference of P(V) at fixed gap, away from the cell edges'
      // slope kinks: step 1e-6 in ln V.
      const double h = 1e-6 * V;
      const double dPdV = (table.pressure(p, V + h, s) - table.pressure(p, V - h, s)) / (2.0 * h);
      const double err = std::fabs(dVdP * dPdV - 1.0);
      worst_d = std::max(worst_d, err);
      EXPECT_LT(err, 1e-4) << "theta " << theta << " n " << n << " V/R^3 " << V / (R * R * R);
    }
  }
  EXPECT_GT(found, 300);
  EXPECT_GT(none, 10);
  std::printf("[ table    ] volume(): %d found (%d missed by the scan), %d none; worst rel. "
              "change vs scan %.1e, dV/dP vs difference %.1e\n",
              found, missed_by_scan, none, worst_V, worst_d);
}

// M1's passes at one gap: a VolumeScan kept from call to call gives the
// plain call's root of the same interpolant, for targets near the first
// (the kept cell, and the Newton step from the kept point, taken without an
// evaluation when it is as short as the Newton's last step) and far from it
// (across rows: a full scan). The Newton's last step leaves an error of
// order its square (1e-16 in ln V), so the roots agree to round-off in P
// (the difference in V over dV/dP, relative to P); dV/dP is the slope at the
// last evaluated point, which may lie one such step away.
// The kept cell is used where it can be, and so is the kept point.
TEST(LaplaceTableTest, VolumeScanGivesThePlainRootToRoundOff) {
  std::mt19937 rng(21u);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  int shortcuts = 0, calls = 0, points = 0, same_bits = 0, short_ways = 0;
  double worst_V = 0.0, worst_d = 0.0;
  // (0 and 30 deg: the rising branch and its kept point; 70 deg: the kept cell)
  for (double theta : {0.0, 30.0 * kDeg, 70.0 * kDeg}) {
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    for (int n = 0; n < 200; ++n) {
      const double r = 1.0 + 0.3 * uniform(rng);
      const BridgeParams p{0.9e-3, 0.9e-3 * r, theta, 0.05};
      const double R = effective_radius(p.R1, p.R2);
      const double V0 = std::exp(l0 + (l1 - l0) * (0.2 + 0.6 * uniform(rng))) * R * R * R;
      const double s = 0.9 * uniform(rng) * table.max_separation(p, V0);
      const double P0 = table.pressure(p, V0, s);
      LaplaceTable::VolumeScan scan;
      // a root find's sequence: close steps, then a far one, then close again
      for (double rel : {0.0, 1e-3, -2e-4, 1e-7, 1e-12, 0.5, -1e-6, 2.0, 1e-9, 3e-13}) {
        const double P = P0 * (1.0 + rel);
        const bool could_skip = scan.valid;
        points += scan.has_point;
        double d_plain = -1.0, d_scan = -2.0, d_through = -3.0;
        // the same scan without its kept radius: volume() cannot take the
        // short way (kept_root() gives 0) and goes through the cell, which
        // must give the same bits
        LaplaceTable::VolumeScan through = scan;
        through.R = 0.0;
        const double v_plain = table.volume(p, P, s, &d_plain);
        const double v_scan = table.volume(p, P, s, &d_scan, &scan);
        const double v_through = table.volume(p, P, s, &d_through, &through);
        EXPECT_EQ(v_scan, v_through) << "theta " << theta << " n " << n << " rel " << rel;
        EXPECT_EQ(d_scan, d_through) << "theta " << theta << " n " << n << " rel " << rel;
        short_ways += could_skip && scan.has_point;
        ++calls;
        if (v_plain == 0.0) {  // no bridge holds this suction at this gap
          EXPECT_EQ(v_scan, 0.0) << "theta " << theta << " n " << n << " rel " << rel;
          continue;
        }
        // the difference in V as the pressure difference it stands for,
        // relative to P: how far apart the two roots are in the equation's
        // own terms (ln V itself is ill-conditioned where dP/dV is small)
        const double eV = std::fabs((v_scan - v_plain) / (d_plain * P));
        const double ed = std::fabs(d_scan / d_plain - 1.0);
        // (above kSingleTurnAngle, near a turn of P(L), the kept cell's Newton
        // ends up to ~7e-13 of P from the plain one's: the bound is 1e-12 there)
        const double bound = theta > LaplaceTable::kSingleTurnAngle ? 10.0 : 1.0;
        EXPECT_LT(root_difference(v_scan, v_plain, d_plain, P), bound) << "theta " << theta << " n " << n << " rel " << rel;
        EXPECT_LT(ed, 1e-4) << "theta " << theta << " n " << n << " rel " << rel;
        worst_V = std::max(worst_V, eV);
        worst_d = std::max(worst_d, ed);
        same_bits += v_plain == v_scan;
        shortcuts += could_skip && scan.valid;
      }
    }
  }
  EXPECT_GT(shortcuts, calls / 3) << "the kept cell is rarely used: " << shortcuts << " of " << calls;
  EXPECT_GT(points, calls / 2) << "the kept point is rarely there: " << points << " of " << calls;
  EXPECT_GT(short_ways, calls / 4);
  std::printf("[ table    ] kept scans: %d calls, %d same bits; worst dV/(P dV/dP) %.1e, rel. dV/dP %.1e\n",
              calls, same_bits, worst_V, worst_d);
}

// What the hint of VolumeScan and the rising branch rest on: up to
// kSingleTurnAngle, P(L) at a fixed gap has at most one interior extremum
// over the table's volume range, and that one is a minimum (P falls, then
// rises: where P rises at a root it rises up to the top of the range, so
// that root is the largest). Sampled 1 000 times per case, 150 cases per
// angle, radius ratios 1-1.5; the contact angles above it show two extrema
// and maxima (so neither is used there).
TEST(LaplaceTableTest, PressureAtAFixedGapTurnsAtMostOnceAtAMinimum) {
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  int twice_above = 0, maxima_below = 0, minima_below = 0, maxima_above = 0;
  for (double deg : {0.0, 10.0, 30.0, 50.0, 70.0}) {
    const double theta = deg * kDeg;
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    for (int n = 0; n < 150; ++n) {
      const BridgeParams p{1e-3, 1e-3 * (1.0 + 0.5 * uniform(rng)), theta, 0.05};
      const double R = effective_radius(p.R1, p.R2);
      const double Vref = std::exp(l0 + (l1 - l0) * uniform(rng)) * R * R * R;
      const double s = uniform(rng) * table.max_separation(p, Vref);
      constexpr int N = 1000;
      int extrema = 0, last_sign = 0;
      double before = 0.0;
      for (int k = 0; k <= N; ++k) {
        const double P = table.pressure(p, std::exp(l0 + (l1 - l0) * k / N) * R * R * R, s);
        if (P != 0.0 && before != 0.0 && std::fabs(P - before) > 1e-13 * std::fabs(P)) {
          const int sign = P > before ? 1 : -1;
          extrema += last_sign != 0 && sign != last_sign;
          const bool below = theta <= LaplaceTable::kSingleTurnAngle;
          if (last_sign == 1 && sign == -1) ++(below ? maxima_below : maxima_above);
          if (last_sign == -1 && sign == 1) minima_below += below;
          last_sign = sign;
        }
        before = P;
      }
      if (theta <= LaplaceTable::kSingleTurnAngle)
        EXPECT_LE(extrema, 1) << deg << " deg, R2/R1 " << p.R2 / p.R1 << ", s/R " << s / R;
      else
        twice_above += extrema > 1;
    }
  }
  EXPECT_GT(twice_above, 0) << "the angle above kSingleTurnAngle turned at most once too";
  EXPECT_EQ(maxima_below, 0) << "a maximum of P(L) up to kSingleTurnAngle";
  EXPECT_GT(minima_below, 100) << "the sample holds too few turns to say so";
  EXPECT_GT(maxima_above, 0) << "the angle above kSingleTurnAngle showed no maximum";
}

// A bridge as M1 meets them: R2/R1 from 1 to 1 + spread, V/R^3 over the
// inner 90 % of the table's range (in ln), the gap up to gap_fraction of its
// rupture distance, and a target pressure within 1 % of its own there.
struct DrawnBridge {
  BridgeParams p;
  double V0, s, P;
};
DrawnBridge draw_bridge(std::mt19937& rng, const LaplaceTable& table, double theta, double spread,
                        double gap_fraction) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  const BridgeParams p{0.9e-3, 0.9e-3 * (1.0 + spread * uniform(rng)), theta, 0.05};
  const double R = effective_radius(p.R1, p.R2);
  const double V0 = std::exp(l0 + (l1 - l0) * (0.05 + 0.9 * uniform(rng))) * R * R * R;
  const double s = gap_fraction * uniform(rng) * table.max_separation(p, V0);
  const double P = table.pressure(p, V0, s) * (1.0 + 0.02 * (uniform(rng) - 0.5));
  return {p, V0, s, P};
}

// M1's first pass: a fresh VolumeScan with a hint (a volume near the root,
// at the root's cell or next to it, or far from it, or none) gives the
// plain call's root to round-off, at angles with and without the hint.
TEST(LaplaceTableTest, AHintedScanGivesThePlainRoot) {
  std::mt19937 rng(33u);
  int calls = 0, kept = 0, rising = 0, hinted = 0;
  for (double deg : {0.0, 10.0, 30.0, 70.0}) {
    const double theta = deg * kDeg;
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    for (int n = 0; n < 300; ++n) {
      const auto [p, V0, s, P] = draw_bridge(rng, table, theta, 0.5, 0.95);
      for (double hint : {V0, V0 * 1.001, V0 * 0.7, V0 * 1.4, V0 * 50.0, V0 * 0.01, 0.0}) {
        double d_plain = -1.0, d_hint = -2.0;
        const double v_plain = table.volume(p, P, s, &d_plain);
        LaplaceTable::VolumeScan scan;
        scan.hint_volume = hint;
        const double v_hint = table.volume(p, P, s, &d_hint, &scan);
        ++calls;
        kept += scan.valid;
        // up to kSingleTurnAngle a hint starts the rising branch: no rows
        // (a hint near the root, as M1's: the bridge's volume from its last
        // solve; up to kSingleTurnAngle the rising branch takes most of them:
        // not where P falls at the root, or nearly turns, as often at gaps
        // near rupture, which this sample holds many of)
        const bool near = theta <= LaplaceTable::kSingleTurnAngle && hint > 0.0 &&
                          std::fabs(std::log(v_plain / hint)) < 0.05;
        rising += near && scan.has_point && !scan.valid;
        hinted += near;
        if (v_plain == 0.0) {
          EXPECT_EQ(v_hint, 0.0) << deg << " deg n " << n << " hint " << hint / V0;
          continue;
        }
        EXPECT_LT(root_difference(v_hint, v_plain, d_plain, P), 1.0)
            << deg << " deg n " << n << " hint " << hint / V0 << ": " << v_hint / v_plain - 1.0;
        EXPECT_LT(std::fabs(d_hint / d_plain - 1.0), 1e-4) << deg << " deg n " << n;
        // what the scan keeps serves the next pass as the plain scan's would
        double d_next = 0.0, d_next_plain = 0.0;
        const double v_next = table.volume(p, P * (1.0 + 1e-6), s, &d_next, &scan);
        const double v_next_plain = table.volume(p, P * (1.0 + 1e-6), s, &d_next_plain);
        if (v_next_plain > 0.0) {
          EXPECT_LT(root_difference(v_next, v_next_plain, d_next_plain, P), 1.0)
              << deg << " deg n " << n << " hint " << hint / V0 << " (next pass)";
        }
      }
    }
  }
  EXPECT_GT(kept, calls / 10);  // (70 deg, and where the rising branch hands over)
  EXPECT_GT(rising, hinted * 3 / 4) << "the rising branch took " << rising << " of " << hinted;
}

// A hint on the falling side of P's minimum (near rupture, where P(L) at a
// fixed gap falls, then rises): the Newton from it finds the smaller root,
// where P falls, which is not the largest; the rising branch refuses it and
// the scan gives the largest, the plain call's root.
TEST(LaplaceTableTest, AHintOnTheFallingSideStillGivesTheLargestRoot) {
  const double l0 = std::log(LaplaceTable::kMinVolume), l1 = std::log(LaplaceTable::kMaxVolume);
  int cases = 0;
  for (double deg : {0.0, 30.0}) {
    const double theta = deg * kDeg;
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    for (double ratio : {1.0, 1.2}) {
      const BridgeParams p{1e-3, 1e-3 * ratio, theta, 0.05};
      const double R = effective_radius(p.R1, p.R2);
      for (double frac : {0.3, 0.5, 0.7, 0.9}) {
        const double s = frac * table.max_separation(p, 0.01 * R * R * R);
        // P(L) on a fine grid: its minimum inside the range, and the smallest L that exists
        constexpr int N = 4000;
        auto V_at = [&](int k) { return std::exp(l0 + (l1 - l0) * k / N) * R * R * R; };
        int k_first = -1, k_min = -1;
        double P_min = 0.0;
        for (int k = 0; k <= N; ++k) {
          const double P = table.pressure(p, V_at(k), s);
          if (P == 0.0) continue;
          if (k_first < 0) k_first = k;
          if (k_min < 0 || P < P_min) { k_min = k; P_min = P; }
        }
        if (k_first < 0 || k_min <= k_first + 10 || k_min >= N - 10) continue;  // no falling side
        const double P_first = table.pressure(p, V_at(k_first), s);
        const double P_top = table.pressure(p, V_at(N), s);
        const double target = P_min + 0.3 * (std::min(P_first, P_top) - P_min);
        // the falling root (between the first L and the minimum), by bisection
        double a = l0 + (l1 - l0) * k_first / N, b = l0 + (l1 - l0) * k_min / N;
        for (int it = 0; it < 200; ++it) {
          const double m = 0.5 * (a + b);
          (table.pressure(p, std::exp(m) * R * R * R, s) > target ? a : b) = m;
        }
        const double V_falling = std::exp(0.5 * (a + b)) * R * R * R;
        const double v_plain = table.volume(p, target, s);
        ASSERT_GT(v_plain, 0.0);
        ASSERT_GT(v_plain, 1.5 * V_falling) << "the plain root is the falling one";
        for (bool estimate : {false, true}) {
          LaplaceTable::VolumeScan scan;
          scan.hint_volume = V_falling;
          scan.estimate = estimate;
          double d = 0.0, d_plain = 0.0;
          const double v = table.volume(p, target, s, &d, &scan);
          table.volume(p, target, s, &d_plain);
          if (!estimate) {
            EXPECT_LT(root_difference(v, v_plain, d_plain, target), 1.0)
                << deg << " deg ratio " << ratio << " frac " << frac;
          } else {  // (an estimate: at least not the falling root)
            EXPECT_GT(v, 1.5 * V_falling) << deg << " deg ratio " << ratio << " frac " << frac;
          }
        }
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 4) << "too few gaps with a falling side";
}

// M1's estimated passes (VolumeScan::estimate): one evaluation and its
// Newton step, so within about the step's square of the root in ln V (times
// P''/P', up to ~10 near rupture), second order with a kept point; steps
// over kEstimateStep (0.05) go to the exact call. The exact call after it,
// with the scan it left, gives the plain call's root to round-off.
TEST(LaplaceTableTest, AnEstimateIsWithinItsStepSquaredAndLeavesAPointForTheExactCall) {
  std::mt19937 rng(45u);
  int estimates = 0, calls = 0, second = 0;
  std::vector<double> second_errors;  // the second estimates' errors over their step squared
  for (double deg : {0.0, 30.0}) {
    const double theta = deg * kDeg;
    const LaplaceTable& table = LaplaceTable::for_contact_angle(theta);
    for (int n = 0; n < 300; ++n) {
      const auto [p, V0, s, P] = draw_bridge(rng, table, theta, 0.3, 0.9);
      const double v_plain = table.volume(p, P, s);
      if (v_plain == 0.0) continue;
      ++calls;
      LaplaceTable::VolumeScan scan;
      scan.hint_volume = V0;
      scan.estimate = true;
      double d_est = 0.0;
      const double v_est = table.volume(p, P, s, &d_est, &scan);
      if (v_est > 0.0 && !scan.valid) {  // (an estimate, not the scan's exact root)
        ++estimates;
        const double h = std::log(v_plain / V0);
        EXPECT_LE(std::fabs(std::log(v_est / v_plain)), 20.0 * h * h + 1e-13)
            << deg << " deg n " << n << " step " << h;
        EXPECT_GT(d_est, 0.0);
        // the next estimate starts at the kept point: second order
        const double P2 = P * (1.0 + 1e-3);
        const double v2 = table.volume(p, P2, s);
        const double v_est2 = table.volume(p, P2, s, nullptr, &scan);
        if (v2 > 0.0 && v_est2 > 0.0) {
          ++second;
          const double h2 = std::log(v2 / V0);  // (from the kept point)
          EXPECT_LE(std::fabs(std::log(v_est2 / v2)), 20.0 * h2 * h2 + 1e-13) << deg << " deg n " << n;
          second_errors.push_back(std::fabs(std::log(v_est2 / v2)) / (h2 * h2 + 1e-30));
        }
      }
      scan.estimate = false;  // the exact call at the same target
      double d_exact = 0.0, d_plain = 0.0;
      const double v_exact = table.volume(p, P, s, &d_exact, &scan);
      table.volume(p, P, s, &d_plain);
      EXPECT_LT(root_difference(v_exact, v_plain, d_plain, P), 1.0) << deg << " deg n " << n;
    }
  }
  EXPECT_GT(estimates, calls / 3) << estimates << " estimates of " << calls;
  EXPECT_GT(second, estimates / 2);
  // Second order: 90 % of them within 2e-5 of the step squared (measured
  // 8e-7; the curvature's sign turned, 2.5e-4).
  std::sort(second_errors.begin(), second_errors.end());
  ASSERT_FALSE(second_errors.empty());
  EXPECT_LT(second_errors[second_errors.size() * 9 / 10], 2e-5);
}

TEST(LaplaceTableTest, VolumeDerivativeAtTheEnds) {
  const LaplaceTable& table = LaplaceTable::for_contact_angle(0.0);
  const BridgeParams p{1e-3, 1e-3, 0.0, 0.05};
  double d = 1.0;
  EXPECT_EQ(table.volume(p, -1e9, 1e-5, &d), 0.0);  // no bridge sustains this suction
  EXPECT_EQ(d, 0.0);
  EXPECT_EQ(table.volume(p, -100.0, 1.0, &d), 0.0);  // gap beyond every bridge
  EXPECT_EQ(d, 0.0);
  // At contact the suction falls with volume: dV/dP > 0.
  const double V = 1e-2 * 1e-9;
  const double P = table.pressure(p, V, 0.0);
  EXPECT_NEAR(table.volume(p, P, 0.0, &d) / V, 1.0, 1e-12);
  EXPECT_GT(d, 0.0);
}

TEST(LaplaceTableTest, SharedPerContactAngleAndThreadSafe) {
  const double theta = 12.5 * kDeg;
  const LaplaceTable* a = &LaplaceTable::for_contact_angle(theta);
  EXPECT_EQ(a, &LaplaceTable::for_contact_angle(theta));
  EXPECT_NE(a, &LaplaceTable::for_contact_angle(0.0));
  EXPECT_EQ(a->built_nodes(), 0);  // lazily built
  // Two threads trigger the build of the same nodes concurrently.
  const BridgeParams p{1e-3, 1.001e-3, theta, 0.05};
  double results[2] = {0.0, 0.0};
  std::thread t0([&] { results[0] = a->pressure(p, 1e-12, 1e-6); });
  std::thread t1([&] { results[1] = a->pressure(p, 1e-12, 1e-6); });
  t0.join();
  t1.join();
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(a->built_nodes(), 2);  // (its build time: bench/, BM_LaplaceTableNodeBuild)
}

// ---- On-disk node cache (doc/capillary_young_laplace.md, "Cache").

// A fresh directory under the system's temporary directory, removed at the end.
struct TemporaryDirectory {
  std::filesystem::path path;
  TemporaryDirectory() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() /
           ("liquid-table-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
  }
  ~TemporaryDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::vector<std::filesystem::path> files() const {
    std::vector<std::filesystem::path> out;
    if (std::filesystem::exists(path))
      for (const auto& e : std::filesystem::directory_iterator(path)) out.push_back(e.path());
    return out;
  }
};

// Every lookup of b equals a's bit for bit, at points across both ratio
// nodes' volume and gap range, and the M1 inverse too.
void expect_identical_lookups(const LaplaceTable& a, const LaplaceTable& b, const BridgeParams& p) {
  const double R = effective_radius(p.R1, p.R2);
  for (int i = 0; i <= 40; ++i) {
    const double V = std::exp(std::log(1e-7) + std::log(0.5 / 1e-7) * i / 40.0) * R * R * R;
    const double smax = a.max_separation(p, V);
    ASSERT_EQ(smax, b.max_separation(p, V)) << i;
    for (double x : {0.0, 0.2, 0.7, 0.97}) {
      const double s = x * smax;
      ASSERT_EQ(a.pressure(p, V, s), b.pressure(p, V, s)) << i << " " << x;
      ASSERT_EQ(a.force(p, V, s), b.force(p, V, s)) << i << " " << x;
      const double P = a.pressure(p, V, s);
      double da = 0.0, db = 0.0;
      ASSERT_EQ(a.volume(p, P, s, &da), b.volume(p, P, s, &db));
      ASSERT_EQ(da, db);
    }
  }
}

TEST(LaplaceTableCache, ReadBackNodesAreTheFreshBuildBitForBit) {
  TemporaryDirectory dir;
  const double theta = 17.0 * kDeg;
  const BridgeParams p{1e-3, 1.07e-3, theta, 0.05};  // between two ratio nodes
  LaplaceTable fresh(theta, "");
  EXPECT_EQ(fresh.pressure(p, 1e-11, 0.0) < 0.0, true);
  EXPECT_TRUE(dir.files().empty());  // no cache: nothing written
  LaplaceTable writer(theta, dir.path.string());
  writer.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(writer.built_nodes(), 2);
  EXPECT_EQ(writer.loaded_nodes(), 0);
  ASSERT_EQ(dir.files().size(), 2u);  // one file per node, no temporary left
  LaplaceTable reader(theta, dir.path.string());
  reader.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(reader.loaded_nodes(), 2);
  expect_identical_lookups(fresh, reader, p);
  // Another contact angle: other files, no false hits.
  LaplaceTable other(theta * (1.0 + 1e-15), dir.path.string());
  other.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(other.loaded_nodes(), 0);
  EXPECT_EQ(dir.files().size(), 4u);
}

TEST(LaplaceTableCache, DamagedFilesAreRebuiltAndReplaced) {
  TemporaryDirectory dir;
  const double theta = 23.0 * kDeg;
  const BridgeParams p{1e-3, 1e-3, theta, 0.05};  // one ratio node
  LaplaceTable writer(theta, dir.path.string());
  writer.pressure(p, 1e-11, 0.0);
  ASSERT_EQ(dir.files().size(), 1u);
  const auto file = dir.files()[0];
  const auto size = std::filesystem::file_size(file);
  {  // flip one byte of the node's data: the checksum no longer matches
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x5a');
  }
  LaplaceTable after_flip(theta, dir.path.string());
  after_flip.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(after_flip.loaded_nodes(), 0);
  expect_identical_lookups(writer, after_flip, p);
  std::filesystem::resize_file(file, size / 3);  // truncated (e.g. a full disk)
  LaplaceTable after_cut(theta, dir.path.string());
  after_cut.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(after_cut.loaded_nodes(), 0);
  EXPECT_EQ(std::filesystem::file_size(file), size);  // rewritten whole
  LaplaceTable reader(theta, dir.path.string());
  reader.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(reader.loaded_nodes(), 1);
  expect_identical_lookups(writer, reader, p);
}

TEST(LaplaceTableCache, ConcurrentWritersOfTheSameNode) {
  // Two tables (as two ranks or runs would) build and store the same node at
  // once: both get the same data, the file is whole, no temporary remains.
  TemporaryDirectory dir;
  const double theta = 29.0 * kDeg;
  const BridgeParams p{1e-3, 1e-3, theta, 0.05};
  LaplaceTable a(theta, dir.path.string()), b(theta, dir.path.string());
  std::thread ta([&] { a.pressure(p, 1e-11, 0.0); });
  std::thread tb([&] { b.pressure(p, 1e-11, 0.0); });
  ta.join();
  tb.join();
  ASSERT_EQ(dir.files().size(), 1u);
  LaplaceTable reader(theta, dir.path.string());
  reader.pressure(p, 1e-11, 0.0);
  EXPECT_EQ(reader.loaded_nodes(), 1);
  expect_identical_lookups(a, reader, p);
  expect_identical_lookups(b, reader, p);
}

TEST(LaplaceTableCache, DirectoryFromTheEnvironment) {
  const char* saved = std::getenv("LIQUID_TABLE_CACHE");
  const std::string saved_value = saved ? saved : "";
  for (const char* off : {"off", "0", ""}) {
    setenv("LIQUID_TABLE_CACHE", off, 1);
    EXPECT_EQ(LaplaceTable::default_cache_directory(), "") << off;
    EXPECT_EQ(LaplaceTable(0.1).cache_directory(), "");
  }
  setenv("LIQUID_TABLE_CACHE", "some/where", 1);
  EXPECT_EQ(LaplaceTable::default_cache_directory(), "some/where");
  unsetenv("LIQUID_TABLE_CACHE");
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg == '/') {
    EXPECT_EQ(LaplaceTable::default_cache_directory(),
              std::string(xdg) + "/liggghts-liquid/laplace-table");
  } else if (home && *home == '/') {
    EXPECT_EQ(LaplaceTable::default_cache_directory(),
              std::string(home) + "/.cache/liggghts-liquid/laplace-table");
  }
  if (saved) setenv("LIQUID_TABLE_CACHE", saved_value.c_str(), 1);
}

}  // namespace
}  // namespace capillary
