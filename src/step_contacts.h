// The bridged or touching grain pairs of one timestep, as fix liquid/bridge
// walks them: filled by cohesion liquid/bridge while LIGGGHTS' pair loop
// visits the pairs anyway (no second pass over the neighbour list), read by
// the fix in post_force. doc/fix_liquid_bridge.md, "Cost".
#ifndef LIQUID_STEP_CONTACTS_H
#define LIQUID_STEP_CONTACTS_H

#include <cstddef>
#include <vector>

#include "capillary/contact_network.h"

namespace liquid {

/// One pair of the step (capillary/contact_network.h): i is owned, j owned
/// or ghost (the neighbour list's order and indices). The geometry is
/// computed exactly as the fix's own pass computes it (r = sqrt(rsq), n = d / r
/// where needed), so either source gives the same bits.
using StepContact = capillary::Contact;

/// The capillary force of touching bridges, kept between steps (issue 25):
/// at contact it depends only on the volume, the radii and the materials,
/// and a bridge's volume changes only when liquid moves, so most touching
/// bridges would recompute the same value at every step. The package's
/// pair loop numbers the pairs it visits until the next neighbour-list
/// rebuild (`slot`, the same pair for the same number) and starts a new
/// generation at every rebuild; an entry holds the force for the volume
/// it was computed at. Radii and types are the same for a slot within a
/// generation (LIGGGHTS changes them only between runs, which rebuild the
/// lists), except with a varying radius (atom->radvary_flag), where the
/// loop does not number the pairs. The value is the one the law returns,
/// bit for bit.
class ContactForceCache {
 public:
  /// A new numbering of up to `slots` pairs: no entry is valid.
  void begin_generation(size_t slots) {
    entries_.assign(slots, Entry{});
    slot_ = -1;
  }
  /// The pair the loop is about to visit (-1: not numbered, no cache).
  void set_slot(long slot) { slot_ = slot < static_cast<long>(entries_.size()) ? slot : -1; }
  /// The contact force of the current pair's bridge of `volume`: the kept
  /// value, or compute() kept for the next steps.
  template <typename Compute>
  double contact_force(double volume, Compute compute) {
    if (slot_ < 0) return compute();
    Entry& e = entries_[static_cast<size_t>(slot_)];
    if (e.volume != volume) {
      e.force = compute();
      e.volume = volume;
    }
    return e.force;
  }
  size_t memory_bytes() const { return entries_.capacity() * sizeof(Entry); }

 private:
  struct Entry {
    double volume = -1.0;  // (no bridge has a negative volume)
    double force = 0.0;
  };
  std::vector<Entry> entries_;
  long slot_ = -1;
};

/// The step's contact list and where it came from. The cohesion model owns
/// it (it lives as long as the pair style); the fix points at it.
class StepContacts {
 public:
  std::vector<StepContact> list;  // reused storage
  ContactForceCache contact_forces;  // numbered by the package's pair loop

  /// The fix's group: only pairs of two of its grains are kept.
  void set_group(int groupbit) {
    groupbit_ = groupbit;
    recording_ = false;
  }
  /// The pair loop starts a pass at timestep `step`, with the grains'
  /// masks and `nlocal` owned grains.
  void begin_pair_pass(long long step, const int* mask, int nlocal) {
    list.clear();
    pass_step_ = step;
    mask_ = mask;
    nlocal_ = nlocal;
    recording_ = groupbit_ != 0 && mask != nullptr;
  }
  /// A pair the pair loop visits: kept if it touches or holds a bridge,
  /// both grains in the group (the fix's own selection). Returns the entry
  /// (its r for the caller's force), or nullptr if the pair is not kept.
  const StepContact* record(int i, int j, double* volume, const double d[3], double rsq,
                            double radsum) {
    if (!recording_ || !(mask_[i] & groupbit_) || !(mask_[j] & groupbit_)) return nullptr;
    if (!(*volume > 0.0) && rsq >= radsum * radsum) return nullptr;
    list.emplace_back(i, j, j < nlocal_, volume, d, rsq, radsum);
    return &list.back();
  }
  /// True if the list is the pair loop's of timestep `step`.
  bool filled_by_pair_loop(long long step) const { return recording_ && pass_step_ == step; }
  /// The list no longer matches the pair loop's (the fix refilled it, or
  /// volumes changed outside the pair loop): the fix must fill it itself.
  void invalidate() { recording_ = false; }

 private:
  long long pass_step_ = -1;
  int groupbit_ = 0;
  const int* mask_ = nullptr;
  int nlocal_ = 0;
  bool recording_ = false;
};

}  // namespace liquid

#endif
