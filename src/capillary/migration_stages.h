// Model M2 (migration) over a contact network: one step's rupture,
// redistribution, formation and film flow (doc/physics.md section 3), in the
// parallel pattern of doc/physics.md section 5. Per-grain sums are taken at
// the grain ends a processor owns, forwarded to ghosts through an Exchange,
// and then every copy of a bridge applies the same update, so that the
// result does not depend on how the grains are distributed. The rules for
// one bridge or one grain end are in migration.h; this file walks them over
// the network. fix liquid/bridge calls MigrationStages::step() once per
// timestep; tests/capillary/test_migration_stages.cpp checks each stage on
// networks of two to six grains.
#pragma once

#include <vector>

#include "capillary/contact_network.h"

namespace capillary {

/// The rupture events of one grain end in a step, a view of its row of the
/// per-grain buffer: a count, then per event the unit vector towards the
/// ruptured bridge and the half volume it left.
class GrainEvents {
 public:
  static const int kMax = 4;                // ruptures per grain per step kept apart
  static const int kStride = 4 * kMax + 1;  // doubles per grain
  static int direction_offset(int k) { return 1 + 4 * k; }

  explicit GrainEvents(double* row) : row_(row) {}
  int count() const { return static_cast<int>(row_[0]); }
  bool any() const { return row_[0] > 0.0; }
  const double* direction(int k) const { return row_ + direction_offset(k); }
  double half_volume(int k) const { return row_[direction_offset(k) + 3]; }
  void clear() { row_[0] = 0.0; }
  /// The values of `row` in use: the count and its events (Exchange::RowLength).
  static int used_length(const double* row, int) {
    return row[0] > 0.0 ? 1 + 4 * static_cast<int>(row[0]) : 0;
  }
  /// A further event; beyond kMax (rare) merged into the last one, which
  /// still conserves the liquid.
  void record(const double direction[3], double half_volume) {
    const int k = count();
    if (k == kMax) {
      row_[direction_offset(k - 1) + 3] += half_volume;
      return;
    }
    for (int d = 0; d < 3; ++d) row_[direction_offset(k) + d] = direction[d];
    row_[direction_offset(k) + 3] = half_volume;
    row_[0] = k + 1;
  }

 private:
  double* row_;
};

/// The settings of one M2 step.
struct MigrationParams {
  double formation_volume = 0.0;  ///< volume of a new bridge [m^3]
  double film_flow_rate = 0.0;    ///< mu dt [m^3/Pa]; 0: no film flow
  Reach reach;                    ///< where bridges must rupture
};

/// What one step did: ruptures and the outgrown volume summed over all
/// processors (each bridge once); formations this processor's share (the
/// caller sums them when it reports them, so that a step needs one sum over
/// the processors, not two).
struct MigrationCounts {
  double ruptures = 0.0, formations = 0.0;
  /// The largest bridge that outgrew the working reach (Reach::limit), 0 if none.
  double outgrown_volume = 0.0;
};

/// One M2 step's per-grain scratch and stages. Keep one instance: its
/// buffers are reused from step to step.
class MigrationStages {
 public:
  MigrationStages(const BridgeLaw& law, Exchange& exchange) : law_(law), exchange_(exchange) {}

  /// The whole step on `contacts` (bridged or touching pairs of grains in
  /// the group): ruptures, then (if any) redistribution, formation at new
  /// contacts, film flow. Throws StageError where a bridge leaves the reach
  /// (its limit) or film flow is unstable.
  MigrationCounts step(std::vector<Contact>& contacts, const Grains& grains,
                       const MigrationParams& params);

  // The stages, in the order step() calls them (public for the tests).

  /// Sizes and clears the per-grain scratch for `grains`.
  void begin(const Grains& grains);
  /// Bridges stretched to s >= s_c rupture: V/2 becomes an event of each
  /// owned end (direction towards the partner); touching pairs without a
  /// bridge are counted as new contacts per owned end; survivors are summed
  /// per owned end. counts[0] += ruptures, counts[1] += new contacts (this
  /// processor's shares). Separated bridges beyond the working reach are
  /// kept in outgrowth() (this processor's).
  void find_ruptures_and_contacts(std::vector<Contact>& contacts, const Grains& grains,
                                  const Reach& reach, double counts[2]);
  /// Each event's half goes to the grain's surviving bridges with weights
  /// rupture_weight(); where there is none it becomes the grain's film.
  void redistribute_ruptured_liquid(std::vector<Contact>& contacts, const Grains& grains);
  /// The liquid in the bridges of each owned grain with a new contact (the
  /// ones formation draws from), after a redistribution; 0 at the others.
  void sum_bridges_per_grain(const std::vector<Contact>& contacts, const Grains& grains);
  /// New contacts take the films of their ends, then formation_draw() from
  /// the ends' bridges. Returns this processor's share of the bridges
  /// formed (each counted once over all processors).
  double formation_stage(std::vector<Contact>& contacts, const Grains& grains,
                         double formation_volume);
  /// dV = mu dt sum_k (P_k - P) over the bridges k sharing a grain.
  void film_flow_stage(std::vector<Contact>& contacts, const Grains& grains, double rate);

  /// The Laplace pressure of a contact's bridge, computed once per volume.
  double bridge_pressure(Contact& c) const;
  /// Owned grain g's row of events (after find_ruptures_and_contacts).
  GrainEvents events(int g) { return GrainEvents(&events_[g * GrainEvents::kStride]); }
  /// Grain g (owned, or after the events' forward a ghost) has an event this
  /// step: the row's count, kept per grain in a byte so that the walks over
  /// the contacts test it without reading the rows (issue 25).
  bool has_events(int g) const { return (grain_flags_[static_cast<size_t>(g)] & kEvents) != 0; }
  /// Explicit film flow is stable while rate (n_i + n_j) |dP/dV| < 1 for
  /// every bridge (n: bridges per grain, dP/dV by central differences):
  /// the largest such number over all processors.
  double film_flow_stability(const std::vector<Contact>& contacts, const Grains& grains,
                             double rate);

  /// The bridges of this step that outgrew the working reach, on this
  /// processor (after find_ruptures_and_contacts).
  const ReachOutgrowth& outgrowth() const { return outgrowth_; }

  /// Bytes held by the scratch.
  double memory_usage() const;

 private:
  // An event of owned grain g (its row, its flag, the list begin() clears).
  void record_event(int g, const double direction[3], double half_volume);
  void mark_forwarded_events(const Grains& grains);

  const BridgeLaw& law_;
  Exchange& exchange_;
  ReachOutgrowth outgrowth_;
  std::vector<double> events_;         // per grain: a GrainEvents row
  // Per grain, what this step has at it, one bit each: the walks over the
  // contacts test these bytes (a few tens of kB) instead of the rows.
  enum : unsigned char { kEvents = 1, kNewContacts = 2, kFormation = 4 };
  std::vector<unsigned char> grain_flags_;
  bool flagged(int g, unsigned char bit) const {
    return (grain_flags_[static_cast<size_t>(g)] & bit) != 0;
  }
  std::vector<int> recorded_;          // owned grains whose rows hold events
  int forwarded_from_ = 0, forwarded_to_ = 0;  // ghost rows the last forward wrote
  std::vector<double> weight_sums_;    // per grain and event: sum of weights
  std::vector<double> formation_;      // per grain: supply per new bridge, draw fraction
  std::vector<double> pressure_sums_;  // per grain: sum of P, number of bridges
  std::vector<double> new_count_;      // per owned grain: new contacts this step
  std::vector<double> bridge_sum_;     // per owned grain: liquid in its bridges
};

}  // namespace capillary
