// Capillary force of one pendular bridge from Willett et al. 2000 (Langmuir 16,
// 9396): the full closed-form fit and Willett's simple approximation.
// Formulas and conventions: doc/physics.md section 1. Pure physics, no LIGGGHTS.
//
// None of these functions checks rupture: they evaluate the fit at any gap.
// The caller compares the gap with rupture_distance() (rupture.h) and drops
// the force at s >= s_c; capillary_force() (capillary_force.h) does both.
#pragma once

#include "capillary/bridge.h"

namespace capillary {

/// The Willett full fit for one contact angle: the coefficients f1..f4 of
/// doc/physics.md section 1 as polynomials in L = ln V*, with the theta-quadratics
/// a + b theta + c theta^2 already evaluated. Build it once per contact angle
/// when the angle is fixed (e.g. per material pair) and call force() per
/// contact; willett_force() builds one on the fly. Pure value type.
struct WillettFit {
  /// Coefficient table of doc/physics.md section 1 ("Willett et al. 2000, full
  /// closed-form fit"), theta in rad; one entry per power of L. constexpr, so
  /// a fit for a constant angle costs nothing at run time.
  explicit constexpr WillettFit(double t)
      : f1{quadratic(-0.44507, 0.050832, -1.1466, t),
           quadratic(-0.1119, -0.000411, -0.1490, t),
           quadratic(-0.012101, -0.0036456, -0.01255, t),
           quadratic(-0.0005, -0.0003505, -0.00029076, t)},
        f2{quadratic(1.9222, -0.57473, -1.2918, t),
           quadratic(-0.0668, -0.1201, -0.22574, t),
           quadratic(-0.0013375, -0.0068988, -0.01137, t)},
        f3{quadratic(1.268, -0.01396, -0.23566, t),
           quadratic(0.198, 0.092, -0.06418, t),
           quadratic(0.02232, 0.02238, -0.009853, t),
           quadratic(0.0008585, 0.001318, -0.00053, t)},
        f4{quadratic(-0.010703, 0.073776, -0.34742, t),
           quadratic(0.03345, 0.04543, -0.09056, t),
           quadratic(0.0018574, 0.004456, -0.006257, t)} {}

  /// Dimensionless force F* = F / (2 pi R gamma) from L = ln(V/R^3) and
  /// ln S+ with S+ = (s/2) sqrt(R/V) (doc/physics.md section 1, full fit).
  double dimensionless_force(double log_volume_star, double log_half_gap_star) const;

  /// F* at contact (s <= 0): exp(f1(L)).
  double contact_dimensionless_force(double log_volume_star) const;

  /// Attractive magnitude [N] for effective radius R, surface tension gamma,
  /// volume V and gap s (s <= 0: the s = 0 value). Returns 0 for V <= 0.
  /// No rupture check.
  double force(double R, double gamma, double volume, double separation) const;

  double f1[4];  ///< f1 = f1[0] + f1[1] L + f1[2] L^2 + f1[3] L^3
  double f2[3];  ///< f2 = f2[0] + f2[1] L + f2[2] L^2
  double f3[4];  ///< f3 = f3[0] + f3[1] L + f3[2] L^2 + f3[3] L^3
  double f4[3];  ///< f4 = f4[0] + f4[1] L + f4[2] L^2

 private:
  /// a + b t + c t^2, the theta-dependence of every fit coefficient.
  static constexpr double quadratic(double a, double b, double c, double t) {
    return a + t * (b + t * c);
  }
};

/// Willett 2000 full closed-form fit (doc/physics.md section 1):
///   F = 2 pi R gamma F*,  ln F* = f1 - f2 exp(f3 ln S+ + f4 (ln S+)^2),
///   V* = V/R^3, S+ = (s/2) sqrt(R/V) (HALF the gap), R = effective_radius().
/// At s <= 0 (touching or overlapping) F* = exp(f1). Returns the attractive
/// magnitude in N (>= 0); 0 for V <= 0. Does NOT check rupture.
/// The fit was made for small bridges (V* well below 1) and moderate contact
/// angles; beyond that it is an extrapolation (at theta = 0 the (ln S+)^2
/// coefficient f4 turns positive for V* > ~1.4, and the small-gap limit is
/// then no longer exp(f1)).
double willett_force(const BridgeParams& p, double volume, double separation);

/// willett_force() with the fit for p.theta built beforehand (fit must be
/// WillettFit(p.theta)): the same result bit for bit, without rebuilding
/// the fit's coefficients per call.
double willett_force(const WillettFit& fit, const BridgeParams& p, double volume,
                     double separation);

/// Willett's simple approximation (doc/physics.md section 1):
///   F = 2 pi R gamma cos(theta) / (1 + 1.05 s^ + 2.5 s^^2),  s^ = s sqrt(R/V).
/// At s <= 0 the s = 0 value 2 pi R gamma cos(theta). Attractive magnitude in
/// N (>= 0); 0 for V <= 0. Does NOT check rupture.
double willett_simple_force(const BridgeParams& p, double volume, double separation);

}  // namespace capillary
