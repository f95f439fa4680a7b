// Model M1 over a contact network: see suction_stage.h.
#include "capillary/suction_stage.h"

#include <algorithm>
#include <cmath>

#include "capillary/migration.h"

namespace capillary {

double SuctionStage::rupture_step(std::vector<Contact>& contacts, const Grains& grains,
                                  const Reach& reach) {
  const double* radius = grains.radius;
  double sums[2] = {0.0, 0.0};  // ruptures, outgrown bridges
  ReachOutgrowth outgrowth;
  for (Contact& c : contacts) {
    const double V = *c.volume;
    if (V <= 0.0) continue;
    if (!check_in_reach(reach, law_, c, V, radius)) outgrowth.add(V);
    if (!law_.ruptured(c, V)) continue;
    grains.film[c.i] += 0.5 * V;
    if (c.j_owned) grains.film[c.j] += 0.5 * V;
    sums[0] += c.ends();
    *c.volume = 0.0;
  }
  outgrown_volume_ = sum_with_outgrowth(exchange_, sums, 2, 1, outgrowth);
  return sums[0];
}


SuctionResult SuctionStage::solve_step(std::vector<Contact>& contacts, const Grains& grains,
                                       const Reach& reach, double total, double last_pressure) {
  SuctionResult result;
  outgrown_volume_ = 0.0;
  const double P = solve_pressure(contacts, grains, total, last_pressure);
  if (P == 0.0) return result;  // no bridge can hold liquid now: keep it as film
  result.pressure = P;
  const double* radius = grains.radius;
  // Every candidate contact takes V(P, s); the rest of the liquid waits as film.
  double sums[4] = {0.0, 0.0, 0.0, 0.0};  // held, formed, ruptured, outgrown
  ReachOutgrowth outgrowth;
  for (size_t k = 0; k < contacts.size(); ++k) {  // all candidates: bridged or touching
    Contact& c = contacts[k];
    const double before = *c.volume;
    const bool candidate = before > 0.0 || c.gap < 0.0;
    // (not at the last pass's x: the pass's scans, reset in its first pass,
    // hold for these gaps; with them the volumes cost almost nothing)
    const double V = !candidate ? 0.0
                     : trial_valid_ ? trial_volumes_[k]
                                    : suction_volume(c, P, nullptr, &trial_scans_[k]);
    *c.volume = V;
    // in reach until the next solve (with a skin's margin), or outgrown
    if (V > 0.0 && !check_in_reach(reach, law_, c, V, radius)) outgrowth.add(V);
    sums[0] += V * c.ends();
    if (V > 0.0 && before <= 0.0) sums[1] += c.ends();
    if (V <= 0.0 && before > 0.0) sums[2] += c.ends();
  }
  outgrown_volume_ = sum_with_outgrowth(exchange_, sums, 4, 3, outgrowth);
  result.formations = sums[1];
  result.ruptures = sums[2];
  // sum_i V(P, s_i) jumps where a bridge starts to exist (its smallest
  // stable volume at that gap), so P is taken on the side where the bridges
  // hold at most the total; the rest waits as film, evenly on the grains.
  double ngrains = 0.0;
  for (int g = 0; g < grains.n_owned; ++g)
    if (grains.in_group(g)) ngrains += 1.0;
  exchange_.sum(&ngrains, 1);
  const double rest_per_grain = std::max(total - sums[0], 0.0) / ngrains;
  for (int g = 0; g < grains.n_owned; ++g) grains.film[g] = grains.in_group(g) ? rest_per_grain : 0.0;
  return result;
}

namespace {

// Newton steps from x0 over estimated passes of `excess` (SuctionStage::
// solve_pressure): at x0 and at its Newton step; the second one's Newton
// step is the start of the root find. A step that is not finite, or longer
// than the walk's first (0.05), or leaves [x_min, x_max], ends it there; a
// first step too short to matter needs no second pass.
template <class Excess>
double estimated_start(Excess& excess, double x0, double x_min, double x_max) {
  double x = x0;
  for (int pass = 0; pass < 2; ++pass) {
    const ValueAndSlope v = excess(x);
    const double step = -v.f / v.df;
    if (!(v.df < 0.0) || !std::isfinite(step) || std::fabs(step) > 0.05) return x;
    const double next = std::min(std::max(x + step, x_min), x_max);
    if (std::fabs(next - x) < 1e-9) return next;
    x = next;
  }
  return x;
}

}  // namespace

// A bracketed, safeguarded Newton iteration (solve_suction_root) from the
// last pressure, with the slope sum_i dV_i/dP * dP/dx, one sum over the
// processors per iteration over the step's contacts.
double SuctionStage::solve_pressure(const std::vector<Contact>& contacts, const Grains& grains,
                                    double total, double last_pressure) {
  double rsum[2] = {0.0, 0.0};  // radii and number of the group's grains
  for (int g = 0; g < grains.n_owned; ++g)
    if (grains.in_group(g)) { rsum[0] += grains.radius[g]; rsum[1] += 1.0; }
  exchange_.sum(rsum, 2);
  if (rsum[1] == 0.0) return 0.0;
  const double scale = law_.surface_tension() / (rsum[0] / rsum[1]);
  trial_volumes_.resize(contacts.size());
  // the gaps hold still during the solve: each bridge's volume scan is kept
  // from pass to pass (LaplaceTable::VolumeScan: the same volumes, to
  // round-off), started afresh in the first pass
  trial_scans_.resize(contacts.size());
  bool first_pass = true, estimate = false;
  auto excess = [&](double x) {  // liquid held at x minus the total, and d/dx
    const double P = -scale * std::exp(x);
    double sums[2] = {0.0, 0.0};
    for (size_t k = 0; k < contacts.size(); ++k) {
      const Contact& c = contacts[k];
      double V = 0.0, dVdP = 0.0;
      LaplaceTable::VolumeScan& scan = trial_scans_[k];
      if (first_pass) {  // a fresh scan, with the bridge's volume as its hint
        scan.valid = scan.has_point = false;
        scan.slice.n0 = nullptr;  // (a new gap)
        scan.hint_volume = *c.volume;
      }
      scan.estimate = estimate;
      if (*c.volume > 0.0 || c.gap < 0.0) {  // (the list's rule, to round-off)
        V = suction_volume(c, P, &dVdP, &trial_scans_[k]);
        sums[0] += c.ends() * V;
        sums[1] += c.ends() * dVdP;
      }
      trial_volumes_[k] = V;
    }
    first_pass = false;
    exchange_.sum(sums, 2);
    ++evaluations_;
    trial_x_ = estimate ? NAN : x;  // (an estimate's volumes are never set)
    return ValueAndSlope{sums[0] - total, sums[1] * P};  // dP/dx = P
  };
  const double x_min = std::log(1e-3), x_max = std::log(1e6);
  double x0 = last_pressure < 0.0 ? std::log(-last_pressure / scale) : std::log(10.0);
  x0 = std::min(std::max(x0, x_min), x_max);
  trial_valid_ = false;
  // Two estimated passes steer the start (doc/capillary_young_laplace.md,
  // "M1's passes"): at the last root, and at its Newton step. Their sums
  // are only as exact as the square of each bridge's Newton step; the root
  // find itself starts afresh at the second one's Newton step, with exact
  // passes only.
  if (last_pressure < 0.0) {
    estimate = true;
    x0 = estimated_start(excess, x0, x_min, x_max);
    estimate = false;
  }
  double x = x0;
  switch (solve_suction_root(excess, x0, x_min, x_max, total, kTolerance, x)) {
    case BracketResult::Found:
    case BracketResult::HoldsLess:  // the rest waits as film
      // the last pass ran at the root: its volumes are the ones to set (every
      // processor evaluates the same x sequence, so all agree on this)
      trial_valid_ = trial_x_ == x;
      return -scale * std::exp(x);
    case BracketResult::NoBridge: break;
  }
  return 0.0;
}

double SuctionStage::memory_usage() const {
  return static_cast<double>(trial_volumes_.capacity() * sizeof(double) +
                             trial_scans_.capacity() * sizeof(LaplaceTable::VolumeScan));
}

}  // namespace capillary
