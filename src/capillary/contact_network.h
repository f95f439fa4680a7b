// The contact network the liquid-migration stages work on, and the two
// interfaces through which they reach the bridge physics and the other
// processors (doc/physics.md section 5). No LIGGGHTS: fix liquid/bridge fills
// the contact list from LIGGGHTS' neighbour list and implements the
// interfaces with its comm and MPI; the unit tests build networks of a few
// grains by hand (tests/capillary/test_migration_stages.cpp).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "capillary/laplace_table.h"

namespace capillary {

/// One bridged or touching pair of the step: i is an owned grain, j owned or
/// a ghost (indices into the per-grain arrays). d = x_i - x_j; the unit
/// vector n = d / r is computed where a stage needs it (normal()): ruptures
/// and their sharing, a few pairs per step, not the many touching ones.
struct Contact {
  int i, j;           // grain indices
  bool j_owned;
  double* volume;     // the bridge volume (0: no bridge), where it lives
  double d[3];        // x_i - x_j
  double r, gap;      // centre distance, surface gap (< 0: overlap)
  // The Laplace pressure, kept for the volume it was computed at.
  double pressure = 0.0, pressure_volume = -1.0;
  /// The share of this pair counted here: a pair with a ghost end is held
  /// by both owners, each counting half.
  double ends() const { return j_owned ? 1.0 : 0.5; }

  /// d = x_i - x_j, rsq = |d|^2, radsum = R_i + R_j.
  Contact(int i_, int j_, bool j_owned_, double* volume_, const double d_[3], double rsq,
          double radsum)
      : i(i_), j(j_), j_owned(j_owned_), volume(volume_), d{d_[0], d_[1], d_[2]},
        r(std::sqrt(rsq)), gap(r - radsum) {}

  /// The unit vector from j to i, n = d / r, and the one from i to j, -n.
  void normal(double n[3]) const {
    for (int k = 0; k < 3; ++k) n[k] = d[k] / r;
  }
  void toward_j(double t[3]) const {
    for (int k = 0; k < 3; ++k) t[k] = -(d[k] / r);
  }
};

/// The grains of the network: indices 0 .. n_owned-1 are owned here, the
/// rest up to n_all are ghosts (and images) of grains owned elsewhere.
struct Grains {
  int n_owned = 0, n_all = 0;
  const double* radius = nullptr;
  const int* mask = nullptr;  // with `groupbit`: the grains that hold liquid
  int groupbit = 1;
  double* film = nullptr;     // free liquid per grain [m^3]
  bool in_group(int g) const { return (mask[g] & groupbit) != 0; }
};

/// What the stages need of the single-bridge physics, per contact: the laws
/// of doc/physics.md sections 1 and 2 (liquid::LiquidBridgeContact in the fix).
class BridgeLaw {
 public:
  virtual ~BridgeLaw() = default;
  virtual double surface_tension() const = 0;
  /// s_c of a bridge of `volume` between grains c.i and c.j.
  virtual double rupture_distance(const Contact& c, double volume) const = 0;
  /// c.gap >= s_c: the bridge ruptures. A law may decide it without s_c
  /// (e.g. by a cubed comparison), but must give the same answer.
  virtual bool ruptured(const Contact& c, double volume) const {
    return c.gap >= rupture_distance(c, volume);
  }
  /// Laplace pressure [Pa] of a bridge of `volume` at the contact's gap.
  virtual double laplace_pressure(const Contact& c, double volume) const = 0;
  /// M1: the volume with Laplace pressure `pressure` at the contact's gap,
  /// dV/dP if asked (0 where there is no bridge); `scan` may keep the search
  /// between calls at the same gap.
  virtual double volume_at_pressure(const Contact& c, double pressure, double* dvolume_dpressure,
                                    LaplaceTable::VolumeScan* scan) const = 0;
};

/// How the stages reach the other processors (doc/physics.md section 5).
class Exchange {
 public:
  virtual ~Exchange() = default;
  /// Copies `stride` values per grain (rows of `per_grain`) from every owned
  /// grain to its ghosts and images; `vector_offsets` lists the 3-vectors
  /// in a row (offsets of their x components), turned into an image's frame.
  virtual void forward(double* per_grain, int stride, const std::vector<int>& vector_offsets) = 0;
  /// How many leading values of a row are in use (0: none).
  using RowLength = int (*)(const double* row, int stride);
  /// forward() for rows that are mostly unused (the events of a step): only
  /// the first length(row) values of an owned row reach its ghosts, whose
  /// values beyond them are set to zero (or, whole rows sent, are the
  /// owner's: zeros too where `length` is length_through_last_value; where
  /// it is a count's, the stages do not read past it). The default sends
  /// whole rows.
  virtual void forward_rows(double* per_grain, int stride, RowLength length,
                            const std::vector<int>& vector_offsets) {
    (void)length;
    forward(per_grain, stride, vector_offsets);
  }
  /// Sums `n` values over all processors, in place.
  virtual void sum(double* values, int n) = 0;
  /// The largest of each of `n` values over all processors, in place.
  virtual void max(double* values, int n) = 0;
};

/// A row's values up to its last one that is not +0.0 (bit for bit: -0.0
/// counts as a value): the rest are zeros, which forward_rows may leave out.
inline int length_through_last_value(const double* row, int stride) {
  int n = stride;
  while (n > 0 && row[n - 1] == 0.0 && !std::signbit(row[n - 1])) --n;
  return n;
}

/// The exchange of a network that lives on one processor only, without
/// ghosts (tests, tools).
class SerialExchange : public Exchange {
 public:
  void forward(double*, int, const std::vector<int>&) override {}
  void sum(double*, int) override {}
  void max(double*, int) override {}
};

/// A condition the stages cannot go on from (a bridge out of the pair loop's
/// reach, unstable film flow, liquid lost). `collective`: every processor
/// finds it (it rests on global sums); else only the one that threw.
class StageError : public std::runtime_error {
 public:
  StageError(const std::string& message, bool collective_)
      : std::runtime_error(message), collective(collective_) {}
  bool collective;
};

/// The pair loop's reach: a bridge must rupture at s_c + skin <= factor (R_i + R_j)
/// (capillary::bridge_in_reach, liquid_balance.h). The reach may follow the
/// bridges present (fix liquid/bridge `reach bridges`): `factor` is then the
/// working reach and `limit` the largest it can grow to (the one the ghost
/// cutoff was sized for); a bridge beyond the factor but within the limit
/// has outgrown the working reach, which the fix then widens.
struct Reach {
  double factor = HUGE_VAL;  // contact_distance_factor - 1
  double limit = 0.0;        // (<= factor: the reach cannot grow)
  double skin = 0.0;
  // The reach was sized for bridges up to `sized_volume` between grains of
  // radius >= `sized_radius` (at any contact angle in use): those are in
  // reach without computing their s_c (0: no such bound).
  double sized_volume = 0.0;
  double sized_radius = HUGE_VAL;
  bool sized_for(double volume, double Ri, double Rj) const {
    return volume <= sized_volume && Ri >= sized_radius && Rj >= sized_radius;
  }
};

/// Whether a bridge of `volume` rupturing at `rupture_distance` between
/// grains of radii Ri, Rj is inside the working reach: true if it is, false
/// if it has outgrown it but is inside the limit; throws a (local)
/// StageError if it is beyond both.
bool check_in_reach(const Reach& reach, double volume, double rupture_distance, double Ri,
                    double Rj);
/// check_in_reach for contact c's bridge of `volume`, computing its s_c only
/// where the reach was not sized for it (Reach::sized_for).
bool check_in_reach(const Reach& reach, const BridgeLaw& law, const Contact& c, double volume,
                    const double* radius);

/// The largest volume of the bridges that outgrew the working reach (one
/// stage, one processor; 0: none), for the fix to widen the reach.
struct ReachOutgrowth {
  double count = 0.0, largest_volume = 0.0;
  void add(double volume) {
    count += 1.0;
    if (volume > largest_volume) largest_volume = volume;
  }
};

/// A stage's sum over the processors with its outgrowth folded in: puts
/// outgrowth.count into sums[index], sums the n values, and returns the
/// largest outgrown volume over all processors (0 if none; the extra max
/// over the processors only where some bridge outgrew the reach).
double sum_with_outgrowth(Exchange& exchange, double* sums, int n, int index,
                          const ReachOutgrowth& outgrowth);

}  // namespace capillary
