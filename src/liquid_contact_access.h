// How fix liquid/bridge reaches the bridges in LIGGGHTS: the only code that
// knows where LIGGGHTS keeps a pair's contact history (doc/fix_liquid_bridge.md,
// "LIGGGHTS internals this package relies on"):
// - during a run, in the pair style's granular history list
//   (PairGran::listgranhistory->firstdouble[i][dnum * jj + offset], jj the
//   pair's place in the neighbour list PairGran::list);
// - between rebuilds and in restart files, in FixContactHistory's per-grain
//   copy (n_partner, partner, contacthistory), which LIGGGHTS refreshes from
//   the list in FixContactHistory::pre_exchange() and reads back at the next
//   neighbour build.
// The bridge volume is the history value "liquidBridgeVolume" that cohesion
// liquid/bridge registers (its offset is handed over at pair init).
#pragma once

#include <vector>

#include "capillary/contact_network.h"
#include "step_contacts.h"

namespace LAMMPS_NS {
class LAMMPS;
class PairGran;
class FixContactHistory;
}  // namespace LAMMPS_NS

namespace liquid {

class ContactAccess {
 public:
  using Contact = capillary::Contact;

  /// Cohesion liquid/bridge's history offset and its pair-loop list (or none).
  void connect(int volume_offset, StepContacts* pair_contacts, int groupbit);
  /// The pair style of this run (at every init).
  void attach(LAMMPS_NS::LAMMPS* lmp, LAMMPS_NS::PairGran* pair);
  bool attached() const { return pair_ != nullptr; }
  int volume_offset() const { return volume_offset_; }

  /// Visits every pair of the neighbour list that holds a bridge or
  /// touches (all_pairs: every pair), both grains in the group.
  template <typename F>
  void for_each_contact(F&& visit, bool all_pairs = false);

  /// The bridged or touching contacts of this step: the pair loop's list
  /// where it is this step's and `pair_list_usable`, else one pass over the
  /// neighbour list. `check`: compare the pair loop's list with a pass
  /// (LIQUID_FIX_CHECK_CONTACTS); returns false if they differ.
  bool collect(long long step, bool pair_list_usable, bool check);
  std::vector<Contact>& contacts() { return contacts_->list; }
  /// The cohesion model's list (nullptr before it connects).
  StepContacts* pair_contacts() { return contacts_ == &own_contacts_ ? nullptr : contacts_; }
  long pair_list_steps = 0, own_pass_steps = 0;  // where the lists came from

  // --- the per-grain copy of the contact history ---
  /// Copies the list's history to the grains now (LIGGGHTS' pre_exchange
  /// of its contact history fix), if a run's list holds it.
  void store_history_with_grains();
  /// A run is on: the list holds each bridge's current volume.
  void history_in_list() { history_in_list_ = true; }
  /// No run is on (the list is not the bridges' home until the next one).
  void history_left_list() { history_in_list_ = false; }
  /// Values per contact in the pair style's history (0 before attach()).
  int history_values() const;
  /// Renames each grain's history partners by `renamed` (sorted (old ID,
  /// new ID)); an entry whose partner has no new ID is dropped, its
  /// bridge's half going to the grain's film.
  void rename_partners(const std::vector<std::pair<int, int>>& renamed, double* film);
  /// Grain i's bridge ends in the per-grain copy: adds 0.5 V of each to
  /// `carried` and `halves`, and their number to `count`.
  void add_history_halves(int i, double& carried, double& halves, double& count) const;
  /// Gives grain i's ends in the per-grain copy that the rebuilt list lost
  /// (not in `kept`, sorted (grain, partner ID)) to its film; returns their
  /// liquid and appends their partner IDs.
  double drop_lost_ends(int i, const std::vector<std::pair<int, int>>& kept, double* film,
                        std::vector<int>& partners) const;
  bool has_history() const;

  double memory_usage() const;

 private:
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  LAMMPS_NS::PairGran* pair_ = nullptr;
  int volume_offset_ = -1;
  int groupbit_ = 1;
  bool history_in_list_ = false;
  StepContacts own_contacts_;  // until the model connects
  StepContacts* contacts_ = &own_contacts_;
  LAMMPS_NS::FixContactHistory* history() const;
  bool pair_list_matches_a_pass();
};

}  // namespace liquid

#include "liquid_contact_access_impl.h"
