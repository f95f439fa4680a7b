// The volume search of the first LaplaceTable::volume (before the Newton
// solve), on the public lookups: the reference of test_laplace_table.cpp and
// the "before" of bench/bench_capillary.cpp (bench/TABLE_LEVERS.md).
#pragma once

#include <cmath>

#include "capillary/bridge.h"
#include "capillary/laplace_table.h"

namespace capillary {

// ln V from the top of the validity range down to the smallest volume that
// exists at gap s, two samples per volume cell, the first sign change of
// P(V, s) - P bisected.
inline double scanned_volume(const LaplaceTable& table, const BridgeParams& p,
                             double pressure, double separation) {
  const double R = effective_radius(p.R1, p.R2);
  const double s = separation > 0.0 ? separation : 0.0;
  const double v_top = LaplaceTable::kMaxVolume * R * R * R;
  const double v_bottom = LaplaceTable::kMinVolume * R * R * R;
  if (s >= table.max_separation(p, v_top)) return 0.0;
  double lo = std::log(v_bottom), hi = std::log(v_top);
  if (table.max_separation(p, v_bottom) <= s) {
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (table.max_separation(p, std::exp(mid)) > s) hi = mid; else lo = mid;
    }
    lo = hi;
  }
  const double log_v_min = lo, log_v_max = std::log(v_top);
  auto excess = [&](double log_V) { return table.pressure(p, std::exp(log_V), s) - pressure; };
  constexpr int kScan = 82;
  double b = log_v_max, fb = excess(b);
  if (fb == 0.0) return std::exp(b);
  for (int n = 1; n <= kScan; ++n) {
    const double a = log_v_max - (log_v_max - log_v_min) * n / kScan;
    const double fa = excess(a);
    if ((fa < 0.0) != (fb < 0.0) || fa == 0.0) {
      double x0 = a, x1 = b, f0 = fa;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (x0 + x1);
        const double fm = excess(mid);
        if ((fm < 0.0) == (f0 < 0.0)) { x0 = mid; f0 = fm; } else { x1 = mid; }
      }
      return std::exp(0.5 * (x0 + x1));
    }
    b = a;
    fb = fa;
  }
  return 0.0;
}

}  // namespace capillary
