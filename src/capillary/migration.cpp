// Liquid-migration rules of fix liquid/bridge: see migration.h.
#include "capillary/migration.h"

#include <algorithm>
#include <cmath>

namespace capillary {

double rupture_weight(double radius, double surface_tension, const double direction[3],
                      const double rupture_direction[3], double pressure) {
  const double dx = direction[0] - rupture_direction[0];
  const double dy = direction[1] - rupture_direction[1];
  const double dz = direction[2] - rupture_direction[2];
  const double L = std::max(radius * std::sqrt(dx * dx + dy * dy + dz * dz),
                            kMinWeightDistance * radius);
  const double film_pressure = surface_tension / radius;
  return std::max(film_pressure - pressure, 0.0) / L;
}

FormationDraw formation_draw(double formation_volume, double new_bridges, double film,
                             double bridge_sum) {
  const double demand = 0.5 * formation_volume * new_bridges;
  const double rest = std::max(demand - film, 0.0);
  const double draw = bridge_sum > 0.0 ? std::min(rest / bridge_sum, kMaxDrawFraction) : 0.0;
  return {(film + draw * bridge_sum) / new_bridges, draw};
}

double newton_root(const std::function<ValueAndSlope(double)>& f, SuctionBracket b,
                   double tolerance, int* evaluations) {
  // Start at the end nearer the root (in f), where the slope is needed.
  const double x = std::fabs(b.f_lo) < std::fabs(b.f_hi) ? b.lo : b.hi;
  const double r = newton_root_from(f, b, x, f(x), tolerance, evaluations);
  if (evaluations) ++*evaluations;
  return r;
}

namespace {

// Whether f at x ends the search at x: at most 0 (holding at most the
// total) and within the tolerance of the root by the slope there. f falls
// with x, is convex and jumps only downwards, so it lies above its tangent
// at x to the left of x: f > 0 from x - tolerance on down, the root is in
// (x - tolerance, x].
bool ends_the_search(const ValueAndSlope& v, double tolerance) {
  return v.f <= 0.0 && v.f >= tolerance * v.df;  // (df < 0: f >= -|df| tolerance)
}

// A Newton step from the side holding too much shorter than this is the
// last (as in the bridges' own solve, LaplaceTable::volume): f being smooth
// there, the root lies within about its square of where it lands; it is
// taken half a tolerance further, where ends_the_search usually holds.
constexpr double kLastNewtonStep = 1e-8;

}  // namespace

double newton_root_from(const std::function<ValueAndSlope(double)>& f, SuctionBracket b,
                        double x, ValueAndSlope v, double tolerance, int* evaluations) {
  int calls = 0;
  // The last two steps, as in Numerical Recipes' rtsafe: Newton is kept
  // while each step is at most half the one before the last.
  double dx = b.hi - b.lo, dx_old = dx;
  for (int it = 0; it < 200; ++it) {
    if (v.f > 0.0) {
      b.lo = x;
      b.f_lo = v.f;
    } else {
      b.hi = x;
      b.f_hi = v.f;
    }
    if (b.hi - b.lo <= tolerance) break;
    if (ends_the_search(v, tolerance)) {
      b.hi = x;
      break;
    }
    double step = (v.df < 0.0 && std::isfinite(v.df)) ? -v.f / v.df : HUGE_VAL;
    // A step within the tolerance: go just across the root, so that the
    // bracket closes from both sides (always taken: it ends the search);
    // the last one from the side holding too much: half a tolerance beyond.
    bool last = std::fabs(step) < 0.5 * tolerance;
    if (last) step = (step >= 0.0 ? 0.5 : -0.5) * tolerance;
    else if (step > 0.0 && step < kLastNewtonStep) {
      step += 0.5 * tolerance;
      last = true;
    }
    const double newton = x + step;
    dx_old = dx;
    // Bisection where Newton leaves the bracket or slows down (f jumps
    // where a bridge ceases to exist: there only bisection helps).
    if (!(newton > b.lo && newton < b.hi) ||
        (!last && std::fabs(2.0 * step) > std::fabs(dx_old))) {
      dx = 0.5 * (b.hi - b.lo);
      x = b.lo + dx;
    } else {
      dx = step;
      x = newton;
    }
    v = f(x);
    ++calls;
  }
  if (evaluations) *evaluations = calls;
  return b.hi;
}

BracketResult solve_suction_root(const std::function<ValueAndSlope(double)>& f, double x0,
                                 double x_min, double x_max, double total, double tolerance,
                                 double& root, int* evaluations) {
  int calls = 1;
  double x = x0;
  ValueAndSlope v = f(x);
  SuctionBracket b{x, v.f, x, v.f};
  double cap = 0.05;  // the longest step: 0.05, doubling
  const bool up = v.f > 0.0;  // too much liquid held: more suction
  for (;;) {
    if (ends_the_search(v, tolerance)) {
      root = x;
      if (evaluations) *evaluations = calls;
      return BracketResult::Found;
    }
    if (up ? v.f <= 0.0 : v.f > 0.0) break;  // the sign changed: bracketed
    if (up && x >= x_max) {
      if (evaluations) *evaluations = calls;
      return BracketResult::NoBridge;
    }
    if (!up && x <= x_min) {
      root = b.hi;
      if (evaluations) *evaluations = calls;
      return BracketResult::HoldsLess;
    }
    // A Newton step, at most the walk's; one within the tolerance goes just
    // across the root (from the side holding too much, f being convex in x,
    // Newton approaches the root without crossing it).
    double step = (v.df < 0.0 && std::isfinite(v.df)) ? -v.f / v.df : (up ? cap : -cap);
    if (std::fabs(step) > cap || (up ? step <= 0.0 : step >= 0.0)) step = up ? cap : -cap;
    if (std::fabs(step) < 0.5 * tolerance) step = (up ? 0.5 : -0.5) * tolerance;
    else if (up && step < kLastNewtonStep) step += 0.5 * tolerance;  // (newton_root_from)
    x = up ? std::min(x + step, x_max) : std::max(x + step, x_min);
    v = f(x);
    ++calls;
    cap *= 2.0;
    if (up) {
      b.lo = b.hi;
      b.f_lo = b.f_hi;
      b.hi = x;
      b.f_hi = v.f;
    } else {
      b.hi = b.lo;
      b.f_hi = b.f_lo;
      b.lo = x;
      b.f_lo = v.f;
      if (v.f <= -total) {  // past the table's volume range: no bridge at all there
        if (evaluations) *evaluations = calls;
        if (b.f_hi > -total) {
          root = b.hi;
          return BracketResult::HoldsLess;
        }
        return BracketResult::NoBridge;
      }
    }
  }
  int more = 0;
  root = newton_root_from(f, b, x, v, tolerance, &more);
  if (evaluations) *evaluations = calls + more;
  return BracketResult::Found;
}

}  // namespace capillary
