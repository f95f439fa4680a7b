// The independent oracle of M1's root find (src/capillary/migration.h): a
// bracket walked in doubling steps, then Illinois false position. The fix
// used it before the bracketed Newton iteration replaced it; the tests
// check the Newton solver against it.
#pragma once

#include <algorithm>
#include <functional>

#include "capillary/migration.h"

namespace capillary {

/// Walks from x0 in doubling steps (first 0.05) until f changes sign.
inline BracketResult bracket_suction(const std::function<double(double)>& f, double x0, double x_min,
                              double x_max, double total, SuctionBracket& b) {
  b.lo = b.hi = x0;
  b.f_lo = b.f_hi = f(x0);
  double step = 0.05;
  if (b.f_hi > 0.0) {  // too much liquid held: more suction
    while (b.f_hi > 0.0) {
      if (b.hi >= x_max) return BracketResult::NoBridge;
      b.lo = b.hi;
      b.f_lo = b.f_hi;
      b.hi = std::min(b.hi + step, x_max);
      b.f_hi = f(b.hi);
      step *= 2.0;
    }
    return BracketResult::Found;
  }
  while (b.f_lo <= 0.0) {  // too little: less suction
    if (b.lo <= x_min) return BracketResult::HoldsLess;
    b.hi = b.lo;
    b.f_hi = b.f_lo;
    b.lo = std::max(b.lo - step, x_min);
    b.f_lo = f(b.lo);
    step *= 2.0;
    if (b.f_lo <= -total)  // past the table's volume range: no bridge at all there
      return b.f_hi > -total ? BracketResult::HoldsLess : BracketResult::NoBridge;
  }
  return BracketResult::Found;
}

/// Illinois false position inside b down to a width of `tolerance`;
/// returns the end where f <= 0.
inline double illinois_root(const std::function<double(double)>& f, SuctionBracket b,
                     double tolerance) {
  int side = 0;
  for (int it = 0; it < 100 && b.hi - b.lo > tolerance; ++it) {
    double mid = (b.lo * b.f_hi - b.hi * b.f_lo) / (b.f_hi - b.f_lo);
    if (!(mid > b.lo && mid < b.hi)) mid = 0.5 * (b.lo + b.hi);
    const double f_mid = f(mid);
    if (f_mid > 0.0) {
      b.lo = mid;
      b.f_lo = f_mid;
      if (side == -1) b.f_hi *= 0.5;
      side = -1;
    } else {
      b.hi = mid;
      b.f_hi = f_mid;
      if (side == 1) b.f_lo *= 0.5;
      side = 1;
    }
  }
  return b.hi;
}

}  // namespace capillary
